// The whole pipeline on every good test mesh, checked against the output contract of DESIGN.md from the
// written files themselves (not from the stages' own measures): report keys, physics recomputed by hand from
// optimized.obj, and pattern.json's pieces — isometric, unflipped, inside their sheets' margins, conforming
// seams that close the lantern up to its ring (no edge covered more than twice, the unglued edges exactly
// the ring), and lantern.obj within the tolerance of optimized.obj: the two-sided Hausdorff distance measured
// here by exact point-to-triangle distances from dense samples of both (support/distance.h), not the stage's.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/pipeline.h"
#include "support/distance.h"
#include "support/shapes.h"
#include "support/test_support.h"

namespace {

struct Case {
  const char* path;
};

const Case kCases[] = {{"good/odedstein-meshes/spot.obj"},           {"good/odedstein-meshes/penguin.obj"},
                       {"good/odedstein-meshes/koala.obj"},          {"good/trimesh/capsule.obj"},
                       {"good/common-3d-test-models/fandisk.obj"},   {"good/trimesh/quadknot.obj"},
                       {"good/trimesh/cube.glb"},                    {"good/trimesh/Duck.glb"},
                       {"good/assimp/BoxTextured-glTF/BoxTextured.gltf"}};

std::string nameOf(const testing::TestParamInfo<Case>& info) {
  std::string name = info.param.path;
  name = name.substr(name.rfind('/') + 1);
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

const sky::OutputFile* findFile(const std::vector<sky::OutputFile>& files, const std::string& name) {
  for (const auto& file : files)
    if (file.name == name) return &file;
  return nullptr;
}

std::string text(const sky::OutputFile& file) { return {file.bytes.begin(), file.bytes.end()}; }


sky::Vec3 vec3(const nlohmann::json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }
sky::Vec2 vec2(const nlohmann::json& j) { return {j[0].get<double>(), j[1].get<double>()}; }

// The distance measure itself, on cases with known answers.
sky::Mesh grid(double width, double depth, double z, int cells) {
  sky::Mesh mesh;
  for (int j = 0; j <= cells; ++j)
    for (int i = 0; i <= cells; ++i) mesh.positions.emplace_back(width * i / cells, depth * j / cells, z);
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      int a = j * (cells + 1) + i, b = a + 1, c = a + cells + 1, d = c + 1;
      mesh.triangles.push_back({a, b, d});
      mesh.triangles.push_back({a, d, c});
    }
  return mesh;
}

TEST(SurfaceDistance, KnownAnswers) {
  // Parallel squares 0.3 apart; a square and a finer triangulation of itself; a square inside a longer one.
  auto parallel = skytest::surfaceDistance(grid(1, 1, 0, 1), grid(1, 1, 0.3, 3));
  EXPECT_NEAR(parallel.forward, 0.3, 1e-12);
  EXPECT_NEAR(parallel.backward, 0.3, 1e-12);
  EXPECT_LT(skytest::surfaceDistance(grid(1, 1, 0, 1), grid(1, 1, 0, 7)).hausdorff, 1e-12);
  auto inside = skytest::surfaceDistance(grid(1, 1, 0, 2), grid(2, 1, 0, 4));
  EXPECT_LT(inside.forward, 1e-12);
  EXPECT_NEAR(inside.backward, 1.0, 1e-12);  // the far end of the long square, x = 2, is 1 from the short one
  EXPECT_GT(inside.backwardSamples, 20 * 8);
}

TEST(SurfaceDistance, PointToTriangleAndTreeAgreeWithBruteForce) {
  skytest::SampleRandom random(7);
  auto point = [&](double spread) {
    return sky::Vec3(spread * (random.uniform() - 0.5), spread * (random.uniform() - 0.5), spread * (random.uniform() - 0.5));
  };
  // Exact point-to-triangle: never above the nearest of a fine barycentric grid, and within its spacing.
  for (int trial = 0; trial < 200; ++trial) {
    sky::Vec3 a = point(1), b = point(1), c = point(1), p = point(3);
    double exact = std::sqrt(skytest::squaredDistanceToTriangle(p, a, b, c));
    double gridBest = std::numeric_limits<double>::infinity();
    const int n = 200;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j)
        gridBest = std::min(gridBest, (a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n) - p).norm());
    EXPECT_LE(exact, gridBest + 1e-12);
    EXPECT_GE(exact, gridBest - 2.0 / n * std::max({(b - a).norm(), (c - a).norm(), (c - b).norm()}));
  }
  // The tree finds the same nearest distance as a scan of every triangle.
  sky::Mesh soup;
  for (int t = 0; t < 300; ++t) {
    sky::Vec3 centre = point(4);
    for (int k = 0; k < 3; ++k) soup.positions.push_back(centre + point(0.5));
    soup.triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});
  }
  skytest::NearestTriangleTree tree(soup.positions, soup.triangles);
  for (int trial = 0; trial < 500; ++trial) {
    sky::Vec3 p = point(6);
    double scan = std::numeric_limits<double>::infinity();
    for (const auto& t : soup.triangles)
      scan = std::min(scan, skytest::squaredDistanceToTriangle(p, soup.positions[t[0]], soup.positions[t[1]], soup.positions[t[2]]));
    EXPECT_DOUBLE_EQ(tree.distance(p, trial % 300), std::sqrt(scan));
  }
}

class Design : public testing::TestWithParam<Case> {};

TEST_P(Design, MeetsTheOutputContract) {
  SKY_REQUIRE_TESTDATA();
  std::string path = skytest::testdataPath(GetParam().path);
  auto bytes = skytest::readFile(path);
  ASSERT_TRUE(bytes) << path;
  std::string folder = path.substr(0, path.rfind('/') + 1);
  sky::Pipeline pipeline;
  pipeline.setModel(path.substr(path.rfind('/') + 1), *bytes, [folder](const std::string& uri) {
    auto relative = sky::sidecarPath(uri);
    return relative ? skytest::readFile(folder + *relative) : std::nullopt;
  });
  sky::DesignParams params;
  auto design = pipeline.run(params);
  ASSERT_TRUE(design.ok()) << design.error().message;
  auto files = sky::designFiles(**design);
  ASSERT_TRUE(files.ok()) << files.error().message;
  for (const char* name : {"report.json", "pattern.json", "pattern.pdf", "pattern.dxf", "optimized.obj", "lantern.obj", "sheet-1.svg"})
    ASSERT_NE(findFile(*files, name), nullptr) << name;

  // report.json: the keys other programs read.
  auto report = nlohmann::json::parse(text(*findFile(*files, "report.json")));
  for (const char* section : {"input", "cut", "ring", "shape", "approximation", "physics", "pattern", "timings"})
    EXPECT_TRUE(report.contains(section)) << section;
  for (const char* key : {"paper_gsm", "frame_g_per_m", "fuel_g", "t_hot_k", "t_ambient_k", "margin", "volume_m3", "area_m2",
                          "frame_length_m", "lift_g", "weight_g", "weight_parts_g", "flies", "scale", "height_mm",
                          "flyable_height_range_mm", "flight_time_s"})
    EXPECT_TRUE(report["physics"].contains(key)) << key;
  for (const char* key : {"tolerance_mm", "hausdorff_mm", "pieces"}) EXPECT_TRUE(report["approximation"].contains(key)) << key;

  // Physics by hand from optimized.obj (mm): the volume closed by the ring disk, the area, the ring length.
  sky::Mesh optimized = skytest::parseObj(text(*findFile(*files, "optimized.obj")));
  auto topology = sky::edgeTopology(optimized);
  auto loops = sky::boundaryLoops(optimized, topology);
  ASSERT_EQ(loops.size(), 1u) << "the optimized surface has exactly one opening";
  sky::Vec3 centre = sky::Vec3::Zero();
  for (int v : loops[0]) centre += optimized.positions[v];
  centre /= double(loops[0].size());
  double volume = 0, ringLength = 0;
  for (const auto& t : optimized.triangles)
    volume += (optimized.positions[t[0]] - centre).dot((optimized.positions[t[1]] - centre).cross(optimized.positions[t[2]] - centre));
  volume /= 6;
  for (size_t i = 0; i < loops[0].size(); ++i)
    ringLength += (optimized.positions[loops[0][(i + 1) % loops[0].size()]] - optimized.positions[loops[0][i]]).norm();
  // The pieces (lantern.obj) within the tolerance of the optimized surface, both ways. The files carry 9
  // significant digits (under 1 µm at lantern sizes), hence the 0.01 mm of slack.
  {
    sky::Mesh lantern = skytest::parseObj(text(*findFile(*files, "lantern.obj")));
    ASSERT_GT(lantern.triangleCount(), 0);
    double tolerance = report["approximation"]["tolerance_mm"].get<double>();
    auto distance = skytest::surfaceDistance(lantern, optimized);
    std::printf("%s: %d pieces, Hausdorff %.3f mm (pieces to surface %.3f, surface to pieces %.3f; %ld + %ld samples), "
                "tolerance %.3f mm, stage's own %.3f mm\n",
                GetParam().path, report["approximation"]["pieces"].get<int>(), distance.hausdorff, distance.forward,
                distance.backward, distance.forwardSamples, distance.backwardSamples, tolerance,
                report["approximation"]["hausdorff_mm"].get<double>());
    EXPECT_LE(distance.hausdorff, tolerance + 0.01) << "lantern.obj is farther from optimized.obj than the tolerance (mm)";
  }
  const auto& surfacePhysics = report["physics_optimized_surface"];
  EXPECT_NEAR(volume * 1e-9, surfacePhysics["volume_m3"].get<double>(), 0.005 * surfacePhysics["volume_m3"].get<double>());
  EXPECT_NEAR(sky::surfaceArea(optimized) * 1e-6, surfacePhysics["area_m2"].get<double>(), 0.005 * surfacePhysics["area_m2"].get<double>());
  EXPECT_NEAR(ringLength * 1e-3, surfacePhysics["frame_length_m"].get<double>(), 0.01 * surfacePhysics["frame_length_m"].get<double>());
  // The lift follows from the volume: V·ρ_a·(1 − T_a/T_h), ρ_a by the ideal gas law.
  const auto& physics = report["physics"];
  double rhoAmbient = 101325 * 0.028965 / (8.314462 * physics["t_ambient_k"].get<double>());
  double lift = physics["volume_m3"].get<double>() * rhoAmbient *
                (1 - physics["t_ambient_k"].get<double>() / physics["t_hot_k"].get<double>()) * 1000;
  EXPECT_NEAR(lift, physics["lift_g"].get<double>(), 0.005 * lift);

  // pattern.json: every piece isometric, unflipped, inside its sheet's margins; seams conforming.
  auto pattern = nlohmann::json::parse(text(*findFile(*files, "pattern.json")));
  EXPECT_EQ(pattern["units"], "mm");
  double width = pattern["sheet"]["width"], height = pattern["sheet"]["height"], margin = pattern["sheet"]["margin"];
  ASSERT_GT(pattern["pieces"].size(), 0u);
  // Every seam gets glue (a tab or a loose glue strip), and the report counts the strips pattern.json lists.
  {
    size_t glueStrips = 0;
    for (const auto& piece : pattern["pieces"])
      for (const auto& tab : piece["tabs"]) glueStrips += tab.value("glue_strip", false) ? 1 : 0;
    EXPECT_EQ(report["pattern"]["unglued_seams"].get<int>(), 0);
    EXPECT_EQ(report["pattern"]["glue_strips"].get<size_t>(), glueStrips);
    EXPECT_EQ(report["pattern"]["seams_with_tabs"].get<int>() + report["pattern"]["seams_with_glue_strips_only"].get<int>(),
              report["pattern"]["seams"].get<int>());
    std::printf("%s: %d seams, %d with tabs, %d glued by strips only, %zu glue strips\n", GetParam().path,
                report["pattern"]["seams"].get<int>(), report["pattern"]["seams_with_tabs"].get<int>(),
                report["pattern"]["seams_with_glue_strips_only"].get<int>(), glueStrips);
  }
  // 3D points of all pieces, welded by position, to count how often each edge is used.
  std::map<std::array<long long, 3>, int> pointIndex;
  std::vector<sky::Vec3> weldedPoints;
  auto weld = [&](const sky::Vec3& p) {
    std::array<long long, 3> key{std::llround(p.x() * 1e3), std::llround(p.y() * 1e3), std::llround(p.z() * 1e3)};
    auto inserted = pointIndex.emplace(key, static_cast<int>(pointIndex.size()));
    if (inserted.second) weldedPoints.push_back(p);
    return inserted.first->second;
  };
  std::map<std::pair<int, int>, int> edgeUse;
  double worstFileError = 0;
  for (const auto& piece : pattern["pieces"]) {
    const auto& v3 = piece["vertices3d"];
    const auto& v2 = piece["vertices2d"];
    ASSERT_EQ(v3.size(), v2.size());
    int positive = 0, negative = 0;
    for (const auto& t : piece["triangles"]) {
      int a = t[0], b = t[1], c = t[2];
      for (auto [i, j] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
        double l3 = (vec3(v3[i]) - vec3(v3[j])).norm(), l2 = (vec2(v2[i]) - vec2(v2[j])).norm();
        worstFileError = std::max(worstFileError, std::abs(l2 - l3));
        int wi = weld(vec3(v3[i])), wj = weld(vec3(v3[j]));
        edgeUse[{std::min(wi, wj), std::max(wi, wj)}]++;
      }
      sky::Vec2 p = vec2(v2[a]), q = vec2(v2[b]), r = vec2(v2[c]);
      double cross = (q - p).x() * (r - p).y() - (q - p).y() * (r - p).x();
      (cross > 0 ? positive : negative)++;
    }
    EXPECT_TRUE(positive == 0 || negative == 0) << "piece " << piece["id"] << " has flipped triangles";
    auto inside = [&](const sky::Vec2& p) {
      return p.x() >= margin - 1e-6 && p.x() <= width - margin + 1e-6 && p.y() >= margin - 1e-6 && p.y() <= height - margin + 1e-6;
    };
    for (const auto& p : v2) EXPECT_TRUE(inside(vec2(p))) << "piece " << piece["id"] << " leaves its sheet's margins";
    for (const auto& tab : piece["tabs"])
      for (const auto& p : tab["polygon"]) EXPECT_TRUE(inside(vec2(p))) << "a tab of " << piece["id"] << " leaves the margins";
  }
  // The file rounds coordinates to 1 µm (both ends, 2D and 3D), so its edge lengths agree to a few µm; in memory they agree to 1e-9.
  EXPECT_LT(worstFileError, 0.004) << "pattern.json: 2D and 3D edge lengths differ (mm)";
  double worstStrain = 0;
  for (const sky::Piece& piece : (*design)->pieces.pieces.pieces)
    for (const sky::Triangle& t : piece.triangles)
      for (int k = 0; k < 3; ++k) {
        int i = t[k], j = t[(k + 1) % 3];
        double l3 = (piece.positions3d[i] - piece.positions3d[j]).norm();
        double l2 = (piece.positions2d[i] - piece.positions2d[j]).norm();
        worstStrain = std::max(worstStrain, std::abs(l2 - l3) / l3);
      }
  EXPECT_LT(worstStrain, 1e-9) << "the flattening must be isometric";
  // Closed up to the ring: every edge is used twice (glued) except the ones on the opening. The pieces may
  // split long ring edges (so a triangle fits its sheet), so the unglued edges are checked by where they lie
  // and by their total length, not by their count: each lies on the ring of optimized.obj (both ends within
  // 2 µm of it: the file rounds to 1 µm) and together they are the ring's length.
  auto distanceToRing = [&](const sky::Vec3& p) {
    double nearest = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < loops[0].size(); ++i) {
      const sky::Vec3& a = optimized.positions[loops[0][i]];
      const sky::Vec3& b = optimized.positions[loops[0][(i + 1) % loops[0].size()]];
      double t = std::clamp((p - a).dot(b - a) / std::max((b - a).squaredNorm(), 1e-30), 0.0, 1.0);
      nearest = std::min(nearest, (a + t * (b - a) - p).norm());
    }
    return nearest;
  };
  int overused = 0, offRing = 0;
  double ungluedLength = 0;
  for (const auto& [edge, count] : edgeUse) {
    overused += count > 2;
    if (count != 1) continue;
    const sky::Vec3 &a = weldedPoints[edge.first], &b = weldedPoints[edge.second];
    ungluedLength += (a - b).norm();
    if (distanceToRing(a) > 0.002 || distanceToRing(b) > 0.002 || distanceToRing(0.5 * (a + b)) > 0.002) ++offRing;
  }
  EXPECT_EQ(overused, 0) << "edges covered by more than two triangles";
  EXPECT_EQ(offRing, 0) << "unglued edges should be only the ring's";
  EXPECT_NEAR(ungluedLength, ringLength, 1e-3 * ringLength) << "the unglued edges should make up the whole ring";
}

INSTANTIATE_TEST_SUITE_P(GoodMeshes, Design, testing::ValuesIn(kCases), nameOf);

}  // namespace
