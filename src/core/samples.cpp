#include "core/samples.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace sky {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kTargetTriangles = 7000;

// ---- The shapes: a path of stations (cross-section scale λ, height z) from the bottom centre outwards, up
// and back to the top of the axis; each station is a ring, the cross-section scaled by λ at height z. ----

// A piece of the path, t ∈ [0, 1] → (λ, z).
using PathPiece = std::function<Vec2(double)>;

// A meridian line or circular arc in the (r, z) half-plane, with its exact measures by Pappus: the area it
// sweeps is 2π ∫ r ds, the volume it bounds (with the axis) is π ∫ r² dz along the path's direction.
struct MeridianPiece {
  bool isArc = false;
  Vec2 from = Vec2::Zero(), to = Vec2::Zero();  // a line
  Vec2 centre = Vec2::Zero();                   // an arc: centre + radius (cos θ, sin θ), θ from → to
  double radius = 0, angleFrom = 0, angleTo = 0;

  Vec2 at(double t) const {
    if (!isArc) return from + t * (to - from);
    double angle = angleFrom + t * (angleTo - angleFrom);
    return centre + radius * Vec2(std::cos(angle), std::sin(angle));
  }
  double area() const {
    if (!isArc) return kPi * (from.x() + to.x()) * (to - from).norm();
    return 2 * kPi * radius *
           std::abs(centre.x() * (angleTo - angleFrom) + radius * (std::sin(angleTo) - std::sin(angleFrom)));
  }
  double volume() const {
    if (!isArc) {
      double r0 = from.x(), r1 = to.x();
      return kPi * (to.y() - from.y()) * (r0 * r0 + r0 * r1 + r1 * r1) / 3;
    }
    // π ∫ (c + ρ cos θ)² ρ cos θ dθ, term by term.
    double c = centre.x(), rho = radius;
    auto antiderivative = [&](double angle) {
      double sine = std::sin(angle);
      return c * c * sine + 2 * c * rho * (angle / 2 + std::sin(2 * angle) / 4) + rho * rho * (sine - sine * sine * sine / 3);
    };
    return kPi * rho * (antiderivative(angleTo) - antiderivative(angleFrom));
  }
  MeridianPiece scaled(double factor) const {
    MeridianPiece piece = *this;
    piece.from *= factor;
    piece.to *= factor;
    piece.centre *= factor;
    piece.radius *= factor;
    return piece;
  }
};

MeridianPiece line(Vec2 from, Vec2 to) {
  MeridianPiece piece;
  piece.from = from;
  piece.to = to;
  return piece;
}

MeridianPiece arc(Vec2 centre, double radius, double angleFrom, double angleTo) {
  MeridianPiece piece;
  piece.isArc = true;
  piece.centre = centre;
  piece.radius = radius;
  piece.angleFrom = angleFrom;
  piece.angleTo = angleTo;
  return piece;
}

using Meridian = std::vector<MeridianPiece>;

Meridian scaledMeridian(const Meridian& meridian, double factor) {
  Meridian result;
  for (const MeridianPiece& piece : meridian) result.push_back(piece.scaled(factor));
  return result;
}

// Stations along the path, about `spacing` apart where distance is measured in (metricScale·λ, z): for a
// surface of revolution λ is the radius itself (metricScale 1); for a polygon it is a scale factor.
// Points are exact curve points; only their spacing comes from a dense arc-length table.
std::vector<Vec2> sampleStations(const std::vector<PathPiece>& pieces, double metricScale, double spacing) {
  std::vector<Vec2> stations;
  constexpr int dense = 4096;
  for (const PathPiece& piece : pieces) {
    std::vector<double> arcLength(dense + 1, 0);
    Vec2 previous = piece(0);
    for (int i = 1; i <= dense; ++i) {
      Vec2 point = piece(double(i) / dense);
      arcLength[i] = arcLength[i - 1] + std::hypot(metricScale * (point.x() - previous.x()), point.y() - previous.y());
      previous = point;
    }
    int segments = std::max(1, int(std::lround(arcLength[dense] / spacing)));
    for (int k = 0; k < segments; ++k) {  // the piece's end is the next piece's start
      double target = arcLength[dense] * k / segments;
      int i = int(std::upper_bound(arcLength.begin(), arcLength.end(), target) - arcLength.begin()) - 1;
      i = std::clamp(i, 0, dense - 1);
      double span = arcLength[i + 1] - arcLength[i];
      double t = (i + (span > 0 ? (target - arcLength[i]) / span : 0)) / dense;
      stations.push_back(piece(t));
    }
  }
  stations.push_back(pieces.back()(1.0));
  return stations;
}

std::vector<PathPiece> pathOf(const Meridian& meridian) {
  std::vector<PathPiece> pieces;
  for (const MeridianPiece& piece : meridian) pieces.push_back([piece](double t) { return piece.at(t); });
  return pieces;
}

// ---- Lofting rings into a closed mesh ----

// The cross-section: a unit circle when `corners` is empty, else a polygon star-shaped about the axis,
// counter-clockwise seen from above.
struct CrossSection {
  std::vector<Vec2> corners;
};

struct Ring {
  std::vector<double> parameter;  // position around the ring in [0, 1), increasing
  std::vector<int> vertex;
};

// One ring of vertices at a station. Polygon rings keep every corner (at the same parameter on every ring),
// so the zipper below never cuts a corner and each polygon edge stays a ruled strip.
Ring addRing(Mesh& mesh, const CrossSection& section, Vec2 station, double spacing, bool halfStep) {
  Ring ring;
  double scale = station.x(), z = station.y();
  auto add = [&](double parameter, Vec2 point) {
    ring.parameter.push_back(parameter);
    ring.vertex.push_back(mesh.vertexCount());
    mesh.positions.emplace_back(point.x(), point.y(), z);
  };
  if (scale < 1e-9) {  // a pole
    add(0, Vec2::Zero());
    return ring;
  }
  if (section.corners.empty()) {
    int count = std::max(3, int(std::lround(2 * kPi * scale / spacing)));
    double phase = halfStep ? 0.5 : 0.0;  // alternate rings interleave: near-equilateral triangles
    for (int j = 0; j < count; ++j) {
      double angle = 2 * kPi * (j + phase) / count;
      add((j + phase) / count, scale * Vec2(std::cos(angle), std::sin(angle)));
    }
    return ring;
  }
  int edges = int(section.corners.size());
  for (int e = 0; e < edges; ++e) {
    Vec2 a = section.corners[e], b = section.corners[(e + 1) % edges];
    int count = std::max(1, int(std::lround(scale * (b - a).norm() / spacing)));
    for (int j = 0; j < count; ++j) add((e + double(j) / count) / edges, scale * (a + (b - a) * (double(j) / count)));
  }
  return ring;
}

// Triangulates the band between two consecutive rings by walking both in parameter order (a zipper).
// `lower` comes first along the path, so (lower, lower', upper) faces outwards.
void zipRings(Mesh& mesh, const Ring& lower, const Ring& upper) {
  const int n = int(lower.vertex.size()), m = int(upper.vertex.size());
  auto lowerAt = [&](int i) { return i < n ? lower.parameter[i] : 1 + lower.parameter[i - n]; };
  auto upperAt = [&](int j) { return j < m ? upper.parameter[j] : 1 + upper.parameter[j - m]; };
  int i = n == 1 ? 1 : 0, j = m == 1 ? 1 : 0;  // a pole never advances
  while (i < n || j < m) {
    bool advanceLower = j >= m || (i < n && lowerAt(i + 1) <= upperAt(j + 1));
    int a = lower.vertex[(n == 1 ? 0 : i) % n], b = upper.vertex[(m == 1 ? 0 : j) % m];
    if (advanceLower) {
      mesh.triangles.push_back({a, lower.vertex[(i + 1) % n], b});
      ++i;
    } else {
      mesh.triangles.push_back({a, upper.vertex[(j + 1) % m], b});
      ++j;
    }
  }
}

Mesh loft(const CrossSection& section, const std::vector<Vec2>& stations, double spacing) {
  Mesh mesh;
  Ring previous = addRing(mesh, section, stations[0], spacing, false);
  for (size_t k = 1; k < stations.size(); ++k) {
    Ring ring = addRing(mesh, section, stations[k], spacing, k % 2 == 1);
    zipRings(mesh, previous, ring);
    previous = std::move(ring);
  }
  return mesh;
}

// ---- The samples ----

double meridianArea(const Meridian& meridian) {
  double area = 0;
  for (const MeridianPiece& piece : meridian) area += piece.area();
  return area;
}

double meridianVolume(const Meridian& meridian) {
  double volume = 0;
  for (const MeridianPiece& piece : meridian) volume += piece.volume();
  return volume;
}

// A cylinder of radius 0.3 with a hemispherical dome (height 1, so diameter : height = 0.6, close to a
// commercial lantern's 0.56 m : 0.9 m) and a 5 cm rounded bottom edge.
Meridian classicMeridian() {
  const double radius = 0.3, fillet = 0.05, height = 1.0;
  return {line({0, 0}, {radius - fillet, 0}), arc({radius - fillet, fillet}, fillet, -kPi / 2, 0),
          line({radius, fillet}, {radius, height - radius}), arc({0, height - radius}, radius, 0, kPi / 2)};
}

// A hand bell: a wide mouth at the bottom narrowing along a concave arc to a waist, with a hemispherical
// crown on the waist. The concave arc meets the waist with a vertical tangent, so the profile is smooth.
Meridian bellMeridian() {
  const double mouth = 0.42, waist = 0.24, waistHeight = 0.6;
  const double flare = mouth - waist;
  const double flareRadius = (flare * flare + waistHeight * waistHeight) / (2 * flare);
  const Vec2 flareCentre(waist + flareRadius, waistHeight);
  const double mouthAngle = std::atan2(-waistHeight, mouth - flareCentre.x());  // below-left of the centre
  Meridian meridian = {line({0, 0}, {mouth, 0}), arc(flareCentre, flareRadius, mouthAngle + 2 * kPi, kPi),
                       arc({0, waistHeight}, waist, 0, kPi / 2)};
  return scaledMeridian(meridian, 1 / (waistHeight + waist));
}

// A moon: a sphere standing on a small flat base (the cut opens it there anyway).
Meridian moonMeridian() {
  const double radius = 0.5, base = 0.12;
  const double centreHeight = std::sqrt(radius * radius - base * base);
  Meridian meridian = {line({0, 0}, {base, 0}),
                       arc({0, centreHeight}, radius, std::atan2(-centreHeight, base), kPi / 2)};
  return scaledMeridian(meridian, 1 / (centreHeight + radius));
}

// The star: a five-pointed star (outer radius 0.45, inner 0.3: a plump star; with 0.2 its lantern needed a
// 63 g fuel cell to fly, with 0.3 it flies at 1.06 m on the default 25 g) extruded to 0.55, then domed: above the
// prism the cross-section is the star scaled by g = √(1 − u²), u = (z − 0.55)/0.45, up to an apex at z = 1.
struct StarShape {
  double outer = 0.45, inner = 0.3, prismHeight = 0.55, domeHeight = 0.45;
  std::vector<Vec2> corners() const {
    std::vector<Vec2> points;
    for (int k = 0; k < 10; ++k) {
      double angle = kPi / 2 + k * kPi / 5;
      double radius = k % 2 == 0 ? outer : inner;
      points.emplace_back(radius * std::cos(angle), radius * std::sin(angle));
    }
    return points;
  }
  // Volume = star area × ∫ g² dz; each edge's strip on the dome has area |e| c ∫₀¹ √(1 − k u²) du with
  // k = 1 − h²/c² (h: the edge line's distance from the axis), because |∂x/∂t × ∂x/∂z| = g|e|√(1 + g'² h²).
  AnalyticMeasures measures() const {
    std::vector<Vec2> points = corners();
    double starArea = 0, lateral = 0;
    for (size_t e = 0; e < points.size(); ++e) {
      Vec2 a = points[e], b = points[(e + 1) % points.size()];
      double cross = a.x() * b.y() - a.y() * b.x();
      double length = (b - a).norm();
      double distance = std::abs(cross) / length;
      starArea += cross / 2;
      double k = 1 - distance * distance / (domeHeight * domeHeight);
      double integral;  // ∫₀¹ √(1 − k u²) du
      if (std::abs(k) < 1e-14) {
        integral = 1;
      } else if (k > 0) {
        double root = std::sqrt(k);
        integral = std::sqrt(1 - k) / 2 + std::asin(root) / (2 * root);
      } else {
        double root = std::sqrt(-k);
        integral = std::sqrt(1 - k) / 2 + std::asinh(root) / (2 * root);
      }
      lateral += length * (prismHeight + domeHeight * integral);
    }
    return {starArea * (prismHeight + 2 * domeHeight / 3), starArea + lateral};
  }
  // On the flat bottom two rings λ and λ + Δλ are Δλ·h apart across each edge (h: the edge line's distance
  // from the axis, the same for every edge of a regular star): stepping λ by spacing/h gives bands one
  // spacing wide.
  double edgeDistance() const {
    std::vector<Vec2> points = corners();
    Vec2 a = points[0], b = points[1];
    return std::abs(a.x() * b.y() - a.y() * b.x()) / (b - a).norm();
  }
  // On the dome, where λ and z change together, the outline's mean distance from the axis weighs the two
  // better (measured: fewer thin triangles near the apex than with the edge distance).
  double meanRadius() const {
    std::vector<Vec2> points = corners();
    double weighted = 0, perimeter = 0;
    for (size_t e = 0; e < points.size(); ++e) {
      Vec2 a = points[e], b = points[(e + 1) % points.size()];
      const int steps = 64;
      for (int i = 0; i < steps; ++i) weighted += (a + (b - a) * ((i + 0.5) / steps)).norm() * (b - a).norm() / steps;
      perimeter += (b - a).norm();
    }
    return weighted / perimeter;
  }
};

// Spacing for about kTargetTriangles triangles of area spacing²/2 over the given area.
double spacingFor(double area) { return std::sqrt(2 * area / kTargetTriangles); }

Mesh revolvedSample(const Meridian& meridian) {
  double spacing = spacingFor(meridianArea(meridian));
  return loft(CrossSection{}, sampleStations(pathOf(meridian), 1.0, spacing), spacing);
}

Mesh starSample() {
  StarShape star;
  double spacing = spacingFor(star.measures().area);
  const double prism = star.prismHeight, dome = star.domeHeight;
  std::vector<Vec2> stations = sampleStations({[](double t) { return Vec2(t, 0); }}, star.edgeDistance(), spacing);
  stations.pop_back();  // the rim, again the first station of the wall
  std::vector<PathPiece> wall = {
      [prism](double t) { return Vec2(1, prism * t); },
      [prism, dome](double t) {
        // u = sin(φ) with φ uniform: dense where the dome turns flat near the apex.
        double angle = t * kPi / 2;
        return Vec2(t >= 1 ? 0.0 : std::cos(angle), prism + dome * std::sin(angle));
      }};
  for (const Vec2& station : sampleStations(wall, star.meanRadius(), spacing)) stations.push_back(station);
  return loft(CrossSection{star.corners()}, stations, spacing);
}

const std::vector<std::string>& names() {
  static const std::vector<std::string> list = {"classic", "bell", "moon", "star"};
  return list;
}

Error unknownSample(const std::string& name) {
  std::string list;
  for (const std::string& known : names()) list += (list.empty() ? "" : ", ") + known;
  return badArgument("unknown sample \"" + name + "\"; the samples are " + list);
}

}  // namespace

std::vector<std::string> sampleNames() { return names(); }

Result<Mesh> sampleMesh(const std::string& name) {
  if (name == "classic") return revolvedSample(classicMeridian());
  if (name == "bell") return revolvedSample(bellMeridian());
  if (name == "moon") return revolvedSample(moonMeridian());
  if (name == "star") return starSample();
  return unknownSample(name);
}

Result<AnalyticMeasures> analyticMeasures(const std::string& name) {
  auto ofMeridian = [](const Meridian& meridian) {
    return AnalyticMeasures{meridianVolume(meridian), meridianArea(meridian)};
  };
  if (name == "classic") return ofMeridian(classicMeridian());
  if (name == "bell") return ofMeridian(bellMeridian());
  if (name == "moon") return ofMeridian(moonMeridian());
  if (name == "star") return StarShape{}.measures();
  return unknownSample(name);
}

}  // namespace sky
