// The logical-form tree editor: the LF of the chat "build a red cube" is edited in the tree
// (a location with a direction added through the keys the DSL allows there), validated by the
// server, saved, and the pair is in the JSONL export and the ground-truth table.
import { run, startServer, stopServer, openDashboard, screenshot, check } from './helper.mjs';

await run('annot_lf', async ({ browser, setPage }) => {
  const server = await startServer(['--agent', 'voxel']);
  const page = await openDashboard(browser, server.url);
  setPage(page);
  const utterance = 'build a red cube';
  await page.fill('#chat-input', utterance);
  await page.press('#chat-input', 'Enter');
  await page.waitForFunction((u) => window.dashboard.panes.annotate_lf.chats().some((c) => c.chat === u), utterance, { timeout: 30000 });
  const pane = page.locator('#pane-annotate_lf');
  await pane.locator('[data-test=chat]', { hasText: utterance }).first().click();
  const action = pane.locator('[data-path="action_sequence[0]"]');
  await action.waitFor({ timeout: 5000 });
  check(await pane.locator('select[data-path="action_sequence[0].action_type"]').inputValue() === 'BUILD', 'the tree shows the BUILD action');

  // The action offers only the keys BUILD allows: location is one, stop_condition is not.
  const offered = await action.locator(':scope > select.lf-add option').allTextContents();
  check(offered.includes('location') && !offered.includes('stop_condition'), `BUILD offers ${offered.slice(1).join(', ')}`);
  await action.locator(':scope > select.lf-add').selectOption('location');
  const location = pane.locator('[data-path="action_sequence[0].location"]');
  await location.locator(':scope > select.lf-add').selectOption('relative_direction');
  const dir = pane.locator('select[data-path="action_sequence[0].location.relative_direction"]');
  const directions = await dir.locator('option').allTextContents();
  check(directions.includes('LEFT') && directions.includes('BETWEEN'), 'a direction offers only the DSL directions');
  await dir.selectOption('RIGHT');
  await page.waitForFunction(() => window.dashboard.panes.annotate_lf.valid(), null, { timeout: 10000 });
  check(true, 'the edited form is valid for the server');

  // A value the DSL does not allow (set behind the editor's back) is refused by the server's
  // typed reader, and the node its JSON path names is highlighted.
  await page.evaluate(() => {
    const p = window.dashboard.panes.annotate_lf;
    p.logicalForm().action_sequence[0].location.relative_direction = 'SIDEWAYS';
    p.rerender();
  });
  await page.waitForFunction(() => document.querySelector('#pane-annotate_lf [data-test=status]').dataset.state === 'error', null, { timeout: 10000 });
  const err = await pane.locator('[data-test=status]').innerText();
  check(err.includes('action_sequence[0].location.relative_direction'), `a bad value is refused with its path (${err})`);
  check(await pane.locator('.lf-bad').count() > 0, 'the bad node is highlighted');
  await pane.locator('select[data-path="action_sequence[0].location.relative_direction"]').selectOption('RIGHT');
  await page.waitForFunction(() => window.dashboard.panes.annotate_lf.valid(), null, { timeout: 10000 });

  await pane.locator('[data-test=save]').click();
  await page.waitForFunction(() => /^saved pair #\d+/.test(window.dashboard.panes.annotate_lf.status()), null, { timeout: 10000 });
  check(true, await pane.locator('[data-test=status]').innerText());
  const jsonl = await page.evaluate(() => fetch(window.dashboard.url('/api/annotations/export/jsonl')).then((r) => r.text()));
  const pairs = jsonl.trim().split('\n').map((l) => JSON.parse(l));
  const pair = pairs.find((p) => p.utterance === utterance);
  check(pair, 'the JSONL export holds the pair');
  const a = pair.logical_form.action_sequence[0];
  check(a.action_type === 'BUILD' && a.location.relative_direction === 'RIGHT', `the saved form has the edit (${JSON.stringify(a.location)})`);
  check(a.schematic && a.schematic.filters, 'the rest of the parsed form is kept');
  const gt = await page.evaluate(() => fetch(window.dashboard.url('/api/annotations/export/ground_truth')).then((r) => r.text()));
  check(gt.split('\n').some((l) => l.startsWith(utterance + '|{')), 'the ground-truth table has an `utterance|json` line');
  check(await pane.locator('[data-test=saved-pair]', { hasText: utterance }).count() === 1, 'the pane lists the saved pair');
  // Chromium logs the deliberately refused validation above (400) and its own /favicon.ico
  // request (404, the page has no icon); anything else is a problem.
  const problems = page.problems.filter((p) => !/^Failed to load resource: .* (400|404)/.test(p));
  check(problems.length === 0, 'no errors in the page: ' + problems.join('; '));
  await screenshot(page, 'annot-lf');
  check(await stopServer(server) === 0, 'serve exits 0 on SIGTERM');
});
