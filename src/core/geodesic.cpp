#include "core/geodesic.h"

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>

#include "core/laplacian.h"

namespace sky {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;
using Triplet = Eigen::Triplet<double>;

}  // namespace

// In: mesh, sources. Out: distance per vertex. Method: heat flow, normalized gradient, Poisson solve with the
// sources held at zero (see the header); the block of the free vertices is symmetric positive definite on
// every component that holds a source, so one LDLᵀ factorization per solve.
Result<std::vector<double>> geodesicDistance(const Mesh& mesh, const std::vector<int>& sources,
                                             const GeodesicParams& params) {
  const int n = mesh.vertexCount();
  if (sources.empty()) return badArgument("geodesic distance needs at least one source vertex");
  for (int s : sources)
    if (s < 0 || s >= n) return badArgument("a source vertex of the geodesic distance is not on the mesh");
  // Vertices connected to a source; the rest are left out of both solves.
  std::vector<int> component(n, -1);
  {
    std::vector<std::vector<int>> neighbours(n);
    for (const Triangle& t : mesh.triangles)
      for (int k = 0; k < 3; ++k) neighbours[t[k]].push_back(t[(k + 1) % 3]), neighbours[t[(k + 1) % 3]].push_back(t[k]);
    std::vector<int> stack(sources.begin(), sources.end());
    for (int s : sources) component[s] = 0;
    while (!stack.empty()) {
      int v = stack.back();
      stack.pop_back();
      for (int w : neighbours[v])
        if (component[w] < 0) component[w] = 0, stack.push_back(w);
    }
  }
  SparseMatrix stiffness;
  Eigen::VectorXd mass;
  cotangentMatrices(mesh, stiffness, mass);
  double edgeSum = 0;
  long edgeCount = 0;
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k, ++edgeCount) edgeSum += (mesh.positions[t[k]] - mesh.positions[t[(k + 1) % 3]]).norm();
  const double h = edgeCount > 0 ? edgeSum / edgeCount : 1;
  const double time = params.timeFactor * h * h;
  // Reached vertices, numbered; isolated ones get a unit diagonal so the systems stay definite.
  std::vector<char> isSource(n, 0);
  for (int s : sources) isSource[s] = 1;
  // 1. Heat: (M + tC) u = δ (sources at 1).
  SparseMatrix heat = stiffness * time;
  for (int i = 0; i < n; ++i) heat.coeffRef(i, i) += component[i] == 0 ? mass[i] : 1.0;
  Eigen::VectorXd start = Eigen::VectorXd::Zero(n);
  for (int s : sources) start[s] = 1;
  Eigen::SimplicialLDLT<SparseMatrix> heatSolver(heat);
  if (heatSolver.info() != Eigen::Success) return cannotBuild("the heat step of the geodesic distance failed");
  Eigen::VectorXd u = heatSolver.solve(start);
  // 2. X = −∇u/|∇u| per face, and its integrated divergence per vertex.
  Eigen::VectorXd divergence = Eigen::VectorXd::Zero(n);
  for (const Triangle& t : mesh.triangles) {
    const Vec3 p[3] = {mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]};
    Vec3 normal = (p[1] - p[0]).cross(p[2] - p[0]);
    const double doubleArea = normal.norm();
    if (!(doubleArea > 0)) continue;
    normal /= doubleArea;
    Vec3 gradient = Vec3::Zero();
    for (int k = 0; k < 3; ++k) gradient += u[t[k]] * normal.cross(p[(k + 2) % 3] - p[(k + 1) % 3]);
    const double length = gradient.norm();
    if (!(length > 0)) continue;
    const Vec3 field = -gradient / length;
    for (int k = 0; k < 3; ++k) {
      const Vec3& a = p[k];
      const Vec3& b = p[(k + 1) % 3];
      const Vec3& c = p[(k + 2) % 3];
      const Vec3 toB = b - a, toC = c - a;
      // cot of the angle at c (opposite a→b) and at b (opposite a→c).
      const double cotC = (a - c).dot(b - c) / std::max((a - c).cross(b - c).norm(), 1e-300);
      const double cotB = (a - b).dot(c - b) / std::max((a - b).cross(c - b).norm(), 1e-300);
      divergence[t[k]] += 0.5 * (cotC * toB.dot(field) + cotB * toC.dot(field));
    }
  }
  // 3. Poisson: C φ = −∇·X on the free vertices, φ = 0 at the sources.
  std::vector<int> freeIndex(n, -1);
  int freeCount = 0;
  for (int i = 0; i < n; ++i)
    if (!isSource[i] && component[i] == 0) freeIndex[i] = freeCount++;
  std::vector<double> distance(n, 0);
  if (freeCount > 0) {
    std::vector<Triplet> entries;
    entries.reserve(stiffness.nonZeros());
    for (int column = 0; column < stiffness.outerSize(); ++column)
      for (SparseMatrix::InnerIterator it(stiffness, column); it; ++it) {
        const int row = static_cast<int>(it.row());
        if (freeIndex[row] >= 0 && freeIndex[column] >= 0) entries.emplace_back(freeIndex[row], freeIndex[column], it.value());
      }
    SparseMatrix poisson(freeCount, freeCount);
    poisson.setFromTriplets(entries.begin(), entries.end());
    Eigen::VectorXd right(freeCount);
    for (int i = 0; i < n; ++i)
      if (freeIndex[i] >= 0) right[freeIndex[i]] = -divergence[i];
    Eigen::SimplicialLDLT<SparseMatrix> poissonSolver(poisson);
    if (poissonSolver.info() != Eigen::Success) return cannotBuild("the distance solve of the geodesic distance failed");
    Eigen::VectorXd phi = poissonSolver.solve(right);
    for (int i = 0; i < n; ++i)
      if (freeIndex[i] >= 0) distance[i] = std::isfinite(phi[freeIndex[i]]) ? std::max(phi[freeIndex[i]], 0.0) : 0.0;
  }
  const double largest = *std::max_element(distance.begin(), distance.end());
  for (int i = 0; i < n; ++i)
    if (component[i] != 0) distance[i] = largest;
  return distance;
}

}  // namespace sky
