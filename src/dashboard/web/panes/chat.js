// Chat: send commands to the agent, see the conversation (both sides) live.
export default {
  id: 'chat',
  title: 'Chat',
  order: 10,
  mount(el, dash) {
    const log = dash.el('div', { class: 'log', id: 'chat-log' });
    // The hint is a command this agent can carry out in its own world.
    const hint = dash.can('build') ? 'build a red cube' : dash.can('get') ? 'bring me the cup' : 'go forward 1 meter';
    const input = dash.el('input', { type: 'text', id: 'chat-input', placeholder: hint, autocomplete: 'off' });
    const line = (speaker, text, cls = '') => {
      log.append(dash.el('div', { class: cls || (speaker === 'agent' ? 'speaker-agent' : '') }, dash.el('b', {}, speaker + ': '), text));
      log.scrollTop = log.scrollHeight;
    };
    const send = () => {
      const text = input.value.trim();
      if (!text) return;
      input.value = '';
      dash.request({ type: 'chat', text }).catch((e) => line('error', e.message, 'error'));
    };
    input.addEventListener('keydown', (e) => { if (e.key === 'Enter') send(); });
    el.append(log, dash.el('div', { class: 'row' }, input, dash.el('button', { id: 'chat-send', onclick: send }, 'Send')));
    const said = [];
    dash.on('hello', (m) => {
      log.replaceChildren();
      said.length = 0;
      for (const c of m.chats || []) { said.push(c); line(c.speaker, c.text); }
    });
    dash.on('chat', (m) => { said.push(m); line(m.speaker, m.text); });
    return { lines: () => said.slice() };
  },
};
