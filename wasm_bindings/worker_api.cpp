// embind registrations of the design worker's module (skylantern_core.js, no GL): web/worker.js loads it in a
// Web Worker and calls DesignSession.design() for each job, so the pipeline never blocks the page.
// In: a model (file name, bytes and companion files, or a sample's name), the parameters as JSON, a progress
// function. Out: {ok, report, scene, fileNames} — the report as JSON text, the scene to draw (design_scene.h)
// and the names of the output files — or {ok: false, error, kind, stage, modelKept}. The files themselves are
// made afterwards, one per call of file(name), from the last design: the page shows a design at once and the
// PDF follows.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <map>
#include <memory>

#include "core/export/obj.h"
#include "core/params.h"
#include "core/pipeline.h"
#include "core/samples.h"
#include "wasm_bindings/design_scene.h"

namespace sky::web {
namespace {

using emscripten::val;
using nlohmann::json;
using Bytes = std::vector<std::uint8_t>;

Bytes bytesFromJs(const val& array) {
  if (array.isUndefined() || array.isNull()) return {};
  Bytes bytes(array["length"].as<std::size_t>());
  // One copy straight into the wasm heap, not an element-by-element conversion.
  val(emscripten::typed_memory_view(bytes.size(), bytes.data())).call<void>("set", array);
  return bytes;
}

val bytesToJs(const Bytes& bytes) {
  return val(emscripten::typed_memory_view(bytes.size(), bytes.data())).call<val>("slice");
}

std::string lastPathPart(const std::string& path) {
  const std::size_t slash = path.find_last_of("/\\");
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

const char* kindName(Error::Kind kind) {
  switch (kind) {
    case Error::Kind::BadArgument: return "bad-argument";
    case Error::Kind::InvalidInput: return "invalid-input";
    case Error::Kind::CannotBuild: return "cannot-build";
    case Error::Kind::Cancelled: return "cancelled";
  }
  return "invalid-input";
}

// The report the page sees: report.json plus the file name and, per stage, whether it was reused.
json pageReport(const Design& design, const std::string& fileName) {
  json report = reportJson(design);
  report["file"] = fileName;
  json stages = json::array();
  for (const StageTiming& timing : design.timings)
    stages.push_back({{"stage", timing.stage}, {"ms", timing.milliseconds}, {"cached", timing.cached}});
  report["timings"]["stages"] = stages;
  return report;
}

// A sidecar loader over the files chosen with the model: by the path the model names, then by its last part.
SidecarLoader sidecarLoader(std::shared_ptr<const std::map<std::string, Bytes>> files) {
  return [files](const std::string& uri) -> std::optional<Bytes> {
    const std::optional<std::string> path = sidecarPath(uri);
    if (!path) return std::nullopt;
    auto found = files->find(*path);
    if (found == files->end()) found = files->find(lastPathPart(*path));
    if (found == files->end()) return std::nullopt;
    return found->second;
  };
}

// The worker's one piece of state: the model the last accepted job brought, with its cached stages.
class DesignSession {
 public:
  // request: {params: JSON text, progress(stage, fraction), and for a new model either {name, bytes,
  // sidecars: {fileName: Uint8Array}} or {sample: "classic"}}.
  val design(const val& request) {
    Pipeline candidate;
    std::string fileName = currentFile_;
    const bool newModel = !request["name"].isUndefined() || !request["sample"].isUndefined();
    if (!request["sample"].isUndefined()) {
      fileName = request["sample"].as<std::string>();
      Result<Mesh> mesh = sampleMesh(fileName);
      if (!mesh) return failure(mesh.error(), "read", false);
      const std::string text = writeObj(*mesh, fileName);
      candidate.setModel(fileName, Bytes(text.begin(), text.end()));
    } else if (newModel) {
      fileName = request["name"].as<std::string>();
      auto sidecars = std::make_shared<std::map<std::string, Bytes>>();
      const val given = request["sidecars"];
      if (!given.isUndefined() && !given.isNull()) {
        const val names = val::global("Object").call<val>("keys", given);
        const int count = names["length"].as<int>();
        for (int index = 0; index < count; ++index) {
          const std::string name = names[index].as<std::string>();
          (*sidecars)[name] = bytesFromJs(given[name]);
        }
      }
      candidate.setModel(fileName, bytesFromJs(request["bytes"]), sidecarLoader(sidecars));
    } else if (!hasModel_) {
      return failure(invalidInput("there is no model to design yet; open one first"), "read", false);
    }

    DesignParams params;
    const json given = json::parse(request["params"].as<std::string>(), nullptr, false);
    if (given.is_discarded()) return failure(badArgument("the parameters are not valid JSON"), "params", true);
    if (auto error = setParamsFromJson(params, given)) return failure(*error, "params", true);

    const val progressFunction = request["progress"];
    std::string stage = "read";
    const ProgressCallback progress = [&](const std::string& name, double fraction) {
      stage = name;
      if (!progressFunction.isUndefined()) progressFunction(name, fraction);
      return true;  // cancelling is the page's: it ends the whole worker
    };
    Pipeline& pipeline = newModel ? candidate : current_;
    Result<std::shared_ptr<const Design>> result = pipeline.run(params, progress);
    // A file that cannot be read or checked leaves the previous model in place; a readable one that cannot
    // become a lantern with these parameters stays, so that other parameters can be tried on it.
    const bool modelReadable = !result ? (stage != "read" && stage != "intake") : true;
    if (newModel && modelReadable) {
      current_ = std::move(candidate);
      currentFile_ = fileName;
      hasModel_ = true;
    }
    if (!result) return failure(result.error(), stage, !newModel || modelReadable);

    const Design& design = **result;
    val answer = val::object();
    answer.set("ok", true);
    answer.set("file", fileName);
    answer.set("report", pageReport(design, fileName).dump(-1, ' ', false, json::error_handler_t::replace));
    answer.set("scene", bytesToJs(encodeScene(sceneOfDesign(design))));
    val names = val::array();
    for (const std::string& name : designFileNames(design)) names.call<void>("push", name);
    answer.set("fileNames", names);
    last_ = *result;
    return answer;
  }

  // One output file of the last design, made now: {ok, name, bytes} or {ok: false, error}.
  val file(const std::string& name) const {
    if (!last_) return failure(invalidInput("there is no design to export yet"), "export", true);
    Result<OutputFile> made = designFile(*last_, name);
    if (!made) return failure(made.error(), "export", true);
    val answer = val::object();
    answer.set("ok", true);
    answer.set("name", made->name);
    answer.set("bytes", bytesToJs(made->bytes));
    return answer;
  }

 private:
  val failure(const Error& error, const std::string& stage, bool modelKept) const {
    val answer = val::object();
    answer.set("ok", false);
    answer.set("error", error.message);
    answer.set("kind", std::string(kindName(error.kind)));
    answer.set("stage", stage);
    answer.set("modelKept", modelKept);
    return answer;
  }

  Pipeline current_;
  std::shared_ptr<const Design> last_;  // the last design made, whose files file() makes
  std::string currentFile_;
  bool hasModel_ = false;
};

}  // namespace
}  // namespace sky::web

EMSCRIPTEN_BINDINGS(skylantern_worker) {
  emscripten::class_<sky::web::DesignSession>("DesignSession")
      .constructor<>()
      .function("design", &sky::web::DesignSession::design)
      .function("file", &sky::web::DesignSession::file);
}
