// Shape measures of the open lantern, and the report sections of the shape stages.
// In: an open surface, its opening and the ring centre. Out: the volume the lantern holds (the surface
// closed by the ring's disk), the paper area, V/A and the scale-free isoperimetric quotient 36πV²/A³
// (ALGORITHMS.md §3); JSON for the report's "cut", "ring" and "shape" sections.
#pragma once
#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "core/mesh.h"

namespace sky {

struct CutResult;
struct RingResult;
struct FairingResult;
struct PrepareResult;

// (Named SurfaceMeasures: physics.h owns ShapeMeasures, its input.) In the lantern frame (height 1): multiply lengths by s, areas by s², volumes by s³ for the final size.
struct SurfaceMeasures {
  double volume = 0, area = 0, volumeToArea = 0, isoperimetricQuotient = 0;  // 36πV²/A³, 1 for a sphere
  double ringRadius = 0, ringCircumference = 0;
};

// In: the open surface, its opening loop, the ring centre. Out: the measures. Method: V = ⅙ Σ x_a·(x_b × x_c)
// over the faces plus a fan from the ring centre over the opening (the disk that closes the lantern); the
// area is the paper only; the ring radius is the mean distance of the opening from the centre.
SurfaceMeasures measureOpenSurface(const Mesh& surface, const std::vector<int>& opening, const Vec3& ringCentre);

// Report sections, snake_case keys, lengths in the lantern frame (the final size comes from physics).
nlohmann::json toJson(const SurfaceMeasures& measures);
nlohmann::json toJson(const PrepareResult& prepared);
nlohmann::json toJson(const CutResult& cut);
nlohmann::json toJson(const RingResult& ring);
nlohmann::json toJson(const FairingResult& fairing);

}  // namespace sky
