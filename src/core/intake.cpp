#include "core/intake.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numeric>

namespace sky {
namespace {

// How many places of a kind (non-manifold vertices, edges) the report names.
constexpr std::size_t kPlacesNamed = 3;

// " at (x, y, z)" or " at (…), (…) and 2 more", in file units with 6 significant digits.
std::string placesText(const std::vector<Vec3>& places, int count) {
  std::string text;
  for (std::size_t i = 0; i < places.size(); ++i) {
    char point[96];
    std::snprintf(point, sizeof point, "(%.6g, %.6g, %.6g)", places[i].x(), places[i].y(), places[i].z());
    text += (i == 0 ? " at " : i + 1 == places.size() && static_cast<int>(places.size()) == count ? " and " : ", ") +
            std::string(point);
  }
  if (count > static_cast<int>(places.size())) text += " and " + std::to_string(count - static_cast<int>(places.size())) + " more";
  return text;
}

// ---- welding ----

std::uint64_t hashCell(std::int64_t x, std::int64_t y, std::int64_t z) {
  std::uint64_t h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull;
  h ^= static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
  h ^= static_cast<std::uint64_t>(z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
  return h ^ (h >> 31);
}

// Maps every used vertex to a representative within `tolerance` (the first one met, in file order).
// A spatial hash of cells 8 × tolerance wide: a point's tolerance box touches one cell per axis most of the
// time, two at most. The table holds only vertex indices (a cell's key is recomputed from its first vertex),
// so it stays small enough for the cache; each cell chains its vertices through `nextInCell`.
std::vector<int> weldVertices(const std::vector<Vec3>& positions, const std::vector<char>& used, const Vec3& origin,
                              double tolerance) {
  const int count = static_cast<int>(positions.size());
  std::vector<int> representative(count, -1), nextInCell(count, -1);
  std::size_t capacity = 16;
  while (capacity < 2 * static_cast<std::size_t>(count)) capacity *= 2;
  const std::size_t mask = capacity - 1;
  std::vector<int> table(capacity, -1);
  // Exact welding (tolerance 0) uses cells of the coordinates' bit patterns.
  const bool exact = !(tolerance > 0);
  const double cell = exact ? 1 : 8 * tolerance;
  auto cellOf = [&](double coordinate, int axis) -> std::int64_t {
    if (exact) {
      std::int64_t bits;
      const double normalized = coordinate + 0.0;  // -0.0 and 0.0 weld
      std::memcpy(&bits, &normalized, 8);
      return bits;
    }
    return static_cast<std::int64_t>(std::floor((coordinate - origin[axis]) / cell));
  };
  auto cellKey = [&](int v) {
    const Vec3& p = positions[v];
    return std::array<std::int64_t, 3>{cellOf(p.x(), 0), cellOf(p.y(), 1), cellOf(p.z(), 2)};
  };
  // The slot of a cell: its chain head, or the empty slot where it would go.
  auto slotOf = [&](const std::array<std::int64_t, 3>& key) {
    std::size_t slot = hashCell(key[0], key[1], key[2]) & mask;
    while (table[slot] >= 0 && cellKey(table[slot]) != key) slot = (slot + 1) & mask;
    return slot;
  };
  const double toleranceSquared = tolerance * tolerance;
  for (int v = 0; v < count; ++v) {
    if (!used[v]) continue;
    const Vec3& p = positions[v];
    const std::array<std::int64_t, 3> home = cellKey(v);
    int found = -1;
    if (exact) {
      const std::size_t slot = slotOf(home);
      if (table[slot] >= 0) found = table[slot];
    } else {
      std::int64_t low[3], high[3];
      for (int axis = 0; axis < 3; ++axis) {
        low[axis] = cellOf(p[axis] - tolerance, axis);
        high[axis] = cellOf(p[axis] + tolerance, axis);
      }
      for (std::int64_t x = low[0]; x <= high[0] && found < 0; ++x)
        for (std::int64_t y = low[1]; y <= high[1] && found < 0; ++y)
          for (std::int64_t z = low[2]; z <= high[2] && found < 0; ++z)
            for (int candidate = table[slotOf({x, y, z})]; candidate >= 0; candidate = nextInCell[candidate])
              if ((positions[candidate] - p).squaredNorm() <= toleranceSquared) {
                found = candidate;
                break;
              }
    }
    if (found >= 0) {
      representative[v] = found;
      continue;
    }
    representative[v] = v;
    if (!exact) {  // exact cells keep only their first vertex: every later one welds to it
      const std::size_t slot = slotOf(home);
      nextInCell[v] = table[slot];
      table[slot] = v;
    } else {
      table[slotOf(home)] = v;
    }
  }
  return representative;
}

// ---- topology of a triangle mesh, built with counting sorts (no per-vertex containers) ----

struct Topology {
  // Half-edge h = 3 t + k runs from triangles[t][k] to triangles[t][(k + 1) % 3].
  std::vector<int> edgeOfHalfedge;
  std::vector<int> edgeStart;       // half-edges of edge e: halfedgesByEdge[edgeStart[e] .. edgeStart[e + 1])
  std::vector<int> halfedgesByEdge;
  int edgeCount() const { return static_cast<int>(edgeStart.size()) - 1; }
  int valence(int edge) const { return edgeStart[edge + 1] - edgeStart[edge]; }
};

Topology buildTopology(const Mesh& mesh) {
  const int vertexCount = mesh.vertexCount();
  const int halfedgeCount = 3 * mesh.triangleCount();
  // Counting sort of the half-edges by their smaller vertex; each bucket holds (larger vertex, half-edge).
  std::vector<int> bucketStart(vertexCount + 2, 0);
  for (const Triangle& f : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++bucketStart[std::min(f[k], f[(k + 1) % 3]) + 2];
  std::partial_sum(bucketStart.begin(), bucketStart.end(), bucketStart.begin());
  std::vector<std::pair<int, int>> bucket(halfedgeCount);
  for (int t = 0; t < mesh.triangleCount(); ++t) {
    const Triangle& f = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const int a = f[k], b = f[(k + 1) % 3];
      bucket[bucketStart[std::min(a, b) + 1]++] = {std::max(a, b), 3 * t + k};
    }
  }
  // Within a bucket (a handful of half-edges), order by the larger vertex; equal runs are one edge.
  Topology topology;
  topology.edgeOfHalfedge.assign(halfedgeCount, -1);
  topology.halfedgesByEdge.resize(halfedgeCount);
  topology.edgeStart.reserve(halfedgeCount / 2 + 2);
  int written = 0;
  for (int v = 0; v < vertexCount; ++v) {
    auto first = bucket.begin() + bucketStart[v], last = bucket.begin() + bucketStart[v + 1];
    for (auto i = first + 1; i < last; ++i)  // insertion sort: buckets are tiny
      for (auto j = i; j > first && *j < *(j - 1); --j) std::iter_swap(j, j - 1);
    for (auto it = first; it != last;) {
      const int other = it->first;
      const int edge = static_cast<int>(topology.edgeStart.size());
      topology.edgeStart.push_back(written);
      for (; it != last && it->first == other; ++it) {
        topology.edgeOfHalfedge[it->second] = edge;
        topology.halfedgesByEdge[written++] = it->second;
      }
    }
  }
  topology.edgeStart.push_back(written);
  return topology;
}

// Connected parts through shared edges; returns the count and fills the part of each triangle.
int labelComponents(const Mesh& mesh, const Topology& topology, std::vector<int>& componentOf) {
  componentOf.assign(mesh.triangles.size(), -1);
  int count = 0;
  std::vector<int> stack;
  for (int seed = 0; seed < mesh.triangleCount(); ++seed) {
    if (componentOf[seed] >= 0) continue;
    componentOf[seed] = count;
    stack.push_back(seed);
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const int edge = topology.edgeOfHalfedge[3 * t + k];
        for (int i = topology.edgeStart[edge]; i < topology.edgeStart[edge + 1]; ++i) {
          const int neighbour = topology.halfedgesByEdge[i] / 3;
          if (componentOf[neighbour] < 0) {
            componentOf[neighbour] = count;
            stack.push_back(neighbour);
          }
        }
      }
    }
    ++count;
  }
  return count;
}

// Union-find for fans around vertices.
int findRoot(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

double signedVolumeOf(const Mesh& mesh, const std::vector<int>& triangles, const Vec3& reference) {
  double volume = 0;
  for (int t : triangles) {
    const Triangle& f = mesh.triangles[t];
    volume += (mesh.positions[f[0]] - reference).dot((mesh.positions[f[1]] - reference).cross(mesh.positions[f[2]] - reference));
  }
  return volume / 6;
}

// ---- the up axis ----

struct Direction {
  const char* name;
  int axis;
  double sign;
};
constexpr Direction kDirections[] = {{"+y", 1, 1}, {"+z", 2, 1}, {"+x", 0, 1}, {"-y", 1, -1}, {"-z", 2, -1}, {"-x", 0, -1}};

double cross2(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// How steadily the model stands when `up` points up: the distance from its centre of mass (projected on the
// ground) to the edge of the support polygon (the convex hull of its lowest points), relative to its size;
// negative when it would tip over. This is the guess for formats without an up convention.
double standingScore(const Mesh& mesh, const Vec3& centre, const Direction& up, const BoundingBox& box) {
  const int axis = up.axis, u = (axis + 1) % 3, v = (axis + 2) % 3;
  const double height = box.extent()[axis];
  const double lowest = up.sign > 0 ? box.min[axis] : -box.max[axis];
  const double slab = 0.01 * height;
  std::vector<Vec2> support;
  for (const Vec3& p : mesh.positions)
    if (up.sign * p[axis] <= lowest + slab) support.emplace_back(p[u], p[v]);
  if (support.size() < 3) return -1;
  std::sort(support.begin(), support.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y();
  });
  // Andrew's monotone chain.
  std::vector<Vec2> hull(2 * support.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < support.size(); ++i) {
    while (k >= 2 && cross2(hull[k - 2], hull[k - 1], support[i]) <= 0) --k;
    hull[k++] = support[i];
  }
  for (std::size_t i = support.size() - 1, lower = k + 1; i > 0; --i) {
    while (k >= lower && cross2(hull[k - 2], hull[k - 1], support[i - 1]) <= 0) --k;
    hull[k++] = support[i - 1];
  }
  hull.resize(k > 1 ? k - 1 : k);
  if (hull.size() < 3) return -1;
  const Vec2 point(centre[u], centre[v]);
  double margin = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vec2& a = hull[i];
    const Vec2& b = hull[(i + 1) % hull.size()];
    const double length = (b - a).norm();
    if (length > 0) margin = std::min(margin, cross2(a, b, point) / length);
  }
  const double size = std::sqrt(box.extent()[u] * box.extent()[v]);
  return size > 0 ? margin / size : -1;
}

std::string guessUp(const Mesh& mesh, const std::string& format, bool closed, const BoundingBox& box,
                    std::vector<std::string>& warnings, std::string& basis) {
  basis = "file";
  if (format == "gltf" || format == "glb") return "+y";  // the glTF specification: +Y is up
  // Centre of mass: of the solid when closed, of the surface otherwise.
  Vec3 centre = Vec3::Zero();
  double weight = 0;
  const Vec3 reference = 0.5 * (box.min + box.max);
  for (const Triangle& f : mesh.triangles) {
    const Vec3 a = mesh.positions[f[0]] - reference, b = mesh.positions[f[1]] - reference,
               c = mesh.positions[f[2]] - reference;
    const double w = closed ? a.dot(b.cross(c)) : (b - a).cross(c - a).norm();
    centre += w * (closed ? (a + b + c) / 4 : (a + b + c) / 3);
    weight += w;
  }
  centre = weight != 0 ? Vec3(reference + centre / weight) : reference;
  // Exporters' habits decide near-ties: STL comes from CAD and printers (+Z up), the rest mostly +Y.
  const std::string convention = format == "stl" ? "+z" : "+y";
  const Direction* best = nullptr;
  double bestScore = -std::numeric_limits<double>::infinity(), conventionScore = bestScore;
  double scores[6];
  for (int d = 0; d < 6; ++d) {
    const Direction& direction = kDirections[d];
    const double score = scores[d] = standingScore(mesh, centre, direction, box);
    if (direction.name == convention) conventionScore = score;
    if (score > bestScore) {
      bestScore = score;
      best = &direction;
    }
  }
  // Within 10% of the best, the convention wins (a cube stands equally on every face).
  const bool shapeDecides = best && bestScore > 0 && (best->name == convention || conventionScore < 0.9 * bestScore);
  // The shape decided only if no other axis stands within those 10% (a cube's +y wins its tie by habit; a
  // capsule's two ends tie, but on one axis).
  double otherAxis = -std::numeric_limits<double>::infinity();
  for (int d = 0; d < 6 && best; ++d)
    if (kDirections[d].axis != best->axis) otherAxis = std::max(otherAxis, scores[d]);
  basis = shapeDecides && otherAxis < 0.9 * bestScore ? "shape" : "convention";
  if (!shapeDecides || (basis == "convention" && best->name == convention)) {
    warnings.push_back("up axis guessed as " + convention + ": the usual one for ." + format +
                       " files (the shape does not stand clearly on one side); choose another up axis (Up in the Model panel, --up on the command line) if it "
                       "lies on its side");
    return convention;
  }
  warnings.push_back(std::string("up axis guessed as ") + best->name +
                     " from how the model stands (the file does not say); choose another up axis (Up in the Model panel, --up on the command line) if that is wrong");
  return best->name;
}

std::string count(int n, const char* singular, const char* plural) {
  return std::to_string(n) + " " + (n == 1 ? singular : plural);
}

}  // namespace

Result<IntakeResult> intake(const RawModel& raw, const IntakeParams& params) {
  const Mesh& input = raw.mesh;
  IntakeResult result;
  IntakeReport& report = result.report;
  report.format = raw.format;
  report.fileVertices = raw.fileVertices;
  report.filePolygons = raw.filePolygons;
  report.inputTriangles = input.triangleCount();
  report.warnings = raw.warnings;
  if (input.triangles.empty())
    return invalidInput(input.positions.empty()
                            ? "the file holds no geometry: no vertices and no faces; export the model with its mesh"
                            : "the file has " + std::to_string(input.positions.size()) +
                                  " vertices but no faces (a point cloud?); a lantern needs a surface — export "
                                  "the mesh with its faces, or reconstruct a surface first (e.g. in MeshLab)");
  if (!(params.weldTolerance >= 0) || !std::isfinite(params.weldTolerance))
    return badArgument("the weld tolerance must be a non-negative number");

  // Which vertices the faces use; they must exist and be finite.
  const int inputVertices = input.vertexCount();
  std::vector<char> used(inputVertices, 0);
  for (int t = 0; t < input.triangleCount(); ++t)
    for (int corner : input.triangles[t]) {
      if (corner < 0 || corner >= inputVertices)
        return invalidInput("face " + std::to_string(t) + " refers to vertex " + std::to_string(corner) +
                            " of " + std::to_string(inputVertices) + "; the model is corrupt — export it again");
      if (!used[corner] && !input.positions[corner].allFinite())
        return invalidInput("vertex " + std::to_string(corner) + " has a non-finite coordinate (NaN or infinity); "
                            "the model is corrupt — repair it and export it again");
      used[corner] = 1;
    }
  BoundingBox inputBox;
  inputBox.min = Vec3::Constant(std::numeric_limits<double>::infinity());
  inputBox.max = -inputBox.min;
  for (int v = 0; v < inputVertices; ++v)
    if (used[v]) {
      inputBox.min = inputBox.min.cwiseMin(input.positions[v]);
      inputBox.max = inputBox.max.cwiseMax(input.positions[v]);
    }
  const double diagonal = inputBox.diagonal();
  if (!std::isfinite(diagonal))
    return invalidInput("the model is too large to measure (its size overflows); scale it down and export again");
  if (!(diagonal > 0))
    return invalidInput("every face of the model collapses to a single point; there is no surface to build from");

  // Weld, then drop faces that collapsed, have no area, or repeat another face. The tolerance follows the
  // mesh's own scale of detail, its mean edge length, not its size: the Newell teapot's patches meet 1e-5
  // apart (8e-7 of its diagonal, 1.3e-5 of its mean edge), a crack a diagonal-relative 1e-6 left open; real
  // detail lies an edge length apart, a thousand times the default tolerance.
  double edgeSum = 0;
  for (const Triangle& f : input.triangles)
    for (int k = 0; k < 3; ++k) edgeSum += (input.positions[f[k]] - input.positions[f[(k + 1) % 3]]).norm();
  const double meanEdge = edgeSum / (3.0 * input.triangleCount());
  const double tolerance = params.weldTolerance * meanEdge;
  report.weldDistance = tolerance;
  // Faces flatter than this are dropped (a diagonal-relative 1e-6 as before: a larger weld tolerance must not
  // turn thin but real triangles into holes).
  const double flatHeight = std::min(tolerance, 1e-6 * diagonal);
  const std::vector<int> representative = weldVertices(input.positions, used, inputBox.min, tolerance);
  std::vector<Triangle> kept;
  kept.reserve(input.triangles.size());
  for (const Triangle& f : input.triangles) {
    Triangle w{representative[f[0]], representative[f[1]], representative[f[2]]};
    if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) {
      ++report.degenerateDropped;
      continue;
    }
    const Vec3 &a = input.positions[w[0]], &b = input.positions[w[1]], &c = input.positions[w[2]];
    const double twiceArea = (b - a).cross(c - a).norm();
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    if (!(twiceArea > flatHeight * longest) || twiceArea == 0) {  // its height is below flatHeight
      ++report.degenerateDropped;
      continue;
    }
    kept.push_back(w);
  }
  if (kept.empty())
    return invalidInput("all " + std::to_string(input.triangles.size()) +
                        " faces are degenerate (no area once coincident vertices are merged); there is no surface "
                        "to build from — check the model's scale and export it again");

  // Compact the vertices the kept faces use.
  Mesh mesh;
  {
    mesh.positions.reserve(static_cast<std::size_t>(inputVertices));
    std::vector<int> newIndex(inputVertices, -1);
    for (Triangle& f : kept)
      for (int& corner : f) {
        if (newIndex[corner] < 0) {
          newIndex[corner] = static_cast<int>(mesh.positions.size());
          mesh.positions.push_back(input.positions[corner]);
        }
        corner = newIndex[corner];
      }
    mesh.triangles = std::move(kept);
  }
  int distinctUsed = 0;
  for (int v = 0; v < inputVertices; ++v) distinctUsed += used[v] && representative[v] == v;
  int usedCount = 0;
  for (char u : used) usedCount += u;
  report.weldedAway = usedCount - distinctUsed;
  report.unusedVertices = inputVertices - usedCount;

  // Faces that repeat another (same three vertices, either winding) share its edge 0 and its third vertex:
  // drop the later ones.
  Topology topology = buildTopology(mesh);
  auto from = [&](int h) { return mesh.triangles[h / 3][h % 3]; };
  {
    std::vector<char> duplicate(mesh.triangles.size(), 0);
    for (int t = 0; t < mesh.triangleCount(); ++t) {
      const int edge = topology.edgeOfHalfedge[3 * t];
      for (int i = topology.edgeStart[edge]; i < topology.edgeStart[edge + 1] && !duplicate[t]; ++i) {
        const int h = topology.halfedgesByEdge[i], other = h / 3;
        if (other < t && !duplicate[other] && mesh.triangles[other][(h % 3 + 2) % 3] == mesh.triangles[t][2])
          duplicate[t] = 1;
      }
    }
    report.duplicateFacesDropped = static_cast<int>(std::count(duplicate.begin(), duplicate.end(), 1));
    if (report.duplicateFacesDropped > 0) {
      std::vector<int> keep;
      for (int t = 0; t < mesh.triangleCount(); ++t)
        if (!duplicate[t]) keep.push_back(t);
      mesh = subMesh(mesh, keep);
      topology = buildTopology(mesh);
    }
  }

  // Orientation: a breadth-first walk over manifold edges; a neighbour must run the shared edge the other way.
  // Each walk covers a patch; a contradiction inside one (a Möbius-like twist) makes it non-orientable.
  std::vector<int> patchOf(mesh.triangles.size(), -1);
  std::vector<char> turned(mesh.triangles.size(), 0), patchTwisted;
  bool hasNonManifoldEdges = false;
  for (int e = 0; e < topology.edgeCount() && !hasNonManifoldEdges; ++e) hasNonManifoldEdges = topology.valence(e) > 2;
  {
    std::vector<signed char> flip(mesh.triangles.size(), -1);
    std::vector<int> queue, patchTriangles, patchFlipped;
    for (int seed = 0; seed < mesh.triangleCount(); ++seed) {
      if (flip[seed] >= 0) continue;
      const int patch = static_cast<int>(patchTriangles.size());
      patchTriangles.push_back(0);
      patchFlipped.push_back(0);
      patchTwisted.push_back(0);
      flip[seed] = 0;
      patchOf[seed] = patch;
      queue.assign(1, seed);
      for (std::size_t head = 0; head < queue.size(); ++head) {
        const int t = queue[head];
        ++patchTriangles[patch];
        patchFlipped[patch] += flip[t];
        for (int k = 0; k < 3; ++k) {
          const int h = 3 * t + k, edge = topology.edgeOfHalfedge[h];
          if (topology.valence(edge) != 2) continue;
          const int first = topology.halfedgesByEdge[topology.edgeStart[edge]];
          const int other = first == h ? topology.halfedgesByEdge[topology.edgeStart[edge] + 1] : first;
          const int neighbour = other / 3;
          if (neighbour == t) continue;
          const signed char wanted = static_cast<signed char>(flip[t] ^ (from(h) == from(other) ? 1 : 0));
          if (flip[neighbour] < 0) {
            flip[neighbour] = wanted;
            patchOf[neighbour] = patch;
            queue.push_back(neighbour);
          } else if (flip[neighbour] != wanted) {
            patchTwisted[patch] = 1;
          }
        }
      }
    }
    // Keep the orientation most of each patch already had; closed parts are turned outward further below.
    for (int t = 0; t < mesh.triangleCount(); ++t) {
      const int patch = patchOf[t];
      const bool reverse = 2 * patchFlipped[patch] > patchTriangles[patch];
      if (flip[t] != (reverse ? 1 : 0)) {
        std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
        turned[t] = 1;
      }
    }
  }
  bool rebuild = std::find(turned.begin(), turned.end(), 1) != turned.end();

  // Parts (through any shared edge): without non-manifold edges they are the orientation patches.
  std::vector<int> componentOf;
  if (hasNonManifoldEdges) {
    report.components = labelComponents(mesh, topology, componentOf);
  } else {
    componentOf = patchOf;
    report.components = static_cast<int>(patchTwisted.size());
  }
  std::vector<char> componentTwisted(report.components, 0);
  for (int t = 0; t < mesh.triangleCount(); ++t) componentTwisted[componentOf[t]] |= patchTwisted[patchOf[t]];
  bool orientable = std::find(componentTwisted.begin(), componentTwisted.end(), 1) == componentTwisted.end();
  if (report.components > 1) {
    std::vector<double> componentArea(report.components, 0.0);
    std::vector<int> componentTriangles(report.components, 0);
    for (int t = 0; t < mesh.triangleCount(); ++t) {
      componentArea[componentOf[t]] += triangleArea(mesh, t);
      ++componentTriangles[componentOf[t]];
    }
    const int largest = static_cast<int>(std::max_element(componentArea.begin(), componentArea.end()) - componentArea.begin());
    const double totalArea = std::accumulate(componentArea.begin(), componentArea.end(), 0.0);
    report.keptComponentTriangles = componentTriangles[largest];
    if (params.keepLargestComponent) {
      const int droppedTriangles = mesh.triangleCount() - componentTriangles[largest];
      std::vector<int> keep;
      std::vector<char> keptTurned;
      for (int t = 0; t < mesh.triangleCount(); ++t)
        if (componentOf[t] == largest) {
          keep.push_back(t);
          keptTurned.push_back(turned[t]);
        }
      mesh = subMesh(mesh, keep);
      turned = std::move(keptTurned);
      componentOf.assign(mesh.triangles.size(), 0);
      orientable = !componentTwisted[largest];
      rebuild = true;
      report.warnings.push_back("the model has " + std::to_string(report.components) + " separate parts; kept the largest (" +
                                std::to_string(static_cast<int>(std::round(100 * componentArea[largest] / totalArea))) +
                                "% of the surface, " + count(componentTriangles[largest], "triangle", "triangles") +
                                ") and dropped " + count(report.components - 1, "part", "parts") + " with " +
                                count(droppedTriangles, "triangle", "triangles"));
    } else {
      report.warnings.push_back("the model has " + std::to_string(report.components) +
                                " separate parts; a lantern is made from one");
    }
  } else {
    report.keptComponentTriangles = mesh.triangleCount();
  }
  const int outputComponents = params.keepLargestComponent ? 1 : report.components;
  const int triangleCount = mesh.triangleCount();
  if (rebuild) topology = buildTopology(mesh);  // faces were turned or dropped: rebuild the half-edges

  // Boundary, non-manifold edges and vertices.
  const int edgeCount = topology.edgeCount();
  std::vector<char> onNonManifoldEdge(mesh.positions.size(), 0);
  std::vector<int> corners(3 * triangleCount);
  std::iota(corners.begin(), corners.end(), 0);
  for (int e = 0; e < edgeCount; ++e) {
    const int valence = topology.valence(e);
    const int h = topology.halfedgesByEdge[topology.edgeStart[e]];
    const int a = from(h), b = mesh.triangles[h / 3][(h % 3 + 1) % 3];
    if (valence == 1) ++report.boundaryEdges;
    if (valence > 2) {
      ++report.nonManifoldEdges;
      onNonManifoldEdge[a] = onNonManifoldEdge[b] = 1;
      if (report.nonManifoldEdgePositions.size() < kPlacesNamed)
        report.nonManifoldEdgePositions.push_back(0.5 * (mesh.positions[a] + mesh.positions[b]));
    }
    if (valence == 2) {  // join the corners of the two faces at each end of the edge into one fan
      const int other = topology.halfedgesByEdge[topology.edgeStart[e] + 1];
      const int t = h / 3, k = h % 3, u = other / 3, j = other % 3;
      const int cornerA = 3 * t + k, cornerB = 3 * t + (k + 1) % 3;
      const bool opposite = from(other) == b;
      const int otherA = opposite ? 3 * u + (j + 1) % 3 : 3 * u + j;
      const int otherB = opposite ? 3 * u + j : 3 * u + (j + 1) % 3;
      for (auto [x, y] : {std::pair<int, int>{cornerA, otherA}, std::pair<int, int>{cornerB, otherB}}) {
        x = findRoot(corners, x);
        y = findRoot(corners, y);
        if (x != y) corners[std::max(x, y)] = std::min(x, y);
      }
    }
  }
  std::vector<int> fans(mesh.positions.size(), 0);
  for (int c = 0; c < 3 * triangleCount; ++c)
    if (findRoot(corners, c) == c) ++fans[mesh.triangles[c / 3][c % 3]];
  for (std::size_t v = 0; v < fans.size(); ++v)
    if (fans[v] > 1 && !onNonManifoldEdge[v]) {
      ++report.nonManifoldVertices;
      if (report.nonManifoldVertexPositions.size() < kPlacesNamed) report.nonManifoldVertexPositions.push_back(mesh.positions[v]);
    }

  // Boundary loops: walks along boundary edges (either direction, so that a non-orientable strip's single
  // boundary counts once); a vertex where two loops touch may join them into one walk or two.
  if (report.boundaryEdges > 0) {
    std::vector<int> boundary, incidentStart(mesh.positions.size() + 1, 0);
    auto endpoints = [&](int h) {
      return std::pair<int, int>{from(h), mesh.triangles[h / 3][(h % 3 + 1) % 3]};
    };
    for (int e = 0; e < edgeCount; ++e)
      if (topology.valence(e) == 1) {
        boundary.push_back(topology.halfedgesByEdge[topology.edgeStart[e]]);
        auto [a, b] = endpoints(boundary.back());
        ++incidentStart[a + 1];
        ++incidentStart[b + 1];
      }
    std::partial_sum(incidentStart.begin(), incidentStart.end(), incidentStart.begin());
    std::vector<int> incident(2 * boundary.size()), fill(incidentStart.begin(), incidentStart.end() - 1);
    for (int i = 0; i < static_cast<int>(boundary.size()); ++i) {
      auto [a, b] = endpoints(boundary[i]);
      incident[fill[a]++] = i;
      incident[fill[b]++] = i;
    }
    std::vector<char> walked(boundary.size(), 0);
    for (int start = 0; start < static_cast<int>(boundary.size()); ++start) {
      if (walked[start]) continue;
      ++report.boundaryLoops;
      int edge = start, at = endpoints(boundary[start]).second;
      while (edge >= 0) {
        walked[edge] = 1;
        int next = -1;
        for (int i = incidentStart[at]; i < incidentStart[at + 1] && next < 0; ++i)
          if (!walked[incident[i]]) next = incident[i];
        if (next >= 0) {
          auto [a, b] = endpoints(boundary[next]);
          at = a == at ? b : a;
        }
        edge = next;
      }
    }
  }

  report.closed = report.boundaryEdges == 0;
  report.manifold = report.nonManifoldEdges == 0 && report.nonManifoldVertices == 0;
  report.orientable = orientable;

  // Closed parts face outward: positive signed volume.
  if (report.closed && orientable) {
    const Vec3 reference = 0.5 * (inputBox.min + inputBox.max);
    std::vector<std::vector<int>> parts(outputComponents);
    for (int t = 0; t < triangleCount; ++t) parts[params.keepLargestComponent ? 0 : componentOf[t]].push_back(t);
    for (const std::vector<int>& part : parts)
      if (signedVolumeOf(mesh, part, reference) < 0)
        for (int t : part) {
          std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
          turned[t] ^= 1;
        }
  }
  report.trianglesFlipped = static_cast<int>(std::count(turned.begin(), turned.end(), 1));
  report.orientationFlipped = report.trianglesFlipped > 0;
  if (report.closed && report.manifold && orientable) {
    const int chi = mesh.vertexCount() - edgeCount + triangleCount;
    report.genus = (2 * outputComponents - chi) / 2;
  }

  report.vertices = mesh.vertexCount();
  report.triangles = triangleCount;
  report.box = boundingBox(mesh);
  report.area = surfaceArea(mesh);
  report.volume = signedVolume(mesh);
  const std::size_t warningsBeforeGuess = report.warnings.size();
  report.upGuess = guessUp(mesh, raw.format, report.closed && orientable, report.box, report.warnings, report.upGuessBasis);
  if (report.warnings.size() > warningsBeforeGuess) report.upGuessNote = report.warnings.back();

  if (report.weldedAway > 0 && report.weldedAway * 10 > usedCount)
    report.warnings.push_back(std::to_string(report.weldedAway) + " vertices were duplicates (split at texture or "
                              "normal seams) and were merged");
  if (report.unusedVertices > 0)
    report.warnings.push_back(count(report.unusedVertices, "vertex that no face uses was", "vertices that no face uses were") + " dropped");
  if (report.degenerateDropped > 0)
    report.warnings.push_back(count(report.degenerateDropped, "face without area was", "faces without area were") + " dropped");
  if (report.duplicateFacesDropped > 0)
    report.warnings.push_back(count(report.duplicateFacesDropped, "face repeated another and was", "faces repeated others and were") + " dropped");
  if (!report.closed)
    report.warnings.push_back("the surface is open: " + count(report.boundaryEdges, "boundary edge", "boundary edges") + " in " +
                              count(report.boundaryLoops, "hole", "holes") + " (fine if the bottom cut removes them)");
  if (report.nonManifoldEdges > 0)
    report.warnings.push_back(count(report.nonManifoldEdges, "edge is", "edges are") + " shared by more than two faces (non-manifold" +
                              placesText(report.nonManifoldEdgePositions, report.nonManifoldEdges) + ")");
  if (report.nonManifoldVertices > 0)
    report.warnings.push_back(count(report.nonManifoldVertices, "vertex joins", "vertices join") + " surfaces that share no edge (non-manifold" +
                              placesText(report.nonManifoldVertexPositions, report.nonManifoldVertices) + ")");
  if (!orientable) report.warnings.push_back("the surface is not orientable (it has a twist, like a Möbius strip)");
  if (report.orientationFlipped)
    report.warnings.push_back(count(report.trianglesFlipped, "face was", "faces were") + " turned to face outward consistently");
  result.mesh = std::move(mesh);
  return result;
}

nlohmann::json toJson(const IntakeReport& report) {
  auto vector = [](const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  nlohmann::json json;
  json["format"] = report.format;
  json["file_vertices"] = report.fileVertices;
  json["file_polygons"] = report.filePolygons;
  json["input_triangles"] = report.inputTriangles;
  json["vertices"] = report.vertices;
  json["triangles"] = report.triangles;
  json["welded_away"] = report.weldedAway;
  json["weld_distance"] = report.weldDistance;
  json["degenerate_dropped"] = report.degenerateDropped;
  json["duplicate_faces_dropped"] = report.duplicateFacesDropped;
  json["unused_vertices"] = report.unusedVertices;
  json["components"] = report.components;
  json["kept_component_triangles"] = report.keptComponentTriangles;
  json["boundary_edges"] = report.boundaryEdges;
  json["boundary_loops"] = report.boundaryLoops;
  json["non_manifold_edges"] = report.nonManifoldEdges;
  json["non_manifold_vertices"] = report.nonManifoldVertices;
  nlohmann::json vertexPlaces = nlohmann::json::array(), edgePlaces = nlohmann::json::array();
  for (const Vec3& p : report.nonManifoldVertexPositions) vertexPlaces.push_back(vector(p));
  for (const Vec3& p : report.nonManifoldEdgePositions) edgePlaces.push_back(vector(p));
  json["non_manifold_vertex_positions"] = vertexPlaces;
  json["non_manifold_edge_positions"] = edgePlaces;
  json["closed"] = report.closed;
  json["manifold"] = report.manifold;
  json["orientable"] = report.orientable;
  json["genus"] = report.genus;
  json["orientation_flipped"] = report.orientationFlipped;
  json["triangles_flipped"] = report.trianglesFlipped;
  json["bounding_box"] = {{"min", vector(report.box.min)}, {"max", vector(report.box.max)}, {"size", vector(report.box.extent())}};
  json["units"] = "file";
  json["up_guess"] = report.upGuess;
  json["up_guess_from"] = report.upGuessBasis;
  json["volume"] = report.volume;
  json["area"] = report.area;
  json["warnings"] = report.warnings;
  return json;
}

std::optional<Error> checkDesignable(const IntakeReport& report) {
  if (report.triangles == 0) return cannotBuild("the model has no faces left to build a lantern from");
  if (report.nonManifoldEdges > 0)
    return cannotBuild("the model has " + count(report.nonManifoldEdges, "edge", "edges") +
                       " shared by more than two faces (non-manifold" +
                       placesText(report.nonManifoldEdgePositions, report.nonManifoldEdges) + "), so it cannot be made of paper; repair it "
                       "(e.g. MeshLab: Filters > Cleaning and Repairing > Repair non Manifold Edges) and try again");
  if (report.nonManifoldVertices > 0)
    return cannotBuild("the model has " + count(report.nonManifoldVertices, "vertex", "vertices") +
                       " where surfaces touch at a single point (non-manifold" +
                       placesText(report.nonManifoldVertexPositions, report.nonManifoldVertices) + "); repair it (e.g. MeshLab: Repair non "
                       "Manifold Vertices) and try again");
  if (!report.orientable)
    return cannotBuild("the surface is not orientable (it has no inside and outside), so it cannot hold hot air; "
                       "use a closed model");
  if (report.keptComponentTriangles != report.triangles)
    return cannotBuild("the model has " + std::to_string(report.components) +
                       " separate parts; a lantern is one piece of paper — keep the largest part or join them");
  return std::nullopt;
}

}  // namespace sky
