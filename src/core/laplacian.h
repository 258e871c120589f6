// The cotangent Laplacian of a triangle mesh and its lumped masses, shared by the fairing and the geodesic
// distance. In: a triangle mesh. Out: the stiffness matrix C (symmetric positive semidefinite, C = −Δ in
// the weak form: (C x)ᵢ = ½ Σⱼ (cot αᵢⱼ + cot βᵢⱼ)(xᵢ − xⱼ)) and the barycentric vertex areas.
// Method: per triangle, each edge gets half the cotangent of the angle opposite it (clamped to ±10⁴ so a
// near-degenerate triangle cannot dominate); masses are a third of each incident triangle's area, floored at
// 10⁻⁹ of the largest so that isolated vertices keep the systems definite.
#pragma once
#include <Eigen/SparseCore>

#include "core/mesh.h"

namespace sky {

void cotangentMatrices(const Mesh& mesh, Eigen::SparseMatrix<double>& stiffness, Eigen::VectorXd& mass);

}  // namespace sky
