// The robot's camera: RGB and depth side by side, detection boxes (objects and people, faces)
// and the pose on top; images are fetched when a `frame` message announces one.
export default {
  id: 'camera',
  title: 'Camera',
  order: 25,
  agents: ['locobot', 'habitat'],
  mount(el, dash) {
    const rgb = dash.el('img', { id: 'camera-rgb', width: 320, height: 240, alt: 'rgb' });
    const depth = dash.el('img', { id: 'camera-depth', width: 320, height: 240, alt: 'depth' });
    const overlay = dash.el('canvas', { width: 320, height: 240 });
    const pose = dash.el('div', { class: 'muted', id: 'camera-pose' }, 'waiting for a frame…');
    el.append(dash.el('div', { class: 'row' }, dash.el('div', { class: 'camera' }, rgb, overlay), depth), pose);
    const ctx = overlay.getContext('2d');
    let last = null;
    dash.on('frame', (m) => {
      last = m;
      rgb.src = dash.url('/api/frame.png?id=' + m.id);
      depth.src = dash.url('/api/depth.png?id=' + m.id);
      overlay.width = m.width; overlay.height = m.height;
      ctx.clearRect(0, 0, m.width, m.height);
      ctx.font = '11px sans-serif';
      for (const d of m.detections || []) {
        const [x0, y0, x1, y1] = d.box;
        ctx.strokeStyle = d.kind === 'person' ? '#00e676' : '#ffeb3b';
        ctx.lineWidth = 2;
        ctx.strokeRect(x0, y0, x1 - x0, y1 - y0);
        if (d.face) { ctx.strokeStyle = '#ff4081'; ctx.strokeRect(d.face[0], d.face[1], d.face[2] - d.face[0], d.face[3] - d.face[1]); }
        ctx.fillStyle = '#000a'; ctx.fillRect(x0, Math.max(0, y0 - 13), ctx.measureText(d.label).width + 6, 13);
        ctx.fillStyle = '#fff'; ctx.fillText(d.label, x0 + 3, Math.max(10, y0 - 3));
      }
      const p = m.pose;
      pose.textContent = `frame ${m.id}: x=${p.x.toFixed(2)} z=${p.z.toFixed(2)} yaw=${p.yaw.toFixed(2)} pan=${p.pan.toFixed(2)} tilt=${p.tilt.toFixed(2)}, ${m.detections.length} detections`;
    });
    return { last: () => last };
  },
};
