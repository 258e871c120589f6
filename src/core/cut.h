// The bottom cut: opens the closed lantern-frame mesh with a plane and keeps the part above.
// In: a mesh in the lantern frame (up +Z, lowest point z = 0, height 1). Out: the open surface above the
// plane with exactly one opening (its boundary loop on the plane), or an error that says what the plane left
// and which height works. Method: Lin et al. 2014 §3 (the user cuts the model open with a plane); crossing
// triangles are clipped exactly on the plane after snapping near-plane vertices onto it (no slivers); the
// automatic height is the lowest plane from 2% up that leaves one opening and one part. A handle (a kitten's
// tail loop) is kept: it is a tube of paper like the rest, and refusing it would cut away all below it.
#pragma once
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/mesh.h"
#include "core/result.h"

namespace sky {

struct CutParams {
  std::optional<double> heightFraction;  // nullopt = auto
  double tiltDegrees = 0;                // plane normal tilted away from +Z by this angle
  double tiltAzimuthDegrees = 0;         // towards this direction in the XY plane (0 = +X)
};

struct CutResult {
  Mesh surface;                // the part above the plane
  std::vector<int> opening;    // the boundary loop (vertex cycle) of the opening, as the triangles run
  double heightFraction = 0;   // where the plane crosses the lantern's axis, fraction of the height
  bool automatic = false;
  std::vector<std::pair<double, int>> tried;  // (fraction, openings) looked at while choosing or suggesting
  std::vector<std::string> triedRefusals;     // per entry of `tried`: what refused that plane ("" if none)
  int handles = 0;                            // of the part kept (genus)
  Vec3 planeNormal = Vec3::UnitZ();           // points into the kept part
  double planeOffset = 0;                     // the plane is planeNormal·x = planeOffset
  int removedTriangles = 0;                   // input triangles entirely below the plane
  int splitTriangles = 0;                     // input triangles clipped by the plane
  int snappedVertices = 0;                    // vertices moved onto the plane to avoid slivers
  double openingRadius = 0;   // mean distance of the opening from its centre (a first guess at the ring)
  double lanternRadius = 0;   // largest distance of the surface from the axis through the opening's centre
  // An opening narrower than this share of the lantern's radius puts the flame close to the paper and lets
  // little hot air in (a note says so).
  static constexpr double kSmallOpening = 0.25;
  bool smallOpening() const { return lanternRadius > 0 && openingRadius < kSmallOpening * lanternRadius; }
  std::vector<std::string> warnings;
};

// What a plane at one height leaves behind, counted without building the cut mesh (used by the search).
struct CutCount {
  int openings = 0;        // boundary loops lying on the plane
  int holesAbove = 0;      // boundary loops (holes of the input) reaching above the plane
  double holeTop = 0;      // highest point of those holes, fraction of the height
  int components = 0;      // connected parts above the plane
  int genus = 0;           // handles of the part above (a kitten's tail loop): allowed, reported
  int pinches = 0;         // boundary points where two loops touch (the plane just grazes a saddle)
  bool good() const { return openings == 1 && holesAbove == 0 && components == 1 && pinches == 0; }
};

// What refuses a plane, in words ("3 openings", "2 holes of the model above the plane (up to 69% of the
// height)"); empty when the count is good.
std::string describeRefusal(const CutCount& count);

// In: a lantern-frame mesh, a height fraction and the tilt. Out: the counts for that plane.
CutCount countCut(const Mesh& lanternFrame, double heightFraction, const CutParams& tilt);

// In: a lantern-frame mesh and the parameters. Out: the open surface above the plane, or an error naming what
// was found (openings, parts, holes above, a handle) and a height that works. Method: exact clipping after
// snapping, then a scan in 1% steps refined by bisection for the automatic height.
Result<CutResult> cutOpen(const Mesh& lanternFrame, const CutParams& params);

}  // namespace sky
