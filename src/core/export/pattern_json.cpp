#include "core/export/pattern_json.h"

#include <cmath>

namespace sky {
namespace {

// Millimetres rounded to the micrometre: exact enough for any cutter, short enough to read.
double mm(double metres) { return std::round(metres * 1e6) / 1e3; }

nlohmann::json points(const Polygon2& polygon) {
  nlohmann::json out = nlohmann::json::array();
  for (const Vec2& point : polygon) out.push_back({mm(point.x()), mm(point.y())});
  return out;
}

}  // namespace

// Inputs: the pattern. Output: the pattern.json document (see the header for the shape).
nlohmann::json patternJson(const Pattern& pattern) {
  nlohmann::json json;
  json["units"] = "mm";
  json["sheet"] = {{"width", mm(pattern.sheetWidth)}, {"height", mm(pattern.sheetHeight)}, {"margin", mm(pattern.sheetMargin)}};
  json["sheets"] = pattern.sheetCount;
  json["print"] = {{"mode", pattern.printMode},
                   {"page", {{"width", mm(pattern.pageWidth)}, {"height", mm(pattern.pageHeight)}, {"margin", mm(pattern.pageMargin)}}},
                   {"pages", static_cast<int>(pattern.pages.size())}};
  nlohmann::json pieces = nlohmann::json::array();
  const std::vector<PatternGlueStrip>& glueStrips = pattern.glueStrips;
  for (const PatternPiece& piece : pattern.pieces) {
    nlohmann::json entry;
    entry["id"] = piece.id;
    entry["sheet"] = piece.sheet + 1;
    nlohmann::json vertices3d = nlohmann::json::array();
    for (const Vec3& point : piece.positions3d) vertices3d.push_back({mm(point.x()), mm(point.y()), mm(point.z())});
    entry["vertices3d"] = std::move(vertices3d);
    entry["vertices2d"] = points(piece.positions2d);
    nlohmann::json triangles = nlohmann::json::array();
    for (const Triangle& triangle : piece.triangles) triangles.push_back({triangle[0], triangle[1], triangle[2]});
    entry["triangles"] = std::move(triangles);
    entry["outline"] = points(piece.outlinePolygon());
    nlohmann::json tabs = nlohmann::json::array();
    for (const PlacedTab& tab : piece.tabs) {
      tabs.push_back({{"edge", tab.outlineEdge}, {"edges", tab.edges}, {"seam", tab.seam}, {"polygon", points(tab.polygon)},
                      {"fold", points(tab.fold)}});
      // A slit's wedge kept as a flap on one side, cut along the other side only.
      if (tab.wedgeFill) tabs.back()["wedge_fill"] = true;
    }
    // DESIGN.md's pattern.json has no place for loose parts, so a glue strip is listed as a tab of the piece
    // whose edges it follows, flagged "glue_strip", with its own sheet (it is packed like a piece, possibly on
    // another sheet) and its centre line (the seam, on the strip) instead of a fold.
    for (const PatternGlueStrip& strip : glueStrips) {
      if (strip.piece != piece.piece) continue;
      tabs.push_back({{"edge", strip.edges.empty() ? -1 : strip.edges.front()}, {"edges", strip.edges}, {"seam", strip.seam},
                      {"polygon", points(strip.polygon)}, {"glue_strip", true}, {"sheet", strip.sheet + 1},
                      {"centre", points(strip.centre)}});
    }
    entry["tabs"] = std::move(tabs);
    pieces.push_back(std::move(entry));
  }
  json["pieces"] = std::move(pieces);
  return json;
}

}  // namespace sky
