// The pattern files of one design, written side by side as `skylantern design --out DIR` writes them
// (pattern.json, pattern.pdf, sheet-N.svg, pattern.dxf), checked against each other: the same sheets, pages
// and pieces everywhere, and seams that close up (each seam as long on both pieces as in 3D).
// SKY_KEEP_PATTERN_FILES=DIR keeps the files there (to look at them: pdftoppm -r 150 -png).
#define SKY_PATTERN_PIECES_ONLY
#include "layout_test.cpp"

#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

#include "core/export/dxf.h"
#include "core/export/pattern_json.h"
#include "core/export/pdf.h"
#include "core/export/svg.h"
#include "core/pipeline.h"
#include "support/test_support.h"

using namespace patterntest;

namespace {

struct Written {
  std::string directory;
  nlohmann::json json;
  int svgCount = 0;
};

// `wholeSlitOpening`: the tabs' (negative: as layoutPattern makes them).
Written writeAll(const PieceSet& set, const sky::LayoutParams& params, const std::string& name, double wholeSlitOpening = -1) {
  Written written;
  const char* keep = std::getenv("SKY_KEEP_PATTERN_FILES");
  if (keep && *keep) {
    written.directory = std::string(keep) + "/" + name;
    std::system(("mkdir -p " + written.directory).c_str());
  } else {
    char pattern[] = "/tmp/skylantern-files-XXXXXX";
    written.directory = mkdtemp(pattern) ? pattern : "";
  }
  sky::TabParams tabParams = sky::tabParamsOf(params);
  if (wholeSlitOpening >= 0) tabParams.wholeSlitOpening = wholeSlitOpening;
  auto tabs = sky::glueTabs(set, tabParams);
  EXPECT_TRUE(tabs.ok()) << (tabs.ok() ? "" : tabs.error().message);
  if (!tabs.ok()) return written;
  auto sheets = sky::layoutSheets(set, *tabs, params);
  EXPECT_TRUE(sheets.ok()) << (sheets.ok() ? "" : sheets.error().message);
  if (!sheets.ok()) return written;
  auto laid = sky::paginatePattern(*sheets, params);
  EXPECT_TRUE(laid.ok()) << (laid.ok() ? "" : laid.error().message);
  if (!laid.ok() || written.directory.empty()) return written;
  written.json = sky::patternJson(*laid);
  std::ofstream(written.directory + "/pattern.json") << written.json.dump(1);
  const auto svgs = sky::writeSheetSvgs(*laid);
  for (std::size_t i = 0; i < svgs.size(); ++i) {
    std::ofstream(written.directory + "/sheet-" + std::to_string(i + 1) + ".svg") << svgs[i];
  }
  written.svgCount = static_cast<int>(svgs.size());
  std::ofstream(written.directory + "/pattern.dxf") << sky::writeDxf(*laid);
  sky::GuideInfo guide;
  guide.modelName = params.modelName;
  guide.ringDiameter = 0.2;
  guide.wires = {"2 cross wires of 220 mm"};
  guide.fuelCell = "The fuel cell hangs where the wires cross";
  guide.flightVerdict = "It flies with a 20% margin at 333 K.";
  auto pdf = sky::writePdf(*laid, guide);
  EXPECT_TRUE(pdf.ok());
  if (pdf.ok()) {
    std::ofstream(written.directory + "/pattern.pdf", std::ios::binary)
        .write(reinterpret_cast<const char*>(pdf->data()), static_cast<std::streamsize>(pdf->size()));
  }
  return written;
}

void removeUnlessKept(const Written& written) {
  const char* keep = std::getenv("SKY_KEEP_PATTERN_FILES");
  if (!(keep && *keep) && !written.directory.empty()) std::system(("rm -rf " + written.directory).c_str());
}

int pdfPages(const std::string& path) {
  if (std::system("command -v pdfinfo >/dev/null 2>&1") != 0) return -1;
  FILE* pipe = popen(("pdfinfo " + path + " 2>&1").c_str(), "r");
  std::string info;
  char buffer[1024];
  while (std::size_t read = std::fread(buffer, 1, sizeof buffer, pipe)) info.append(buffer, read);
  pclose(pipe);
  std::smatch match;
  return std::regex_search(info, match, std::regex(R"(Pages:\s+(\d+))")) ? std::stoi(match[1]) : 0;
}

// From pattern.json alone: every seam has the same length on both sides, equal to its 3D length, and the
// DXF carries every piece id as text.
void expectFilesAgree(const Written& written, const PieceSet& set) {
  const auto& json = written.json;
  ASSERT_TRUE(json.contains("pieces"));
  EXPECT_EQ(written.svgCount, json["sheets"].get<int>());
  const int pages = pdfPages(written.directory + "/pattern.pdf");
  if (pages >= 0) EXPECT_EQ(pages, 1 + json["print"]["pages"].get<int>());  // the guide, then the pattern
  if (json["print"]["mode"] == "direct") EXPECT_EQ(json["print"]["pages"], json["sheets"]);
  std::ifstream dxfFile(written.directory + "/pattern.dxf");
  std::stringstream dxf;
  dxf << dxfFile.rdbuf();
  std::map<int, std::vector<double>> lengths2d;  // per seam: one length per side (chain)
  std::map<int, double> length3d;
  for (std::size_t index = 0; index < json["pieces"].size(); ++index) {
    const auto& piece = json["pieces"][index];
    EXPECT_NE(dxf.str().find("\n1\n" + piece["id"].get<std::string>() + "\n"), std::string::npos) << piece["id"];
    const Piece& source = set.pieces[index];
    ASSERT_EQ(piece["outline"].size(), source.outline.size());
    for (const sky::OutlineChain& chain : sky::outlineChains(source)) {
      if (chain.seam < 0) continue;
      double length = 0, spatial = 0;
      for (int edge : chain.edges) {
        const int next = (edge + 1) % static_cast<int>(source.outline.size());
        const auto& a = piece["outline"][edge];
        const auto& b = piece["outline"][next];
        length += std::hypot(a[0].get<double>() - b[0].get<double>(), a[1].get<double>() - b[1].get<double>());
        const auto& p = piece["vertices3d"][source.outline[edge]];
        const auto& q = piece["vertices3d"][source.outline[next]];
        spatial += std::sqrt(std::pow(p[0].get<double>() - q[0].get<double>(), 2) + std::pow(p[1].get<double>() - q[1].get<double>(), 2) +
                             std::pow(p[2].get<double>() - q[2].get<double>(), 2));
      }
      lengths2d[chain.seam].push_back(length);
      length3d[chain.seam] = spatial;
    }
  }
  for (const auto& [seam, sides] : lengths2d) {
    ASSERT_EQ(sides.size(), 2u) << "seam " << seam;
    EXPECT_NEAR(sides[0], sides[1], 0.01) << "seam " << seam;  // mm (json rounds to the micrometre)
    EXPECT_NEAR(sides[0], length3d[seam], 0.01) << "seam " << seam;
  }
}

}  // namespace

TEST(PatternFiles, SphereLanternTiledOnTissue) {
  sky::LayoutParams params;
  params.modelName = "sphere";
  const PieceSet set = sphereLantern();
  const Written written = writeAll(set, params, "sphere");
  expectFilesAgree(written, set);
  EXPECT_EQ(written.json["print"]["mode"], "tiled");
  removeUnlessKept(written);
}

TEST(PatternFiles, FrustumLanternTiled) {
  sky::LayoutParams params;
  params.modelName = "frustum";
  const PieceSet set = frustumLantern();
  const Written written = writeAll(set, params, "frustum");
  expectFilesAgree(written, set);
  removeUnlessKept(written);
}

TEST(PatternFiles, CylinderLanternDirectOnA3) {
  sky::LayoutParams params;
  params.modelName = "cylinder";
  params.sheetWidth = params.pageWidth = 0.297;
  params.sheetHeight = params.pageHeight = 0.420;
  const PieceSet set = cylinderLantern(12, 0.08, 0.3, 3);
  const Written written = writeAll(set, params, "cylinder");
  expectFilesAgree(written, set);
  EXPECT_EQ(written.json["print"]["mode"], "direct");
  removeUnlessKept(written);
}

namespace {
std::string fileText(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}
}  // namespace

TEST(PatternFiles, GlueStripOfASlitInEveryFile) {
  sky::LayoutParams params;
  params.modelName = "slit cone";
  // A disk cut along a radius all along (nothing left whole): its sides touch, no tab or flap fits between them.
  const PieceSet set = slitCone(0.1, 0);
  const Written written = writeAll(set, params, "slit-cone", 0);
  expectFilesAgree(written, set);
  // pattern.json: a tab of A1 flagged as a glue strip, with its own sheet and centre line, 16 mm wide.
  const auto& tabs = written.json["pieces"][0]["tabs"];
  int strips = 0;
  for (const auto& tab : tabs) {
    if (!tab.value("glue_strip", false)) continue;
    ++strips;
    EXPECT_EQ(tab["seam"], 1);
    EXPECT_GE(tab["sheet"].get<int>(), 1);
    EXPECT_LE(tab["sheet"].get<int>(), written.json["sheets"].get<int>());
    ASSERT_EQ(tab["centre"].size(), 2u);
    sky::Polygon2 polygon;
    for (const auto& point : tab["polygon"]) polygon.emplace_back(point[0].get<double>(), point[1].get<double>());
    const auto& a = tab["centre"][0];
    const auto& b = tab["centre"][1];
    const double length = std::hypot(a[0].get<double>() - b[0].get<double>(), a[1].get<double>() - b[1].get<double>());
    EXPECT_NEAR(length, 100.0, 0.01);
    EXPECT_NEAR(std::abs(sky::signedArea(polygon)), 16 * length, 0.5);  // mm²
  }
  EXPECT_EQ(strips, 1);
  // Drawn in the SVG (cut and tab layers, its labels), the DXF and the PDF.
  std::string svg;
  for (int sheet = 1; sheet <= written.svgCount; ++sheet) svg += fileText(written.directory + "/sheet-" + std::to_string(sheet) + ".svg");
  EXPECT_NE(svg.find(">glue strip</text>"), std::string::npos);
  EXPECT_NE(fileText(written.directory + "/pattern.dxf").find("\n1\nglue strip\n"), std::string::npos);
  if (std::system("command -v pdftotext >/dev/null 2>&1") == 0) {
    std::system(("pdftotext " + written.directory + "/pattern.pdf " + written.directory + "/pattern.txt").c_str());
    const std::string text = fileText(written.directory + "/pattern.txt");
    EXPECT_NE(text.find("glue strip"), std::string::npos);   // on its page
    EXPECT_NE(text.find("1 glue strip "), std::string::npos);  // and explained in the guide
  }
  removeUnlessKept(written);
}

namespace {

double distanceToEdge(const Vec2& point, const Vec2& a, const Vec2& b) {
  const Vec2 along = b - a;
  const double t = along.squaredNorm() > 0 ? std::clamp((point - a).dot(along) / along.squaredNorm(), 0.0, 1.0) : 0.0;
  return (point - (a + t * along)).norm();
}

// Every seam number printed on a piece has a cut edge of its seam beside it: one no farther than the number
// is placed from its edge (2.5 mm plus half its height), not a stretch left whole.
void expectSeamNumbersBesideCutEdges(const sky::TabsResult& tabs, const sky::Pattern& pattern) {
  std::set<std::pair<int, int>> whole;  // (piece, outline edge)
  for (const auto& stretch : tabs.wholeStretches) {
    for (int edge : stretch.edges) whole.insert({stretch.piece, edge});
  }
  int numbers = 0;
  for (const auto& placed : pattern.pieces) {
    const sky::Polygon2 outline = placed.outlinePolygon();
    const int count = static_cast<int>(outline.size());
    for (const auto& label : placed.labels) {
      if (label.kind != sky::LabelKind::Seam) continue;
      ++numbers;
      double nearestCut = 1e300, nearestWhole = 1e300;
      for (int edge = 0; edge < count; ++edge) {
        if (placed.outlineSeam[edge] != label.seam) continue;
        double& nearest = whole.count({placed.piece, edge}) ? nearestWhole : nearestCut;
        nearest = std::min(nearest, distanceToEdge(label.position, outline[edge], outline[(edge + 1) % count]));
      }
      EXPECT_LE(nearestCut, 0.0025 + label.height / 2 + 1e-6)
          << "seam " << label.seam << " printed on " << placed.id << " with no cut edge of it beside (the nearest "
          << nearestCut * 1000 << " mm away; a stretch left whole " << nearestWhole * 1000 << " mm)";
    }
  }
  EXPECT_GT(numbers, 0);
}

// The real pieces of a mesh (the pieces stage leaves wide pieces joined to themselves along their bands, so
// there are many slits): every seam gets a tab or a glue strip, edge by edge; seam numbers only beside cut
// edges; nothing overlaps on the sheets.
void expectRealMeshGlued(const std::string& file) {
  const std::string path = skytest::testdataPath(file);
  sky::Pipeline pipeline;
  auto bytes = skytest::readFile(path);
  ASSERT_TRUE(bytes.has_value()) << path;
  pipeline.setModel(path.substr(path.rfind('/') + 1), std::move(*bytes));
  auto design = pipeline.run(sky::DesignParams{});
  ASSERT_TRUE(design.ok()) << design.error().message;
  const PieceSet& set = (*design)->pieces.pieces;
  const sky::Pattern& pattern = (*design)->pattern;
  EXPECT_EQ(pattern.ungluedSeams, 0);
  EXPECT_EQ(pattern.seamsWithTabs + pattern.seamsWithGlueStripsOnly, pattern.seamCount);
  // Per seam, from the pattern itself: a tab on some piece or a strip.
  std::set<int> glued;
  for (const auto& piece : pattern.pieces) {
    for (const auto& tab : piece.tabs) glued.insert(tab.seam);
  }
  for (const auto& strip : pattern.glueStrips) glued.insert(strip.seam);
  // Or left whole (a slit not cut, so nothing to glue): the seam is then no seam of the pattern's count.
  auto tabs = sky::glueTabs(set, sky::tabParamsOf(sky::LayoutParams{}));
  ASSERT_TRUE(tabs.ok()) << tabs.error().message;
  // Edge by edge: under a tab or a strip, left whole, or bare for at most closedEndBareLength on a tabbed
  // seam (a slit cut in several chains once left 14-35 mm stretches bare, whose partners the two-colouring
  // had put on the same side).
  expectEverySeamGlued(set, *tabs, sky::tabParamsOf(sky::LayoutParams{}), true);
  expectSeamNumbersBesideCutEdges(*tabs, pattern);
  std::set<int> whole;
  for (const auto& stretch : tabs->wholeStretches) whole.insert(stretch.seam);
  std::set<int> cut(tabs->seamIds.begin(), tabs->seamIds.end());
  EXPECT_EQ(static_cast<int>(cut.size()), pattern.seamCount);
  for (const auto& piece : set.pieces) {
    for (int seam : piece.outlineSeam) {
      if (seam < 0) continue;
      EXPECT_TRUE(glued.count(seam) || (whole.count(seam) && !cut.count(seam))) << "seam " << seam << " of " << piece.name << " has no glue";
    }
  }
  // The strips are packed clear of the pieces and each other, inside the margins.
  const Vec2 low(pattern.sheetMargin, pattern.sheetMargin);
  const Vec2 high(pattern.sheetWidth - pattern.sheetMargin, pattern.sheetHeight - pattern.sheetMargin);
  std::vector<std::vector<sky::Polygon2>> onSheet(pattern.sheetCount);
  for (const auto& piece : pattern.pieces) {
    for (const auto& polygon : piecePolygons(piece)) onSheet[piece.sheet].push_back(polygon);
  }
  for (const auto& strip : pattern.glueStrips) {
    EXPECT_LT(sky::areaOutsideRectangle({strip.polygon}, low, high), 1e-12);
    EXPECT_LT(sky::intersectionArea({strip.polygon}, onSheet[strip.sheet]), 1e-12) << "strip of seam " << strip.seam;
    onSheet[strip.sheet].push_back(strip.polygon);
  }
  // No speck of a cut line: every loop the scissors follow is at least 1 mm across.
  for (const auto& piece : pattern.pieces) {
    for (const auto& loop : piece.cut) {
      ASSERT_GE(loop.size(), 3u) << piece.id;
      Vec2 low = loop.front(), high = loop.front();
      for (const Vec2& point : loop) {
        low = low.cwiseMin(point);
        high = high.cwiseMax(point);
      }
      EXPECT_GE((high - low).norm(), 0.001) << piece.id << " has a cut loop " << (high - low).norm() * 1000 << " mm across";
    }
  }
  double stripLength = 0;
  for (const auto& strip : pattern.glueStrips) stripLength += strip.length;
  int flaps = 0;
  for (const auto& piece : pattern.pieces) {
    for (const auto& tab : piece.tabs) flaps += tab.wedgeFill ? 1 : 0;
  }
  std::printf("%s: %zu pieces, %d seams (%d with tabs, %d with glue strips only), %d seam tabs (%d wedge flaps), %zu glue "
              "strips (%.2f m), %d sheets; %d slits left whole, %.1f m uncut\n",
              file.c_str(), set.pieces.size(), pattern.seamCount, pattern.seamsWithTabs, pattern.seamsWithGlueStripsOnly,
              pattern.seamTabCount, flaps, pattern.glueStrips.size(), stripLength, pattern.sheetCount, pattern.seamsLeftWhole,
              pattern.wholeSlitLength);
}

}  // namespace

TEST(PatternFiles, EverySeamOfPenguinIsGlued) {
  SKY_REQUIRE_TESTDATA();
  expectRealMeshGlued("good/odedstein-meshes/penguin.obj");
}

TEST(PatternFiles, EverySeamOfSpotIsGlued) {
  SKY_REQUIRE_TESTDATA();
  expectRealMeshGlued("good/odedstein-meshes/spot.obj");
}

TEST(PatternFiles, EverySeamOfKoalaIsGlued) {
  SKY_REQUIRE_TESTDATA();
  expectRealMeshGlued("good/odedstein-meshes/koala.obj");
}

TEST(PatternFiles, EverySeamOfDuckIsGlued) {
  SKY_REQUIRE_TESTDATA();
  expectRealMeshGlued("good/trimesh/Duck.glb");
}

TEST(PatternFiles, GlueStripPrintedDirectOnA4) {
  sky::LayoutParams params;
  params.modelName = "slit cone";
  params.sheetWidth = params.pageWidth = 0.210;
  params.sheetHeight = params.pageHeight = 0.297;
  const PieceSet set = slitCone(0.07, 0);  // a disk cut along a radius, all along
  const Written written = writeAll(set, params, "slit-cone-a4", 0);
  expectFilesAgree(written, set);
  EXPECT_EQ(written.json["print"]["mode"], "direct");
  int strips = 0;
  for (const auto& tab : written.json["pieces"][0]["tabs"]) strips += tab.value("glue_strip", false) ? 1 : 0;
  EXPECT_EQ(strips, 1);
  if (std::system("command -v pdftotext >/dev/null 2>&1") == 0) {
    std::system(("pdftotext " + written.directory + "/pattern.pdf " + written.directory + "/pattern.txt").c_str());
    EXPECT_NE(fileText(written.directory + "/pattern.txt").find("glue strip"), std::string::npos);
  }
  removeUnlessKept(written);
}

TEST(PatternFiles, WedgeFlapOfASlitInEveryFile) {
  // A cone 8 mm high cut along a ruling opens 2 mm at the rim: the wedge is a flap of the piece's own paper,
  // listed in pattern.json as a tab flagged wedge_fill, cut along the other side only; no glue strip.
  sky::LayoutParams params;
  params.modelName = "wedge cone";
  const PieceSet set = slitCone(0.1, 0.008);
  const Written written = writeAll(set, params, "wedge-cone");
  expectFilesAgree(written, set);
  int flaps = 0, strips = 0;
  for (const auto& tab : written.json["pieces"][0]["tabs"]) {
    strips += tab.value("glue_strip", false) ? 1 : 0;
    if (!tab.value("wedge_fill", false)) continue;
    ++flaps;
    EXPECT_EQ(tab["seam"], 1);
    sky::Polygon2 polygon;
    for (const auto& point : tab["polygon"]) polygon.emplace_back(point[0].get<double>(), point[1].get<double>());
    // mm²: the 2 mm wedge along 100 mm, less the 0.2 mm kerf (see Tabs.ANarrowWedgeIsFilledByAFlapOfItsOwnPaper).
    EXPECT_NEAR(std::abs(sky::signedArea(polygon)), 80, 8);
  }
  EXPECT_EQ(flaps, 1);
  EXPECT_EQ(strips, 0);
  // The cut line goes round the piece and the flap: one loop in the SVG's cut layer per piece.
  const std::string svg = fileText(written.directory + "/sheet-1.svg");
  EXPECT_EQ(svg.find(">glue strip</text>"), std::string::npos);
  // The guide says what to do with it.
  if (std::system("command -v pdftotext >/dev/null 2>&1") == 0) {
    std::system(("pdftotext " + written.directory + "/pattern.pdf " + written.directory + "/pattern.txt").c_str());
    EXPECT_NE(fileText(written.directory + "/pattern.txt").find("1 narrow slit (darts)"), std::string::npos);
  }
  removeUnlessKept(written);
}
