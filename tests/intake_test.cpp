// Intake on analytic shapes with known answers: welding, degenerate and duplicate faces, orientation repair,
// components, boundary loops, non-manifold edges and vertices, genus, the up-axis guess, the refusals.
#include <gtest/gtest.h>

#include <cmath>

#include "core/intake.h"
#include "support/shapes.h"

namespace {

using sky::Mesh;
using sky::RawModel;
using sky::Vec3;

const double kPi = 3.14159265358979323846;

// The unit cube [0,1]^3, 8 shared vertices, 12 outward triangles.
Mesh cube(const Vec3& offset = Vec3::Zero(), double size = 1) {
  Mesh mesh;
  for (int i = 0; i < 8; ++i) mesh.positions.push_back(offset + size * Vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1));
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (auto& q : quads) {
    mesh.triangles.push_back({q[0], q[1], q[2]});
    mesh.triangles.push_back({q[0], q[2], q[3]});
  }
  return mesh;
}

// Every triangle with its own three vertices, as STL writes them.
Mesh soup(const Mesh& mesh) {
  Mesh out;
  for (const auto& t : mesh.triangles) {
    const int first = out.vertexCount();
    for (int corner : t) out.positions.push_back(mesh.positions[corner]);
    out.triangles.push_back({first, first + 1, first + 2});
  }
  return out;
}

// An open cylinder (no caps) of radius 1 and height `height` along z.
Mesh tube(int n, double height) {
  Mesh mesh;
  for (int level = 0; level < 2; ++level)
    for (int i = 0; i < n; ++i)
      mesh.positions.emplace_back(std::cos(2 * kPi * i / n), std::sin(2 * kPi * i / n), level * height);
  for (int i = 0; i < n; ++i) {
    const int a = i, b = (i + 1) % n, c = n + (i + 1) % n, d = n + i;
    mesh.triangles.push_back({a, b, c});
    mesh.triangles.push_back({a, c, d});
  }
  return mesh;
}

RawModel raw(const Mesh& mesh, const std::string& format = "obj") {
  RawModel model;
  model.mesh = mesh;
  model.format = format;
  model.fileVertices = mesh.vertexCount();
  model.filePolygons = mesh.triangleCount();
  return model;
}

sky::IntakeResult mustIntake(const RawModel& model, const sky::IntakeParams& params = {}) {
  auto result = sky::intake(model, params);
  EXPECT_TRUE(result.ok()) << (result.ok() ? "" : result.error().message);
  return result.ok() ? result.value() : sky::IntakeResult{};
}

TEST(Intake, ClosedCube) {
  const sky::IntakeResult result = mustIntake(raw(cube()));
  const sky::IntakeReport& report = result.report;
  EXPECT_EQ(report.vertices, 8);
  EXPECT_EQ(report.triangles, 12);
  EXPECT_TRUE(report.closed);
  EXPECT_TRUE(report.manifold);
  EXPECT_TRUE(report.orientable);
  EXPECT_EQ(report.genus, 0);
  EXPECT_EQ(report.components, 1);
  EXPECT_EQ(report.boundaryEdges, 0);
  EXPECT_FALSE(report.orientationFlipped);
  EXPECT_NEAR(report.volume, 1.0, 1e-12);
  EXPECT_NEAR(report.area, 6.0, 1e-12);
  EXPECT_EQ(report.box.max, Vec3(1, 1, 1));
  EXPECT_FALSE(sky::checkDesignable(report).has_value());
}

TEST(Intake, WeldsATriangleSoup) {
  Mesh separate = soup(cube());
  ASSERT_EQ(separate.vertexCount(), 36);
  // Jitter far below the tolerance (1e-6 of the diagonal) must weld too.
  for (std::size_t v = 0; v < separate.positions.size(); ++v) separate.positions[v].x() += (v % 3) * 1e-9;
  const sky::IntakeReport report = mustIntake(raw(separate, "stl")).report;
  EXPECT_EQ(report.vertices, 8);
  EXPECT_EQ(report.weldedAway, 28);
  EXPECT_TRUE(report.closed);
  EXPECT_EQ(report.genus, 0);
}

TEST(Intake, WeldToleranceIsRelativeToSize) {
  // Gaps of 1e-2 of the size (a hundredth of an edge): kept apart at the default tolerance (1e-3 of the mean
  // edge), welded at 2e-2; the same at any scale.
  for (double scale : {1e-3, 1.0, 1e4}) {
    Mesh separate = soup(cube(Vec3::Zero(), scale));
    for (std::size_t v = 0; v < separate.positions.size(); v += 2) separate.positions[v].y() += 1e-2 * scale;
    sky::IntakeParams all;
    all.keepLargestComponent = false;
    const sky::IntakeReport apart = mustIntake(raw(separate), all).report;
    EXPECT_GT(apart.vertices, 8) << scale;
    EXPECT_GT(apart.components, 1) << scale;
    sky::IntakeParams loose;
    loose.weldTolerance = 2e-2;
    EXPECT_EQ(mustIntake(raw(separate), loose).report.vertices, 8) << scale;
  }
  // Exact welding only merges equal coordinates (and -0 with +0).
  Mesh signedZero = soup(cube());
  for (Vec3& p : signedZero.positions)
    if (p.x() == 0) p.x() = -0.0;
  sky::IntakeParams exact;
  exact.weldTolerance = 0;
  EXPECT_EQ(mustIntake(raw(signedZero), exact).report.vertices, 8);
}

// A ball made of patches whose shared rims were written 1e-5 of its size apart (the Newell teapot's data:
// 1.28438 against 1.28437): the default tolerance, relative to the mean edge, closes the cracks; relative to
// the diagonal (1e-6 of it, as before) it left them open, and the seams became non-manifold fans and holes.
TEST(Intake, ClosesCracksOfATenThousandthOfTheSize) {
  const int rows = 12, columns = 24;
  Mesh patches;
  // Each of the four quarter patches (by longitude) has its own vertices; a patch's rim is shifted by 1e-5.
  for (int quarter = 0; quarter < 4; ++quarter) {
    const int first = patches.vertexCount();
    const int width = columns / 4 + 1;
    for (int i = 0; i <= rows; ++i)
      for (int j = 0; j < width; ++j) {
        const double theta = kPi * i / rows, phi = 2 * kPi * (quarter * (width - 1) + j) / columns;
        Vec3 p(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
        if (j == 0 || i == 0 || i == rows) p += Vec3(1e-5, -1e-5, 1e-5) * (quarter % 2 ? 1 : -1);
        patches.positions.push_back(p);
      }
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j + 1 < width; ++j) {
        const int a = first + i * width + j, b = a + 1, c = a + width, d = c + 1;
        if (i > 0) patches.triangles.push_back({a, c, b});
        if (i + 1 < rows) patches.triangles.push_back({b, c, d});
      }
  }
  const sky::IntakeReport report = mustIntake(raw(patches)).report;
  EXPECT_TRUE(report.closed) << report.boundaryEdges << " boundary edges";
  EXPECT_TRUE(report.manifold) << report.nonManifoldVertices << " non-manifold vertices";
  EXPECT_EQ(report.components, 1);
  EXPECT_EQ(report.genus, 0);
  EXPECT_FALSE(sky::checkDesignable(report).has_value());
  sky::IntakeParams diagonalScale;  // 1e-6 of the diagonal, the old default, in the new unit
  diagonalScale.weldTolerance = 1e-6 * 2 * std::sqrt(3.0) / 0.25;
  EXPECT_FALSE(mustIntake(raw(patches), diagonalScale).report.closed);
}

TEST(Intake, DropsDegenerateAndDuplicateFaces) {
  Mesh mesh = cube();
  mesh.positions.emplace_back(0.5, 0, 0);    // on the edge 0-1: a zero-area triangle with distinct corners
  mesh.triangles.push_back({0, 0, 1});       // repeated corner
  mesh.triangles.push_back({0, 1, 8});       // collinear
  mesh.triangles.push_back(mesh.triangles[0]);  // the same face again
  mesh.triangles.push_back({mesh.triangles[1][0], mesh.triangles[1][2], mesh.triangles[1][1]});  // reversed copy
  const sky::IntakeReport report = mustIntake(raw(mesh)).report;
  EXPECT_EQ(report.inputTriangles, 16);
  EXPECT_EQ(report.degenerateDropped, 2);
  EXPECT_EQ(report.duplicateFacesDropped, 2);
  EXPECT_EQ(report.triangles, 12);
  EXPECT_EQ(report.vertices, 8);  // the collinear face's extra vertex is gone with it
  EXPECT_TRUE(report.closed);
  EXPECT_TRUE(report.manifold);
}

TEST(Intake, TurnsAnInsideOutCubeOutward) {
  Mesh flipped = cube();
  for (auto& t : flipped.triangles) std::swap(t[1], t[2]);
  ASSERT_LT(sky::signedVolume(flipped), 0);
  const sky::IntakeResult result = mustIntake(raw(flipped));
  EXPECT_TRUE(result.report.orientationFlipped);
  EXPECT_EQ(result.report.trianglesFlipped, 12);
  EXPECT_NEAR(sky::signedVolume(result.mesh), 1.0, 1e-12);
  EXPECT_NEAR(result.report.volume, 1.0, 1e-12);
}

TEST(Intake, MakesMixedOrientationConsistent) {
  Mesh mixed = cube();
  for (int t : {1, 4, 5, 9}) std::swap(mixed.triangles[t][1], mixed.triangles[t][2]);
  const sky::IntakeResult result = mustIntake(raw(mixed));
  EXPECT_EQ(result.report.trianglesFlipped, 4);
  EXPECT_NEAR(sky::signedVolume(result.mesh), 1.0, 1e-12);
  // Every triangle now faces away from the centre.
  for (int t = 0; t < result.mesh.triangleCount(); ++t) {
    const auto& f = result.mesh.triangles[t];
    const Vec3 centroid = (result.mesh.positions[f[0]] + result.mesh.positions[f[1]] + result.mesh.positions[f[2]]) / 3;
    EXPECT_GT(sky::triangleNormal(result.mesh, t).dot(centroid - Vec3(0.5, 0.5, 0.5)), 0) << t;
  }
}

TEST(Intake, TorusHasGenusOne) {
  const double majorRadius = 2, minorRadius = 0.5;
  Mesh ring = skytest::torus(majorRadius, minorRadius, 64, 32);
  for (auto& t : ring.triangles) std::swap(t[1], t[2]);  // written inside out
  const sky::IntakeReport report = mustIntake(raw(ring)).report;
  EXPECT_EQ(report.genus, 1);
  EXPECT_TRUE(report.closed);
  EXPECT_TRUE(report.manifold);
  // Volume 2π²Rr², approached from below by the inscribed grid.
  const double exact = 2 * kPi * kPi * majorRadius * minorRadius * minorRadius;
  EXPECT_GT(report.volume, 0.98 * exact);
  EXPECT_LT(report.volume, exact);
}

TEST(Intake, OpenTubeHasTwoBoundaryLoops) {
  const sky::IntakeReport report = mustIntake(raw(tube(24, 3))).report;
  EXPECT_FALSE(report.closed);
  EXPECT_EQ(report.boundaryEdges, 48);
  EXPECT_EQ(report.boundaryLoops, 2);
  EXPECT_EQ(report.genus, -1);
  EXPECT_TRUE(report.manifold);
  EXPECT_FALSE(sky::checkDesignable(report).has_value());  // holes are the cut's business
}

TEST(Intake, KeepsTheLargestComponent) {
  Mesh two = cube();
  Mesh small = cube(Vec3(3, 0, 0), 0.5);
  for (const auto& t : small.triangles) two.triangles.push_back({t[0] + 8, t[1] + 8, t[2] + 8});
  two.positions.insert(two.positions.end(), small.positions.begin(), small.positions.end());
  const sky::IntakeResult kept = mustIntake(raw(two));
  EXPECT_EQ(kept.report.components, 2);
  EXPECT_EQ(kept.report.triangles, 12);
  EXPECT_EQ(kept.report.vertices, 8);
  EXPECT_NEAR(kept.report.volume, 1.0, 1e-12);  // the big cube
  EXPECT_FALSE(sky::checkDesignable(kept.report).has_value());
  sky::IntakeParams all;
  all.keepLargestComponent = false;
  const sky::IntakeResult both = mustIntake(raw(two), all);
  EXPECT_EQ(both.report.triangles, 24);
  EXPECT_EQ(both.report.keptComponentTriangles, 12);
  EXPECT_EQ(both.report.genus, 0);  // two spheres: total genus 0
  auto refusal = sky::checkDesignable(both.report);
  ASSERT_TRUE(refusal.has_value());
  EXPECT_NE(refusal->message.find("2 separate parts"), std::string::npos);
}

TEST(Intake, NonManifoldEdgesAndVertices) {
  // Three squares (two triangles each) sharing one edge: an edge of three faces.
  Mesh fin;
  fin.positions = {Vec3(0, 0, 0), Vec3(0, 0, 1), Vec3(1, 0, 0), Vec3(1, 0, 1), Vec3(0, 1, 0), Vec3(0, 1, 1),
                   Vec3(-1, 0, 0), Vec3(-1, 0, 1)};
  for (int side : {2, 4, 6}) {
    fin.triangles.push_back({0, side, side + 1});
    fin.triangles.push_back({0, side + 1, 1});
  }
  const sky::IntakeReport finReport = mustIntake(raw(fin)).report;
  EXPECT_EQ(finReport.nonManifoldEdges, 1);
  EXPECT_FALSE(finReport.manifold);
  auto refusal = sky::checkDesignable(finReport);
  ASSERT_TRUE(refusal.has_value());
  EXPECT_EQ(refusal->kind, sky::Error::Kind::CannotBuild);

  // Two cubes touching at one corner: one vertex, two fans.
  Mesh touching = cube();
  Mesh other = cube(Vec3(1, 1, 1));
  for (const auto& t : other.triangles) {
    sky::Triangle shifted{};
    for (int k = 0; k < 3; ++k) shifted[k] = t[k] == 0 ? 7 : t[k] + 8;  // its corner 0 is the first cube's 7
    touching.triangles.push_back(shifted);
  }
  touching.positions.insert(touching.positions.end(), other.positions.begin(), other.positions.end());
  sky::IntakeParams all;
  all.keepLargestComponent = false;
  const sky::IntakeReport report = mustIntake(raw(touching), all).report;
  EXPECT_EQ(report.components, 2);  // edges do not connect them
  EXPECT_EQ(report.nonManifoldVertices, 1);
  EXPECT_EQ(report.nonManifoldEdges, 0);
  EXPECT_FALSE(report.manifold);
  EXPECT_EQ(report.genus, -1);
  // The refusal says where the vertex is, in the model's units: the shared corner (1, 1, 1).
  ASSERT_EQ(report.nonManifoldVertexPositions.size(), 1u);
  EXPECT_EQ(report.nonManifoldVertexPositions[0], Vec3(1, 1, 1));
  sky::IntakeReport joined = report;
  joined.components = 1;
  joined.keptComponentTriangles = joined.triangles;
  auto where = sky::checkDesignable(joined);
  ASSERT_TRUE(where.has_value());
  EXPECT_NE(where->message.find("(non-manifold at (1, 1, 1))"), std::string::npos) << where->message;
  EXPECT_NE(refusal->message.find("at (0, 0, 0.5)"), std::string::npos) << refusal->message;  // the fin's edge
}

TEST(Intake, MobiusStripIsNotOrientable) {
  Mesh strip;
  const int n = 30;
  for (int i = 0; i < n; ++i) {
    const double u = 2 * kPi * i / n;
    for (double s : {-0.3, 0.3}) {
      const double radius = 1 + s * std::cos(u / 2);
      strip.positions.emplace_back(radius * std::cos(u), radius * std::sin(u), s * std::sin(u / 2));
    }
  }
  for (int i = 0; i < n; ++i) {
    int a = 2 * i, b = 2 * i + 1, c = 2 * ((i + 1) % n), d = c + 1;
    if (i == n - 1) std::swap(c, d);  // the half twist joins the strip back flipped
    strip.triangles.push_back({a, c, d});
    strip.triangles.push_back({a, d, b});
  }
  const sky::IntakeReport report = mustIntake(raw(strip)).report;
  EXPECT_FALSE(report.orientable);
  EXPECT_EQ(report.boundaryLoops, 1);  // a Möbius strip has a single boundary curve
  EXPECT_TRUE(sky::checkDesignable(report).has_value());
}

TEST(Intake, RefusesWhatIsNotASurface) {
  RawModel empty;
  empty.format = "obj";
  auto none = sky::intake(empty);
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().kind, sky::Error::Kind::InvalidInput);

  RawModel points = raw(cube());
  points.mesh.triangles.clear();
  auto cloud = sky::intake(points);
  ASSERT_FALSE(cloud.ok());
  EXPECT_NE(cloud.error().message.find("8 vertices but no faces"), std::string::npos);

  RawModel nan = raw(cube());
  nan.mesh.positions[3].y() = std::nan("");
  auto notFinite = sky::intake(nan);
  ASSERT_FALSE(notFinite.ok());
  EXPECT_NE(notFinite.error().message.find("non-finite"), std::string::npos);

  RawModel flat = raw(cube());
  for (Vec3& p : flat.mesh.positions) p = Vec3(1, 2, 3);
  auto point = sky::intake(flat);
  ASSERT_FALSE(point.ok());
  EXPECT_NE(point.error().message.find("single point"), std::string::npos);

  RawModel line = raw(cube());
  for (Vec3& p : line.mesh.positions) p = Vec3(p.x() + p.y() + p.z(), 0, 0);
  auto degenerate = sky::intake(line);
  ASSERT_FALSE(degenerate.ok());
  EXPECT_NE(degenerate.error().message.find("degenerate"), std::string::npos);

  RawModel outOfRange = raw(cube());
  outOfRange.mesh.triangles[5][1] = 99;
  EXPECT_FALSE(sky::intake(outOfRange).ok());
}

// A square pyramid (base 2 × 2, height 1.5) standing on its base along `up`.
Mesh pyramid(int upAxis) {
  Mesh mesh;
  auto point = [&](double a, double b, double height) {
    Vec3 p;
    p[upAxis] = height;
    p[(upAxis + 1) % 3] = a;
    p[(upAxis + 2) % 3] = b;
    return p;
  };
  mesh.positions = {point(-1, -1, 0), point(1, -1, 0), point(1, 1, 0), point(-1, 1, 0), point(0, 0, 1.5)};
  mesh.triangles = {{0, 2, 1}, {0, 3, 2}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  return mesh;
}

TEST(Intake, UpGuess) {
  EXPECT_EQ(mustIntake(raw(pyramid(2), "obj")).report.upGuess, "+z");
  EXPECT_EQ(mustIntake(raw(pyramid(1), "stl")).report.upGuess, "+y");
  EXPECT_EQ(mustIntake(raw(pyramid(0), "ply")).report.upGuess, "+x");
  // Upside down: it stands on its base at the top.
  Mesh upsideDown = pyramid(2);
  for (Vec3& p : upsideDown.positions) p.z() = -p.z();
  EXPECT_EQ(mustIntake(raw(upsideDown, "obj")).report.upGuess, "-z");
  // A cube stands on any face: the file's convention decides.
  EXPECT_EQ(mustIntake(raw(cube(), "obj")).report.upGuess, "+y");
  EXPECT_EQ(mustIntake(raw(cube(), "stl")).report.upGuess, "+z");
  // glTF is +Y up by its specification, whatever the shape.
  EXPECT_EQ(mustIntake(raw(pyramid(2), "glb")).report.upGuess, "+y");
}

TEST(Intake, ReportAsJson) {
  const sky::IntakeReport report = mustIntake(raw(cube())).report;
  const nlohmann::json json = sky::toJson(report);
  EXPECT_EQ(json["format"], "obj");
  EXPECT_EQ(json["vertices"], 8);
  EXPECT_EQ(json["triangles"], 12);
  EXPECT_EQ(json["closed"], true);
  EXPECT_EQ(json["genus"], 0);
  EXPECT_EQ(json["up_guess"], "+y");
  EXPECT_DOUBLE_EQ(json["volume"].get<double>(), 1.0);
  EXPECT_EQ(json["bounding_box"]["size"][2], 1.0);
  for (const char* key : {"file_vertices", "file_polygons", "input_triangles", "welded_away", "degenerate_dropped",
                          "duplicate_faces_dropped", "components", "kept_component_triangles", "boundary_edges",
                          "boundary_loops", "non_manifold_edges", "non_manifold_vertices", "manifold", "orientable",
                          "orientation_flipped", "area", "warnings"})
    EXPECT_TRUE(json.contains(key)) << key;
}

}  // namespace
