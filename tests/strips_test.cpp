// Developable pieces on analytic lanterns with known flattenings: cylinder, cone frustum, flat disc,
// hemisphere (within tolerance, measured here by brute-force point-to-triangle distances).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <set>

#include "core/approximation.h"
#include "core/strips.h"
#include "core/unfold.h"
#include "support/shapes.h"

namespace {

using sky::Mesh;
using sky::Vec2;
using sky::Vec3;
constexpr double kPi = 3.14159265358979323846;

using skytest::Revolution;
using skytest::revolve;
using skytest::sphereCap;

// Exact point-to-surface distance by brute force over every triangle (independent of the stage's own tree).
double bruteDistance(const Vec3& p, const Mesh& mesh) {
  double best = 1e300;
  for (const auto& t : mesh.triangles)
    best = std::min(best, (sky::closestPointOnTriangle(p, mesh.positions[t[0]], mesh.positions[t[1]],
                                                        mesh.positions[t[2]]) - p).norm());
  return best;
}
std::vector<Vec3> denseSamples(const Mesh& mesh, int steps) {
  std::vector<Vec3> samples;
  for (const auto& t : mesh.triangles)
    for (int i = 0; i <= steps; ++i)
      for (int j = 0; i + j <= steps; ++j) {
        double u = double(i) / steps, v = double(j) / steps;
        samples.push_back(mesh.positions[t[0]] + u * (mesh.positions[t[1]] - mesh.positions[t[0]]) +
                          v * (mesh.positions[t[2]] - mesh.positions[t[0]]));
      }
  return samples;
}

// Every property the brief asks of a piece set.
void expectValidPieces(const sky::StripsResult& result, const sky::StripParams& params) {
  const auto& pieces = result.pieces.pieces;
  ASSERT_FALSE(pieces.empty());
  double usableWidth = params.sheetWidth - 2 * (params.sheetMargin + params.tabWidth);
  double usableHeight = params.sheetHeight - 2 * (params.sheetMargin + params.tabWidth);
  for (const auto& piece : pieces) {
    auto check = sky::checkUnfolding(piece);
    EXPECT_LT(check.maxEdgeError, 1e-9) << piece.name;
    EXPECT_LT(check.areaError, 1e-9) << piece.name;
    EXPECT_FALSE(check.flipped) << piece.name;
    EXPECT_FALSE(check.overlaps) << piece.name;
    Eigen::AlignedBox2d box;
    for (const Vec2& p : piece.positions2d) box.extend(p);
    EXPECT_LE(box.sizes().x(), usableWidth + 1e-9) << piece.name;
    EXPECT_LE(box.sizes().y(), usableHeight + 1e-9) << piece.name;
    // Every vertex lies on the boundary, or the piece is flat (checked by the isometry above).
    ASSERT_EQ(piece.outline.size(), piece.outlineSeam.size());
  }
  // Seams are conforming: each seam's edges, gathered from all pieces, pair up with the same 3D endpoints.
  std::map<int, std::multiset<std::pair<std::array<double, 3>, std::array<double, 3>>>> sides;
  auto key = [](const Vec3& p) {
    return std::array<double, 3>{std::round(p.x() * 1e9), std::round(p.y() * 1e9), std::round(p.z() * 1e9)};
  };
  for (const auto& piece : pieces)
    for (size_t i = 0; i < piece.outline.size(); ++i) {
      int seam = piece.outlineSeam[i];
      if (seam < 0) continue;
      auto a = key(piece.positions3d[piece.outline[i]]);
      auto b = key(piece.positions3d[piece.outline[(i + 1) % piece.outline.size()]]);
      sides[seam].insert(std::min(a, b) == a ? std::make_pair(a, b) : std::make_pair(b, a));
    }
  for (const auto& [seam, edges] : sides)
    for (const auto& edge : edges) EXPECT_EQ(edges.count(edge) % 2, 0u) << "seam " << seam << " unmatched";
}

TEST(Strips, CylinderFlattensToItsRectangle) {
  const double radius = 0.07, height = 0.2;
  const int segments = 48;
  std::vector<std::pair<double, double>> profile;
  for (int r = 0; r <= 4; ++r) profile.push_back({radius, height * r / 4});
  auto lantern = revolve(profile, segments);
  sky::StripParams params;
  auto result = sky::developablePieces(lantern.mesh, lantern.opening, {}, params);
  ASSERT_TRUE(result.ok()) << result.error().message;
  expectValidPieces(*result, params);
  ASSERT_EQ(result->pieceCount, 1);
  const auto& piece = result->pieces.pieces[0];
  Eigen::AlignedBox2d box;
  for (const Vec2& p : piece.positions2d) box.extend(p);
  double perimeter = segments * 2 * radius * std::sin(kPi / segments);  // the polygon's circumference
  double longSide = std::max(box.sizes().x(), box.sizes().y()), shortSide = std::min(box.sizes().x(), box.sizes().y());
  EXPECT_NEAR(longSide, perimeter, 1e-9);
  EXPECT_NEAR(shortSide, height, 1e-9);
  EXPECT_NEAR(longSide, 2 * kPi * radius, 1e-3 * 2 * kPi * radius);  // the polygon is within 0.1% of the circle
  EXPECT_LT(result->hausdorff, 1e-9);
}


TEST(Strips, FrustumFlattensToItsAnnularSector) {
  const double r1 = 0.05, r2 = 0.09, height = 0.12;  // top radius r1 < bottom radius r2
  const int segments = 64;
  std::vector<std::pair<double, double>> profile;
  for (int r = 0; r <= 6; ++r) profile.push_back({r2 + (r1 - r2) * r / 6.0, height * r / 6});
  auto lantern = revolve(profile, segments);
  sky::StripParams params;
  auto result = sky::developablePieces(lantern.mesh, lantern.opening, {}, params);
  ASSERT_TRUE(result.ok()) << result.error().message;
  expectValidPieces(*result, params);
  ASSERT_EQ(result->pieceCount, 1);
  const auto& piece = result->pieces.pieces[0];
  // The polygonal frustum's rows are polygons of circumradius r; their chords give the exact sector.
  double chordFactor = std::sin(kPi / segments) * segments / kPi;  // polygon perimeter / circle perimeter
  double slant = std::hypot(r2 - r1, height);
  double outer = slant * r2 / (r2 - r1), inner = outer - slant;
  // Find the apex in 2D: it is equidistant (ρ₂) from every bottom-ring vertex. Fit a circle (Kåsa) to them.
  std::vector<Vec2> bottom, top;
  for (size_t v = 0; v < piece.positions3d.size(); ++v) {
    if (std::abs(piece.positions3d[v].z()) < 1e-12) bottom.push_back(piece.positions2d[v]);
    if (std::abs(piece.positions3d[v].z() - height) < 1e-12) top.push_back(piece.positions2d[v]);
  }
  ASSERT_EQ(bottom.size(), size_t(segments + 1));  // the closing vertex appears on both cut edges
  Eigen::MatrixXd A(bottom.size(), 3);
  Eigen::VectorXd b(bottom.size());
  for (size_t i = 0; i < bottom.size(); ++i) {
    A.row(i) << 2 * bottom[i].x(), 2 * bottom[i].y(), 1;
    b(i) = bottom[i].squaredNorm();
  }
  Eigen::Vector3d circle = A.colPivHouseholderQr().solve(b);
  Vec2 apex(circle(0), circle(1));
  // Vertices of a polygonal frustum sit on a cone whose slant radii are the true ones at the vertices.
  for (const Vec2& p : bottom) EXPECT_NEAR((p - apex).norm(), outer, 1e-9);
  for (const Vec2& p : top) EXPECT_NEAR((p - apex).norm(), inner, 1e-9);
  // The swept angle: total polygon length along the bottom over ρ₂, against Θ = 2π r₂/ρ₂.
  double sweep = 0;
  std::vector<double> angles;
  for (const Vec2& p : bottom) angles.push_back(std::atan2((p - apex).y(), (p - apex).x()));
  std::sort(angles.begin(), angles.end());
  double largestGap = 2 * kPi - (angles.back() - angles.front());
  for (size_t i = 0; i + 1 < angles.size(); ++i) largestGap = std::max(largestGap, angles[i + 1] - angles[i]);
  sweep = 2 * kPi - largestGap;
  double theta = 2 * kPi * r2 / outer;
  // Chords of the polygon subtend slightly less than the arcs: Θ times the chord factor, exactly.
  EXPECT_NEAR(2 * outer * std::sin(sweep / (2 * segments)) * segments, chordFactor * 2 * kPi * r2, 1e-9);
  EXPECT_NEAR(sweep, theta, 2e-3 * theta);
}

TEST(Strips, FlatDiscStaysItself) {
  const int segments = 40;
  auto lantern = revolve({{0.1, 0}, {0.06, 0}, {0.0, 0}}, segments);
  sky::StripParams params;
  auto result = sky::developablePieces(lantern.mesh, lantern.opening, {}, params);
  ASSERT_TRUE(result.ok()) << result.error().message;
  expectValidPieces(*result, params);
  ASSERT_EQ(result->pieceCount, 1);
  const auto& piece = result->pieces.pieces[0];
  EXPECT_EQ(piece.triangles.size(), lantern.mesh.triangles.size());
  EXPECT_EQ(piece.positions2d.size(), lantern.mesh.positions.size());  // nothing was cut
  // Isometric to the disc: the pairwise distances of all vertices are kept (a rigid motion).
  for (size_t i = 0; i < piece.positions3d.size(); i += 7)
    for (size_t j = 0; j < piece.positions3d.size(); j += 5)
      EXPECT_NEAR((piece.positions2d[i] - piece.positions2d[j]).norm(),
                  (piece.positions3d[i] - piece.positions3d[j]).norm(), 1e-12);
  for (int seam : piece.outlineSeam) EXPECT_EQ(seam, -1);  // the whole outline is the ring
}

TEST(Strips, HemisphereStaysWithinTolerance) {
  auto lantern = sphereCap(0.15, 0.1, 40, 96);
  sky::StripParams params;
  params.tolerance = 0.002;
  auto result = sky::developablePieces(lantern.mesh, lantern.opening, {}, params);
  ASSERT_TRUE(result.ok()) << result.error().message;
  expectValidPieces(*result, params);
  EXPECT_EQ(result->fallbackParts, 0);
  // Independent, brute-force distances from dense samples of both surfaces.
  double worst = 0;
  for (const Vec3& p : denseSamples(result->developable, 3)) worst = std::max(worst, bruteDistance(p, lantern.mesh));
  double worstBack = 0;
  auto back = denseSamples(lantern.mesh, 2);
  for (size_t i = 0; i < back.size(); i += 3) worstBack = std::max(worstBack, bruteDistance(back[i], result->developable));
  EXPECT_LE(worst, params.tolerance);
  EXPECT_LE(worstBack, params.tolerance);
  // No interior vertices that are not flat: a vertex off the outline must have a 3D angle sum of 2π (it can
  // only arise where two strips landed on each other along a whole edge chain, i.e. where they are flat).
  for (const auto& piece : result->pieces.pieces) {
    std::set<int> outline(piece.outline.begin(), piece.outline.end());
    std::vector<double> angleSum(piece.positions3d.size(), 0);
    for (const auto& t : piece.triangles)
      for (int k = 0; k < 3; ++k) {
        Vec3 u = piece.positions3d[t[(k + 1) % 3]] - piece.positions3d[t[k]];
        Vec3 v = piece.positions3d[t[(k + 2) % 3]] - piece.positions3d[t[k]];
        angleSum[t[k]] += std::atan2(u.cross(v).norm(), u.dot(v));
      }
    int inner = 0;
    for (size_t v = 0; v < angleSum.size(); ++v)
      if (!outline.count(static_cast<int>(v))) {
        ++inner;
        EXPECT_NEAR(angleSum[v], 2 * kPi, 1e-8) << piece.name << " vertex " << v;
      }
    EXPECT_LE(inner, static_cast<int>(angleSum.size()) / 50) << piece.name << ": mostly strips";
  }
  // The developable mesh closes the lantern up to its ring: one boundary loop, the opening's length.
  auto topology = sky::edgeTopology(result->developable);
  auto loops = sky::boundaryLoops(result->developable, topology);
  ASSERT_EQ(loops.size(), 1u);
  double ringLength = 0, loopLength = 0;
  for (size_t i = 0; i < lantern.opening.size(); ++i)
    ringLength += (lantern.mesh.positions[lantern.opening[i]] -
                   lantern.mesh.positions[lantern.opening[(i + 1) % lantern.opening.size()]]).norm();
  for (size_t i = 0; i < loops[0].size(); ++i)
    loopLength += (result->developable.positions[loops[0][i]] -
                   result->developable.positions[loops[0][(i + 1) % loops[0].size()]]).norm();
  EXPECT_NEAR(loopLength, ringLength, 1e-9);
  std::printf("hemisphere: %d pieces from %d strips, %d levels, H=%.3f mm (brute %.3f / %.3f), rms %.3f mm\n",
              result->pieceCount, result->stripCount, result->levels, result->hausdorff * 1000, worst * 1000,
              worstBack * 1000, result->rms * 1000);
}

// Pieces of a 15 cm sphere cap (cut at 10% of its height) in one strip mode: valid, within the tolerance by
// brute force. Returns the result for the mode's own checks.
sky::StripsResult capPiecesWithinTolerance(sky::StripMode mode, const char* name) {
  auto lantern = sphereCap(0.15, 0.1, 40, 96);
  sky::StripParams params;
  params.mode = mode;
  auto result = sky::developablePieces(lantern.mesh, lantern.opening, {}, params);
  EXPECT_TRUE(result.ok()) << result.error().message;
  if (!result.ok()) return {};
  EXPECT_EQ(result->modeUsed, name);
  expectValidPieces(*result, params);
  double worst = 0;
  for (const Vec3& p : denseSamples(result->developable, 2)) worst = std::max(worst, bruteDistance(p, lantern.mesh));
  EXPECT_LE(worst, params.tolerance);
  std::printf("%s: %d pieces from %d strips, %d levels, H=%.3f mm (brute %.3f), fallback %d\n", name,
              result->pieceCount, result->stripCount, result->levels, result->hausdorff * 1000, worst * 1000,
              result->fallbackParts);
  return *result;
}

TEST(Strips, GoresOnASphereCapStayWithinTolerance) { capPiecesWithinTolerance(sky::StripMode::Gores, "gores"); }

// Ring-distance strips on a sphere cap: the distance from the ring is the latitude arc, so the strips are
// the cap's latitude bands, exact on paper, within the tolerance, and a cone cap at the pole.
TEST(Strips, GeodesicStripsOnASphereCapStayWithinTolerance) {
  sky::StripsResult result = capPiecesWithinTolerance(sky::StripMode::Geodesic, "geodesic");
  EXPECT_EQ(result.fallbackParts, 0);
  // A sphere of radius 15 cm: the sagitta bound gives strips of about √(8·0.15·0.002) = 4.9 cm along an
  // arc of about 44 cm from the ring to the pole, so about a dozen levels, not hundreds.
  EXPECT_GE(result.levels, 6);
  EXPECT_LE(result.levels, 24);
}

TEST(Strips, GoresFindTheirPoleInsideATriangle) {
  auto lantern = sphereCap(0.12, 0.15, 30, 64);
  lantern.mesh.positions.back().x() += 0.003;  // the apex off the axis: the axis now pierces a fan triangle
  sky::StripParams params;
  params.mode = sky::StripMode::Gores;
  auto result = sky::developablePieces(lantern.mesh, lantern.opening, {}, params);
  ASSERT_TRUE(result.ok()) << result.error().message;
  expectValidPieces(*result, params);
  EXPECT_EQ(result->fallbackParts, 0);
  EXPECT_LE(result->pieceCount, 4);
  double worst = 0;
  for (const Vec3& p : denseSamples(result->developable, 2)) worst = std::max(worst, bruteDistance(p, lantern.mesh));
  EXPECT_LE(worst, params.tolerance);
  auto json = sky::toJson(*result);
  EXPECT_EQ(json["mode"], "gores");
  EXPECT_EQ(json["pieces"], result->pieceCount);
  EXPECT_NEAR(json["tolerance_mm"].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(json["hausdorff_mm"].get<double>(), result->hausdorff * 1000, 1e-12);
  for (const char* key : {"rms_mm", "max_strain", "feature_edges_on_seams"}) EXPECT_TRUE(json.contains(key)) << key;
}

TEST(Strips, CylinderGoresSpanItsCircumference) {
  const double radius = 0.07, height = 0.2;
  const int segments = 48;
  std::vector<std::pair<double, double>> profile;
  for (int r = 0; r <= 4; ++r) profile.push_back({radius, height * r / 4});
  auto lantern = revolve(profile, segments, true);  // with a flat top cap (a sharp rim)
  sky::StripParams params;
  params.mode = sky::StripMode::Gores;
  auto result = sky::developablePieces(lantern.mesh, lantern.opening, {}, params);
  ASSERT_TRUE(result.ok()) << result.error().message;
  expectValidPieces(*result, params);
  // The side and the cap are two flat regions (the rim is a feature): each keeps its exact shape.
  double bottomLength = 0;
  for (const auto& piece : result->pieces.pieces)
    for (size_t i = 0; i < piece.outline.size(); ++i) {
      int a = piece.outline[i], b = piece.outline[(i + 1) % piece.outline.size()];
      if (piece.outlineSeam[i] < 0) bottomLength += (piece.positions2d[a] - piece.positions2d[b]).norm();
    }
  double perimeter = segments * 2 * radius * std::sin(kPi / segments);
  EXPECT_NEAR(bottomLength, perimeter, 1e-9);
  EXPECT_LT(result->hausdorff, 1e-9);
  EXPECT_DOUBLE_EQ(result->featureEdgesOnSeams, 1.0);
}

}  // namespace

namespace {

// A dome with a sharp ridge over its top along x = 0 (two curved regions meeting at a feature line), so bands
// cross the region border between their levels. Regression: the loft of a band part once joined the two ends
// of a side (the level points around a border vertex between levels) and both regions then got the same
// triangle folded over the border, an edge covered four times (fandisk, Duck, cube, BoxTextured); and a rung
// along a side made sliver triangles that flipped once written to 1 µm (cube).
TEST(Strips, RidgedDomeCoversEveryEdgeAtMostTwice) {
  Revolution dome = sphereCap(0.3, 0.3, 30, 32);  // rows finer than the bands: border vertices between levels
  double top = 0;
  for (const Vec3& p : dome.mesh.positions) top = std::max(top, p.z());
  for (Vec3& p : dome.mesh.positions) p.z() += 0.8 * std::abs(p.x()) * p.z() / top;  // the ring stays planar
  auto topology = sky::edgeTopology(dome.mesh);
  std::vector<char> features(topology.edges.size(), 0);
  int featureCount = 0;
  for (size_t e = 0; e < topology.edges.size(); ++e) {
    const Vec3 &a = dome.mesh.positions[topology.edges[e][0]], &b = dome.mesh.positions[topology.edges[e][1]];
    if (std::abs(a.x()) < 1e-12 && std::abs(b.x()) < 1e-12) features[e] = 1, ++featureCount;
  }
  ASSERT_GE(featureCount, 60);  // both meridians in the plane x = 0, from the ring to the apex
  for (sky::StripMode mode : {sky::StripMode::Bands, sky::StripMode::Gores}) {
    sky::StripParams params;
    params.mode = mode;
    auto result = sky::developablePieces(dome.mesh, dome.opening, features, params);
    ASSERT_TRUE(result.ok()) << result.error().message;
    expectValidPieces(*result, params);
    // Every edge of the developable mesh is shared by at most two triangles; the unglued ones are the ring's.
    const Mesh& developable = result->developable;
    auto developableTopology = sky::edgeTopology(developable);
    int overused = 0, offRing = 0;
    for (size_t e = 0; e < developableTopology.edges.size(); ++e) {
      size_t users = developableTopology.edgeTriangles[e].size();
      overused += users > 2;
      if (users == 1)
        for (int v : developableTopology.edges[e]) offRing += std::abs(developable.positions[v].z()) > 1e-12;
    }
    EXPECT_EQ(overused, 0) << result->modeUsed;
    EXPECT_EQ(offRing, 0) << result->modeUsed;
    // No sliver: every paper triangle is at least 5 µm high (the files round to 1 µm).
    int slivers = 0;
    for (const auto& piece : result->pieces.pieces)
      for (const auto& t : piece.triangles) {
        Vec2 p = piece.positions2d[t[0]], q = piece.positions2d[t[1]], r = piece.positions2d[t[2]];
        double doubleArea = std::abs((q - p).x() * (r - p).y() - (q - p).y() * (r - p).x());
        double longest = std::max({(q - p).norm(), (r - q).norm(), (p - r).norm()});
        slivers += doubleArea / longest < 5e-6;
      }
    EXPECT_EQ(slivers, 0) << result->modeUsed;
    EXPECT_GE(result->featureEdgesOnSeams, 0.999) << result->modeUsed;
  }
}

}  // namespace
