// The robot's camera: RGB and depth side by side, detection boxes (objects and people, faces),
// people's keypoints (COCO-17, as a skeleton) and the pose on top; images are fetched when a
// `frame` message announces one.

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
        if (d.kind === 'pose') { drawKeypoints(ctx, d.keypoints || []); continue; }  // a pose module's: no box
        const [x0, y0, x1, y1] = d.box;
        ctx.strokeStyle = d.kind === 'person' ? '#00e676' : '#ffeb3b';
        ctx.lineWidth = 2;
        ctx.strokeRect(x0, y0, x1 - x0, y1 - y0);
        if (d.keypoints) drawKeypoints(ctx, d.keypoints);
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
