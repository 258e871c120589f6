// Exact unfolding and its checks on small patches with known answers.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "core/unfold.h"

namespace {

using sky::Triangle;
using sky::Vec2;
using sky::Vec3;
constexpr double kPi = 3.14159265358979323846;

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// A closed zig-zag band around a cone frustum, cut open: every vertex on its boundary.
void frustumStrip(int segments, std::vector<Vec3>& positions, std::vector<Triangle>& triangles) {
  for (int s = 0; s <= segments; ++s) {
    double a = 2 * kPi * s / segments;
    positions.emplace_back(0.1 * std::cos(a), 0.1 * std::sin(a), 0.0);
    positions.emplace_back(0.06 * std::cos(a + 0.01), 0.06 * std::sin(a + 0.01), 0.05);
  }
  for (int s = 0; s < segments; ++s) {
    int b0 = 2 * s, t0 = 2 * s + 1, b1 = 2 * s + 2, t1 = 2 * s + 3;
    triangles.push_back({b0, b1, t0});
    triangles.push_back({t0, b1, t1});
  }
}

TEST(Unfold, StripKeepsEveryEdgeLengthAndOrientation) {
  std::vector<Vec3> positions;
  std::vector<Triangle> triangles;
  frustumStrip(40, positions, triangles);
  auto flat = sky::unfoldPatch(positions, triangles);
  ASSERT_TRUE(flat.ok()) << flat.error().message;
  for (const Triangle& t : triangles) {
    for (int k = 0; k < 3; ++k) {
      double length3 = (positions[t[k]] - positions[t[(k + 1) % 3]]).norm();
      double length2 = ((*flat)[t[k]] - (*flat)[t[(k + 1) % 3]]).norm();
      EXPECT_NEAR(length2, length3, 1e-14);
    }
    EXPECT_GT(cross2((*flat)[t[1]] - (*flat)[t[0]], (*flat)[t[2]] - (*flat)[t[0]]), 0);
  }
  // The bottom rim lands on a circle around the cone's apex (slant radius ρ = l·r₂/(r₂ − r₁) for a true cone
  // this one is twisted, so check the isometry by a second route: the strip's 2D area equals its 3D area).
  sky::Piece piece;
  piece.positions3d = positions;
  piece.positions2d = *flat;
  piece.triangles = triangles;
  auto check = sky::checkUnfolding(piece);
  EXPECT_LT(check.maxEdgeError, 1e-12);
  EXPECT_LT(check.areaError, 1e-12);
  EXPECT_FALSE(check.flipped);
  EXPECT_FALSE(check.overlaps);
}

TEST(Unfold, RefusesAPatchWithACurvedInteriorVertex) {
  // A pyramid of 6 triangles around an apex raised above the hexagon: angle sum < 2π at the apex.
  std::vector<Vec3> positions{{0, 0, 0.5}};
  std::vector<Triangle> triangles;
  for (int s = 0; s < 6; ++s) positions.emplace_back(std::cos(s * kPi / 3), std::sin(s * kPi / 3), 0);
  for (int s = 0; s < 6; ++s) triangles.push_back({1 + s, 1 + (s + 1) % 6, 0});
  auto flat = sky::unfoldPatch(positions, triangles);
  ASSERT_FALSE(flat.ok());
  EXPECT_NE(flat.error().message.find("not flat"), std::string::npos);
  // The same fan flattened across hinges that form a tree (one ruling cut) is exact: a sector.
  std::vector<std::array<int, 2>> hinges;
  for (int s = 0; s + 1 < 6; ++s) hinges.push_back({s, s + 1});
  auto corners = sky::unfoldAcrossHinges(positions, triangles, hinges);
  double sector = 0;
  for (int s = 0; s < 6; ++s) {
    const auto& c = corners[s];
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR((c[k] - c[(k + 1) % 3]).norm(),
                  (positions[triangles[s][k]] - positions[triangles[s][(k + 1) % 3]]).norm(), 1e-14);
    Vec2 u = c[0] - c[2], v = c[1] - c[2];
    sector += std::atan2(cross2(u, v), u.dot(v));
  }
  // The apex angles add up to the 3D angle sum: 6 × the apex angle of one face.
  Vec3 u = positions[1] - positions[0], v = positions[2] - positions[0];
  EXPECT_NEAR(sector, 6 * std::acos(u.normalized().dot(v.normalized())), 1e-12);
}

TEST(Unfold, SegmentsCrossOnlyProperly) {
  std::vector<Vec2> points{{0, 0}, {1, 1}, {0, 1}, {1, 0}, {2, 0}, {3, 0}, {1.5, 0}, {2.5, 0}};
  EXPECT_TRUE(sky::segmentsCross(points, {{0, 1}, {2, 3}}));    // an X
  EXPECT_FALSE(sky::segmentsCross(points, {{0, 1}, {1, 2}}));   // sharing a vertex
  EXPECT_FALSE(sky::segmentsCross(points, {{0, 3}, {3, 1}}));   // touching at an endpoint
  EXPECT_FALSE(sky::segmentsCross(points, {{4, 5}, {6, 7}}));   // collinear overlap: a shared cut line
  // Two borders grazing each other by 0.1 µm do not count as overlap at a depth of 1 µm; 10 µm does.
  std::vector<Vec2> shallow{{0, 0}, {0.01, 0}, {0.005, -1e-7}, {0.02, 1e-3}};
  EXPECT_TRUE(sky::segmentsCross(shallow, {{0, 1}, {2, 3}}));
  EXPECT_FALSE(sky::segmentsCross(shallow, {{0, 1}, {2, 3}}, 1e-6));
  std::vector<Vec2> deep{{0, 0}, {0.01, 0}, {0.005, -1e-5}, {0.02, 1e-3}};
  EXPECT_TRUE(sky::segmentsCross(deep, {{0, 1}, {2, 3}}, 1e-6));
}

TEST(Unfold, ChecksFindFlippedAndOverlappingPaper) {
  // A fan of 10 triangles of 40° each around a boundary apex: 400° of paper, so the strip overlaps itself.
  std::vector<Vec3> positions;
  std::vector<Triangle> triangles;
  // Each face gets the 40° apex angle: the rim points wind along a helix, so the 3D fan does not overlap.
  positions.emplace_back(0, 0, 0);
  double step = 40 * kPi / 180;
  Vec3 direction(1, 0, 0);
  for (int s = 0; s <= 10; ++s) {
    positions.push_back(direction);
    // Rotate by 40° about an axis tilted so consecutive directions stay 40° apart while the fan winds up.
    Eigen::AngleAxisd rotation(step, Vec3(0.3, 0, 1).normalized());
    direction = rotation * direction;
  }
  for (int s = 0; s < 10; ++s) triangles.push_back({0, 1 + s, 2 + s});
  std::vector<std::array<int, 2>> hinges;
  for (int s = 0; s + 1 < 10; ++s) hinges.push_back({s, s + 1});
  auto corners = sky::unfoldAcrossHinges(positions, triangles, hinges);
  sky::Piece piece;
  piece.positions3d.push_back(positions[0]);
  piece.positions2d.push_back(corners[0][0]);
  for (int s = 0; s < 10; ++s) {
    if (s == 0) {
      piece.positions3d.push_back(positions[1]);
      piece.positions2d.push_back(corners[0][1]);
    }
    piece.positions3d.push_back(positions[2 + s]);
    piece.positions2d.push_back(corners[s][2]);
    piece.triangles.push_back({0, 1 + s, 2 + s});
  }
  auto check = sky::checkUnfolding(piece);
  EXPECT_LT(check.maxEdgeError, 1e-12);
  EXPECT_FALSE(check.flipped);
  double apexAngle = std::acos((positions[1] - positions[0]).normalized().dot((positions[2] - positions[0]).normalized()));
  ASSERT_GT(10 * apexAngle, 2 * kPi);  // the setup really has more than a full turn of paper
  EXPECT_TRUE(check.overlaps);
  // Mirrored paper is flipped.
  sky::Piece mirrored = piece;
  for (Vec2& p : mirrored.positions2d) p.x() = -p.x();
  EXPECT_TRUE(sky::checkUnfolding(mirrored).flipped);
}

TEST(Unfold, BoundaryOfASquareRunsCounterClockwise) {
  std::vector<Triangle> triangles{{0, 1, 2}, {0, 2, 3}};
  auto loops = sky::patchBoundary(triangles, 4);
  ASSERT_EQ(loops.size(), 1u);
  ASSERT_EQ(loops[0].size(), 4u);
  std::vector<Vec2> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  double area = 0;
  for (size_t i = 0; i < 4; ++i) area += cross2(square[loops[0][i]], square[loops[0][(i + 1) % 4]]);
  EXPECT_NEAR(area / 2, 1.0, 1e-15);
}

}  // namespace
