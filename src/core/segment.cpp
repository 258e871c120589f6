#include "core/segment.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>

namespace sky {

std::vector<char> featureEdges(const Mesh& surface, const EdgeTopology& topology, double angleDegrees) {
  std::vector<char> feature(topology.edges.size(), 0);
  double threshold = std::cos(angleDegrees * M_PI / 180.0);
  for (size_t e = 0; e < topology.edges.size(); ++e) {
    if (topology.edgeTriangles[e].size() != 2) continue;
    Vec3 a = triangleNormal(surface, topology.edgeTriangles[e][0]);
    Vec3 b = triangleNormal(surface, topology.edgeTriangles[e][1]);
    if (a.dot(b) < threshold) feature[e] = 1;
  }
  return feature;
}

std::vector<double> angleDefects(const Mesh& surface, const EdgeTopology& topology) {
  std::vector<double> defect(surface.positions.size(), 2 * M_PI);
  std::vector<char> boundary(surface.positions.size(), 0);
  for (size_t e = 0; e < topology.edges.size(); ++e)
    if (topology.edgeTriangles[e].size() != 2) boundary[topology.edges[e][0]] = boundary[topology.edges[e][1]] = 1;
  for (const Triangle& t : surface.triangles)
    for (int k = 0; k < 3; ++k) {
      Vec3 u = surface.positions[t[(k + 1) % 3]] - surface.positions[t[k]];
      Vec3 v = surface.positions[t[(k + 2) % 3]] - surface.positions[t[k]];
      defect[t[k]] -= std::atan2(u.cross(v).norm(), u.dot(v));
    }
  for (size_t v = 0; v < defect.size(); ++v)
    if (boundary[v]) defect[v] = 0;
  return defect;
}

Segmentation segmentSurface(const Mesh& surface, const std::vector<int>& opening,
                            const std::vector<char>& featureEdge, const SegmentParams& params) {
  Segmentation result;
  EdgeTopology topology = edgeTopology(surface);
  const int triangles = surface.triangleCount();
  auto isFeature = [&](int e) { return e < static_cast<int>(featureEdge.size()) && featureEdge[e]; };
  // Flood fill across manifold, non-feature edges.
  std::vector<int> region(triangles, -1);
  int regions = 0;
  std::vector<int> stack;
  for (int seed = 0; seed < triangles; ++seed) {
    if (region[seed] >= 0) continue;
    region[seed] = regions;
    stack.push_back(seed);
    while (!stack.empty()) {
      int t = stack.back();
      stack.pop_back();
      for (int e : topology.triangleEdges[t]) {
        if (isFeature(e) || topology.edgeTriangles[e].size() != 2) continue;
        for (int n : topology.edgeTriangles[e])
          if (region[n] < 0) {
            region[n] = regions;
            stack.push_back(n);
          }
      }
    }
    ++regions;
  }
  // Merge tiny regions, smallest first, into the neighbour with the longest shared border.
  double total = surfaceArea(surface);
  std::vector<int> parent(regions);
  for (int r = 0; r < regions; ++r) parent[r] = r;
  auto find = [&](int r) {
    while (parent[r] != r) r = parent[r] = parent[parent[r]];
    return r;
  };
  for (int pass = 0; pass < 8; ++pass) {
    std::vector<double> area(regions, 0);
    for (int t = 0; t < triangles; ++t) area[find(region[t])] += triangleArea(surface, t);
    std::vector<std::map<int, double>> border(regions);
    for (size_t e = 0; e < topology.edges.size(); ++e) {
      if (topology.edgeTriangles[e].size() != 2) continue;
      int a = find(region[topology.edgeTriangles[e][0]]), b = find(region[topology.edgeTriangles[e][1]]);
      if (a == b) continue;
      double length = (surface.positions[topology.edges[e][0]] - surface.positions[topology.edges[e][1]]).norm();
      border[a][b] += length;
      border[b][a] += length;
    }
    std::vector<int> order;
    for (int r = 0; r < regions; ++r)
      if (find(r) == r) order.push_back(r);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return area[a] < area[b]; });
    bool changed = false;
    for (int r : order) {
      if (find(r) != r || area[r] >= params.minRegionFraction * total) continue;
      int best = -1;
      double bestLength = 0;
      for (const auto& [other, length] : border[r])
        if (find(other) != r && length > bestLength) {
          bestLength = length;
          best = find(other);
        }
      if (best < 0) continue;
      parent[r] = best;
      area[best] += area[r];
      ++result.mergedRegions;
      changed = true;
    }
    if (!changed) break;
  }
  // Renumber.
  std::vector<int> number(regions, -1);
  result.regions = 0;
  result.regionOfTriangle.resize(triangles);
  for (int t = 0; t < triangles; ++t) {
    int root = find(region[t]);
    if (number[root] < 0) number[root] = result.regions++;
    result.regionOfTriangle[t] = number[root];
  }
  result.seamEdge.assign(topology.edges.size(), 0);
  for (size_t e = 0; e < topology.edges.size(); ++e) {
    const auto& users = topology.edgeTriangles[e];
    if (users.size() == 2 && result.regionOfTriangle[users[0]] != result.regionOfTriangle[users[1]])
      result.seamEdge[e] = 1;
  }
  result.regionArea.assign(result.regions, 0);
  result.regionCurvature.assign(result.regions, 0);
  for (int t = 0; t < triangles; ++t) result.regionArea[result.regionOfTriangle[t]] += triangleArea(surface, t);
  // Each interior vertex's defect goes to the region of its triangles, shared by angle-free equal split.
  std::vector<double> defect = angleDefects(surface, topology);
  std::vector<std::vector<int>> regionsOfVertex(surface.positions.size());
  for (int t = 0; t < triangles; ++t)
    for (int v : surface.triangles[t]) regionsOfVertex[v].push_back(result.regionOfTriangle[t]);
  for (size_t v = 0; v < defect.size(); ++v) {
    if (regionsOfVertex[v].empty()) continue;
    for (int r : regionsOfVertex[v]) result.regionCurvature[r] += defect[v] / regionsOfVertex[v].size();
  }
  (void)opening;  // the ring is the surface boundary: the flood fill already stops there
  return result;
}

}  // namespace sky
