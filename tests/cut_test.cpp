// cutOpen: exact clipping, the opening count, errors with suggestions, the automatic height.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "core/cut.h"
#include "core/prepare.h"
#include "support/shapes.h"
#include "support/test_support.h"

namespace {

using skytest::icosphere;
using skytest::loadObj;
using skytest::voxelBoundary;


// A standing torus (its axis along y), height 1 from z = 0, tube radius `tube`.
sky::Mesh standingTorus(double tube, int around, int roundTube) {
  sky::Mesh mesh = skytest::torus(0.5 - tube, tube, around, roundTube);
  for (sky::Vec3& p : mesh.positions) p = sky::Vec3(p.x(), -p.z(), p.y() + 0.5);  // a rotation about x: the axis becomes y
  return mesh;
}

double minimumEdge(const sky::Mesh& mesh) {
  double shortest = INFINITY;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) shortest = std::min(shortest, (mesh.positions[t[k]] - mesh.positions[t[(k + 1) % 3]]).norm());
  return shortest;
}

double meanEdge(const sky::Mesh& mesh) {
  double total = 0;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) total += (mesh.positions[t[k]] - mesh.positions[t[(k + 1) % 3]]).norm();
  return total / (3.0 * mesh.triangleCount());
}

TEST(Cut, SphereOpeningHasTheAnalyticRadius) {
  const double radius = 0.5;
  sky::Mesh sphere = icosphere(radius, 5);  // 20480 triangles, height 1
  for (double h : {0.1, 0.25, 0.4}) {
    sky::CutParams params;
    params.heightFraction = h;
    auto cut = sky::cutOpen(sphere, params);
    ASSERT_TRUE(cut.ok()) << cut.error().message;
    double expected = std::sqrt(radius * radius - (radius - h) * (radius - h));
    ASSERT_GE(cut->opening.size(), 20u);
    // Every opening point lies on the plane, on a chord of the sphere: inside the circle by at most the sagitta.
    for (int v : cut->opening) {
      const auto& p = cut->surface.positions[v];
      EXPECT_NEAR(p.z(), h, 1e-12);
      EXPECT_NEAR(std::hypot(p.x(), p.y()), expected, 0.002);
    }
    EXPECT_NEAR(cut->openingRadius, expected, 0.002);
    EXPECT_FALSE(cut->automatic);
    EXPECT_EQ(cut->planeNormal, sky::Vec3::UnitZ());
    EXPECT_NEAR(cut->planeOffset, h, 1e-12);
    // Nothing below the plane is kept.
    for (const auto& p : cut->surface.positions) EXPECT_GE(p.z(), h - 1e-12);
    // The kept area matches the spherical cap's 2πR(2R − h), to the resolution of the mesh.
    EXPECT_NEAR(sky::surfaceArea(cut->surface), 2 * M_PI * radius * (2 * radius - h), 0.01);
  }
}

// A cut near the top keeps a cap far wider than it is tall: no lantern, a clear error (a cap at 90% is fine).
TEST(Cut, FlatSliverAboveTheCutIsAClearError) {
  sky::Mesh sphere = icosphere(0.5, 4);
  sky::CutParams params;
  params.heightFraction = 0.9;  // cap 0.1 tall, 0.6 wide
  EXPECT_TRUE(sky::cutOpen(sphere, params).ok());
  params.heightFraction = 0.98;  // cap 0.02 tall, 0.28 wide: 14 to 1
  auto cut = sky::cutOpen(sphere, params);
  ASSERT_FALSE(cut.ok());
  EXPECT_NE(cut.error().message.find("flat sliver"), std::string::npos) << cut.error().message;
  EXPECT_NE(cut.error().message.find("try a lower cut"), std::string::npos) << cut.error().message;
}

TEST(Cut, PlaneAlongEdgesCutsCleanly) {
  // A tower of four cubes, height 1: the plane z = 0.5 runs through vertices and along edges.
  sky::Mesh tower = voxelBoundary({{0, 0, 0}, {0, 0, 1}, {0, 0, 2}, {0, 0, 3}}, 0.25);
  sky::CutParams params;
  params.heightFraction = 0.5;
  auto cut = sky::cutOpen(tower, params);
  ASSERT_TRUE(cut.ok()) << cut.error().message;
  EXPECT_EQ(cut->splitTriangles, 0);
  EXPECT_EQ(cut->snappedVertices, 0);
  EXPECT_EQ(cut->opening.size(), 4u);
  EXPECT_EQ(cut->surface.triangleCount(), 2 + 4 * 2 * 2);  // the top and two cubes' sides
  EXPECT_NEAR(sky::surfaceArea(cut->surface), 0.0625 + 8 * 0.0625, 1e-12);
  EXPECT_NEAR(minimumEdge(cut->surface), 0.25, 1e-12);
}

TEST(Cut, NearVertexPlanesLeaveNoSlivers) {
  sky::Mesh sphere = icosphere(0.5, 4);
  const double typical = meanEdge(sphere);
  // Heights just above and below rings of vertices, where clipping without snapping makes needles.
  for (double h = 0.05; h < 0.95; h += 0.0137) {
    sky::CutParams params;
    params.heightFraction = h;
    auto cut = sky::cutOpen(sphere, params);
    ASSERT_TRUE(cut.ok()) << h << ": " << cut.error().message;
    EXPECT_GT(minimumEdge(cut->surface), 0.03 * typical) << "at " << h;
    auto topology = sky::edgeTopology(cut->surface);
    EXPECT_EQ(sky::boundaryLoops(cut->surface, topology).size(), 1u);
    for (const auto& faces : topology.edgeTriangles) EXPECT_LE(faces.size(), 2u);
  }
}

// An arch: two legs (the lower half) under a bar, refined to a working resolution (the snapping distance
// follows the edge length, so a 20-triangle arch would snap whole faces).
sky::Mesh arch() {
  sky::PrepareParams params;
  params.up = "+z";
  params.targetTriangles = 8000;
  return sky::prepareMesh(voxelBoundary({{0, 0, 0}, {2, 0, 0}, {0, 0, 1}, {1, 0, 1}, {2, 0, 1}}, 0.5), params)->mesh;
}

TEST(Cut, TwoOpeningsGiveAnErrorWithAHeightThatWorks) {
  // Below 50% the plane cuts both legs.
  sky::Mesh arch = ::arch();
  sky::CutParams params;
  params.heightFraction = 0.25;
  auto counted = sky::countCut(arch, 0.25, params);
  EXPECT_EQ(counted.openings, 2);
  EXPECT_EQ(counted.components, 1);
  auto cut = sky::cutOpen(arch, params);
  ASSERT_FALSE(cut.ok());
  EXPECT_EQ(cut.error().kind, sky::Error::Kind::CannotBuild);
  const std::string& message = cut.error().message;
  EXPECT_NE(message.find("the cut at 25% leaves 2 openings"), std::string::npos) << message;
  EXPECT_NE(message.find("try a height of 50%"), std::string::npos) << message;
  params.heightFraction = 0.5;
  auto above = sky::cutOpen(arch, params);
  ASSERT_TRUE(above.ok()) << above.error().message;
  // The opening is the bar's whole underside, a 1.5 × 0.5 rectangle.
  double length = 0;
  for (size_t i = 0; i < above->opening.size(); ++i)
    length += (above->surface.positions[above->opening[i]] -
               above->surface.positions[above->opening[(i + 1) % above->opening.size()]]).norm();
  EXPECT_NEAR(length, 4.0, 1e-9);
}

TEST(Cut, AutomaticHeightIsTheLowestThatWorks) {
  sky::Mesh arch = ::arch();
  auto cut = sky::cutOpen(arch, sky::CutParams{});
  ASSERT_TRUE(cut.ok()) << cut.error().message;
  EXPECT_TRUE(cut->automatic);
  EXPECT_DOUBLE_EQ(cut->heightFraction, 0.5);
  ASSERT_FALSE(cut->tried.empty());
  EXPECT_EQ(cut->tried.front().second, 2);  // 2% cuts both legs
  auto sphere = sky::cutOpen(icosphere(0.5, 3), sky::CutParams{});
  ASSERT_TRUE(sphere.ok());
  EXPECT_DOUBLE_EQ(sphere->heightFraction, 0.02);
}

TEST(Cut, HandleIsReportedAsSuch) {
  // A torus lying flat: every plane leaves two openings (inside and outside the hole) or none.
  sky::Mesh flat = standingTorus(0.15, 64, 24);
  for (auto& p : flat.positions) p = sky::Vec3(p.x(), -(p.z() - 0.5), p.y() + 0.15);  // axis y → z, rotating
  ASSERT_GT(sky::signedVolume(flat), 0);
  auto cut = sky::cutOpen(flat, sky::CutParams{});
  ASSERT_FALSE(cut.ok());
  EXPECT_EQ(cut.error().kind, sky::Error::Kind::CannotBuild);
  EXPECT_NE(cut.error().message.find("handle"), std::string::npos) << cut.error().message;
  // It says what the planes leave.
  EXPECT_NE(cut.error().message.find("2 openings from 2%"), std::string::npos) << cut.error().message;
  EXPECT_EQ(sky::countCut(flat, 0.5, sky::CutParams{}).openings, 2);
}

// A standing ring keeps its handle under any cut below the hole: one round opening, and the handle is a tube
// of paper like the rest, so the lowest plane keeps it (the search used to refuse handles and cut above the
// hole at 70%, throwing away the ring's whole lower half; a kitten lost all but its head for its tail loop).
TEST(Cut, AutomaticCutKeepsAHandle) {
  sky::Mesh standing = standingTorus(0.15, 64, 24);
  auto low = sky::countCut(standing, 0.1, sky::CutParams{});
  EXPECT_EQ(low.openings, 1);
  EXPECT_EQ(low.genus, 1);
  EXPECT_TRUE(low.good());
  auto cut = sky::cutOpen(standing, sky::CutParams{});
  ASSERT_TRUE(cut.ok()) << cut.error().message;
  EXPECT_DOUBLE_EQ(cut->heightFraction, 0.02);
  EXPECT_EQ(cut->handles, 1);
  bool noted = false;
  for (const std::string& warning : cut->warnings) noted = noted || warning.find("keeps a handle") != std::string::npos;
  EXPECT_TRUE(noted);
  // An explicit cut through the handle's lower half is fine too.
  sky::CutParams at20;
  at20.heightFraction = 0.2;
  EXPECT_TRUE(sky::cutOpen(standing, at20).ok());
}

// A ball with three holes round its middle: the automatic cut must go above them, and says so — in the
// planes it tried (each with its refusal) and in a note with the holes' height and what to do.
TEST(Cut, AutomaticCutSaysWhyLowerPlanesWereRefused) {
  sky::Mesh sphere = icosphere(0.5, 4);
  std::vector<int> keep;
  for (int t = 0; t < sphere.triangleCount(); ++t) {
    sky::Vec3 centre = sky::Vec3::Zero();
    for (int v : sphere.triangles[t]) centre += sphere.positions[v] / 3;
    bool inHole = false;
    for (int hole = 0; hole < 3; ++hole) {
      const double angle = 2 * M_PI * hole / 3;
      const sky::Vec3 middle(0.5 * std::cos(angle), 0.5 * std::sin(angle), 0.5);
      inHole = inHole || (centre - middle).norm() < 0.12;
    }
    if (!inHole) keep.push_back(t);
  }
  sky::Mesh holed = sky::subMesh(sphere, keep);
  auto count = sky::countCut(holed, 0.3, sky::CutParams{});
  ASSERT_EQ(count.holesAbove, 3);
  auto cut = sky::cutOpen(holed, sky::CutParams{});
  ASSERT_TRUE(cut.ok()) << cut.error().message;
  // The holes reach 0.5 + 0.12 at most; the cut is just above them.
  EXPECT_GT(cut->heightFraction, 0.55);
  EXPECT_LT(cut->heightFraction, 0.65);
  ASSERT_EQ(cut->triedRefusals.size(), cut->tried.size());
  int refused = 0;
  for (std::size_t i = 0; i < cut->tried.size(); ++i) {
    if (cut->tried[i].first >= cut->heightFraction - 1e-12) continue;
    ++refused;
    // Below the holes all three are above the plane; through them, the plane runs into one or two.
    const bool below = cut->tried[i].first < 0.35;
    EXPECT_NE(cut->triedRefusals[i].find(below ? "3 holes of the model above the plane" : "of the model above the plane"),
              std::string::npos) << cut->tried[i].first << ": " << cut->triedRefusals[i];
  }
  EXPECT_GT(refused, 40);
  ASSERT_FALSE(cut->warnings.empty());
  const std::string& note = cut->warnings[0];
  EXPECT_NE(note.find("lower planes leave 3 holes of the model above the plane (up to 6"), std::string::npos) << note;
  EXPECT_NE(note.find("from 2% to 6"), std::string::npos) << note;
  EXPECT_NE(note.find("close the model's holes"), std::string::npos) << note;
  // A low automatic cut (a ball: 2%) needs no explanation.
  auto whole = sky::cutOpen(sphere, sky::CutParams{});
  ASSERT_TRUE(whole.ok());
  EXPECT_TRUE(whole->warnings.empty()) << whole->warnings.front();
}

TEST(Cut, HoleAboveThePlaneIsAnErrorThatSaysWhere) {
  sky::Mesh sphere = icosphere(0.5, 3);
  std::vector<int> keep;
  for (int t = 0; t < sphere.triangleCount(); ++t) {
    const auto& tri = sphere.triangles[t];
    double top = std::max({sphere.positions[tri[0]].z(), sphere.positions[tri[1]].z(), sphere.positions[tri[2]].z()});
    if (sphere.positions[tri[0]].z() < 0.97 || sphere.positions[tri[1]].z() < 0.97 || sphere.positions[tri[2]].z() < 0.97 || top < 0.97)
      keep.push_back(t);
  }
  sky::Mesh open = sky::subMesh(sphere, keep);
  sky::CutParams params;
  params.heightFraction = 0.3;
  auto cut = sky::cutOpen(open, params);
  ASSERT_FALSE(cut.ok());
  EXPECT_NE(cut.error().message.find("hole"), std::string::npos) << cut.error().message;
  EXPECT_NE(cut.error().message.find("of the height"), std::string::npos) << cut.error().message;
  // A hole below the plane is cut away and does not matter.
  for (auto& p : open.positions) p = sky::Vec3(p.x(), -p.y(), 1 - p.z());  // upside down (a rotation)
  auto below = sky::cutOpen(open, params);
  ASSERT_TRUE(below.ok()) << below.error().message;
  auto count = sky::countCut(open, 0.3, params);
  EXPECT_EQ(count.holesAbove, 0);
  EXPECT_EQ(count.openings, 1);
}

TEST(Cut, TiltedPlaneLeavesAPlanarOpening) {
  sky::Mesh sphere = icosphere(0.5, 4);
  sky::CutParams params;
  params.heightFraction = 0.3;
  params.tiltDegrees = 10;
  params.tiltAzimuthDegrees = 90;
  auto cut = sky::cutOpen(sphere, params);
  ASSERT_TRUE(cut.ok()) << cut.error().message;
  sky::Vec3 expected(0, std::sin(10 * M_PI / 180), std::cos(10 * M_PI / 180));
  EXPECT_NEAR((cut->planeNormal - expected).norm(), 0, 1e-12);
  for (int v : cut->opening) EXPECT_NEAR(cut->planeNormal.dot(cut->surface.positions[v]), cut->planeOffset, 1e-12);
}

TEST(Cut, BadParametersAreErrors) {
  sky::Mesh sphere = icosphere(0.5, 2);
  sky::CutParams params;
  params.heightFraction = 1.5;
  auto cut = sky::cutOpen(sphere, params);
  ASSERT_FALSE(cut.ok());
  EXPECT_EQ(cut.error().kind, sky::Error::Kind::BadArgument);
}

// The automatic heights on the real meshes (natural up axis), against the counts in ALGORITHMS.md §2.
struct RealCut {
  const char* file;
  const char* up;
  double low, high;  // where the automatic height must land
};

class RealMeshCut : public ::testing::TestWithParam<RealCut> {};

TEST_P(RealMeshCut, AutomaticHeight) {
  SKY_REQUIRE_TESTDATA();
  const RealCut& real = GetParam();
  sky::Mesh model = loadObj(real.file);
  ASSERT_GT(model.triangleCount(), 0);
  sky::PrepareParams prepare;
  prepare.up = real.up;
  auto prepared = sky::prepareMesh(model, prepare);
  ASSERT_TRUE(prepared.ok()) << prepared.error().message;
  auto start = std::chrono::steady_clock::now();
  auto cut = sky::cutOpen(prepared->mesh, sky::CutParams{});
  double automaticMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(cut.ok()) << real.file << ": " << cut.error().message;
  EXPECT_GE(cut->heightFraction, real.low) << real.file;
  EXPECT_LE(cut->heightFraction, real.high) << real.file;
  sky::CutParams fixed;
  fixed.heightFraction = cut->heightFraction;
  start = std::chrono::steady_clock::now();
  auto again = sky::cutOpen(prepared->mesh, fixed);
  double fixedMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->surface.triangleCount(), cut->surface.triangleCount());
  std::cout << real.file << ": auto " << 100 * cut->heightFraction << "% (" << automaticMs << " ms), fixed cut "
            << fixedMs << " ms on " << prepared->mesh.triangleCount() << " triangles, opening radius "
            << cut->openingRadius << " of " << cut->lanternRadius << "\n";
}

INSTANTIATE_TEST_SUITE_P(
    TestData, RealMeshCut,
    ::testing::Values(RealCut{"good/odedstein-meshes/spot.obj", "+y", 0.15, 0.25},
                      RealCut{"good/odedstein-meshes/penguin.obj", "+y", 0.05, 0.12},
                      RealCut{"good/odedstein-meshes/koala.obj", "+y", 0.30, 0.42},
                      RealCut{"good/trimesh/capsule.obj", "+z", 0.02, 0.02},
                      RealCut{"good/common-3d-test-models/fandisk.obj", "+y", 0.02, 0.05}));

TEST(Cut, RealMeshCountsMatchTheTable) {
  SKY_REQUIRE_TESTDATA();
  // ALGORITHMS.md §2: openings at 2/5/10/15/20/25/30/40% for spot and penguin (natural up axis).
  std::vector<double> heights{0.02, 0.05, 0.10, 0.15, 0.20, 0.25, 0.30, 0.40};
  struct Row { const char* file; std::vector<int> openings; };
  for (const Row& row : {Row{"good/odedstein-meshes/spot.obj", {4, 4, 4, 5, 1, 1, 1, 1}},
                         Row{"good/odedstein-meshes/penguin.obj", {2, 2, 1, 1, 1, 1, 3, 3}}}) {
    auto prepared = sky::prepareMesh(loadObj(row.file), sky::PrepareParams{});
    ASSERT_TRUE(prepared.ok());
    for (size_t i = 0; i < heights.size(); ++i)
      EXPECT_EQ(sky::countCut(prepared->mesh, heights[i], sky::CutParams{}).openings, row.openings[i])
          << row.file << " at " << heights[i];
  }
}

TEST(Cut, QuadknotHasAHandle) {
  SKY_REQUIRE_TESTDATA();
  auto prepared = sky::prepareMesh(loadObj("good/trimesh/quadknot.obj"), sky::PrepareParams{});
  ASSERT_TRUE(prepared.ok()) << prepared.error().message;
  auto cut = sky::cutOpen(prepared->mesh, sky::CutParams{});
  ASSERT_FALSE(cut.ok());
  EXPECT_EQ(cut.error().kind, sky::Error::Kind::CannotBuild);
  EXPECT_NE(cut.error().message.find("handle"), std::string::npos) << cut.error().message;
}

}  // namespace
