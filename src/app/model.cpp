// Loading what the app shows (see model.h).
#include "app/model.h"

#include <optional>

#include "core/io/read.h"
#include "core/prepare.h"
#include "core/samples.h"

namespace sky::app {
namespace {

std::string lastPathPart(const std::string& path) {
  const std::size_t slash = path.find_last_of("/\\");
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// Only a rotation: the counts, the proportions and the file's units stay those the report gives.
Mesh upright(Mesh mesh, const std::string& up) {
  const Result<Eigen::Matrix3d> rotation = upRotation(up.empty() ? "+z" : up);
  if (!rotation) return mesh;
  for (Vec3& position : mesh.positions) position = rotation.value() * position;
  return mesh;
}

Result<ShownModel> checked(const std::string& fileName, const RawModel& raw) {
  Result<IntakeResult> result = intake(raw);
  if (!result) return result.error();
  ShownModel shown;
  shown.fileName = fileName;
  shown.report = std::move(result->report);
  shown.mesh = upright(std::move(result->mesh), shown.report.upGuess);
  shown.reportJson = toJson(shown.report);
  shown.reportJson["file"] = fileName;
  return shown;
}

}  // namespace

Result<ShownModel> loadModel(const web::LoadRequest& request) {
  const SidecarLoader sidecars = [&request](const std::string& uri) -> std::optional<std::vector<std::uint8_t>> {
    const std::optional<std::string> path = sidecarPath(uri);
    if (!path) return std::nullopt;  // outside the model's folder: never served
    auto found = request.sidecars.find(*path);
    if (found == request.sidecars.end()) found = request.sidecars.find(lastPathPart(*path));
    if (found == request.sidecars.end()) return std::nullopt;
    return found->second;
  };
  Result<RawModel> raw = readModel(request.fileName, request.bytes, sidecars);
  if (!raw) return raw.error();
  return checked(request.fileName, *raw);
}

Result<ShownModel> loadSample(const std::string& name) {
  Result<Mesh> mesh = sampleMesh(name);
  if (!mesh) return mesh.error();
  RawModel raw;
  raw.format = "sample";
  raw.fileVertices = mesh->vertexCount();
  raw.filePolygons = mesh->triangleCount();
  raw.mesh = std::move(*mesh);
  return checked(name, raw);
}

}  // namespace sky::app
