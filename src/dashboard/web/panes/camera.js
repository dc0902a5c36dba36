// The robot's camera: RGB and depth side by side with what perception wrote into memory on top
// (detected-object boxes, human-pose skeletons (COCO-17), attention points such as a laser dot),
// each labelled with the memory kind that holds it, and the pose; images are fetched when a
// `frame` message announces one. The simulator's ground truth is never drawn.

// COCO-17 limbs: pairs of keypoint indices.
const LIMBS = [[0, 1], [0, 2], [1, 3], [2, 4], [5, 6], [5, 7], [7, 9], [6, 8], [8, 10], [5, 11], [6, 12],
  [11, 12], [11, 13], [13, 15], [12, 14], [14, 16]];

function drawKeypoints(ctx, kp) {
  const seen = (i) => kp[i] && kp[i][2] > 0.2;
  ctx.strokeStyle = '#00b0ff';
  ctx.lineWidth = 2;
  for (const [a, b] of LIMBS) {
    if (!seen(a) || !seen(b)) continue;
    ctx.beginPath(); ctx.moveTo(kp[a][0], kp[a][1]); ctx.lineTo(kp[b][0], kp[b][1]); ctx.stroke();
  }
  ctx.fillStyle = '#ff6d00';
  for (let i = 0; i < kp.length; ++i) if (seen(i)) { ctx.beginPath(); ctx.arc(kp[i][0], kp[i][1], 2.5, 0, 2 * Math.PI); ctx.fill(); }
}
export default {
  id: 'camera',
  title: 'Camera',
  order: 25,
  agents: ['locobot', 'habitat'],
  mount(el, dash) {
    // The two images share the pane's width (scaled down, never cut off) and wrap onto two
    // lines when the pane is narrow; the overlay canvas scales with the RGB image under it.
    const rgb = dash.el('img', { id: 'camera-rgb', alt: 'rgb' });
    const depth = dash.el('img', { id: 'camera-depth', alt: 'depth' });
    const overlay = dash.el('canvas', { width: 320, height: 240 });
    const pose = dash.el('div', { class: 'muted', id: 'camera-pose' }, 'waiting for a frame…');
    // The depth scale: the server's colour bar (made with the images' colour map) and its metres.
    const bar = dash.el('img', { id: 'camera-depth-bar', alt: 'depth scale', src: dash.url('/api/depth_scale.png') });
    const ticks = dash.el('div', { class: 'depth-ticks', id: 'camera-depth-ticks' });
    const setScale = (s) => {
      const n = 4, unit = s.unit || 'm';
      ticks.replaceChildren(...Array.from({ length: n + 1 }, (_, i) =>
        dash.el('span', {}, `${+(s.min + (s.max - s.min) * i / n).toFixed(1)} ${unit}`)));
    };
    setScale({ min: 0, max: 8, unit: 'm' });
    el.append(dash.el('div', { class: 'camera-row' },
      dash.el('div', { class: 'camera' }, rgb, overlay),
      dash.el('div', { class: 'camera-depth' }, depth, bar, ticks)), pose);
    const ctx = overlay.getContext('2d');
    let last = null;
    dash.on('frame', (m) => {
      last = m;
      if (m.depth_scale) setScale(m.depth_scale);
      rgb.src = dash.url('/api/frame.png?id=' + m.id);
      depth.src = dash.url('/api/depth.png?id=' + m.id);
      overlay.width = m.width; overlay.height = m.height;
      ctx.clearRect(0, 0, m.width, m.height);
      ctx.font = '11px sans-serif';
      const label = (text, x, y) => {
        ctx.fillStyle = '#000a'; ctx.fillRect(x, Math.max(0, y - 13), ctx.measureText(text).width + 6, 13);
        ctx.fillStyle = '#fff'; ctx.fillText(text, x + 3, Math.max(10, y - 3));
      };
      for (const d of m.detections || []) {
        if (d.kind === 'attention') {  // a point: a look, a point or a laser dot
          const [u, v] = d.point;
          ctx.strokeStyle = d.how === 'laser' ? '#ff1744' : '#e040fb'; ctx.lineWidth = 2;
          ctx.beginPath(); ctx.arc(u, v, 5, 0, 2 * Math.PI); ctx.stroke();
          label(d.label, u + 6, v);
          continue;
        }
        const [x0, y0, x1, y1] = d.box;
        if (d.kind === 'human_pose') drawKeypoints(ctx, d.keypoints || []);  // a pose module's: no box
        else { ctx.strokeStyle = '#ffeb3b'; ctx.lineWidth = 2; ctx.strokeRect(x0, y0, x1 - x0, y1 - y0); }
        label(d.label, x0, y0);
      }
      const p = m.pose;
      pose.textContent = `frame ${m.id}: x=${p.x.toFixed(2)} z=${p.z.toFixed(2)} yaw=${p.yaw.toFixed(2)} pan=${p.pan.toFixed(2)} tilt=${p.tilt.toFixed(2)}, ${m.detections.length} detections`;
    });
    return { last: () => last };
  },
};
