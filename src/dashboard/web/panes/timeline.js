// The timeline: every agent event (chats, parses, tasks, dialogue, failures), newest first.
export default {
  id: 'timeline',
  title: 'Timeline',
  order: 80,
  mount(el, dash) {
    const list = dash.el('div', { class: 'log', id: 'timeline' });
    el.append(list);
    const line = (m) => dash.el('div', { class: m.kind === 'component_error' ? 'error' : '' },
      dash.el('span', { class: 'muted' }, `t=${Number(m.time).toFixed(1)} #${m.step} ${m.kind} `), m.summary);
    // Events come in bursts from a flat-out agent: they are added a few times a second, newest first.
    let pending = [];
    const flush = dash.painter(() => {
      list.prepend(...pending.slice(-200).reverse().map(line));
      pending = [];
      while (list.childElementCount > 200) list.lastElementChild.remove();
    });
    dash.on('hello', (m) => { list.replaceChildren(); pending = [...(m.timeline || [])]; flush(); });
    dash.on('event', (m) => { pending.push(m); flush(); });
    return { count: () => list.childElementCount };
  },
};
