#include "core/cut.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <numeric>
#include <sstream>

namespace sky {

// The widest a part above the cut may be for its height (width : height) and still make a lantern.
constexpr double kFlattestPart = 10;
namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int size) : parent(size) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

// Edges of a triangle mesh in flat arrays (a counting sort on the smaller vertex): an order of magnitude
// faster to build than EdgeTopology's nested vectors, which matters when the cut follows a slider.
struct FlatTopology {
  std::vector<std::array<int, 2>> edges;
  std::vector<int> faceStart, faces;             // faces of edge e: faces[faceStart[e] .. faceStart[e + 1])
  std::vector<std::array<int, 3>> triangleEdges;  // edge of (t[0],t[1]), (t[1],t[2]), (t[2],t[0])

  explicit FlatTopology(const Mesh& mesh) {
    const int vertexCount = mesh.vertexCount(), halfedgeCount = 3 * mesh.triangleCount();
    std::vector<int> start(vertexCount + 1, 0), other(halfedgeCount), halfedge(halfedgeCount);
    for (const Triangle& t : mesh.triangles)
      for (int k = 0; k < 3; ++k) ++start[std::min(t[k], t[(k + 1) % 3]) + 1];
    for (int v = 0; v < vertexCount; ++v) start[v + 1] += start[v];
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int h = 0; h < halfedgeCount; ++h) {
      const Triangle& t = mesh.triangles[h / 3];
      int a = t[h % 3], b = t[(h % 3 + 1) % 3];
      int slot = fill[std::min(a, b)]++;
      other[slot] = std::max(a, b);
      halfedge[slot] = h;
    }
    triangleEdges.resize(mesh.triangles.size());
    std::vector<int> edgeOfSlot(halfedgeCount, -1), faceCount;
    for (int v = 0; v < vertexCount; ++v)
      for (int slot = start[v]; slot < start[v + 1]; ++slot) {
        int edge = -1;
        for (int earlier = start[v]; earlier < slot; ++earlier)
          if (other[earlier] == other[slot]) {
            edge = edgeOfSlot[earlier];
            break;
          }
        if (edge < 0) {
          edge = static_cast<int>(edges.size());
          edges.push_back({v, other[slot]});
          faceCount.push_back(0);
        }
        edgeOfSlot[slot] = edge;
        ++faceCount[edge];
        triangleEdges[halfedge[slot] / 3][halfedge[slot] % 3] = edge;
      }
    faceStart.assign(edges.size() + 1, 0);
    for (size_t e = 0; e < edges.size(); ++e) faceStart[e + 1] = faceStart[e] + faceCount[e];
    faces.resize(halfedgeCount);
    std::vector<int> next(faceStart.begin(), faceStart.end() - 1);
    for (int t = 0; t < mesh.triangleCount(); ++t)
      for (int k = 0; k < 3; ++k) faces[next[triangleEdges[t][k]]++] = t;
  }
  int faceCountOf(int edge) const { return faceStart[edge + 1] - faceStart[edge]; }
};

// What every plane of one search shares: the input's topology and the frame measures.
struct CutContext {
  const Mesh& mesh;
  FlatTopology topology;
  BoundingBox box;
  Vec3 normal;
  Vec3 axisPoint;  // the bottom centre of the bounding box; the plane crosses the vertical through it
  double height = 1;
  double snapDistance = 0;

  CutContext(const Mesh& input, const CutParams& params) : mesh(input), topology(input) {
    box = boundingBox(input);
    height = std::max(box.extent().z(), 1e-12);
    double tilt = params.tiltDegrees * M_PI / 180, azimuth = params.tiltAzimuthDegrees * M_PI / 180;
    normal = Vec3(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth), std::cos(tilt));
    axisPoint = Vec3(0.5 * (box.min.x() + box.max.x()), 0.5 * (box.min.y() + box.max.y()), box.min.z());
    double total = 0;
    for (const auto& e : topology.edges) total += (input.positions[e[0]] - input.positions[e[1]]).norm();
    double meanEdge = topology.edges.empty() ? 0 : total / topology.edges.size();
    // A twentieth of an edge: a clipped triangle is then never thinner than that, and no vertex moves by more.
    snapDistance = std::max(0.05 * meanEdge, 1e-9 * height);
    // For the boundary counts: which triangles can reach a plane, found by binary search instead of a pass
    // over the whole mesh (the automatic search looks at some 40 heights).
    const int vertexCount = input.vertexCount(), triangleCount = input.triangleCount();
    level.resize(vertexCount);
    for (int v = 0; v < vertexCount; ++v) level[v] = normal.dot(input.positions[v]);
    std::vector<std::pair<double, int>> lowest(triangleCount);
    for (int t = 0; t < triangleCount; ++t) {
      const Triangle& tri = input.triangles[t];
      double low = std::min({level[tri[0]], level[tri[1]], level[tri[2]]});
      double high = std::max({level[tri[0]], level[tri[1]], level[tri[2]]});
      lowest[t] = {low, t};
      tallestTriangle = std::max(tallestTriangle, high - low);
    }
    tallestTriangle += 1e-12 * (height + tallestTriangle);  // rounding must not leave a triangle out
    std::sort(lowest.begin(), lowest.end());
    trianglesByLowest.resize(triangleCount);
    lowestLevels.resize(triangleCount);
    for (int i = 0; i < triangleCount; ++i) lowestLevels[i] = lowest[i].first, trianglesByLowest[i] = lowest[i].second;
    for (int e = 0; e < static_cast<int>(topology.edges.size()); ++e)
      if (topology.faceCountOf(e) == 1) holeEdges.push_back(e);
  }
  // Per vertex: normal·x, so a vertex's signed distance to the plane at `offset` is level − offset.
  std::vector<double> level;
  // Triangles in the order of their lowest vertex level; the largest level span of a triangle.
  std::vector<int> trianglesByLowest;
  std::vector<double> lowestLevels;
  double tallestTriangle = 0;
  std::vector<int> holeEdges;  // edges with one face: the input's own holes

  double offset(double fraction) const { return normal.dot(axisPoint + Vec3(0, 0, fraction * height)); }
  // The side of the plane at `offset` a vertex is on: 0 within the snap distance, as classify says.
  signed char sideAt(int v, double planeOffset) const {
    double s = level[v] - planeOffset;
    if (std::abs(s) < snapDistance) return 0;
    return s > 0 ? 1 : -1;
  }
  double heightFractionOf(const Vec3& p) const { return (p.z() - box.min.z()) / height; }

  // Signed distances to the plane, 0 for the snapped vertices; sign per vertex.
  void classify(double fraction, std::vector<double>& distance, std::vector<signed char>& side) const {
    double d = offset(fraction);
    const int n = mesh.vertexCount();
    distance.resize(n);
    side.resize(n);
    for (int v = 0; v < n; ++v) {
      double s = level[v] - d;
      if (std::abs(s) < snapDistance) s = 0;
      distance[v] = s;
      side[v] = s > 0 ? 1 : (s < 0 ? -1 : 0);
    }
  }
};

bool isKept(const Triangle& t, const std::vector<signed char>& side) {
  return side[t[0]] > 0 || side[t[1]] > 0 || side[t[2]] > 0;
}

// In: per boundary loop of the part above the plane, whether it rises above the plane and its top (height
// fraction). Out: `count` gains an opening per loop that stays on the plane and a hole above per other loop.
void tallyLoops(const std::vector<char>& loopAbove, const std::vector<double>& loopTop, CutCount& count) {
  for (size_t loop = 0; loop < loopAbove.size(); ++loop) {
    if (loopAbove[loop]) {
      ++count.holesAbove;
      count.holeTop = std::max(count.holeTop, loopTop[loop]);
    } else {
      ++count.openings;
    }
  }
}

// The boundary loops alone (openings, holes above, pinches; components and genus left at 0): the search's
// first look at a height, since the loops alone rule out most heights. The same segments as countWith's
// boundary graph, gathered only from the triangles that reach the plane and from the input's hole edges.
CutCount countBoundary(const CutContext& context, double fraction) {
  const Mesh& mesh = context.mesh;
  const FlatTopology& topology = context.topology;
  const int vertexCount = mesh.vertexCount();
  const double d = context.offset(fraction), snap = context.snapDistance;
  auto side = [&](int v) { return context.sideAt(v, d); };
  auto kept = [&](int t) {
    const Triangle& tri = mesh.triangles[t];
    return side(tri[0]) > 0 || side(tri[1]) > 0 || side(tri[2]) > 0;
  };
  // Nodes: vertices, then one crossing point per edge (vertexCount + edge).
  std::vector<std::array<int, 2>> segments;
  const auto first = std::lower_bound(context.lowestLevels.begin(), context.lowestLevels.end(),
                                      d - snap - context.tallestTriangle);
  const auto last = std::upper_bound(first, context.lowestLevels.end(), d + snap);
  for (auto it = first; it != last; ++it) {
    const int t = context.trianglesByLowest[it - context.lowestLevels.begin()];
    const Triangle& tri = mesh.triangles[t];
    const signed char sides[3] = {side(tri[0]), side(tri[1]), side(tri[2])};
    int plus = 0, minus = 0;
    for (signed char s : sides) plus += s > 0, minus += s < 0;
    if (plus == 3 || minus == 3) continue;
    for (int k = 0; k < 3; ++k) {
      // An edge on the plane is on an opening when exactly one of its faces is kept; looked at from its
      // first face (every face of such an edge touches the plane, so it is among these triangles).
      if (sides[k] != 0 || sides[(k + 1) % 3] != 0) continue;
      const int edge = topology.triangleEdges[t][k];
      if (topology.faces[topology.faceStart[edge]] != t) continue;
      int keptFaces = 0;
      for (int f = topology.faceStart[edge]; f < topology.faceStart[edge + 1]; ++f) keptFaces += kept(topology.faces[f]);
      if (keptFaces == 1) segments.push_back({tri[k], tri[(k + 1) % 3]});
    }
    if (plus == 0 || minus == 0) continue;  // not clipped
    int planePoints[2], found = 0;
    for (int k = 0; k < 3; ++k) {
      if (sides[k] == 0 && found < 2) planePoints[found++] = tri[k];
      if (sides[k] * sides[(k + 1) % 3] < 0 && found < 2) planePoints[found++] = vertexCount + topology.triangleEdges[t][k];
    }
    if (found == 2) segments.push_back({planePoints[0], planePoints[1]});
  }
  for (int e : context.holeEdges) {
    const int a = topology.edges[e][0], b = topology.edges[e][1];
    const signed char sa = side(a), sb = side(b);
    if (!(sa > 0 || sb > 0)) continue;
    const int from = sa > 0 ? a : b, to = sa > 0 ? b : a;
    segments.push_back({from, (sa > 0 ? sb : sa) < 0 ? vertexCount + e : to});
  }

  CutCount count;
  std::vector<int> nodes;
  nodes.reserve(2 * segments.size());
  for (const auto& s : segments) nodes.push_back(s[0]), nodes.push_back(s[1]);
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  auto local = [&](int node) { return static_cast<int>(std::lower_bound(nodes.begin(), nodes.end(), node) - nodes.begin()); };
  UnionFind loops(static_cast<int>(nodes.size()));
  std::vector<int> degree(nodes.size(), 0);
  for (const auto& s : segments) {
    int a = local(s[0]), b = local(s[1]);
    loops.unite(a, b);
    ++degree[a], ++degree[b];
  }
  std::vector<int> loopOf(nodes.size(), -1);
  std::vector<char> loopAbove;
  std::vector<double> loopTop;
  for (size_t i = 0; i < nodes.size(); ++i) {
    if (degree[i] > 2) ++count.pinches;
    int root = loops.find(static_cast<int>(i));
    if (loopOf[root] < 0) {
      loopOf[root] = static_cast<int>(loopAbove.size());
      loopAbove.push_back(0);
      loopTop.push_back(0);
    }
    int loop = loopOf[root], node = nodes[i];
    if (node < vertexCount && side(node) > 0) {
      loopAbove[loop] = 1;
      loopTop[loop] = std::max(loopTop[loop], context.heightFractionOf(mesh.positions[node]));
    }
  }
  tallyLoops(loopAbove, loopTop, count);
  return count;
}

// The whole count of one plane: boundary loops, connected parts above and their genus (Euler).
CutCount countWith(const CutContext& context, double fraction) {
  const Mesh& mesh = context.mesh;
  const FlatTopology& topology = context.topology;
  std::vector<double> distance;
  std::vector<signed char> side;
  context.classify(fraction, distance, side);
  const int vertexCount = mesh.vertexCount(), edgeCount = static_cast<int>(topology.edges.size());
  const int triangleCount = mesh.triangleCount();

  std::vector<char> kept(triangleCount);
  for (int t = 0; t < triangleCount; ++t) kept[t] = isKept(mesh.triangles[t], side);

  // Parts: kept triangles joined through an edge that survives the cut.
  UnionFind parts(triangleCount);
  // Boundary graph: nodes are vertices, then one crossing point per edge.
  UnionFind boundary(vertexCount + edgeCount);
  std::vector<unsigned char> onBoundary(vertexCount + edgeCount, 0);  // segments at each node
  auto segment = [&](int a, int b) {
    boundary.unite(a, b);
    if (onBoundary[a] < 255) ++onBoundary[a];
    if (onBoundary[b] < 255) ++onBoundary[b];
  };
  long outVertices = 0, outEdges = 0, outFaces = 0;
  std::vector<char> vertexUsed(vertexCount, 0);
  for (int e = 0; e < edgeCount; ++e) {
    int a = topology.edges[e][0], b = topology.edges[e][1];
    const int* faces = topology.faces.data() + topology.faceStart[e];
    const int faceCount = topology.faceCountOf(e);
    int keptFaces = 0, firstKept = -1;
    for (int k = 0; k < faceCount; ++k)
      if (kept[faces[k]]) {
        ++keptFaces;
        if (firstKept < 0) firstKept = faces[k];
      }
    if (keptFaces == 0) continue;
    bool survives = side[a] > 0 || side[b] > 0 || (side[a] == 0 && side[b] == 0);
    if (survives) ++outEdges;
    if (side[a] * side[b] < 0) ++outVertices;  // a crossing point
    if (survives && keptFaces >= 2)
      for (int k = 0; k < faceCount; ++k)
        if (kept[faces[k]]) parts.unite(firstKept, faces[k]);
    if (side[a] == 0 && side[b] == 0 && keptFaces == 1) segment(a, b);  // an opening edge on the plane
    if (faceCount == 1 && (side[a] > 0 || side[b] > 0)) {               // an input hole edge, above
      int from = side[a] > 0 ? a : b, to = side[a] > 0 ? b : a;
      segment(from, side[to] < 0 ? vertexCount + e : to);
    }
  }
  for (int t = 0; t < triangleCount; ++t) {
    if (!kept[t]) continue;
    const Triangle& tri = mesh.triangles[t];
    int plus = 0, minus = 0;
    for (int k = 0; k < 3; ++k) {
      plus += side[tri[k]] > 0;
      minus += side[tri[k]] < 0;
      if (side[tri[k]] >= 0) vertexUsed[tri[k]] = 1;
    }
    if (minus == 0) {
      ++outFaces;
      continue;
    }
    // Clipped: the piece above is a triangle or (two vertices above) a quad cut by one diagonal.
    outFaces += plus == 2 ? 2 : 1;
    outEdges += plus == 2 ? 2 : 1;
    int planePoints[2], found = 0;
    for (int k = 0; k < 3; ++k) {
      int a = tri[k], b = tri[(k + 1) % 3];
      if (side[a] == 0 && found < 2) planePoints[found++] = a;
      if (side[a] * side[b] < 0 && found < 2) planePoints[found++] = vertexCount + context.topology.triangleEdges[t][k];
    }
    if (found == 2) segment(planePoints[0], planePoints[1]);
  }
  for (int v = 0; v < vertexCount; ++v) outVertices += vertexUsed[v];

  CutCount count;
  std::vector<int> loopOf(vertexCount + edgeCount, -1);
  std::vector<char> loopAbove;
  std::vector<double> loopTop;
  for (int node = 0; node < vertexCount + edgeCount; ++node) {
    if (!onBoundary[node]) continue;
    if (onBoundary[node] > 2) ++count.pinches;
    int root = boundary.find(node);
    if (loopOf[root] < 0) {
      loopOf[root] = static_cast<int>(loopAbove.size());
      loopAbove.push_back(0);
      loopTop.push_back(0);
    }
    int loop = loopOf[root];
    if (node < vertexCount && side[node] > 0) {
      loopAbove[loop] = 1;
      loopTop[loop] = std::max(loopTop[loop], context.heightFractionOf(mesh.positions[node]));
    }
  }
  tallyLoops(loopAbove, loopTop, count);
  std::vector<char> partSeen(triangleCount, 0);
  for (int t = 0; t < triangleCount; ++t)
    if (kept[t]) {
      int root = parts.find(t);
      if (!partSeen[root]) partSeen[root] = 1, ++count.components;
    }
  // Euler: χ = 2c − 2g − b.
  long euler = outVertices - outEdges + outFaces;
  long loops = static_cast<long>(loopAbove.size());
  count.genus = static_cast<int>(std::max(0L, (2L * count.components - loops - euler) / 2));
  return count;
}

std::string percent(double fraction) {
  std::ostringstream out;
  double value = fraction * 100;
  if (std::abs(value - std::round(value)) < 1e-6) out << std::lround(value) << "%";
  else out << std::fixed << std::setprecision(1) << value << "%";
  return out.str();
}

const double kLowest = 0.02, kHighest = 0.95, kStep = 0.01;
// An automatic cut this high says why no lower plane would do (it cuts away a tenth of the model or more).
const double kExplainAbove = 0.1;

// The count the search uses: the boundary loops first (on a quadruped every height through the legs has
// several openings, and the loops alone say so), the whole count only where they leave one clean opening.
CutCount searchCount(const CutContext& context, double fraction) {
  CutCount loops = countBoundary(context, fraction);
  if (loops.openings != 1 || loops.holesAbove != 0 || loops.pinches != 0) return loops;
  return countWith(context, fraction);
}

// A plane looked at by the search, with what it left.
struct Tried {
  double fraction;
  CutCount count;
};

// The lowest good height in [from, kHighest]: scan in 1% steps, then bisect the last step to the boundary
// and round up to a clean half percent when that is still good.
std::optional<double> lowestGood(const CutContext& context, double from, std::vector<Tried>& tried) {
  double previous = -1;
  for (double f = from; f <= kHighest + 1e-9; f += kStep) {
    CutCount count = searchCount(context, f);
    tried.push_back({f, count});
    if (!count.good()) {
      previous = f;
      continue;
    }
    if (previous < 0) return f;
    double bad = previous, good = f;
    for (int i = 0; i < 6; ++i) {
      double middle = 0.5 * (bad + good);
      (searchCount(context, middle).good() ? good : bad) = middle;
    }
    double clean = std::ceil(good * 200 - 1e-9) / 200;
    if (clean < f - 1e-12 && searchCount(context, clean).good()) return clean;
    return f;
  }
  return std::nullopt;
}

// The highest good height in [kLowest, below], scanning down (for suggestions when nothing above works).
std::optional<double> highestGoodBelow(const CutContext& context, double below) {
  for (double f = below - kStep; f >= kLowest - 1e-9; f -= kStep)
    if (searchCount(context, f).good()) return f;
  return std::nullopt;
}

// Genus of a closed input (holes count as boundary loops): the reason no plane can work.
int inputGenus(const Mesh& mesh, const EdgeTopology& topology) {
  std::vector<int> component;
  int components = connectedComponents(mesh, topology, component);
  int loops = static_cast<int>(boundaryLoops(mesh, topology).size());
  long euler = static_cast<long>(mesh.vertexCount()) - static_cast<long>(topology.edges.size()) + mesh.triangleCount();
  return static_cast<int>(std::max(0L, (2L * components - loops - euler) / 2));
}

std::string holesText(int holes, double top) {
  return std::to_string(holes) + (holes == 1 ? " hole" : " holes") + " of the model above the plane (up to " +
         percent(top) + " of the height)";
}

// What one plane's refusal is about, for grouping planes: holes decide the advice, so they come first.
enum class Refusal { None, Holes, Openings, Parts, Pinch };
Refusal refusalOf(const CutCount& count) {
  if (count.good()) return Refusal::None;
  if (count.holesAbove > 0) return Refusal::Holes;
  if (count.openings != 1) return Refusal::Openings;
  if (count.components > 1) return Refusal::Parts;
  return Refusal::Pinch;
}

std::string range(const char* one, const char* many, int low, int high) {
  return (low == high ? std::to_string(low) : std::to_string(low) + " to " + std::to_string(high)) +
         (high == 1 ? one : many);
}

// In: the planes looked at, in scan order. Out: their refusals by kind, each with the heights it covers
// ("2 to 4 openings from 2% to 33%; 3 holes of the model above the plane (up to 69% of the height) from 2%
// to 69%"), and whether holes were among them. Planes at `below` or higher are left out.
std::string summarizeRefusals(const std::vector<Tried>& tried, double below, bool* holes = nullptr) {
  struct Group {
    Refusal kind;
    double from, to;
    int low, high;
    double top;
  };
  std::vector<Group> groups;
  for (const Tried& plane : tried) {
    const Refusal kind = refusalOf(plane.count);
    if (kind == Refusal::None || plane.fraction >= below - 1e-12) continue;
    const int number = kind == Refusal::Holes ? plane.count.holesAbove
                       : kind == Refusal::Openings ? plane.count.openings
                       : plane.count.components;
    auto group = std::find_if(groups.begin(), groups.end(), [&](const Group& g) { return g.kind == kind; });
    if (group == groups.end()) {
      groups.push_back({kind, plane.fraction, plane.fraction, number, number, plane.count.holeTop});
      continue;
    }
    group->from = std::min(group->from, plane.fraction);
    group->to = std::max(group->to, plane.fraction);
    group->low = std::min(group->low, number);
    group->high = std::max(group->high, number);
    group->top = std::max(group->top, plane.count.holeTop);
  }
  std::string text;
  for (const Group& group : groups) {
    if (!text.empty()) text += "; ";
    switch (group.kind) {
      case Refusal::Holes: text += holesText(group.high, group.top); break;
      case Refusal::Openings: text += range(" opening", " openings", group.low, group.high); break;
      case Refusal::Parts: text += range(" part", " separate parts", group.low, group.high); break;
      default: text += "openings that touch at a point"; break;
    }
    text += group.from == group.to ? " at " + percent(group.from)
                                   : " from " + percent(group.from) + " to " + percent(group.to);
    if (holes && group.kind == Refusal::Holes) *holes = true;
  }
  return text;
}

const char* kCloseHoles =
    "close the model's holes (e.g. MeshLab: Filters > Remeshing, Simplification and Reconstruction > Close "
    "Holes) to cut lower";

Error noPlaneWorks(const CutContext& context, const std::string& prefix, const std::vector<Tried>& tried) {
  bool holes = false;
  const std::string refusals = summarizeRefusals(tried, 2, &holes);
  std::string message = prefix + "no cut from " + percent(kLowest) + " to " + percent(kHighest) +
                        " leaves exactly one opening and one connected part" +
                        (refusals.empty() ? "" : " (the planes leave " + refusals + ")");
  const int genus = inputGenus(context.mesh, edgeTopology(context.mesh));
  if (genus > 0)
    message += "; the model has " + std::string(genus == 1 ? "a handle" : std::to_string(genus) + " handles") +
               " (a hole through it, genus " + std::to_string(genus) +
               ") that the planes cut through: try another up axis (a ring stood on its edge keeps its hole above "
               "the cut)";
  else if (holes)
    message += std::string("; ") + kCloseHoles;
  else
    message += "; try another up axis";
  return cannotBuild(message);
}

// Clips the mesh at the plane and keeps the part above; `openingEdges` receives the directed boundary edges
// on the plane, as the kept triangles run along them.
CutResult buildCut(const CutContext& context, double fraction, std::vector<std::array<int, 2>>& openingEdges) {
  const Mesh& mesh = context.mesh;
  std::vector<double> distance;
  std::vector<signed char> side;
  context.classify(fraction, distance, side);
  CutResult result;
  result.heightFraction = fraction;
  result.planeNormal = context.normal;
  result.planeOffset = context.offset(fraction);
  Mesh& out = result.surface;
  std::vector<int> vertexMap(mesh.vertexCount(), -1);
  std::vector<int> crossingMap(context.topology.edges.size(), -1);
  auto vertexOf = [&](int v) {
    if (vertexMap[v] < 0) {
      vertexMap[v] = out.vertexCount();
      Vec3 p = mesh.positions[v];
      if (side[v] == 0) {
        double s = context.normal.dot(p) - result.planeOffset;
        if (s != 0) ++result.snappedVertices;
        p -= s * context.normal;
      }
      out.positions.push_back(p);
    }
    return vertexMap[v];
  };
  auto crossingOf = [&](int edge) {
    if (crossingMap[edge] < 0) {
      int a = context.topology.edges[edge][0], b = context.topology.edges[edge][1];
      double t = distance[a] / (distance[a] - distance[b]);
      Vec3 p = mesh.positions[a] + t * (mesh.positions[b] - mesh.positions[a]);
      p -= (context.normal.dot(p) - result.planeOffset) * context.normal;  // exactly on the plane
      crossingMap[edge] = out.vertexCount();
      out.positions.push_back(p);
    }
    return crossingMap[edge];
  };
  out.triangles.reserve(mesh.triangles.size());
  for (int t = 0; t < mesh.triangleCount(); ++t) {
    const Triangle& tri = mesh.triangles[t];
    if (!isKept(tri, side)) {
      ++result.removedTriangles;
      continue;
    }
    if (side[tri[0]] >= 0 && side[tri[1]] >= 0 && side[tri[2]] >= 0) {
      out.triangles.push_back({vertexOf(tri[0]), vertexOf(tri[1]), vertexOf(tri[2])});
      for (int k = 0; k < 3; ++k) {
        int a = tri[k], b = tri[(k + 1) % 3];
        if (side[a] != 0 || side[b] != 0) continue;
        // An edge on the plane is on the opening when its other triangle is not kept.
        int edge = context.topology.triangleEdges[t][k], keptFaces = 0;
        for (int f = context.topology.faceStart[edge]; f < context.topology.faceStart[edge + 1]; ++f)
          keptFaces += isKept(mesh.triangles[context.topology.faces[f]], side);
        if (keptFaces == 1) openingEdges.push_back({vertexOf(a), vertexOf(b)});
      }
      continue;
    }
    ++result.splitTriangles;
    // Sutherland–Hodgman against one plane, keeping the triangle's orientation.
    int polygon[4], size = 0;
    bool onPlane[4];
    for (int k = 0; k < 3; ++k) {
      int a = tri[k], b = tri[(k + 1) % 3];
      if (side[a] >= 0) onPlane[size] = side[a] == 0, polygon[size++] = vertexOf(a);
      if (side[a] * side[b] < 0) onPlane[size] = true, polygon[size++] = crossingOf(context.topology.triangleEdges[t][k]);
    }
    // The one new edge, across the triangle, lies on the plane and on the opening.
    for (int k = 0; k < size; ++k)
      if (onPlane[k] && onPlane[(k + 1) % size]) openingEdges.push_back({polygon[k], polygon[(k + 1) % size]});
    if (size == 3) {
      out.triangles.push_back({polygon[0], polygon[1], polygon[2]});
    } else {
      // The shorter diagonal gives the better-shaped pair.
      double d02 = (out.positions[polygon[0]] - out.positions[polygon[2]]).squaredNorm();
      double d13 = (out.positions[polygon[1]] - out.positions[polygon[3]]).squaredNorm();
      if (d02 <= d13) {
        out.triangles.push_back({polygon[0], polygon[1], polygon[2]});
        out.triangles.push_back({polygon[0], polygon[2], polygon[3]});
      } else {
        out.triangles.push_back({polygon[1], polygon[2], polygon[3]});
        out.triangles.push_back({polygon[1], polygon[3], polygon[0]});
      }
    }
  }
  return result;
}

void measureOpening(CutResult& result) {
  const Mesh& surface = result.surface;
  if (result.opening.empty()) return;
  Vec3 centre = Vec3::Zero();
  for (int v : result.opening) centre += surface.positions[v];
  centre /= static_cast<double>(result.opening.size());
  const Vec3& n = result.planeNormal;
  auto radial = [&](const Vec3& p) {
    Vec3 d = p - centre;
    return (d - d.dot(n) * n).norm();
  };
  double sum = 0;
  for (int v : result.opening) sum += radial(surface.positions[v]);
  result.openingRadius = sum / result.opening.size();
  result.lanternRadius = 0;
  for (const Vec3& p : surface.positions) result.lanternRadius = std::max(result.lanternRadius, radial(p));
  if (result.smallOpening()) {
    std::ostringstream out;
    out << "the opening is small for the lantern (radius " << std::lround(100 * result.openingRadius / result.lanternRadius)
        << "% of the lantern's): the flame would sit close to the paper and little hot air gets in; "
           "try a higher cut";
    result.warnings.push_back(out.str());
  }
}

}  // namespace

std::string describeRefusal(const CutCount& count) {
  if (count.good()) return "";
  std::ostringstream out;
  std::vector<std::string> parts;
  // No opening on the plane but holes above: the plane runs through a hole, which takes the opening in.
  if (count.openings != 1 && !(count.openings == 0 && count.holesAbove > 0))
    parts.push_back(std::to_string(count.openings) + (count.openings == 1 ? " opening" : " openings"));
  // The boundary-only count leaves the parts at 0: only more than one is news.
  if (count.components > 1) parts.push_back(std::to_string(count.components) + " separate parts");
  if (count.holesAbove > 0) parts.push_back(holesText(count.holesAbove, count.holeTop));
  if (count.pinches > 0 && parts.empty()) parts.push_back("openings that touch at a point");
  for (size_t i = 0; i < parts.size(); ++i) out << (i == 0 ? "" : i + 1 == parts.size() ? " and " : ", ") << parts[i];
  return out.str();
}

CutCount countCut(const Mesh& lanternFrame, double heightFraction, const CutParams& tilt) {
  CutContext context(lanternFrame, tilt);
  return countWith(context, heightFraction);
}

Result<CutResult> cutOpen(const Mesh& lanternFrame, const CutParams& params) {
  if (lanternFrame.triangles.empty()) return invalidInput("there is no surface to cut");
  if (!(std::abs(params.tiltDegrees) <= 45))
    return badArgument("the cut may tilt by at most 45 degrees (asked for " + std::to_string(params.tiltDegrees) + ")");
  CutContext context(lanternFrame, params);
  std::vector<Tried> tried;
  double fraction;
  bool automatic = !params.heightFraction.has_value();
  if (automatic) {
    auto found = lowestGood(context, kLowest, tried);
    if (!found) return noPlaneWorks(context, "automatic cut: ", tried);
    fraction = *found;
  } else {
    fraction = *params.heightFraction;
    if (!(fraction > 0 && fraction < 1))
      return badArgument("the cut height must be a fraction of the model's height between 0 and 1 (got " +
                         std::to_string(fraction) + ")");
    CutCount count = countWith(context, fraction);
    tried.push_back({fraction, count});
    if (!count.good()) {
      std::string prefix = "the cut at " + percent(fraction) + " leaves " + describeRefusal(count);
      if (count.holesAbove > 0) prefix += " (" + std::string(kCloseHoles) + ")";
      auto above = lowestGood(context, std::ceil(fraction * 100 - 1e-9) / 100, tried);
      if (above) return cannotBuild(prefix + "; try a height of " + percent(*above) + " or more");
      auto below = highestGoodBelow(context, fraction);
      if (below) return cannotBuild(prefix + "; try a height of " + percent(*below));
      return noPlaneWorks(context, prefix + "; ", tried);
    }
  }

  std::vector<std::array<int, 2>> openingEdges;
  CutResult result = buildCut(context, fraction, openingEdges);
  result.automatic = automatic;
  for (const Tried& plane : tried) {
    result.tried.push_back({plane.fraction, plane.count.openings});
    result.triedRefusals.push_back(describeRefusal(plane.count));
  }
  result.handles = countWith(context, fraction).genus;
  // Why the automatic cut is not lower, when that costs a good part of the model.
  if (automatic && fraction >= kExplainAbove) {
    bool holes = false;
    const std::string refusals = summarizeRefusals(tried, fraction, &holes);
    if (!refusals.empty())
      result.warnings.push_back("the automatic cut is at " + percent(fraction) + " because lower planes leave " +
                                refusals + (holes ? "; " + std::string(kCloseHoles) : "") +
                                " (or choose the height: Cut in the Cut panel, --cut on the command line)");
  }
  if (result.handles > 0)
    result.warnings.push_back("the part above the cut keeps " +
                              std::string(result.handles == 1 ? "a handle" : std::to_string(result.handles) + " handles") +
                              " (a hole through the model, like a tail looping back): its paper tube is made and "
                              "glued like the rest");
  // The counts decided the height; the opening is now chained from the edges the clipping made.
  std::vector<int> next(result.surface.vertexCount(), -1);
  for (const auto& [a, b] : openingEdges) next[a] = b;
  if (!openingEdges.empty()) {
    int start = openingEdges.front()[0], v = start;
    do {
      result.opening.push_back(v);
      v = next[v];
    } while (v >= 0 && v != start && result.opening.size() <= openingEdges.size());
    if (v != start || result.opening.size() != openingEdges.size()) result.opening.clear();
  }
  if (result.opening.size() < 3)
    return cannotBuild("the cut at " + percent(fraction) +
                       " leaves an opening that is not a simple loop; try a slightly different height");
  measureOpening(result);
  // A lantern needs height: a part far wider than it is tall (the plane kept only a cap, or a stray shell of
  // the model) would be a flat disc of paper metres across at any flyable height.
  {
    double height = 0;
    for (const Vec3& p : result.surface.positions)
      height = std::max(height, result.planeNormal.dot(p) - result.planeOffset);
    if (result.lanternRadius > 0 && 2 * result.lanternRadius > kFlattestPart * height) {
      std::ostringstream out;
      out << "the part above the cut at " << percent(fraction) << " is a flat sliver, "
          << std::lround(2 * result.lanternRadius / std::max(height, 1e-300)) << " times as wide as it is tall: "
          << "no lantern can be made of it; try a lower cut or another up axis";
      return cannotBuild(out.str());
    }
  }
  return result;
}

}  // namespace sky
