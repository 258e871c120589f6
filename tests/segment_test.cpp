// Feature-bounded regions and discrete curvature on shapes with known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "core/segment.h"

namespace {

using sky::Mesh;
constexpr double kPi = 3.14159265358979323846;

// An open cylinder (radius 1, height 1) closed on top by a flat fan: a sharp 90° rim.
Mesh cappedCylinder(int segments, int rows) {
  Mesh mesh;
  for (int r = 0; r <= rows; ++r)
    for (int s = 0; s < segments; ++s)
      mesh.positions.emplace_back(std::cos(2 * kPi * s / segments), std::sin(2 * kPi * s / segments), double(r) / rows);
  for (int r = 0; r < rows; ++r)
    for (int s = 0; s < segments; ++s) {
      int a = r * segments + s, b = r * segments + (s + 1) % segments;
      int c = b + segments, d = a + segments;
      mesh.triangles.push_back({a, b, c});
      mesh.triangles.push_back({a, c, d});
    }
  int centre = mesh.vertexCount();
  mesh.positions.emplace_back(0, 0, 1);
  for (int s = 0; s < segments; ++s)
    mesh.triangles.push_back({rows * segments + s, rows * segments + (s + 1) % segments, centre});
  return mesh;
}

TEST(Segment, CapAndSideAreTwoRegionsAlongTheRim) {
  const int segments = 32;
  Mesh mesh = cappedCylinder(segments, 4);
  auto topology = sky::edgeTopology(mesh);
  auto features = sky::featureEdges(mesh, topology, 35);
  int featureCount = 0;
  for (char f : features) featureCount += f;
  EXPECT_EQ(featureCount, segments);  // the rim, and not the 11.25° bends between side faces
  sky::SegmentParams params;
  std::vector<int> opening;
  for (int s = 0; s < segments; ++s) opening.push_back(s);
  auto segmentation = sky::segmentSurface(mesh, opening, features, params);
  ASSERT_EQ(segmentation.regions, 2);
  EXPECT_EQ(segmentation.mergedRegions, 0);
  int seams = 0;
  for (size_t e = 0; e < segmentation.seamEdge.size(); ++e) {
    seams += segmentation.seamEdge[e];
    if (segmentation.seamEdge[e]) {
      EXPECT_TRUE(features[e]);
    }
  }
  EXPECT_EQ(seams, segments);
  double area = segmentation.regionArea[0] + segmentation.regionArea[1];
  EXPECT_NEAR(area, sky::surfaceArea(mesh), 1e-12);
  // Gauss–Bonnet for this disc: its bottom polygon does not turn on the surface (angle π at each boundary
  // vertex), so the interior defects add up to 2π — all of it at the rim, where each vertex misses the
  // polygon's exterior angle 2π/n (the prism side and the flat top are flat everywhere else).
  EXPECT_NEAR(segmentation.regionCurvature[0] + segmentation.regionCurvature[1], 2 * kPi, 1e-9);
  auto defects = sky::angleDefects(mesh, topology);
  EXPECT_NEAR(defects[4 * segments], 2 * kPi / segments, 1e-12);  // a rim vertex
  EXPECT_NEAR(defects[mesh.vertexCount() - 1], 0, 1e-12);         // the cap's centre
  EXPECT_NEAR(defects[2 * segments], 0, 1e-12);                   // a side vertex
}

TEST(Segment, TinyRegionsJoinTheirNeighbour) {
  Mesh mesh = cappedCylinder(32, 40);  // the cap is π / (2π·1 + π) of the area ≈ 33%
  auto topology = sky::edgeTopology(mesh);
  auto features = sky::featureEdges(mesh, topology, 35);
  sky::SegmentParams params;
  params.minRegionFraction = 0.5;  // the cap is below half: it joins the side
  auto segmentation = sky::segmentSurface(mesh, {}, features, params);
  EXPECT_EQ(segmentation.regions, 1);
  EXPECT_EQ(segmentation.mergedRegions, 1);
  for (char s : segmentation.seamEdge) EXPECT_EQ(s, 0);
}

TEST(Segment, ConeApexDefectIsTheMissingAngle) {
  // A cone of half-angle α: its apex defect is 2π(1 − sin α) in the limit; for a polygonal cone it is
  // exactly 2π − n·(apex angle of one face).
  const int segments = 64;
  const double alpha = 0.4;
  Mesh mesh;
  mesh.positions.emplace_back(0, 0, 1);
  for (int s = 0; s < segments; ++s)
    mesh.positions.emplace_back(std::tan(alpha) * std::cos(2 * kPi * s / segments),
                                std::tan(alpha) * std::sin(2 * kPi * s / segments), 0);
  for (int s = 0; s < segments; ++s) mesh.triangles.push_back({1 + s, 1 + (s + 1) % segments, 0});
  auto topology = sky::edgeTopology(mesh);
  auto defects = sky::angleDefects(mesh, topology);
  sky::Vec3 u = mesh.positions[1] - mesh.positions[0], v = mesh.positions[2] - mesh.positions[0];
  double faceAngle = std::acos(u.normalized().dot(v.normalized()));
  EXPECT_NEAR(defects[0], 2 * kPi - segments * faceAngle, 1e-12);
  EXPECT_NEAR(defects[0], 2 * kPi * (1 - std::sin(alpha)), 2e-3);
  for (int s = 1; s <= segments; ++s) EXPECT_EQ(defects[s], 0);  // boundary vertices carry none
  auto segmentation = sky::segmentSurface(mesh, {}, {}, sky::SegmentParams{});
  ASSERT_EQ(segmentation.regions, 1);
  EXPECT_NEAR(segmentation.regionCurvature[0], defects[0], 1e-12);
}

}  // namespace
