#include "core/pipeline.h"

#include <chrono>

#include "core/export/obj.h"
#include "core/measure.h"

namespace sky {
namespace {

double millisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

std::vector<std::uint8_t> bytesOf(const std::string& text) { return {text.begin(), text.end()}; }

// The optimized surface scaled to its final size, in millimetres, for optimized.obj.
Mesh finalSizeMillimetres(const Mesh& surface, double scale) {
  Mesh out = surface;
  for (Vec3& p : out.positions) p *= scale * 1000.0;
  return out;
}

}  // namespace

void Pipeline::setModel(std::string name, std::vector<std::uint8_t> bytes, SidecarLoader sidecars) {
  *this = Pipeline();
  name_ = std::move(name);
  bytes_ = std::move(bytes);
  sidecars_ = std::move(sidecars);
}

Result<std::shared_ptr<const Design>> Pipeline::run(const DesignParams& params, const ProgressCallback& progress) {
  auto design = std::make_shared<Design>();
  design->modelName = name_;
  design->params = params;
  const nlohmann::json all = paramsToJson(params);

  // Runs one stage unless its cached result was made from the same key (upstream key + its parameters).
  // Returns the error of the stage, if any; on success `cache.value` holds the result.
  std::string key = name_ + "#" + std::to_string(bytes_.size());
  double fraction = 0;
  auto stage = [&](const char* stageName, double weight, const std::string& parameters, auto& cache,
                   auto compute) -> std::optional<Error> {
    key += "|" + std::string(stageName) + ":" + parameters;
    if (progress && !progress(stageName, fraction)) return cancelled();
    auto start = std::chrono::steady_clock::now();
    bool cached = cache.value && cache.key == key;
    if (!cached) {
      auto result = compute();
      if (!result) {
        cache = {};
        return result.error();
      }
      cache.key = key;
      cache.value = std::make_shared<std::decay_t<decltype(*cache.value)>>(std::move(result.value()));
    }
    design->timings.push_back({stageName, cached ? 0.0 : millisecondsSince(start), cached});
    fraction += weight;
    return std::nullopt;
  };

  if (auto error = stage("read", 0.05, "", raw_, [&]() { return readModel(name_, bytes_, sidecars_); })) return *error;
  if (auto error = stage("intake", 0.05, nlohmann::json{params.intake.weldTolerance, params.intake.keepLargestComponent}.dump(),
                         intake_, [&]() -> Result<IntakeResult> {
                           auto result = intake(*raw_.value, params.intake);
                           if (!result) return result.error();
                           if (auto problem = checkDesignable(result->report)) return *problem;
                           return result;
                         }))
    return *error;
  design->intake = *intake_.value;
  // With up = auto the intake's guess comes first; when no cut works along it (a knot standing on its side),
  // the other axes are tried in turn, and the report says which was used.
  std::vector<std::string> axes{params.prepare.up};
  if (params.prepare.up == "auto") {
    axes = {design->intake.report.upGuess};
    for (const char* axis : {"+z", "+y", "-z", "-y", "+x", "-x"})
      if (axis != axes.front()) axes.push_back(axis);
  }
  const std::string keyBeforeShape = key;
  const size_t timingsBeforeShape = design->timings.size();
  const double fractionBeforeShape = fraction;
  std::optional<Error> firstError;
  std::string axisNote;
  for (size_t i = 0; i < axes.size(); ++i) {
    key = keyBeforeShape;
    design->timings.resize(timingsBeforeShape);
    fraction = fractionBeforeShape;
    PrepareParams prepareParams = params.prepare;
    prepareParams.up = axes[i];
    auto error = stage("prepare", 0.15, nlohmann::json{prepareParams.up, all["resolution"]}.dump(), prepared_,
                       [&]() { return prepareMesh(intake_.value->mesh, prepareParams); });
    if (!error)
      error = stage("cut", 0.1, nlohmann::json{all["cut"], all["tilt"]}.dump(), cut_,
                    [&]() { return cutOpen(prepared_.value->mesh, params.cut); });
    if (!error) {
      design->upAxis = axes[i];
      if (i > 0)
        axisNote = ("no cut works with the guessed up axis " + axes.front() + ", so the model stands on " +
                                   axes[i] + " (choose another with --up)");
      break;
    }
    if (!firstError) firstError = error;
    if (error->kind != Error::Kind::CannotBuild || i + 1 == axes.size()) return *firstError;
  }
  design->prepared = *prepared_.value;
  design->cut = *cut_.value;
  if (auto error = stage("ring", 0.02, params.ring.fixedRadius ? std::to_string(*params.ring.fixedRadius) : "fit", ring_,
                         [&]() { return fitRing(cut_.value->surface, cut_.value->opening, params.ring); }))
    return *error;
  design->ring = *ring_.value;
  if (auto error = stage("fairing", 0.3,
                         nlohmann::json{all["smoothing"], all["featureAngle"], all["volumeToArea"], all["maxDistance"]}.dump(),
                         fairing_, [&]() {
                           return fairSurface(cut_.value->surface, cut_.value->opening, *ring_.value, params.fairing);
                         }))
    return *error;
  design->fairing = *fairing_.value;
  if (auto error = stage("physics", 0.02, toJson(params.materials).dump() + all["height"].dump(), flight_,
                         [&]() {
                           FlightParams flightParams;
                           flightParams.materials = params.materials;
                           if (params.heightMm) flightParams.fixedHeight = *params.heightMm / 1000.0;
                           return analyseFlight(measureShape(fairing_.value->surface, ring_.value->centre, ring_.value->radius), flightParams);
                         }))
    return *error;
  design->flight = *flight_.value;
  for (const std::string& warning : design->intake.report.warnings) design->warnings.push_back(warning);
  if (!axisNote.empty()) design->warnings.push_back(axisNote);
  for (const std::string& warning : design->cut.warnings) design->warnings.push_back(warning);
  if (progress) progress("done", 1.0);
  return std::shared_ptr<const Design>(design);
}

nlohmann::json reportJson(const Design& design) {
  nlohmann::json report;
  report["model"] = design.modelName;
  report["version"] = SKY_VERSION;
  report["parameters"] = paramsToJson(design.params);
  report["input"] = toJson(design.intake.report);
  report["up_axis"] = design.upAxis;
  report["working_resolution"] = toJson(design.prepared);
  report["cut"] = toJson(design.cut);
  nlohmann::json ring = toJson(design.ring);
  double s = design.flight.scale;
  ring["final_size"] = {{"centre_mm", {design.ring.centre.x() * s * 1000, design.ring.centre.y() * s * 1000,
                                       design.ring.centre.z() * s * 1000}},
                        {"radius_mm", design.ring.radius * s * 1000},
                        {"diameter_mm", 2 * design.ring.radius * s * 1000},
                        {"circumference_mm", design.ring.circumference * s * 1000}};
  report["ring"] = ring;
  report["shape"] = toJson(design.fairing);
  report["physics"] = toJson(design.flight);
  report["warnings"] = design.warnings;
  nlohmann::json timings = nlohmann::json::object();
  double total = 0;
  for (const StageTiming& timing : design.timings) {
    timings[timing.stage + "_ms"] = timing.milliseconds;
    total += timing.milliseconds;
  }
  timings["total_ms"] = total;
  report["timings"] = timings;
  return report;
}

Result<std::vector<OutputFile>> designFiles(const Design& design) {
  std::vector<OutputFile> files;
  files.push_back({"report.json", bytesOf(reportJson(design).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n")});
  files.push_back({"optimized.obj", bytesOf(writeObj(finalSizeMillimetres(design.fairing.surface, design.flight.scale),
                                                     "optimized"))});
  return files;
}

}  // namespace sky
