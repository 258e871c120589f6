#include "core/export/pdf.h"

#include <hpdf.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include "core/units.h"

namespace sky {
namespace {

constexpr double kPointsPerMetre = 72.0 / 0.0254;
constexpr double kPi = 3.14159265358979323846;

// libharu reports errors through a callback and carries on; we remember the first and stop at the end.
struct ErrorState {
  HPDF_STATUS code = HPDF_OK;
  HPDF_STATUS detail = 0;
};

void onError(HPDF_STATUS code, HPDF_STATUS detail, void* data) {
  auto* state = static_cast<ErrorState*>(data);
  if (state->code == HPDF_OK) {
    state->code = code;
    state->detail = detail;
  }
}

// The built-in Helvetica speaks WinAnsi (Latin-1 plus a few); map UTF-8 onto it, the rest to '?'.
std::string winAnsi(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    unsigned codepoint = c;
    int length = 1;
    if (c >= 0xF0) {
      length = 4;
    } else if (c >= 0xE0) {
      codepoint = c & 0x0F;
      length = 3;
    } else if (c >= 0xC0) {
      codepoint = c & 0x1F;
      length = 2;
    }
    if (length > 1) {
      for (int k = 1; k < length && i + k < text.size(); ++k) codepoint = (codepoint << 6) | (text[i + k] & 0x3F);
    }
    i += length;
    if (length == 4) {
      out += '?';
    } else if (codepoint < 0x80 || (codepoint >= 0xA0 && codepoint < 0x100)) {
      out += static_cast<char>(codepoint);
    } else if (codepoint == 0x2013) {
      out += '\x96';
    } else if (codepoint == 0x2014) {
      out += '\x97';
    } else if (codepoint == 0x2022) {
      out += '\x95';
    } else if (codepoint == 0x2248) {
      out += '~';
    } else if (codepoint == 0x2192) {
      out += "->";
    } else {
      out += '?';
    }
  }
  return out;
}

// Drawing on one page in metres, origin top-left and y down, like the pattern.
class Canvas {
 public:
  Canvas(HPDF_Page page, HPDF_Font font, double height) : page_(page), font_(font), height_(height) {}

  void width(double points) { HPDF_Page_SetLineWidth(page_, static_cast<HPDF_REAL>(points)); }
  void gray(double level) {
    HPDF_Page_SetGrayStroke(page_, static_cast<HPDF_REAL>(level));
    HPDF_Page_SetGrayFill(page_, static_cast<HPDF_REAL>(level));
  }
  void colour(double red, double green, double blue) {
    HPDF_Page_SetRGBStroke(page_, HPDF_REAL(red), HPDF_REAL(green), HPDF_REAL(blue));
    HPDF_Page_SetRGBFill(page_, HPDF_REAL(red), HPDF_REAL(green), HPDF_REAL(blue));
  }
  void dash(std::vector<HPDF_UINT16> pattern) {
    HPDF_Page_SetDash(page_, pattern.empty() ? nullptr : pattern.data(), static_cast<HPDF_UINT>(pattern.size()), 0);
  }
  void path(const Polygon2& points, bool closed) {
    if (points.size() < 2) return;
    move(points[0]);
    for (std::size_t i = 1; i < points.size(); ++i) lineTo(points[i]);
    if (closed) HPDF_Page_ClosePath(page_);
  }
  // Painting with no path open is an error in libharu (HPDF_PAGE_INVALID_GMODE) that poisons the whole
  // document, and path() skips degenerate polylines, so paint only when a path was begun.
  void stroke() {
    if (HPDF_Page_GetGMode(page_) == HPDF_GMODE_PATH_OBJECT) HPDF_Page_Stroke(page_);
  }
  void fill() {
    if (HPDF_Page_GetGMode(page_) == HPDF_GMODE_PATH_OBJECT) HPDF_Page_Fill(page_);
  }
  void line(const Vec2& from, const Vec2& to) {
    move(from);
    lineTo(to);
    stroke();
  }
  void rectangle(const Vec2& low, const Vec2& size) {
    HPDF_Page_Rectangle(page_, x(low.x()), y(low.y() + size.y()), HPDF_REAL(size.x() * kPointsPerMetre),
                        HPDF_REAL(size.y() * kPointsPerMetre));
  }
  void clip(const Vec2& low, const Vec2& size) {
    rectangle(low, size);
    HPDF_Page_Clip(page_);
    HPDF_Page_EndPath(page_);
  }
  void save() { HPDF_Page_GSave(page_); }
  void restore() { HPDF_Page_GRestore(page_); }

  double textWidth(const std::string& text, double size) {
    HPDF_Page_SetFontAndSize(page_, font_, HPDF_REAL(size * kPointsPerMetre));
    return HPDF_Page_TextWidth(page_, winAnsi(text).c_str()) / kPointsPerMetre;
  }
  // Text centred on `centre` (when centred) or starting there, its baseline along `direction`.
  void text(const std::string& text, const Vec2& at, double size, Vec2 direction = Vec2(1, 0), bool centred = true) {
    const std::string encoded = winAnsi(text);
    // libharu refuses a font size of 0 (and an error poisons the document); an empty text draws nothing.
    if (encoded.empty() || !(size > 0) || !std::isfinite(at.x()) || !std::isfinite(at.y())) return;
    if (direction.squaredNorm() < 1e-24 || !direction.allFinite()) direction = Vec2(1, 0);
    HPDF_Page_BeginText(page_);
    HPDF_Page_SetFontAndSize(page_, font_, HPDF_REAL(size * kPointsPerMetre));
    const double shift = centred ? HPDF_Page_TextWidth(page_, encoded.c_str()) / kPointsPerMetre / 2 : 0;
    direction.normalize();
    const Vec2 up(direction.y(), -direction.x());  // the glyphs' up, in the y-down frame
    const Vec2 start = at - shift * direction - (centred ? 0.35 * size : 0.0) * up;
    const double angle = std::atan2(-direction.y(), direction.x());
    HPDF_Page_SetTextMatrix(page_, HPDF_REAL(std::cos(angle)), HPDF_REAL(std::sin(angle)), HPDF_REAL(-std::sin(angle)),
                            HPDF_REAL(std::cos(angle)), x(start.x()), y(start.y()));
    HPDF_Page_ShowText(page_, encoded.c_str());
    HPDF_Page_EndText(page_);
  }
  // Left-aligned paragraph wrapped to `width`; returns the y below it.
  double paragraph(const std::string& text, const Vec2& at, double size, double width, double leading = 1.3) {
    std::vector<std::string> words;
    std::string word;
    for (char c : text + " ") {
      if (c == ' ') {
        if (!word.empty()) words.push_back(word);
        word.clear();
      } else {
        word += c;
      }
    }
    double cursor = at.y() + size;
    std::string current;
    for (const std::string& next : words) {
      const std::string candidate = current.empty() ? next : current + " " + next;
      if (!current.empty() && textWidth(candidate, size) > width) {
        this->text(current, Vec2(at.x(), cursor), size, Vec2(1, 0), false);
        cursor += size * leading;
        current = next;
      } else {
        current = candidate;
      }
    }
    if (!current.empty()) this->text(current, Vec2(at.x(), cursor), size, Vec2(1, 0), false);
    return cursor + size * (leading - 1) + size * 0.3;
  }

 private:
  HPDF_REAL x(double metres) const { return HPDF_REAL(metres * kPointsPerMetre); }
  HPDF_REAL y(double metres) const { return HPDF_REAL((height_ - metres) * kPointsPerMetre); }
  void move(const Vec2& point) { HPDF_Page_MoveTo(page_, x(point.x()), y(point.y())); }
  void lineTo(const Vec2& point) { HPDF_Page_LineTo(page_, x(point.x()), y(point.y())); }

  HPDF_Page page_;
  HPDF_Font font_;
  double height_;
};

HPDF_Page addPage(HPDF_Doc pdf, double width, double height) {
  HPDF_Page page = HPDF_AddPage(pdf);
  HPDF_Page_SetWidth(page, HPDF_REAL(width * kPointsPerMetre));
  HPDF_Page_SetHeight(page, HPDF_REAL(height * kPointsPerMetre));
  return page;
}

// The pieces in 3D, seen from above the side (azimuth 35°, elevation 20°), fitted into the box.
void drawLantern(Canvas& canvas, const Pattern& pattern, const Vec2& low, const Vec2& size) {
  const double azimuth = 35 * kPi / 180, elevation = 20 * kPi / 180;
  const Vec3 toEye(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
  const Vec3 right = Vec3(-std::sin(azimuth), std::cos(azimuth), 0).normalized();
  const Vec3 up = toEye.cross(right).normalized();
  double minX = 1e300, maxX = -1e300, minY = 1e300, maxY = -1e300;
  for (const PatternPiece& piece : pattern.pieces) {
    for (const Vec3& point : piece.positions3d) {
      minX = std::min(minX, point.dot(right));
      maxX = std::max(maxX, point.dot(right));
      minY = std::min(minY, point.dot(up));
      maxY = std::max(maxY, point.dot(up));
    }
  }
  if (!(maxX > minX) || !(maxY > minY)) return;
  const double scale = std::min(size.x() / (maxX - minX), size.y() / (maxY - minY)) * 0.92;
  const Vec2 centre = low + size / 2;
  auto project = [&](const Vec3& point) {
    return Vec2(centre.x() + (point.dot(right) - (minX + maxX) / 2) * scale,
                centre.y() - (point.dot(up) - (minY + maxY) / 2) * scale);
  };
  // Far pieces first, in grey; near ones on top in black, with their ids.
  for (int pass = 0; pass < 2; ++pass) {
    for (const PatternPiece& piece : pattern.pieces) {
      Vec3 normal = Vec3::Zero(), centroid = Vec3::Zero();
      for (const Triangle& t : piece.triangles) {
        const Vec3 a = piece.positions3d[t[0]], b = piece.positions3d[t[1]], c = piece.positions3d[t[2]];
        normal += (b - a).cross(c - a);
        centroid += (b - a).cross(c - a).norm() * (a + b + c) / 3;
      }
      const double area = normal.norm() > 0 ? 1.0 : 0.0;
      (void)area;
      const bool facing = normal.dot(toEye) > 0;
      if (facing != (pass == 1)) continue;
      canvas.gray(facing ? 0.0 : 0.72);
      canvas.width(facing ? 0.6 : 0.4);
      canvas.dash({});
      const int count = static_cast<int>(piece.outline.size());
      for (int i = 0; i < count; ++i) {
        const Vec3& a = piece.positions3d[piece.outline[i]];
        const Vec3& b = piece.positions3d[piece.outline[(i + 1) % count]];
        if (piece.outlineSeam[i] < 0) {
          canvas.colour(0.55, 0.35, 0.1);  // the ring: bamboo
          canvas.width(1.6);
          canvas.line(project(a), project(b));
          canvas.gray(facing ? 0.0 : 0.72);
          canvas.width(facing ? 0.6 : 0.4);
        } else {
          canvas.line(project(a), project(b));
        }
      }
      if (facing) {
        double weight = 0;
        for (const Triangle& t : piece.triangles) {
          weight += (piece.positions3d[t[1]] - piece.positions3d[t[0]]).cross(piece.positions3d[t[2]] - piece.positions3d[t[0]]).norm();
        }
        if (weight > 0) canvas.text(piece.id, project(centroid / weight), 0.0032);
      }
    }
  }
}

void drawGuide(HPDF_Doc pdf, HPDF_Font font, const Pattern& pattern, const GuideInfo& guide) {
  const double width = pattern.pageWidth, height = pattern.pageHeight;
  Canvas canvas(addPage(pdf, width, height), font, height);
  const double margin = std::max(pattern.pageMargin, 0.012);
  const double column = width - 2 * margin;
  const std::string model = !guide.modelName.empty() ? guide.modelName
                            : pattern.modelName.empty() ? std::string("sky lantern") : pattern.modelName;
  canvas.gray(0);
  double y = margin;
  canvas.text("Sky lantern: " + model + " - assembly guide", Vec2(margin, y + 0.006), 0.0062, Vec2(1, 0), false);
  y += 0.011;
  const int pieceCount = static_cast<int>(pattern.pieces.size());
  y = canvas.paragraph(std::to_string(pieceCount) + " pieces on " + std::to_string(pattern.sheetCount) + " sheet" +
                           (pattern.sheetCount == 1 ? "" : "s") + " of " + millimetreText(pattern.sheetWidth) + " x " +
                           millimetreText(pattern.sheetHeight) + " mm; " + std::to_string(pattern.pages.size()) +
                           " pages to print after this one (" + pattern.printMode + ": " +
                           (pattern.printMode == "direct" ? "print straight onto the lantern paper"
                                                          : "tape the tiles together at their marks into full-size templates") +
                           "). Print at 100% (no \"fit to page\"); check the 50 mm scale bar.",
                       Vec2(margin, y), 0.0032, column);

  const double drawingHeight = std::min(0.38 * height, column * 0.75);
  drawLantern(canvas, pattern, Vec2(margin, y + 0.002), Vec2(column, drawingHeight));
  y += drawingHeight + 0.006;

  auto heading = [&](const std::string& text) {
    canvas.gray(0);
    canvas.text(text, Vec2(margin, y + 0.0045), 0.0042, Vec2(1, 0), false);
    y += 0.0065;
  };
  auto body = [&](const std::string& text) { y = canvas.paragraph(text, Vec2(margin, y), 0.0031, column); };

  heading("Build order");
  std::string order;
  const auto& pieces = guide.pieceOrder.empty() ? pattern.buildOrder : guide.pieceOrder;
  for (std::size_t i = 0; i < pieces.size(); ++i) order += (i ? ", " : "") + pieces[i];
  body("Cut out every piece with its grey tabs. Fold the dash-dot lines (and every tab) away from you, the "
       "dashed lines towards you. Glue the pieces in this order, each tab under the piece that carries the "
       "same seam number: " + order + ". Finish with the tabs along the opening, folded around the ring.");
  int wedgeFlaps = 0;
  for (const PatternPiece& piece : pattern.pieces) {
    for (const PlacedTab& tab : piece.tabs) wedgeFlaps += tab.wedgeFill ? 1 : 0;
  }
  if (wedgeFlaps > 0) {
    body(std::to_string(wedgeFlaps) + " narrow slit" + (wedgeFlaps == 1 ? "" : "s") +
         " (darts) keep their own paper as a grey flap on one side: cut only along the solid line on the other "
         "side, up to where the paper is left whole. When you close the dart, slide the flap under that side "
         "until its cut edge lies on the flap's dash-dot line, and glue it there; do not fold the flap back.");
  }
  if (!pattern.glueStrips.empty()) {
    std::set<int> seams;
    for (const PatternGlueStrip& strip : pattern.glueStrips) seams.insert(strip.seam);
    std::string list;
    int listed = 0;
    for (int seam : seams) {
      if (listed == 24) {
        list += ", ...";
        break;
      }
      list += (listed++ ? ", " : "") + std::to_string(seam);
    }
    body(std::to_string(pattern.glueStrips.size()) + " glue strip" + (pattern.glueStrips.size() == 1 ? "" : "s") +
         " (grey strips labelled \"glue strip\" or \"glue\" and a seam number: " + list +
         "): where a seam has no tab, its two edges meet on a loose strip. Cut the strip out, glue it behind one "
         "edge of that seam with its printed side facing into the lantern, half its width under the paper and the "
         "dotted middle line along the edge, then butt the other edge against it on the dotted line and glue it "
         "down.");
  }

  heading("Frame");
  std::string frame;
  if (guide.ringDiameter > 0) {
    frame += "Bamboo ring of " + millimetreText(guide.ringDiameter) + " mm diameter";
    const double length = guide.ringLength > 0 ? guide.ringLength : guide.ringDiameter * kPi + 0.03;
    frame += " (cut " + millimetreText(length) + " mm of bamboo strip, overlap the ends and bind them). ";
  }
  for (const std::string& wire : guide.wires) frame += wire + ". ";
  if (!guide.fuelCell.empty()) frame += guide.fuelCell + ". ";
  if (frame.empty()) frame = "Bamboo ring along the opening, two crossed wires, the fuel cell at their crossing.";
  body(frame);

  heading("Flight");
  std::string flight = guide.flightVerdict.empty() ? std::string("No flight analysis was given.") : guide.flightVerdict;
  for (const std::string& detail : guide.flightDetails) flight += " " + detail;
  body(flight);

  heading("Safety");
  body("Launch only where sky lanterns are legal and where it is safe: never near buildings, trees, power "
       "lines, dry fields or crops, airports or roads, and only in calm wind (below about 10 km/h). Try a tethered "
       "flight first, held on a long non-flammable line. Keep water or an extinguisher at hand, stay with the "
       "lantern until the flame is out, and never release it if it leans or the paper touches the flame.");
}

void drawPatternPage(HPDF_Doc pdf, HPDF_Font font, const Pattern& pattern, const Page& page) {
  Canvas canvas(addPage(pdf, page.width, page.height), font, page.height);
  // Everything on the sheet is shifted onto the page and clipped to the page's content area.
  canvas.save();
  canvas.clip(page.contentOrigin, page.contentSize);
  auto onPage = [&](const Vec2& point) { return page.toPage(point); };
  auto polygonOnPage = [&](const Polygon2& polygon) {
    Polygon2 out;
    for (const Vec2& point : polygon) out.push_back(onPage(point));
    return out;
  };
  // The sheet's edge and margin: the template shows where the tissue goes.
  canvas.gray(0.6);
  canvas.width(0.4);
  canvas.dash({});
  canvas.path(polygonOnPage({Vec2(0, 0), Vec2(pattern.sheetWidth, 0), Vec2(pattern.sheetWidth, pattern.sheetHeight),
                             Vec2(0, pattern.sheetHeight)}),
              true);
  canvas.stroke();
  // Only what reaches this tile is drawn (a tiled sheet's piece touches a few of its pages, not all).
  const Vec2 visibleLow = page.sheetOrigin - Vec2::Constant(0.001);
  const Vec2 visibleHigh = page.sheetOrigin + page.contentSize + Vec2::Constant(0.001);
  auto reaches = [&](Vec2 low, Vec2 high) {
    return low.x() <= visibleHigh.x() && high.x() >= visibleLow.x() && low.y() <= visibleHigh.y() && high.y() >= visibleLow.y();
  };
  // A line is drawn only along the stretches that reach this tile: a piece spanning several tiles would
  // otherwise put its whole outline on each of them (five times over on koala's tissue, most of the PDF).
  auto strokeVisible = [&](const Polygon2& line, bool closed) {
    const std::size_t count = line.size();
    if (count < 2) return;
    const std::size_t segments = closed ? count : count - 1;
    std::vector<bool> visible(segments);
    bool all = true;
    for (std::size_t i = 0; i < segments; ++i) {
      const Vec2& a = line[i];
      const Vec2& b = line[(i + 1) % count];
      visible[i] = reaches(a.cwiseMin(b), a.cwiseMax(b));
      all = all && visible[i];
    }
    if (all) {
      canvas.path(polygonOnPage(line), closed);
      return;
    }
    // Runs of visible segments; a closed line's run may wrap past its first point, so it is walked from the
    // segment after a hidden one.
    std::size_t start = 0;
    if (closed) {
      while (visible[start]) ++start;  // not all are visible
      ++start;
    }
    Polygon2 run;
    for (std::size_t step = 0; step < segments; ++step) {
      const std::size_t i = (start + step) % segments;
      if (visible[i]) {
        if (run.empty()) run.push_back(onPage(line[i]));
        run.push_back(onPage(line[(i + 1) % count]));
      } else if (!run.empty()) {
        canvas.path(run, false);
        run.clear();
      }
    }
    if (!run.empty()) canvas.path(run, false);
  };
  auto boxReaches = [&](const Polygon2& polygon) {
    Vec2 low = Vec2::Constant(1e300), high = Vec2::Constant(-1e300);
    for (const Vec2& point : polygon) {
      low = low.cwiseMin(point);
      high = high.cwiseMax(point);
    }
    return reaches(low, high);
  };
  auto labelReaches = [&](const Label& label) {
    const Vec2 reach = Vec2::Constant(label.height * (label.text.size() + 1));
    return reaches(label.position - reach, label.position + reach);
  };
  for (const PatternPiece& piece : pattern.pieces) {
    if (piece.sheet != page.sheet) continue;
    Vec2 low = Vec2::Constant(1e300), high = Vec2::Constant(-1e300);
    for (const Polygon2& cut : piece.cut) {
      for (const Vec2& point : cut) {
        low = low.cwiseMin(point);
        high = high.cwiseMax(point);
      }
    }
    for (const Label& label : piece.labels) {  // labels stay inside their piece, but allow for their size
      low = low.cwiseMin(label.position - Vec2::Constant(label.height * label.text.size()));
      high = high.cwiseMax(label.position + Vec2::Constant(label.height * label.text.size()));
    }
    if (!piece.cut.empty() && !reaches(low, high)) continue;
    canvas.gray(0.88);
    for (const PlacedTab& tab : piece.tabs) {
      if (!boxReaches(tab.polygon)) continue;
      canvas.path(polygonOnPage(tab.polygon), true);
      canvas.fill();
    }
    canvas.width(0.45);
    canvas.dash({});
    canvas.gray(0);
    for (const Polygon2& cut : piece.cut) {
      strokeVisible(cut, true);
      canvas.stroke();
    }
    canvas.width(0.35);
    // Valleys, then mountains and tab folds: one style change per kind, and the segments of a kind stroked
    // together (a continuous tab's fold is many short segments).
    for (const bool valley : {true, false}) {
      if (valley) {
        canvas.colour(0.2, 0.3, 0.75);
        canvas.dash({4, 2});
      } else {
        canvas.colour(0.75, 0.2, 0.2);
        canvas.dash({6, 2, 1, 2});
      }
      for (const FoldLine& fold : piece.folds) {
        if ((fold.kind == FoldKind::Valley) != valley) continue;
        if (!reaches(fold.from.cwiseMin(fold.to), fold.from.cwiseMax(fold.to))) continue;
        canvas.path({onPage(fold.from), onPage(fold.to)}, false);
      }
      canvas.stroke();
    }
    canvas.dash({});
    canvas.gray(0.15);
    canvas.width(0.5);
    for (const Polygon2& mark : piece.marks) {
      if (!boxReaches(mark)) continue;
      canvas.path(polygonOnPage(mark), false);
      canvas.stroke();
    }
    for (const Label& label : piece.labels) {
      if (labelReaches(label)) canvas.text(label.text, onPage(label.position), label.height, label.direction);
    }
  }
  // Glue strips: grey all over like tabs (they are glue), cut along their outline, the seam dotted down
  // the middle.
  for (const PatternGlueStrip& strip : pattern.glueStrips) {
    if (strip.sheet != page.sheet) continue;
    Vec2 low = Vec2::Constant(1e300), high = Vec2::Constant(-1e300);
    for (const Vec2& point : strip.polygon) {
      low = low.cwiseMin(point);
      high = high.cwiseMax(point);
    }
    if (!reaches(low, high)) continue;
    canvas.gray(0.88);
    canvas.path(polygonOnPage(strip.polygon), true);
    canvas.fill();
    canvas.gray(0);
    canvas.width(0.45);
    canvas.dash({});
    strokeVisible(strip.polygon, true);
    canvas.stroke();
    canvas.gray(0.35);
    canvas.width(0.3);
    canvas.dash({1, 1});
    strokeVisible(strip.centre, false);
    canvas.stroke();
    canvas.dash({});
    canvas.gray(0);
    for (const Label& label : strip.labels) {
      if (labelReaches(label)) canvas.text(label.text, onPage(label.position), label.height, label.direction);
    }
  }
  // Alignment marks in the overlaps, and the overlap's inner edge on tiles that have a neighbour.
  canvas.gray(0);
  canvas.width(0.5);
  for (const AlignmentMark& mark : page.marks) {
    const Vec2 at = onPage(mark.position);
    const double half = mark.size / 2;
    if (mark.shape == MarkShape::Cross) {
      canvas.line(at - Vec2(half, 0), at + Vec2(half, 0));
      canvas.line(at - Vec2(0, half), at + Vec2(0, half));
    } else {
      canvas.path({at + Vec2(0, -half), at + Vec2(half, half * 0.8), at + Vec2(-half, half * 0.8)}, true);
      canvas.stroke();
      canvas.line(at - Vec2(half * 0.4, 0), at + Vec2(half * 0.4, 0));
    }
  }
  canvas.restore();
  canvas.gray(0.55);
  canvas.width(0.3);
  canvas.dash({2, 2});
  canvas.rectangle(page.contentOrigin, page.contentSize);
  canvas.stroke();
  canvas.dash({});
  // Legend and scale bar.
  canvas.gray(0);
  for (const Label& label : page.labels) canvas.text(label.text, label.position, label.height, label.direction);
  canvas.width(0.8);
  const Vec2 bar = page.scaleBarStart;
  canvas.line(bar, bar + Vec2(page.scaleBarLength, 0));
  for (int tick = 0; tick <= 5; ++tick) {
    const double tall = (tick == 0 || tick == 5) ? 0.0025 : 0.0012;
    canvas.line(bar + Vec2(tick * page.scaleBarLength / 5, -tall), bar + Vec2(tick * page.scaleBarLength / 5, 0));
  }
  if (!page.tileName.empty()) {
    // Not the bare "B2": piece ids look the same.
    canvas.gray(0.6);
    canvas.text("tile " + page.tileName, page.contentOrigin + Vec2(0.003, 0.006), 0.005, Vec2(1, 0), false);
  }
}

}  // namespace

// Inputs: the pattern and the guide's facts. Output: the PDF bytes. Method: libharu, one guide page, then
// one PDF page per pattern page at its exact size (1 pt = 1/72 in).
Result<std::vector<std::uint8_t>> writePdf(const Pattern& pattern, const GuideInfo& guide) {
  if (pattern.pages.empty()) return invalidInput("the pattern has no pages to print");
  ErrorState state;
  HPDF_Doc pdf = HPDF_New(onError, &state);
  if (!pdf) return cannotBuild("the PDF writer could not start (out of memory?)");
  HPDF_SetCompressionMode(pdf, HPDF_COMP_ALL);
  HPDF_SetInfoAttr(pdf, HPDF_INFO_CREATOR, "skylantern");
  const std::string title = winAnsi((pattern.modelName.empty() ? std::string("sky lantern") : pattern.modelName) + " pattern");
  HPDF_SetInfoAttr(pdf, HPDF_INFO_TITLE, title.c_str());
  HPDF_Font font = HPDF_GetFont(pdf, "Helvetica", "WinAnsiEncoding");
  // After a libharu error the document refuses new pages (HPDF_AddPage returns null), so stop drawing there.
  drawGuide(pdf, font, pattern, guide);
  for (const Page& page : pattern.pages) {
    if (state.code != HPDF_OK) break;
    drawPatternPage(pdf, font, pattern, page);
  }
  std::vector<std::uint8_t> bytes;
  if (state.code == HPDF_OK && HPDF_SaveToStream(pdf) == HPDF_OK) {
    HPDF_UINT32 size = HPDF_GetStreamSize(pdf);
    bytes.resize(size);
    HPDF_UINT32 read = size;
    HPDF_ReadFromStream(pdf, bytes.data(), &read);
    bytes.resize(read);
  }
  HPDF_Free(pdf);
  if (state.code != HPDF_OK || bytes.empty()) {
    char code[64];
    std::snprintf(code, sizeof code, "0x%04X/%u", static_cast<unsigned>(state.code), static_cast<unsigned>(state.detail));
    return cannotBuild(std::string("the PDF writer failed (libharu error ") + code + ")");
  }
  return bytes;
}

}  // namespace sky
