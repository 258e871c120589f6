// Does the lantern fly, and at what size? In: the measures of the unit lantern (height 1 in the lantern frame)
// and the Materials. Out: a Flight — lift, weight by part, the flying condition, the optimal (smallest
// flyable) uniform scale, the flyable size range of a heat-balance model, flight time and a verdict.
// Follows Lin et al. 2014 (flying condition m_L > m_W, the cubic in the scale s); the heat balance is ours
// (ALGORITHMS.md §6).
#pragma once
#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/materials.h"
#include "core/mesh.h"
#include "core/pieces.h"
#include "core/result.h"

namespace sky {

// Shape measures of the unit lantern (metres, at scale 1). Under a uniform scale s the volume grows as s³,
// the area as s², lengths as s.
struct ShapeMeasures {
  double volume = 0;       // m³, closed by the ring disk
  double area = 0;         // m², the paper of the envelope (without tabs)
  double ringRadius = 0;   // m
  double frameLength = 0;  // m, the ring's circumference (2π·ringRadius for a circle)
  double height = 1.0;     // m
  double seamLength = 0;   // m, total length of the glued seams; 0 when not known yet
  std::array<double, 3> ringCentre{0, 0, 0};  // m, where the cross wires meet and the fuel cell hangs
};

// Measures of an open lantern surface (its one boundary loop is the opening, closed by the ring disk).
// Inputs: the surface, the fitted ring's centre and radius. Volume = ⅙ Σ x_a·(x_b × x_c) over the faces
// plus a fan from each boundary edge to the ring centre; frame length 2π·ringRadius; height = z extent.
ShapeMeasures measureShape(const Mesh& openSurface, const Vec3& ringCentre, double ringRadius);

// The same measures for the paper actually built (physics again, after unfolding): area of the pieces'
// 3D triangles, seam length from the seams, volume from the pieces' 3D triangles closed by the ring disk;
// divided by `scale` (> 0; pieces are at the final size) so the result is again the unit lantern's.
Result<ShapeMeasures> measurePieces(const PieceSet& pieces, const Vec3& ringCentre, double ringRadius, double scale);

struct FlightParams {
  Materials materials;
  std::optional<double> fixedHeight;  // metres; absent: the optimal size
  // Optimal sizes above this are not buildable: the report is then made at 1 m and says so (so the rest of
  // the pipeline never lays out a pattern for a 300 m lantern).
  double maxBuildableHeight = 20;  // metres
};

// The frame to build at the final size.
struct FrameSpec {
  double ringDiameterM = 0;
  double ringLengthM = 0;
  std::vector<double> wireLengthsM;              // one per cross wire, wraps included
  std::array<double, 3> fuelCellPositionM{0, 0, 0};  // the ring centre, in the ring plane
};

struct WeightParts {
  double paper = 0, tabs = 0, frame = 0, wires = 0, fuel = 0;  // grams; tabs include the glue
  double total() const { return paper + tabs + frame + wires + fuel; }
};

struct Flight {
  // Inputs, echoed.
  ShapeMeasures unitShape;
  Materials materials;
  std::optional<double> fixedHeight;

  // At the chosen size (the fixed height, else the optimal one), with the air at materials.tHotK.
  double scale = 1;
  double heightM = 0, volumeM3 = 0, areaM2 = 0, frameLengthM = 0;
  double airDensityAmbient = 0, airDensityHot = 0;  // kg/m³
  double liftG = 0, weightG = 0;
  WeightParts weightPartsG;
  bool flies = false;    // liftG > weightG, with the full fuel cell (the heaviest moment)
  double spareLift = 0;  // liftG / weightG − 1
  double liftMarginMinus10K = 0, liftMarginPlus10K = 0;  // spare lift with the air 10 K cooler / hotter

  // The smallest scale with lift ≥ (1 + margin)·weight at tHotK; absent when no size flies (tHotK ≤ tAmbientK).
  std::optional<double> optimalScale;

  // Heat balance: the flame's power heats the air until the envelope loses it all.
  double fuelPowerW = 0;
  double reachableTHotK = 0;  // at the chosen size, capped at materials.safetyCapK
  // Heights whose reachable air temperature gives lift ≥ (1 + margin)·weight; absent when none does.
  std::optional<std::pair<double, double>> flyableHeightRangeM;
  bool fliesWithHeatBalance = false;  // lift at reachableTHotK > weight at the chosen size
  double flightTimeS = 0;  // burn time after lift-off (the fuel burns off, so a heavy lantern may rise late)
  // When no size flies by the heat balance: the lightest fuel cell (same burn time) with which some size does,
  // and the middle of that range; absent when the range exists or no fuel cell up to 20× the mass helps.
  std::optional<double> suggestedFuelG, suggestedHeightM;

  FrameSpec frame;
  std::string verdict;  // "flies with 23% spare lift at 1.42 m tall" / "cannot fly: ..." with what to try
};

// Dry air by the ideal gas law ρ = P·M/(R·T), kg/m³ (M = 0.028965 kg/mol, R = 8.314462 J/(mol·K)).
double airDensity(double temperatureK, double pressurePa = 101325);

// Lift as a mass, grams: V·(ρ_a − ρ_h); 0 when the air inside is not warmer.
double liftGrams(double volumeM3, double tHotK, double tAmbientK, double pressurePa = 101325);

// Weight of each part at scale s (grams): paper σA s², tabs (a fraction of the paper, or tab width × seam
// and hem length), glue, ring λ L s, cross wires, fuel.
WeightParts weightParts(const ShapeMeasures& unitShape, const Materials& materials, double scale);

// The unique positive root of a s³ − b s² − c s − d with a > 0 and b, c, d ≥ 0 (one sign change, so one
// positive root by Descartes' rule), by bracketing [0, b/a + √(c/a) + ∛(d/a)] and safeguarded Newton.
// Returns 0 when b = c = d = 0; absent when a ≤ 0, any coefficient is negative or not finite, or the root
// overflows.
std::optional<double> positiveCubicRoot(double a, double b, double c, double d);

// The air temperature the fuel cell sustains at scale s: T_a + Q/(U·A s²) with Q = m_f·H / t_burn, capped
// at materials.safetyCapK (never below T_a).
double reachableHotK(const ShapeMeasures& unitShape, const Materials& materials, double scale);

// The scales at which lift at reachableHotK is at least (1 + margin)·weight: one interval or none (lift
// grows like s³ while the air is at the cap, then like s once the flame cannot keep up; weight like s²).
std::optional<std::pair<double, double>> flyableScaleRange(const ShapeMeasures& unitShape, const Materials& materials);

// Everything above at the fixed height or at the optimal size. A lantern that cannot fly is still a success
// (flies = false and the verdict says why and what to try); tHotK ≤ tAmbientK is such a verdict, not an error.
// Errors only for unusable inputs: non-positive volume, area or height, negative masses, temperatures or
// pressure ≤ 0 (meaningless densities), tHotK at or above paper ignition, a fixed height ≤ 0.
Result<Flight> analyseFlight(const ShapeMeasures& unitShape, const FlightParams& params);

// Lift (at tHotK) and weight against height, for the app's plot: n rows [heightM, liftG, weightG] for
// heights evenly spaced from h0 to h1 (metres, inclusive).
std::vector<std::array<double, 3>> liftWeightCurve(const ShapeMeasures& unitShape, const FlightParams& params,
                                                   double h0, double h1, int n);

// The report's "physics" section: inputs, lift, weight and its parts, flies, scale, height_mm, optimal
// height, flyable_height_range_mm ([lo, hi] or null), flight_time_s, the frame, the verdict (lengths in mm).
nlohmann::json toJson(const Flight& flight);

}  // namespace sky
