// Panes adapt to what the agent can do (its action handlers and its body, from /api/info): a
// robot gets no voxel hints or blocks (no "build a red cube" placeholder, no + BUILD / + DIG /
// + DESTROY in Programs, no voxel view) and its R / F keys say they tilt the camera; a voxel agent
// gets no robot-only controls (no camera pane, no tilt buttons) and keeps its build blocks.
import { run, startServer, stopServer, openDashboard, screenshot, check } from './helper.mjs';

await run('capabilities', async ({ browser, setPage }) => {
  // --- a robot ---
  let server = await startServer(['--agent', 'locobot']);
  let page = await openDashboard(browser, server.url);
  setPage(page);
  page.setDefaultTimeout(90000);  // a click waits for the renderer's answer: slow on a loaded machine
  const caps = await page.evaluate(() => window.dashboard.capabilities);
  check(caps.body === 'robot' && !caps.actions.includes('build') && caps.actions.includes('get'),
    `the robot's capabilities come from its handlers (${caps.actions.join(', ')})`);
  const hint = await page.getAttribute('#chat-input', 'placeholder');
  check(!/build|dig|cube/.test(hint), `the chat hint is a robot command ("${hint}")`);
  for (const b of ['BUILD', 'DIG', 'DESTROY']) check(await page.locator(`[data-test="block-${b}"]`).count() === 0, `Programs has no + ${b}`);
  check(await page.locator('[data-test="block-MOVE"]').count() === 1 && await page.locator('[data-test="block-GET"]').count() === 1,
    'Programs keeps + MOVE and + GET');
  check(await page.locator('#pane-voxels').count() === 0, 'no voxel view');
  check(await page.locator('[data-command="up"]').innerText() === 'tilt up', 'R / up tilts the camera, and says so');
  check(page.problems.length === 0, 'no errors in the page: ' + page.problems.join('; '));
  await screenshot(page, 'capabilities-robot');
  await page.close();
  await stopServer(server);

  // --- a voxel agent ---
  server = await startServer(['--agent', 'voxel']);
  page = await openDashboard(browser, server.url);
  setPage(page);
  page.setDefaultTimeout(90000);  // a click waits for the renderer's answer: slow on a loaded machine
  const vcaps = await page.evaluate(() => window.dashboard.capabilities);
  check(vcaps.body === 'voxel' && vcaps.actions.includes('build') && vcaps.actions.includes('dig'), `the voxel agent builds and digs (${vcaps.actions.join(', ')})`);
  check(await page.getAttribute('#chat-input', 'placeholder') === 'build a red cube', 'its chat hint is a build');
  for (const b of ['BUILD', 'DIG', 'DESTROY', 'MOVE']) check(await page.locator(`[data-test="block-${b}"]`).count() === 1, `Programs has + ${b}`);
  check(await page.locator('#pane-camera').count() === 0, 'no camera pane');
  check(!/tilt/.test(await page.locator('#pane-teleop').innerText()), 'no tilt controls in teleop');
  check(page.problems.length === 0, 'no errors in the page: ' + page.problems.join('; '));
  await stopServer(server);
});
