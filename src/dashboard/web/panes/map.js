// The memory map: reference objects from memory seen from above, north up, the agent, people,
// mobs and where they look, with axes, a scale bar and a north arrow; labels never overlap; a
// robot agent's map lies on its floor (the scene's walls and the robot's own occupancy map, as
// droidlet's dashboard showed SLAM obstacles); click a node for its tags, triples and archives.
// Label candidates around a marker, tried in order: right, left, above, below, then further out.
const SPOTS = [[8, 4, 'left'], [-8, 4, 'right'], [0, -9, 'center'], [0, 16, 'center'], [8, -8, 'left'], [8, 16, 'left'],
  [-8, -8, 'right'], [-8, 16, 'right'], [14, 4, 'left'], [0, -20, 'center'], [0, 28, 'center']];

// A "nice" distance (1, 2 or 5 times a power of ten) of at least `min` metres.
function niceStep(min) {
  const p = 10 ** Math.floor(Math.log10(min));
  for (const m of [1, 2, 5, 10]) if (m * p >= min) return m * p;
  return 10 * p;
}

export default {
  id: 'map',
  title: 'Memory map',
  order: 30,
  mount(el, dash) {
    const canvas = dash.el('canvas', { id: 'map-canvas', width: 460, height: 340 });
    const details = dash.el('div', { id: 'map-details', class: 'muted' }, 'click a node for its details');
    const legend = dash.el('div', { class: 'muted', id: 'map-legend' });
    el.append(canvas, legend, details);
    const nodes = new Map();  // id -> row
    const ctx = canvas.getContext('2d');
    let scale = 12, centre = [0, 0];
    // North is up. In the voxel world north is -z (Minecraft's); a robot's scene names +z north
    // (the apartment's wall_north), so a robot's map has z up.
    let zSign = 1;
    // The floor of a robot agent: its scene's walls and obstacles, and its own occupancy map.
    let floor = null, occupancy = null;
    const layers = { walls: null, occupancy: null };  // offscreen canvases, one pixel per cell
    let placed = [];  // labels drawn in the last frame: {id, text, x, y, w, h}
    let decor = null;  // what the last frame drew as axes and scale
    const shown = (r) => r.position && r.kind !== 'location' && r.kind !== 'task' && r.kind !== 'time';
    const toScreen = (p) => [canvas.width / 2 + (p[0] - centre[0]) * scale, canvas.height / 2 + zSign * (p[2] - centre[1]) * scale];
    const toWorld = (x, y) => [centre[0] + (x - canvas.width / 2) / scale, centre[1] + zSign * (y - canvas.height / 2) / scale];
    // What of a row the map draws (not e.g. its update time).
    const drawn = (r) => JSON.stringify([r.kind, r.name, r.position, r.yaw, r.tags, r.data && r.data.attender]);
    const label = (r) => r.name || (r.tags || []).filter((t) => !t.startsWith('_')).slice(0, 2).join(' ') || r.kind;
    // Earlier labels win a contested spot: the agent, people, then tagged objects, then the rest.
    const rank = (r) => (r.kind === 'self' ? 0 : r.kind === 'player' ? 1 : (r.tags || []).some((t) => !t.startsWith('_')) ? 2 : 3);

    // A grid layer as an image of one pixel per cell (colour by cell state; '0' stays clear).
    function layerImage(g, colours) {
      const c = document.createElement('canvas');
      c.width = g.width; c.height = g.height;
      const cx = c.getContext('2d');
      const img = cx.createImageData(g.width, g.height);
      for (let i = 0; i < g.cells.length; ++i) {
        const col = colours[g.cells[i]];
        if (!col) continue;
        img.data.set(col, i * 4);
      }
      cx.putImageData(img, 0, 0);
      return c;
    }
    function drawLayer(image, g) {
      if (!image) return;
      const [x0, y0] = toScreen([g.min[0], 0, g.min[1]]);
      const [x1, y1] = toScreen([g.min[0] + g.width * g.cell, 0, g.min[1] + g.height * g.cell]);
      ctx.save();
      ctx.imageSmoothingEnabled = false;
      if (zSign < 0) {  // rows run along +z, which is up here
        ctx.translate(0, y0 + y1); ctx.scale(1, -1);
      }
      ctx.drawImage(image, Math.min(x0, x1), Math.min(y0, y1), Math.abs(x1 - x0), Math.abs(y1 - y0));
      ctx.restore();
    }

    function drawAxes() {
      const step = niceStep(45 / scale);  // grid lines at least 45 px apart
      const [wx0, wz0] = toWorld(0, 0), [wx1, wz1] = toWorld(canvas.width, canvas.height);
      const xs = [], zs = [];
      for (let v = Math.ceil(Math.min(wx0, wx1) / step) * step; v <= Math.max(wx0, wx1); v += step) xs.push(v);
      for (let v = Math.ceil(Math.min(wz0, wz1) / step) * step; v <= Math.max(wz0, wz1); v += step) zs.push(v);
      ctx.strokeStyle = '#e0e0e0'; ctx.lineWidth = 1;
      ctx.beginPath();  // the grid as one path: one stroke
      for (const v of xs) { const [x] = toScreen([v, 0, 0]); ctx.moveTo(x, 0); ctx.lineTo(x, canvas.height); }
      for (const v of zs) { const [, y] = toScreen([0, 0, v]); ctx.moveTo(0, y); ctx.lineTo(canvas.width, y); }
      ctx.stroke();
      // Tick labels: x along the bottom edge, z along the left edge.
      ctx.font = '10px sans-serif'; ctx.fillStyle = '#78909c';
      ctx.textAlign = 'center';
      for (const v of xs) { const [x] = toScreen([v, 0, 0]); if (x > 24 && x < canvas.width - 60) ctx.fillText(`${+v.toFixed(2)}`, x, canvas.height - 3); }
      ctx.textAlign = 'left';
      for (const v of zs) { const [, y] = toScreen([0, 0, v]); if (y > 12 && y < canvas.height - 14) ctx.fillText(`${+v.toFixed(2)}`, 2, y - 2); }
      ctx.fillStyle = '#455a64'; ctx.font = 'bold 10px sans-serif';
      ctx.fillText('x →', canvas.width - 56, canvas.height - 3);
      ctx.fillText(zSign > 0 ? 'z ↓' : 'z ↑', 2, 10);
      // The scale bar (bottom right) and the north arrow (top right).
      const px = step * scale, bx = canvas.width - 12 - px, by = canvas.height - 18;
      ctx.strokeStyle = '#263238'; ctx.lineWidth = 2;
      ctx.beginPath(); ctx.moveTo(bx, by - 4); ctx.lineTo(bx, by); ctx.lineTo(bx + px, by); ctx.lineTo(bx + px, by - 4); ctx.stroke();
      ctx.fillStyle = '#263238'; ctx.font = '10px sans-serif'; ctx.textAlign = 'center';
      ctx.fillText(`${+step.toFixed(2)} m`, bx + px / 2, by - 5);
      const nx = canvas.width - 18, ny = 12;
      ctx.beginPath(); ctx.moveTo(nx, ny); ctx.lineTo(nx + 6, ny + 16); ctx.lineTo(nx, ny + 12); ctx.lineTo(nx - 6, ny + 16); ctx.closePath(); ctx.fill();
      ctx.font = 'bold 10px sans-serif'; ctx.fillText('N', nx, ny + 27);
      ctx.textAlign = 'left'; ctx.lineWidth = 1;
      decor = { step, scaleBarPx: px, scaleBar: [bx, by, bx + px, by], north: [nx, ny], northIs: zSign > 0 ? '-z' : '+z',
        xTicks: xs, zTicks: zs };
      // Marker and label space the axes use: labels keep off them.
      return [{ x: bx - 4, y: by - 16, w: px + 8, h: 20 }, { x: nx - 10, y: ny - 2, w: 20, h: 32 }];
    }

    function draw() {
      const rows = [...nodes.values()].filter(shown);
      const self = rows.find((r) => r.kind === 'self');
      if (self) centre = [self.position[0], self.position[2]];
      let far = Math.max(8, ...rows.map((r) => Math.max(Math.abs(r.position[0] - centre[0]), Math.abs(r.position[2] - centre[1]))));
      if (floor) {  // a robot's floor is small: fit it
        const [[x0, z0], [x1, z1]] = floor.bounds;
        far = Math.max(Math.abs(x0 - centre[0]), Math.abs(x1 - centre[0]), Math.abs(z0 - centre[1]), Math.abs(z1 - centre[1]), 1);
      }
      scale = Math.min(30, (Math.min(canvas.width, canvas.height) / 2 - 20) / far);
      ctx.clearRect(0, 0, canvas.width, canvas.height);
      if (occupancy) drawLayer(layers.occupancy, occupancy);
      if (floor) drawLayer(layers.walls, floor.walls);
      const taken = drawAxes();
      // Where people look: a line from each person to its attention node's point.
      for (const a of rows.filter((r) => r.kind === 'attention')) {
        const who = nodes.get(a.data && a.data.attender);
        if (!who || !who.position) continue;
        const [x0, y0] = toScreen(who.position), [x1, y1] = toScreen(a.position);
        ctx.strokeStyle = '#ff9800'; ctx.setLineDash([4, 3]);
        ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1, y1); ctx.stroke(); ctx.setLineDash([]);
      }
      const marks = [];
      for (const r of rows) {
        if (r.kind === 'attention') continue;
        const [x, y] = toScreen(r.position);
        if (r.kind === 'self') {
          const yaw = r.yaw || 0;  // 0 faces +z, counter-clockwise from above
          const at = (a, d) => toScreen([r.position[0] + Math.sin(a) * d / scale, 0, r.position[2] + Math.cos(a) * d / scale]);
          ctx.fillStyle = '#6a1b9a';
          ctx.beginPath();
          ctx.moveTo(...at(yaw, 10)); ctx.lineTo(...at(yaw + 2.5, 7)); ctx.lineTo(...at(yaw - 2.5, 7));
          ctx.fill();
        } else if (r.kind === 'player') {
          ctx.fillStyle = '#00897b'; ctx.beginPath(); ctx.arc(x, y, 6, 0, 2 * Math.PI); ctx.fill();
        } else if (r.kind === 'mob') {
          ctx.fillStyle = '#f9a825'; ctx.beginPath(); ctx.arc(x, y, 5, 0, 2 * Math.PI); ctx.fill();
        } else {
          const tagged = (r.tags || []).some((t) => !t.startsWith('_'));
          ctx.fillStyle = tagged ? '#1e88e5' : '#90a4ae';
          ctx.fillRect(x - 5, y - 5, 10, 10);
        }
        marks.push({ x: x - 6, y: y - 6, w: 12, h: 12 });
      }
      // Labels: each takes the first spot around its marker that overlaps no label already
      // placed, no marker and no part of the axes; one with no free spot is left out (its
      // node is still drawn and clickable), so labels never overlap.
      const overlaps = (a, b) => a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
      ctx.font = '11px sans-serif';
      placed = [];
      let hidden = 0;
      for (const r of rows.filter((q) => q.kind !== 'attention').sort((a, b) => rank(a) - rank(b))) {
        const text = r.kind === 'self' ? 'agent' : label(r);
        const [x, y] = toScreen(r.position);
        const w = ctx.measureText(text).width, h = 12;
        const mine = { x: x - 6, y: y - 6, w: 12, h: 12 };
        let spot = null;
        for (const [dx, dy, align] of SPOTS) {
          const left = align === 'left' ? x + dx : align === 'right' ? x + dx - w : x + dx - w / 2;
          const box = { x: left, y: y + dy - 10, w, h };
          if (box.x < 0 || box.y < 0 || box.x + w > canvas.width || box.y + h > canvas.height) continue;
          if (placed.some((p) => overlaps(p, box)) || taken.some((t) => overlaps(t, box)) ||
            marks.some((m) => m !== mine && !(m.x === mine.x && m.y === mine.y) && overlaps(m, box))) continue;
          spot = box;
          break;
        }
        if (!spot) { ++hidden; continue; }
        ctx.fillStyle = '#ffffffb0'; ctx.fillRect(spot.x - 1, spot.y, spot.w + 2, spot.h);
        ctx.fillStyle = '#333'; ctx.fillText(text, spot.x, spot.y + 10);
        placed.push({ id: r.id, text, ...spot });
      }
      legend.textContent = (floor ? 'dark: scene walls and obstacles · ' : '') +
        (occupancy ? 'green: free, brown: obstacles on the map the robot plans on · ' : '') +
        `north is up (${zSign > 0 ? '−z' : '+z'})` + (hidden ? ` · ${hidden} labels left out for room` : '');
    }
    const redraw = dash.painter(draw);

    const WALL = [55, 71, 79, 230], FREE = [200, 230, 201, 255], BLOCKED = [141, 110, 99, 255];
    function setFloor(f) {
      floor = f && f.walls ? f : null;
      layers.walls = floor ? layerImage(floor.walls, { 2: WALL }) : null;
      setOccupancy(f && f.occupancy);
    }
    function setOccupancy(g) {
      occupancy = g || null;
      layers.occupancy = occupancy ? layerImage(occupancy, { 1: FREE, 2: BLOCKED }) : null;
    }

    async function show(id) {
      try {
        const d = await dash.api('GET', '/api/memory/node?id=' + id);
        const n = d.node;
        details.className = '';
        details.replaceChildren(
          dash.el('div', {}, dash.el('b', {}, `#${n.id} ${n.kind} ${n.name || ''}`)),
          dash.el('div', {}, 'tags: ', ...(n.tags.length ? n.tags.map((t) => dash.el('span', { class: 'tag' }, t)) : ['none'])),
          dash.el('div', {}, 'triples:'),
          dash.el('ul', {}, ...d.triples.map((t) => dash.el('li', {},
            `${t.subject.text ?? '#' + t.subject.node} ${t.predicate} ${t.object.text ?? '#' + t.object.node + (t.object.name ? ' (' + t.object.name + ')' : '')}`))),
          dash.el('div', {}, `archives: ${d.archives.length}`),
          dash.el('ul', {}, ...d.archives.map((a) => dash.el('li', {}, `#${a.id} at t=${a.time.toFixed(1)}: ${a.tags.join(', ')}`))));
        details.dataset.node = String(n.id);
      } catch (e) {
        details.textContent = 'error: ' + e.message;
      }
    }
    canvas.addEventListener('click', (ev) => {
      const rect = canvas.getBoundingClientRect();
      const px = (ev.clientX - rect.left) * canvas.width / rect.width, py = (ev.clientY - rect.top) * canvas.height / rect.height;
      let best = null, bestD = 15;
      for (const r of nodes.values()) {
        if (!shown(r) || r.kind === 'attention') continue;
        const [x, y] = toScreen(r.position);
        const d = Math.hypot(x - px, y - py);
        if (d < bestD) { best = r; bestD = d; }
      }
      if (best) show(best.id);
    });

    dash.on('hello', (m) => {
      zSign = m.agent === 'voxel' ? 1 : -1;
      nodes.clear();
      for (const r of m.memory || []) nodes.set(r.id, r);
      setFloor(m.floor);
      redraw();
    });
    dash.on('occupancy', (m) => { setOccupancy(m); redraw(); });
    dash.on('memory', (m) => {
      // Redraw only when something drawn changed: most rows that change are not on the map.
      let changed = false;
      for (const r of m.nodes || []) {
        if (r.kind === 'chat' || r.kind === 'program') continue;
        const old = nodes.get(r.id);
        if ((old && shown(old)) || shown(r)) changed = changed || !old || drawn(old) !== drawn(r);
        nodes.set(r.id, r);
      }
      for (const id of m.removed || []) {
        const old = nodes.get(id);
        if (old && shown(old)) changed = true;
        nodes.delete(id);
      }
      if (changed) redraw();
    });
    return {
      nodes: () => [...nodes.values()],
      /** Where node `id` is drawn, in page coordinates (for clicking it in tests). */
      screenPoint(id) {
        const r = nodes.get(id);
        if (!r || !r.position) return null;
        draw();
        const [x, y] = toScreen(r.position);
        const rect = canvas.getBoundingClientRect();
        return [rect.left + x * rect.width / canvas.width, rect.top + y * rect.height / canvas.height];
      },
      show,
      /** The labels of the last drawing: {id, text, x, y, w, h} in canvas pixels. */
      labels: () => { draw(); return placed.map((p) => ({ ...p })); },
      /** The axes of the last drawing: grid step (m), scale bar (px), north arrow. */
      decor: () => { draw(); return { ...decor, scale }; },
      /** The floor layers: {walls, occupancy} grids, or nulls (voxel agents). */
      floor: () => ({ walls: floor && floor.walls, occupancy }),
      /** Where world point (x, z) is drawn, in canvas pixels. */
      canvasPoint: (x, z) => { draw(); return toScreen([x, 0, z]); },
    };
  },
};
