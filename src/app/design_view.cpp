// The design on screen (see design_view.h).
#include "app/design_view.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace sky::app {

Result<ShownDesign> shownDesign(std::vector<std::uint8_t> sceneBytes, const std::string& reportJson) {
  Result<web::DesignScene> scene = web::decodeScene(sceneBytes);
  if (!scene) return scene.error();
  ShownDesign shown;
  shown.scene = std::move(*scene);
  shown.report = nlohmann::json::parse(reportJson, nullptr, false);
  if (shown.report.is_discarded()) return invalidInput("the design's report is damaged; reload the page");
  shown.fileName = shown.report.value("file", std::string());

  const web::SceneMesh& input = shown.scene.input;
  if (input.vertexCount() > 0) {
    shown.boxMin = Eigen::Vector3f::Constant(1e30f);
    shown.boxMax = Eigen::Vector3f::Constant(-1e30f);
    for (int v = 0; v < input.vertexCount(); ++v) {
      const Eigen::Vector3f p(input.positions[3 * v], input.positions[3 * v + 1], input.positions[3 * v + 2]);
      shown.boxMin = shown.boxMin.cwiseMin(p);
      shown.boxMax = shown.boxMax.cwiseMax(p);
    }
  }

  // The piece borders come made by the worker (web::pieceBorderEnds).
  shown.seamEnds = std::move(shown.scene.seamEnds);
  return shown;
}

Eigen::Vector3f pieceColour(int piece) {
  const float hue = std::fmod(0.08f + 0.618034f * static_cast<float>(std::max(piece, 0)), 1.0f);
  const float saturation = piece % 2 == 0 ? 0.55f : 0.4f;
  const float value = 0.95f;
  // HSV to RGB.
  const float h = hue * 6.0f;
  const int sector = static_cast<int>(h) % 6;
  const float f = h - std::floor(h);
  const float p = value * (1 - saturation), q = value * (1 - saturation * f), t = value * (1 - saturation * (1 - f));
  switch (sector) {
    case 0: return {value, t, p};
    case 1: return {q, value, p};
    case 2: return {p, value, t};
    case 3: return {p, q, value};
    case 4: return {t, p, value};
    default: return {value, p, q};
  }
}

Eigen::Vector3f distanceColour(float t) {
  t = std::clamp(t, 0.0f, 1.0f);
  const Eigen::Vector3f cold(0.25f, 0.45f, 0.95f), middle(0.98f, 0.9f, 0.35f), hot(0.9f, 0.2f, 0.15f);
  return t < 0.5f ? Eigen::Vector3f(cold + (middle - cold) * (2 * t)) : Eigen::Vector3f(middle + (hot - middle) * (2 * t - 1));
}

int pickPiece(const ShownDesign& design, const Eigen::Vector3f& origin, const Eigen::Vector3f& direction) {
  const web::SceneMesh& paper = design.scene.developable;
  auto at = [&](int v) { return Eigen::Vector3f(paper.positions[3 * v], paper.positions[3 * v + 1], paper.positions[3 * v + 2]); };
  float nearest = 1e30f;
  int hit = -1;
  // Möller–Trumbore against every triangle: a few thousand, once per mouse move.
  for (int t = 0; t < paper.triangleCount(); ++t) {
    const Eigen::Vector3f a = at(paper.triangles[3 * t]);
    const Eigen::Vector3f edge1 = at(paper.triangles[3 * t + 1]) - a;
    const Eigen::Vector3f edge2 = at(paper.triangles[3 * t + 2]) - a;
    const Eigen::Vector3f p = direction.cross(edge2);
    const float determinant = edge1.dot(p);
    if (std::abs(determinant) < 1e-12f) continue;
    const Eigen::Vector3f s = origin - a;
    const float u = s.dot(p) / determinant;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3f q = s.cross(edge1);
    const float v = direction.dot(q) / determinant;
    if (v < 0 || u + v > 1) continue;
    const float distance = edge2.dot(q) / determinant;
    if (distance > 0 && distance < nearest) {
      nearest = distance;
      hit = t < static_cast<int>(design.scene.pieceOfTriangle.size()) ? design.scene.pieceOfTriangle[t] : -1;
    }
  }
  return hit;
}

}  // namespace sky::app
