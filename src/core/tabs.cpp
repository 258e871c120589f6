#include "core/tabs.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "clipper.hpp"

namespace sky {
namespace {

constexpr double kClipperScale = 1e7;  // 0.1 µm per unit: far below paper precision, far from int64 limits
// Sharing an edge or a corner gives zero area up to rounding; anything above 0.1 mm² is a real overlap.
constexpr double kOverlapTolerance = 1e-10;

ClipperLib::Path toPath(const Polygon2& polygon) {
  ClipperLib::Path path;
  path.reserve(polygon.size());
  for (const Vec2& point : polygon) {
    path.emplace_back(static_cast<ClipperLib::cInt>(std::llround(point.x() * kClipperScale)),
                      static_cast<ClipperLib::cInt>(std::llround(point.y() * kClipperScale)));
  }
  return path;
}

ClipperLib::Paths toPaths(const std::vector<Polygon2>& polygons) {
  ClipperLib::Paths paths;
  for (const Polygon2& polygon : polygons) {
    if (polygon.size() >= 3) paths.push_back(toPath(polygon));
  }
  return paths;
}

double pathsArea(const ClipperLib::Paths& paths) {
  double area = 0;
  for (const auto& path : paths) area += ClipperLib::Area(path);
  return area / (kClipperScale * kClipperScale);
}

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

struct Chain {
  int piece = -1;
  int seam = -1;
  std::vector<int> edges;
};

// Turning angle at outline vertex `vertexSlot` (between edge vertexSlot-1 and edge vertexSlot); positive
// is a left turn, i.e. convex for a counter-clockwise outline.
double turnAngle(const Polygon2& outline, int vertexSlot) {
  const int count = static_cast<int>(outline.size());
  const Vec2& before = outline[(vertexSlot + count - 1) % count];
  const Vec2& at = outline[vertexSlot];
  const Vec2& after = outline[(vertexSlot + 1) % count];
  const Vec2 incoming = (at - before).normalized();
  const Vec2 outgoing = (after - at).normalized();
  return std::atan2(cross(incoming, outgoing), incoming.dot(outgoing));
}

// What a tab must not overlap: its piece and the tabs it already has.
struct Obstacles {
  ClipperLib::Paths piece;
  ClipperLib::Paths tabs;
};

double overlapWith(const ClipperLib::Path& tab, const ClipperLib::Paths& others) {
  if (others.empty()) return 0;
  ClipperLib::Clipper clipper;
  clipper.AddPath(tab, ClipperLib::ptSubject, true);
  clipper.AddPaths(others, ClipperLib::ptClip, true);
  ClipperLib::Paths result;
  clipper.Execute(ClipperLib::ctIntersection, result, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  return pathsArea(result);
}

// The inset needed at an end of a tab: a mitre where the outline bends inward (the neighbouring tab or
// edge is in the way), nothing where it bends outward inside a chain (the tabs fan apart), 45° at the end
// of a chain (the neighbouring edge belongs to another seam and may carry its own tab).
double endInset(double turn, bool chainEnd, double width) {
  const double inward = std::max(0.0, -turn);
  double inset = inward < 2.6 ? width * std::tan(inward / 2) : 4 * width;
  if (chainEnd) inset = std::max(inset, width);
  return inset;
}

struct Candidate {
  Tab tab;
  bool narrowed = false;
  double overlap = 0;
};

// A trapezoid tab on the segment from → to (a part of outline edge `edge`), outside the piece. Tries the
// natural insets first, then steeper ends, then narrower tabs; returns false when nothing fits.
bool fitTrapezoid(const Vec2& from, const Vec2& to, double width, double minimumWidth, double startInset,
                  double endInsetLength, const Obstacles& obstacles, Candidate& out) {
  const double length = (to - from).norm();
  if (length <= 1e-9) return false;
  const Vec2 along = (to - from) / length;
  const Vec2 outward(along.y(), -along.x());  // right of a counter-clockwise outline
  const double widthFactors[] = {1.0, 0.75, 0.5, 0.375};
  const double insetFactors[] = {1.0, 1.6, 2.5};
  for (double widthFactor : widthFactors) {
    const double tabWidth = width * widthFactor;
    if (tabWidth < minimumWidth - 1e-12) break;
    for (double insetFactor : insetFactors) {
      const double scale = widthFactor * insetFactor;
      const double startCut = startInset * scale, endCut = endInsetLength * scale;
      if (length - startCut - endCut < 0.15 * length) continue;  // keep a real trapezoid, not a spike
      Polygon2 polygon = {to, from, from + tabWidth * outward + startCut * along,
                          to + tabWidth * outward - endCut * along};
      const ClipperLib::Path path = toPath(polygon);
      const double overlap = std::max(overlapWith(path, obstacles.piece), overlapWith(path, obstacles.tabs));
      if (overlap > kOverlapTolerance) continue;
      out.tab.polygon = std::move(polygon);
      out.tab.foldFrom = from;
      out.tab.foldTo = to;
      out.narrowed = widthFactor < 1.0;
      out.overlap = overlap;
      return true;
    }
  }
  return false;
}

// Tabs along one chain, each edge (or, on the ring, each stretch of about ringTabLength) in turn, every new
// tab checked against the ones before it.
std::vector<Candidate> chainTabs(const Piece& piece, const Polygon2& outline, const Chain& chain,
                                 const TabParams& params, Obstacles obstacles) {
  std::vector<Candidate> tabs;
  const bool ring = chain.seam < 0;
  const double width = ring ? params.ringTabWidth : params.tabWidth;
  const int count = static_cast<int>(outline.size());
  for (std::size_t slot = 0; slot < chain.edges.size(); ++slot) {
    const int edge = chain.edges[slot];
    const Vec2& from = outline[edge];
    const Vec2& to = outline[(edge + 1) % count];
    const double startTurn = turnAngle(outline, edge);
    const double endTurn = turnAngle(outline, (edge + 1) % count);
    const bool startsChain = slot == 0, endsChain = slot + 1 == chain.edges.size();
    double startCut = endInset(startTurn, startsChain, width);
    double endCut = endInset(endTurn, endsChain, width);
    // Ring tabs are cut into short stretches with notches, so they can wrap the curved ring one by one.
    int stretches = 1;
    const double length = (to - from).norm();
    if (ring && length > 1.5 * params.ringTabLength) {
      stretches = static_cast<int>(std::lround(length / params.ringTabLength));
    }
    if (ring) {
      startCut = std::max(startCut, params.ringTabGap / 2);
      endCut = std::max(endCut, params.ringTabGap / 2);
    }
    for (int part = 0; part < stretches; ++part) {
      const Vec2 partFrom = from + (to - from) * (double(part) / stretches);
      const Vec2 partTo = from + (to - from) * (double(part + 1) / stretches);
      const double partStart = part == 0 ? startCut : params.ringTabGap / 2 + width * 0.3;
      const double partEnd = part + 1 == stretches ? endCut : params.ringTabGap / 2 + width * 0.3;
      Candidate candidate;
      candidate.tab.seam = chain.seam;
      candidate.tab.outlineEdge = edge;
      if (!fitTrapezoid(partFrom, partTo, width, params.minimumTabWidth, partStart, partEnd, obstacles,
                        candidate)) {
        continue;
      }
      obstacles.tabs.push_back(toPath(candidate.tab.polygon));
      tabs.push_back(std::move(candidate));
    }
  }
  (void)piece;
  return tabs;
}

double tabsArea(const std::vector<Candidate>& tabs) {
  double area = 0;
  for (const auto& candidate : tabs) area += signedArea(candidate.tab.polygon);
  return area;
}

}  // namespace

double signedArea(const Polygon2& polygon) {
  double twice = 0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    twice += cross(polygon[i], polygon[(i + 1) % polygon.size()]);
  }
  return twice / 2;
}

double intersectionArea(const std::vector<Polygon2>& first, const std::vector<Polygon2>& second) {
  ClipperLib::Clipper clipper;
  clipper.AddPaths(toPaths(first), ClipperLib::ptSubject, true);
  clipper.AddPaths(toPaths(second), ClipperLib::ptClip, true);
  ClipperLib::Paths result;
  clipper.Execute(ClipperLib::ctIntersection, result, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  return std::abs(pathsArea(result));
}

double areaOutsideRectangle(const std::vector<Polygon2>& polygons, const Vec2& low, const Vec2& high) {
  const Polygon2 rectangle = {low, {high.x(), low.y()}, high, {low.x(), high.y()}};
  ClipperLib::Clipper clipper;
  clipper.AddPaths(toPaths(polygons), ClipperLib::ptSubject, true);
  clipper.AddPath(toPath(rectangle), ClipperLib::ptClip, true);
  ClipperLib::Paths result;
  clipper.Execute(ClipperLib::ctDifference, result, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  return std::abs(pathsArea(result));
}

std::vector<OutlineChain> outlineChains(const Piece& piece) {
  const int count = static_cast<int>(piece.outline.size());
  std::vector<OutlineChain> chains;
  if (count == 0 || piece.outlineSeam.size() != piece.outline.size()) return chains;
  auto vertex3d = [&](int slot) { return piece.positions3d[piece.outline[(slot + count) % count]]; };
  // Edge k-1 and edge k fold back when edge k ends where edge k-1 started (same 3D point).
  auto foldsBack = [&](int edge) {
    return piece.positions3d.size() == piece.positions2d.size() &&
           (vertex3d(edge - 1) - vertex3d(edge + 1)).norm() <= 1e-9 * (1 + vertex3d(edge).norm());
  };
  auto startsRun = [&](int edge) {
    const int previous = (edge + count - 1) % count;
    return piece.outlineSeam[edge] != piece.outlineSeam[previous] || (piece.outlineSeam[edge] >= 0 && foldsBack(edge));
  };
  int start = -1;
  for (int i = 0; i < count && start < 0; ++i) {
    if (startsRun(i)) start = i;
  }
  if (start < 0) return {{piece.outlineSeam[0], [&] {
                            std::vector<int> all(count);
                            for (int i = 0; i < count; ++i) all[i] = i;
                            return all;
                          }()}};
  for (int step = 0; step < count; ++step) {
    const int edge = (start + step) % count;
    if (chains.empty() || startsRun(edge)) chains.push_back({piece.outlineSeam[edge], {}});
    chains.back().edges.push_back(edge);
  }
  return chains;
}

std::vector<Polygon2> polygonUnion(const std::vector<Polygon2>& polygons) {
  ClipperLib::Paths paths = toPaths(polygons);
  for (auto& path : paths) {
    if (!ClipperLib::Orientation(path)) ClipperLib::ReversePath(path);
  }
  // Tabs meet their piece along its edges, but a tab's end points inside an edge round onto the integer
  // grid a fraction off that edge; growing everything by a micrometre before the union and shrinking it
  // after closes such slivers without moving any real corner (mitred joins).
  const double seal = 1e-6 * kClipperScale;
  ClipperLib::Paths grown, result;
  ClipperLib::ClipperOffset grow(8.0);
  grow.AddPaths(paths, ClipperLib::jtMiter, ClipperLib::etClosedPolygon);
  grow.Execute(grown, seal);
  ClipperLib::ClipperOffset shrink(8.0);
  shrink.AddPaths(grown, ClipperLib::jtMiter, ClipperLib::etClosedPolygon);
  shrink.Execute(result, -seal);
  ClipperLib::CleanPolygons(result, 2.0);
  std::vector<Polygon2> out;
  for (const auto& path : result) {
    Polygon2 polygon;
    for (const auto& point : path) polygon.emplace_back(point.X / kClipperScale, point.Y / kClipperScale);
    out.push_back(std::move(polygon));
  }
  return out;
}

Polygon2 outlinePolygon(const Piece& piece) {
  Polygon2 polygon;
  polygon.reserve(piece.outline.size());
  for (int vertex : piece.outline) polygon.push_back(piece.positions2d[vertex]);
  return polygon;
}

// Inputs: the pieces and tab sizes. Output: tabs per piece and which piece carries each seam's tabs.
// Method: seams in id order; for each, the tabs are fitted on both sides and the side keeping more tab area
// wins (the seam's pieceA when the unfolding already chose one); ring tabs come last, around what is there.
Result<TabsResult> glueTabs(const PieceSet& pieces, const TabParams& params) {
  if (!(params.tabWidth > 0) || !(params.ringTabWidth > 0) || !(params.ringTabLength > 0)) {
    return badArgument("tab widths and the ring tab length must be positive (got tab " +
                       std::to_string(params.tabWidth * 1000) + " mm)");
  }
  const int pieceCount = static_cast<int>(pieces.pieces.size());
  TabsResult result;
  result.tabsOfPiece.resize(pieceCount);
  std::vector<Polygon2> outlines(pieceCount);
  std::vector<Obstacles> obstacles(pieceCount);
  std::map<int, std::vector<Chain>> chainsOfSeam;
  std::vector<Chain> ringChains;
  for (int index = 0; index < pieceCount; ++index) {
    const Piece& piece = pieces.pieces[index];
    if (piece.outline.size() < 3) {
      return invalidInput("piece " + piece.name + " has no outline (fewer than 3 outline vertices)");
    }
    if (piece.outlineSeam.size() != piece.outline.size()) {
      return invalidInput("piece " + piece.name + " has " + std::to_string(piece.outlineSeam.size()) +
                          " seam ids for " + std::to_string(piece.outline.size()) + " outline edges");
    }
    for (int vertex : piece.outline) {
      if (vertex < 0 || vertex >= static_cast<int>(piece.positions2d.size())) {
        return invalidInput("piece " + piece.name + " has an outline vertex out of range");
      }
    }
    outlines[index] = outlinePolygon(piece);
    if (signedArea(outlines[index]) <= 0) {
      return invalidInput("piece " + piece.name + " has a clockwise or empty outline; pieces must be "
                          "counter-clockwise in 2D");
    }
    obstacles[index].piece = {toPath(outlines[index])};
    for (OutlineChain& run : outlineChains(piece)) {
      Chain chain{index, run.seam, std::move(run.edges)};
      if (chain.seam < 0) {
        ringChains.push_back(std::move(chain));
      } else {
        chainsOfSeam[chain.seam].push_back(std::move(chain));
      }
    }
  }
  std::map<int, int> preferredPiece;
  for (const Seam& seam : pieces.seams) {
    if (seam.pieceA >= 0) preferredPiece[seam.id] = seam.pieceA;
  }

  for (const auto& [seamId, sides] : chainsOfSeam) {
    result.seamIds.push_back(seamId);
    int bestSide = -1;
    std::vector<Candidate> best;
    double bestArea = -1;
    for (std::size_t side = 0; side < sides.size(); ++side) {
      const Chain& chain = sides[side];
      std::vector<Candidate> tabs =
          chainTabs(pieces.pieces[chain.piece], outlines[chain.piece], chain, params, obstacles[chain.piece]);
      const double area = tabsArea(tabs);
      bool better = area > bestArea * 1.05 + 1e-12;
      if (!better && area > bestArea * 0.95 && bestSide >= 0) {
        // About as good: honour the unfolding's choice, else give it to the piece with fewer tabs.
        const int current = sides[bestSide].piece, candidate = chain.piece;
        auto preferred = preferredPiece.find(seamId);
        if (preferred != preferredPiece.end() && preferred->second != current) {
          better = preferred->second == candidate;
        } else if (preferred == preferredPiece.end()) {
          better = result.tabsOfPiece[candidate].size() < result.tabsOfPiece[current].size();
        }
      }
      if (bestSide < 0 || better) {
        bestSide = static_cast<int>(side);
        best = std::move(tabs);
        bestArea = area;
      }
    }
    const Chain& chosen = sides[bestSide];
    result.tabPieceOfSeam.push_back(best.empty() ? -1 : chosen.piece);
    result.droppedEdgeCount += static_cast<int>(chosen.edges.size()) - static_cast<int>(best.size());
    for (Candidate& candidate : best) {
      obstacles[chosen.piece].tabs.push_back(toPath(candidate.tab.polygon));
      result.narrowedTabCount += candidate.narrowed ? 1 : 0;
      result.largestOverlapArea = std::max(result.largestOverlapArea, candidate.overlap);
      result.tabsOfPiece[chosen.piece].push_back(std::move(candidate.tab));
      ++result.seamTabCount;
    }
  }

  for (const Chain& chain : ringChains) {
    std::vector<Candidate> tabs =
        chainTabs(pieces.pieces[chain.piece], outlines[chain.piece], chain, params, obstacles[chain.piece]);
    for (Candidate& candidate : tabs) {
      obstacles[chain.piece].tabs.push_back(toPath(candidate.tab.polygon));
      result.narrowedTabCount += candidate.narrowed ? 1 : 0;
      result.largestOverlapArea = std::max(result.largestOverlapArea, candidate.overlap);
      result.tabsOfPiece[chain.piece].push_back(std::move(candidate.tab));
      ++result.ringTabCount;
    }
  }
  return result;
}

}  // namespace sky
