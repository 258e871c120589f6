#include "core/physics.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace sky {

namespace {

constexpr double kMolarMassAir = 0.028965;   // kg/mol, dry air
constexpr double kGasConstant = 8.314462;    // J/(mol·K)

// A part's mass as a polynomial in the scale: s2·s² + s1·s + s0 grams.
struct ScalePolynomial {
  double s2 = 0, s1 = 0, s0 = 0;
  double at(double s) const { return (s2 * s + s1) * s + s0; }
};

struct MassModel {
  ScalePolynomial paper, tabs, frame, wires, fuel;
  ScalePolynomial total() const {
    ScalePolynomial sum;
    for (const ScalePolynomial* part : {&paper, &tabs, &frame, &wires, &fuel}) {
      sum.s2 += part->s2;
      sum.s1 += part->s1;
      sum.s0 += part->s0;
    }
    return sum;
  }
};

// Paper area grows as s², but a tab of fixed width along a seam grows only as s: that is why tabs given by
// width go into the linear term (small lanterns carry relatively more tab paper).
MassModel massModel(const ShapeMeasures& shape, const Materials& m) {
  MassModel model;
  model.paper.s2 = m.paperGsm * shape.area;
  if (m.tabWidthMm > 0 && shape.seamLength > 0)
    model.tabs.s1 = m.paperGsm * (m.tabWidthMm / 1000) * (shape.seamLength + shape.frameLength);
  else
    model.tabs.s2 = m.paperGsm * shape.area * m.tabAllowance;
  model.tabs.s2 += m.glueAllowance * (model.paper.s2 + model.tabs.s2);
  model.tabs.s1 += m.glueAllowance * model.tabs.s1;
  model.frame.s1 = m.frameGPerM * shape.frameLength;
  model.wires.s1 = m.crossWires * 2 * shape.ringRadius * m.wireGPerM;
  model.wires.s0 = m.crossWires * 2 * (m.wireWrapMm / 1000) * m.wireGPerM;
  model.fuel.s0 = m.fuelG;
  return model;
}

WeightParts partsAt(const MassModel& model, double s) {
  return {model.paper.at(s), model.tabs.at(s), model.frame.at(s), model.wires.at(s), model.fuel.at(s)};
}

// Lift per unit s³ (grams) with the air at tHotK.
double liftCoefficient(const ShapeMeasures& shape, const Materials& m, double tHotK) {
  return liftGrams(shape.volume, tHotK, m.tAmbientK, m.pressurePa);
}

double fuelPower(const Materials& m) { return m.fuelG / 1000 * m.fuelHeatingValueJPerKg / m.burnTimeS; }

// Bisection for a sign change of f on [lo, hi] (f(lo) and f(hi) of opposite signs, or one of them zero).
template <class F>
double bisect(F f, double lo, double hi) {
  double flo = f(lo);
  for (int i = 0; i < 200 && hi - lo > 1e-15 * std::max(1.0, std::abs(hi)); ++i) {
    double mid = 0.5 * (lo + hi);
    double fmid = f(mid);
    if ((fmid < 0) == (flo < 0)) {
      lo = mid;
      flo = fmid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

std::string format(const char* pattern, double value) {
  char text[64];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}
std::string metres(double value) { return format(value < 10 ? "%.2f m" : "%.3g m", value); }
std::string grams(double value) { return format("%.0f g", value); }
std::string kelvin(double value) { return format("%.0f K", value); }
std::string percent(double fraction) { return format("%.0f%%", 100 * fraction); }

bool finiteNonNegative(double value) { return std::isfinite(value) && value >= 0; }

}  // namespace

double airDensity(double temperatureK, double pressurePa) {
  return pressurePa * kMolarMassAir / (kGasConstant * temperatureK);
}

double liftGrams(double volumeM3, double tHotK, double tAmbientK, double pressurePa) {
  if (tHotK <= tAmbientK) return 0;
  return 1000 * volumeM3 * (airDensity(tAmbientK, pressurePa) - airDensity(tHotK, pressurePa));
}

WeightParts weightParts(const ShapeMeasures& unitShape, const Materials& materials, double scale) {
  return partsAt(massModel(unitShape, materials), scale);
}

std::optional<double> positiveCubicRoot(double a, double b, double c, double d) {
  for (double coefficient : {a, b, c, d})
    if (!std::isfinite(coefficient)) return std::nullopt;
  if (a <= 0 || b < 0 || c < 0 || d < 0) return std::nullopt;
  if (b == 0 && c == 0 && d == 0) return 0.0;
  // Monic form s³ − B s² − C s − D. At s = B + √C + ∛D: s³ = s²(B + √C + ∛D) ≥ B s² + C s + D, because
  // s ≥ √C and s ≥ ∛D; so the root lies in [0, hi], where g(0) = −D ≤ 0 ≤ g(hi).
  const double B = b / a, C = c / a, D = d / a;
  double hi = B + std::sqrt(C) + std::cbrt(D);
  if (!std::isfinite(hi)) return std::nullopt;
  double lo = 0;
  auto g = [&](double s) { return ((s - B) * s - C) * s - D; };
  double s = hi;
  for (int iteration = 0; iteration < 300; ++iteration) {
    double value = g(s);
    if (value == 0) return s;
    if (value < 0) lo = s; else hi = s;
    double slope = (3 * s - 2 * B) * s - C;
    double next = slope > 0 ? s - value / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - s) <= 4 * std::numeric_limits<double>::epsilon() * next || hi - lo <= 0) return next;
    s = next;
  }
  return std::isfinite(s) ? std::optional<double>(s) : std::nullopt;
}

double reachableHotK(const ShapeMeasures& unitShape, const Materials& materials, double scale) {
  double loss = materials.envelopeUWPerM2K * unitShape.area * scale * scale;  // W/K
  double rise = loss > 0 ? fuelPower(materials) / loss : std::numeric_limits<double>::infinity();
  double capped = std::min(materials.tAmbientK + rise, materials.safetyCapK);
  return std::max(capped, materials.tAmbientK);
}

std::optional<std::pair<double, double>> flyableScaleRange(const ShapeMeasures& shape, const Materials& m) {
  // Lift at the reachable temperature: while the air is at the cap (s ≤ sCap) it is a_cap s³; beyond, the
  // rise is k/s² and lift = ρ_a V k s³ / (T_a s² + k). Multiplying the lift − (1+μ)·weight by
  // (T_a s² + k)/s² gives q(s) = α s − (T_a + k/s²)(B s² + C s + D), with q'' < 0: q is strictly concave on
  // s > 0, so {q > 0} is one interval, found from the peak of q.
  const double capRise = m.safetyCapK - m.tAmbientK;
  const double power = fuelPower(m);
  if (capRise <= 0 || power <= 0) return std::nullopt;
  const double k = power / (m.envelopeUWPerM2K * shape.area);  // K at s = 1
  const double sCap = std::sqrt(k / capRise);
  const ScalePolynomial weight = massModel(shape, m).total();
  const double factor = 1 + m.margin;
  const double B = factor * weight.s2, C = factor * weight.s1, D = factor * weight.s0;
  const double alpha = 1000 * shape.volume * airDensity(m.tAmbientK, m.pressurePa) * k;
  const double Ta = m.tAmbientK;
  auto q = [&](double s) { return alpha * s - (Ta + k / (s * s)) * ((B * s + C) * s + D); };
  auto slope = [&](double s) { return alpha - 2 * Ta * B * s - Ta * C + k * C / (s * s) + 2 * k * D / (s * s * s); };
  // The first s ≥ from where q has fallen below zero (doubling: −T_a B s² dominates, B > 0).
  auto fallsBelowZero = [&](double from) {
    double hi = std::max(from, 1e-12) * 2;
    for (int i = 0; i < 2000 && q(hi) >= 0; ++i) hi *= 2;
    return bisect(q, from, hi);
  };
  std::optional<double> capRoot = positiveCubicRoot(liftCoefficient(shape, m, m.safetyCapK), B, C, D);
  double peak = sCap;
  if (slope(sCap) > 0) {
    double hi = sCap * 2;
    for (int i = 0; i < 2000 && slope(hi) > 0; ++i) hi *= 2;
    peak = bisect(slope, sCap, hi);
  }
  if (capRoot && *capRoot <= sCap) return std::make_pair(*capRoot, fallsBelowZero(std::max(peak, sCap)));
  if (q(peak) <= 0) return std::nullopt;
  double lower = q(sCap) >= 0 ? sCap : bisect(q, sCap, peak);
  return std::make_pair(lower, fallsBelowZero(peak));
}

ShapeMeasures measureShape(const Mesh& openSurface, const Vec3& ringCentre, double ringRadius) {
  ShapeMeasures shape;
  double sixVolume = 0;
  for (const Triangle& t : openSurface.triangles)
    sixVolume += (openSurface.positions[t[0]] - ringCentre)
                     .dot((openSurface.positions[t[1]] - ringCentre).cross(openSurface.positions[t[2]] - ringCentre));
  // Relative to the ring centre, the fan triangles (b, a, centre) over each boundary edge a→b contribute
  // nothing: one of their corners is the origin. So measuring from the centre is the closed volume.
  shape.volume = sixVolume / 6;
  shape.area = surfaceArea(openSurface);
  shape.ringRadius = ringRadius;
  shape.frameLength = 2 * 3.14159265358979323846 * ringRadius;
  BoundingBox box = boundingBox(openSurface);
  shape.height = box.extent().z();
  shape.ringCentre = {ringCentre.x(), ringCentre.y(), ringCentre.z()};
  return shape;
}

Result<ShapeMeasures> measurePieces(const PieceSet& pieces, const Vec3& ringCentre, double ringRadius, double scale) {
  if (!(std::isfinite(scale) && scale > 0)) return invalidInput("the pieces' scale must be a positive number");
  Mesh surface;  // the pieces' 3D triangles side by side (seam vertices duplicated: fine for V and A)
  for (const Piece& piece : pieces.pieces) {
    int first = surface.vertexCount();
    surface.positions.insert(surface.positions.end(), piece.positions3d.begin(), piece.positions3d.end());
    for (const Triangle& t : piece.triangles) surface.triangles.push_back({t[0] + first, t[1] + first, t[2] + first});
  }
  ShapeMeasures shape = measureShape(surface, ringCentre, ringRadius);
  double seams = 0;
  for (const Seam& seam : pieces.seams) seams += seam.length;
  shape.volume /= scale * scale * scale;
  shape.area /= scale * scale;
  shape.ringRadius /= scale;
  shape.frameLength /= scale;
  shape.height /= scale;
  shape.seamLength = seams / scale;
  for (double& coordinate : shape.ringCentre) coordinate /= scale;
  return shape;
}

namespace {

// When the heat balance lets no size fly: the lightest fuel cell (same burn time, so more power and more weight)
// that opens a flyable range, by bisection on the fuel mass (a range exists from some mass on: the power grows
// with it while its weight is a fixed share), and the verdict's advice. Fills flight.suggestedFuelG/HeightM.
Result<Flight> analyse(const ShapeMeasures& shape, const FlightParams& params);

std::string suggestedFuel(const ShapeMeasures& shape, const FlightParams& params, Flight& flight) {
  const Materials& m = params.materials;
  const std::string otherwise = "; or try lighter paper";
  auto opens = [&](double fuelG) {
    Materials stronger = m;
    stronger.fuelG = fuelG;
    return flyableScaleRange(shape, stronger);
  };
  double weak = std::max(m.fuelG, 1.0), strong = 20 * weak;
  if (!opens(strong)) return ": no size flies with this fuel cell, nor with one 20 times heavier; try lighter paper";
  for (int i = 0; i < 40 && strong - weak > 0.25; ++i) {
    double middle = 0.5 * (weak + strong);
    (opens(middle) ? strong : weak) = middle;
  }
  // A gram more than the edge, rounded up to a whole gram: at the edge the range is a single size.
  const double fuel = std::ceil(strong + 1);
  auto range = opens(fuel);
  if (!range) return ": no size flies with this fuel cell; try a stronger fuel cell or lighter paper";
  // The size the automatic choice would take with it (the optimum, or the middle of the range).
  FlightParams withFuel = params;
  withFuel.materials.fuelG = fuel;
  withFuel.fixedHeight.reset();
  auto stronger = analyse(shape, withFuel);
  if (!stronger) return ": no size flies with this fuel cell; try a stronger fuel cell or lighter paper";
  flight.suggestedFuelG = fuel;
  flight.suggestedHeightM = stronger->heightM;
  return ": no size flies with this fuel cell; a " + grams(fuel) + " fuel cell would fly it at about " +
         metres(*flight.suggestedHeightM) + otherwise;
}

}  // namespace

Result<Flight> analyseFlight(const ShapeMeasures& unitShape, const FlightParams& params) {
  return analyse(unitShape, params);
}

namespace {

Result<Flight> analyse(const ShapeMeasures& unitShape, const FlightParams& params) {
  const ShapeMeasures& shape = unitShape;
  if (!(std::isfinite(shape.volume) && shape.volume > 0))
    return invalidInput("the lantern encloses no volume (check that the surface is closed up to its ring and "
                        "oriented outwards)");
  if (!(std::isfinite(shape.area) && shape.area > 0)) return invalidInput("the lantern has no paper area");
  if (!(std::isfinite(shape.height) && shape.height > 0)) return invalidInput("the lantern has no height");
  if (!finiteNonNegative(shape.ringRadius) || !finiteNonNegative(shape.frameLength) ||
      !finiteNonNegative(shape.seamLength))
    return invalidInput("ring radius, frame length and seam length must be finite and not negative");
  if (params.fixedHeight && !(std::isfinite(*params.fixedHeight) && *params.fixedHeight > 0))
    return badArgument("the fixed height must be a positive number of metres (e.g. 1.2)");
  Result<Materials> checked = checkMaterials(params.materials);
  if (!checked) return checked.error();
  const Materials& m = params.materials;

  Flight flight;
  flight.unitShape = shape;
  flight.materials = m;
  flight.fixedHeight = params.fixedHeight;
  const MassModel model = massModel(shape, m);
  const ScalePolynomial weight = model.total();
  const double factor = 1 + m.margin;
  flight.optimalScale =
      positiveCubicRoot(liftCoefficient(shape, m, m.tHotK), factor * weight.s2, factor * weight.s1, factor * weight.s0);

  // The size: the user's, else the optimal one, else (nothing flies, or only an unbuildable giant) 1 m so the
  // pipeline can still draw the pattern while the verdict explains.
  bool buildableOptimum = flight.optimalScale && *flight.optimalScale > 0 &&
                          *flight.optimalScale * shape.height <= params.maxBuildableHeight;
  // Beyond the paper: when the heat balance allows a range of sizes and the paper's optimum lies outside it
  // (the flame cannot keep that much paper at t_hot), the automatic size moves to the nearest size of the
  // range, so the default design flies by both models.
  const auto scaleRange = flyableScaleRange(shape, m);
  bool movedIntoRange = false;
  if (params.fixedHeight) {
    flight.scale = *params.fixedHeight / shape.height;
  } else if (buildableOptimum) {
    flight.scale = *flight.optimalScale;
    if (scaleRange && (flight.scale < scaleRange->first || flight.scale > scaleRange->second)) {
      // To the middle of the range, not its nearest edge: near the edge of what the flame can heat, a little
      // more paper (the pieces as built, with their tabs) narrows the range past the chosen size (on spot,
      // 0.02% more area moves the lower end by 1%); the middle is where the flame has most in hand.
      flight.scale = 0.5 * (scaleRange->first + scaleRange->second);
      movedIntoRange = flight.scale * shape.height <= params.maxBuildableHeight;
      if (!movedIntoRange) flight.scale = *flight.optimalScale;
    }
  } else {
    flight.scale = 1 / shape.height;
  }
  const double s = flight.scale;

  flight.heightM = s * shape.height;
  flight.volumeM3 = shape.volume * s * s * s;
  flight.areaM2 = shape.area * s * s;
  flight.frameLengthM = shape.frameLength * s;
  flight.airDensityAmbient = airDensity(m.tAmbientK, m.pressurePa);
  flight.airDensityHot = airDensity(m.tHotK, m.pressurePa);
  flight.liftG = liftGrams(flight.volumeM3, m.tHotK, m.tAmbientK, m.pressurePa);
  flight.weightPartsG = partsAt(model, s);
  flight.weightG = flight.weightPartsG.total();
  flight.flies = flight.liftG > flight.weightG;
  flight.spareLift = flight.liftG / flight.weightG - 1;
  flight.liftMarginMinus10K = liftGrams(flight.volumeM3, m.tHotK - 10, m.tAmbientK, m.pressurePa) / flight.weightG - 1;
  flight.liftMarginPlus10K = liftGrams(flight.volumeM3, m.tHotK + 10, m.tAmbientK, m.pressurePa) / flight.weightG - 1;

  flight.fuelPowerW = fuelPower(m);
  flight.reachableTHotK = reachableHotK(shape, m, s);
  if (scaleRange)
    flight.flyableHeightRangeM = std::make_pair(scaleRange->first * shape.height, scaleRange->second * shape.height);
  const double reachableLift = liftGrams(flight.volumeM3, flight.reachableTHotK, m.tAmbientK, m.pressurePa);
  flight.fliesWithHeatBalance = reachableLift > flight.weightG;
  // The flame's power is constant while the fuel burns off linearly, so the lantern lifts off once the
  // remaining weight falls below the lift; it descends when the fuel is spent (cooling time ignored).
  if (reachableLift > flight.weightG)
    flight.flightTimeS = m.burnTimeS;
  else if (m.fuelG > 0 && reachableLift > flight.weightG - m.fuelG)
    flight.flightTimeS = m.burnTimeS * (1 - (flight.weightG - reachableLift) / m.fuelG);

  flight.frame.ringDiameterM = 2 * shape.ringRadius * s;
  flight.frame.ringLengthM = shape.frameLength * s;
  flight.frame.wireLengthsM.assign(m.crossWires, flight.frame.ringDiameterM + 2 * m.wireWrapMm / 1000);
  for (int axis = 0; axis < 3; ++axis) flight.frame.fuelCellPositionM[axis] = shape.ringCentre[axis] * s;

  // The verdict: what happens and, when it does not fly, what to try.
  const std::string lighter = "lighter paper, a lighter frame or a smaller fuel cell";
  if (!flight.optimalScale) {
    flight.verdict = "cannot fly at any size: the hot air (" + kelvin(m.tHotK) + ") is not warmer than the air "
                     "around it (" + kelvin(m.tAmbientK) + "); set t_hot above t_ambient (sky lanterns run "
                     "at about 370–420 K)";
  } else if (!params.fixedHeight && !buildableOptimum) {
    flight.verdict = "cannot fly at a buildable size: with " + percent(m.margin) + " spare lift it would have to "
                     "be " + metres(*flight.optimalScale * shape.height) + " tall; try " + lighter +
                     ", or a hotter t_hot (the report shows it at 1 m)";
  } else if (!flight.flies) {
    flight.verdict = "cannot fly at " + metres(flight.heightM) + " tall: lift " + grams(flight.liftG) +
                     " < weight " + grams(flight.weightG) + "; make it at least " +
                     metres(*flight.optimalScale * shape.height) + " tall (with " + percent(m.margin) +
                     " spare lift), or use " + lighter;
  } else {
    flight.verdict = "flies with " + percent(flight.spareLift) + " spare lift at " + metres(flight.heightM) +
                     " tall";
    if (movedIntoRange)
      flight.verdict += format(", for about %.0f minutes", flight.flightTimeS / 60) +
                        " (taller than the paper's optimum of " + metres(*flight.optimalScale * shape.height) +
                        ": the " + grams(m.fuelG) + " fuel cell heats the air enough only from " +
                        metres(flight.flyableHeightRangeM->first) + " to " +
                        metres(flight.flyableHeightRangeM->second) + ")";
    else if (flight.spareLift < m.margin - 0.005)  // slack: the built paper differs slightly from the surface
      flight.verdict += " (less than the " + percent(m.margin) + " margin: at " +
                        metres(*flight.optimalScale * shape.height) + " it would have it)";
    // Inside the heat-balance range the flame keeps lift ≥ (1 + margin) × weight even where the air it
    // sustains is below t_hot, so only a size outside the range gets the warning (a hair of slack: the built
    // paper differs slightly from the surface the size was chosen on).
    const bool inRange = flight.flyableHeightRangeM && flight.heightM >= flight.flyableHeightRangeM->first * 0.999 &&
                         flight.heightM <= flight.flyableHeightRangeM->second * 1.001;
    if (!movedIntoRange && !inRange && flight.reachableTHotK + 1e-9 < m.tHotK) {
      flight.verdict += " if the air reaches " + kelvin(m.tHotK) + ", but the " + grams(m.fuelG) +
                        " fuel cell can only heat it to about " + kelvin(flight.reachableTHotK) + " at that size";
      if (flight.flyableHeightRangeM)
        flight.verdict += "; try a height between " + metres(flight.flyableHeightRangeM->first) + " and " +
                          metres(flight.flyableHeightRangeM->second) + ", or a stronger fuel cell";
      else
        flight.verdict += suggestedFuel(shape, params, flight);
    } else if (!movedIntoRange) {
      flight.verdict += format(", for about %.0f minutes", flight.flightTimeS / 60);
    }
  }
  return flight;
}

}  // namespace

std::vector<std::array<double, 3>> liftWeightCurve(const ShapeMeasures& unitShape, const FlightParams& params,
                                                   double h0, double h1, int n) {
  std::vector<std::array<double, 3>> curve;
  if (n <= 0 || !(unitShape.height > 0) || !std::isfinite(h0) || !std::isfinite(h1)) return curve;
  const Materials& m = params.materials;
  const MassModel model = massModel(unitShape, m);
  for (int i = 0; i < n; ++i) {
    double height = n == 1 ? h0 : h0 + (h1 - h0) * i / (n - 1);
    double s = height / unitShape.height;
    curve.push_back({height, liftGrams(unitShape.volume * s * s * s, m.tHotK, m.tAmbientK, m.pressurePa),
                     partsAt(model, s).total()});
  }
  return curve;
}

nlohmann::json toJson(const Flight& flight) {
  using nlohmann::json;
  const Materials& m = flight.materials;
  json out;
  out["paper_gsm"] = m.paperGsm;
  out["frame_g_per_m"] = m.frameGPerM;
  out["fuel_g"] = m.fuelG;
  out["t_hot_k"] = m.tHotK;
  out["t_ambient_k"] = m.tAmbientK;
  out["margin"] = m.margin;
  out["materials"] = toJson(m);
  out["unit_shape"] = {{"volume_m3", flight.unitShape.volume}, {"area_m2", flight.unitShape.area},
                       {"ring_radius_m", flight.unitShape.ringRadius},
                       {"frame_length_m", flight.unitShape.frameLength}, {"height_m", flight.unitShape.height},
                       {"seam_length_m", flight.unitShape.seamLength}};
  out["fixed_height_mm"] = flight.fixedHeight ? json(*flight.fixedHeight * 1000) : json(nullptr);
  out["air_density_ambient_kg_m3"] = flight.airDensityAmbient;
  out["air_density_hot_kg_m3"] = flight.airDensityHot;
  out["scale"] = flight.scale;
  out["height_mm"] = flight.heightM * 1000;
  out["volume_m3"] = flight.volumeM3;
  out["area_m2"] = flight.areaM2;
  out["frame_length_m"] = flight.frameLengthM;
  out["lift_g"] = flight.liftG;
  out["weight_g"] = flight.weightG;
  const WeightParts& parts = flight.weightPartsG;
  out["weight_parts_g"] = {{"paper", parts.paper}, {"tabs", parts.tabs}, {"frame", parts.frame},
                           {"wires", parts.wires}, {"fuel", parts.fuel}};
  out["flies"] = flight.flies;
  out["spare_lift"] = flight.spareLift;
  out["lift_margin_minus_10k"] = flight.liftMarginMinus10K;
  out["lift_margin_plus_10k"] = flight.liftMarginPlus10K;
  out["optimal_scale"] = flight.optimalScale ? json(*flight.optimalScale) : json(nullptr);
  out["optimal_height_mm"] =
      flight.optimalScale ? json(*flight.optimalScale * flight.unitShape.height * 1000) : json(nullptr);
  out["fuel_power_w"] = flight.fuelPowerW;
  out["reachable_t_hot_k"] = flight.reachableTHotK;
  out["flies_with_heat_balance"] = flight.fliesWithHeatBalance;
  out["flyable_height_range_mm"] =
      flight.flyableHeightRangeM
          ? json::array({flight.flyableHeightRangeM->first * 1000, flight.flyableHeightRangeM->second * 1000})
          : json(nullptr);
  out["flight_time_s"] = flight.flightTimeS;
  out["suggested_fuel_g"] = flight.suggestedFuelG ? nlohmann::json(*flight.suggestedFuelG) : nlohmann::json(nullptr);
  out["suggested_height_mm"] =
      flight.suggestedHeightM ? nlohmann::json(1000 * *flight.suggestedHeightM) : nlohmann::json(nullptr);
  json wires = json::array();
  for (double length : flight.frame.wireLengthsM) wires.push_back(length * 1000);
  const auto& fuel = flight.frame.fuelCellPositionM;
  out["frame"] = {{"ring_diameter_mm", flight.frame.ringDiameterM * 1000},
                  {"ring_length_mm", flight.frame.ringLengthM * 1000},
                  {"wire_lengths_mm", wires},
                  {"fuel_cell_position_mm", {fuel[0] * 1000, fuel[1] * 1000, fuel[2] * 1000}}};
  out["verdict"] = flight.verdict;
  return out;
}

}  // namespace sky
