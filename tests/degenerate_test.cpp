// Degenerate inputs through the whole pipeline (issue 8): a flat mesh, needle triangles, coordinates around
// 1e-6 and 1e6, duplicate faces, a cube that is all features, an empty file, NaN coordinates, and a few more.
// Each must give a valid design (pieces, a size, every output file) or an Error whose message says what is
// wrong and what to try — never a crash or a hang. Each case is small: the working resolution is low.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/pipeline.h"
#include "support/shapes.h"

namespace {

// OBJ text with round-trip precision (the writers of core/export round to what paper needs).
std::vector<std::uint8_t> objBytes(const sky::Mesh& mesh) {
  std::string text;
  char line[128];
  for (const sky::Vec3& p : mesh.positions) {
    std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", p.x(), p.y(), p.z());
    text += line;
  }
  for (const auto& t : mesh.triangles) {
    std::snprintf(line, sizeof line, "f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1);
    text += line;
  }
  return {text.begin(), text.end()};
}

std::vector<std::uint8_t> bytesOf(const std::string& text) { return {text.begin(), text.end()}; }

sky::DesignParams smallParams() {
  sky::DesignParams params;
  params.prepare.targetTriangles = 1500;
  params.prepare.up = "+z";
  return params;
}

sky::Result<std::shared_ptr<const sky::Design>> design(const std::string& name, std::vector<std::uint8_t> bytes,
                                                      const sky::DesignParams& params = smallParams()) {
  sky::Pipeline pipeline;
  pipeline.setModel(name, std::move(bytes));
  return pipeline.run(params);
}

// A valid design: pieces that cover the surface, a finite positive size, and every output file.
void expectValidDesign(const sky::Result<std::shared_ptr<const sky::Design>>& result) {
  ASSERT_TRUE(result.ok()) << result.error().message;
  const sky::Design& d = *result.value();
  EXPECT_GT(d.pieces.pieceCount, 0);
  EXPECT_FALSE(d.pieces.pieces.pieces.empty());
  EXPECT_TRUE(std::isfinite(d.flight.scale) && d.flight.scale > 0) << d.flight.scale;
  EXPECT_TRUE(std::isfinite(d.builtFlight.heightM) && d.builtFlight.heightM > 0);
  EXPECT_GT(d.pattern.sheetCount, 0);
  EXPECT_EQ(d.pattern.pieces.size(), d.pieces.pieces.pieces.size());
  for (const sky::Piece& piece : d.pieces.pieces.pieces)
    for (const sky::Vec2& p : piece.positions2d) ASSERT_TRUE(p.allFinite()) << piece.name;
  auto files = sky::designFiles(d);
  ASSERT_TRUE(files.ok()) << files.error().message;
  bool report = false;
  for (const sky::OutputFile& file : *files) {
    EXPECT_FALSE(file.bytes.empty()) << file.name;
    report |= file.name == "report.json";
  }
  EXPECT_TRUE(report);
}

// A clear error: of the expected kind, naming what is wrong (`what`), with advice (a clause after ';').
void expectClearError(const sky::Result<std::shared_ptr<const sky::Design>>& result, sky::Error::Kind kind,
                      const std::string& what) {
  ASSERT_FALSE(result.ok()) << "expected an error mentioning '" << what << "'";
  const sky::Error& error = result.error();
  EXPECT_EQ(static_cast<int>(error.kind), static_cast<int>(kind)) << error.message;
  EXPECT_NE(error.message.find(what), std::string::npos) << error.message;
  EXPECT_NE(error.message.find(';'), std::string::npos) << "no advice in: " << error.message;
  EXPECT_LT(error.message.size(), 400u) << error.message;
}

sky::Mesh transformed(sky::Mesh mesh, double scale, const sky::Vec3& offset) {
  for (sky::Vec3& p : mesh.positions) p = p * scale + offset;
  return mesh;
}

// A closed cylinder (radius r, height h) with `segments` around: with many segments its sides and caps are
// needle triangles (aspect ratio ~ h / (2πr / segments)).
sky::Mesh needleCylinder(double radius, double height, int segments) {
  sky::Mesh mesh;
  for (int ring = 0; ring < 2; ++ring)
    for (int k = 0; k < segments; ++k) {
      const double angle = 2 * M_PI * k / segments;
      mesh.positions.emplace_back(radius * std::cos(angle), radius * std::sin(angle), ring * height);
    }
  const int bottom = static_cast<int>(mesh.positions.size());
  mesh.positions.emplace_back(0, 0, 0);
  const int top = bottom + 1;
  mesh.positions.emplace_back(0, 0, height);
  for (int k = 0; k < segments; ++k) {
    const int next = (k + 1) % segments;
    mesh.triangles.push_back({k, next, segments + next});
    mesh.triangles.push_back({k, segments + next, segments + k});
    mesh.triangles.push_back({bottom, next, k});
    mesh.triangles.push_back({top, segments + k, segments + next});
  }
  return mesh;
}

// The unit cube [0,1]³ with each face split into n×n quads: every cube edge is a 90° feature line.
sky::Mesh subdividedCube(int n) {
  sky::Mesh mesh;
  auto face = [&](const sky::Vec3& origin, const sky::Vec3& u, const sky::Vec3& v) {
    const int first = static_cast<int>(mesh.positions.size());
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) mesh.positions.push_back(origin + u * (double(i) / n) + v * (double(j) / n));
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int a = first + j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
        mesh.triangles.push_back({a, b, c});
        mesh.triangles.push_back({a, c, d});
      }
  };
  const sky::Vec3 x = sky::Vec3::UnitX(), y = sky::Vec3::UnitY(), z = sky::Vec3::UnitZ(), o = sky::Vec3::Zero();
  face(o, y, x);          // bottom, facing -z
  face(z, x, y);          // top, +z
  face(o, x, z);          // front, -y
  face(y, z, x);          // back, +y
  face(o, z, y);          // left, -x
  face(x, y, z);          // right, +x
  return mesh;  // faces share positions but not indices: intake welds them
}

TEST(Degenerate, EmptyFileIsAClearError) {
  expectClearError(design("empty.obj", {}), sky::Error::Kind::InvalidInput, "empty");
}

TEST(Degenerate, WhitespaceOnlyFileIsAClearError) {
  expectClearError(design("blank.obj", bytesOf("\n\n   \n# nothing here\n")), sky::Error::Kind::InvalidInput, "no geometry");
}

TEST(Degenerate, NanCoordinatesAreAClearError) {
  expectClearError(design("nan.obj", bytesOf("v 0 0 0\nv 1 0 0\nv nan 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 2 3 4\nf 1 3 4\n")),
                   sky::Error::Kind::InvalidInput, "finite");
}

TEST(Degenerate, HugeCoordinateOverflowIsAClearError) {
  // 1e400 is beyond double: the reader must say so, not carry an infinity into the pipeline.
  expectClearError(design("inf.obj", bytesOf("v 0 0 0\nv 1 0 0\nv 1e400 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 2 3 4\nf 1 3 4\n")),
                   sky::Error::Kind::InvalidInput, "too large");
}

TEST(Degenerate, FlatOpenSheetIsAClearError) {
  // A flat square sheet in z = 0: no height to cut and nothing to hold air.
  sky::Mesh sheet;
  sheet.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  sheet.triangles = {{0, 1, 2}, {0, 2, 3}};
  auto result = design("sheet.obj", objBytes(sheet));
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.error().message.find("flat along the up axis"), std::string::npos) << result.error().message;
  EXPECT_NE(result.error().message.find("choose another up axis"), std::string::npos) << result.error().message;
}

TEST(Degenerate, FlatClosedPancakeIsAClearError) {
  // Two copies of a square back to back: closed and manifold by its edges, but with zero volume.
  sky::Mesh pancake;
  pancake.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  pancake.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 2, 1}, {0, 3, 2}};
  auto result = design("pancake.obj", objBytes(pancake));
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.error().message.find("flat along the up axis"), std::string::npos) << result.error().message;
}

TEST(Degenerate, FlatInTheUpDirectionOnlyIsAClearError) {
  // An icosphere squashed to zero height along the chosen up axis (+z): every point at z = 0.
  sky::Mesh sphere = skytest::icosphere(1, 2);
  for (sky::Vec3& p : sphere.positions) p.z() = 0;
  auto result = design("squashed.obj", objBytes(sphere));
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.error().message.find("flat along the up axis"), std::string::npos) << result.error().message;
}

TEST(Degenerate, AllFacesZeroAreaIsAClearError) {
  sky::Mesh line;
  line.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  line.triangles = {{0, 1, 2}, {1, 2, 3}, {0, 1, 3}};
  expectClearError(design("line.obj", objBytes(line)), sky::Error::Kind::InvalidInput, "degenerate");
}

TEST(Degenerate, NeedleTrianglesGiveAValidDesign) {
  // 120 segments on a cylinder of radius 0.3, height 1: side triangles ~64:1, caps are fans of 3° slivers.
  // 480 triangles, kept as they are at a working resolution of 500 (1.5 s of CPU in the Release build, nearly
  // all of it the pieces stage).
  sky::DesignParams params = smallParams();
  params.prepare.targetTriangles = 500;
  auto result = design("needles.obj", objBytes(needleCylinder(0.3, 1, 120)), params);
  expectValidDesign(result);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result.value()->prepared.method, "kept");  // the needles reach the pieces stage
}

// DISABLED for time, not for a failure: it passes in the Release build but takes about a minute there (22 s of
// CPU on 1600 triangles, the pieces stage on the needles: strips.cpp developablePieces → buildOnce →
// PieceBuilder::acceptable), and over 13 minutes under ASan. Run it with --gtest_also_run_disabled_tests;
// enable once the pieces stage is fast on needles (the 120-segment case above takes 1.5 s).
TEST(Degenerate, DISABLED_ManyNeedleTrianglesGiveAValidDesign) {
  // 400 segments on a cylinder of radius 0.3, height 1: side triangles ~200:1, caps are fans of needles.
  expectValidDesign(design("needles.obj", objBytes(needleCylinder(0.3, 1, 400))));
}

TEST(Degenerate, MicroscopicCoordinatesGiveAValidDesign) {
  // A sphere of radius 1e-6 (a model in kilometres, say): the lantern frame makes it height 1.
  expectValidDesign(design("micro.obj", objBytes(transformed(skytest::icosphere(1, 3), 1e-6, sky::Vec3(2e-6, -1e-6, 0)))));
}

TEST(Degenerate, HugeCoordinatesGiveAValidDesign) {
  // Radius 1e6 far from the origin (millimetres of a city, say): relative tolerances must still weld and cut.
  expectValidDesign(design("huge.obj", objBytes(transformed(skytest::icosphere(1, 3), 1e6, sky::Vec3(3e6, 1e6, 5e6)))));
}

TEST(Degenerate, SmallModelFarFromTheOriginGivesAValidDesign) {
  // Radius 1 at 1e6: ten significant digits of the coordinates are the offset.
  expectValidDesign(design("far.obj", objBytes(transformed(skytest::icosphere(1, 3), 1, sky::Vec3(1e6, 1e6, 1e6)))));
}

TEST(Degenerate, DuplicateFacesAreDroppedAndTheDesignIsValid) {
  sky::Mesh sphere = skytest::icosphere(1, 2);
  const std::size_t original = sphere.triangles.size();
  for (std::size_t t = 0; t < original; ++t) sphere.triangles.push_back(sphere.triangles[t]);
  auto result = design("doubled.obj", objBytes(sphere));
  expectValidDesign(result);
  if (result.ok()) EXPECT_EQ(result.value()->intake.report.duplicateFacesDropped, static_cast<int>(original));
}

TEST(Degenerate, CubeOfOnlyFeatureEdgesGivesAValidDesign) {
  // The 12-triangle cube: every edge is either a 90° crease or a flat diagonal.
  expectValidDesign(design("cube.obj", objBytes(subdividedCube(1))));
}

TEST(Degenerate, SubdividedCubeGivesAValidDesign) {
  expectValidDesign(design("cube8.obj", objBytes(subdividedCube(8))));
}

TEST(Degenerate, SingleTriangleIsAClearError) {
  auto result = design("triangle.obj", bytesOf("v 0 0 0\nv 1 0 0\nv 0 0 1\nf 1 2 3\n"));
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.error().message.find(';'), std::string::npos) << result.error().message;
}

TEST(Degenerate, PointCloudIsAClearError) {
  expectClearError(design("points.obj", bytesOf("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n")), sky::Error::Kind::InvalidInput,
                   "point cloud");
}

}  // namespace
