// The locobot agent's dashboard: the camera pane shows frames with what perception wrote into
// memory (never the simulator's people: no face or skeleton without a module) and the pose,
// teleop moves the base, and stop / resume reach the task queue (with the agent's clock held,
// so the move is still running when Stop is clicked).
import { run, startServer, stopServer, openDashboard, screenshot, check } from './helper.mjs';

await run('robot_panes', async ({ browser, setPage }) => {
  const server = await startServer(['--agent', 'locobot']);
  const page = await openDashboard(browser, server.url);
  setPage(page);
  page.setDefaultTimeout(90000);  // a click waits for the renderer's answer: slow on a loaded machine
  check(await page.locator('#pane-camera').count() === 1, 'the camera pane is shown for the robot');
  check(await page.locator('#pane-voxels').count() === 0, 'the voxel view is not');
  await page.waitForFunction(() => {
    const f = window.dashboard.panes.camera.last();
    const img = document.getElementById('camera-rgb');
    return f && img.complete && img.naturalWidth === f.width;
  }, null, { timeout: 30000 });
  const frame = await page.evaluate(() => window.dashboard.panes.camera.last());
  check(frame.detections.length > 0, `memory's percepts are overlaid (${frame.detections.map((d) => d.label).join(', ')})`);
  check(frame.detections.every((d) => ['detected_object', 'human_pose', 'attention'].includes(d.kind) && d.label.startsWith(d.kind)),
    'every overlay names the memory kind that holds it');
  // The world has a person in view but no pose or face module runs: nothing may be drawn for them.
  check(frame.detections.every((d) => !('face' in d) && (d.kind === 'human_pose' || !('keypoints' in d))),
    'no face and no keypoints without a module that wrote them');
  check(!frame.detections.some((d) => d.kind === 'human_pose'), 'no pose module, so no skeleton');
  // A detected object's box is drawn: the overlay has the box colour on its left edge.
  const obj = frame.detections.find((d) => d.kind === 'detected_object');
  check(obj, 'a detected object is in view');
  const [bx0, by0, , by1] = obj.box;
  const edge = await page.evaluate(([x, y]) => {
    const c = document.querySelector('#pane-camera canvas');
    return Array.from(c.getContext('2d').getImageData(Math.round(x), Math.round(y), 1, 1).data);
  }, [bx0, (by0 + by1) / 2]);
  check(edge[3] > 0 && edge[0] > 200 && edge[1] > 200 && edge[2] < 100, `the object's box is drawn (rgba ${edge.join(',')})`);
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
  // Stop must find the move running however slow the page is: the agent's clock is paused and
  // stepped one step per poll until the move runs, so it cannot finish before Stop is clicked.
  const clock = await page.evaluate(() => window.dashboard.request({ type: 'clock', paused: true }));
  check(clock.paused === true, `the agent's clock is paused at step ${clock.step}`);
  await page.fill('#chat-input', 'go back 3 meters');
  await page.press('#chat-input', 'Enter');
  await page.waitForFunction(async () => {
    if (window.dashboard.panes.tasks.tasks().some((t) => t.status === 'running')) return true;
    await window.dashboard.request({ type: 'clock', steps: 1 });
    return false;
  }, null, { timeout: 60000, polling: 100 });
  const held = await page.evaluate(() => window.dashboard.request({ type: 'clock' }));
  await page.click('#task-stop');
  await page.evaluate(() => window.dashboard.request({ type: 'clock', paused: false }));
  await page.waitForFunction(() => window.dashboard.panes.tasks.tasks().some((t) => t.status === 'paused'), null, { timeout: 90000 });
  check(true, `Stop pauses the running task (clicked at step ${held.step}, the clock held)`);
  await page.click('#task-resume');
  await page.waitForFunction(() => !window.dashboard.panes.tasks.tasks().some((t) => t.status === 'paused'), null, { timeout: 90000 });
  check(true, 'Resume continues it');
  check(await page.evaluate(() => window.dashboard.panes.timeline.count()) > 0, 'the timeline lists events');
  check(page.problems.length === 0, 'no errors in the page: ' + page.problems.join('; '));
  await screenshot(page, 'robot-panes');
  await stopServer(server);
});
