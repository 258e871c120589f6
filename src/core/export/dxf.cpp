#include "core/export/dxf.h"

#include "core/export/decimal.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace sky {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSheetGap = 0.02;  // metres between sheets laid side by side

// Group code / value pairs, one per line each, as DXF wants them.
struct Writer {
  std::string text;
  void pair(int code, const std::string& value) {
    text += std::to_string(code);
    text += '\n';
    text += value;
    text += '\n';
  }
  void pair(int code, double value) {
    text += std::to_string(code);
    text += '\n';
    appendDecimal(text, value, 4, false);
    text += '\n';
  }
  void pair(int code, int value) { pair(code, std::to_string(value)); }
};

// Sheet point (metres, y down) to drawing point (millimetres, y up), the sheets side by side.
struct Frame {
  double sheetWidth, sheetHeight;
  Vec2 operator()(int sheet, const Vec2& point) const {
    return {(sheet * (sheetWidth + kSheetGap) + point.x()) * 1000, (sheetHeight - point.y()) * 1000};
  }
};

void line(Writer& out, const std::string& layer, const Vec2& from, const Vec2& to, const char* linetype = nullptr) {
  out.pair(0, "LINE");
  out.pair(8, layer);
  if (linetype) out.pair(6, linetype);
  out.pair(10, from.x());
  out.pair(20, from.y());
  out.pair(30, 0.0);
  out.pair(11, to.x());
  out.pair(21, to.y());
  out.pair(31, 0.0);
}

void polyline(Writer& out, const std::string& layer, const Frame& frame, int sheet, const Polygon2& points, bool closed) {
  for (std::size_t i = 0; i + (closed ? 0 : 1) < points.size(); ++i) {
    line(out, layer, frame(sheet, points[i]), frame(sheet, points[(i + 1) % points.size()]));
  }
}

// DXF R12 text is single-byte; anything beyond ASCII becomes '?'.
std::string ascii(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      out += static_cast<char>(c);
    } else if ((c & 0xC0) != 0x80) {
      out += '?';
    }
  }
  return out;
}

void text(Writer& out, const Frame& frame, int sheet, const Label& label) {
  const Vec2 at = frame(sheet, label.position);
  // y flips, so the angle measured in the y-up drawing is atan2(-dy, dx).
  const double degrees = std::atan2(-label.direction.y(), label.direction.x()) * 180 / kPi;
  out.pair(0, "TEXT");
  out.pair(8, "LABEL");
  out.pair(10, at.x());
  out.pair(20, at.y());
  out.pair(30, 0.0);
  out.pair(40, label.height * 1000 * 0.7);  // DXF height is the cap height; ours is the font size
  out.pair(1, ascii(label.text));
  out.pair(50, degrees);
  out.pair(72, 1);  // centred ...
  out.pair(11, at.x());
  out.pair(21, at.y());
  out.pair(31, 0.0);
  out.pair(73, 2);  // ... on the middle of the glyphs
}

void layer(Writer& out, const std::string& name, int colour, const std::string& linetype) {
  out.pair(0, "LAYER");
  out.pair(2, name);
  out.pair(70, 0);
  out.pair(62, colour);
  out.pair(6, linetype);
}

void linetype(Writer& out, const std::string& name, const std::string& description, const std::vector<double>& dashes) {
  double total = 0;
  for (double dash : dashes) total += std::abs(dash);
  out.pair(0, "LTYPE");
  out.pair(2, name);
  out.pair(70, 0);
  out.pair(3, description);
  out.pair(72, 65);
  out.pair(73, static_cast<int>(dashes.size()));
  out.pair(40, total);
  for (double dash : dashes) out.pair(49, dash);
}

}  // namespace

// Inputs: the pattern. Output: DXF R12 text. Method: header, linetype and layer tables, then LINE and TEXT
// entities, sheet after sheet.
std::string writeDxf(const Pattern& pattern) {
  const Frame frame{pattern.sheetWidth, pattern.sheetHeight};
  Writer out;
  out.pair(999, "skylantern pattern" + (pattern.modelName.empty() ? std::string() : ": " + ascii(pattern.modelName)));
  out.pair(0, "SECTION");
  out.pair(2, "HEADER");
  out.pair(9, "$ACADVER");
  out.pair(1, "AC1009");
  out.pair(9, "$INSUNITS");
  out.pair(70, 4);  // millimetres
  out.pair(9, "$EXTMIN");
  out.pair(10, 0.0);
  out.pair(20, 0.0);
  out.pair(30, 0.0);
  out.pair(9, "$EXTMAX");
  out.pair(10, (pattern.sheetCount * (pattern.sheetWidth + kSheetGap) - kSheetGap) * 1000);
  out.pair(20, pattern.sheetHeight * 1000);
  out.pair(30, 0.0);
  out.pair(0, "ENDSEC");

  out.pair(0, "SECTION");
  out.pair(2, "TABLES");
  out.pair(0, "TABLE");
  out.pair(2, "LTYPE");
  out.pair(70, 3);
  linetype(out, "CONTINUOUS", "Solid line", {});
  linetype(out, "DASHED", "Dashed __ __ __", {2.0, -1.2});
  linetype(out, "DASHDOT", "Dash dot __ . __ .", {3.0, -1.0, 0.0, -1.0});
  out.pair(0, "ENDTAB");
  out.pair(0, "TABLE");
  out.pair(2, "LAYER");
  out.pair(70, 3);
  layer(out, "CUT", 7, "CONTINUOUS");
  layer(out, "FOLD", 1, "DASHED");
  layer(out, "LABEL", 8, "CONTINUOUS");
  out.pair(0, "ENDTAB");
  out.pair(0, "ENDSEC");

  out.pair(0, "SECTION");
  out.pair(2, "ENTITIES");
  for (int sheet = 0; sheet < pattern.sheetCount; ++sheet) {
    polyline(out, "LABEL", frame, sheet,
             {Vec2(0, 0), Vec2(pattern.sheetWidth, 0), Vec2(pattern.sheetWidth, pattern.sheetHeight), Vec2(0, pattern.sheetHeight)},
             true);
    Label legend;
    legend.text = (pattern.modelName.empty() ? std::string("sky lantern") : pattern.modelName) + " - sheet " +
                  std::to_string(sheet + 1) + " of " + std::to_string(pattern.sheetCount);
    legend.height = 0.004;
    legend.position = Vec2(pattern.sheetWidth / 2, pattern.sheetHeight - pattern.sheetMargin / 2);
    text(out, frame, sheet, legend);
  }
  for (const PatternPiece& piece : pattern.pieces) {
    for (const Polygon2& cut : piece.cut) polyline(out, "CUT", frame, piece.sheet, cut, true);
    for (const FoldLine& fold : piece.folds) {
      line(out, "FOLD", frame(piece.sheet, fold.from), frame(piece.sheet, fold.to),
           fold.kind == FoldKind::Valley ? "DASHED" : "DASHDOT");
    }
    for (const Label& label : piece.labels) text(out, frame, piece.sheet, label);
    for (const Polygon2& mark : piece.marks) polyline(out, "LABEL", frame, piece.sheet, mark, false);
  }
  // Glue strips: cut out whole; the centre line (where the pieces' edges meet) is only a guide.
  for (const PatternGlueStrip& strip : pattern.glueStrips) {
    polyline(out, "CUT", frame, strip.sheet, strip.polygon, true);
    polyline(out, "LABEL", frame, strip.sheet, strip.centre, false);
    for (const Label& label : strip.labels) text(out, frame, strip.sheet, label);
  }
  out.pair(0, "ENDSEC");
  out.pair(0, "EOF");
  return out.text;
}

}  // namespace sky
