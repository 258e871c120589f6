// The page shell: starts the app (skylantern_app.js: the ImGui panels and the 3D view, C++ compiled to
// WebAssembly) and the design worker (worker.js: the pipeline, off this thread), feeds them files from the
// file input and from drops on the canvas, saves the files they offer, and publishes window.skylantern
// (DESIGN.md "Browser"). The app owns the parameters (its panels edit them); this file owns the jobs: which
// model the worker has, which design is shown, and the output files of that design.
'use strict';

(function () {
  const canvas = document.getElementById('canvas');
  const fileInput = document.getElementById('file-input');
  const message = document.getElementById('message');
  const modelFile = /\.(gltf|glb|obj|stl|ply|off)$/i;
  const sampleName = 'classic';

  let resolveReady;
  let rejectReady;
  const ready = new Promise((resolve, reject) => {
    resolveReady = resolve;
    rejectReady = reject;
  });
  ready.catch(() => {});  // a failed start is shown on the page; it is not an unhandled rejection
  const timings = { longestFrameMs: 0, longestFrameWhileDesigningMs: 0 };
  let appStarted = false;

  function showFatal(text) {
    message.textContent = text;
    message.hidden = false;
  }

  function saveBytes(fileName, mimeType, bytes) {
    const url = URL.createObjectURL(new Blob([bytes], { type: mimeType }));
    const link = document.createElement('a');
    link.href = url;
    link.download = fileName;
    document.body.appendChild(link);
    link.click();
    link.remove();
    setTimeout(() => URL.revokeObjectURL(url), 10000);
  }

  function asBytes(data) {
    if (data instanceof Uint8Array) return data;
    if (data instanceof ArrayBuffer) return new Uint8Array(data);
    if (ArrayBuffer.isView(data)) return new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
    throw new TypeError('skylantern.load: bytes must be a Uint8Array or an ArrayBuffer');
  }

  function deferred() {
    const result = {};
    result.promise = new Promise((resolve, reject) => {
      result.resolve = resolve;
      result.reject = reject;
    });
    result.promise.catch(() => {});  // a caller that does not wait for a run still sees its error in the UI
    return result;
  }

  // ---- what the page shows: the job's state and the design on screen ----
  const job = { file: null, stage: 'idle', progress: 0, error: null };
  let shownReport = null;  // the report of the design on screen
  let shownFiles = new Map();  // its output files by name

  function publishState(running) {
    if (Module.skySetJob) Module.skySetJob(JSON.stringify({ ...job, running: Boolean(running) }));
  }

  // ---- the worker and its jobs ----
  let worker = null;
  let workerHasModel = false;
  let acceptedModel = null;  // {name, bytes, sidecars} or {sample}: the model designs are made of
  let current = null;        // the job in the worker: {id, file, params, model, deferred}
  let queued = null;         // the next job, replaced by newer requests until the worker is free
  let nextId = 1;

  function startWorker() {
    worker = new Worker('worker.js');
    workerHasModel = false;
    worker.onmessage = (event) => onWorkerMessage(event.data);
    worker.onerror = (event) => {
      event.preventDefault();
      const request = current;
      worker.terminate();
      startWorker();
      failJob(request, 'the design worker stopped: ' + (event.message || 'unknown error') + '; reload the page', false);
    };
  }

  function paramsText() {
    return Module.skyParams ? Module.skyParams() : '{}';
  }

  function send(request) {
    current = request;
    const message = { id: request.id, params: request.params };
    const model = request.model || (workerHasModel ? null : acceptedModel);
    if (model) Object.assign(message, model);
    request.sentModel = model;
    job.file = request.file;
    job.stage = 'read';
    job.progress = 0;
    job.error = null;
    publishState(true);
    worker.postMessage(message);
  }

  function submit(request) {
    if (!current) send(request);
    else queued = request;
  }

  function finishJob() {
    current = null;
    if (queued) {
      const next = queued;
      queued = null;
      send(next);
    }
  }

  function failJob(request, text, modelKept) {
    if (!request || request !== current) return;
    job.stage = 'error';
    job.error = text;
    publishState(false);
    request.deferred.reject(new Error(text));
    finishJob();
  }

  function onWorkerMessage(data) {
    if (data.type === 'ready') return;
    if (data.type === 'fatal') {
      showFatal('The design worker could not start: ' + data.error);
      rejectReady(new Error(data.error));
      return;
    }
    const request = current;
    if (!request || data.id !== request.id) return;  // from a job cancelled before this worker restarted
    if (data.type === 'progress') {
      job.stage = data.stage;
      job.progress = Math.min(Math.max(data.fraction, 0), 1);
      publishState(true);
      return;
    }
    if (data.type === 'failed') {
      if (request.sentModel && data.modelKept) {
        acceptedModel = request.sentModel;
        workerHasModel = true;
      }
      failJob(request, data.error, data.modelKept);
      return;
    }
    // done: the worker now holds this job's model; show its design and keep its files.
    if (request.sentModel) acceptedModel = request.sentModel;
    workerHasModel = true;
    const answer = JSON.parse(Module.skyShowDesign(data.scene, data.report));
    if (!answer.ok) {
      failJob(request, answer.error, true);
      return;
    }
    shownReport = JSON.parse(data.report);
    shownFiles = new Map(data.files.map((file) => [file.name, file.bytes]));
    timings.lastDesignMs = data.milliseconds;
    job.stage = 'done';
    job.progress = 1;
    job.error = null;
    publishState(false);
    request.deferred.resolve(shownReport);
    finishJob();
  }

  // Ends the job in progress (and any queued one) by ending the worker; the design on screen stays.
  function cancel() {
    if (!current) return false;
    const request = current;
    if (queued) queued.deferred.reject(new Error('cancelled'));
    queued = null;
    worker.terminate();
    startWorker();
    current = null;
    job.stage = 'error';
    job.error = 'Cancelled: the previous design is still shown. Change a setting, or press Design, to try again.';
    job.progress = 0;
    publishState(false);
    request.deferred.reject(new Error('cancelled'));
    return true;
  }

  function newRequest(file, model) {
    return { id: nextId++, file, model, params: paramsText(), deferred: deferred() };
  }

  // A new model replaces whatever the worker is doing.
  function designModel(file, model) {
    if (current) cancel();
    const request = newRequest(file, model);
    submit(request);
    return request.deferred.promise;
  }

  // The current model again with the current parameters; a run already under way with the same parameters
  // is the answer, and requests that arrive while the worker is busy collapse into one.
  function run() {
    if (!acceptedModel && !current) return Promise.reject(new Error('there is no model to design yet; open one first'));
    const params = paramsText();
    if (queued) {
      queued.params = params;
      return queued.deferred.promise;
    }
    if (current && current.params === params && !current.model) return current.deferred.promise;
    const request = newRequest(current ? current.file : acceptedModel.name || acceptedModel.sample, null);
    if (current && current.model) request.file = current.file;
    submit(request);
    return request.deferred.promise;
  }

  // ---- the API ----

  // load(name, bytes[, {sidecars: {"x.bin": Uint8Array}}]): a promise of the design's report, or a rejection
  // with the error message. A file that fails keeps the design on screen.
  async function load(name, bytes, options = {}) {
    await ready;
    const data = asBytes(bytes);
    const sidecars = {};
    for (const [sidecarName, sidecarBytes] of Object.entries(options.sidecars || {})) {
      sidecars[sidecarName] = asBytes(sidecarBytes).slice();
    }
    return designModel(name, { name, bytes: data.slice(), sidecars });
  }

  function params() {
    return JSON.parse(paramsText());
  }

  // setParams({name: value, ...}): all or nothing; a bad name or value throws with what is allowed. The
  // change starts a design, as moving a slider does; the promise it returns is that design's report.
  function setParams(object) {
    const answer = JSON.parse(Module.skySetParams(JSON.stringify(object)));
    if (!answer.ok) throw new Error(answer.error);
    return acceptedModel || current ? run() : Promise.resolve(null);
  }

  function state() {
    return { file: job.file, stage: job.stage, progress: job.progress, error: job.error };
  }

  function report() {
    return shownReport;
  }

  // What the ImGui panels drew in the last frame (their rectangles in CSS pixels and the text of their rows).
  function panels() {
    return Module.skyPanels ? JSON.parse(Module.skyPanels()) : {};
  }

  const formats = {
    pdf: ['pattern.pdf', 'application/pdf'],
    dxf: ['pattern.dxf', 'application/dxf'],
    obj: ['lantern.obj', 'text/plain'],
    'optimized-obj': ['optimized.obj', 'text/plain'],
    report: ['report.json', 'application/json'],
    pattern: ['pattern.json', 'application/json'],
  };

  // exportFile(format) → {fileName, mimeType, bytes} of the design on screen.
  function exportedFile(format) {
    if (shownFiles.size === 0) throw new Error('there is no design to export yet; wait for the design to finish');
    const base = (shownReport && shownReport.file ? shownReport.file : 'lantern').replace(/\.[^.]*$/, '');
    if (format === 'zip') {
      const entries = {};
      for (const [name, bytes] of shownFiles) entries[name] = bytes;
      return { fileName: base + '-lantern.zip', mimeType: 'application/zip', bytes: fflate.zipSync(entries, { level: 6 }) };
    }
    let name;
    let mimeType;
    const sheet = /^svg(?::(\d+))?$/.exec(format);
    if (sheet) {
      name = 'sheet-' + (sheet[1] || '1') + '.svg';
      mimeType = 'image/svg+xml';
    } else if (formats[format]) {
      [name, mimeType] = formats[format];
    } else {
      throw new Error("cannot export '" + format + "': give pdf, svg, svg:N, dxf, obj, optimized-obj, report, pattern or zip");
    }
    const bytes = shownFiles.get(name);
    if (!bytes) throw new Error("cannot export '" + format + "': this design has no " + name);
    return { fileName: name, mimeType, bytes };
  }

  function exportFile(format) {
    return exportedFile(format).bytes.slice();
  }

  function download(format) {
    const file = exportedFile(format);
    saveBytes(file.fileName, file.mimeType, file.bytes);
  }

  // ---- the app module ----
  window.Module = {
    canvas,
    print: (text) => console.log(text),
    printErr: (text) => console.warn(text),
    onSkylanternEvent(event) {
      if (event === 'ui-ready') {
        appStarted = true;
        publishState(false);
        designModel(sampleName, { sample: sampleName }).then(() => {
          // One frame with the lantern drawn, then the page is ready.
          requestAnimationFrame(() => requestAnimationFrame(() => {
            timings.sampleDesignedMs = performance.now();
            resolveReady();
          }));
        }, (error) => {
          if (error.message !== 'cancelled') rejectReady(error);
        });
      } else if (event === 'open-file') {
        fileInput.click();
      } else if (event === 'run') {
        if (acceptedModel || current) run();
      } else if (event === 'cancel') {
        cancel();
      } else if (event.startsWith('download:')) {
        try {
          download(event.slice(9));
        } catch (error) {
          console.warn(error.message);
        }
      } else if (event.startsWith('error:')) {
        showFatal(event.slice(6));
        rejectReady(new Error(event.slice(6)));
      }
    },
    onSkylanternDownload: saveBytes,
    onAbort(what) {
      const text = 'The app stopped: ' + what + '. Reload the page to start again.';
      showFatal(text);
      rejectReady(new Error(text));
    },
  };

  // Files chosen or dropped together: the model, and its companions (a .gltf's .bin) by name.
  async function loadFiles(fileList) {
    const files = Array.from(fileList);
    if (files.length === 0) return;
    const model = files.find((file) => modelFile.test(file.name)) || files[0];
    const sidecars = {};
    for (const file of files) {
      if (file !== model) sidecars[file.name] = new Uint8Array(await file.arrayBuffer());
    }
    try {
      await load(model.name, new Uint8Array(await model.arrayBuffer()), { sidecars });
    } catch (error) {
      // The app's error box already says what went wrong; the previous design stays on screen.
    }
  }

  fileInput.addEventListener('change', () => {
    loadFiles(fileInput.files);
    fileInput.value = '';  // choosing the same file again loads it again
  });
  canvas.addEventListener('dragover', (event) => {
    event.preventDefault();
    canvas.classList.add('dropping');
  });
  canvas.addEventListener('dragleave', () => canvas.classList.remove('dropping'));
  canvas.addEventListener('drop', (event) => {
    event.preventDefault();
    canvas.classList.remove('dropping');
    loadFiles(event.dataTransfer.files);
  });
  canvas.addEventListener('contextmenu', (event) => event.preventDefault());  // right-drag pans

  // The longest gap between two animation frames since the page started: the page must never freeze.
  // Also the longest while the worker designs (from one frame to the next with a job under way at both).
  let lastFrame = 0;
  let designingAtLastFrame = false;
  function watchFrames(now) {
    if (lastFrame && appStarted) timings.longestFrameMs = Math.max(timings.longestFrameMs, now - lastFrame);
    const designing = Boolean(current);
    if (lastFrame && designing && designingAtLastFrame) {
      timings.longestFrameWhileDesigningMs = Math.max(timings.longestFrameWhileDesigningMs, now - lastFrame);
    }
    designingAtLastFrame = designing;
    lastFrame = now;
    requestAnimationFrame(watchFrames);
  }
  requestAnimationFrame(watchFrames);
  function resetLongestFrame() {
    timings.longestFrameMs = 0;
    timings.longestFrameWhileDesigningMs = 0;
    lastFrame = 0;
  }

  window.skylantern = { ready, load, params, setParams, run, cancel, state, report, panels, exportFile, download,
    timings, resetLongestFrame };

  startWorker();
  const script = document.createElement('script');
  script.src = 'skylantern_app.js';
  script.onerror = () => {
    const text = 'skylantern_app.js did not load; build the web app (scripts/build web) and serve build/web.';
    showFatal(text);
    rejectReady(new Error(text));
  };
  document.body.appendChild(script);
})();
