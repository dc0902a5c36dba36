// Shared helper of the dashboard's browser tests: starts `droidlet serve` on a free port, opens
// headless Chromium (Debian's) through playwright-core, bounds every wait, saves screenshots as
// artifacts, and stops everything it started by its own handle.
import { spawn } from 'node:child_process';
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';

let chromium;
try {
  ({ chromium } = await import('playwright-core'));
} catch (e) {
  console.error('playwright-core is missing: run `npm ci` in tests/dashboard/browser (./droidlet test does)');
  process.exit(1);
}

export const bin = process.env.DROIDLET_BIN || 'build/bin/droidlet';
export const artifacts = process.env.DROIDLET_ARTIFACTS_DIR || 'build/artifacts/dashboard';
const chromiumPath = process.env.DROIDLET_CHROMIUM || '/usr/bin/chromium';
const started = [];

/** Runs `droidlet ARGS` to its end (bounded); resolves with {code, stdout, stderr}. */
export function runDroidlet(args, { env = {}, timeoutMs = 30000 } = {}) {
  return new Promise((resolve, reject) => {
    const p = spawn(bin, args, { env: { ...process.env, ...env }, stdio: ['ignore', 'pipe', 'pipe'] });
    let stdout = '', stderr = '';
    p.stdout.on('data', (d) => { stdout += d; });
    p.stderr.on('data', (d) => { stderr += d; });
    const timer = setTimeout(() => { p.kill('SIGKILL'); reject(new Error(`droidlet ${args.join(' ')} ran over ${timeoutMs} ms`)); }, timeoutMs);
    p.on('exit', (code) => { clearTimeout(timer); resolve({ code, stdout, stderr }); });
  });
}

/** Starts `droidlet serve --port 0 ARGS`; resolves once it printed its address. */
export function startServer(args = [], { env = {}, timeoutMs = 60000 } = {}) {
  return new Promise((resolve, reject) => {
    const proc = spawn(bin, ['serve', '--port', '0', ...args], {
      env: { ...process.env, DROIDLET_TOKEN: '', ...env }, stdio: ['ignore', 'pipe', 'pipe'],
    });
    started.push(proc);
    let out = '', err = '';
    const timer = setTimeout(() => reject(new Error(`serve printed no address in ${timeoutMs} ms: ${out} ${err}`)), timeoutMs);
    proc.stderr.on('data', (d) => { err += d; });
    proc.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/^dashboard: (http:\/\/[^\s]+)/m);
      if (m) {
        clearTimeout(timer);
        const url = new URL(m[1]);
        resolve({ proc, url: m[1], port: Number(url.port), output: () => out, errors: () => err });
      }
    });
    proc.on('exit', (code) => { clearTimeout(timer); reject(new Error(`serve exited with ${code}: ${err}`)); });
  });
}

/** Stops a server started here (SIGTERM, then SIGKILL after 5 s). */
export async function stopServer(server) {
  const p = server.proc;
  if (p.exitCode !== null) return p.exitCode;
  const done = new Promise((r) => p.once('exit', r));
  p.kill('SIGTERM');
  const t = setTimeout(() => p.kill('SIGKILL'), 5000);
  const code = await done;
  clearTimeout(t);
  return code;
}

/** Headless Chromium with a fresh profile (`args`: extra command-line switches). */
export function launchBrowser({ args = [] } = {}) {
  return chromium.launch({
    executablePath: chromiumPath,
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', ...args],
  });
}

/** Saves a full-page screenshot as artifacts/NAME.png. */
export async function screenshot(page, name) {
  mkdirSync(artifacts, { recursive: true });
  const path = join(artifacts, name + '.png');
  await page.screenshot({ path, fullPage: true });
  console.log('screenshot:', path);
  return path;
}

/** Opens the dashboard at `url` and waits (bounded) until its panes are mounted and the hello arrived. */
export async function openDashboard(browser, url, { timeoutMs = 30000 } = {}) {
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  const problems = [];
  page.on('pageerror', (e) => problems.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') problems.push(m.text()); });
  await page.goto(url, { timeout: timeoutMs });
  await page.waitForFunction(() => window.dashboard && window.dashboard.hello && Object.keys(window.dashboard.panes).length > 0,
    null, { timeout: timeoutMs });
  page.problems = problems;
  return page;
}

/** Fails with `message` unless `cond`. */
export function check(cond, message) {
  if (!cond) throw new Error('check failed: ' + message);
  console.log('ok:', message);
}

/** Runs one test body with a browser; on failure saves NAME-failure.png; always stops everything. */
export async function run(name, body) {
  let browser, page;
  let status = 0;
  try {
    browser = await launchBrowser();
    await body({ browser, setPage: (p) => { page = p; } });
    console.log(`PASS ${name}`);
  } catch (e) {
    status = 1;
    console.error(`FAIL ${name}:`, e && e.stack ? e.stack : e);
    if (page) await screenshot(page, name + '-failure').catch(() => {});
  } finally {
    if (browser) await browser.close().catch(() => {});
    for (const p of started) if (p.exitCode === null) p.kill('SIGKILL');
  }
  process.exit(status);
}
