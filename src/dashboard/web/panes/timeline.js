// The timeline: every agent event (chats, parses, tasks, dialogue, failures), newest first.
export default {
  id: 'timeline',
  title: 'Timeline',
  order: 80,
  mount(el, dash) {
    const list = dash.el('div', { class: 'log', id: 'timeline' });
    el.append(list);
    const add = (m) => {
      list.prepend(dash.el('div', { class: m.kind === 'component_error' ? 'error' : '' },
        dash.el('span', { class: 'muted' }, `t=${Number(m.time).toFixed(1)} #${m.step} ${m.kind} `), m.summary));
      while (list.childElementCount > 200) list.lastElementChild.remove();
    };
    dash.on('hello', (m) => { list.replaceChildren(); for (const e of m.timeline || []) add(e); });
    dash.on('event', add);
    return { count: () => list.childElementCount };
  },
};
