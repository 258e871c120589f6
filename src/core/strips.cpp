#include "core/strips.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <numeric>
#include <optional>
#include <set>
#include <thread>
#include <unordered_map>
#include <unordered_set>
#include <queue>

#include "core/approximation.h"
#include "core/geodesic.h"
#include "core/parallel.h"
#include "core/segment.h"
#include "core/unfold.h"

namespace sky {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Outline crossings shallower than this (metres) are rounding-level touches of two borders that run along
// each other (level-set polylines zig-zag at the mesh scale), not paper overlapping: see checkUnfolding.
constexpr double kOverlapDepth = 1e-6;

// ---------------------------------------------------------------------------------------------------------
// Union-find over small integer ids.
struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(int count) : parent(count) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  bool unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    parent[b] = a;
    return true;
  }
};

// ---------------------------------------------------------------------------------------------------------
// The surface cut exactly along the level sets of a field. Original vertices keep their indices; crossing
// points are appended. Every triangle lies in one band (between two consecutive levels).
struct Refined {
  std::vector<Vec3> positions;
  std::vector<double> value;
  std::vector<int> parentVertex;  // original vertex or -1
  std::vector<int> parentEdge;    // original edge of a crossing point or -1
  std::vector<Triangle> triangles;
  std::vector<int> band, region;
};

// For a periodic field (angles) values are unwrapped per triangle and levels repeat every `period`.
struct FieldSpec {
  std::vector<double> value;   // per original vertex
  std::vector<double> levels;  // increasing; bands are [levels[k], levels[k+1]]
  double period = 0;           // 0: not periodic; else levels span [levels[0], levels[0] + period]
  std::vector<char> pole;      // periodic: vertices where the field is undefined (on the axis), in every band
};

// Fans a slice of a triangle (a convex polygon of refined vertices) from the corner that gives the largest
// smallest triangle; `emit` receives each triangle.
template <typename Emit>
void fanSlice(const std::vector<int>& polygon, const std::vector<Vec3>& positions, Emit&& emit) {
  const int n = static_cast<int>(polygon.size());
  int bestStart = 0;
  double bestArea = -1;
  for (int s = 0; s < (n > 3 ? n : 1); ++s) {
    double smallest = std::numeric_limits<double>::infinity();
    for (int i = 1; i + 1 < n; ++i) {
      const Vec3& a = positions[polygon[s]];
      const Vec3& b = positions[polygon[(s + i) % n]];
      const Vec3& c = positions[polygon[(s + i + 1) % n]];
      smallest = std::min(smallest, (b - a).cross(c - a).norm());
    }
    if (smallest > bestArea) {
      bestArea = smallest;
      bestStart = s;
    }
  }
  for (int i = 1; i + 1 < n; ++i)
    emit(Triangle{polygon[bestStart], polygon[(bestStart + i) % n], polygon[(bestStart + i + 1) % n]});
}

// The bands between `levels` (ascending, at least two) that a triangle with field values from `low` to `high`
// crosses: first and last, clamped to the bands there are; a plateau (low == high) lies in the band below its
// level.
std::pair<int, int> bandsSpanned(const std::vector<double>& levels, double low, double high) {
  const int bands = static_cast<int>(levels.size()) - 1;
  if (low == high) {
    const int k = static_cast<int>(std::lower_bound(levels.begin(), levels.end(), low) - levels.begin()) - 1;
    return {std::max(0, std::min(bands - 1, k)), std::max(0, std::min(bands - 1, k))};
  }
  int first = static_cast<int>(std::upper_bound(levels.begin(), levels.end(), low) - levels.begin()) - 1;
  int last = static_cast<int>(std::lower_bound(levels.begin(), levels.end(), high) - levels.begin()) - 1;
  first = std::max(0, std::min(bands - 1, first));
  last = std::max(first, std::min(bands - 1, last));
  return {first, last};
}

// `threads`: a field that is not periodic is sliced on up to that many threads (the same result on any number).
Refined sliceAlongLevels(const Mesh& surface, const EdgeTopology& topology, const FieldSpec& field,
                         const std::vector<int>& regionOfTriangle, int threads = 1) {
  Refined out;
  const int vertexCount = surface.vertexCount();
  const bool periodic = field.period > 0;
  const int bandCount = static_cast<int>(field.levels.size()) - 1;
  // A periodic field's triangles are unwrapped into [levels[0], levels[0] + 2·period): two turns of levels.
  std::vector<double> levels = field.levels;
  if (periodic)
    for (int k = 1; k <= bandCount; ++k) levels.push_back(field.levels[k] + field.period);
  const int sliceBands = static_cast<int>(levels.size()) - 1;
  auto isPole = [&](int v) { return periodic && v < static_cast<int>(field.pole.size()) && field.pole[v]; };
  out.positions = surface.positions;
  out.value = field.value;
  out.parentVertex.resize(vertexCount);
  std::iota(out.parentVertex.begin(), out.parentVertex.end(), 0);
  out.parentEdge.assign(vertexCount, -1);
  // Snap values within a small fraction of a level gap onto the level: contours then pass through the vertex
  // instead of leaving a sliver next to it.
  double smallestGap = std::numeric_limits<double>::infinity();
  for (int k = 0; k < bandCount; ++k) smallestGap = std::min(smallestGap, levels[k + 1] - levels[k]);
  const double snap = 1e-3 * smallestGap;
  auto snapValue = [&](double v) {
    auto it = std::lower_bound(levels.begin(), levels.end(), v);
    if (it != levels.end() && *it - v < snap) return *it;
    if (it != levels.begin() && v - *(it - 1) < snap) return *(it - 1);
    return v;
  };
  if (!periodic) {
    for (double& v : out.value) v = snapValue(v);
    // Also snap a vertex onto a level that would cross one of its edges within 5% of the edge from it:
    // the contour then runs through the vertex instead of leaving a sliver triangle beside it.
    for (int v = 0; v < vertexCount; ++v) {
      double value = out.value[v];
      auto it = std::lower_bound(levels.begin(), levels.end(), value);
      for (auto candidate : {it, it == levels.begin() ? levels.end() : it - 1}) {
        if (candidate == levels.end() || *candidate == value) continue;
        double level = *candidate;
        bool near = false;
        for (const auto& [other, edge] : topology.vertexEdges[v]) {
          double otherValue = out.value[other];
          if ((level - value) * (otherValue - level) <= 0) continue;  // the level does not cross this edge
          if (std::abs(level - value) < 0.05 * std::abs(otherValue - value)) near = true;
        }
        if (near) {
          out.value[v] = level;
          break;
        }
      }
    }
  }
  if (!periodic) {
    // A field that is not periodic crosses an edge at the same run of levels from each of its triangles: the
    // levels strictly between its two ends' values. Its crossing points are numbered in the order the
    // triangles' sides first name the edge (triangle by triangle, side by side), each edge's run ascending;
    // then made edge by edge, and the triangles cut, on up to `threads` threads: the same points and
    // triangles, in the same order, as one pass through the triangles making each point where first needed.
    const int edgeCount = static_cast<int>(topology.edges.size());
    std::vector<int> firstLevel(edgeCount, 0), crossings(edgeCount, 0), firstId(edgeCount, -1);
    constexpr int kEdgeBlock = 4096;
    parallelFor((edgeCount + kEdgeBlock - 1) / kEdgeBlock, threads, [&](int block) {
      for (int e = block * kEdgeBlock; e < std::min(edgeCount, (block + 1) * kEdgeBlock); ++e) {
        const double va = out.value[topology.edges[e][0]], vb = out.value[topology.edges[e][1]];
        if (va == vb) continue;
        const auto first = std::upper_bound(levels.begin(), levels.end(), std::min(va, vb));
        const auto last = std::lower_bound(levels.begin(), levels.end(), std::max(va, vb));
        firstLevel[e] = static_cast<int>(first - levels.begin());
        crossings[e] = std::max(0, static_cast<int>(last - first));
      }
    });
    int next = vertexCount;
    for (int t = 0; t < surface.triangleCount(); ++t)
      for (int k = 0; k < 3; ++k) {
        const int e = topology.triangleEdges[t][k];
        if (firstId[e] >= 0 || crossings[e] == 0) continue;
        firstId[e] = next;
        next += crossings[e];
      }
    out.positions.resize(next);
    out.value.resize(next);
    out.parentVertex.resize(next, -1);
    out.parentEdge.resize(next, -1);
    parallelFor((edgeCount + kEdgeBlock - 1) / kEdgeBlock, threads, [&](int block) {
      for (int e = block * kEdgeBlock; e < std::min(edgeCount, (block + 1) * kEdgeBlock); ++e) {
        if (firstId[e] < 0) continue;
        // From the edge's canonical direction, so its triangles agree exactly.
        const int a = topology.edges[e][0], b = topology.edges[e][1];
        const double va = out.value[a], vb = out.value[b];
        for (int i = 0; i < crossings[e]; ++i) {
          const double level = levels[firstLevel[e] + i];
          const double t = (level - va) / (vb - va);
          const int id = firstId[e] + i;
          out.positions[id] = surface.positions[a] + t * (surface.positions[b] - surface.positions[a]);
          out.value[id] = level;
          out.parentEdge[id] = e;
        }
      }
    });
    // The triangles cut in blocks, each block's slices kept apart and joined in order.
    constexpr int kTriangleBlock = 1024;
    const int blocks = (surface.triangleCount() + kTriangleBlock - 1) / kTriangleBlock;
    struct Slices {
      std::vector<Triangle> triangles;
      std::vector<int> band, region;
    };
    std::vector<Slices> sliced(blocks);
    parallelFor(blocks, threads, [&](int block) {
      Slices& mine = sliced[block];
      std::vector<std::pair<int, double>> perimeter;  // (vertex, value) around the triangle
      std::vector<int> polygon;
      for (int t = block * kTriangleBlock; t < std::min(surface.triangleCount(), (block + 1) * kTriangleBlock); ++t) {
        const Triangle& tri = surface.triangles[t];
        perimeter.clear();
        for (int k = 0; k < 3; ++k) {
          const double va = out.value[tri[k]], vb = out.value[tri[(k + 1) % 3]];
          perimeter.push_back({tri[k], va});
          const int e = topology.triangleEdges[t][k];
          if (firstId[e] < 0) continue;  // no level crosses it (nor any, where va == vb)
          // The edge's crossings run from a to b: ascending when the field rises that way.
          for (int i = 0; i < crossings[e]; ++i) {
            const int j = va < vb ? i : crossings[e] - 1 - i;
            perimeter.push_back({firstId[e] + j, levels[firstLevel[e] + j]});
          }
        }
        const double low = std::min({out.value[tri[0]], out.value[tri[1]], out.value[tri[2]]});
        const double high = std::max({out.value[tri[0]], out.value[tri[1]], out.value[tri[2]]});
        const auto [firstBand, lastBand] = bandsSpanned(levels, low, high);
        for (int band = firstBand; band <= lastBand; ++band) {
          double from = band == 0 ? -std::numeric_limits<double>::infinity() : levels[band];
          double to = band == sliceBands - 1 ? std::numeric_limits<double>::infinity() : levels[band + 1];
          if (low == high) from = -std::numeric_limits<double>::infinity(), to = -from;
          polygon.clear();
          for (const auto& [vertex, value] : perimeter)
            if (value >= from && value <= to) polygon.push_back(vertex);
          if (polygon.size() < 3) continue;
          fanSlice(polygon, out.positions, [&](const Triangle& piece) {
            mine.triangles.push_back(piece);
            mine.band.push_back(band);
            mine.region.push_back(regionOfTriangle[t]);
          });
        }
      }
    });
    size_t total = 0;
    for (const Slices& part : sliced) total += part.triangles.size();
    out.triangles.reserve(total);
    out.band.reserve(total);
    out.region.reserve(total);
    for (const Slices& part : sliced) {
      out.triangles.insert(out.triangles.end(), part.triangles.begin(), part.triangles.end());
      out.band.insert(out.band.end(), part.band.begin(), part.band.end());
      out.region.insert(out.region.end(), part.region.begin(), part.region.end());
    }
    return out;
  }
  // A periodic field is unwrapped per triangle: its crossing points are made where first needed and looked up
  // by edge and level modulo the period.
  std::unordered_map<long long, int> crossing;  // key edge * (levels+1) + level index modulo
  auto crossingPoint = [&](int edge, int a, int b, double va, double vb, double level, int levelKey) {
    long long key = static_cast<long long>(edge) * (levels.size() + 1) + levelKey;
    auto found = crossing.find(key);
    if (found != crossing.end()) return found->second;
    double t = (level - va) / (vb - va);
    int id = static_cast<int>(out.positions.size());
    out.positions.push_back(surface.positions[a] + t * (surface.positions[b] - surface.positions[a]));
    out.value.push_back(level);
    out.parentVertex.push_back(-1);
    out.parentEdge.push_back(edge);
    crossing.emplace(key, id);
    return id;
  };
  struct Point {
    int vertex;
    double value;
    bool everywhere = false;  // a pole: part of every slice
  };
  std::vector<Point> perimeter;
  std::vector<int> polygon;
  std::vector<std::pair<double, int>> points;  // one edge's crossings
  out.triangles.reserve(2 * static_cast<size_t>(surface.triangleCount()));
  out.band.reserve(out.triangles.capacity());
  out.region.reserve(out.triangles.capacity());
  for (int t = 0; t < surface.triangleCount(); ++t) {
    const Triangle& tri = surface.triangles[t];
    double corner[3];
    for (int k = 0; k < 3; ++k) corner[k] = out.value[tri[k]];
    bool poleCorner[3] = {isPole(tri[0]), isPole(tri[1]), isPole(tri[2])};
    {
      // Unwrap around the first corner that has a value; a pole corner copies a neighbour's value.
      int baseCorner = poleCorner[0] ? (poleCorner[1] ? 2 : 1) : 0;
      double base = corner[baseCorner];
      for (int k = 0; k < 3; ++k) corner[k] = poleCorner[k] ? base : base + std::remainder(corner[k] - base, field.period);
      double low = std::numeric_limits<double>::infinity();
      for (int k = 0; k < 3; ++k)
        if (!poleCorner[k]) low = std::min(low, corner[k]);
      double shift = std::floor((low - levels.front()) / field.period) * field.period;
      for (double& c : corner) c = snapValue(c - shift);
      for (int k = 0; k < 3; ++k)
        if (poleCorner[k]) corner[k] = corner[baseCorner];
    }
    perimeter.clear();
    for (int k = 0; k < 3; ++k) {
      int a = tri[k];
      double va = corner[k], vb = corner[(k + 1) % 3];
      perimeter.push_back({a, va, poleCorner[k]});
      if (va == vb || poleCorner[k] || poleCorner[(k + 1) % 3]) continue;
      int edge = topology.triangleEdges[t][k];
      double low = std::min(va, vb), high = std::max(va, vb);
      auto first = std::upper_bound(levels.begin(), levels.end(), low);
      auto last = std::lower_bound(levels.begin(), levels.end(), high);
      points.clear();
      for (auto it = first; it != last; ++it) {
        int levelIndex = static_cast<int>(it - levels.begin());
        int key = levelIndex % bandCount;  // one period on, the same level
        // The crossing is computed from the edge's canonical direction so both triangles agree exactly.
        int ca = topology.edges[edge][0], cb = topology.edges[edge][1];
        double vca = ca == a ? va : vb, vcb = ca == a ? vb : va;
        // Periodic values are unwrapped per triangle; the interpolation is shift-invariant, so both
        // triangles of the edge still produce the same point.
        points.push_back({*it, crossingPoint(edge, ca, cb, vca, vcb, *it, key)});
      }
      if (va > vb) std::reverse(points.begin(), points.end());
      for (const auto& [level, id] : points) perimeter.push_back({id, level});
    }
    double low = std::min({corner[0], corner[1], corner[2]});
    double high = std::max({corner[0], corner[1], corner[2]});
    const auto [firstBand, lastBand] = bandsSpanned(levels, low, high);
    for (int band = firstBand; band <= lastBand; ++band) {
      double from = levels[band], to = levels[band + 1];
      if (low == high) from = -std::numeric_limits<double>::infinity(), to = -from;
      polygon.clear();
      for (const Point& p : perimeter)
        if (p.everywhere || (p.value >= from && p.value <= to)) polygon.push_back(p.vertex);
      if (polygon.size() < 3) continue;
      fanSlice(polygon, out.positions, [&](const Triangle& piece) {
        out.triangles.push_back(piece);
        out.band.push_back(band % bandCount);
        out.region.push_back(regionOfTriangle[t]);
      });
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------------------
// Strips: triangulations without interior vertices of each part between two levels.
struct Strip {
  std::vector<Triangle> triangles;
  int region = 0, band = 0;
  int firstTriangle = 0;  // the part's lowest refined triangle: names the part whatever else is built
  bool kept = false;      // the part's own (refined input) triangles
  bool fallback = false;  // kept although not flat (a saddle part): flattened as a tree of triangles
  bool tooLong = false;   // kept because its loft had a rung too long for the sheet (a wide, nearly level band)
  std::vector<std::array<int, 2>> forcedCuts;  // vertex pairs that must stay cut (a closed band's ruling)
};

// The loft's moves j = lo..hi of one row (see loftChains): each triangle's unit normal (ox, oy, oz), first edge ×
// second edge over its length (0 for a triangle of no area) as Vec3::cross and norm give it, and its step penalty
// (10 below `limit` in area, else 0). The first edge is (ex, ey, ez) for moves along P (the row's edge along P),
// else the next column's rung (s_j+1); the second is the column's rung s_j. One loop over plain arrays, which
// the compiler puts on vector registers.
void setLoftMoves(double* __restrict ox, double* __restrict oy, double* __restrict oz, double* __restrict op, int lo,
                  int hi, bool alongP, double ex, double ey, double ez, const double* __restrict sx,
                  const double* __restrict sy, const double* __restrict sz, double limit) {
  for (int j = lo; j <= hi; ++j) {
    const double fx = alongP ? ex : sx[j + 1], fy = alongP ? ey : sy[j + 1], fz = alongP ? ez : sz[j + 1];
    const double nx = fy * sz[j] - fz * sy[j], ny = fz * sx[j] - fx * sz[j], nz = fx * sy[j] - fy * sx[j];
    const double area = std::sqrt(nx * nx + ny * ny + nz * nz);
    const bool some = area > 0;
    const double divisor = some ? area : 1.0;  // every lane divides (nothing to trap on), then selects
    ox[j] = some ? nx / divisor : 0.0;
    oy[j] = some ? ny / divisor : 0.0;
    oz[j] = some ? nz / divisor : 0.0;
    op[j] = area < limit ? 10.0 : 0.0;
  }
}

// The loft's arrivals along P at columns lo..hi of a row (see loftChains): per column, the cheaper of coming after
// a move along P (cost a0, bend against the move pp) or along Q (cost a1, bend against the previous column's move
// q), each (cost + step) + (1 − cos of the bend) with the move (p) and its step (0.05 rung + penalty); `out` gets
// the cost, `came` 1 where the move before was along Q (else 0). An unreachable rung's infinite cost stays infinite.
void arriveAlongP(int lo, int hi, const double* __restrict px, const double* __restrict py, const double* __restrict pz,
                  const double* __restrict ppx, const double* __restrict ppy, const double* __restrict ppz,
                  const double* __restrict qx, const double* __restrict qy, const double* __restrict qz,
                  const double* __restrict penalty, const double* __restrict rung, const double* __restrict a0,
                  const double* __restrict a1, double* __restrict out, double* __restrict came) {
  for (int j = lo; j <= hi; ++j) {
    const double step = 0.05 * rung[j] + penalty[j];
    double fromP = a0[j] + step;
    fromP += 1.0 - (ppx[j] * px[j] + ppy[j] * py[j] + ppz[j] * pz[j]);
    double fromQ = a1[j] + step;
    fromQ += 1.0 - (qx[j - 1] * px[j] + qy[j - 1] * py[j] + qz[j - 1] * pz[j]);
    const bool viaQ = fromQ < fromP;
    out[j] = viaQ ? fromQ : fromP;
    came[j] = viaQ ? 1.0 : 0.0;
  }
}

// The terms of the loft's arrivals along Q at columns lo..hi of a row (see loftChains): the step of the move
// into column j (0.05 rung + its penalty) and its bend, 1 − cos, after the row's move along P at j − 1 (p) or
// the move along Q into j − 1 (q, from j = 2 on).
void qArrivalTerms(int lo, int hi, const double* __restrict px, const double* __restrict py, const double* __restrict pz,
                   const double* __restrict qx, const double* __restrict qy, const double* __restrict qz,
                   const double* __restrict penalty, const double* __restrict rung, double* __restrict step,
                   double* __restrict afterP, double* __restrict afterQ) {
  for (int j = lo; j <= hi; ++j) {
    step[j] = 0.05 * rung[j] + penalty[j - 1];
    afterP[j] = 1.0 - (px[j - 1] * qx[j - 1] + py[j - 1] * qy[j - 1] + pz[j - 1] * qz[j - 1]);
  }
  for (int j = std::max(lo, 2); j <= hi; ++j)
    afterQ[j] = 1.0 - (qx[j - 2] * qx[j - 1] + qy[j - 2] * qy[j - 1] + qz[j - 2] * qz[j - 1]);
}

// Minimum-twist loft between chains P and Q (running the same way): triangles (P_i, P_i+1, Q_j) and
// (P_i, Q_j+1, Q_j); a dynamic program over the |P|×|Q| grid minimizing the bending between consecutive
// triangles (1 − cos of the dihedral angle) plus a small rung-length term, so flat bands get their shortest
// rungs. Only rungs whose arc-length positions along P and Q are within a corridor are considered: the two
// borders of a band run side by side, and the corridor keeps the cost near linear in the chain lengths.
// `sideOfP`/`sideOfQ` (optional) give each chain vertex a bit per side of the part it lies on; a rung joining
// two vertices of one side is never used (its triangle would fold over the side). `narrow`: the corridor of
// a chain pair without sides (for windows of a band). Empty when no loft exists.
std::vector<Triangle> loftChains(const std::vector<Vec3>& positions, const std::vector<int>& P,
                                 const std::vector<int>& Q, const std::vector<char>& sideOfP = {},
                                 const std::vector<char>& sideOfQ = {}, bool narrow = false) {
  const int n = static_cast<int>(P.size()) - 1, m = static_cast<int>(Q.size()) - 1;
  std::vector<Triangle> result;
  if (n < 0 || m < 0 || n + m == 0) return result;
  auto arcFractions = [&](const std::vector<int>& chain) {
    std::vector<double> arc(chain.size(), 0);
    for (size_t i = 1; i < chain.size(); ++i) arc[i] = arc[i - 1] + (positions[chain[i]] - positions[chain[i - 1]]).norm();
    for (double& a : arc) a = arc.back() > 0 ? a / arc.back() : 0;
    return arc;
  };
  std::vector<double> arcP = arcFractions(P), arcQ = arcFractions(Q);
  double meanRung = 0;
  {
    int samples = 0;
    for (int i = 0; i <= n; i += std::max(1, n / 8)) {
      int j = m > 0 ? static_cast<int>(std::lround(double(i) * m / std::max(1, n))) : 0;
      meanRung += (positions[P[i]] - positions[Q[j]]).norm();
      ++samples;
    }
    meanRung = std::max(meanRung / samples, 1e-12);
  }
  // Corridor per row i: the columns j with |arcP[i] − arcQ[j]| ≤ width (always at least a few cells).
  // A closed band's two loops run side by side all the way round: a narrow corridor. A band with sides
  // needs a wide one (its fans at the corners stray far from equal arc fractions), unless `narrow`: a window
  // of a band (cut across it along rungs, short sides but at the band's own ends) runs side by side like a
  // closed band; where its loft is not found in the narrow corridor, the window is cut again.
  const double width = sideOfP.empty() || narrow ? 0.08 : 0.25;
  std::vector<int> firstColumn(n + 1), lastColumn(n + 1);
  for (int i = 0; i <= n; ++i) {
    int lowJ = static_cast<int>(std::lower_bound(arcQ.begin(), arcQ.end(), arcP[i] - width) - arcQ.begin());
    int highJ = static_cast<int>(std::upper_bound(arcQ.begin(), arcQ.end(), arcP[i] + width) - arcQ.begin()) - 1;
    firstColumn[i] = std::max(0, std::min(lowJ, m) - 3);
    lastColumn[i] = std::min(m, std::max(highJ, 0) + 3);
  }
  // Keep the corridor monotone and connected so (0,0) reaches (n,m).
  firstColumn[0] = 0;
  lastColumn[n] = m;
  for (int i = 1; i <= n; ++i) firstColumn[i] = std::max(firstColumn[i], 0), firstColumn[i] = std::min(firstColumn[i], lastColumn[i - 1]);
  for (int i = n - 1; i >= 0; --i) lastColumn[i] = std::max(lastColumn[i], firstColumn[i + 1]);
  for (int i = 1; i <= n; ++i) firstColumn[i] = std::max(firstColumn[i - 1], firstColumn[i]);
  for (int i = n - 1; i >= 0; --i) lastColumn[i] = std::min(lastColumn[i + 1], lastColumn[i]);
  for (int i = 0; i <= n; ++i) lastColumn[i] = std::max(lastColumn[i], firstColumn[i]);
  // Row storage offsets (for the moves chosen, kept whole for the walk back).
  std::vector<size_t> rowStart(n + 2, 0);
  for (int i = 0; i <= n; ++i) rowStart[i + 1] = rowStart[i] + (lastColumn[i] - firstColumn[i] + 1);
  const size_t cells = rowStart[n + 1];
  const double infinity = std::numeric_limits<double>::infinity();
  auto cell = [&](int i, int j) { return rowStart[i] + (j - firstColumn[i]); };
  auto triangleFor = [&](int i, int j, int move) {
    return move == 0 ? Triangle{P[i], P[i + 1], Q[j]} : Triangle{P[i], Q[j + 1], Q[j]};
  };
  // The DP, pulled row by row: cost[move][j] of row i is the best cost reaching rung (i, j) with the last move
  // along P (0: from (i − 1, j)) or along Q (1: from (i, j − 1)). A move's cost is its step (a rung-length term,
  // and a penalty for a degenerate triangle) plus the bending against the move before it, 1 − cos of the angle
  // between their triangles' unit normals. The normals of the moves out of a row are kept for the two rows
  // that use them (three rows of P-moves, two of Q-moves), so memory stays linear in the chain lengths.
  // `from` keeps, per rung and arriving move, the move before it for the walk back.
  // The moves out of a row, per column: each triangle's unit normal (x, y, z) and its step penalty (10 for a
  // degenerate triangle, else 0), in arrays of their own so the loops making them run on vector registers.
  struct Moves {
    std::vector<double> x, y, z, penalty;
    explicit Moves(int size) : x(size, 0.0), y(size, 0.0), z(size, 0.0), penalty(size, 0.0) {}
    double dot(int j, const Moves& other, int k) const { return x[j] * other.x[k] + y[j] * other.y[k] + z[j] * other.z[k]; }
  };
  const double degenerateArea = 1e-12 * meanRung * meanRung;
  // A move's triangle from its two edges out of P_i: (P_i+1 − P_i, Q_j − P_i) along P, (Q_j+1 − P_i,
  // Q_j − P_i) along Q — the differences to P_i computed once per rung and shared by the moves using them.
  // The normal is first × second over its length (0 for a triangle of no area), as Vec3::cross and norm give it.
  std::vector<double> tx(m + 1), ty(m + 1), tz(m + 1);  // per column of the row: Q_j − P_i
  std::vector<double> rungOf(m + 1);                     // per column of the row: |Q_j − P_i| / meanRung
  std::vector<Moves> alongP(3, Moves(m + 1)), alongQ(2, Moves(m + 1));
  std::vector<double> cost[2][2];  // [row parity][move][j]; a row reads the one before only inside its corridor
  for (auto& row : cost)
    for (auto& move : row) move.assign(m + 1, infinity);
  std::vector<unsigned char> from(2 * cells, 0);
  std::vector<double> arrivedAlong(m + 1, 0.0);  // per column of the row: the move before an arrival along P
  std::vector<double> stepQ(m + 1), bendAfterP(m + 1), bendAfterQ(m + 1, 0.0);  // per column: an arrival along Q
  const bool sided = !sideOfP.empty() && !sideOfQ.empty();
  for (int i = 0; i <= n; ++i) {
    Moves& pHere = alongP[i % 3];
    const Moves& pUp = alongP[(i + 2) % 3];    // row i − 1
    const Moves& pUpUp = alongP[(i + 1) % 3];  // row i − 2
    Moves& qHere = alongQ[i % 2];
    const Moves& qUp = alongQ[(i + 1) % 2];    // row i − 1
    double* here0 = cost[i % 2][0].data();
    double* here1 = cost[i % 2][1].data();
    const double* up0 = cost[(i + 1) % 2][0].data();
    const double* up1 = cost[(i + 1) % 2][1].data();
    const Vec3& start = positions[P[i]];
    const int first = firstColumn[i], lastInRow = lastColumn[i];
    const int lastNeeded = std::min(m, lastInRow + 1);
    for (int j = first; j <= lastNeeded; ++j) {
      const Vec3& q = positions[Q[j]];
      tx[j] = q.x() - start.x();
      ty[j] = q.y() - start.y();
      tz[j] = q.z() - start.z();
    }
    for (int j = first; j <= lastNeeded; ++j) rungOf[j] = std::sqrt(tx[j] * tx[j] + ty[j] * ty[j] + tz[j] * tz[j]) / meanRung;
    if (i < n) {
      const Vec3 e = positions[P[i + 1]] - start;
      const double ex = e.x(), ey = e.y(), ez = e.z();
      setLoftMoves(pHere.x.data(), pHere.y.data(), pHere.z.data(), pHere.penalty.data(), first, lastInRow, true, ex, ey,
                   ez, tx.data(), ty.data(), tz.data(), degenerateArea);
    }
    setLoftMoves(qHere.x.data(), qHere.y.data(), qHere.z.data(), qHere.penalty.data(), first, std::min(lastInRow, m - 1),
                 false, 0, 0, 0, tx.data(), ty.data(), tz.data(), degenerateArea);
    // Row i − 1's corridor: where a move along P may come from.
    const int upFirst = i > 0 ? firstColumn[i - 1] : 1, upLast = i > 0 ? lastColumn[i - 1] : 0;
    const char sideHere = sided ? sideOfP[i] : 0;
    unsigned char* fromRow = from.data() + 2 * rowStart[i];  // per rung of the row: [2 (j − first) + move]
    // A rung may not join two vertices of one side (a side's vertices and the level vertices at its ends)
    // except the first and last rungs, which are border edges; nor does any move arrive at the first rung.
    auto blocked = [&](int j) {
      if (i == 0 && j == 0) return true;
      return sided && (sideHere & sideOfQ[j]) != 0 && !(i == n && j == m);
    };
    // Arrivals along P, from (i − 1, j), column by column independently: an unreachable rung (cost infinity)
    // stays infinite through the sums, so every column is summed alike and the loop runs on vector registers.
    // Costs are (previous + step) + (1 − cos of the bend), the sums in the same order as one at a time.
    for (int j = first; j <= lastInRow; ++j) here0[j] = infinity;
    {
      const int lo = std::max(first, std::max(upFirst, 1)), hi = std::min(lastInRow, upLast);
      arriveAlongP(lo, hi, pUp.x.data(), pUp.y.data(), pUp.z.data(), pUpUp.x.data(), pUpUp.y.data(), pUpUp.z.data(),
                   qUp.x.data(), qUp.y.data(), qUp.z.data(), pUp.penalty.data(), rungOf.data(), up0, up1, here0,
                   arrivedAlong.data());
      // Column 0 has no Q move before it; the rung (1, 0) is reached from the first rung alone.
      if (first == 0 && upFirst == 0 && i > 0) {
        const double step = 0.05 * rungOf[0] + pUp.penalty[0];
        if (i - 1 == 0) {
          here0[0] = 0.0 + step;
        } else {
          double fromP = up0[0] + step;
          fromP += 1.0 - pUpUp.dot(0, pUp, 0);
          here0[0] = fromP;
        }
        arrivedAlong[0] = 0.0;
      }
      for (int j = first; j <= lastInRow; ++j) {
        if (blocked(j)) here0[j] = infinity;
        else if (j >= lo && j <= hi) fromRow[2 * (j - first)] = arrivedAlong[j] > 0 ? 1 : 0;
      }
    }
    // Arrivals along Q, from (i, j − 1): each needs the one before it; their steps and bends first, in loops
    // of their own (vectorized).
    qArrivalTerms(first + 1, lastInRow, pUp.x.data(), pUp.y.data(), pUp.z.data(), qHere.x.data(), qHere.y.data(),
                  qHere.z.data(), qHere.penalty.data(), rungOf.data(), stepQ.data(), bendAfterP.data(), bendAfterQ.data());
    here1[first] = infinity;
    for (int j = first + 1; j <= lastInRow; ++j) {
      if (blocked(j)) {
        here1[j] = infinity;
        continue;
      }
      const double step = stepQ[j];
      if (i == 0 && j - 1 == 0) {
        here1[j] = 0.0 + step;
        fromRow[2 * (j - first) + 1] = 0;
        continue;
      }
      // After the move along P into (i, j − 1) (0), then after the one along Q (1); the first of equals kept.
      double best = infinity;
      auto consider = [&](double previous, double bend, unsigned char move) {
        if (previous == infinity) return;
        double value = previous + step;
        value += bend;
        if (value < best) {
          best = value;
          fromRow[2 * (j - first) + 1] = move;
        }
      };
      consider(here0[j - 1], bendAfterP[j], 0);
      consider(here1[j - 1], bendAfterQ[j], 1);
      here1[j] = best;
    }
  }
  const std::vector<double>* final = cost[n % 2];
  int last = final[0][m] <= final[1][m] ? 0 : 1;
  // No path: the corridor is connected, but the sides may block every path (a tongue with one level edge).
  if (final[last][m] == infinity) return result;
  int i = n, j = m;
  std::vector<Triangle> reversed;
  while (i > 0 || j > 0) {
    int previous = from[2 * cell(i, j) + last];
    if (last == 0) {
      reversed.push_back(triangleFor(i - 1, j, 0));
      --i;
    } else {
      reversed.push_back(triangleFor(i, j - 1, 1));
      --j;
    }
    last = previous;
  }
  result.assign(reversed.rbegin(), reversed.rend());
  return result;
}

// Lofts already made, by the exact positions (and side bits) of their two chains: the loft depends on nothing
// else, and a band whose two levels stay is sliced the same way again, so most of its parts' chains repeat
// from one build to the next (the check and the final build make every strip). Each loft is kept as its
// path of moves (along P or along Q) and replayed on the chains' current vertices.
class LoftCache {
 public:
  std::vector<Triangle> loft(const std::vector<Vec3>& positions, const std::vector<int>& P, const std::vector<int>& Q,
                             const std::vector<char>& sideOfP = {}, const std::vector<char>& sideOfQ = {},
                             bool narrow = false) {
    Key key;
    key.points.reserve(P.size() + Q.size());
    for (int v : P) key.points.push_back(positions[v]);
    for (int v : Q) key.points.push_back(positions[v]);
    key.split = P.size();
    key.sides.assign(sideOfP.begin(), sideOfP.end());
    key.sides.push_back(2);  // between the two lists (their bits are 0 or 1)
    key.sides.insert(key.sides.end(), sideOfQ.begin(), sideOfQ.end());
    key.sides.push_back(narrow ? 3 : 4);
    // The key's hash, a 64-bit word at a time (the coordinates' bits, the sides' bytes).
    std::uint64_t hash = 1469598103934665603ull;
    auto mix = [&](std::uint64_t word) {
      hash = (hash ^ word) * 0x9E3779B97F4A7C15ull;
      hash ^= hash >> 29;
    };
    mix(key.split);
    for (const Vec3& point : key.points)
      for (int c = 0; c < 3; ++c) {
        std::uint64_t bits;
        std::memcpy(&bits, point.data() + c, sizeof bits);
        mix(bits);
      }
    for (size_t i = 0; i < key.sides.size(); i += 8) {
      std::uint64_t word = 0;
      std::memcpy(&word, key.sides.data() + i, std::min<size_t>(8, key.sides.size() - i));
      mix(word);
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto found = entries_.find(hash);
      if (found != entries_.end())
        for (const Entry& entry : found->second)
          if (entry.key.split == key.split && entry.key.points == key.points && entry.key.sides == key.sides)
            return replay(entry.alongQ, P, Q);
    }
    // Made outside the lock: parts are lofted in parallel. Two threads may make the same loft at once; both
    // get the same triangles, and one copy is kept.
    std::vector<Triangle> triangles = loftChains(positions, P, Q, sideOfP, sideOfQ, narrow);
    Entry entry;
    entry.key = std::move(key);
    // The path: each triangle is the move along P, (P_i, P_i+1, Q_j), or along Q, (P_i, Q_j+1, Q_j).
    size_t i = 0, j = 0;
    for (const Triangle& t : triangles) {
      const bool alongP = i + 1 < P.size() && t == Triangle{P[i], P[i + 1], Q[j]};
      entry.alongQ.push_back(alongP ? 0 : 1);
      (alongP ? i : j) += 1;
    }
    // Kept only when the path gives the loft back (chains sharing a vertex could make a move ambiguous).
    if (replay(entry.alongQ, P, Q) == triangles) {
      std::lock_guard<std::mutex> lock(mutex_);
      auto& bucket = entries_[hash];
      bool known = false;
      for (const Entry& other : bucket)
        known = known || (other.key.split == entry.key.split && other.key.points == entry.key.points &&
                          other.key.sides == entry.key.sides);
      if (!known) bucket.push_back(std::move(entry));
    }
    return triangles;
  }

 private:
  struct Key {
    std::vector<Vec3> points;  // P's then Q's
    size_t split = 0;          // P's length
    std::vector<char> sides;
  };
  struct Entry {
    Key key;
    std::vector<char> alongQ;  // per triangle of the loft: 0 a move along P, 1 along Q
  };
  static std::vector<Triangle> replay(const std::vector<char>& alongQ, const std::vector<int>& P,
                                      const std::vector<int>& Q) {
    std::vector<Triangle> triangles;
    triangles.reserve(alongQ.size());
    size_t i = 0, j = 0;
    for (char move : alongQ) {
      if (i >= P.size() || j >= Q.size() || (move == 0 ? i + 1 >= P.size() : j + 1 >= Q.size())) return {};
      if (move == 0) {
        triangles.push_back({P[i], P[i + 1], Q[j]});
        ++i;
      } else {
        triangles.push_back({P[i], Q[j + 1], Q[j]});
        ++j;
      }
    }
    return triangles;
  }
  std::unordered_map<std::uint64_t, std::vector<Entry>> entries_;
  std::mutex mutex_;
};

// The vertex of a loop that lies furthest towards the back (−Y) as seen from the loop's centre.
int backMost(const std::vector<Vec3>& positions, const std::vector<int>& loop) {
  Vec3 centre = Vec3::Zero();
  for (int v : loop) centre += positions[v];
  centre /= static_cast<double>(loop.size());
  int best = 0;
  double bestScore = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < loop.size(); ++i) {
    Vec3 d = positions[loop[i]] - centre;
    double horizontal = std::hypot(d.x(), d.y());
    double score = horizontal > 0 ? -d.y() / horizontal : -1;
    if (score > bestScore) {
      bestScore = score;
      best = static_cast<int>(i);
    }
  }
  return best;
}

// For a part with one border cycle that crosses its band: the cycle split into the two chains to loft.
// P runs from the first vertex on the band's low level through the low level run and the side after it up to
// the high level run; Q runs backwards from the vertex before P's start through the other side and the high
// run. Returns false unless the vertices on each level form one run (a vertex counts as on a level within a
// thousandth of the band's width; the pole of an angle field counts as low). A part touching only one level
// in one run (a tongue ending at a side) lofts that run against the rest of its border.
// Where a border vertex of a part in `band` lies: 1 on the band's low level, 2 on its high level, 0 neither
// (a side: region border or ring). Within a thousandth of the band's width; an angle field's pole is low.
std::vector<char> levelKinds(const Refined& refined, const FieldSpec& field, int band, const std::vector<int>& cycle) {
  std::vector<char> kind(cycle.size(), 0);
  const int bandCount = static_cast<int>(field.levels.size()) - 1;
  if (band < 0 || band >= bandCount) return kind;
  const double lowLevel = field.levels[band], highLevel = field.levels[band + 1];
  const double near = 1e-3 * (highLevel - lowLevel);
  auto at = [&](double value, double level) {
    double difference = value - level;
    if (field.period > 0) difference = std::remainder(difference, field.period);
    return std::abs(difference) <= near;
  };
  for (size_t i = 0; i < cycle.size(); ++i) {
    int v = cycle[i];
    bool pole = field.period > 0 && v < static_cast<int>(field.pole.size()) && field.pole[v];
    if (pole || at(refined.value[v], lowLevel))
      kind[i] = 1;
    else if (at(refined.value[v], highLevel))
      kind[i] = 2;
  }
  return kind;
}

bool levelChains(const Refined& refined, const FieldSpec& field, int band, const std::vector<int>& cycle,
                 std::vector<int>* P, std::vector<int>* Q, std::vector<char>* sideOfP, std::vector<char>* sideOfQ) {
  const int n = static_cast<int>(cycle.size());
  if (n < 3) return false;
  std::vector<char> kind = levelKinds(refined, field, band, cycle);
  // Each level's vertices must form one cyclic run.
  auto runStart = [&](char which, int* start) {
    int starts = 0, count = 0;
    for (int i = 0; i < n; ++i) {
      count += kind[i] == which;
      if (kind[i] == which && kind[(i + n - 1) % n] != which) {
        ++starts;
        *start = i;
      }
    }
    return count > 0 && count < n && starts == 1;
  };
  int lowStart = -1, highStart = -1;
  bool lowRun = runStart(1, &lowStart), highRun = runStart(2, &highStart);
  P->clear();
  Q->clear();
  std::vector<int> indexP, indexQ;
  std::vector<char> side(n, 0);  // bit 1: the side after the low run, bit 2: the side after the high run
  if (lowRun != highRun) {
    // A tongue: one level run, the rest of the border a side. Loft the run against the side.
    int start = lowRun ? lowStart : highStart;
    char which = lowRun ? 1 : 2;
    for (int i = start; kind[i] == which; i = (i + 1) % n) indexP.push_back(i);
    for (int i = (start + n - 1) % n; kind[i] != which; i = (i + n - 1) % n) indexQ.push_back(i);
    for (int i : indexQ) side[i] = 1;
    if (!indexP.empty()) side[indexP.front()] = side[indexP.back()] = 1;
  } else {
    if (!lowRun) return false;
    for (int i = lowStart; i != highStart; i = (i + 1) % n) indexP.push_back(i);
    for (int i = (lowStart + n - 1) % n;; i = (i + n - 1) % n) {
      indexQ.push_back(i);
      if (i == highStart) break;
    }
    // The first side runs from the last low vertex to the first high one, the second from the last high
    // vertex to the first low one.
    for (int i = lowStart;; i = (i + 1) % n) {
      if (kind[i] == 1 && kind[(i + 1) % n] == 1) continue;
      if (kind[i] == 2) break;
      side[i] |= 1;
      if (kind[(i + 1) % n] == 2) side[(i + 1) % n] |= 1;
    }
    for (int i = highStart;; i = (i + 1) % n) {
      if (kind[i] == 2 && kind[(i + 1) % n] == 2) continue;
      if (kind[i] == 1) break;
      side[i] |= 2;
      if (kind[(i + 1) % n] == 1) side[(i + 1) % n] |= 2;
    }
  }
  for (int i : indexP) P->push_back(cycle[i]), sideOfP->push_back(side[i]);
  for (int i : indexQ) Q->push_back(cycle[i]), sideOfQ->push_back(side[i]);
  return !P->empty() && !Q->empty();
}

struct PartBuild {
  std::vector<Strip> strips;
  int fallbackParts = 0;
  int keptWindows = 0;    // windows of those that still missed it with no rung left to cut along
  std::vector<int> missedParts;  // with `missAbove`: the parts (by name) whose strips miss it (see buildStrips)
};

inline long long edgeKey(int u, int v) {
  return (static_cast<long long>(std::min(u, v)) << 32) | static_cast<unsigned>(std::max(u, v));
}

// Edge adjacency of a list of triangles: per triangle and edge k (from corner k to k+1) the triangle across it
// (a position in the list, or -1 on the border) and the edge's key; `components` splits the list into the
// connected pieces left when the edges in `cut` are removed.
struct TriangleAdjacency {
  std::vector<std::array<int, 3>> across;
  std::vector<std::array<long long, 3>> key;
  bool manifold = true;  // no edge with more than two sides
  TriangleAdjacency() = default;
  // Across each side: the other triangle on its edge (−1 on the border). The sides sorted by edge (then by
  // position, 3 × triangle + corner): an edge's first and last triangle name each other; on an edge with more
  // than two, the first names the last and the others the first.
  explicit TriangleAdjacency(const std::vector<Triangle>& triangles) : across(triangles.size()), key(triangles.size()) {
    std::vector<std::pair<long long, int>> sides;
    sides.reserve(3 * triangles.size());
    for (size_t i = 0; i < triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        key[i][k] = edgeKey(triangles[i][k], triangles[i][(k + 1) % 3]);
        sides.push_back({key[i][k], static_cast<int>(3 * i + k)});
      }
    std::sort(sides.begin(), sides.end());
    for (size_t first = 0; first < sides.size();) {
      size_t last = first;
      while (last + 1 < sides.size() && sides[last + 1].first == sides[first].first) ++last;
      const int firstTriangle = sides[first].second / 3;
      const int lastTriangle = last > first ? sides[last].second / 3 : -1;
      if (last > first + 1) manifold = false;
      for (size_t j = first; j <= last; ++j) {
        const int triangle = sides[j].second / 3;
        across[triangle][sides[j].second % 3] = triangle == firstTriangle ? lastTriangle : firstTriangle;
      }
      first = last + 1;
    }
  }
  // The adjacency of a subset of a manifold adjacency's triangles, `subset[i]` the triangle of the whole that is
  // the subset's i-th, `positionIn[t]` the subset position of the whole's triangle t (−1: not in the subset):
  // the same as made from the subset's own triangles, as on a manifold list an edge's other side is across it.
  TriangleAdjacency(const TriangleAdjacency& whole, const std::vector<int>& subset, const std::vector<int>& positionIn)
      : across(subset.size()), key(subset.size()) {
    for (size_t i = 0; i < subset.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        const int other = whole.across[subset[i]][k];
        across[i][k] = other < 0 ? -1 : positionIn[other];
        key[i][k] = whole.key[subset[i]][k];
      }
  }
  // (number of pieces, piece of each triangle).
  std::pair<int, std::vector<int>> components(const std::vector<long long>& cut) const {
    std::vector<int> component(across.size(), -1);
    int count = 0;
    std::vector<int> stack;
    for (size_t seed = 0; seed < across.size(); ++seed) {
      if (component[seed] >= 0) continue;
      component[seed] = count;
      stack.assign(1, static_cast<int>(seed));
      while (!stack.empty()) {
        int i = stack.back();
        stack.pop_back();
        for (int k = 0; k < 3; ++k) {
          const int other = across[i][k];
          if (other < 0 || component[other] >= 0) continue;
          if (std::find(cut.begin(), cut.end(), key[i][k]) != cut.end()) continue;
          component[other] = count;
          stack.push_back(other);
        }
      }
      ++count;
    }
    return {count, component};
  }
};

// The segments of a window cut along all its rungs, as a tree whose edges are the rungs from `firstRung` on
// (a closed band's first rung is cut anyway), rooted at the segment of the window's first triangle: per
// triangle its segment, per rung the segment below it, per segment the area of its subtree (`area` per
// triangle) and its depth-first interval. Not `valid` when those rungs do not form a tree over the segments
// (a rung with one segment on both sides, two rungs between the same two, or segments left unconnected).
struct RungTree {
  bool valid = false;
  std::vector<int> segmentOf, childOf;
  std::vector<double> subtreeArea;
  std::vector<int> enter, leave;
  bool inSubtree(int root, int segment) const { return enter[root] <= enter[segment] && leave[segment] <= leave[root]; }
};
// `isRung` (may be null: looked up in `rungs`): per triangle and side, whether it is one of `rungs`.
RungTree rungTree(const TriangleAdjacency& adjacency, const std::vector<long long>& rungs,
                  const std::vector<std::pair<long long, std::array<int, 2>>>& rungSides, size_t firstRung,
                  const std::vector<double>& area, const std::vector<std::array<char, 3>>* isRung = nullptr) {
  RungTree tree;
  const int count = static_cast<int>(adjacency.across.size());
  if (count == 0) return tree;
  // Segments: flood fill that never crosses a rung (`rungs` is sorted).
  tree.segmentOf.assign(count, -1);
  int segments = 0;
  std::vector<int> stack;
  for (int seed = 0; seed < count; ++seed) {
    if (tree.segmentOf[seed] >= 0) continue;
    tree.segmentOf[seed] = segments;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const int other = adjacency.across[i][k];
        if (other < 0 || tree.segmentOf[other] >= 0) continue;
        if (isRung ? (*isRung)[i][k] : std::binary_search(rungs.begin(), rungs.end(), adjacency.key[i][k])) continue;
        tree.segmentOf[other] = segments;
        stack.push_back(other);
      }
    }
    ++segments;
  }
  if (rungs.size() - firstRung != static_cast<size_t>(segments - 1)) return tree;
  std::vector<std::vector<std::pair<int, int>>> next(segments);  // (segment, rung)
  for (size_t r = firstRung; r < rungs.size(); ++r) {
    const int a = tree.segmentOf[rungSides[r].second[0]], b = tree.segmentOf[rungSides[r].second[1]];
    if (a == b) return tree;
    next[a].push_back({b, static_cast<int>(r)});
    next[b].push_back({a, static_cast<int>(r)});
  }
  // Depth first from the first triangle's segment (0): with segments − 1 edges, reaching every segment once
  // means a tree.
  tree.childOf.assign(rungs.size(), -1);
  tree.subtreeArea.assign(segments, 0);
  for (int i = 0; i < count; ++i) tree.subtreeArea[tree.segmentOf[i]] += area[i];
  tree.enter.assign(segments, -1);
  tree.leave.assign(segments, -1);
  std::vector<int> parentOf(segments, -1), parentRung(segments, -1), order;
  std::vector<std::pair<int, size_t>> path{{0, 0}};
  int clock = 0;
  tree.enter[0] = clock++;
  while (!path.empty()) {
    auto& [segment, nextEdge] = path.back();
    if (nextEdge < next[segment].size()) {
      const auto [other, rung] = next[segment][nextEdge++];
      if (rung == parentRung[segment]) continue;  // the rung it was entered by
      if (tree.enter[other] >= 0) return tree;    // met again: not a tree
      parentOf[other] = segment;
      parentRung[other] = rung;
      tree.childOf[rung] = other;
      tree.enter[other] = clock++;
      path.push_back({other, 0});
    } else {
      tree.leave[segment] = clock++;
      order.push_back(segment);
      path.pop_back();
    }
  }
  if (static_cast<int>(order.size()) != segments) return tree;
  for (int segment : order)
    if (parentOf[segment] >= 0) tree.subtreeArea[parentOf[segment]] += tree.subtreeArea[segment];
  tree.valid = true;
  return tree;
}

// Whether a part's loft lies within `limit` of its own triangles, both ways (`own` samples: vertices,
// centroids and edge quarter points; `loft` samples: centroids and edge eighth points; each vertex and each
// edge sampled once, not once per triangle using it): returns the largest distance sampled when that is above
// `limit` (stopping at the first such sample), else a value at most `limit` (each sample's search stops at the
// first triangle within `limit`, which answers the question without finding the nearest). A vertex or edge
// the two share (the loft's chains run along the part's border) lies on both, so its samples are within
// `limit` of the other side and are not searched: the answer is the same. Both sets index `positions`; they are
// copied into a compact local frame first (`localOf`: per position, −1 on entry and on return). The part's
// tree is made only when the loft's samples are reached (most parts that fail, fail before).
double partLoftDistance(const std::vector<Vec3>& positions, const std::vector<Triangle>& own,
                        const std::vector<Triangle>& loft, double limit, std::vector<int>& localOf) {
  std::vector<int> touched;
  std::vector<Vec3> compact;
  auto localise = [&](const std::vector<Triangle>& triangles) {
    std::vector<Triangle> out;
    out.reserve(triangles.size());
    for (const Triangle& t : triangles) {
      Triangle mapped;
      for (int k = 0; k < 3; ++k) {
        int& slot = localOf[t[k]];
        if (slot < 0) {
          slot = static_cast<int>(compact.size());
          compact.push_back(positions[t[k]]);
          touched.push_back(t[k]);
        }
        mapped[k] = slot;
      }
      out.push_back(mapped);
    }
    return out;
  };
  const std::vector<Triangle> ownLocal = localise(own), loftLocal = localise(loft);
  for (int v : touched) localOf[v] = -1;
  const TriangleTree loftTree(compact, loftLocal);
  // Sets of edges by edgeKey, open-addressed (−1: empty), sized for a list's sides.
  struct EdgeSet {
    std::vector<long long> slots;
    explicit EdgeSet(size_t sides) {
      size_t capacity = 16;
      while (capacity < 2 * sides) capacity *= 2;
      slots.assign(capacity, -1);
    }
    size_t slotOf(long long key) const {
      const size_t mask = slots.size() - 1;
      size_t slot = static_cast<size_t>((static_cast<unsigned long long>(key) * 0x9E3779B97F4A7C15ull) >> 20) & mask;
      while (slots[slot] >= 0 && slots[slot] != key) slot = (slot + 1) & mask;
      return slot;
    }
    bool insert(long long key) {  // whether it was not there yet
      const size_t slot = slotOf(key);
      if (slots[slot] == key) return false;
      slots[slot] = key;
      return true;
    }
    bool contains(long long key) const { return slots[slotOf(key)] == key; }
  };
  // The loft's edges and vertices, for the part's samples that lie on them.
  EdgeSet loftEdges(3 * loftLocal.size());
  std::vector<char> onLoft(compact.size(), 0);
  for (const Triangle& t : loftLocal)
    for (int k = 0; k < 3; ++k) {
      loftEdges.insert(edgeKey(t[k], t[(k + 1) % 3]));
      onLoft[t[k]] = 1;
    }
  double worst = 0;
  int hint = -1;
  // Samples `triangles` against the other side's tree: each centroid, each vertex once where `vertices` (not
  // those on the loft), and the points `steps` along each edge once (in `done`) that is not one of `shared`'s.
  // Returns whether a sample passed the limit.
  auto sampleAgainst = [&](const std::vector<Triangle>& triangles, const TriangleTree& other, bool vertices,
                           EdgeSet& done, const EdgeSet& shared, std::initializer_list<double> steps) {
    std::vector<char> vertexDone(vertices ? compact.size() : 0, 0);
    for (const Triangle& t : triangles) {
      const Vec3 &a = compact[t[0]], &b = compact[t[1]], &c = compact[t[2]];
      worst = std::max(worst, other.distance((a + b + c) / 3, &hint, hint, limit));
      for (int k = 0; k < 3; ++k) {
        if (vertices && !vertexDone[t[k]]) {
          vertexDone[t[k]] = 1;
          if (!onLoft[t[k]]) worst = std::max(worst, other.distance(compact[t[k]], &hint, hint, limit));
        }
        const long long key = edgeKey(t[k], t[(k + 1) % 3]);
        if (!done.insert(key) || shared.contains(key)) continue;
        const Vec3& from = compact[t[k]];
        const Vec3& to = compact[t[(k + 1) % 3]];
        for (double f : steps) worst = std::max(worst, other.distance(from + f * (to - from), &hint, hint, limit));
      }
      if (worst > limit) return true;
    }
    return false;
  };
  // The part's vertices (those not on the loft), centroids and edge quarter points (of edges not the loft's);
  // then, when all pass, the loft's centroids and edge eighth points (of edges not the part's).
  EdgeSet ownEdges(3 * ownLocal.size());
  if (sampleAgainst(ownLocal, loftTree, true, ownEdges, loftEdges, {0.25, 0.5, 0.75})) return worst;
  const TriangleTree ownTree(compact, ownLocal);
  hint = -1;
  EdgeSet loftDone(3 * loftLocal.size());
  sampleAgainst(loftLocal, ownTree, false, loftDone, ownEdges, {0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875});
  return worst;
}

// Whether some vertex of a part's triangles, bounded by chains P and Q, lies farther than `limit` from every
// loft between P and Q: then no loft of the part passes partLoftDistance(own, loft, limit), which samples every
// vertex of the part not on the loft (every inner one), and the loft need not be made. A loft's triangles have their corners on P and Q, so it
// lies in their convex hull; a vertex is at least d from that hull when a plane through it, across its normal,
// has every chain vertex at least d on one side (the bulge of a curved band beyond the chord between its
// levels). `inner(visit)` calls visit(x, n) for each inner vertex (not on a chain) with its unit normal (from
// the area-weighted normals of its triangles); a margin far above rounding. Each vertex's scan of the chains
// starts where the last one's ended (neighbouring vertices meet chain vertices on both sides of their plane
// near the same place): the answer does not depend on the order.
template <typename Inner>
bool beyondChains(const std::vector<Vec3>& positions, const std::vector<int>& P, const std::vector<int>& Q,
                  double limit, Inner&& inner) {
  std::vector<Vec3> chain;
  chain.reserve(P.size() + Q.size());
  for (int p : P) chain.push_back(positions[p]);
  for (int q : Q) chain.push_back(positions[q]);
  const size_t m = chain.size();
  const double margin = limit * (1 + 1e-6);
  size_t start = 0;
  bool beyond = false;
  inner([&](const Vec3& x, const Vec3& n) {
    if (beyond || m == 0) return;
    double below = std::numeric_limits<double>::infinity(), above = below;
    for (size_t j = 0, i = start; j < m; ++j, i = i + 1 == m ? 0 : i + 1) {
      const double height = n.dot(x - chain[i]);
      below = std::min(below, height);
      above = std::min(above, -height);
      if (below <= margin && above <= margin) {
        start = i;
        return;
      }
    }
    if (below > margin || above > margin) beyond = true;
  });
  return beyond;
}

// beyondChains for the triangles `own`, each inner vertex's normal from them.
bool beyondEveryLoft(const std::vector<Vec3>& positions, const std::vector<Triangle>& own, const std::vector<int>& P,
                     const std::vector<int>& Q, double limit) {
  // The inner vertices (of `own`, not on a chain) in order, each with its area-weighted normal.
  std::vector<int> vertices;
  vertices.reserve(3 * own.size());
  for (const Triangle& t : own) vertices.insert(vertices.end(), t.begin(), t.end());
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  std::vector<char> onChain(vertices.size(), 0);
  for (const std::vector<int>* chain : {&P, &Q})
    for (int v : *chain) {
      auto it = std::lower_bound(vertices.begin(), vertices.end(), v);
      if (it != vertices.end() && *it == v) onChain[it - vertices.begin()] = 1;
    }
  std::vector<Vec3> sums(vertices.size(), Vec3::Zero());
  for (const Triangle& t : own) {
    const Vec3 n = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
    for (int v : t) sums[std::lower_bound(vertices.begin(), vertices.end(), v) - vertices.begin()] += n;
  }
  return beyondChains(positions, P, Q, limit, [&](auto&& visit) {
    for (size_t i = 0; i < vertices.size(); ++i) {
      const double length = sums[i].norm();
      if (onChain[i] || !(length > 0)) continue;
      visit(positions[vertices[i]], Vec3(sums[i] / length));
    }
  });
}

// The edges of a triangle list, numbered as edgeTopology() numbers them (in the order the triangles' sides
// first name them), with the triangles using each — without an edge topology's list per vertex and per edge.
// Method: the sides grouped by their lower vertex (a counting sort), the sides of one edge found within the
// group by their upper vertex.
struct FlatEdges {
  std::vector<std::array<int, 2>> edges;  // vertex pairs, first < second
  std::vector<int> users;                 // per edge: how many triangles use it
  std::vector<std::array<int, 2>> first;  // per edge: its first two triangles (−1 where fewer)
  // Per lower vertex, its sides as (upper vertex, edge), in side order: edgeIndex's lookup.
  std::vector<int> groupStart;
  std::vector<std::pair<int, int>> byLower;
  std::vector<int> edgeOfSide;  // per side (3 × triangle + k): its edge

  FlatEdges(const std::vector<Triangle>& triangles, int vertexCount) {
    const int sideCount = 3 * static_cast<int>(triangles.size());
    std::vector<int> lower(sideCount);
    std::vector<std::pair<int, int>> sides(sideCount);  // (upper vertex, side), grouped by lower vertex
    for (size_t t = 0; t < triangles.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const int u = triangles[t][k], v = triangles[t][(k + 1) % 3], side = 3 * static_cast<int>(t) + k;
        lower[side] = std::min(u, v);
        sides[side] = {std::max(u, v), side};
      }
    groupStart = groupByKey(lower, vertexCount, sides);
    // Per side, the first side of its edge: a group holds its sides in ascending order, so the first of the
    // group with the same upper vertex (groups are a vertex's few edges). Then the edges numbered by their
    // first sides, ascending.
    std::vector<int> firstSide(sideCount);
    for (int v = 0; v < vertexCount; ++v)
      for (int j = groupStart[v]; j < groupStart[v + 1]; ++j) {
        int i = groupStart[v];
        while (sides[i].first != sides[j].first) ++i;
        firstSide[sides[j].second] = sides[i].second;
      }
    int edgeCount = 0;
    for (int side = 0; side < sideCount; ++side) edgeCount += firstSide[side] == side;
    edges.reserve(edgeCount);
    users.reserve(edgeCount);
    first.reserve(edgeCount);
    edgeOfSide.assign(sideCount, -1);
    for (size_t t = 0; t < triangles.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const int side = 3 * static_cast<int>(t) + k;
        if (firstSide[side] == side) {
          const int u = triangles[t][k], v = triangles[t][(k + 1) % 3];
          edgeOfSide[side] = static_cast<int>(edges.size());
          edges.push_back({std::min(u, v), std::max(u, v)});
          users.push_back(0);
          first.push_back({-1, -1});
        } else {
          edgeOfSide[side] = edgeOfSide[firstSide[side]];
        }
        const int e = edgeOfSide[side];
        if (users[e] < 2) first[e][users[e]] = static_cast<int>(t);
        ++users[e];
      }
    byLower.resize(sideCount);
    for (int j = 0; j < sideCount; ++j) byLower[j] = {sides[j].first, edgeOfSide[sides[j].second]};
  }
  // The edge joining a and b, or −1.
  int edgeIndex(int a, int b) const {
    const int lower = std::min(a, b), upper = std::max(a, b);
    if (lower < 0 || lower + 1 >= static_cast<int>(groupStart.size())) return -1;
    for (int j = groupStart[lower]; j < groupStart[lower + 1]; ++j)
      if (byLower[j].first == upper) return byLower[j].second;
    return -1;
  }
};

// The mesh of the bands built, per triangle its band, region and refined triangle, its border vertices,
// each vertex's corners (for angle defects on demand), and its parts (triangle lists, ascending, in the order
// of their lowest triangle's root).
struct StripSetup {
  Mesh mesh;
  std::vector<int> bandOf, regionOf, originalOf;
  std::vector<char> onBorder;
  std::vector<int> cornerStart, cornerList;
  std::vector<std::vector<int>> lists;
};

// The surface sliced along the levels last asked for, and what a build of every band of that slicing leaves
// for the next build of the same (see buildStrips). The surface and the field's values stay for one
// refinement, so the same levels give the same slices: the check reads the slicing of the levels the
// refinement settled on, and the final build makes every strip of them.
struct StripCache {
  std::vector<double> levels;
  std::shared_ptr<const Refined> refined;
  std::shared_ptr<const StripSetup> setup;  // null: none made yet for these slices
  std::vector<PartBuild> parts;             // per part, as built with no part kept (empty: none yet)
};

// Turns every part (connected triangles of one band and region) into a strip.
// `keepPart` (may be null) flags the parts that keep their own triangles, by their lowest refined triangle.
// `onlyBands` (may be null: all) limits the work to the parts of the bands flagged (a refinement round measures
// only those). The parts are built on up to `threads` threads; the strips come out in the same order, and the
// same, whatever that number.
PartBuild buildStrips(const std::shared_ptr<const Refined>& sliced, const FieldSpec& field,
                      const std::vector<char>& flatRegion, double maxEdgeLength, LoftCache& lofts,
                      const std::vector<char>* keepPart = nullptr, const std::vector<char>* onlyBands = nullptr,
                      double windowLimit = 0, int threads = 1, StripCache* cache = nullptr, double missAbove = 0) {
  const Refined& refined = *sliced;
  // A build of every band of the cache's slices: it takes from the cache, and leaves there, what such builds share.
  const bool cached = cache && !onlyBands && cache->refined == sliced;
  // The mesh of the bands built, its borders and corners, and its parts: the same for every build of the
  // same slices with every band (the check and the final build), so made once for them.
  std::shared_ptr<const StripSetup> setup;
  if (cached && cache->setup) {
    setup = cache->setup;
  } else {
    auto made = std::make_shared<StripSetup>();
    StripSetup& S = *made;
    Mesh& mesh = S.mesh;
    mesh.positions = refined.positions;
    std::vector<int>& bandOf = S.bandOf;  // per triangle of `mesh`
    std::vector<int>& regionOf = S.regionOf;
    std::vector<int>& originalOf = S.originalOf;
    for (size_t t = 0; t < refined.triangles.size(); ++t) {
      if (onlyBands && !(*onlyBands)[refined.band[t]]) continue;
      originalOf.push_back(static_cast<int>(t));
      mesh.triangles.push_back(refined.triangles[t]);
      bandOf.push_back(refined.band[t]);
      regionOf.push_back(refined.region[t]);
    }
    const int triangleCount = mesh.triangleCount();
    // The edges (FlatEdges). An edge used by exactly two triangles joins them; a vertex on an edge used once (or
    // thrice) is on the border, where a vertex has no angle defect (as angleDefects() gives it).
    const int sideCount = 3 * triangleCount;
    const FlatEdges edges(mesh.triangles, mesh.vertexCount());
    std::vector<char>& onBorder = S.onBorder;
    onBorder.assign(mesh.vertexCount(), 0);
    std::vector<std::array<int, 2>> innerEdges;  // the two triangles of each edge with two, in the edges' order
    for (size_t e = 0; e < edges.edges.size(); ++e) {
      if (edges.users[e] == 2) innerEdges.push_back(edges.first[e]);
      else onBorder[edges.edges[e][0]] = onBorder[edges.edges[e][1]] = 1;
    }
    // Angle defects on demand, as angleDefects(mesh, onBorder) gives them (the same sums in the same order:
    // each vertex's corners in triangle order): most parts need only their first inner vertex's, which is not
    // flat, where the whole array cost three arc tangents per triangle of every band built.
    std::vector<int>& cornerStart = S.cornerStart;
    std::vector<int>& cornerList = S.cornerList;
    cornerStart.assign(mesh.vertexCount() + 1, 0);
    cornerList.assign(sideCount, 0);
    for (int position = 0; position < sideCount; ++position) ++cornerStart[mesh.triangles[position / 3][position % 3] + 1];
    for (int v = 0; v < mesh.vertexCount(); ++v) cornerStart[v + 1] += cornerStart[v];
    {
      std::vector<int> fill(cornerStart.begin(), cornerStart.end() - 1);
      for (int position = 0; position < sideCount; ++position)
        cornerList[fill[mesh.triangles[position / 3][position % 3]]++] = position;
    }
    DisjointSets parts(triangleCount);
    for (const auto& [a, b] : innerEdges) {
      if (regionOf[a] != regionOf[b]) continue;
      if (bandOf[a] != bandOf[b] && !flatRegion[regionOf[a]]) continue;
      parts.unite(a, b);
    }
    // The parts in the order of their roots, each its triangles ascending.
    std::vector<int> listOfRoot(triangleCount, -1), rootOf(triangleCount);  // −2: a root, numbered next
    for (int t = 0; t < triangleCount; ++t) listOfRoot[rootOf[t] = parts.find(t)] = -2;
    int lists = 0;
    for (int r = 0; r < triangleCount; ++r)
      if (listOfRoot[r] == -2) listOfRoot[r] = lists++;
    std::vector<int> sizes(lists, 0);
    for (int t = 0; t < triangleCount; ++t) ++sizes[listOfRoot[rootOf[t]]];
    S.lists.resize(lists);
    for (int l = 0; l < lists; ++l) S.lists[l].reserve(sizes[l]);
    for (int t = 0; t < triangleCount; ++t) S.lists[listOfRoot[rootOf[t]]].push_back(t);
    setup = made;
    if (cached) {
      cache->setup = setup;
      cache->parts.clear();
    }
  }
  const Mesh& mesh = setup->mesh;
  const std::vector<int>& bandOf = setup->bandOf;
  const std::vector<int>& regionOf = setup->regionOf;
  const std::vector<int>& originalOf = setup->originalOf;
  const std::vector<char>& onBorder = setup->onBorder;
  const std::vector<int>& cornerStart = setup->cornerStart;
  const std::vector<int>& cornerList = setup->cornerList;
  auto defectOf = [&](int vertex) {
    if (onBorder[vertex]) return 0.0;
    double defect = 2 * kPi;  // the same value as angleDefects()'s 2 * M_PI
    for (int c = cornerStart[vertex]; c < cornerStart[vertex + 1]; ++c) {
      const Triangle& t = mesh.triangles[cornerList[c] / 3];
      const int k = cornerList[c] % 3;
      Vec3 u = mesh.positions[t[(k + 1) % 3]] - mesh.positions[t[k]];
      Vec3 v = mesh.positions[t[(k + 2) % 3]] - mesh.positions[t[k]];
      defect -= std::atan2(u.cross(v).norm(), u.dot(v));
    }
    return defect;
  };
  // A loft (or fan) is usable when it is not empty and no paper triangle edge in it is too long for the sheet.
  auto usableLoft = [&](const std::vector<Triangle>& loft) {
    for (const Triangle& t : loft)
      for (int k = 0; k < 3; ++k)
        if ((refined.positions[t[k]] - refined.positions[t[(k + 1) % 3]]).norm() > maxEdgeLength) return false;
    return !loft.empty();
  };
  // What every window of one part shares, made once for the part (the windows are sets of its triangles cut
  // apart along its rungs): the part's adjacency, its rungs, its triangles' areas and its vertices' normals.
  // Only for a part with no edge of more than two sides (`adjacency.manifold`), where a window's adjacency is the
  // part's restricted to the window.
  struct WindowFrame {
    TriangleAdjacency adjacency;   // of the part
    std::vector<std::pair<long long, std::array<int, 2>>> rungSides;  // its rungs (in its positions), by key
    std::vector<std::array<char, 3>> isRung;  // per triangle and side: a rung
    std::vector<double> area;                 // per triangle: twice its area
    std::vector<int> vertexOf;                // per refined vertex: its number in the part (−1: none)
    std::vector<Vec3> normalSum;              // per part vertex: its triangles' area-weighted normals, summed
    std::vector<int> triangleCount;           // per part vertex: its triangles in the part
    std::vector<int> positionIn;              // scratch: per triangle, its position in a window (−1)
    std::vector<int> seen;                    // scratch: per part vertex, a window's count of it (0)
    // No triangle with a repeated corner, and each edge's two sides run opposite ways: a window's boundary is
    // then its sides with no triangle across (patchBoundary's).
    bool oriented = true;
  };
  auto makeFrame = [&](const std::vector<Triangle>& own, int band, WindowFrame& frame) {
    frame.adjacency = TriangleAdjacency(own);
    if (!frame.adjacency.manifold) return;
    const int count = static_cast<int>(own.size());
    std::vector<int> vertices;
    for (const Triangle& t : own)
      for (int v : t) vertices.push_back(v);
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    const std::vector<char> kindList = levelKinds(refined, field, band, vertices);
    frame.vertexOf.assign(refined.positions.size(), -1);
    for (size_t i = 0; i < vertices.size(); ++i) frame.vertexOf[vertices[i]] = static_cast<int>(i);
    auto kindOf = [&](int v) { return kindList[frame.vertexOf[v]]; };
    frame.isRung.assign(count, {0, 0, 0});
    for (int i = 0; i < count; ++i)
      for (int k = 0; k < 3; ++k) {
        const int other = frame.adjacency.across[i][k];
        if (other < 0 || kindOf(own[i][k]) * kindOf(own[i][(k + 1) % 3]) != 2) continue;
        frame.isRung[i][k] = 1;
        if (other > i) frame.rungSides.push_back({frame.adjacency.key[i][k], {i, other}});
      }
    std::sort(frame.rungSides.begin(), frame.rungSides.end());
    frame.area.resize(count);
    frame.normalSum.assign(vertices.size(), Vec3::Zero());
    frame.triangleCount.assign(vertices.size(), 0);
    for (int i = 0; i < count; ++i) {
      const Triangle& t = own[i];
      const Vec3 normal = (refined.positions[t[1]] - refined.positions[t[0]]).cross(refined.positions[t[2]] - refined.positions[t[0]]);
      frame.area[i] = normal.norm();
      for (int v : t) {
        frame.normalSum[frame.vertexOf[v]] += normal;
        ++frame.triangleCount[frame.vertexOf[v]];
      }
    }
    frame.positionIn.assign(count, -1);
    frame.seen.assign(vertices.size(), 0);
    for (int i = 0; i < count && frame.oriented; ++i) {
      const Triangle& t = own[i];
      if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) frame.oriented = false;
      for (int k = 0; k < 3; ++k) {
        const int other = frame.adjacency.across[i][k];
        if (other < 0) continue;
        bool opposite = false;
        for (int l = 0; l < 3; ++l)
          opposite = opposite || (own[other][l] == t[(k + 1) % 3] && own[other][(l + 1) % 3] == t[k]);
        if (!opposite) frame.oriented = false;
      }
    }
  };
  // Lofts a part (triangles of `mesh`, ascending) in windows between natural rungs (see the caller).
  // `whole`: the part itself, whose loft is known to miss (it is not tried again); it makes the part's frame,
  // which its windows are given with their positions in the part (`frame` null, or not manifold: each window's
  // own adjacency, rungs and normals, the same as the frame's restricted to it).
  std::function<void(const std::vector<int>&, const Strip&, bool, PartBuild&, WindowFrame*, const std::vector<int>&)>
      windowPart = [&](const std::vector<int>& list, const Strip& of, bool whole, PartBuild& build,
                       WindowFrame* frame, const std::vector<int>& inPart) {
    Strip piece;
    piece.region = of.region;
    piece.band = of.band;
    piece.firstTriangle = originalOf[list[0]];
    std::vector<Triangle> own;
    own.reserve(list.size());
    for (int t : list) own.push_back(mesh.triangles[t]);
    WindowFrame made;
    if (whole) {
      makeFrame(own, piece.band, made);
      frame = &made;
    }
    const bool framed = frame && frame->adjacency.manifold;
    // The window's positions in the part (with a frame).
    std::vector<int> positions;
    if (framed) {
      positions.resize(list.size());
      if (whole) std::iota(positions.begin(), positions.end(), 0);
      else positions = inPart;
    }
    // Natural rungs (the cuts below) are inner edges of the window from a vertex on its low level to one on its
    // high level; each with the two triangles beside it, in the order of their edge keys. With a frame, the
    // window's adjacency, rungs and areas are the part's restricted to it.
    TriangleAdjacency adjacency;
    std::vector<std::pair<long long, std::array<int, 2>>> rungSides;
    std::vector<double> area(list.size());
    std::vector<std::array<char, 3>> isRung;
    if (framed) {
      for (size_t i = 0; i < positions.size(); ++i) frame->positionIn[positions[i]] = static_cast<int>(i);
      adjacency = TriangleAdjacency(frame->adjacency, positions, frame->positionIn);
      for (const auto& [key, sides] : frame->rungSides) {
        const int a = frame->positionIn[sides[0]], b = frame->positionIn[sides[1]];
        if (a >= 0 && b >= 0) rungSides.push_back({key, {a, b}});
      }
      isRung.resize(list.size());
      for (size_t i = 0; i < positions.size(); ++i) {
        area[i] = frame->area[positions[i]];
        isRung[i] = frame->isRung[positions[i]];
      }
      for (int p : positions) frame->positionIn[p] = -1;
    }
    std::vector<std::vector<int>> cycles;
    if (framed && frame->oriented) {
      std::vector<std::array<int, 2>> sides;
      for (size_t i = 0; i < own.size(); ++i)
        for (int k = 0; k < 3; ++k)
          if (adjacency.across[i][k] < 0) sides.push_back({own[i][k], own[i][(k + 1) % 3]});
      cycles = loopsOfBoundarySides(sides);
    } else {
      cycles = patchBoundary(own, mesh.vertexCount());
    }
    if (cycles.size() == 1 && !whole) {
      std::vector<int> P, Q;
      std::vector<char> sideOfP, sideOfQ;
      // Whether no loft can pass (beyondChains), each inner vertex's normal from the frame where all its
      // triangles of the part are in the window (the same sum in the same order), else from the window's.
      auto beyond = [&]() {
        if (!framed) return beyondEveryLoft(refined.positions, own, P, Q, windowLimit);
        for (const std::vector<int>* chain : {&P, &Q})
          for (int v : *chain) frame->seen[frame->vertexOf[v]] = -1;  // on a chain: not inner
        for (const Triangle& t : own)
          for (int v : t)
            if (frame->seen[frame->vertexOf[v]] >= 0) ++frame->seen[frame->vertexOf[v]];
        const bool answer = beyondChains(refined.positions, P, Q, windowLimit, [&](auto&& visit) {
          for (const Triangle& t : own)
            for (int v : t) {
              int& seen = frame->seen[frame->vertexOf[v]];
              if (seen <= 0) continue;  // on a chain, or visited
              const int local = frame->vertexOf[v];
              Vec3 sum = frame->normalSum[local];
              if (seen != frame->triangleCount[local]) {
                sum = Vec3::Zero();
                for (const Triangle& u : own)
                  for (int w : u)
                    if (w == v)
                      sum += (refined.positions[u[1]] - refined.positions[u[0]]).cross(refined.positions[u[2]] - refined.positions[u[0]]);
              }
              seen = 0;
              const double length = sum.norm();
              if (length > 0) visit(refined.positions[v], Vec3(sum / length));
            }
        });
        for (const Triangle& t : own)
          for (int v : t) frame->seen[frame->vertexOf[v]] = 0;
        for (const std::vector<int>* chain : {&P, &Q})
          for (int v : *chain) frame->seen[frame->vertexOf[v]] = 0;
        return answer;
      };
      if (levelChains(refined, field, piece.band, cycles[0], &P, &Q, &sideOfP, &sideOfQ) && !beyond()) {
        std::vector<Triangle> loft = lofts.loft(refined.positions, P, Q, sideOfP, sideOfQ, true);
        // Per thread, the local index of each refined vertex (−1 between calls).
        thread_local std::vector<int> localOf;
        if (localOf.size() < refined.positions.size()) localOf.resize(refined.positions.size(), -1);
        if (usableLoft(loft) && partLoftDistance(refined.positions, own, loft, windowLimit, localOf) <= windowLimit) {
          piece.triangles = std::move(loft);
          build.strips.push_back(std::move(piece));
          return;
        }
      }
    }
    if (!framed) {
      adjacency = TriangleAdjacency(own);
      std::vector<int> vertices;
      for (const Triangle& t : own)
        for (int v : t) vertices.push_back(v);
      std::sort(vertices.begin(), vertices.end());
      vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
      std::vector<char> kindList = levelKinds(refined, field, piece.band, vertices);
      auto kindOf = [&](int v) { return kindList[std::lower_bound(vertices.begin(), vertices.end(), v) - vertices.begin()]; };
      for (size_t i = 0; i < own.size(); ++i)
        for (int k = 0; k < 3; ++k)
          if (adjacency.across[i][k] > static_cast<int>(i) && kindOf(own[i][k]) * kindOf(own[i][(k + 1) % 3]) == 2)
            rungSides.push_back({adjacency.key[i][k], {static_cast<int>(i), adjacency.across[i][k]}});
      std::sort(rungSides.begin(), rungSides.end());
      for (size_t i = 0; i < list.size(); ++i) {
        const Triangle& t = own[i];
        area[i] = (refined.positions[t[1]] - refined.positions[t[0]]).cross(refined.positions[t[2]] - refined.positions[t[0]]).norm();
      }
    }
    std::vector<long long> rungs;
    rungs.reserve(rungSides.size());
    for (const auto& rung : rungSides) rungs.push_back(rung.first);
    double total = 0;
    for (size_t i = 0; i < list.size(); ++i) total += area[i];
    auto components = [&](const std::vector<long long>& cut) { return adjacency.components(cut); };
    // The cut that halves the window's area best: one rung for an open window, two for a closed band.
    const bool closed = cycles.size() == 2;
    std::vector<long long> best;
    double bestBalance = -1;
    const size_t stride = std::max<size_t>(1, rungs.size() / 48);
    std::vector<long long> firstCut;
    if (closed && !rungs.empty()) firstCut.push_back(rungs[0]);
    // The window cut along every rung falls into segments. Where the segments and the rungs between them
    // (but a closed band's first cut) form a tree, as they do when each rung joins two segments once, cutting
    // a rung leaves two pieces: the subtree below it, and the rest with the window's first triangle. A subtree's
    // area then estimates each candidate's balance, and only a candidate whose estimate could beat the best so
    // far is summed exactly, triangle by triangle in the same order as a component search gives: the same cut
    // as a search per candidate would choose, without the searches.
    const RungTree tree = rungTree(adjacency, rungs, rungSides, closed ? 1 : 0, area, framed ? &isRung : nullptr);
    const double margin = 1e-9 * total;  // far above the rounding of either sum
    for (size_t r = closed ? 1 : 0; r < rungs.size(); r += stride) {
      std::vector<long long> cut = firstCut;
      cut.push_back(rungs[r]);
      double first = 0;
      if (tree.valid) {
        const int below = tree.childOf[r];
        const double estimate = total - tree.subtreeArea[below];
        if (bestBalance >= 0 && std::min(estimate, total - estimate) + margin < bestBalance) continue;
        for (size_t i = 0; i < list.size(); ++i)
          if (!tree.inSubtree(below, tree.segmentOf[i])) first += area[i];
      } else {
        auto [count, component] = components(cut);
        if (count != 2) continue;
        for (size_t i = 0; i < list.size(); ++i)
          if (component[i] == 0) first += area[i];
      }
      double balance = std::min(first, total - first);
      if (balance > bestBalance) {
        bestBalance = balance;
        best = cut;
      }
    }
    if (best.empty()) {
      piece.triangles = std::move(own);
      piece.kept = piece.fallback = true;
      ++build.keptWindows;
      build.strips.push_back(std::move(piece));
      return;
    }
    auto [count, component] = components(best);
    for (int c = 0; c < count; ++c) {
      std::vector<int> half, halfInPart;
      for (size_t i = 0; i < list.size(); ++i)
        if (component[i] == c) {
          half.push_back(list[i]);
          if (framed) halfInPart.push_back(whole ? static_cast<int>(i) : inPart[i]);
        }
      windowPart(half, of, false, build, framed ? frame : nullptr, halfInPart);
    }
  };
  // A part with sides whose border touches the levels in three or more runs (a saddle of the field between
  // two feature lines or the ring: low, side, high, side, low, ...): split along a tree of shortest paths
  // from its centre (the inner vertex nearest all runs at once) to each run, into pieces that each touch at
  // most one run of each level, each lofted (or, where that fails, keeping its own triangles). Returns false
  // (nothing built) when the part is not of that kind.
  auto splitAtSaddle = [&](const std::vector<int>& list, const Strip& of, PartBuild& build) -> bool {
    std::vector<Triangle> own;
    for (int t : list) own.push_back(mesh.triangles[t]);
    auto cycles = patchBoundary(own, mesh.vertexCount());
    if (cycles.size() != 1) return false;
    const std::vector<int>& cycle = cycles[0];
    const int n = static_cast<int>(cycle.size());
    std::vector<char> kind = levelKinds(refined, field, of.band, cycle);
    int start = -1;
    for (int i = 0; i < n && start < 0; ++i)
      if (kind[i] != kind[(i + n - 1) % n]) start = i;
    if (start < 0) return false;
    std::vector<std::vector<int>> runs;
    for (int step = 0; step < n; ++step) {
      int i = (start + step) % n;
      if (kind[i] == 0) continue;
      if (step == 0 || kind[i] != kind[(i + n - 1) % n]) runs.emplace_back();
      runs.back().push_back(cycle[i]);
    }
    if (runs.size() < 3) return false;
    std::unordered_set<int> onBorder(cycle.begin(), cycle.end());
    std::unordered_map<int, std::vector<int>> neighbours;
    for (const Triangle& t : own)
      for (int k = 0; k < 3; ++k) neighbours[t[k]].push_back(t[(k + 1) % 3]);
    // Shortest distances through inner vertices from `sources` (border vertices are entered, not passed).
    using Entry = std::pair<double, int>;
    auto shortest = [&](const std::vector<int>& sources, std::unordered_map<int, int>* parent) {
      std::unordered_map<int, double> distance;
      std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
      for (int v : sources) distance[v] = 0, queue.push({0.0, v});
      if (parent)
        for (int v : sources) (*parent)[v] = -1;
      while (!queue.empty()) {
        auto [d, u] = queue.top();
        queue.pop();
        if (d > distance[u]) continue;
        if (onBorder.count(u) && d > 0) continue;
        for (int w : neighbours[u]) {
          if (onBorder.count(w) && onBorder.count(u)) continue;  // not along or across the border
          double next = d + (refined.positions[w] - refined.positions[u]).norm();
          auto found = distance.find(w);
          if (found == distance.end() || next < found->second) {
            distance[w] = next;
            if (parent) (*parent)[w] = u;
            queue.push({next, w});
          }
        }
      }
      return distance;
    };
    std::vector<std::unordered_map<int, double>> fromRun;
    for (const auto& run : runs) fromRun.push_back(shortest(run, nullptr));
    int centre = -1;
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [v, d0] : fromRun[0]) {
      if (onBorder.count(v)) continue;
      double worst = d0;
      for (size_t r = 1; r < runs.size() && worst < best; ++r) {
        auto found = fromRun[r].find(v);
        worst = found == fromRun[r].end() ? std::numeric_limits<double>::infinity() : std::max(worst, found->second);
      }
      if (worst < best) best = worst, centre = v;
    }
    if (centre < 0) return false;
    std::unordered_map<int, int> parent;
    auto fromCentre = shortest({centre}, &parent);
    std::vector<long long> cut;
    for (const auto& run : runs) {
      int end = -1;
      double nearest = std::numeric_limits<double>::infinity();
      for (int v : run) {
        auto found = fromCentre.find(v);
        if (found != fromCentre.end() && found->second < nearest) nearest = found->second, end = v;
      }
      if (end < 0) return false;
      for (int v = end; parent[v] >= 0; v = parent[v]) cut.push_back(edgeKey(v, parent[v]));
    }
    std::sort(cut.begin(), cut.end());
    cut.erase(std::unique(cut.begin(), cut.end()), cut.end());
    // The pieces: the part's triangles with the tree's edges cut.
    auto [count, component] = TriangleAdjacency(own).components(cut);
    if (count < 2) return false;
    for (int c = 0; c < count; ++c) {
      Strip piece;
      piece.region = of.region;
      piece.band = of.band;
      for (size_t i = 0; i < own.size(); ++i)
        if (component[i] == c) {
          if (piece.triangles.empty()) piece.firstTriangle = originalOf[list[i]];
          piece.triangles.push_back(own[i]);
        }
      auto pieceCycles = patchBoundary(piece.triangles, mesh.vertexCount());
      std::vector<int> P, Q;
      std::vector<char> sideOfP, sideOfQ;
      std::vector<Triangle> loft;
      if (pieceCycles.size() == 1 &&
          levelChains(refined, field, piece.band, pieceCycles[0], &P, &Q, &sideOfP, &sideOfQ))
        loft = lofts.loft(refined.positions, P, Q, sideOfP, sideOfQ);
      if (usableLoft(loft)) {
        piece.triangles = std::move(loft);
      } else {
        piece.kept = piece.fallback = true;
        ++build.fallbackParts;
      }
      build.strips.push_back(std::move(piece));
    }
    return true;
  };
  // One part: its strips go to `build` (the part's own; parts are built independently, in parallel).
  // Whether `keepPart` flags the part (by its lowest refined triangle, its name).
  auto flagged = [&](const std::vector<int>& list) {
    const size_t name = static_cast<size_t>(originalOf[list[0]]);
    return keepPart && name < keepPart->size() && (*keepPart)[name];
  };
  auto buildPart = [&](const std::vector<int>& list, PartBuild& build) {
    Strip strip;
    strip.region = regionOf[list[0]];
    strip.firstTriangle = originalOf[list[0]];  // `list` ascends, and so does originalOf
    strip.band = bandOf[list[0]];
    std::vector<Triangle> own;
    own.reserve(list.size());
    for (int t : list) own.push_back(mesh.triangles[t]);
    auto cycles = patchBoundary(own, mesh.vertexCount());
    // The part's inner vertices, in the order its triangles first name them. Per thread, a mark per vertex of
    // `mesh` (1 on the part's border, 2 an inner vertex listed; 0 between calls).
    std::vector<int> interior;
    {
      thread_local std::vector<char> mark;
      if (mark.size() < static_cast<size_t>(mesh.vertexCount())) mark.resize(mesh.vertexCount(), 0);
      for (const auto& cycle : cycles)
        for (int v : cycle) mark[v] = 1;
      for (const Triangle& t : own)
        for (int v : t)
          if (!mark[v]) {
            mark[v] = 2;
            interior.push_back(v);
          }
      for (const auto& cycle : cycles)
        for (int v : cycle) mark[v] = 0;
      for (int v : interior) mark[v] = 0;
    }
    bool flat = true;
    for (int v : interior)
      if (std::abs(defectOf(v)) > 1e-9) {
        flat = false;
        break;
      }
    auto keep = [&](bool isFallback) {
      strip.triangles = own;
      strip.kept = true;
      strip.fallback = isFallback;
      if (isFallback) ++build.fallbackParts;
      build.strips.push_back(strip);
    };
    // A loft or fan is used only when it is a proper triangulation of the part with no paper triangle too
    // long for the sheet; otherwise the part keeps its own triangles.
    auto emit = [&]() {
      if (!usableLoft(strip.triangles)) {
        strip.tooLong = !strip.triangles.empty();
        strip.triangles.clear();
        strip.forcedCuts.clear();
        keep(true);
        return;
      }
      build.strips.push_back(strip);
    };
    if (flagged(list) && !interior.empty() && !flat) {
      // The part's loft missed the tolerance somewhere. Rather than keep all its triangles (a long band
      // unfolded as a papercraft model, cut into many small pieces), it is lofted again in windows: cut across
      // the band along natural rungs (edges of its own triangles from its low level to its high one, on the
      // surface), halved while a window's loft misses `windowLimit`; only windows with no rung left to cut
      // along keep their own triangles.
      // A part that is nearly flat (its inner vertices' angle defects add up to under 0.1 rad, as on a faceted
      // model's smoothed faces) unfolds almost whole as it is: it keeps its triangles.
      double bending = 0;
      for (int v : interior) bending += std::abs(defectOf(v));
      if (windowLimit > 0 && bending >= 0.1) {
        windowPart(list, strip, true, build, nullptr, {});
        return;
      }
      keep(true);
      return;
    }
    if (interior.empty() || flat || cycles.empty()) {
      keep(false);
      return;
    }
    // Low/high classification of boundary vertices relative to the middle of the part's band.
    double bandMiddle = 0;
    {
      double low = std::numeric_limits<double>::infinity(), high = -low;
      for (const auto& cycle : cycles)
        for (int v : cycle) {
          low = std::min(low, refined.value[v]);
          high = std::max(high, refined.value[v]);
        }
      bandMiddle = 0.5 * (low + high);
      if (low == high) bandMiddle = low + 1;  // every border vertex on one level: all "low"
    }
    auto wholeLoopOn = [&](const std::vector<int>& cycle) {  // the level a whole loop lies on, or 0
      std::vector<char> kind = levelKinds(refined, field, strip.band, cycle);
      for (char k : kind)
        if (k != kind[0]) return 0;
      return static_cast<int>(kind[0]);
    };
    // Lofts an annulus between its loop on the low level and its loop on the high one, cut along the ruling
    // at the back of the lower loop.
    auto loftAnnulus = [&](const std::vector<int>& lower, const std::vector<int>& upper) {
      std::vector<int> reversedUpper(upper.rbegin(), upper.rend());
      int start = backMost(refined.positions, lower);
      int startUpper = 0;
      double nearest = std::numeric_limits<double>::infinity();
      for (size_t j = 0; j < reversedUpper.size(); ++j) {
        double d = (refined.positions[reversedUpper[j]] - refined.positions[lower[start]]).squaredNorm();
        if (d < nearest) {
          nearest = d;
          startUpper = static_cast<int>(j);
        }
      }
      std::vector<int> P, Q;
      for (size_t i = 0; i <= lower.size(); ++i) P.push_back(lower[(start + i) % lower.size()]);
      for (size_t j = 0; j <= reversedUpper.size(); ++j)
        Q.push_back(reversedUpper[(startUpper + j) % reversedUpper.size()]);
      strip.triangles = lofts.loft(refined.positions, P, Q);
      strip.forcedCuts.push_back({P[0], Q[0]});
    };
    // A closed band: two loops, one on each level (a part with an island inside keeps its own triangles).
    if (cycles.size() == 2 && wholeLoopOn(cycles[0]) * wholeLoopOn(cycles[1]) == 2) {
      const bool firstLow = wholeLoopOn(cycles[0]) == 1;
      loftAnnulus(firstLow ? cycles[0] : cycles[1], firstLow ? cycles[1] : cycles[0]);
      emit();
      return;
    }
    // A saddle of the field in a closed band: a pair of pants (one loop on one level, two on the other), or
    // two loops on each. It is slit from loop to loop on the same level along the shortest path through its
    // inside (through the crotch), which leaves an annulus: one loop on each level, the slit's two sides
    // in the merged one. That annulus is lofted like a closed band, the slit kept cut.
    if ((cycles.size() == 3 || cycles.size() == 4) && !interior.empty()) {
      std::vector<const std::vector<int>*> low, high;
      bool whole = true;
      for (const auto& cycle : cycles) {
        int on = wholeLoopOn(cycle);
        if (on == 1) low.push_back(&cycle);
        else if (on == 2) high.push_back(&cycle);
        else whole = false;
      }
      if (whole && !low.empty() && !high.empty() && low.size() <= 2 && high.size() <= 2) {
        std::unordered_set<int> onBorder;
        for (const auto& cycle : cycles) onBorder.insert(cycle.begin(), cycle.end());
        std::unordered_map<int, std::vector<int>> neighbours;
        for (const Triangle& t : own)
          for (int k = 0; k < 3; ++k) {
            neighbours[t[k]].push_back(t[(k + 1) % 3]);
            neighbours[t[(k + 1) % 3]].push_back(t[k]);
          }
        // The shortest path from loop `from` to loop `to` through inner vertices (empty when there is none).
        auto slitPath = [&](const std::vector<int>& from, const std::vector<int>& to) {
          std::unordered_set<int> target(to.begin(), to.end());
          std::unordered_map<int, double> distance;
          std::unordered_map<int, int> parent;
          using Entry = std::pair<double, int>;
          std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
          for (int v : from) distance[v] = 0, parent[v] = -1, queue.push({0.0, v});
          while (!queue.empty()) {
            auto [d, u] = queue.top();
            queue.pop();
            if (d > distance[u]) continue;
            if (target.count(u)) {
              std::vector<int> path;
              for (int v = u; v >= 0; v = parent[v]) path.push_back(v);
              std::reverse(path.begin(), path.end());
              return path;
            }
            if (onBorder.count(u) && parent[u] >= 0) continue;  // only loop `from` starts, only `to` ends
            for (int w : neighbours[u]) {
              if (onBorder.count(w) && !target.count(w)) continue;
              double next = d + (refined.positions[w] - refined.positions[u]).norm();
              auto found = distance.find(w);
              if (found == distance.end() || next < found->second) {
                distance[w] = next;
                parent[w] = u;
                queue.push({next, w});
              }
            }
          }
          return std::vector<int>{};
        };
        std::vector<std::array<int, 2>> slitEdges;
        // Two loops on one level and the slit between them as one loop: the first from the slit's start all
        // the way round, the slit, the second all the way round, the slit back (each side once).
        auto merge = [&](const std::vector<const std::vector<int>*>& loops, std::vector<int>* merged) {
          if (loops.size() == 1) {
            *merged = *loops[0];
            return true;
          }
          std::vector<int> path = slitPath(*loops[0], *loops[1]);
          if (path.size() < 2) return false;
          const std::vector<int>& first = *loops[0];
          const std::vector<int>& second = *loops[1];
          size_t a = std::find(first.begin(), first.end(), path.front()) - first.begin();
          size_t b = std::find(second.begin(), second.end(), path.back()) - second.begin();
          merged->clear();
          for (size_t i = 0; i <= first.size(); ++i) merged->push_back(first[(a + i) % first.size()]);
          for (size_t i = 1; i + 1 < path.size(); ++i) merged->push_back(path[i]);
          for (size_t i = 0; i <= second.size(); ++i) merged->push_back(second[(b + i) % second.size()]);
          for (size_t i = path.size() - 2; i >= 1; --i) merged->push_back(path[i]);
          for (size_t i = 0; i + 1 < path.size(); ++i) slitEdges.push_back({path[i], path[i + 1]});
          return true;
        };
        std::vector<int> lower, upper;
        if (merge(low, &lower) && merge(high, &upper)) {
          loftAnnulus(lower, upper);
          for (const auto& edge : slitEdges) strip.forcedCuts.push_back(edge);
          emit();
          return;
        }
      }
    }
    if (cycles.size() == 1) {
      const std::vector<int>& cycle = cycles[0];
      const int n = static_cast<int>(cycle.size());
      std::vector<char> high(n);
      if (field.period > 0) {
        // Angles: each border value is taken within half a turn of the middle of the part's wedge.
        double middle = 0.5 * (field.levels[strip.band] + field.levels[strip.band + 1]);
        for (int i = 0; i < n; ++i) {
          int v = cycle[i];
          bool pole = v < static_cast<int>(field.pole.size()) && field.pole[v];
          high[i] = !pole && std::remainder(refined.value[v] - middle, field.period) >= 0;
        }
      } else {
        for (int i = 0; i < n; ++i) high[i] = refined.value[cycle[i]] >= bandMiddle;
      }
      int transitions = 0;
      for (int i = 0; i < n; ++i) transitions += high[i] != high[(i + 1) % n];
      if (transitions == 0) {
        // A cap: a cone fan from its border to the extreme vertex inside, cut along the ruling at the back.
        bool border_is_high = high[0];
        int apex = interior[0];
        for (int v : interior)
          if (border_is_high ? refined.value[v] < refined.value[apex] : refined.value[v] > refined.value[apex])
            apex = v;
        for (int i = 0; i < n; ++i) strip.triangles.push_back({cycle[i], cycle[(i + 1) % n], apex});
        strip.forcedCuts.push_back({apex, cycle[backMost(refined.positions, cycle)]});
        emit();
        return;
      }
      if (transitions == 2) {
        // A band crossing the region: its border is the low level run, a side (region border or ring), the
        // high level run and the other side. The loft runs from the low run plus the first side to the
        // high run plus the second side, so no rung joins two vertices of one side: such a rung would be a
        // chord along the border, its triangle a sliver, and the neighbour across the side would get the
        // same chord (an edge covered four times); nor does a rung join the two ends of one side.
        std::vector<int> P, Q;
        std::vector<char> sideOfP, sideOfQ;
        if (levelChains(refined, field, strip.band, cycle, &P, &Q, &sideOfP, &sideOfQ)) {
          strip.triangles = lofts.loft(refined.positions, P, Q, sideOfP, sideOfQ);
          emit();
          return;
        }
        // Otherwise (a level touched in several runs, or no level at all) the part keeps its own triangles:
        // splitting its border at the band's middle would put rungs along its sides.
      }
      if (splitAtSaddle(list, strip, build)) return;
    }
    keep(true);
  };
  // Each part's strips in the parts' order (by their lowest triangle), whichever thread built them.
  std::vector<const std::vector<int>*> lists;
  lists.reserve(setup->lists.size());
  for (const auto& list : setup->lists) lists.push_back(&list);
  std::vector<PartBuild> built(lists.size());
  // The costliest parts first (a large one started last would leave the other threads idle): those lofted in
  // windows (a loft and a distance check per window), then by size. Each part's strips still go to its own
  // slot, so the order of the result is the parts'.
  auto windowed = [&](const std::vector<int>& list) { return windowLimit > 0 && flagged(list); };
  std::vector<int> byCost(lists.size());
  std::iota(byCost.begin(), byCost.end(), 0);
  std::stable_sort(byCost.begin(), byCost.end(), [&](int a, int b) {
    const bool wa = windowed(*lists[a]), wb = windowed(*lists[b]);
    return wa != wb ? wa : lists[a]->size() > lists[b]->size();
  });
  // A part no part-keeping touches builds as it did with none kept: taken from the cache when there.
  const bool reuse = cached && cache->parts.size() == lists.size();
  parallelFor(static_cast<int>(lists.size()), threads, [&](int k) {
    const int part = byCost[k];
    if (reuse && !flagged(*lists[part])) built[part] = cache->parts[part];
    else buildPart(*lists[part], built[part]);
    if (missAbove > 0) {
      // Whether the part's strips lie farther than `missAbove` from its own triangles somewhere, or its own
      // triangles from them (partLoftDistance): a bound on their distance to the surface, found part by part.
      const std::vector<int>& list = *lists[part];
      std::vector<Triangle> own, made;
      own.reserve(list.size());
      for (int t : list) own.push_back(mesh.triangles[t]);
      bool lofted = false;
      for (const Strip& strip : built[part].strips) {
        lofted = lofted || !strip.kept;
        made.insert(made.end(), strip.triangles.begin(), strip.triangles.end());
      }
      thread_local std::vector<int> localOf;
      if (localOf.size() < refined.positions.size()) localOf.resize(refined.positions.size(), -1);
      if (lofted && partLoftDistance(refined.positions, own, made, missAbove, localOf) > missAbove)
        built[part].missedParts.push_back(originalOf[list[0]]);
    }
  });
  if (cached && !keepPart && cache->parts.empty()) cache->parts = built;
  PartBuild build;
  for (PartBuild& part : built) {
    for (Strip& strip : part.strips) build.strips.push_back(std::move(strip));
    build.fallbackParts += part.fallbackParts;
    build.keptWindows += part.keptWindows;
    build.missedParts.insert(build.missedParts.end(), part.missedParts.begin(), part.missedParts.end());
  }
  return build;
}

// ---------------------------------------------------------------------------------------------------------
// Pieces as trees of triangles of the developable mesh.
struct Graph {
  // Per edge of the developable mesh with exactly two triangles.
  struct Link {
    int a, b;        // triangles
    int u, v;        // vertices of the shared edge
    int kind;        // 0 within a strip, 1 between strips of one region (a hinge candidate), 2 never joined
    double weight;   // spanning-tree preference: larger at the back, so cuts go there
    double length;
  };
  std::vector<Link> links;
  // Per triangle its links (at most one per edge).
  struct TriangleLinks {
    int link[3] = {-1, -1, -1};
    int count = 0;
    void push_back(int l) { link[count++] = l; }
    const int* begin() const { return link; }
    const int* end() const { return link + count; }
  };
  std::vector<TriangleLinks> linksOfTriangle;
};

// The outline of a flattened work that is a simple disc: its boundary loop, counter-clockwise, with what
// lies on each edge. The merge joins two works by splicing their rims instead of re-assembling the union.
struct Rim {
  std::vector<Vec2> point;    // the loop's corners, in the work's frame
  std::vector<int> vertex;    // the developable vertex at each corner
  std::vector<int> link;      // per edge point[i] → point[i+1]: its link (−1: none, or one never joined)
  std::vector<int> triangle;  // per edge: the developable triangle on this side
  size_t size() const { return point.size(); }
};

struct Work {
  std::vector<int> triangles;                 // developable triangle ids
  std::vector<std::array<Vec2, 3>> corners;   // parallel to triangles
  std::vector<int> tree;                      // link ids joining the triangles as a tree
  long identity = 0;                          // changes whenever the work changes (for the merge memo)
  std::vector<Vec2> hull;                     // convex hull of the corners (empty: not computed yet)
  Rim rim;                                    // empty until the work was accepted as a simple disc
};

struct Sheet {
  double width, height;
};

std::vector<Vec2> convexHull(std::vector<Vec2> points) {
  std::sort(points.begin(), points.end(),
            [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  if (points.size() < 3) return points;
  std::vector<Vec2> hull(2 * points.size());
  size_t k = 0;
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  for (size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  for (size_t i = points.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], points[i - 1]) <= 0) --k;
    hull[k++] = points[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

// The rotation that fits `points` on the sheet with the most room; returns false when none fits. Only rotations
// that lay an edge of the outline's hull along the sheet's side count (and the work as it lies): a long band
// that would fit only slanted across the sheet takes a sheet of its own, one per band (the packer cannot put a
// second beside it), where split to the sheet's height it packs side by side with others.
bool fitOnSheet(const std::vector<Vec2>& points, const Sheet& sheet, double* bestAngle) {
  if (!bestAngle && !points.empty()) {
    // Whether it fits at all: most joins are of works far smaller than the sheet, which fit as they lie.
    Eigen::AlignedBox2d box;
    for (const Vec2& p : points) box.extend(p);
    const Vec2 size = box.sizes();
    if ((size.x() <= sheet.width && size.y() <= sheet.height) || (size.y() <= sheet.width && size.x() <= sheet.height))
      return true;
    // Nor at all when the box's longer side (at most the points' diameter) is longer than the sheet's diagonal:
    // most joins that fail, fail so, and need no rotation tried.
    if (size.maxCoeff() > std::hypot(sheet.width, sheet.height)) return false;
  }
  std::vector<Vec2> hull = convexHull(points);
  std::vector<double> angles{0, kPi / 2};  // as it lies, either way up: what the bounding-box test accepts
  for (size_t i = 0; i < hull.size(); ++i) {
    Vec2 d = hull[(i + 1) % hull.size()] - hull[i];
    angles.push_back(-std::atan2(d.y(), d.x()));
    angles.push_back(-std::atan2(d.y(), d.x()) + kPi / 2);
  }
  double bestSlack = -std::numeric_limits<double>::infinity();
  double chosen = 0;
  for (double angle : angles) {
    double c = std::cos(angle), s = std::sin(angle);
    double minX = 1e300, maxX = -1e300, minY = 1e300, maxY = -1e300;
    for (const Vec2& p : hull) {
      double x = c * p.x() - s * p.y(), y = s * p.x() + c * p.y();
      minX = std::min(minX, x);
      maxX = std::max(maxX, x);
      minY = std::min(minY, y);
      maxY = std::max(maxY, y);
    }
    double w = maxX - minX, h = maxY - minY;
    // Only the sheet's own orientation (width along x): the rotation sweep covers the other.
    double slack = std::min(sheet.width - w, sheet.height - h);
    if (!bestAngle && slack >= 0) return true;  // only whether it fits was asked
    if (slack > bestSlack) {
      bestSlack = slack;
      chosen = angle;
    }
  }
  if (bestAngle) *bestAngle = chosen;
  return bestSlack >= 0;
}

std::vector<Vec2> cornerHull(const Work& work) {
  std::vector<Vec2> points;
  points.reserve(3 * work.corners.size());
  for (const auto& c : work.corners) points.insert(points.end(), c.begin(), c.end());
  return convexHull(points);
}

struct Assembled {
  std::vector<Vec3> positions3d;
  std::vector<Vec2> positions2d;
  std::vector<Triangle> triangles;
  std::vector<int> developableVertex;  // per piece vertex
  std::vector<std::vector<int>> boundary;
  std::vector<char> joinedLink;        // per link id touched: whether joined (only for this work's links)
  std::vector<int> joinedLinks;
};

// How close two triangles' copies of their shared corners must land to be joined: within `tolerance` (relative
// to the work's extent) and within 1e-11 of the shortest edge that would share the joined vertices, so the
// isometry stays within 1e-9 on every edge. assemble() and the rim splice decide joins by this one rule.
double joinLimit(const std::vector<Vec3>& positions, const std::vector<Triangle>& triangles, int first, int second,
                 double tolerance) {
  double shortest = std::numeric_limits<double>::infinity();
  for (int tri : {first, second})
    for (int k = 0; k < 3; ++k)
      shortest = std::min(shortest, (positions[triangles[tri][k]] - positions[triangles[tri][(k + 1) % 3]]).norm());
  return std::min(tolerance, 1e-11 * shortest);
}

// Joins the corners of a work across every link (of kind 0 or 1, not forced cut) whose two sides landed in
// the same place, then lists the piece's vertices, triangles and boundary.
Assembled assemble(const Work& work, const Graph& graph, const std::vector<Vec3>& positions,
                   const std::vector<Triangle>& triangles, const std::vector<int>& localOf) {
  Assembled out;
  const int count = static_cast<int>(work.triangles.size());
  DisjointSets corners(3 * count);
  double extent = 0;
  {
    Eigen::AlignedBox2d box;
    for (const auto& c : work.corners)
      for (const Vec2& p : c) box.extend(p);
    extent = box.sizes().maxCoeff();
  }
  const double tolerance = 1e-10 * std::max(extent, 1e-9);
  std::vector<char> edgeJoined(3 * count, 0);  // per local triangle edge k (corner k → k+1)
  auto edgeOf = [](int ka, int kb) { return (ka + 1) % 3 == kb ? ka : kb; };
  for (int local = 0; local < count; ++local) {
    int t = work.triangles[local];
    for (int linkId : graph.linksOfTriangle[t]) {
      const Graph::Link& link = graph.links[linkId];
      if (link.kind == 2) continue;
      int other = link.a == t ? link.b : link.a;
      if (other < t) continue;  // each link once
      int otherLocal = localOf[other];
      if (otherLocal < 0) continue;
      auto cornerIndex = [&](int triangle, int vertex) {
        for (int k = 0; k < 3; ++k)
          if (triangles[triangle][k] == vertex) return k;
        return -1;
      };
      int ku = cornerIndex(t, link.u), kv = cornerIndex(t, link.v);
      int ou = cornerIndex(other, link.u), ov = cornerIndex(other, link.v);
      // Two sides join only when they landed on each other to rounding (joinLimit).
      const double limit = joinLimit(positions, triangles, t, other, tolerance);
      if ((work.corners[local][ku] - work.corners[otherLocal][ou]).norm() > limit) continue;
      if ((work.corners[local][kv] - work.corners[otherLocal][ov]).norm() > limit) continue;
      corners.unite(3 * local + ku, 3 * otherLocal + ou);
      corners.unite(3 * local + kv, 3 * otherLocal + ov);
      edgeJoined[3 * local + edgeOf(ku, kv)] = 1;
      edgeJoined[3 * otherLocal + edgeOf(ou, ov)] = 1;
      out.joinedLinks.push_back(linkId);
    }
  }
  std::vector<int> vertexOfRoot(3 * count, -1);  // per corner that is its set's root: its piece vertex
  out.triangles.resize(count);
  for (int local = 0; local < count; ++local)
    for (int k = 0; k < 3; ++k) {
      int& id = vertexOfRoot[corners.find(3 * local + k)];
      if (id < 0) {
        id = static_cast<int>(out.positions2d.size());
        int developable = triangles[work.triangles[local]][k];
        out.positions2d.push_back(work.corners[local][k]);
        out.positions3d.push_back(positions[developable]);
        out.developableVertex.push_back(developable);
      }
      out.triangles[local][k] = id;
    }
  // The boundary: every triangle edge that was not joined, walked vertex to vertex (a vertex with two
  // outgoing boundary edges, a pinch, falls back to the general walk).
  const int vertices = static_cast<int>(out.positions2d.size());
  std::vector<int> outgoing(vertices, -1);
  bool pinched = false;
  int boundaryEdges = 0;
  for (int local = 0; local < count && !pinched; ++local)
    for (int k = 0; k < 3; ++k) {
      if (edgeJoined[3 * local + k]) continue;
      int from = out.triangles[local][k], to = out.triangles[local][(k + 1) % 3];
      if (outgoing[from] >= 0) {
        pinched = true;
        break;
      }
      outgoing[from] = to;
      ++boundaryEdges;
    }
  if (pinched) {
    out.boundary = patchBoundary(out.triangles, vertices);
    return out;
  }
  std::vector<char> visited(vertices, 0);
  for (int start = 0; start < vertices; ++start) {
    if (outgoing[start] < 0 || visited[start]) continue;
    std::vector<int> loop;
    int current = start;
    while (current >= 0 && !visited[current]) {
      visited[current] = 1;
      loop.push_back(current);
      current = outgoing[current];
    }
    out.boundary.push_back(std::move(loop));
  }
  std::sort(out.boundary.begin(), out.boundary.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  (void)boundaryEdges;
  return out;
}

bool overlapsOrLeaks(const Assembled& piece) {
  if (piece.boundary.size() != 1) return true;  // a hole or a pinch: not a simple paper disc
  for (const Triangle& t : piece.triangles) {
    Vec2 a = piece.positions2d[t[0]], b = piece.positions2d[t[1]], c = piece.positions2d[t[2]];
    Vec2 u = b - a, v = c - a;
    double longest = std::max({u.squaredNorm(), v.squaredNorm(), (c - b).squaredNorm()});
    if (!(u.x() * v.y() - u.y() * v.x() > 0) && u.cwiseAbs().sum() > 0 &&
        std::abs(u.x() * v.y() - u.y() * v.x()) > 2e-9 * longest)
      return true;  // flipped (a zero-area sliver is not)
  }
  std::vector<std::array<int, 2>> segments;
  const auto& loop = piece.boundary[0];
  for (size_t i = 0; i < loop.size(); ++i) segments.push_back({loop[i], loop[(i + 1) % loop.size()]});
  return segmentsCross(piece.positions2d, segments, kOverlapDepth);
}

struct PieceBuilder {
  const std::vector<Vec3>& positions;
  const std::vector<Triangle>& triangles;
  const Graph& graph;
  Sheet sheet;
  std::vector<int> localOf;  // scratch, sized to the triangle count, kept at -1 between calls
  std::vector<int> rimSlot;  // per link side (2 × link + 0 for its triangle a, 1 for b): its edge on its work's rim
  std::vector<int> slotOfTriangle;  // per triangle: its index in its work (a hint: checked before use)

  // The flattened corner of `triangle` at `vertex` in work w: the corners are what assemble() compares, so a
  // join is decided on them, not on a rim's copy of a shared corner (which may differ by rounding).
  Vec2 cornerOf(const Work& w, int triangle, int vertex) const {
    int slot = slotOfTriangle[triangle];
    if (slot < 0 || slot >= static_cast<int>(w.triangles.size()) || w.triangles[slot] != triangle)
      slot = static_cast<int>(std::find(w.triangles.begin(), w.triangles.end(), triangle) - w.triangles.begin());
    if (slot >= static_cast<int>(w.triangles.size())) return Vec2(0, 0);
    for (int k = 0; k < 3; ++k)
      if (triangles[triangle][k] == vertex) return w.corners[slot][k];
    return Vec2(0, 0);
  }
  void registerTriangles(const Work& w, size_t from = 0) {
    for (size_t i = from; i < w.triangles.size(); ++i) slotOfTriangle[w.triangles[i]] = static_cast<int>(i);
  }

  // The work's corners joined into one piece (assemble()).
  Assembled assembled(const Work& work) {
    for (size_t i = 0; i < work.triangles.size(); ++i) localOf[work.triangles[i]] = static_cast<int>(i);
    Assembled out = assemble(work, graph, positions, triangles, localOf);
    for (int t : work.triangles) localOf[t] = -1;
    return out;
  }

  // Whether the work flattens as one simple disc that fits the sheet (its assembly in `assembledOut`).
  bool acceptable(const Work& work, Assembled* assembledOut = nullptr) {
    Assembled assembled = this->assembled(work);
    bool good = !overlapsOrLeaks(assembled) && fitOnSheet(assembled.positions2d, sheet, nullptr);
    if (assembledOut) *assembledOut = std::move(assembled);
    return good;
  }

  // The rim of an accepted work from its assembly (the assembly's one boundary loop, each edge with the
  // triangle it bounds and that edge's link); empty when the assembly is not one simple loop.
  Rim rimOf(const Work& work, const Assembled& assembled) const {
    Rim rim;
    if (assembled.boundary.size() != 1) return rim;
    const long long vertexCount = static_cast<long long>(assembled.positions2d.size());
    // Directed piece edges (x → y) grouped by x, each with its local triangle, in triangle order.
    std::vector<int> from;
    std::vector<std::pair<int, int>> edges;  // (y, local triangle)
    from.reserve(3 * assembled.triangles.size());
    edges.reserve(3 * assembled.triangles.size());
    for (size_t local = 0; local < assembled.triangles.size(); ++local)
      for (int k = 0; k < 3; ++k) {
        from.push_back(assembled.triangles[local][k]);
        edges.push_back({assembled.triangles[local][(k + 1) % 3], static_cast<int>(local)});
      }
    const std::vector<int> start = groupByKey(from, static_cast<int>(vertexCount), edges);
    const auto& loop = assembled.boundary[0];
    for (size_t i = 0; i < loop.size(); ++i) {
      const int x = loop[i], y = loop[(i + 1) % loop.size()];
      int local = -1;  // the last triangle with the edge x → y
      for (int j = start[x]; j < start[x + 1]; ++j)
        if (edges[j].first == y) local = edges[j].second;
      if (local < 0) return Rim();
      const int t = work.triangles[local];
      const int u = assembled.developableVertex[x], v = assembled.developableVertex[y];
      rim.point.push_back(assembled.positions2d[x]);
      rim.vertex.push_back(u);
      rim.link.push_back(joinableLink(t, u, v));
      rim.triangle.push_back(t);
    }
    return rim;
  }

  // The link across triangle t's edge (u, v) that may be joined, or −1 (a border, or a link never joined).
  int joinableLink(int t, int u, int v) const {
    for (int l : graph.linksOfTriangle[t]) {
      const Graph::Link& link = graph.links[l];
      if (link.kind != 2 && ((link.u == u && link.v == v) || (link.u == v && link.v == u))) return l;
    }
    return -1;
  }

  // Records where each link side lies on `rim` (for finding the partner edge of a join in constant time).
  void registerRim(const Rim& rim) {
    for (size_t i = 0; i < rim.size(); ++i) {
      const int l = rim.link[i];
      if (l < 0) continue;
      rimSlot[2 * l + (rim.triangle[i] == graph.links[l].a ? 0 : 1)] = static_cast<int>(i);
    }
  }

  // Whether works A and B, B moved into A's frame by p ↦ hingeU + rotation (p − origin) (`origin`: the hinge's
  // u corner in B) with the hinge's two corners landed on A's (`hingeU`, `hingeV`: the hinge link's u and v in
  // A's frame), join into one simple
  // disc — the same decision as assembling the union and checking it (acceptable()), in time proportional to
  // the two rims: A and B are simple discs already, so the union is one exactly when the edges that join (those
  // between A and B whose ends landed on each other, as in assemble()) form one run along each rim, and it
  // overlaps itself exactly when an edge of A's rest crosses one of B's, which can only happen where their
  // boxes meet. The union's sheet fit is the caller's hull test. Returns 0 (no), 1 (yes, `joinedRim` set) or
  // −1 (an unusual configuration: the caller assembles the union instead).
  int spliceRims(const Work& A, const Work& B, int hinge, const Vec2& origin, const Eigen::Rotation2Dd& rotation,
                 const Vec2& hingeU, const Vec2& hingeV,
                 const std::vector<int>& workOf, int wa, Rim* joinedRim) const {
    const Rim& a = A.rim;
    const Rim& b = B.rim;
    const int nA = static_cast<int>(a.size()), nB = static_cast<int>(b.size());
    if (nA < 3 || nB < 3) return -1;
    const Graph::Link& hingeLink = graph.links[hinge];
    const int hingeB = workOf[hingeLink.a] == wa ? hingeLink.b : hingeLink.a;  // the hinge's triangle in B
    std::vector<Vec2> moved(nB);
    Eigen::AlignedBox2d boxA, boxB;
    for (const Vec2& p : a.point) boxA.extend(p);
    for (int i = 0; i < nB; ++i) moved[i] = hingeU + rotation * (b.point[i] - origin);
    for (int i = 0; i < nB; ++i) {
      const int l = b.link[i];
      if (l != hinge) continue;
      for (int end : {i, (i + 1) % nB}) {
        if (b.vertex[end] == hingeLink.u) moved[end] = hingeU;
        if (b.vertex[end] == hingeLink.v) moved[end] = hingeV;
      }
    }
    for (const Vec2& p : moved) boxB.extend(p);
    const double extent = boxA.merged(boxB).sizes().maxCoeff();
    const double tolerance = 1e-10 * std::max(extent, 1e-9);
    // The edges that join: B's edge i onto A's edge partner[i].
    std::vector<int> partnerOfA(nA, -1);
    int joined = 0;
    for (int i = 0; i < nB; ++i) {
      const int l = b.link[i];
      if (l < 0) continue;
      const Graph::Link& link = graph.links[l];
      const int other = link.a == b.triangle[i] ? link.b : link.a;
      if (workOf[other] != wa) continue;
      const int j = rimSlot[2 * l + (other == link.a ? 0 : 1)];
      if (j < 0 || j >= nA || a.link[j] != l || a.triangle[j] != other) return -1;
      const int i1 = (i + 1) % nB, j1 = (j + 1) % nA;
      if (a.vertex[j] != b.vertex[i1] || a.vertex[j1] != b.vertex[i]) return -1;  // not opposite: unusual
      const double limit = joinLimit(positions, triangles, b.triangle[i], other, tolerance);
      // B's corner moved into A's frame (the hinge triangle's two hinge corners landed on A's).
      auto movedCorner = [&](int triangle, int vertex) -> Vec2 {
        if (triangle == hingeB && vertex == hingeLink.u) return hingeU;
        if (triangle == hingeB && vertex == hingeLink.v) return hingeV;
        return hingeU + rotation * (cornerOf(B, triangle, vertex) - origin);
      };
      if ((cornerOf(A, other, a.vertex[j]) - movedCorner(b.triangle[i], a.vertex[j])).norm() > limit ||
          (cornerOf(A, other, a.vertex[j1]) - movedCorner(b.triangle[i], a.vertex[j1])).norm() > limit)
        continue;
      partnerOfA[j] = i;
      ++joined;
    }
    if (joined == 0) return -1;
    if (joined >= nA || joined >= nB) return -1;
    // One run along A: exactly one joined edge follows an edge that does not join.
    int start = -1, runs = 0;
    for (int j = 0; j < nA; ++j)
      if (partnerOfA[j] >= 0 && partnerOfA[(j + nA - 1) % nA] < 0) {
        start = j;
        ++runs;
      }
    if (runs != 1) return 0;  // a hole between the runs (or a pinch where they meet): not a simple disc
    // And one run along B, the same edges backwards.
    const int last = partnerOfA[(start + joined - 1) % nA];  // B's first run edge
    for (int k = 0; k < joined; ++k)
      if (partnerOfA[(start + k) % nA] != (last + joined - 1 - k) % nB) return 0;
    // The union's loop: A from the run's end round to its start, then B's rest. Its points first, for the
    // crossing test; the rest of the rim only for a union that passes it (most that get here do not).
    Rim& out = *joinedRim;
    out = Rim();
    out.point.reserve(nA + nB - 2 * joined);
    for (int k = 0; k <= nA - joined; ++k) out.point.push_back(a.point[(start + joined + k) % nA]);
    // A's run start corner is B's corner (last + joined); B's rest runs from there to B's `last` corner.
    const int fromB = (last + joined) % nB;
    for (int k = 1; k < nB - joined; ++k) out.point.push_back(moved[(fromB + k) % nB]);
    auto completeRim = [&]() {
      for (int k = 0; k <= nA - joined; ++k) {
        const int j = (start + joined + k) % nA;
        out.vertex.push_back(a.vertex[j]);
        if (k < nA - joined) {
          out.link.push_back(a.link[j]);
          out.triangle.push_back(a.triangle[j]);
        }
      }
      for (int k = 0; k < nB - joined; ++k) {
        const int i = (fromB + k) % nB;
        if (k > 0) out.vertex.push_back(b.vertex[i]);
        out.link.push_back(b.link[i]);
        out.triangle.push_back(b.triangle[i]);
      }
    };
    // Crossings between A's rest and B's rest lie in both boxes.
    Eigen::AlignedBox2d meet = boxA.intersection(boxB);
    const double pad = 1e-9 * std::max(extent, 1e-9) + kOverlapDepth;
    meet.min() -= Vec2(pad, pad);
    meet.max() += Vec2(pad, pad);
    std::vector<std::array<int, 2>> segments;
    const int n = static_cast<int>(out.size());
    std::vector<int> positionOf(n, -1);  // per loop edge: its place in `segments`, or −1
    for (int i = 0; i < n; ++i) {
      const Vec2 &p = out.point[i], &q = out.point[(i + 1) % n];
      Eigen::AlignedBox2d box(p.cwiseMin(q), p.cwiseMax(q));
      if (box.intersects(meet)) {
        positionOf[i] = static_cast<int>(segments.size());
        segments.push_back({i, (i + 1) % n});
      }
    }
    // Where the union overlaps itself, it does so most often right beside the joined run: the two borders
    // that met along it go on from its ends, one turning across the other (the strips curve apart on one side
    // of a hinge and into each other on the other). So the few edges of A's rest and of B's rest at each end
    // of the run are tested against each other first. Loop edges 0 … junction − 1 are A's rest, the others
    // B's.
    std::vector<std::array<int, 2>> nearRun;
    {
      constexpr int kNear = 8;
      const int junction = nA - joined;
      const int restA = junction, restB = n - junction;
      for (int end = 0; end < 2; ++end)
        for (int x = 0; x < std::min(kNear, restA); ++x)
          for (int y = 0; y < std::min(kNear, restB); ++y) {
            // At the run's start: A's last edges and B's first; at its end (the loop's start): A's first
            // edges and B's last.
            const int ea = end == 0 ? junction - 1 - x : x;
            const int eb = end == 0 ? junction + y : n - 1 - y;
            if (positionOf[ea] >= 0 && positionOf[eb] >= 0) nearRun.push_back({positionOf[ea], positionOf[eb]});
          }
    }
    if (segmentsCross(out.point, segments, kOverlapDepth, &nearRun)) return 0;
    completeRim();
    return 1;
  }

  // Splits a work in two along the tree link that balances the triangle counts best.
  std::pair<Work, Work> split(const Work& work) {
    const int count = static_cast<int>(work.triangles.size());
    for (int i = 0; i < count; ++i) localOf[work.triangles[i]] = i;
    // Per triangle, its tree neighbours as (neighbour, tree index), in tree order: adjacency[start[x] ...
    // start[x + 1] − 1] (grouped by triangle, groupByKey).
    std::vector<int> keys;
    std::vector<std::pair<int, int>> adjacency;
    keys.reserve(2 * work.tree.size());
    adjacency.reserve(2 * work.tree.size());
    for (size_t k = 0; k < work.tree.size(); ++k) {
      const auto& link = graph.links[work.tree[k]];
      int a = localOf[link.a], b = localOf[link.b];
      keys.push_back(a);
      adjacency.push_back({b, static_cast<int>(k)});
      keys.push_back(b);
      adjacency.push_back({a, static_cast<int>(k)});
    }
    const std::vector<int> start = groupByKey(keys, count, adjacency);
    // Subtree sizes from root 0 (iterative depth-first order).
    std::vector<int> parent(count, -1), parentLink(count, -1), order;
    std::vector<char> seen(count, 0);
    std::vector<int> stack{0};
    seen[0] = 1;
    while (!stack.empty()) {
      int x = stack.back();
      stack.pop_back();
      order.push_back(x);
      for (int j = start[x]; j < start[x + 1]; ++j)
        if (const auto [y, k] = adjacency[j]; !seen[y]) {
          seen[y] = 1;
          parent[y] = x;
          parentLink[y] = k;
          stack.push_back(y);
        }
    }
    std::vector<int> size(count, 1);
    for (auto it = order.rbegin(); it != order.rend(); ++it)
      if (parent[*it] >= 0) size[parent[*it]] += size[*it];
    int cut = -1, bestGap = count + 1;
    for (int x = 0; x < count; ++x)
      if (parent[x] >= 0 && std::abs(count - 2 * size[x]) < bestGap) {
        bestGap = std::abs(count - 2 * size[x]);
        cut = x;
      }
    std::pair<Work, Work> halves;
    std::vector<char> side(count, 0);  // 1: in the subtree below `cut`
    if (cut >= 0) {
      std::vector<int> below{cut};
      side[cut] = 1;
      while (!below.empty()) {
        int x = below.back();
        below.pop_back();
        for (int j = start[x]; j < start[x + 1]; ++j)
          if (const int y = adjacency[j].first; !side[y] && y != parent[x]) {
            side[y] = 1;
            below.push_back(y);
          }
      }
    } else {
      // Not connected as a tree (should not happen): split off what the tree does not reach.
      for (int x = 0; x < count; ++x) side[x] = !seen[x];
    }
    for (int i = 0; i < count; ++i) {
      Work& half = side[i] ? halves.second : halves.first;
      half.triangles.push_back(work.triangles[i]);
      half.corners.push_back(work.corners[i]);
    }
    for (size_t k = 0; k < work.tree.size(); ++k) {
      if (cut >= 0 && static_cast<int>(k) == parentLink[cut]) continue;
      const auto& link = graph.links[work.tree[k]];
      int a = localOf[link.a], b = localOf[link.b];
      if (side[a] != side[b]) continue;
      (side[a] ? halves.second : halves.first).tree.push_back(work.tree[k]);
    }
    for (int t : work.triangles) localOf[t] = -1;
    return halves;
  }
};

}  // namespace

// ===========================================================================================================
namespace {

struct Attempt {
  StripsResult result;
  std::vector<double> bandError;  // per band, measured
  std::vector<double> bandSquares; // per band: the sum of the squared distances measured
  std::vector<long> bandSamples;   // per band: how many distances were measured
  std::vector<char> bandFallback; // per band: a part kept the input's triangles (a saddle of the field)
  bool ok = false;
  Error error;
};

struct Inputs {
  const Mesh& surface;
  const EdgeTopology& topology;
  const Segmentation& segmentation;
  const std::vector<char>& flatRegion;
  const std::vector<char>& featureEdge;
  const TriangleTree& surfaceTree;
  const std::vector<Vec3>& surfaceSamples;
  const std::vector<double>& sampleValue;  // field value of each surface sample
  Vec3 axis;                               // a point on the ring's axis (ring centre)
  double maxEdgeLength;                    // no paper triangle edge longer than this
  double splitAbove;                       // a band is split when its measured distance is above this
  double* assemblyMs = nullptr;            // adds the time spent making pieces from the strips, when not null
  // Distances at most this are not needed exactly (0: all are): every decision compares a distance with 0.9
  // of the tolerance or more, so a sample's search may stop at the first triangle within `enough` (an upper
  // bound on its distance, itself at most `enough`). The RMS is then taken over every 32nd sample, measured
  // exactly; and a result whose largest distance is at most `enough` is measured again exactly.
  double enough = 0;
  LoftCache* lofts = nullptr;  // lofts made so far (not null)
  int threads = 1;             // for the parts' lofts and the measure's samples
  StripCache* strips = nullptr;  // the last slicing and what its builds left (null: sliced every time)
};

double millisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// The surface sliced along `field`'s levels: the strip cache's slicing when it has these levels, else sliced
// now (and left in the cache, when there is one).
std::shared_ptr<const Refined> slicingFor(const Inputs& in, const FieldSpec& field) {
  if (in.strips && in.strips->refined && in.strips->levels == field.levels) return in.strips->refined;
  auto sliced = std::make_shared<const Refined>(
      sliceAlongLevels(in.surface, in.topology, field, in.segmentation.regionOfTriangle, in.threads));
  if (in.strips) *in.strips = StripCache{field.levels, sliced, nullptr, {}};
  return sliced;
}

// Builds strips and pieces for one set of levels and measures them.
// `measureBand` (may be null: all) limits the distance measurement to the bands flagged, and without pieces
// also the strips built, unless `buildAll`; `keepPart` (may be null) is passed to buildStrips. A band with a
// positive `settleAt` (may be null) is measured only until its error passes that value: what is decided for
// it (split it into the most parts, or keep its parts above the tolerance) is decided then, and its exact
// error is not needed (it is measured again where it is).
Attempt buildOnce(const Inputs& in, const FieldSpec& field, const StripParams& params, bool withPieces,
                  const std::vector<char>* measureBand = nullptr, const std::vector<char>* keepPart = nullptr,
                  bool buildAll = false, const std::vector<double>* settleAt = nullptr) {
  Attempt attempt;
  StripsResult& result = attempt.result;
  const std::shared_ptr<const Refined> sliced = slicingFor(in, field);
  const Refined& refined = *sliced;
  PartBuild parts = buildStrips(sliced, field, in.flatRegion, in.maxEdgeLength, *in.lofts, keepPart,
                                withPieces || buildAll ? nullptr : measureBand, keepPart ? in.splitAbove : 0,
                                in.threads, in.strips);
  result.fallbackParts = parts.fallbackParts;
  result.keptWindows = parts.keptWindows;
  attempt.bandFallback.assign(std::max(static_cast<int>(field.levels.size()) - 1, 1), 0);
  for (const Strip& strip : parts.strips)
    // A large saddle part, or a loft too long for the sheet: its band is narrowed.
    if (strip.fallback && (strip.triangles.size() > 400 || strip.tooLong)) attempt.bandFallback[strip.band] = 1;
  result.stripCount = static_cast<int>(parts.strips.size());
  // The developable mesh over the refined vertices.
  std::vector<Triangle> triangles;
  std::vector<int> stripOfTriangle;
  for (size_t s = 0; s < parts.strips.size(); ++s)
    for (const Triangle& t : parts.strips[s].triangles) {
      triangles.push_back(t);
      stripOfTriangle.push_back(static_cast<int>(s));
    }
  const std::vector<Vec3>& positions = refined.positions;
  // Measured error per band, both directions.
  const int bandCount = static_cast<int>(field.levels.size()) - 1;
  const int bandSlots = std::max(bandCount, 1);
  // The measure (into `out`, on `threads`: the same result on any number).
  struct Measured {
    std::vector<double> bandError, bandSquares;
    std::vector<long> bandSamples;
    double hausdorff = 0, rms = 0;
  };
  auto measureAll = [&](Measured& out, int threads) {
    out.bandError.assign(bandSlots, 0);
    out.bandSquares.assign(bandSlots, 0);
    out.bandSamples.assign(bandSlots, 0);
    bool anyMeasured = !measureBand || std::find(measureBand->begin(), measureBand->end(), 1) != measureBand->end();
    TriangleTree developableTree(positions, anyMeasured ? triangles : std::vector<Triangle>{}, threads);
    // Whether the refined edge (u, v) runs along a level (or the ring, the first level): a strip border, on
    // both surfaces exactly, so nothing to measure there.
    auto onLevel = [&](int u, int v) {
      const double value = refined.value[u];
      return value == refined.value[v] && std::binary_search(field.levels.begin(), field.levels.end(), value);
    };
    // The measure is cut into runs of work of a fixed size (surface samples, refined triangles, developable
    // triangles), each with its own partial measures, search hint (the nearest triangle of its previous sample:
    // consecutive samples lie close together) and count of samples (with `in.enough`, every 32nd of a run's
    // samples is measured exactly: the RMS). The runs are measured in parallel (in waves, below) and their
    // measures combined in order, so the result is the same whatever the number of threads.
    struct Partial {
      std::vector<double> bandError, bandSquares;
      std::vector<long> bandSamples;
      long count = 0;
      int hint = -1;
    };
    enum class RunKind { SurfaceSamples, RefinedTriangles, DevelopableTriangles };
    struct Run {
      RunKind kind;
      size_t begin, end;
    };
    std::vector<Run> runs;
    if (anyMeasured) {
      constexpr size_t kRunLength = 1024;
      auto addRuns = [&](RunKind kind, size_t total) {
        for (size_t first = 0; first < total; first += kRunLength) runs.push_back({kind, first, std::min(total, first + kRunLength)});
      };
      addRuns(RunKind::SurfaceSamples, in.surfaceSamples.size());
      addRuns(RunKind::RefinedTriangles, refined.triangles.size());
      addRuns(RunKind::DevelopableTriangles, triangles.size());
    }
    // A band whose error has passed its `settleAt`, in this run or in an earlier wave of runs, is not measured
    // further.
    std::vector<char> settledBefore(bandSlots, 0);
    auto settled = [&](const Partial& part, int band) {
      return settleAt && (*settleAt)[band] > 0 && (settledBefore[band] || part.bandError[band] > (*settleAt)[band]);
    };
    auto record = [&](Partial& part, int band, double d, bool exact) {
      part.bandError[band] = std::max(part.bandError[band], d);
      if (exact) {
        part.bandSquares[band] += d * d;
        ++part.bandSamples[band];
      }
    };
    // The distance from a point of the surface (in `band`) to the developable triangles, kept per band.
    auto measureSurfacePoint = [&](Partial& part, const Vec3& p, int band) {
      if (settled(part, band)) return;
      int nearest = -1;
      const bool exact = in.enough <= 0 || part.count++ % 32 == 0;
      double d = developableTree.distance(p, &nearest, part.hint, exact ? 0 : in.enough);
      part.hint = nearest;
      record(part, band, d, exact);
    };
    auto measureRun = [&](const Run& run, Partial& part) {
      part.bandError.assign(bandSlots, 0);
      part.bandSquares.assign(bandSlots, 0);
      part.bandSamples.assign(bandSlots, 0);
      if (run.kind == RunKind::SurfaceSamples) {
        for (size_t i = run.begin; i < run.end; ++i) {
          double v = in.sampleValue[i];
          if (field.period > 0) v = field.levels[0] + std::fmod(std::fmod(v - field.levels[0], field.period) + field.period, field.period);
          int band = static_cast<int>(std::upper_bound(field.levels.begin(), field.levels.end(), v) - field.levels.begin()) - 1;
          band = std::max(0, std::min(bandCount - 1, band));
          if (measureBand && !(*measureBand)[band]) continue;
          measureSurfacePoint(part, in.surfaceSamples[i], band);
        }
      } else if (run.kind == RunKind::RefinedTriangles) {
        // The surface cut along the levels (band-sized pieces of the input's triangles): their centroids and
        // points along their edges. The input's own vertices and centroids alone miss the farthest points where
        // an input triangle is larger than a band (the distance peaks part way along an edge, where a rung
        // passes).
        for (size_t t = run.begin; t < run.end; ++t) {
          int band = refined.band[t];
          if (band < 0 || band >= bandCount) continue;
          if (measureBand && !(*measureBand)[band]) continue;
          const Triangle& tri = refined.triangles[t];
          const Vec3 &a = positions[tri[0]], &b = positions[tri[1]], &c = positions[tri[2]];
          // A triangle no level cut is one of the input's, whose centroid was measured with the samples.
          const bool uncut = refined.parentVertex[tri[0]] >= 0 && refined.parentVertex[tri[1]] >= 0 &&
                             refined.parentVertex[tri[2]] >= 0;
          if (!uncut) measureSurfacePoint(part, (a + b + c) / 3, band);
          for (int k = 0; k < 3; ++k) {
            // Each edge once: from the triangle that runs it upwards (an edge with one triangle lies on the ring
            // or a level, both on the pieces too).
            if (tri[k] > tri[(k + 1) % 3]) continue;
            // An edge along a level (or the ring, the first level) is a strip border: on the pieces exactly.
            if (onLevel(tri[k], tri[(k + 1) % 3])) continue;
            const Vec3& from = positions[tri[k]];
            const Vec3& to = positions[tri[(k + 1) % 3]];
            for (int f = 1; f <= 3; ++f) measureSurfacePoint(part, from + (f / 4.0) * (to - from), band);
          }
        }
      } else {
        // The developable triangles: centroids and points every quarter along each edge, and every eighth where
        // the distance could exceed the split threshold between quarters (a rung's distance to the surface peaks
        // where it passes over an edge of the input, anywhere along it). The distance is 1-Lipschitz and zero at
        // the ends (on the surface), so between samples a and b, δ apart, it stays below (a + b + δ)/2: an eighth
        // point is skipped only when it cannot change a split. A part that keeps its own triangles lies on the
        // surface: nothing to measure there.
        for (size_t t = run.begin; t < run.end; ++t) {
          const Triangle& tri = triangles[t];
          const int strip = stripOfTriangle[t];
          const int band = parts.strips[strip].band;
          if (measureBand && !(*measureBand)[band]) continue;
          if (parts.strips[strip].kept) continue;
          if (settled(part, band)) continue;
          const Vec3 &a = positions[tri[0]], &b = positions[tri[1]], &c = positions[tri[2]];
          // (With `in.enough`, a distance at most that is an upper bound: an eighth point may be measured that
          // exact distances would skip, never one they would take.)
          auto measure = [&](const Vec3& p) {
            const bool exact = in.enough <= 0 || part.count++ % 32 == 0;
            double d = in.surfaceTree.distance(p, &part.hint, part.hint, exact ? 0 : in.enough);
            record(part, band, d, exact);
            return d;
          };
          measure((a + b + c) / 3);
          for (int k = 0; k < 3; ++k) {
            // Each inner edge once; a strip's border edges along a level or the ring lie on the surface.
            if (tri[k] > tri[(k + 1) % 3]) continue;
            if (onLevel(tri[k], tri[(k + 1) % 3])) continue;
            const Vec3& from = positions[tri[k]];
            const Vec3& to = positions[tri[(k + 1) % 3]];
            const double quarter = 0.25 * (to - from).norm();
            double value[5] = {0, 0, 0, 0, 0};
            for (int step = 1; step < 4; ++step) value[step] = measure(from + (step / 4.0) * (to - from));
            for (int step = 0; step < 4; ++step)
              if (0.5 * (value[step] + value[step + 1] + quarter) > in.splitAbove)
                measure(from + ((2 * step + 1) / 8.0) * (to - from));
          }
        }
      }
    };
    // With `settleAt`, the runs go in waves of a fixed number (whatever the thread count), so a band settled in
    // one wave is skipped by the next; without, in one wave (no thread waits for the slowest run of a wave).
    std::vector<Partial> partials(runs.size());
    const int wave = settleAt ? 8 : std::max(1, static_cast<int>(runs.size()));
    for (int first = 0; first < static_cast<int>(runs.size()); first += wave) {
      const int size = std::min(wave, static_cast<int>(runs.size()) - first);
      parallelFor(size, threads, [&](int r) { measureRun(runs[first + r], partials[first + r]); });
      if (settleAt)
        for (int r = first; r < first + size; ++r)
          for (int k = 0; k < bandSlots; ++k)
            if ((*settleAt)[k] > 0 && partials[r].bandError[k] > (*settleAt)[k]) settledBefore[k] = 1;
    }
    for (const Partial& part : partials) {
      for (int k = 0; k < bandSlots; ++k) {
        out.bandError[k] = std::max(out.bandError[k], part.bandError[k]);
        out.bandSquares[k] += part.bandSquares[k];
        out.bandSamples[k] += part.bandSamples[k];
        out.hausdorff = std::max(out.hausdorff, part.bandError[k]);
      }
    }
    {
      double squares = 0;
      long samples = 0;
      for (int k = 0; k < static_cast<int>(out.bandSquares.size()); ++k) squares += out.bandSquares[k], samples += out.bandSamples[k];
      out.rms = samples > 0 ? std::sqrt(squares / samples) : 0;
    }
  };
  // Keeps the measure's results.
  auto take = [&](Measured& measured) {
    attempt.bandError = std::move(measured.bandError);
    attempt.bandSquares = std::move(measured.bandSquares);
    attempt.bandSamples = std::move(measured.bandSamples);
    result.hausdorff = measured.hausdorff;
    result.rms = measured.rms;
  };
  Measured measured;
  result.levels = bandCount;
  if (!withPieces) {
    measureAll(measured, in.threads);
    take(measured);
    attempt.ok = true;
    return attempt;
  }
  // With pieces, the measure runs on a thread of its own beside the assembly (which only reads the same
  // strips, and leaves threads idle while it joins works one by one), joined before its results are taken
  // (and on every return: `measured` outlives the thread).
  std::thread measurer;
  struct Joiner {
    std::thread& thread;
    ~Joiner() {
      if (thread.joinable()) thread.join();
    }
  } joiner{measurer};
  if (!(in.threads > 1 && startThread(measurer, [&]() { measureAll(measured, 1); }))) measureAll(measured, in.threads);
  const auto assemblyStart = std::chrono::steady_clock::now();
  struct AddTime {
    std::chrono::steady_clock::time_point start;
    double* to;
    ~AddTime() {
      if (to) *to += millisecondsSince(start);
    }
  } addAssemblyTime{assemblyStart, in.assemblyMs};
  const FlatEdges topology(triangles, static_cast<int>(positions.size()));
  Graph graph;
  graph.linksOfTriangle.resize(triangles.size());
  graph.links.reserve(topology.edges.size());
  std::vector<int> linkOfEdge(topology.edges.size(), -1);  // per edge of the developable mesh: its link, or −1
  std::vector<std::pair<int, int>> forced;                  // edges cut whatever the tree, ascending
  for (const Strip& strip : parts.strips)
    for (const auto& cut : strip.forcedCuts) forced.push_back({std::min(cut[0], cut[1]), std::max(cut[0], cut[1])});
  std::sort(forced.begin(), forced.end());
  for (size_t e = 0; e < topology.edges.size(); ++e) {
    if (topology.users[e] != 2) continue;
    Graph::Link link;
    link.a = topology.first[e][0];
    link.b = topology.first[e][1];
    link.u = topology.edges[e][0];
    link.v = topology.edges[e][1];
    int sa = stripOfTriangle[link.a], sb = stripOfTriangle[link.b];
    if (sa == sb)
      link.kind = std::binary_search(forced.begin(), forced.end(), std::make_pair(link.u, link.v)) ? 2 : 0;
    else if (parts.strips[sa].region == parts.strips[sb].region)
      link.kind = 1;
    else
      link.kind = 2;
    Vec3 middle = 0.5 * (positions[link.u] + positions[link.v]) - in.axis;
    double horizontal = std::hypot(middle.x(), middle.y());
    link.weight = horizontal > 0 ? 1.0 - middle.y() / horizontal : 1.0;  // 0 at the front, 2 at the back
    link.length = (positions[link.u] - positions[link.v]).norm();
    linkOfEdge[e] = static_cast<int>(graph.links.size());
    graph.linksOfTriangle[link.a].push_back(static_cast<int>(graph.links.size()));
    graph.linksOfTriangle[link.b].push_back(static_cast<int>(graph.links.size()));
    graph.links.push_back(link);
  }
  Sheet sheet{params.sheetWidth - 2 * (params.sheetMargin + params.tabWidth),
              params.sheetHeight - 2 * (params.sheetMargin + params.tabWidth)};
  if (sheet.width <= 0 || sheet.height <= 0) {
    attempt.error = badArgument("the sheet is smaller than its margins and tabs; use a larger sheet or a smaller tab width");
    return attempt;
  }
  PieceBuilder builder{positions, triangles, graph, sheet, std::vector<int>(triangles.size(), -1),
                       std::vector<int>(2 * graph.links.size(), -1), std::vector<int>(triangles.size(), -1)};
  // Each strip's spanning tree (Kruskal over its inner links, cheapest first: cuts land at the back).
  std::vector<Work> works;
  {
    std::vector<std::vector<int>> trianglesOfStrip(parts.strips.size());
    for (size_t t = 0; t < triangles.size(); ++t) trianglesOfStrip[stripOfTriangle[t]].push_back(static_cast<int>(t));
    std::vector<std::vector<int>> linksOfStrip(parts.strips.size());
    for (size_t l = 0; l < graph.links.size(); ++l)
      if (graph.links[l].kind == 0) linksOfStrip[stripOfTriangle[graph.links[l].a]].push_back(static_cast<int>(l));
    DisjointSets forest(static_cast<int>(triangles.size()));  // strips hold disjoint triangles: one forest
    // Each strip on its own (in parallel: a worker's builder has its own scratch): its tree unfolded, then
    // split along tree links until every part of it flattens without overlap and fits. The works come out
    // in the order one stack of every strip gave before (the last strip first, each depth first).
    const int stripCount = static_cast<int>(parts.strips.size());
    std::vector<PieceBuilder> scratch(workerCount(stripCount, in.threads), builder);
    std::vector<std::vector<Work>> worksOfStrip(stripCount);
    std::vector<std::optional<Error>> errorOfStrip(stripCount);
    std::vector<int> byCost(stripCount);  // the largest strips first, as with the parts
    std::iota(byCost.begin(), byCost.end(), 0);
    std::stable_sort(byCost.begin(), byCost.end(),
                     [&](int a, int b) { return trianglesOfStrip[a].size() > trianglesOfStrip[b].size(); });
    parallelForWorkers(stripCount, in.threads, [&](int k, int worker) {
      const int s = byCost[k];
      if (trianglesOfStrip[s].empty()) return;
      PieceBuilder& local = scratch[worker];
      auto& links = linksOfStrip[s];
      std::sort(links.begin(), links.end(),
                [&](int a, int b) { return graph.links[a].weight < graph.links[b].weight; });
      Work work;
      work.triangles = trianglesOfStrip[s];
      for (int l : links)
        if (forest.unite(graph.links[l].a, graph.links[l].b)) work.tree.push_back(l);
      std::vector<Triangle> own;
      own.reserve(work.triangles.size());
      for (size_t i = 0; i < work.triangles.size(); ++i) {
        local.localOf[work.triangles[i]] = static_cast<int>(i);
        own.push_back(triangles[work.triangles[i]]);
      }
      std::vector<std::array<int, 2>> hinges;  // the tree's links as pairs of the strip's own triangles
      hinges.reserve(work.tree.size());
      for (int l : work.tree) hinges.push_back({local.localOf[graph.links[l].a], local.localOf[graph.links[l].b]});
      for (int t : work.triangles) local.localOf[t] = -1;
      work.corners = unfoldAcrossHinges(positions, own, hinges);
      std::vector<Work> pending;
      pending.push_back(std::move(work));
      while (!pending.empty()) {
        Work next = std::move(pending.back());
        pending.pop_back();
        // A work too large for the sheet (most long strips, before they are split) is split without being
        // assembled and checked for overlaps: its corners are the assembly's points, so it would not fit either.
        if (next.triangles.size() > 1) {
          std::vector<Vec2> points;
          points.reserve(3 * next.corners.size());
          for (const auto& c : next.corners) points.insert(points.end(), c.begin(), c.end());
          if (!fitOnSheet(points, local.sheet, nullptr)) {
            auto halves = local.split(next);
            if (!halves.first.triangles.empty() && !halves.second.triangles.empty()) {
              pending.push_back(std::move(halves.first));
              pending.push_back(std::move(halves.second));
              continue;
            }
          }
        }
        Assembled assembled;
        const bool good = local.acceptable(next, &assembled);
        if (good || next.triangles.size() <= 1) {
          if (!good) {
            std::string why = overlapsOrLeaks(assembled) ? " (it is degenerate)" : "";
            errorOfStrip[s] = cannotBuild("a single paper triangle does not fit the sheet" + why + "; use a larger sheet "
                                          "or a finer working resolution");
            return;
          }
          next.rim = local.rimOf(next, assembled);
          worksOfStrip[s].push_back(std::move(next));
          continue;
        }
        auto halves = local.split(next);
        if (halves.first.triangles.empty() || halves.second.triangles.empty()) {
          worksOfStrip[s].push_back(std::move(next));
          continue;
        }
        pending.push_back(std::move(halves.first));
        pending.push_back(std::move(halves.second));
      }
    });
    for (int s = stripCount - 1; s >= 0; --s) {
      if (errorOfStrip[s]) {
        attempt.error = *errorOfStrip[s];
        return attempt;
      }
      for (Work& work : worksOfStrip[s]) works.push_back(std::move(work));
    }
  }
  // Merge neighbouring works through single hinge links while the union stays a simple piece on the sheet.
  {
    std::vector<int> workOf(triangles.size(), -1);
    auto reindex = [&]() {
      for (size_t w = 0; w < works.size(); ++w)
        for (int t : works[w].triangles) workOf[t] = static_cast<int>(w);
    };
    reindex();
    for (const Work& w : works) {
      builder.registerRim(w.rim);
      builder.registerTriangles(w);
    }
    long nextIdentity = 1;
    for (Work& w : works) w.identity = nextIdentity++;
    // Whether work wb joins work wa through the hinge link, changing nothing (both works' hulls made already):
    // 0 no, 1 yes (`joinedRim`, `both`, the hinge's corners and B's rotation set), −1 the rims could not
    // decide (the caller assembles the union). The works' triangles, rims and corners are only read, so tries
    // of different pairs may run side by side.
    struct JoinTest {
      int ta = -1, tb = -1;
      Vec2 au = Vec2::Zero(), av = Vec2::Zero(), bu = Vec2::Zero();
      Eigen::Rotation2Dd rotation{0.0};
      std::vector<Vec2> both;  // the union's hull points
      Rim joinedRim;
    };
    auto testJoin = [&](int wa, int wb, int hinge, JoinTest& test) -> int {
      const auto& link = graph.links[hinge];
      test.ta = workOf[link.a] == wa ? link.a : link.b;
      test.tb = test.ta == link.a ? link.b : link.a;
      if (workOf[test.tb] != wb) return 0;
      const Work& A = works[wa];
      const Work& B = works[wb];
      test.au = builder.cornerOf(A, test.ta, link.u);
      test.av = builder.cornerOf(A, test.ta, link.v);
      test.bu = builder.cornerOf(B, test.tb, link.u);
      const Vec2 bv = builder.cornerOf(B, test.tb, link.v);
      const Vec2 &au = test.au, &av = test.av, &bu = test.bu;
      double angle = std::atan2((av - au).y(), (av - au).x()) - std::atan2((bv - bu).y(), (bv - bu).x());
      test.rotation = Eigen::Rotation2Dd(angle);
      // Cheap test first: the union's convex hull must fit the sheet.
      test.both = A.hull;
      for (const Vec2& p : B.hull) test.both.push_back(au + test.rotation * (p - bu));
      if (!fitOnSheet(test.both, sheet, nullptr)) return 0;
      return builder.spliceRims(A, B, hinge, bu, test.rotation, au, av, workOf, wa, &test.joinedRim);
    };
    // Joins wb into wa as `test` (testJoin's answer `spliced`, not 0) found they join; false when the rims could
    // not decide and the union assembled whole is not acceptable after all.
    auto commitJoin = [&](int wa, int wb, int hinge, JoinTest& test, int spliced) -> bool {
      Work& A = works[wa];
      Work& B = works[wb];
      const auto& link = graph.links[hinge];
      const int tb = test.tb;
      const Vec2 &au = test.au, &av = test.av, &bu = test.bu;
      const Eigen::Rotation2Dd& rotation = test.rotation;
      const std::vector<Vec2>& both = test.both;
      Rim& joinedRim = test.joinedRim;
      // B moved into A's frame, its hinge corners landed exactly on A's so the agreement test joins them.
      auto appendMovedB = [&](Work& into) {
        const size_t first = into.triangles.size();
        into.triangles.insert(into.triangles.end(), B.triangles.begin(), B.triangles.end());
        for (size_t i = 0; i < B.triangles.size(); ++i) {
          std::array<Vec2, 3> c;
          for (int k = 0; k < 3; ++k) c[k] = au + rotation * (B.corners[i][k] - bu);
          into.corners.push_back(c);
        }
        for (size_t i = first; i < into.triangles.size(); ++i)
          if (into.triangles[i] == tb)
            for (int k = 0; k < 3; ++k) {
              if (triangles[tb][k] == link.u) into.corners[i][k] = au;
              if (triangles[tb][k] == link.v) into.corners[i][k] = av;
            }
        into.tree.insert(into.tree.end(), B.tree.begin(), B.tree.end());
        into.tree.push_back(hinge);
        into.hull = convexHull(both);
        builder.registerTriangles(into, first);
      };
      if (spliced < 0) {
        // The rims could not decide: assemble the union and check it whole.
        Work joined = A;
        appendMovedB(joined);
        Assembled assembled;
        if (!builder.acceptable(joined, &assembled)) return false;
        joinedRim = builder.rimOf(joined, assembled);
        A = std::move(joined);
      } else {
        appendMovedB(A);  // in place: the work grows without copying what it had
      }
      A.rim = std::move(joinedRim);
      builder.registerRim(A.rim);
      A.identity = nextIdentity++;
      for (int t : B.triangles) workOf[t] = wa;
      B = Work();
      return true;
    };
    // Joins work wb into work wa through the hinge link when the union flattens as one simple disc that fits
    // the sheet; wb is left empty. Returns whether it joined.
    auto joinThrough = [&](int wa, int wb, int hinge) -> bool {
      for (int w : {wa, wb})
        if (works[w].hull.empty()) works[w].hull = cornerHull(works[w]);
      JoinTest test;
      const int spliced = testJoin(wa, wb, hinge, test);
      return spliced != 0 && commitJoin(wa, wb, hinge, test, spliced);
    };
    std::set<std::array<long, 4>> failed;  // tries already made without success (memoOf below)
    for (int pass = 0; pass < 6; ++pass) {
      // Shared hinge-candidate length per pair of works.
      std::map<std::pair<int, int>, std::vector<int>> shared;
      for (size_t l = 0; l < graph.links.size(); ++l) {
        const auto& link = graph.links[l];
        if (link.kind == 2) continue;
        int wa = workOf[link.a], wb = workOf[link.b];
        if (wa == wb) continue;
        shared[{std::min(wa, wb), std::max(wa, wb)}].push_back(static_cast<int>(l));
      }
      std::vector<std::pair<double, std::pair<int, int>>> order;
      for (const auto& [pair, links] : shared) {
        double length = 0;
        for (int l : links) length += graph.links[l].length;
        order.push_back({length, pair});
      }
      std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
      std::vector<long> startIdentity(works.size());
      for (size_t w = 0; w < works.size(); ++w) startIdentity[w] = works[w].identity;
      std::vector<char> alive(works.size(), 1);
      std::vector<int> redirect(works.size());
      std::iota(redirect.begin(), redirect.end(), 0);
      std::function<int(int)> current = [&](int w) { return redirect[w] == w ? w : redirect[w] = current(redirect[w]); };
      // The hinges to try between works wa and wb of `pair`, in order (reads only).
      auto candidatesOf = [&](const std::pair<int, int>& pair, int wa, int wb) {
        // The hinge: nearest the middle of the shared border, else at either end. Two strips hinged at
        // one point turn apart along their border by the difference of its geodesic curvature on the two sides
        // (the strips meet at a fold): from a middle hinge one half always closes onto the other strip, from
        // the end where the border opens the whole border does.
        const auto& links = shared.find(pair)->second;
        auto middleOf = [&](int l) { return Vec3(0.5 * (positions[graph.links[l].u] + positions[graph.links[l].v])); };
        Vec3 centre = Vec3::Zero();
        for (int l : links) centre += middleOf(l);
        centre /= static_cast<double>(links.size());
        auto farthestFrom = [&](const Vec3& point) {
          return *std::max_element(links.begin(), links.end(), [&](int a, int b) {
            return (middleOf(a) - point).squaredNorm() < (middleOf(b) - point).squaredNorm();
          });
        };
        std::vector<int> candidates;
        {
          const int firstEnd = farthestFrom(centre);
          const int secondEnd = farthestFrom(middleOf(firstEnd));
          auto nearestTo = [&](const Vec3& point) {
            return *std::min_element(links.begin(), links.end(), [&](int a, int b) {
              return (middleOf(a) - point).squaredNorm() < (middleOf(b) - point).squaredNorm();
            });
          };
          const int middle = nearestTo(centre);
          // And the quarter points between the ends (where the border's curvature difference changes sign).
          const Vec3 endA = middleOf(firstEnd), endB = middleOf(secondEnd);
          const int quarter = nearestTo(0.75 * endA + 0.25 * endB), threeQuarters = nearestTo(0.25 * endA + 0.75 * endB);
          for (int l : {middle, firstEnd, secondEnd, quarter, threeQuarters})
            if (std::find(candidates.begin(), candidates.end(), l) == candidates.end()) candidates.push_back(l);
          // A small work (a few triangles of a part that kept the surface's own) may fit only through one
          // particular edge: try every shared edge, up to a dozen.
          if (std::min(works[wa].triangles.size(), works[wb].triangles.size()) <= 24)
            for (int l : links)
              if (candidates.size() < 12 && std::find(candidates.begin(), candidates.end(), l) == candidates.end())
                candidates.push_back(l);
        }
        return candidates;
      };
      // A try is named by the identities of the two works it joins and of the pair's two works at the start of
      // the pass (whose shared links give the hinges tried): the same name, the same try, in any pass. A pair
      // that failed is not tried again until one of those works has changed.
      auto memoOf = [&](const std::pair<int, int>& pair, int wa, int wb) {
        const long a = works[wa].identity, b = works[wb].identity;
        const long first = startIdentity[pair.first], second = startIdentity[pair.second];
        return std::array<long, 4>{std::min(a, b), std::max(a, b), std::min(first, second), std::max(first, second)};
      };
      // On more than one thread the tries of the next pairs in order are made side by side, each against the
      // works as they are (testJoin changes nothing), then taken in order: a pair's guess stands when neither
      // of its works has changed since (an earlier pair of the batch joined into one of them), and is made
      // again here otherwise. Joining itself stays in order, so the pieces are those of one thread.
      struct Guess {
        int wa = -1, wb = -1;
        long identityA = 0, identityB = 0;
        int outcome = 0;  // 0 not guessed, 1 no hinge joins, 2 `hinge` joins (as `test` found), 3 the rims could not decide
        int hinge = -1;
        JoinTest test;
      };
      const bool speculate = in.threads > 1;
      std::vector<Guess> guess(speculate ? order.size() : 0);  // none on one thread (the wasm build)
      constexpr size_t kBatch = 64;
      auto guessFrom = [&](size_t k) {
        std::vector<size_t> batch;
        std::vector<int> hullless;  // the batch's works without their hull yet
        for (size_t g = k; g < order.size() && batch.size() < kBatch; ++g) {
          const auto& pair = order[g].second;
          const int wa = current(pair.first), wb = current(pair.second);
          if (wa == wb || failed.count(memoOf(pair, wa, wb))) continue;
          for (int w : {wa, wb})
            if (works[w].hull.empty() && std::find(hullless.begin(), hullless.end(), w) == hullless.end())
              hullless.push_back(w);
          guess[g] = Guess{wa, wb, works[wa].identity, works[wb].identity, 0, -1, JoinTest{}};
          batch.push_back(g);
        }
        // The hulls the batch's works lack, side by side (each work's own).
        parallelFor(static_cast<int>(hullless.size()), in.threads,
                    [&](int h) { works[hullless[h]].hull = cornerHull(works[hullless[h]]); });
        parallelFor(static_cast<int>(batch.size()), in.threads, [&](int x) {
          Guess& g = guess[batch[x]];
          g.outcome = 1;
          for (int hinge : candidatesOf(order[batch[x]].second, g.wa, g.wb)) {
            const int result = testJoin(g.wa, g.wb, hinge, g.test);
            if (result == 0) continue;
            g.outcome = result > 0 ? 2 : 3;
            g.hinge = hinge;
            break;
          }
          if (g.outcome != 2) g.test = JoinTest();
        });
      };
      bool merged = false;
      for (size_t k = 0; k < order.size(); ++k) {
        const auto& pair = order[k].second;
        int wa = current(pair.first), wb = current(pair.second);
        if (wa == wb) continue;
        const std::array<long, 4> memo = memoOf(pair, wa, wb);
        if (failed.count(memo)) continue;
        if (speculate && guess[k].outcome == 0) guessFrom(k);
        Guess none;
        Guess& g = speculate ? guess[k] : none;
        const bool stands = speculate && g.wa == wa && g.wb == wb && works[wa].identity == g.identityA &&
                            works[wb].identity == g.identityB;
        bool joinedThem = false;
        if (stands && g.outcome == 1) {
          // No hinge joins them.
        } else if (stands && g.outcome == 2 && commitJoin(wa, wb, g.hinge, g.test, 1)) {
          joinedThem = true;
        } else {
          for (int hinge : candidatesOf(pair, wa, wb)) {
            if (!joinThrough(wa, wb, hinge)) continue;
            joinedThem = true;
            break;
          }
        }
        if (joinedThem) {
          alive[wb] = 0;
          redirect[wb] = wa;
          merged = true;
        }
        if (!joinedThem) failed.insert(memo);
      }
      std::vector<Work> survivors;
      for (size_t w = 0; w < works.size(); ++w)
        if (alive[w] && !works[w].triangles.empty()) survivors.push_back(std::move(works[w]));
      works = std::move(survivors);
      reindex();
      if (!merged) break;
    }
    // Small leftovers — a few triangles that no hinge could attach whole, often where a part kept the
    // surface's own triangles around a saddle — are fiddly to cut and glue: each is dissolved when every one
    // of its triangles can join a neighbouring piece through one of its edges (one at a time, so a triangle
    // may hang on one that joined before it). Otherwise it stays as it was.
    {
      auto areaOf = [](const Work& w) {
        double area = 0;
        for (const auto& c : w.corners) {
          const Vec2 u = c[1] - c[0], v = c[2] - c[0];
          area += 0.5 * std::abs(u.x() * v.y() - u.y() * v.x());
        }
        return area;
      };
      std::vector<std::pair<double, int>> small;
      for (size_t w = 0; w < works.size(); ++w) {
        const double area = areaOf(works[w]);
        if (area < params.smallPieceArea && works[w].triangles.size() <= 64) small.push_back({area, static_cast<int>(w)});
      }
      std::sort(small.begin(), small.end());
      works.reserve(works.size() + 1);  // the single-triangle work pushed below never moves the others
      bool dissolvedAny = false;
      for (const auto& [area, f] : small) {
        Work& fragment = works[f];
        if (fragment.triangles.empty()) continue;
        struct Saved {
          int work;
          size_t triangles, corners, tree;
          Rim rim;
          std::vector<Vec2> hull;
          long identity;
        };
        std::vector<Saved> journal;
        // Joins already tried without success, as (triangle, link, the target's identity then): a try depends
        // on nothing else (a neighbour of the triangle that joined the target changed its identity), so it is
        // not made again while the target stays as it was.
        std::vector<std::array<long, 3>> failedJoins;
        std::vector<int> pending = fragment.triangles;
        std::unordered_map<int, std::array<Vec2, 3>> cornersOf;
        for (size_t i = 0; i < fragment.triangles.size(); ++i) cornersOf[fragment.triangles[i]] = fragment.corners[i];
        bool progress = true;
        while (!pending.empty() && progress) {
          progress = false;
          for (size_t p = 0; p < pending.size(); ++p) {
            const int t = pending[p];
            bool attached = false;
            for (int l : graph.linksOfTriangle[t]) {
              const Graph::Link& link = graph.links[l];
              if (link.kind == 2) continue;
              const int other = link.a == t ? link.b : link.a;
              const int target = workOf[other];
              if (target < 0 || target == f || works[target].triangles.empty()) continue;
              const std::array<long, 3> tried{t, l, works[target].identity};
              if (std::find(failedJoins.begin(), failedJoins.end(), tried) != failedJoins.end()) continue;
              // The triangle as a work of its own, at its place in the fragment.
              Work single;
              single.triangles = {t};
              single.corners = {cornersOf[t]};
              single.hull.assign(single.corners[0].begin(), single.corners[0].end());
              for (int k = 0; k < 3; ++k) {
                const int u = triangles[t][k], v = triangles[t][(k + 1) % 3];
                single.rim.point.push_back(single.corners[0][k]);
                single.rim.vertex.push_back(u);
                single.rim.link.push_back(builder.joinableLink(t, u, v));
                single.rim.triangle.push_back(t);
              }
              if (std::none_of(journal.begin(), journal.end(), [&](const Saved& s) { return s.work == target; })) {
                const Work& w = works[target];
                journal.push_back({target, w.triangles.size(), w.corners.size(), w.tree.size(), w.rim, w.hull, w.identity});
              }
              works.push_back(std::move(single));
              const int ws = static_cast<int>(works.size()) - 1;
              workOf[t] = ws;
              attached = joinThrough(target, ws, l);
              works.pop_back();
              if (!attached) {
                workOf[t] = f;
                failedJoins.push_back(tried);
                continue;
              }
              break;
            }
            if (attached) {
              pending.erase(pending.begin() + p);
              --p;
              progress = true;
            }
          }
        }
        if (pending.empty()) {
          fragment = Work();
          dissolvedAny = true;
          continue;
        }
        // Undo: the neighbours shrink back to what they were, the fragment keeps its triangles.
        for (auto it = journal.rbegin(); it != journal.rend(); ++it) {
          Work& w = works[it->work];
          for (size_t i = it->triangles; i < w.triangles.size(); ++i) workOf[w.triangles[i]] = f;
          w.triangles.resize(it->triangles);
          w.corners.resize(it->corners);
          w.tree.resize(it->tree);
          w.rim = std::move(it->rim);
          w.hull = std::move(it->hull);
          w.identity = it->identity;
          builder.registerRim(w.rim);
        }
        builder.registerRim(fragment.rim);
        builder.registerTriangles(fragment);
      }
      if (dissolvedAny) {
        std::vector<Work> survivors;
        for (Work& w : works)
          if (!w.triangles.empty()) survivors.push_back(std::move(w));
        works = std::move(survivors);
        reindex();
      }
    }
  }
  // Final pieces: orient each on the sheet, name it, record which developable edges stayed joined.
  std::vector<Assembled> assembled(works.size());
  std::vector<int> pieceOfTriangle(triangles.size(), -1);
  std::vector<char> joinedLink(graph.links.size(), 0);
  {
    const int workCount = static_cast<int>(works.size());
    std::vector<PieceBuilder> scratch(workerCount(workCount, in.threads), builder);
    parallelForWorkers(workCount, in.threads,
                       [&](int w, int worker) { assembled[w] = scratch[worker].assembled(works[w]); });
  }
  for (size_t w = 0; w < works.size(); ++w) {
    for (int l : assembled[w].joinedLinks) joinedLink[l] = 1;
    for (int t : works[w].triangles) pieceOfTriangle[t] = static_cast<int>(w);
  }
  // Seams: cut links grouped by the pair of pieces and by shared vertices along the cut.
  std::vector<int> seamOfLink(graph.links.size(), -1);
  {
    // The cut links as (piece, piece, link), sorted: grouped by the pair of pieces in order, each group's links
    // ascending.
    std::vector<std::array<int, 3>> cuts;
    for (size_t l = 0; l < graph.links.size(); ++l) {
      if (joinedLink[l]) continue;
      const int pa = pieceOfTriangle[graph.links[l].a], pb = pieceOfTriangle[graph.links[l].b];
      cuts.push_back({std::min(pa, pb), std::max(pa, pb), static_cast<int>(l)});
    }
    std::sort(cuts.begin(), cuts.end());
    std::vector<int> chainOfVertex(positions.size(), -1);  // per vertex: the group's first link at it (−1)
    std::vector<int> seamOfChain;                          // per link of the group that is a chain's root
    int nextSeam = 0;
    for (size_t first = 0; first < cuts.size();) {
      size_t end = first;
      while (end < cuts.size() && cuts[end][0] == cuts[first][0] && cuts[end][1] == cuts[first][1]) ++end;
      const int count = static_cast<int>(end - first);
      auto linkAt = [&](int i) -> const Graph::Link& { return graph.links[cuts[first + i][2]]; };
      DisjointSets chains(count);
      for (int i = 0; i < count; ++i)
        for (int v : {linkAt(i).u, linkAt(i).v}) {
          int& chain = chainOfVertex[v];
          if (chain < 0) chain = i;
          else chains.unite(chain, i);
        }
      seamOfChain.assign(count, -1);
      for (int i = 0; i < count; ++i) {
        int& seam = seamOfChain[chains.find(i)];
        if (seam < 0) {
          seam = nextSeam++;
          Seam record;
          record.id = seam;
          record.pieceA = cuts[first][0];
          record.pieceB = cuts[first][1];
          result.pieces.seams.push_back(record);
        }
        seamOfLink[cuts[first + i][2]] = seam;
        result.pieces.seams[seam].length += linkAt(i).length;
      }
      for (int i = 0; i < count; ++i) chainOfVertex[linkAt(i).u] = chainOfVertex[linkAt(i).v] = -1;
      first = end;
    }
  }
  // Piece records, each turned the way it fits its sheet best.
  std::vector<double> angleOf(works.size(), 0);
  parallelFor(static_cast<int>(works.size()), in.threads,
              [&](int w) { fitOnSheet(assembled[w].positions2d, sheet, &angleOf[w]); });
  for (size_t w = 0; w < works.size(); ++w) {
    Assembled& a = assembled[w];
    Eigen::Rotation2Dd rotation(angleOf[w]);
    Vec2 low(1e300, 1e300);
    for (Vec2& p : a.positions2d) {
      p = rotation * p;
      low = low.cwiseMin(p);
    }
    for (Vec2& p : a.positions2d) p -= low;
    Piece piece;
    int region = parts.strips[stripOfTriangle[works[w].triangles[0]]].region;
    std::string letters;
    for (int r = region;; r = r / 26 - 1) {
      letters.insert(letters.begin(), static_cast<char>('A' + r % 26));
      if (r < 26) break;
    }
    piece.name = letters;  // numbered below within the region
    piece.positions3d = a.positions3d;
    piece.positions2d = a.positions2d;
    piece.triangles = a.triangles;
    if (!a.boundary.empty()) piece.outline = a.boundary[0];
    for (size_t i = 0; i < piece.outline.size(); ++i) {
      int u = a.developableVertex[piece.outline[i]];
      int v = a.developableVertex[piece.outline[(i + 1) % piece.outline.size()]];
      const int edge = topology.edgeIndex(u, v);
      const int link = edge >= 0 ? linkOfEdge[edge] : -1;
      piece.outlineSeam.push_back(link < 0 ? -1 : seamOfLink[link]);
    }
    result.pieces.pieces.push_back(std::move(piece));
  }
  {
    std::map<std::string, int> counter;
    for (Piece& piece : result.pieces.pieces) piece.name += std::to_string(++counter[piece.name]);
  }
  // The developable mesh, compacted.
  {
    std::vector<int> used(positions.size(), -1);
    for (size_t t = 0; t < triangles.size(); ++t) {
      Triangle out;
      for (int k = 0; k < 3; ++k) {
        int v = triangles[t][k];
        if (used[v] < 0) {
          used[v] = result.developable.vertexCount();
          result.developable.positions.push_back(positions[v]);
        }
        out[k] = used[v];
      }
      result.developable.triangles.push_back(out);
    }
    result.pieceOfTriangle = pieceOfTriangle;
  }
  // Strain of the flattening.
  {
    std::vector<double> strain(result.pieces.pieces.size(), 0);
    parallelFor(static_cast<int>(strain.size()), in.threads,
                [&](int p) { strain[p] = checkUnfolding(result.pieces.pieces[p]).maxEdgeError; });
    for (double value : strain) result.maxStrain = std::max(result.maxStrain, value);
  }
  // Feature edges on seams: the length of each feature edge covered by cut or boundary developable edges.
  {
    std::vector<double> covered(in.topology.edges.size(), 0);
    auto parentEdgeOf = [&](int u, int v) {
      int pu = refined.parentVertex[u], pv = refined.parentVertex[v];
      if (pu >= 0 && pv >= 0) return in.topology.edgeIndex(pu, pv);
      int eu = refined.parentEdge[u], ev = refined.parentEdge[v];
      if (eu >= 0 && ev >= 0) return eu == ev ? eu : -1;
      int crossingEdge = eu >= 0 ? eu : ev;
      int vertex = pu >= 0 ? pu : pv;
      const auto& ends = in.topology.edges[crossingEdge];
      return ends[0] == vertex || ends[1] == vertex ? crossingEdge : -1;
    };
    for (size_t e = 0; e < topology.edges.size(); ++e) {
      bool cut = topology.users[e] != 2;
      if (!cut) {
        cut = linkOfEdge[e] < 0 || !joinedLink[linkOfEdge[e]];
      }
      if (!cut) continue;
      int parent = parentEdgeOf(topology.edges[e][0], topology.edges[e][1]);
      if (parent >= 0) covered[parent] += (positions[topology.edges[e][0]] - positions[topology.edges[e][1]]).norm();
    }
    double total = 0, onSeams = 0;
    for (size_t e = 0; e < in.topology.edges.size(); ++e) {
      if (e >= in.featureEdge.size() || !in.featureEdge[e]) continue;
      double length = (in.surface.positions[in.topology.edges[e][0]] - in.surface.positions[in.topology.edges[e][1]]).norm();
      total += length;
      onSeams += std::min(length, covered[e]);
    }
    result.featureEdgesOnSeams = total > 0 ? onSeams / total : 1.0;
  }
  result.pieceCount = static_cast<int>(result.pieces.pieces.size());
  if (measurer.joinable()) measurer.join();
  take(measured);
  attempt.ok = true;
  return attempt;
}

// Levels of a height-like field spaced evenly in arc length across the level sets: the arc length per unit
// of field is (area per unit field) / (length of the level set), both from the coarea formula per triangle.
std::vector<double> evenLevels(const Mesh& surface, const std::vector<double>& value, double low, double high,
                               int bands, double* totalArcLength = nullptr) {
  const int bins = 512;
  std::vector<double> area(bins, 0), gradientArea(bins, 0);
  double span = high - low;
  for (int t = 0; t < surface.triangleCount(); ++t) {
    const Triangle& tri = surface.triangles[t];
    double v[3] = {value[tri[0]], value[tri[1]], value[tri[2]]};
    double tLow = std::min({v[0], v[1], v[2]}), tHigh = std::max({v[0], v[1], v[2]});
    // The gradient of the linear field on the triangle.
    Vec3 p0 = surface.positions[tri[0]], e1 = surface.positions[tri[1]] - p0, e2 = surface.positions[tri[2]] - p0;
    Vec3 normal = e1.cross(e2);
    double doubleArea = normal.norm();
    if (!(doubleArea > 0)) continue;
    Vec3 gradient = ((v[1] - v[0]) * normal.cross(e2) * -1 + (v[2] - v[0]) * normal.cross(e1)) /
                    (doubleArea * doubleArea);
    double g = gradient.norm();
    int b0 = std::max(0, std::min(bins - 1, static_cast<int>((tLow - low) / span * bins)));
    int b1 = std::max(0, std::min(bins - 1, static_cast<int>((tHigh - low) / span * bins)));
    double share = 0.5 * doubleArea / (b1 - b0 + 1);
    for (int b = b0; b <= b1; ++b) {
      area[b] += share;
      gradientArea[b] += share * g;
    }
  }
  std::vector<double> arc(bins + 1, 0);
  for (int b = 0; b < bins; ++b) {
    double perField = gradientArea[b] > 0 ? area[b] / gradientArea[b] : 0;
    arc[b + 1] = arc[b] + perField * span / bins;
  }
  if (totalArcLength) *totalArcLength = arc[bins];
  std::vector<double> levels{low};
  for (int k = 1; k < bands; ++k) {
    double target = arc[bins] * k / bands;
    int b = static_cast<int>(std::lower_bound(arc.begin(), arc.end(), target) - arc.begin());
    b = std::max(1, std::min(bins, b));
    double fraction = arc[b] > arc[b - 1] ? (target - arc[b - 1]) / (arc[b] - arc[b - 1]) : 0;
    double level = low + span * (b - 1 + fraction) / bins;
    if (level > levels.back() + 1e-9 * span && level < high - 1e-9 * span) levels.push_back(level);
  }
  levels.push_back(high);
  return levels;
}

}  // namespace

namespace {

// Splits edges longer than `maxLength` at their midpoints (each triangle into 2, 3 or 4) until none is left,
// so every paper triangle fits well inside the sheet. The surface does not move: new points lie on its
// triangles. Feature flags follow the halves of split feature edges; the opening gains the midpoints of its
// edges.
struct Subdivided {
  Mesh mesh;
  std::vector<char> featureEdge;  // per edge of `mesh`, numbered as edgeTopology() numbers them
  std::vector<int> opening;
  EdgeTopology topology;  // of `mesh`, unless `edges` is set (then of the surface before it was changed)
  std::optional<FlatEdges> edges;  // of `mesh` once it has changed (edgeTopology()'s numbering)
  // The edge of triangle t's side k, the ends of edge e, the number of edges, the edge joining a and b (−1).
  int edgeOf(int t, int k) const { return edges ? edges->edgeOfSide[3 * t + k] : topology.triangleEdges[t][k]; }
  const std::array<int, 2>& ends(int e) const { return edges ? edges->edges[e] : topology.edges[e]; }
  size_t edgeCount() const { return edges ? edges->edges.size() : topology.edges.size(); }
  int edgeIndex(int a, int b) const { return edges ? edges->edgeIndex(a, b) : topology.edgeIndex(a, b); }
  // `mesh` changed: its edges (made as a FlatEdges, the full topology only once, by finish()), and the feature
  // flags carried over by vertex pair.
  void changed(const std::map<std::pair<int, int>, char>& feature) {
    edges.emplace(mesh.triangles, mesh.vertexCount());
    featureEdge.assign(edges->edges.size(), 0);
    for (size_t e = 0; e < edges->edges.size(); ++e)
      if (feature.count({edges->edges[e][0], edges->edges[e][1]})) featureEdge[e] = 1;
  }
  // The full topology of `mesh`, when it changed.
  void finish() {
    if (!edges) return;
    topology = edgeTopology(mesh);
    edges.reset();
  }
};
// `surfaceTopology`: the edge topology of `surface` (made once by the caller, and kept when nothing is split).
Subdivided subdivideLongEdges(const Mesh& surface, EdgeTopology surfaceTopology, const std::vector<char>& featureEdge,
                              const std::vector<int>& opening, double maxLength) {
  Subdivided out;
  out.mesh = surface;
  out.featureEdge = featureEdge;
  out.opening = opening;
  out.topology = std::move(surfaceTopology);
  for (int pass = 0; pass < 32; ++pass) {
    std::vector<int> midpoint(out.edgeCount(), -1);
    bool any = false;
    for (int t = 0; t < out.mesh.triangleCount(); ++t) {
      int longest = -1;
      double longestLength = maxLength;
      for (int k = 0; k < 3; ++k) {
        int e = out.edgeOf(t, k);
        double length = (out.mesh.positions[out.ends(e)[0]] - out.mesh.positions[out.ends(e)[1]]).norm();
        if (length > longestLength) {
          longestLength = length;
          longest = e;
        }
      }
      if (longest >= 0 && midpoint[longest] < 0) {
        midpoint[longest] = out.mesh.vertexCount();
        out.mesh.positions.push_back(0.5 * (out.mesh.positions[out.ends(longest)[0]] +
                                            out.mesh.positions[out.ends(longest)[1]]));
        any = true;
      }
    }
    if (!any) break;
    // Feature flags by vertex pair, carried to the halves.
    std::map<std::pair<int, int>, char> feature;
    for (size_t e = 0; e < out.edgeCount(); ++e)
      if (e < out.featureEdge.size() && out.featureEdge[e]) {
        int a = out.ends(e)[0], b = out.ends(e)[1];
        if (midpoint[e] >= 0) {
          feature[{std::min(a, midpoint[e]), std::max(a, midpoint[e])}] = 1;
          feature[{std::min(b, midpoint[e]), std::max(b, midpoint[e])}] = 1;
        } else {
          feature[{a, b}] = 1;
        }
      }
    std::vector<Triangle> triangles;
    for (int t = 0; t < out.mesh.triangleCount(); ++t) {
      const Triangle& tri = out.mesh.triangles[t];
      int mid[3];
      int count = 0;
      for (int k = 0; k < 3; ++k) {
        mid[k] = midpoint[out.edgeOf(t, k)];
        count += mid[k] >= 0;
      }
      if (count == 0) {
        triangles.push_back(tri);
        continue;
      }
      if (count == 3) {
        triangles.push_back({tri[0], mid[0], mid[2]});
        triangles.push_back({mid[0], tri[1], mid[1]});
        triangles.push_back({mid[2], mid[1], tri[2]});
        triangles.push_back({mid[0], mid[1], mid[2]});
        continue;
      }
      // Rotate so the first split edge is edge 0 (tri[0] → tri[1]).
      int r = 0;
      while (mid[r] < 0) ++r;
      int a = tri[r], b = tri[(r + 1) % 3], c = tri[(r + 2) % 3];
      int mab = mid[r], mbc = mid[(r + 1) % 3], mca = mid[(r + 2) % 3];
      if (count == 1) {
        triangles.push_back({a, mab, c});
        triangles.push_back({mab, b, c});
      } else if (mbc >= 0) {
        triangles.push_back({a, mab, c});
        triangles.push_back({mab, b, mbc});
        triangles.push_back({mab, mbc, c});
      } else {  // ab and ca split
        triangles.push_back({a, mab, mca});
        triangles.push_back({mab, b, c});
        triangles.push_back({mab, c, mca});
      }
    }
    // The opening: insert midpoints of its edges.
    std::vector<int> opening;
    for (size_t i = 0; i < out.opening.size(); ++i) {
      int a = out.opening[i], b = out.opening[(i + 1) % out.opening.size()];
      opening.push_back(a);
      int e = out.edgeIndex(a, b);
      if (e >= 0 && midpoint[e] >= 0) opening.push_back(midpoint[e]);
    }
    out.opening = opening;
    out.mesh.triangles = triangles;
    out.changed(feature);
  }
  return out;
}

// Where the vertical axis through `axis` pierces a triangle (the angle around it winds once around the
// triangle), inserts that point as a vertex (the triangle becomes three): the pole of the angle field, where
// every gore border meets.
void insertPoles(Subdivided& surface, const Vec3& axis) {
  Mesh& mesh = surface.mesh;
  std::map<std::pair<int, int>, char> feature;
  for (size_t e = 0; e < surface.edgeCount(); ++e)
    if (e < surface.featureEdge.size() && surface.featureEdge[e]) feature[{surface.ends(e)[0], surface.ends(e)[1]}] = 1;
  double scale = boundingBox(mesh).diagonal();
  // Per vertex: its angle around the axis, and whether it lies on it.
  const int vertexCount = mesh.vertexCount();
  std::vector<double> angleOf(vertexCount);
  std::vector<char> onAxisOf(vertexCount);
  for (int v = 0; v < vertexCount; ++v) {
    Vec3 d = mesh.positions[v] - axis;
    onAxisOf[v] = std::hypot(d.x(), d.y()) < 1e-9 * scale;
    angleOf[v] = std::atan2(d.y(), d.x());
  }
  std::vector<Triangle> triangles;
  bool changed = false;
  for (const Triangle& t : mesh.triangles) {
    double angle[3];
    bool onAxis = false;
    for (int k = 0; k < 3; ++k) {
      if (onAxisOf[t[k]]) onAxis = true;
      angle[k] = angleOf[t[k]];
    }
    double winding = 0;
    for (int k = 0; k < 3; ++k) winding += std::remainder(angle[(k + 1) % 3] - angle[k], 2 * kPi);
    if (onAxis || std::abs(winding) < kPi) {
      triangles.push_back(t);
      continue;
    }
    // Barycentric coordinates of the axis in the triangle's projection onto the horizontal plane.
    Vec2 a = mesh.positions[t[0]].head<2>(), b = mesh.positions[t[1]].head<2>(), c = mesh.positions[t[2]].head<2>();
    Vec2 p = axis.head<2>();
    auto cross = [](const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); };
    double total = cross(b - a, c - a);
    if (!(std::abs(total) > 0)) {
      triangles.push_back(t);
      continue;
    }
    double wb = cross(p - a, c - a) / total, wc = cross(b - a, p - a) / total, wa = 1 - wb - wc;
    int pole = mesh.vertexCount();
    mesh.positions.push_back(wa * mesh.positions[t[0]] + wb * mesh.positions[t[1]] + wc * mesh.positions[t[2]]);
    for (int k = 0; k < 3; ++k) triangles.push_back({t[k], t[(k + 1) % 3], pole});
    changed = true;
  }
  if (!changed) return;
  mesh.triangles = triangles;
  surface.changed(feature);
}

}  // namespace

Result<StripsResult> developablePieces(const Mesh& inputSurface, const std::vector<int>& inputOpening,
                                       const std::vector<char>& featureEdgeIn, const StripParams& params) {
  if (inputSurface.triangles.empty()) return invalidInput("the surface has no triangles: nothing to make pieces from");
  if (!(params.tolerance > 0)) return badArgument("the tolerance must be positive (for example 2 mm)");
  const auto stageStart = std::chrono::steady_clock::now();
  StripsResult::Phases phases;
  LoftCache lofts;
  const int threads = params.threads > 0 ? params.threads : availableThreads();
  std::vector<char> inputFeatures = featureEdgeIn;
  EdgeTopology inputTopology = edgeTopology(inputSurface);
  if (inputFeatures.size() != inputTopology.edges.size())
    inputFeatures = featureEdges(inputSurface, inputTopology, params.featureAngle);
  // No paper triangle longer than a quarter of the usable sheet: pieces can then always be split to fit.
  double usable = std::min(params.sheetWidth, params.sheetHeight) - 2 * (params.sheetMargin + params.tabWidth);
  if (!(usable > 0))
    return badArgument("the sheet is smaller than its margins and tabs; use a larger sheet or a smaller tab width");
  Subdivided subdivided = subdivideLongEdges(inputSurface, std::move(inputTopology), inputFeatures, inputOpening, usable / 4);
  // The ring's axis: the centre of the opening (or of the surface when there is none).
  Vec3 axis = Vec3::Zero();
  if (!subdivided.opening.empty()) {
    for (int v : subdivided.opening) axis += subdivided.mesh.positions[v];
    axis /= static_cast<double>(subdivided.opening.size());
  } else {
    BoundingBox box = boundingBox(subdivided.mesh);
    axis = 0.5 * (box.min + box.max);
  }
  insertPoles(subdivided, axis);
  subdivided.finish();
  const Mesh& surface = subdivided.mesh;
  const std::vector<int>& opening = subdivided.opening;
  const EdgeTopology& topology = subdivided.topology;  // of `surface`, kept through the subdivision and the poles
  std::vector<char> featureEdge = subdivided.featureEdge;
  SegmentParams segmentParams;
  segmentParams.featureAngle = params.featureAngle;
  segmentParams.minRegionFraction = params.minRegionFraction;
  // The segmentation, and beside it (independent of it) the surface's search tree and its samples (its
  // vertices, then its triangles' centroids) in the order of a curve through space (Morton order of their
  // cells in the surface's box): consecutive samples lie close together, so each one's search starts from the
  // last one's nearest triangle (in the order they are made they jump about the surface).
  Segmentation segmentation;
  std::optional<TriangleTree> treeOfSurface;
  std::vector<Vec3> samples;
  std::vector<int> sampleOrder;
  parallelFor(2, threads, [&](int which) {
    if (which == 0) {
      segmentation = segmentSurface(surface, topology, opening, featureEdge, segmentParams);
      return;
    }
    treeOfSurface.emplace(surface.positions, surface.triangles, 1);
    samples = surface.positions;
    for (int t = 0; t < surface.triangleCount(); ++t) {
      const Triangle& tri = surface.triangles[t];
      samples.push_back((surface.positions[tri[0]] + surface.positions[tri[1]] + surface.positions[tri[2]]) / 3);
    }
    sampleOrder = mortonOrder(samples);
    std::vector<Vec3> ordered(samples.size());
    for (size_t i = 0; i < sampleOrder.size(); ++i) ordered[i] = samples[sampleOrder[i]];
    samples = std::move(ordered);
  });
  const TriangleTree& surfaceTree = *treeOfSurface;
  // Intrinsically flat regions are developable as they are.
  std::vector<char> flatRegion(segmentation.regions, 1);
  {
    const std::vector<double>& defect = segmentation.vertexDefect;
    for (int t = 0; t < surface.triangleCount(); ++t)
      for (int v : surface.triangles[t])
        if (std::abs(defect[v]) > 1e-9) flatRegion[segmentation.regionOfTriangle[t]] = 0;
  }
  // Height field: bands.
  std::vector<double> height(surface.vertexCount());
  for (int v = 0; v < surface.vertexCount(); ++v) height[v] = surface.positions[v].z();
  double ringHeight = std::numeric_limits<double>::infinity();
  for (int v : opening) ringHeight = std::min(ringHeight, height[v]);
  for (int v : opening) height[v] = ringHeight;  // the ring is the first level exactly
  // Values per sample (vertices, then centroids) in the samples' order.
  auto inSampleOrder = [&](const std::vector<double>& values) {
    std::vector<double> ordered(values.size());
    for (size_t i = 0; i < sampleOrder.size(); ++i) ordered[i] = values[sampleOrder[i]];
    return ordered;
  };
  std::vector<double> sampleValue;
  for (int v = 0; v < surface.vertexCount(); ++v) sampleValue.push_back(height[v]);
  for (const Triangle& tri : surface.triangles) sampleValue.push_back((height[tri[0]] + height[tri[1]] + height[tri[2]]) / 3);
  sampleValue = inSampleOrder(sampleValue);
  // Angle around the ring's axis: gores (made below, when gores are built). The axis meets the top of the
  // surface at a pole vertex.
  std::vector<char> pole;
  std::vector<double> angle, sampleAngle;
  auto makeAngleField = [&]() {
    pole.assign(surface.vertexCount(), 0);
    angle.assign(surface.vertexCount(), 0);
    const double scale = boundingBox(surface).diagonal();
    for (int v = 0; v < surface.vertexCount(); ++v) {
      Vec3 d = surface.positions[v] - axis;
      if (std::hypot(d.x(), d.y()) < 1e-9 * scale) pole[v] = 1;
      angle[v] = std::atan2(d.y(), d.x());
    }
    sampleAngle.clear();
    for (const Vec3& p : samples) sampleAngle.push_back(std::atan2(p.y() - axis.y(), p.x() - axis.x()));
  };

  double low = *std::min_element(height.begin(), height.end());
  double high = *std::max_element(height.begin(), height.end());
  // Refines the levels of `field` band by band until the measured error is within `tolerance`, then makes
  // the pieces.
  auto refineAndBuild = [&](FieldSpec field, const std::vector<double>& sampleValues, double span,
                            double tolerance, StripsResult::Phases& phases) -> Result<StripsResult> {
    Inputs inputs{surface, topology, segmentation, flatRegion, featureEdge, surfaceTree, samples, sampleValues, axis, usable / 2,
                  0.9 * tolerance, &phases.assembly, 0.75 * tolerance, &lofts, threads};
    StripCache strips;
    inputs.strips = &strips;
    auto phaseStart = std::chrono::steady_clock::now();
    // Adds the time since the last call (or the start) to `phase`.
    auto lap = [&](double& phase) {
      phase += millisecondsSince(phaseStart);
      phaseStart = std::chrono::steady_clock::now();
    };
    // A result whose largest distance is at most `inputs.enough` holds upper bounds only: its strips (the same,
    // building is deterministic) are measured again, every band and sample exactly.
    auto measureExactlyIfSmall = [&](StripsResult& result, const FieldSpec& built,
                                     const std::vector<char>* keepPart) -> std::optional<Error> {
      if (result.hausdorff > inputs.enough) return std::nullopt;
      Inputs exactly = inputs;
      exactly.enough = 0;
      Attempt measured = buildOnce(exactly, built, params, false, nullptr, keepPart, true);
      if (!measured.ok) return measured.error;
      result.hausdorff = measured.result.hausdorff;
      result.rms = measured.result.rms;
      lap(phases.check);
      return std::nullopt;
    };
    Attempt attempt;
    // Bands keep their measures while their two levels stay; only split bands are built and measured again.
    std::vector<double> knownError, knownSquares;
    std::vector<long> knownSamples;
    std::vector<char> measure(field.levels.size() - 1, 1);
    // No strip narrower than a person can cut and glue: where halving would go below that, the parts still
    // above the tolerance keep the surface's own triangles instead (below).
    const double narrowest = field.period > 0 ? 0 : params.minStripWidth;
    // Per surface triangle: the field's gradient along the surface. A band of gap g is g / |∇φ| wide on the
    // paper there: as wide as its gap where the surface is steep, far wider where it runs nearly level.
    std::vector<double> gradient(surface.triangleCount(), 1.0), fieldLow(surface.triangleCount()), fieldHigh(surface.triangleCount());
    for (int t = 0; t < surface.triangleCount(); ++t) {
      const Triangle& tri = surface.triangles[t];
      const Vec3 e1 = surface.positions[tri[1]] - surface.positions[tri[0]];
      const Vec3 e2 = surface.positions[tri[2]] - surface.positions[tri[0]];
      const double d1 = field.value[tri[1]] - field.value[tri[0]], d2 = field.value[tri[2]] - field.value[tri[0]];
      const Vec3 normal = e1.cross(e2);
      const double twiceArea = normal.norm();
      fieldLow[t] = std::min({field.value[tri[0]], field.value[tri[1]], field.value[tri[2]]});
      fieldHigh[t] = std::max({field.value[tri[0]], field.value[tri[1]], field.value[tri[2]]});
      if (twiceArea <= 0) continue;
      const Vec3 g = (d1 * e2.cross(normal) + d2 * normal.cross(e1)) / (twiceArea * twiceArea);
      gradient[t] = g.norm();
    }
    std::vector<double> steepest;
    auto measureSteepness = [&](const std::vector<double>& levels) {
      steepest.assign(levels.size() - 1, 0.0);
      if (field.period > 0) return;
      for (int t = 0; t < surface.triangleCount(); ++t) {
        int first = static_cast<int>(std::upper_bound(levels.begin(), levels.end(), fieldLow[t]) - levels.begin()) - 1;
        int last = static_cast<int>(std::lower_bound(levels.begin(), levels.end(), fieldHigh[t]) - levels.begin()) - 1;
        first = std::max(0, first);
        last = std::min(static_cast<int>(steepest.size()) - 1, std::max(first, last));
        for (int k = first; k <= last; ++k) steepest[k] = std::max(steepest[k], gradient[t]);
      }
    };
    measureSteepness(field.levels);
    auto splittable = [&](size_t k) {
      const double paperGap = (field.levels[k + 1] - field.levels[k]) / std::max(steepest[k], 1e-9);
      return field.levels[k + 1] - field.levels[k] > 1e-6 * span && paperGap > 2 * narrowest;
    };
    double splitShare = 0;  // the share of the bands that the last round split
    for (int round = 0; round <= params.maxRefinements; ++round) {
      // The last round: the most there may be, or (from params.broadRefinements on) one after a round that split
      // more than a quarter of the bands (see StripParams).
      const bool last = round == params.maxRefinements || (round >= params.broadRefinements && splitShare > 0.25);
      // A band needs measuring only until its fate is known: before the last round, one that can still be split
      // until it must be split; one that cannot, until it is above the tolerance (its parts above it keep the
      // surface's triangles, and it is measured again with every strip built, below).
      std::vector<double> settleAt(measure.size(), 0);
      for (size_t k = 0; k < measure.size(); ++k)
        settleAt[k] = splittable(k) && !last ? 0.9 * tolerance : tolerance;
      attempt = buildOnce(inputs, field, params, false, &measure, nullptr, false, &settleAt);
      if (!attempt.ok) return attempt.error;
      if (knownError.size() == measure.size())
        for (size_t k = 0; k < measure.size(); ++k)
          if (!measure[k]) {
            attempt.bandError[k] = knownError[k];
            attempt.bandSquares[k] = knownSquares[k];
            attempt.bandSamples[k] = knownSamples[k];
          }
      // Split every band whose measured error is above the tolerance (aiming a little inside it).
      std::vector<double> next{field.levels[0]};
      std::vector<double> nextError, nextSquares;
      std::vector<long> nextSamples;
      std::vector<char> nextMeasure;
      bool split = false;
      for (size_t k = 0; k + 1 < field.levels.size(); ++k) {
        // Also narrow the bands that hold a saddle: its part keeps the input's triangles (exact, but cut into
        // many small pieces), so the thinner it is the fewer pieces it costs.
        double gap = field.levels[k + 1] - field.levels[k];
        bool saddle = attempt.bandFallback[k] && gap > span / 256;
        if ((attempt.bandError[k] > 0.9 * tolerance && splittable(k)) || saddle) {
          next.push_back(0.5 * (field.levels[k] + field.levels[k + 1]));
          nextError.insert(nextError.end(), {0.0, 0.0});
          nextSquares.insert(nextSquares.end(), {0.0, 0.0});
          nextSamples.insert(nextSamples.end(), {0, 0});
          nextMeasure.insert(nextMeasure.end(), {1, 1});
          split = true;
        } else {
          nextError.push_back(attempt.bandError[k]);
          nextSquares.push_back(attempt.bandSquares[k]);
          nextSamples.push_back(attempt.bandSamples[k]);
          nextMeasure.push_back(0);
        }
        next.push_back(field.levels[k + 1]);
      }
      if (!split || last) break;
      splitShare = static_cast<double>(next.size() - field.levels.size()) / static_cast<double>(field.levels.size() - 1);
      // A band next to a split one is measured again too: the surface near its border may now be nearest to
      // the new strips beside it.
      {
        const int count = static_cast<int>(nextMeasure.size());
        std::vector<char> widened = nextMeasure;
        for (int k = 0; k < count; ++k) {
          if (!nextMeasure[k]) continue;
          if (k > 0) widened[k - 1] = 1;
          if (k + 1 < count) widened[k + 1] = 1;
          if (field.period > 0) widened[(k + count - 1) % count] = widened[(k + 1) % count] = 1;
        }
        nextMeasure = widened;
      }
      field.levels = next;
      measureSteepness(field.levels);
      knownError = nextError;
      knownSquares = nextSquares;
      knownSamples = nextSamples;
      measure = nextMeasure;
    }
    lap(phases.refinement);
    // The last round measured every band of the levels kept (or carried its measures): the pieces are made
    // once without measuring again (the strips are the same: building is deterministic).
    Attempt measured = std::move(attempt);
    double measuredHausdorff = 0, measuredSquares = 0;
    long measuredCount = 0;
    auto sumMeasured = [&]() {
      measuredHausdorff = measuredSquares = 0;
      measuredCount = 0;
      for (size_t k = 0; k < measured.bandError.size(); ++k) {
        measuredHausdorff = std::max(measuredHausdorff, measured.bandError[k]);
        measuredSquares += measured.bandSquares[k];
        measuredCount += measured.bandSamples[k];
      }
    };
    sumMeasured();
    if (measuredHausdorff > tolerance) {
      // Lofts that splitting their band did not bring within the tolerance (a band part with a long side,
      // such as a tongue ending at a feature line, or a curl narrower than minStripWidth) are lofted again in
      // windows (buildStrips). Which parts: those of the bands above the keep threshold whose strips miss it
      // against their own triangles, found part by part (no measure of the whole); then the pieces are made
      // once with those parts windowed, and the bands above the threshold (whose measures in the refinement
      // may have stopped once past their settling distance) and their neighbours are measured again.
      const int bandCount = static_cast<int>(measured.bandError.size());
      auto withNeighbours = [&](const std::vector<char>& bands) {
        std::vector<char> widened(bandCount, 0);
        for (int k = 0; k < bandCount; ++k) {
          if (!bands[k]) continue;
          for (int near : {k - 1, k, k + 1}) {
            const int wrapped = field.period > 0 ? (near + bandCount) % bandCount : near;
            if (wrapped >= 0 && wrapped < bandCount) widened[wrapped] = 1;
          }
        }
        return widened;
      };
      std::vector<char> badBand(bandCount, 0);
      for (int k = 0; k < bandCount; ++k) badBand[k] = measured.bandError[k] > 0.95 * tolerance;
      // The parts of those bands whose strips miss the threshold, part by part (a part's strips against its own
      // triangles bound their distance to the surface): they are lofted again in windows.
      PartBuild missed = buildStrips(slicingFor(inputs, field), field, flatRegion, inputs.maxEdgeLength, lofts,
                                     nullptr, &badBand, 0, threads, nullptr, 0.95 * tolerance);
      lap(phases.check);
      std::vector<char> keepPart;
      for (int name : missed.missedParts) {
        if (keepPart.size() <= static_cast<size_t>(name)) keepPart.resize(name + 1, 0);
        keepPart[name] = 1;
      }
      // The bands above the threshold (holding the windowed parts, their measures perhaps stopped early) and
      // their neighbours (whose samples may have been nearest to the lofts replaced) are measured again; the
      // other bands keep their measures.
      const std::vector<char> changedBand = withNeighbours(badBand);
      Attempt exact = buildOnce(inputs, field, params, true, &changedBand, &keepPart);
      if (!exact.ok) return exact.error;
      lap(phases.build);
      double exactHausdorff = 0, exactSquares = 0;
      long exactCount = 0;
      for (int k = 0; k < bandCount; ++k) {
        const bool remeasured = changedBand[k];
        exactHausdorff = std::max(exactHausdorff, remeasured ? exact.bandError[k] : measured.bandError[k]);
        exactSquares += remeasured ? exact.bandSquares[k] : measured.bandSquares[k];
        exactCount += remeasured ? exact.bandSamples[k] : measured.bandSamples[k];
      }
      if (!(exactHausdorff < measuredHausdorff)) {
        // Not below the refinement's largest distance, which may be short of the bands' own (their measures
        // stopped once past their settling distance): the bands above the threshold are measured whole, every
        // strip built as the refinement left them, to compare the two exactly and report the one kept.
        Attempt full = buildOnce(inputs, field, params, false, &badBand, nullptr, true);
        if (!full.ok) return full.error;
        lap(phases.check);
        for (int k = 0; k < bandCount; ++k)
          if (badBand[k]) {
            measured.bandError[k] = full.bandError[k];
            measured.bandSquares[k] = full.bandSquares[k];
            measured.bandSamples[k] = full.bandSamples[k];
          }
        sumMeasured();
      }
      if (exactHausdorff < measuredHausdorff) {
        exact.result.hausdorff = exactHausdorff;
        exact.result.rms = exactCount > 0 ? std::sqrt(exactSquares / exactCount) : 0;
        exact.result.tolerance = tolerance;
        if (auto error = measureExactlyIfSmall(exact.result, field, &keepPart)) return *error;
        return exact.result;
      }
    }
    std::vector<char> measureNone(field.levels.size() - 1, 0);
    attempt = buildOnce(inputs, field, params, true, &measureNone);
    if (!attempt.ok) return attempt.error;
    lap(phases.build);
    attempt.result.hausdorff = measuredHausdorff;
    attempt.result.rms = measuredCount > 0 ? std::sqrt(measuredSquares / measuredCount) : 0;
    attempt.result.tolerance = tolerance;
    if (auto error = measureExactlyIfSmall(attempt.result, field, nullptr)) return *error;
    return attempt.result;
  };
  double radius = std::sqrt(surfaceArea(surface) / (4 * kPi));  // of a sphere of the same area
  auto bands = [&](double tolerance, StripsResult::Phases& phases) -> Result<StripsResult> {
    FieldSpec field;
    field.value = height;
    if (!(high > low)) {
      field.levels = {low, low + 1};
    } else {
      // First spacing from the sagitta bound w = √(8Rε).
      double width = std::sqrt(8 * radius * tolerance);
      double arcLength = 0;
      evenLevels(surface, height, low, high, 1, &arcLength);
      int count = std::max(1, static_cast<int>(std::ceil(arcLength / (1.2 * width))));
      field.levels = evenLevels(surface, height, low, high, count);
    }
    auto result = refineAndBuild(field, sampleValue, std::max(high - low, 1e-12), tolerance, phases);
    if (result.ok()) result->modeUsed = "bands";
    return result;
  };
  auto gores = [&](double tolerance, StripsResult::Phases& phases) -> Result<StripsResult> {
    FieldSpec field;
    field.value = angle;
    field.period = 2 * kPi;
    field.pole = pole;
    double widest = 0;
    for (const Vec3& p : surface.positions) widest = std::max(widest, std::hypot(p.x() - axis.x(), p.y() - axis.y()));
    double width = std::sqrt(8 * std::max(radius, widest) * tolerance);
    int count = std::max(3, static_cast<int>(std::ceil(2 * kPi * widest / (1.2 * width))));
    const double back = -kPi / 2;  // the first gore border at the back (−Y)
    for (int k = 0; k <= count; ++k) field.levels.push_back(back + 2 * kPi * k / count);
    auto result = refineAndBuild(field, sampleAngle, 2 * kPi, tolerance, phases);
    if (result.ok()) result->modeUsed = "gores";
    return result;
  };
  // Geodesic distance from the ring: level sets evenly spaced on the paper everywhere (|∇φ| = 1), also where
  // the surface runs nearly level (a flared skirt by the ring, a flat top), where height bands widen on the
  // paper without bound.
  std::vector<double> ringDistance;
  auto geodesic = [&](double tolerance, StripsResult::Phases& phases) -> Result<StripsResult> {
    if (ringDistance.empty()) {
      std::vector<int> sources = opening;
      if (sources.empty())
        sources.push_back(static_cast<int>(std::min_element(height.begin(), height.end()) - height.begin()));
      auto distance = geodesicDistance(surface, sources);
      if (!distance.ok()) return distance.error();
      ringDistance = std::move(*distance);
    }
    FieldSpec field;
    field.value = ringDistance;
    std::vector<double> sampleValues = ringDistance;
    for (const Triangle& tri : surface.triangles)
      sampleValues.push_back((ringDistance[tri[0]] + ringDistance[tri[1]] + ringDistance[tri[2]]) / 3);
    sampleValues = inSampleOrder(sampleValues);
    const double farthest = *std::max_element(ringDistance.begin(), ringDistance.end());
    if (!(farthest > 0)) {
      field.levels = {0, 1};
    } else {
      double width = std::sqrt(8 * radius * tolerance);
      int count = std::max(1, static_cast<int>(std::ceil(farthest / (1.2 * width))));
      field.levels = evenLevels(surface, ringDistance, 0, farthest, count);
    }
    auto result = refineAndBuild(field, sampleValues, std::max(farthest, 1e-12), tolerance, phases);
    if (result.ok()) result->modeUsed = "geodesic";
    return result;
  };
  // Fewer pieces first, then the smaller distance.
  auto better = [](const StripsResult& a, const StripsResult& b) {
    if (a.pieceCount != b.pieceCount) return a.pieceCount < b.pieceCount;
    return a.hausdorff < b.hausdorff;
  };
  // Gores follow the angle around the ring's axis, which is a good field only where the surface faces away
  // from the axis: where it turns back (a head beside the body, a leg, a box's inward-bent corner) the angle
  // field folds over itself, its saddles keep the model's triangles, and bands have won on every such mesh
  // of the testdata. Auto builds gores only when at least 95% of the area faces outward (capsule and Duck
  // 97–100%: gores win there; spot, penguin, koala, fandisk and the boxes 82–92%: bands win).
  bool goresMayServe = true;
  {
    double outward = 0, total = 0;
    for (const Triangle& tri : surface.triangles) {
      const Vec3 &a = surface.positions[tri[0]], &b = surface.positions[tri[1]], &c = surface.positions[tri[2]];
      const Vec3 normal = (b - a).cross(c - a);  // twice the area
      const Vec3 radial = (a + b + c) / 3 - axis;
      total += normal.norm();
      if (normal.x() * radial.x() + normal.y() * radial.y() > 0) outward += normal.norm();
    }
    goresMayServe = total > 0 && outward >= 0.95 * total;
  }
  if ((params.mode == StripMode::Auto && goresMayServe) || params.mode == StripMode::Gores) makeAngleField();
  StripsResult best;
  bool haveBest = false;
  double tolerance = params.tolerance;
  phases.setup = millisecondsSince(stageStart);
  for (int budgetRound = 0; budgetRound < 6; ++budgetRound) {
    std::vector<StripsResult> candidates;
    const bool automatic = params.mode == StripMode::Auto;
    const bool withBands = automatic || params.mode == StripMode::Bands;
    const bool withGores = (automatic && goresMayServe) || params.mode == StripMode::Gores;
    // Bands and gores are independent: made side by side when both are tried (each its own phases).
    std::optional<Result<StripsResult>> made[2];
    StripsResult::Phases phasesOf[2];
    parallelFor(2, withBands && withGores ? threads : 1, [&](int which) {
      if (which == 0 && withBands) made[0] = bands(tolerance, phasesOf[0]);
      if (which == 1 && withGores) made[1] = gores(tolerance, phasesOf[1]);
    });
    for (int which = 0; which < 2; ++which) {
      if (!made[which]) continue;
      if (!made[which]->ok()) return made[which]->error();
      candidates.push_back(std::move(**made[which]));
      phases.refinement += phasesOf[which].refinement;
      phases.check += phasesOf[which].check;
      phases.build += phasesOf[which].build;
      phases.assembly += phasesOf[which].assembly;
    }
    // Auto leaves the ring-distance field out: on the testdata meshes it gave more pieces than bands on two
    // of three organic models (koala 1009 against 609) at three to nine times the time; it is there to ask for.
    if (params.mode == StripMode::Geodesic) {
      auto result = geodesic(tolerance, phases);
      if (!result.ok()) return result.error();
      candidates.push_back(std::move(*result));
    }
    for (auto& candidate : candidates)
      if (!haveBest || better(candidate, best)) {
        best = std::move(candidate);
        haveBest = true;
      }
    if (params.pieceBudget <= 0 || best.pieceCount <= params.pieceBudget) break;
    tolerance *= 1.6;  // fewer, wider strips for the budget
  }
  if (params.pieceBudget > 0 && best.pieceCount > params.pieceBudget)
    best.notes.push_back("the piece budget of " + std::to_string(params.pieceBudget) + " could not be met: " +
                         std::to_string(best.pieceCount) + " pieces at a tolerance of " +
                         std::to_string(best.tolerance * 1000) + " mm; the sheet size limits how large a piece can be");
  if (best.hausdorff > best.tolerance)
    best.notes.push_back("the measured distance " + std::to_string(best.hausdorff * 1000) +
                         " mm is above the tolerance of " + std::to_string(best.tolerance * 1000) + " mm");
  if (best.fallbackParts > 0)
    best.notes.push_back(std::to_string(best.fallbackParts) + " part(s) around saddles of the " +
                         (best.modeUsed == "gores" ? "angle" : best.modeUsed == "geodesic" ? "ring-distance" : "height") +
                         " field keep the model's own triangles (more seams there)");
  if (best.keptWindows > 0)
    best.notes.push_back(std::to_string(best.keptWindows) + " short stretch(es) of strips where the surface curves too "
                         "tightly for a loft within the tolerance keep the model's own triangles (small, jagged pieces "
                         "there); a larger tolerance (--tolerance, Pieces panel) lofts more of them");
  // The final builds' time includes the assembly, which is counted on its own.
  phases.build = std::max(0.0, phases.build - phases.assembly);
  best.phasesMs = phases;
  return best;
}

nlohmann::json toJson(const StripsResult& result) {
  nlohmann::json json;
  json["pieces"] = result.pieceCount;
  json["strips"] = result.stripCount;
  json["levels"] = result.levels;
  json["mode"] = result.modeUsed;
  json["tolerance_mm"] = result.tolerance * 1000;
  json["hausdorff_mm"] = result.hausdorff * 1000;
  json["rms_mm"] = result.rms * 1000;
  json["max_strain"] = result.maxStrain;
  json["feature_edges_on_seams"] = result.featureEdgesOnSeams;
  json["notes"] = result.notes;
  return json;
}

}  // namespace sky
