// The memory table shows nodes created after the page loaded: a chat that starts a task adds
// memory nodes, and they join the table (on screen, counted) without a new search; a search
// that is typed keeps only matching new nodes.
import { run, startServer, stopServer, openDashboard, screenshot, check } from './helper.mjs';

await run('memory_live', async ({ browser, setPage }) => {
  const server = await startServer(['--agent', 'voxel']);
  const page = await openDashboard(browser, server.url);
  setPage(page);
  page.setDefaultTimeout(90000);  // a click waits for the renderer's answer: slow on a loaded machine
  await page.waitForFunction(() => window.dashboard.panes.memory.rows().length > 0, null, { timeout: 30000 });
  const all = await page.evaluate(() => window.dashboard.api('GET', '/api/memory?limit=2000').then((r) => r.rows.map((n) => n.id)));
  const before = await page.evaluate(() => window.dashboard.panes.memory.rows());
  check(all.every((id) => before.includes(id) || id > Math.max(...before)), `the table lists the nodes at load (${before.length})`);

  await page.fill('#chat-input', 'dig a hole');
  await page.press('#chat-input', 'Enter');
  // The dig makes a task node (and more): a node id the page has not seen joins the table.
  await page.waitForFunction((old) => window.dashboard.panes.memory.rows().some((id) => !old.includes(id)), all, { timeout: 60000 });
  // One look at the table: its new rows, whether each is on screen, and the top row.
  const { fresh, onScreen, firstRow } = await page.evaluate((old) => {
    const ids = window.dashboard.panes.memory.rows().filter((id) => !old.includes(id));
    return { fresh: ids, onScreen: ids.every((id) => document.querySelector(`#memory-table tr[data-id="${id}"]`)),
      firstRow: Number(document.querySelector('#memory-table tbody tr').dataset.id) };
  }, all);
  check(fresh.length > 0, `nodes created after load are listed (${fresh.join(', ')})`);
  check(onScreen, 'their rows are in the table on screen');
  check(fresh.includes(firstRow), `the newest rows come first (top row #${firstRow})`);
  const serverIds = await page.evaluate(() => window.dashboard.api('GET', '/api/memory?limit=2000').then((r) => r.rows.map((n) => n.id)));
  check(fresh.every((id) => serverIds.includes(id)), 'each is a node the server\'s memory holds');

  // A search: only new nodes that match join; the count says how many are listed.
  await page.fill('#memory-search', 'player');
  await page.waitForFunction(() => {
    const rows = [...document.querySelectorAll('#memory-table tbody tr')];
    return rows.length > 0 && rows.every((tr) => tr.children[1].textContent === 'player');
  }, null, { timeout: 10000 });
  const listed = await page.evaluate(() => window.dashboard.panes.memory.rows());
  // The second dig's task node (the server's newest "dig" node) reaches the table, which leaves it out.
  const digs = () => page.evaluate(() => window.dashboard.api('GET', '/api/memory?limit=2000&kind=task&q=dig').then((r) => r.rows.map((n) => n.id)));
  const firstDigs = await digs();
  await page.fill('#chat-input', 'dig a hole');
  await page.press('#chat-input', 'Enter');
  await page.waitForFunction(async (n) => (await window.dashboard.api('GET', '/api/memory?limit=2000&kind=task&q=dig')).rows.length > n,
    firstDigs.length, { timeout: 60000, polling: 250 });
  const newDig = (await digs()).find((id) => !firstDigs.includes(id));
  await page.waitForFunction((id) => window.dashboard.panes.memory.processed(id), newDig, { timeout: 30000 });
  const after = await page.evaluate(() => window.dashboard.panes.memory.rows());
  check(after.every((id) => listed.includes(id)), `a search keeps non-matching new nodes out (${after.length} player rows)`);
  check(page.problems.length === 0, 'no errors in the page: ' + page.problems.join('; '));
  await screenshot(page, 'memory-live');
  await stopServer(server);
});
