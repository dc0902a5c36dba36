// Teleop: buttons, and the keys W A S D (move), Q E (turn), R F (climb for a voxel body, tilt
// the camera for a robot), X (stop) when the focus is not in a text field.
const KEYS = { w: 'forward', s: 'back', a: 'left', d: 'right', q: 'turn_left', e: 'turn_right', r: 'up', f: 'down', x: 'stop',
  ArrowUp: 'forward', ArrowDown: 'back', ArrowLeft: 'turn_left', ArrowRight: 'turn_right' };

export default {
  id: 'teleop',
  title: 'Teleop',
  order: 70,
  mount(el, dash) {
    // R and F climb for a voxel body and tilt a robot's camera: the labels say which this is.
    const robot = dash.capabilities && dash.capabilities.body === 'robot';
    const [up, down] = robot ? ['tilt up', 'tilt down'] : ['▲ up', '▼ down'];
    const note = dash.el('div', { class: 'muted', id: 'teleop-note' },
      `keys: W A S D move, Q E turn, R F ${robot ? 'tilt the camera' : 'climb / descend'}, X stop`);
    const go = (command) => dash.request({ type: 'teleop', command })
      .then(() => { note.textContent = command; }).catch((e) => { note.textContent = e.message; });
    const b = (label, command) => dash.el('button', { 'data-command': command, onclick: () => go(command) }, label);
    el.append(dash.el('div', { class: 'teleop' },
      b('⟲ turn', 'turn_left'), b('▲ forward', 'forward'), b('turn ⟳', 'turn_right'),
      b('◀ left', 'left'), b('■ stop', 'stop'), b('right ▶', 'right'),
      b(up, 'up'), b('▼ back', 'back'), b(down, 'down')), note);
    document.addEventListener('keydown', (ev) => {
      const t = ev.target;
      if (t && (t.tagName === 'INPUT' || t.tagName === 'TEXTAREA' || t.isContentEditable)) return;
      const command = KEYS[ev.key] || KEYS[ev.key.toLowerCase()];
      if (command && !ev.ctrlKey && !ev.metaKey && !ev.altKey) { ev.preventDefault(); go(command); }
    });
    return { go };
  },
};
