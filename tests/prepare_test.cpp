// prepareMesh: the lantern frame (rotation, translation, scale) and the working resolution.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>

#include "core/decimate.h"
#include "core/prepare.h"
#include "support/shapes.h"
#include "support/test_support.h"

namespace {

using skytest::loadObj;


// A 2 × 3 × 4 box from (1, 2, 3), outward, 12 triangles.
sky::Mesh box() {
  sky::Mesh mesh;
  for (int i = 0; i < 8; ++i) mesh.positions.emplace_back(1 + 2.0 * (i & 1), 2 + 3.0 * ((i >> 1) & 1), 3 + 4.0 * ((i >> 2) & 1));
  int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (auto& q : quads) {
    mesh.triangles.push_back({q[0], q[1], q[2]});
    mesh.triangles.push_back({q[0], q[2], q[3]});
  }
  return mesh;
}

TEST(Prepare, UpRotationsAreProperAndTakeTheAxisToZ) {
  std::map<std::string, sky::Vec3> axes{{"+x", sky::Vec3::UnitX()}, {"-x", -sky::Vec3::UnitX()},
                                        {"+y", sky::Vec3::UnitY()}, {"-y", -sky::Vec3::UnitY()},
                                        {"+z", sky::Vec3::UnitZ()}, {"-z", -sky::Vec3::UnitZ()}};
  for (const auto& [name, axis] : axes) {
    auto rotation = sky::upRotation(name);
    ASSERT_TRUE(rotation.ok()) << name;
    EXPECT_NEAR(rotation->determinant(), 1.0, 1e-12) << name;
    EXPECT_NEAR(((*rotation) * axis - sky::Vec3::UnitZ()).norm(), 0.0, 1e-12) << name;
  }
  auto bad = sky::upRotation("up");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().kind, sky::Error::Kind::BadArgument);
  EXPECT_NE(bad.error().message.find("+x"), std::string::npos);
}

TEST(Prepare, LanternFrameIsUnitHeightOnTheAxis) {
  sky::PrepareParams params;
  params.up = "+y";
  params.targetTriangles = 12;  // keep the box as it is
  auto prepared = sky::prepareMesh(box(), params);
  ASSERT_TRUE(prepared.ok()) << prepared.error().message;
  EXPECT_EQ(prepared->method, "kept");
  EXPECT_DOUBLE_EQ(prepared->modelHeight, 3.0);  // the y extent
  auto frame = sky::boundingBox(prepared->mesh);
  EXPECT_NEAR(frame.min.z(), 0.0, 1e-12);
  EXPECT_NEAR(frame.max.z(), 1.0, 1e-12);
  EXPECT_NEAR(frame.min.x() + frame.max.x(), 0.0, 1e-12);
  EXPECT_NEAR(frame.min.y() + frame.max.y(), 0.0, 1e-12);
  // The recorded transform maps each model vertex to its lantern-frame vertex, and keeps the orientation.
  sky::Mesh model = box();
  for (int v = 0; v < model.vertexCount(); ++v) {
    sky::Vec3 mapped = prepared->scale * (prepared->rotation * model.positions[v]) + prepared->offset;
    EXPECT_NEAR((mapped - prepared->mesh.positions[v]).norm(), 0.0, 1e-12);
  }
  EXPECT_NEAR(sky::signedVolume(prepared->mesh), 24.0 / 27.0, 1e-12);  // 2·3·4 / 3³, still positive
}

TEST(Prepare, ZeroHeightAndEmptyMeshesAreErrors) {
  sky::Mesh flat = box();
  for (auto& p : flat.positions) p.z() = 0;
  sky::PrepareParams params;
  params.up = "+z";
  auto result = sky::prepareMesh(flat, params);
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.error().message.find("up axis"), std::string::npos);
  EXPECT_FALSE(sky::prepareMesh(sky::Mesh{}, params).ok());
}

TEST(Prepare, CoarseBoxIsRefinedWithoutChangingItsShape) {
  sky::PrepareParams params;
  params.up = "+z";
  auto prepared = sky::prepareMesh(box(), params);
  ASSERT_TRUE(prepared.ok()) << prepared.error().message;
  EXPECT_EQ(prepared->method, "refined");
  EXPECT_EQ(prepared->inputTriangles, 12);
  EXPECT_NEAR(prepared->workingTriangles, 20000, 0.2 * 20000);
  const sky::Mesh& mesh = prepared->mesh;
  // Every vertex still lies on the box (0.5 × 0.75 × 1 in the frame), area and volume are exact.
  for (const auto& p : mesh.positions) {
    double onFace = std::min({std::abs(std::abs(p.x()) - 0.25), std::abs(std::abs(p.y()) - 0.375),
                              std::abs(p.z()), std::abs(p.z() - 1)});
    EXPECT_LT(onFace, 1e-12);
  }
  EXPECT_NEAR(sky::surfaceArea(mesh), 2 * (0.5 * 0.75 + 0.5 * 1 + 0.75 * 1), 1e-9);
  EXPECT_NEAR(sky::signedVolume(mesh), 0.375, 1e-9);
  auto topology = sky::edgeTopology(mesh);
  EXPECT_TRUE(sky::boundaryLoops(mesh, topology).empty());
  for (const auto& faces : topology.edgeTriangles) ASSERT_EQ(faces.size(), 2u);
  // Fine enough to be smoothed: no edge longer than a tenth of the height.
  double longest = 0;
  for (const auto& e : topology.edges) longest = std::max(longest, (mesh.positions[e[0]] - mesh.positions[e[1]]).norm());
  EXPECT_LT(longest, 0.1);
}

TEST(Prepare, KoalaIsDecimatedToTheWorkingResolution) {
  SKY_REQUIRE_TESTDATA();
  sky::Mesh koala = loadObj("good/odedstein-meshes/koala.obj");
  ASSERT_EQ(koala.triangleCount(), 99994);
  sky::PrepareParams params;  // +y, 20000
  auto start = std::chrono::steady_clock::now();
  auto prepared = sky::prepareMesh(koala, params);
  double milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(prepared.ok()) << prepared.error().message;
  std::cout << "koala 99994 -> " << prepared->workingTriangles << " triangles in " << milliseconds << " ms\n";
  EXPECT_EQ(prepared->method, "decimated");
  EXPECT_NEAR(prepared->workingTriangles, 20000, 0.2 * 20000);
  EXPECT_NEAR(prepared->modelHeight, 5.3665, 1e-3);  // the y extent in the manifest
  const sky::Mesh& mesh = prepared->mesh;
  auto frame = sky::boundingBox(mesh);
  EXPECT_NEAR(frame.min.z(), 0.0, 1e-12);
  EXPECT_NEAR(frame.max.z(), 1.0, 0.01);
  auto topology = sky::edgeTopology(mesh);
  EXPECT_TRUE(sky::boundaryLoops(mesh, topology).empty());
  // The decimated koala keeps its volume within 1% (quadrics put vertices where the surface was).
  sky::Mesh original = koala;
  for (auto& p : original.positions) p = prepared->scale * (prepared->rotation * p) + prepared->offset;
  EXPECT_NEAR(sky::signedVolume(mesh) / sky::signedVolume(original), 1.0, 0.01);
}

TEST(Prepare, DecimationKeepsHolesExactly) {
  SKY_REQUIRE_TESTDATA();
  sky::Mesh penguin = loadObj("good/odedstein-meshes/penguin.obj");
  ASSERT_GT(penguin.triangleCount(), 6000);
  // Open the penguin at the bottom: drop every triangle with a vertex below 3% of its height (y is up).
  auto box = sky::boundingBox(penguin);
  double cut = box.min.y() + 0.03 * box.extent().y();
  std::vector<int> keep;
  for (int t = 0; t < penguin.triangleCount(); ++t) {
    const auto& tri = penguin.triangles[t];
    if (penguin.positions[tri[0]].y() > cut && penguin.positions[tri[1]].y() > cut && penguin.positions[tri[2]].y() > cut)
      keep.push_back(t);
  }
  sky::Mesh open = sky::subMesh(penguin, keep);
  auto openTopology = sky::edgeTopology(open);
  auto holes = sky::boundaryLoops(open, openTopology);
  ASSERT_GE(holes.size(), 1u);
  size_t boundaryVertices = 0;
  for (auto& loop : holes) boundaryVertices += loop.size();

  sky::PrepareParams params;
  params.targetTriangles = 2000;
  auto prepared = sky::prepareMesh(open, params);
  ASSERT_TRUE(prepared.ok()) << prepared.error().message;
  EXPECT_EQ(prepared->method, "decimated");
  EXPECT_NEAR(prepared->workingTriangles, 2000, 400);
  auto topology = sky::edgeTopology(prepared->mesh);
  auto after = sky::boundaryLoops(prepared->mesh, topology);
  ASSERT_EQ(after.size(), holes.size());
  size_t afterVertices = 0;
  for (auto& loop : after) afterVertices += loop.size();
  EXPECT_EQ(afterVertices, boundaryVertices);
}

// A torus (genus 1) of radii 1 and 0.4 about the z axis, as a u × v grid of quads, outward.
sky::Mesh torus(int around, int tube) {
  sky::Mesh mesh;
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < tube; ++j) {
      double u = 2 * M_PI * i / around, v = 2 * M_PI * j / tube;
      mesh.positions.emplace_back((1 + 0.4 * std::cos(v)) * std::cos(u), (1 + 0.4 * std::cos(v)) * std::sin(u),
                                  0.4 * std::sin(v));
    }
  auto index = [&](int i, int j) { return (i % around) * tube + (j % tube); };
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < tube; ++j) {
      int a = index(i, j), b = index(i + 1, j), c = index(i + 1, j + 1), d = index(i, j + 1);
      mesh.triangles.push_back({a, b, c});
      mesh.triangles.push_back({a, c, d});
    }
  return mesh;
}

// Closed and edge-manifold (every edge has exactly two faces, used once in each direction), and χ = V − E + F.
void expectClosedManifold(const sky::Mesh& mesh, int eulerCharacteristic, const std::string& name) {
  auto topology = sky::edgeTopology(mesh);
  for (size_t e = 0; e < topology.edges.size(); ++e) ASSERT_EQ(topology.edgeTriangles[e].size(), 2u) << name;
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(++directed[std::make_pair(t[k], t[(k + 1) % 3])], 1) << name << ": orientation";
  std::vector<char> used(mesh.vertexCount(), 0);
  for (const auto& t : mesh.triangles)
    for (int v : t) used[v] = 1;
  EXPECT_EQ(std::count(used.begin(), used.end(), 1), mesh.vertexCount()) << name << ": unused vertices";
  EXPECT_EQ(mesh.vertexCount() - static_cast<int>(topology.edges.size()) + mesh.triangleCount(), eulerCharacteristic)
      << name;
}

TEST(Decimate, TorusKeepsItsHandleAndItsShape) {
  sky::Mesh ring = torus(80, 40);  // 6400 triangles
  sky::DecimateParams params;
  params.targetTriangles = 600;
  auto decimated = sky::decimateMesh(ring, params);
  ASSERT_TRUE(decimated.ok()) << decimated.error().message;
  EXPECT_EQ(decimated->mesh.triangleCount(), 600);
  EXPECT_GT(decimated->collapses, 0);
  expectClosedManifold(decimated->mesh, 0, "torus");
  // Quadrics keep vertices on the surface: distance from the tube's centre circle stays 0.4.
  double worst = 0;
  for (const auto& p : decimated->mesh.positions) {
    double radial = std::hypot(p.x(), p.y());
    worst = std::max(worst, std::abs(std::hypot(radial - 1, p.z()) - 0.4));
  }
  EXPECT_LT(worst, 0.02);
  EXPECT_NEAR(sky::signedVolume(decimated->mesh) / sky::signedVolume(ring), 1.0, 0.02);
}

TEST(Decimate, NonManifoldInputIsAnErrorAndBadTargetsAreRefused) {
  sky::Mesh fin = box();
  // A third face on the box's edge (0, 1): three faces on one edge.
  fin.positions.emplace_back(2, 0, 0);
  fin.triangles.push_back({0, 1, 8});
  auto result = sky::decimateMesh(fin, sky::DecimateParams{6, 60});
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().kind, sky::Error::Kind::InvalidInput);
  EXPECT_NE(result.error().message.find("more than two faces"), std::string::npos) << result.error().message;
  EXPECT_FALSE(sky::decimateMesh(box(), sky::DecimateParams{3, 60}).ok());
  EXPECT_FALSE(sky::decimateMesh(sky::Mesh{}, sky::DecimateParams{}).ok());
}

TEST(Decimate, KoalaStaysClosedOfGenusZeroAndIsDeterministic) {
  SKY_REQUIRE_TESTDATA();
  sky::Mesh koala = loadObj("good/odedstein-meshes/koala.obj");
  ASSERT_EQ(koala.triangleCount(), 99994);
  sky::DecimateParams params;
  params.targetTriangles = 20000;
  auto first = sky::decimateMesh(koala, params);
  ASSERT_TRUE(first.ok()) << first.error().message;
  EXPECT_EQ(first->mesh.triangleCount(), 20000);
  expectClosedManifold(first->mesh, 2, "koala");
  // The same input gives the same output, bit for bit (no hidden random state).
  auto second = sky::decimateMesh(koala, params);
  ASSERT_TRUE(second.ok());
  ASSERT_EQ(second->mesh.triangles, first->mesh.triangles);
  ASSERT_EQ(second->mesh.positions, first->mesh.positions);
  // No face folds over: every triangle keeps a real area.
  for (int t = 0; t < first->mesh.triangleCount(); ++t) ASSERT_GT(sky::triangleArea(first->mesh, t), 0) << t;
  EXPECT_NEAR(sky::surfaceArea(first->mesh) / sky::surfaceArea(koala), 1.0, 0.01);
  std::cout << "koala: " << first->collapses << " collapses, " << first->rejectedTopology << " refused by the link "
            << "condition, " << first->rejectedNormals << " by the normal guard, " << first->passes
            << " passes, largest error " << first->largestError << "\n";
}

TEST(Decimate, BoundaryVerticesNeverMove) {
  sky::Mesh ring = torus(60, 30);
  // Open it: drop the faces of one quarter of the ring (u in the first quadrant), leaving two boundary loops.
  std::vector<int> keep;
  for (int t = 0; t < ring.triangleCount(); ++t) {
    sky::Vec3 centre = (ring.positions[ring.triangles[t][0]] + ring.positions[ring.triangles[t][1]] +
                        ring.positions[ring.triangles[t][2]]) / 3;
    if (!(centre.x() > 0 && centre.y() > 0)) keep.push_back(t);
  }
  sky::Mesh open = sky::subMesh(ring, keep);
  auto loopsBefore = sky::boundaryLoops(open, sky::edgeTopology(open));
  ASSERT_EQ(loopsBefore.size(), 2u);
  std::vector<sky::Vec3> boundary;
  for (const auto& loop : loopsBefore)
    for (int v : loop) boundary.push_back(open.positions[v]);
  auto decimated = sky::decimateMesh(open, sky::DecimateParams{500, 60});
  ASSERT_TRUE(decimated.ok()) << decimated.error().message;
  EXPECT_NEAR(decimated->mesh.triangleCount(), 500, 2);
  auto loopsAfter = sky::boundaryLoops(decimated->mesh, sky::edgeTopology(decimated->mesh));
  ASSERT_EQ(loopsAfter.size(), 2u);
  std::vector<sky::Vec3> after;
  for (const auto& loop : loopsAfter)
    for (int v : loop) after.push_back(decimated->mesh.positions[v]);
  ASSERT_EQ(after.size(), boundary.size());
  auto less = [](const sky::Vec3& a, const sky::Vec3& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  };
  std::sort(boundary.begin(), boundary.end(), less);
  std::sort(after.begin(), after.end(), less);
  for (size_t i = 0; i < after.size(); ++i) EXPECT_EQ(after[i], boundary[i]);
}

}  // namespace
