// The memory map: reference objects from memory seen from above (x right, z down), the agent,
// people and where they look; click a node for its tags, triples and archives.
export default {
  id: 'map',
  title: 'Memory map',
  order: 30,
  mount(el, dash) {
    const canvas = dash.el('canvas', { id: 'map-canvas', width: 460, height: 340 });
    const details = dash.el('div', { id: 'map-details', class: 'muted' }, 'click a node for its details');
    el.append(canvas, details);
    const nodes = new Map();  // id -> row
    const ctx = canvas.getContext('2d');
    let scale = 12, centre = [0, 0];
    const shown = (r) => r.position && r.kind !== 'location' && r.kind !== 'task' && r.kind !== 'time';
    const toScreen = (p) => [canvas.width / 2 + (p[0] - centre[0]) * scale, canvas.height / 2 + (p[2] - centre[1]) * scale];
    // What of a row the map draws (not e.g. its update time).
    const drawn = (r) => JSON.stringify([r.kind, r.name, r.position, r.yaw, r.tags, r.data && r.data.attender]);
    const label = (r) => r.name || (r.tags || []).filter((t) => !t.startsWith('_')).slice(0, 2).join(' ') || r.kind;

    function draw() {
      const rows = [...nodes.values()].filter(shown);
      const self = rows.find((r) => r.kind === 'self');
      if (self) centre = [self.position[0], self.position[2]];
      const far = Math.max(8, ...rows.map((r) => Math.max(Math.abs(r.position[0] - centre[0]), Math.abs(r.position[2] - centre[1]))));
      scale = Math.min(30, (Math.min(canvas.width, canvas.height) / 2 - 20) / far);
      ctx.clearRect(0, 0, canvas.width, canvas.height);
      ctx.strokeStyle = '#e0e0e0';
      ctx.beginPath();  // the grid as one path: one stroke, not 41
      for (let i = -20; i <= 20; ++i) {
        const [x] = toScreen([centre[0] + i, 0, 0]); const [, y] = toScreen([0, 0, centre[1] + i]);
        ctx.moveTo(x, 0); ctx.lineTo(x, canvas.height); ctx.moveTo(0, y); ctx.lineTo(canvas.width, y);
      }
      ctx.stroke();
      // Where people look: a line from each person to its attention node's point.
      for (const a of rows.filter((r) => r.kind === 'attention')) {
        const who = nodes.get(a.data && a.data.attender);
        if (!who || !who.position) continue;
        const [x0, y0] = toScreen(who.position), [x1, y1] = toScreen(a.position);
        ctx.strokeStyle = '#ff9800'; ctx.setLineDash([4, 3]);
        ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1, y1); ctx.stroke(); ctx.setLineDash([]);
      }
      for (const r of rows) {
        if (r.kind === 'attention') continue;
        const [x, y] = toScreen(r.position);
        if (r.kind === 'self') {
          const yaw = r.yaw || 0;  // 0 faces +z (down on the map), counter-clockwise from above
          ctx.fillStyle = '#6a1b9a';
          ctx.beginPath();
          ctx.moveTo(x + Math.sin(yaw) * 10, y + Math.cos(yaw) * 10);
          ctx.lineTo(x + Math.sin(yaw + 2.5) * 7, y + Math.cos(yaw + 2.5) * 7);
          ctx.lineTo(x + Math.sin(yaw - 2.5) * 7, y + Math.cos(yaw - 2.5) * 7);
          ctx.fill();
        } else if (r.kind === 'player') {
          ctx.fillStyle = '#00897b'; ctx.beginPath(); ctx.arc(x, y, 6, 0, 2 * Math.PI); ctx.fill();
        } else {
          const tagged = (r.tags || []).some((t) => !t.startsWith('_'));
          ctx.fillStyle = tagged ? '#1e88e5' : '#90a4ae';
          ctx.fillRect(x - 5, y - 5, 10, 10);
        }
        ctx.fillStyle = '#333'; ctx.font = '11px sans-serif';
        ctx.fillText(r.kind === 'self' ? 'agent' : label(r), x + 8, y + 4);
      }
    }
    const redraw = dash.painter(draw);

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

    dash.on('hello', (m) => { nodes.clear(); for (const r of m.memory || []) nodes.set(r.id, r); redraw(); });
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
    };
  },
};
