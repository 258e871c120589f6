// Developable pieces on real meshes from ../shared/testdata, cut open with a plane (a stand-in for the shape
// stages: the triangles above the plane, the largest connected part) and scaled to a lantern size.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>

#include "core/segment.h"
#include "core/strips.h"
#include "core/unfold.h"
#include "support/distance.h"
#include "support/shapes.h"
#include "support/test_support.h"

namespace {

using sky::Mesh;
using sky::Vec2;
using sky::Vec3;

// A testdata OBJ as written (not welded), read without the intake stage.
Mesh readObj(const std::string& path) {
  auto bytes = skytest::readFile(path);
  return bytes ? skytest::parseObj(std::string(bytes->begin(), bytes->end())) : Mesh{};
}

// Up axis to +Z, lowest point at z = 0, height `height` metres; then keep the triangles above `cutFraction`
// of the height (largest connected part) and report its boundary loops as the opening.
struct Lantern {
  Mesh surface;
  std::vector<int> opening;
};
Lantern makeLantern(Mesh mesh, char up, double cutFraction, double height) {
  for (Vec3& p : mesh.positions) {
    if (up == 'y') p = Vec3(p.x(), -p.z(), p.y());
  }
  auto box = sky::boundingBox(mesh);
  double scale = height / box.extent().z();
  Vec3 centre(0.5 * (box.min.x() + box.max.x()), 0.5 * (box.min.y() + box.max.y()), box.min.z());
  for (Vec3& p : mesh.positions) p = (p - centre) * scale;
  std::vector<int> kept;
  for (int t = 0; t < mesh.triangleCount(); ++t) {
    bool above = true;
    for (int v : mesh.triangles[t]) above = above && mesh.positions[v].z() >= cutFraction * height;
    if (above) kept.push_back(t);
  }
  Mesh cut = sky::subMesh(mesh, kept);
  auto topology = sky::edgeTopology(cut);
  std::vector<int> component;
  int count = sky::connectedComponents(cut, topology, component);
  std::vector<int> size(count, 0);
  for (int c : component) ++size[c];
  int largest = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
  std::vector<int> part;
  for (int t = 0; t < cut.triangleCount(); ++t)
    if (component[t] == largest) part.push_back(t);
  Lantern lantern;
  lantern.surface = sky::subMesh(cut, part);
  auto loops = sky::boundaryLoops(lantern.surface, sky::edgeTopology(lantern.surface));
  for (const auto& loop : loops) lantern.opening.insert(lantern.opening.end(), loop.begin(), loop.end());
  return lantern;
}

void expectValidPieces(const sky::StripsResult& result, const sky::StripParams& params) {
  double usableWidth = params.sheetWidth - 2 * (params.sheetMargin + params.tabWidth);
  double usableHeight = params.sheetHeight - 2 * (params.sheetMargin + params.tabWidth);
  int bad = 0;
  for (const auto& piece : result.pieces.pieces) {
    auto check = sky::checkUnfolding(piece);
    Eigen::AlignedBox2d box;
    for (const Vec2& p : piece.positions2d) box.extend(p);
    bool ok = check.maxEdgeError < 1e-9 && !check.flipped && !check.overlaps &&
              box.sizes().x() <= usableWidth + 1e-9 && box.sizes().y() <= usableHeight + 1e-9 &&
              piece.outline.size() == piece.outlineSeam.size();
    if (!ok && bad++ < 5)
      ADD_FAILURE() << piece.name << ": edge error " << check.maxEdgeError << " flipped " << check.flipped
                    << " overlaps " << check.overlaps << " size " << box.sizes().transpose();
  }
  EXPECT_EQ(bad, 0);
  // Conforming seams: every seam edge (by its 3D endpoints) appears on exactly two piece sides.
  std::map<std::pair<std::array<long long, 3>, std::array<long long, 3>>, int> uses;
  auto key = [](const Vec3& p) {
    return std::array<long long, 3>{std::llround(p.x() * 1e9), std::llround(p.y() * 1e9), std::llround(p.z() * 1e9)};
  };
  for (const auto& piece : result.pieces.pieces)
    for (size_t i = 0; i < piece.outline.size(); ++i) {
      if (piece.outlineSeam[i] < 0) continue;
      auto a = key(piece.positions3d[piece.outline[i]]);
      auto b = key(piece.positions3d[piece.outline[(i + 1) % piece.outline.size()]]);
      uses[std::min(a, b) == a ? std::make_pair(a, b) : std::make_pair(b, a)]++;
    }
  int unmatched = 0;
  for (const auto& [edge, count] : uses) unmatched += count != 2;
  EXPECT_EQ(unmatched, 0);
}

sky::StripsResult run(const Lantern& lantern, const std::vector<char>& features, const sky::StripParams& params,
                      const char* name) {
  auto start = std::chrono::steady_clock::now();
  auto result = sky::developablePieces(lantern.surface, lantern.opening, features, params);
  double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(result.ok()) << (result.ok() ? "" : result.error().message);
  if (!result.ok()) return {};
  std::printf("%s: %d triangles -> %d pieces (%d strips, %d levels, %d fallback parts), H %.2f mm, rms %.2f mm, "
              "features on seams %.1f%%, %.0f ms\n",
              name, lantern.surface.triangleCount(), result->pieceCount, result->stripCount, result->levels,
              result->fallbackParts, result->hausdorff * 1000, result->rms * 1000,
              result->featureEdgesOnSeams * 100, ms);
  for (const auto& note : result->notes) std::printf("  note: %s\n", note.c_str());
  // The distance measured here, independently of the stage (support/distance.h): dense samples of both.
  auto measured = skytest::surfaceDistance(result->developable, lantern.surface);
  std::printf("  measured here: Hausdorff %.3f mm (pieces to surface %.3f, surface to pieces %.3f)\n",
              measured.hausdorff * 1000, measured.forward * 1000, measured.backward * 1000);
  EXPECT_LE(measured.hausdorff, params.tolerance) << name << ": the pieces leave the tolerance (measured densely)";
  return *result;
}

TEST(PiecesRealMesh, FandiskFeaturesLieOnSeams) {
  SKY_REQUIRE_TESTDATA();
  Mesh mesh = readObj(skytest::testdataPath("good/common-3d-test-models/fandisk.obj"));
  ASSERT_GT(mesh.triangleCount(), 10000);
  Lantern lantern = makeLantern(mesh, 'z', 0.2, 0.5);
  auto topology = sky::edgeTopology(lantern.surface);
  auto features = sky::featureEdges(lantern.surface, topology, 35);
  int featureCount = 0;
  for (char f : features) featureCount += f;
  ASSERT_GT(featureCount, 100);
  sky::StripParams params;
  auto result = run(lantern, features, params, "fandisk");
  expectValidPieces(result, params);
  EXPECT_GE(result.featureEdgesOnSeams, 0.9);
  EXPECT_LE(result.hausdorff, params.tolerance * 1.05);
}

// spot.obj above its legs, 0.6 m tall (empty when the file reads as too small).
Lantern spotAboveItsLegs() {
  Mesh mesh = readObj(skytest::testdataPath("good/odedstein-meshes/spot.obj"));
  if (mesh.triangleCount() <= 20000) return {};
  return makeLantern(mesh, 'y', 0.25, 0.6);
}

TEST(PiecesRealMesh, SpotCowAboveItsLegs) {
  SKY_REQUIRE_TESTDATA();
  Lantern lantern = spotAboveItsLegs();
  ASSERT_GT(lantern.surface.triangleCount(), 0);
  sky::StripParams params;
  auto result = run(lantern, {}, params, "spot");
  expectValidPieces(result, params);
  EXPECT_LE(result.hausdorff, params.tolerance * 1.05);
  // Its saddles (where the neck and the body part in a band: pairs of pants) are slit and lofted, and lofts
  // that miss the tolerance in a stretch are lofted in windows: no part keeps the model's triangles whole
  // (there were 18 before both: 82 pieces, now 77).
  EXPECT_EQ(result.fallbackParts, 0);
}

// The stage lofts parts and measures samples on several threads natively (one in the browser): the pieces,
// their flattening and the measures must be the same, bit for bit, whatever the number of threads.
TEST(PiecesRealMesh, TheThreadCountDoesNotChangeThePieces) {
  SKY_REQUIRE_TESTDATA();
  Lantern lantern = spotAboveItsLegs();
  ASSERT_GT(lantern.surface.triangleCount(), 0);
  auto piecesOn = [&](int threads) {
    sky::StripParams params;
    params.threads = threads;
    return sky::developablePieces(lantern.surface, lantern.opening, {}, params);
  };
  auto one = piecesOn(1), three = piecesOn(3);
  ASSERT_TRUE(one.ok() && three.ok());
  EXPECT_EQ(one->hausdorff, three->hausdorff);
  EXPECT_EQ(one->rms, three->rms);
  EXPECT_EQ(one->stripCount, three->stripCount);
  ASSERT_EQ(one->pieces.pieces.size(), three->pieces.pieces.size());
  EXPECT_GT(one->pieces.pieces.size(), 10u);
  for (size_t i = 0; i < one->pieces.pieces.size(); ++i) {
    const sky::Piece& a = one->pieces.pieces[i];
    const sky::Piece& b = three->pieces.pieces[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.triangles, b.triangles) << a.name;
    EXPECT_EQ(a.outline, b.outline) << a.name;
    EXPECT_EQ(a.outlineSeam, b.outlineSeam) << a.name;
    EXPECT_EQ(a.positions3d, b.positions3d) << a.name;
    EXPECT_EQ(a.positions2d, b.positions2d) << a.name;
  }
  ASSERT_EQ(one->pieces.seams.size(), three->pieces.seams.size());
  for (size_t i = 0; i < one->pieces.seams.size(); ++i)
    EXPECT_EQ(one->pieces.seams[i].length, three->pieces.seams[i].length);
}

// Scraps of a few square centimetres (what is left where a saddle's own triangles would not flatten whole)
// are dissolved into their neighbours: fewer pieces, fewer scraps, and the pieces still valid and within the
// tolerance.
TEST(PiecesRealMesh, SmallScrapsDissolveIntoTheirNeighbours) {
  SKY_REQUIRE_TESTDATA();
  Lantern lantern = spotAboveItsLegs();
  ASSERT_GT(lantern.surface.triangleCount(), 0);
  sky::StripParams keepScraps;
  keepScraps.smallPieceArea = 0;
  auto undissolved = sky::developablePieces(lantern.surface, lantern.opening, {}, keepScraps);
  ASSERT_TRUE(undissolved.ok()) << undissolved.error().message;
  sky::StripParams params;
  ASSERT_GT(params.smallPieceArea, 0);
  auto result = run(lantern, {}, params, "spot, scraps dissolved");
  expectValidPieces(result, params);
  auto scraps = [&](const sky::StripsResult& r) {
    int count = 0;
    for (const auto& piece : r.pieces.pieces) {
      double area = 0;
      for (const auto& t : piece.triangles) {
        const Vec2 u = piece.positions2d[t[1]] - piece.positions2d[t[0]], v = piece.positions2d[t[2]] - piece.positions2d[t[0]];
        area += 0.5 * std::abs(u.x() * v.y() - u.y() * v.x());
      }
      count += area < params.smallPieceArea;
    }
    return count;
  };
  std::printf("scraps under %.0f cm2: %d of %d pieces kept whole, %d of %d dissolved\n", params.smallPieceArea * 1e4,
              scraps(*undissolved), undissolved->pieceCount, scraps(result), result.pieceCount);
  EXPECT_LT(result.pieceCount, undissolved->pieceCount);
  EXPECT_LT(scraps(result), scraps(*undissolved) * 3 / 4);  // most scraps find neighbours
  // The same paper: dissolving moves triangles between pieces, it adds or drops none.
  EXPECT_EQ(result.developable.triangleCount(), undissolved->developable.triangleCount());
}

}  // namespace

namespace {

TEST(PiecesRealMesh, KoalaAboveItsFeet) {
  SKY_REQUIRE_TESTDATA();
  Mesh mesh = readObj(skytest::testdataPath("good/odedstein-meshes/koala.obj"));
  ASSERT_GT(mesh.triangleCount(), 90000);
  Lantern lantern = makeLantern(mesh, 'y', 0.4, 0.6);  // above its feet (ALGORITHMS.md §2)
  sky::StripParams params;
  params.mode = sky::StripMode::Bands;
  auto result = run(lantern, {}, params, "koala");
  expectValidPieces(result, params);
  EXPECT_LE(result.hausdorff, params.tolerance * 1.05);
}

}  // namespace

namespace {

// Bands are halved past the second round only while few of them still miss (StripParams::broadRefinements):
// on koala most still miss after two halvings, so the parts that miss are lofted in windows instead, with
// fewer levels than halving every band on, and valid pieces within the tolerance all the same (the piece
// counts are printed: they differ by a few per cent either way from model to model).
TEST(PiecesRealMesh, BandsStopHalvingWhereMostStillMiss) {
  SKY_REQUIRE_TESTDATA();
  Mesh mesh = readObj(skytest::testdataPath("good/odedstein-meshes/koala.obj"));
  ASSERT_GT(mesh.triangleCount(), 90000);
  Lantern lantern = makeLantern(mesh, 'y', 0.4, 0.6);
  sky::StripParams params;
  params.mode = sky::StripMode::Bands;
  sky::StripParams halvingOn = params;
  halvingOn.broadRefinements = halvingOn.maxRefinements;
  auto stopped = run(lantern, {}, params, "koala, halving stopped where most bands miss");
  auto onward = run(lantern, {}, halvingOn, "koala, every band halved on");
  expectValidPieces(stopped, params);
  EXPECT_LT(stopped.levels, onward.levels);
  EXPECT_LE(stopped.hausdorff, params.tolerance);
}

}  // namespace
