// Every parameter of a design, and the one table of their names that the CLI (`--paper-gsm`) and the browser
// (`setParams({paperGsm})`) both use, so the two can never drift apart.
// In: the stage parameter structs. Out: DesignParams, name → value setters with range checks, and JSON.
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/cut.h"
#include "core/fairing.h"
#include "core/intake.h"
#include "core/materials.h"
#include "core/prepare.h"
#include "core/result.h"
#include "core/ring.h"

namespace sky {

// A paper size in millimetres, by name (a4, a3, letter) or as "WxH".
struct PaperSize {
  std::string name;  // "a4", or "500x750"
  double widthMm = 0, heightMm = 0;
};
Result<PaperSize> paperSizeFromName(const std::string& text);

inline PrepareParams autoUp() {
  PrepareParams params;
  params.up = "auto";
  return params;
}

struct DesignParams {
  IntakeParams intake;
  PrepareParams prepare = autoUp();   // up = "auto": the intake's guess (glTF: +y by specification)
  CutParams cut;
  RingParams ring;
  FairingParams fairing;
  Materials materials;                 // from the preset, then edited
  std::optional<double> heightMm;      // fixed final height; absent: the optimal size from physics
  double toleranceMm = 2;              // largest distance of the paper from the optimized shape
  int pieces = 0;                      // piece budget, 0 = as few as the tolerance allows
  std::string strips = "auto";         // auto | bands | gores | geodesic
  std::optional<PaperSize> sheet;      // the material; absent: the preset's
  PaperSize page{"a4", 210, 297};      // the printer's paper
  double tabMm = 8;                    // glue tab width
  std::string printMode = "auto";      // auto | direct | tiled
};

// One user-facing parameter: its names, a one-sentence explanation (CLI help and UI tooltips), and how to read
// and write it as text.
struct ParamInfo {
  std::string cliName;    // "paper-gsm"
  std::string jsName;     // "paperGsm"
  std::string valueName;  // "G" (for --help)
  std::string help;       // one sentence
};
const std::vector<ParamInfo>& paramTable();

// Sets one parameter by its CLI or JS name from text ("0.2", "auto", "+z", "a4"). Setting "preset" replaces
// the materials with that preset (so apply it before the materials' own fields). An error names the parameter,
// the bad value and what is allowed.
std::optional<Error> setParam(DesignParams& params, const std::string& name, const std::string& value);
// Every parameter of the table under its JS name (numbers as numbers, "auto" where automatic).
nlohmann::json paramsToJson(const DesignParams& params);
// Applies a JSON object of {jsName: value} (preset first); an error names the first bad key or value.
std::optional<Error> setParamsFromJson(DesignParams& params, const nlohmann::json& object);

}  // namespace sky
