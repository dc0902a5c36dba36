// Logical-form annotation: a recent chat's logical form as a tree where every node offers only
// the keys and values the DSL allows there (a compact grammar of droidlet's HEAD DSL below; the
// server's typed reader is the judge: every edit is validated and its error path highlighted),
// saved as (utterance, logical form) pairs for the parser's ground truth. The misparse queue lists
// the chats the agent did not understand; labelling one saves the pair and teaches the agent's
// ground-truth table at once (no restart).
const API = '/api/annotations';

const ACTIONS = ['MOVE', 'BUILD', 'DESTROY', 'DIG', 'FILL', 'SPAWN', 'FREEBUILD', 'DANCE', 'GET', 'SCOUT', 'STOP',
  'RESUME', 'UNDO', 'OTHERACTION', 'DROP'];
const DIRECTIONS = ['LEFT', 'RIGHT', 'UP', 'DOWN', 'FRONT', 'BACK', 'AWAY', 'INSIDE', 'NEAR', 'OUTSIDE', 'AROUND',
  'BETWEEN', 'ANTICLOCKWISE', 'CLOCKWISE'];
const PREDICATES = ['has_name', 'has_tag', 'has_colour', 'has_size', 'has_block_type', 'has_shape', 'has_height',
  'has_width', 'has_length', 'has_thickness', 'has_radius', 'has_orientation', 'has_base', 'has_depth'];
const COREF = ['yes', 'resolved'];

// Value specs: enum (closed list), leaf (span / text / fixed value), span, bool, str, obj (a
// grammar node), list (of grammar nodes).
const E = (values) => ({ t: 'enum', values });
const L = (fixed = []) => ({ t: 'leaf', fixed });
const O = (kind) => ({ t: 'obj', kind });
const LIST = (kind) => ({ t: 'list', kind });
const SPAN = { t: 'span' };
const BOOL = { t: 'bool' };

const GRAMMAR = {
  lf: {
    dialogue_type: E(['HUMAN_GIVE_COMMAND', 'GET_MEMORY', 'PUT_MEMORY', 'NOOP', 'GET_CAPABILITIES']),
    action_sequence: LIST('action'), remove_condition: O('condition'), filters: O('filters'), upsert: O('upsert'),
    replace: BOOL,
  },
  action: {
    action_type: E(ACTIONS), location: O('location'), reference_object: O('ref'), schematic: O('schematic'),
    stop_condition: O('condition'), remove_condition: O('condition'), dance_type: O('dance_type'),
    receiver: O('receiver'), target_action_type: L(['BUILD', 'DANCE', 'DESTROY', 'DIG', 'FILL', 'FREEBUILD', 'GET', 'MOVE', 'SCOUT', 'SPAWN']),
    repeat: O('repeat'), replace: BOOL,
  },
  location: {
    relative_direction: E(DIRECTIONS), reference_object: O('ref'), reference_object_1: O('ref'),
    reference_object_2: O('ref'), steps: L(), has_measure: L(), contains_coreference: E(COREF), text_span: SPAN,
  },
  ref: { special_reference: L(['SPEAKER', 'AGENT', 'SPEAKER_LOOK']), filters: O('filters'), contains_coreference: E(COREF), text_span: SPAN },
  filters: {
    output: E(['MEMORY', 'COUNT']), memory_type: E(['TASKS', 'REFERENCE_OBJECT', 'CHAT', 'PROGRAM', 'ALL']),
    contains_coreference: E(COREF), triples: LIST('triple'), selector: O('selector'), author: L(['AGENT', 'SPEAKER']),
  },
  triple: { pred_text: { t: 'str', suggest: PREDICATES }, obj_text: L(['SELF', 'SPEAKER', 'AGENT', 'THIS', 'BLOCK']), subj_text: L(['SELF', 'SPEAKER', 'AGENT']) },
  selector: { return_quantity: E(['ALL']), same: E(['ALLOWED', 'DISALLOWED', 'REQUIRED']), location: O('location') },
  schematic: { filters: O('filters'), text_span: SPAN },
  condition: {
    condition_type: E(['NEVER', 'TIME', 'COMPARATOR', 'AND', 'OR', 'NOT', 'MEMORY', 'ACTION', 'ADJACENT_TO_BLOCK_TYPE']),
    special_time_event: E(['SUNSET', 'SUNRISE', 'DAY', 'NIGHT', 'RAIN', 'SUNNY']), block_type: L(), condition_span: SPAN,
  },
  dance_type: { filters: O('filters') },
  receiver: { reference_object: O('ref'), location: O('location') },
  repeat: { repeat_key: E(['ALL']), repeat_dir: E(['LEFT', 'RIGHT', 'UP', 'DOWN', 'FRONT', 'BACK', 'AROUND', 'SURROUND']) },
  upsert: { memory_data: O('memory_data') },
  memory_data: { memory_type: E(['REWARD', 'TRIPLE']), reward_value: E(['POSITIVE', 'NEGATIVE']), triples: LIST('triple') },
};

// Keys each action type allows besides action_type (the typed reader's per-action lists).
const ACTION_KEYS = {
  MOVE: ['location', 'stop_condition', 'remove_condition', 'replace'],
  BUILD: ['location', 'schematic', 'reference_object', 'replace', 'repeat'],
  DESTROY: ['reference_object', 'replace'], DIG: ['location', 'schematic', 'stop_condition', 'repeat', 'replace'],
  FILL: ['schematic', 'reference_object', 'replace'], SPAWN: ['reference_object', 'location', 'replace', 'repeat'],
  FREEBUILD: ['reference_object', 'location', 'replace'],
  DANCE: ['location', 'dance_type', 'stop_condition', 'remove_condition', 'replace'],
  GET: ['reference_object', 'receiver', 'repeat', 'replace'], SCOUT: ['reference_object', 'location', 'replace'],
  STOP: ['target_action_type', 'replace'], RESUME: ['target_action_type', 'replace'], UNDO: ['target_action_type', 'replace'],
  OTHERACTION: ['reference_object', 'location', 'repeat', 'replace'], DROP: ['reference_object', 'location', 'replace'],
};
const DIALOGUE_KEYS = {
  HUMAN_GIVE_COMMAND: ['action_sequence', 'remove_condition'], GET_MEMORY: ['filters', 'replace'],
  PUT_MEMORY: ['filters', 'upsert', 'replace'], NOOP: [], GET_CAPABILITIES: [],
};

function allowedKeys(kind, value) {
  const all = Object.keys(GRAMMAR[kind]);
  if (kind === 'action') return ['action_type', ...(ACTION_KEYS[value.action_type] || all)];
  if (kind === 'lf') return ['dialogue_type', ...(DIALOGUE_KEYS[value.dialogue_type] || [])];
  return all;
}

function initial(spec) {
  switch (spec.t) {
    case 'enum': return spec.values[0];
    case 'leaf': return spec.fixed.length ? { fixed_value: spec.fixed[0] } : '';
    case 'span': return [0, [0, 0]];
    case 'bool': return true;
    case 'str': return spec.suggest ? spec.suggest[0] : '';
    case 'list': return [initial(O(spec.kind))];
    case 'obj': {
      const v = {};
      if (spec.kind === 'action') v.action_type = 'MOVE';
      if (spec.kind === 'triple') { v.pred_text = 'has_name'; v.obj_text = ''; }
      if (spec.kind === 'condition') v.condition_type = 'NEVER';
      if (spec.kind === 'ref') v.filters = { triples: [{ pred_text: 'has_name', obj_text: '' }] };
      return v;
    }
    default: return null;
  }
}

const STYLE = `.lf-node{border-left:2px solid #bbb;padding-left:6px;margin:2px 0}.lf-list{padding-left:4px}
.lf-row{margin:1px 0}.lf-key{color:#666;font-family:monospace}.lf-bad{outline:2px solid #c33;background:#fdd}
.lf-remove{margin-left:4px;padding:0 4px}.lf-chats li,.annot-list li{cursor:pointer}.annot-list li.selected{font-weight:bold}
.annot-toolbar{margin:3px 0}.annot-toolbar button.active{font-weight:bold;outline:1px solid #888}`;

const at = (path, key) => (typeof key === 'number' ? `${path}[${key}]` : path ? `${path}.${key}` : key);


export default {
  id: 'annotate_lf',
  title: 'Annotate: logical forms',
  order: 81,
  mount(root, dash) {
    const h = dash.el;
    // dash.api rejects on an error status; the panes show the server's message instead.
    const call = (method, path, body) => dash.api(method, path, body).catch((e) => ({ error: e.message }));
    if (!document.getElementById('annotation-style')) document.head.append(h('style', { id: 'annotation-style', text: STYLE }));
    const state = { chats: [], current: null, lf: null, timer: null, valid: false, misparses: [], misparse: null };
    const misparseList = h('ul', { class: 'annot-list', 'data-test': 'misparses' });
    const chatList = h('ul', { class: 'lf-chats', 'data-test': 'chats' });
    const utterance = h('input', { 'data-test': 'utterance', placeholder: 'utterance', size: 40 });
    const tree = h('div', { class: 'lf-tree', 'data-test': 'tree' });
    const status = h('div', { class: 'annot-status', 'data-test': 'status' });
    const saved = h('ul', { class: 'lf-saved', 'data-test': 'saved' });
    const jsonl = h('a', { target: '_blank', 'data-test': 'export-jsonl', text: 'JSONL export' });
    const gt = h('a', { target: '_blank', 'data-test': 'export-gt', text: 'ground-truth table' });
    jsonl.href = dash.url(`${API}/export/jsonl`);
    gt.href = dash.url(`${API}/export/ground_truth`);
    const setStatus = (t, bad = false) => { status.textContent = t; status.style.color = bad ? '#c33' : ''; status.dataset.state = bad ? 'error' : 'ok'; };
    root.append(
      h('div', { class: 'annot-toolbar' }, h('b', { text: 'misparses (chats the agent did not understand)' }),
        h('button', { 'data-test': 'dismiss', on: { click: dismiss } }, 'dismiss selected')),
      misparseList,
      h('div', { class: 'annot-toolbar' }, h('b', { text: 'recent chats' }),
        h('button', { 'data-test': 'new', on: { click: () => edit({ chat: '', logical_form: { dialogue_type: 'HUMAN_GIVE_COMMAND', action_sequence: [{ action_type: 'MOVE' }] } }) } }, 'new')),
      chatList,
      h('div', { class: 'annot-toolbar' }, utterance, h('button', { 'data-test': 'save', on: { click: save } }, 'save pair'), ' ', jsonl, ' ', gt),
      tree, status, h('b', { text: 'saved pairs' }), saved);

    function addChat(m) {
      if (!m || !m.logical_form || typeof m.chat !== 'string') return;
      state.chats.unshift({ chat: m.chat, logical_form: m.logical_form });
      state.chats = state.chats.slice(0, 20);
      chatList.replaceChildren(...state.chats.map((c) => h('li', {
        'data-test': 'chat', on: { click: () => edit(c) },
        text: `${c.chat} → ${c.logical_form.dialogue_type || '?'}`,
      })));
    }
    function edit(c, misparse = null) {
      state.misparse = misparse;
      for (const li of misparseList.children) li.classList.toggle('selected', misparse !== null && li.dataset.id === String(misparse));
      state.current = c;
      state.lf = JSON.parse(JSON.stringify(c.logical_form));
      utterance.value = c.chat;
      render();
    }

    function render() {
      tree.replaceChildren(node({ root: state.lf }, 'root', O('lf'), ''));
      schedule();
    }
    function changed() { render(); }
    function schedule() {
      clearTimeout(state.timer);
      state.valid = false;
      state.timer = setTimeout(validate, 150);
    }
    async function validate() {
      const res = await call('POST', `${API}/validate`, { logical_form: state.lf });
      for (const e of tree.querySelectorAll('.lf-bad')) e.classList.remove('lf-bad');
      if (res.error) {
        setStatus(res.error, true);
        // The typed reader's messages start with the JSON path of the bad value.
        const m = /^([A-Za-z_][\w.[\]]*): /.exec(res.error);
        let p = m ? m[1] : '';
        while (p) {  // the deepest node the editor shows on the error's path
          const n = tree.querySelector(`[data-path="${CSS.escape(p)}"]`);
          if (n) { n.classList.add('lf-bad'); break; }
          p = p.replace(/(\.[^.[\]]+|\[\d+\])$/, '');
        }
        return false;
      }
      state.valid = true;
      setStatus('valid logical form');
      return true;
    }

    // One value under parent[key], edited in place.
    function node(parent, key, spec, path) {
      const value = parent[key];
      const set = (v) => { parent[key] = v; changed(); };
      if (spec.t === 'obj' && value && typeof value === 'object' && !Array.isArray(value)) {
        const g = GRAMMAR[spec.kind];
        const box = h('div', { class: 'lf-node', 'data-path': path, 'data-kind': spec.kind });
        for (const k of Object.keys(value)) {
          const sub = g[k];
          const row = h('div', { class: 'lf-row', 'data-key': k });
          row.append(h('span', { class: 'lf-key', text: `${k}: ` }));
          row.append(sub ? node(value, k, sub, at(path, k)) : raw(value, k, at(path, k)));
          const required = (spec.kind === 'action' && k === 'action_type') || (spec.kind === 'lf' && k === 'dialogue_type');
          if (!required) row.append(h('button', { class: 'lf-remove', 'data-test': 'remove', title: `remove ${k}`, on: { click: () => { delete value[k]; changed(); } } }, '×'));
          box.append(row);
        }
        const missing = allowedKeys(spec.kind, value).filter((k) => !(k in value));
        if (missing.length) {
          const add = h('select', { class: 'lf-add', 'data-test': 'add-key' }, h('option', { value: '', text: '+ key' }),
            ...missing.map((k) => h('option', { value: k, text: k })));
          add.addEventListener('change', () => { if (add.value) { value[add.value] = initial(g[add.value]); changed(); } });
          box.append(add);
        }
        return box;
      }
      if (spec.t === 'list' && Array.isArray(value)) {
        const box = h('div', { class: 'lf-list', 'data-path': path });
        value.forEach((_, i) => {
          const row = h('div', { class: 'lf-row' }, h('span', { class: 'lf-key', text: `[${i}]` }), node(value, i, O(spec.kind), at(path, i)));
          row.append(h('button', { class: 'lf-remove', 'data-test': 'remove', on: { click: () => { value.splice(i, 1); changed(); } } }, '×'));
          box.append(row);
        });
        box.append(h('button', { 'data-test': 'add-item', on: { click: () => { value.push(initial(O(spec.kind))); changed(); } } }, `+ ${spec.kind}`));
        return box;
      }
      if (spec.t === 'enum') {
        const sel = h('select', { 'data-path': path, 'data-test': 'enum' },
          ...[...new Set([...spec.values, value])].map((v) => h('option', { value: v, text: v })));
        sel.value = value;
        sel.addEventListener('change', () => set(sel.value));
        return sel;
      }
      if (spec.t === 'bool') {
        const cb = h('input', { type: 'checkbox', 'data-path': path });
        cb.checked = !!value;
        cb.addEventListener('change', () => set(cb.checked));
        return cb;
      }
      if (spec.t === 'str') {
        const id = `lf-dl-${Math.random().toString(36).slice(2)}`;
        const inp = h('input', { 'data-path': path, list: id, value: String(value ?? '') });
        inp.addEventListener('change', () => set(inp.value));
        return h('span', {}, inp, h('datalist', { id }, ...(spec.suggest || []).map((s) => h('option', { value: s }))));
      }
      if (spec.t === 'leaf' || spec.t === 'span') return leaf(parent, key, spec, path);
      return raw(parent, key, path);
    }

    // A leaf: span [sentence, [start, end]], free text, or (where allowed) {"fixed_value": v}.
    function leaf(parent, key, spec, path) {
      const value = parent[key];
      const kind = Array.isArray(value) ? 'span' : value && typeof value === 'object' ? 'fixed' : 'text';
      const box = h('span', { class: 'lf-leaf', 'data-path': path });
      const modes = ['span', 'text', ...(spec.fixed && spec.fixed.length ? ['fixed'] : [])];
      const mode = h('select', { 'data-test': 'leaf-mode' }, ...modes.map((m) => h('option', { value: m, text: m })));
      mode.value = kind;
      mode.addEventListener('change', () => {
        parent[key] = mode.value === 'span' ? [0, [0, 0]] : mode.value === 'fixed' ? { fixed_value: spec.fixed[0] } : '';
        changed();
      });
      box.append(mode);
      if (kind === 'span') {
        const num = (v, f) => {
          const i = h('input', { type: 'number', min: 0, value: v, style: 'width:3.5em' });
          i.addEventListener('change', () => { f(Number(i.value)); changed(); });
          return i;
        };
        const span = value.length === 2 && Array.isArray(value[1]) ? value : [0, [0, 0]];
        parent[key] = span;
        const words = (state.current ? state.current.chat : utterance.value).split(/\s+/).filter(Boolean);
        box.append(' sentence ', num(span[0], (v) => { span[0] = v; }), ' words ', num(span[1][0], (v) => { span[1][0] = v; }),
          '–', num(span[1][1], (v) => { span[1][1] = v; }),
          h('i', { text: span[0] === 0 ? ` “${words.slice(span[1][0], span[1][1] + 1).join(' ')}”` : '' }));
      } else if (kind === 'fixed') {
        const sel = h('select', {}, ...[...new Set([...spec.fixed, value.fixed_value])].map((v) => h('option', { value: v, text: v })));
        sel.value = value.fixed_value;
        sel.addEventListener('change', () => { parent[key] = { fixed_value: sel.value }; changed(); });
        box.append(sel);
      } else {
        const inp = h('input', { value: String(value ?? ''), 'data-test': 'leaf-text' });
        inp.addEventListener('change', () => { parent[key] = inp.value; changed(); });
        box.append(inp);
      }
      return box;
    }

    // A value the grammar above does not describe: edited as JSON text, judged by the server.
    function raw(parent, key, path) {
      const ta = h('textarea', { 'data-path': path, rows: 2, cols: 40 });
      ta.value = JSON.stringify(parent[key]);
      ta.addEventListener('change', () => {
        try {
          parent[key] = JSON.parse(ta.value);
          changed();
        } catch (e) {
          setStatus(`${path}: ${e.message}`, true);
        }
      });
      return ta;
    }

    // A misparse opens with the reading the agent offered, else the parse when it was a rejected
    // form, else a command to fill in.
    function editMisparse(m) {
      const start = m.reading || (m.parse && m.parse.dialogue_type !== 'NOOP' ? m.parse : null)
        || { dialogue_type: 'HUMAN_GIVE_COMMAND', action_sequence: [{ action_type: 'MOVE' }] };
      edit({ chat: m.utterance, logical_form: start }, m.id);
    }
    async function loadMisparses() {
      const res = await call('GET', `${API}/misparses?status=open`);
      if (res.error) return;
      state.misparses = res.misparses;
      misparseList.replaceChildren(...res.misparses.slice(-30).reverse().map((m) => {
        const li = h('li', {
          'data-test': 'misparse', 'data-id': String(m.id), on: { click: () => editMisparse(m) },
          text: `#${m.id} “${m.utterance}” — ${m.reason}; ${m.outcome}${m.reading_source ? ` (${m.reading_source})` : ''}`,
        });
        if (m.id === state.misparse) li.classList.add('selected');
        return li;
      }));
    }
    async function dismiss() {
      if (state.misparse === null) return setStatus('pick a misparse first', true);
      const res = await call('POST', `${API}/misparses/${state.misparse}/dismiss`);
      if (res.error) return setStatus(`not dismissed: ${res.error}`, true);
      setStatus(`dismissed misparse #${res.id}`);
      state.misparse = null;
      await loadMisparses();
    }

    async function save() {
      if (!state.lf) return setStatus('pick a chat (or "new") first', true);
      clearTimeout(state.timer);
      if (state.misparse !== null) {
        const res = await call('POST', `${API}/misparses/${state.misparse}/label`, { logical_form: state.lf });
        if (res.error) return setStatus(`not labelled: ${res.error}`, true);
        setStatus(`labelled misparse #${res.misparse.id} as pair #${res.logical_form.id}` + (res.taught ? '; the agent knows it now' : ''));
        state.misparse = null;
        await Promise.all([loadSaved(), loadMisparses()]);
        return;
      }
      const res = await call('POST', `${API}/logical_forms`, {
        utterance: utterance.value, logical_form: state.lf, source: state.current && state.current.chat ? 'chat' : 'editor',
      });
      if (res.error) return setStatus(`not saved: ${res.error}`, true);
      setStatus(`saved pair #${res.id}`);
      await loadSaved();
    }
    async function loadSaved() {
      const res = await call('GET', `${API}/logical_forms`);
      if (res.error) return;
      saved.replaceChildren(...res.logical_forms.slice(-20).reverse().map((p) => h('li', { 'data-test': 'saved-pair', text: `#${p.id} ${p.utterance}` })));
    }

    dash.on('logical_form', addChat);
    dash.on('misparse', () => loadMisparses());
    dash.on('hello', (m) => {
      const recent = (m && (m.logical_forms || (m.snapshot && m.snapshot.logical_forms))) || [];
      for (const r of recent) addChat(r);
    });
    loadSaved();
    loadMisparses();
    // Test surface: the recent chats, the open misparses, the form being edited, the validation state.
    return {
      chats: () => state.chats.slice(), misparses: () => state.misparses.slice(), logicalForm: () => state.lf,
      setLogicalForm: (lf) => { state.lf = lf; render(); }, rerender: render, valid: () => state.valid, status: () => status.textContent,
    };
  },
};
