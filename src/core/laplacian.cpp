#include "core/laplacian.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <vector>

namespace sky {

// In: mesh. Out: stiffness C and lumped masses (see the header); assembled from triplets, one per corner.
void cotangentMatrices(const Mesh& mesh, Eigen::SparseMatrix<double>& stiffness, Eigen::VectorXd& mass) {
  const int n = mesh.vertexCount();
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(mesh.triangles.size() * 12);
  mass = Eigen::VectorXd::Zero(n);
  for (const Triangle& t : mesh.triangles) {
    const Vec3 &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
    double doubleArea = (b - a).cross(c - a).norm();
    for (int k = 0; k < 3; ++k) mass[t[k]] += doubleArea / 6;
    double guard = std::max(doubleArea, 1e-300);
    for (int k = 0; k < 3; ++k) {
      int i = t[(k + 1) % 3], j = t[(k + 2) % 3];
      const Vec3& apex = mesh.positions[t[k]];
      Vec3 u = mesh.positions[i] - apex, v = mesh.positions[j] - apex;
      double cotangent = std::clamp(u.dot(v) / guard, -1e4, 1e4);
      double weight = 0.5 * cotangent;
      entries.emplace_back(i, j, -weight);
      entries.emplace_back(j, i, -weight);
      entries.emplace_back(i, i, weight);
      entries.emplace_back(j, j, weight);
    }
  }
  stiffness.resize(n, n);
  stiffness.setFromTriplets(entries.begin(), entries.end());
  double smallest = mass.maxCoeff() * 1e-9 + 1e-300;
  for (int i = 0; i < n; ++i) mass[i] = std::max(mass[i], smallest);
}

}  // namespace sky
