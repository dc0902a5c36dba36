// Programs: compose a DSL program from action blocks with slots, name and describe it, save it
// to the annotation store, and run it on the agent (its logical form goes to the controller as
// a chat whose text is the description, bypassing the parser). The palette has the blocks of
// the actions this agent has handlers for (no BUILD or DIG for a robot).
const API = '/api/annotations';

const DIRECTIONS = ['', 'LEFT', 'RIGHT', 'FRONT', 'BACK', 'UP', 'DOWN', 'AWAY', 'NEAR', 'AROUND'];
const named = (name) => (name === 'me' ? { special_reference: { fixed_value: 'SPEAKER' } }
  : name === 'you' ? { special_reference: { fixed_value: 'AGENT' } }
    : { filters: { triples: [{ pred_text: 'has_name', obj_text: name }] } });

// Each block: its slots (name → kind) and how it becomes one action of the action_sequence.
const BLOCKS = {
  MOVE: {
    slots: { direction: DIRECTIONS, steps: 'number', to: 'text' },
    action(s) {
      const location = {};
      if (s.direction) location.relative_direction = s.direction;
      if (s.steps) location.steps = String(s.steps);
      location.reference_object = named(s.to || (s.direction ? 'you' : 'me'));
      return { action_type: 'MOVE', location };
    },
  },
  BUILD: {
    slots: { shape: 'text', colour: 'text' },
    action(s) {
      const triples = [{ pred_text: 'has_name', obj_text: s.shape || 'cube' }];
      if (s.colour) triples.push({ pred_text: 'has_colour', obj_text: s.colour });
      return { action_type: 'BUILD', schematic: { filters: { triples } } };
    },
  },
  DESTROY: { slots: { object: 'text' }, action: (s) => ({ action_type: 'DESTROY', reference_object: named(s.object || 'cube') }) },
  GET: {
    slots: { object: 'text' },
    action: (s) => ({ action_type: 'GET', reference_object: named(s.object || 'cube'), receiver: { reference_object: named('me') } }),
  },
  DIG: { slots: {}, action: () => ({ action_type: 'DIG' }) },
  DANCE: { slots: {}, action: () => ({ action_type: 'DANCE' }) },
  STOP: { slots: {}, action: () => ({ action_type: 'STOP' }) },
  UNDO: { slots: {}, action: () => ({ action_type: 'UNDO' }) },
};


export default {
  id: 'programs',
  title: 'Programs',
  order: 82,
  mount(root, dash) {
    const h = dash.el;
    // dash.api rejects on an error status; the panes show the server's message instead.
    const call = (method, path, body) => dash.api(method, path, body).catch((e) => ({ error: e.message }));
    const seq = [];  // [{block, slots: {...}}]
    const palette = h('div', { class: 'annot-toolbar' }, h('b', { text: 'blocks ' }),
      ...Object.keys(BLOCKS).filter((b) => dash.can(b)).map((b) => h('button', { 'data-test': `block-${b}`, on: { click: () => { seq.push({ block: b, slots: {} }); render(); } } }, `+ ${b}`)));
    const list = h('ol', { class: 'program-blocks', 'data-test': 'sequence' });
    const name = h('input', { 'data-test': 'name', placeholder: 'name', size: 14 });
    const description = h('input', { 'data-test': 'description', placeholder: 'what it does, in words', size: 36 });
    const preview = h('pre', { class: 'program-lf', 'data-test': 'preview' });
    const status = h('div', { class: 'annot-status', 'data-test': 'status' });
    const saved = h('ul', { 'data-test': 'programs' });
    const setStatus = (t, bad = false) => { status.textContent = t; status.style.color = bad ? '#c33' : ''; };
    root.append(palette, list,
      h('div', { class: 'annot-toolbar' }, name, description, h('button', { 'data-test': 'save', on: { click: save } }, 'save'),
        h('button', { 'data-test': 'run-current', on: { click: runCurrent } }, 'save & run')),
      preview, status, h('b', { text: 'saved programs' }), saved);

    const logicalForm = () => ({ dialogue_type: 'HUMAN_GIVE_COMMAND', action_sequence: seq.map((b) => BLOCKS[b.block].action(b.slots)) });

    function render() {
      list.replaceChildren(...seq.map((b, i) => {
        const li = h('li', { 'data-test': 'block', class: 'program-block' }, h('b', { text: b.block }));
        for (const [slot, kind] of Object.entries(BLOCKS[b.block].slots)) {
          let input;
          if (Array.isArray(kind)) {
            input = h('select', { 'data-slot': slot }, ...kind.map((v) => h('option', { value: v, text: v || '(none)' })));
            input.value = b.slots[slot] || '';
          } else {
            input = h('input', { 'data-slot': slot, type: kind === 'number' ? 'number' : 'text', placeholder: slot, size: 8, value: b.slots[slot] || '' });
          }
          input.addEventListener('change', () => { b.slots[slot] = input.value; update(); });
          li.append(' ', h('label', { text: `${slot} ` }, input));
        }
        li.append(' ',
          h('button', { title: 'up', on: { click: () => { if (i) { [seq[i - 1], seq[i]] = [seq[i], seq[i - 1]]; render(); } } } }, '↑'),
          h('button', { title: 'down', on: { click: () => { if (i + 1 < seq.length) { [seq[i + 1], seq[i]] = [seq[i], seq[i + 1]]; render(); } } } }, '↓'),
          h('button', { title: 'remove', on: { click: () => { seq.splice(i, 1); render(); } } }, '×'));
        return li;
      }));
      update();
    }
    function update() { preview.textContent = JSON.stringify(logicalForm(), null, 1); }

    async function save() {
      if (!seq.length) { setStatus('add at least one block', true); return null; }
      const res = await call('POST', `${API}/programs`, { name: name.value, description: description.value, logical_form: logicalForm() });
      if (res.error) { setStatus(`not saved: ${res.error}`, true); return null; }
      setStatus(`saved program #${res.id} "${res.name}"`);
      await load();
      return res;
    }
    async function run(id) {
      // Run as the person the chat pane speaks for: the agent answers "I don't know who X is" to a stranger.
      const speaker = dash.hello && dash.hello.speaker;
      const res = await call('POST', `${API}/programs/${id}/run`, speaker ? { speaker } : {});
      if (res.error) return setStatus(`not run: ${res.error}`, true);
      setStatus(`running "${res.program.name}"`);
    }
    async function runCurrent() {
      const p = await save();
      if (p) await run(p.id);
    }
    async function load() {
      const res = await call('GET', `${API}/programs`);
      if (res.error) return;
      saved.replaceChildren(...res.programs.map((p) => h('li', { 'data-test': 'program' },
        `#${p.id} ${p.name}: ${p.description} `,
        h('button', { 'data-test': 'run', on: { click: () => run(p.id) } }, 'run'))));
    }
    render();
    load();
    // Test surface: the composed form and the status line.
    return { logicalForm, status: () => status.textContent, add: (block, slots = {}) => { seq.push({ block, slots }); render(); },
      palette: () => Object.keys(BLOCKS).filter((b) => dash.can(b)) };
  },
};
