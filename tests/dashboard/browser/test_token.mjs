// Off loopback a token is required: serve refuses 0.0.0.0 without one (exit 2); with one, the
// page and the API answer 401 without it and work with it.
import { run, runDroidlet, startServer, stopServer, openDashboard, screenshot, check } from './helper.mjs';

await run('token', async ({ browser, setPage }) => {
  const refused = await runDroidlet(['serve', '--agent', 'voxel', '--host', '0.0.0.0', '--port', '0', '--steps', '5'],
    { env: { DROIDLET_TOKEN: '' } });
  check(refused.code === 2, `serve --host 0.0.0.0 without a token exits 2 (got ${refused.code})`);
  check(/token/.test(refused.stderr), 'and says a token is needed: ' + refused.stderr.trim());

  const server = await startServer(['--agent', 'voxel', '--host', '0.0.0.0', '--token', 'sesame']);
  check(server.url.includes('?token=sesame'), 'the printed address carries the token hint');
  const base = `http://127.0.0.1:${server.port}/`;
  const bare = await browser.newPage();
  setPage(bare);
  const res = await bare.goto(base);
  check(res.status() === 401, `the page without the token gets 401 (got ${res.status()})`);
  await screenshot(bare, 'token-refused');
  const api = await bare.evaluate(async (u) => (await fetch(u + 'api/memory')).status, base);
  check(api === 401, 'the API without the token gets 401');
  const wrong = await bare.goto(base + '?token=wrong');
  check(wrong.status() === 401, 'a wrong token gets 401');

  const page = await openDashboard(browser, base + '?token=sesame');
  setPage(page);
  check(await page.evaluate(() => window.dashboard.hello.agent) === 'voxel', 'with the token the page loads and its WebSocket says hello');
  const rows = await page.evaluate(() => window.dashboard.api('GET', '/api/memory?q=cube').then((r) => r.rows.length));
  check(rows > 0, 'API calls from the page carry the token');
  check(page.problems.length === 0, 'no errors in the page: ' + page.problems.join('; '));
  await screenshot(page, 'token-accepted');
  await stopServer(server);
});
