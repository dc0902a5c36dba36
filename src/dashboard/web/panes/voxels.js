// The voxel world in 3-D: an orthographic drawing (drag to orbit, wheel to zoom) of the ground,
// with the holes dug into it, and the blocks above it, updated cell by cell from `voxels`
// messages, with the agent, the players and the mobs memory knows.
const COLOURS = [
  ['red', '#d32f2f'], ['orange', '#f57c00'], ['yellow', '#fbc02d'], ['gold', '#ffca28'], ['lime', '#9ccc65'],
  ['green', '#388e3c'], ['cyan', '#00acc1'], ['light blue', '#4fc3f7'], ['blue', '#1e88e5'], ['purple', '#8e24aa'],
  ['magenta', '#d81b60'], ['pink', '#f48fb1'], ['white', '#f5f5f5'], ['black', '#212121'], ['brown', '#795548'],
  ['grey', '#9e9e9e'], ['gray', '#9e9e9e'], ['stone', '#8d8d8d'], ['dirt', '#8d6e63'], ['grass', '#7cb342'],
  ['sand', '#e6d59a'], ['wood', '#a1887f'], ['plank', '#bcaaa4'], ['log', '#6d4c41'], ['glass', '#b3e5fc'],
  ['water', '#64b5f6'], ['iron', '#cfd8dc'], ['diamond', '#80deea'], ['brick', '#b0503c'],
];

export function blockColour(name) {
  for (const [k, c] of COLOURS) if (name.includes(k)) return c;
  return '#b0bec5';
}

function shade(hex, f) {
  const n = parseInt(hex.slice(1), 16);
  const ch = (s) => Math.max(0, Math.min(255, Math.round(((n >> s) & 255) * f)));
  return `rgb(${ch(16)},${ch(8)},${ch(0)})`;
}

// Dirt at the floor of a hole 1, 2, ... cells deep.
const DIRT = ['#7b5e52', '#6a5047', '#5a433b', '#4a3731', '#3b2b26'];

export default {
  id: 'voxels',
  title: 'Voxel world (3-D)',
  order: 20,
  agents: ['voxel'],
  mount(el, dash) {
    const canvas = dash.el('canvas', { id: 'voxel-canvas', width: 640, height: 420, title: 'drag to orbit, wheel to zoom' });
    const label = dash.el('span', { class: 'muted' });
    // The camera: azimuth and elevation (radians) of an orthographic view, zoom in pixels per block.
    const cam = { azimuth: Math.PI / 4, elevation: Math.PI / 6, zoom: 17 };
    const turn = (d) => { cam.azimuth += d; redraw(); };
    el.append(canvas, dash.el('div', { class: 'row' },
      dash.el('button', { onclick: () => turn(-Math.PI / 2), title: 'turn the view' }, '⟲'),
      dash.el('button', { onclick: () => turn(Math.PI / 2), title: 'turn the view' }, '⟳'),
      dash.el('span', { class: 'muted' }, 'drag to orbit, wheel to zoom ·'), label));
    const blocks = new Map();  // "x,y,z" -> {x, y, z, name}
    const holes = new Set();   // "x,y,z" of air at or below the ground's top (dug out)
    const beings = new Map();  // node id -> memory row of the agent, a player or a mob
    let ground = 62, lowest = 54, bmin = null, bmax = null;
    const key = (x, y, z) => `${x},${y},${z}`;
    const ctx = canvas.getContext('2d');
    let centre = [0, 63, 0];
    let frame = null;  // the last drawing's projection (tests and picking)

    function projection() {
      const s = cam.zoom, ca = Math.cos(cam.azimuth), sa = Math.sin(cam.azimuth);
      const se = Math.sin(cam.elevation), ce = Math.cos(cam.elevation);
      const ox = canvas.width / 2, oy = canvas.height / 2;
      const [cx, cy, cz] = centre;
      return {
        // World point -> canvas pixels.
        at(x, y, z) {
          const dx = x - cx, dy = y - cy, dz = z - cz;
          const rx = dx * ca - dz * sa, rz = dx * sa + dz * ca;
          return [ox + rx * s, oy + (rz * se - dy * ce) * s];
        },
        // Larger is nearer the viewer: the painter's order draws small first.
        depth(x, y, z) { const dx = x - cx, dz = z - cz; return (dx * sa + dz * ca) * ce + (y - cy) * se; },
        // Which vertical faces look towards the viewer.
        faces: { px: sa > 1e-9, nx: sa < -1e-9, pz: ca > 1e-9, nz: ca < -1e-9 },
      };
    }

    // The ground changes rarely, the mobs every step: the ground is drawn into `scene` only when
    // the camera, the centre or a cell changed, and each frame copies it, then draws the blocks
    // and the figures together in depth order, so that a block hides a figure behind it. (Nothing
    // stands in the ground: blocks and figures are above its top, which never hides them.)
    const scene = document.createElement('canvas');
    scene.width = canvas.width; scene.height = canvas.height;
    const sctx = scene.getContext('2d');
    let cells = 0, sceneKey = '', dug = 0;  // cells: a version, bumped by every cell change
    let solids = [];  // the blocks of the last scene as {d, draw(g)}, painter's order
    const poly = (g, P, pts, fill) => {
      g.fillStyle = fill;
      g.beginPath();
      pts.forEach(([x, y, z], i) => { const [u, v] = P.at(x, y, z); if (i) g.lineTo(u, v); else g.moveTo(u, v); });
      g.closePath();
      g.fill();
    };
    // One cell's visible faces: the top always; a side only towards the viewer, from the height
    // `side(dx, dz)` gives up to the cell's top (null: covered by its neighbour).
    function cell(g, P, x, y, z, c, side = () => y, sideColour = c) {
      const t = y + 1;
      const face = (dx, dz, pts, f) => {
        const y0 = side(dx, dz);
        if (y0 === null || y0 >= t) return;
        poly(g, P, pts(y0), shade(sideColour, f));
      };
      if (P.faces.px) face(1, 0, (y0) => [[x + 1, y0, z], [x + 1, t, z], [x + 1, t, z + 1], [x + 1, y0, z + 1]], 0.8);
      if (P.faces.nx) face(-1, 0, (y0) => [[x, y0, z], [x, t, z], [x, t, z + 1], [x, y0, z + 1]], 0.8);
      if (P.faces.pz) face(0, 1, (y0) => [[x, y0, z + 1], [x, t, z + 1], [x + 1, t, z + 1], [x + 1, y0, z + 1]], 0.62);
      if (P.faces.nz) face(0, -1, (y0) => [[x, y0, z], [x, t, z], [x + 1, t, z], [x + 1, y0, z]], 0.62);
      poly(g, P, [[x, t, z], [x + 1, t, z], [x + 1, t, z + 1], [x, t, z + 1]], shade(c, 1.0));
    }
    // The top solid cell of a ground column (below the dug-out cells).
    const columnTop = (x, z) => { let y = ground; while (y >= lowest && holes.has(key(x, y, z))) --y; return y; };

    function drawScene(P) {
      sctx.clearRect(0, 0, scene.width, scene.height);
      const items = [];
      // The ground: every column near the centre, its top face at its top solid cell and, where
      // a hole lies next to it, its side walls down to the hole's floor.
      const R = Math.ceil(Math.max(canvas.width, canvas.height) / cam.zoom / 1.4) + 2;
      const [gx, , gz] = centre.map(Math.floor);
      const x0 = Math.max(gx - R, bmin ? bmin[0] : -Infinity), x1 = Math.min(gx + R, bmax ? bmax[0] : Infinity);
      const z0 = Math.max(gz - R, bmin ? bmin[2] : -Infinity), z1 = Math.min(gz + R, bmax ? bmax[2] : Infinity);
      dug = 0;
      for (let x = x0; x <= x1; ++x) {
        for (let z = z0; z <= z1; ++z) {
          const top = columnTop(x, z);
          if (top < lowest) continue;
          const deep = ground - top;
          if (deep > 0) ++dug;
          items.push({ d: P.depth(x + 0.5, top + 0.5, z + 0.5), draw: () => {
            // A hole's floor is dirt, darker the deeper it is; the ground's top is grass. A column's
            // wall shows where the neighbour's top is lower (the side of a hole).
            const c = deep ? DIRT[Math.min(DIRT.length - 1, deep - 1)] : '#7cb342';
            cell(sctx, P, x, top, z, c, (dx, dz) => { const n = columnTop(x + dx, z + dz); return n < top ? n + 1 : null; }, DIRT[0]);
          } });
        }
      }
      items.sort((a, b) => a.d - b.d);
      for (const it of items) it.draw();
      solids = [...blocks.values()].map((b) => ({
        d: P.depth(b.x + 0.5, b.y + 0.5, b.z + 0.5),
        draw: (g) => cell(g, P, b.x, b.y, b.z, blockColour(b.name), (dx, dz) => (blocks.has(key(b.x + dx, b.y, b.z + dz)) ? null : b.y)),
      }));
    }

    function draw() {
      const self = [...beings.values()].find((p) => p.kind === 'self');
      if (self) centre = [self.position[0], self.position[1], self.position[2]];
      const P = projection();
      const now = [cam.azimuth, cam.elevation, cam.zoom, ...centre, cells].join(',');
      if (now !== sceneKey) { drawScene(P); sceneKey = now; }
      ctx.clearRect(0, 0, canvas.width, canvas.height);
      ctx.drawImage(scene, 0, 0);
      const figures = [];
      const items = [...solids];
      for (const p of beings.values()) {
        const [x, y, z] = p.position;
        items.push({ d: P.depth(x, y + 0.5, z), draw: () => {
          const [u, v] = P.at(x, y + 1, z);
          const [, vFeet] = P.at(x, y, z);
          const r = Math.max(4, cam.zoom * 0.35);
          if (p.kind === 'mob') {  // a body on legs
            ctx.fillStyle = '#f9a825';
            ctx.fillRect(u - r, v - r * 0.6, 2 * r, r * 1.2);
            ctx.fillStyle = '#5d4037';
            ctx.fillRect(u - r, v + r * 0.6, r * 0.4, Math.max(2, vFeet - v - r * 0.6)); ctx.fillRect(u + r * 0.6, v + r * 0.6, r * 0.4, Math.max(2, vFeet - v - r * 0.6));
          } else {
            ctx.fillStyle = p.kind === 'self' ? '#6a1b9a' : '#00897b';
            ctx.beginPath(); ctx.arc(u, v - r, r, 0, 2 * Math.PI); ctx.fill();
            ctx.fillRect(u - r * 0.5, v, r, Math.max(2, vFeet - v));
          }
          figures.push({ id: p.id, kind: p.kind, name: p.name, at: [u, v] });
          ctx.fillStyle = '#000'; ctx.font = '11px sans-serif';
          ctx.fillText(p.kind === 'self' ? 'agent' : p.name || p.kind, u + r + 3, v - r);
        } });
      }
      items.sort((a, b) => a.d - b.d);
      for (const it of items) it.draw(ctx);
      frame = { P, figures };
      label.textContent = `${blocks.size} blocks above ground` + (dug ? `, ${dug} dug-out cells` : '');
    }
    const redraw = dash.painter(draw);
    const put = (x, y, z, b) => {
      ++cells;
      const k = key(x, y, z);
      if (y <= ground) {
        blocks.delete(k);
        if (b === 'air') holes.add(k); else holes.delete(k);
      } else if (b === 'air') blocks.delete(k);
      else blocks.set(k, { x, y, z, name: b });
    };
    // True when the agent, a person or a mob moved: other memory changes do not show in this view.
    const track = (rows) => {
      let moved = false;
      for (const r of rows) {
        if ((r.kind !== 'self' && r.kind !== 'player' && r.kind !== 'mob') || !r.position) continue;
        const old = beings.get(r.id);
        if (!old || old.name !== r.name || old.position.some((v, i) => v !== r.position[i])) moved = true;
        beings.set(r.id, r);
      }
      return moved;
    };

    // Drag to orbit (left-right turns, up-down tilts), wheel to zoom.
    let drag = null;
    canvas.addEventListener('pointerdown', (e) => { drag = [e.clientX, e.clientY]; canvas.setPointerCapture(e.pointerId); });
    canvas.addEventListener('pointermove', (e) => {
      if (!drag) return;
      cam.azimuth += (e.clientX - drag[0]) * 0.01;
      cam.elevation = Math.min(1.45, Math.max(0.12, cam.elevation + (e.clientY - drag[1]) * 0.01));
      drag = [e.clientX, e.clientY];
      redraw();
    });
    const endDrag = () => { drag = null; };
    canvas.addEventListener('pointerup', endDrag);
    canvas.addEventListener('pointercancel', endDrag);
    canvas.addEventListener('wheel', (e) => {
      e.preventDefault();
      cam.zoom = Math.min(60, Math.max(4, cam.zoom * Math.exp(-e.deltaY * 0.0015)));
      redraw();
    }, { passive: false });

    dash.on('hello', (m) => {
      blocks.clear();
      holes.clear();
      beings.clear();
      if (m.voxels) {
        ground = m.voxels.ground;
        bmin = m.voxels.min; bmax = m.voxels.max;
        lowest = Math.max(bmin ? bmin[1] : ground - 8, ground - 8);
        for (const [x, y, z, b] of m.voxels.blocks) put(x, y, z, b);
        for (const [x, y, z] of m.voxels.holes || []) holes.add(key(x, y, z));
        ++cells;
      }
      track(m.memory || []);
      redraw();
    });
    dash.on('voxels', (m) => {
      for (const [x, y, z, b] of m.blocks) put(x, y, z, b);
      redraw();
    });
    dash.on('memory', (m) => {
      let moved = track(m.nodes || []);
      for (const id of m.removed || []) moved = beings.delete(id) || moved;
      if (moved) redraw();
    });
    return {
      blocks: () => [...blocks.values()].map((b) => [b.x, b.y, b.z, b.name]),
      count: (pred) => [...blocks.values()].filter((b) => pred(b.name)).length,
      /** Dug-out cells at or below the ground's top, as [x, y, z]. */
      holes: () => [...holes].map((k) => k.split(',').map(Number)),
      /** The agent, players and mobs as drawn last: {id, kind, name, at: [u, v] canvas px}. */
      figures: () => { draw(); return frame.figures.map((f) => ({ ...f })); },
      /** The camera: azimuth, elevation (radians), zoom (px per block). */
      view: () => ({ ...cam }),
      /** Where world point (x, y, z) is drawn now, in canvas pixels. */
      canvasPoint: (x, y, z) => { draw(); return frame.P.at(x, y, z); },
      canvas,
    };
  },
};
