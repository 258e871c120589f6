// The exporters on laid-out analytic lanterns: SVG (well-formed, mm units, the five groups), DXF (group-code
// pairs, sections, layers), pattern.json (the DESIGN.md contract) and PDF (opens in pdfinfo with the stated
// page count and sizes in both print modes; pdftoppm renders every page, none blank).
#define SKY_PATTERN_PIECES_ONLY
#include "layout_test.cpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <unistd.h>

#include "core/export/decimal.h"
#include "core/export/dxf.h"
#include "core/export/pattern_json.h"
#include "core/export/pdf.h"
#include "core/export/svg.h"

using namespace patterntest;

namespace {

sky::Pattern laidOut(const PieceSet& set, sky::LayoutParams params = {}) {
  auto pattern = sky::layoutPattern(set, params);
  EXPECT_TRUE(pattern.ok()) << (pattern.ok() ? "" : pattern.error().message);
  return pattern.ok() ? *pattern : sky::Pattern{};
}

bool haveTool(const std::string& name) { return std::system(("command -v " + name + " >/dev/null 2>&1").c_str()) == 0; }

std::string run(const std::string& command) {
  std::string output;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return output;
  char buffer[4096];
  while (std::size_t read = std::fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, read);
  pclose(pipe);
  return output;
}

std::string temporaryDirectory() {
  char pattern[] = "/tmp/skylantern-export-XXXXXX";
  const char* made = mkdtemp(pattern);
  return made ? made : "";
}

void writeBytes(const std::string& path, const void* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
}

// A small XML well-formedness check: tags nest and close, attributes are quoted, one root element.
bool wellFormed(const std::string& xml, std::string& problem) {
  std::vector<std::string> open;
  int roots = 0;
  std::size_t at = 0;
  while ((at = xml.find('<', at)) != std::string::npos) {
    const std::size_t end = xml.find('>', at);
    if (end == std::string::npos) return problem = "unclosed <", false;
    std::string tag = xml.substr(at + 1, end - at - 1);
    at = end + 1;
    if (tag.empty()) return problem = "empty tag", false;
    if (tag[0] == '?' || tag[0] == '!') continue;
    if (tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (open.empty() || open.back() != name) return problem = "</" + name + "> closes " + (open.empty() ? "nothing" : open.back()), false;
      open.pop_back();
      continue;
    }
    const bool selfClosing = tag.back() == '/';
    if (selfClosing) tag.pop_back();
    const std::string name = tag.substr(0, tag.find_first_of(" \n\t"));
    // Attributes: name="value" pairs only.
    static const std::regex attributes(R"(^[A-Za-z_:][-A-Za-z0-9_:.]*(\s+[A-Za-z_:][-A-Za-z0-9_:.]*="[^"<]*")*\s*$)");
    if (!std::regex_match(tag, attributes)) return problem = "bad tag <" + tag + ">", false;
    if (open.empty()) ++roots;
    if (!selfClosing) open.push_back(name);
  }
  if (!open.empty()) return problem = "<" + open.back() + "> is never closed", false;
  if (roots != 1) return problem = std::to_string(roots) + " root elements", false;
  return true;
}

int countOf(const std::string& text, const std::string& needle) {
  int count = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + needle.size())) ++count;
  return count;
}

}  // namespace

TEST(Svg, OneWellFormedFullSizeDocumentPerSheetWithFiveLayers) {
  const PieceSet set = sphereLantern();
  const sky::Pattern pattern = laidOut(set);
  const auto svgs = sky::writeSheetSvgs(pattern);
  ASSERT_EQ(static_cast<int>(svgs.size()), pattern.sheetCount);
  const std::string directory = temporaryDirectory();
  int mountainLines = 0, textElements = 0, cutPaths = 0;
  for (std::size_t sheet = 0; sheet < svgs.size(); ++sheet) {
    const std::string& svg = svgs[sheet];
    std::string problem;
    EXPECT_TRUE(wellFormed(svg, problem)) << problem;
    EXPECT_NE(svg.find("width=\"500mm\" height=\"750mm\" viewBox=\"0 0 500 750\""), std::string::npos);
    for (const char* group : {"cut", "fold-mountain", "fold-valley", "tab", "label"}) {
      EXPECT_EQ(countOf(svg, std::string("<g id=\"") + group + "\""), 1) << group;
    }
    // The mountain group's lines are the sphere's latitude folds and the tab folds of this sheet.
    const std::size_t begin = svg.find("<g id=\"fold-mountain\""), end = svg.find("</g>", begin);
    mountainLines += countOf(svg.substr(begin, end - begin), "<line ");
    textElements += countOf(svg, "<text ");
    const std::size_t cutBegin = svg.find("<g id=\"cut\""), cutEnd = svg.find("</g>", cutBegin);
    cutPaths += countOf(svg.substr(cutBegin, cutEnd - cutBegin), "<path ");
    if (!directory.empty() && haveTool("xmllint")) {
      const std::string path = directory + "/sheet-" + std::to_string(sheet + 1) + ".svg";
      writeBytes(path, svg.data(), svg.size());
      EXPECT_EQ(std::system(("xmllint --noout " + path).c_str()), 0) << "xmllint rejects " << path;
    }
  }
  int folds = 0, labels = 0;
  for (const auto& piece : pattern.pieces) {
    for (const auto& fold : piece.folds) folds += fold.kind != sky::FoldKind::Valley ? 1 : 0;
    labels += static_cast<int>(piece.labels.size());
  }
  EXPECT_EQ(mountainLines, folds);
  EXPECT_EQ(textElements, labels + pattern.sheetCount);  // plus one legend per sheet
  EXPECT_EQ(cutPaths, static_cast<int>(pattern.pieces.size()));  // each piece with its tabs is one outline
  if (!directory.empty()) std::system(("rm -rf " + directory).c_str());
}

TEST(Svg, EscapesTheModelName) {
  sky::LayoutParams params;
  params.modelName = "R&D <lantern>";
  const auto svgs = sky::writeSheetSvgs(laidOut(cylinderLantern(), params));
  ASSERT_FALSE(svgs.empty());
  std::string problem;
  EXPECT_TRUE(wellFormed(svgs[0], problem)) << problem;
  EXPECT_NE(svgs[0].find("R&amp;D &lt;lantern&gt;"), std::string::npos);
}

TEST(Dxf, ParsesAsGroupCodePairsWithSectionsAndLayers) {
  const PieceSet set = frustumLantern();
  const sky::Pattern pattern = laidOut(set);
  const std::string dxf = sky::writeDxf(pattern);
  std::istringstream in(dxf);
  std::vector<std::pair<int, std::string>> pairs;
  std::string code, value;
  while (std::getline(in, code)) {
    ASSERT_TRUE(static_cast<bool>(std::getline(in, value))) << "a group code without a value";
    ASSERT_TRUE(std::regex_match(code, std::regex(R"(\s*-?\d+)"))) << "bad group code '" << code << "'";
    pairs.emplace_back(std::stoi(code), value);
  }
  ASSERT_GE(pairs.size(), 10u);
  EXPECT_EQ(pairs.back(), std::make_pair(0, std::string("EOF")));
  std::vector<std::string> sections;
  std::set<std::string> layersDefined, layersUsed;
  std::string entity, section;
  int cutLines = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto& [group, text] = pairs[i];
    if (group == 0) entity = text;
    if (group == 0 && text == "SECTION") {
      ASSERT_LT(i + 1, pairs.size());
      EXPECT_EQ(pairs[i + 1].first, 2);
      section = pairs[i + 1].second;
      sections.push_back(section);
    }
    if (entity == "LAYER" && group == 2) layersDefined.insert(text);
    if (section == "ENTITIES" && group == 8) {
      layersUsed.insert(text);
      if (entity == "LINE" && text == "CUT") ++cutLines;
    }
    if (group == 10 || group == 20 || group == 40 || group == 50) {
      EXPECT_TRUE(std::isfinite(std::stod(text))) << text;
    }
  }
  EXPECT_EQ(sections, (std::vector<std::string>{"HEADER", "TABLES", "ENTITIES"}));
  EXPECT_EQ(layersDefined, (std::set<std::string>{"CUT", "FOLD", "LABEL"}));
  EXPECT_EQ(layersUsed, (std::set<std::string>{"CUT", "FOLD", "LABEL"}));
  int cutEdges = 0;
  for (const auto& piece : pattern.pieces) {
    for (const auto& line : piece.cut) cutEdges += static_cast<int>(line.size());
  }
  EXPECT_EQ(cutLines, cutEdges);
  EXPECT_EQ(countOf(dxf, "\nENDSEC\n"), 3);
}

TEST(PatternJson, FollowsTheDesignContract) {
  const PieceSet set = cylinderLantern();
  sky::LayoutParams params;
  const sky::Pattern pattern = laidOut(set, params);
  const nlohmann::json json = sky::patternJson(pattern);
  EXPECT_EQ(json["units"], "mm");
  EXPECT_DOUBLE_EQ(json["sheet"]["width"].get<double>(), 500);
  EXPECT_DOUBLE_EQ(json["sheet"]["height"].get<double>(), 750);
  EXPECT_DOUBLE_EQ(json["sheet"]["margin"].get<double>(), 10);
  EXPECT_EQ(json["sheets"].get<int>(), pattern.sheetCount);
  EXPECT_EQ(json["print"]["mode"], "tiled");
  EXPECT_EQ(json["print"]["pages"].get<int>(), static_cast<int>(pattern.pages.size()));
  EXPECT_DOUBLE_EQ(json["print"]["page"]["margin"].get<double>(), 8);
  const double pageWidth = json["print"]["page"]["width"], pageHeight = json["print"]["page"]["height"];
  EXPECT_TRUE((pageWidth == 210 && pageHeight == 297) || (pageWidth == 297 && pageHeight == 210));
  ASSERT_EQ(json["pieces"].size(), set.pieces.size());
  for (const auto& piece : json["pieces"]) {
    for (const char* key : {"id", "sheet", "vertices3d", "vertices2d", "triangles", "outline", "tabs"}) {
      EXPECT_TRUE(piece.contains(key)) << key;
    }
    EXPECT_GE(piece["sheet"].get<int>(), 1);
    EXPECT_LE(piece["sheet"].get<int>(), pattern.sheetCount);
    EXPECT_EQ(piece["vertices3d"].size(), piece["vertices2d"].size());
    for (const auto& point : piece["vertices2d"]) {
      EXPECT_GE(point[0].get<double>(), 10 - 1e-6);
      EXPECT_LE(point[0].get<double>(), 490 + 1e-6);
      EXPECT_GE(point[1].get<double>(), 10 - 1e-6);
      EXPECT_LE(point[1].get<double>(), 740 + 1e-6);
    }
    for (const auto& tab : piece["tabs"]) {
      EXPECT_GE(tab["edge"].get<int>(), 0);
      EXPECT_LT(tab["edge"].get<int>(), static_cast<int>(piece["outline"].size()));
      for (const auto& point : tab["polygon"]) {
        EXPECT_GE(point[0].get<double>(), 10 - 1e-6);
        EXPECT_LE(point[1].get<double>(), 740 + 1e-6);
      }
      // A tab covers a run of consecutive outline edges, "edge" first; its fold has a point at each end and
      // one at every vertex between its edges (a ring tab may start and end inside an edge).
      ASSERT_TRUE(tab.contains("edges") && tab.contains("fold"));
      ASSERT_GE(tab["edges"].size(), 1u);
      EXPECT_EQ(tab["edges"][0], tab["edge"]);
      const int outlineCount = static_cast<int>(piece["outline"].size());
      for (std::size_t k = 1; k < tab["edges"].size(); ++k) {
        EXPECT_EQ(tab["edges"][k].get<int>(), (tab["edges"][k - 1].get<int>() + 1) % outlineCount);
      }
      ASSERT_GE(tab["fold"].size(), 2u);
      EXPECT_EQ(tab["fold"].size(), tab["edges"].size() + 1);
    }
    // Triangles keep their 3D edge lengths on the sheet (mm, rounded to the micrometre).
    for (const auto& triangle : piece["triangles"]) {
      for (int k = 0; k < 3; ++k) {
        const int a = triangle[k], b = triangle[(k + 1) % 3];
        const auto& p2 = piece["vertices2d"];
        const auto& p3 = piece["vertices3d"];
        const double length2d = std::hypot(p2[a][0].get<double>() - p2[b][0].get<double>(), p2[a][1].get<double>() - p2[b][1].get<double>());
        const double dx = p3[a][0].get<double>() - p3[b][0].get<double>(), dy = p3[a][1].get<double>() - p3[b][1].get<double>(),
                     dz = p3[a][2].get<double>() - p3[b][2].get<double>();
        EXPECT_NEAR(length2d, std::sqrt(dx * dx + dy * dy + dz * dz), 3e-3);
      }
    }
  }
}

namespace {

struct PdfFacts {
  int pages = 0;
  std::vector<std::pair<double, double>> sizes;  // points
};

PdfFacts pdfFacts(const std::string& path) {
  PdfFacts facts;
  const std::string info = run("pdfinfo -f 1 -l 9999 " + path + " 2>&1");
  std::smatch match;
  if (std::regex_search(info, match, std::regex(R"(Pages:\s+(\d+))"))) facts.pages = std::stoi(match[1]);
  const std::regex size(R"(Page\s+\d+\s+size:\s+([\d.]+)\s+x\s+([\d.]+)\s+pts)");
  for (auto it = std::sregex_iterator(info.begin(), info.end(), size); it != std::sregex_iterator(); ++it) {
    facts.sizes.emplace_back(std::stod((*it)[1]), std::stod((*it)[2]));
  }
  return facts;
}

// Fraction of pixels darker than light grey in a binary PGM (P5) file.
double inkFraction(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  int width = 0, height = 0, maximum = 0;
  in >> magic >> width >> height >> maximum;
  in.get();
  if (magic != "P5" || width <= 0 || height <= 0) return -1;
  std::vector<unsigned char> pixels(static_cast<std::size_t>(width) * height);
  in.read(reinterpret_cast<char*>(pixels.data()), static_cast<std::streamsize>(pixels.size()));
  std::size_t dark = 0;
  for (unsigned char pixel : pixels) dark += pixel < 200 ? 1 : 0;
  return double(dark) / pixels.size();
}

void checkPdf(const sky::Pattern& pattern, double pageWidthPoints, double pageHeightPoints) {
  if (!haveTool("pdfinfo") || !haveTool("pdftoppm")) GTEST_SKIP() << "pdfinfo/pdftoppm (poppler-utils) absent: skipped";
  sky::GuideInfo guide;
  guide.ringDiameter = 0.24;
  guide.wires = {"2 cross wires of 260 mm, twisted round the ring"};
  guide.fuelCell = "The fuel cell hangs where the wires cross, 40 mm below the ring";
  guide.flightVerdict = "It flies: 41 g of lift for 33 g of weight at 333 K.";
  auto pdf = sky::writePdf(pattern, guide);
  ASSERT_TRUE(pdf.ok()) << pdf.error().message;
  const std::string directory = temporaryDirectory();
  ASSERT_FALSE(directory.empty());
  const std::string path = directory + "/pattern.pdf";
  writeBytes(path, pdf->data(), pdf->size());
  const PdfFacts facts = pdfFacts(path);
  const int expectedPages = 1 + static_cast<int>(pattern.pages.size());
  EXPECT_EQ(facts.pages, expectedPages);
  ASSERT_EQ(static_cast<int>(facts.sizes.size()), expectedPages);
  for (const auto& [width, height] : facts.sizes) {
    EXPECT_NEAR(width, pageWidthPoints, 0.02);
    EXPECT_NEAR(height, pageHeightPoints, 0.02);
  }
  ASSERT_EQ(std::system(("pdftoppm -r 30 -gray " + path + " " + directory + "/page").c_str()), 0);
  for (int page = 1; page <= expectedPages; ++page) {
    // pdftoppm pads the page number to the width of the last one.
    std::string number = std::to_string(page);
    while (number.size() < std::to_string(expectedPages).size()) number = "0" + number;
    const double ink = inkFraction(directory + "/page-" + number + ".pgm");
    EXPECT_GT(ink, 0.001) << "page " << page << " is blank";
  }
  std::system(("rm -rf " + directory).c_str());
}

}  // namespace

TEST(Pdf, TiledPagesOpenWithTheStatedCountAndSize) {
  const sky::Pattern pattern = laidOut(sphereLantern());
  ASSERT_EQ(pattern.printMode, "tiled");
  checkPdf(pattern, pattern.pageWidth / 0.0254 * 72, pattern.pageHeight / 0.0254 * 72);
  const double a4Short = 0.210 / 0.0254 * 72, a4Long = 0.297 / 0.0254 * 72;
  EXPECT_NEAR(std::min(pattern.pageWidth, pattern.pageHeight) / 0.0254 * 72, a4Short, 0.01);
  EXPECT_NEAR(std::max(pattern.pageWidth, pattern.pageHeight) / 0.0254 * 72, a4Long, 0.01);
}

TEST(Pdf, DirectPagesAreTheSheets) {
  sky::LayoutParams params;
  params.sheetWidth = 0.297;
  params.sheetHeight = 0.420;  // A3 material on an A3 printer
  params.pageWidth = 0.297;
  params.pageHeight = 0.420;
  params.modelName = "small cylinder";
  const sky::Pattern pattern = laidOut(cylinderLantern(12, 0.08, 0.3, 3), params);
  ASSERT_EQ(pattern.printMode, "direct");
  EXPECT_GE(pattern.sheetCount, 1);
  EXPECT_EQ(static_cast<int>(pattern.pages.size()), pattern.sheetCount);
  checkPdf(pattern, 0.297 / 0.0254 * 72, 0.420 / 0.0254 * 72);
}

TEST(Pdf, NoPagesIsAnError) {
  auto pdf = sky::writePdf(sky::Pattern{}, {});
  ASSERT_FALSE(pdf.ok());
  EXPECT_NE(pdf.error().message.find("no pages"), std::string::npos);
}

TEST(Pdf, DegenerateDrawingsKeepLibharusGraphicsModeValid) {
  // libharu checks the graphics mode of every operator (a path painted with no path open, a path or text op
  // out of place) and one INVALID_GMODE error (0x1051) fails the whole document, as it did on the web build
  // for penguin and koala. Everything a real pattern can hold that draws nothing must leave the mode alone:
  // a cut line of one point, an empty tab, a zero-length fold, a mark of one point, empty or zero-size text,
  // a label with no direction, and a tile that shows none of its sheet's pieces.
  sky::Pattern pattern = laidOut(cylinderLantern(6, 0.08, 0.3, 2));
  ASSERT_FALSE(pattern.pieces.empty());
  sky::PatternPiece& piece = pattern.pieces.front();
  piece.cut.push_back({piece.positions2d.front()});
  piece.cut.push_back({});
  sky::PlacedTab empty;
  empty.polygon = {piece.positions2d.front(), piece.positions2d.front()};
  piece.tabs.push_back(empty);
  piece.folds.push_back({piece.positions2d.front(), piece.positions2d.front(), sky::FoldKind::Valley, 20});
  piece.folds.push_back({piece.positions2d.front(), piece.positions2d.front(), sky::FoldKind::Mountain, 20});
  piece.marks.push_back({piece.positions2d.front()});
  piece.marks.push_back({});
  sky::Label blank;
  blank.position = piece.positions2d.front();
  piece.labels.push_back(blank);                 // no text
  blank.text = "7";
  blank.height = 0;                              // no size
  piece.labels.push_back(blank);
  blank.height = 0.004;
  blank.direction = sky::Vec2::Zero();           // no direction
  piece.labels.push_back(blank);
  sky::Page far = pattern.pages.back();          // a tile far off the sheet shows nothing of it
  far.sheetOrigin = sky::Vec2(10, 10);
  far.marks.clear();
  far.number = static_cast<int>(pattern.pages.size()) + 1;
  pattern.pages.push_back(far);
  auto pdf = sky::writePdf(pattern, {});
  ASSERT_TRUE(pdf.ok()) << pdf.error().message;
  if (!haveTool("pdfinfo")) GTEST_SKIP() << "pdfinfo (poppler-utils) is not installed";
  const std::string directory = temporaryDirectory();
  writeBytes(directory + "/degenerate.pdf", pdf->data(), pdf->size());
  const std::string info = run("pdfinfo " + directory + "/degenerate.pdf 2>&1");
  std::smatch pages;
  ASSERT_TRUE(std::regex_search(info, pages, std::regex(R"(Pages:\s+(\d+))"))) << info;
  EXPECT_EQ(std::stoul(pages[1].str()), pattern.pages.size() + 1) << info;
  std::system(("rm -rf " + directory).c_str());
}

TEST(Decimal, FixedPointTextAsPrintfWouldWriteIt) {
  auto text = [](double value, int decimals, bool trim) {
    std::string out = "x";
    sky::appendDecimal(out, value, decimals, trim);
    return out.substr(1);
  };
  EXPECT_EQ(text(12.34567, 4, false), "12.3457");
  EXPECT_EQ(text(0.1, 3, false), "0.100");
  EXPECT_EQ(text(0.1, 3, true), "0.1");
  EXPECT_EQ(text(100, 3, true), "100");
  EXPECT_EQ(text(-1.25, 1, false), "-1.3");  // half away from zero
  EXPECT_EQ(text(-0.00001, 4, false), "0.0000");  // no -0
  EXPECT_EQ(text(-0.0004, 3, true), "0");
  EXPECT_EQ(text(-7.0625, 4, false), "-7.0625");
  EXPECT_EQ(text(123456.789, 2, false), "123456.79");
  EXPECT_EQ(text(0, 4, false), "0.0000");
  for (double value : {0.5, 3.14159, -271.828, 1e-3, 499.9995, -0.02}) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.4f", value);
    EXPECT_EQ(text(value, 4, false), buffer) << value;
  }
  EXPECT_EQ(text(std::nan(""), 2, false).substr(0, 3) == "nan" || text(std::nan(""), 2, false).substr(0, 4) == "-nan", true);
  EXPECT_EQ(text(2e15, 1, false), "2000000000000000.0");
}
