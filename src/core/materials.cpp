#include "core/materials.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sky {

namespace {

// The default: a real sky lantern. Sources for each figure:
// - Tissue of 14–20 g/m² is what commercial sky lanterns and craft tissue ("Seidenpapier") are made of
//   (ALGORITHMS.md §6: a commercial lantern uses 14 g/m²); 16 g/m² sits in the middle. Craft tissue is sold
//   in 500 × 750 mm sheets, larger than any printer, so the pattern is printed tiled as a template.
// - Bamboo ring: a 3 × 1.5 mm strip of bamboo (600–800 kg/m³) weighs about 3.2 g/m; with the overlap joint
//   and the paper hem glued round it, 5 g/m. This is consistent with the 63 g commercial lantern of
//   ALGORITHMS.md §6 (25.6 g tissue + 20 g fuel leaves ~17 g for ring, wires and glue).
// - Cross wires: 0.5 mm steel wire, 7850 kg/m³ × π (0.25 mm)² = 1.54 g/m; two wires make the usual cross.
// - Fuel cell: commercial cells are 20–30 g of wax-soaked card, sold as burning 8–15 minutes; paraffin's
//   lower heating value is about 43 MJ/kg (ALGORITHMS.md §6). 25 g over 600 s is ~1.8 kW.
// - Heat loss: U ≈ 5–10 W/(m²·K) for a thin envelope with natural convection outside and the plume inside
//   (ALGORITHMS.md §6); 7 is the middle. Paper ignites near 505 K (≈ 451 °F); the air the flame sustains is
//   capped 55 K below it, because the plume above the flame is hotter than the mean air.
// - Hot-air temperature 373 K (100 °C), chosen with care: the paper's 333 K is very conservative and makes a
//   1 m design into a 2 m one; a commercial lantern (r 0.28 m, h 0.9 m, ~63 g) needs T_h ≈ 395 K merely to
//   lift off, so in flight its air is hotter than that, and the heat balance above gives ~390–440 K for
//   lanterns of 0.8–1.2 m. Designing at 373 K keeps ~20 K in hand against wind, a cold evening or a weaker
//   flame, on top of the 20 % lift margin, while staying far below paper ignition. The report also gives the
//   lift margin at T_h ± 10 K.
// - Ambient 293 K (20 °C), a mild evening, and sea-level pressure.
Materials skyLanternTissue() { return Materials{}; }

// Lin et al. 2014, the paper's own constants: 60 g/m² flame-resistant paper printed directly on A4, an
// 18 g/m bamboo frame, a 50 g candle, T_h = 333 K, T_a = 300 K. The paper counts no glue tabs and no wires,
// so those are zero here and the preset reproduces its sizes. The heat-balance figures (fuel heating value,
// burn time, U, ignition) are not in the paper: they are ours, the same as the tissue preset's.
Materials lin2014() {
  Materials materials;
  materials.preset = "lin2014";
  materials.paperGsm = 60;
  materials.tabAllowance = 0;
  materials.tabWidthMm = 0;
  materials.glueAllowance = 0;
  materials.frameGPerM = 18;
  materials.wireGPerM = 0;
  materials.crossWires = 0;
  materials.wireWrapMm = 0;
  materials.fuelG = 50;
  materials.tHotK = 333;
  materials.tAmbientK = 300;
  materials.margin = 0.2;
  materials.sheetWidthMm = 210;
  materials.sheetHeightMm = 297;
  materials.sheetMarginMm = 8;
  materials.printMode = PrintMode::Direct;
  return materials;
}

// Ordinary 80 g/m² office paper (ISO 216 A4), printed directly; the same ring, wires and fuel as the tissue
// preset. Five times heavier than tissue, so it makes big lanterns, and the heat balance usually shows the
// fuel cell cannot heat them: useful as a classroom comparison and for paper models that need not fly.
Materials printerPaper() {
  Materials materials;
  materials.preset = "printer-paper";
  materials.paperGsm = 80;
  materials.sheetWidthMm = 210;
  materials.sheetHeightMm = 297;
  materials.sheetMarginMm = 8;
  materials.printMode = PrintMode::Direct;
  return materials;
}

const std::vector<std::pair<std::string, Materials (*)()>>& presets() {
  static const std::vector<std::pair<std::string, Materials (*)()>> table = {
      {"sky-lantern-tissue", skyLanternTissue}, {"lin2014", lin2014}, {"printer-paper", printerPaper}};
  return table;
}

}  // namespace

std::string presetSources(const std::string& name) {
  if (name == "sky-lantern-tissue")
    return "16 g/m2 tissue as commercial sky lanterns use (14-20 g/m2), sold in 500 x 750 mm sheets; a 3 x 1.5 mm "
           "bamboo ring with its hem, 5 g/m; two 0.5 mm steel wires, 1.5 g/m; a 25 g wax fuel cell burning 10 "
           "minutes (paraffin, 43 MJ/kg); hot air 373 K, kept 20 K below what the flame sustains in a commercial "
           "lantern (about 395 K just to lift off); heat loss 7 W/(m2 K), the middle of 5-10.";
  if (name == "lin2014")
    return "The constants of Lin et al. 2014: 60 g/m2 flame-resistant paper printed on A4, an 18 g/m bamboo "
           "frame, a 50 g candle, hot air 333 K and ambient 300 K; no tabs or wires, as in the paper. The heat "
           "balance figures are ours (as the tissue preset's).";
  if (name == "printer-paper")
    return "80 g/m2 office paper (ISO 216 A4) printed directly, with the tissue preset's ring, wires and fuel: "
           "five times heavier than tissue, so the lantern must be large and the flame often cannot heat it; a "
           "classroom comparison.";
  return "";
}

namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (size_t i = 0; i < names.size(); ++i) text += (i ? ", " : "") + names[i];
  return text;
}

// The numeric fields by JSON name, so toJson and materialsFromJson cannot drift apart.
struct NumberField {
  const char* name;
  double Materials::*member;
};
const std::vector<NumberField>& numberFields() {
  static const std::vector<NumberField> fields = {
      {"paper_gsm", &Materials::paperGsm},
      {"tab_allowance", &Materials::tabAllowance},
      {"tab_width_mm", &Materials::tabWidthMm},
      {"glue_allowance", &Materials::glueAllowance},
      {"frame_g_per_m", &Materials::frameGPerM},
      {"wire_g_per_m", &Materials::wireGPerM},
      {"wire_wrap_mm", &Materials::wireWrapMm},
      {"fuel_g", &Materials::fuelG},
      {"fuel_heating_value_j_per_kg", &Materials::fuelHeatingValueJPerKg},
      {"burn_time_s", &Materials::burnTimeS},
      {"t_hot_k", &Materials::tHotK},
      {"t_ambient_k", &Materials::tAmbientK},
      {"margin", &Materials::margin},
      {"pressure_pa", &Materials::pressurePa},
      {"envelope_u_w_per_m2k", &Materials::envelopeUWPerM2K},
      {"paper_ignition_k", &Materials::paperIgnitionK},
      {"safety_cap_k", &Materials::safetyCapK},
      {"sheet_width_mm", &Materials::sheetWidthMm},
      {"sheet_height_mm", &Materials::sheetHeightMm},
      {"sheet_margin_mm", &Materials::sheetMarginMm},
  };
  return fields;
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

}  // namespace

std::vector<std::string> presetNames() {
  std::vector<std::string> names;
  for (const auto& [name, make] : presets()) names.push_back(name);
  return names;
}

Result<Materials> presetMaterials(const std::string& name) {
  for (const auto& [presetName, make] : presets())
    if (presetName == name) return make();
  return badArgument("unknown material preset \"" + name + "\"; the presets are " + joined(presetNames()));
}

std::string printModeName(PrintMode mode) { return mode == PrintMode::Direct ? "direct" : "tiled"; }

Result<PrintMode> printModeFromName(const std::string& name) {
  if (name == "direct") return PrintMode::Direct;
  if (name == "tiled") return PrintMode::Tiled;
  return badArgument("unknown print mode \"" + name + "\"; use direct or tiled");
}

nlohmann::json toJson(const Materials& materials) {
  nlohmann::json json;
  json["preset"] = materials.preset;
  for (const NumberField& field : numberFields()) json[field.name] = materials.*field.member;
  json["cross_wires"] = materials.crossWires;
  json["print_mode"] = printModeName(materials.printMode);
  return json;
}

Result<Materials> materialsFromJson(const nlohmann::json& json, const Materials& base) {
  // The build defines JSON_NOEXCEPTION, so every access is checked before it is made.
  if (!json.is_object()) return badArgument("materials must be a JSON object of named fields");
  Materials materials = base;
  if (json.contains("preset")) {
    if (!json["preset"].is_string()) return badArgument("materials field \"preset\" must be a string");
    Result<Materials> preset = presetMaterials(json["preset"].get<std::string>());
    if (!preset) return preset.error();
    materials = preset.value();
  }
  for (const auto& [key, value] : json.items()) {
    if (key == "preset") continue;
    if (key == "print_mode") {
      if (!value.is_string()) return badArgument("materials field \"print_mode\" must be \"direct\" or \"tiled\"");
      Result<PrintMode> mode = printModeFromName(value.get<std::string>());
      if (!mode) return mode.error();
      materials.printMode = mode.value();
      continue;
    }
    if (key == "cross_wires") {
      if (!value.is_number_integer()) return badArgument("materials field \"cross_wires\" must be a whole number");
      materials.crossWires = value.get<int>();
      continue;
    }
    bool known = false;
    for (const NumberField& field : numberFields()) {
      if (key != field.name) continue;
      if (!value.is_number()) return badArgument("materials field \"" + key + "\" must be a number");
      materials.*field.member = value.get<double>();
      known = true;
    }
    if (!known) return badArgument("unknown materials field \"" + key + "\"");
  }
  return materials;
}

Result<Materials> checkMaterials(const Materials& m) {
  for (const NumberField& field : numberFields())
    if (!std::isfinite(m.*field.member))
      return badArgument(std::string("materials field ") + field.name + " is not a finite number");
  if (m.paperGsm <= 0) return badArgument("paper_gsm must be positive (tissue is 14–20 g/m², office paper 80)");
  if (m.tabAllowance < 0 || m.glueAllowance < 0 || m.tabWidthMm < 0)
    return badArgument("tab and glue allowances cannot be negative");
  if (m.frameGPerM < 0 || m.wireGPerM < 0 || m.wireWrapMm < 0 || m.fuelG < 0)
    return badArgument("frame, wire and fuel masses cannot be negative");
  if (m.crossWires < 0 || m.crossWires > 16) return badArgument("cross_wires must be between 0 and 16");
  if (m.tAmbientK <= 0 || m.tHotK <= 0 || m.pressurePa <= 0)
    return badArgument("temperatures (kelvin) and pressure must be positive, or the air densities are meaningless");
  if (m.margin < 0) return badArgument("margin must be 0 or more (0.2 asks for 20 % more lift than weight)");
  if (m.fuelHeatingValueJPerKg < 0) return badArgument("fuel_heating_value_j_per_kg cannot be negative");
  if (m.burnTimeS <= 0) return badArgument("burn_time_s must be positive (a fuel cell burns for about 600 s)");
  if (m.envelopeUWPerM2K <= 0)
    return badArgument("envelope_u_w_per_m2k must be positive (a paper envelope loses 5–10 W/(m²·K))");
  if (m.safetyCapK >= m.paperIgnitionK)
    return badArgument("safety_cap_k (" + number(m.safetyCapK) + " K) must be below paper_ignition_k (" +
                       number(m.paperIgnitionK) + " K)");
  if (m.tHotK >= m.paperIgnitionK)
    return badArgument("t_hot_k " + number(m.tHotK) + " K is at or above the paper's ignition (" +
                       number(m.paperIgnitionK) + " K): the envelope would burn; try a t_hot below " +
                       number(m.safetyCapK) + " K");
  if (m.sheetWidthMm <= 0 || m.sheetHeightMm <= 0 || m.sheetMarginMm < 0 ||
      2 * m.sheetMarginMm >= std::min(m.sheetWidthMm, m.sheetHeightMm))
    return badArgument("the sheet must be positive and larger than twice its margin");
  return m;
}

}  // namespace sky
