// "that is a chair" while looking at an object: the memory map shows the object tagged chair,
// and clicking it shows its tags, triples and archives.
import { fileURLToPath } from 'node:url';
import { run, startServer, stopServer, openDashboard, screenshot, check } from './helper.mjs';

const world = fileURLToPath(new URL('./data/chair_world.json', import.meta.url));

await run('memory_map', async ({ browser, setPage }) => {
  const server = await startServer(['--agent', 'voxel', '--scenario', world]);
  const page = await openDashboard(browser, server.url);
  setPage(page);
  const chairs = () => page.evaluate(() => window.dashboard.panes.map.nodes().filter((n) => (n.tags || []).includes('chair')).map((n) => n.id));
  check((await chairs()).length === 0, 'nothing is tagged chair at first');
  await page.fill('#chat-input', 'that is a chair');
  await page.press('#chat-input', 'Enter');
  await page.waitForFunction(() => window.dashboard.panes.map.nodes().some((n) => (n.tags || []).includes('chair') && n.position),
    null, { timeout: 30000 });
  const [id] = await chairs();
  const node = await page.evaluate((i) => window.dashboard.panes.map.nodes().find((n) => n.id === i), id);
  check(node.position[0] > 2 && node.position[0] < 5, `the chair is the object looked at (x=${node.position[0]})`);
  const [x, y] = await page.evaluate((i) => window.dashboard.panes.map.screenPoint(i), id);
  await page.mouse.click(x, y);
  await page.waitForFunction((i) => document.getElementById('map-details').dataset.node === String(i), id, { timeout: 10000 });
  const details = await page.locator('#map-details').innerText();
  check(details.includes('chair'), 'the clicked node shows the chair tag');
  check(/has_tag chair/.test(details), 'its triples list (has_tag chair)');
  check(/archives: \d+/.test(details), 'its archives are listed');
  await page.fill('#memory-search', 'chair');
  await page.waitForFunction((i) => window.dashboard.panes.memory.rows().includes(i), id, { timeout: 10000 });
  const listed = await page.evaluate(() => window.dashboard.panes.memory.rows().length);
  const all = await page.evaluate(() => window.dashboard.api('GET', '/api/memory?limit=2000').then((r) => r.total));
  check(listed < all, `the memory table search finds the chair (${listed} of ${all} nodes listed)`);
  check(page.problems.length === 0, 'no errors in the page: ' + page.problems.join('; '));
  await screenshot(page, 'memory-map-chair');
  await stopServer(server);
});
