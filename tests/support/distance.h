// The distance between two triangulated surfaces, measured by the tests themselves (independent of
// src/core/approximation.*, which the pieces stage uses for its own report): dense samples of each surface —
// every vertex, every edge midpoint, every centroid and area-uniform random points (deterministic seed) — and
// for each sample the exact distance to the nearest triangle of the other surface (closest point by Voronoi
// regions of the triangle, Ericson, "Real-Time Collision Detection" §5.1.5), found through an AABB tree.
// Header-only so that tests can use it without a change to the build of the test support library.
#pragma once
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

#include "core/mesh.h"

namespace skytest {

// Squared distance from p to the segment [a, b].
inline double squaredDistanceToSegment(const sky::Vec3& p, const sky::Vec3& a, const sky::Vec3& b) {
  sky::Vec3 ab = b - a;
  double length = ab.squaredNorm();
  double t = length > 0 ? std::clamp((p - a).dot(ab) / length, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).squaredNorm();
}

// Squared distance from p to the triangle (a, b, c), exact: the closest point is a corner, a point on an
// edge or an interior point, decided by which Voronoi region of the triangle holds p. A degenerate
// (collinear) triangle is the union of its edges.
inline double squaredDistanceToTriangle(const sky::Vec3& p, const sky::Vec3& a, const sky::Vec3& b,
                                        const sky::Vec3& c) {
  const sky::Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double scale = std::max({ab.squaredNorm(), ac.squaredNorm(), (c - b).squaredNorm()});
  if (!(ab.cross(ac).squaredNorm() > 1e-24 * scale * scale))
    return std::min({squaredDistanceToSegment(p, a, b), squaredDistanceToSegment(p, b, c),
                     squaredDistanceToSegment(p, c, a)});
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.squaredNorm();
  const sky::Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.squaredNorm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (a + (d1 / (d1 - d3)) * ab - p).squaredNorm();
  const sky::Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.squaredNorm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (a + (d2 / (d2 - d6)) * ac - p).squaredNorm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return (b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b) - p).squaredNorm();
  const double denominator = 1 / (va + vb + vc);
  return (a + ab * (vb * denominator) + ac * (vc * denominator) - p).squaredNorm();
}

// Nearest-triangle queries over a fixed triangle set: a bounding-box tree (median split along the longest
// axis of the centroids, leaves of at most four triangles), searched nearest child first and pruned by the
// distance to each box.
class NearestTriangleTree {
 public:
  NearestTriangleTree(const std::vector<sky::Vec3>& positions, const std::vector<sky::Triangle>& triangles)
      : positions_(positions), triangles_(triangles), order_(triangles.size()) {
    std::iota(order_.begin(), order_.end(), 0);
    centroids_.reserve(triangles.size());
    for (const auto& t : triangles) centroids_.push_back((positions[t[0]] + positions[t[1]] + positions[t[2]]) / 3);
    if (!triangles.empty()) {
      nodes_.reserve(2 * triangles.size() / kLeafSize + 2);
      build(0, static_cast<int>(triangles.size()));
    }
  }

  // Exact distance from p to the nearest triangle (infinity when there is none). `hint` (a triangle index, or
  // -1) seeds the search; `nearest` receives the nearest triangle, so consecutive nearby queries can pass it on.
  double distance(const sky::Vec3& p, int hint = -1, int* nearest = nullptr) const {
    double best = std::numeric_limits<double>::infinity();
    int bestTriangle = -1;
    if (hint >= 0 && hint < static_cast<int>(triangles_.size())) {
      best = squaredDistanceTo(p, hint);
      bestTriangle = hint;
    }
    if (nodes_.empty()) return std::sqrt(best);
    int stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      if (boxDistance(node, p) >= best) continue;
      if (node.left < 0) {
        for (int i = node.first; i < node.first + node.count; ++i) {
          double d = squaredDistanceTo(p, order_[i]);
          if (d < best) {
            best = d;
            bestTriangle = order_[i];
          }
        }
        continue;
      }
      double left = boxDistance(nodes_[node.left], p), right = boxDistance(nodes_[node.right], p);
      // Push the farther child first so the nearer one is searched first.
      if (left < right) {
        if (right < best) stack[top++] = node.right;
        if (left < best) stack[top++] = node.left;
      } else {
        if (left < best) stack[top++] = node.left;
        if (right < best) stack[top++] = node.right;
      }
    }
    if (nearest) *nearest = bestTriangle;
    return std::sqrt(best);
  }

 private:
  static constexpr int kLeafSize = 4;
  struct Node {
    sky::Vec3 low, high;
    int left = -1, right = -1, first = 0, count = 0;
  };

  double squaredDistanceTo(const sky::Vec3& p, int triangle) const {
    const sky::Triangle& t = triangles_[triangle];
    return squaredDistanceToTriangle(p, positions_[t[0]], positions_[t[1]], positions_[t[2]]);
  }
  static double boxDistance(const Node& node, const sky::Vec3& p) {
    sky::Vec3 outside = (node.low - p).cwiseMax(p - node.high).cwiseMax(0.0);
    return outside.squaredNorm();
  }
  int build(int first, int count) {
    int index = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    sky::Vec3 low = sky::Vec3::Constant(std::numeric_limits<double>::infinity()), high = -low;
    sky::Vec3 centroidLow = low, centroidHigh = high;
    for (int i = first; i < first + count; ++i) {
      const sky::Triangle& t = triangles_[order_[i]];
      for (int v : t) {
        low = low.cwiseMin(positions_[v]);
        high = high.cwiseMax(positions_[v]);
      }
      centroidLow = centroidLow.cwiseMin(centroids_[order_[i]]);
      centroidHigh = centroidHigh.cwiseMax(centroids_[order_[i]]);
    }
    nodes_[index].low = low;
    nodes_[index].high = high;
    if (count <= kLeafSize) {
      nodes_[index].first = first;
      nodes_[index].count = count;
      return index;
    }
    int axis;
    (centroidHigh - centroidLow).maxCoeff(&axis);
    int half = count / 2;
    std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                     [&](int a, int b) { return centroids_[a][axis] < centroids_[b][axis]; });
    int left = build(first, half);
    int right = build(first + half, count - half);
    nodes_[index].left = left;
    nodes_[index].right = right;
    return index;
  }

  const std::vector<sky::Vec3>& positions_;
  const std::vector<sky::Triangle>& triangles_;
  std::vector<int> order_;
  std::vector<sky::Vec3> centroids_;
  std::vector<Node> nodes_;
};

// A small deterministic generator (SplitMix64), so the samples are the same on every platform.
class SampleRandom {
 public:
  explicit SampleRandom(std::uint64_t seed) : state_(seed) {}
  double uniform() {  // in [0, 1)
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0);
  }

 private:
  std::uint64_t state_;
};

// A point on the surface and the triangle it came from (a hint for the next nearest-triangle search).
struct SurfaceSample {
  sky::Vec3 point;
  int triangle;
};

// Dense samples of `mesh`, in triangle order: per triangle its corners, edge midpoints and centroid, then
// `randomCount` area-uniform random points spread over the whole surface (each triangle gets its share of
// the area, rounded by a random draw, so the expected count per unit area is the same everywhere).
inline std::vector<SurfaceSample> denseSamples(const sky::Mesh& mesh, long randomCount, std::uint64_t seed) {
  std::vector<SurfaceSample> samples;
  double totalArea = 0;
  std::vector<double> area(mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    area[t] = 0.5 * (mesh.positions[tri[1]] - mesh.positions[tri[0]]).cross(mesh.positions[tri[2]] - mesh.positions[tri[0]]).norm();
    totalArea += area[t];
  }
  const double density = totalArea > 0 ? randomCount / totalArea : 0;
  SampleRandom random(seed);
  samples.reserve(mesh.triangles.size() * 7 + static_cast<size_t>(randomCount) + 16);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const sky::Vec3 &a = mesh.positions[tri[0]], &b = mesh.positions[tri[1]], &c = mesh.positions[tri[2]];
    const int triangle = static_cast<int>(t);
    for (const sky::Vec3& p : {a, b, c, sky::Vec3((a + b) / 2), sky::Vec3((b + c) / 2), sky::Vec3((c + a) / 2),
                               sky::Vec3((a + b + c) / 3)})
      samples.push_back({p, triangle});
    double expected = area[t] * density;
    long count = static_cast<long>(std::floor(expected + random.uniform()));
    for (long k = 0; k < count; ++k) {
      double s = std::sqrt(random.uniform()), r = random.uniform();
      samples.push_back({(1 - s) * a + s * (1 - r) * b + s * r * c, triangle});
    }
  }
  return samples;
}

struct SurfaceDistance {
  double forward = 0;   // largest distance from a sample of `a` to the surface `b`
  double backward = 0;  // largest distance from a sample of `b` to the surface `a`
  double hausdorff = 0; // the larger of the two
  long forwardSamples = 0, backwardSamples = 0;
};

// The two-sided Hausdorff distance between `a` and `b`, sampled densely on both (see denseSamples): the
// random points number `randomPerTriangle` times the triangle count of the coarser surface (fewer triangles),
// on each surface.
inline SurfaceDistance surfaceDistance(const sky::Mesh& a, const sky::Mesh& b, int randomPerTriangle = 20,
                                       std::uint64_t seed = 20140801) {
  SurfaceDistance result;
  const long randomCount = static_cast<long>(randomPerTriangle) *
                           static_cast<long>(std::min(a.triangles.size(), b.triangles.size()));
  auto oneSide = [&](const sky::Mesh& from, const sky::Mesh& to, std::uint64_t sideSeed, long* count) {
    NearestTriangleTree tree(to.positions, to.triangles);
    auto samples = denseSamples(from, randomCount, sideSeed);
    *count = static_cast<long>(samples.size());
    double worst = 0;
    int hint = -1;  // consecutive samples lie close together: the last nearest triangle bounds the search
    for (const SurfaceSample& sample : samples) {
      int nearest = -1;
      worst = std::max(worst, tree.distance(sample.point, hint, &nearest));
      hint = nearest;
    }
    return worst;
  };
  result.forward = oneSide(a, b, seed, &result.forwardSamples);
  result.backward = oneSide(b, a, seed + 1, &result.backwardSamples);
  result.hausdorff = std::max(result.forward, result.backward);
  return result;
}

}  // namespace skytest
