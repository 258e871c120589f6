#include "core/unfold.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <queue>
#include <unordered_map>

namespace sky {
namespace {

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Third corner r of a triangle whose edge q→p is already placed, r to the left of q→p (counter-clockwise).
// The offsets along and across the edge are taken from the 3D triangle directly (a projection), which is the
// two-circle intersection a = (ℓqr² − ℓpr² + |e|²)/(2|e|), h = √(ℓqr² − a²) without its cancellation on
// slivers.
Vec2 placeThirdCorner(const Vec2& q, const Vec2& p, const Vec3& q3, const Vec3& p3, const Vec3& r3) {
  Vec2 edge = p - q;
  double length = edge.norm();
  Vec3 edge3 = p3 - q3;
  double length3 = edge3.norm();
  if (!(length > 0) || !(length3 > 0)) return q;
  Vec2 direction = edge / length;
  Vec2 left(-direction.y(), direction.x());
  Vec3 unit3 = edge3 / length3;
  Vec3 offset = r3 - q3;
  double along = offset.dot(unit3);
  double height = (offset - along * unit3).norm();
  return q + along * direction + height * left;
}

}  // namespace

std::vector<std::array<Vec2, 3>> unfoldAcrossHinges(const std::vector<Vec3>& positions,
                                                    const std::vector<Triangle>& triangles,
                                                    const std::vector<std::array<int, 2>>& hinges) {
  const int count = static_cast<int>(triangles.size());
  std::vector<std::array<Vec2, 3>> corners(count);
  // Per triangle, its hinged neighbours in hinge order: neighbours[start[t] … start[t + 1] − 1].
  std::vector<int> keys, neighbours;
  keys.reserve(2 * hinges.size());
  neighbours.reserve(2 * hinges.size());
  for (const auto& hinge : hinges) {
    if (hinge[0] < 0 || hinge[1] < 0 || hinge[0] >= count || hinge[1] >= count) continue;
    keys.push_back(hinge[0]);
    neighbours.push_back(hinge[1]);
    keys.push_back(hinge[1]);
    neighbours.push_back(hinge[0]);
  }
  const std::vector<int> start = groupByKey(keys, count, neighbours);
  std::vector<char> placed(count, 0);
  std::queue<int> queue;
  for (int root = 0; root < count; ++root) {
    if (placed[root]) continue;
    const Triangle& t = triangles[root];
    double ab = (positions[t[1]] - positions[t[0]]).norm();
    corners[root][0] = Vec2(0, 0);
    corners[root][1] = Vec2(ab, 0);
    corners[root][2] =
        placeThirdCorner(corners[root][0], corners[root][1], positions[t[0]], positions[t[1]], positions[t[2]]);
    placed[root] = 1;
    queue.push(root);
    while (!queue.empty()) {
      int current = queue.front();
      queue.pop();
      const Triangle& c = triangles[current];
      for (int j = start[current]; j < start[current + 1]; ++j) {
        const int next = neighbours[j];
        if (placed[next]) continue;
        const Triangle& n = triangles[next];
        // Find the shared edge: in `next` it runs q→p (the reverse of how `current` runs it).
        int shared = -1;
        for (int k = 0; k < 3 && shared < 0; ++k) {
          int q = n[k], p = n[(k + 1) % 3];
          for (int j = 0; j < 3; ++j)
            if ((c[j] == p && c[(j + 1) % 3] == q) || (c[j] == q && c[(j + 1) % 3] == p)) {
              shared = k;
              break;
            }
        }
        if (shared < 0) continue;  // not actually adjacent
        int q = n[shared], p = n[(shared + 1) % 3], r = n[(shared + 2) % 3];
        auto cornerOf = [&](int vertex) {
          for (int j = 0; j < 3; ++j)
            if (c[j] == vertex) return corners[current][j];
          return Vec2(0, 0);
        };
        Vec2 q2 = cornerOf(q), p2 = cornerOf(p);
        corners[next][shared] = q2;
        corners[next][(shared + 1) % 3] = p2;
        corners[next][(shared + 2) % 3] = placeThirdCorner(q2, p2, positions[q], positions[p], positions[r]);
        placed[next] = 1;
        queue.push(next);
      }
    }
  }
  return corners;
}

Result<std::vector<Vec2>> unfoldPatch(const std::vector<Vec3>& positions, const std::vector<Triangle>& triangles) {
  if (triangles.empty()) return invalidInput("the patch has no triangles to unfold");
  for (const Triangle& t : triangles)
    for (int v : t)
      if (v < 0 || v >= static_cast<int>(positions.size()))
        return invalidInput("a triangle refers to a vertex that does not exist");
  // Every manifold interior edge is a hinge; breadth-first keeps the first placement of each vertex.
  std::map<std::pair<int, int>, std::vector<int>> edgeTriangles;
  for (int t = 0; t < static_cast<int>(triangles.size()); ++t)
    for (int k = 0; k < 3; ++k) {
      int a = triangles[t][k], b = triangles[t][(k + 1) % 3];
      edgeTriangles[{std::min(a, b), std::max(a, b)}].push_back(t);
    }
  std::vector<std::array<int, 2>> hinges;
  for (const auto& [edge, users] : edgeTriangles)
    if (users.size() == 2) hinges.push_back({users[0], users[1]});
  // Breadth-first from triangle 0 over all hinges gives a spanning tree; the rest must close up exactly.
  auto corners = unfoldAcrossHinges(positions, triangles, hinges);
  std::vector<Vec2> result(positions.size(), Vec2::Zero());
  std::vector<char> have(positions.size(), 0);
  // Take each vertex from the first triangle, in breadth-first order from triangle 0.
  std::vector<std::vector<int>> neighbours(triangles.size());
  for (const auto& h : hinges) {
    neighbours[h[0]].push_back(h[1]);
    neighbours[h[1]].push_back(h[0]);
  }
  std::vector<char> seen(triangles.size(), 0);
  std::queue<int> queue;
  queue.push(0);
  seen[0] = 1;
  int reached = 0;
  while (!queue.empty()) {
    int t = queue.front();
    queue.pop();
    ++reached;
    for (int k = 0; k < 3; ++k)
      if (!have[triangles[t][k]]) {
        have[triangles[t][k]] = 1;
        result[triangles[t][k]] = corners[t][k];
      }
    for (int n : neighbours[t])
      if (!seen[n]) {
        seen[n] = 1;
        queue.push(n);
      }
  }
  if (reached != static_cast<int>(triangles.size()))
    return invalidInput("the patch is not connected through its edges; unfold each part separately");
  double worst = 0;
  for (const Triangle& t : triangles)
    for (int k = 0; k < 3; ++k) {
      int a = t[k], b = t[(k + 1) % 3];
      double length3 = (positions[a] - positions[b]).norm();
      double length2 = (result[a] - result[b]).norm();
      if (length3 > 0) worst = std::max(worst, std::abs(length2 - length3) / length3);
    }
  if (worst > 1e-9)
    return cannotBuild("the patch does not flatten exactly (an edge changes length by " +
                       std::to_string(worst * 100) +
                       "%): it has interior vertices that are not flat or it is not a disc; split it into strips");
  return result;
}

namespace {

// A side (from, to) as one 64-bit key, the first vertex in the high half: keys sort as (from, to) pairs do.
std::uint64_t sideKey(int from, int to) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(from)) << 32) | static_cast<std::uint32_t>(to);
}

// The boundary cycles from its sides as keys (sideKey), in any order: sorted and made unique, then walked (see
// patchBoundary).
std::vector<std::vector<int>> loopsOfSides(std::vector<std::uint64_t> boundary) {
  auto fromOf = [](std::uint64_t edge) { return static_cast<int>(edge >> 32); };
  auto toOf = [](std::uint64_t edge) { return static_cast<int>(edge & 0xffffffffu); };
  std::sort(boundary.begin(), boundary.end());
  boundary.erase(std::unique(boundary.begin(), boundary.end()), boundary.end());
  // `boundary` is sorted by its first vertex: walk each loop, taking an unused outgoing edge each time (the
  // first of its vertex's, in order). Each vertex's first outgoing side is kept in a per-thread table of the
  // mesh's vertices (−1 between calls).
  thread_local std::vector<int> firstOut;
  for (const std::uint64_t side : boundary) {
    const int from = fromOf(side);
    if (static_cast<int>(firstOut.size()) <= from) firstOut.resize(from + 1, -1);
  }
  for (size_t i = boundary.size(); i-- > 0;) firstOut[fromOf(boundary[i])] = static_cast<int>(i);
  std::vector<char> used(boundary.size(), 0);
  auto outgoing = [&](int vertex) {
    if (vertex < 0 || vertex >= static_cast<int>(firstOut.size()) || firstOut[vertex] < 0) return -1;
    for (size_t i = firstOut[vertex]; i < boundary.size() && fromOf(boundary[i]) == vertex; ++i)
      if (!used[i]) return static_cast<int>(i);
    return -1;
  };
  std::vector<std::vector<int>> loops;
  for (size_t start = 0; start < boundary.size(); ++start) {
    if (used[start]) continue;
    used[start] = 1;
    const int first = fromOf(boundary[start]);
    std::vector<int> loop{first};
    int current = toOf(boundary[start]);
    while (current != first) {
      loop.push_back(current);
      int next = outgoing(current);
      if (next < 0) break;  // an open chain (a non-manifold patch): keep what was walked
      used[next] = 1;
      current = toOf(boundary[next]);
    }
    loops.push_back(std::move(loop));
  }
  for (const std::uint64_t side : boundary) firstOut[fromOf(side)] = -1;
  std::sort(loops.begin(), loops.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return loops;
}

}  // namespace

std::vector<std::vector<int>> patchBoundary(const std::vector<Triangle>& triangles, int vertexCount) {
  // A side is on the boundary when its reverse is not a side too. Each vertex's outgoing sides are listed (a
  // counting sort over the patch's vertices, numbered in a per-thread table of the mesh's), so each side's
  // reverse is looked up among its end's few; the boundary's sides are then sorted, each one 64-bit key
  // with the first vertex in the high half: sorted as (first, second) pairs would be.
  int largest = vertexCount - 1;
  for (const Triangle& t : triangles) largest = std::max({largest, t[0], t[1], t[2]});
  thread_local std::vector<int> localOf;  // per mesh vertex: its number in the patch, −1 between calls
  if (static_cast<int>(localOf.size()) <= largest) localOf.resize(largest + 1, -1);
  std::vector<int> vertices;  // per patch vertex: the mesh's
  for (const Triangle& t : triangles)
    for (int v : t)
      if (localOf[v] < 0) {
        localOf[v] = static_cast<int>(vertices.size());
        vertices.push_back(v);
      }
  // Per patch vertex, the ends of its outgoing sides.
  std::vector<int> starts, ends;
  starts.reserve(3 * triangles.size());
  ends.reserve(3 * triangles.size());
  for (const Triangle& t : triangles)
    for (int k = 0; k < 3; ++k) {
      starts.push_back(localOf[t[k]]);
      ends.push_back(t[(k + 1) % 3]);
    }
  const std::vector<int> outStart = groupByKey(starts, static_cast<int>(vertices.size()), ends);
  std::vector<std::uint64_t> boundary;
  for (const Triangle& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const int from = t[k], to = t[(k + 1) % 3], at = localOf[to];
      const auto first = ends.begin() + outStart[at], last = ends.begin() + outStart[at + 1];
      if (std::find(first, last, from) == last) boundary.push_back(sideKey(from, to));
    }
  for (int v : vertices) localOf[v] = -1;
  return loopsOfSides(std::move(boundary));
}

std::vector<std::vector<int>> loopsOfBoundarySides(const std::vector<std::array<int, 2>>& sides) {
  std::vector<std::uint64_t> boundary;
  boundary.reserve(sides.size());
  for (const auto& side : sides) boundary.push_back(sideKey(side[0], side[1]));
  return loopsOfSides(std::move(boundary));
}

namespace {

// The occupied cells of a uniform grid, each holding the segments entered into it (latest first), in flat
// arrays: an open-addressed table from cell key to the cell's latest entry, and per entry its segment and
// the entry before it in the same cell. No allocation per cell, unlike a map of lists.
class CellLists {
 public:
  explicit CellLists(size_t expected) {
    size_t capacity = 16;
    while (capacity < 2 * expected) capacity *= 2;
    rehash(capacity);
    segment_.reserve(expected);
    next_.reserve(expected);
  }
  // The latest entry of the cell (−1 when empty); entries chain through next().
  int first(long long key) const { return head_[find(key)]; }
  int next(int entry) const { return next_[entry]; }
  int segment(int entry) const { return segment_[entry]; }
  void add(long long key, int segment) {
    size_t slot = find(key);
    if (head_[slot] < 0) {
      if (2 * (used_ + 1) > keys_.size()) {
        rehash(2 * keys_.size());
        slot = find(key);
      }
      keys_[slot] = key;
      ++used_;
    }
    segment_.push_back(segment);
    next_.push_back(head_[slot]);
    head_[slot] = static_cast<int>(segment_.size()) - 1;
  }

 private:
  size_t find(long long key) const {
    size_t slot = static_cast<size_t>((static_cast<unsigned long long>(key) * 0x9E3779B97F4A7C15ull) >> 17) & (keys_.size() - 1);
    while (head_[slot] >= 0 && keys_[slot] != key) slot = (slot + 1) & (keys_.size() - 1);
    return slot;
  }
  void rehash(size_t capacity) {
    std::vector<long long> keys = std::move(keys_);
    std::vector<int> heads = std::move(head_);
    keys_.assign(capacity, 0);
    head_.assign(capacity, -1);
    for (size_t i = 0; i < keys.size(); ++i)
      if (heads[i] >= 0) {
        const size_t slot = find(keys[i]);
        keys_[slot] = keys[i];
        head_[slot] = heads[i];
      }
  }
  std::vector<long long> keys_;
  std::vector<int> head_;
  std::vector<int> segment_, next_;
  size_t used_ = 0;
};

}  // namespace

bool segmentsCross(const std::vector<Vec2>& points, const std::vector<std::array<int, 2>>& segments,
                   double minimumDepth, const std::vector<std::array<int, 2>>* tryFirst) {
  if (segments.size() < 2) return false;
  Eigen::AlignedBox2d box;
  double totalLength = 0;
  for (const auto& s : segments) {
    box.extend(points[s[0]]);
    box.extend(points[s[1]]);
    totalLength += (points[s[0]] - points[s[1]]).norm();
  }
  double scale = std::max(box.sizes().maxCoeff(), 1e-300);
  double cell = std::max(totalLength / segments.size(), scale / 2048);
  int columns = std::max(1, std::min(4096, static_cast<int>(std::ceil(box.sizes().x() / cell)) + 1));
  int rows = std::max(1, std::min(4096, static_cast<int>(std::ceil(box.sizes().y() / cell)) + 1));
  auto cellOf = [&](const Vec2& p, int& cx, int& cy) {
    cx = std::min(columns - 1, std::max(0, static_cast<int>((p.x() - box.min().x()) / cell)));
    cy = std::min(rows - 1, std::max(0, static_cast<int>((p.y() - box.min().y()) / cell)));
  };
  const double tiny = 1e-12 * scale * scale;
  auto orient = [](const Vec2& a, const Vec2& b, const Vec2& c) { return cross2(b - a, c - a); };
  auto crosses = [&](int i, int j) {
    const auto& s = segments[i];
    const auto& t = segments[j];
    if (s[0] == t[0] || s[0] == t[1] || s[1] == t[0] || s[1] == t[1]) return false;
    const Vec2 &a = points[s[0]], &b = points[s[1]], &c = points[t[0]], &d = points[t[1]];
    double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
    auto strictlyOpposite = [&](double x, double y) {
      return (x > tiny && y < -tiny) || (x < -tiny && y > tiny);
    };
    if (!(strictlyOpposite(o1, o2) && strictlyOpposite(o3, o4))) return false;
    if (minimumDepth <= 0) return true;
    // o = cross product = distance to the other line × that segment's length.
    double lengthAB = (b - a).norm(), lengthCD = (d - c).norm();
    double depth = std::min({std::abs(o1) / lengthAB, std::abs(o2) / lengthAB, std::abs(o3) / lengthCD,
                             std::abs(o4) / lengthCD});
    return depth > minimumDepth;
  };
  if (tryFirst)
    for (const auto& [i, j] : *tryFirst)
      if (i != j && crosses(i, j)) return true;
  CellLists grid(2 * segments.size());
  for (int i = 0; i < static_cast<int>(segments.size()); ++i) {
    int x0, y0, x1, y1;
    cellOf(points[segments[i][0]], x0, y0);
    cellOf(points[segments[i][1]], x1, y1);
    if (x0 > x1) std::swap(x0, x1);
    if (y0 > y1) std::swap(y0, y1);
    for (int x = x0; x <= x1; ++x)
      for (int y = y0; y <= y1; ++y) {
        const long long key = static_cast<long long>(x) * rows + y;
        for (int entry = grid.first(key); entry >= 0; entry = grid.next(entry))
          if (crosses(i, grid.segment(entry))) return true;
        grid.add(key, i);
      }
  }
  return false;
}

namespace {
double longestEdgeSquared(const Piece& piece, const Triangle& t) {
  double longest = 0;
  for (int k = 0; k < 3; ++k)
    longest = std::max(longest, (piece.positions3d[t[k]] - piece.positions3d[t[(k + 1) % 3]]).squaredNorm());
  return longest;
}
}  // namespace

UnfoldCheck checkUnfolding(const Piece& piece, double overlapDepth) {
  UnfoldCheck check;
  double area3 = 0, area2 = 0;
  for (const Triangle& t : piece.triangles) {
    for (int k = 0; k < 3; ++k) {
      int a = t[k], b = t[(k + 1) % 3];
      double length3 = (piece.positions3d[a] - piece.positions3d[b]).norm();
      double length2 = (piece.positions2d[a] - piece.positions2d[b]).norm();
      if (length3 > 0) check.maxEdgeError = std::max(check.maxEdgeError, std::abs(length2 - length3) / length3);
    }
    const Vec2 &a = piece.positions2d[t[0]], &b = piece.positions2d[t[1]], &c = piece.positions2d[t[2]];
    double signedArea = 0.5 * cross2(b - a, c - a);
    double area = 0.5 * (piece.positions3d[t[1]] - piece.positions3d[t[0]])
                            .cross(piece.positions3d[t[2]] - piece.positions3d[t[0]])
                            .norm();
    // A zero-area sliver (three points on a line, as level sets can make) has no orientation to lose.
    if (!(signedArea > 0) && area > 1e-9 * longestEdgeSquared(piece, t)) check.flipped = true;
    area2 += signedArea;
    area3 += area;
  }
  if (area3 > 0) check.areaError = std::abs(area2 - area3) / area3;
  // The boundary of the 2D patch (all of it, not only the stored outline, so holes count too).
  std::vector<std::array<int, 2>> segments;
  for (const auto& loop : patchBoundary(piece.triangles, static_cast<int>(piece.positions2d.size())))
    for (size_t i = 0; i < loop.size(); ++i) segments.push_back({loop[i], loop[(i + 1) % loop.size()]});
  check.overlaps = segmentsCross(piece.positions2d, segments, overlapDepth);
  return check;
}

}  // namespace sky
