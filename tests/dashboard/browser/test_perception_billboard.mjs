// A real detection in the robot camera pane: the locobot agent in "perception": "models" mode
// looks at a photo billboard of darknet's dog; CenterNet's dog, lifted to 3-D and written to
// memory, comes back as the pane's box, and that box lies on the dog's part of the photo.
import { fileURLToPath } from 'node:url';
import path from 'node:path';
import { run, startServer, stopServer, openDashboard, screenshot, check } from './helper.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const scenario = path.resolve(here, '../../scenarios/perception/perception_what_do_you_see_dog-chat.json');

// Where the photo's dog is in the pane's 320 x 240 frame (hfov 1.2 rad, camera 0.6 m up looking
// along +z): the dog's hand-drawn box in the 768 x 576 photo, through the billboard's corners
// (2 x 1.5 m, bottom centre at (0, 0, 2), facing the robot; photo x runs towards world -x).
function dogBox(width, height) {
  const fx = (width / 2) / Math.tan(0.6);
  const pixel = (px, py) => {
    const x = 1.0 - 2.0 * px / 768, y = 1.5 * (1 - py / 576), z = 2.0;
    return [fx * -x / z + width / 2, fx * (0.6 - y) / z + height / 2];
  };
  const [u0, v0] = pixel(130, 220), [u1, v1] = pixel(312, 540);
  return [Math.min(u0, u1), Math.min(v0, v1), Math.max(u0, u1), Math.max(v0, v1)];
}

function iou(a, b) {
  const ix = Math.max(0, Math.min(a[2], b[2]) - Math.max(a[0], b[0]));
  const iy = Math.max(0, Math.min(a[3], b[3]) - Math.max(a[1], b[1]));
  const inter = ix * iy, area = (r) => (r[2] - r[0]) * (r[3] - r[1]);
  return inter / (area(a) + area(b) - inter);
}

await run('perception_billboard', async ({ browser, setPage }) => {
  if (!process.env.DROIDLET_PHOTO_DIR) throw new Error('DROIDLET_PHOTO_DIR is not set (./droidlet test sets it to the photo folder)');
  const server = await startServer(['--agent', 'locobot', '--scenario', scenario], { timeoutMs: 120000 });
  const page = await openDashboard(browser, server.url);
  setPage(page);
  // The detector runs on the agent's own frames; its result reaches memory, then the pane.
  await page.waitForFunction(() => {
    const f = window.dashboard.panes.camera.last();
    const img = document.getElementById('camera-rgb');
    return f && img.complete && img.naturalWidth === f.width && f.detections.some((d) => d.label === 'detected_object: dog');
  }, null, { timeout: 180000 });
  const frame = await page.evaluate(() => window.dashboard.panes.camera.last());
  const dog = frame.detections.find((d) => d.label === 'detected_object: dog');
  const truth = dogBox(frame.width, frame.height);
  const overlap = iou(dog.box, truth);
  check(overlap >= 0.5, `the dog's box ${dog.box.map((v) => v.toFixed(0)).join(',')} lies on the photo's dog ` +
    `${truth.map((v) => v.toFixed(0)).join(',')} (IoU ${overlap.toFixed(2)})`);
  check(frame.detections.every((d) => ['detected_object', 'human_pose', 'attention'].includes(d.kind)),
    'every overlay is a memory kind a perception module wrote');
  // The box is drawn: the overlay canvas has the box colour on the box's left edge.
  const [bx0, by0, , by1] = dog.box;
  const edge = await page.evaluate(([x, y]) => {
    const c = document.querySelector('#pane-camera canvas');
    const sx = c.width / window.dashboard.panes.camera.last().width;
    return Array.from(c.getContext('2d').getImageData(Math.round(x * sx), Math.round(y * sx), 1, 1).data);
  }, [bx0, (by0 + by1) / 2]);
  check(edge[3] > 0 && edge[0] > 200 && edge[1] > 200 && edge[2] < 100, `the dog's box is drawn (rgba ${edge.join(',')})`);
  check(page.problems.length === 0, 'no errors in the page: ' + page.problems.join('; '));
  await screenshot(page, 'perception-billboard-dog');
  await stopServer(server);
});
