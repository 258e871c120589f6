#include "core/decimate.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace sky {
namespace {

// The quadric of Garland & Heckbert: the sum of squared distances to a set of planes, xᵀAx + 2bᵀx + c, with A
// symmetric, so kept as its six distinct entries (ten doubles in all: summing quadrics is most of a collapse).
struct Quadric {
  double axx = 0, axy = 0, axz = 0, ayy = 0, ayz = 0, azz = 0;
  double bx = 0, by = 0, bz = 0, c = 0;
  // The plane n·x + d = 0 (unit n) with weight w.
  static Quadric plane(const Vec3& n, double d, double w) {
    Quadric q;
    q.axx = w * n.x() * n.x(), q.axy = w * n.x() * n.y(), q.axz = w * n.x() * n.z();
    q.ayy = w * n.y() * n.y(), q.ayz = w * n.y() * n.z(), q.azz = w * n.z() * n.z();
    q.bx = w * d * n.x(), q.by = w * d * n.y(), q.bz = w * d * n.z(), q.c = w * d * d;
    return q;
  }
  Quadric& operator+=(const Quadric& o) {
    axx += o.axx, axy += o.axy, axz += o.axz, ayy += o.ayy, ayz += o.ayz, azz += o.azz;
    bx += o.bx, by += o.by, bz += o.bz, c += o.c;
    return *this;
  }
  double error(const Vec3& p) const {
    const double x = p.x(), y = p.y(), z = p.z();
    return x * (axx * x + 2 * (axy * y + axz * z + bx)) + y * (ayy * y + 2 * (ayz * z + by)) +
           z * (azz * z + 2 * bz) + c;
  }
  double trace() const { return axx + ayy + azz; }
  // The minimiser −A⁻¹b by the adjugate; false when A is too close to singular (relative to its scale), as for
  // a flat or cylindrical neighbourhood, where the minimiser runs off along the flat direction.
  bool minimiser(Vec3& out) const {
    const double cxx = ayy * azz - ayz * ayz, cxy = axz * ayz - axy * azz, cxz = axy * ayz - axz * ayy;
    const double determinant = axx * cxx + axy * cxy + axz * cxz;
    const double scale = trace();
    if (!(scale > 0) || !(std::abs(determinant) > 1e-12 * scale * scale * scale)) return false;
    const double cyy = axx * azz - axz * axz, cyz = axy * axz - axx * ayz, czz = axx * ayy - axy * axy;
    const double inverse = -1.0 / determinant;
    out = Vec3(inverse * (cxx * bx + cxy * by + cxz * bz), inverse * (cxy * bx + cyy * by + cyz * bz),
               inverse * (cxz * bx + cyz * by + czz * bz));
    return true;
  }
};

// An addressable 4-ary min-heap of edges by cost: every live edge has at most one entry, and a collapse
// changes its neighbours' keys in place. The lazy heap used before pushed a fresh entry per change and
// skipped stale ones on popping: on koala 342k pops (302k of them stale) through a heap of up to 400k
// entries, a third of the decimation's time and most of its cache misses. Entries are 8 bytes (the cost, a
// float since it only orders, and the edge); ties go to the lower edge index, so the order does not depend
// on the heap's history.
class EdgeHeap {
 public:
  void reset(int edgeCount) {
    slot_.assign(edgeCount, -1);
    entries_.clear();
    entries_.reserve(edgeCount);
  }
  bool empty() const { return entries_.empty(); }
  int top() const { return entries_.front().edge; }
  void clear() {
    for (const Entry& e : entries_) slot_[e.edge] = -1;
    entries_.clear();
  }
  // Every live edge's first key at once (a heapify is linear, a push per edge is not).
  void assign(const std::vector<std::pair<float, int>>& keys) {
    clear();
    for (const auto& [cost, edge] : keys) entries_.push_back({cost, edge});
    for (size_t i = 0; i < entries_.size(); ++i) slot_[entries_[i].edge] = static_cast<int>(i);
    if (entries_.size() < 2) return;
    for (size_t i = (entries_.size() - 2) / 4 + 1; i-- > 0;) siftDown(i);
  }
  // Inserts the edge or moves it to its new key.
  void set(int edge, float cost) {
    int i = slot_[edge];
    if (i < 0) {
      entries_.push_back({cost, edge});
      siftUp(entries_.size() - 1);
      return;
    }
    Entry old = entries_[i];
    entries_[i].cost = cost;
    if (less(entries_[i], old)) siftUp(i);
    else siftDown(i);
  }
  void erase(int edge) {
    int i = slot_[edge];
    if (i < 0) return;
    slot_[edge] = -1;
    Entry last = entries_.back();
    entries_.pop_back();
    if (static_cast<size_t>(i) == entries_.size()) return;
    entries_[i] = last;
    slot_[last.edge] = i;
    siftUp(i);
    siftDown(slot_[last.edge]);
  }

 private:
  struct Entry {
    float cost;
    int edge;
  };
  static bool less(const Entry& a, const Entry& b) { return a.cost < b.cost || (a.cost == b.cost && a.edge < b.edge); }
  void place(size_t i, const Entry& e) {
    entries_[i] = e;
    slot_[e.edge] = static_cast<int>(i);
  }
  void siftUp(size_t i) {
    Entry moving = entries_[i];
    while (i > 0) {
      size_t parent = (i - 1) / 4;
      if (!less(moving, entries_[parent])) break;
      place(i, entries_[parent]);
      i = parent;
    }
    place(i, moving);
  }
  void siftDown(size_t i) {
    const size_t n = entries_.size();
    Entry moving = entries_[i];
    for (;;) {
      size_t first = 4 * i + 1;
      if (first >= n) break;
      size_t best = first, last = std::min(first + 4, n);
      for (size_t k = first + 1; k < last; ++k)
        if (less(entries_[k], entries_[best])) best = k;
      if (!less(entries_[best], moving)) break;
      place(i, entries_[best]);
      i = best;
    }
    place(i, moving);
  }
  std::vector<Entry> entries_;
  std::vector<int> slot_;  // per edge: its index in entries_, or −1
};

// The faces around each vertex in one pool: vertex v's are pool_[start_[v], start_[v] + count_[v]), with room
// up to capacity_[v]. A list that would outgrow its room moves to the end of the pool with twice the room.
// One allocation instead of one per vertex, and a list is one cache line away from the next vertex's.
class VertexFaces {
 public:
  struct Span {
    const int* first;
    const int* last;
    const int* begin() const { return first; }
    const int* end() const { return last; }
  };
  void build(int vertexCount, const std::vector<Triangle>& triangles) {
    count_.assign(vertexCount, 0);
    for (const Triangle& t : triangles)
      for (int v : t) ++count_[v];
    start_.resize(vertexCount);
    capacity_.resize(vertexCount);
    size_t total = 0;
    for (int v = 0; v < vertexCount; ++v) {
      start_[v] = total;
      capacity_[v] = count_[v] + 4;  // a collapse into v brings the other end's faces
      total += capacity_[v];
    }
    pool_.assign(total, -1);
    pool_.reserve(total + total / 4);
    std::fill(count_.begin(), count_.end(), 0);
    for (size_t t = 0; t < triangles.size(); ++t)
      for (int v : triangles[t]) pool_[start_[v] + count_[v]++] = static_cast<int>(t);
  }
  Span operator[](int v) const {
    const int* first = pool_.data() + start_[v];
    return {first, first + count_[v]};
  }
  bool empty(int v) const { return count_[v] == 0; }
  int size(int v) const { return count_[v]; }
  // Makes room for `extra` more faces at v, so that adding them moves no list (and no span taken after).
  void reserve(int v, int extra) {
    if (count_[v] + extra <= capacity_[v]) return;
    const int capacity = 2 * (count_[v] + extra);
    const size_t start = pool_.size();
    pool_.resize(start + capacity, -1);
    std::copy(pool_.begin() + start_[v], pool_.begin() + start_[v] + count_[v], pool_.begin() + start);
    start_[v] = start;
    capacity_[v] = capacity;
  }
  void add(int v, int t) { pool_[start_[v] + count_[v]++] = t; }  // after reserve
  // The order of a list does not matter (every use is a set operation), so the last takes the place.
  void erase(int v, int t) {
    int* first = pool_.data() + start_[v];
    int* last = first + count_[v];
    int* where = std::find(first, last, t);
    if (where == last) return;
    *where = *(last - 1);
    --count_[v];
  }
  void clear(int v) { count_[v] = 0; }

 private:
  std::vector<int> pool_;
  std::vector<size_t> start_;
  std::vector<int> count_, capacity_;
};

class Decimator {
 public:
  Decimator(const Mesh& mesh, const DecimateParams& params) : params_(params) {
    cosineLimit_ = std::cos(params.maxNormalDeviationDegrees * M_PI / 180.0);
    spatialOrder(mesh);
  }

  // Builds adjacency, edges, boundary flags and quadrics; false (with the count) when an edge has more than two
  // faces.
  bool setUp(int& nonManifoldEdges) {
    const int vertexCount = static_cast<int>(vertices_.size());
    const int triangleCount = static_cast<int>(triangles_.size());
    vertexTriangles_.build(vertexCount, triangles_);
    // Each side of each face gets its edge's index: the first face to reach an edge names it for the others
    // and counts them. An edge is on the boundary when one face uses it, and breaks the manifold when more
    // than two do.
    locked_.assign(vertexCount, 0);
    triangleEdges_.assign(triangleCount, {-1, -1, -1});
    edgeEnds_.clear();
    edgeEnds_.reserve(triangleCount * 3 / 2 + 16);
    nonManifoldEdges = 0;
    for (int t = 0; t < triangleCount; ++t)
      for (int k = 0; k < 3; ++k) {
        if (triangleEdges_[t][k] >= 0) continue;  // named from an earlier face, which counted its faces
        const int a = triangles_[t][k], b = triangles_[t][(k + 1) % 3];
        const int edge = static_cast<int>(edgeEnds_.size());
        edgeEnds_.push_back({a, b});
        triangleEdges_[t][k] = edge;
        int faces = 1;
        for (int other : vertexTriangles_[a]) {
          if (other == t) continue;
          int side = sideOf(other, a, b);
          if (side < 0) continue;
          ++faces;
          if (triangleEdges_[other][side] < 0) triangleEdges_[other][side] = edge;
        }
        if (faces == 1) locked_[a] = locked_[b] = 1;
        else if (faces > 2) nonManifoldEdges += faces;  // every triangle side on it
      }
    if (nonManifoldEdges > 0) return false;
    edgeAlive_.assign(edgeEnds_.size(), 1);
    alive_.assign(triangleCount, 1);
    liveTriangles_ = triangleCount;
    mark_.assign(vertexCount, 0);
    for (VertexRecord& record : vertices_) record.quadric = Quadric();
    for (const Triangle& t : triangles_) {
      const Vec3 &p = vertices_[t[0]].position, &q = vertices_[t[1]].position, &r = vertices_[t[2]].position;
      Vec3 normal = (q - p).cross(r - p);
      double doubleArea = normal.norm();
      if (!(doubleArea > 0)) continue;
      normal /= doubleArea;
      // Area-weighted, so a big face pulls harder than a sliver.
      Quadric plane = Quadric::plane(normal, -normal.dot(p), 0.5 * doubleArea);
      for (int v : t) vertices_[v].quadric += plane;
    }
    heap_.reset(static_cast<int>(edgeEnds_.size()));
    return true;
  }

  DecimateResult run() {
    DecimateResult result;
    const int target = std::max(params_.targetTriangles, 4);
    // A refused edge leaves the heap; it comes back when a collapse at one of its ends changes it, and the
    // next pass (a fresh heap of every live edge) looks at it again. Passes end when one makes no progress.
    // Every collapse removes the edge's two faces: stop before one would go below the target.
    while (liveTriangles_ >= target + 2) {
      ++result.passes;
      int before = result.collapses;
      fillHeap();
      while (!heap_.empty() && liveTriangles_ >= target + 2) {
        const int edge = heap_.top();
        heap_.erase(edge);
        Collapse collapse;
        if (!candidate(edgeEnds_[edge][0], edgeEnds_[edge][1], collapse)) continue;
        int refusal = tryCollapse(edge, collapse);
        if (refusal == 1) ++result.rejectedTopology;
        else if (refusal == 2) ++result.rejectedNormals;
        else {
          ++result.collapses;
          result.largestError = std::max(result.largestError, static_cast<double>(collapse.cost));
          updateEdgesOf(collapse.keep);
        }
      }
      heap_.clear();
      if (result.collapses == before) break;
    }
    result.mesh = compacted();
    return result;
  }

 private:
  // Vertices renumbered along a Morton (Z-order) curve and triangles by their first vertex, so that a
  // collapse finds its neighbourhood in nearby memory: in file order (a remeshed scan is in no useful order)
  // the decimation is bound by cache misses, not arithmetic. The result does not depend on the input order
  // beyond ties between equal costs.
  void spatialOrder(const Mesh& mesh) {
    const int vertexCount = mesh.vertexCount();
    const std::vector<int> order = mortonOrder(mesh.positions);
    std::vector<int> newIndex(vertexCount);
    vertices_.resize(vertexCount);
    for (int i = 0; i < vertexCount; ++i) {
      newIndex[order[i]] = i;
      vertices_[i].position = mesh.positions[order[i]];
    }
    // Triangles by their smallest vertex, with a counting sort (a comparison sort of 100k triangles cost as much
    // as a tenth of the decimation); each rotated so that vertex comes first: the same triangle, the same
    // orientation.
    std::vector<int> bucketStart(vertexCount + 1, 0);
    std::vector<Triangle> renumbered;
    renumbered.reserve(mesh.triangles.size());
    for (const Triangle& t : mesh.triangles) {
      Triangle r{newIndex[t[0]], newIndex[t[1]], newIndex[t[2]]};
      std::rotate(r.begin(), std::min_element(r.begin(), r.end()), r.end());
      renumbered.push_back(r);
      ++bucketStart[r[0] + 1];
    }
    for (int v = 0; v < vertexCount; ++v) bucketStart[v + 1] += bucketStart[v];
    triangles_.resize(renumbered.size());
    for (const Triangle& r : renumbered) triangles_[bucketStart[r[0]]++] = r;
  }

  struct Collapse {
    int keep = -1, remove = -1;  // `remove` is collapsed into `keep`
    float cost = 0;              // the quadric error of the new position (it only orders)
    Vec3 position = Vec3::Zero();
  };

  // The side of triangle t running between a and b (either way), or −1.
  int sideOf(int t, int a, int b) const {
    const Triangle& tri = triangles_[t];
    for (int k = 0; k < 3; ++k) {
      int p = tri[k], q = tri[(k + 1) % 3];
      if ((p == a && q == b) || (p == b && q == a)) return k;
    }
    return -1;
  }

  // The collapse of this edge that the quadrics like best: onto a locked endpoint if there is one, else the
  // quadric's minimiser when it is well defined and near the edge, else the best of the ends and the middle.
  bool candidate(int first, int second, Collapse& out) const {
    if (locked_[first] && locked_[second]) return false;
    int keep = first, remove = second;
    if (locked_[second]) std::swap(keep, remove);
    Quadric sum = vertices_[keep].quadric;
    sum += vertices_[remove].quadric;
    const Vec3 &p = vertices_[keep].position, &q = vertices_[remove].position;
    Vec3 best = p;
    double bestCost = 0;
    if (locked_[keep]) {
      bestCost = sum.error(p);
    } else {
      Vec3 middle = 0.5 * (p + q);
      Vec3 optimum;
      bool invertible = sum.minimiser(optimum);
      // A nearly flat neighbourhood puts the minimiser anywhere along the flat direction: keep it close,
      // else take the best of the ends and the middle.
      if (invertible && (optimum - middle).norm() <= (q - p).norm()) {
        best = optimum;
        bestCost = sum.error(optimum);
      } else {
        bestCost = sum.error(p);
        for (const Vec3& x : {q, middle}) {
          double cost = sum.error(x);
          if (cost < bestCost) bestCost = cost, best = x;
        }
      }
    }
    out.keep = keep;
    out.remove = remove;
    out.cost = static_cast<float>(std::max(bestCost, 0.0));
    out.position = best;
    return true;
  }

  void fillHeap() {
    std::vector<std::pair<float, int>> keys;
    keys.reserve(edgeEnds_.size());
    for (size_t e = 0; e < edgeEnds_.size(); ++e) {
      if (!edgeAlive_[e]) continue;
      if (e + 8 < edgeEnds_.size()) prefetchVertex(edgeEnds_[e + 8][1]);  // the first end is near in order
      Collapse collapse;
      if (candidate(edgeEnds_[e][0], edgeEnds_[e][1], collapse)) keys.push_back({collapse.cost, static_cast<int>(e)});
    }
    heap_.assign(keys);
  }

  // After a collapse into `vertex`, its edges have new costs (its quadric and position changed); no other
  // edge's cost depends on them.
  // The neighbours are gathered first and their quadrics and positions prefetched: the collapses jump
  // around the mesh, so each neighbour's data is a cache miss, and fetched one candidate at a time those
  // misses were half of a candidate's time.
  void updateEdgesOf(int vertex) {
    ++markRound_;
    neighbours_.clear();
    for (int t : vertexTriangles_[vertex]) {
      const Triangle& tri = triangles_[t];
      for (int k = 0; k < 3; ++k) {
        int a = tri[k], b = tri[(k + 1) % 3];
        if (a != vertex && b != vertex) continue;
        int other = a == vertex ? b : a;
        if (mark_[other] == markRound_) continue;  // each edge is on two of the vertex's faces
        mark_[other] = markRound_;
        neighbours_.push_back({other, triangleEdges_[t][k]});
        prefetchVertex(other);
      }
    }
    for (const auto& [other, edge] : neighbours_) {
      Collapse collapse;
      if (candidate(vertex, other, collapse)) heap_.set(edge, collapse.cost);
      else heap_.erase(edge);
    }
  }

  void prefetchVertex(int v) const {
#if defined(__GNUC__) || defined(__clang__)
    const char* record = reinterpret_cast<const char*>(&vertices_[v]);
    __builtin_prefetch(record);
    __builtin_prefetch(record + 64);
#endif
  }

  // 0 when the collapse was made; 1 refused by the link condition; 2 refused by the normal guard.
  int tryCollapse(int edge, const Collapse& c) {
    const int keep = c.keep, remove = c.remove;
    const Vec3& position = c.position;
    // Link condition: the vertices adjacent to both ends must be exactly the apexes of the edge's faces.
    ++markRound_;
    const unsigned keepRound = markRound_;
    for (int t : vertexTriangles_[keep])
      for (int v : triangles_[t]) mark_[v] = keepRound;
    int sharedFaces = 0;
    for (int t : vertexTriangles_[remove]) {
      const Triangle& tri = triangles_[t];
      if (tri[0] == keep || tri[1] == keep || tri[2] == keep) ++sharedFaces;
    }
    if (sharedFaces == 0) return 1;
    ++markRound_;
    int common = 0;
    for (int t : vertexTriangles_[remove])
      for (int v : triangles_[t])
        if (v != keep && v != remove && mark_[v] == keepRound) {
          mark_[v] = markRound_;  // count each once
          ++common;
        }
    if (common != sharedFaces) return 1;
    // A closed mesh cannot go below a tetrahedron.
    if (liveTriangles_ - sharedFaces < 4) return 1;

    // Normal guard over every face that survives and moves: no turn beyond the limit, no collapse to zero.
    auto faceTurnsTooFar = [&](int t) {
      const Triangle& tri = triangles_[t];
      if (std::count(tri.begin(), tri.end(), keep) && std::count(tri.begin(), tri.end(), remove)) return false;
      Vec3 corners[3], moved[3];
      for (int k = 0; k < 3; ++k) {
        corners[k] = vertices_[tri[k]].position;
        moved[k] = (tri[k] == keep || tri[k] == remove) ? position : corners[k];
      }
      Vec3 before = (corners[1] - corners[0]).cross(corners[2] - corners[0]);
      Vec3 after = (moved[1] - moved[0]).cross(moved[2] - moved[0]);
      double beforeLength = before.norm(), afterLength = after.norm();
      if (!(afterLength > 1e-12 * (beforeLength + (moved[1] - moved[0]).squaredNorm()))) return true;
      if (!(beforeLength > 0)) return false;  // a degenerate face gains a direction: nothing to compare
      return before.dot(after) < cosineLimit_ * beforeLength * afterLength;
    };
    for (int t : vertexTriangles_[keep])
      if (faceTurnsTooFar(t)) return 2;
    for (int t : vertexTriangles_[remove])
      if (faceTurnsTooFar(t)) return 2;

    // The edges: on each of the edge's faces (keep, remove, x), the side (remove, x) merges into (keep, x),
    // so the face beyond it, which stays, takes the index of (keep, x); the other edges of `remove` keep
    // their index and take `keep` as their end.
    edgeAlive_[edge] = 0;
    for (int t : vertexTriangles_[remove]) {
      const Triangle& tri = triangles_[t];
      if (tri[0] != keep && tri[1] != keep && tri[2] != keep) continue;
      const int apex = tri[0] != keep && tri[0] != remove ? tri[0] : tri[1] != keep && tri[1] != remove ? tri[1] : tri[2];
      const int kept = triangleEdges_[t][sideOf(t, keep, apex)], merged = triangleEdges_[t][sideOf(t, remove, apex)];
      for (int beyond : vertexTriangles_[remove]) {
        const Triangle& other = triangles_[beyond];
        if (beyond == t || other[0] == keep || other[1] == keep || other[2] == keep) continue;
        int side = sideOf(beyond, remove, apex);
        if (side >= 0) {
          triangleEdges_[beyond][side] = kept;
          break;
        }
      }
      edgeAlive_[merged] = 0;
      heap_.erase(merged);
    }
    for (int t : vertexTriangles_[remove])
      for (int k = 0; k < 3; ++k) {
        auto& ends = edgeEnds_[triangleEdges_[t][k]];
        if (ends[0] == remove) ends[0] = keep;
        if (ends[1] == remove) ends[1] = keep;
      }

    // Collapse: the edge's faces go, the rest of `remove`'s faces take `keep` instead (the faces go first,
    // so that keep's list never holds more than it will keep).
    for (int t : vertexTriangles_[remove]) {
      const Triangle& tri = triangles_[t];
      if (tri[0] != keep && tri[1] != keep && tri[2] != keep) continue;
      alive_[t] = 0;
      --liveTriangles_;
      for (int v : tri)
        if (v != remove) vertexTriangles_.erase(v, t);
    }
    vertexTriangles_.reserve(keep, vertexTriangles_.size(remove) - sharedFaces);
    for (int t : vertexTriangles_[remove]) {
      if (!alive_[t]) continue;
      for (int& v : triangles_[t])
        if (v == remove) v = keep;
      vertexTriangles_.add(keep, t);
    }
    vertexTriangles_.clear(remove);
    vertices_[keep].position = position;
    vertices_[keep].quadric += vertices_[remove].quadric;
    return 0;
  }

  Mesh compacted() const {
    Mesh mesh;
    std::vector<int> newIndex(vertices_.size(), -1);
    for (size_t v = 0; v < vertices_.size(); ++v)
      if (!vertexTriangles_.empty(static_cast<int>(v))) {
        newIndex[v] = static_cast<int>(mesh.positions.size());
        mesh.positions.push_back(vertices_[v].position);
      }
    mesh.triangles.reserve(liveTriangles_);
    for (size_t t = 0; t < triangles_.size(); ++t)
      if (alive_[t]) {
        const Triangle& tri = triangles_[t];
        mesh.triangles.push_back({newIndex[tri[0]], newIndex[tri[1]], newIndex[tri[2]]});
      }
    return mesh;
  }

  // A vertex's quadric and position side by side in two cache lines: every candidate reads both for a
  // neighbour whose data is not in cache.
  struct alignas(64) VertexRecord {
    Quadric quadric;
    Vec3 position;
  };
  std::vector<VertexRecord> vertices_;
  std::vector<Triangle> triangles_;
  DecimateParams params_;
  double cosineLimit_ = 0.5;
  std::vector<char> locked_, alive_, edgeAlive_;
  VertexFaces vertexTriangles_;
  std::vector<std::array<int, 3>> triangleEdges_;  // per face: the edge of side (t[k], t[k+1])
  std::vector<std::array<int, 2>> edgeEnds_;
  std::vector<unsigned> mark_;
  std::vector<std::pair<int, int>> neighbours_;     // (vertex, edge) around the vertex just collapsed into
  unsigned markRound_ = 0;
  int liveTriangles_ = 0;
  EdgeHeap heap_;
};

}  // namespace

Result<DecimateResult> decimateMesh(const Mesh& mesh, const DecimateParams& params) {
  if (mesh.triangles.empty()) return invalidInput("there is nothing to decimate: the mesh has no triangles");
  if (params.targetTriangles < 4) return badArgument("the target triangle count must be at least 4");
  if (!(params.maxNormalDeviationDegrees > 0 && params.maxNormalDeviationDegrees <= 180))
    return badArgument("the normal deviation limit must be between 0 and 180 degrees");
  const int vertexCount = mesh.vertexCount();
  for (const Triangle& t : mesh.triangles)
    for (int v : t)
      if (v < 0 || v >= vertexCount) return invalidInput("a triangle names a vertex the mesh does not have");
  Decimator decimator(mesh, params);
  int nonManifoldEdges = 0;
  if (!decimator.setUp(nonManifoldEdges))
    return invalidInput("the mesh has edges shared by more than two faces (" + std::to_string(nonManifoldEdges) +
                        " triangle sides lie on them); it must be repaired before it can be decimated");
  return decimator.run();
}

}  // namespace sky
