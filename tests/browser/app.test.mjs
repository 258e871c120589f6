// End-to-end test of the web app in headless Chromium (Debian's /usr/bin/chromium, driven by playwright-core):
// serves build/web on 127.0.0.1, opens the page, and checks what a visitor sees and what window.skylantern
// answers — the sample at start-up, real test meshes chosen through #file-input, a bad file that must show an
// error and keep the model, and that the page stays on its own host with a clean console.
// Run: node --test tests/browser/ (after scripts/build web). Screenshots go to test-output/.
import { after, before, describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { decodePng } from './png.mjs';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const webDir = path.join(root, 'build/web');
const testdata = path.resolve(root, '../shared/testdata');
const outputDir = path.join(root, 'test-output');
const hasTestdata = fs.existsSync(path.join(testdata, 'MANIFEST.tsv'));
const noTestdata = hasTestdata ? false : `the shared test meshes are not at ${testdata}`;

// TOOLCHAIN.md: WebGL2 in headless Chromium comes from SwiftShader through ANGLE. Playwright adds --headless
// and gives every launch a fresh temporary profile (it refuses --user-data-dir in args).
const chromiumFlags = ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-gpu',
  '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update',
  '--disable-sync'];
const viewport = { width: 1280, height: 800 };

// Expected counts from the manifest's independent parser (welded vertices, triangles).
function manifestEntry(file) {
  const lines = fs.readFileSync(path.join(testdata, 'MANIFEST.tsv'), 'utf8').trim().split('\n');
  const header = lines[0].split('\t');
  const line = lines.find((candidate) => candidate.startsWith(file + '\t'));
  assert.ok(line, `${file} is not in MANIFEST.tsv`);
  const cells = line.split('\t');
  return Object.fromEntries(header.map((name, index) => [name, cells[index]]));
}

function freePort() {
  return new Promise((resolve, reject) => {
    const server = net.createServer();
    server.once('error', reject);
    server.listen(0, '127.0.0.1', () => {
      const { port } = server.address();
      server.close(() => resolve(port));
    });
  });
}

async function waitForServer(url, serverProcess) {
  for (let attempt = 0; attempt < 100; ++attempt) {
    if (serverProcess.exitCode !== null) throw new Error(`scripts/serve exited with ${serverProcess.exitCode}`);
    try {
      const response = await fetch(url);
      if (response.ok) return;
    } catch {
      // not listening yet
    }
    await new Promise((resolve) => setTimeout(resolve, 100));
  }
  throw new Error(`nothing answered at ${url}`);
}

// The lantern's paper colour, lit or in shadow: orange (red over green over blue). The night-blue
// background and the grey-blue panels never pass.
function isPaper([red, green, blue]) {
  return red > 60 && red - green > 15 && green - blue > 10;
}

function paperFraction(image, centreX, centreY, halfSize) {
  let paper = 0;
  let total = 0;
  for (let y = centreY - halfSize; y <= centreY + halfSize; ++y) {
    for (let x = centreX - halfSize; x <= centreX + halfSize; ++x) {
      total += 1;
      if (isPaper(image.pixel(x, y))) paper += 1;
    }
  }
  return paper / total;
}

function paperPixels(image) {
  let count = 0;
  for (let y = 0; y < image.height; y += 2) {
    for (let x = 0; x < image.width; x += 2) if (isPaper(image.pixel(x, y))) count += 1;
  }
  return count * 4;
}

function distinctColours(image) {
  const colours = new Set();
  for (let y = 0; y < image.height; y += 4) {
    for (let x = 0; x < image.width; x += 4) colours.add(image.pixel(x, y).join(','));
  }
  return colours.size;
}

async function screenshot(page, name) {
  const file = path.join(outputDir, name);
  await page.screenshot({ path: file });
  return decodePng(fs.readFileSync(file));
}

// ImGui draws on the next animation frame; two frames make sure the last change is on screen.
async function settle(page) {
  await page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve))));
}

async function waitForStage(page, file) {
  await page.waitForFunction((name) => {
    const state = window.skylantern.state();
    return state.file === name && (state.stage === 'done' || state.stage === 'error');
  }, file, { timeout: 30000 });
  await settle(page);
  return page.evaluate(() => window.skylantern.state());
}

describe('skylantern web app', () => {
  let server;
  let browser;
  let page;
  let baseUrl;
  const consoleErrors = [];
  const requests = [];

  before(async () => {
    assert.ok(fs.existsSync(path.join(webDir, 'skylantern_app.js')),
      `${webDir}/skylantern_app.js is missing: run scripts/build web first`);
    fs.mkdirSync(outputDir, { recursive: true });
    const port = await freePort();
    baseUrl = `http://127.0.0.1:${port}/`;
    server = spawn('python3', [path.join(root, 'scripts/serve'), webDir, String(port)], {
      env: { ...process.env, SKY_SERVE_QUIET: '1' },
      stdio: ['ignore', 'ignore', 'inherit'],
    });
    await waitForServer(baseUrl, server);
    browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: chromiumFlags });
    const context = await browser.newContext({ viewport, deviceScaleFactor: 1, acceptDownloads: true });
    page = await context.newPage();
    page.on('console', (message) => {
      if (message.type() === 'error') consoleErrors.push(message.text());
    });
    page.on('pageerror', (error) => consoleErrors.push(`uncaught: ${error.message}`));
    page.on('request', (request) => requests.push(request.url()));
  });

  after(async () => {
    await browser?.close();
    server?.kill();
  });

  test('the page loads, skylantern.ready resolves and the sample is shown', async (t) => {
    await page.goto(baseUrl);
    await page.evaluate(() => window.skylantern.ready);
    await settle(page);
    const shownAfter = await page.evaluate(() => window.skylantern.timings.sampleShownMs);
    t.diagnostic(`sample shown ${Math.round(shownAfter)} ms after navigation start`);

    const state = await page.evaluate(() => window.skylantern.state());
    assert.deepEqual(state, { file: 'classic', stage: 'done', progress: 1, error: null });
    const report = await page.evaluate(() => window.skylantern.report());
    assert.equal(report.file, 'classic');
    assert.equal(report.closed, true);
    assert.equal(report.genus, 0);
    assert.ok(report.triangles >= 4000 && report.triangles <= 10000, `sample triangles ${report.triangles}`);

    const image = await screenshot(page, 'sample.png');
    assert.equal(image.width, viewport.width);
    assert.ok(distinctColours(image) > 200, 'the canvas looks blank');
    const centre = paperFraction(image, viewport.width / 2, viewport.height / 2, 20);
    assert.ok(centre > 0.9, `only ${(100 * centre).toFixed(0)}% of the centre is lantern-coloured`);
    // The lantern fills a good part of the view (fit-to-view) without spilling out of it.
    const area = paperPixels(image) / (viewport.width * viewport.height);
    assert.ok(area > 0.1 && area < 0.6, `the lantern covers ${(100 * area).toFixed(0)}% of the view`);
  });

  test('the Model panel shows the sample\'s report on screen', async () => {
    const panels = await page.evaluate(() => window.skylantern.panels());
    const report = await page.evaluate(() => window.skylantern.report());
    const model = panels.Model;
    assert.ok(model, 'no Model panel was drawn');
    assert.equal(model.rows.file, 'classic');
    assert.equal(model.rows.vertices, String(report.vertices));
    assert.equal(model.rows.triangles, String(report.triangles));
    assert.equal(model.rows.closed, 'yes');
    const [x, y, width, height] = model.rect;
    assert.ok(x >= 0 && y >= 0 && x + width <= viewport.width && y + height <= viewport.height,
      `Model panel off screen: ${model.rect}`);
    assert.match(panels.Status.rows.line, /classic: \d+ vertices, \d+ triangles/);
  });

  test('the canvas is sized in device pixels and follows the window', async () => {
    const sizes = await page.evaluate(() => {
      const canvas = document.getElementById('canvas');
      return { width: canvas.width, height: canvas.height, cssWidth: canvas.clientWidth, cssHeight: canvas.clientHeight };
    });
    assert.deepEqual(sizes, { width: 1280, height: 800, cssWidth: 1280, cssHeight: 800 });
    await page.setViewportSize({ width: 900, height: 700 });
    await settle(page);
    const resized = await page.evaluate(() => [document.getElementById('canvas').width, document.getElementById('canvas').height]);
    assert.deepEqual(resized, [900, 700]);
    await page.setViewportSize(viewport);
    await settle(page);
  });

  test('dragging orbits and the wheel zooms', async () => {
    const before = await screenshot(page, 'orbit-before.png');
    const centreX = viewport.width / 2 + 150;
    const centreY = viewport.height / 2;
    await page.mouse.move(centreX, centreY);
    await page.mouse.down();
    for (let step = 1; step <= 10; ++step) await page.mouse.move(centreX + 15 * step, centreY + 6 * step);
    await page.mouse.up();
    await settle(page);
    const orbited = await screenshot(page, 'orbit-after.png');
    let changed = 0;
    for (let y = 100; y < 700; y += 5) {
      for (let x = 400; x < 900; x += 5) if (before.pixel(x, y).join() !== orbited.pixel(x, y).join()) changed += 1;
    }
    assert.ok(changed > 500, `dragging changed only ${changed} sampled pixels`);

    const areaBefore = paperPixels(orbited);
    await page.mouse.move(centreX, centreY);
    for (let notch = 0; notch < 5; ++notch) {
      await page.mouse.wheel(0, 120);  // away from the screen: zoom out
      await settle(page);
    }
    const zoomedOut = await screenshot(page, 'zoomed-out.png');
    assert.ok(paperPixels(zoomedOut) < 0.8 * areaBefore,
      `zooming out did not shrink the lantern (${paperPixels(zoomedOut)} vs ${areaBefore} pixels)`);
  });

  test('penguin.obj chosen through #file-input shows its counts', { skip: noTestdata }, async () => {
    const expected = manifestEntry('good/odedstein-meshes/penguin.obj');
    await page.setInputFiles('#file-input', path.join(testdata, 'good/odedstein-meshes/penguin.obj'));
    const state = await waitForStage(page, 'penguin.obj');
    assert.deepEqual(state, { file: 'penguin.obj', stage: 'done', progress: 1, error: null });
    const report = await page.evaluate(() => window.skylantern.report());
    assert.equal(report.file, 'penguin.obj');
    assert.equal(report.format, 'obj');
    assert.equal(report.vertices, Number(expected.welded_vertices));
    assert.equal(report.triangles, Number(expected.triangles));
    assert.equal(report.components, Number(expected.components));
    assert.equal(report.genus, Number(expected.genus));
    assert.equal(report.closed, true);
    assert.equal(report.manifold, true);

    const panels = await page.evaluate(() => window.skylantern.panels());
    assert.equal(panels.Model.rows.file, 'penguin.obj');
    assert.equal(panels.Model.rows.vertices, expected.welded_vertices);
    assert.equal(panels.Model.rows.triangles, expected.triangles);
    assert.equal(panels.Model.rows.genus, expected.genus);
    assert.equal(panels.Model.rows['up guess'], report.up_guess);
    assert.equal(panels.Error, undefined);

    const image = await screenshot(page, 'penguin.png');
    assert.ok(paperFraction(image, viewport.width / 2, viewport.height / 2, 10) > 0.9,
      'the penguin is not in the centre of the view');
  });

  test('Duck.glb chosen through #file-input shows its counts', { skip: noTestdata }, async () => {
    const expected = manifestEntry('good/trimesh/Duck.glb');
    await page.setInputFiles('#file-input', path.join(testdata, 'good/trimesh/Duck.glb'));
    const state = await waitForStage(page, 'Duck.glb');
    assert.equal(state.stage, 'done', state.error);
    const report = await page.evaluate(() => window.skylantern.report());
    assert.equal(report.format, 'glb');
    assert.equal(report.vertices, Number(expected.welded_vertices));
    assert.equal(report.triangles, Number(expected.triangles));
    assert.equal(report.closed, true);
    assert.equal(report.up_guess, '+y');  // glTF is +Y up by specification
    const panels = await page.evaluate(() => window.skylantern.panels());
    assert.equal(panels.Model.rows.file, 'Duck.glb');
    assert.equal(panels.Model.rows.vertices, expected.welded_vertices);
    assert.equal(panels.Model.rows.triangles, expected.triangles);
    const image = await screenshot(page, 'duck.png');
    assert.ok(paperFraction(image, viewport.width / 2, viewport.height / 2, 10) > 0.9,
      'the duck is not in the centre of the view');
  });

  test('an empty .obj shows an error in words and keeps the previous model', { skip: noTestdata }, async () => {
    const before = await page.evaluate(() => window.skylantern.report());
    await page.setInputFiles('#file-input', path.join(testdata, 'bad/assimp/invalid/empty.obj'));
    const state = await waitForStage(page, 'empty.obj');
    assert.equal(state.stage, 'error');
    assert.ok(typeof state.error === 'string' && state.error.length > 20, `error message: ${state.error}`);
    assert.deepEqual(await page.evaluate(() => window.skylantern.report()), before);

    const panels = await page.evaluate(() => window.skylantern.panels());
    assert.ok(panels.Error, 'no error box was drawn');
    assert.equal(panels.Error.rows.message, state.error);
    assert.equal(panels.Error.rows.file, 'empty.obj');
    assert.equal(panels.Model.rows.file, before.file);
    assert.match(panels.Status.rows.line, /empty\.obj.*still showing/);

    const image = await screenshot(page, 'empty-obj-error.png');
    assert.ok(paperFraction(image, viewport.width / 2, viewport.height / 2, 10) > 0.9,
      'the previous model is no longer shown');
    // The error box's border is drawn in its red, down its left edge.
    const [x, y, , height] = panels.Error.rect;
    const edge = [-1, 0, 1, 2].map((dx) => image.pixel(Math.round(x) + dx, Math.round(y + height / 2)));
    assert.ok(edge.some(([red, green]) => red > 200 && green < 150), `error box edge colours ${edge.join(' | ')}`);
  });

  test('skylantern.load resolves with the report, or rejects with the message', async () => {
    const failure = await page.evaluate(() =>
      window.skylantern.load('nothing.obj', new Uint8Array(0)).then(() => 'resolved', (error) => error.message));
    const state = await page.evaluate(() => window.skylantern.state());
    assert.equal(state.stage, 'error');
    assert.equal(failure, state.error);

    const cube = 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n' +
      'f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n';
    const report = await page.evaluate((text) =>
      window.skylantern.load('cube.obj', new TextEncoder().encode(text)), cube);
    assert.equal(report.file, 'cube.obj');
    assert.equal(report.vertices, 8);
    assert.equal(report.triangles, 12);
    assert.equal(report.closed, true);
    assert.equal(report.genus, 0);
    assert.deepEqual(await page.evaluate(() => window.skylantern.state()),
      { file: 'cube.obj', stage: 'done', progress: 1, error: null });
    await settle(page);
    assert.equal((await page.evaluate(() => window.skylantern.panels())).Error, undefined);
  });

  test('a .gltf loads with its external .bin, by API and by choosing both files', { skip: noTestdata },
    async () => {
      const folder = path.join(testdata, 'good/assimp/BoxTextured-glTF');
      const expected = manifestEntry('good/assimp/BoxTextured-glTF/BoxTextured.gltf');
      const gltf = [...fs.readFileSync(path.join(folder, 'BoxTextured.gltf'))];
      const bin = [...fs.readFileSync(path.join(folder, 'BoxTextured0.bin'))];

      const missing = await page.evaluate((bytes) => window.skylantern.load('BoxTextured.gltf', new Uint8Array(bytes))
        .then(() => 'resolved', (error) => error.message), gltf);
      assert.match(missing, /BoxTextured0\.bin/);

      const report = await page.evaluate(([bytes, buffer]) => window.skylantern.load('BoxTextured.gltf',
        new Uint8Array(bytes), { sidecars: { 'BoxTextured0.bin': new Uint8Array(buffer) } }), [gltf, bin]);
      assert.equal(report.format, 'gltf');
      assert.equal(report.vertices, Number(expected.welded_vertices));
      assert.equal(report.triangles, Number(expected.triangles));
      assert.equal(report.closed, true);

      await page.evaluate(() => window.skylantern.load('cube.obj', new TextEncoder().encode('v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n')));
      await page.setInputFiles('#file-input', [path.join(folder, 'BoxTextured.gltf'), path.join(folder, 'BoxTextured0.bin')]);
      const state = await waitForStage(page, 'BoxTextured.gltf');
      assert.equal(state.stage, 'done', state.error);
      const panels = await page.evaluate(() => window.skylantern.panels());
      assert.equal(panels.Model.rows.file, 'BoxTextured.gltf');
      assert.equal(panels.Model.rows.vertices, expected.welded_vertices);
      await screenshot(page, 'box-gltf.png');
    });

  test('the panels\' buttons work with the mouse: Save report downloads, Open model opens the chooser', async () => {
    const centreOf = ([left, top, width, height]) => [left + width / 2, top + height / 2];
    const model = (await page.evaluate(() => window.skylantern.panels())).Model;
    const [download] = await Promise.all([
      page.waitForEvent('download'),
      page.mouse.click(...centreOf(model.widgets['Save report'])),
    ]);
    assert.equal(download.suggestedFilename(), 'report.json');
    const saved = JSON.parse(fs.readFileSync(await download.path(), 'utf8'));
    assert.equal(saved.file, model.rows.file);
    const [chooser] = await Promise.all([
      page.waitForEvent('filechooser'),
      page.mouse.click(...centreOf(model.widgets['Open model...'])),
    ]);
    assert.equal(chooser.isMultiple(), true);
    await chooser.setFiles([]);
  });

  test('skylantern.download saves the report as a file', async () => {
    const [download] = await Promise.all([
      page.waitForEvent('download'),
      page.evaluate(() => window.skylantern.download('report')),
    ]);
    assert.equal(download.suggestedFilename(), 'report.json');
    const saved = JSON.parse(fs.readFileSync(await download.path(), 'utf8'));
    assert.deepEqual(saved, await page.evaluate(() => window.skylantern.report()));
    const refusal = await page.evaluate(() => {
      try {
        window.skylantern.exportFile('pdf');
        return 'exported';
      } catch (error) {
        return error.message;
      }
    });
    assert.match(refusal, /cannot export 'pdf'/);
  });

  test('a high-DPI screen gets a framebuffer at its pixel ratio', async () => {
    const context = await browser.newContext({ viewport: { width: 800, height: 600 }, deviceScaleFactor: 2 });
    const sharp = await context.newPage();
    sharp.on('console', (message) => {
      if (message.type() === 'error') consoleErrors.push(message.text());
    });
    sharp.on('request', (request) => requests.push(request.url()));
    await sharp.goto(baseUrl);
    await sharp.evaluate(() => window.skylantern.ready);
    await settle(sharp);
    const size = await sharp.evaluate(() => [document.getElementById('canvas').width, document.getElementById('canvas').height]);
    assert.deepEqual(size, [1600, 1200]);
    const panels = await sharp.evaluate(() => window.skylantern.panels());
    // Panels are laid out in CSS pixels, so they keep their size on screen.
    assert.ok(panels.Model.rect[2] > 250 && panels.Model.rect[2] < 400, `Model panel width ${panels.Model.rect[2]}`);
    const image = await screenshot(sharp, 'sample-dpr2.png');
    assert.equal(image.width, 1600);
    assert.ok(paperFraction(image, 800, 600, 20) > 0.9, 'the sample is not in the centre at pixel ratio 2');
    await context.close();
  });

  test('touch: one finger orbits, two fingers pinch to zoom, a tap works the panels', async () => {
    const context = await browser.newContext({ viewport: { width: 800, height: 600 }, hasTouch: true });
    const phone = await context.newPage();
    phone.on('console', (message) => {
      if (message.type() === 'error') consoleErrors.push(message.text());
    });
    phone.on('pageerror', (error) => consoleErrors.push(`uncaught: ${error.message}`));
    phone.on('request', (request) => requests.push(request.url()));
    await phone.goto(baseUrl);
    await phone.evaluate(() => window.skylantern.ready);
    await settle(phone);
    const touch = await context.newCDPSession(phone);
    const gesture = async (steps) => {
      for (const [type, points] of steps) {
        await touch.send('Input.dispatchTouchEvent', { type, touchPoints: points.map(([x, y], id) => ({ x, y, id })) });
        await settle(phone);
      }
    };

    const start = await screenshot(phone, 'touch-start.png');
    const swipe = [['touchStart', [[500, 300]]]];
    for (let step = 1; step <= 8; ++step) swipe.push(['touchMove', [[500 + 20 * step, 300]]]);
    swipe.push(['touchEnd', []]);
    await gesture(swipe);
    const orbited = await screenshot(phone, 'touch-orbit.png');
    let changed = 0;
    for (let y = 100; y < 500; y += 5) {
      for (let x = 350; x < 750; x += 5) if (start.pixel(x, y).join() !== orbited.pixel(x, y).join()) changed += 1;
    }
    assert.ok(changed > 300, `a one-finger swipe changed only ${changed} sampled pixels`);

    // Fingers 100 px apart spread to 160 px: the lantern should grow by about that ratio.
    const pinch = [['touchStart', [[460, 300], [560, 300]]]];
    for (let step = 1; step <= 6; ++step) pinch.push(['touchMove', [[460 - 5 * step, 300], [560 + 5 * step, 300]]]);
    pinch.push(['touchEnd', []]);
    await gesture(pinch);
    const zoomed = await screenshot(phone, 'touch-pinch.png');
    assert.ok(paperPixels(zoomed) > 1.2 * paperPixels(orbited),
      `spreading two fingers did not zoom in (${paperPixels(zoomed)} vs ${paperPixels(orbited)} lantern pixels)`);

    // A tap on the View panel's "Edges" check box toggles it, and does not move the camera.
    const view = (await phone.evaluate(() => window.skylantern.panels())).View;
    assert.equal(view.rows.edges, 'yes');
    const beforeTap = await screenshot(phone, 'touch-before-tap.png');
    const [left, top, width, height] = view.widgets.Edges;
    await gesture([['touchStart', [[left + width / 2, top + height / 2]]], ['touchEnd', []]]);
    await settle(phone);
    const tapped = (await phone.evaluate(() => window.skylantern.panels())).View;
    assert.equal(tapped.rows.edges, 'no', 'tapping the Edges check box did not toggle it');
    const afterTap = await screenshot(phone, 'touch-after-tap.png');
    assert.ok(paperPixels(afterTap) > 0.9 * paperPixels(beforeTap), 'the tap moved the camera');
    await context.close();
  });

  test('no console errors, no request to another host', () => {
    assert.deepEqual(consoleErrors, []);
    assert.ok(requests.length > 0);
    const foreign = requests.filter((url) => {
      const parsed = new URL(url);
      return !(parsed.protocol === 'data:' || parsed.protocol === 'blob:' || parsed.hostname === '127.0.0.1');
    });
    assert.deepEqual(foreign, []);
  });
});
