// The UI module's side of the page API (window.skylantern in DESIGN.md "Browser"), bound with embind.
// In: calls from web/shell.js — the job's state as the worker reports it, a finished design (the scene bytes
// of design_scene.h and the report as JSON text), parameter edits. Out: JSON strings that the shell parses,
// and events the C++ side sends to the page ("ui-ready", "run", "cancel", "open-file", "download:FORMAT").
// The shell owns the jobs and the output files; the app owns the parameters and draws the design.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace sky::web {

using Bytes = std::vector<std::uint8_t>;

// What the page can ask of the app. Every answer that carries data is a JSON text.
class PageHost {
 public:
  virtual ~PageHost() = default;
  // {"file","stage","progress","error","running"}: where the job in the worker stands.
  virtual void setJob(const std::string& jobJson) = 0;
  // A finished design to show: {"ok":true} or {"ok":false,"error":"…"} (the previous design stays).
  virtual std::string showDesign(Bytes scene, const std::string& reportJson) = 0;
  // Every parameter under its JS name (core/params.h paramsToJson).
  virtual std::string params() const = 0;
  // Applies {name: value, …} all or nothing: {"ok":true} or {"ok":false,"error":"what is allowed"}.
  virtual std::string setParams(const std::string& objectJson) = 0;
  // What the panels drew in the last frame, by panel: {"Model": {"rect": [x, y, w, h], "rows": {…}}, …}.
  virtual std::string panels() const = 0;
};

// The host every binding forwards to; the app sets it once at start-up, before the first frame.
void setPageHost(PageHost* host);

// Calls Module.onSkylanternEvent(name) in the page, if the shell installed it.
void notifyPage(const std::string& event);

}  // namespace sky::web
