// Keeping work across changes, reloads and people: the undo history of the parameters, the parameters in
// the page's address (a link a teacher can share), the last session in IndexedDB (model and parameters,
// restored on reload), and the project file (.skylantern: a zip of project.json and the model's files).
// Pure helpers; shell.js decides when to use them. Uses fflate (vendored next to this file) for the zip.
'use strict';

(function () {
  // ---- undo and redo: a list of whole parameter sets (JSON texts), the current one at `index` ----
  class ParamHistory {
    constructor(limit = 200) {
      this.limit = limit;
      this.reset('{}');
    }
    reset(paramsText) {
      this.entries = [paramsText];
      this.index = 0;
    }
    current() {
      return this.entries[this.index];
    }
    // A new parameter set after a change; the redo branch is dropped. Same as the current one: no step.
    record(paramsText) {
      if (paramsText === this.current()) return false;
      this.entries.splice(this.index + 1);
      this.entries.push(paramsText);
      if (this.entries.length > this.limit) this.entries.shift();
      this.index = this.entries.length - 1;
      return true;
    }
    canUndo() {
      return this.index > 0;
    }
    canRedo() {
      return this.index + 1 < this.entries.length;
    }
    undo() {
      if (!this.canUndo()) return null;
      this.index -= 1;
      return this.current();
    }
    redo() {
      if (!this.canRedo()) return null;
      this.index += 1;
      return this.current();
    }
  }

  // ---- the address: ?cut=0.2&tolerance=3&sample=bell ----
  // The parameters that differ from the defaults, in the order of the defaults, then the sample.
  function queryOf(params, defaults, sample) {
    const query = new URLSearchParams();
    for (const name of Object.keys(defaults)) {
      if (!(name in params)) continue;
      if (JSON.stringify(params[name]) === JSON.stringify(defaults[name])) continue;
      query.set(name, typeof params[name] === 'string' ? params[name] : JSON.stringify(params[name]));
    }
    if (sample) query.set('sample', sample);
    const text = query.toString();
    return text ? '?' + text : '';
  }

  // {params: {name: text}, sample} from the address; the parameter texts are checked by the app's setParams.
  function parseQuery(search) {
    const query = new URLSearchParams(search);
    const params = {};
    let sample = null;
    for (const [name, value] of query) {
      if (name === 'sample') sample = value;
      else params[name] = value;
    }
    return { params, sample, empty: Object.keys(params).length === 0 && !sample };
  }

  // ---- the last session, in IndexedDB: 'params' (JSON text) and 'model' ({name, bytes, sidecars} |
  // {sample} | {tooLarge: true, name, size}) ----
  const sessionLimitBytes = 32 * 1024 * 1024;  // larger models are not kept: the parameters are

  function openDatabase() {
    return new Promise((resolve, reject) => {
      if (!window.indexedDB) {
        reject(new Error('this browser has no IndexedDB'));
        return;
      }
      const request = indexedDB.open('skylantern', 1);
      request.onupgradeneeded = () => request.result.createObjectStore('session');
      request.onsuccess = () => resolve(request.result);
      request.onerror = () => reject(request.error || new Error('IndexedDB did not open'));
    });
  }

  async function withStore(mode, action) {
    const database = await openDatabase();
    try {
      return await new Promise((resolve, reject) => {
        const transaction = database.transaction('session', mode);
        const request = action(transaction.objectStore('session'));
        transaction.oncomplete = () => resolve(request.result);
        transaction.onerror = () => reject(transaction.error || new Error('IndexedDB failed'));
        transaction.onabort = () => reject(transaction.error || new Error('IndexedDB aborted'));
      });
    } finally {
      database.close();
    }
  }

  function modelSize(model) {
    if (!model || !model.bytes) return 0;
    let size = model.bytes.byteLength;
    for (const bytes of Object.values(model.sidecars || {})) size += bytes.byteLength;
    return size;
  }

  // What of a model the session keeps: a sample by name, a file with its sidecars, or only its name and size.
  function keptModel(model) {
    if (!model) return null;
    if (model.sample) return { sample: model.sample };
    const size = modelSize(model);
    if (size > sessionLimitBytes) return { tooLarge: true, name: model.name, size };
    return { name: model.name, bytes: model.bytes, sidecars: model.sidecars || {} };
  }

  // The model is kept apart from the parameters, so a slider's change does not write the model again.
  async function saveModel(model) {
    const kept = keptModel(model);
    try {
      await withStore('readwrite', (store) => store.put(kept, 'model'));
    } catch (error) {
      // Over the browser's quota: keep the model's name and size, and say so on the next visit.
      if (!kept || !kept.bytes) throw error;
      await withStore('readwrite', (store) => store.put({ tooLarge: true, name: model.name, size: modelSize(model) }, 'model'));
    }
  }

  function saveParams(paramsText) {
    return withStore('readwrite', (store) => store.put(paramsText, 'params'));
  }

  // {params: JSON text or undefined, model} of the last visit, or null when there was none.
  async function loadSession() {
    try {
      const database = await openDatabase();
      try {
        return await new Promise((resolve, reject) => {
          const transaction = database.transaction('session', 'readonly');
          const store = transaction.objectStore('session');
          const paramsRequest = store.get('params');
          const modelRequest = store.get('model');
          transaction.oncomplete = () => {
            const model = modelRequest.result || null;
            const paramsText = paramsRequest.result;
            resolve(model || paramsText ? { params: paramsText, model } : null);
          };
          transaction.onerror = () => reject(transaction.error);
        });
      } finally {
        database.close();
      }
    } catch {
      return null;  // private windows and old browsers: no session, the page starts fresh
    }
  }

  // ---- the project file ----
  const projectFormat = 'skylantern-project';

  function projectBytes(paramsObject, model) {
    const project = { format: projectFormat, version: 1, params: paramsObject, model: {} };
    const entries = {};
    if (model.sample) {
      project.model.sample = model.sample;
    } else {
      project.model.name = model.name;
      project.model.sidecars = Object.keys(model.sidecars || {});
      entries['model/' + model.name] = model.bytes;
      for (const [name, bytes] of Object.entries(model.sidecars || {})) entries['model/' + name] = bytes;
    }
    entries['project.json'] = new TextEncoder().encode(JSON.stringify(project, null, 2) + '\n');
    return fflate.zipSync(entries, { level: 6 });
  }

  // {params, model: {sample} | {name, bytes, sidecars}}, or throws with what is wrong with the file.
  function readProject(bytes) {
    let entries;
    try {
      entries = fflate.unzipSync(bytes);
    } catch (error) {
      throw new Error('this .skylantern file is not a project (it is not a zip: ' + error.message + ')');
    }
    if (!entries['project.json']) throw new Error('this .skylantern file has no project.json; save the project again');
    let project;
    try {
      project = JSON.parse(new TextDecoder().decode(entries['project.json']));
    } catch (error) {
      throw new Error('the project.json in this .skylantern file is damaged: ' + error.message);
    }
    if (project.format !== projectFormat) throw new Error('this .skylantern file is not a skylantern project');
    const model = project.model || {};
    if (model.sample) return { params: project.params || {}, model: { sample: model.sample } };
    const modelBytes = entries['model/' + model.name];
    if (!model.name || !modelBytes) throw new Error('this project has lost its model file (model/' + model.name + ')');
    const sidecars = {};
    for (const name of model.sidecars || []) {
      if (!entries['model/' + name]) throw new Error('this project has lost its companion file model/' + name);
      sidecars[name] = entries['model/' + name];
    }
    return { params: project.params || {}, model: { name: model.name, bytes: modelBytes, sidecars } };
  }

  window.SkylanternKeeping = { ParamHistory, queryOf, parseQuery, saveModel, saveParams, loadSession, sessionLimitBytes,
    projectBytes, readProject };
})();
