// The page's JavaScript API (window.skylantern in DESIGN.md "Browser"), bound with embind.
// In: calls from web/shell.js (file names, bytes as Uint8Array). Out: JSON strings that the shell parses,
// and events the C++ side sends to the page. The app implements PageHost; this layer only converts values.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace sky::web {

using Bytes = std::vector<std::uint8_t>;

// A model file and the files dropped or chosen together with it (a .gltf's external .bin), by file name.
struct LoadRequest {
  std::string fileName;
  Bytes bytes;
  std::map<std::string, Bytes> sidecars;
};

// A file the page offers for download (or hands to a test).
struct ExportedFile {
  std::string fileName;
  std::string mimeType;
  Bytes bytes;
};

// What the page can ask of the app. Every answer that carries data is a JSON text.
class PageHost {
 public:
  virtual ~PageHost() = default;
  // Marks a load as started, so the UI and state() show "loading" before the work blocks the thread.
  virtual void beginLoad(const std::string& fileName) = 0;
  // {"ok":true,"report":{…}} or {"ok":false,"error":"what is wrong and what to try"}.
  virtual std::string load(LoadRequest request) = 0;
  // {"file","stage":"idle"|"loading"|"done"|"error","progress":0…1,"error":null|"…"}.
  virtual std::string state() const = 0;
  // The intake report of the model shown, or "null" before any model is shown.
  virtual std::string report() const = 0;
  // What the panels drew in the last frame, by panel: {"Model": {"rect": [x, y, w, h], "rows": {…}}, …}.
  virtual std::string panels() const = 0;
  // {"ok":true} with `file` filled, or {"ok":false,"error":"…"} for a format that cannot be exported yet.
  virtual std::string exportFile(const std::string& format, ExportedFile& file) const = 0;
};

// The host every binding forwards to; the app sets it once at start-up, before the first frame.
void setPageHost(PageHost* host);

// Calls Module.onSkylanternEvent(name) in the page, if the shell installed it ("ready", "changed").
void notifyPage(const std::string& event);

// Hands a file to the page's download helper (Module.onSkylanternDownload(name, mime, bytes)).
void offerDownload(const ExportedFile& file);

}  // namespace sky::web
