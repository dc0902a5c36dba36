// Typing "build a red cube" in the chat: the agent's reply appears in the chat and new red
// blocks appear in the voxel view (its data and red pixels on its canvas).
import { run, startServer, stopServer, openDashboard, screenshot, check } from './helper.mjs';

const redPixels = (page) => page.evaluate(() => {
  const c = document.getElementById('voxel-canvas');
  const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  let n = 0;
  for (let i = 0; i < d.length; i += 4) if (d[i] > 150 && d[i + 1] < 90 && d[i + 2] < 90) ++n;
  return n;
});

await run('chat', async ({ browser, setPage }) => {
  const server = await startServer(['--agent', 'voxel']);
  const page = await openDashboard(browser, server.url);
  setPage(page);
  const isRed = (b) => /red/.test(b);
  const redBefore = await page.evaluate(() => window.dashboard.panes.voxels.count((b) => /red/.test(b)));
  check(redBefore > 0, `the world's red cube is in the voxel view (${redBefore} blocks)`);
  const pixelsBefore = await redPixels(page);
  await screenshot(page, 'chat-before');

  await page.fill('#chat-input', 'build a red cube');
  await page.press('#chat-input', 'Enter');
  await page.waitForFunction(() => {
    const lines = window.dashboard.panes.chat.lines();
    const mine = lines.findIndex((l) => l.text === 'build a red cube');
    return mine >= 0 && lines.slice(mine + 1).some((l) => l.speaker === 'agent');
  }, null, { timeout: 30000 });
  const reply = await page.evaluate(() => {
    const lines = window.dashboard.panes.chat.lines();
    return lines.slice(lines.findIndex((l) => l.text === 'build a red cube') + 1).find((l) => l.speaker === 'agent').text;
  });
  check(reply.length > 0, `the agent replied: "${reply}"`);
  check(await page.locator('#chat-log').innerText().then((t) => t.includes(reply)), 'the reply is shown in the chat log');

  await page.waitForFunction((before) => window.dashboard.panes.voxels.count((b) => /red/.test(b)) >= before + 8,
    redBefore, { timeout: 90000 });
  const redAfter = await page.evaluate(() => window.dashboard.panes.voxels.count((b) => /red/.test(b)));
  check(redAfter > redBefore, `new red blocks in the voxel view (${redBefore} -> ${redAfter})`);
  // The view redraws a few times a second, not per message: wait (bounded) for the drawing.
  await page.waitForFunction((before) => {
    const c = document.getElementById('voxel-canvas');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i] > 150 && d[i + 1] < 90 && d[i + 2] < 90) ++n;
    return n > before;
  }, pixelsBefore, { timeout: 10000 }).catch(() => {});
  const pixelsAfter = await redPixels(page);
  check(pixelsAfter > pixelsBefore, `more red pixels on the canvas (${pixelsBefore} -> ${pixelsAfter})`);
  check(isRed('red wool'), 'colour test sanity');
  const lf = await page.evaluate(() => window.dashboard.panes.logical_forms.forms().map((f) => f.chat));
  check(lf.includes('build a red cube'), 'the logical form of the chat is listed');
  const tasks = await page.evaluate(() => window.dashboard.panes.tasks.tasks().map((t) => t.name));
  check(tasks.length > 0, `the task queue shows the build (${tasks.join(', ')})`);
  check(page.problems.length === 0, 'no errors in the page: ' + page.problems.join('; '));
  await screenshot(page, 'chat-after');
  check(await stopServer(server) === 0, 'serve exits 0 on SIGTERM');
});
