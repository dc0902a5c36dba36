// The vision annotation tool: a frame is uploaded, a box is drawn on it with the mouse and
// labelled, saved, and the COCO export holds it (its bbox within a pixel of the drag).
import { run, startServer, stopServer, openDashboard, screenshot, check } from './helper.mjs';

await run('annot_vision', async ({ browser, setPage }) => {
  const server = await startServer(['--agent', 'voxel']);
  const page = await openDashboard(browser, server.url);
  setPage(page);
  check(await page.evaluate(() => !!window.dashboard.panes.annotate_vision), 'the vision annotation pane is mounted');

  // A stored frame: a 160 x 120 picture with a dark square, uploaded as PNG bytes.
  const frame = await page.evaluate(async () => {
    const c = document.createElement('canvas');
    c.width = 160;
    c.height = 120;
    const g = c.getContext('2d');
    g.fillStyle = '#8ab';
    g.fillRect(0, 0, 160, 120);
    g.fillStyle = '#333';
    g.fillRect(40, 30, 50, 40);
    const blob = await new Promise((r) => c.toBlob(r, 'image/png'));
    const res = await fetch(window.dashboard.url('/api/annotations/frames?source=browser-test'), { method: 'POST', body: blob });
    return { status: res.status, body: await res.json() };
  });
  check(frame.status === 201 && frame.body.frame.width === 160, `frame uploaded (#${frame.body.frame.id}, 160 x 120)`);
  const id = frame.body.frame.id;
  await page.evaluate(() => window.dashboard.panes.annotate_vision.refresh());
  await page.waitForFunction((fid) => document.querySelector('#pane-annotate_vision .body, #pane-annotate_vision')
    && window.dashboard.panes.annotate_vision.frame() && window.dashboard.panes.annotate_vision.frame().id === fid, id, { timeout: 10000 });

  const pane = page.locator('#pane-annotate_vision');
  await pane.locator('[data-test=label]').fill('chair');
  await pane.locator('[data-test=properties]').fill('{"colour": "grey"}');
  await pane.locator('[data-test=mode-box]').click();
  const canvas = pane.locator('[data-test=canvas]');
  await canvas.scrollIntoViewIfNeeded();
  const rect = await canvas.boundingBox();
  const sx = rect.width / 160, sy = rect.height / 120;
  const at = (x, y) => [rect.x + x * sx, rect.y + y * sy];
  await page.mouse.move(...at(40, 30));
  await page.mouse.down();
  await page.mouse.move(...at(65, 50), { steps: 4 });
  await page.mouse.move(...at(90, 70), { steps: 4 });
  await page.mouse.up();
  const drawn = await page.evaluate(() => window.dashboard.panes.annotate_vision.annotations());
  check(drawn.length === 1 && drawn[0].label === 'chair', `one box drawn and labelled (${JSON.stringify(drawn)})`);
  await pane.locator('[data-test=save]').click();
  await page.waitForFunction(() => !window.dashboard.panes.annotate_vision.dirty(), null, { timeout: 10000 });
  check((await pane.locator('[data-test=status]').innerText()).startsWith('saved 1 annotation'), 'the pane says it saved');

  const stored = await page.evaluate((fid) => window.dashboard.api('GET', `/api/annotations/frames/${fid}`), id);
  check(stored.annotations.length === 1 && stored.annotations[0].properties.colour === 'grey', 'the box is in the store with its properties');
  const coco = await page.evaluate(() => window.dashboard.api('GET', '/api/annotations/export/coco'));
  const image = coco.images.find((im) => im.file_name === `frame_${id}.png`);
  check(image && image.width === 160, 'the COCO export lists the frame');
  const ann = coco.annotations.find((a) => a.image_id === image.id);
  const cat = coco.categories.find((c) => ann && c.id === ann.category_id);
  check(cat && cat.name === 'chair', 'the COCO annotation has category "chair"');
  const [x, y, w, h] = ann.bbox;
  const near = (a, b) => Math.abs(a - b) <= 1.5;
  check(near(x, 40) && near(y, 30) && near(w, 50) && near(h, 40), `the COCO bbox matches the drag (${ann.bbox.join(', ')})`);
  check(ann.attributes.colour === 'grey', 'the COCO annotation carries the properties as attributes');
  const exportHref = await pane.locator('[data-test=export]').getAttribute('href');
  check(exportHref.includes('/api/annotations/export/coco'), 'the pane links the COCO export');
  // Chromium's own /favicon.ico request 404s (the page has no icon); anything else is a problem.
  const problems = page.problems.filter((p) => !/^Failed to load resource: .* 404/.test(p));
  check(problems.length === 0, 'no errors in the page: ' + problems.join('; '));
  await screenshot(page, 'annot-vision');
  check(await stopServer(server) === 0, 'serve exits 0 on SIGTERM');
});
