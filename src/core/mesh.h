// The mesh type shared by every stage and its basic measures.
// In: nothing. Out: an indexed triangle mesh (positions + triangles, libigl style) and free functions that
// measure it: area, signed volume, bounding box, edge topology, boundary loops, connected components.
#pragma once
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace sky {

using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;
using Triangle = std::array<int, 3>;

// An indexed triangle mesh. Triangles are counter-clockwise seen from outside (outward normals).
struct Mesh {
  std::vector<Vec3> positions;
  std::vector<Triangle> triangles;
  int vertexCount() const { return static_cast<int>(positions.size()); }
  int triangleCount() const { return static_cast<int>(triangles.size()); }
};

struct BoundingBox {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();
  Vec3 extent() const { return max - min; }
  double diagonal() const { return extent().norm(); }
};

// `point` turned by `angle` radians counter-clockwise about the origin.
inline Vec2 rotated(const Vec2& point, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * point.x() - s * point.y(), s * point.x() + c * point.y()};
}

// `values` grouped by their `keys` (one each, in 0 … keyCount − 1), in place: a counting sort, stable. Returns
// each group's start (keyCount + 1 offsets): group k is values[start[k]] … values[start[k + 1] − 1].
template <typename T>
std::vector<int> groupByKey(const std::vector<int>& keys, int keyCount, std::vector<T>& values) {
  std::vector<int> start(static_cast<size_t>(keyCount) + 1, 0);
  for (int key : keys) ++start[key + 1];
  for (int k = 0; k < keyCount; ++k) start[k + 1] += start[k];
  std::vector<T> grouped(values.size());
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (size_t i = 0; i < keys.size(); ++i) grouped[fill[keys[i]]++] = std::move(values[i]);
  values = std::move(grouped);
  return start;
}

BoundingBox boundingBox(const Mesh& mesh);
Vec3 triangleNormal(const Mesh& mesh, int triangle);  // unit normal (zero for a degenerate triangle)
double triangleArea(const Mesh& mesh, int triangle);
double surfaceArea(const Mesh& mesh);
// ⅙ Σ x_a·(x_b × x_c): the enclosed volume of a closed, outward-oriented mesh.
double signedVolume(const Mesh& mesh);

// Undirected edge topology. Each edge lists the triangles that use it (2 for an interior manifold edge,
// 1 on the boundary, more when non-manifold).
struct EdgeTopology {
  std::vector<std::array<int, 2>> edges;        // vertex pairs, first < second
  std::vector<std::vector<int>> edgeTriangles;  // triangles using each edge
  std::vector<std::array<int, 3>> triangleEdges;  // edge of (t[0],t[1]), (t[1],t[2]), (t[2],t[0])
  int edgeIndex(int a, int b) const;            // -1 when the edge does not exist
  std::vector<std::vector<std::pair<int, int>>> vertexEdges;  // per vertex: (other vertex, edge)
};
EdgeTopology edgeTopology(const Mesh& mesh);

// Closed boundary loops as vertex cycles, oriented as the triangles' edges run along them.
// Non-manifold boundary configurations are walked greedily; every boundary edge lands in exactly one loop.
std::vector<std::vector<int>> boundaryLoops(const Mesh& mesh, const EdgeTopology& topology);

// Per-triangle component id (triangles connected through shared edges); returns the component count.
int connectedComponents(const Mesh& mesh, const EdgeTopology& topology, std::vector<int>& componentOfTriangle);

// A copy with only the listed triangles and the vertices they use (old→new vertex map optional).
Mesh subMesh(const Mesh& mesh, const std::vector<int>& triangles, std::vector<int>* newIndexOfVertex = nullptr);

// In: points. Out: their indices sorted by the Morton code (Z-order: the bits of x, y and z interleaved) of
// their cell in a 2^21 grid over the points' box, ties by index — an order along a curve that keeps points
// near in space mostly near in the list.
std::vector<int> mortonOrder(const std::vector<Vec3>& points);

}  // namespace sky
