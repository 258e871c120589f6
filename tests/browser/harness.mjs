// What every browser test file needs: where things are, the page served on 127.0.0.1 by scripts/serve,
// headless Debian Chromium launched by playwright-core with the flags that give WebGL2 (TOOLCHAIN.md), and
// waiting for the app (its frames, a design's end).
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { decodePng } from './png.mjs';

export const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
// The built page: build/web, or the folder SKY_WEB_DIR names (a build of one's own, e.g. build/h-app-web).
export const webDir = process.env.SKY_WEB_DIR ? path.resolve(root, process.env.SKY_WEB_DIR) : path.join(root, 'build/web');
export const testdata = path.resolve(root, '../shared/testdata');
export const outputDir = path.join(root, 'test-output');
export const hasTestdata = fs.existsSync(path.join(testdata, 'MANIFEST.tsv'));
export const noTestdata = hasTestdata ? false : `the shared test meshes are not at ${testdata}`;

// TOOLCHAIN.md: WebGL2 in headless Chromium comes from SwiftShader through ANGLE. Playwright adds --headless
// and gives every launch a fresh temporary profile (it refuses --user-data-dir in args).
export const chromiumFlags = ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-gpu',
  '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update',
  '--disable-sync'];

// Features of the browser's own UI turned off: Chromium 156's omnibox popup is a WebUI page that a new window
// loads at once in a renderer of its own (a whole core for the first 5-6 s, traced), which on two cores took
// the processor from the page starting beside it; a visitor's browser made it long before they opened the page.
export const disabledFeatures = ['PreloadTopChromeWebUI', 'WebUIOmniboxPopup', 'WebUIOmniboxFullPopup',
  'WebUIOmniboxAimPopup'];

// Chromium reads only the last --disable-features, and Playwright passes its own list: ours joins that list,
// read from the command line of a first launch (Playwright does not publish its defaults).
async function launchChromium() {
  const options = { executablePath: '/usr/bin/chromium', headless: true, args: chromiumFlags };
  const probe = await chromium.launchServer(options);
  const spawned = probe.process().spawnargs;
  await probe.close();
  const defaults = spawned.filter((arg) => arg.startsWith('--disable-features='));
  const features = new Set(defaults.flatMap((arg) => arg.slice('--disable-features='.length).split(',')));
  for (const feature of disabledFeatures) features.add(feature);
  return chromium.launch({ ...options, ignoreDefaultArgs: defaults,
    args: [...chromiumFlags, '--disable-features=' + [...features].filter(Boolean).join(',')] });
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

// Serves build/web and starts Chromium: {baseUrl, browser, close()}.
export async function startApp() {
  assert.ok(fs.existsSync(path.join(webDir, 'skylantern_app.js')),
    `${webDir}/skylantern_app.js is missing: run scripts/build web first`);
  assert.ok(fs.existsSync(path.join(webDir, 'skylantern_core.js')),
    `${webDir}/skylantern_core.js (the design worker's module) is missing: run scripts/build web first`);
  fs.mkdirSync(outputDir, { recursive: true });
  const port = await freePort();
  const baseUrl = `http://127.0.0.1:${port}/`;
  const server = spawn('python3', [path.join(root, 'scripts/serve'), webDir, String(port)], {
    env: { ...process.env, SKY_SERVE_QUIET: '1' },
    stdio: ['ignore', 'ignore', 'inherit'],
  });
  await waitForServer(baseUrl, server);
  const browser = await launchChromium();
  return {
    baseUrl,
    browser,
    async close() {
      await browser.close();
      server.kill();
    },
  };
}

export async function screenshot(page, name) {
  const file = path.join(outputDir, name);
  await page.screenshot({ path: file });
  return decodePng(fs.readFileSync(file));
}

// ImGui draws on the next animation frame; two frames make sure the last change is on screen.
export async function settle(page) {
  await page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve))));
}

export async function waitForStage(page, file, timeout = 120000) {
  await page.waitForFunction((name) => {
    const state = window.skylantern.state();
    return state.file === name && (state.stage === 'done' || state.stage === 'error');
  }, file, { timeout, polling: 250 });
  await settle(page);
  return page.evaluate(() => window.skylantern.state());
}

// Waits until no design is under way (the page's own job, visible or in the background, has ended).
export async function waitForIdle(page, timeout = 120000) {
  await page.waitForFunction(() => !window.skylantern.busy(), null, { timeout, polling: 250 });
  await settle(page);
}

export const centreOf = ([left, top, width, height]) => [left + width / 2, top + height / 2];
