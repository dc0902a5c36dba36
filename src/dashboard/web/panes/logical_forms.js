// Recent logical forms: what the parser made of each chat.
export default {
  id: 'logical_forms',
  title: 'Logical forms',
  order: 60,
  mount(el, dash) {
    const list = dash.el('div', { class: 'log', id: 'lf-list' });
    el.append(list);
    const forms = [];
    const add = (m) => {
      forms.push(m);
      list.prepend(dash.el('div', {}, dash.el('b', {}, `${m.speaker}: "${m.chat}"`), dash.el('pre', {}, JSON.stringify(m.logical_form, null, 1))));
      while (list.childElementCount > 30) list.lastElementChild.remove();
    };
    dash.on('hello', (m) => { list.replaceChildren(); forms.length = 0; for (const f of m.logical_forms || []) add(f); });
    dash.on('logical_form', add);
    return { forms: () => forms.slice() };
  },
};
