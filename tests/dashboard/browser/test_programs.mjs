// The programs pane: a program composed from blocks (BUILD a red cube), named, described and saved,
// is listed; running it makes the agent build (new red blocks in the voxel view). With
// `serve --annotation-db FILE` the saved program is still there after a restart.
import { mkdtempSync, rmSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { run, startServer, stopServer, openDashboard, runDroidlet, screenshot, check } from './helper.mjs';

const dir = mkdtempSync(join(tmpdir(), 'droidlet-programs-'));
const db = join(dir, 'annotations.db');
const reds = (page) => page.evaluate(() => window.dashboard.panes.voxels.count((b) => /red/.test(b)));

await run('programs', async ({ browser, setPage }) => {
  try {
    let server = await startServer(['--agent', 'voxel', '--annotation-db', db]);
    let page = await openDashboard(browser, server.url);
    setPage(page);
    const pane = page.locator('#pane-programs');
    await pane.locator('[data-test=block-BUILD]').click();
    check(await pane.locator('[data-test=block]').count() === 1, 'a BUILD block is in the sequence');
    await pane.locator('[data-test=block] input[data-slot=shape]').fill('cube');
    await pane.locator('[data-test=block] input[data-slot=shape]').dispatchEvent('change');
    await pane.locator('[data-test=block] input[data-slot=colour]').fill('red');
    await pane.locator('[data-test=block] input[data-slot=colour]').dispatchEvent('change');
    const lf = await page.evaluate(() => window.dashboard.panes.programs.logicalForm());
    check(lf.action_sequence.length === 1 && lf.action_sequence[0].action_type === 'BUILD' &&
      JSON.stringify(lf.action_sequence[0].schematic).includes('red'), 'the composed form is a BUILD of something red');
    check((await pane.locator('[data-test=preview]').innerText()).includes('"BUILD"'), 'the preview shows the form');

    await pane.locator('[data-test=name]').fill('red cube');
    await pane.locator('[data-test=description]').fill('build a red cube');
    await pane.locator('[data-test=save]').click();
    await page.waitForFunction(() => /saved program #\d+/.test(window.dashboard.panes.programs.status()), null, { timeout: 10000 });
    await pane.locator('[data-test=program]', { hasText: 'red cube' }).waitFor({ timeout: 10000 });
    check(true, 'the saved program is listed');

    const before = await reds(page);
    await pane.locator('[data-test=program]', { hasText: 'red cube' }).locator('[data-test=run]').click();
    await page.waitForFunction(() => /running "red cube"/.test(window.dashboard.panes.programs.status()), null, { timeout: 10000 });
    await page.waitForFunction((b) => window.dashboard.panes.voxels.count((n) => /red/.test(n)) >= b + 8, before, { timeout: 90000 });
    check(await reds(page) >= before + 8, `running it builds: red blocks ${before} -> ${await reds(page)}`);
    const tasks = await page.evaluate(() => window.dashboard.panes.tasks.tasks().map((t) => t.name));
    check(tasks.length > 0, `the task queue shows the build (${tasks.join(', ')})`);
    check(page.problems.length === 0, 'no errors in the page: ' + page.problems.join('; '));
    await screenshot(page, 'programs-run');
    check(await stopServer(server) === 0, 'serve exits 0 on SIGTERM');
    await page.close();
    check(existsSync(db), '--annotation-db wrote the database file');

    // The same file after a restart: the program is still there.
    server = await startServer(['--agent', 'voxel', '--annotation-db', db]);
    page = await openDashboard(browser, server.url);
    setPage(page);
    await page.locator('#pane-programs [data-test=program]', { hasText: 'red cube' }).waitFor({ timeout: 10000 });
    check(true, 'the program survives a restart on the same --annotation-db');
    check(await stopServer(server) === 0, 'serve exits 0 again');

    // A database that cannot be opened is a configuration error naming the file.
    const bad = await runDroidlet(['serve', '--port', '0', '--steps', '1', '--annotation-db', join(dir, 'no', 'such', 'dir', 'a.db')]);
    check(bad.code !== 0 && bad.stderr.includes('a.db'), `an unopenable --annotation-db fails naming it (exit ${bad.code})`);
    const empty = await runDroidlet(['serve', '--annotation-db', '']);
    check(empty.code === 2, 'an empty --annotation-db is a usage error');
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});
