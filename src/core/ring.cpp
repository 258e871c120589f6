#include "core/ring.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <unsupported/Eigen/NonLinearOptimization>

namespace sky {
namespace {

// Residuals ‖pᵢ − c‖ − r for Eigen's Levenberg–Marquardt; parameters (cx, cy[, r]).
struct CircleResiduals {
  using Scalar = double;
  const std::vector<Vec2>& points;
  std::optional<double> fixedRadius;
  int inputs() const { return fixedRadius ? 2 : 3; }
  int values() const { return static_cast<int>(points.size()); }
  double radius(const Eigen::VectorXd& x) const { return fixedRadius ? *fixedRadius : x[2]; }
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& residual) const {
    for (int i = 0; i < values(); ++i) residual[i] = (points[i] - x.head<2>()).norm() - radius(x);
    return 0;
  }
  int df(const Eigen::VectorXd& x, Eigen::MatrixXd& jacobian) const {
    for (int i = 0; i < values(); ++i) {
      Vec2 d = points[i] - x.head<2>();
      double length = std::max(d.norm(), 1e-300);
      jacobian(i, 0) = -d.x() / length;
      jacobian(i, 1) = -d.y() / length;
      if (!fixedRadius) jacobian(i, 2) = -1;
    }
    return 0;
  }
};

}  // namespace

Circle2 fitCircleKasa(const std::vector<Vec2>& points) {
  // Centred first: x² + y² + D x + E y + F = 0 is badly conditioned far from the origin.
  Vec2 mean = Vec2::Zero();
  for (const Vec2& p : points) mean += p;
  mean /= std::max<size_t>(points.size(), 1);
  Eigen::MatrixXd a(points.size(), 3);
  Eigen::VectorXd b(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    Vec2 p = points[i] - mean;
    a.row(i) << p.x(), p.y(), 1;
    b[i] = -p.squaredNorm();
  }
  Eigen::Vector3d solution = a.colPivHouseholderQr().solve(b);
  Circle2 circle;
  circle.centre = mean + Vec2(-solution[0] / 2, -solution[1] / 2);
  circle.radius = std::sqrt(std::max(0.0, 0.25 * (solution[0] * solution[0] + solution[1] * solution[1]) - solution[2]));
  return circle;
}

Circle2 fitCircle(const std::vector<Vec2>& points, std::optional<double> fixedRadius) {
  Circle2 start = fitCircleKasa(points);
  CircleResiduals residuals{points, fixedRadius};
  Eigen::VectorXd x(residuals.inputs());
  x[0] = start.centre.x();
  x[1] = start.centre.y();
  if (!fixedRadius) x[2] = start.radius;
  Eigen::LevenbergMarquardt<CircleResiduals> solver(residuals);
  solver.parameters.xtol = 1e-14;
  solver.parameters.ftol = 1e-14;
  solver.minimize(x);
  Circle2 circle;
  circle.centre = x.head<2>();
  circle.radius = fixedRadius ? *fixedRadius : x[2];
  circle.iterations = static_cast<int>(solver.iter);
  // Kåsa is already optimal for noiseless points; keep it if the refinement wandered (it never should).
  if (!std::isfinite(circle.radius) || circle.radius <= 0) {
    start.radius = fixedRadius ? *fixedRadius : start.radius;
    return start;
  }
  return circle;
}

Result<RingResult> fitRing(const Mesh& surface, const std::vector<int>& opening, const RingParams& params) {
  const int count = static_cast<int>(opening.size());
  if (count < 3) return cannotBuild("the opening has fewer than three vertices; the cut produced no usable ring");
  if (params.fixedRadius && !(*params.fixedRadius > 0))
    return badArgument("a fixed ring radius must be positive");
  std::vector<Vec3> loop(count);
  for (int i = 0; i < count; ++i) {
    if (opening[i] < 0 || opening[i] >= surface.vertexCount()) return invalidInput("the opening names a vertex the surface does not have");
    loop[i] = surface.positions[opening[i]];
  }
  // Plane: the loop's centroid and its direction of least spread.
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : loop) centroid += p;
  centroid /= count;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Vec3& p : loop) covariance += (p - centroid) * (p - centroid).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  Vec3 normal = eigen.eigenvectors().col(0).normalized();
  Vec3 surfaceCentroid = Vec3::Zero();
  for (const Vec3& p : surface.positions) surfaceCentroid += p;
  surfaceCentroid /= std::max(1, surface.vertexCount());
  if (normal.dot(surfaceCentroid - centroid) < 0) normal = -normal;
  Vec3 u = normal.unitOrthogonal(), v = normal.cross(u);

  std::vector<Vec2> points(count);
  RingResult ring;
  for (int i = 0; i < count; ++i) {
    Vec3 d = loop[i] - centroid;
    points[i] = Vec2(d.dot(u), d.dot(v));
    ring.planarity = std::max(ring.planarity, std::abs(d.dot(normal)));
  }
  Circle2 circle = fitCircle(points, params.fixedRadius);
  // A closed loop goes round its ring's centre. A loop that is nearly straight (a slit) fits best a huge
  // circle far away; then the ring is centred on the loop's centroid with its mean radius instead.
  double farthestFromCentroid = 0, meanFromCentroid = 0;
  for (const Vec2& p : points) {
    farthestFromCentroid = std::max(farthestFromCentroid, p.norm());
    meanFromCentroid += p.norm() / count;
  }
  if (!(circle.centre.norm() <= farthestFromCentroid) || !(circle.radius <= 2 * farthestFromCentroid)) {
    circle.centre = Vec2::Zero();
    circle.radius = params.fixedRadius ? *params.fixedRadius : meanFromCentroid;
    circle.iterations = 0;
  }
  if (!(circle.radius > 0) || !std::isfinite(circle.radius))
    return cannotBuild("the opening is degenerate (its points lie on a line); no ring fits it");
  ring.centre = centroid + circle.centre.x() * u + circle.centre.y() * v;
  ring.normal = normal;
  ring.radius = circle.radius;
  ring.circumference = 2 * M_PI * circle.radius;
  ring.iterations = circle.iterations;
  ring.planarity /= circle.radius;
  double nearest = INFINITY, farthest = 0, squares = 0;
  for (const Vec2& p : points) {
    double distance = (p - circle.centre).norm();
    nearest = std::min(nearest, distance);
    farthest = std::max(farthest, distance);
    squares += (distance - circle.radius) * (distance - circle.radius);
  }
  ring.roundness = (farthest - nearest) / circle.radius;
  ring.rmsError = std::sqrt(squares / count);
  if (ring.roundness > 0.5)
    ring.warnings.push_back("the opening is far from round (its radius varies by " +
                            std::to_string(static_cast<int>(std::lround(100 * ring.roundness))) +
                            "% of the ring's): making it a circle reshapes the bottom; a higher cut may give a "
                            "rounder opening");

  // Targets: the loop's arc-length parameter mapped onto the circle, running the loop's way round, turned so
  // that the targets sit as close to their vertices as a rigid rotation allows.
  std::vector<double> arc(count + 1, 0);
  for (int i = 0; i < count; ++i) arc[i + 1] = arc[i] + (points[(i + 1) % count] - points[i]).norm();
  double total = arc[count];
  double signedArea = 0;
  for (int i = 0; i < count; ++i) {
    const Vec2& a = points[i] - circle.centre;
    const Vec2& b = points[(i + 1) % count] - circle.centre;
    signedArea += a.x() * b.y() - a.y() * b.x();
  }
  double direction = signedArea >= 0 ? 1 : -1;
  double sine = 0, cosine = 0;
  for (int i = 0; i < count; ++i) {
    Vec2 d = points[i] - circle.centre;
    double offset = std::atan2(d.y(), d.x()) - direction * 2 * M_PI * arc[i] / total;
    sine += std::sin(offset);
    cosine += std::cos(offset);
  }
  double start = std::atan2(sine, cosine);
  ring.targets.resize(count);
  for (int i = 0; i < count; ++i) {
    double angle = start + direction * 2 * M_PI * arc[i] / total;
    ring.targets[i] = ring.centre + circle.radius * (std::cos(angle) * u + std::sin(angle) * v);
  }
  return ring;
}

}  // namespace sky
