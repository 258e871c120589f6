// Shape optimization: smooths the open surface, makes its opening the ring, and raises the volume-to-area
// ratio, keeping feature lines and staying close to the input.
// In: the cut surface, its opening and the fitted ring. Out: the optimized surface (same connectivity), its
// measures before and after, and how far it moved. Method [ours, after the three goals of Lin et al. 2014]:
// (1) a least-squares mesh (Sorkine & Cohen-Or 2004) that damps the Laplacian coordinates' high frequencies
// with the cotangent Laplacian, ring vertices as hard targets on the circle, feature vertices kept;
// (2) a few steps of volume-preserving mean-curvature flow with a frozen stiffness matrix (conformalized
// MCF, Kazhdan, Solomon & Ben-Chen 2012), ring fixed, features softly anchored, bounded in distance.
#pragma once
#include <vector>

#include "core/mesh.h"
#include "core/measure.h"
#include "core/result.h"
#include "core/ring.h"

namespace sky {

struct FairingParams {
  double smoothing = 0.7;       // 1 − w of ALGORITHMS.md: how much of the fine detail is removed (0 = none)
  double smoothingScale = 0.04; // detail shorter than about this (fraction of the height) counts as fine
  double featureAngle = 35;     // degrees; edges bent more than this are kept
  double volumeToArea = 0.5;    // strength of the V/A flow, 0 = off
  double maxDistance = 0.05;    // bound on how far the surface may move, fraction of height
  int maxFlowSteps = 8;
};

struct FairingResult {
  Mesh surface;
  std::vector<int> opening;          // the same vertex cycle, now on the ring
  std::vector<char> featureEdge;     // per edge of edgeTopology(surface), found on the input
  SurfaceMeasures before, smoothed, after;  // see measure.h; smoothed = after step 1, before the flow
  double maxDistance = 0, rmsDistance = 0;  // from the input, over the vertices
  double maxDistanceAwayFromRing = 0;       // the same, leaving out the ring's own move
  std::vector<double> vertexDistance;       // from the input, per vertex
  int flowSteps = 0;
  std::string flowStop;              // why the flow stopped: "off", "steps", "no gain", "distance bound"
  double distanceBound = 0;          // params.maxDistance, for the report
  // The bound holds the flow; the smoothing keeps the shape but must follow the ring, a hard constraint, so
  // where the opening was far from round the surface beside it moves more. Said here when it does.
  std::vector<std::string> warnings;
};

// In: the cut surface, its opening (vertex cycle), the ring (targets in the opening's order), parameters.
// Out: the optimized surface with its measures, or an error when the sparse system cannot be factored.
Result<FairingResult> fairSurface(const Mesh& surface, const std::vector<int>& opening, const RingResult& ring,
                                  const FairingParams& params);

}  // namespace sky
