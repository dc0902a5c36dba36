// The 3-D voxel view: the ground is drawn (grass), a dug hole shows in it (dirt, not grass), the
// cow (a mob memory knows) is drawn, dragging orbits the view and the wheel zooms it.
import { run, startServer, stopServer, openDashboard, screenshot, check } from './helper.mjs';

const pixel = (page, [u, v]) => page.evaluate(([x, y]) =>
  Array.from(document.getElementById('voxel-canvas').getContext('2d').getImageData(Math.round(x), Math.round(y), 1, 1).data), [u, v]);
const near = (p, [r, g, b], tol = 40) => Math.abs(p[0] - r) + Math.abs(p[1] - g) + Math.abs(p[2] - b) < tol && p[3] > 200;
const GRASS = [124, 179, 66], MOB = [249, 168, 37];
const digest = (page) => page.evaluate(() => {
  const c = document.getElementById('voxel-canvas');
  const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  let h = 0;
  for (let i = 0; i < d.length; i += 16) h = (h * 31 + d[i] + 7 * d[i + 1] + 13 * d[i + 2]) >>> 0;
  return h;
});

await run('voxel_view', async ({ browser, setPage }) => {
  const server = await startServer(['--agent', 'voxel']);
  const page = await openDashboard(browser, server.url);
  setPage(page);
  page.setDefaultTimeout(90000);  // a click waits for the renderer's answer: slow on a loaded machine
  const voxels = () => page.evaluate(() => window.dashboard.hello.voxels);
  const { ground } = await voxels();
  // A ground cell in front of the agent, away from the world's objects: its top is grass.
  const grass = await page.evaluate((g) => window.dashboard.panes.voxels.canvasPoint(1.5, g + 1, 2.5), ground);
  check(near(await pixel(page, grass), GRASS), `the ground is drawn (grass at ${grass.map((v) => v.toFixed(0))})`);

  // The cow walks its path: memory knows it as a mob, and the view draws it.
  await page.waitForFunction(() => window.dashboard.panes.voxels.figures().some((f) => f.kind === 'mob'), null, { timeout: 30000 });
  // Drawn and read in one go: the cow walks on between paint frames.
  const cow = await page.evaluate(() => {
    const f = window.dashboard.panes.voxels.figures().find((q) => q.kind === 'mob');
    const d = document.getElementById('voxel-canvas').getContext('2d').getImageData(Math.round(f.at[0]), Math.round(f.at[1]), 1, 1).data;
    return { ...f, rgba: Array.from(d) };
  });
  check(cow.name === 'cow', `the mob is the cow (${cow.name})`);
  check(near(cow.rgba, MOB), `the cow is drawn at ${cow.at.map((v) => v.toFixed(0))} (rgba ${cow.rgba.join(',')})`);

  // Dig: the hole's cells arrive, and where the hole is the ground is no longer grass.
  check((await page.evaluate(() => window.dashboard.panes.voxels.holes())).length === 0, 'no hole before the dig');
  await page.fill('#chat-input', 'dig a hole');
  await page.press('#chat-input', 'Enter');
  await page.waitForFunction(() => window.dashboard.panes.voxels.holes().length > 0, null, { timeout: 60000 });
  const holes = await page.evaluate(() => window.dashboard.panes.voxels.holes());
  const [hx, , hz] = holes[0];
  // The middle of the hole's opening in the ground: seen from above at an angle, the line of
  // sight through it meets the hole's far wall (or its floor), both dirt; before the dig it was grass.
  const holePixel = () => page.evaluate(([x, y, z]) => {
    const [u, v] = window.dashboard.panes.voxels.canvasPoint(x + 0.5, y, z + 0.5);  // draws, then reads
    return Array.from(document.getElementById('voxel-canvas').getContext('2d').getImageData(Math.round(u), Math.round(v), 1, 1).data);
  }, [hx, ground + 1, hz]);
  const isDirt = (p) => !near(p, GRASS) && p[0] > p[1] && p[1] > p[2] && p[0] < 140;  // red above green: not grass
  const deadline = Date.now() + 10000;
  let inHole = await holePixel();
  while (!isDirt(inHole) && Date.now() < deadline) { await page.waitForTimeout(200); inHole = await holePixel(); }
  check(isDirt(inHole), `the dug hole (${holes.length} cells at ${hx}, ${hz}) shows as dirt (rgba ${inHole.join(',')})`);
  await screenshot(page, 'voxel-view-dug');

  // Drag to orbit, wheel to zoom: the camera changes and so does the drawing.
  const v0 = await page.evaluate(() => window.dashboard.panes.voxels.view());
  const h0 = await digest(page);
  const box = await page.locator('#voxel-canvas').boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 120, box.y + box.height / 2 + 30, { steps: 6 });
  await page.mouse.up();
  const v1 = await page.evaluate(() => window.dashboard.panes.voxels.view());
  check(Math.abs(v1.azimuth - v0.azimuth - 1.2) < 0.05 && v1.elevation > v0.elevation, `dragging orbits (azimuth ${v0.azimuth.toFixed(2)} -> ${v1.azimuth.toFixed(2)}, elevation ${v0.elevation.toFixed(2)} -> ${v1.elevation.toFixed(2)})`);
  await page.waitForFunction((h) => {
    const c = document.getElementById('voxel-canvas');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let x = 0;
    for (let i = 0; i < d.length; i += 16) x = (x * 31 + d[i] + 7 * d[i + 1] + 13 * d[i + 2]) >>> 0;
    return x !== h;
  }, h0, { timeout: 10000 });
  check(true, 'the drawing follows the orbit');
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.wheel(0, -400);
  await page.waitForFunction((z) => window.dashboard.panes.voxels.view().zoom > z * 1.3, v1.zoom, { timeout: 10000 });
  const v2 = await page.evaluate(() => window.dashboard.panes.voxels.view());
  check(v2.zoom > v1.zoom, `the wheel zooms in (${v1.zoom.toFixed(1)} -> ${v2.zoom.toFixed(1)} px per block)`);
  check(page.problems.length === 0, 'no errors in the page: ' + page.problems.join('; '));
  await screenshot(page, 'voxel-view-orbit');
  await stopServer(server);
});
