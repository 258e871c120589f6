// Keeping work in the web app (headless Chromium, see harness.mjs): undo and redo of parameter changes (keys,
// buttons, one step per slider drag), the parameters in the address (a shared link opens with them), the last
// session restored on reload (and a model too large to keep: its parameters, and a note that says so), a
// .skylantern project saved and opened again; and the page's limits: a file too large for the page and a
// design worker that dies each get a message while the previous design stays.
import { after, before, describe, test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { centreOf, noTestdata, outputDir, screenshot, settle, startApp, testdata, waitForIdle, waitForStage } from './harness.mjs';

const viewport = { width: 1280, height: 800 };
const cubeObj = 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n' +
  'f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n';

describe('keeping work', () => {
  let app;
  const consoleErrors = [];

  before(async () => {
    app = await startApp();
  });

  after(async () => {
    await app?.close();
  });

  // A fresh visitor: a new browser context (its own IndexedDB), the page opened and ready.
  async function visit(query = '') {
    const context = await app.browser.newContext({ viewport, acceptDownloads: true });
    const page = await context.newPage();
    page.on('console', (message) => {
      if (message.type() === 'error') consoleErrors.push(message.text());
    });
    page.on('pageerror', (error) => consoleErrors.push(`uncaught: ${error.message}`));
    await page.goto(app.baseUrl + query);
    await page.evaluate(() => window.skylantern.ready);
    await waitForIdle(page, 170000);
    return { context, page };
  }

  const api = (page, fn, arg) => page.evaluate(fn, arg);

  async function waitForDesign(page) {
    await waitForIdle(page, 170000);
    return api(page, () => window.skylantern.state());
  }

  test('undo and redo: Ctrl+Z, the buttons, Ctrl+Shift+Z; a slider drag is one step', { timeout: 400000 }, async () => {
    const { context, page } = await visit();
    assert.equal(await api(page, () => window.skylantern.canUndo()), false);
    let panels = await api(page, () => window.skylantern.panels());
    assert.equal(panels.View.rows.undo, 'no');

    // Drag the Tab width slider of the Pattern panel across several positions, then let go: one change.
    await page.mouse.click(...centreOf(panels.Pattern.widgets.header));
    await settle(page);
    await settle(page);
    panels = await api(page, () => window.skylantern.panels());
    const [left, top, width, height] = panels.Pattern.widgets['Tab width'];
    await page.mouse.move(left + 0.2 * width, top + height / 2);
    await page.mouse.down();
    for (let step = 1; step <= 8; ++step) {
      await page.mouse.move(left + (0.2 + 0.05 * step) * width, top + height / 2);
      await settle(page);
    }
    await page.mouse.up();
    await settle(page);
    await waitForDesign(page);
    const dragged = (await api(page, () => window.skylantern.params())).tabMm;
    assert.notEqual(dragged, 8, 'the drag did not change the tab width');
    assert.equal((await api(page, () => window.skylantern.report())).parameters.tabMm, dragged);
    assert.equal(await api(page, () => window.skylantern.canUndo()), true);

    await api(page, () => window.skylantern.setParams({ tolerance: 3 }));
    assert.equal((await api(page, () => window.skylantern.params())).tolerance, 3);

    // Ctrl+Z: the tolerance goes back, the tab width stays.
    await page.mouse.move(640, 400);
    await page.keyboard.press('Control+z');
    let state = await waitForDesign(page);
    assert.equal(state.stage, 'done', state.error);
    let params = await api(page, () => window.skylantern.params());
    assert.equal(params.tolerance, 2);
    assert.equal(params.tabMm, dragged);
    assert.equal((await api(page, () => window.skylantern.report())).parameters.tolerance, 2);

    // The Undo button: the whole drag is undone in one step, and there is nothing more to undo.
    await settle(page);
    panels = await api(page, () => window.skylantern.panels());
    assert.equal(panels.View.rows.undo, 'yes');
    await page.mouse.click(...centreOf(panels.View.widgets.Undo));
    await settle(page);
    state = await waitForDesign(page);
    params = await api(page, () => window.skylantern.params());
    assert.equal(params.tabMm, 8);
    assert.equal(await api(page, () => window.skylantern.canUndo()), false);
    assert.equal((await api(page, () => window.skylantern.report())).parameters.tabMm, 8);

    // Ctrl+Shift+Z twice: the drag, then the tolerance, back again; the Redo button is then disabled.
    await page.keyboard.press('Control+Shift+z');
    await waitForDesign(page);
    assert.equal((await api(page, () => window.skylantern.params())).tabMm, dragged);
    await page.keyboard.press('Control+Shift+z');
    await waitForDesign(page);
    params = await api(page, () => window.skylantern.params());
    assert.equal(params.tolerance, 3);
    assert.equal(await api(page, () => window.skylantern.canRedo()), false);
    await settle(page);
    assert.equal((await api(page, () => window.skylantern.panels())).View.rows.redo, 'no');
    await screenshot(page, 'keeping-undo.png');
    await context.close();
  });

  test('the parameters are in the address, and a shared link opens with them', { timeout: 400000 }, async () => {
    const { context, page } = await visit();
    assert.equal(new URL(page.url()).search, '', 'a fresh visit with the defaults has a plain address');
    await api(page, () => window.skylantern.setParams({ cut: 0.3, tolerance: 3 }));
    const query = new URL(page.url()).searchParams;
    assert.equal(query.get('cut'), '0.3');
    assert.equal(query.get('tolerance'), '3');
    await context.close();

    const shared = await visit('?cut=0.25&tolerance=3&sample=bell');
    const report = await api(shared.page, () => window.skylantern.report());
    assert.equal(report.file, 'bell');
    assert.equal(report.cut.height_fraction, 0.25);
    assert.equal(report.parameters.tolerance, 3);
    const params = await api(shared.page, () => window.skylantern.params());
    assert.equal(params.cut, 0.25);
    assert.equal(params.tolerance, 3);
    assert.equal(new URL(shared.page.url()).searchParams.get('sample'), 'bell');
    await screenshot(shared.page, 'keeping-shared-link.png');
    await shared.context.close();
  });

  test('the last session comes back on reload; a model too large to keep leaves its parameters', { timeout: 500000 }, async () => {
    const { context, page } = await visit();
    await api(page, (text) => window.skylantern.load('cube.obj', new TextEncoder().encode(text)), cubeObj);
    await api(page, () => window.skylantern.setParams({ tabMm: 12 }));
    assert.equal((await api(page, () => window.skylantern.report())).file, 'cube.obj');
    await page.reload();
    await page.evaluate(() => window.skylantern.ready);
    await waitForIdle(page, 170000);
    let report = await api(page, () => window.skylantern.report());
    assert.equal(report.file, 'cube.obj');
    assert.equal(report.parameters.tabMm, 12);
    assert.equal((await api(page, () => window.skylantern.params())).tabMm, 12);
    assert.match(await page.locator('#notice').innerText(), /Restored your last session: cube\.obj/);

    // 40 MB of comments around a cube: designable, but larger than the session keeps (32 MB).
    const size = await api(page, async (text) => {
      const filler = ('#' + ' comment'.repeat(124) + '\n').repeat(40 * 1024);
      const bytes = new TextEncoder().encode(filler + text);
      await window.skylantern.load('big-cube.obj', bytes);
      return bytes.length;
    }, cubeObj);
    assert.ok(size > 32 * 1024 * 1024, `the big model is only ${size} bytes`);
    await api(page, () => window.skylantern.setParams({ tabMm: 11 }));
    assert.equal((await api(page, () => window.skylantern.report())).file, 'big-cube.obj');
    await page.reload();
    await page.evaluate(() => window.skylantern.ready);
    await waitForIdle(page, 170000);
    report = await api(page, () => window.skylantern.report());
    assert.equal(report.file, 'classic');
    assert.equal(report.parameters.tabMm, 11);
    const note = await page.locator('#notice').innerText();
    assert.match(note, /big-cube\.obj \(\d+ MB\), was too large to keep/);
    await screenshot(page, 'keeping-too-large-to-keep.png');
    await context.close();
  });

  test('a project saved with its model and parameters opens again elsewhere', { skip: noTestdata, timeout: 500000 }, async () => {
    const { context, page } = await visit();
    const files = ['good/assimp/BoxTextured-glTF/BoxTextured.gltf', 'good/assimp/BoxTextured-glTF/BoxTextured0.bin'];
    await page.setInputFiles('#file-input', files.map((file) => path.join(testdata, file)));
    let state = await waitForStage(page, 'BoxTextured.gltf', 170000);
    assert.equal(state.stage, 'done', state.error);
    await api(page, () => window.skylantern.setParams({ tabMm: 9, tolerance: 4 }));
    // Save project, with the mouse, in the Model panel.
    let panels = await api(page, () => window.skylantern.panels());
    await page.mouse.click(...centreOf(panels.Model.widgets.header));
    await settle(page);
    await settle(page);
    panels = await api(page, () => window.skylantern.panels());
    const [download] = await Promise.all([page.waitForEvent('download'),
      page.mouse.click(...centreOf(panels.Model.widgets['Save project']))]);
    assert.equal(download.suggestedFilename(), 'BoxTextured.skylantern');
    const saved = path.join(outputDir, 'BoxTextured.skylantern');
    await download.saveAs(saved);
    assert.deepEqual([...fs.readFileSync(saved).subarray(0, 4)], [0x50, 0x4b, 0x03, 0x04]);
    await context.close();

    const other = await visit();
    await other.page.setInputFiles('#file-input', saved);
    state = await waitForStage(other.page, 'BoxTextured.gltf', 170000);
    assert.equal(state.stage, 'done', state.error);
    const report = await api(other.page, () => window.skylantern.report());
    assert.equal(report.file, 'BoxTextured.gltf');
    assert.equal(report.input.format, 'gltf');
    assert.equal(report.parameters.tabMm, 9);
    assert.equal(report.parameters.tolerance, 4);
    // A damaged project says so and keeps the design.
    const failure = await api(other.page, () => window.skylantern.load('broken.skylantern', new Uint8Array([1, 2, 3]))
      .then(() => 'opened', (error) => error.message));
    assert.match(failure, /not a project/);
    assert.equal((await api(other.page, () => window.skylantern.report())).file, 'BoxTextured.gltf');
    await other.context.close();
  });

  test('a file too large for the page, and a worker that dies, each say so and keep the design', { timeout: 400000 }, async () => {
    const { context, page } = await visit();
    const before = await api(page, () => window.skylantern.report());
    // 200 MB (a sparse file: nothing is written): refused before it is read.
    const huge = path.join(outputDir, 'huge.stl');
    fs.writeFileSync(huge, '');
    fs.truncateSync(huge, 200 * 1024 * 1024);
    await page.setInputFiles('#file-input', huge);
    let state = await waitForStage(page, 'huge.stl');
    fs.rmSync(huge);
    assert.equal(state.stage, 'error');
    assert.match(state.error, /huge\.stl is 200 MB, too large for the page/);
    assert.deepEqual(await api(page, () => window.skylantern.report()), before);
    let panels = await api(page, () => window.skylantern.panels());
    assert.equal(panels.Error.rows.message, state.error);
    await screenshot(page, 'limits-too-large.png');

    // The worker dies the way an out-of-memory abort kills it (an uncaught RuntimeError as a job arrives).
    const [worker] = page.workers();
    assert.ok(worker, 'no design worker');
    await worker.evaluate(() => {
      self.onmessage = () => {
        throw new WebAssembly.RuntimeError('Aborted(Cannot enlarge memory arrays to size 2147549184 bytes (OOM))');
      };
    });
    const failure = await api(page, () => window.skylantern.setParams({ tolerance: 5 }).then(() => 'designed', (error) => error.message));
    assert.match(failure, /ran out of memory designing classic.*2 GB/);
    state = await api(page, () => window.skylantern.state());
    assert.equal(state.stage, 'error');
    assert.deepEqual(await api(page, () => window.skylantern.report()), before);
    await settle(page);
    panels = await api(page, () => window.skylantern.panels());
    assert.match(panels.Status.rows.line, /Still showing classic/);
    await screenshot(page, 'limits-worker-died.png');
    // A new worker takes the next design, of the same model.
    const report = await api(page, () => window.skylantern.setParams({ tolerance: 4 }));
    assert.equal(report.file, 'classic');
    assert.equal(report.parameters.tolerance, 4);
    await context.close();
  });

  test('no console errors', () => {
    assert.deepEqual(consoleErrors, []);
  });
});
