#include "core/measure.h"

#include <Eigen/Geometry>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/cut.h"
#include "core/fairing.h"
#include "core/prepare.h"
#include "core/ring.h"

namespace sky {

SurfaceMeasures measureOpenSurface(const Mesh& surface, const std::vector<int>& opening, const Vec3& ringCentre) {
  SurfaceMeasures measures;
  measures.area = surfaceArea(surface);
  // Relative to the ring centre, so the fan's own terms vanish: ⅙ Σ (a−c)·((b−c)×(d−c)) over the faces is
  // the volume of the surface closed by the cone from c over the opening, whatever the loop's direction.
  double volume = 0;
  for (const Triangle& t : surface.triangles) {
    Vec3 a = surface.positions[t[0]] - ringCentre, b = surface.positions[t[1]] - ringCentre,
         c = surface.positions[t[2]] - ringCentre;
    volume += a.dot(b.cross(c));
  }
  measures.volume = volume / 6;
  if (measures.area > 0) {
    measures.volumeToArea = measures.volume / measures.area;
    measures.isoperimetricQuotient = 36 * M_PI * measures.volume * measures.volume / std::pow(measures.area, 3);
  }
  if (!opening.empty()) {
    double sum = 0;
    for (int v : opening) sum += (surface.positions[v] - ringCentre).norm();
    measures.ringRadius = sum / opening.size();
    double length = 0;
    for (size_t i = 0; i < opening.size(); ++i)
      length += (surface.positions[opening[(i + 1) % opening.size()]] - surface.positions[opening[i]]).norm();
    measures.ringCircumference = length;
  }
  return measures;
}

namespace {
nlohmann::json vector(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }
const char* kFrameNote = "lengths in the lantern frame (height 1); the final size comes from physics";
}  // namespace

nlohmann::json toJson(const SurfaceMeasures& m) {
  return {{"volume", m.volume},
          {"area", m.area},
          {"volume_to_area", m.volumeToArea},
          {"isoperimetric_quotient", m.isoperimetricQuotient},
          {"ring_radius", m.ringRadius},
          {"ring_circumference", m.ringCircumference}};
}

nlohmann::json toJson(const PrepareResult& prepared) {
  nlohmann::json rotation = nlohmann::json::array();
  for (int r = 0; r < 3; ++r)
    rotation.push_back({prepared.rotation(r, 0), prepared.rotation(r, 1), prepared.rotation(r, 2)});
  return {{"input_triangles", prepared.inputTriangles},
          {"working_triangles", prepared.workingTriangles},
          {"method", prepared.method},
          {"model_height", prepared.modelHeight},
          {"rotation", rotation},
          {"scale", prepared.scale},
          {"offset", vector(prepared.offset)}};
}

nlohmann::json toJson(const CutResult& cut) {
  nlohmann::json tried = nlohmann::json::array();
  for (const auto& [fraction, openings] : cut.tried) tried.push_back({{"fraction", fraction}, {"openings", openings}});
  return {{"height_fraction", cut.heightFraction},
          {"automatic", cut.automatic},
          {"plane_normal", vector(cut.planeNormal)},
          {"plane_offset", cut.planeOffset},
          {"removed_triangles", cut.removedTriangles},
          {"split_triangles", cut.splitTriangles},
          {"snapped_vertices", cut.snappedVertices},
          {"opening_vertices", cut.opening.size()},
          {"opening_radius", cut.openingRadius},
          {"lantern_radius", cut.lanternRadius},
          {"tried", tried},
          {"warnings", cut.warnings},
          {"note", kFrameNote}};
}

nlohmann::json toJson(const RingResult& ring) {
  return {{"centre", vector(ring.centre)},
          {"normal", vector(ring.normal)},
          {"radius", ring.radius},
          {"circumference", ring.circumference},
          {"roundness", ring.roundness},
          {"planarity", ring.planarity},
          {"rms_error", ring.rmsError},
          {"iterations", ring.iterations},
          {"warnings", ring.warnings},
          {"note", kFrameNote}};
}

nlohmann::json toJson(const FairingResult& fairing) {
  int features = 0;
  for (char f : fairing.featureEdge) features += f;
  return {{"before", toJson(fairing.before)},
          {"smoothed", toJson(fairing.smoothed)},
          {"after", toJson(fairing.after)},
          {"max_distance", fairing.maxDistance},
          {"rms_distance", fairing.rmsDistance},
          {"max_distance_away_from_ring", fairing.maxDistanceAwayFromRing},
          {"distance_bound", fairing.distanceBound},
          {"warnings", fairing.warnings},
          {"feature_edges", features},
          {"flow_steps", fairing.flowSteps},
          {"flow_stop", fairing.flowStop},
          {"note", kFrameNote}};
}

}  // namespace sky
