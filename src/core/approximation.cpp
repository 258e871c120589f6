#include "core/approximation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>

#include "core/parallel.h"

namespace sky {

Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Voronoi regions of the vertices, then the edges, then the face (Ericson 5.1.5).
  Vec3 ab = b - a, ac = c - a, ap = p - a;
  double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  Vec3 bp = p - b;
  double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  Vec3 cp = p - c;
  double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  double sum = va + vb + vc;
  if (!(std::abs(sum) > 0)) return a;  // degenerate triangle: every region test failed
  double v = vb / sum, w = vc / sum;
  return a + ab * v + ac * w;
}

TriangleTree::TriangleTree(const std::vector<Vec3>& positions, const std::vector<Triangle>& triangles, int threads) {
  const int count = static_cast<int>(triangles.size());
  order_.resize(count);
  std::vector<Vec3> centroids(count);
  std::vector<Eigen::AlignedBox3d> boxes(count);
  // Loops over the triangles in blocks, side by side on `threads` (each block its own triangles).
  constexpr int kBlock = 4096;
  auto inBlocks = [&](const std::function<void(int, int)>& range) {
    const int blocks = (count + kBlock - 1) / kBlock;
    parallelFor(blocks, threads, [&](int b) { range(b * kBlock, std::min(count, (b + 1) * kBlock)); });
  };
  inBlocks([&](int from, int to) {
    for (int t = from; t < to; ++t) {
      order_[t] = t;
      const Triangle& tri = triangles[t];
      centroids[t] = (positions[tri[0]] + positions[tri[1]] + positions[tri[2]]) / 3.0;
      boxes[t] = Eigen::AlignedBox3d(positions[tri[0]]);
      boxes[t].extend(positions[tri[1]]);
      boxes[t].extend(positions[tri[2]]);
    }
  });
  if (count > 0) {
    nodes_.resize(nodeCount(count));
    build(0, count, 0, threads, centroids, boxes);
  }
  // Each triangle's own box, in leaf order: a leaf's triangles are skipped by their box when they can.
  // And its corners, so a query reads one array in leaf order instead of chasing three indices.
  triangleBoxes_.resize(count);
  corners_.resize(count);
  slotOf_.resize(count);
  inBlocks([&](int from, int to) {
    for (int i = from; i < to; ++i) {
      const int t = order_[i];
      const Triangle& tri = triangles[t];
      slotOf_[t] = i;
      triangleBoxes_[i] = boxes[t];
      corners_[i] = {positions[tri[0]], positions[tri[1]], positions[tri[2]]};
    }
  });
  // Edge neighbours (for the walk from a hint; any will do): the triangles' sides grouped by their lower
  // vertex (a counting sort, in the order of the positions in order_), and each side joined to the first side
  // of its group with the same upper vertex, while that one has no neighbour yet (an edge's first two sides).
  neighbours_.assign(count, {-1, -1, -1});
  std::vector<int> lower(3 * static_cast<size_t>(count));
  std::vector<std::pair<int, int>> sides(lower.size());  // (upper vertex, 3 × position + k), grouped by lower vertex
  for (int i = 0; i < count; ++i) {
    const Triangle& tri = triangles[order_[i]];
    for (int k = 0; k < 3; ++k) {
      const int u = tri[k], v = tri[(k + 1) % 3];
      lower[3 * i + k] = std::min(u, v);
      sides[3 * i + k] = {std::max(u, v), 3 * i + k};
    }
  }
  const std::vector<int> start = groupByKey(lower, static_cast<int>(positions.size()), sides);
  for (size_t v = 0; v + 1 < start.size(); ++v)
    for (int j = start[v] + 1; j < start[v + 1]; ++j) {
      int first = start[v];
      while (first < j && sides[first].first != sides[j].first) ++first;
      if (first == j) continue;
      const int other = sides[first].second, side = sides[j].second;
      if (neighbours_[other / 3][other % 3] < 0) {
        neighbours_[other / 3][other % 3] = side / 3;
        neighbours_[side / 3][side % 3] = other / 3;
      }
    }
}

int TriangleTree::nodeCount(int count) {
  return count <= 4 ? 1 : 1 + nodeCount(count / 2) + nodeCount(count - count / 2);
}

// Method: median split of the centroids along the longest side of their box (nth_element), leaves of at most
// four triangles.
int TriangleTree::build(int first, int count, int index, int threads, const std::vector<Vec3>& centroids,
                        const std::vector<Eigen::AlignedBox3d>& boxes) {
  if (count <= 4) {
    Eigen::AlignedBox3d box;
    for (int i = first; i < first + count; ++i) box.extend(boxes[order_[i]]);
    nodes_[index].box = box;
    nodes_[index].first = first;
    nodes_[index].count = count;
    return 1;
  }
  // An inner node's box is its children's together (the same corners exactly), made after them.
  Eigen::AlignedBox3d centroidBox;
  for (int i = first; i < first + count; ++i) centroidBox.extend(centroids[order_[i]]);
  int axis;
  centroidBox.sizes().maxCoeff(&axis);
  int middle = first + count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + middle, order_.begin() + first + count,
                   [&](int a, int b) { return centroids[a][axis] < centroids[b][axis]; });
  const int left = index + 1;
  int leftNodes = 0, rightNodes = 0, right = 0;
  if (threads > 1 && count >= 4096) {
    // The halves are disjoint ranges of order_ and of nodes_: built side by side, into the same places.
    leftNodes = nodeCount(middle - first);
    right = left + leftNodes;
    parallelFor(2, 2, [&](int side) {
      if (side == 0) build(first, middle - first, left, threads / 2, centroids, boxes);
      else rightNodes = build(middle, first + count - middle, right, threads - threads / 2, centroids, boxes);
    });
  } else {
    leftNodes = build(first, middle - first, left, 1, centroids, boxes);
    right = left + leftNodes;
    rightNodes = build(middle, first + count - middle, right, 1, centroids, boxes);
  }
  nodes_[index].left = left;
  nodes_[index].right = right;
  nodes_[index].box = nodes_[left].box.merged(nodes_[right].box);
  return 1 + leftNodes + rightNodes;
}

double TriangleTree::distance(const Vec3& point, int* nearestTriangle, int hint, double enough, double within) const {
  const double infinity = std::numeric_limits<double>::infinity();
  double best = within < infinity ? within * within : infinity;
  int bestTriangle = -1;
  if (nearestTriangle) *nearestTriangle = -1;
  if (nodes_.empty()) return infinity;
  const double enoughSquared = enough > 0 ? enough * enough : -1;
  if (hint >= 0 && hint < static_cast<int>(slotOf_.size())) {
    // The hint, then (for a search that may stop within `enough`) a walk across edges to the nearest
    // neighbour while it is nearer, a few steps at most.
    auto nearer = [&](int slot) {
      const std::array<Vec3, 3>& corner = corners_[slot];
      const double d = (closestPointOnTriangle(point, corner[0], corner[1], corner[2]) - point).squaredNorm();
      if (!(d < best)) return false;
      best = d;
      bestTriangle = order_[slot];
      return true;
    };
    int slot = slotOf_[hint];
    nearer(slot);
    for (int step = 0;; ++step) {
      if (bestTriangle >= 0 && best <= enoughSquared) {
        if (nearestTriangle) *nearestTriangle = bestTriangle;
        return std::sqrt(best);
      }
      if (enoughSquared <= 0 || step == 8) break;
      int next = -1;
      for (int neighbour : neighbours_[slot])
        if (neighbour >= 0 && nearer(neighbour)) next = neighbour;
      if (next < 0) break;
      slot = next;
    }
  }
  // Each entry carries its box's distance, computed once when its parent was opened.
  struct Entry {
    int node;
    double boxDistance;
  };
  Entry stack[128];
  int top = 0;
  stack[top++] = {0, nodes_[0].box.squaredExteriorDistance(point)};
  while (top > 0) {
    const Entry entry = stack[--top];
    if (entry.boxDistance >= best) continue;
    const Node& node = nodes_[entry.node];
    if (node.left < 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        if (triangleBoxes_[i].squaredExteriorDistance(point) >= best) continue;
        const std::array<Vec3, 3>& corner = corners_[i];
        Vec3 q = closestPointOnTriangle(point, corner[0], corner[1], corner[2]);
        double d = (q - point).squaredNorm();
        if (d < best) {
          best = d;
          bestTriangle = order_[i];
          if (best <= enoughSquared) {
            top = 0;  // near enough: stop here
            break;
          }
        }
      }
      continue;
    }
    // Visit the nearer child first so the far one is usually pruned.
    double dl = nodes_[node.left].box.squaredExteriorDistance(point);
    double dr = nodes_[node.right].box.squaredExteriorDistance(point);
    if (top + 2 > 128) continue;  // cannot happen for balanced trees of < 2^60 triangles
    if (dl < dr) {
      if (dr < best) stack[top++] = {node.right, dr};
      if (dl < best) stack[top++] = {node.left, dl};
    } else {
      if (dl < best) stack[top++] = {node.left, dl};
      if (dr < best) stack[top++] = {node.right, dr};
    }
  }
  if (nearestTriangle) *nearestTriangle = bestTriangle;
  return bestTriangle >= 0 ? std::sqrt(best) : infinity;
}

std::vector<Vec3> surfaceSamples(const std::vector<Vec3>& positions, const std::vector<Triangle>& triangles,
                                 double spacing, std::vector<int>* triangleOfSample) {
  std::vector<Vec3> samples;
  if (triangleOfSample) triangleOfSample->clear();
  for (size_t t = 0; t < triangles.size(); ++t) {
    const Vec3& a = positions[triangles[t][0]];
    const Vec3& b = positions[triangles[t][1]];
    const Vec3& c = positions[triangles[t][2]];
    double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    int steps = spacing > 0 ? std::max(1, static_cast<int>(std::ceil(longest / spacing))) : 1;
    steps = std::min(steps, 64);
    for (int i = 0; i <= steps; ++i)
      for (int j = 0; i + j <= steps; ++j) {
        double u = double(i) / steps, v = double(j) / steps;
        samples.push_back(a + (b - a) * u + (c - a) * v);
        if (triangleOfSample) triangleOfSample->push_back(static_cast<int>(t));
      }
    samples.push_back((a + b + c) / 3.0);
    if (triangleOfSample) triangleOfSample->push_back(static_cast<int>(t));
  }
  return samples;
}

ApproximationDistance approximationDistance(const Mesh& approximation, const Mesh& reference,
                                            double sampleSpacing) {
  ApproximationDistance result;
  TriangleTree referenceTree(reference.positions, reference.triangles);
  TriangleTree approximationTree(approximation.positions, approximation.triangles);
  double sumSquares = 0;
  double forwardSum = 0, backwardSum = 0;
  auto forward = surfaceSamples(approximation.positions, approximation.triangles, sampleSpacing);
  int hint = -1;  // samples come triangle by triangle: the last answer is a good first guess
  for (const Vec3& p : forward) {
    double d = referenceTree.distance(p, &hint, hint);
    result.forwardMax = std::max(result.forwardMax, d);
    forwardSum += d * d;
  }
  auto backward = surfaceSamples(reference.positions, reference.triangles, sampleSpacing);
  hint = -1;
  for (const Vec3& p : backward) {
    double d = approximationTree.distance(p, &hint, hint);
    result.backwardMax = std::max(result.backwardMax, d);
    backwardSum += d * d;
  }
  sumSquares = forwardSum + backwardSum;
  result.samples = static_cast<int>(forward.size() + backward.size());
  if (!forward.empty()) result.forwardRms = std::sqrt(forwardSum / forward.size());
  if (!backward.empty()) result.backwardRms = std::sqrt(backwardSum / backward.size());
  if (result.samples > 0) result.rms = std::sqrt(sumSquares / result.samples);
  result.hausdorff = std::max(result.forwardMax, result.backwardMax);
  return result;
}

}  // namespace sky
