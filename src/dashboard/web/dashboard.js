// The dashboard's core: loads every pane module the server lists, gives each a `dash` object
// (WebSocket events by type, send, authenticated API calls) and keeps one WebSocket open.

export async function start(token) {
  const q = token ? '?token=' + encodeURIComponent(token) : '';
  const handlers = new Map();
  const pending = new Map();
  let ws = null;
  let nextId = 1;
  const status = document.getElementById('status');

  const withToken = (path) => {
    if (!token) return path;
    return path + (path.includes('?') ? '&' : '?') + 'token=' + encodeURIComponent(token);
  };

  // The shared paint frame of dash.painter: every pane that asked redraws in the same frame.
  const paintMs = 150;
  const dirty = new Set();
  let frameQueued = false, lastFrame = -Infinity;
  const paintFrame = () => {
    frameQueued = false;
    lastFrame = performance.now();
    const draws = [...dirty];
    dirty.clear();
    for (const draw of draws) {
      try { draw(); } catch (e) { console.error('pane drawing', e); }
    }
  };

  const dash = {
    token,
    agent: null,
    /** What the agent can do: {actions: ["build", "move", ...], body: "voxel" | "robot", camera, scene}. */
    capabilities: null,
    /** True when the agent has a handler for `action` ("BUILD" or "build"). */
    can: () => false,
    /** The last hello's snapshot. */
    hello: null,
    /** Each mounted pane's test/extension surface, by pane id (what mount() returned). */
    panes: {},
    /** Calls fn(message) for every server message of `type` ('*' for all). */
    on(type, fn) {
      if (!handlers.has(type)) handlers.set(type, []);
      handlers.get(type).push(fn);
    },
    /** Sends one message to the server. */
    send(obj) {
      if (!ws || ws.readyState !== WebSocket.OPEN) return false;
      ws.send(JSON.stringify(obj));
      return true;
    },
    /** Sends a message and resolves with its reply (the server echoes `id`). */
    request(obj) {
      const id = nextId++;
      return new Promise((resolve, reject) => {
        pending.set(id, { resolve, reject });
        if (!dash.send({ ...obj, id })) {
          pending.delete(id);
          reject(new Error('not connected'));
        }
      });
    },
    /** An HTTP call to the server's API with the token; resolves with the JSON answer. */
    async api(method, path, body) {
      const init = { method, headers: {} };
      if (token) init.headers.Authorization = 'Bearer ' + token;
      if (body !== undefined) {
        init.headers['Content-Type'] = 'application/json';
        init.body = typeof body === 'string' ? body : JSON.stringify(body);
      }
      const res = await fetch(withToken(path), init);
      const text = await res.text();
      let data;
      try { data = text ? JSON.parse(text) : null; } catch { data = text; }
      if (!res.ok) throw new Error((data && data.error) || res.statusText);
      return data;
    },
    /** A URL of this server with the token (for <img src>). */
    url: withToken,
    /**
     * Returns request(): draw() runs on the page's next paint frame, and paint frames come at most
     * once every `paintMs` for all panes together, however often they are requested. Bulk updates
     * arrive many times a second from a flat-out agent; a software-rendered page redrawn (and
     * composited) per message, pane by pane, takes a core from the agent.
     */
    painter(draw) {
      return () => {
        dirty.add(draw);
        if (frameQueued) return;
        frameQueued = true;
        const wait = lastFrame + paintMs - performance.now();
        if (wait <= 0) requestAnimationFrame(paintFrame); else setTimeout(() => requestAnimationFrame(paintFrame), wait);
      };
    },
    /**
     * Creates an element: el('div', {class: 'x', onclick: f, on: {input: g}, text: 't'}, child, ...).
     * Every pane builds its DOM with this one helper.
     */
    el(tag, attrs = {}, ...children) {
      const e = document.createElement(tag);
      for (const [k, v] of Object.entries(attrs || {})) {
        if (k === 'on' && v && typeof v === 'object') for (const [ev, fn] of Object.entries(v)) e.addEventListener(ev, fn);
        else if (k === 'text') e.textContent = v;
        else if (k.startsWith('on') && typeof v === 'function') e.addEventListener(k.slice(2), v);
        else if (k === 'class') e.className = v;
        else e.setAttribute(k, v);
      }
      for (const c of children.flat()) if (c !== null && c !== undefined) e.append(c instanceof Node ? c : String(c));
      return e;
    },
    /**
     * A "show one kind" select for a pane's list (tasks, timeline): setKinds(kinds) refreshes its
     * options only when the set of kinds changed, keeping the choice while that kind still exists.
     */
    kindFilter(attrs) {
      const select = dash.el('select', attrs, dash.el('option', { value: '' }, 'all kinds'));
      const setKinds = (kinds) => {
        const have = [...select.options].map((o) => o.value).slice(1);
        if (kinds.join('\n') === have.join('\n')) return;
        const keep = select.value;
        select.replaceChildren(dash.el('option', { value: '' }, 'all kinds'), ...kinds.map((k) => dash.el('option', { value: k }, k)));
        select.value = kinds.includes(keep) ? keep : '';
      };
      return { select, setKinds };
    },
  };
  window.dashboard = dash;

  const dispatch = (msg) => {
    if (msg.id !== undefined && pending.has(msg.id)) {
      const p = pending.get(msg.id);
      pending.delete(msg.id);
      if (msg.type === 'error') p.reject(new Error(msg.error)); else p.resolve(msg);
    }
    for (const type of [msg.type, '*']) {
      for (const fn of handlers.get(type) || []) {
        try { fn(msg); } catch (e) { console.error('pane handler for', type, e); }
      }
    }
  };

  const info = await dash.api('GET', '/api/info');
  dash.agent = info.agent;
  // What the agent can do (its actions, its body): panes offer only that.
  dash.capabilities = info.capabilities || { actions: [], body: info.agent === 'voxel' ? 'voxel' : 'robot' };
  dash.can = (action) => dash.capabilities.actions.includes(String(action).toLowerCase());
  document.getElementById('agent-kind').textContent = info.agent + ' agent';

  // Bench mode: echo the server's probes so it can time event → browser delivery.
  if (new URLSearchParams(location.search).get('bench')) {
    dash.on('bench', (m) => dash.send({ type: 'bench_echo', seq: m.seq }));
  }

  const list = await dash.api('GET', '/api/panes');
  const modules = await Promise.all(list.panes.map((p) => import('./' + p + q).then((m) => m.default)));
  const root = document.getElementById('panes');
  for (const pane of modules.filter((p) => p && (!p.agents || p.agents.includes(dash.agent)))
    .sort((a, b) => (a.order ?? 100) - (b.order ?? 100))) {
    const body = dash.el('div', { class: 'body' });
    root.append(dash.el('section', { class: 'pane', id: 'pane-' + pane.id }, dash.el('h2', {}, pane.title), body));
    try {
      dash.panes[pane.id] = (await pane.mount(body, dash)) || {};
    } catch (e) {
      body.append(dash.el('div', { class: 'error' }, 'pane failed: ' + e));
    }
  }

  const connect = () => {
    const proto = location.protocol === 'https:' ? 'wss:' : 'ws:';
    ws = new WebSocket(proto + '//' + location.host + '/ws' + q);
    ws.onopen = () => { status.textContent = 'connected'; status.className = 'status up'; };
    ws.onclose = () => {
      status.textContent = 'disconnected, retrying…';
      status.className = 'status down';
      for (const p of pending.values()) p.reject(new Error('disconnected'));
      pending.clear();
      setTimeout(connect, 1000);
    };
    ws.onmessage = (ev) => {
      let msg;
      try { msg = JSON.parse(ev.data); } catch { return; }
      if (msg.type === 'hello') { dash.hello = msg; dash.agent = msg.agent || dash.agent; }
      dispatch(msg);
    };
  };
  connect();
}
