// The pipeline's layout stages: packing (sheets) and printing (pages) are cached apart, so a new page size
// re-prints without re-packing, and output files are made one at a time, when they are asked for.
// On the project's own sample model (public/models/classic.obj, made by `skylantern sample`).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include "core/export/obj.h"
#include "core/pipeline.h"
#include "support/shapes.h"
#include "support/test_support.h"

namespace {

const sky::StageTiming* timingOf(const sky::Design& design, const std::string& stage) {
  for (const auto& timing : design.timings)
    if (timing.stage == stage) return &timing;
  return nullptr;
}

sky::Pipeline classicPipeline() {
  auto bytes = skytest::readFile(std::string(SKY_SOURCE_DIR) + "/public/models/classic.obj");
  EXPECT_TRUE(bytes.has_value());
  sky::Pipeline pipeline;
  pipeline.setModel("classic.obj", bytes ? *bytes : std::vector<std::uint8_t>{});
  return pipeline;
}

// A torus lying flat (its axis along z, resting on z = 0), `around` × `roundTube` quads split in two.
sky::Mesh flatTorus(double major, double tube, int around, int roundTube) {
  sky::Mesh mesh = skytest::torus(major, tube, around, roundTube);
  for (sky::Vec3& p : mesh.positions) p.z() += tube;
  return mesh;
}

// A closed disc lying flat: radius 50, thickness 3 (a coin, in mm), `sides` round its rim.
sky::Mesh coin(int sides) {
  sky::Mesh mesh;
  for (double z : {0.0, 3.0}) {
    mesh.positions.emplace_back(0, 0, z);
    for (int i = 0; i < sides; ++i)
      mesh.positions.emplace_back(50 * std::cos(2 * M_PI * i / sides), 50 * std::sin(2 * M_PI * i / sides), z);
  }
  const int top = sides + 1;
  for (int i = 0; i < sides; ++i) {
    const int a = 1 + i, b = 1 + (i + 1) % sides;
    mesh.triangles.push_back({0, b, a});
    mesh.triangles.push_back({top, top + a, top + b});
    mesh.triangles.push_back({a, b, top + b});
    mesh.triangles.push_back({a, top + b, top + a});
  }
  return mesh;
}

std::vector<std::uint8_t> objBytes(const sky::Mesh& mesh) {
  const std::string text = sky::writeObj(mesh, "shape");
  return {text.begin(), text.end()};
}

sky::Result<std::shared_ptr<const sky::Design>> designOf(const sky::Mesh& mesh, const sky::DesignParams& params) {
  sky::Pipeline pipeline;
  pipeline.setModel("shape.obj", objBytes(mesh));
  return pipeline.run(params);
}

bool anyContains(const std::vector<std::string>& notes, const std::string& text) {
  return std::any_of(notes.begin(), notes.end(), [&](const std::string& note) { return note.find(text) != std::string::npos; });
}

}  // namespace

TEST(Pipeline, APageChangeReprintsWithoutRepacking) {
  sky::Pipeline pipeline = classicPipeline();
  sky::DesignParams params;
  params.sheet = sky::PaperSize{"500x750", 500, 750};  // tissue, printed tiled on A4
  auto first = pipeline.run(params);
  ASSERT_TRUE(first.ok()) << first.error().message;
  const sky::Pattern& before = (*first)->pattern;
  ASSERT_EQ(before.printMode, "tiled");
  ASSERT_FALSE(timingOf(**first, "layout")->cached);

  params.page = sky::PaperSize{"a3", 297, 420};
  auto second = pipeline.run(params);
  ASSERT_TRUE(second.ok()) << second.error().message;
  EXPECT_TRUE(timingOf(**second, "pieces")->cached);
  EXPECT_TRUE(timingOf(**second, "layout")->cached) << "a new page must not re-pack the sheets";
  EXPECT_FALSE(timingOf(**second, "pages")->cached);
  const sky::Pattern& after = (*second)->pattern;
  // The same sheets, placed the same way; fewer, larger tiles.
  ASSERT_EQ(after.pieces.size(), before.pieces.size());
  EXPECT_EQ(after.sheetCount, before.sheetCount);
  for (std::size_t i = 0; i < after.pieces.size(); ++i) {
    EXPECT_EQ(after.pieces[i].sheet, before.pieces[i].sheet);
    EXPECT_EQ(after.pieces[i].translation, before.pieces[i].translation);
  }
  EXPECT_LT(after.pages.size(), before.pages.size());
  for (const sky::Page& page : after.pages) {
    EXPECT_NEAR(std::min(page.width, page.height), 0.297, 1e-9);
    EXPECT_NEAR(std::max(page.width, page.height), 0.420, 1e-9);
  }

  // A page that turns tiled into direct printing re-packs: a direct sheet keeps room for the page legend.
  params.sheet = sky::PaperSize{"a4", 210, 297};
  params.page = sky::PaperSize{"a4", 210, 297};
  auto direct = pipeline.run(params);
  ASSERT_TRUE(direct.ok()) << direct.error().message;
  EXPECT_EQ((*direct)->pattern.printMode, "direct");
  EXPECT_EQ((*direct)->pattern.pages.size(), static_cast<std::size_t>((*direct)->pattern.sheetCount));
  params.page = sky::PaperSize{"a3", 297, 420};  // A4 sheets fit A3 pages: still direct, no re-pack
  auto directOnA3 = pipeline.run(params);
  ASSERT_TRUE(directOnA3.ok()) << directOnA3.error().message;
  EXPECT_TRUE(timingOf(**directOnA3, "layout")->cached);
}

TEST(Pipeline, FilesAreMadeOneAtATimeByName) {
  sky::Pipeline pipeline = classicPipeline();
  auto design = pipeline.run(sky::DesignParams{});
  ASSERT_TRUE(design.ok()) << design.error().message;
  const std::vector<std::string> names = sky::designFileNames(**design);
  const int sheets = (*design)->pattern.sheetCount;
  ASSERT_GE(sheets, 1);
  EXPECT_EQ(names.size(), 6u + sheets);
  for (const char* name : {"report.json", "optimized.obj", "lantern.obj", "pattern.json", "pattern.pdf", "pattern.dxf"})
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  EXPECT_NE(std::find(names.begin(), names.end(), "sheet-" + std::to_string(sheets) + ".svg"), names.end());

  auto pdf = sky::designFile(**design, "pattern.pdf");
  ASSERT_TRUE(pdf.ok()) << pdf.error().message;
  ASSERT_GT(pdf->bytes.size(), 1000u);
  EXPECT_EQ(std::string(pdf->bytes.begin(), pdf->bytes.begin() + 5), "%PDF-");
  auto svg = sky::designFile(**design, "sheet-1.svg");
  ASSERT_TRUE(svg.ok()) << svg.error().message;
  EXPECT_NE(std::string(svg->bytes.begin(), svg->bytes.end()).find("<g id=\"cut\""), std::string::npos);

  // The whole set is the same files, byte for byte (the PDF aside: libharu stamps the time into it).
  auto files = sky::designFiles(**design);
  ASSERT_TRUE(files.ok()) << files.error().message;
  ASSERT_EQ(files->size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ((*files)[i].name, names[i]);
    if (names[i] == "pattern.pdf") continue;
    auto one = sky::designFile(**design, names[i]);
    ASSERT_TRUE(one.ok()) << names[i];
    EXPECT_EQ(one->bytes, (*files)[i].bytes) << names[i];
  }

  for (const char* wrong : {"sheet-0.svg", "sheet-999.svg", "sheet-x.svg", "pattern.png"}) {
    auto missing = sky::designFile(**design, wrong);
    ASSERT_FALSE(missing.ok()) << wrong;
    EXPECT_NE(missing.error().message.find("no output file"), std::string::npos) << missing.error().message;
  }
}

// The pieces stage is given the room the packer keeps for a piece with its tabs (pieceRoomOnSheet), so a
// smooth model printed straight on Letter, whose largest pieces the pieces stage sized to the whole sheet, no
// longer fails with "piece A23 (176 × 248 mm with its tabs) does not fit the sheet's usable 196 × 247 mm".
TEST(Pipeline, EveryPieceFitsADirectPrintedSheet) {
  SKY_REQUIRE_TESTDATA();
  auto bytes = skytest::readFile(skytest::testdataPath("good/trimesh/Duck.glb"));
  ASSERT_TRUE(bytes.has_value());
  sky::Pipeline pipeline;
  pipeline.setModel("Duck.glb", *bytes);
  sky::DesignParams params;
  params.sheet = sky::PaperSize{"letter", 215.9, 279.4};
  params.page = sky::PaperSize{"letter", 215.9, 279.4};
  auto design = pipeline.run(params);
  ASSERT_TRUE(design.ok()) << design.error().message;
  const sky::Pattern& pattern = (*design)->pattern;
  ASSERT_EQ(pattern.printMode, "direct");

  sky::LayoutParams layout;
  layout.sheetWidth = 0.2159;
  layout.sheetHeight = 0.2794;
  layout.sheetMargin = params.materials.sheetMarginMm / 1000;
  layout.pageWidth = 0.2159;
  layout.pageHeight = 0.2794;
  layout.tabWidth = params.tabMm / 1000;
  auto usable = sky::usableSheetArea(layout);
  auto room = sky::pieceRoomOnSheet(layout);
  ASSERT_TRUE(usable.ok() && room.ok());
  // Margins all round and the page's legend at the bottom; then the ring tabs (1.8 × 8 mm) and a 2 mm cell.
  EXPECT_NEAR(usable->second.y() - usable->first.y(), 0.2794 - 2 * layout.sheetMargin - layout.footerHeight, 1e-12);
  EXPECT_NEAR(room->x(), 0.2159 - 2 * layout.sheetMargin - 2 * 0.0144 - 0.002, 1e-12);
  EXPECT_NEAR(room->y(), 0.2794 - 2 * layout.sheetMargin - layout.footerHeight - 2 * 0.0144 - 0.002, 1e-12);

  // Each piece as the pieces stage made it fits the room in some rotation (half-degree steps, either way
  // round); each piece as printed, with its tabs, the sheet's usable area.
  double tallest = 0;
  for (const sky::Piece& piece : (*design)->pieces.pieces.pieces) {
    double slack = -1e300, longest = 0;
    for (int step = 0; step < 360; ++step) {
      const double angle = step * M_PI / 360, c = std::cos(angle), s = std::sin(angle);
      sky::Vec2 low = sky::Vec2::Constant(1e300), high = sky::Vec2::Constant(-1e300);
      for (const sky::Vec2& p : piece.positions2d) {
        const sky::Vec2 turned(c * p.x() - s * p.y(), s * p.x() + c * p.y());
        low = low.cwiseMin(turned), high = high.cwiseMax(turned);
      }
      const sky::Vec2 size = high - low;
      slack = std::max(slack, std::min(room->x() - size.x(), room->y() - size.y()));
      longest = std::max(longest, std::max(size.x(), size.y()));
    }
    EXPECT_GE(slack, -1e-3) << piece.name << " does not fit the room in any rotation";
    tallest = std::max(tallest, std::min(longest, room->y()));
  }
  EXPECT_GT(tallest, 0.8 * room->y()) << "the largest pieces use the room (the sheet limits them)";
  for (const sky::PatternPiece& piece : pattern.pieces) {
    std::vector<sky::Polygon2> shapes{piece.outlinePolygon()};
    for (const sky::PlacedTab& tab : piece.tabs) shapes.push_back(tab.polygon);
    for (const sky::Polygon2& shape : shapes)
      for (const sky::Vec2& p : shape) {
        EXPECT_GE(p.x(), usable->first.x() - 1e-9) << piece.id;
        EXPECT_GE(p.y(), usable->first.y() - 1e-9) << piece.id;
        EXPECT_LE(p.x(), usable->second.x() + 1e-9) << piece.id;
        EXPECT_LE(p.y(), usable->second.y() + 1e-9) << piece.id;
      }
  }
}

// A model that stands clearly one way is not tipped over when no cut works that way up. A coin lying flat
// (the cut above 2% is a flat sliver) was stood on its edge: a 5.8 m lantern of 567 pieces that cannot fly.
// Now it is refused, with the reason and what the other axes would give.
TEST(Pipeline, AFlatCoinIsNotStoodOnItsEdge) {
  auto design = designOf(coin(48), sky::DesignParams{});
  ASSERT_FALSE(design.ok()) << "designed standing on " << (*design)->upAxis;
  const std::string& message = design.error().message;
  EXPECT_EQ(design.error().kind, sky::Error::Kind::CannotBuild);
  EXPECT_NE(message.find("no cut works with the guessed up axis +z: the part above the cut at 2% is a flat sliver"),
            std::string::npos) << message;
  EXPECT_NE(message.find("not turned onto another axis"), std::string::npos) << message;
  EXPECT_NE(message.find("Up in the Model panel, --up on the command line"), std::string::npos) << message;
  EXPECT_NE(message.find("+y"), std::string::npos) << message;  // standing on its edge is left to the user
}

// A torus lying flat: every horizontal plane leaves two openings (round the hole and outside). It was stood on
// its rim and cut at 78% above the hole, a wedge; now it is refused and the message says which axes work. With
// the axis given, a standing ring is cut at 2% and keeps its hole, and no note says the axis was guessed.
TEST(Pipeline, AFlatTorusIsRefusedUntilTheUserStandsItUp) {
  const sky::Mesh torus = flatTorus(1.0, 0.4, 10, 5);
  auto guessed = designOf(torus, sky::DesignParams{});
  ASSERT_FALSE(guessed.ok()) << "designed standing on " << (*guessed)->upAxis;
  const std::string& message = guessed.error().message;
  EXPECT_NE(message.find("guessed up axis +z: no cut from 2% to 95% leaves exactly one opening"), std::string::npos)
      << message;
  EXPECT_NE(message.find("2 openings from 2% to 95%"), std::string::npos) << message;
  EXPECT_NE(message.find("with +y, -y, +x or -x the automatic cut is at 2%"), std::string::npos) << message;

  sky::DesignParams standing;
  standing.prepare.up = "+y";
  auto design = designOf(torus, standing);
  ASSERT_TRUE(design.ok()) << design.error().message;
  EXPECT_EQ((*design)->upAxis, "+y");
  EXPECT_DOUBLE_EQ((*design)->cut.heightFraction, 0.02);
  EXPECT_EQ((*design)->cut.handles, 1);
  EXPECT_FALSE(anyContains((*design)->warnings, "up axis guessed")) << "the user gave the axis";
  EXPECT_FALSE(anyContains((*design)->intake.report.warnings, "up axis guessed"));
  const nlohmann::json report = sky::reportJson(**design);
  for (const auto& warning : report["warnings"]) EXPECT_EQ(warning.get<std::string>().find("up axis guessed"), std::string::npos);
  for (const auto& warning : report["input"]["warnings"])
    EXPECT_EQ(warning.get<std::string>().find("up axis guessed"), std::string::npos);
}

// A block with a square tunnel through it stands as well on every face, so its guess is only the .obj habit
// (+y), along the tunnel: every plane leaves two openings. Such a guess gives way, with a note, to the axis
// whose cut keeps the most: +z, cut at 2% with the tunnel kept as a handle.
TEST(Pipeline, AnArbitraryGuessGivesWayToTheAxisThatKeepsTheMost) {
  std::set<std::array<int, 3>> cells;
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y)
      for (int z = 0; z < 3; ++z)
        if (!(x == 1 && z == 1)) cells.insert({x, y, z});
  auto design = designOf(skytest::voxelBoundary(cells), sky::DesignParams{});
  ASSERT_TRUE(design.ok()) << design.error().message;
  EXPECT_EQ((*design)->intake.report.upGuess, "+y");
  EXPECT_EQ((*design)->intake.report.upGuessBasis, "convention");
  EXPECT_EQ((*design)->upAxis, "+z");
  EXPECT_DOUBLE_EQ((*design)->cut.heightFraction, 0.02);
  EXPECT_EQ((*design)->cut.handles, 1);
  EXPECT_TRUE(anyContains((*design)->warnings, "no cut works with the guessed up axis +y")) << "said, not silent";
  EXPECT_TRUE(anyContains((*design)->warnings, "so it stands on +z"));
  EXPECT_FALSE(anyContains((*design)->warnings, "up axis guessed as +y")) << "the guess was not kept";
}
