#include "core/mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <limits>
#include <unordered_map>

namespace sky {

BoundingBox boundingBox(const Mesh& mesh) {
  BoundingBox box;
  if (mesh.positions.empty()) return box;
  box.min = Vec3::Constant(std::numeric_limits<double>::infinity());
  box.max = -box.min;
  for (const Vec3& p : mesh.positions) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

Vec3 triangleNormal(const Mesh& mesh, int triangle) {
  const Triangle& t = mesh.triangles[triangle];
  Vec3 n = (mesh.positions[t[1]] - mesh.positions[t[0]]).cross(mesh.positions[t[2]] - mesh.positions[t[0]]);
  double length = n.norm();
  return length > 0 ? Vec3(n / length) : Vec3::Zero();
}

double triangleArea(const Mesh& mesh, int triangle) {
  const Triangle& t = mesh.triangles[triangle];
  return 0.5 * (mesh.positions[t[1]] - mesh.positions[t[0]]).cross(mesh.positions[t[2]] - mesh.positions[t[0]]).norm();
}

double surfaceArea(const Mesh& mesh) {
  double area = 0;
  for (int t = 0; t < mesh.triangleCount(); ++t) area += triangleArea(mesh, t);
  return area;
}

double signedVolume(const Mesh& mesh) {
  double volume = 0;
  for (const Triangle& t : mesh.triangles)
    volume += mesh.positions[t[0]].dot(mesh.positions[t[1]].cross(mesh.positions[t[2]]));
  return volume / 6.0;
}

int EdgeTopology::edgeIndex(int a, int b) const {
  if (a < 0 || a >= static_cast<int>(vertexEdges.size())) return -1;
  for (const auto& [other, edge] : vertexEdges[a])
    if (other == b) return edge;
  return -1;
}

EdgeTopology edgeTopology(const Mesh& mesh) {
  EdgeTopology topology;
  topology.vertexEdges.resize(mesh.positions.size());
  topology.triangleEdges.resize(mesh.triangles.size());
  // Each list allocated once at its final size (a vertex has at most two edges per triangle corner, an edge
  // of a manifold mesh two triangles): growing them one push at a time cost more than the walk itself.
  {
    std::vector<int> corners(mesh.positions.size(), 0);
    for (const Triangle& t : mesh.triangles)
      for (int v : t)
        if (v >= 0 && v < static_cast<int>(corners.size())) ++corners[v];
    for (size_t v = 0; v < corners.size(); ++v) topology.vertexEdges[v].reserve(corners[v] + 2);
    topology.edges.reserve(mesh.triangles.size() * 3 / 2 + 16);
    topology.edgeTriangles.reserve(mesh.triangles.size() * 3 / 2 + 16);
  }
  for (int t = 0; t < mesh.triangleCount(); ++t) {
    for (int k = 0; k < 3; ++k) {
      int a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      int edge = topology.edgeIndex(a, b);
      if (edge < 0) {
        edge = static_cast<int>(topology.edges.size());
        topology.edges.push_back({std::min(a, b), std::max(a, b)});
        topology.edgeTriangles.emplace_back();
        topology.edgeTriangles.back().reserve(2);
        topology.vertexEdges[a].push_back({b, edge});
        topology.vertexEdges[b].push_back({a, edge});
      }
      topology.edgeTriangles[edge].push_back(t);
      topology.triangleEdges[t][k] = edge;
    }
  }
  return topology;
}

std::vector<std::vector<int>> boundaryLoops(const Mesh& mesh, const EdgeTopology& topology) {
  // Directed boundary half-edges a→b as they run in their one triangle.
  std::unordered_multimap<int, std::pair<int, int>> outgoing;  // a -> (b, edge)
  for (int e = 0; e < static_cast<int>(topology.edges.size()); ++e) {
    if (topology.edgeTriangles[e].size() != 1) continue;
    const Triangle& t = mesh.triangles[topology.edgeTriangles[e][0]];
    for (int k = 0; k < 3; ++k) {
      int a = t[k], b = t[(k + 1) % 3];
      if (std::min(a, b) == topology.edges[e][0] && std::max(a, b) == topology.edges[e][1]) {
        outgoing.insert({a, {b, e}});
        break;
      }
    }
  }
  std::vector<char> used(topology.edges.size(), 0);
  std::vector<std::vector<int>> loops;
  for (const auto& [start, first] : outgoing) {
    if (used[first.second]) continue;
    std::vector<int> loop{start};
    used[first.second] = 1;
    int current = first.first;
    while (current != start) {
      loop.push_back(current);
      int next = -1;
      auto range = outgoing.equal_range(current);
      for (auto it = range.first; it != range.second; ++it)
        if (!used[it->second.second]) {
          used[it->second.second] = 1;
          next = it->second.first;
          break;
        }
      if (next < 0) break;  // an open chain (non-manifold boundary): keep what was walked
      current = next;
    }
    loops.push_back(std::move(loop));
  }
  std::sort(loops.begin(), loops.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return loops;
}

int connectedComponents(const Mesh& mesh, const EdgeTopology& topology, std::vector<int>& componentOfTriangle) {
  componentOfTriangle.assign(mesh.triangles.size(), -1);
  int count = 0;
  std::vector<int> stack;
  for (int seed = 0; seed < mesh.triangleCount(); ++seed) {
    if (componentOfTriangle[seed] >= 0) continue;
    componentOfTriangle[seed] = count;
    stack.push_back(seed);
    while (!stack.empty()) {
      int t = stack.back();
      stack.pop_back();
      for (int edge : topology.triangleEdges[t])
        for (int neighbour : topology.edgeTriangles[edge])
          if (componentOfTriangle[neighbour] < 0) {
            componentOfTriangle[neighbour] = count;
            stack.push_back(neighbour);
          }
    }
    ++count;
  }
  return count;
}

Mesh subMesh(const Mesh& mesh, const std::vector<int>& triangles, std::vector<int>* newIndexOfVertex) {
  std::vector<int> map(mesh.positions.size(), -1);
  Mesh result;
  for (int t : triangles) {
    Triangle out;
    for (int k = 0; k < 3; ++k) {
      int v = mesh.triangles[t][k];
      if (map[v] < 0) {
        map[v] = result.vertexCount();
        result.positions.push_back(mesh.positions[v]);
      }
      out[k] = map[v];
    }
    result.triangles.push_back(out);
  }
  if (newIndexOfVertex) *newIndexOfVertex = std::move(map);
  return result;
}

std::vector<int> mortonOrder(const std::vector<Vec3>& points) {
  Eigen::AlignedBox3d box;
  for (const Vec3& p : points) box.extend(p);
  const Vec3 extent = box.sizes().cwiseMax(Vec3::Constant(1e-300));
  auto spread = [](std::uint64_t x) {  // 21 bits → every third of 63
    x &= 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffffULL;
    x = (x | x << 16) & 0x1f0000ff0000ffULL;
    x = (x | x << 8) & 0x100f00f00f00f00fULL;
    x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
    x = (x | x << 2) & 0x1249249249249249ULL;
    return x;
  };
  std::vector<std::pair<std::uint64_t, int>> keyed(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3 unit = (points[i] - box.min()).cwiseQuotient(extent);
    std::uint64_t code = 0;
    for (int axis = 0; axis < 3; ++axis)
      code |= spread(static_cast<std::uint64_t>(std::clamp(unit[axis], 0.0, 1.0) * 2097151.0)) << axis;
    keyed[i] = {code, static_cast<int>(i)};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<int> order(points.size());
  for (size_t i = 0; i < keyed.size(); ++i) order[i] = keyed[i].second;
  return order;
}

}  // namespace sky
