// Tabs, packing and layout on analytic lanterns whose pieces are flattened exactly here (triangles placed
// one by one from their 3D edge lengths): cylinder gores with a flat cap, sphere gores meeting at the
// pole, a frustum band with a cone cap (each cut open along one ruling, so a seam joins a piece to itself).
// The piece builders at the top are shared with export_test.cpp and pattern_files_test.cpp, which include
// this file with SKY_PATTERN_PIECES_ONLY defined (the tests folder has no shared header of ours).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <queue>
#include <set>

#include "core/layout.h"
#include "core/pack.h"
#include "core/tabs.h"

namespace patterntest {

using sky::Piece;
using sky::PieceSet;
using sky::Vec2;
using sky::Vec3;
constexpr double kPi = 3.14159265358979323846;

// Lays the triangles out in the plane, breadth-first across shared edges, each new vertex from its two
// 3D edge lengths (ALGORITHMS.md §5). The pieces built here have no interior vertices, so this is exact.
inline void unfold(Piece& piece) {
  const int triangleCount = static_cast<int>(piece.triangles.size());
  piece.positions2d.assign(piece.positions3d.size(), Vec2::Zero());
  std::vector<bool> placedVertex(piece.positions3d.size(), false), placedTriangle(triangleCount, false);
  std::map<std::pair<int, int>, std::vector<int>> trianglesOfEdge;
  for (int t = 0; t < triangleCount; ++t) {
    for (int k = 0; k < 3; ++k) {
      const int a = piece.triangles[t][k], b = piece.triangles[t][(k + 1) % 3];
      trianglesOfEdge[{std::min(a, b), std::max(a, b)}].push_back(t);
    }
  }
  auto length = [&](int a, int b) { return (piece.positions3d[a] - piece.positions3d[b]).norm(); };
  const auto& first = piece.triangles[0];
  piece.positions2d[first[0]] = Vec2::Zero();
  piece.positions2d[first[1]] = Vec2(length(first[0], first[1]), 0);
  std::queue<int> queue;
  auto placeThird = [&](int p, int q, int r) {  // (p, q, r) counter-clockwise
    const Vec2 from = piece.positions2d[p], to = piece.positions2d[q];
    const double edge = (to - from).norm();
    const Vec2 along = (to - from) / edge, left(-along.y(), along.x());
    const double lpr = length(p, r), lqr = length(q, r);
    const double a = (lpr * lpr - lqr * lqr + edge * edge) / (2 * edge);
    const double h = std::sqrt(std::max(0.0, lpr * lpr - a * a));
    piece.positions2d[r] = from + a * along + h * left;
    placedVertex[r] = true;
  };
  placedVertex[first[0]] = placedVertex[first[1]] = true;
  placeThird(first[0], first[1], first[2]);
  placedTriangle[0] = true;
  queue.push(0);
  while (!queue.empty()) {
    const int t = queue.front();
    queue.pop();
    for (int k = 0; k < 3; ++k) {
      const int a = piece.triangles[t][k], b = piece.triangles[t][(k + 1) % 3];
      for (int other : trianglesOfEdge[{std::min(a, b), std::max(a, b)}]) {
        if (placedTriangle[other]) continue;
        const auto& tri = piece.triangles[other];
        for (int m = 0; m < 3; ++m) {
          if (placedVertex[tri[m]] && placedVertex[tri[(m + 1) % 3]] && !placedVertex[tri[(m + 2) % 3]]) {
            placeThird(tri[m], tri[(m + 1) % 3], tri[(m + 2) % 3]);
            break;
          }
        }
        placedTriangle[other] = true;
        queue.push(other);
      }
    }
  }
}

// Outline from the boundary loop; each boundary edge's seam from its 3D end points.
inline void outlineOf(Piece& piece, const std::function<int(const Vec3&, const Vec3&)>& seamOf) {
  sky::Mesh mesh;
  mesh.positions = piece.positions3d;
  mesh.triangles = piece.triangles;
  const auto topology = sky::edgeTopology(mesh);
  const auto loops = sky::boundaryLoops(mesh, topology);
  piece.outline = loops.at(0);
  piece.outlineSeam.clear();
  for (std::size_t i = 0; i < piece.outline.size(); ++i) {
    const int a = piece.outline[i], b = piece.outline[(i + 1) % piece.outline.size()];
    piece.outlineSeam.push_back(seamOf(piece.positions3d[a], piece.positions3d[b]));
  }
}

inline void addSeams(PieceSet& set) {
  std::map<int, std::vector<int>> sides;
  std::map<int, double> lengthOf;
  for (int index = 0; index < static_cast<int>(set.pieces.size()); ++index) {
    const Piece& piece = set.pieces[index];
    for (std::size_t i = 0; i < piece.outline.size(); ++i) {
      const int seam = piece.outlineSeam[i];
      if (seam < 0) continue;
      if (sides[seam].empty() || sides[seam].back() != index || sides[seam].size() == 1) sides[seam].push_back(index);
      const Vec3 a = piece.positions3d[piece.outline[i]];
      const Vec3 b = piece.positions3d[piece.outline[(i + 1) % piece.outline.size()]];
      lengthOf[seam] += (a - b).norm() / 2;  // each seam is walked once per side
    }
  }
  for (const auto& [id, pieces] : sides) {
    sky::Seam seam;
    seam.id = id;
    seam.pieceA = -1;
    seam.pieceB = pieces.size() > 1 ? pieces[1] : pieces[0];
    seam.length = lengthOf[id];
    set.seams.push_back(seam);
  }
}

inline double angleOf(const Vec3& point) {
  double angle = std::atan2(point.y(), point.x());
  return angle < -1e-9 ? angle + 2 * kPi : angle;
}

// n gores of a cylinder (radius, height; rows of quads) and a flat n-gon cap. Seams 1..n are the meridians
// (seam i+1 at angle 2πi/n), n+1..2n the gore tops against the cap; the bottom is the ring.
inline PieceSet cylinderLantern(int gores = 8, double radius = 0.12, double height = 0.45, int rows = 4) {
  PieceSet set;
  auto meridianSeam = [gores](double angle) {
    const int index = static_cast<int>(std::lround(angle / (2 * kPi / gores))) % gores;
    return index + 1;
  };
  for (int gore = 0; gore < gores; ++gore) {
    Piece piece;
    piece.name = "A" + std::to_string(gore + 1);
    const double left = 2 * kPi * gore / gores, right = 2 * kPi * (gore + 1) / gores;
    for (int row = 0; row <= rows; ++row) {
      const double z = height * row / rows;
      piece.positions3d.emplace_back(radius * std::cos(left), radius * std::sin(left), z);
      piece.positions3d.emplace_back(radius * std::cos(right), radius * std::sin(right), z);
    }
    for (int row = 0; row < rows; ++row) {
      const int l0 = 2 * row, r0 = 2 * row + 1, l1 = 2 * row + 2, r1 = 2 * row + 3;
      piece.triangles.push_back({l0, r0, r1});
      piece.triangles.push_back({l0, r1, l1});
    }
    unfold(piece);
    outlineOf(piece, [&](const Vec3& a, const Vec3& b) {
      if (a.z() < 1e-9 && b.z() < 1e-9) return -1;
      if (a.z() > height - 1e-9 && b.z() > height - 1e-9) return gores + 1 + gore;
      return meridianSeam(std::abs(angleOf(a) - left) < 1e-6 || std::abs(angleOf(a) - left - 2 * kPi) < 1e-6 ? left : right);
    });
    set.pieces.push_back(std::move(piece));
  }
  Piece cap;
  cap.name = "B1";
  cap.positions3d.emplace_back(0, 0, height);
  for (int k = 0; k < gores; ++k) {
    const double angle = 2 * kPi * k / gores;
    cap.positions3d.emplace_back(radius * std::cos(angle), radius * std::sin(angle), height);
  }
  for (int k = 0; k < gores; ++k) cap.triangles.push_back({0, 1 + k, 1 + (k + 1) % gores});
  unfold(cap);
  outlineOf(cap, [&](const Vec3& a, const Vec3& b) {
    const double mid = angleOf((a + b) / 2);
    return gores + 1 + static_cast<int>(std::floor(mid / (2 * kPi / gores)));
  });
  set.pieces.push_back(std::move(cap));
  addSeams(set);
  return set;
}

// n gores of a polyhedral sphere (lat-long grid) cut open at the bottom latitude; every gore ends in the
// pole. Seam i+1 is the meridian at angle 2πi/n; the bottom edges are the ring.
inline PieceSet sphereLantern(int gores = 8, double radius = 0.22, int rows = 10, double bottomPolar = 2.5) {
  PieceSet set;
  const Vec3 pole(0, 0, radius);
  for (int gore = 0; gore < gores; ++gore) {
    Piece piece;
    piece.name = "A" + std::to_string(gore + 1);
    const double left = 2 * kPi * gore / gores, right = 2 * kPi * (gore + 1) / gores;
    for (int row = 0; row < rows; ++row) {
      const double polar = bottomPolar * (1.0 - double(row) / rows);
      const double ring = radius * std::sin(polar), z = radius * std::cos(polar);
      piece.positions3d.emplace_back(ring * std::cos(left), ring * std::sin(left), z);
      piece.positions3d.emplace_back(ring * std::cos(right), ring * std::sin(right), z);
    }
    piece.positions3d.push_back(pole);
    const int apex = 2 * rows;
    for (int row = 0; row + 1 < rows; ++row) {
      const int l0 = 2 * row, r0 = 2 * row + 1, l1 = 2 * row + 2, r1 = 2 * row + 3;
      piece.triangles.push_back({l0, r0, r1});
      piece.triangles.push_back({l0, r1, l1});
    }
    piece.triangles.push_back({2 * rows - 2, 2 * rows - 1, apex});
    unfold(piece);
    const double bottomZ = radius * std::cos(bottomPolar);
    outlineOf(piece, [&](const Vec3& a, const Vec3& b) {
      if (std::abs(a.z() - bottomZ) < 1e-9 && std::abs(b.z() - bottomZ) < 1e-9) return -1;
      const Vec3 off = (a - pole).norm() > 1e-9 ? a : b;
      const bool onLeft = std::abs(std::remainder(angleOf(off) - left, 2 * kPi)) < 1e-6;
      return (onLeft ? gore : (gore + 1) % gores) + 1;
    });
    set.pieces.push_back(std::move(piece));
  }
  addSeams(set);
  return set;
}

// A frustum band (bottom radius r1, top r2, height h; the ring at the bottom) cut along the ruling at angle
// 0 (seam 1, joining the band to itself), and a cone cap above it (seam 2 against the band's top, seam 3 its
// own cut). The band flattens to an annular sector with outer radius ρ2 = l·r2/(r2 − r1).
inline PieceSet frustumLantern(double r1 = 0.05, double r2 = 0.1, double height = 0.15, double capHeight = 0.1,
                               int segments = 24) {
  PieceSet set;
  Piece band;
  band.name = "A1";
  for (int k = 0; k <= segments; ++k) {
    const double angle = 2 * kPi * k / segments;
    band.positions3d.emplace_back(r1 * std::cos(angle), r1 * std::sin(angle), 0);
    band.positions3d.emplace_back(r2 * std::cos(angle), r2 * std::sin(angle), height);
  }
  for (int k = 0; k < segments; ++k) {
    const int b0 = 2 * k, t0 = 2 * k + 1, b1 = 2 * k + 2, t1 = 2 * k + 3;
    band.triangles.push_back({b0, b1, t1});
    band.triangles.push_back({b0, t1, t0});
  }
  unfold(band);
  outlineOf(band, [&](const Vec3& a, const Vec3& b) {
    if (a.z() < 1e-9 && b.z() < 1e-9) return -1;
    if (a.z() > height - 1e-9 && b.z() > height - 1e-9) return 2;
    return 1;
  });
  set.pieces.push_back(std::move(band));

  Piece cap;
  cap.name = "B1";
  for (int k = 0; k <= segments; ++k) {
    const double angle = 2 * kPi * k / segments;
    cap.positions3d.emplace_back(r2 * std::cos(angle), r2 * std::sin(angle), height);
  }
  cap.positions3d.emplace_back(0, 0, height + capHeight);
  const int apex = segments + 1;
  for (int k = 0; k < segments; ++k) cap.triangles.push_back({k, k + 1, apex});
  unfold(cap);
  outlineOf(cap, [&](const Vec3& a, const Vec3& b) {
    if (std::abs(a.z() - height) < 1e-9 && std::abs(b.z() - height) < 1e-9) return 2;
    return 3;
  });
  set.pieces.push_back(std::move(cap));
  addSeams(set);
  return set;
}

// A cone (base radius, height; the base is the ring) cut open along the ruling at angle 0, whose two sides
// are seam 1 on the one piece. Its sector spans 2π·r/l of the plane: at height 0 a whole disk, so the cut's two
// sides lie on each other (a slit); a low cone leaves a thin wedge between them.
inline PieceSet slitCone(double radius = 0.1, double height = 0, int segments = 24) {
  PieceSet set;
  Piece cone;
  cone.name = "A1";
  for (int k = 0; k <= segments; ++k) {
    const double angle = 2 * kPi * k / segments;
    cone.positions3d.emplace_back(radius * std::cos(angle), radius * std::sin(angle), 0);
  }
  cone.positions3d.emplace_back(0, 0, height);
  const int apex = segments + 1;
  for (int k = 0; k < segments; ++k) cone.triangles.push_back({k, k + 1, apex});
  unfold(cone);
  // The cut's edges end at the apex, above the centre; the rest is the rim.
  outlineOf(cone, [&](const Vec3& a, const Vec3& b) { return a.head<2>().norm() < 1e-12 || b.head<2>().norm() < 1e-12 ? 1 : -1; });
  set.pieces.push_back(std::move(cone));
  addSeams(set);
  return set;
}

// Every seam is glued: each seam edge lies under a tab or a glue strip, on its own side or on the other
// side's edge with the same 3D end points. Only stretches shorter than minimumBareLength on seams that have
// tabs may stay bare (the corners that slanted tab ends leave).
// `nearWholeAnywhere`: allow closedEndBareLength on any stretch of a tabbed seam, not only beside whole paper
// (real pieces, where which stretch lies beside the closed end is not worked out here).
inline void expectEverySeamGlued(const PieceSet& set, const sky::TabsResult& tabs, const sky::TabParams& params = {},
                                 bool nearWholeAnywhere = false) {
  auto key = [](const Vec3& a, const Vec3& b) {
    auto round = [](const Vec3& p) {
      return std::array<long long, 3>{std::llround(p.x() * 1e7), std::llround(p.y() * 1e7), std::llround(p.z() * 1e7)};
    };
    // By value: std::minmax of two temporaries returns references to them, dangling after this line.
    const auto first = round(a), second = round(b);
    return second < first ? std::make_pair(second, first) : std::make_pair(first, second);
  };
  auto edgeKey = [&](int piece, int edge) {
    const Piece& p = set.pieces[piece];
    return key(p.positions3d[p.outline[edge]], p.positions3d[p.outline[(edge + 1) % p.outline.size()]]);
  };
  std::set<decltype(edgeKey(0, 0))> glued;
  std::set<int> tabbedSeams;
  for (std::size_t piece = 0; piece < set.pieces.size(); ++piece) {
    for (const auto& tab : tabs.tabsOfPiece[piece]) {
      if (tab.seam < 0) continue;
      tabbedSeams.insert(tab.seam);
      for (int edge : tab.edges) glued.insert(edgeKey(static_cast<int>(piece), edge));
    }
  }
  for (const auto& strip : tabs.glueStrips) {
    for (int edge : strip.edges) glued.insert(edgeKey(strip.piece, edge));
  }
  // A slit left uncut next to its closed end is held by the paper itself: its sides must really touch there.
  std::set<std::pair<int, int>> wholeEdges;
  for (const auto& stretch : tabs.wholeStretches) {
    for (int edge : stretch.edges) wholeEdges.insert({stretch.piece, edge});
  }
  for (const auto& stretch : tabs.wholeStretches) {
    const Piece& p = set.pieces[stretch.piece];
    const int count = static_cast<int>(p.outline.size());
    // edges: one side from the closed end outward, then the other side's; each edge of the first side ends
    // at a point whose other copy lies within the opening (the closed end itself may meet the outline again
    // elsewhere, so only the far ends are measured).
    const std::size_t sideEdges = stretch.edges.size() / 2;
    for (std::size_t slot = 0; slot < stretch.edges.size(); ++slot) {
      const int edge = stretch.edges[slot];
      glued.insert(edgeKey(stretch.piece, edge));
      EXPECT_EQ(p.outlineSeam[edge], stretch.seam);
      if (slot >= sideEdges) continue;
      for (int end : {(edge + 1) % count}) {
        double nearest = 1e300;
        for (int other = 0; other < count; ++other) {
          if (other != end && (p.positions3d[p.outline[other]] - p.positions3d[p.outline[end]]).norm() < 1e-12) {
            nearest = std::min(nearest, (p.positions2d[p.outline[other]] - p.positions2d[p.outline[end]]).norm());
          }
        }
        // The closed end itself has no second copy.
        if (nearest < 1e300) EXPECT_LE(nearest, params.wholeSlitOpening + 1e-12) << p.name << " seam " << stretch.seam;
      }
    }
  }
  for (std::size_t k = 0; k < tabs.seamIds.size(); ++k) {
    EXPECT_TRUE(tabs.tabPieceOfSeam[k] >= 0 || tabs.glueStripsOfSeam[k] > 0) << "seam " << tabs.seamIds[k] << " has no glue";
  }
  EXPECT_EQ(tabs.ungluedSeamCount, 0);
  for (std::size_t piece = 0; piece < set.pieces.size(); ++piece) {
    const Piece& p = set.pieces[piece];
    const int count = static_cast<int>(p.outline.size());
    for (const sky::OutlineChain& chain : sky::outlineChains(p)) {
      if (chain.seam < 0) continue;
      const bool tabbed = tabbedSeams.count(chain.seam) > 0;
      // Next to paper left whole (an uncut stretch, or a slit's closed end: the outline edge beyond the
      // chain is on the same seam) a tabbed seam may stay bare a little longer.
      auto wholeBeside = [&](int edge) {
        if (wholeEdges.count({static_cast<int>(piece), edge})) return true;
        return false;
      };
      const int beforeChain = (chain.edges.front() + count - 1) % count, afterChain = (chain.edges.back() + 1) % count;
      double bare = 0;
      std::size_t runStart = 0;
      for (std::size_t slot = 0; slot <= chain.edges.size(); ++slot) {
        if (slot < chain.edges.size() && !glued.count(edgeKey(static_cast<int>(piece), chain.edges[slot]))) {
          const int edge = chain.edges[slot];
          if (bare == 0) runStart = slot;
          bare += (p.positions2d[p.outline[(edge + 1) % count]] - p.positions2d[p.outline[edge]]).norm();
          continue;
        }
        if (bare > 0) {
          const int before = runStart == 0 ? beforeChain : chain.edges[runStart - 1];
          const int after = slot == chain.edges.size() ? afterChain : chain.edges[slot];
          const bool byWholePaper = nearWholeAnywhere || wholeBeside(before) || wholeBeside(after) ||
                                    (runStart == 0 && p.outlineSeam[beforeChain] == chain.seam) ||
                                    (slot == chain.edges.size() && p.outlineSeam[afterChain] == chain.seam);
          const double allowed =
              tabbed ? std::max(params.minimumBareLength, byWholePaper ? params.closedEndBareLength : 0.0) + 1e-12 : 0.0;
          EXPECT_LE(bare, allowed) << p.name << " seam " << chain.seam << " is bare for " << bare * 1000 << " mm";
        }
        bare = 0;
      }
    }
  }
}

// Every polygon a placed piece puts on its sheet: the outline and its tabs.
inline std::vector<sky::Polygon2> piecePolygons(const sky::PatternPiece& piece) {
  std::vector<sky::Polygon2> polygons = {piece.outlinePolygon()};
  for (const auto& tab : piece.tabs) polygons.push_back(tab.polygon);
  for (auto& polygon : polygons) {
    if (sky::signedArea(polygon) < 0) std::reverse(polygon.begin(), polygon.end());
  }
  return polygons;
}

}  // namespace patterntest

#ifndef SKY_PATTERN_PIECES_ONLY

using namespace patterntest;

namespace {

// The unfolding used by the tests is exact: every triangle keeps its 3D edge lengths.
void expectIsometric(const PieceSet& set) {
  for (const Piece& piece : set.pieces) {
    for (const auto& tri : piece.triangles) {
      for (int k = 0; k < 3; ++k) {
        const int a = tri[k], b = tri[(k + 1) % 3];
        EXPECT_NEAR((piece.positions2d[a] - piece.positions2d[b]).norm(),
                    (piece.positions3d[a] - piece.positions3d[b]).norm(), 1e-12);
      }
    }
    EXPECT_GT(sky::signedArea(sky::outlinePolygon(piece)), 0) << piece.name;
  }
}

void expectTabsClear(const PieceSet& set, const sky::TabsResult& tabs) {
  for (std::size_t index = 0; index < set.pieces.size(); ++index) {
    const auto outline = sky::outlinePolygon(set.pieces[index]);
    const auto& pieceTabs = tabs.tabsOfPiece[index];
    for (std::size_t i = 0; i < pieceTabs.size(); ++i) {
      EXPECT_GT(sky::signedArea(pieceTabs[i].polygon), 0);
      EXPECT_LT(sky::intersectionArea({pieceTabs[i].polygon}, {outline}), 1e-10)
          << set.pieces[index].name << " tab " << i << " overlaps its piece";
      for (std::size_t j = i + 1; j < pieceTabs.size(); ++j) {
        EXPECT_LT(sky::intersectionArea({pieceTabs[i].polygon}, {pieceTabs[j].polygon}), 1e-10)
            << set.pieces[index].name << " tabs " << i << " and " << j << " overlap";
      }
    }
  }
}


}  // namespace

TEST(TestPieces, AnalyticLanternsFlattenExactly) {
  expectIsometric(cylinderLantern());
  expectIsometric(sphereLantern());
  const PieceSet frustum = frustumLantern();
  expectIsometric(frustum);
  // The band is an annular sector (ALGORITHMS.md §5): every ruling passes through the cone's apex, so in
  // the plane the top vertices lie at ρ2 = l·r2/(r2 − r1) from one point and the bottom ones at ρ2 − l.
  const double slant = std::hypot(0.05, 0.15), outer = slant * 0.1 / 0.05;
  const Piece& band = frustum.pieces[0];
  const Vec2 a = band.positions2d[1], b = band.positions2d[25], c = band.positions2d[49];  // three top vertices
  const double d = 2 * (a.x() * (b.y() - c.y()) + b.x() * (c.y() - a.y()) + c.x() * (a.y() - b.y()));
  const Vec2 centre((a.squaredNorm() * (b.y() - c.y()) + b.squaredNorm() * (c.y() - a.y()) + c.squaredNorm() * (a.y() - b.y())) / d,
                    (a.squaredNorm() * (c.x() - b.x()) + b.squaredNorm() * (a.x() - c.x()) + c.squaredNorm() * (b.x() - a.x())) / d);
  for (int k = 0; k <= 24; ++k) {
    EXPECT_NEAR((band.positions2d[2 * k + 1] - centre).norm(), outer, 1e-9);
    EXPECT_NEAR((band.positions2d[2 * k] - centre).norm(), outer - slant, 1e-9);
  }
  const Vec2 first = band.positions2d[1] - centre, last = band.positions2d[49] - centre;
  double swept = std::acos(first.normalized().dot(last.normalized()));
  if (swept < kPi / 2) swept = 2 * kPi - swept;  // not expected here: Θ ≈ 114°
  EXPECT_NEAR(swept, 24 * 2 * std::asin(0.1 * std::sin(kPi / 24) / outer), 1e-9);
  EXPECT_NEAR(swept, 2 * kPi * 0.1 / outer, 0.01);  // the polygon's angle approaches the smooth cone's
}

TEST(Tabs, CylinderGoresGetOneTabSidePerSeamAndOverlapNothing) {
  const PieceSet set = cylinderLantern();
  auto tabs = sky::glueTabs(set);
  ASSERT_TRUE(tabs.ok()) << tabs.error().message;
  expectTabsClear(set, *tabs);
  expectEverySeamGlued(set, *tabs);
  EXPECT_TRUE(tabs->glueStrips.empty());  // straight seams between different gores: tabs fit everywhere
  EXPECT_LT(tabs->largestOverlapArea, 1e-10);
  ASSERT_EQ(tabs->seamIds.size(), 16u);
  for (std::size_t k = 0; k < tabs->seamIds.size(); ++k) {
    EXPECT_GE(tabs->tabPieceOfSeam[k], 0) << "seam " << tabs->seamIds[k] << " has no tab";
  }
  EXPECT_EQ(tabs->droppedEdgeCount, 0);
  // Every seam edge on the carrying side has a tab, on that side only.
  int seamEdges = 0;
  for (const auto& piece : set.pieces) {
    for (int seam : piece.outlineSeam) seamEdges += seam >= 0 ? 1 : 0;
  }
  // (One tab now covers a whole run of edges: the count of edges under tabs is what must match.)
  EXPECT_EQ(tabs->coveredSeamEdgeCount * 2, seamEdges);
  // The meridians are straight and the cap's sides single edges: one continuous tab per seam.
  EXPECT_EQ(tabs->seamTabCount, 16);
  int edgesUnderTabs = 0;
  for (std::size_t index = 0; index < set.pieces.size(); ++index) {
    const Piece& piece = set.pieces[index];
    const int count = static_cast<int>(piece.outline.size());
    for (const auto& tab : tabs->tabsOfPiece[index]) {
      if (tab.seam < 0) continue;
      const auto position = std::find(tabs->seamIds.begin(), tabs->seamIds.end(), tab.seam);
      EXPECT_EQ(tabs->tabPieceOfSeam[position - tabs->seamIds.begin()], static_cast<int>(index));
      // The fold runs along the tab's edges, end to end: as long as they are, from the first edge's start to
      // the last edge's end, and every edge under the tab carries its seam.
      ASSERT_FALSE(tab.edges.empty());
      EXPECT_EQ(tab.outlineEdge, tab.edges.front());
      double edgesLength = 0, foldLength = 0;
      for (std::size_t k = 0; k < tab.edges.size(); ++k) {
        const int edge = tab.edges[k];
        EXPECT_EQ(piece.outlineSeam[edge], tab.seam);
        if (k > 0) EXPECT_EQ(edge, (tab.edges[k - 1] + 1) % count);
        edgesLength += (piece.positions2d[piece.outline[(edge + 1) % count]] - piece.positions2d[piece.outline[edge]]).norm();
      }
      for (std::size_t k = 1; k < tab.fold.size(); ++k) foldLength += (tab.fold[k] - tab.fold[k - 1]).norm();
      EXPECT_NEAR(foldLength, edgesLength, 1e-12);
      EXPECT_NEAR((tab.foldFrom - piece.positions2d[piece.outline[tab.edges.front()]]).norm(), 0, 1e-12);
      EXPECT_NEAR((tab.foldTo - piece.positions2d[piece.outline[(tab.edges.back() + 1) % count]]).norm(), 0, 1e-12);
      // Unclipped, the polygon starts with the fold walked backwards.
      if (!tab.clipped) EXPECT_NEAR((tab.polygon.front() - tab.foldTo).norm(), 0, 1e-12);
      edgesUnderTabs += static_cast<int>(tab.edges.size());
    }
  }
  EXPECT_EQ(edgesUnderTabs * 2, seamEdges);
  // The meridian seams alternate: no gore carries all its tabs while another carries none.
  int fewest = 1 << 20, most = 0;
  for (int gore = 0; gore < 8; ++gore) {
    int meridianTabs = 0;
    for (const auto& tab : tabs->tabsOfPiece[gore]) meridianTabs += (tab.seam >= 1 && tab.seam <= 8) ? 1 : 0;
    fewest = std::min(fewest, meridianTabs);
    most = std::max(most, meridianTabs);
  }
  EXPECT_LE(most - fewest, 4);  // 4 rows: one meridian more or less
  // The ring gets a row of tabs on every gore (8 gores × 0.092 m of ring / 30 mm ≈ 3 each).
  EXPECT_GE(tabs->ringTabCount, 16);
}

TEST(Tabs, ConeCapAndSectorBandWithSelfSeamsOverlapNothing) {
  const PieceSet set = frustumLantern();
  auto tabs = sky::glueTabs(set);
  ASSERT_TRUE(tabs.ok()) << tabs.error().message;
  expectTabsClear(set, *tabs);
  expectEverySeamGlued(set, *tabs);
  ASSERT_EQ(tabs->seamIds, (std::vector<int>{1, 2, 3}));
  for (int piece : tabs->tabPieceOfSeam) EXPECT_GE(piece, 0);
  // The self-seams (1 on the band, 3 on the cap) carry tabs on one of their two sides only.
  for (int seam : {1, 3}) {
    const int piece = seam == 1 ? 0 : 1;
    std::set<int> edges;
    for (const auto& tab : tabs->tabsOfPiece[piece]) {
      if (tab.seam == seam) edges.insert(tab.outlineEdge);
    }
    EXPECT_GE(edges.size(), 1u);
    int chainEdges = 0;
    for (int value : set.pieces[piece].outlineSeam) chainEdges += value == seam ? 1 : 0;
    EXPECT_LE(static_cast<int>(edges.size()), chainEdges / 2);
  }
}

TEST(Tabs, SphereGoresCurvedSeams) {
  const PieceSet set = sphereLantern();
  auto tabs = sky::glueTabs(set);
  ASSERT_TRUE(tabs.ok()) << tabs.error().message;
  expectTabsClear(set, *tabs);
  expectEverySeamGlued(set, *tabs);
  EXPECT_EQ(tabs->seamIds.size(), 8u);
  // The last edge before the pole is short and sharp; everything else must have its tab.
  EXPECT_LE(tabs->droppedEdgeCount, 8);
  // (Per edge before tabs were merged; now: the edges under tabs.)
  EXPECT_GE(tabs->coveredSeamEdgeCount, 8 * 9);
  // A gore's side curls by about 50° in the plane: two or three tabs per meridian, not one per edge.
  EXPECT_GE(tabs->seamTabCount, 8);
  EXPECT_LE(tabs->seamTabCount, 8 * 3);
}

namespace {
double distanceToPolyline(const sky::Polygon2& line, const Vec2& point) {
  double nearest = 1e300;
  for (std::size_t i = 1; i < line.size(); ++i) {
    const Vec2 along = line[i] - line[i - 1];
    const double t = std::clamp((point - line[i - 1]).dot(along) / along.squaredNorm(), 0.0, 1.0);
    nearest = std::min(nearest, (point - (line[i - 1] + t * along)).norm());
  }
  return nearest;
}
}  // namespace

TEST(Tabs, ASlitWhoseSidesTouchIsLeftWhole) {
  // A flat disk cut along a radius: the cut's two sides lie on each other. A cone 4 mm high leaves a wedge
  // 0.5 mm wide at the rim. Neither is worth cutting: the slit is left whole, with nothing to glue.
  for (const double height : {0.0, 0.004}) {
    const PieceSet set = slitCone(0.1, height);
    sky::TabParams params;
    auto tabs = sky::glueTabs(set, params);
    ASSERT_TRUE(tabs.ok()) << tabs.error().message;
    expectTabsClear(set, *tabs);
    expectEverySeamGlued(set, *tabs, params);
    EXPECT_TRUE(tabs->seamIds.empty()) << "height " << height;
    EXPECT_TRUE(tabs->glueStrips.empty());
    EXPECT_EQ(tabs->wholeSeamCount, 1);
    EXPECT_EQ(tabs->ungluedSeamCount, 0);
    ASSERT_EQ(tabs->wholeStretches.size(), 1u);
    const sky::WholeStretch& stretch = tabs->wholeStretches.front();
    EXPECT_EQ(stretch.seam, 1);
    ASSERT_EQ(stretch.edges.size(), 2u);  // both sides of the cut
    EXPECT_NEAR(stretch.length, std::hypot(0.1, height), 1e-12);
    EXPECT_NEAR(tabs->wholeLength, stretch.length, 1e-12);
    // The sliver between the sides: the triangle of the wedge left in, 0.5 mm wide at the rim (none for the disk).
    const double slant = std::hypot(0.1, height);
    // The angle the unrolled 24-sided cone lacks of a whole disk: 24 apex angles of its triangles.
    const double missing = 2 * kPi - 24 * 2 * std::asin(0.1 * std::sin(kPi / 24) / slant);
    EXPECT_NEAR(std::abs(sky::signedArea(stretch.sliver)), slant * slant * std::sin(missing) / 2, 1e-9 * slant * slant);
    // Only the ring is tabbed.
    EXPECT_EQ(tabs->seamTabCount, 0);
    EXPECT_GT(tabs->ringTabCount, 0);
  }
  // A wider wedge is cut: the cone 8 mm high opens 2 mm at the rim.
  sky::TabParams params;
  auto tabs = sky::glueTabs(slitCone(0.1, 0.008), params);
  ASSERT_TRUE(tabs.ok()) << tabs.error().message;
  EXPECT_TRUE(tabs->wholeStretches.empty());
  EXPECT_EQ(tabs->seamIds, std::vector<int>{1});
  // And nothing is left whole when asked so.
  params.wholeSlitOpening = 0;
  tabs = sky::glueTabs(slitCone(0.1, 0.0), params);
  ASSERT_TRUE(tabs.ok()) << tabs.error().message;
  EXPECT_TRUE(tabs->wholeStretches.empty());
  EXPECT_EQ(tabs->glueStrips.size(), 1u);
}

TEST(Tabs, ANarrowWedgeIsFilledByAFlapOfItsOwnPaper) {
  // A cone 8 mm high cut along a ruling leaves a wedge 2 mm wide at the rim: too wide to leave whole, too
  // narrow for a tab beside it. The wedge's paper stays on one side as a flap, cut along the other side only:
  // a triangle from the apex to the rim that stops the kerf short of the other side. No glue strip.
  const PieceSet set = slitCone(0.1, 0.008);
  sky::TabParams params;
  auto tabs = sky::glueTabs(set, params);
  ASSERT_TRUE(tabs.ok()) << tabs.error().message;
  expectTabsClear(set, *tabs);
  expectEverySeamGlued(set, *tabs, params);
  ASSERT_EQ(tabs->seamIds, std::vector<int>{1});
  EXPECT_EQ(tabs->tabPieceOfSeam[0], 0);
  EXPECT_TRUE(tabs->glueStrips.empty());
  EXPECT_TRUE(tabs->wholeStretches.empty());
  const Piece& cone = set.pieces[0];
  const int count = static_cast<int>(cone.outline.size());
  std::vector<const sky::Tab*> flaps;
  for (const auto& tab : tabs->tabsOfPiece[0]) {
    if (tab.seam == 1) flaps.push_back(&tab);
  }
  ASSERT_EQ(flaps.size(), 1u);
  const sky::Tab& flap = *flaps.front();
  EXPECT_TRUE(flap.wedgeFill);
  ASSERT_EQ(flap.edges.size(), 1u);
  // The two sides of the cut: the flap's fold is one of them, the other is its partner.
  int other = -1;
  for (int edge = 0; edge < count; ++edge) {
    if (cone.outlineSeam[edge] == 1 && edge != flap.edges[0]) other = edge;
  }
  ASSERT_GE(other, 0);
  const Vec2 apex = cone.positions2d[cone.positions3d.size() - 1];
  const Vec2 foldRim = cone.positions2d[cone.outline[flap.edges[0]]] == apex ? cone.positions2d[cone.outline[(flap.edges[0] + 1) % count]]
                                                                              : cone.positions2d[cone.outline[flap.edges[0]]];
  const Vec2 otherA = cone.positions2d[cone.outline[other]], otherB = cone.positions2d[cone.outline[(other + 1) % count]];
  const Vec2 otherRim = otherA == apex ? otherB : otherA;
  const double opening = (otherRim - foldRim).norm();
  EXPECT_NEAR(opening, 0.002, 0.0002);
  // Every point of the flap lies in the wedge (the triangle apex, fold rim, other rim) and keeps the kerf
  // off the other side, to within Clipper's rounding (0.1 µm).
  const sky::Polygon2 wedge = {apex, foldRim, otherRim};
  for (const Vec2& point : flap.polygon) {
    EXPECT_GE(distanceToPolyline({otherA, otherB}, point), params.wedgeKerf - 1e-6);
    const double cross1 = (foldRim - apex).x() * (point - apex).y() - (foldRim - apex).y() * (point - apex).x();
    const double cross2 = (otherRim - apex).x() * (point - apex).y() - (otherRim - apex).y() * (point - apex).x();
    EXPECT_LE(cross1 * cross2, 1e-12) << "a flap point outside the wedge";
  }
  // Its area: the wedge less the kerf along the other side (≈ 100 mm² − 20 mm²; the round ends of the kerf
  // and the slanted end at the rim take a little more).
  const double slant = std::hypot(0.1, 0.008);
  const double expected = 0.5 * slant * opening - params.wedgeKerf * slant;
  EXPECT_NEAR(sky::signedArea(flap.polygon), expected, 0.1 * expected);
  // The fold runs along the side it hangs on, from near the apex (where the wedge is narrower than the
  // kerf, the flap has no paper) to the rim.
  double foldLength = 0;
  for (std::size_t k = 1; k < flap.fold.size(); ++k) foldLength += (flap.fold[k] - flap.fold[k - 1]).norm();
  EXPECT_GT(foldLength, 0.8 * slant);
  // Without flaps (a kerf of 0) the same wedge gets a glue strip, as before flaps.
  params.wedgeKerf = 0;
  auto without = sky::glueTabs(set, params);
  ASSERT_TRUE(without.ok());
  EXPECT_EQ(without->glueStrips.size(), 1u);
}

TEST(Tabs, ASlitGetsAGlueStripInsteadOfATab) {
  // A flat disk cut along a radius, when nothing is left whole: the cut's two sides lie on each other, no tab
  // and no flap fits between them, so the cut gets a glue strip.
  for (const double height : {0.0}) {
    const PieceSet set = slitCone(0.1, height);
    sky::TabParams params;
    params.wholeSlitOpening = 0;
    auto tabs = sky::glueTabs(set, params);
    ASSERT_TRUE(tabs.ok()) << tabs.error().message;
    expectTabsClear(set, *tabs);
    expectEverySeamGlued(set, *tabs, params);
    ASSERT_EQ(tabs->seamIds, std::vector<int>{1});
    EXPECT_EQ(tabs->tabPieceOfSeam[0], -1) << "height " << height;
    EXPECT_EQ(tabs->glueStripSeamCount, 1);
    ASSERT_EQ(tabs->glueStripsOfSeam[0], 1);  // a straight cut: one strip
    const sky::GlueStrip& strip = tabs->glueStrips.front();
    EXPECT_EQ(strip.seam, 1);
    EXPECT_EQ(strip.piece, 0);
    // Under one side of the cut, all of it: as long as the ruling, twice the tab width wide, square ends.
    const double slant = std::hypot(0.1, height);
    EXPECT_NEAR(strip.length, slant, 1e-12);
    ASSERT_EQ(strip.edges.size(), 1u);
    EXPECT_EQ(set.pieces[0].outlineSeam[strip.edges[0]], 1);
    EXPECT_GT(sky::signedArea(strip.polygon), 0);
    EXPECT_NEAR(sky::signedArea(strip.polygon), 2 * params.tabWidth * slant, 1e-8);
    double farthest = 0;
    for (const Vec2& point : strip.polygon) farthest = std::max(farthest, distanceToPolyline(strip.centre, point));
    EXPECT_NEAR(farthest, params.tabWidth, 1e-6);
    // The strip's centre is the cut itself: from the apex (the one vertex off the ring) to the rim.
    const Piece& cone = set.pieces[0];
    const Vec2 from = cone.positions2d[cone.outline[strip.edges[0]]];
    const Vec2 to = cone.positions2d[cone.outline[(strip.edges[0] + 1) % cone.outline.size()]];
    EXPECT_NEAR((strip.centre.front() - from).norm(), 0, 1e-12);
    EXPECT_NEAR((strip.centre.back() - to).norm(), 0, 1e-12);
    EXPECT_EQ(tabs->glueStripEdgeCount, 1);
    EXPECT_EQ(tabs->droppedEdgeCount, 1);
  }
}

TEST(Tabs, ShortSeamGetsAGluePatchAtLeastTheMinimumLong) {
  // A 3 mm seam between two triangles is too short for any tab with slanted ends: it gets a strip, made
  // minimumGlueStripLength long along the seam so there is something to hold.
  PieceSet set;
  for (int side = 0; side < 2; ++side) {
    Piece piece;
    piece.name = side ? "A2" : "A1";
    const double y = side ? -0.04 : 0.04;
    piece.positions3d = {Vec3(0, 0, 0), Vec3(0.003, 0, 0), Vec3(0.0015, y, 0)};
    piece.triangles = {side ? sky::Triangle{1, 0, 2} : sky::Triangle{0, 1, 2}};
    unfold(piece);
    outlineOf(piece, [](const Vec3& a, const Vec3& b) { return std::abs(a.y()) < 1e-12 && std::abs(b.y()) < 1e-12 ? 1 : -1; });
    set.pieces.push_back(std::move(piece));
  }
  addSeams(set);
  sky::TabParams params;
  auto tabs = sky::glueTabs(set, params);
  ASSERT_TRUE(tabs.ok()) << tabs.error().message;
  expectEverySeamGlued(set, *tabs, params);
  ASSERT_EQ(tabs->glueStrips.size(), 1u);
  const sky::GlueStrip& strip = tabs->glueStrips.front();
  EXPECT_NEAR(strip.length, 0.003, 1e-12);
  EXPECT_NEAR(sky::signedArea(strip.polygon), 2 * params.tabWidth * params.minimumGlueStripLength, 1e-8);
}

TEST(Tabs, AShortRunBetweenCornersIsTakenIntoTheTabBeside) {
  // Two flat pieces either side of a zigzag seam: 40 mm, a 5 mm step at 40° each way, 40 mm. The corners cut
  // the seam into three runs; the step is too short for a tab with slanted ends of its own. Without
  // absorbing it gets a loose strip; with it, the tab before it runs on round the corner and covers it.
  const double step = 0.005, turn = 40 * kPi / 180;
  const Vec3 p0(0, 0, 0), p1(0.04, 0, 0), p2 = p1 + step * Vec3(std::cos(turn), std::sin(turn), 0), p3 = p2 + Vec3(0.04, 0, 0);
  PieceSet set;
  for (int side = 0; side < 2; ++side) {
    Piece piece;
    piece.name = side ? "A2" : "A1";
    const double y = side ? 0.03 : -0.03;
    piece.positions3d = {p0, p1, p2, p3, Vec3(p3.x(), y, 0), Vec3(0, y, 0)};
    piece.triangles = side ? std::vector<sky::Triangle>{{0, 1, 5}, {1, 2, 5}, {2, 3, 4}, {2, 4, 5}}
                           : std::vector<sky::Triangle>{{5, 4, 1}, {5, 1, 0}, {1, 4, 2}, {2, 4, 3}};
    unfold(piece);
    outlineOf(piece, [](const Vec3& a, const Vec3& b) { return std::abs(a.y()) < 0.01 && std::abs(b.y()) < 0.01 ? 1 : -1; });
    set.pieces.push_back(std::move(piece));
  }
  addSeams(set);
  sky::TabParams params;
  params.absorbRunLength = 0;
  auto apart = sky::glueTabs(set, params);
  ASSERT_TRUE(apart.ok()) << apart.error().message;
  expectTabsClear(set, *apart);
  expectEverySeamGlued(set, *apart, params);
  ASSERT_EQ(apart->glueStrips.size(), 1u);
  EXPECT_NEAR(apart->glueStrips.front().length, step, 1e-12);

  params = sky::TabParams{};
  auto absorbed = sky::glueTabs(set, params);
  ASSERT_TRUE(absorbed.ok()) << absorbed.error().message;
  expectTabsClear(set, *absorbed);
  expectEverySeamGlued(set, *absorbed, params);
  EXPECT_TRUE(absorbed->glueStrips.empty());
  EXPECT_EQ(absorbed->seamTabCount, 2);  // two tabs, one of them round a corner
  const int carrier = absorbed->tabPieceOfSeam.at(0);
  ASSERT_GE(carrier, 0);
  std::set<int> covered;
  for (const auto& tab : absorbed->tabsOfPiece[carrier]) {
    if (tab.seam == 1) covered.insert(tab.edges.begin(), tab.edges.end());
  }
  EXPECT_EQ(covered.size(), 3u);  // every edge of the seam under a tab
}

TEST(Tabs, RejectsClockwiseOutline) {
  PieceSet set = cylinderLantern(4);
  std::reverse(set.pieces[0].outline.begin(), set.pieces[0].outline.end());
  auto tabs = sky::glueTabs(set);
  ASSERT_FALSE(tabs.ok());
  EXPECT_NE(tabs.error().message.find("A1"), std::string::npos);
}

namespace {
sky::Polygon2 rectangle(double width, double height) { return {{0, 0}, {width, 0}, {width, height}, {0, height}}; }

void expectPackedClear(const std::vector<sky::PackItem>& items, const sky::PackResult& packing,
                       const sky::PackParams& params) {
  std::vector<std::vector<sky::Polygon2>> placed(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    for (auto polygon : items[i].polygons) {
      for (auto& point : polygon) point = packing.placements[i].apply(point);
      placed[i].push_back(polygon);
    }
    EXPECT_LT(sky::areaOutsideRectangle(placed[i], params.usableMin, params.usableMax), 1e-12) << items[i].name;
  }
  for (std::size_t i = 0; i < items.size(); ++i) {
    for (std::size_t j = i + 1; j < items.size(); ++j) {
      if (packing.placements[i].sheet != packing.placements[j].sheet) continue;
      EXPECT_LT(sky::intersectionArea(placed[i], placed[j]), 1e-12) << items[i].name << " / " << items[j].name;
    }
  }
}
}  // namespace

TEST(Pack, FourRectanglesPerSheet) {
  std::vector<sky::PackItem> items;
  for (int i = 0; i < 8; ++i) items.push_back({"R" + std::to_string(i), {rectangle(0.23, 0.36)}});
  sky::PackParams params;  // usable 0.48 × 0.73
  auto packing = sky::packOnSheets(items, params);
  ASSERT_TRUE(packing.ok()) << packing.error().message;
  EXPECT_EQ(packing->sheetCount, 2);
  expectPackedClear(items, *packing, params);
  for (double fill : packing->sheetFill) EXPECT_GT(fill, 0.9);
}

TEST(Pack, RotatesALongStripToFit) {
  std::vector<sky::PackItem> items = {{"strip", {rectangle(0.7, 0.05)}}};
  sky::PackParams params;
  auto packing = sky::packOnSheets(items, params);
  ASSERT_TRUE(packing.ok()) << packing.error().message;
  EXPECT_NEAR(std::abs(std::sin(packing->placements[0].rotation)), 1.0, 1e-9);
  expectPackedClear(items, *packing, params);
}

TEST(Pack, InterlocksTrianglesByTheirRealOutlines) {
  // Two right triangles whose bounding boxes each fill the sheet: only real outlines put both on one sheet.
  const sky::Polygon2 triangle = {{0, 0}, {0.28, 0}, {0, 0.18}};
  std::vector<sky::PackItem> items = {{"T1", {triangle}}, {"T2", {triangle}}};
  sky::PackParams params;
  params.usableMin = Vec2(0.01, 0.01);
  params.usableMax = Vec2(0.30, 0.20);
  auto packing = sky::packOnSheets(items, params);
  ASSERT_TRUE(packing.ok()) << packing.error().message;
  EXPECT_EQ(packing->sheetCount, 1);
  expectPackedClear(items, *packing, params);
}

double segmentDistance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  auto toSegment = [](const Vec2& p, const Vec2& q, const Vec2& r) {
    const double t = std::clamp((p - q).dot(r - q) / (r - q).squaredNorm(), 0.0, 1.0);
    return (p - (q + t * (r - q))).norm();
  };
  const auto cross = [](const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); };
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a), d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  if (d1 * d2 < 0 && d3 * d4 < 0) return 0;
  return std::min({toSegment(a, c, d), toSegment(b, c, d), toSegment(c, a, b), toSegment(d, a, b)});
}

TEST(Pack, KeepsTheSpacingBetweenThinSlantedSlivers) {
  // Slivers far thinner than a cell, slanted so no cell centre need fall inside them: the raster covers every
  // cell an item touches, so packed items still keep the spacing (here 2 mm on 1 mm cells).
  std::vector<sky::PackItem> items;
  for (int i = 0; i < 12; ++i) {
    const double angle = 0.3 + 0.1 * i;
    const Vec2 along(std::cos(angle), std::sin(angle)), across(-std::sin(angle), std::cos(angle));
    const double length = 0.12, thickness = 0.0002;
    items.push_back({"S" + std::to_string(i), {{Vec2::Zero(), length * along, length * along + thickness * across, thickness * across}}});
  }
  sky::PackParams params;
  params.usableMin = Vec2(0.01, 0.01);
  params.usableMax = Vec2(0.21, 0.29);
  auto packing = sky::packOnSheets(items, params);
  ASSERT_TRUE(packing.ok()) << packing.error().message;
  expectPackedClear(items, *packing, params);
  std::vector<sky::Polygon2> placed;
  for (std::size_t i = 0; i < items.size(); ++i) {
    sky::Polygon2 polygon = items[i].polygons[0];
    for (auto& point : polygon) point = packing->placements[i].apply(point);
    placed.push_back(polygon);
  }
  for (std::size_t i = 0; i < placed.size(); ++i) {
    for (std::size_t j = i + 1; j < placed.size(); ++j) {
      if (packing->placements[i].sheet != packing->placements[j].sheet) continue;
      double nearest = 1e9;
      for (std::size_t a = 0; a < 4; ++a) {
        for (std::size_t b = 0; b < 4; ++b) {
          nearest = std::min(nearest, segmentDistance(placed[i][a], placed[i][(a + 1) % 4], placed[j][b], placed[j][(b + 1) % 4]));
        }
      }
      EXPECT_GE(nearest, params.spacing - 1e-9) << items[i].name << " / " << items[j].name;
    }
  }
  // Fill is the items' own area over the usable area.
  double area = 0;
  for (int sheet = 0; sheet < packing->sheetCount; ++sheet) area += packing->sheetFill[sheet];
  EXPECT_NEAR(area * 0.2 * 0.28, 12 * 0.12 * 0.0002, 1e-9);
}

TEST(Pack, TooLargeItemIsAnErrorThatSaysSo) {
  std::vector<sky::PackItem> items = {{"A7", {rectangle(0.9, 0.9)}}};
  auto packing = sky::packOnSheets(items, {});
  ASSERT_FALSE(packing.ok());
  EXPECT_NE(packing.error().message.find("A7"), std::string::npos);
  EXPECT_NE(packing.error().message.find("does not fit"), std::string::npos);
}

namespace {

void expectPatternSound(const sky::Pattern& pattern) {
  const Vec2 low(pattern.sheetMargin, pattern.sheetMargin);
  const Vec2 high(pattern.sheetWidth - pattern.sheetMargin, pattern.sheetHeight - pattern.sheetMargin);
  for (const auto& piece : pattern.pieces) {
    ASSERT_GE(piece.sheet, 0);
    ASSERT_LT(piece.sheet, pattern.sheetCount);
    EXPECT_LT(sky::areaOutsideRectangle(piece.outlinePolygon().empty() ? std::vector<sky::Polygon2>{} : piecePolygons(piece), low, high), 1e-12)
        << piece.id << " leaves the sheet's margins";
  }
  for (std::size_t i = 0; i < pattern.pieces.size(); ++i) {
    for (std::size_t j = i + 1; j < pattern.pieces.size(); ++j) {
      if (pattern.pieces[i].sheet != pattern.pieces[j].sheet) continue;
      EXPECT_LT(sky::intersectionArea(piecePolygons(pattern.pieces[i]), piecePolygons(pattern.pieces[j])), 1e-12)
          << pattern.pieces[i].id << " overlaps " << pattern.pieces[j].id;
    }
  }
  // Glue strips are packed like pieces: inside the margins, clear of the pieces and of each other.
  for (std::size_t i = 0; i < pattern.glueStrips.size(); ++i) {
    const auto& strip = pattern.glueStrips[i];
    ASSERT_GE(strip.sheet, 0);
    ASSERT_LT(strip.sheet, pattern.sheetCount);
    EXPECT_LT(sky::areaOutsideRectangle({strip.polygon}, low, high), 1e-12) << "glue strip of seam " << strip.seam;
    for (const auto& piece : pattern.pieces) {
      if (piece.sheet != strip.sheet) continue;
      EXPECT_LT(sky::intersectionArea({strip.polygon}, piecePolygons(piece)), 1e-12) << "glue strip of seam " << strip.seam << " on " << piece.id;
    }
    for (std::size_t j = i + 1; j < pattern.glueStrips.size(); ++j) {
      if (pattern.glueStrips[j].sheet != strip.sheet) continue;
      EXPECT_LT(sky::intersectionArea({strip.polygon}, {pattern.glueStrips[j].polygon}), 1e-12) << "glue strips " << i << ", " << j;
    }
  }
  // Tabs on the sheet still overlap neither their piece nor each other (the mirror and rotation keep that).
  for (const auto& piece : pattern.pieces) {
    auto polygons = piecePolygons(piece);
    for (std::size_t i = 1; i < polygons.size(); ++i) {
      EXPECT_LT(sky::intersectionArea({polygons[i]}, {polygons[0]}), 1e-10) << piece.id;
      for (std::size_t j = i + 1; j < polygons.size(); ++j) {
        EXPECT_LT(sky::intersectionArea({polygons[i]}, {polygons[j]}), 1e-10) << piece.id;
      }
    }
  }
}

bool insideOutline(const sky::Polygon2& polygon, const Vec2& point) {
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    if ((polygon[i].y() > point.y()) != (polygon[j].y() > point.y()) &&
        point.x() < (polygon[j].x() - polygon[i].x()) * (point.y() - polygon[i].y()) / (polygon[j].y() - polygon[i].y()) + polygon[i].x()) {
      inside = !inside;
    }
  }
  return inside;
}

// Every seam number appears exactly twice, inside the piece(s) on both sides of that seam, near the seam.
void expectSeamLabelsTwice(const PieceSet& set, const sky::Pattern& pattern) {
  std::map<int, int> printed;
  std::map<int, std::set<int>> pieceOfSeam;
  for (const auto& piece : set.pieces) {
    (void)piece;
  }
  for (std::size_t index = 0; index < set.pieces.size(); ++index) {
    for (int seam : set.pieces[index].outlineSeam) {
      if (seam >= 0) pieceOfSeam[seam].insert(static_cast<int>(index));
    }
  }
  for (const auto& placed : pattern.pieces) {
    const auto outline = placed.outlinePolygon();
    for (const auto& label : placed.labels) {
      if (label.kind != sky::LabelKind::Seam) continue;
      ++printed[label.seam];
      EXPECT_EQ(label.text, std::to_string(label.seam));
      EXPECT_TRUE(insideOutline(outline, label.position)) << "seam " << label.seam << " on " << placed.id;
      EXPECT_TRUE(pieceOfSeam[label.seam].count(placed.piece)) << "seam " << label.seam << " on " << placed.id;
      // Near its seam: within 1 cm of an outline edge carrying that seam.
      double nearest = 1e9;
      for (std::size_t i = 0; i < outline.size(); ++i) {
        if (placed.outlineSeam[i] != label.seam) continue;
        const Vec2 a = outline[i], b = outline[(i + 1) % outline.size()];
        const double t = std::clamp((label.position - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        nearest = std::min(nearest, (label.position - (a + t * (b - a))).norm());
      }
      EXPECT_LT(nearest, 0.01);
    }
  }
  for (const auto& [seam, pieces] : pieceOfSeam) {
    EXPECT_EQ(printed[seam], 2) << "seam " << seam;
  }
}

}  // namespace

TEST(Layout, CylinderLanternOnOneSheet) {
  const PieceSet set = cylinderLantern();
  sky::LayoutParams params;
  params.modelName = "cylinder";
  auto pattern = sky::layoutPattern(set, params);
  ASSERT_TRUE(pattern.ok()) << pattern.error().message;
  EXPECT_EQ(pattern->printMode, "tiled");  // 500 × 750 mm does not fit A4
  // 8 gores of 92 × 450 mm and a cap of 240 mm across: 2 sheets of 500 × 750 at most.
  EXPECT_LE(pattern->sheetCount, 2);
  expectPatternSound(*pattern);
  expectSeamLabelsTwice(set, *pattern);
  // Planar gores and a flat cap: no interior fold passes the 10° threshold.
  EXPECT_EQ(pattern->foldCount, 0);
  // The seam lengths on the sheet match the 3D seams: meridians are the height, tops the cap's sides.
  for (const auto& piece : pattern->pieces) {
    std::map<int, double> length2d, length3d;
    const int count = static_cast<int>(piece.outline.size());
    for (int i = 0; i < count; ++i) {
      const int a = piece.outline[i], b = piece.outline[(i + 1) % count];
      length2d[piece.outlineSeam[i]] += (piece.positions2d[a] - piece.positions2d[b]).norm();
      length3d[piece.outlineSeam[i]] += (piece.positions3d[a] - piece.positions3d[b]).norm();
    }
    for (const auto& [seam, length] : length2d) {
      EXPECT_NEAR(length, length3d[seam], 1e-12);
      if (seam >= 1 && seam <= 8) EXPECT_NEAR(length, 0.45, 1e-12);
      if (seam > 8) EXPECT_NEAR(length, 2 * 0.12 * std::sin(kPi / 8), 1e-12);
    }
  }
  // Labels: one piece id each; up arrows on the gores, none on the flat cap.
  for (const auto& piece : pattern->pieces) {
    int ids = 0;
    for (const auto& label : piece.labels) ids += label.kind == sky::LabelKind::Piece && label.text == piece.id;
    EXPECT_EQ(ids, 1) << piece.id;
    if (piece.id == "B1") {
      EXPECT_TRUE(piece.marks.empty());
    } else {
      EXPECT_EQ(piece.marks.size(), 2u) << piece.id;  // shaft and head
      // The arrow points along the gore towards its top seam (the cap side).
      const Vec2 shaft = piece.marks[0][1] - piece.marks[0][0];
      Vec2 top = Vec2::Zero(), bottom = Vec2::Zero();
      int tops = 0, bottoms = 0;
      for (std::size_t v = 0; v < piece.positions3d.size(); ++v) {
        if (piece.positions3d[v].z() > 0.449) { top += piece.positions2d[v]; ++tops; }
        if (piece.positions3d[v].z() < 0.001) { bottom += piece.positions2d[v]; ++bottoms; }
      }
      const Vec2 upOnSheet = (top / tops - bottom / bottoms).normalized();
      EXPECT_GT(shaft.normalized().dot(upOnSheet), 0.999) << piece.id;
    }
  }
  EXPECT_EQ(pattern->buildOrder.front(), "B1");  // the crown first
  EXPECT_EQ(pattern->buildOrder.size(), set.pieces.size());
}

TEST(Layout, GlueStripsArePackedLabelledAndClear) {
  // A disk cut along a radius, cut all along (nothing left whole): its sides touch, so it needs a glue strip.
  const PieceSet set = slitCone(0.1, 0);
  sky::LayoutParams params;
  params.modelName = "slit cone";
  sky::TabParams tabParams = sky::tabParamsOf(params);
  tabParams.wholeSlitOpening = 0;
  auto tabs = sky::glueTabs(set, tabParams);
  ASSERT_TRUE(tabs.ok()) << tabs.error().message;
  auto sheets = sky::layoutSheets(set, *tabs, params);
  ASSERT_TRUE(sheets.ok()) << sheets.error().message;
  auto pattern = sky::paginatePattern(*sheets, params);
  ASSERT_TRUE(pattern.ok()) << pattern.error().message;
  expectPatternSound(*pattern);
  ASSERT_EQ(pattern->glueStrips.size(), 1u);
  EXPECT_EQ(pattern->seamCount, 1);
  EXPECT_EQ(pattern->seamsWithTabs, 0);
  EXPECT_EQ(pattern->seamsWithGlueStripsOnly, 1);
  EXPECT_EQ(pattern->ungluedSeams, 0);
  const sky::PatternGlueStrip& strip = pattern->glueStrips.front();
  EXPECT_EQ(strip.seam, 1);
  EXPECT_EQ(strip.pieceId, "A1");
  ASSERT_GE(strip.sheet, 0);
  ASSERT_LT(strip.sheet, pattern->sheetCount);
  // Inside the margins, clear of every piece with its tabs on its sheet.
  const Vec2 low(pattern->sheetMargin, pattern->sheetMargin);
  const Vec2 high(pattern->sheetWidth - pattern->sheetMargin, pattern->sheetHeight - pattern->sheetMargin);
  EXPECT_LT(sky::areaOutsideRectangle({strip.polygon}, low, high), 1e-12);
  for (const auto& piece : pattern->pieces) {
    if (piece.sheet == strip.sheet) EXPECT_LT(sky::intersectionArea({strip.polygon}, piecePolygons(piece)), 1e-12);
  }
  // On the sheet it keeps its shape: the centre as long as the seam in 3D, the strip the tab width either side.
  double centreLength = 0;
  for (std::size_t i = 1; i < strip.centre.size(); ++i) centreLength += (strip.centre[i] - strip.centre[i - 1]).norm();
  EXPECT_NEAR(centreLength, 0.1, 1e-9);
  EXPECT_NEAR(std::abs(sky::signedArea(strip.polygon)), 2 * params.tabWidth * centreLength, 1e-8);
  // Labelled with its seam number and what it is, both on the strip.
  ASSERT_EQ(strip.labels.size(), 2u);
  EXPECT_EQ(strip.labels[0].text, "1");
  EXPECT_EQ(strip.labels[0].kind, sky::LabelKind::Seam);
  EXPECT_EQ(strip.labels[1].text, "glue strip");
  for (const auto& label : strip.labels) {
    EXPECT_TRUE(insideOutline(strip.polygon, label.position)) << label.text;
    EXPECT_GE(label.height, 0.0025) << label.text;  // readable
  }
  // The seam's number is still printed on both sides of the cut on the piece.
  expectSeamLabelsTwice(set, *pattern);
}

TEST(Layout, ASlitLeftWholeIsNotCut) {
  // The slit cone 4 mm high: its slit is left whole, so the piece's cut line is one loop round the sector and
  // the sliver, the apex lies inside it, and the slit gets no seam number.
  const PieceSet set = slitCone(0.1, 0.004);
  auto pattern = sky::layoutPattern(set, sky::LayoutParams{});
  ASSERT_TRUE(pattern.ok()) << pattern.error().message;
  expectPatternSound(*pattern);
  EXPECT_EQ(pattern->seamCount, 0);
  EXPECT_EQ(pattern->seamsLeftWhole, 1);
  EXPECT_NEAR(pattern->wholeSlitLength, std::hypot(0.1, 0.004), 1e-12);
  EXPECT_TRUE(pattern->glueStrips.empty());
  const sky::PatternPiece& piece = pattern->pieces.front();
  ASSERT_EQ(piece.cut.size(), 1u);
  const Vec2 apex = piece.positions2d[set.pieces[0].positions3d.size() - 1];
  double nearestCut = 1e300;
  for (std::size_t i = 0; i < piece.cut[0].size(); ++i) nearestCut = std::min(nearestCut, (piece.cut[0][i] - apex).norm());
  EXPECT_GT(nearestCut, 0.05) << "the cut should not reach the apex";
  EXPECT_TRUE(insideOutline(piece.cut[0], apex + Vec2(1e-4, 1e-4)));
  for (const auto& label : piece.labels) EXPECT_NE(label.kind, sky::LabelKind::Seam) << label.text;
}

TEST(Layout, SheetsFromTabsMadeBeforehandAreTheSame) {
  // A caller keeps the tabs (they do not depend on the sheet) and re-packs for a new sheet size.
  const PieceSet set = sphereLantern();
  sky::LayoutParams params;
  auto tabs = sky::glueTabs(set, sky::tabParamsOf(params));
  ASSERT_TRUE(tabs.ok()) << tabs.error().message;
  for (const double sheetWidth : {0.5, 0.42}) {
    params.sheetWidth = sheetWidth;
    auto direct = sky::layoutSheets(set, params);
    auto reused = sky::layoutSheets(set, *tabs, params);
    ASSERT_TRUE(direct.ok() && reused.ok());
    ASSERT_EQ(direct->pieces.size(), reused->pieces.size());
    EXPECT_EQ(direct->sheetCount, reused->sheetCount);
    for (std::size_t i = 0; i < direct->pieces.size(); ++i) {
      EXPECT_EQ(direct->pieces[i].sheet, reused->pieces[i].sheet);
      EXPECT_EQ(direct->pieces[i].translation, reused->pieces[i].translation);
      EXPECT_EQ(direct->pieces[i].tabs.size(), reused->pieces[i].tabs.size());
    }
  }
  auto wrong = sky::layoutSheets(cylinderLantern(), *tabs, params);
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.error().message.find("make them again"), std::string::npos);
}

TEST(Layout, SphereGoresFoldMountainsAboveThreshold) {
  const PieceSet set = sphereLantern();
  sky::LayoutParams params;
  auto pattern = sky::layoutPattern(set, params);
  ASSERT_TRUE(pattern.ok()) << pattern.error().message;
  expectPatternSound(*pattern);
  expectSeamLabelsTwice(set, *pattern);
  // The latitude edges between rows bend by about 2.5 rad / 10 rows ≈ 14° > 10°: mountains (convex).
  int mountains = 0, valleys = 0;
  for (const auto& piece : pattern->pieces) {
    for (const auto& fold : piece.folds) {
      if (fold.kind == sky::FoldKind::Mountain) ++mountains;
      if (fold.kind == sky::FoldKind::Valley) ++valleys;
      if (fold.kind != sky::FoldKind::Tab) EXPECT_GT(fold.angleDegrees, 10);
    }
  }
  EXPECT_EQ(valleys, 0);
  EXPECT_GE(mountains, 8 * 8);
  EXPECT_EQ(pattern->foldCount, mountains);
  params.foldThresholdDegrees = 60;
  auto fewer = sky::layoutPattern(set, params);
  ASSERT_TRUE(fewer.ok());
  EXPECT_EQ(fewer->foldCount, 0);
}

TEST(Layout, ValleyFoldsOnASaddleLikeInwardBend) {
  // Two triangles folded inward (a V seen from outside): the shared edge is a valley.
  Piece piece;
  piece.name = "A1";
  piece.positions3d = {Vec3(0, 0, 0), Vec3(0.1, 0, 0), Vec3(0.05, 0.05, 0.03), Vec3(0.05, -0.05, 0.03)};
  piece.triangles = {{0, 1, 2}, {1, 0, 3}};
  unfold(piece);
  // Normals point to +z-ish for the first triangle; the far vertex of the second lies above it: concave.
  auto folds = sky::pieceFolds(piece, 10);
  ASSERT_EQ(folds.size(), 1u);
  EXPECT_EQ(folds[0].kind, sky::FoldKind::Valley);
  piece.positions3d[2].z() = -0.03;
  piece.positions3d[3].z() = -0.03;
  folds = sky::pieceFolds(piece, 10);
  ASSERT_EQ(folds.size(), 1u);
  EXPECT_EQ(folds[0].kind, sky::FoldKind::Mountain);
}

TEST(Layout, FrustumAndConeWithSelfSeams) {
  const PieceSet set = frustumLantern();
  auto pattern = sky::layoutPattern(set, {});
  ASSERT_TRUE(pattern.ok()) << pattern.error().message;
  expectPatternSound(*pattern);
  expectSeamLabelsTwice(set, *pattern);
}

TEST(Layout, DirectModeWhenTheSheetIsThePage) {
  const PieceSet set = cylinderLantern(12, 0.05, 0.2, 3);
  sky::LayoutParams params;
  params.sheetWidth = 0.210;
  params.sheetHeight = 0.297;
  auto pattern = sky::layoutPattern(set, params);
  ASSERT_TRUE(pattern.ok()) << pattern.error().message;
  EXPECT_EQ(pattern->printMode, "direct");
  EXPECT_EQ(pattern->pages.size(), static_cast<std::size_t>(pattern->sheetCount));
  expectPatternSound(*pattern);
  // Pieces stay clear of the legend at the bottom of each page.
  for (const auto& piece : pattern->pieces) {
    for (const auto& polygon : piecePolygons(piece)) {
      for (const Vec2& point : polygon) EXPECT_LT(point.y(), 0.297 - 0.01 - params.footerHeight + 1e-9);
    }
  }
  for (const auto& page : pattern->pages) {
    EXPECT_DOUBLE_EQ(page.width, 0.210);
    EXPECT_DOUBLE_EQ(page.height, 0.297);
    ASSERT_GE(page.labels.size(), 2u);
    EXPECT_NE(page.labels[0].text.find("page " + std::to_string(page.number) + " of"), std::string::npos);
  }
}

TEST(Layout, TilesRebuildTheSheetAtTheirAlignmentMarks) {
  const PieceSet set = cylinderLantern();
  sky::LayoutParams params;
  params.modelName = "cylinder";
  auto pattern = sky::layoutPattern(set, params);
  ASSERT_TRUE(pattern.ok()) << pattern.error().message;
  ASSERT_EQ(pattern->printMode, "tiled");
  const int perSheet = pattern->tileRows * pattern->tileColumns;
  EXPECT_EQ(static_cast<int>(pattern->pages.size()), perSheet * pattern->sheetCount);
  EXPECT_GT(perSheet, 1);
  for (int sheet = 0; sheet < pattern->sheetCount; ++sheet) {
    // Assemble tile by tile: each tile is placed where its shared marks coincide with those of the tile
    // already placed to its left or above — using only page coordinates of the marks.
    std::map<std::pair<int, int>, const sky::Page*> tiles;
    for (const auto& page : pattern->pages) {
      if (page.sheet == sheet) tiles[{page.row, page.column}] = &page;
    }
    std::map<std::pair<int, int>, Vec2> offset;  // assembled position of each page's (0, 0)
    for (int row = 0; row < pattern->tileRows; ++row) {
      for (int column = 0; column < pattern->tileColumns; ++column) {
        const sky::Page* page = tiles.at({row, column});
        EXPECT_EQ(page->tileName, std::string(1, char('A' + row)) + std::to_string(column + 1));
        bool haveLabel = false;
        for (const auto& label : page->labels) {
          haveLabel = haveLabel || (label.text.find("tile " + page->tileName) != std::string::npos &&
                                    label.text.find("sheet " + std::to_string(sheet + 1) + " of " +
                                                    std::to_string(pattern->sheetCount)) != std::string::npos);
        }
        EXPECT_TRUE(haveLabel) << page->tileName;
        if (row == 0 && column == 0) {
          offset[{0, 0}] = Vec2::Zero();
          continue;
        }
        const auto neighbourKey = column > 0 ? std::make_pair(row, column - 1) : std::make_pair(row - 1, column);
        const sky::Page* neighbour = tiles.at(neighbourKey);
        int shared = 0;
        Vec2 sum = Vec2::Zero();
        for (const auto& mark : page->marks) {
          for (const auto& other : neighbour->marks) {
            if ((mark.position - other.position).norm() > 1e-12 || mark.shape != other.shape) continue;
            // Where the mark is printed on each page.
            const Vec2 here = page->toPage(mark.position), there = neighbour->toPage(other.position);
            sum += offset[neighbourKey] + there - here;
            ++shared;
          }
        }
        ASSERT_GE(shared, 2) << "tile " << page->tileName << " shares no marks with its neighbour";
        offset[{row, column}] = sum / shared;
      }
    }
    // Every point of the sheet is printed on some tile, and every tile that prints it puts it at the same
    // place in the assembly; the assembly is the sheet, shifted.
    const Vec2 shift = offset[{0, 0}] + tiles.at({0, 0})->toPage(Vec2::Zero());
    for (double x = 0; x <= pattern->sheetWidth + 1e-9; x += 0.005) {
      for (double y = 0; y <= pattern->sheetHeight + 1e-9; y += 0.005) {
        const Vec2 point(std::min(x, pattern->sheetWidth), std::min(y, pattern->sheetHeight));
        int covered = 0;
        for (const auto& [key, page] : tiles) {
          const Vec2 onPage = page->toPage(point);
          const Vec2 low = page->contentOrigin, high = page->contentOrigin + page->contentSize;
          if (onPage.x() < low.x() - 1e-12 || onPage.y() < low.y() - 1e-12 || onPage.x() > high.x() + 1e-12 ||
              onPage.y() > high.y() + 1e-12) {
            continue;
          }
          EXPECT_LE(onPage.x(), page->width - pattern->pageMargin + 1e-12);
          ++covered;
          const Vec2 assembled = offset[key] + onPage;
          EXPECT_NEAR((assembled - (point + shift)).norm(), 0, 1e-12);
        }
        EXPECT_GE(covered, 1) << "sheet point " << point.transpose() << " is on no tile";
      }
    }
  }
}

TEST(Layout, ErrorsSayWhatToChange) {
  const PieceSet set = cylinderLantern();
  sky::LayoutParams params;
  params.printMode = "poster";
  auto pattern = sky::layoutPattern(set, params);
  ASSERT_FALSE(pattern.ok());
  EXPECT_NE(pattern.error().message.find("direct, tiled or auto"), std::string::npos);
  params.printMode = "auto";
  params.sheetWidth = 0.21;
  params.sheetHeight = 0.297;
  pattern = sky::layoutPattern(set, params);  // 450 mm gores on A4
  ASSERT_FALSE(pattern.ok());
  EXPECT_NE(pattern.error().message.find("does not fit"), std::string::npos);
}

#endif  // SKY_PATTERN_PIECES_ONLY
