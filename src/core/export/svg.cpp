#include "core/export/svg.h"

#include "core/export/decimal.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace sky {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string number(double value) {
  std::string text;
  appendDecimal(text, value, 3, true);
  return text;
}

std::string mm(double metres) { return number(metres * 1000); }

std::string escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string pathData(const Polygon2& points, bool closed) {
  std::string data;
  data.reserve(points.size() * 18);
  for (std::size_t i = 0; i < points.size(); ++i) {
    data += i == 0 ? "M" : " L";
    appendDecimal(data, points[i].x() * 1000, 3, true);
    data += ' ';
    appendDecimal(data, points[i].y() * 1000, 3, true);
  }
  if (closed) data += " Z";
  return data;
}

void addLine(std::string& out, const Vec2& from, const Vec2& to) {
  out += "<line x1=\"" + mm(from.x()) + "\" y1=\"" + mm(from.y()) + "\" x2=\"" + mm(to.x()) + "\" y2=\"" +
         mm(to.y()) + "\"/>\n";
}

void addText(std::string& out, const Label& label) {
  const double degrees = std::atan2(label.direction.y(), label.direction.x()) * 180 / kPi;
  const std::string x = mm(label.position.x()), y = mm(label.position.y());
  out += "<text x=\"" + x + "\" y=\"" + y + "\" font-size=\"" + mm(label.height) + "\" dy=\"0.35em\"";
  if (std::abs(degrees) > 1e-6) out += " transform=\"rotate(" + number(degrees) + " " + x + " " + y + ")\"";
  out += ">" + escaped(label.text) + "</text>\n";
}

}  // namespace

// Inputs: the pattern. Output: one SVG per sheet. Method: every element of a piece goes to the group of its
// kind; the sheet's border and legend are in the label group, so a cutter can ignore them.
std::string writeSheetSvg(const Pattern& pattern, int sheet) {
  std::string cut, mountain, valley, tab, label;
  for (const PatternPiece& piece : pattern.pieces) {
    if (piece.sheet != sheet) continue;
    for (const Polygon2& line : piece.cut) cut += "<path d=\"" + pathData(line, true) + "\"/>\n";
    for (const PlacedTab& placed : piece.tabs) tab += "<path d=\"" + pathData(placed.polygon, true) + "\"/>\n";
    for (const FoldLine& fold : piece.folds) {
      // A tab folds away from the printed side, like a mountain fold.
      addLine(fold.kind == FoldKind::Valley ? valley : mountain, fold.from, fold.to);
    }
    for (const Label& text : piece.labels) addText(label, text);
    for (const Polygon2& mark : piece.marks) label += "<path fill=\"none\" d=\"" + pathData(mark, false) + "\"/>\n";
  }
  // A glue strip is cut out whole and is glue all over (tab grey); its centre line, where the two pieces'
  // edges meet, is a thin dotted guide in the label group.
  for (const PatternGlueStrip& strip : pattern.glueStrips) {
    if (strip.sheet != sheet) continue;
    cut += "<path d=\"" + pathData(strip.polygon, true) + "\"/>\n";
    tab += "<path d=\"" + pathData(strip.polygon, true) + "\"/>\n";
    label += "<path fill=\"none\" stroke-width=\"0.15\" stroke-dasharray=\"0.6 0.6\" d=\"" + pathData(strip.centre, false) + "\"/>\n";
    for (const Label& text : strip.labels) addText(label, text);
  }
  label += "<rect fill=\"none\" stroke=\"#bbb\" x=\"0\" y=\"0\" width=\"" + mm(pattern.sheetWidth) + "\" height=\"" +
           mm(pattern.sheetHeight) + "\"/>\n";
  Label legend;
  legend.text = (pattern.modelName.empty() ? std::string("sky lantern") : pattern.modelName) + " - sheet " +
                std::to_string(sheet + 1) + " of " + std::to_string(pattern.sheetCount);
  legend.height = 0.004;
  legend.position = Vec2(pattern.sheetWidth / 2, pattern.sheetHeight - pattern.sheetMargin / 2);
  addText(label, legend);

  std::string svg;
  svg += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + mm(pattern.sheetWidth) +
         "mm\" height=\"" + mm(pattern.sheetHeight) + "mm\" viewBox=\"0 0 " + mm(pattern.sheetWidth) + " " +
         mm(pattern.sheetHeight) + "\">\n";
  svg += "<title>" + escaped(legend.text) + "</title>\n";
  svg += "<g id=\"tab\" fill=\"#e6e6e6\" stroke=\"none\">\n" + tab + "</g>\n";
  svg += "<g id=\"fold-mountain\" fill=\"none\" stroke=\"#c03030\" stroke-width=\"0.2\" "
         "stroke-dasharray=\"3 1 0.6 1\">\n" + mountain + "</g>\n";
  svg += "<g id=\"fold-valley\" fill=\"none\" stroke=\"#3050c0\" stroke-width=\"0.2\" "
         "stroke-dasharray=\"2 1.2\">\n" + valley + "</g>\n";
  svg += "<g id=\"cut\" fill=\"none\" stroke=\"#000\" stroke-width=\"0.25\">\n" + cut + "</g>\n";
  svg += "<g id=\"label\" fill=\"#333\" stroke=\"#333\" stroke-width=\"0.25\" font-family=\"Helvetica, Arial, "
         "sans-serif\" text-anchor=\"middle\">\n" + label + "</g>\n";
  svg += "</svg>\n";
  return svg;
}

std::vector<std::string> writeSheetSvgs(const Pattern& pattern) {
  std::vector<std::string> documents;
  for (int sheet = 0; sheet < pattern.sheetCount; ++sheet) documents.push_back(writeSheetSvg(pattern, sheet));
  return documents;
}

}  // namespace sky
