// The misparse → annotate → understood loop, without a restart: a chat the agent cannot read
// lands in the annotation pane's misparse queue; it is labelled there (a move to the left); the
// same chat again is then parsed to that form and the agent moves.
import { run, startServer, stopServer, openDashboard, screenshot, check } from './helper.mjs';

// A made-up word: no parser, table or lexicon reads it, so it is a misparse with no reading.
const utterance = 'florp zibble';
const label = { dialogue_type: 'HUMAN_GIVE_COMMAND', action_sequence: [{ action_type: 'MOVE', location: { relative_direction: 'LEFT' } }] };

const say = async (page, text) => {
  await page.fill('#chat-input', text);
  await page.press('#chat-input', 'Enter');
};
// The agent's first reply after the n-th time `text` was said.
const replyAfter = (page, text, n) => page.waitForFunction(([t, k]) => {
  const lines = window.dashboard.panes.chat.lines();
  const mine = lines.map((l, i) => (l.text === t && l.speaker !== 'agent' ? i : -1)).filter((i) => i >= 0);
  if (mine.length < k) return null;
  const r = lines.slice(mine[k - 1] + 1).find((l) => l.speaker === 'agent');
  return r ? r.text : null;
}, [text, n], { timeout: 30000 }).then((h) => h.jsonValue());

await run('misparse_loop', async ({ browser, setPage }) => {
  const server = await startServer(['--agent', 'voxel']);
  const page = await openDashboard(browser, server.url);
  setPage(page);
  const pane = page.locator('#pane-annotate_lf');

  await say(page, utterance);
  const first = await replyAfter(page, utterance, 1);
  check(!/Do you want me/.test(first), `the agent says it did not understand (“${first}”)`);
  await page.waitForFunction((u) => window.dashboard.panes.annotate_lf.misparses().some((m) => m.utterance === u), utterance, { timeout: 15000 });
  const item = pane.locator('[data-test=misparse]', { hasText: utterance }).first();
  await item.waitFor({ timeout: 5000 });
  check(/noop/.test(await item.innerText()), `the queue shows the chat and why (${await item.innerText()})`);

  // Said again, the reply differs (never the same "I don't know" twice in a row).
  await say(page, utterance);
  const second = await replyAfter(page, utterance, 2);
  check(second !== first, `a repeated miss gets another reply (“${second}”)`);
  check(/teach|label/i.test(second), 'and it says how to teach the agent');

  // Label the first queued one: the editor opens it, the form is set, the server validates it.
  await item.click();
  await page.evaluate((lf) => window.dashboard.panes.annotate_lf.setLogicalForm(lf), label);
  await page.waitForFunction(() => window.dashboard.panes.annotate_lf.valid(), null, { timeout: 10000 });
  await pane.locator('[data-test=save]').click();
  await page.waitForFunction(() => /^labelled misparse #\d+/.test(window.dashboard.panes.annotate_lf.status()), null, { timeout: 10000 });
  const status = await pane.locator('[data-test=status]').innerText();
  check(/the agent knows it now/.test(status), status);
  const open = await page.evaluate(() => fetch(window.dashboard.url('/api/annotations/misparses?status=labelled')).then((r) => r.json()));
  check(open.misparses.some((m) => m.utterance === utterance && m.label_id > 0), 'the store marks the misparse labelled');
  const jsonl = await page.evaluate(() => fetch(window.dashboard.url('/api/annotations/export/jsonl?source=misparse')).then((r) => r.text()));
  const pairs = jsonl.trim().split('\n').filter(Boolean).map((l) => JSON.parse(l));
  check(pairs.some((p) => p.utterance === utterance && p.logical_form.action_sequence[0].action_type === 'MOVE'),
    'the label is in the JSONL export `nlu train --extra` reads');

  // The same chat again, same server process: parsed to the label, and the agent moves.
  await say(page, utterance);
  await page.waitForFunction((u) => window.dashboard.panes.logical_forms.forms()
    .some((f) => f.chat === u && f.logical_form && f.logical_form.dialogue_type === 'HUMAN_GIVE_COMMAND'), utterance, { timeout: 30000 });
  check(true, 'the chat now parses to the labelled command');
  await page.waitForFunction(() => window.dashboard.panes.tasks.tasks().some((t) => t.name === 'move' && t.status === 'finished'),
    null, { timeout: 60000 });
  check(true, 'the agent carried out the move');
  check(page.problems.length === 0, 'no errors in the page: ' + page.problems.join('; '));
  await screenshot(page, 'misparse-loop');
  check(await stopServer(server) === 0, 'serve exits 0 on SIGTERM');
});
