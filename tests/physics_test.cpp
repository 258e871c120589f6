// Flight physics against the worked numbers of ALGORITHMS.md §6 (Lin et al. 2014's constants), the cubic's
// root on extreme inputs, and the heat-balance size range.
#include <cstdio>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/materials.h"
#include "core/physics.h"
#include "core/samples.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

// Expects |actual − expected| ≤ 0.5 % of expected.
#define EXPECT_WITHIN_HALF_PERCENT(actual, expected) EXPECT_NEAR(actual, expected, 0.005 * std::abs(expected))

// A closed-top cylinder r = 0.3 m, h = 1 m, open at the bottom where the ring is.
sky::ShapeMeasures cylinder() {
  sky::ShapeMeasures shape;
  shape.ringRadius = 0.3;
  shape.volume = kPi * 0.3 * 0.3 * 1.0;
  shape.area = 2 * kPi * 0.3 * 1.0 + kPi * 0.3 * 0.3;
  shape.frameLength = 2 * kPi * 0.3;
  shape.height = 1.0;
  return shape;
}

sky::Materials lin2014() { return sky::presetMaterials("lin2014").value(); }

TEST(Physics, AirDensitiesByTheIdealGasLaw) {
  EXPECT_WITHIN_HALF_PERCENT(sky::airDensity(300), 1.1766);
  EXPECT_WITHIN_HALF_PERCENT(sky::airDensity(333), 1.0600);
  EXPECT_WITHIN_HALF_PERCENT(sky::liftGrams(1.0, 333, 300), 116.6);
  // Half the pressure, half the density (a lantern on a high plateau lifts less).
  EXPECT_NEAR(sky::airDensity(300, 101325 / 2.0), sky::airDensity(300) / 2, 1e-12);
  EXPECT_EQ(sky::liftGrams(1.0, 290, 300), 0.0);
}

TEST(Physics, PaperCylinderAtOneMetreIsTooHeavy) {
  sky::FlightParams params{lin2014(), 1.0};
  auto flight = sky::analyseFlight(cylinder(), params);
  ASSERT_TRUE(flight.ok()) << flight.error().message;
  EXPECT_WITHIN_HALF_PERCENT(flight->volumeM3, 0.2827);
  EXPECT_WITHIN_HALF_PERCENT(flight->areaM2, 2.168);
  EXPECT_WITHIN_HALF_PERCENT(flight->frameLengthM, 1.885);
  EXPECT_WITHIN_HALF_PERCENT(flight->liftG, 33.0);
  EXPECT_WITHIN_HALF_PERCENT(flight->weightPartsG.paper, 130.1);
  EXPECT_WITHIN_HALF_PERCENT(flight->weightPartsG.frame, 33.9);
  EXPECT_EQ(flight->weightPartsG.fuel, 50.0);
  EXPECT_EQ(flight->weightPartsG.tabs, 0.0);
  EXPECT_EQ(flight->weightPartsG.wires, 0.0);
  EXPECT_WITHIN_HALF_PERCENT(flight->weightG, 214.0);
  EXPECT_FALSE(flight->flies);
  EXPECT_EQ(flight->verdict.rfind("cannot fly at 1.00 m tall", 0), 0u) << flight->verdict;
  ASSERT_TRUE(flight->optimalScale);
  EXPECT_NE(flight->verdict.find("make it at least"), std::string::npos) << flight->verdict;
}

TEST(Physics, SmallestFlyableScaleReproducesThePaper) {
  sky::FlightParams params{lin2014(), std::nullopt};
  params.materials.margin = 0;
  auto paper = sky::analyseFlight(cylinder(), params);
  ASSERT_TRUE(paper.ok()) << paper.error().message;
  ASSERT_TRUE(paper->optimalScale);
  EXPECT_WITHIN_HALF_PERCENT(*paper->optimalScale, 4.27);
  EXPECT_DOUBLE_EQ(paper->scale, *paper->optimalScale);
  EXPECT_NEAR(paper->liftG, paper->weightG, 1e-9 * paper->weightG);  // the root is where lift = weight

  params.materials.paperGsm = 14;  // tissue on the paper's frame and candle
  auto tissue = sky::analyseFlight(cylinder(), params);
  ASSERT_TRUE(tissue.ok());
  EXPECT_WITHIN_HALF_PERCENT(*tissue->optimalScale, 1.89);

  // With the 20 % margin the size grows and lift is 1.2 × weight there.
  params.materials = lin2014();
  auto margined = sky::analyseFlight(cylinder(), params);
  ASSERT_TRUE(margined.ok());
  EXPECT_GT(*margined->optimalScale, 4.27 * 1.005);
  EXPECT_NEAR(margined->liftG, 1.2 * margined->weightG, 1e-9 * margined->weightG);
  EXPECT_TRUE(margined->flies);
  EXPECT_NEAR(margined->spareLift, 0.2, 1e-9);
  EXPECT_EQ(margined->verdict.find("less than"), std::string::npos) << margined->verdict;
}

TEST(Physics, CubicRootOnExtremeInputs) {
  auto residual = [](double a, double b, double c, double d, double s) {
    return std::abs(a * s * s * s - b * s * s - c * s - d) / (a * s * s * s + b * s * s + c * s + d);
  };
  struct Case { double a, b, c, d; };
  const Case cases[] = {
      {32.97, 130.1, 33.93, 50},      // the paper cylinder
      {32.97, 130.1, 33.93, 1e-12},   // tiny fuel
      {32.97, 130.1, 1e9, 50},        // a huge frame
      {1e-9, 130.1, 33.93, 50},       // T_h barely above T_a
      {1e12, 1e-6, 1e-6, 1e-6},       // a nearly weightless lantern
      {1, 0, 0, 1e-300},              // only a speck of fuel
      {1, 1e100, 0, 0},               // enormous paper weight
  };
  for (const Case& k : cases) {
    auto root = sky::positiveCubicRoot(k.a, k.b, k.c, k.d);
    ASSERT_TRUE(root) << k.a << " " << k.b << " " << k.c << " " << k.d;
    EXPECT_TRUE(std::isfinite(*root));
    EXPECT_GT(*root, 0);
    EXPECT_LT(residual(k.a, k.b, k.c, k.d, *root), 1e-12) << k.a << " " << k.b << " " << k.c << " " << k.d;
  }
  // Without fuel the cubic factors: s (a s² − b s − c) = 0.
  double b = 130.1 / 32.97, c = 33.93 / 32.97;
  EXPECT_NEAR(*sky::positiveCubicRoot(1, b, c, 0), (b + std::sqrt(b * b + 4 * c)) / 2, 1e-13);
  EXPECT_NEAR(*sky::positiveCubicRoot(1, 0, 0, 8), 2.0, 1e-14);
  EXPECT_EQ(*sky::positiveCubicRoot(5, 0, 0, 0), 0.0);
  // No positive root, or nothing sensible: absent, never NaN.
  EXPECT_FALSE(sky::positiveCubicRoot(0, 1, 1, 1));
  EXPECT_FALSE(sky::positiveCubicRoot(-1, 1, 1, 1));
  EXPECT_FALSE(sky::positiveCubicRoot(1, -1, 1, 1));
  EXPECT_FALSE(sky::positiveCubicRoot(1e-300, 1e300, 1, 1));
  EXPECT_FALSE(sky::positiveCubicRoot(NAN, 1, 1, 1));
}

TEST(Physics, HotAirBarelyWarmerMakesAGiant) {
  sky::FlightParams params{lin2014(), std::nullopt};
  params.materials.tHotK = params.materials.tAmbientK + 1e-6;
  auto flight = sky::analyseFlight(cylinder(), params);
  ASSERT_TRUE(flight.ok());
  ASSERT_TRUE(flight->optimalScale);
  EXPECT_GT(*flight->optimalScale, 1e5);
  EXPECT_TRUE(std::isfinite(*flight->optimalScale));
  EXPECT_EQ(flight->scale, 1.0);  // unbuildable: reported at 1 m
  EXPECT_FALSE(flight->flies);
  EXPECT_EQ(flight->verdict.rfind("cannot fly at a buildable size", 0), 0u) << flight->verdict;
}

TEST(Physics, HotAirNotWarmerCannotFlyAtAnySize) {
  for (double tHot : {300.0, 290.0}) {
    sky::FlightParams params{lin2014(), std::nullopt};
    params.materials.tHotK = tHot;
    auto flight = sky::analyseFlight(cylinder(), params);
    ASSERT_TRUE(flight.ok()) << "a cold lantern is a verdict, not an error";
    EXPECT_FALSE(flight->optimalScale);
    EXPECT_FALSE(flight->flies);
    EXPECT_EQ(flight->liftG, 0.0);
    EXPECT_TRUE(std::isfinite(flight->scale));
    EXPECT_EQ(flight->verdict.rfind("cannot fly at any size", 0), 0u) << flight->verdict;
    EXPECT_TRUE(sky::toJson(flight.value())["optimal_scale"].is_null());
  }
}

TEST(Physics, UnusableInputsAreErrors) {
  sky::FlightParams params{lin2014(), std::nullopt};
  sky::ShapeMeasures flat = cylinder();
  flat.volume = 0;
  EXPECT_FALSE(sky::analyseFlight(flat, params).ok());
  flat.volume = -1;
  EXPECT_FALSE(sky::analyseFlight(flat, params).ok());
  auto expectError = [&](auto edit) {
    sky::FlightParams bad = params;
    edit(bad);
    auto flight = sky::analyseFlight(cylinder(), bad);
    EXPECT_FALSE(flight.ok());
    if (!flight.ok()) {
      EXPECT_FALSE(flight.error().message.empty());
    }
  };
  expectError([](sky::FlightParams& p) { p.materials.paperGsm = -60; });
  expectError([](sky::FlightParams& p) { p.materials.fuelG = -1; });
  expectError([](sky::FlightParams& p) { p.materials.tAmbientK = 0; });
  expectError([](sky::FlightParams& p) { p.materials.pressurePa = -101325; });  // negative densities
  expectError([](sky::FlightParams& p) { p.materials.tHotK = 520; });            // above paper ignition
  expectError([](sky::FlightParams& p) { p.fixedHeight = -1.0; });
  expectError([](sky::FlightParams& p) { p.materials.margin = NAN; });
}

// A tissue lantern the size of a commercial one: r 0.28 m, cylinder 0.9 m with a closed top.
sky::ShapeMeasures commercialCylinder() {
  sky::ShapeMeasures shape;
  shape.ringRadius = 0.28 / 0.9;
  shape.volume = kPi * shape.ringRadius * shape.ringRadius;
  shape.area = 2 * kPi * shape.ringRadius + kPi * shape.ringRadius * shape.ringRadius;
  shape.frameLength = 2 * kPi * shape.ringRadius;
  return shape;
}

TEST(Physics, CommercialLanternNeedsAbout395K) {
  // ALGORITHMS.md §6: 14 g/m², 20 g fuel, ~63 g in all, needs T_h ≈ 395 K at T_a = 300 K.
  sky::ShapeMeasures shape = commercialCylinder();
  double volume = shape.volume * std::pow(0.9, 3);
  double needed = 63;  // g
  // Solve V ρ_a (1 − T_a/T_h) = 63 g for T_h.
  double tHot = 300 / (1 - needed / (1000 * volume * sky::airDensity(300)));
  EXPECT_NEAR(tHot, 395, 3);
  // Our default tissue materials put this lantern near that weight.
  sky::Materials tissue;
  tissue.paperGsm = 14;
  tissue.fuelG = 20;
  double weight = sky::weightParts(shape, tissue, 0.9).total();
  EXPECT_NEAR(weight, 63, 12);
}

TEST(Physics, HeatBalanceRangeContainsTheOptimumWhenTheFlameIsStrong) {
  sky::FlightParams params;  // the tissue preset
  auto flight = sky::analyseFlight(commercialCylinder(), params);
  ASSERT_TRUE(flight.ok()) << flight.error().message;
  ASSERT_TRUE(flight->optimalScale);
  ASSERT_TRUE(flight->flyableHeightRangeM);
  auto [low, high] = *flight->flyableHeightRangeM;
  EXPECT_LT(low, flight->heightM);
  EXPECT_GT(high, flight->heightM);
  EXPECT_TRUE(flight->flies);
  EXPECT_TRUE(flight->fliesWithHeatBalance);
  EXPECT_GE(flight->reachableTHotK, params.materials.tHotK);
  EXPECT_EQ(flight->flightTimeS, params.materials.burnTimeS);
  EXPECT_EQ(flight->verdict.rfind("flies with 20% spare lift at", 0), 0u) << flight->verdict;

  // At the ends, lift at the reachable temperature is (1 + margin) × weight; inside it is more, outside less.
  const sky::Materials& m = params.materials;
  auto excess = [&](double height) {
    sky::ShapeMeasures shape = commercialCylinder();
    double tReach = sky::reachableHotK(shape, m, height);
    double lift = sky::liftGrams(shape.volume * height * height * height, tReach, m.tAmbientK, m.pressurePa);
    return lift / ((1 + m.margin) * sky::weightParts(shape, m, height).total()) - 1;
  };
  EXPECT_NEAR(excess(low), 0, 1e-9);
  EXPECT_NEAR(excess(high), 0, 1e-9);
  EXPECT_GT(excess(0.5 * (low + high)), 0);
  EXPECT_LT(excess(0.9 * low), 0);
  EXPECT_LT(excess(1.1 * high), 0);
  // Too big: the flame cannot keep the air hot, so the upper end is where the air is below the cap.
  EXPECT_LT(sky::reachableHotK(commercialCylinder(), m, high), m.safetyCapK);
  EXPECT_EQ(sky::reachableHotK(commercialCylinder(), m, low), m.safetyCapK);
}

// Spot's unit shape (from its report): the paper's optimum (1.31 m) is smaller than the sizes the 25 g fuel
// cell can keep at t_hot, so the automatic size moves into the heat-balance range — to its middle, not onto its
// edge, where the paper actually built (a little more of it: tabs, seams) would fall just outside.
TEST(Physics, OptimumBelowTheHeatBalanceRangeMovesInsideIt) {
  sky::ShapeMeasures shape;
  shape.volume = 0.11505, shape.area = 1.3005, shape.height = 0.8315;
  shape.ringRadius = 0.2352, shape.frameLength = 2 * kPi * shape.ringRadius;
  sky::FlightParams params;
  auto flight = sky::analyseFlight(shape, params);
  ASSERT_TRUE(flight.ok()) << flight.error().message;
  ASSERT_TRUE(flight->flyableHeightRangeM);
  auto [low, high] = *flight->flyableHeightRangeM;
  ASSERT_LT(*flight->optimalScale * shape.height, low);
  EXPECT_NEAR(flight->heightM, 0.5 * (low + high), 1e-9);
  EXPECT_TRUE(flight->fliesWithHeatBalance);
  EXPECT_EQ(flight->flightTimeS, params.materials.burnTimeS);
  EXPECT_NE(flight->verdict.find("taller than the paper's optimum"), std::string::npos) << flight->verdict;
  EXPECT_EQ(flight->verdict.find("can only heat"), std::string::npos) << flight->verdict;

  // The built paper (0.02% more of it) at the chosen, fixed height: still inside its own range, so the verdict
  // does not warn about the flame, although the air it sustains there is below t_hot — the lift at that
  // temperature is still (1 + margin) × weight or more.
  sky::ShapeMeasures built = shape;
  built.area *= 1.0002;
  sky::FlightParams fixed = params;
  fixed.fixedHeight = flight->heightM;
  auto rebuilt = sky::analyseFlight(built, fixed);
  ASSERT_TRUE(rebuilt.ok());
  ASSERT_TRUE(rebuilt->flyableHeightRangeM);
  EXPECT_GT(rebuilt->heightM, rebuilt->flyableHeightRangeM->first);
  EXPECT_LT(rebuilt->heightM, rebuilt->flyableHeightRangeM->second);
  EXPECT_LT(rebuilt->reachableTHotK, params.materials.tHotK);
  EXPECT_EQ(rebuilt->verdict.find("can only heat"), std::string::npos) << rebuilt->verdict;
  EXPECT_EQ(rebuilt->verdict.rfind("flies with", 0), 0u) << rebuilt->verdict;

  // The same paper at a size below its range gets the warning and the range to try.
  fixed.fixedHeight = 0.97 * rebuilt->flyableHeightRangeM->first;
  auto small = sky::analyseFlight(built, fixed);
  ASSERT_TRUE(small.ok());
  EXPECT_NE(small->verdict.find("can only heat"), std::string::npos) << small->verdict;
  EXPECT_NE(small->verdict.find("try a height between"), std::string::npos) << small->verdict;
}

// A little more paper than spot's shape and no size flies with the 25 g cell: the verdict names the lightest
// fuel cell that opens a range, and with it the suggested height does fly by the heat balance.
TEST(Physics, NoFlyableSizeSuggestsTheLightestFuelCellThatFlies) {
  sky::ShapeMeasures shape;
  shape.volume = 0.11505, shape.area = 1.3005 * 1.05, shape.height = 0.8315;
  shape.ringRadius = 0.2352, shape.frameLength = 2 * kPi * shape.ringRadius;
  sky::FlightParams params;
  auto flight = sky::analyseFlight(shape, params);
  ASSERT_TRUE(flight.ok());
  ASSERT_FALSE(flight->flyableHeightRangeM);
  ASSERT_TRUE(flight->suggestedFuelG && flight->suggestedHeightM) << flight->verdict;
  EXPECT_GT(*flight->suggestedFuelG, params.materials.fuelG);
  char advice[64];
  std::snprintf(advice, sizeof advice, "a %.0f g fuel cell would fly it", *flight->suggestedFuelG);
  EXPECT_NE(flight->verdict.find(advice), std::string::npos) << flight->verdict;

  sky::FlightParams stronger = params;
  stronger.materials.fuelG = *flight->suggestedFuelG;
  auto withIt = sky::analyseFlight(shape, stronger);
  ASSERT_TRUE(withIt.ok());
  ASSERT_TRUE(withIt->flyableHeightRangeM);
  EXPECT_TRUE(withIt->fliesWithHeatBalance) << withIt->verdict;
  EXPECT_NEAR(withIt->heightM, *flight->suggestedHeightM, 0.05 * withIt->heightM);
  EXPECT_FALSE(withIt->suggestedFuelG);
  // Lightest: three grams less opens no range.
  stronger.materials.fuelG = *flight->suggestedFuelG - 3;
  EXPECT_FALSE(sky::analyseFlight(shape, stronger)->flyableHeightRangeM);
}

TEST(Physics, HeatBalanceRangeIsEmptyWhenTheFlameIsWeak) {
  sky::FlightParams params;
  params.materials.burnTimeS = 3 * 3600;  // a candle: 25 g over three hours is ~100 W
  auto flight = sky::analyseFlight(commercialCylinder(), params);
  ASSERT_TRUE(flight.ok());
  EXPECT_FALSE(flight->flyableHeightRangeM);
  EXPECT_FALSE(sky::flyableScaleRange(commercialCylinder(), params.materials));
  EXPECT_TRUE(flight->flies);  // at the design temperature it would ...
  EXPECT_FALSE(flight->fliesWithHeatBalance);  // ... but the flame cannot get there
  EXPECT_EQ(flight->flightTimeS, 0.0);
  EXPECT_NE(flight->verdict.find("no size flies with this fuel cell"), std::string::npos) << flight->verdict;
  EXPECT_TRUE(sky::toJson(flight.value())["flyable_height_range_mm"].is_null());

  // No heat at all: nothing flies by the heat balance either.
  params.materials.fuelHeatingValueJPerKg = 0;
  EXPECT_FALSE(sky::flyableScaleRange(commercialCylinder(), params.materials));
}

// Over random lanterns and materials: never NaN, and the heat-balance range is exactly where lift at the
// reachable temperature beats (1 + margin)·weight (ends on the boundary, inside above it, outside below;
// when absent, nothing on a fine log grid of sizes flies).
TEST(Physics, HeatBalanceRangeOverRandomInputs) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0, 1);
  int withRange = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    sky::ShapeMeasures shape;
    double r = 0.05 + 0.6 * unit(random);
    shape.ringRadius = r;
    shape.volume = kPi * r * r * (0.3 + 0.7 * unit(random));
    shape.area = 2 * kPi * r + kPi * r * r * (1 + 3 * unit(random));
    shape.frameLength = 2 * kPi * r;
    sky::Materials m;
    m.paperGsm = 5 + 100 * unit(random);
    m.fuelG = 100 * unit(random);
    m.frameGPerM = 30 * unit(random);
    m.burnTimeS = 60 + 5000 * unit(random);
    m.tAmbientK = 250 + 60 * unit(random);
    m.tHotK = std::min(280 + 200 * unit(random), m.paperIgnitionK - 1);
    m.margin = unit(random);
    m.envelopeUWPerM2K = 1 + 20 * unit(random);
    m.safetyCapK = std::min(m.tAmbientK + (unit(random) < 0.1 ? -5 : 150 * unit(random)), m.paperIgnitionK - 1);
    sky::FlightParams params{m, unit(random) < 0.5 ? std::optional<double>(0.1 + 5 * unit(random)) : std::nullopt};
    auto flight = sky::analyseFlight(shape, params);
    ASSERT_TRUE(flight.ok()) << flight.error().message;
    for (double value : {flight->scale, flight->liftG, flight->weightG, flight->spareLift, flight->flightTimeS,
                         flight->reachableTHotK, flight->liftMarginMinus10K, flight->liftMarginPlus10K})
      ASSERT_TRUE(std::isfinite(value)) << trial;
    auto excess = [&](double scale) {
      double hot = sky::reachableHotK(shape, m, scale);
      double lift = sky::liftGrams(shape.volume * scale * scale * scale, hot, m.tAmbientK, m.pressurePa);
      return lift / ((1 + m.margin) * sky::weightParts(shape, m, scale).total()) - 1;
    };
    auto range = sky::flyableScaleRange(shape, m);
    if (range) {
      ++withRange;
      auto [low, high] = *range;
      ASSERT_LT(low, high) << trial;
      EXPECT_NEAR(excess(low), 0, 1e-6) << trial;
      EXPECT_NEAR(excess(high), 0, 1e-6) << trial;
      EXPECT_GT(excess(0.5 * (low + high)), 0) << trial;
      EXPECT_LT(excess(0.95 * low), 0) << trial;
      EXPECT_LT(excess(1.05 * high), 0) << trial;
    } else {
      for (double scale = 1e-3; scale < 1e4; scale *= 1.05) ASSERT_LE(excess(scale), 1e-9) << trial << " " << scale;
    }
  }
  EXPECT_GT(withRange, 20);  // both branches are exercised
}

TEST(Physics, PaperLanternIsTooBigForItsCandle) {
  // Lin et al.'s 4.3 m cylinder has ~40 m² of paper: a 50 g fuel cell cannot keep it at 333 K.
  sky::FlightParams params{lin2014(), std::nullopt};
  auto flight = sky::analyseFlight(cylinder(), params);
  ASSERT_TRUE(flight.ok());
  EXPECT_TRUE(flight->flies);
  EXPECT_LT(flight->reachableTHotK, 333);
  EXPECT_FALSE(flight->fliesWithHeatBalance);
  EXPECT_NE(flight->verdict.find("can only heat it to about"), std::string::npos) << flight->verdict;
}

TEST(Physics, FlightTimeWhenTheLanternLiftsOffLate) {
  // A fixed height where lift at the reachable temperature lies between the dry and the full weight.
  sky::FlightParams params;
  params.materials.fuelG = 60;
  params.materials.burnTimeS = 1200;  // the same ~2 kW flame, but a heavy cell
  sky::ShapeMeasures shape = commercialCylinder();
  for (double height = 0.3; height < 3; height += 0.01) {
    params.fixedHeight = height;
    auto flight = sky::analyseFlight(shape, params);
    ASSERT_TRUE(flight.ok());
    double lift = sky::liftGrams(flight->volumeM3, flight->reachableTHotK, params.materials.tAmbientK);
    if (lift <= flight->weightG && lift > flight->weightG - params.materials.fuelG) {
      double liftOff = params.materials.burnTimeS * (flight->weightG - lift) / params.materials.fuelG;
      EXPECT_NEAR(flight->flightTimeS, params.materials.burnTimeS - liftOff, 1e-6);
      EXPECT_GT(flight->flightTimeS, 0);
      EXPECT_LT(flight->flightTimeS, params.materials.burnTimeS);
      return;
    }
  }
  FAIL() << "no height where the lantern lifts off only after burning some fuel";
}

TEST(Physics, TabsFromSeamLengthGrowLinearly) {
  sky::ShapeMeasures shape = cylinder();
  shape.seamLength = 6.0;
  sky::Materials m;
  m.glueAllowance = 0;
  m.tabWidthMm = 10;
  // 10 mm × (6 m of seams + 1.885 m of ring hem) × 16 g/m² at scale 1, twice that at scale 2.
  double expected = 0.010 * (6.0 + 2 * kPi * 0.3) * 16;
  EXPECT_NEAR(sky::weightParts(shape, m, 1).tabs, expected, 1e-12);
  EXPECT_NEAR(sky::weightParts(shape, m, 2).tabs, 2 * expected, 1e-12);
  // Without a seam length the fraction of the area is used, growing as s².
  shape.seamLength = 0;
  EXPECT_NEAR(sky::weightParts(shape, m, 2).tabs, 4 * 0.08 * 16 * shape.area, 1e-12);
  // Wires: two across the ring diameter plus 20 mm wraps at each end, 1.5 g/m.
  EXPECT_NEAR(sky::weightParts(shape, m, 1).wires, 2 * (0.6 + 0.04) * 1.5, 1e-12);
}

TEST(Physics, FrameSpecAtFinalSize) {
  sky::ShapeMeasures shape = cylinder();
  shape.ringCentre = {0.1, -0.2, 0};
  sky::FlightParams params;
  params.fixedHeight = 2.0;
  auto flight = sky::analyseFlight(shape, params);
  ASSERT_TRUE(flight.ok());
  EXPECT_NEAR(flight->frame.ringDiameterM, 1.2, 1e-12);
  EXPECT_NEAR(flight->frame.ringLengthM, 2 * kPi * 0.6, 1e-12);
  ASSERT_EQ(flight->frame.wireLengthsM.size(), 2u);
  EXPECT_NEAR(flight->frame.wireLengthsM[0], 1.24, 1e-12);
  EXPECT_NEAR(flight->frame.fuelCellPositionM[1], -0.4, 1e-12);
}

TEST(Physics, LiftWeightCurveCrossesAtTheZeroMarginOptimum) {
  sky::FlightParams params{lin2014(), std::nullopt};
  params.materials.margin = 0;
  auto curve = sky::liftWeightCurve(cylinder(), params, 1.0, 8.0, 701);
  ASSERT_EQ(curve.size(), 701u);
  EXPECT_DOUBLE_EQ(curve.front()[0], 1.0);
  EXPECT_DOUBLE_EQ(curve.back()[0], 8.0);
  EXPECT_WITHIN_HALF_PERCENT(curve.front()[1], 33.0);
  EXPECT_WITHIN_HALF_PERCENT(curve.front()[2], 214.0);
  double crossing = 0;
  for (size_t i = 1; i < curve.size(); ++i)
    if (curve[i - 1][1] < curve[i - 1][2] && curve[i][1] >= curve[i][2]) crossing = curve[i][0];
  EXPECT_NEAR(crossing, 4.27, 0.02);
  EXPECT_TRUE(sky::liftWeightCurve(cylinder(), params, 1, 2, 0).empty());
}

TEST(Physics, JsonReportSection) {
  sky::FlightParams params;
  auto flight = sky::analyseFlight(commercialCylinder(), params);
  ASSERT_TRUE(flight.ok());
  nlohmann::json json = sky::toJson(flight.value());
  for (const char* key : {"paper_gsm", "frame_g_per_m", "fuel_g", "t_hot_k", "t_ambient_k", "margin", "volume_m3",
                          "area_m2", "frame_length_m", "lift_g", "weight_g", "weight_parts_g", "flies", "scale",
                          "height_mm", "flyable_height_range_mm", "flight_time_s", "verdict", "frame"})
    EXPECT_TRUE(json.contains(key)) << key;
  for (const char* part : {"paper", "tabs", "frame", "wires", "fuel"})
    EXPECT_TRUE(json["weight_parts_g"].contains(part)) << part;
  EXPECT_NEAR(json["height_mm"].get<double>(), flight->heightM * 1000, 1e-9);
  ASSERT_TRUE(json["flyable_height_range_mm"].is_array());
  EXPECT_EQ(json["flyable_height_range_mm"].size(), 2u);
  EXPECT_EQ(json["flies"].get<bool>(), true);
  EXPECT_EQ(json["materials"]["preset"], "sky-lantern-tissue");
}

// The classic sample with its flat bottom removed, moved off the origin: an open lantern whose ring
// (radius 0.25, where the bottom fillet starts) closes it again.
sky::Mesh openClassic(const sky::Vec3& offset) {
  sky::Mesh closed = sky::sampleMesh("classic").value();
  std::vector<int> kept;
  for (int t = 0; t < closed.triangleCount(); ++t) {
    double z = 0;
    for (int corner : closed.triangles[t]) z += closed.positions[corner].z();
    if (z > 1e-12) kept.push_back(t);
  }
  sky::Mesh open = sky::subMesh(closed, kept);
  for (sky::Vec3& p : open.positions) p += offset;
  return open;
}

TEST(Physics, MeasuresOfAnOpenSurfaceClosedByItsRing) {
  sky::Mesh closed = sky::sampleMesh("classic").value();
  const sky::Vec3 offset(1, 2, 3);
  sky::Mesh open = openClassic(offset);
  sky::ShapeMeasures shape = sky::measureShape(open, offset, 0.25);
  EXPECT_NEAR(shape.volume, sky::signedVolume(closed), 1e-12);
  EXPECT_NEAR(shape.area, sky::surfaceArea(closed) - kPi * 0.25 * 0.25, 2e-3);  // the polygonal bottom disk
  EXPECT_NEAR(shape.area, sky::surfaceArea(open), 1e-12);
  EXPECT_NEAR(shape.frameLength, 2 * kPi * 0.25, 1e-12);
  EXPECT_NEAR(shape.height, 1.0, 1e-12);
  EXPECT_EQ(shape.ringCentre[2], 3.0);
}

TEST(Physics, MeasuresOfThePiecesBuilt) {
  const double scale = 1.7;
  sky::Mesh open = openClassic(sky::Vec3::Zero());
  sky::PieceSet pieces;
  for (int half = 0; half < 2; ++half) {
    std::vector<int> triangles;
    for (int t = half; t < open.triangleCount(); t += 2) triangles.push_back(t);
    sky::Mesh part = sky::subMesh(open, triangles);
    sky::Piece piece;
    for (const sky::Vec3& p : part.positions) piece.positions3d.push_back(p * scale);
    piece.triangles = part.triangles;
    pieces.pieces.push_back(piece);
  }
  pieces.seams = {{0, 0, 1, 1.7}, {1, 0, 1, 3.4}};
  auto measured = sky::measurePieces(pieces, sky::Vec3::Zero(), 0.25 * scale, scale);
  ASSERT_TRUE(measured.ok());
  sky::ShapeMeasures unit = sky::measureShape(open, sky::Vec3::Zero(), 0.25);
  EXPECT_NEAR(measured->volume, unit.volume, 1e-12);
  EXPECT_NEAR(measured->area, unit.area, 1e-12);
  EXPECT_NEAR(measured->ringRadius, 0.25, 1e-12);
  EXPECT_NEAR(measured->height, 1.0, 1e-12);
  EXPECT_NEAR(measured->seamLength, 3.0, 1e-12);
  EXPECT_FALSE(sky::measurePieces(pieces, sky::Vec3::Zero(), 0.25, 0).ok());
}

TEST(Materials, Presets) {
  auto names = sky::presetNames();
  ASSERT_GE(names.size(), 3u);
  EXPECT_EQ(names[0], "sky-lantern-tissue");
  for (const std::string& name : names) {
    auto materials = sky::presetMaterials(name);
    ASSERT_TRUE(materials.ok()) << name;
    EXPECT_EQ(materials->preset, name);
    EXPECT_TRUE(sky::checkMaterials(materials.value()).ok()) << name;
  }
  auto unknown = sky::presetMaterials("silk");
  ASSERT_FALSE(unknown.ok());
  for (const std::string& name : names) EXPECT_NE(unknown.error().message.find(name), std::string::npos);

  sky::Materials paper = lin2014();
  EXPECT_EQ(paper.paperGsm, 60);
  EXPECT_EQ(paper.frameGPerM, 18);
  EXPECT_EQ(paper.fuelG, 50);
  EXPECT_EQ(paper.tHotK, 333);
  EXPECT_EQ(paper.tAmbientK, 300);
  EXPECT_EQ(paper.sheetWidthMm, 210);
  EXPECT_EQ(paper.sheetHeightMm, 297);
  EXPECT_EQ(paper.printMode, sky::PrintMode::Direct);
  sky::Materials tissue = sky::presetMaterials("sky-lantern-tissue").value();
  EXPECT_EQ(tissue.printMode, sky::PrintMode::Tiled);
  EXPECT_EQ(tissue.sheetWidthMm, 500);
  EXPECT_EQ(tissue.sheetHeightMm, 750);
  EXPECT_GE(tissue.fuelG, 20);
  EXPECT_LE(tissue.fuelG, 30);
  EXPECT_EQ(sky::presetMaterials("printer-paper")->paperGsm, 80);
}

// The UI shows where each preset's figures come from: the text must name the preset's own paper weight, fuel
// and hot-air temperature, so it cannot drift from the numbers.
TEST(Materials, EveryPresetSaysWhereItsFiguresComeFrom) {
  for (const std::string& name : sky::presetNames()) {
    sky::Materials materials = sky::presetMaterials(name).value();
    std::string text = sky::presetSources(name);
    ASSERT_FALSE(text.empty()) << name;
    auto number = [](double value) {
      char buffer[32];
      std::snprintf(buffer, sizeof buffer, "%g", value);
      return std::string(buffer);
    };
    EXPECT_NE(text.find(number(materials.paperGsm) + " g/m2"), std::string::npos) << name << ": " << text;
    if (name != "printer-paper") {  // printer paper takes the tissue preset's fuel and air, and says so
      EXPECT_NE(text.find(number(materials.fuelG) + " g"), std::string::npos) << name << ": " << text;
      EXPECT_NE(text.find(number(materials.tHotK) + " K"), std::string::npos) << name << ": " << text;
    }
  }
  EXPECT_EQ(sky::presetSources("silk"), "");
}

TEST(Materials, JsonRoundTripAndEdits) {
  sky::Materials original = lin2014();
  original.crossWires = 3;
  auto back = sky::materialsFromJson(sky::toJson(original), sky::Materials{});
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(sky::toJson(back.value()), sky::toJson(original));

  auto edited = sky::materialsFromJson({{"preset", "printer-paper"}, {"fuel_g", 30}, {"print_mode", "tiled"}});
  ASSERT_TRUE(edited.ok());
  EXPECT_EQ(edited->paperGsm, 80);
  EXPECT_EQ(edited->fuelG, 30);
  EXPECT_EQ(edited->printMode, sky::PrintMode::Tiled);

  EXPECT_FALSE(sky::materialsFromJson({{"paper_gsm", "heavy"}}).ok());
  EXPECT_FALSE(sky::materialsFromJson({{"paper_weight", 3}}).ok());
  EXPECT_FALSE(sky::materialsFromJson({{"print_mode", "inkjet"}}).ok());
  EXPECT_FALSE(sky::materialsFromJson(nlohmann::json::array()).ok());
}

}  // namespace
