// The task queue and the dialogue queue, live, with stop / resume for the whole agent and cancel
// for one task. A task's children (the moves of a follow, the steps of a build) are folded under
// it (▸ to open); the kind filter lists the tasks of one kind, flat, wherever they sit.
export default {
  id: 'tasks',
  title: 'Tasks and dialogue',
  order: 50,
  mount(el, dash) {
    const tbody = dash.el('tbody');
    const dialogue = dash.el('ol', { id: 'dialogue-queue' });
    const note = dash.el('span', { class: 'muted' });
    const { select: kindSelect, setKinds } = dash.kindFilter({ id: 'task-kind', title: 'show the tasks of one kind' });
    const act = (type) => dash.request({ type }).then((r) => { note.textContent = JSON.stringify(r); })
      .catch((e) => { note.textContent = e.message; });
    el.append(
      dash.el('div', { class: 'row' }, dash.el('button', { id: 'task-stop', onclick: () => act('stop') }, 'Stop'),
        dash.el('button', { id: 'task-resume', onclick: () => act('resume') }, 'Resume'), kindSelect, note),
      dash.el('table', { id: 'task-table' }, dash.el('thead', {}, dash.el('tr', {},
        ...['id', 'task', 'status', 'priority', ''].map((h) => dash.el('th', {}, h)))), tbody),
      dash.el('div', {}, dash.el('b', {}, 'Dialogue queue (top first)')), dialogue);
    const tasks = new Map();
    const open = new Set();  // ids of parents shown unfolded
    const terminal = (s) => s === 'finished' || s === 'stopped' || s === 'failed';
    const order = (a, b) => terminal(a.status) - terminal(b.status) || b.id - a.id;
    const childrenOf = () => {
      const kids = new Map();
      for (const t of tasks.values()) {
        if (!t.parent || !tasks.has(t.parent)) continue;
        if (!kids.has(t.parent)) kids.set(t.parent, []);
        kids.get(t.parent).push(t);
      }
      return kids;
    };
    function row(t, depth, kids) {
      const mine = kids ? kids.get(t.id) || [] : [];
      const toggle = mine.length
        ? dash.el('button', { class: 'fold', 'data-fold': t.id, title: open.has(t.id) ? 'fold its children' : 'show its children',
          onclick: () => { if (open.has(t.id)) open.delete(t.id); else open.add(t.id); render(); } },
        `${open.has(t.id) ? '▾' : '▸'} ${mine.length}`)
        : null;
      return dash.el('tr', { 'data-id': t.id, 'data-status': t.status, 'data-depth': depth, 'data-parent': t.parent || '' },
        dash.el('td', {}, t.id),
        dash.el('td', { style: `padding-left: ${4 + depth * 14}px` }, depth || (!kids && t.parent) ? '↳ ' : '', t.name, ' ', toggle),
        dash.el('td', {}, t.status + (t.failure ? ' (' + t.failure + ')' : '')), dash.el('td', {}, t.priority ?? ''),
        dash.el('td', {}, terminal(t.status) ? '' : dash.el('button', { onclick: () => dash.request({ type: 'cancel_task', id: t.id }).catch(() => {}) }, 'cancel')));
    }
    function render() {
      // The kinds seen so far, for the filter.
      const kinds = [...new Set([...tasks.values()].map((t) => t.name))].sort();
      setKinds(kinds);
      const kind = kindSelect.value;
      const out = [];
      if (kind) {
        for (const t of [...tasks.values()].filter((q) => q.name === kind).sort(order).slice(0, 40)) out.push(row(t, 0, null));
      } else {
        const kids = childrenOf();
        const add = (t, depth) => {
          out.push(row(t, depth, kids));
          if (open.has(t.id)) for (const c of (kids.get(t.id) || []).sort(order)) add(c, depth + 1);
        };
        const roots = [...tasks.values()].filter((t) => !t.parent || !tasks.has(t.parent)).sort(order).slice(0, 40);
        for (const t of roots) add(t, 0);
      }
      tbody.replaceChildren(...out);
    }
    kindSelect.addEventListener('change', render);
    const showDialogue = (q) => dialogue.replaceChildren(...(q || []).map((d) =>
      dash.el('li', {}, `${d.name} (${d.speaker})${d.awaiting ? ' — waiting for an answer' : ''}`)));
    dash.on('hello', (m) => {
      tasks.clear();
      for (const t of m.tasks || []) if (t) tasks.set(t.id, t);
      render();
      showDialogue(m.dialogue);
    });
    // A build sends a burst of task changes: the table is rebuilt once per paint frame.
    const rerender = dash.painter(render);
    dash.on('task', (m) => { tasks.set(m.id, { ...(tasks.get(m.id) || {}), ...m }); rerender(); });
    dash.on('dialogue', (m) => showDialogue(m.queue));
    return {
      tasks: () => [...tasks.values()],
      /** The rows on screen: {id, depth, parent}. */
      shown: () => [...tbody.children].map((tr) => ({ id: Number(tr.dataset.id), depth: Number(tr.dataset.depth), parent: Number(tr.dataset.parent) || 0 })),
    };
  },
};
