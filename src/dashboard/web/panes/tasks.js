// The task queue and the dialogue queue, live, with stop / resume for the whole agent and cancel
// for one task.
export default {
  id: 'tasks',
  title: 'Tasks and dialogue',
  order: 50,
  mount(el, dash) {
    const tbody = dash.el('tbody');
    const dialogue = dash.el('ol', { id: 'dialogue-queue' });
    const note = dash.el('span', { class: 'muted' });
    const act = (type) => dash.request({ type }).then((r) => { note.textContent = JSON.stringify(r); })
      .catch((e) => { note.textContent = e.message; });
    el.append(
      dash.el('div', { class: 'row' }, dash.el('button', { id: 'task-stop', onclick: () => act('stop') }, 'Stop'),
        dash.el('button', { id: 'task-resume', onclick: () => act('resume') }, 'Resume'), note),
      dash.el('table', { id: 'task-table' }, dash.el('thead', {}, dash.el('tr', {},
        ...['id', 'task', 'status', 'priority', ''].map((h) => dash.el('th', {}, h)))), tbody),
      dash.el('div', {}, dash.el('b', {}, 'Dialogue queue (top first)')), dialogue);
    const tasks = new Map();
    const terminal = (s) => s === 'finished' || s === 'stopped' || s === 'failed';
    function render() {
      const list = [...tasks.values()].sort((a, b) => terminal(a.status) - terminal(b.status) || b.id - a.id).slice(0, 40);
      tbody.replaceChildren(...list.map((t) => dash.el('tr', { 'data-id': t.id, 'data-status': t.status },
        dash.el('td', {}, t.id), dash.el('td', {}, (t.parent ? '↳ ' : '') + t.name),
        dash.el('td', {}, t.status + (t.failure ? ' (' + t.failure + ')' : '')), dash.el('td', {}, t.priority ?? ''),
        dash.el('td', {}, terminal(t.status) ? '' : dash.el('button', { onclick: () => dash.request({ type: 'cancel_task', id: t.id }).catch(() => {}) }, 'cancel')))));
    }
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
    dash.on('task', (m) => { tasks.set(m.id, m); rerender(); });
    dash.on('dialogue', (m) => showDialogue(m.queue));
    return { tasks: () => [...tasks.values()] };
  },
};
