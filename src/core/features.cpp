#include "core/features.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace sky {

double dihedralAngleDegrees(const Mesh& mesh, const EdgeTopology& topology, int edge) {
  const auto& faces = topology.edgeTriangles[edge];
  if (faces.size() != 2) return 0;
  Vec3 a = triangleNormal(mesh, faces[0]), b = triangleNormal(mesh, faces[1]);
  if (a.isZero() || b.isZero()) return 0;
  // atan2 of |a×b| and a·b stays accurate near 0° and 180°, where acos does not.
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

std::vector<char> featureEdges(const Mesh& mesh, const EdgeTopology& topology, double angleDegrees) {
  std::vector<char> feature(topology.edges.size(), 0);
  for (int e = 0; e < static_cast<int>(topology.edges.size()); ++e)
    feature[e] = dihedralAngleDegrees(mesh, topology, e) > angleDegrees ? 1 : 0;
  return feature;
}

std::vector<char> featureVertices(const Mesh& mesh, const EdgeTopology& topology, const std::vector<char>& featureEdge) {
  std::vector<char> onFeature(mesh.positions.size(), 0);
  for (int e = 0; e < static_cast<int>(topology.edges.size()); ++e)
    if (featureEdge[e]) onFeature[topology.edges[e][0]] = onFeature[topology.edges[e][1]] = 1;
  return onFeature;
}

std::vector<std::vector<int>> featurePolylines(const Mesh& mesh, const EdgeTopology& topology,
                                               const std::vector<char>& featureEdge) {
  const int vertexCount = mesh.vertexCount();
  std::vector<int> degree(vertexCount, 0);
  for (int e = 0; e < static_cast<int>(topology.edges.size()); ++e)
    if (featureEdge[e]) ++degree[topology.edges[e][0]], ++degree[topology.edges[e][1]];
  std::vector<char> used(topology.edges.size(), 0);
  std::vector<std::vector<int>> polylines;
  auto walk = [&](int start, int firstEdge, int firstNext) {
    std::vector<int> chain{start};
    used[firstEdge] = 1;
    int current = firstNext;
    while (true) {
      chain.push_back(current);
      if (current == start || degree[current] != 2) break;
      int next = -1;
      for (const auto& [other, edge] : topology.vertexEdges[current])
        if (featureEdge[edge] && !used[edge]) {
          used[edge] = 1;
          next = other;
          break;
        }
      if (next < 0) break;
      current = next;
    }
    polylines.push_back(std::move(chain));
  };
  // Open chains first, from their ends and junctions; what remains are closed loops.
  for (int pass = 0; pass < 2; ++pass)
    for (int v = 0; v < vertexCount; ++v) {
      if (degree[v] == 0 || (pass == 0 && degree[v] == 2)) continue;
      for (const auto& [other, edge] : topology.vertexEdges[v])
        if (featureEdge[edge] && !used[edge]) walk(v, edge, other);
    }
  return polylines;
}

}  // namespace sky
