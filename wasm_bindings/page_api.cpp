// embind registrations of the page API (see page_api.h). The shell wraps these in window.skylantern;
// keeping the conversions here and the behaviour in the app's PageHost leaves both sides small.
#include "wasm_bindings/page_api.h"

#include <emscripten/bind.h>
#include <emscripten/val.h>

namespace sky::web {
namespace {

using emscripten::val;

// The one piece of state this layer keeps: the app that answers. The module lives as long as the page.
PageHost* pageHost = nullptr;

const char* kNotReady = R"({"ok":false,"error":"the app is still starting; wait for skylantern.ready"})";

Bytes bytesFromJs(const val& array) {
  if (array.isUndefined() || array.isNull()) return {};
  Bytes bytes(array["length"].as<std::size_t>());
  // One copy straight into the wasm heap (a scene is megabytes), not an element-by-element conversion.
  val(emscripten::typed_memory_view(bytes.size(), bytes.data())).call<void>("set", array);
  return bytes;
}

void setJob(const std::string& jobJson) {
  if (pageHost) pageHost->setJob(jobJson);
}

std::string showDesign(const val& scene, const std::string& reportJson) {
  return pageHost ? pageHost->showDesign(bytesFromJs(scene), reportJson) : kNotReady;
}

std::string params() { return pageHost ? pageHost->params() : "{}"; }

std::string setParams(const std::string& objectJson) { return pageHost ? pageHost->setParams(objectJson) : kNotReady; }

std::string panels() { return pageHost ? pageHost->panels() : "{}"; }

}  // namespace

void setPageHost(PageHost* host) { pageHost = host; }

void notifyPage(const std::string& event) {
  const val handler = val::module_property("onSkylanternEvent");
  if (handler.isUndefined() || handler.isNull()) return;
  handler(event);
}

EMSCRIPTEN_BINDINGS(skylantern_page) {
  emscripten::function("skySetJob", &setJob);
  emscripten::function("skyShowDesign", &showDesign);
  emscripten::function("skyParams", &params);
  emscripten::function("skySetParams", &setParams);
  emscripten::function("skyPanels", &panels);
}

}  // namespace sky::web
