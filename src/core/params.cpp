#include "core/params.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cmath>
#include <functional>

namespace sky {
namespace {

// Parses a whole string as a finite number (C locale, no trailing junk).
std::optional<double> parseNumber(const std::string& text) {
  std::string trimmed = text;
  while (!trimmed.empty() && std::isspace(static_cast<unsigned char>(trimmed.back()))) trimmed.pop_back();
  size_t start = 0;
  while (start < trimmed.size() && std::isspace(static_cast<unsigned char>(trimmed[start]))) ++start;
  if (start < trimmed.size() && trimmed[start] == '+') ++start;
  // strtod rather than std::from_chars: Emscripten 3.1.6's libc++ has no floating-point from_chars. The
  // programs never call setlocale, so the decimal point is '.'.
  std::string number = trimmed.substr(start);
  if (number.empty() || std::isspace(static_cast<unsigned char>(number[0]))) return std::nullopt;
  char* end = nullptr;
  double value = std::strtod(number.c_str(), &end);
  if (end != number.c_str() + number.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

Error bad(const std::string& name, const std::string& value, const std::string& allowed) {
  return badArgument("--" + name + " " + (value.empty() ? "''" : value) + " is not valid: " + allowed);
}

struct Entry {
  ParamInfo info;
  std::function<std::optional<Error>(DesignParams&, const std::string&)> set;
  std::function<nlohmann::json(const DesignParams&)> get;
};

// A number parameter in [low, high] written to a field.
Entry number(ParamInfo info, double low, double high, std::function<double&(DesignParams&)> field,
             std::function<double(const DesignParams&)> read) {
  std::string name = info.cliName;
  auto set = [=](DesignParams& params, const std::string& text) -> std::optional<Error> {
    auto value = parseNumber(text);
    if (!value || *value < low || *value > high)
      return bad(name, text, "give a number from " + nlohmann::json(low).dump() + " to " + nlohmann::json(high).dump());
    field(params) = *value;
    return std::nullopt;
  };
  auto get = [=](const DesignParams& params) { return nlohmann::json(read(params)); };
  return {std::move(info), set, get};
}

// A whole-number parameter in [low, high].
Entry integer(ParamInfo info, int low, int high, std::function<int&(DesignParams&)> field) {
  std::string name = info.cliName;
  auto set = [=](DesignParams& params, const std::string& text) -> std::optional<Error> {
    auto value = parseNumber(text);
    if (!value || *value < low || *value > high || std::floor(*value) != *value)
      return bad(name, text, "give a whole number from " + std::to_string(low) + " to " + std::to_string(high));
    field(params) = static_cast<int>(*value);
    return std::nullopt;
  };
  auto get = [=](const DesignParams& params) { return nlohmann::json(field(const_cast<DesignParams&>(params))); };
  return {std::move(info), set, get};
}

// "auto" or a number that `valid` accepts, written to an optional field (auto = empty).
Entry autoOrNumber(ParamInfo info, std::function<bool(double)> valid, std::string allowed,
                   std::function<std::optional<double>&(DesignParams&)> field) {
  std::string name = info.cliName;
  auto set = [=](DesignParams& params, const std::string& text) -> std::optional<Error> {
    if (lower(text) == "auto") {
      field(params).reset();
      return std::nullopt;
    }
    auto value = parseNumber(text);
    if (!value || !valid(*value)) return bad(name, text, allowed);
    field(params) = *value;
    return std::nullopt;
  };
  auto get = [=](const DesignParams& params) {
    const std::optional<double>& value = field(const_cast<DesignParams&>(params));
    return value ? nlohmann::json(*value) : nlohmann::json("auto");
  };
  return {std::move(info), set, get};
}

#define SKY_FIELD(expr) [](DesignParams& p) -> double& { return expr; }, [](const DesignParams& p) { return double(expr); }

std::vector<Entry> makeEntries() {
  std::vector<Entry> entries;
  entries.push_back({{"preset", "preset", "NAME", "Materials preset: sky-lantern-tissue (default), lin2014 or printer-paper; sets paper, frame, fuel, temperatures and sheet."},
                     [](DesignParams& p, const std::string& text) -> std::optional<Error> {
                       auto materials = presetMaterials(text);
                       if (!materials) return badArgument("--preset " + text + ": " + materials.error().message);
                       p.materials = *materials;
                       return std::nullopt;
                     },
                     [](const DesignParams& p) { return nlohmann::json(p.materials.preset); }});
  entries.push_back({{"up", "up", "AXIS", "Which axis of the model points up: auto (glTF: +y; otherwise a guess from how it stands), +x, -x, +y, -y, +z or -z."},
                     [](DesignParams& p, const std::string& text) -> std::optional<Error> {
                       std::string axis = lower(text);
                       if (axis.size() == 1) axis = "+" + axis;
                       if (axis != "auto" && !upRotation(axis)) return bad("up", text, "give auto or one of +x -x +y -y +z -z");
                       p.prepare.up = axis;
                       return std::nullopt;
                     },
                     [](const DesignParams& p) { return nlohmann::json(p.prepare.up); }});
  entries.push_back(autoOrNumber({"cut", "cut", "auto|F", "Height of the bottom cut above the lowest point, as a fraction of the model's height; auto takes the lowest that leaves one opening."},
                                 [](double f) { return f > 0 && f < 0.95; },
                                 "give auto or a fraction above 0 and below 0.95 (e.g. 0.2)",
                                 [](DesignParams& p) -> std::optional<double>& { return p.cut.heightFraction; }));
  entries.push_back(number({"tilt", "tilt", "DEG", "Tilt of the cutting plane away from horizontal, in degrees."}, 0, 30,
                           SKY_FIELD(p.cut.tiltDegrees)));
  entries.push_back(autoOrNumber({"ring-radius", "ringRadius", "auto|F", "Radius of the bamboo ring as a fraction of the model's height; auto fits the circle to the opening."},
                                 [](double f) { return f >= 0.01 && f <= 2; },
                                 "give auto or a fraction of the height from 0.01 to 2 (e.g. 0.25)",
                                 [](DesignParams& p) -> std::optional<double>& { return p.ring.fixedRadius; }));
  entries.push_back(integer({"resolution", "resolution", "N", "Working resolution in triangles: large models are simplified to it, coarse ones refined."},
                            500, 200000, [](DesignParams& p) -> int& { return p.prepare.targetTriangles; }));
  entries.push_back(number({"smoothing", "smoothing", "F", "How much fine detail the smoothing removes, 0 (none) to 1 (all)."}, 0, 1,
                           SKY_FIELD(p.fairing.smoothing)));
  entries.push_back(number({"feature-angle", "featureAngle", "DEG", "Edges bent more than this many degrees are features: kept sharp and used as seams."}, 5, 170,
                           SKY_FIELD(p.fairing.featureAngle)));
  entries.push_back(number({"volume-to-area", "volumeToArea", "F", "Strength of the flow that makes the shape rounder (more lift per paper), 0 = off."}, 0, 1,
                           SKY_FIELD(p.fairing.volumeToArea)));
  entries.push_back(number({"max-distance", "maxDistance", "F", "How far the optimized surface may move from the model, as a fraction of its height."}, 0, 0.5,
                           SKY_FIELD(p.fairing.maxDistance)));
  entries.push_back(autoOrNumber({"height", "height", "auto|MM", "Final height of the lantern in mm; auto takes the smallest size that flies with the margin."},
                                 [](double mm) { return mm >= 50 && mm <= 20000; },
                                 "give auto or a height in mm from 50 to 20000",
                                 [](DesignParams& p) -> std::optional<double>& { return p.heightMm; }));
  entries.push_back(number({"tolerance", "tolerance", "MM", "Largest distance in mm between the paper pieces and the optimized shape at the final size."}, 0.1, 100,
                           SKY_FIELD(p.toleranceMm)));
  entries.push_back(integer({"pieces", "pieces", "N", "Piece budget: at most this many pieces, trading accuracy for fewer pieces (0 = no budget)."},
                            0, 1000, [](DesignParams& p) -> int& { return p.pieces; }));
  entries.push_back({{"strips", "strips", "MODE", "How pieces run: auto (bands or gores, whichever makes fewer pieces), bands (horizontal), gores (vertical) or geodesic (strips at equal distances along the surface from the ring)."},
                     [](DesignParams& p, const std::string& text) -> std::optional<Error> {
                       std::string mode = lower(text);
                       if (mode != "auto" && mode != "bands" && mode != "gores" && mode != "geodesic")
                         return bad("strips", text, "give auto, bands, gores or geodesic");
                       p.strips = mode;
                       return std::nullopt;
                     },
                     [](const DesignParams& p) { return nlohmann::json(p.strips); }});
  entries.push_back(number({"paper-gsm", "paperGsm", "G", "Areal density of the envelope paper in g/m² (tissue 14-20, printer paper 80)."}, 1, 500,
                           SKY_FIELD(p.materials.paperGsm)));
  entries.push_back(number({"frame-g-per-m", "frameGPerM", "G", "Mass of the ring frame per metre, in grams."}, 0, 500,
                           SKY_FIELD(p.materials.frameGPerM)));
  entries.push_back(number({"fuel-g", "fuelG", "G", "Mass of the fuel cell in grams (the lantern is heaviest at ignition)."}, 0, 2000,
                           SKY_FIELD(p.materials.fuelG)));
  entries.push_back(number({"t-hot", "tHot", "K", "Temperature of the hot air inside, in kelvin."}, 200, 500,
                           SKY_FIELD(p.materials.tHotK)));
  entries.push_back(number({"t-ambient", "tAmbient", "K", "Temperature of the air outside, in kelvin."}, 200, 350,
                           SKY_FIELD(p.materials.tAmbientK)));
  entries.push_back(number({"margin", "margin", "F", "Safety margin: the chosen size lifts (1 + margin) times its weight."}, 0, 5,
                           SKY_FIELD(p.materials.margin)));
  entries.push_back({{"sheet", "sheet", "SIZE", "The material the pieces are cut from: a4, a3, letter or WxH in mm (default: the preset's sheet)."},
                     [](DesignParams& p, const std::string& text) -> std::optional<Error> {
                       if (lower(text) == "auto" || text.empty()) {
                         p.sheet.reset();
                         return std::nullopt;
                       }
                       auto size = paperSizeFromName(text);
                       if (!size) return bad("sheet", text, size.error().message);
                       p.sheet = *size;
                       return std::nullopt;
                     },
                     [](const DesignParams& p) { return p.sheet ? nlohmann::json(p.sheet->name) : nlohmann::json("auto"); }});
  entries.push_back({{"page", "page", "SIZE", "The printer's paper: a4, letter or a3."},
                     [](DesignParams& p, const std::string& text) -> std::optional<Error> {
                       std::string name = lower(text);
                       if (name != "a4" && name != "a3" && name != "letter") return bad("page", text, "give a4, letter or a3");
                       p.page = *paperSizeFromName(name);
                       return std::nullopt;
                     },
                     [](const DesignParams& p) { return nlohmann::json(p.page.name); }});
  entries.push_back(number({"tab-mm", "tabMm", "MM", "Width of the glue tabs in mm."}, 2, 30, SKY_FIELD(p.tabMm)));
  entries.push_back({{"print", "print", "MODE", "How the pattern is printed: auto, direct (on the lantern's paper) or tiled (a full-size template across pages)."},
                     [](DesignParams& p, const std::string& text) -> std::optional<Error> {
                       std::string mode = lower(text);
                       if (mode != "auto" && mode != "direct" && mode != "tiled") return bad("print", text, "give auto, direct or tiled");
                       p.printMode = mode;
                       return std::nullopt;
                     },
                     [](const DesignParams& p) { return nlohmann::json(p.printMode); }});
  return entries;
}
#undef SKY_FIELD

const std::vector<Entry>& entries() {
  static const std::vector<Entry> table = makeEntries();
  return table;
}

const Entry* findEntry(const std::string& name) {
  for (const Entry& entry : entries())
    if (entry.info.cliName == name || entry.info.jsName == name) return &entry;
  return nullptr;
}

}  // namespace

Result<PaperSize> paperSizeFromName(const std::string& text) {
  std::string name = lower(text);
  if (name == "a4") return PaperSize{"a4", 210, 297};
  if (name == "a3") return PaperSize{"a3", 297, 420};
  if (name == "letter") return PaperSize{"letter", 215.9, 279.4};
  size_t x = name.find('x');
  if (x != std::string::npos) {
    auto width = parseNumber(name.substr(0, x));
    auto height = parseNumber(name.substr(x + 1));
    if (width && height && *width >= 50 && *height >= 50 && *width <= 5000 && *height <= 5000)
      return PaperSize{name, *width, *height};
  }
  return badArgument("give a4, a3, letter or WIDTHxHEIGHT in mm between 50 and 5000 (e.g. 500x750)");
}

const std::vector<ParamInfo>& paramTable() {
  static const std::vector<ParamInfo> table = [] {
    std::vector<ParamInfo> infos;
    for (const Entry& entry : entries()) infos.push_back(entry.info);
    return infos;
  }();
  return table;
}

std::optional<Error> setParam(DesignParams& params, const std::string& name, const std::string& value) {
  const Entry* entry = findEntry(name);
  if (!entry) return badArgument("there is no parameter '" + name + "'; see --help for the list");
  return entry->set(params, value);
}

nlohmann::json paramsToJson(const DesignParams& params) {
  nlohmann::json object = nlohmann::json::object();
  for (const Entry& entry : entries()) object[entry.info.jsName] = entry.get(params);
  return object;
}

std::optional<Error> setParamsFromJson(DesignParams& params, const nlohmann::json& object) {
  if (!object.is_object()) return badArgument("parameters must be an object of {name: value}");
  auto asText = [](const nlohmann::json& value) {
    return value.is_string() ? value.get<std::string>() : value.dump();
  };
  DesignParams edited = params;  // all or nothing: a bad key leaves the parameters as they were
  if (object.contains("preset"))
    if (auto error = setParam(edited, "preset", asText(object["preset"]))) return error;
  for (auto it = object.begin(); it != object.end(); ++it) {
    if (it.key() == "preset") continue;
    if (auto error = setParam(edited, it.key(), asText(it.value()))) return error;
  }
  params = std::move(edited);
  return std::nullopt;
}

}  // namespace sky
