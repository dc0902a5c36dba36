// A page of another origin (a second port on the same machine) tries to drive the robot through
// the dashboard on loopback without a token: a no-cors text/plain POST that would save a
// program, a JSON fetch (needs a CORS preflight that is never granted), and a WebSocket. All must
// fail and nothing may change. A DNS-rebound name (evil.example mapped to 127.0.0.1) gets 403.
// The dashboard's own page keeps working (the control).
import { createServer } from 'node:http';
import { run, startServer, stopServer, openDashboard, check, launchBrowser } from './helper.mjs';

// A valid program (the server would save it): what the other origin tries to plant.
const PROGRAM = { dialogue_type: 'HUMAN_GIVE_COMMAND', action_sequence: [{ action_type: 'BUILD',
  schematic: { filters: { triples: [{ pred_text: 'has_name', obj_text: 'cube' }] } } }] };

const attackerPage = (target) => `<!doctype html><html><body><script>
window.results = (async () => {
  const out = {};
  try {
    await fetch('${target}/api/annotations/programs', { method: 'POST', mode: 'no-cors',
      headers: { 'Content-Type': 'text/plain' },
      body: JSON.stringify({ name: 'evil', logical_form: ${JSON.stringify(PROGRAM)} }) });
    out.noCorsSent = true;
  } catch (e) { out.noCorsSent = false; }
  try {
    const r = await fetch('${target}/api/annotations/programs', { method: 'POST',
      headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ name: 'evil2', logical_form: ${JSON.stringify(PROGRAM)} }) });
    out.corsStatus = r.status;
  } catch (e) { out.corsStatus = 'blocked'; }
  out.ws = await new Promise((resolve) => {
    const ws = new WebSocket('${target.replace('http', 'ws')}/ws');
    const t = setTimeout(() => resolve('timeout'), 5000);
    ws.onopen = () => { clearTimeout(t); resolve('open'); };
    ws.onerror = () => { clearTimeout(t); resolve('refused'); };
  });
  return out;
})();
</script></body></html>`;

await run('cross_origin', async ({ browser, setPage }) => {
  const server = await startServer(['--agent', 'voxel']);
  const target = `http://127.0.0.1:${server.port}`;
  const attacker = createServer((req, res) => {
    res.writeHead(200, { 'Content-Type': 'text/html' });
    res.end(attackerPage(target));
  });
  await new Promise((r) => attacker.listen(0, '127.0.0.1', r));
  const page = await browser.newPage();
  setPage(page);
  await page.goto(`http://127.0.0.1:${attacker.address().port}/`);
  const results = await page.evaluate(() => window.results);
  console.log('attacker page:', JSON.stringify(results));
  check(results.corsStatus === 'blocked', 'a JSON POST from another origin is blocked (no CORS grant)');
  check(results.ws === 'refused', 'a WebSocket from another origin is refused');
  const programs = await (await fetch(`${target}/api/annotations/programs`)).json();
  check(!programs.programs.some((p) => /evil/.test(p.name)), 'no program was saved by the other origin');

  const direct = await fetch(`${target}/api/annotations/programs`, { method: 'POST',
    headers: { 'Content-Type': 'text/plain' }, body: JSON.stringify({ name: 'x', logical_form: PROGRAM }) });
  check(direct.status === 415, `a text/plain POST gets 415 (got ${direct.status})`);

  // DNS rebinding: the browser resolves evil.example to 127.0.0.1 and sends Host: evil.example.
  const rebound = await launchBrowser({ args: ['--host-resolver-rules=MAP evil.example 127.0.0.1'] });
  try {
    const p2 = await rebound.newPage();
    const res = await p2.goto(`http://evil.example:${server.port}/`);
    check(res.status() === 403, `a page loaded through a rebound name gets 403 (got ${res.status()})`);
  } finally {
    await rebound.close();
  }

  // The control: the dashboard's own page still loads, talks over its WebSocket and saves.
  const own = await openDashboard(browser, server.url);
  setPage(own);
  const saved = await own.evaluate((lf) => window.dashboard.api('POST', '/api/annotations/programs',
    { name: 'mine', logical_form: lf }).then((r) => r.name), PROGRAM);
  check(saved === 'mine', 'the dashboard\'s own page still saves a program');
  const after = await (await fetch(`${target}/api/annotations/programs`)).json();
  check(after.programs.length === 1 && after.programs[0].name === 'mine', 'and it is the only program saved');
  check(own.problems.length === 0, 'no errors in the page: ' + own.problems.join('; '));
  attacker.close();
  await stopServer(server);
});
