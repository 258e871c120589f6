// The design worker: runs the whole pipeline (skylantern_core.js, the C++ core compiled to WebAssembly) off
// the page's thread, so the 3D view and the panels never freeze. Messages in: {id, params, name, bytes,
// sidecars} (a new model), {id, params, sample} (a generated sample) or {id, params} (the current model
// again). Messages out: {id, type: 'progress', stage, fraction}, then {id, type: 'done', report, scene, files}
// or {id, type: 'failed', error, kind, stage, modelKept}. The page cancels a job by ending this worker.
'use strict';

importScripts('skylantern_core.js');

let session = null;
const waiting = [];

createSkylanternCore({
  print: (text) => console.log(text),
  printErr: (text) => console.warn(text),
}).then((core) => {
  session = new core.DesignSession();
  postMessage({ type: 'ready' });
  while (waiting.length) handle(waiting.shift());
}, (error) => postMessage({ type: 'fatal', error: String(error) }));

function handle(job) {
  const started = performance.now();
  const request = { params: job.params, progress: (stage, fraction) => postMessage({ id: job.id, type: 'progress', stage, fraction }) };
  if (job.sample !== undefined) request.sample = job.sample;
  if (job.name !== undefined) {
    request.name = job.name;
    request.bytes = job.bytes;
    request.sidecars = job.sidecars || {};
  }
  const answer = session.design(request);
  const milliseconds = performance.now() - started;
  if (!answer.ok) {
    postMessage({ id: job.id, type: 'failed', error: answer.error, kind: answer.kind, stage: answer.stage,
      modelKept: answer.modelKept, milliseconds });
    return;
  }
  const transfer = [answer.scene.buffer, ...answer.files.map((file) => file.bytes.buffer)];
  postMessage({ id: job.id, type: 'done', file: answer.file, report: answer.report, scene: answer.scene,
    files: answer.files, milliseconds }, transfer);
}

onmessage = (event) => {
  if (session) handle(event.data);
  else waiting.push(event.data);
};
