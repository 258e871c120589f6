// Distances between two triangulated surfaces: how far the paper pieces are from the optimized surface.
// In: two triangle meshes (positions + triangles). Out: one-sided and two-sided Hausdorff and RMS distances
// from dense samples of each surface to the exact nearest point of the other (point-to-triangle distance,
// Ericson, "Real-Time Collision Detection" §5.1.5, queried through an AABB tree with median splits).
#pragma once
#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <vector>

#include "core/mesh.h"

namespace sky {

// Nearest-point queries against a fixed set of triangles: a bounding-volume hierarchy built once.
class TriangleTree {
 public:
  // `threads` > 1: the two halves of the top of the tree are built side by side (the same tree).
  TriangleTree(const std::vector<Vec3>& positions, const std::vector<Triangle>& triangles, int threads = 1);
  // Exact distance from `point` to the nearest triangle (infinity when there are none); `nearestTriangle`
  // receives that triangle's index when not null. `hint` (a triangle index, or -1) is a guess of the nearest
  // triangle — e.g. the answer for the previous of a run of nearby points: its distance bounds the search
  // from the start, so most of the tree is pruned at once. The answer does not depend on the hint (up to
  // which of several equally near triangles is named).
  // `enough` (> 0 to use it): the search stops at the first triangle found within that distance and returns
  // that triangle's distance — not the nearest then, but as good for asking whether the nearest is within it.
  // Before the tree, such a search walks from the hint across edges to a nearer neighbour while there is one
  // (consecutive points of a run often lie just past the hint's edge).
  // `within`: only triangles nearer than that count (infinity and −1 when there are none): a search for
  // whether any of these triangles is nearer than a distance known already.
  double distance(const Vec3& point, int* nearestTriangle = nullptr, int hint = -1, double enough = 0,
                  double within = std::numeric_limits<double>::infinity()) const;
  bool empty() const { return nodes_.empty(); }

 private:
  struct Node {
    Eigen::AlignedBox3d box;
    int left = -1, right = -1;  // children, or -1 for a leaf
    int first = 0, count = 0;   // leaf range in order_
  };
  // Builds the subtree of order_[first, first + count) into nodes_[index...] (pre-order, as a depth-first
  // build appends them); returns its node count. `threads` > 1 builds the two children side by side.
  // `centroids` and `boxes`: per triangle (the tree keeps neither, nor the positions and triangles).
  int build(int first, int count, int index, int threads, const std::vector<Vec3>& centroids,
            const std::vector<Eigen::AlignedBox3d>& boxes);
  static int nodeCount(int count);
  std::vector<int> order_;                           // per position: its triangle
  std::vector<int> slotOf_;                          // per triangle: its position in order_
  std::vector<Node> nodes_;
  std::vector<Eigen::AlignedBox3d> triangleBoxes_;  // per position in order_
  std::vector<std::array<Vec3, 3>> corners_;         // per position in order_: the triangle's corners, at hand
  std::vector<std::array<int, 3>> neighbours_;       // per position in order_: the positions across its edges (−1)
};

// The closest point to p on triangle (a, b, c), exactly (barycentric region test).
Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

// Samples on every triangle: a barycentric grid fine enough that no two neighbours are more than `spacing`
// apart (corners and edge points included). `triangleOfSample` receives the source triangle when not null.
std::vector<Vec3> surfaceSamples(const std::vector<Vec3>& positions, const std::vector<Triangle>& triangles,
                                 double spacing, std::vector<int>* triangleOfSample = nullptr);

struct ApproximationDistance {
  double forwardMax = 0, forwardRms = 0;    // from samples of the approximation to the reference
  double backwardMax = 0, backwardRms = 0;  // from samples of the reference to the approximation
  double hausdorff = 0;                     // max of both directions
  double rms = 0;                           // over all samples of both directions
  int samples = 0;
};

// Two-sided distances between `approximation` and `reference`, sampled every `sampleSpacing` metres.
ApproximationDistance approximationDistance(const Mesh& approximation, const Mesh& reference,
                                            double sampleSpacing);

}  // namespace sky
