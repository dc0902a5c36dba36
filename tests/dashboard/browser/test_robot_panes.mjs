// The locobot agent's dashboard: the camera pane shows frames with detection boxes and the
// pose, teleop moves the base, and stop / resume reach the task queue.
import { run, startServer, stopServer, openDashboard, screenshot, check } from './helper.mjs';

await run('robot_panes', async ({ browser, setPage }) => {
  const server = await startServer(['--agent', 'locobot']);
  const page = await openDashboard(browser, server.url);
  setPage(page);
  check(await page.locator('#pane-camera').count() === 1, 'the camera pane is shown for the robot');
  check(await page.locator('#pane-voxels').count() === 0, 'the voxel view is not');
  await page.waitForFunction(() => {
    const f = window.dashboard.panes.camera.last();
    const img = document.getElementById('camera-rgb');
    return f && img.complete && img.naturalWidth === f.width;
  }, null, { timeout: 30000 });
  const frame = await page.evaluate(() => window.dashboard.panes.camera.last());
  check(frame.detections.length > 0, `detections are overlaid (${frame.detections.map((d) => d.label).join(', ')})`);
  const person = frame.detections.find((d) => d.kind === 'person');
  check(person && person.keypoints.length === 17, 'the person in view carries 17 keypoints');
  const [bx0, by0, bx1, by1] = person.box;
  const inside = person.keypoints.filter(([x, y, s]) => s > 0 && x >= bx0 - 2 && x <= bx1 + 2 && y >= by0 - 2 && y <= by1 + 2);
  check(inside.length >= 15, `the keypoints lie in the person's box (${inside.length} of 17)`);
  check(person.keypoints[0][1] < person.keypoints[15][1], 'the nose is above the ankles');
  // The skeleton is drawn: the overlay has its keypoint colour where the nose is.
  const [nx, ny] = person.keypoints[0];
  const dot = await page.evaluate(([x, y]) => {
    const c = document.querySelector('#pane-camera canvas');
    return Array.from(c.getContext('2d').getImageData(Math.round(x), Math.round(y), 1, 1).data);
  }, [nx, ny]);
  check(dot[3] > 0 && dot[0] > 200 && dot[2] < 100, `a keypoint dot is drawn at the nose (rgba ${dot.join(',')})`);
  const x0 = frame.pose.x, yaw0 = frame.pose.yaw;
  await page.click('[data-command="turn_left"]');
  await page.waitForFunction((y) => { const f = window.dashboard.panes.camera.last(); return f && Math.abs(f.pose.yaw - y) > 0.1; },
    yaw0, { timeout: 30000 });
  check(true, 'teleop turned the base (the pose in the frames changed)');
  await page.focus('body');
  await page.keyboard.press('w');
  await page.waitForFunction((x) => { const f = window.dashboard.panes.camera.last(); return f && Math.abs(f.pose.x - x) > 0.05; },
    x0, { timeout: 30000 });
  check(true, 'the W key drove the base forward');
  await page.fill('#chat-input', 'go back 3 meters');
  await page.press('#chat-input', 'Enter');
  await page.waitForFunction(() => window.dashboard.panes.tasks.tasks().some((t) => t.status === 'running'), null, { timeout: 30000 });
  await page.click('#task-stop');
  await page.waitForFunction(() => window.dashboard.panes.tasks.tasks().some((t) => t.status === 'paused'), null, { timeout: 30000 });
  check(true, 'Stop pauses the running task');
  await page.click('#task-resume');
  await page.waitForFunction(() => !window.dashboard.panes.tasks.tasks().some((t) => t.status === 'paused'), null, { timeout: 30000 });
  check(true, 'Resume continues it');
  check(await page.evaluate(() => window.dashboard.panes.timeline.count()) > 0, 'the timeline lists events');
  check(page.problems.length === 0, 'no errors in the page: ' + page.problems.join('; '));
  await screenshot(page, 'robot-panes');
  await stopServer(server);
});
