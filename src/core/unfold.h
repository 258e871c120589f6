// Exact flattening of triangulated patches and its verification (ALGORITHMS.md §5).
// In: 3D triangles and the edges across which they stay joined. Out: 2D positions with every triangle's edge
// lengths equal to its 3D edge lengths up to rounding; checks for flipped triangles and 2D self-overlap.
// Method: strip unfolding as in papercraft unfolders — place a first triangle, then each next triangle across
// a shared edge (p, q) by the two-circle intersection on the far side, r = p + a ê + h ê⊥ with
// a = (ℓpr² − ℓqr² + |e|²)/(2|e|), h = √(ℓpr² − a²). A patch unfolds exactly when its joined triangles form a
// tree (every vertex on the boundary) or when it is intrinsically flat and simply connected.
#pragma once
#include <array>
#include <vector>

#include "core/mesh.h"
#include "core/pieces.h"
#include "core/result.h"

namespace sky {

// Per-corner layout: triangle t's corner k lands at corners[t][k]. `hinges` are pairs of triangles that share
// an edge; they should form a forest (extra pairs are ignored, breadth-first). Each tree of the forest is laid
// out in its own frame: its first triangle has its first edge on the +x axis from the origin. Triangles keep
// their orientation: counter-clockwise in 3D (seen from outside) is counter-clockwise in 2D.
std::vector<std::array<Vec2, 3>> unfoldAcrossHinges(const std::vector<Vec3>& positions,
                                                    const std::vector<Triangle>& triangles,
                                                    const std::vector<std::array<int, 2>>& hinges);

// One 2D position per vertex for a patch that is exactly developable as it is: connected, a topological disc
// whose interior vertices are flat (angle sum 2π), or a strip with every vertex on its boundary. Laid out
// breadth-first across every shared edge. Fails, saying why, when the layout is not isometric (relative edge
// error above 1e-9: an interior vertex is not flat, or the patch is not a disc) or the patch is disconnected.
Result<std::vector<Vec2>> unfoldPatch(const std::vector<Vec3>& positions, const std::vector<Triangle>& triangles);

// The boundary of a triangulated patch as vertex cycles (each edge used by one triangle, in the direction the
// triangle runs it: counter-clockwise around the patch for counter-clockwise triangles). Largest first.
// `vertexCount`: the vertices the triangles index (more are allowed: the work scales with the patch alone).
std::vector<std::vector<int>> patchBoundary(const std::vector<Triangle>& triangles, int vertexCount);

// The cycles patchBoundary makes from a patch's boundary sides (from, to), given in any order (a side given
// twice counts once): for a caller that knows its patch's boundary sides already.
std::vector<std::vector<int>> loopsOfBoundarySides(const std::vector<std::array<int, 2>>& sides);

// True when two segments of the list cross properly (interiors intersect at a single point, beyond rounding).
// Segments that share a vertex index, touch at an endpoint or overlap collinearly do not count: two pieces may
// meet along a cut line. With `minimumDepth` > 0 a crossing counts only when every endpoint lies further than
// that from the other segment's line (so two borders that graze each other by less do not). A uniform grid
// keeps this near-linear.
// `tryFirst` (may be null): pairs of positions in `segments` tested before the grid is made — where a caller
// expects a crossing, most often found there at once. The answer is the same.
bool segmentsCross(const std::vector<Vec2>& points, const std::vector<std::array<int, 2>>& segments,
                   double minimumDepth = 0, const std::vector<std::array<int, 2>>* tryFirst = nullptr);

struct UnfoldCheck {
  double maxEdgeError = 0;  // largest |ℓ2d − ℓ3d| / ℓ3d over all triangle edges
  double areaError = 0;     // |A2d − A3d| / A3d over the whole piece
  bool flipped = false;     // some triangle has non-positive signed area in 2D
  bool overlaps = false;    // the outline crosses itself (the paper would overlap)
  bool ok(double tolerance = 1e-9) const { return maxEdgeError < tolerance && !flipped && !overlaps; }
};

// Verifies a piece: isometry per triangle, orientation, and self-overlap of its 2D boundary. Overlap means a
// crossing of the outline deeper than `overlapDepth` metres (default 1 µm, far below what paper or a cutter
// resolves: two strip borders hinged together may graze each other by a fraction of that).
UnfoldCheck checkUnfolding(const Piece& piece, double overlapDepth = 1e-6);

}  // namespace sky
