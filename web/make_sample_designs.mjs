// Build step: designs the generated samples with the default parameters, using the design worker's own
// module (skylantern_core.js) under node, and writes OUTDIR/NAME.design for the page to show at once on a
// first visit (the worker then makes the same design again in the background for its caches).
// NAME.design is a stored zip of what the view needs: scene.bin (design_scene.h) and report.json (what the
// page's report() returns); NAME.files, a zip of every output file (what the exports give), which the page
// fetches once the lantern is on screen.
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
  const bytes = zipSync(entries, { level: 0 });  // stored: the page unpacks it in a few milliseconds
  fs.writeFileSync(path.join(outDir, name + '.design'), bytes);
  const files = {};
  for (const fileName of answer.fileNames) {
    const file = session.file(fileName);
    if (!file.ok) {
      console.error(`error: the sample ${name}'s ${fileName} was not made: ${file.error}`);
      process.exit(1);
    }
    files[file.name] = file.bytes;
  }
  // Stored, like the design: deflating saved little (the PDF is compressed already) and inflating it took the
  // page's thread while the first lantern frames were drawn.
  const filesBytes = zipSync(files, { level: 0 });
  fs.writeFileSync(path.join(outDir, name + '.files'), filesBytes);
  session.delete();
  console.log(`${name}.design: ${(bytes.length / 1024).toFixed(0)} KB, ${name}.files: ` +
    `${(filesBytes.length / 1024).toFixed(0)} KB in ${Date.now() - started} ms`);
}
