#include "core/tabs.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <set>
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

constexpr double kPi = 3.14159265358979323846;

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

struct Box {
  Vec2 low = Vec2::Constant(1e300), high = Vec2::Constant(-1e300);
  void add(const Vec2& point) {
    low = low.cwiseMin(point);
    high = high.cwiseMax(point);
  }
  bool overlaps(const Box& other, double slack = 1e-9) const {
    return low.x() <= other.high.x() + slack && other.low.x() <= high.x() + slack &&
           low.y() <= other.high.y() + slack && other.low.y() <= high.y() + slack;
  }
};

Box boxOf(const Polygon2& polygon) {
  Box box;
  for (const Vec2& point : polygon) box.add(point);
  return box;
}

// A piece's outline with what the collision tests need, made once per piece.
struct PieceGeometry {
  Polygon2 outline;
  std::vector<Box> edgeBoxes;
  std::vector<int> seamOfEdge;    // Piece::outlineSeam
  std::vector<bool> wholeEdge;    // left whole (a slit not cut there, see wholeSlitEdges)
  std::vector<int> partnerEdge;   // the edge of the same piece with the same 3D end points (a slit's other side), or -1
  std::vector<Polygon2> slivers;  // the paper left whole between a slit's sides: tabs keep off it like off the piece
};

// The part of a polygon inside an axis-aligned box (Sutherland–Hodgman against its four sides). Where the
// polygon leaves the box and comes back, the result runs along the box's side there and back, which adds no
// area: for overlaps with something inside the box it is the polygon, with a few dozen vertices instead of
// hundreds.
Polygon2 clipToBox(const Polygon2& polygon, const Box& box) {
  // First, every run of three or more consecutive vertices strictly outside one and the same side of the box
  // keeps only its two ends: what the run adds between them lies in that open half-plane, which the clip
  // removes whole, so the result is the same, from a polygon of a few dozen vertices instead of thousands
  // (and no copy of the whole outline per tab).
  auto outside = [&](const Vec2& point) {
    return (point.x() < box.low.x() ? 1 : 0) | (point.x() > box.high.x() ? 2 : 0) | (point.y() < box.low.y() ? 4 : 0) |
           (point.y() > box.high.y() ? 8 : 0);
  };
  Polygon2 current, next;
  const std::size_t count = polygon.size();
  for (std::size_t i = 0; i < count;) {
    int shared = outside(polygon[i]);
    std::size_t j = i + 1;
    while (shared && j < count && (shared & outside(polygon[j]))) shared &= outside(polygon[j++]);
    if (j - i >= 3) {
      current.push_back(polygon[i]);
      current.push_back(polygon[j - 1]);
    } else {
      for (std::size_t k = i; k < j; ++k) current.push_back(polygon[k]);
    }
    i = j;
  }
  for (int axis = 0; axis < 2; ++axis) {
    for (int upper = 0; upper < 2; ++upper) {
      const double limit = upper ? box.high[axis] : box.low[axis];
      auto keep = [&](const Vec2& point) { return upper ? point[axis] <= limit : point[axis] >= limit; };
      next.clear();
      for (std::size_t i = 0; i < current.size(); ++i) {
        const Vec2& a = current[i];
        const Vec2& b = current[(i + 1) % current.size()];
        const bool keepA = keep(a), keepB = keep(b);
        if (keepA) next.push_back(a);
        if (keepA != keepB) {
          const double t = (limit - a[axis]) / (b[axis] - a[axis]);
          Vec2 crossing = a + t * (b - a);
          crossing[axis] = limit;
          next.push_back(crossing);
        }
      }
      current.swap(next);
      if (current.empty()) return current;
    }
  }
  return current;
}

Box grown(Box box, double margin) {
  box.low -= Vec2::Constant(margin);
  box.high += Vec2::Constant(margin);
  return box;
}

// The piece near a tab, as a Clipper path: what overlaps with the tab are measured against.
ClipperLib::Paths pieceNear(const PieceGeometry& piece, const Box& box) {
  const Polygon2 local = clipToBox(piece.outline, grown(box, 1e-4));
  if (local.size() < 3) return {};
  return {toPath(local)};
}

// A tab already accepted on a piece: what later tabs of that piece must not overlap.
struct PlacedShape {
  ClipperLib::Path path;
  Box box;
  Polygon2 polygon;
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

// Orientation of c relative to the line a → b, with a tolerance: -1, 0 (on the line) or 1.
int side(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double value = cross(b - a, c - a);
  const double scale = 1e-12 * (1 + (b - a).squaredNorm() + (c - a).squaredNorm());
  return value > scale ? 1 : (value < -scale ? -1 : 0);
}

// Whether segments ab and cd meet, touching included (the tests below use it to be conservative).
bool segmentsMeet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const int s1 = side(a, b, c), s2 = side(a, b, d), s3 = side(c, d, a), s4 = side(c, d, b);
  if (s1 * s2 > 0 || s3 * s4 > 0) return false;
  if (s1 == 0 && s2 == 0) {  // collinear: do the extents overlap?
    const Vec2 axis = b - a;
    const double t0 = (c - a).dot(axis), t1 = (d - a).dot(axis), length = axis.squaredNorm();
    return std::max(t0, t1) >= -1e-12 * length && std::min(t0, t1) <= length * (1 + 1e-12);
  }
  return true;
}


// A stretch of the outline that gets one tab: the fold polyline, the outline edge under each of its
// segments, and how far the outer side stops short of each end.
struct Run {
  int seam = -1;
  Polygon2 points;             // the fold, along the outline
  std::vector<int> segmentEdge;  // per segment of `points`: its outline edge
  double startInset = 0, endInset = 0;  // in units of the tab width
  int beforeEdge = -1, afterEdge = -1;  // the outline edges that meet the fold's ends (-1: the fold ends inside an edge)
};

// The polygon of a run's tab: the fold walked backwards, then the fold offset outward by `width` (mitred at
// every vertex), shortened by the insets at both ends so the ends slant. Empty when the run is too short
// for its insets or the offset folds over (an inward curve tighter than the width).
Polygon2 tabPolygon(const Run& run, double width, double insetScale) {
  const Polygon2& fold = run.points;
  const int count = static_cast<int>(fold.size());
  std::vector<double> arc(count, 0);
  for (int i = 1; i < count; ++i) arc[i] = arc[i - 1] + (fold[i] - fold[i - 1]).norm();
  const double length = arc.back();
  const double start = run.startInset * width * insetScale, end = length - run.endInset * width * insetScale;
  if (length <= 1e-9 || end - start < 0.15 * length) return {};
  std::vector<Vec2> normals(count - 1);
  for (int i = 0; i + 1 < count; ++i) {
    const Vec2 along = (fold[i + 1] - fold[i]).normalized();
    normals[i] = Vec2(along.y(), -along.x());  // right of a counter-clockwise outline: outside
  }
  std::vector<Vec2> offset(count);
  offset[0] = fold[0] + width * normals[0];
  offset[count - 1] = fold[count - 1] + width * normals[count - 2];
  for (int i = 1; i + 1 < count; ++i) {
    const Vec2 sum = normals[i - 1] + normals[i];
    const double cosine = sum.norm() / 2;  // cos of half the turn
    if (cosine < 0.5) return {};            // runs never turn this much at one vertex
    offset[i] = fold[i] + width * sum.normalized() / cosine;
  }
  for (int i = 0; i + 1 < count; ++i) {
    if ((offset[i + 1] - offset[i]).dot(fold[i + 1] - fold[i]) <= 0) return {};  // the offset turns back
  }
  auto offsetAt = [&](double position) {
    int segment = 0;
    while (segment + 2 < count && arc[segment + 1] < position) ++segment;
    const double span = arc[segment + 1] - arc[segment];
    const double t = span > 0 ? std::clamp((position - arc[segment]) / span, 0.0, 1.0) : 0.0;
    return Vec2(offset[segment] + t * (offset[segment + 1] - offset[segment]));
  };
  Polygon2 polygon(fold.rbegin(), fold.rend());
  polygon.push_back(offsetAt(start));
  for (int i = 0; i < count; ++i) {
    if (arc[i] > start + 1e-12 && arc[i] < end - 1e-12) polygon.push_back(offset[i]);
  }
  polygon.push_back(offsetAt(end));
  return polygon;
}

// Whether the tab stays off its piece. The bounding boxes and segment tests decide almost every case: only
// outline edges near the tab matter, the run's own edges are the tab's fold, and the two edges that meet the
// fold's ends may touch it there but must not enter it. When they cannot decide, Clipper measures the overlap.
bool clearOfPiece(const Polygon2& tab, const ClipperLib::Path& tabPath, const Run& run,
                  const PieceGeometry& piece, double& overlap) {
  const Box box = boxOf(tab);
  const int edgeCount = static_cast<int>(piece.outline.size());
  // A point of the tab well inside it (half its width off the middle of a fold segment) that lies in the
  // piece settles it at once: along a slit the tab would lie on the piece's other side.
  const int foldSegments = static_cast<int>(run.points.size()) - 1;
  for (int segment = 0; segment < foldSegments; segment += std::max(1, foldSegments / 8)) {
    const Vec2 along = run.points[segment + 1] - run.points[segment];
    const double length = along.norm();
    if (length <= 1e-9) continue;
    const Vec2 probe = (run.points[segment] + run.points[segment + 1]) / 2 + Vec2(along.y(), -along.x()) / length * 1e-4;
    if (insidePolygon(tab, probe) && insidePolygon(piece.outline, probe)) return false;
  }
  const int foldPoints = static_cast<int>(run.points.size());
  const int tabCount = static_cast<int>(tab.size());
  auto ownEdge = [&](int edge) { return std::find(run.segmentEdge.begin(), run.segmentEdge.end(), edge) != run.segmentEdge.end(); };
  bool undecided = false;
  for (int edge = 0; edge < edgeCount && !undecided; ++edge) {
    if (!piece.edgeBoxes[edge].overlaps(box) || ownEdge(edge)) continue;
    const Vec2& a = piece.outline[edge];
    const Vec2& b = piece.outline[(edge + 1) % edgeCount];
    // The tab's own sides, skipping the fold (its first foldPoints - 1 sides) and, for an edge that meets
    // the fold's end, the two sides at that shared point.
    const bool meetsEnd = edge == run.afterEdge, meetsStart = edge == run.beforeEdge;
    for (int side = foldPoints - 1; side < tabCount && !undecided; ++side) {
      const Vec2& c = tab[side];
      const Vec2& d = tab[(side + 1) % tabCount];
      if (meetsStart && (side == foldPoints - 1)) continue;  // from the fold's start outward
      if (meetsEnd && side == tabCount - 1) continue;        // back to the fold's end
      undecided = segmentsMeet(a, b, c, d);
    }
    if (undecided) break;
    // An edge that meets an end of the fold must leave it outside the tab; any other edge near the tab must
    // lie wholly outside it (its end points outside and no crossing, checked above).
    if (meetsStart || meetsEnd) {
      const Vec2& shared = meetsEnd ? a : b;
      const Vec2& far = meetsEnd ? b : a;
      const double step = std::min(1e-5, 0.01 * (b - a).norm());
      undecided = insidePolygon(tab, shared + step * (far - shared).normalized()) || insidePolygon(tab, far);
    } else {
      undecided = insidePolygon(tab, a) || insidePolygon(tab, b);
    }
  }
  if (!undecided) return true;
  const double measured = overlapWith(tabPath, pieceNear(piece, box));
  if (measured > kOverlapTolerance) return false;
  overlap = std::max(overlap, measured);
  return true;
}

// Whether two small polygons are certainly apart: no side of one meets a side of the other (touching counts
// as meeting) and neither holds a corner of the other. False means "ask Clipper", not "they overlap".
bool certainlyApart(const Polygon2& first, const Polygon2& second) {
  const std::size_t n = first.size(), m = second.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = first[i];
    const Vec2& b = first[(i + 1) % n];
    for (std::size_t j = 0; j < m; ++j) {
      if (segmentsMeet(a, b, second[j], second[(j + 1) % m])) return false;
    }
  }
  return !insidePolygon(second, first.front()) && !insidePolygon(first, second.front());
}

bool clearOfTabs(const Polygon2& tab, const ClipperLib::Path& tabPath, const Box& box,
                 const std::vector<PlacedShape>& placed, double& overlap) {
  double largest = 0;
  for (const PlacedShape& other : placed) {
    if (!other.box.overlaps(box)) continue;
    if (certainlyApart(tab, other.polygon)) continue;
    const double measured = overlapWith(tabPath, {other.path});
    if (measured > kOverlapTolerance) return false;
    largest = std::max(largest, measured);
  }
  overlap = std::max(overlap, largest);
  return true;
}

Polygon2 fromPath(const ClipperLib::Path& path) {
  Polygon2 polygon;
  polygon.reserve(path.size());
  for (const auto& point : path) polygon.emplace_back(point.X / kClipperScale, point.Y / kClipperScale);
  return polygon;
}

ClipperLib::Paths positivePaths(ClipperLib::Paths paths) {
  for (auto& path : paths) {
    if (!ClipperLib::Orientation(path)) ClipperLib::ReversePath(path);
  }
  return paths;
}

ClipperLib::Paths combined(const ClipperLib::Paths& subject, const ClipperLib::Paths& clip, ClipperLib::ClipType type) {
  ClipperLib::Clipper clipper;
  clipper.AddPaths(subject, ClipperLib::ptSubject, true);
  clipper.AddPaths(clip, ClipperLib::ptClip, true);
  ClipperLib::Paths result;
  clipper.Execute(type, result, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  return result;
}

// The gap between a run on a slit and the slit's other side on the same piece (a dart's wedge), within the
// tab width of the run: per edge of the run that has a partner (the edge with the same 3D end points), the
// quadrilateral between the two copies of the edge, where it lies outside the piece (the two sides face each
// other across the gap) and opens less than twice the tab width. Empty for a seam between two pieces.
ClipperLib::Paths wedgeOf(const Run& run, const PieceGeometry& piece, double width) {
  const int count = static_cast<int>(piece.outline.size());
  ClipperLib::Paths quads;
  for (std::size_t segment = 0; segment < run.segmentEdge.size(); ++segment) {
    const int edge = run.segmentEdge[segment];
    if (segment > 0 && run.segmentEdge[segment - 1] == edge) continue;
    const int partner = piece.partnerEdge.empty() ? -1 : piece.partnerEdge[edge];
    if (partner < 0) continue;
    // The partner walks the other way: its start is this edge's end.
    const Vec2& a = piece.outline[edge];
    const Vec2& b = piece.outline[(edge + 1) % count];
    const Vec2& c = piece.outline[partner];
    const Vec2& d = piece.outline[(partner + 1) % count];
    if ((b - c).norm() > 2 * width || (a - d).norm() > 2 * width) continue;
    // Facing: each edge's copy lies on its outer side (right of a counter-clockwise outline).
    const double slack = 1e-12;
    if (cross(b - a, c - a) > slack || cross(b - a, d - a) > slack || cross(d - c, a - c) > slack || cross(d - c, b - c) > slack) continue;
    Polygon2 quad = {a, b, c, d};
    if (std::abs(signedArea(quad)) < 1e-12) continue;
    quads.push_back(toPath(quad));
  }
  if (quads.empty()) return quads;
  // Within the tab width of the fold: a wide mouth gets a tab of the usual width, not a flap across it.
  ClipperLib::ClipperOffset band(2.0, 2e-5 * kClipperScale);
  ClipperLib::Path fold = toPath(run.points);
  band.AddPath(fold, ClipperLib::jtMiter, ClipperLib::etOpenButt);
  ClipperLib::Paths bandPaths;
  band.Execute(bandPaths, width * kClipperScale);
  return combined(positivePaths(quads), bandPaths, ClipperLib::ctIntersection);
}

// A tab cut back by what it would overlap. It keeps off its piece and the paper left whole, the piece's other
// tabs, and the piece's outline edges (other than its own fold, along which it stays attached) by the
// clearance, so the cut between them stays a line of its own — except the edges of its own seam (a slit's
// other side, which closes onto this tab) and the edges that meet the fold's ends, which it keeps off by the
// kerf only: there the tab's edge and theirs are one cut. Parts narrower than the minimum width are taken off
// (shrunk by half of it and grown back), except for a flap, the tab joined with `wedge` (see wedgeOf): there
// the tab is the wedge's own paper, left attached to the fold and cut along the slit's other side, a tapered
// flap that slides under that side when the dart is closed; its narrow end needs no cut of its own, so it is
// kept however narrow.
// Returns the largest part left, or empty; `filled` says whether it fills some of a wedge.
Polygon2 clippedTab(const ClipperLib::Path& tabPath, const Box& box, const Run& run, const PieceGeometry& piece,
                    const std::vector<PlacedShape>& placed, const TabParams& params, const ClipperLib::Paths& wedge,
                    bool& filled) {
  filled = false;
  const double reach = std::max(params.tabClearance, params.wedgeKerf);
  Box near = grown(box, reach);
  ClipperLib::Paths subject = {tabPath};
  for (const auto& path : wedge) {
    subject.push_back(path);
    for (const auto& point : path) near.add(Vec2(point.X / kClipperScale, point.Y / kClipperScale));
  }
  subject = positivePaths(subject);
  ClipperLib::Paths keepOff = pieceNear(piece, near);
  for (const Polygon2& sliver : piece.slivers) {
    if (sliver.size() >= 3 && boxOf(sliver).overlaps(near)) keepOff.push_back(toPath(sliver));
  }
  // The outline edges near the tab as open lines, in two classes (kerf, clearance), consecutive edges joined.
  const int count = static_cast<int>(piece.outline.size());
  auto ownEdge = [&](int edge) { return std::find(run.segmentEdge.begin(), run.segmentEdge.end(), edge) != run.segmentEdge.end(); };
  ClipperLib::Paths lines[2];
  int lastEdge = -2, lastClass = -1;
  for (int edge = 0; edge < count; ++edge) {
    if (!piece.edgeBoxes[edge].overlaps(near) || ownEdge(edge) ||
        (!piece.wholeEdge.empty() && piece.wholeEdge[edge])) {
      lastEdge = -2;
      continue;
    }
    const bool sameSeam = run.seam >= 0 && !piece.seamOfEdge.empty() && piece.seamOfEdge[edge] == run.seam;
    const int lineClass = sameSeam || edge == run.beforeEdge || edge == run.afterEdge ? 0 : 1;
    const Vec2& from = piece.outline[edge];
    const Vec2& to = piece.outline[(edge + 1) % count];
    if (lastEdge == edge - 1 && lastClass == lineClass) {
      lines[lineClass].back().push_back(toPath({to}).front());
    } else {
      lines[lineClass].push_back(toPath({from, to}));
    }
    lastEdge = edge;
    lastClass = lineClass;
  }
  const double deltas[2] = {params.wedgeKerf, params.tabClearance};
  for (int lineClass = 0; lineClass < 2; ++lineClass) {
    if (lines[lineClass].empty() || !(deltas[lineClass] > 0)) continue;
    ClipperLib::ClipperOffset offset(2.0, 5e-5 * kClipperScale);  // round ends within 0.05 mm: a dozen points
    offset.AddPaths(lines[lineClass], ClipperLib::jtRound, ClipperLib::etOpenRound);
    ClipperLib::Paths grownLines;
    offset.Execute(grownLines, deltas[lineClass] * kClipperScale);
    keepOff.insert(keepOff.end(), grownLines.begin(), grownLines.end());
  }
  const Box subjectBox = near;
  for (const PlacedShape& other : placed) {
    if (other.box.overlaps(subjectBox)) keepOff.push_back(other.path);
  }
  ClipperLib::Paths result = combined(subject, keepOff, ClipperLib::ctDifference);
  const double minimumWidth = params.minimumTabWidth;
  // A flap is the wedge with the tab's slanted ends: nothing there is narrow but the wedge itself.
  if (minimumWidth > 0 && !result.empty() && wedge.empty()) {
    // Mitred, so the slanted ends and the corners on the fold come back where they were.
    ClipperLib::Paths shrunk, opened;
    ClipperLib::ClipperOffset shrink(4.0);
    shrink.AddPaths(result, ClipperLib::jtMiter, ClipperLib::etClosedPolygon);
    shrink.Execute(shrunk, -0.5 * minimumWidth * kClipperScale);
    ClipperLib::ClipperOffset growBack(4.0);
    growBack.AddPaths(shrunk, ClipperLib::jtMiter, ClipperLib::etClosedPolygon);
    growBack.Execute(opened, 0.5 * minimumWidth * kClipperScale);
    // Growing back may reach past the first cut where two parts were close: cut again.
    opened = combined(opened, result, ClipperLib::ctIntersection);
    result.swap(opened);
  }
  const ClipperLib::Path* largest = nullptr;
  double largestArea = 0;
  for (const auto& path : result) {
    const double area = ClipperLib::Area(path);
    if (area > largestArea) {
      largestArea = area;
      largest = &path;
    }
  }
  if (!largest) return {};
  // Difference results may carry holes; a tab never should (they would be uncuttable).
  for (const auto& path : result) {
    if (ClipperLib::Area(path) < 0) return {};
  }
  if (!wedge.empty()) filled = pathsArea(combined({*largest}, wedge, ClipperLib::ctIntersection)) > 1e-8;
  return fromPath(*largest);
}

struct Candidate {
  Tab tab;
  bool narrowed = false;
  double overlap = 0;
};

// Fits a tab on one run: natural insets, then steeper ends, at full width; on a slit, the flap that fills the
// wedge (see clippedTab); then narrower; failing all, the full-width tab clipped by what it overlaps (kept when
// at least a quarter of it is left); false when nothing fits.
bool fitTab(const Run& run, const TabParams& params, double width, const PieceGeometry& piece,
            const std::vector<PlacedShape>& placed, Candidate& out) {
  const double minimumWidth = params.minimumTabWidth;
  const double widthFactors[] = {1.0, 0.75, 0.5, 0.375};
  const double insetFactors[] = {1.0, 1.6, 2.5};
  // Along a slit the piece's other side touches the fold: where it does all along (at up to 9 places spread
  // over the fold), no tab can fit.
  int touching = 0, probes = 0;
  const int foldSegments = static_cast<int>(run.points.size()) - 1;
  for (int segment = 0; segment < foldSegments; segment += std::max(1, foldSegments / 8), ++probes) {
    const Vec2 along = run.points[segment + 1] - run.points[segment];
    const double length = along.norm();
    const Vec2 probe = (run.points[segment] + run.points[segment + 1]) / 2 + Vec2(along.y(), -along.x()) / std::max(length, 1e-12) * 1e-4;
    touching += insidePolygon(piece.outline, probe) ? 1 : 0;
  }
  if (touching == probes) return false;
  // What Clipper left may still touch its piece or a tab along a rounded edge: measure it.
  auto measured = [&](const Polygon2& clipped) {
    const ClipperLib::Path clippedPath = toPath(clipped);
    double overlap = overlapWith(clippedPath, pieceNear(piece, boxOf(clipped)));
    for (const PlacedShape& other : placed) {
      if (other.box.overlaps(boxOf(clipped))) overlap = std::max(overlap, overlapWith(clippedPath, {other.path}));
    }
    return overlap;
  };
  // The wedge is needed only once no whole tab fits at full width (most runs take one before).
  const bool mayHaveWedge = run.seam >= 0 && params.wedgeKerf > 0;
  ClipperLib::Paths wedge;
  std::vector<Polygon2> natural;  // the first shape at each width, to clip when nothing fits whole
  for (double widthFactor : widthFactors) {
    const double tabWidth = width * widthFactor;
    if (tabWidth < minimumWidth - 1e-12) break;
    bool first = true;
    for (double insetFactor : insetFactors) {
      Polygon2 polygon = tabPolygon(run, tabWidth, insetFactor);
      if (polygon.empty()) continue;
      const ClipperLib::Path path = toPath(polygon);
      const Box box = boxOf(polygon);
      if (first) natural.push_back(polygon);
      first = false;
      double overlap = 0;
      if (!clearOfPiece(polygon, path, run, piece, overlap) || !clearOfTabs(polygon, path, box, placed, overlap)) continue;
      out.overlap = overlap;
      out.tab.polygon = std::move(polygon);
      out.narrowed = widthFactor < 1.0;
      return true;
    }
    if (widthFactor == 1.0 && mayHaveWedge) wedge = wedgeOf(run, piece, width);
    if (widthFactor == 1.0 && !wedge.empty() && !natural.empty()) {
      // A slit: the wedge's own paper, attached along the fold, is the tab. Any flap that covers its fold is
      // worth keeping: the alternative is a loose strip.
      bool filled = false;
      Polygon2 flap = clippedTab(toPath(natural.front()), boxOf(natural.front()), run, piece, placed, params, wedge, filled);
      if (filled && signedArea(flap) >= 1e-6) {
        out.overlap = measured(flap);
        if (out.overlap <= kOverlapTolerance) {
          out.tab.polygon = std::move(flap);
          out.tab.clipped = true;
          out.tab.wedgeFill = true;
          return true;
        }
      }
    }
  }
  for (const Polygon2& shape : natural) {
    bool filled = false;
    Polygon2 clipped = clippedTab(toPath(shape), boxOf(shape), run, piece, placed, params, {}, filled);
    // Worth gluing: a quarter of the tab it was cut from, and at least a minimum-width square.
    if (!clipped.empty() && signedArea(clipped) >= std::max(0.25 * signedArea(shape), minimumWidth * minimumWidth)) {
      out.overlap = measured(clipped);
      if (out.overlap > kOverlapTolerance) continue;
      out.tab.polygon = std::move(clipped);
      out.tab.clipped = true;
      out.narrowed = &shape != &natural.front();
      return true;
    }
  }
  return false;
}

// The inset (in tab widths) an end of a tab needs: the mitre where the outline bends inward (the neighbour
// edge, and its tab, come towards this one), and a 45° slant at least, so ends never meet square-on.
double endInset(double turn) {
  const double inward = std::max(0.0, -turn);
  return std::max(1.0, inward < 2.6 ? std::tan(inward / 2) : 4.0);
}

// Cuts a chain into runs where the outline turns by more than the split angle. Ring chains are cut further
// into stretches of about ringTabLength, separated by notches, so they wrap the curved ring one by one.
std::vector<Run> chainRuns(const Polygon2& outline, const Chain& chain, const TabParams& params, double width) {
  const int count = static_cast<int>(outline.size());
  const double split = params.splitAngleDegrees * kPi / 180;
  const double curl = params.maximumTabTurnDegrees * kPi / 180;
  std::vector<Run> runs;
  // Sharp corners first; then a run that curls by more than the limit in all is cut into equal shares of its
  // turning, since a flat tab cannot follow a seam that bends a lot within its length.
  std::vector<std::vector<int>> corners(1);
  for (std::size_t slot = 0; slot < chain.edges.size(); ++slot) {
    if (slot > 0 && std::abs(turnAngle(outline, chain.edges[slot])) > split) corners.emplace_back();
    corners.back().push_back(chain.edges[slot]);
  }
  std::vector<std::vector<int>> groups;
  for (const std::vector<int>& corner : corners) {
    std::vector<double> turned(corner.size(), 0);  // absolute turning before each edge
    for (std::size_t slot = 1; slot < corner.size(); ++slot) {
      turned[slot] = turned[slot - 1] + std::abs(turnAngle(outline, corner[slot]));
    }
    const int shares = std::max(1, static_cast<int>(std::ceil(turned.back() / curl - 1e-9)));
    groups.emplace_back();
    int share = 1;
    for (std::size_t slot = 0; slot < corner.size(); ++slot) {
      if (slot > 0 && share < shares && turned[slot] >= turned.back() * share / shares) {
        groups.emplace_back();
        ++share;
      }
      groups.back().push_back(corner[slot]);
    }
  }
  for (const std::vector<int>& group : groups) {
    Run run;
    run.seam = chain.seam;
    run.points.push_back(outline[group.front()]);
    for (int edge : group) {
      run.points.push_back(outline[(edge + 1) % count]);
      run.segmentEdge.push_back(edge);
    }
    run.beforeEdge = (group.front() + count - 1) % count;
    run.afterEdge = (group.back() + 1) % count;
    run.startInset = endInset(turnAngle(outline, group.front()));
    run.endInset = endInset(turnAngle(outline, (group.back() + 1) % count));
    if (chain.seam >= 0) {
      runs.push_back(std::move(run));
      continue;
    }
    // Ring: stretches of equal length, each a fold of its own; neighbours meet at a point of the outline
    // and the notch between them is their slanted ends.
    std::vector<double> arc(run.points.size(), 0);
    for (std::size_t i = 1; i < run.points.size(); ++i) arc[i] = arc[i - 1] + (run.points[i] - run.points[i - 1]).norm();
    const double length = arc.back();
    const int stretches = std::max(1, static_cast<int>(std::lround(length / params.ringTabLength)));
    const double notch = (params.ringTabGap / 2 + 0.3 * width) / width;
    for (int part = 0; part < stretches; ++part) {
      const double from = length * part / stretches, to = length * (part + 1) / stretches;
      Run stretch;
      stretch.seam = -1;
      stretch.startInset = part == 0 ? std::max(run.startInset, notch) : notch;
      stretch.endInset = part + 1 == stretches ? std::max(run.endInset, notch) : notch;
      stretch.beforeEdge = part == 0 ? run.beforeEdge : -1;
      stretch.afterEdge = part + 1 == stretches ? run.afterEdge : -1;
      // The segment holding `position`: the later one at a vertex for a start, the earlier one for an end.
      auto pointAt = [&](double position, std::size_t& segment, bool start) {
        while (segment + 2 < run.points.size() && (start ? arc[segment + 1] <= position : arc[segment + 1] < position)) {
          ++segment;
        }
        const double span = arc[segment + 1] - arc[segment];
        const double t = span > 0 ? std::clamp((position - arc[segment]) / span, 0.0, 1.0) : 0.0;
        return Vec2(run.points[segment] + t * (run.points[segment + 1] - run.points[segment]));
      };
      std::size_t segment = 0;
      const Vec2 first = pointAt(from, segment, true);
      stretch.points.push_back(first);
      stretch.segmentEdge.push_back(run.segmentEdge[segment]);
      for (std::size_t i = segment + 1; i + 1 < run.points.size() && arc[i] < to - 1e-12; ++i) {
        if (arc[i] <= from + 1e-12) {  // the stretch starts at this vertex (up to rounding): its edge is next
          stretch.points.back() = run.points[i];
          stretch.segmentEdge.back() = run.segmentEdge[i];
          continue;
        }
        stretch.points.push_back(run.points[i]);
        stretch.segmentEdge.push_back(run.segmentEdge[i]);
      }
      std::size_t lastSegment = segment;
      stretch.points.push_back(pointAt(to, lastSegment, false));
      runs.push_back(std::move(stretch));
    }
  }
  return runs;
}

// The part of a run's fold that a (clipped) tab still lies along: from the first to the last point of the fold
// within a micrometre of the tab's boundary, as arc positions, with the edges under it.
Run touchedPart(const Run& run, const Polygon2& tab) {
  const int count = static_cast<int>(run.points.size());
  std::vector<double> arc(count, 0);
  for (int i = 1; i < count; ++i) arc[i] = arc[i - 1] + (run.points[i] - run.points[i - 1]).norm();
  double from = 1e300, to = -1e300;
  for (const Vec2& point : tab) {
    for (int i = 0; i + 1 < count; ++i) {
      const Vec2 along = run.points[i + 1] - run.points[i];
      const double length = along.norm();
      if (length <= 0) continue;
      const double t = std::clamp((point - run.points[i]).dot(along) / (length * length), 0.0, 1.0);
      if ((run.points[i] + t * along - point).norm() > 1e-6) continue;
      from = std::min(from, arc[i] + t * length);
      to = std::max(to, arc[i] + t * length);
    }
  }
  Run part = run;
  part.points.clear();
  part.segmentEdge.clear();
  if (!(to - from > 1e-6)) return part;
  auto pointAt = [&](int segment, double position) {
    const double span = arc[segment + 1] - arc[segment];
    const double t = span > 0 ? std::clamp((position - arc[segment]) / span, 0.0, 1.0) : 0.0;
    return Vec2(run.points[segment] + t * (run.points[segment + 1] - run.points[segment]));
  };
  for (int i = 0; i + 1 < count; ++i) {
    if (arc[i + 1] <= from + 1e-12 || arc[i] >= to - 1e-12) continue;
    if (part.points.empty()) part.points.push_back(pointAt(i, std::max(from, arc[i])));
    part.points.push_back(pointAt(i, std::min(to, arc[i + 1])));
    part.segmentEdge.push_back(run.segmentEdge[i]);
  }
  return part;
}

double runLength(const Run& run) {
  double length = 0;
  for (std::size_t i = 1; i < run.points.size(); ++i) length += (run.points[i] - run.points[i - 1]).norm();
  return length;
}

// Two consecutive runs of a chain as one (the first's start, the second's end).
Run joinedRuns(const Run& first, const Run& second) {
  Run joined = first;
  joined.points.insert(joined.points.end(), second.points.begin() + 1, second.points.end());
  joined.segmentEdge.insert(joined.segmentEdge.end(), second.segmentEdge.begin(), second.segmentEdge.end());
  joined.endInset = second.endInset;
  joined.afterEdge = second.afterEdge;
  return joined;
}

// Tabs along one chain, run by run, every new tab checked against the piece and the tabs before it.
// Only the tabs already placed near the chain (within a few tab widths of its box) can meet its tabs: they are
// the ones copied, not all of the piece's.
std::vector<Candidate> chainTabs(const PieceGeometry& piece, const Chain& chain, const TabParams& params,
                                 const std::vector<PlacedShape>& placedBefore,
                                 const std::vector<PlacedShape>& placedInTrial = {}) {
  std::vector<Candidate> tabs;
  const double width = chain.seam < 0 ? params.ringTabWidth : params.tabWidth;
  Box reach;
  const int count = static_cast<int>(piece.outline.size());
  for (int edge : chain.edges) {
    reach.add(piece.outline[edge]);
    reach.add(piece.outline[(edge + 1) % count]);
  }
  reach = grown(reach, 3 * std::max(width, params.ringTabWidth));
  std::vector<PlacedShape> placed;
  for (const std::vector<PlacedShape>* shapes : {&placedBefore, &placedInTrial}) {
    for (const PlacedShape& shape : *shapes) {
      if (shape.box.overlaps(reach)) placed.push_back(shape);
    }
  }
  // One tab on a run, recorded with the part of the fold it lies along; false when none fits.
  auto fitted = [&](const Run& run, Candidate& candidate) {
    candidate = Candidate{};
    candidate.tab.seam = chain.seam;
    if (!fitTab(run, params, width, piece, placed, candidate)) return false;
    // A clipped tab folds along the part of the run it still touches, and covers only those edges.
    const Run touched = candidate.tab.clipped ? touchedPart(run, candidate.tab.polygon) : run;
    if (touched.points.size() < 2) return false;
    candidate.tab.fold = touched.points;
    candidate.tab.foldFrom = touched.points.front();
    candidate.tab.foldTo = touched.points.back();
    for (int edge : touched.segmentEdge) {
      if (candidate.tab.edges.empty() || candidate.tab.edges.back() != edge) candidate.tab.edges.push_back(edge);
    }
    candidate.tab.outlineEdge = candidate.tab.edges.front();
    return true;
  };
  auto accept = [&](Candidate& candidate) {
    placed.push_back({toPath(candidate.tab.polygon), boxOf(candidate.tab.polygon), candidate.tab.polygon});
    tabs.push_back(std::move(candidate));
  };
  // A short run that gets no tab of its own (too short for its slanted ends, between two corners) would need a
  // glue strip of its own: the tab beside it is lengthened over it instead, round the corner, where it fits
  // that way (the previous tab first, else the next one).
  const double absorbLength = chain.seam >= 0 ? params.absorbRunLength : 0.0;
  std::vector<Run> runs = chainRuns(piece.outline, chain, params, width);
  bool previousFitted = false;  // the last tab accepted is the previous run's
  Run previousRun, pending;
  bool hasPending = false;
  for (Run& run : runs) {
    if (run.points.size() < 2) {
      previousFitted = hasPending = false;
      continue;
    }
    Candidate candidate;
    if (hasPending) {
      hasPending = false;
      Run merged = joinedRuns(pending, run);
      if (fitted(merged, candidate)) {
        accept(candidate);
        previousRun = merged;
        previousFitted = true;
        continue;
      }
    }
    if (fitted(run, candidate)) {
      accept(candidate);
      previousRun = run;
      previousFitted = true;
      continue;
    }
    if (!(runLength(run) < absorbLength)) {
      previousFitted = false;
      continue;
    }
    if (previousFitted && (previousRun.points.back() - run.points.front()).norm() < 1e-12) {
      const PlacedShape last = placed.back();
      placed.pop_back();
      Run merged = joinedRuns(previousRun, run);
      if (fitted(merged, candidate)) {
        tabs.pop_back();
        accept(candidate);
        previousRun = merged;
        continue;
      }
      placed.push_back(last);
    }
    previousFitted = false;
    pending = run;
    hasPending = true;
  }
  return tabs;
}

// Glue strips along a bare stretch of seam: the stretch cut into runs like a tab's (a flat strip cannot follow
// a seam that turns much), each run's polyline offset by the tab width to both sides with square ends
// (Clipper's open-path offset: exact for any curve, where a mitred offset of a tight inward bend folds over).
// A run shorter than minimumGlueStripLength is extended along its end directions to that length.
std::vector<GlueStrip> glueStripsAlong(const Polygon2& outline, const Chain& stretch, const TabParams& params) {
  std::vector<GlueStrip> strips;
  for (const Run& run : chainRuns(outline, stretch, params, params.tabWidth)) {
    if (run.points.size() < 2) continue;
    GlueStrip strip;
    strip.seam = stretch.seam;
    strip.piece = stretch.piece;
    for (int edge : run.segmentEdge) {
      if (strip.edges.empty() || strip.edges.back() != edge) strip.edges.push_back(edge);
    }
    strip.centre = run.points;
    for (std::size_t i = 1; i < run.points.size(); ++i) strip.length += (run.points[i] - run.points[i - 1]).norm();
    if (strip.length <= 1e-9) continue;
    Polygon2 spine = run.points;
    if (strip.length < params.minimumGlueStripLength) {
      const double extra = (params.minimumGlueStripLength - strip.length) / 2;
      const Vec2 startDirection = (spine[0] - spine[1]).normalized();
      const Vec2 endDirection = (spine[spine.size() - 1] - spine[spine.size() - 2]).normalized();
      spine.front() += extra * startDirection;
      spine.back() += extra * endDirection;
    }
    ClipperLib::ClipperOffset offset(2.0, 0.25e-4 * kClipperScale);
    offset.AddPath(toPath(spine), ClipperLib::jtRound, ClipperLib::etOpenButt);
    ClipperLib::Paths paths;
    offset.Execute(paths, params.tabWidth * kClipperScale);
    const ClipperLib::Path* largest = nullptr;
    for (const auto& path : paths) {
      if (!largest || std::abs(ClipperLib::Area(path)) > std::abs(ClipperLib::Area(*largest))) largest = &path;
    }
    if (!largest) continue;
    strip.polygon = fromPath(*largest);
    if (signedArea(strip.polygon) < 0) std::reverse(strip.polygon.begin(), strip.polygon.end());
    strips.push_back(std::move(strip));
  }
  return strips;
}

double tabsArea(const std::vector<Candidate>& tabs) {
  double area = 0;
  for (const auto& candidate : tabs) area += signedArea(candidate.tab.polygon);
  return area;
}

// The two sides of each connected part of a seam, as lists of chain indices. Both sides of a glued edge carry
// the same 3D points, walked in opposite directions (both outlines are counter-clockwise seen from outside),
// so chains that share a 3D edge are on opposite sides; chains are 2-coloured along those links. A seam
// interrupted by slits shows up as several chains per side, all of which get tabs on the chosen side.
std::vector<std::vector<std::vector<int>>> seamSides(const PieceSet& pieces, const std::vector<Chain>& chains) {
  auto key = [](const Vec3& point) {
    return std::array<long long, 3>{std::llround(point.x() * 1e7), std::llround(point.y() * 1e7), std::llround(point.z() * 1e7)};
  };
  std::map<std::pair<std::array<long long, 3>, std::array<long long, 3>>, std::vector<int>> chainsOfEdge;
  for (std::size_t index = 0; index < chains.size(); ++index) {
    const Piece& piece = pieces.pieces[chains[index].piece];
    if (piece.positions3d.size() != piece.positions2d.size()) continue;
    const int count = static_cast<int>(piece.outline.size());
    for (int edge : chains[index].edges) {
      auto a = key(piece.positions3d[piece.outline[edge]]), b = key(piece.positions3d[piece.outline[(edge + 1) % count]]);
      if (b < a) std::swap(a, b);
      chainsOfEdge[{a, b}].push_back(static_cast<int>(index));
    }
  }
  std::vector<std::set<int>> links(chains.size());
  for (const auto& entry : chainsOfEdge) {
    for (int first : entry.second) {
      for (int second : entry.second) {
        if (first != second) links[first].insert(second);
      }
    }
  }
  std::vector<int> colour(chains.size(), -1);
  std::vector<std::vector<std::vector<int>>> parts;
  for (std::size_t start = 0; start < chains.size(); ++start) {
    if (colour[start] >= 0) continue;
    parts.push_back(std::vector<std::vector<int>>(2));
    std::vector<int> stack = {static_cast<int>(start)};
    colour[start] = 0;
    while (!stack.empty()) {
      const int chain = stack.back();
      stack.pop_back();
      parts.back()[colour[chain]].push_back(chain);
      for (int other : links[chain]) {
        if (colour[other] < 0) {
          colour[other] = 1 - colour[chain];
          stack.push_back(other);
        }
      }
    }
    for (auto& side : parts.back()) std::sort(side.begin(), side.end());
  }
  return parts;
}

// A piece's outline edge by its two 3D end points (rounded, in either order): the same on both sides of a seam.
using EdgeKey3 = std::pair<std::array<long long, 3>, std::array<long long, 3>>;
EdgeKey3 edgeKey3(const Piece& piece, int edge) {
  auto key = [](const Vec3& point) {
    return std::array<long long, 3>{std::llround(point.x() * 1e7), std::llround(point.y() * 1e7), std::llround(point.z() * 1e7)};
  };
  const int count = static_cast<int>(piece.outline.size());
  auto a = key(piece.positions3d[piece.outline[edge]]), b = key(piece.positions3d[piece.outline[(edge + 1) % count]]);
  if (b < a) std::swap(a, b);
  return {a, b};
}

// Where a slit's two sides lie within a hair of each other on the paper (the two copies of each 3D point closer
// than wholeSlitOpening: next to its closed end, where the paper is still whole, and wherever else the sides
// nearly touch), the slit is not cut: no scissors separate sides that close, and the paper takes up the
// sub-millimetre excess as a shallow ripple. A stretch left whole away from the closed end is a bridge: the
// cut stops there and goes on beyond it. Each stretch is recorded once (the side that comes first in outline
// order, then its partner) with the sliver between its two sides, which layout adds to the cut outline and
// tabs keep off. Returns, per outline edge, whether it is left whole.
std::vector<bool> wholeSlitEdges(const Piece& piece, const Polygon2& outline, const std::vector<int>& partnerEdge,
                                 const TabParams& params, int pieceIndex, TabsResult& result) {
  const int count = static_cast<int>(outline.size());
  std::vector<bool> whole(count, false);
  if (!(params.wholeSlitOpening > 0) || piece.positions3d.size() != piece.positions2d.size()) return whole;
  // An edge is close when both its ends lie within the opening of their copies on its partner (which walks
  // the other way: the partner's end is this edge's start).
  auto close = [&](int edge) {
    const int partner = partnerEdge[edge];
    return partner >= 0 && (outline[(partner + 1) % count] - outline[edge]).norm() <= params.wholeSlitOpening &&
           (outline[partner] - outline[(edge + 1) % count]).norm() <= params.wholeSlitOpening;
  };
  std::vector<bool> isClose(count);
  for (int edge = 0; edge < count; ++edge) isClose[edge] = close(edge);
  // Stretches: maximal runs of consecutive close edges of one seam, walked from a start whose predecessor is
  // not in the same run (an outline made entirely of one closed slit cannot happen: the piece has area).
  auto continues = [&](int edge) {
    const int previous = (edge + count - 1) % count;
    // (At a closed end the two sides meet: each is the other's partner, and a new stretch starts.)
    return isClose[previous] && piece.outlineSeam[previous] == piece.outlineSeam[edge] && partnerEdge[edge] >= 0 &&
           partnerEdge[edge] != previous && partnerEdge[previous] == (partnerEdge[edge] + 1) % count;
  };
  std::vector<bool> recorded(count, false);
  for (int first = 0; first < count; ++first) {
    if (!isClose[first] || recorded[first] || continues(first)) continue;
    std::vector<int> side;
    for (int edge = first, steps = 0; steps < count && isClose[edge] && (edge == first || continues(edge)); edge = (edge + 1) % count, ++steps) {
      side.push_back(edge);
    }
    // Its partner run is recorded with it (once: the partner run starts later unless it is this one).
    std::vector<int> partner;
    for (auto it = side.rbegin(); it != side.rend(); ++it) partner.push_back(partnerEdge[*it]);
    bool seen = false;
    for (int edge : side) seen = seen || recorded[edge];
    for (int edge : partner) seen = seen || recorded[edge] || std::find(side.begin(), side.end(), edge) != side.end();
    if (seen) continue;
    WholeStretch stretch;
    stretch.piece = pieceIndex;
    stretch.seam = piece.outlineSeam[first];
    Polygon2 sliver = {outline[side.front()]};
    for (int edge : side) {
      sliver.push_back(outline[(edge + 1) % count]);
      stretch.length += (outline[(edge + 1) % count] - outline[edge]).norm();
    }
    for (int edge : partner) {
      for (const Vec2& point : {outline[edge], outline[(edge + 1) % count]}) {
        if ((point - sliver.back()).norm() > 1e-12 && (point - sliver.front()).norm() > 1e-12) sliver.push_back(point);
      }
    }
    for (int edge : side) recorded[edge] = whole[edge] = true;
    for (int edge : partner) recorded[edge] = whole[edge] = true;
    stretch.edges = side;
    stretch.edges.insert(stretch.edges.end(), partner.begin(), partner.end());
    stretch.sliver = std::move(sliver);
    result.wholeStretches.push_back(std::move(stretch));
  }
  return whole;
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
  std::vector<PieceGeometry> geometry(pieceCount);
  std::vector<std::vector<PlacedShape>> placed(pieceCount);
  std::map<int, std::vector<Chain>> chainsOfSeam;
  std::vector<Chain> ringChains;
  std::vector<std::vector<bool>> wholeOfPiece(pieceCount);  // per outline edge: left whole (not cut)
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
    PieceGeometry& shape = geometry[index];
    shape.outline = outlinePolygon(piece);
    if (signedArea(shape.outline) <= 0) {
      return invalidInput("piece " + piece.name + " has a clockwise or empty outline; pieces must be "
                          "counter-clockwise in 2D");
    }
    const int count = static_cast<int>(shape.outline.size());
    for (int edge = 0; edge < count; ++edge) {
      Box box;
      box.add(shape.outline[edge]);
      box.add(shape.outline[(edge + 1) % count]);
      shape.edgeBoxes.push_back(box);
    }
    std::vector<OutlineChain> runs = outlineChains(piece);
    shape.partnerEdge.assign(count, -1);
    if (piece.positions3d.size() == piece.positions2d.size()) {
      // A slit's two sides: edges of one seam on this piece with the same 3D end points (the nearest on the
      // paper when there are more).
      std::map<EdgeKey3, std::vector<int>> edgesOfKey;
      for (int edge = 0; edge < count; ++edge) {
        if (piece.outlineSeam[edge] >= 0) edgesOfKey[edgeKey3(piece, edge)].push_back(edge);
      }
      auto middle = [&](int edge) { return Vec2((shape.outline[edge] + shape.outline[(edge + 1) % count]) / 2); };
      for (const auto& entry : edgesOfKey) {
        for (int edge : entry.second) {
          for (int other : entry.second) {
            if (other == edge || piece.outlineSeam[other] != piece.outlineSeam[edge]) continue;
            const int& partner = shape.partnerEdge[edge];
            if (partner < 0 || (middle(other) - middle(edge)).norm() < (middle(partner) - middle(edge)).norm()) {
              shape.partnerEdge[edge] = other;
            }
          }
        }
      }
    }
    const std::size_t stretchesBefore = result.wholeStretches.size();
    wholeOfPiece[index] = wholeSlitEdges(piece, shape.outline, shape.partnerEdge, params, index, result);
    const std::vector<bool>& whole = wholeOfPiece[index];
    shape.seamOfEdge = piece.outlineSeam;
    shape.wholeEdge = whole;
    for (std::size_t stretch = stretchesBefore; stretch < result.wholeStretches.size(); ++stretch) {
      shape.slivers.push_back(result.wholeStretches[stretch].sliver);
    }
    for (OutlineChain& run : runs) {
      if (run.seam < 0) {
        ringChains.push_back(Chain{index, run.seam, std::move(run.edges)});
        continue;
      }
      // The edges left whole drop out; what is left of the chain is glued as usual, stretch by stretch.
      std::vector<Chain>& ofSeam = chainsOfSeam[run.seam];
      bool open = false;
      for (int edge : run.edges) {
        if (whole[edge]) {
          open = false;
          continue;
        }
        if (!open) ofSeam.push_back(Chain{index, run.seam, {}});
        ofSeam.back().edges.push_back(edge);
        open = true;
      }
      if (ofSeam.empty()) chainsOfSeam.erase(run.seam);
    }
  }
  {
    std::set<int> cutSeams, wholeSeams;
    for (const auto& entry : chainsOfSeam) cutSeams.insert(entry.first);
    for (const WholeStretch& stretch : result.wholeStretches) {
      result.wholeLength += stretch.length;
      if (!cutSeams.count(stretch.seam)) wholeSeams.insert(stretch.seam);
    }
    result.wholeSeamCount = static_cast<int>(wholeSeams.size());
  }
  std::map<int, int> preferredPiece;
  for (const Seam& seam : pieces.seams) {
    if (seam.pieceA >= 0) preferredPiece[seam.id] = seam.pieceA;
  }

  for (const auto& seamEntry : chainsOfSeam) {
    // Named copies, not structured bindings: C++17 lambdas cannot capture those (clang refuses).
    const int seamId = seamEntry.first;
    const auto& chains = seamEntry.second;
    result.seamIds.push_back(seamId);
    std::map<int, double> areaOnPiece;
    struct BareStretch {
      int piece = -1, chain = -1;
      std::vector<int> edges;
    };
    std::vector<BareStretch> bare;  // stretches of the chosen sides that no tab covers
    for (const std::vector<std::vector<int>>& sides : seamSides(pieces, chains)) {
      // Both sides of this connected part of the seam are fitted, chain after chain; the better one is kept.
      int bestSide = -1, bestPiece = -1;
      std::vector<std::pair<int, std::vector<Candidate>>> best;  // per chain of the side: piece, tabs
      double bestArea = -1;
      for (std::size_t side = 0; side < sides.size(); ++side) {
        if (sides[side].empty()) continue;
        std::vector<std::pair<int, std::vector<Candidate>>> fitted;
        std::map<int, std::vector<PlacedShape>> trial;
        double area = 0;
        for (int chainIndex : sides[side]) {
          const Chain& chain = chains[chainIndex];
          std::vector<PlacedShape>& placedHere = trial[chain.piece];  // this trial's tabs only
          std::vector<Candidate> tabs = chainTabs(geometry[chain.piece], chain, params, placed[chain.piece], placedHere);
          for (const Candidate& candidate : tabs) {
            placedHere.push_back({toPath(candidate.tab.polygon), boxOf(candidate.tab.polygon), candidate.tab.polygon});
          }
          area += tabsArea(tabs);
          fitted.emplace_back(chainIndex, std::move(tabs));
        }
        const int candidatePiece = chains[sides[side].front()].piece;
        bool better = area > bestArea * 1.05 + 1e-12;
        if (!better && area > bestArea * 0.95 && bestSide >= 0) {
          // About as good: honour the unfolding's choice, else give it to the piece with fewer tabs.
          auto preferred = preferredPiece.find(seamId);
          if (preferred != preferredPiece.end() && preferred->second != bestPiece) {
            better = preferred->second == candidatePiece;
          } else if (preferred == preferredPiece.end()) {
            better = result.tabsOfPiece[candidatePiece].size() < result.tabsOfPiece[bestPiece].size();
          }
        }
        if (bestSide < 0 || better) {
          bestSide = static_cast<int>(side);
          bestPiece = candidatePiece;
          best = std::move(fitted);
          bestArea = area;
        }
      }
      for (auto& [chainIndex, tabs] : best) {
        const Chain& chain = chains[chainIndex];
        std::set<int> covered;
        for (const Candidate& candidate : tabs) covered.insert(candidate.tab.edges.begin(), candidate.tab.edges.end());
        for (int edge : chain.edges) {
          const bool isCovered = covered.count(edge) > 0;
          result.coveredSeamEdgeCount += isCovered ? 1 : 0;
          result.droppedEdgeCount += isCovered ? 0 : 1;
          // Consecutive bare edges of the chain make one stretch for a glue strip.
          if (isCovered) continue;
          const bool continues = !bare.empty() && bare.back().piece == chain.piece && !bare.back().edges.empty() &&
                                 bare.back().edges.back() == edge - 1 + (edge == 0 ? static_cast<int>(geometry[chain.piece].outline.size()) : 0) &&
                                 bare.back().chain == chainIndex;
          if (!continues) bare.push_back({chain.piece, chainIndex, {}});
          bare.back().edges.push_back(edge);
        }
        for (Candidate& candidate : tabs) {
          placed[chain.piece].push_back({toPath(candidate.tab.polygon), boxOf(candidate.tab.polygon), candidate.tab.polygon});
          result.narrowedTabCount += candidate.narrowed ? 1 : 0;
          result.clippedTabCount += candidate.tab.clipped ? 1 : 0;
          result.largestOverlapArea = std::max(result.largestOverlapArea, candidate.overlap);
          areaOnPiece[chain.piece] += signedArea(candidate.tab.polygon);
          result.tabsOfPiece[chain.piece].push_back(std::move(candidate.tab));
          ++result.seamTabCount;
        }
      }
      // A slit cut in three or more chains can pair two chains that the two-colouring put on the same side
      // (an odd cycle of partners): their edges have no partner on the side that was glued. Each such pair
      // of edges is glued from one of them, as a bare stretch of its own.
      auto has3d = [&](int piece) { return pieces.pieces[piece].positions3d.size() == pieces.pieces[piece].positions2d.size(); };
      if (bestSide >= 0 && std::all_of(chains.begin(), chains.end(), [&](const Chain& chain) { return has3d(chain.piece); })) {
        std::set<EdgeKey3> onGluedSide, orphanDone;
        for (int chainIndex : sides[bestSide]) {
          for (int edge : chains[chainIndex].edges) onGluedSide.insert(edgeKey3(pieces.pieces[chains[chainIndex].piece], edge));
        }
        for (int chainIndex : sides[1 - bestSide]) {
          const Chain& chain = chains[chainIndex];
          const int count = static_cast<int>(geometry[chain.piece].outline.size());
          bool open = false;
          for (int edge : chain.edges) {
            const EdgeKey3 key = edgeKey3(pieces.pieces[chain.piece], edge);
            if (onGluedSide.count(key) || !orphanDone.insert(key).second) {
              open = false;
              continue;
            }
            const bool continues = open && !bare.empty() && bare.back().edges.back() == (edge + count - 1) % count;
            if (!continues) bare.push_back({chain.piece, chainIndex, {}});
            bare.back().edges.push_back(edge);
            ++result.droppedEdgeCount;
            open = true;
          }
        }
      }
    }
    int carrier = -1;
    for (const auto& [piece, area] : areaOnPiece) {
      if (carrier < 0 || area > areaOnPiece[carrier]) carrier = piece;
    }
    result.tabPieceOfSeam.push_back(carrier);
    // Glue strips on the bare stretches: all of them when the seam has no tab, else the longer ones.
    // A short bare stretch goes without a strip only if it is short on the lantern too: stretches that meet
    // end to end in 3D (across the mouth of a dart of the piece, which interrupts the seam on the paper but
    // not on the lantern) count as one.
    std::vector<double> bareLength(bare.size(), 0);
    std::vector<int> group(bare.size());
    {
      auto pointKey = [&](int piece, int slot) {
        const Piece& owner = pieces.pieces[piece];
        const Vec3& point = owner.positions3d.size() == owner.positions2d.size() ? owner.positions3d[owner.outline[slot]]
                                                                                   : Vec3(owner.positions2d[owner.outline[slot]].x(), owner.positions2d[owner.outline[slot]].y(), piece);
        return std::array<long long, 3>{std::llround(point.x() * 1e7), std::llround(point.y() * 1e7), std::llround(point.z() * 1e7)};
      };
      std::map<std::array<long long, 3>, int> stretchAtPoint;
      std::function<int(int)> root = [&](int index) { return group[index] == index ? index : group[index] = root(group[index]); };
      for (std::size_t index = 0; index < bare.size(); ++index) {
        group[index] = static_cast<int>(index);
        const Polygon2& outline = geometry[bare[index].piece].outline;
        const int count = static_cast<int>(outline.size());
        for (int edge : bare[index].edges) bareLength[index] += (outline[(edge + 1) % count] - outline[edge]).norm();
        for (int slot : {bare[index].edges.front(), (bare[index].edges.back() + 1) % count}) {
          auto found = stretchAtPoint.emplace(pointKey(bare[index].piece, slot), static_cast<int>(index));
          if (!found.second) group[root(static_cast<int>(index))] = root(found.first->second);
        }
      }
      std::vector<double> total(bare.size(), 0);
      for (std::size_t index = 0; index < bare.size(); ++index) total[root(static_cast<int>(index))] += bareLength[index];
      for (std::size_t index = 0; index < bare.size(); ++index) bareLength[index] = total[root(static_cast<int>(index))];
    }
    int strips = 0;
    for (std::size_t index = 0; index < bare.size(); ++index) {
      const BareStretch& stretch = bare[index];
      const Polygon2& outline = geometry[stretch.piece].outline;
      const int count = static_cast<int>(outline.size());
      const double length = bareLength[index];
      if (carrier >= 0 && length < params.minimumBareLength) continue;
      // Next to the paper left whole (an uncut stretch of a slit, or its closed end) a short stretch needs
      // no glue of its own: it is held at one end by the whole paper and at the other by the seam's glue.
      if (carrier >= 0 && length < params.closedEndBareLength) {
        const Piece& piece = pieces.pieces[stretch.piece];
        const int before = (stretch.edges.front() + count - 1) % count, after = (stretch.edges.back() + 1) % count;
        const std::vector<bool>& whole = wholeOfPiece[stretch.piece];
        auto closedEndAt = [&](int first, int second) {  // edges first, second meet at a slit's closed end
          return piece.positions3d.size() == piece.positions2d.size() && piece.outlineSeam[first] == seamId && piece.outlineSeam[second] == seamId &&
                 (piece.positions3d[piece.outline[first]] - piece.positions3d[piece.outline[(second + 1) % count]]).norm() <=
                     1e-9 * (1 + piece.positions3d[piece.outline[second]].norm());
        };
        // (Paper left whole on another seam, a dart beside this one, holds nothing of this seam.)
        const bool wholeBefore = whole[before] && piece.outlineSeam[before] == seamId;
        const bool wholeAfter = whole[after] && piece.outlineSeam[after] == seamId;
        if (wholeBefore || wholeAfter || closedEndAt(before, stretch.edges.front()) ||
            closedEndAt(stretch.edges.back(), after)) {
          continue;
        }
      }
      for (GlueStrip& strip : glueStripsAlong(outline, Chain{stretch.piece, seamId, stretch.edges}, params)) {
        result.glueStripEdgeCount += static_cast<int>(strip.edges.size());
        result.glueStrips.push_back(std::move(strip));
        ++strips;
      }
    }
    result.glueStripsOfSeam.push_back(strips);
    if (carrier < 0) ++(strips > 0 ? result.glueStripSeamCount : result.ungluedSeamCount);
  }

  for (const Chain& chain : ringChains) {
    std::vector<Candidate> tabs = chainTabs(geometry[chain.piece], chain, params, placed[chain.piece]);
    for (Candidate& candidate : tabs) {
      placed[chain.piece].push_back({toPath(candidate.tab.polygon), boxOf(candidate.tab.polygon), candidate.tab.polygon});
      result.narrowedTabCount += candidate.narrowed ? 1 : 0;
      result.clippedTabCount += candidate.tab.clipped ? 1 : 0;
      result.largestOverlapArea = std::max(result.largestOverlapArea, candidate.overlap);
      result.tabsOfPiece[chain.piece].push_back(std::move(candidate.tab));
      ++result.ringTabCount;
    }
  }
  return result;
}

bool insidePolygon(const Polygon2& polygon, const Vec2& point) {
  bool in = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[j];
    if ((a.y() > point.y()) != (b.y() > point.y()) &&
        point.x() < (b.x() - a.x()) * (point.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      in = !in;
    }
  }
  return in;
}

}  // namespace sky
