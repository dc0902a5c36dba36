// The memory map: labels never overlap (eight objects side by side), the map has axes, a scale
// bar that matches its scale and a north arrow; a habitat agent started without a scenario is in
// the apartment (a mesh scene), and its map shows the scene's walls and the map it plans on.
import { fileURLToPath } from 'node:url';
import { run, startServer, stopServer, openDashboard, screenshot, check } from './helper.mjs';

const crowded = fileURLToPath(new URL('./data/crowded_world.json', import.meta.url));
const overlaps = (a, b) => a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;

await run('map_layout', async ({ browser, setPage }) => {
  // --- labels, axes, scale, north (voxel) ---
  let server = await startServer(['--agent', 'voxel', '--scenario', crowded]);
  let page = await openDashboard(browser, server.url);
  setPage(page);
  page.setDefaultTimeout(90000);  // a click waits for the renderer's answer: slow on a loaded machine
  await page.waitForFunction(() => window.dashboard.panes.map.nodes().filter((n) => n.kind === 'block_object' || (n.tags || []).includes('lamp')).length > 0,
    null, { timeout: 30000 });
  const labels = await page.evaluate(() => window.dashboard.panes.map.labels());
  check(labels.length >= 6, `labels are drawn (${labels.map((l) => l.text).join(', ')})`);
  const clash = [];
  for (let i = 0; i < labels.length; ++i)
    for (let j = i + 1; j < labels.length; ++j) if (overlaps(labels[i], labels[j])) clash.push(`${labels[i].text}/${labels[j].text}`);
  check(clash.length === 0, `no two labels overlap (${clash.join(' ') || 'none'})`);
  const decor = await page.evaluate(() => window.dashboard.panes.map.decor());
  check(decor.xTicks.length >= 2 && decor.zTicks.length >= 2, `both axes have ticks (x ${decor.xTicks.join(' ')}, z ${decor.zTicks.join(' ')})`);
  check(Math.abs(decor.scaleBarPx - decor.step * decor.scale) < 0.5 && decor.scaleBarPx >= 40,
    `the scale bar is ${decor.step} m = ${decor.scaleBarPx.toFixed(1)} px at ${decor.scale.toFixed(2)} px/m`);
  check(decor.northIs === '-z', 'north is up, -z in the voxel world');
  // The north arrow is drawn where decor says (dark pixels at its tip).
  const tip = await page.evaluate(([x, y]) => Array.from(document.getElementById('map-canvas').getContext('2d').getImageData(x, y + 8, 1, 1).data), decor.north);
  check(tip[3] > 200 && tip[0] < 80, `the north arrow is on the canvas (rgba ${tip.join(',')})`);
  check(page.problems.length === 0, 'no errors in the page: ' + page.problems.join('; '));
  await screenshot(page, 'map-labels');
  await page.close();
  await stopServer(server);

  // --- the habitat agent without a scenario: the apartment, its walls and occupancy ---
  server = await startServer(['--agent', 'habitat']);
  page = await openDashboard(browser, server.url);
  setPage(page);
  page.setDefaultTimeout(90000);  // a click waits for the renderer's answer: slow on a loaded machine
  const hello = await page.evaluate(() => ({ caps: window.dashboard.hello.capabilities, floor: window.dashboard.hello.floor && window.dashboard.hello.floor.bounds }));
  check(hello.caps.scene === true, 'serve --agent habitat opens a mesh scene');
  check(JSON.stringify(hello.floor) === JSON.stringify([[-4, -3], [4, 3]]), `the apartment's floor (${JSON.stringify(hello.floor)})`);
  await page.waitForFunction(() => { const f = window.dashboard.panes.map.floor(); return f.walls && f.occupancy; }, null, { timeout: 30000 });
  const floor = await page.evaluate(() => {
    const f = window.dashboard.panes.map.floor();
    const count = (g, c) => [...g.cells].filter((v) => v === c).length;
    // The inner wall at x = 0 (a doorway at z 0.5..1.5): its cell at z = -2 is a wall.
    const cellAt = (g, x, z) => g.cells[Math.floor((z - g.min[1]) / g.cell) * g.width + Math.floor((x - g.min[0]) / g.cell)];
    return { walls: count(f.walls, '2'), free: count(f.occupancy, '1'), blocked: count(f.occupancy, '2'),
      inner: cellAt(f.walls, 0.0, -2.0), door: cellAt(f.walls, 0.0, 1.0), room: cellAt(f.walls, 2.0, 0.0) };
  });
  check(floor.walls > 100 && floor.inner === '2' && floor.door === '0' && floor.room === '0',
    `the scene's walls are on the map (${floor.walls} wall cells; inner wall ${floor.inner}, doorway ${floor.door}, room ${floor.room})`);
  check(floor.free > 0 && floor.blocked > 0, `the occupancy map has free and blocked cells (${floor.free} / ${floor.blocked})`);
  // Drawn: the inner wall's pixel is dark, the middle of the east room is not.
  const px = await page.evaluate(() => {
    const m = window.dashboard.panes.map, c = document.getElementById('map-canvas').getContext('2d');
    // The darkest pixel within 2 px (a wall cell is a few pixels wide).
    const at = (x, z) => {
      const [u, v] = m.canvasPoint(x, z);
      const d = c.getImageData(Math.round(u) - 2, Math.round(v) - 2, 5, 5).data;
      let best = null;
      for (let i = 0; i < d.length; i += 4) if (!best || d[i] + d[i + 1] + d[i + 2] < best[0] + best[1] + best[2]) best = Array.from(d.slice(i, i + 4));
      return best;
    };
    return { wall: at(0.05, -2.0), room: at(2.55, -0.45) };
  });
  check(px.wall[0] < 90 && px.wall[1] < 100, `the inner wall is drawn dark (rgba ${px.wall.join(',')})`);
  check(px.room[1] > 150, `the room's floor is drawn light (rgba ${px.room.join(',')})`);
  const d2 = await page.evaluate(() => window.dashboard.panes.map.decor());
  check(d2.northIs === '+z', 'north is up, +z in the robot\'s scene (its wall_north)');
  check(page.problems.length === 0, 'no errors in the page: ' + page.problems.join('; '));
  await screenshot(page, 'map-habitat');
  await stopServer(server);
});
