// The 3-D voxel view draws the mobs in depth order with the blocks: a cow standing behind a
// stone cube (seen from the default camera) is hidden by it, a sheep in front of the cube is
// drawn over it, and after orbiting half a turn the two swap.
import { fileURLToPath } from 'node:url';
import { run, startServer, stopServer, openDashboard, screenshot, check } from './helper.mjs';

const world = fileURLToPath(new URL('./data/mob_behind_block.json', import.meta.url));
const near = (p, [r, g, b], tol = 40) => Math.abs(p[0] - r) + Math.abs(p[1] - g) + Math.abs(p[2] - b) < tol && p[3] > 200;
const MOB = [249, 168, 37];

await run('voxel_depth', async ({ browser, setPage }) => {
  const server = await startServer(['--agent', 'voxel', '--scenario', world]);
  const page = await openDashboard(browser, server.url);
  setPage(page);
  page.setDefaultTimeout(90000);
  await page.waitForFunction(() => window.dashboard.panes.voxels.figures().filter((f) => f.kind === 'mob').length === 2,
    null, { timeout: 30000 });
  // Where each mob is drawn, and the colour there, read in the same frame.
  const mobs = () => page.evaluate(() => {
    const g = document.getElementById('voxel-canvas').getContext('2d');
    const out = {};
    for (const f of window.dashboard.panes.voxels.figures().filter((q) => q.kind === 'mob'))
      out[f.name] = { at: f.at, rgba: Array.from(g.getImageData(Math.round(f.at[0]), Math.round(f.at[1]), 1, 1).data) };
    return out;
  });
  // The cube's middle, where the cow would be drawn over it when blocks did not hide figures.
  const seen = await mobs();
  check(seen.cow && seen.sheep, `both mobs are known (${Object.keys(seen).join(', ')})`);
  const cube = await page.evaluate(() => window.dashboard.panes.voxels.blocks().length);
  check(cube === 27, `the stone cube's 27 blocks are drawn (${cube})`);
  check(!near(seen.cow.rgba, MOB), `the cow behind the cube is hidden by it (rgba ${seen.cow.rgba.join(',')} at ${seen.cow.at.map((v) => v.toFixed(0))})`);
  check(seen.cow.rgba[0] === seen.cow.rgba[1] && seen.cow.rgba[1] === seen.cow.rgba[2] && seen.cow.rgba[3] > 200,
    `the cube's stone (grey) shows where the cow is (rgba ${seen.cow.rgba.join(',')})`);
  check(near(seen.sheep.rgba, MOB), `the sheep in front of the cube is drawn over it (rgba ${seen.sheep.rgba.join(',')})`);
  await screenshot(page, 'voxel-depth-front');

  // Half a turn round: now the sheep is behind the cube and the cow in front of it.
  const box = await page.locator('#voxel-canvas').boundingBox();
  await page.mouse.move(box.x + 40, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + 40 + 314, box.y + box.height / 2, { steps: 8 });
  await page.mouse.up();
  const turned = await page.evaluate(() => window.dashboard.panes.voxels.view().azimuth);
  check(Math.abs(turned - (Math.PI / 4 + 3.14)) < 0.05, `the view turned half round (azimuth ${turned.toFixed(2)})`);
  const back = await mobs();
  check(near(back.cow.rgba, MOB), `from behind, the cow is in front and drawn (rgba ${back.cow.rgba.join(',')})`);
  check(!near(back.sheep.rgba, MOB), `from behind, the sheep is hidden by the cube (rgba ${back.sheep.rgba.join(',')})`);
  check(page.problems.length === 0, 'no errors in the page: ' + page.problems.join('; '));
  await screenshot(page, 'voxel-depth-back');
  await stopServer(server);
});
