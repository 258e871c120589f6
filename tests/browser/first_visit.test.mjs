// A first visit, as issue 7's "done means" asks: open the page, choose spot.obj through the file input,
// follow the panels Model → Cut → Shape → Pieces → Flight → Pattern → Export by clicking their headers, and
// press the Export panel's PDF button, as a person would (the mouse on the canvas, no window.skylantern
// calls to drive it). A screenshot of each step goes to test-output/first-visit-*.png; the test checks that
// each panel opened, that the status line says what to do next, and that the download is a PDF.
import { after, before, describe, test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { centreOf, noTestdata, outputDir, screenshot, settle, startApp, testdata, waitForIdle, waitForStage } from './harness.mjs';

const viewport = { width: 1366, height: 768 };

// A widget the panel drew lies inside the panel's rectangle: on screen, not scrolled away or cut off.
function assertInside(panel, widget, what) {
  const [left, top, width, height] = panel.rect;
  const [x, y, w, h] = panel.widgets[widget];
  assert.ok(x >= left && y >= top && x + w <= left + width + 0.5 && y + h <= top + height + 0.5,
    `${what}: ${widget} at [${[x, y, w, h].map(Math.round)}] is outside its panel [${panel.rect.map(Math.round)}]`);
}

// What a first visitor sees in each panel must fit it: the Up choice above the model's notes, the buttons
// and the Flight legend inside the panel's edge, the print choice in Pattern.
async function checkPanelLayout(panels, name, what) {
  const now = await panels();
  if (name === 'Model') {
    assertInside(now.Model, 'Up axis', what);
    assertInside(now.Model, 'Save report', what);
  } else if (name === 'Pattern') {
    assertInside(now.Pattern, 'Template', what);
    assertInside(now.Pattern, 'Print on the page', what);
  } else if (name === 'Export') {
    for (const button of ['PDF', 'DXF', 'pattern.json', 'Lantern OBJ', 'Optimized OBJ', 'report.json']) assertInside(now.Export, button, what);
  }
}

describe('a first visit', { skip: noTestdata }, () => {
  let app;
  let page;
  const panels = () => page.evaluate(() => window.skylantern.panels());

  before(async () => {
    app = await startApp();
    page = await (await app.browser.newContext({ viewport, deviceScaleFactor: 1, acceptDownloads: true })).newPage();
  });

  after(async () => {
    await app?.close();
  });

  test('spot.obj from the file input to a downloaded PDF, through every panel', { timeout: 400000 }, async (t) => {
    await page.goto(app.baseUrl);
    await page.evaluate(() => window.skylantern.ready);
    await settle(page);
    await screenshot(page, 'first-visit-1-start.png');
    let status = (await panels()).Status.rows.line;
    t.diagnostic(`start: ${status}`);
    assert.match(status, /Next:/, 'the status line does not say what to do next');

    await page.setInputFiles('#file-input', path.join(testdata, 'good/odedstein-meshes/spot.obj'));
    await page.waitForFunction(() => window.skylantern.state().file === 'spot.obj' && window.skylantern.panels().Status?.rows.stage,
      null, { timeout: 60000, polling: 100 });
    await screenshot(page, 'first-visit-2-designing.png');
    t.diagnostic(`designing: ${(await panels()).Status.rows.line}`);
    await page.waitForFunction(() => {
      const state = window.skylantern.state();
      return state.file === 'spot.obj' && (state.stage === 'done' || state.stage === 'error');
    }, null, { timeout: 300000, polling: 250 });
    assert.equal((await page.evaluate(() => window.skylantern.state())).stage, 'done');
    await settle(page);
    await screenshot(page, 'first-visit-3-designed.png');

    const order = ['Model', 'Cut', 'Shape', 'Pieces', 'Flight', 'Pattern', 'Export'];
    // Where a header is once the column has stopped moving (opening a panel moves the ones below it).
    const settledHeader = async (name) => {
      let last = null;
      for (let attempt = 0; attempt < 20; ++attempt) {
        await settle(page);
        const rect = (await panels())[name].widgets.header;
        if (last && rect.every((value, index) => value === last[index])) return rect;
        last = rect;
      }
      return last;
    };
    for (const [index, name] of order.entries()) {
      await page.mouse.click(...centreOf(await settledHeader(name)));
      for (let frame = 0; frame < 3; ++frame) await settle(page);
      const now = await panels();
      assert.equal(now.active.rows.panel, index, `clicking ${name}'s header did not open it`);
      if (name === 'Export') {
        await page.waitForFunction(() => window.skylantern.panels().View.rows.printed === 'yes', null, { timeout: 60000 });
        for (let frame = 0; frame < 3; ++frame) await settle(page);
      }
      await screenshot(page, `first-visit-${4 + index}-${name.toLowerCase()}.png`);
      await checkPanelLayout(panels, name, `at ${viewport.width}x${viewport.height}`);
      const line = (await panels()).Status.rows.line;
      t.diagnostic(`${name}: ${line}`);
      // The status line leads on: the next panel, and on the last one the PDF.
      const next = index + 1 < order.length ? `Next: open ${order[index + 1]}` : 'Next: press PDF';
      assert.ok(line.includes(next), `on ${name} the status line says "${line}", not "${next} ..."`);
    }

    const exportPanel = (await panels()).Export;
    assert.ok(exportPanel.widgets.PDF, 'the Export panel has no PDF button');
    const downloading = page.waitForEvent('download', { timeout: 60000 });
    await page.mouse.click(...centreOf(exportPanel.widgets.PDF));
    const download = await downloading;
    const file = path.join(outputDir, 'first-visit-' + download.suggestedFilename());
    await download.saveAs(file);
    const bytes = fs.readFileSync(file);
    assert.equal(bytes.subarray(0, 5).toString('latin1'), '%PDF-');
    status = (await panels()).Status.rows.line;
    t.diagnostic(`downloaded ${download.suggestedFilename()} (${bytes.length} bytes); status: ${status}`);
    await screenshot(page, 'first-visit-11-downloaded.png');
  });
});

// The same panels on a projector (1920 x 1080), spot.obj designed: screenshots projector-*.png.
describe('on a projector', { skip: noTestdata }, () => {
  let app;
  let page;
  const projector = { width: 1920, height: 1080 };
  const panels = () => page.evaluate(() => window.skylantern.panels());

  before(async () => {
    app = await startApp();
    page = await (await app.browser.newContext({ viewport: projector, deviceScaleFactor: 1 })).newPage();
  });

  after(async () => {
    await app?.close();
  });

  test('spot.obj\'s panels fit a 1920 x 1080 screen', { timeout: 400000 }, async () => {
    await page.goto(app.baseUrl);
    await page.evaluate(() => window.skylantern.ready);
    await page.setInputFiles('#file-input', path.join(testdata, 'good/odedstein-meshes/spot.obj'));
    assert.equal((await waitForStage(page, 'spot.obj', 300000)).stage, 'done');
    for (const name of ['Model', 'Flight', 'Pattern', 'Export']) {
      let rect = null;
      for (let attempt = 0; attempt < 20; ++attempt) {
        await settle(page);
        const next = (await panels())[name].widgets.header;
        if (rect && next.every((value, index) => value === rect[index])) break;
        rect = next;
      }
      await page.mouse.click(...centreOf(rect));
      for (let frame = 0; frame < 4; ++frame) await settle(page);
      assert.equal((await panels()).active.rows.panel, ['Model', 'Cut', 'Shape', 'Pieces', 'Flight', 'Pattern', 'Export'].indexOf(name));
      await screenshot(page, `projector-${name.toLowerCase()}.png`);
      await checkPanelLayout(panels, name, 'at 1920x1080');
      if (name === 'Pattern') {
        // The other way to print: straight on A4 tissue, a direct print on A4 sheets.
        assert.equal((await panels()).Pattern.rows.printing, 'template');
        await page.mouse.click(...centreOf((await panels()).Pattern.widgets['Print on the page']));
        await page.waitForFunction(() => window.skylantern.busy(), null, { timeout: 10000, polling: 50 });
        await waitForIdle(page, 300000);
        const report = await page.evaluate(() => window.skylantern.report());
        assert.equal(report.pattern.print_mode, 'direct');
        assert.equal((await page.evaluate(() => window.skylantern.params())).sheet, 'a4');
        assert.equal((await panels()).Pattern.rows.printing, 'on the page');
        await screenshot(page, 'projector-pattern-direct.png');
      }
    }
  });
});
