// embind registrations of the page API. The shell wraps these in window.skylantern (promises, parsed JSON);
// keeping the conversions here and the behaviour in the app's PageHost leaves both sides small.
#include "wasm_bindings/page_api.h"

#include <emscripten/bind.h>
#include <emscripten/val.h>

namespace sky::web {
namespace {

using emscripten::val;

// The one piece of state this layer keeps: the app that answers. The module lives as long as the page.
PageHost* pageHost = nullptr;

std::string notReady() {
  return R"({"ok":false,"error":"the app is still starting; wait for skylantern.ready"})";
}

Bytes bytesFromJs(const val& array) {
  if (array.isUndefined() || array.isNull()) return {};
  return emscripten::convertJSArrayToNumberVector<std::uint8_t>(array);
}

void beginLoad(const std::string& fileName) {
  if (pageHost) pageHost->beginLoad(fileName);
}

// sidecars: a plain object {fileName: Uint8Array}, or undefined.
std::string load(const std::string& fileName, const val& bytes, const val& sidecars) {
  if (!pageHost) return notReady();
  LoadRequest request;
  request.fileName = fileName;
  request.bytes = bytesFromJs(bytes);
  if (!sidecars.isUndefined() && !sidecars.isNull()) {
    const val names = val::global("Object").call<val>("keys", sidecars);
    const int count = names["length"].as<int>();
    for (int index = 0; index < count; ++index) {
      const std::string name = names[index].as<std::string>();
      request.sidecars[name] = bytesFromJs(sidecars[name]);
    }
  }
  return pageHost->load(std::move(request));
}

std::string state() {
  if (!pageHost) return R"({"file":null,"stage":"idle","progress":0,"error":null})";
  return pageHost->state();
}

std::string report() { return pageHost ? pageHost->report() : "null"; }

std::string panels() { return pageHost ? pageHost->panels() : "{}"; }

val bytesToJs(const Bytes& bytes) {
  // slice() copies out of the wasm heap, so the array stays valid after the heap grows or the file is freed.
  return val(emscripten::typed_memory_view(bytes.size(), bytes.data())).call<val>("slice");
}

// {fileName, mimeType, bytes: Uint8Array} or {error: "…"}.
val exportFile(const std::string& format) {
  val answer = val::object();
  if (!pageHost) {
    answer.set("error", std::string("the app is still starting; wait for skylantern.ready"));
    return answer;
  }
  ExportedFile file;
  const val status = val::global("JSON").call<val>("parse", pageHost->exportFile(format, file));
  if (!status["ok"].as<bool>()) {
    answer.set("error", status["error"]);
    return answer;
  }
  answer.set("fileName", file.fileName);
  answer.set("mimeType", file.mimeType);
  answer.set("bytes", bytesToJs(file.bytes));
  return answer;
}

}  // namespace

void setPageHost(PageHost* host) { pageHost = host; }

void notifyPage(const std::string& event) {
  const val handler = val::module_property("onSkylanternEvent");
  if (handler.isUndefined() || handler.isNull()) return;
  handler(event);
}

void offerDownload(const ExportedFile& file) {
  const val handler = val::module_property("onSkylanternDownload");
  if (handler.isUndefined() || handler.isNull()) return;
  handler(file.fileName, file.mimeType, bytesToJs(file.bytes));
}

EMSCRIPTEN_BINDINGS(skylantern_page) {
  emscripten::function("skyBeginLoad", &beginLoad);
  emscripten::function("skyLoad", &load);
  emscripten::function("skyState", &state);
  emscripten::function("skyReport", &report);
  emscripten::function("skyPanels", &panels);
  emscripten::function("skyExportFile", &exportFile);
}

}  // namespace sky::web
