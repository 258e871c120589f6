// Feature-aware regions of the optimized surface: where the paper pieces may be cut apart (ALGORITHMS.md §4).
// In: the open surface, its opening loop and its feature edges (per edge of edgeTopology(surface)). Out: a
// region per triangle — regions are bounded by feature lines and the ring, tiny regions are merged into the
// neighbour they share the longest border with — and each region's area and total Gaussian curvature.
// Method: flood fill across non-feature edges (Mitani & Suzuki 2004 segment before making strips the same way).
#pragma once
#include <vector>

#include "core/features.h"
#include "core/mesh.h"

namespace sky {

struct SegmentParams {
  double featureAngle = 35;          // degrees; used by featureEdges() when the caller has none
  double minRegionFraction = 0.02;   // regions below this share of the total area join a neighbour
  // A feature line that ends inside the surface bounds no region. Such a line, if at least this long (as a
  // share of the bounding-box diagonal), is extended from each loose end along the shortest, sharpest path
  // to another feature line or the ring (at most `extensionRatio` times its own length), so it becomes a
  // region border and so a seam.
  double minDanglingFraction = 0.01;
  double extensionRatio = 1.5;
};

struct Segmentation {
  std::vector<int> regionOfTriangle;
  int regions = 0;
  std::vector<char> seamEdge;            // per edge of edgeTopology(surface): a border between two regions
  std::vector<double> regionArea;        // m²
  std::vector<double> regionCurvature;   // ∫K over the region (angle defects of its interior vertices), sr
  std::vector<double> vertexDefect;      // per vertex: angleDefects(surface, topology)
  int mergedRegions = 0;                 // tiny regions that were joined to a neighbour
  int extendedLines = 0;                 // loose feature ends extended to close a region
};

// featureEdges() (edges whose dihedral angle exceeds a threshold) lives in features.h.

// Regions bounded by `featureEdge` (may be empty: one region per connected component).
Segmentation segmentSurface(const Mesh& surface, const std::vector<int>& opening,
                            const std::vector<char>& featureEdge, const SegmentParams& params);
// The same with the surface's edge topology (edgeTopology(surface)) at hand: `featureEdge` indexes its edges.
Segmentation segmentSurface(const Mesh& surface, const EdgeTopology& topology, const std::vector<int>& opening,
                            const std::vector<char>& featureEdge, const SegmentParams& params);

// Angle defect 2π − Σθ at each vertex (0 for boundary vertices): the discrete Gaussian curvature.
std::vector<double> angleDefects(const Mesh& surface, const EdgeTopology& topology);
// The same with the border vertices given (`onBorder` per vertex: 1 where the vertex has no defect).
std::vector<double> angleDefects(const Mesh& surface, const std::vector<char>& onBorder);

}  // namespace sky
