// The app's answers to the page API (see page_host.h).
#include "app/page_host.h"

namespace sky::app {

using nlohmann::json;

const char* stageName(Stage stage) {
  switch (stage) {
    case Stage::Idle: return "idle";
    case Stage::Loading: return "loading";
    case Stage::Done: return "done";
    case Stage::Error: return "error";
  }
  return "idle";
}

void AppPageHost::beginLoad(const std::string& fileName) {
  state_.status = JobStatus{fileName, Stage::Loading, 0.0, {}};
  state_.errorBoxOpen = false;
}

std::string AppPageHost::load(web::LoadRequest request) {
  state_.status = JobStatus{request.fileName, Stage::Loading, 0.0, {}};
  Result<ShownModel> loaded = loadModel(request);
  if (!loaded) {
    state_.status = JobStatus{request.fileName, Stage::Error, 0.0, loaded.error().message};
    state_.errorBoxOpen = true;
    return json{{"ok", false}, {"error", loaded.error().message}}.dump();
  }
  const json report = loaded->reportJson;
  showModel(state_, std::move(*loaded));
  state_.status = JobStatus{request.fileName, Stage::Done, 1.0, {}};
  state_.errorBoxOpen = false;
  return json{{"ok", true}, {"report", report}}.dump();
}

std::string AppPageHost::state() const {
  const JobStatus& status = state_.status;
  json answer;
  answer["file"] = status.file.empty() ? json(nullptr) : json(status.file);
  answer["stage"] = stageName(status.stage);
  answer["progress"] = status.progress;
  answer["error"] = status.error.empty() ? json(nullptr) : json(status.error);
  return answer.dump();
}

std::string AppPageHost::report() const { return state_.model ? state_.model->reportJson.dump() : "null"; }

std::string AppPageHost::panels() const { return state_.lastFrame.panels.dump(); }

std::string AppPageHost::exportFile(const std::string& format, web::ExportedFile& file) const {
  if (format != "report") {
    return json{{"ok", false},
                {"error", "cannot export '" + format + "' yet: this build exports only 'report' (the intake report)"}}
        .dump();
  }
  if (!state_.model) return json{{"ok", false}, {"error", "there is no model to report on yet"}}.dump();
  const std::string text = state_.model->reportJson.dump(2);
  file.fileName = "report.json";
  file.mimeType = "application/json";
  file.bytes.assign(text.begin(), text.end());
  return json{{"ok", true}}.dump();
}

}  // namespace sky::app
