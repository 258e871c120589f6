// Feature lines: the sharp creases a lantern should keep (and the later segmentation cuts along).
// In: a mesh and its edge topology. Out: a flag per edge whose dihedral angle exceeds a threshold, and those
// edges chained into polylines. Method: the classic dihedral-angle test (as in Mitani & Suzuki 2004 and
// most CAD meshers), chains broken at endpoints and junctions.
#pragma once
#include <vector>

#include "core/mesh.h"

namespace sky {

// The angle between the normals of the two triangles of an edge, in degrees (0 on a flat edge); 0 for a
// boundary or non-manifold edge.
double dihedralAngleDegrees(const Mesh& mesh, const EdgeTopology& topology, int edge);

// In: mesh, topology, threshold. Out: per edge, 1 when it is a manifold edge bent by more than the threshold.
std::vector<char> featureEdges(const Mesh& mesh, const EdgeTopology& topology, double angleDegrees = 35);

// Per vertex, 1 when it lies on a feature edge.
std::vector<char> featureVertices(const Mesh& mesh, const EdgeTopology& topology, const std::vector<char>& featureEdge);

// In: the feature flags. Out: vertex chains along feature edges, each running between two vertices where
// the feature lines end or branch (feature degree ≠ 2); closed loops repeat their first vertex at the end.
std::vector<std::vector<int>> featurePolylines(const Mesh& mesh, const EdgeTopology& topology,
                                               const std::vector<char>& featureEdge);

}  // namespace sky
