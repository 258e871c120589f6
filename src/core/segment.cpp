#include "core/segment.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <functional>
#include <limits>
#include <cmath>
#include <map>
#include <queue>

namespace sky {

std::vector<double> angleDefects(const Mesh& surface, const EdgeTopology& topology) {
  std::vector<char> boundary(surface.positions.size(), 0);
  for (size_t e = 0; e < topology.edges.size(); ++e)
    if (topology.edgeTriangles[e].size() != 2) boundary[topology.edges[e][0]] = boundary[topology.edges[e][1]] = 1;
  return angleDefects(surface, boundary);
}

std::vector<double> angleDefects(const Mesh& surface, const std::vector<char>& boundary) {
  std::vector<double> defect(surface.positions.size(), 2 * M_PI);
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

namespace {

// Extends loose ends of feature lines (see SegmentParams) and returns the edges that bound regions.
std::vector<char> closeFeatureLines(const Mesh& surface, const EdgeTopology& topology,
                                    const std::vector<char>& featureEdge, const SegmentParams& params,
                                    int* extended) {
  const int vertexCount = surface.vertexCount();
  const int edgeCount = static_cast<int>(topology.edges.size());
  std::vector<char> border(edgeCount, 0);
  for (int e = 0; e < edgeCount; ++e) border[e] = e < static_cast<int>(featureEdge.size()) && featureEdge[e];
  auto edgeLength = [&](int e) {
    return (surface.positions[topology.edges[e][0]] - surface.positions[topology.edges[e][1]]).norm();
  };
  std::vector<char> onRing(vertexCount, 0);
  for (int e = 0; e < edgeCount; ++e)
    if (topology.edgeTriangles[e].size() != 2) onRing[topology.edges[e][0]] = onRing[topology.edges[e][1]] = 1;
  // Feature lines: connected sets of feature edges (joined at shared vertices).
  std::vector<int> parent(vertexCount);
  for (int v = 0; v < vertexCount; ++v) parent[v] = v;
  std::function<int(int)> find = [&](int v) { return parent[v] == v ? v : parent[v] = find(parent[v]); };
  std::vector<int> degree(vertexCount, 0);
  for (int e = 0; e < edgeCount; ++e)
    if (border[e]) {
      ++degree[topology.edges[e][0]];
      ++degree[topology.edges[e][1]];
      parent[find(topology.edges[e][0])] = find(topology.edges[e][1]);
    }
  std::map<int, double> lineLength;
  for (int e = 0; e < edgeCount; ++e)
    if (border[e]) lineLength[find(topology.edges[e][0])] += edgeLength(e);
  double diagonal = boundingBox(surface).diagonal();
  // Dihedral angle per edge: paths prefer sharp edges (they hide the seam best).
  std::vector<double> dihedral(edgeCount, 0);
  for (int e = 0; e < edgeCount; ++e)
    if (topology.edgeTriangles[e].size() == 2) {
      Vec3 a = triangleNormal(surface, topology.edgeTriangles[e][0]);
      Vec3 b = triangleNormal(surface, topology.edgeTriangles[e][1]);
      dihedral[e] = std::acos(std::max(-1.0, std::min(1.0, a.dot(b))));
    }
  std::vector<double> distance(vertexCount);
  std::vector<int> via(vertexCount);
  for (int start = 0; start < vertexCount; ++start) {
    if (degree[start] != 1 || onRing[start]) continue;
    int line = find(start);
    double length = lineLength[line];
    if (length < params.minDanglingFraction * diagonal) continue;
    // Dijkstra from the loose end to the ring or another line (or a far part of its own line).
    std::fill(distance.begin(), distance.end(), std::numeric_limits<double>::infinity());
    std::fill(via.begin(), via.end(), -1);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    distance[start] = 0;
    queue.push({0, start});
    int target = -1;
    double limit = params.extensionRatio * length;
    std::vector<double> travelled(vertexCount, 0);
    while (!queue.empty()) {
      auto [d, v] = queue.top();
      queue.pop();
      if (d > distance[v]) continue;
      if (v != start && (onRing[v] || (degree[v] > 0 && find(v) != line))) {
        target = v;
        break;
      }
      for (const auto& [w, e] : topology.vertexEdges[v]) {
        if (border[e] || topology.edgeTriangles[e].size() != 2) continue;
        double step = edgeLength(e);
        if (travelled[v] + step > limit) continue;
        double cost = step * (1.0 + 2.0 * (1.0 - std::min(1.0, dihedral[e] / (M_PI / 4))));
        if (d + cost < distance[w]) {
          distance[w] = d + cost;
          travelled[w] = travelled[v] + step;
          via[w] = e;
          queue.push({distance[w], w});
        }
      }
    }
    if (target < 0) continue;
    for (int v = target; v != start;) {
      int e = via[v];
      border[e] = 1;
      int other = topology.edges[e][0] == v ? topology.edges[e][1] : topology.edges[e][0];
      ++degree[v];
      ++degree[other];
      v = other;
    }
    parent[find(start)] = find(target);
    ++*extended;
  }
  return border;
}

}  // namespace

Segmentation segmentSurface(const Mesh& surface, const std::vector<int>& opening,
                            const std::vector<char>& featureEdgeIn, const SegmentParams& params) {
  return segmentSurface(surface, edgeTopology(surface), opening, featureEdgeIn, params);
}

Segmentation segmentSurface(const Mesh& surface, const EdgeTopology& topology, const std::vector<int>& opening,
                            const std::vector<char>& featureEdgeIn, const SegmentParams& params) {
  Segmentation result;
  const int triangles = surface.triangleCount();
  std::vector<char> featureEdge = closeFeatureLines(surface, topology, featureEdgeIn, params, &result.extendedLines);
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
  result.vertexDefect = angleDefects(surface, topology);
  const std::vector<double>& defect = result.vertexDefect;
  // Per vertex, the regions of its triangles, in triangle order.
  std::vector<int> cornerVertex, regionsOfVertex;
  cornerVertex.reserve(3 * static_cast<size_t>(triangles));
  regionsOfVertex.reserve(3 * static_cast<size_t>(triangles));
  for (int t = 0; t < triangles; ++t)
    for (int v : surface.triangles[t]) {
      cornerVertex.push_back(v);
      regionsOfVertex.push_back(result.regionOfTriangle[t]);
    }
  const std::vector<int> start = groupByKey(cornerVertex, surface.vertexCount(), regionsOfVertex);
  for (int v = 0; v < static_cast<int>(defect.size()); ++v) {
    const int count = start[v + 1] - start[v];
    for (int i = start[v]; i < start[v + 1]; ++i) result.regionCurvature[regionsOfVertex[i]] += defect[v] / count;
  }
  (void)opening;  // the ring is the surface boundary: the flood fill already stops there
  return result;
}

}  // namespace sky
