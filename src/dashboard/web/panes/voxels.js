// The voxel world in 3-D: an isometric drawing of the blocks above ground, updated block by block
// from `voxels` messages, with the agent and the players from memory.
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

export default {
  id: 'voxels',
  title: 'Voxel world (3-D)',
  order: 20,
  agents: ['voxel'],
  mount(el, dash) {
    const canvas = dash.el('canvas', { id: 'voxel-canvas', width: 640, height: 420 });
    const label = dash.el('span', { class: 'muted' });
    let rotation = 0;
    const rotate = (d) => { rotation = (rotation + d + 4) % 4; draw(); };
    el.append(canvas, dash.el('div', { class: 'row' },
      dash.el('button', { onclick: () => rotate(-1) }, '⟲'), dash.el('button', { onclick: () => rotate(1) }, '⟳'), label));
    const blocks = new Map();  // "x,y,z" -> {x, y, z, name}
    const people = new Map();  // node id -> {kind, position, name}
    let ground = 62;
    const key = (x, y, z) => `${x},${y},${z}`;
    const ctx = canvas.getContext('2d');

    const view = (x, z) => {  // rotate the world around the vertical axis for the drawing
      switch (rotation) {
        case 1: return [z, -x];
        case 2: return [-x, -z];
        case 3: return [-z, x];
        default: return [x, z];
      }
    };
    function draw() {
      const s = 12;  // half the width of a block's top face in pixels
      ctx.clearRect(0, 0, canvas.width, canvas.height);
      const items = [];
      for (const { x, y, z, name } of blocks.values()) {
        const [vx, vz] = view(x, z);
        items.push({ vx, vz, y, name });
      }
      let cx = 0, cz = 0, cy = ground;
      const self = [...people.values()].find((p) => p.kind === 'self');
      if (self) { [cx, cz] = view(self.position[0], self.position[2]); cy = self.position[1]; }
      // Far to near, bottom to top: the painter's algorithm for an isometric view.
      items.sort((a, b) => (a.vx + a.vz) - (b.vx + b.vz) || a.y - b.y);
      const ox = canvas.width / 2, oy = canvas.height / 2;
      const project = (vx, y, vz) => [ox + (vx - vz - (cx - cz)) * s, oy + (vx + vz - (cx + cz)) * s / 2 - (y - cy) * s];
      for (const b of items) {
        const [px, py] = project(b.vx, b.y, b.vz);
        const c = blockColour(b.name);
        ctx.fillStyle = shade(c, 1.0);  // top
        ctx.beginPath(); ctx.moveTo(px, py - s); ctx.lineTo(px + s, py - s / 2); ctx.lineTo(px, py); ctx.lineTo(px - s, py - s / 2); ctx.fill();
        ctx.fillStyle = shade(c, 0.8);  // left
        ctx.beginPath(); ctx.moveTo(px - s, py - s / 2); ctx.lineTo(px, py); ctx.lineTo(px, py + s); ctx.lineTo(px - s, py + s / 2); ctx.fill();
        ctx.fillStyle = shade(c, 0.62);  // right
        ctx.beginPath(); ctx.moveTo(px + s, py - s / 2); ctx.lineTo(px, py); ctx.lineTo(px, py + s); ctx.lineTo(px + s, py + s / 2); ctx.fill();
      }
      for (const p of people.values()) {
        const [vx, vz] = view(p.position[0], p.position[2]);
        const [px, py] = project(vx, p.position[1] + 1, vz);
        ctx.fillStyle = p.kind === 'self' ? '#6a1b9a' : '#00897b';
        ctx.beginPath(); ctx.arc(px, py - 8, 6, 0, 2 * Math.PI); ctx.fill();
        ctx.fillStyle = '#000'; ctx.font = '11px sans-serif'; ctx.fillText(p.kind === 'self' ? 'agent' : p.name, px + 8, py - 8);
      }
      label.textContent = `${blocks.size} blocks above ground`;
    }
    const redraw = dash.painter(draw);
    const put = (x, y, z, b) => {
      if (b === 'air' || y <= ground) blocks.delete(key(x, y, z)); else blocks.set(key(x, y, z), { x, y, z, name: b });
    };
    // True when a person or the agent moved: other memory changes do not show in this view.
    const trackPeople = (rows) => {
      let moved = false;
      for (const r of rows) {
        if ((r.kind !== 'self' && r.kind !== 'player') || !r.position) continue;
        const old = people.get(r.id);
        if (!old || old.name !== r.name || old.position.some((v, i) => v !== r.position[i])) moved = true;
        people.set(r.id, r);
      }
      return moved;
    };

    dash.on('hello', (m) => {
      blocks.clear();
      people.clear();
      if (m.voxels) {
        ground = m.voxels.ground;
        for (const [x, y, z, b] of m.voxels.blocks) put(x, y, z, b);
      }
      trackPeople(m.memory || []);
      redraw();
    });
    dash.on('voxels', (m) => {
      for (const [x, y, z, b] of m.blocks) put(x, y, z, b);
      redraw();
    });
    dash.on('memory', (m) => {
      let moved = trackPeople(m.nodes || []);
      for (const id of m.removed || []) moved = people.delete(id) || moved;
      if (moved) redraw();
    });
    return {
      blocks: () => [...blocks.values()].map((b) => [b.x, b.y, b.z, b.name]),
      count: (pred) => [...blocks.values()].filter((b) => pred(b.name)).length,
      canvas,
    };
  },
};
