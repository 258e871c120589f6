// Build step: designs the generated samples with the default parameters, using the design worker's own
// module (skylantern_core.js) under node, and writes OUTDIR/NAME.design for the page to show at once on a
// first visit (the worker then makes the same design again in the background for its caches).
// A .design is a stored zip: scene.bin (design_scene.h), report.json (what the page's report() returns),
// files/* (every output file, what the exports give).
// Usage: node --no-experimental-fetch make_sample_designs.mjs BUILD_DIR OUTDIR NAME...
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';

const [buildDir, outDir, ...names] = process.argv.slice(2);
if (!buildDir || !outDir || names.length === 0) {
  console.error('usage: make_sample_designs.mjs BUILD_DIR OUTDIR NAME...');
  process.exit(2);
}
const require = createRequire(path.join(path.resolve(buildDir), 'package.json'));
const createCore = require(path.resolve(buildDir, 'skylantern_core.js'));
const { zipSync } = require(path.resolve(buildDir, 'fflate.js'));
const core = await createCore({ wasmBinary: fs.readFileSync(path.join(buildDir, 'skylantern_core.wasm')) });
fs.mkdirSync(outDir, { recursive: true });

for (const name of names) {
  const started = Date.now();
  const session = new core.DesignSession();
  const answer = session.design({ sample: name, params: '{}' });
  if (!answer.ok) {
    console.error(`error: the sample ${name} did not design (${answer.stage}): ${answer.error}`);
    process.exit(1);
  }
  const entries = { 'scene.bin': answer.scene, 'report.json': new TextEncoder().encode(answer.report) };
  for (const file of answer.files) entries['files/' + file.name] = file.bytes;
  const bytes = zipSync(entries, { level: 0 });  // stored: the page unpacks it in a few milliseconds
  fs.writeFileSync(path.join(outDir, name + '.design'), bytes);
  session.delete();
  console.log(`${name}.design: ${(bytes.length / 1024).toFixed(0)} KB in ${Date.now() - started} ms`);
}
