// The app's answers to the page API (see page_host.h).
#include "app/page_host.h"

#include <algorithm>

namespace sky::app {

using nlohmann::json;

namespace {

std::string answer(const std::optional<Error>& error) {
  return error ? json{{"ok", false}, {"error", error->message}}.dump() : json{{"ok", true}}.dump();
}

}  // namespace

void AppPageHost::setJob(const std::string& jobJson) {
  const json job = json::parse(jobJson, nullptr, false);
  if (!job.is_object()) return;
  JobStatus& status = state_.status;
  // Progress needs one frame; the start and the end of a job may move buttons under the mouse.
  if (job.value("running", false) && status.running) wakeOnce(state_);
  else wake(state_);
  status.file = job.value("file", json()).is_string() ? job["file"].get<std::string>() : "";
  status.stage = job.value("stage", std::string("idle"));
  status.progress = job.value("progress", 0.0);
  status.error = job.value("error", json()).is_string() ? job["error"].get<std::string>() : "";
  status.running = job.value("running", false);
  status.canUndo = job.value("canUndo", false);
  status.canRedo = job.value("canRedo", false);
  // A new error opens the box again; the same one, once dismissed, stays dismissed.
  if (!status.running && !status.error.empty() && status.error + status.file != state_.errorBoxFor) {
    state_.errorBoxOpen = true;
    state_.errorBoxFor = status.error + status.file;
  }
  if (status.running || status.stage == "done") {
    state_.errorBoxOpen = false;
    state_.errorBoxFor.clear();
  }
}

std::string AppPageHost::showDesign(web::Bytes scene, const std::string& reportJson) {
  const double started = emscripten_get_now();
  Result<ShownDesign> shown = shownDesign(std::move(scene), reportJson);
  if (!shown) return answer(shown.error());
  wake(state_);
  const bool newModel = !state_.design || state_.design->fileName != shown->fileName;
  state_.design = std::move(*shown);
  state_.uploaded.clear();
  state_.lanternUploaded = false;
  state_.printWaitedFrames = 0;
  state_.sheetView.fit = true;
  state_.piecesView.fit = true;
  state_.hoveredPiece = state_.selectedPiece = -1;
  if (newModel) {
    // A new model is seen from the usual three-quarter view; "Fit to view" later keeps the user's direction.
    const OrbitCamera fresh;
    state_.camera.yaw = fresh.yaw;
    state_.camera.pitch = fresh.pitch;
    state_.fitPending = true;
    state_.patternSheet = 0;
  }
  state_.frameCost.showDesignMs = emscripten_get_now() - started;
  state_.frameCost.longestShowDesignMs = std::max(state_.frameCost.longestShowDesignMs, state_.frameCost.showDesignMs);
  return answer(std::nullopt);
}

std::string AppPageHost::params() const { return paramsToJson(state_.params).dump(); }

std::string AppPageHost::setParams(const std::string& objectJson) {
  const json object = json::parse(objectJson, nullptr, false);
  if (object.is_discarded()) return answer(badArgument("setParams takes an object of {name: value}"));
  wake(state_);
  return answer(setParamsFromJson(state_.params, object));
}

std::string AppPageHost::panels() const { return state_.lastFrame.panels.dump(); }

}  // namespace sky::app
