// The page shell: starts the app (skylantern_app.js, C++ compiled to WebAssembly), feeds it files from the
// file input and from drops on the canvas, saves the files it offers, and publishes window.skylantern
// (DESIGN.md "Browser"). Everything else — loading, checking, drawing, the panels — happens in C++.
'use strict';

(function () {
  const canvas = document.getElementById('canvas');
  const fileInput = document.getElementById('file-input');
  const message = document.getElementById('message');
  const modelFile = /\.(gltf|glb|obj|stl|ply|off)$/i;

  let resolveReady;
  let rejectReady;
  const ready = new Promise((resolve, reject) => {
    resolveReady = resolve;
    rejectReady = reject;
  });
  ready.catch(() => {});  // a failed start is shown on the page; it is not an unhandled rejection
  const timings = {};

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

  // One frame for the app to draw "Loading …" before the load blocks the thread (or a moment, when the tab
  // is hidden and frames do not come).
  function nextFrame() {
    return new Promise((resolve) => {
      requestAnimationFrame(() => setTimeout(resolve, 0));
      setTimeout(resolve, 100);
    });
  }

  function asBytes(data) {
    if (data instanceof Uint8Array) return data;
    if (data instanceof ArrayBuffer || ArrayBuffer.isView(data)) {
      return data instanceof ArrayBuffer ? new Uint8Array(data) : new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
    }
    throw new TypeError('skylantern.load: bytes must be a Uint8Array or an ArrayBuffer');
  }

  window.Module = {
    canvas,
    print: (text) => console.log(text),
    printErr: (text) => console.warn(text),
    onSkylanternEvent(event) {
      if (event === 'ready') {
        timings.sampleShownMs = performance.now();
        resolveReady();
      } else if (event === 'open-file') {
        fileInput.click();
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

  // load(name, bytes[, {sidecars: {"x.bin": Uint8Array}}]): a promise of the intake report, or a rejection
  // with the error message. A failed load keeps the model shown.
  async function load(name, bytes, options = {}) {
    await ready;
    const data = asBytes(bytes);
    const sidecars = {};
    for (const [sidecarName, sidecarBytes] of Object.entries(options.sidecars || {})) {
      sidecars[sidecarName] = asBytes(sidecarBytes);
    }
    Module.skyBeginLoad(name);
    await nextFrame();
    const answer = JSON.parse(Module.skyLoad(name, data, sidecars));
    if (!answer.ok) throw new Error(answer.error);
    return answer.report;
  }

  function state() {
    if (!Module.skyState) return { file: null, stage: 'idle', progress: 0, error: null };
    return JSON.parse(Module.skyState());
  }

  function report() {
    return Module.skyReport ? JSON.parse(Module.skyReport()) : null;
  }

  // What the ImGui panels drew in the last frame (their rectangles in CSS pixels and the text of their rows).
  function panels() {
    return Module.skyPanels ? JSON.parse(Module.skyPanels()) : {};
  }

  function exportFile(format) {
    const file = Module.skyExportFile(format);
    if (file.error) throw new Error(file.error);
    return file.bytes;
  }

  function download(format) {
    const file = Module.skyExportFile(format);
    if (file.error) throw new Error(file.error);
    saveBytes(file.fileName, file.mimeType, file.bytes);
  }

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
      // The app's error box already says what went wrong; the previous model stays on screen.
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

  window.skylantern = { ready, load, state, report, panels, exportFile, download, timings };

  const script = document.createElement('script');
  script.src = 'skylantern_app.js';
  script.onerror = () => {
    const text = 'skylantern_app.js did not load; build the web app (scripts/build web) and serve build/web.';
    showFatal(text);
    rejectReady(new Error(text));
  };
  document.body.appendChild(script);
})();
