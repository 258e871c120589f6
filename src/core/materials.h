// What the lantern is made of: paper, glue tabs, the bamboo ring, the cross wires, the fuel cell, the air
// temperatures and the heat-loss model, and the sheets the pattern is cut from.
// In: a preset name (or nothing: the default). Out: an editable `Materials` value that physics and layout read.
// Figures are from Lin et al. 2014 ("lin2014") or from the sources named next to each preset in materials.cpp.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/result.h"

namespace sky {

// `Direct`: the pattern is printed on the lantern's own paper (sheet = page). `Tiled`: each sheet of material
// (e.g. 500 × 750 mm tissue) is printed at full size across several printer pages, taped into a template.
enum class PrintMode { Direct, Tiled };

// Every default below is the "sky-lantern-tissue" preset, so `Materials{}` is the default lantern.
struct Materials {
  std::string preset = "sky-lantern-tissue";

  // Envelope paper.
  double paperGsm = 16;        // g/m²
  // Glue tabs, as extra paper: a fraction of the envelope area, used unless tabWidthMm > 0 and the seam
  // length is known, in which case the tab paper is tabWidthMm × (seam length + ring hem length).
  double tabAllowance = 0.08;  // fraction of the paper area
  double tabWidthMm = 0;       // 0: use tabAllowance
  double glueAllowance = 0.03; // dried glue, as a fraction of the paper + tab mass

  // The frame: a ring at the opening, and wires across it that hold the fuel cell at the ring's centre.
  double frameGPerM = 5;       // g per metre of ring
  double wireGPerM = 1.5;      // g per metre of wire
  int crossWires = 2;          // wires spanning the ring through its centre (2 = a cross)
  double wireWrapMm = 20;      // extra wire at each end, twisted around the ring

  // The fuel cell and its flame.
  double fuelG = 25;
  double fuelHeatingValueJPerKg = 43e6;  // lower heating value of paraffin
  double burnTimeS = 600;

  // Air and the design point: lift is computed with the hot air at tHotK; margin μ asks for lift ≥ (1+μ)·weight.
  double tHotK = 373;
  double tAmbientK = 293;
  double margin = 0.2;
  double pressurePa = 101325;

  // Heat balance (beyond the paper): the envelope loses U·A·(T_h − T_a); the hot air the flame can sustain
  // is capped at safetyCapK, well below the paper's ignition temperature.
  double envelopeUWPerM2K = 7;
  double paperIgnitionK = 505;
  double safetyCapK = 450;

  // The material the pieces are cut from.
  double sheetWidthMm = 500;
  double sheetHeightMm = 750;
  double sheetMarginMm = 10;
  PrintMode printMode = PrintMode::Tiled;
};

// The preset names, the default ("sky-lantern-tissue") first.
std::vector<std::string> presetNames();

// The named preset. Input: a name from presetNames(). Output: its Materials, or an error that lists the names.
Result<Materials> presetMaterials(const std::string& name);

// Where a preset's figures come from, in a few plain sentences for the UI (the code comments in materials.cpp
// give the details). Input: a preset name; output: the text, or an empty string for an unknown name.
std::string presetSources(const std::string& name);

// "direct" / "tiled", and back (an error names the two choices).
std::string printModeName(PrintMode mode);
Result<PrintMode> printModeFromName(const std::string& name);

// Every field under its snake_case name (paper_gsm, frame_g_per_m, fuel_g, t_hot_k, ...).
nlohmann::json toJson(const Materials& materials);

// `base` with the fields present in `json` replaced (same names as toJson; "preset" first loads that preset
// and the other fields then edit it). Unknown keys and values of the wrong type are errors that name the key.
Result<Materials> materialsFromJson(const nlohmann::json& json, const Materials& base = Materials{});

// An error naming the first field that is out of its physical range (negative masses, temperatures ≤ 0,
// t_hot at or above paper ignition, ...), or the materials themselves when all are usable.
Result<Materials> checkMaterials(const Materials& materials);

}  // namespace sky
