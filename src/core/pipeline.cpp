#include "core/pipeline.h"

#include <algorithm>
#include <chrono>

#include "core/export/dxf.h"
#include "core/export/obj.h"
#include "core/export/pattern_json.h"
#include "core/export/pdf.h"
#include "core/export/svg.h"
#include "core/measure.h"
#include "core/units.h"

namespace sky {

// The widest an optimized shape may be for its height (width : height) and still make a lantern.
constexpr double kFlattestShape = 10;
namespace {

double millisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

std::vector<std::uint8_t> bytesOf(const std::string& text) { return {text.begin(), text.end()}; }

// The optimized surface scaled to its final size, in millimetres, for optimized.obj.
Mesh finalSizeMillimetres(const Mesh& surface, double scale) {
  Mesh out = surface;
  for (Vec3& p : out.positions) p *= scale * 1000.0;
  return out;
}

Result<StripMode> stripModeOf(const std::string& name) {
  if (name == "auto") return StripMode::Auto;
  if (name == "bands") return StripMode::Bands;
  if (name == "gores") return StripMode::Gores;
  if (name == "geodesic") return StripMode::Geodesic;
  return badArgument("--strips " + name + " is not a strip mode; give auto, bands, gores or geodesic");
}

// The material sheet in mm: the user's, else the preset's.
PaperSize sheetOf(const DesignParams& params) {
  if (params.sheet) return *params.sheet;
  const Materials& m = params.materials;
  return {"preset", m.sheetWidthMm, m.sheetHeightMm};
}

// The optimized surface at the final size (metres) for the pieces stage.
Mesh scaled(const Mesh& surface, double scale) {
  Mesh out = surface;
  for (Vec3& p : out.positions) p *= scale;
  return out;
}

// What the assembly guide says about the frame and the flight.
GuideInfo guideOf(const Design& design) {
  const Flight& flight = design.builtFlight;
  GuideInfo guide;
  guide.modelName = design.modelName;
  guide.lanternHeight = flight.heightM;
  guide.ringDiameter = flight.frame.ringDiameterM;
  guide.ringLength = flight.frame.ringLengthM + 0.03;  // 3 cm of overlap to bind the ends
  for (double wire : flight.frame.wireLengthsM)
    guide.wires.push_back("a cross wire of " + millimetreText(wire) + " mm across the ring through its centre, "
                          "its ends twisted round the ring");
  guide.fuelCell = "at the centre of the ring, where the wires cross, " + millimetreText(flight.frame.fuelCellPositionM[2]) +
                   " mm above the lantern's lowest point, hanging below the opening";
  guide.flightVerdict = flight.verdict;
  char line[256];
  std::snprintf(line, sizeof line, "lift %.0f g against a weight of %.0f g (paper %.0f g, tabs and glue %.0f g, "
                "frame %.0f g, wires %.0f g, fuel %.0f g)", flight.liftG, flight.weightG, flight.weightPartsG.paper,
                flight.weightPartsG.tabs, flight.weightPartsG.frame, flight.weightPartsG.wires, flight.weightPartsG.fuel);
  guide.flightDetails.push_back(line);
  std::snprintf(line, sizeof line, "designed for hot air at %.0f K (%.0f °C) with %.0f K (%.0f °C) outside; "
                "10 K cooler the spare lift is %.0f%%, 10 K hotter %.0f%%", flight.materials.tHotK,
                flight.materials.tHotK - 273.15, flight.materials.tAmbientK, flight.materials.tAmbientK - 273.15,
                flight.liftMarginMinus10K * 100, flight.liftMarginPlus10K * 100);
  guide.flightDetails.push_back(line);
  if (flight.flyableHeightRangeM) {
    std::snprintf(line, sizeof line, "with this fuel cell the same shape flies from %.2f m to %.2f m tall",
                  flight.flyableHeightRangeM->first, flight.flyableHeightRangeM->second);
    guide.flightDetails.push_back(line);
  }
  return guide;
}

// The first clause of an error message (up to its advice), without the "automatic cut: " prefix.
std::string reasonOf(const Error& error) {
  std::string reason = error.message;
  const std::string prefix = "automatic cut: ";
  if (reason.compare(0, prefix.size(), prefix) == 0) reason.erase(0, prefix.size());
  const std::size_t advice = reason.find(';');
  return advice == std::string::npos ? reason : reason.substr(0, advice);
}

// What the automatic cut gives on one axis: its height, or nothing.
struct AxisOutcome {
  std::string axis;
  std::optional<double> cutHeight;
  bool smallOpening = false;  // the cut's opening is too small for the flame (CutResult::smallOpening)
};

// In: the intake's mesh, the parameters and the axis that failed. Out: the other five axes, each with the
// height of its cut (or none). Method: the prepare and cut stages on each (only when the guess failed).
std::vector<AxisOutcome> otherAxes(const Mesh& model, const DesignParams& params, const std::string& failed) {
  std::vector<AxisOutcome> outcomes;
  for (const char* axis : {"+z", "-z", "+y", "-y", "+x", "-x"}) {
    if (axis == failed) continue;
    PrepareParams prepareParams = params.prepare;
    prepareParams.up = axis;
    auto prepared = prepareMesh(model, prepareParams);
    auto cut = prepared ? cutOpen(prepared->mesh, params.cut) : Result<CutResult>(prepared.error());
    outcomes.push_back({axis, cut ? std::optional<double>(cut->heightFraction) : std::nullopt,
                        cut && cut->smallOpening()});
  }
  return outcomes;
}

// The axis whose cut keeps the most of the model (the lowest), if any works; the first such in order. An opening
// too small for the flame counts only when every axis has one: a knot stood so that its whole loop is kept over
// a narrow opening (quadknot on +z at 2%: 1.7 m, flies only with a 136 g fuel cell) makes a worse lantern than
// the loop above a wide one (on -x at 77.5%).
const AxisOutcome* lowestCut(const std::vector<AxisOutcome>& outcomes) {
  const AxisOutcome* best = nullptr;
  auto better = [](const AxisOutcome& a, const AxisOutcome& b) {
    if (a.smallOpening != b.smallOpening) return !a.smallOpening;
    return *a.cutHeight < *b.cutHeight - 1e-9;
  };
  for (const AxisOutcome& outcome : outcomes)
    if (outcome.cutHeight && (!best || better(outcome, *best))) best = &outcome;
  return best;
}

std::string percentText(double fraction) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g%%", 100 * fraction);
  return text;
}

// In: the guessed axis, why it failed, the other axes' outcomes. Out: the error for the user: that reason, and
// for the other axes where their cut would be or that none works, grouped by outcome.
Error guessedAxisFails(const std::string& guess, const Error& why, const std::vector<AxisOutcome>& outcomes) {
  std::vector<std::pair<std::string, std::vector<std::string>>> groups;
  for (const AxisOutcome& outcome : outcomes) {
    const std::string key = outcome.cutHeight ? percentText(*outcome.cutHeight) : "";
    auto same = std::find_if(groups.begin(), groups.end(), [&](const auto& group) { return group.first == key; });
    if (same == groups.end()) same = groups.insert(groups.end(), {key, {}});
    same->second.push_back(outcome.axis);
  }
  auto listed = [](const std::vector<std::string>& axes) {
    std::string text;
    for (std::size_t i = 0; i < axes.size(); ++i) text += (i == 0 ? "" : i + 1 == axes.size() ? " or " : ", ") + axes[i];
    return text;
  };
  std::string message = "no cut works with the guessed up axis " + guess + ": " + reasonOf(why) +
                        "; the model was not turned onto another axis: choose the up axis (Up in the Model panel, "
                        "--up on the command line)";
  for (const auto& [height, axes] : groups)
    if (!height.empty()) message += "; with " + listed(axes) + " the automatic cut is at " + height;
  for (const auto& [height, axes] : groups)
    if (height.empty()) message += "; no cut works with " + listed(axes) + " either";
  return cannotBuild(message);
}

}  // namespace

void Pipeline::setModel(std::string name, std::vector<std::uint8_t> bytes, SidecarLoader sidecars) {
  *this = Pipeline();
  name_ = std::move(name);
  bytes_ = std::move(bytes);
  sidecars_ = std::move(sidecars);
}

Result<std::shared_ptr<const Design>> Pipeline::run(const DesignParams& params, const ProgressCallback& progress) {
  auto design = std::make_shared<Design>();
  design->modelName = name_;
  design->params = params;
  const nlohmann::json all = paramsToJson(params);

  // Runs one stage unless its cached result was made from the same key (upstream key + its parameters).
  // Returns the error of the stage, if any; on success `cache.value` holds the result.
  std::string key = name_ + "#" + std::to_string(bytes_.size());
  double fraction = 0;
  auto stage = [&](const char* stageName, double weight, const std::string& parameters, auto& cache,
                   auto compute) -> std::optional<Error> {
    key += "|" + std::string(stageName) + ":" + parameters;
    if (progress && !progress(stageName, fraction)) return cancelled();
    auto start = std::chrono::steady_clock::now();
    bool cached = cache.value && cache.key == key;
    if (!cached) {
      auto result = compute();
      if (!result) {
        cache = {};
        return result.error();
      }
      cache.key = key;
      cache.value = std::make_shared<std::decay_t<decltype(*cache.value)>>(std::move(result.value()));
    }
    design->timings.push_back({stageName, cached ? 0.0 : millisecondsSince(start), cached});
    fraction += weight;
    return std::nullopt;
  };

  if (auto error = stage("read", 0.05, "", raw_, [&]() { return readModel(name_, bytes_, sidecars_); })) return *error;
  if (auto error = stage("intake", 0.05, nlohmann::json{params.intake.weldTolerance, params.intake.keepLargestComponent}.dump(),
                         intake_, [&]() -> Result<IntakeResult> {
                           auto result = intake(*raw_.value, params.intake);
                           if (!result) return result.error();
                           if (auto problem = checkDesignable(result->report)) return *problem;
                           return result;
                         }))
    return *error;
  design->intake = *intake_.value;
  // The up axis: the user's, or with auto the intake's guess. A model that stands clearly on one side (or a
  // glTF, +y by its specification) is not tipped over when no cut works that way up: a coin lying flat stood
  // on its edge made a 5.8 m lantern that cannot fly, a flat torus a wedge cut at 78%. The error then says why
  // and what each other axis would give, and the user chooses. Only a guess the shape did not decide (a knot:
  // the format's habit) gives way, with a note, to the axis whose automatic cut keeps the most of the model.
  // A user who gave the axis is not told it was guessed.
  const IntakeReport& intakeReport = intake_.value->report;
  const bool upGuessed = params.prepare.up == "auto";
  auto dropGuessNote = [&]() {
    std::vector<std::string>& notes = design->intake.report.warnings;
    notes.erase(std::remove(notes.begin(), notes.end(), intakeReport.upGuessNote), notes.end());
  };
  if (!upGuessed) dropGuessNote();
  const std::string keyBeforeShape = key;
  const size_t timingsBeforeShape = design->timings.size();
  const double fractionBeforeShape = fraction;
  auto prepareAndCut = [&](const std::string& up) {
    key = keyBeforeShape;
    design->timings.resize(timingsBeforeShape);
    fraction = fractionBeforeShape;
    PrepareParams prepareParams = params.prepare;
    prepareParams.up = up;
    auto error = stage("prepare", 0.15, nlohmann::json{prepareParams.up, all["resolution"]}.dump(), prepared_,
                       [&]() { return prepareMesh(intake_.value->mesh, prepareParams); });
    if (!error)
      error = stage("cut", 0.1, nlohmann::json{all["cut"], all["tilt"]}.dump(), cut_,
                    [&]() { return cutOpen(prepared_.value->mesh, params.cut); });
    return error;
  };
  design->upAxis = upGuessed ? intakeReport.upGuess : params.prepare.up;
  std::string axisNote;
  if (auto error = prepareAndCut(design->upAxis)) {
    const bool automaticCut = !params.cut.heightFraction;
    if (!upGuessed || error->kind != Error::Kind::CannotBuild || !automaticCut) return *error;
    const std::vector<AxisOutcome> outcomes = otherAxes(intake_.value->mesh, params, design->upAxis);
    const AxisOutcome* best = lowestCut(outcomes);
    if (intakeReport.upGuessBasis != "convention" || !best) return guessedAxisFails(design->upAxis, *error, outcomes);
    axisNote = "no cut works with the guessed up axis " + design->upAxis + " (" + reasonOf(*error) +
               "), and the model does not stand clearly on one side, so it stands on " + best->axis +
               ", where the automatic cut (at " + percentText(*best->cutHeight) +
               ") keeps the most of it" + (best->smallOpening ? "" : " over an opening wide enough for the flame") +
               "; choose another up axis (Up in the Model panel, --up on the command line)";
    design->upAxis = best->axis;
    dropGuessNote();  // the note above says what was guessed and why it was not kept
    if (auto again = prepareAndCut(design->upAxis)) return *again;
  }
  design->prepared = *prepared_.value;
  design->cut = *cut_.value;
  if (auto error = stage("ring", 0.02, params.ring.fixedRadius ? std::to_string(*params.ring.fixedRadius) : "fit", ring_,
                         [&]() { return fitRing(cut_.value->surface, cut_.value->opening, params.ring); }))
    return *error;
  design->ring = *ring_.value;
  if (auto error = stage("fairing", 0.3,
                         nlohmann::json{all["smoothing"], all["featureAngle"], all["volumeToArea"], all["maxDistance"]}.dump(),
                         fairing_, [&]() {
                           return fairSurface(cut_.value->surface, cut_.value->opening, *ring_.value, params.fairing);
                         }))
    return *error;
  design->fairing = *fairing_.value;
  if (auto error = stage("physics", 0.02, toJson(params.materials).dump() + all["height"].dump(), flight_,
                         [&]() -> Result<Flight> {
                           // A lantern needs height: a shape far wider than tall (the cut kept a stray shell,
                           // the ring then spread it out) would be a disc of paper metres across.
                           const BoundingBox box = boundingBox(fairing_.value->surface);
                           const double width = std::max(box.extent().x(), box.extent().y()), tall = box.extent().z();
                           if (!(tall > 0) || width > kFlattestShape * tall)
                             return cannotBuild("the shape above the cut is a flat sliver, " +
                                                std::to_string(std::lround(width / std::max(tall, 1e-300))) +
                                                " times as wide as it is tall: no lantern can be made of it; try a lower "
                                                "cut, another up axis, or check the model for stray parts");
                           FlightParams flightParams;
                           flightParams.materials = params.materials;
                           if (params.heightMm) flightParams.fixedHeight = *params.heightMm / 1000.0;
                           return analyseFlight(measureShape(fairing_.value->surface, ring_.value->centre, ring_.value->radius), flightParams);
                         }))
    return *error;
  design->flight = *flight_.value;

  // The developable pieces at the final size: the tolerance is in millimetres of the real lantern.
  const double scale = design->flight.scale;
  const PaperSize sheet = sheetOf(params);
  StripParams stripParams;
  auto mode = stripModeOf(params.strips);
  if (!mode) return mode.error();
  stripParams.mode = *mode;
  stripParams.tolerance = params.toleranceMm / 1000;
  stripParams.pieceBudget = params.pieces;
  // The pattern's parameters: the pieces are sized to the room the packer will give them.
  LayoutParams layoutParams;
  layoutParams.sheetWidth = sheet.widthMm / 1000;
  layoutParams.sheetHeight = sheet.heightMm / 1000;
  layoutParams.sheetMargin = params.materials.sheetMarginMm / 1000;
  layoutParams.printMode = params.printMode;
  layoutParams.pageWidth = params.page.widthMm / 1000;
  layoutParams.pageHeight = params.page.heightMm / 1000;
  layoutParams.tabWidth = params.tabMm / 1000;
  layoutParams.modelName = name_;
  auto printMode = printModeOf(layoutParams);
  if (!printMode) return printMode.error();
  // Each piece's outline fits the room layout keeps for it with its tabs (inside the margins, above a direct
  // page's legend, less the widest tabs and a packing cell): the pieces stage's whole sheet, margins and
  // tabs already taken off.
  auto pieceRoom = pieceRoomOnSheet(layoutParams);
  if (!pieceRoom) return pieceRoom.error();
  stripParams.sheetWidth = pieceRoom->x();
  stripParams.sheetHeight = pieceRoom->y();
  stripParams.sheetMargin = 0;
  stripParams.tabWidth = 0;
  stripParams.featureAngle = params.fairing.featureAngle;
  if (auto error = stage("pieces", 0.25,
                         nlohmann::json{all["tolerance"], all["pieces"], all["strips"], pieceRoom->x(), pieceRoom->y()}.dump(),
                         pieces_, [&]() {
                           return developablePieces(scaled(fairing_.value->surface, scale), fairing_.value->opening,
                                                    fairing_.value->featureEdge, stripParams);
                         }))
    return *error;
  design->pieces = *pieces_.value;

  // Physics again, on the paper actually built (its area, seams and volume), at the chosen size.
  if (auto error = stage("physics-built", 0.01, "", builtFlight_, [&]() -> Result<Flight> {
        auto built = measurePieces(pieces_.value->pieces, ring_.value->centre * scale, ring_.value->radius * scale, scale);
        if (!built) return built.error();
        FlightParams flightParams;
        flightParams.materials = params.materials;
        flightParams.fixedHeight = design->flight.heightM;
        return analyseFlight(*built, flightParams);
      }))
    return *error;
  design->builtFlight = *builtFlight_.value;

  // The printable pattern: tabs, labels, folds, sheets and pages.
  // Packing depends on the page only through the print mode (direct sheets keep room for the legend), so a
  // new page size that keeps the mode re-runs the pages alone.
  if (auto error = stage("layout", 0.04,
                         nlohmann::json{sheet.widthMm, sheet.heightMm, params.materials.sheetMarginMm, *printMode,
                                        all["tabMm"]}.dump(),
                         sheets_, [&]() { return layoutSheets(pieces_.value->pieces, layoutParams); }))
    return *error;
  if (auto error = stage("pages", 0.01, nlohmann::json{all["page"], all["print"]}.dump(), pattern_,
                         [&]() { return paginatePattern(*sheets_.value, layoutParams); }))
    return *error;
  design->pattern = *pattern_.value;
  for (const std::string& warning : design->intake.report.warnings) design->warnings.push_back(warning);
  if (!axisNote.empty()) design->warnings.push_back(axisNote);
  for (const std::string& warning : design->cut.warnings) design->warnings.push_back(warning);
  for (const std::string& warning : design->ring.warnings) design->warnings.push_back(warning);
  for (const std::string& warning : design->fairing.warnings) design->warnings.push_back(warning);
  if (progress) progress("done", 1.0);
  return std::shared_ptr<const Design>(design);
}

nlohmann::json reportJson(const Design& design) {
  nlohmann::json report;
  report["model"] = design.modelName;
  report["version"] = SKY_VERSION;
  report["parameters"] = paramsToJson(design.params);
  report["input"] = toJson(design.intake.report);
  report["up_axis"] = design.upAxis;
  report["working_resolution"] = toJson(design.prepared);
  report["cut"] = toJson(design.cut);
  // Beside each plane the search looked at, what refused it (cut.h); and the handles the kept part has.
  nlohmann::json& tried = report["cut"]["tried"];
  for (std::size_t i = 0; i < design.cut.triedRefusals.size() && i < tried.size(); ++i)
    if (!design.cut.triedRefusals[i].empty()) tried[i]["refused"] = design.cut.triedRefusals[i];
  report["cut"]["handles"] = design.cut.handles;
  nlohmann::json ring = toJson(design.ring);
  double s = design.flight.scale;
  ring["final_size"] = {{"centre_mm", {design.ring.centre.x() * s * 1000, design.ring.centre.y() * s * 1000,
                                       design.ring.centre.z() * s * 1000}},
                        {"radius_mm", design.ring.radius * s * 1000},
                        {"diameter_mm", 2 * design.ring.radius * s * 1000},
                        {"circumference_mm", design.ring.circumference * s * 1000}};
  report["ring"] = ring;
  report["shape"] = toJson(design.fairing);
  report["physics"] = toJson(design.builtFlight);
  report["physics"]["from"] = "the paper pieces as built";
  report["physics_optimized_surface"] = toJson(design.flight);
  report["approximation"] = toJson(design.pieces);
  const Pattern& pattern = design.pattern;
  report["pattern"] = {{"print_mode", pattern.printMode},
                       {"sheets", pattern.sheetCount},
                       {"sheet_mm", {pattern.sheetWidth * 1000, pattern.sheetHeight * 1000}},
                       {"sheet_margin_mm", pattern.sheetMargin * 1000},
                       {"pages", pattern.pages.size()},
                       {"pdf_pages", pattern.pages.size() + 1},
                       {"page_mm", {pattern.pageWidth * 1000, pattern.pageHeight * 1000}},
                       {"tiles_per_sheet", {pattern.tileRows, pattern.tileColumns}},
                       {"seam_tabs", pattern.seamTabCount},
                       {"ring_tabs", pattern.ringTabCount},
                       {"seams", pattern.seamCount},
                       {"seams_with_tabs", pattern.seamsWithTabs},
                       {"seams_with_glue_strips_only", pattern.seamsWithGlueStripsOnly},
                       {"unglued_seams", pattern.ungluedSeams},
                       {"seams_left_whole", pattern.seamsLeftWhole},
                       {"slit_left_whole_mm", pattern.wholeSlitLength * 1000},
                       {"glue_strips", pattern.glueStrips.size()},
                       {"folds", pattern.foldCount},
                       {"paper_area_m2", pattern.paperArea},
                       {"sheet_fill", pattern.sheetFill},
                       {"build_order", pattern.buildOrder}};
  report["warnings"] = design.warnings;
  nlohmann::json timings = nlohmann::json::object();
  double total = 0;
  for (const StageTiming& timing : design.timings) {
    timings[timing.stage + "_ms"] = timing.milliseconds;
    total += timing.milliseconds;
  }
  timings["total_ms"] = total;
  report["timings"] = timings;
  return report;
}

std::vector<std::string> designFileNames(const Design& design) {
  std::vector<std::string> names = {"report.json", "optimized.obj", "lantern.obj", "pattern.json", "pattern.pdf"};
  for (int sheet = 1; sheet <= design.pattern.sheetCount; ++sheet) names.push_back("sheet-" + std::to_string(sheet) + ".svg");
  names.push_back("pattern.dxf");
  return names;
}

Result<OutputFile> designFile(const Design& design, const std::string& name) {
  if (name == "report.json") {
    return OutputFile{name, bytesOf(reportJson(design).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n")};
  }
  if (name == "optimized.obj") {
    return OutputFile{name, bytesOf(writeObj(finalSizeMillimetres(design.fairing.surface, design.flight.scale), "optimized"))};
  }
  if (name == "lantern.obj") {
    std::vector<std::pair<std::string, Mesh>> objects;
    for (const Piece& piece : design.pieces.pieces.pieces) objects.push_back({piece.name, Mesh{piece.positions3d, piece.triangles}});
    return OutputFile{name, bytesOf(writeObjObjects(objects, 1000.0))};
  }
  if (name == "pattern.json") {
    nlohmann::json pattern = patternJson(design.pattern);
    pattern["print"]["guide_pages"] = 1;  // the PDF opens with the assembly guide, then the pattern pages
    return OutputFile{name, bytesOf(pattern.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n")};
  }
  if (name == "pattern.pdf") {
    auto pdf = writePdf(design.pattern, guideOf(design));
    if (!pdf) return pdf.error();
    return OutputFile{name, std::move(*pdf)};
  }
  if (name == "pattern.dxf") return OutputFile{name, bytesOf(writeDxf(design.pattern))};
  const std::string prefix = "sheet-", suffix = ".svg";
  if (name.size() > prefix.size() + suffix.size() && name.compare(0, prefix.size(), prefix) == 0 &&
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
    const std::string number = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
    const bool digits = std::all_of(number.begin(), number.end(), [](char c) { return c >= '0' && c <= '9'; });
    const int sheet = digits && number.size() < 6 ? std::stoi(number) : 0;
    if (sheet >= 1 && sheet <= design.pattern.sheetCount) {
      return OutputFile{name, bytesOf(writeSheetSvg(design.pattern, sheet - 1))};
    }
  }
  return badArgument("there is no output file \"" + name + "\"; the design has report.json, optimized.obj, "
                     "lantern.obj, pattern.json, pattern.pdf, pattern.dxf and sheet-1.svg … sheet-" +
                     std::to_string(design.pattern.sheetCount) + ".svg");
}

Result<std::vector<OutputFile>> designFiles(const Design& design) {
  std::vector<OutputFile> files;
  for (const std::string& name : designFileNames(design)) {
    auto file = designFile(design, name);
    if (!file) return file.error();
    files.push_back(std::move(*file));
  }
  return files;
}

}  // namespace sky
