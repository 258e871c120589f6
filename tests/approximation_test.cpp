// The stage's nearest-triangle tree against brute force, with and without search hints (good, poor and out
// of range), and the two-sided distance between two shapes a known gap apart.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/approximation.h"
#include "support/shapes.h"

namespace {

using sky::Vec3;

double bruteForce(const sky::Mesh& mesh, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : mesh.triangles)
    best = std::min(best, (sky::closestPointOnTriangle(p, mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]) - p).norm());
  return best;
}

TEST(TriangleTree, AgreesWithBruteForceWhateverTheHint) {
  sky::Mesh sphere = skytest::icosphere(0.5, 3);  // 1280 triangles, centred at (0, 0, 0.5)
  sky::TriangleTree tree(sphere.positions, sphere.triangles);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate(-0.8, 0.8);
  std::uniform_int_distribution<int> anyTriangle(0, sphere.triangleCount() - 1);
  int previous = -1;
  for (int i = 0; i < 2000; ++i) {
    Vec3 p(coordinate(random), coordinate(random), 0.5 + coordinate(random));
    if (i % 3 == 0) p = Vec3(0, 0, 0.5) + (p - Vec3(0, 0, 0.5)).normalized() * 0.5001;  // near the surface
    const double expected = bruteForce(sphere, p);
    int nearest = -1;
    EXPECT_NEAR(tree.distance(p, &nearest), expected, 1e-12);
    ASSERT_GE(nearest, 0);
    const auto& t = sphere.triangles[nearest];
    EXPECT_NEAR((sky::closestPointOnTriangle(p, sphere.positions[t[0]], sphere.positions[t[1]], sphere.positions[t[2]]) - p).norm(),
                expected, 1e-12);
    EXPECT_NEAR(tree.distance(p, nullptr, previous), expected, 1e-12) << "the previous answer as hint";
    EXPECT_NEAR(tree.distance(p, nullptr, anyTriangle(random)), expected, 1e-12) << "a poor hint";
    EXPECT_NEAR(tree.distance(p, nullptr, 1 << 30), expected, 1e-12) << "a hint out of range is ignored";
    previous = nearest;
  }
  sky::TriangleTree empty({}, {});
  EXPECT_TRUE(std::isinf(empty.distance(Vec3::Zero())));
}

// `enough`: an answer within it is the distance to the triangle named (from the hint, its neighbours or the
// tree), never below the nearest; an answer above it is the exact nearest distance.
TEST(TriangleTree, EnoughStopsWithinItAndIsExactBeyond) {
  sky::Mesh sphere = skytest::icosphere(0.5, 3);
  sky::TriangleTree tree(sphere.positions, sphere.triangles);
  std::mt19937 random(5);
  std::uniform_real_distribution<double> offset(-0.05, 0.05);
  const double enough = 0.01;
  int previous = -1, within = 0, beyond = 0;
  for (int i = 0; i < 3000; ++i) {
    // Points along a wandering path near the surface, so each hint is the last answer.
    const double a = 0.002 * i, b = 0.5 + 0.3 * std::sin(0.001 * i);
    const Vec3 p = Vec3(0, 0, 0.5) + (0.5 + offset(random)) * Vec3(std::cos(a) * std::sin(b), std::sin(a) * std::sin(b), std::cos(b));
    const double expected = bruteForce(sphere, p);
    int nearest = -1;
    const double d = tree.distance(p, &nearest, previous, enough);
    ASSERT_GE(nearest, 0);
    const auto& t = sphere.triangles[nearest];
    EXPECT_NEAR((sky::closestPointOnTriangle(p, sphere.positions[t[0]], sphere.positions[t[1]], sphere.positions[t[2]]) - p).norm(), d, 1e-12);
    EXPECT_GE(d, expected - 1e-12);
    if (d <= enough) {
      ++within;
    } else {
      EXPECT_NEAR(d, expected, 1e-12) << "beyond `enough` the answer is the nearest";
      ++beyond;
    }
    previous = nearest;
  }
  EXPECT_GT(within, 300);
  EXPECT_GT(beyond, 300);
}

// `within`: only triangles nearer than the bound count; none nearer gives infinity and no triangle.
TEST(TriangleTree, WithinABoundFindsOnlyNearerTriangles) {
  sky::Mesh sphere = skytest::icosphere(0.5, 3);
  sky::TriangleTree tree(sphere.positions, sphere.triangles);
  std::mt19937 random(11);
  std::uniform_real_distribution<double> coordinate(-0.8, 0.8), fraction(0.5, 2.0);
  int found = 0, none = 0;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 p(coordinate(random), coordinate(random), 0.5 + coordinate(random));
    const double expected = bruteForce(sphere, p);
    const double bound = fraction(random) * expected;
    int nearest = 7;
    const double d = tree.distance(p, &nearest, i % 2 ? -1 : i % sphere.triangleCount(), 0, bound);
    if (expected < bound) {
      EXPECT_NEAR(d, expected, 1e-12);
      EXPECT_GE(nearest, 0);
      ++found;
    } else {
      EXPECT_TRUE(std::isinf(d)) << "nothing is nearer than " << bound << " (nearest at " << expected << ")";
      EXPECT_EQ(nearest, -1);
      ++none;
    }
  }
  EXPECT_GT(found, 100);
  EXPECT_GT(none, 100);
}

TEST(ApproximationDistance, TwoSpheresAGapApart) {
  sky::Mesh inner = skytest::icosphere(0.5, 4), outer = skytest::icosphere(0.51, 4);
  for (Vec3& p : outer.positions) p.z() -= 0.01;  // the same centre (icosphere sits on z = 0)
  auto distance = sky::approximationDistance(outer, inner, 0.01);
  // Both are inscribed polyhedra: vertex to faces is 1 cm minus at most the inner one's sagitta.
  EXPECT_GT(distance.hausdorff, 0.0095);
  EXPECT_LT(distance.hausdorff, 0.0105);
  EXPECT_GT(distance.samples, 1000);
}

}  // namespace
