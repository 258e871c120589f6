// The generated sample models (closed, manifold, outward, upright, measures within 0.5 % of the smooth
// shapes') and the OBJ writer (a cube written and parsed back).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <clocale>
#include <cmath>
#include <sstream>

#include "core/export/obj.h"
#include "core/mesh.h"
#include "core/samples.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

double smallestAngleDegrees(const sky::Mesh& mesh, int triangle) {
  double smallest = 180;
  for (int k = 0; k < 3; ++k) {
    const sky::Vec3& p = mesh.positions[mesh.triangles[triangle][k]];
    sky::Vec3 a = mesh.positions[mesh.triangles[triangle][(k + 1) % 3]] - p;
    sky::Vec3 b = mesh.positions[mesh.triangles[triangle][(k + 2) % 3]] - p;
    smallest = std::min(smallest, std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / kPi);
  }
  return smallest;
}

class Sample : public ::testing::TestWithParam<std::string> {};

TEST_P(Sample, ClosedManifoldOutwardUprightWithExactMeasures) {
  const std::string name = GetParam();
  auto mesh = sky::sampleMesh(name);
  ASSERT_TRUE(mesh.ok()) << mesh.error().message;
  auto exact = sky::analyticMeasures(name);
  ASSERT_TRUE(exact.ok());

  EXPECT_GE(mesh->triangleCount(), 4000) << name;
  EXPECT_LE(mesh->triangleCount(), 10000) << name;

  auto topology = sky::edgeTopology(mesh.value());
  int boundaryEdges = 0, nonManifoldEdges = 0;
  for (const auto& faces : topology.edgeTriangles) {
    boundaryEdges += faces.size() == 1;
    nonManifoldEdges += faces.size() > 2;
  }
  EXPECT_EQ(boundaryEdges, 0) << name;
  EXPECT_EQ(nonManifoldEdges, 0) << name;
  EXPECT_TRUE(sky::boundaryLoops(mesh.value(), topology).empty()) << name;
  std::vector<int> component;
  EXPECT_EQ(sky::connectedComponents(mesh.value(), topology, component), 1) << name;
  // Euler characteristic 2: a sphere (no handles, no pinched vertices glued twice).
  EXPECT_EQ(mesh->vertexCount() - int(topology.edges.size()) + mesh->triangleCount(), 2) << name;

  // Consistently oriented: every interior edge is run in opposite directions by its two triangles.
  int badlyOriented = 0;
  for (size_t e = 0; e < topology.edges.size(); ++e) {
    if (topology.edgeTriangles[e].size() != 2) continue;
    int forward = 0;
    for (int t : topology.edgeTriangles[e])
      for (int k = 0; k < 3; ++k)
        if (mesh->triangles[t][k] == topology.edges[e][0] && mesh->triangles[t][(k + 1) % 3] == topology.edges[e][1])
          ++forward;
    badlyOriented += forward != 1;
  }
  EXPECT_EQ(badlyOriented, 0) << name;

  double volume = sky::signedVolume(mesh.value()), area = sky::surfaceArea(mesh.value());
  EXPECT_GT(volume, 0) << name << ": outward-oriented";
  EXPECT_NEAR(volume, exact->volume, 0.005 * exact->volume) << name;
  EXPECT_NEAR(area, exact->area, 0.005 * exact->area) << name;

  sky::BoundingBox box = sky::boundingBox(mesh.value());
  EXPECT_NEAR(box.min.z(), 0, 1e-12) << name;
  EXPECT_NEAR(box.max.z(), 1, 1e-12) << name;

  // Well-shaped: no slivers, and nearly all triangles close to equilateral. (The star's 44° tips make the
  // bands between its nested rings turn sharply, which is where its few thinner triangles are.)
  double worstAngle = 180;
  int degenerate = 0, roundish = 0;
  for (int t = 0; t < mesh->triangleCount(); ++t) {
    double angle = smallestAngleDegrees(mesh.value(), t);
    worstAngle = std::min(worstAngle, angle);
    roundish += angle >= 24;
    degenerate += sky::triangleArea(mesh.value(), t) < 1e-10;
  }
  EXPECT_EQ(degenerate, 0) << name;
  EXPECT_GT(worstAngle, 8) << name << ": no slivers";
  EXPECT_GE(roundish, 0.9 * mesh->triangleCount()) << name;
}

INSTANTIATE_TEST_SUITE_P(All, Sample, ::testing::ValuesIn(sky::sampleNames()));

TEST(Samples, NamesAndAnalyticShapes) {
  auto names = sky::sampleNames();
  EXPECT_EQ(names.front(), "classic");
  for (const char* required : {"classic", "bell", "moon", "star"})
    EXPECT_NE(std::find(names.begin(), names.end(), required), names.end()) << required;
  auto unknown = sky::sampleMesh("teapot");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("classic"), std::string::npos);
  EXPECT_FALSE(sky::analyticMeasures("teapot").ok());

  // The classic: cylinder r = 0.3 with a hemisphere on top and a 5 cm bottom fillet, by hand (Pappus).
  double r = 0.3, f = 0.05;
  double torusArea = 2 * kPi * f * ((r - f) * kPi / 2 + f);                       // quarter-torus fillet
  double torusVolume = kPi * (r - f) * (r - f) * f + 2 * kPi * f * f * (r - f) * kPi / 4 +
                       2 * kPi * f * f * (4 * f / (3 * kPi)) * kPi / 4;
  // Volume bounded by the fillet up to z = f: full disk of radius (r − f) + the quarter-disk ring, by Pappus.
  double classicVolume = kPi * r * r * (1 - r - f) + 2.0 / 3 * kPi * r * r * r + torusVolume;
  double classicArea = kPi * (r - f) * (r - f) + torusArea + 2 * kPi * r * (1 - r - f) + 2 * kPi * r * r;
  auto classic = sky::analyticMeasures("classic").value();
  EXPECT_NEAR(classic.volume, classicVolume, 1e-12);
  EXPECT_NEAR(classic.area, classicArea, 1e-12);

  // The moon: a sphere of radius R cut at a flat base of radius b, scaled to height 1.
  double R = 0.5, b = 0.12, zc = std::sqrt(R * R - b * b), height = zc + R;
  double capHeight = R - zc;  // the removed cap
  double moonVolume = 4.0 / 3 * kPi * R * R * R - kPi * capHeight * capHeight * (3 * R - capHeight) / 3;
  double moonArea = 4 * kPi * R * R - 2 * kPi * R * capHeight + kPi * b * b;
  auto moon = sky::analyticMeasures("moon").value();
  EXPECT_NEAR(moon.volume, moonVolume / std::pow(height, 3), 1e-12);
  EXPECT_NEAR(moon.area, moonArea / (height * height), 1e-12);
}

// Star measures by brute force: integrate the lateral area numerically on a fine grid of the exact surface.
TEST(Samples, StarMeasuresAgreeWithQuadrature) {
  const double outer = 0.45, inner = 0.3, prism = 0.55, dome = 0.45;
  std::vector<sky::Vec2> corners;
  for (int k = 0; k < 10; ++k) {
    double angle = kPi / 2 + k * kPi / 5, radius = k % 2 ? inner : outer;
    corners.emplace_back(radius * std::cos(angle), radius * std::sin(angle));
  }
  double starArea = 10 * 0.5 * outer * inner * std::sin(kPi / 5);
  double lateral = 0;
  const int steps = 200000;
  for (int e = 0; e < 10; ++e) {
    sky::Vec2 a = corners[e], c = corners[(e + 1) % 10];
    double length = (c - a).norm();
    double distance = std::abs(a.x() * c.y() - a.y() * c.x()) / length;
    // g(z) = √(1 − u²): strip area = |e| ∫ g √(1 + g'² h²) dz, midpoint rule in u.
    double integral = 0;
    for (int i = 0; i < steps; ++i) {
      double u = (i + 0.5) / steps;
      double g = std::sqrt(1 - u * u), slope = -u / (dome * g);
      integral += g * std::sqrt(1 + slope * slope * distance * distance) * dome / steps;
    }
    lateral += length * (prism + integral);
  }
  auto star = sky::analyticMeasures("star").value();
  EXPECT_NEAR(star.volume, starArea * (prism + 2 * dome / 3), 1e-12);
  EXPECT_NEAR(star.area, starArea + lateral, 1e-6);
}

// ---- OBJ ----

struct ParsedObj {
  std::vector<std::string> objects;
  std::vector<sky::Vec3> positions;
  std::vector<std::array<int, 3>> faces;  // 0-based
};

ParsedObj parseObj(const std::string& text) {
  ParsedObj parsed;
  std::istringstream lines(text);
  lines.imbue(std::locale::classic());
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream fields(line);
    fields.imbue(std::locale::classic());
    std::string kind;
    fields >> kind;
    if (kind == "o") {
      std::string name;
      fields >> name;
      parsed.objects.push_back(name);
    } else if (kind == "v") {
      sky::Vec3 p;
      fields >> p.x() >> p.y() >> p.z();
      EXPECT_FALSE(fields.fail()) << line;
      parsed.positions.push_back(p);
    } else if (kind == "f") {
      std::array<int, 3> face;
      fields >> face[0] >> face[1] >> face[2];
      EXPECT_FALSE(fields.fail()) << line;
      for (int& index : face) --index;
      parsed.faces.push_back(face);
    } else {
      ADD_FAILURE() << "unexpected line: " << line;
    }
  }
  return parsed;
}

sky::Mesh unitCube() {
  sky::Mesh mesh;
  for (int i = 0; i < 8; ++i) mesh.positions.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (auto& q : quads) {
    mesh.triangles.push_back({q[0], q[1], q[2]});
    mesh.triangles.push_back({q[0], q[2], q[3]});
  }
  return mesh;
}

TEST(Obj, CubeRoundTrips) {
  sky::Mesh cube = unitCube();
  for (sky::Vec3& p : cube.positions) p = p * 0.123456789 + sky::Vec3(-1.5e-7, 2.0 / 3, 1234.5);
  std::string text = sky::writeObj(cube, "cube", 1000);
  ParsedObj parsed = parseObj(text);
  ASSERT_EQ(parsed.objects, std::vector<std::string>{"cube"});
  ASSERT_EQ(parsed.positions.size(), 8u);
  ASSERT_EQ(parsed.faces.size(), 12u);
  for (int v = 0; v < 8; ++v)
    for (int axis = 0; axis < 3; ++axis) {
      double expected = cube.positions[v][axis] * 1000;
      EXPECT_NEAR(parsed.positions[v][axis], expected, 1e-8 * std::max(1.0, std::abs(expected)));  // 9 digits
    }
  for (int t = 0; t < 12; ++t) EXPECT_EQ(parsed.faces[t], cube.triangles[t]);
  EXPECT_NE(text.find("v "), std::string::npos);
  EXPECT_EQ(text.find(','), std::string::npos);

  sky::Mesh back;
  back.positions = parsed.positions;
  back.triangles = parsed.faces;
  // 9 significant digits of coordinates near 1.2e6 mm are good to ±0.005 mm: the volume to ~2e-4.
  EXPECT_NEAR(sky::signedVolume(back), std::pow(123.456789, 3), 2e-4 * std::pow(123.456789, 3));
  // Without a name there is no `o` line.
  EXPECT_EQ(sky::writeObj(unitCube()).rfind("v 0 0 0\n", 0), 0u);
}

TEST(Obj, SeveralObjectsShareOneIndexSpace) {
  sky::Mesh cube = unitCube(), moved = unitCube();
  for (sky::Vec3& p : moved.positions) p += sky::Vec3(2, 0, 0);
  std::string text = sky::writeObjObjects({{"A1", cube}, {"A2", moved}}, 1.0);
  ParsedObj parsed = parseObj(text);
  ASSERT_EQ(parsed.objects, (std::vector<std::string>{"A1", "A2"}));
  ASSERT_EQ(parsed.positions.size(), 16u);
  ASSERT_EQ(parsed.faces.size(), 24u);
  for (int t = 0; t < 12; ++t)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(parsed.faces[12 + t][k], moved.triangles[t][k] + 8);
  EXPECT_EQ(parsed.positions[8], sky::Vec3(2, 0, 0));
}

TEST(Obj, NumbersIgnoreTheLocale) {
  // A decimal-comma locale, when the machine has one: the OBJ must still use '.'.
  const char* previous = std::setlocale(LC_NUMERIC, nullptr);
  std::string saved = previous ? previous : "C";
  bool comma = false;
  for (const char* name : {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "C.UTF-8"})
    if (std::setlocale(LC_NUMERIC, name) && std::localeconv()->decimal_point[0] == ',') {
      comma = true;
      break;
    }
  sky::Mesh mesh;
  mesh.positions = {{0.5, 1.25, -2.75}};
  std::string text = sky::writeObj(mesh);
  std::setlocale(LC_NUMERIC, saved.c_str());
  EXPECT_EQ(text, "v 0.5 1.25 -2.75\n");
  if (!comma) SUCCEED() << "no decimal-comma locale installed: checked in the C locale only";
}

}  // namespace
