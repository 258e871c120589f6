// The ring: the circle the opening is glued to (the bamboo frame of Lin et al. 2014).
// In: the open surface and its opening loop. Out: the best-fitting circle in the loop's plane and one target
// point on it per opening vertex. Method [ours, after the paper's use of GSL's Levenberg–Marquardt]: a
// least-squares plane through the loop, Kåsa's algebraic circle fit as the start, then Levenberg–Marquardt
// (Eigen's unsupported NonLinearOptimization) on the geometric error Σ(‖pᵢ − c‖ − r)².
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "core/result.h"

namespace sky {

struct RingParams {
  std::optional<double> fixedRadius;  // lantern frame; nullopt = the fitted radius
};

struct RingResult {
  Vec3 centre = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();  // of the ring's plane, pointing into the lantern
  double radius = 0, circumference = 0;
  double roundness = 0;         // (max − min distance of the loop from the centre) / radius, before fairing
  double planarity = 0;         // largest distance of the loop from the ring's plane / radius, before fairing
  double rmsError = 0;          // RMS of ‖pᵢ − c‖ − r over the projected loop
  int iterations = 0;           // Levenberg–Marquardt iterations
  // One per opening vertex, on the circle, in the loop's order with its arc-length spacing.
  std::vector<Vec3> targets;
  std::vector<std::string> warnings;  // e.g. an opening far from round, which the ring will reshape
};

// A circle fitted to points in a plane: centre (2D) and radius, Kåsa start refined by Levenberg–Marquardt.
// With fixedRadius only the centre is fitted. Exposed for tests and for fits the later stages may need.
struct Circle2 {
  Vec2 centre = Vec2::Zero();
  double radius = 0;
  int iterations = 0;
};
Circle2 fitCircleKasa(const std::vector<Vec2>& points);
Circle2 fitCircle(const std::vector<Vec2>& points, std::optional<double> fixedRadius = std::nullopt);

// In: the cut surface and its opening (vertex cycle). Out: the ring and its targets, or an error when the
// loop is too short or degenerate.
Result<RingResult> fitRing(const Mesh& surface, const std::vector<int>& opening, const RingParams& params);

}  // namespace sky
