// Vision annotation: boxes and polygons on stored or live frames, labels and properties,
// propagation to the following frames (server-side tracking), save, COCO export.
const API = '/api/annotations';


export default {
  id: 'annotate_vision',
  title: 'Annotate: vision',
  order: 80,
  mount(root, dash) {
    const el = dash.el;
    // dash.api rejects on an error status; the panes show the server's message instead.
    const call = (method, path, body) => dash.api(method, path, body).catch((e) => ({ error: e.message }));
    const state = { frame: null, image: null, anns: [], selected: -1, mode: 'box', drag: null, poly: [], dirty: false };
    const frameSelect = el('select', { 'data-test': 'frame-select', title: 'frame' });
    const status = el('span', { class: 'annot-status', 'data-test': 'status' });
    const label = el('input', { 'data-test': 'label', placeholder: 'label', value: 'object', size: 10 });
    const props = el('input', { 'data-test': 'properties', placeholder: '{"colour": "red"}', size: 18 });
    const count = el('input', { 'data-test': 'propagate-count', type: 'number', min: 1, max: 100, value: 3, style: 'width:4em' });
    const list = el('ul', { class: 'annot-list', 'data-test': 'annotation-list' });
    const canvas = el('canvas', { 'data-test': 'canvas', width: 320, height: 240, style: 'max-width:100%;cursor:crosshair;border:1px solid #888' });
    const ctx = canvas.getContext('2d');
    const exportLink = el('a', { 'data-test': 'export', target: '_blank', text: 'COCO export' });
    exportLink.href = dash.url(`${API}/export/coco`);
    const modeButtons = {};
    const setStatus = (t, bad = false) => { status.textContent = t; status.style.color = bad ? '#c33' : ''; };
    const fail = (e) => setStatus(e && e.error ? e.error : String(e), true);
    const button = (text, test, fn) => el('button', { 'data-test': test, on: { click: fn } }, text);

    for (const m of ['box', 'polygon', 'select'])
      modeButtons[m] = button(m, `mode-${m}`, () => { state.mode = m; state.poly = []; draw(); syncModes(); });
    const syncModes = () => { for (const [m, b] of Object.entries(modeButtons)) b.classList.toggle('active', m === state.mode); };

    root.append(
      el('div', { class: 'annot-toolbar' }, frameSelect, button('capture live', 'capture', capture), button('refresh', 'refresh', refresh),
         ' ', modeButtons.box, modeButtons.polygon, modeButtons.select, button('close polygon', 'close-polygon', closePolygon)),
      el('div', { class: 'annot-toolbar' }, label, props, button('apply', 'apply', applyEdit), button('delete', 'delete', removeSelected),
         ' propagate to next', count, button('propagate', 'propagate', propagate), button('save', 'save', save), ' ', exportLink),
      canvas, list, status);
    syncModes();

    function toImage(ev) {
      const r = canvas.getBoundingClientRect();
      return [(ev.clientX - r.left) * (canvas.width / r.width), (ev.clientY - r.top) * (canvas.height / r.height)];
    }
    function parseProps() {
      if (!props.value.trim()) return {};
      const p = JSON.parse(props.value);
      if (typeof p !== 'object' || Array.isArray(p) || p === null) throw new Error('properties: expected a JSON object');
      return p;
    }
    function draw() {
      ctx.clearRect(0, 0, canvas.width, canvas.height);
      if (state.image) ctx.drawImage(state.image, 0, 0);
      state.anns.forEach((a, i) => {
        ctx.strokeStyle = i === state.selected ? '#ff0' : '#0f0';
        ctx.lineWidth = 2;
        if (a.polygon && a.polygon.length) {
          ctx.beginPath();
          a.polygon.forEach(([x, y], k) => (k ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
          ctx.closePath();
          ctx.stroke();
        }
        const [x0, y0, x1, y1] = a.box;
        ctx.setLineDash(a.polygon && a.polygon.length ? [4, 3] : []);
        ctx.strokeRect(x0, y0, x1 - x0, y1 - y0);
        ctx.setLineDash([]);
        ctx.fillStyle = ctx.strokeStyle;
        ctx.font = '12px sans-serif';
        ctx.fillText(a.label, x0 + 2, Math.max(12, y0 - 2));
      });
      if (state.drag) {
        const [x0, y0, x1, y1] = state.drag;
        ctx.strokeStyle = '#0ff';
        ctx.strokeRect(x0, y0, x1 - x0, y1 - y0);
      }
      if (state.poly.length) {
        ctx.strokeStyle = '#0ff';
        ctx.beginPath();
        state.poly.forEach(([x, y], k) => (k ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
        ctx.stroke();
      }
      list.replaceChildren(...state.anns.map((a, i) => el('li', {
        'data-test': 'annotation', class: i === state.selected ? 'selected' : '',
        on: { click: () => select(i) },
        text: `${a.label} [${a.box.map((v) => Math.round(v)).join(', ')}]${a.polygon && a.polygon.length ? ` polygon ${a.polygon.length}` : ''}` +
          `${Object.keys(a.properties || {}).length ? ' ' + JSON.stringify(a.properties) : ''}${state.dirty ? '' : ' ✓'}`,
      })));
    }
    function select(i) {
      state.selected = i;
      if (i >= 0) {
        label.value = state.anns[i].label;
        props.value = Object.keys(state.anns[i].properties || {}).length ? JSON.stringify(state.anns[i].properties) : '';
      }
      draw();
    }
    function add(a) {
      try {
        a.properties = parseProps();
      } catch (e) {
        return fail(e.message);
      }
      a.label = label.value.trim() || 'object';
      state.anns.push(a);
      state.dirty = true;
      select(state.anns.length - 1);
      setStatus(`${state.anns.length} annotation(s), not saved`);
    }
    function applyEdit() {
      if (state.selected < 0) return fail('select an annotation first');
      try {
        state.anns[state.selected].properties = parseProps();
      } catch (e) {
        return fail(e.message);
      }
      state.anns[state.selected].label = label.value.trim() || 'object';
      state.dirty = true;
      draw();
    }
    function removeSelected() {
      if (state.selected < 0) return fail('select an annotation first');
      state.anns.splice(state.selected, 1);
      state.dirty = true;
      select(-1);
    }
    function closePolygon() {
      if (state.poly.length < 3) return fail('a polygon needs at least 3 points');
      add({ polygon: state.poly, box: bounds(state.poly) });
      state.poly = [];
      draw();
    }
    const bounds = (pts) => [Math.min(...pts.map((p) => p[0])), Math.min(...pts.map((p) => p[1])),
      Math.max(...pts.map((p) => p[0])), Math.max(...pts.map((p) => p[1]))];

    canvas.addEventListener('mousedown', (ev) => {
      if (!state.frame) return;
      const [x, y] = toImage(ev);
      if (state.mode === 'box') state.drag = [x, y, x, y];
    });
    canvas.addEventListener('mousemove', (ev) => {
      if (!state.drag) return;
      const [x, y] = toImage(ev);
      state.drag[2] = x;
      state.drag[3] = y;
      draw();
    });
    canvas.addEventListener('mouseup', (ev) => {
      if (!state.drag) return;
      const [x, y] = toImage(ev);
      const [sx, sy] = state.drag;
      state.drag = null;
      const box = [Math.min(sx, x), Math.min(sy, y), Math.max(sx, x), Math.max(sy, y)].map((v) => Math.round(v * 10) / 10);
      if (box[2] - box[0] < 2 || box[3] - box[1] < 2) return draw();  // a click, not a box
      add({ box, polygon: [] });
    });
    canvas.addEventListener('click', (ev) => {
      if (!state.frame) return;
      const [x, y] = toImage(ev);
      if (state.mode === 'polygon') {
        const first = state.poly[0];
        if (first && state.poly.length >= 3 && Math.hypot(first[0] - x, first[1] - y) < 6) return closePolygon();
        state.poly.push([Math.round(x * 10) / 10, Math.round(y * 10) / 10]);
        draw();
      } else if (state.mode === 'select') {
        let hit = -1;
        state.anns.forEach((a, i) => { if (x >= a.box[0] && x <= a.box[2] && y >= a.box[1] && y <= a.box[3]) hit = i; });
        select(hit);
      }
    });
    canvas.addEventListener('dblclick', () => { if (state.mode === 'polygon') closePolygon(); });

    async function load(id) {
      const res = await call('GET', `${API}/frames/${id}`);
      if (res.error) return fail(res);
      state.frame = res.frame;
      state.anns = res.annotations;
      state.dirty = false;
      state.selected = -1;
      canvas.width = res.frame.width || 320;
      canvas.height = res.frame.height || 240;
      state.image = null;
      const img = new Image();
      img.onload = () => { state.image = img; draw(); root.dataset.frameLoaded = String(id); };
      img.onerror = () => { draw(); root.dataset.frameLoaded = String(id); };
      img.src = dash.url(`${API}/frames/${id}.png`);
      draw();
      setStatus(`frame ${id} (${res.frame.source}): ${state.anns.length} annotation(s)`);
    }
    async function refresh(selectId) {
      const res = await call('GET', `${API}/frames`);
      if (res.error) return fail(res);
      frameSelect.replaceChildren(...res.frames.map((f) => el('option', { value: f.id, text: `#${f.id} ${f.source} (${f.annotations})` })));
      const want = typeof selectId === 'number' ? selectId : state.frame ? state.frame.id : res.frames.length ? res.frames[res.frames.length - 1].id : null;
      if (want !== null) {
        frameSelect.value = String(want);
        await load(want);
      } else {
        setStatus('no frames yet: capture the live camera or upload frames (POST /api/annotations/frames)');
      }
    }
    async function capture() {
      const res = await call('POST', `${API}/frames/capture`, {});
      if (res.error) return fail(res);
      await refresh(res.frame.id);
    }
    async function save() {
      if (!state.frame) return fail('no frame');
      const body = { annotations: state.anns.map(({ label: l, box, polygon, keypoints, properties, track_id }) => ({ label: l, box, polygon, keypoints: keypoints || [], properties, track_id })) };
      const res = await call('PUT', `${API}/frames/${state.frame.id}/annotations`, body);
      if (res.error) return fail(res);
      state.anns = res.annotations;
      state.dirty = false;
      draw();
      setStatus(`saved ${res.annotations.length} annotation(s) on frame ${state.frame.id}`);
      await refreshList();
    }
    async function refreshList() {
      const res = await call('GET', `${API}/frames`);
      if (!res.error) for (const f of res.frames) {
        const o = [...frameSelect.options].find((x) => x.value === String(f.id));
        if (o) o.textContent = `#${f.id} ${f.source} (${f.annotations})`;
      }
    }
    async function propagate() {
      if (!state.frame) return fail('no frame');
      if (state.dirty) await save();
      const res = await call('POST', `${API}/frames/${state.frame.id}/propagate`, { count: Number(count.value) || 1 });
      if (res.error) return fail(res);
      setStatus(`propagated ${res.annotations.length} annotation(s) to the following frames`);
      await refreshList();
    }
    frameSelect.addEventListener('change', () => load(Number(frameSelect.value)));
    dash.on('frame', () => { if (!frameSelect.options.length) setStatus('a live frame is available: capture it'); });
    root.addEventListener('annotations:refresh', () => refresh());
    refresh();
    // Test surface: the frame shown and its annotations as drawn (saved or not).
    return { frame: () => state.frame, annotations: () => state.anns.slice(), dirty: () => state.dirty, refresh };
  },
};
