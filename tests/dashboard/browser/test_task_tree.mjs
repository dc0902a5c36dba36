// Tasks pane and timeline: "bring me the cup" runs a get task with children (move, get, move,
// drop); they are folded under their parent (▸ N) in the tasks pane and in the timeline until
// opened, and both filter by kind.
import { run, startServer, stopServer, openDashboard, screenshot, check } from './helper.mjs';

await run('task_tree', async ({ browser, setPage }) => {
  const server = await startServer(['--agent', 'locobot']);
  const page = await openDashboard(browser, server.url);
  setPage(page);
  page.setDefaultTimeout(90000);  // a click waits for the renderer's answer: slow on a loaded machine
  await page.fill('#chat-input', 'bring me the cup');
  await page.press('#chat-input', 'Enter');
  // The whole fetch: its parent and children, every one done.
  await page.waitForFunction(() => {
    const ts = window.dashboard.panes.tasks.tasks();
    const root = ts.find((t) => !t.parent);
    return root && ts.filter((t) => t.parent === root.id).length >= 2 && ts.every((t) => ['finished', 'failed', 'stopped'].includes(t.status));
  }, null, { timeout: 120000 });
  const tasks = await page.evaluate(() => window.dashboard.panes.tasks.tasks());
  const root = tasks.find((t) => !t.parent);
  const kids = tasks.filter((t) => t.parent === root.id);
  check(true, `the fetch ran as ${root.name} #${root.id} with ${kids.length} children (${kids.map((k) => k.name).join(', ')})`);

  // Tasks pane: folded at first, the parent's button says how many children it holds.
  await page.waitForFunction((n) => window.dashboard.panes.tasks.shown().length === 1, kids.length, { timeout: 10000 });
  const fold = page.locator(`#task-table button[data-fold="${root.id}"]`);
  check((await fold.innerText()).includes(String(kids.length)), `the parent row folds its ${kids.length} children (${await fold.innerText()})`);
  await fold.click();
  await page.waitForFunction((n) => window.dashboard.panes.tasks.shown().length === n + 1, kids.length, { timeout: 10000 });
  const open = await page.evaluate(() => window.dashboard.panes.tasks.shown());
  check(open[0].id === root.id && open.slice(1).every((r) => r.parent === root.id && r.depth === 1),
    'opened, the children are listed under their parent, indented');
  await page.locator(`#task-table button[data-fold="${root.id}"]`).click();
  await page.waitForFunction(() => window.dashboard.panes.tasks.shown().length === 1, null, { timeout: 10000 });
  check(true, 'and fold again');
  // Filter by kind: the moves only, wherever they sit.
  const moves = kids.filter((k) => k.name === 'move').length;
  await page.selectOption('#task-kind', 'move');
  await page.waitForFunction((n) => window.dashboard.panes.tasks.shown().length === n, moves, { timeout: 10000 });
  const names = await page.$$eval('#task-table tbody tr', (trs) => trs.map((tr) => tr.children[1].textContent));
  check(names.every((t) => t.includes('move')), `the kind filter lists the ${moves} moves (${names.join(' | ')})`);
  await page.selectOption('#task-kind', '');

  // Timeline: the children's events are folded under the parent's latest line.
  const lines = await page.evaluate(() => window.dashboard.panes.timeline.lines());
  const kidIds = kids.map((k) => k.id);
  check(!lines.some((l) => kidIds.includes(l.task)), 'no child task event is on the timeline while folded');
  const tfold = page.locator(`#timeline button[data-fold="${root.id}"]`);
  check(await tfold.count() === 1, `the parent's line holds them (${await tfold.innerText()})`);
  await tfold.click();
  await page.waitForFunction((ids) => window.dashboard.panes.timeline.lines().some((l) => ids.includes(l.task)), kidIds, { timeout: 10000 });
  check(true, 'opened, the children\'s events are listed');
  await page.selectOption('#timeline-kind', 'chat_in');
  await page.waitForFunction(() => {
    const ls = window.dashboard.panes.timeline.lines();
    return ls.length > 0 && ls.every((l) => l.kind === 'chat_in');
  }, null, { timeout: 10000 });
  check(true, 'the timeline filters by kind (chat_in only)');
  check(page.problems.length === 0, 'no errors in the page: ' + page.problems.join('; '));
  await screenshot(page, 'task-tree');
  await stopServer(server);
});
