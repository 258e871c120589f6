// Building, encoding and decoding the scene of a design (see design_scene.h).
#include "wasm_bindings/design_scene.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/pipeline.h"

namespace sky::web {
namespace {

using nlohmann::json;

SceneMesh sceneMesh(const Mesh& mesh, double divideBy = 1.0) {
  SceneMesh out;
  out.positions.reserve(mesh.positions.size() * 3);
  for (const Vec3& position : mesh.positions)
    for (int axis = 0; axis < 3; ++axis) out.positions.push_back(static_cast<float>(position[axis] / divideBy));
  out.triangles.reserve(mesh.triangles.size() * 3);
  for (const Triangle& triangle : mesh.triangles)
    for (int corner : triangle) out.triangles.push_back(corner);
  return out;
}

json vec3(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

void addSegment(std::vector<float>& segments, int sheet, SegmentKind kind, const Vec2& from, const Vec2& to) {
  segments.insert(segments.end(), {static_cast<float>(sheet), static_cast<float>(kind), static_cast<float>(from.x() * 1000),
                                   static_cast<float>(from.y() * 1000), static_cast<float>(to.x() * 1000),
                                   static_cast<float>(to.y() * 1000)});
}

void addPolyline(std::vector<float>& segments, int sheet, SegmentKind kind, const Polygon2& points, bool closed) {
  if (points.size() < 2) return;
  for (size_t i = 0; i + 1 < points.size(); ++i) addSegment(segments, sheet, kind, points[i], points[i + 1]);
  if (closed) addSegment(segments, sheet, kind, points.back(), points.front());
}

SegmentKind foldKind(FoldKind kind) {
  switch (kind) {
    case FoldKind::Mountain: return SegmentKind::Mountain;
    case FoldKind::Valley: return SegmentKind::Valley;
    case FoldKind::Tab: return SegmentKind::TabFold;
  }
  return SegmentKind::Valley;
}

// The flattened pieces side by side in rows about as wide as they are tall together, 10 mm apart.
void packFlatPieces(const PieceSet& set, DesignScene& scene) {
  double totalArea = 0;
  std::vector<std::pair<Vec2, Vec2>> boxes;
  for (const Piece& piece : set.pieces) {
    Vec2 low(1e30, 1e30), high(-1e30, -1e30);
    for (const Vec2& p : piece.positions2d) {
      low = low.cwiseMin(p * 1000);
      high = high.cwiseMax(p * 1000);
    }
    if (piece.positions2d.empty()) low = high = Vec2::Zero();
    boxes.push_back({low, high});
    totalArea += (high - low).prod();
  }
  const double gap = 10;
  const double rowWidth = std::max(1.4 * std::sqrt(totalArea), 1.0);
  double x = 0, y = 0, rowHeight = 0, widest = 0;
  for (size_t index = 0; index < set.pieces.size(); ++index) {
    const Piece& piece = set.pieces[index];
    const Vec2 size = boxes[index].second - boxes[index].first;
    if (x > 0 && x + size.x() > rowWidth) {
      x = 0;
      y += rowHeight + gap;
      rowHeight = 0;
    }
    // The piece's frame is y up; the view is y down like the sheets, so it is mirrored the way layout does.
    const Vec2 origin(x - boxes[index].first.x(), y + boxes[index].second.y());
    for (const Triangle& triangle : piece.triangles) {
      for (int corner : triangle) {
        const Vec2 p = piece.positions2d[corner] * 1000;
        scene.flatTriangles.push_back(static_cast<float>(origin.x() + p.x()));
        scene.flatTriangles.push_back(static_cast<float>(origin.y() - p.y()));
      }
      scene.flatPiece.push_back(static_cast<std::int32_t>(index));
    }
    x += size.x() + gap;
    rowHeight = std::max(rowHeight, size.y());
    widest = std::max(widest, x - gap);
  }
  scene.flatWidthMm = static_cast<float>(widest);
  scene.flatHeightMm = static_cast<float>(y + rowHeight);
}

json flightJson(const Design& design) {
  const Flight& flight = design.builtFlight.heightM > 0 ? design.builtFlight : design.flight;
  json out;
  out["verdict"] = flight.verdict;
  out["flies"] = flight.flies;
  out["heat_balance_flies"] = flight.fliesWithHeatBalance;
  out["lift_g"] = flight.liftG;
  out["weight_g"] = flight.weightG;
  out["height_m"] = flight.heightM;
  out["spare_lift"] = flight.spareLift;
  out["optimal_height_m"] = flight.optimalScale ? json(*flight.optimalScale * flight.unitShape.height) : json(nullptr);
  out["flyable_m"] = flight.flyableHeightRangeM
                         ? json::array({flight.flyableHeightRangeM->first, flight.flyableHeightRangeM->second})
                         : json(nullptr);
  double top = 2.0 * std::max(flight.heightM, 0.1);
  if (flight.flyableHeightRangeM) top = std::max(top, 1.25 * flight.flyableHeightRangeM->second);
  FlightParams params;
  params.materials = flight.materials;
  json curve = json::array();
  if (flight.unitShape.volume > 0)
    for (const auto& row : liftWeightCurve(flight.unitShape, params, 0.05, top, 80)) curve.push_back({row[0], row[1], row[2]});
  out["curve"] = curve;
  return out;
}

// The array table of the encoding: name, element type and the bytes.
struct Array {
  std::string name;
  std::string type;  // "f32" | "i32" | "u8"
  const void* data;
  std::size_t count;
  std::size_t elementSize = 4;
};

// Every array starts on a 4-byte boundary, so the page can view f32 and i32 arrays in place.
std::size_t paddedSize(const Array& array) { return (array.count * array.elementSize + 3) / 4 * 4; }

template <class T>
bool readArray(const json& table, const std::vector<std::uint8_t>& bytes, std::size_t base, const char* name,
               std::vector<T>& out) {
  if (!table.contains(name)) return true;
  const json& entry = table[name];
  const std::size_t offset = entry.value("offset", std::size_t{0});
  const std::size_t count = entry.value("count", std::size_t{0});
  if (base + offset + count * sizeof(T) > bytes.size()) return false;
  out.resize(count);
  if (count) std::memcpy(out.data(), bytes.data() + base + offset, count * sizeof(T));
  return true;
}

}  // namespace

std::vector<float> pieceBorderEnds(const SceneMesh& mesh, const std::vector<std::int32_t>& pieceOfTriangle) {
  struct HalfEdge {
    std::uint64_t key;
    int piece;
  };
  std::vector<HalfEdge> halfEdges;
  halfEdges.reserve(mesh.triangles.size());
  for (int t = 0; t < mesh.triangleCount(); ++t) {
    const int piece = t < static_cast<int>(pieceOfTriangle.size()) ? pieceOfTriangle[t] : -1;
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = static_cast<std::uint32_t>(mesh.triangles[3 * t + k]);
      std::uint32_t b = static_cast<std::uint32_t>(mesh.triangles[3 * t + (k + 1) % 3]);
      if (a > b) std::swap(a, b);
      halfEdges.push_back({(std::uint64_t{a} << 32) | b, piece});
    }
  }
  std::sort(halfEdges.begin(), halfEdges.end(), [](const HalfEdge& x, const HalfEdge& y) { return x.key < y.key; });
  std::vector<float> ends;
  for (size_t first = 0; first < halfEdges.size();) {
    size_t last = first + 1;
    bool border = false;
    while (last < halfEdges.size() && halfEdges[last].key == halfEdges[first].key) {
      if (halfEdges[last].piece != halfEdges[first].piece && halfEdges[last].piece >= 0 && halfEdges[first].piece >= 0)
        border = true;
      ++last;
    }
    if (last - first == 1) border = true;
    const std::uint32_t from = static_cast<std::uint32_t>(halfEdges[first].key >> 32);
    const std::uint32_t to = static_cast<std::uint32_t>(halfEdges[first].key & 0xffffffffu);
    if (border && std::max(from, to) < static_cast<std::uint32_t>(mesh.vertexCount())) {
      for (const std::uint32_t vertex : {from, to})
        ends.insert(ends.end(), {mesh.positions[3 * vertex], mesh.positions[3 * vertex + 1], mesh.positions[3 * vertex + 2],
                                 0.12f, 0.1f, 0.1f});
    }
    first = last;
  }
  return ends;
}

DesignScene sceneOfDesign(const Design& design) {
  DesignScene scene;
  const double scale = design.flight.scale > 0 ? design.flight.scale : 1.0;
  scene.input = sceneMesh(design.prepared.mesh);
  scene.cut = sceneMesh(design.cut.surface);
  scene.optimized = sceneMesh(design.fairing.surface);
  scene.distanceMm.reserve(design.fairing.vertexDistance.size());
  float largest = 0;
  for (double distance : design.fairing.vertexDistance) {
    scene.distanceMm.push_back(static_cast<float>(distance * scale * 1000));
    largest = std::max(largest, scene.distanceMm.back());
  }
  scene.developable = sceneMesh(design.pieces.developable, scale);
  scene.pieceOfTriangle.assign(design.pieces.pieceOfTriangle.begin(), design.pieces.pieceOfTriangle.end());
  scene.seamEnds = pieceBorderEnds(scene.developable, scene.pieceOfTriangle);

  const PieceSet& set = design.pieces.pieces;
  for (const Piece& piece : set.pieces) {
    ScenePiece info;
    info.name = piece.name;
    Vec2 low(1e30, 1e30), high(-1e30, -1e30);
    for (const Vec2& p : piece.positions2d) {
      low = low.cwiseMin(p);
      high = high.cwiseMax(p);
    }
    if (!piece.positions2d.empty()) {
      info.widthMm = (high.x() - low.x()) * 1000;
      info.heightMm = (high.y() - low.y()) * 1000;
    }
    for (const Triangle& t : piece.triangles) {
      const Vec2 a = piece.positions2d[t[1]] - piece.positions2d[t[0]];
      const Vec2 b = piece.positions2d[t[2]] - piece.positions2d[t[0]];
      info.areaM2 += 0.5 * std::abs(a.x() * b.y() - a.y() * b.x());
    }
    scene.pieces.push_back(info);
  }
  packFlatPieces(set, scene);

  const Pattern& pattern = design.pattern;
  for (const PatternPiece& placed : pattern.pieces) {
    const std::int32_t first = static_cast<std::int32_t>(scene.paper.vertexCount());
    scene.paperPieceStart.push_back(first);
    for (size_t vertex = 0; vertex < placed.positions3d.size() && vertex < placed.positions2d.size(); ++vertex) {
      for (int axis = 0; axis < 3; ++axis) scene.paper.positions.push_back(static_cast<float>(placed.positions3d[vertex][axis] / scale));
      scene.paperSheetMm.push_back(static_cast<float>(placed.positions2d[vertex].x() * 1000));
      scene.paperSheetMm.push_back(static_cast<float>(placed.positions2d[vertex].y() * 1000));
      scene.paperSheet.push_back(placed.sheet);
    }
    const int count = static_cast<int>(std::min(placed.positions3d.size(), placed.positions2d.size()));
    for (const Triangle& triangle : placed.triangles) {
      if (std::max({triangle[0], triangle[1], triangle[2]}) >= count) continue;
      for (int corner : triangle) scene.paper.triangles.push_back(first + corner);
    }
    if (placed.piece >= 0 && placed.piece < static_cast<int>(scene.pieces.size())) scene.pieces[placed.piece].sheet = placed.sheet;
    for (const Polygon2& cut : placed.cut) addPolyline(scene.patternSegments, placed.sheet, SegmentKind::Cut, cut, true);
    for (const FoldLine& fold : placed.folds)
      addSegment(scene.patternSegments, placed.sheet, foldKind(fold.kind), fold.from, fold.to);
    for (const Polygon2& mark : placed.marks) addPolyline(scene.patternSegments, placed.sheet, SegmentKind::Mark, mark, false);
    for (const Label& label : placed.labels)
      scene.labels.push_back({label.text, placed.sheet, static_cast<float>(label.position.x() * 1000),
                              static_cast<float>(label.position.y() * 1000), static_cast<float>(label.height * 1000),
                              static_cast<float>(label.direction.x()), static_cast<float>(label.direction.y())});
  }
  scene.paperPieceStart.push_back(static_cast<std::int32_t>(scene.paper.vertexCount()));
  // Loose glue strips (for slits and seams with no room for a tab): cut outline, centre line, labels.
  for (const PatternGlueStrip& strip : pattern.glueStrips) {
    addPolyline(scene.patternSegments, strip.sheet, SegmentKind::Cut, strip.polygon, true);
    addPolyline(scene.patternSegments, strip.sheet, SegmentKind::TabFold, strip.centre, false);
    for (const Label& label : strip.labels)
      scene.labels.push_back({label.text, strip.sheet, static_cast<float>(label.position.x() * 1000),
                              static_cast<float>(label.position.y() * 1000), static_cast<float>(label.height * 1000),
                              static_cast<float>(label.direction.x()), static_cast<float>(label.direction.y())});
  }
  json pages = json::array();
  for (const Page& page : pattern.pages) {
    const Vec2 low = page.sheetOrigin;
    const Vec2 high = page.sheetOrigin + page.contentSize;
    if (pattern.printMode == "tiled")
      addPolyline(scene.patternSegments, page.sheet, SegmentKind::Page,
                  {low, Vec2(high.x(), low.y()), high, Vec2(low.x(), high.y())}, true);
    pages.push_back({{"number", page.number}, {"sheet", page.sheet}, {"tile", page.tileName},
                     {"rect_mm", {low.x() * 1000, low.y() * 1000, page.contentSize.x() * 1000, page.contentSize.y() * 1000}}});
  }

  json& header = scene.header;
  header["scale"] = scale;
  header["height_mm"] = design.flight.heightM * 1000;
  header["cut"] = {{"normal", vec3(design.cut.planeNormal)}, {"offset", design.cut.planeOffset},
                   {"height_fraction", design.cut.heightFraction}, {"automatic", design.cut.automatic},
                   {"lantern_radius", design.cut.lanternRadius}};
  header["ring"] = {{"centre", vec3(design.ring.centre)}, {"normal", vec3(design.ring.normal)}, {"radius", design.ring.radius}};
  header["distance_max_mm"] = largest;
  header["flight"] = flightJson(design);
  header["pattern"] = {{"sheet_mm", {pattern.sheetWidth * 1000, pattern.sheetHeight * 1000}},
                       {"margin_mm", pattern.sheetMargin * 1000},
                       {"sheets", pattern.sheetCount},
                       {"print_mode", pattern.printMode},
                       {"page_mm", {pattern.pageWidth * 1000, pattern.pageHeight * 1000}},
                       {"pages", pages}};
  header["approximation"] = {{"mode", design.pieces.modeUsed}, {"hausdorff_mm", design.pieces.hausdorff * 1000},
                             {"tolerance_mm", design.pieces.tolerance * 1000}, {"max_strain", design.pieces.maxStrain}};
  return scene;
}

std::vector<std::uint8_t> encodeScene(const DesignScene& scene) {
  json header = scene.header;
  json pieces = json::array();
  for (const ScenePiece& piece : scene.pieces)
    pieces.push_back({{"name", piece.name}, {"area_m2", piece.areaM2}, {"size_mm", {piece.widthMm, piece.heightMm}},
                      {"sheet", piece.sheet}});
  header["pieces"] = pieces;
  // The labels as arrays: their texts one after another (UTF-8), where each ends, its sheet, and its place
  // (x, y, height, direction x, direction y).
  std::string labelText;
  std::vector<std::int32_t> labelTextEnd, labelSheet;
  std::vector<float> labelPlace;
  labelTextEnd.reserve(scene.labels.size());
  for (const SceneLabel& label : scene.labels) {
    labelText += label.text;
    labelTextEnd.push_back(static_cast<std::int32_t>(labelText.size()));
    labelSheet.push_back(label.sheet);
    labelPlace.insert(labelPlace.end(), {label.x, label.y, label.height, label.directionX, label.directionY});
  }
  header["flat_mm"] = {scene.flatWidthMm, scene.flatHeightMm};

  const std::vector<Array> arrays = {
      {"input.positions", "f32", scene.input.positions.data(), scene.input.positions.size()},
      {"input.triangles", "i32", scene.input.triangles.data(), scene.input.triangles.size()},
      {"cut.positions", "f32", scene.cut.positions.data(), scene.cut.positions.size()},
      {"cut.triangles", "i32", scene.cut.triangles.data(), scene.cut.triangles.size()},
      {"optimized.positions", "f32", scene.optimized.positions.data(), scene.optimized.positions.size()},
      {"optimized.triangles", "i32", scene.optimized.triangles.data(), scene.optimized.triangles.size()},
      {"distance", "f32", scene.distanceMm.data(), scene.distanceMm.size()},
      {"developable.positions", "f32", scene.developable.positions.data(), scene.developable.positions.size()},
      {"developable.triangles", "i32", scene.developable.triangles.data(), scene.developable.triangles.size()},
      {"pieceOfTriangle", "i32", scene.pieceOfTriangle.data(), scene.pieceOfTriangle.size()},
      {"paper.positions", "f32", scene.paper.positions.data(), scene.paper.positions.size()},
      {"paper.triangles", "i32", scene.paper.triangles.data(), scene.paper.triangles.size()},
      {"paperSheetMm", "f32", scene.paperSheetMm.data(), scene.paperSheetMm.size()},
      {"paperSheet", "i32", scene.paperSheet.data(), scene.paperSheet.size()},
      {"paperPieceStart", "i32", scene.paperPieceStart.data(), scene.paperPieceStart.size()},
      {"flatTriangles", "f32", scene.flatTriangles.data(), scene.flatTriangles.size()},
      {"flatPiece", "i32", scene.flatPiece.data(), scene.flatPiece.size()},
      {"patternSegments", "f32", scene.patternSegments.data(), scene.patternSegments.size()},
      {"seamEnds", "f32", scene.seamEnds.data(), scene.seamEnds.size()},
      {"labelTextEnd", "i32", labelTextEnd.data(), labelTextEnd.size()},
      {"labelSheet", "i32", labelSheet.data(), labelSheet.size()},
      {"labelPlace", "f32", labelPlace.data(), labelPlace.size()},
      {"labelText", "u8", labelText.data(), labelText.size(), 1},
  };
  json table = json::object();
  std::size_t offset = 0;
  for (const Array& array : arrays) {
    table[array.name] = {{"type", array.type}, {"offset", offset}, {"count", array.count}};
    offset += paddedSize(array);
  }
  header["arrays"] = table;
  std::string text = header.dump(-1, ' ', false, json::error_handler_t::replace);
  while ((4 + text.size()) % 4 != 0) text.push_back(' ');
  std::vector<std::uint8_t> bytes(4 + text.size() + offset);
  const std::uint32_t length = static_cast<std::uint32_t>(text.size());
  for (int i = 0; i < 4; ++i) bytes[i] = static_cast<std::uint8_t>(length >> (8 * i));
  std::memcpy(bytes.data() + 4, text.data(), text.size());
  std::size_t at = 4 + text.size();
  for (const Array& array : arrays) {
    if (array.count) std::memcpy(bytes.data() + at, array.data, array.count * array.elementSize);
    at += paddedSize(array);
  }
  return bytes;
}

Result<DesignScene> decodeScene(const std::vector<std::uint8_t>& bytes) {
  const Error broken = invalidInput("the design sent by the worker is damaged; reload the page");
  if (bytes.size() < 4) return broken;
  const std::uint32_t length = bytes[0] | (bytes[1] << 8) | (bytes[2] << 16) | (std::uint32_t(bytes[3]) << 24);
  if (4 + std::size_t{length} > bytes.size()) return broken;
  DesignScene scene;
  scene.header = json::parse(bytes.begin() + 4, bytes.begin() + 4 + length, nullptr, false);
  if (scene.header.is_discarded() || !scene.header.contains("arrays")) return broken;
  const json& table = scene.header["arrays"];
  const std::size_t base = 4 + length;
  const bool ok = readArray(table, bytes, base, "input.positions", scene.input.positions) &&
                  readArray(table, bytes, base, "input.triangles", scene.input.triangles) &&
                  readArray(table, bytes, base, "cut.positions", scene.cut.positions) &&
                  readArray(table, bytes, base, "cut.triangles", scene.cut.triangles) &&
                  readArray(table, bytes, base, "optimized.positions", scene.optimized.positions) &&
                  readArray(table, bytes, base, "optimized.triangles", scene.optimized.triangles) &&
                  readArray(table, bytes, base, "distance", scene.distanceMm) &&
                  readArray(table, bytes, base, "developable.positions", scene.developable.positions) &&
                  readArray(table, bytes, base, "developable.triangles", scene.developable.triangles) &&
                  readArray(table, bytes, base, "pieceOfTriangle", scene.pieceOfTriangle) &&
                  readArray(table, bytes, base, "paper.positions", scene.paper.positions) &&
                  readArray(table, bytes, base, "paper.triangles", scene.paper.triangles) &&
                  readArray(table, bytes, base, "paperSheetMm", scene.paperSheetMm) &&
                  readArray(table, bytes, base, "paperSheet", scene.paperSheet) &&
                  readArray(table, bytes, base, "paperPieceStart", scene.paperPieceStart) &&
                  readArray(table, bytes, base, "flatTriangles", scene.flatTriangles) &&
                  readArray(table, bytes, base, "flatPiece", scene.flatPiece) &&
                  readArray(table, bytes, base, "patternSegments", scene.patternSegments) &&
                  readArray(table, bytes, base, "seamEnds", scene.seamEnds);
  std::vector<std::int32_t> labelTextEnd, labelSheet;
  std::vector<float> labelPlace;
  std::vector<std::uint8_t> labelText;
  if (!ok || !readArray(table, bytes, base, "labelTextEnd", labelTextEnd) ||
      !readArray(table, bytes, base, "labelSheet", labelSheet) || !readArray(table, bytes, base, "labelPlace", labelPlace) ||
      !readArray(table, bytes, base, "labelText", labelText))
    return broken;
  if (labelSheet.size() != labelTextEnd.size() || labelPlace.size() != 5 * labelTextEnd.size()) return broken;
  scene.labels.resize(labelTextEnd.size());
  for (size_t l = 0, start = 0; l < labelTextEnd.size(); ++l) {
    const size_t end = static_cast<size_t>(labelTextEnd[l]);
    if (end < start || end > labelText.size()) return broken;
    SceneLabel& label = scene.labels[l];
    label.text.assign(reinterpret_cast<const char*>(labelText.data()) + start, end - start);
    label.sheet = labelSheet[l];
    label.x = labelPlace[5 * l];
    label.y = labelPlace[5 * l + 1];
    label.height = labelPlace[5 * l + 2];
    label.directionX = labelPlace[5 * l + 3];
    label.directionY = labelPlace[5 * l + 4];
    start = end;
  }
  // Read through a reference and then dropped from the header (the page's thread decodes this while the
  // design is shown: a copy costs more than the arrays).
  static const json none = json::array();
  const auto listOf = [&](const char* key) -> const json& {
    const auto found = scene.header.find(key);
    return found != scene.header.end() && found->is_array() ? *found : none;
  };
  const json& pieces = listOf("pieces");
  scene.pieces.reserve(pieces.size());
  for (const json& piece : pieces) {
    ScenePiece info;
    info.name = piece.value("name", "");
    info.areaM2 = piece.value("area_m2", 0.0);
    info.widthMm = piece["size_mm"][0].get<double>();
    info.heightMm = piece["size_mm"][1].get<double>();
    info.sheet = piece.value("sheet", -1);
    scene.pieces.push_back(info);
  }
  if (scene.header.contains("flat_mm")) {
    scene.flatWidthMm = scene.header["flat_mm"][0].get<float>();
    scene.flatHeightMm = scene.header["flat_mm"][1].get<float>();
  }
  scene.header.erase("pieces");
  scene.header.erase("arrays");
  return scene;
}

}  // namespace sky::web
