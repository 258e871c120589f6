// Heat-method geodesic distance against shapes with known distances: a flat rectangle from one side, a
// cylinder from its rim, a hemisphere from its equator (distance R(π/2 − latitude)).
#include <gtest/gtest.h>

#include <cmath>

#include "core/geodesic.h"
#include "support/shapes.h"

namespace {

using sky::Mesh;
using sky::Vec3;
constexpr double kPi = 3.14159265358979323846;

// A width × height rectangle in the xy plane, `columns` × `rows` cells, each cut into two triangles with
// alternating diagonals (so the mesh has no preferred direction).
Mesh rectangle(double width, double height, int columns, int rows) {
  Mesh mesh;
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i <= columns; ++i) mesh.positions.emplace_back(width * i / columns, height * j / rows, 0);
  auto at = [&](int i, int j) { return j * (columns + 1) + i; };
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i) {
      if ((i + j) % 2 == 0) {
        mesh.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
        mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
      } else {
        mesh.triangles.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
        mesh.triangles.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
      }
    }
  return mesh;
}

TEST(Geodesic, RectangleFromOneSideIsTheDistanceAcross) {
  Mesh mesh = rectangle(2.0, 1.0, 40, 20);
  std::vector<int> sources;
  for (int j = 0; j <= 20; ++j) sources.push_back(j * 41);  // the side x = 0
  auto distance = sky::geodesicDistance(mesh, sources);
  ASSERT_TRUE(distance.ok()) << distance.error().message;
  double worst = 0;
  for (int v = 0; v < mesh.vertexCount(); ++v) worst = std::max(worst, std::abs((*distance)[v] - mesh.positions[v].x()));
  EXPECT_LT(worst, 0.02 * 2.0) << "largest error across a 2 m rectangle";
  for (int s : sources) EXPECT_EQ((*distance)[s], 0.0);
}

TEST(Geodesic, CylinderFromItsRimIsTheHeight) {
  std::vector<std::pair<double, double>> profile;
  for (int r = 0; r <= 24; ++r) profile.push_back({0.3, 1.2 * r / 24});
  skytest::Revolution cylinder = skytest::revolve(profile, 48);
  auto distance = sky::geodesicDistance(cylinder.mesh, cylinder.opening);
  ASSERT_TRUE(distance.ok()) << distance.error().message;
  double worst = 0;
  for (int v = 0; v < cylinder.mesh.vertexCount(); ++v)
    worst = std::max(worst, std::abs((*distance)[v] - cylinder.mesh.positions[v].z()));
  EXPECT_LT(worst, 0.02 * 1.2);
}

TEST(Geodesic, HemisphereFromItsEquatorFollowsTheMeridians) {
  const double radius = 0.5;
  skytest::Revolution cap = skytest::sphereCap(radius, 0.5, 32, 64);
  auto distance = sky::geodesicDistance(cap.mesh, cap.opening);
  ASSERT_TRUE(distance.ok()) << distance.error().message;
  double worst = 0;
  for (int v = 0; v < cap.mesh.vertexCount(); ++v) {
    const Vec3& p = cap.mesh.positions[v];
    double latitude = std::asin(std::clamp(p.z() / radius, -1.0, 1.0));
    worst = std::max(worst, std::abs((*distance)[v] - radius * latitude));
  }
  // The pole is π/2 · R = 0.785 m from the equator; the heat method is first-order accurate.
  EXPECT_LT(worst, 0.02 * radius * kPi / 2);
}

TEST(Geodesic, NoSourceIsAnError) {
  Mesh mesh = rectangle(1, 1, 2, 2);
  EXPECT_FALSE(sky::geodesicDistance(mesh, {}).ok());
  EXPECT_FALSE(sky::geodesicDistance(mesh, {99}).ok());
}

}  // namespace
