// The camera pane at the widths people use (1400 and 1920 px): the RGB and the depth image are
// shown whole inside the pane (nothing cut off or scrolled away), and the depth image has its
// scale: a colour bar made with the images' colour map, labelled in metres from 0 to its range.
import { run, startServer, stopServer, openDashboard, screenshot, check } from './helper.mjs';

await run('camera_layout', async ({ browser, setPage }) => {
  const server = await startServer(['--agent', 'locobot']);
  for (const width of [1400, 1920]) {
    const page = await openDashboard(browser, server.url);
    setPage(page);
    page.setDefaultTimeout(90000);  // a click waits for the renderer's answer: slow on a loaded machine
    await page.setViewportSize({ width, height: 1000 });
    await page.waitForFunction(() => {
      const f = window.dashboard.panes.camera.last();
      const d = document.getElementById('camera-depth'), bar = document.getElementById('camera-depth-bar');
      return f && d.complete && d.naturalWidth === f.width && bar.complete && bar.naturalWidth > 0;
    }, null, { timeout: 30000 });
    const box = await page.evaluate(() => {
      const r = (e) => { const b = e.getBoundingClientRect(); return { left: b.left, right: b.right, top: b.top, bottom: b.bottom, width: b.width, height: b.height }; };
      const body = document.querySelector('#pane-camera .body');
      return { body: r(body), rgb: r(document.getElementById('camera-rgb')), depth: r(document.getElementById('camera-depth')),
        bar: r(document.getElementById('camera-depth-bar')), scrolls: body.scrollWidth > body.clientWidth + 1,
        natural: document.getElementById('camera-depth').naturalWidth };
    });
    for (const name of ['rgb', 'depth']) {
      const b = box[name];
      check(b.left >= box.body.left - 0.5 && b.right <= box.body.right + 0.5,
        `${width} px: the ${name} image lies inside the pane (${b.left.toFixed(0)}..${b.right.toFixed(0)} in ${box.body.left.toFixed(0)}..${box.body.right.toFixed(0)})`);
      check(b.width >= 150 && Math.abs(b.height / b.width - 240 / 320) < 0.02,
        `${width} px: the ${name} image is shown whole, scaled (${b.width.toFixed(0)} x ${b.height.toFixed(0)})`);
    }
    check(!box.scrolls, `${width} px: the pane does not scroll sideways`);
    check(box.bar.width >= box.depth.width - 1 && box.bar.top >= box.depth.bottom - 0.5, `${width} px: the colour bar spans the depth image, under it`);
    const ticks = await page.locator('#camera-depth-ticks span').allInnerTexts();
    const frame = await page.evaluate(() => window.dashboard.panes.camera.last());
    check(ticks[0] === '0 m' && ticks[ticks.length - 1] === `${frame.depth_scale.max} m`,
      `${width} px: the scale is labelled in metres (${ticks.join(', ')})`);
    // The bar's colours are the depth image's: near end dark purple, far end yellow (viridis).
    const ends = await page.evaluate(() => {
      const img = document.getElementById('camera-depth-bar');
      const c = document.createElement('canvas'); c.width = img.naturalWidth; c.height = img.naturalHeight;
      const x = c.getContext('2d'); x.drawImage(img, 0, 0);
      return [Array.from(x.getImageData(0, 0, 1, 1).data), Array.from(x.getImageData(c.width - 1, 0, 1, 1).data)];
    });
    check(ends[0][2] > ends[0][1] && ends[0][0] < 120 && ends[1][0] > 200 && ends[1][1] > 200 && ends[1][2] < 100,
      `${width} px: the bar runs from viridis purple to yellow (${ends[0].slice(0, 3)} .. ${ends[1].slice(0, 3)})`);
    check(page.problems.length === 0, 'no errors in the page: ' + page.problems.join('; '));
    await screenshot(page, `camera-layout-${width}`);
    await page.close();
  }
  await stopServer(server);
});
