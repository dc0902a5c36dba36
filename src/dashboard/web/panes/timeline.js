// The timeline: every agent event (chats, parses, tasks, dialogue, failures), newest first. The
// events of a task's children are folded under the parent's latest line (▸ N to open them), and
// the kind filter shows the events of one kind only.
export default {
  id: 'timeline',
  title: 'Timeline',
  order: 80,
  mount(el, dash) {
    const list = dash.el('div', { class: 'log', id: 'timeline' });
    const { select: kindSelect, setKinds } = dash.kindFilter({ id: 'timeline-kind', title: 'show the events of one kind' });
    el.append(dash.el('div', { class: 'row' }, kindSelect), list);
    const MAX = 400;
    let events = [];           // oldest first, at most MAX
    const parentOf = new Map();  // task id -> parent task id (from the events that named both)
    const open = new Set();    // root task ids whose children's events are shown
    const rootOf = (id) => { let r = id, n = 0; while (parentOf.has(r) && n++ < 50) r = parentOf.get(r); return r; };
    const line = (m, extra) => dash.el('div', { class: m.kind === 'component_error' ? 'error' : '', 'data-kind': m.kind, 'data-task': m.task ?? '' },
      dash.el('span', { class: 'muted' }, `t=${Number(m.time).toFixed(1)} #${m.step} ${m.kind} `), m.summary, extra);
    function render() {
      const kinds = [...new Set(events.map((e) => e.kind))].sort();
      setKinds(kinds);
      const kind = kindSelect.value;
      const shown = events.filter((e) => !kind || e.kind === kind);
      // Children's events, counted per root task; they are drawn only when that root is open.
      const folded = new Map();
      for (const e of shown) if (e.parent) { const r = rootOf(e.task); folded.set(r, (folded.get(r) || 0) + 1); }
      const out = [];
      const marked = new Set();  // roots whose newest line carries the fold button
      for (let i = shown.length - 1; i >= 0 && out.length < 200; --i) {
        const e = shown[i];
        if (e.parent && !open.has(rootOf(e.task))) continue;
        let extra = null;
        if (e.task !== undefined && !e.parent && folded.has(e.task) && !marked.has(e.task)) {
          marked.add(e.task);
          const r = e.task;
          extra = dash.el('button', { class: 'fold', 'data-fold': r, onclick: () => { if (open.has(r)) open.delete(r); else open.add(r); render(); } },
            `${open.has(r) ? '▾' : '▸'} ${folded.get(r)} child events`);
        }
        out.push(line(e, extra));
      }
      list.replaceChildren(...out);
    }
    // Events come in bursts from a flat-out agent: the list is redrawn a few times a second.
    const flush = dash.painter(render);
    const add = (m) => {
      if (m.task !== undefined && m.parent) parentOf.set(m.task, m.parent);
      events.push(m);
    };
    kindSelect.addEventListener('change', render);
    dash.on('hello', (m) => { events = []; parentOf.clear(); for (const e of m.timeline || []) add(e); flush(); });
    dash.on('event', (m) => { add(m); if (events.length > MAX) events = events.slice(-MAX); flush(); });
    return {
      count: () => list.childElementCount,
      /** The lines on screen: {kind, task}. */
      lines: () => [...list.children].map((d) => ({ kind: d.dataset.kind, task: d.dataset.task === '' ? null : Number(d.dataset.task) })),
    };
  },
};
