// fitRing and the circle fits: known circles from noisy points, the sphere's analytic ring, the targets.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <random>

#include <nlohmann/json.hpp>

#include "core/cut.h"
#include "core/measure.h"
#include "core/ring.h"
#include "support/shapes.h"

namespace {

using skytest::icosphere;


std::vector<sky::Vec2> noisyArc(const sky::Vec2& centre, double radius, double from, double to, int count,
                                double noise, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> jitter(0, noise);
  std::vector<sky::Vec2> points;
  for (int i = 0; i < count; ++i) {
    double angle = from + (to - from) * i / (count - 1);
    double r = radius + jitter(random);
    points.push_back(centre + r * sky::Vec2(std::cos(angle), std::sin(angle)));
  }
  return points;
}

TEST(Ring, CircleFitRecoversAKnownCircleFromNoisyPoints) {
  const sky::Vec2 centre(3.0, -2.0);
  const double radius = 0.7, noise = 0.01;
  auto points = noisyArc(centre, radius, 0, 2 * M_PI, 400, noise, 7);
  sky::Circle2 circle = sky::fitCircle(points);
  // 400 samples with σ = 0.01: the estimates are good to a few σ/√n.
  EXPECT_NEAR((circle.centre - centre).norm(), 0, 3e-3);
  EXPECT_NEAR(circle.radius, radius, 3e-3);
}

TEST(Ring, GeometricFitBeatsKasaOnAnArc) {
  // On a short noisy arc Kåsa's algebraic fit is biased towards small circles; the geometric fit is not.
  const sky::Vec2 centre(0, 0);
  const double radius = 1.0;
  auto points = noisyArc(centre, radius, 0, M_PI / 2, 200, 0.02, 11);
  auto residual = [&](const sky::Circle2& c) {
    double sum = 0;
    for (const auto& p : points) sum += std::pow((p - c.centre).norm() - c.radius, 2);
    return sum;
  };
  sky::Circle2 kasa = sky::fitCircleKasa(points), geometric = sky::fitCircle(points);
  EXPECT_LE(residual(geometric), residual(kasa) + 1e-15);
  EXPECT_NEAR(geometric.radius, radius, 0.05);
  EXPECT_GT(geometric.iterations, 0);
}

TEST(Ring, FixedRadiusFitsOnlyTheCentre) {
  auto points = noisyArc(sky::Vec2(1, 1), 0.5, 0, 2 * M_PI * 99 / 100, 100, 0.0, 3);  // evenly, no repeat
  sky::Circle2 circle = sky::fitCircle(points, 0.6);
  EXPECT_DOUBLE_EQ(circle.radius, 0.6);
  EXPECT_NEAR((circle.centre - sky::Vec2(1, 1)).norm(), 0, 1e-9);
}

TEST(Ring, SphereCutHasTheAnalyticRing) {
  const double radius = 0.5;
  sky::Mesh sphere = icosphere(radius, 5);
  for (double h : {0.15, 0.3}) {
    sky::CutParams params;
    params.heightFraction = h;
    auto cut = sky::cutOpen(sphere, params);
    ASSERT_TRUE(cut.ok()) << cut.error().message;
    auto ring = sky::fitRing(cut->surface, cut->opening, sky::RingParams{});
    ASSERT_TRUE(ring.ok()) << ring.error().message;
    double expected = std::sqrt(radius * radius - (radius - h) * (radius - h));
    EXPECT_NEAR(ring->radius, expected, 0.002) << h;  // chords sit inside the circle by the sagitta
    EXPECT_NEAR(ring->circumference, 2 * M_PI * ring->radius, 1e-12);
    EXPECT_NEAR((ring->centre - sky::Vec3(0, 0, h)).norm(), 0, 1e-3);
    EXPECT_NEAR((ring->normal - sky::Vec3::UnitZ()).norm(), 0, 1e-9);  // pointing into the lantern
    EXPECT_LT(ring->planarity, 1e-9);
    EXPECT_LT(ring->roundness, 0.02);
    ASSERT_EQ(ring->targets.size(), cut->opening.size());
    // Targets: on the circle, in the plane, near their vertices, spaced like the loop.
    double loopLength = 0;
    for (size_t i = 0; i < cut->opening.size(); ++i)
      loopLength += (cut->surface.positions[cut->opening[(i + 1) % cut->opening.size()]] -
                     cut->surface.positions[cut->opening[i]]).norm();
    for (size_t i = 0; i < ring->targets.size(); ++i) {
      const sky::Vec3& q = ring->targets[i];
      EXPECT_NEAR((q - ring->centre).norm(), ring->radius, 1e-12);
      EXPECT_NEAR(ring->normal.dot(q - ring->centre), 0, 1e-12);
      EXPECT_LT((q - cut->surface.positions[cut->opening[i]]).norm(), 0.01);
      size_t j = (i + 1) % ring->targets.size();
      double loopStep = (cut->surface.positions[cut->opening[j]] - cut->surface.positions[cut->opening[i]]).norm();
      double angleStep = std::acos(std::clamp((ring->targets[i] - ring->centre).normalized().dot(
                                                  (ring->targets[j] - ring->centre).normalized()), -1.0, 1.0));
      EXPECT_NEAR(angleStep, 2 * M_PI * loopStep / loopLength, 1e-9);
    }
  }
}

TEST(Ring, EllipticOpeningIsReportedAsNotRound) {
  // A squashed sphere: the opening is an ellipse with axes 0.5 and 0.25 times the circle's.
  sky::Mesh sphere = icosphere(0.5, 4);
  for (auto& p : sphere.positions) p.y() *= 0.5;
  sky::CutParams params;
  params.heightFraction = 0.5;
  auto cut = sky::cutOpen(sphere, params);
  ASSERT_TRUE(cut.ok());
  auto ring = sky::fitRing(cut->surface, cut->opening, sky::RingParams{});
  ASSERT_TRUE(ring.ok());
  EXPECT_NEAR(ring->roundness, (0.5 - 0.25) / ring->radius, 0.02);
  EXPECT_GT(ring->radius, 0.25);
  EXPECT_LT(ring->radius, 0.5);
}

TEST(Ring, ReportSectionsCarryTheMeasures) {
  sky::Mesh sphere = icosphere(0.5, 4);
  sky::CutParams params;
  params.heightFraction = 0.5;
  auto cut = sky::cutOpen(sphere, params);
  ASSERT_TRUE(cut.ok());
  auto ring = sky::fitRing(cut->surface, cut->opening, sky::RingParams{});
  ASSERT_TRUE(ring.ok());
  nlohmann::json cutJson = sky::toJson(*cut), ringJson = sky::toJson(*ring);
  EXPECT_DOUBLE_EQ(cutJson["height_fraction"].get<double>(), 0.5);
  EXPECT_FALSE(cutJson["automatic"].get<bool>());
  EXPECT_DOUBLE_EQ(ringJson["radius"].get<double>(), ring->radius);
  EXPECT_DOUBLE_EQ(ringJson["circumference"].get<double>(), ring->circumference);
  EXPECT_EQ(ringJson["centre"].size(), 3u);
  EXPECT_NE(ringJson["note"].get<std::string>().find("physics"), std::string::npos);
  // A hemisphere closed by its disk: V = 2/3 π r³, paper A = 2π r², to the mesh's resolution.
  sky::SurfaceMeasures measures = sky::measureOpenSurface(cut->surface, cut->opening, ring->centre);
  EXPECT_NEAR(measures.volume, 2.0 / 3 * M_PI * 0.125, 0.003);
  EXPECT_NEAR(measures.area, 2 * M_PI * 0.25, 0.005);
  EXPECT_NEAR(measures.ringRadius, 0.5, 0.002);
  EXPECT_NEAR(sky::toJson(measures)["volume_to_area"].get<double>(), measures.volume / measures.area, 1e-15);
}

TEST(Ring, DegenerateOpeningsAreErrors) {
  sky::Mesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}};
  auto ring = sky::fitRing(mesh, {0, 1}, sky::RingParams{});
  EXPECT_FALSE(ring.ok());
  sky::RingParams negative;
  negative.fixedRadius = -1;
  mesh.positions.push_back({0, 1, 0});
  EXPECT_FALSE(sky::fitRing(mesh, {0, 1, 2}, negative).ok());
}

}  // namespace
