#include "core/fairing.h"

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>

#include "core/features.h"
#include "core/laplacian.h"

namespace sky {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;
using Triplet = Eigen::Triplet<double>;
using Positions = Eigen::MatrixX3d;

Positions toMatrix(const std::vector<Vec3>& points) {
  Positions matrix(points.size(), 3);
  for (size_t i = 0; i < points.size(); ++i) matrix.row(i) = points[i].transpose();
  return matrix;
}

// Splits a square system into the free block and the coupling to the fixed vertices.
void splitSystem(const SparseMatrix& matrix, const std::vector<int>& freeIndex, int freeCount, int fixedCount,
                 const std::vector<int>& fixedIndex, SparseMatrix& freeBlock, SparseMatrix& coupling) {
  std::vector<Triplet> freeEntries, couplingEntries;
  freeEntries.reserve(matrix.nonZeros());
  for (int column = 0; column < matrix.outerSize(); ++column)
    for (SparseMatrix::InnerIterator it(matrix, column); it; ++it) {
      int row = static_cast<int>(it.row());
      if (freeIndex[row] < 0) continue;
      if (freeIndex[column] >= 0) freeEntries.emplace_back(freeIndex[row], freeIndex[column], it.value());
      else couplingEntries.emplace_back(freeIndex[row], fixedIndex[column], it.value());
    }
  freeBlock.resize(freeCount, freeCount);
  freeBlock.setFromTriplets(freeEntries.begin(), freeEntries.end());
  coupling.resize(freeCount, fixedCount);
  coupling.setFromTriplets(couplingEntries.begin(), couplingEntries.end());
}

// x = A⁻¹ b for three right-hand sides with A's SimplicialLDLT factorization P A Pᵀ = L D Lᵀ: the arithmetic of
// Eigen's own solve, column by column, but one pass over L for all three columns instead of one per column
// (the fairing's nine solves were 15% of its instructions, most of them index loads repeated per column).
Positions solveThree(const Eigen::SimplicialLDLT<SparseMatrix>& solver, const Positions& right) {
  using RowPositions = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  RowPositions x = solver.permutationP() * right;
  const SparseMatrix& lower = solver.matrixL().nestedExpression();
  const Eigen::VectorXd& diagonal = solver.vectorD();
  const int n = static_cast<int>(lower.cols());
  const int* outer = lower.outerIndexPtr();
  const int* innerNonZeros = lower.innerNonZeroPtr();
  const int* inner = lower.innerIndexPtr();
  const double* value = lower.valuePtr();
  auto columnEnd = [&](int j) { return innerNonZeros ? outer[j] + innerNonZeros[j] : outer[j + 1]; };
  double* data = x.data();
  for (int j = 0; j < n; ++j) {  // L y = P b (unit diagonal)
    const double a = data[3 * j], b = data[3 * j + 1], c = data[3 * j + 2];
    if (a == 0 && b == 0 && c == 0) continue;
    for (int k = outer[j], end = columnEnd(j); k < end; ++k) {
      const int i = inner[k];
      if (i <= j) continue;
      data[3 * i] -= a * value[k];
      data[3 * i + 1] -= b * value[k];
      data[3 * i + 2] -= c * value[k];
    }
  }
  for (int i = 0; i < n; ++i) {  // D z = y
    const double inverse = 1.0 / diagonal[i];
    for (int axis = 0; axis < 3; ++axis) data[3 * i + axis] = inverse * data[3 * i + axis];
  }
  for (int j = n - 1; j >= 0; --j) {  // Lᵀ w = z
    double a = data[3 * j], b = data[3 * j + 1], c = data[3 * j + 2];
    for (int k = outer[j], end = columnEnd(j); k < end; ++k) {
      const int i = inner[k];
      if (i <= j) continue;
      a -= value[k] * data[3 * i];
      b -= value[k] * data[3 * i + 1];
      c -= value[k] * data[3 * i + 2];
    }
    data[3 * j] = a, data[3 * j + 1] = b, data[3 * j + 2] = c;
  }
  return solver.permutationPinv() * x;
}

Positions vertexNormals(const Mesh& mesh, const Positions& x) {
  Positions normals = Positions::Zero(x.rows(), 3);
  for (const Triangle& t : mesh.triangles) {
    Eigen::RowVector3d a = x.row(t[0]), b = x.row(t[1]), c = x.row(t[2]);
    Eigen::RowVector3d weighted = (b - a).cross(c - a);  // area-weighted
    for (int k = 0; k < 3; ++k) normals.row(t[k]) += weighted;
  }
  for (int i = 0; i < normals.rows(); ++i) {
    double length = normals.row(i).norm();
    if (length > 0) normals.row(i) /= length;
  }
  return normals;
}

Mesh withPositions(const Mesh& mesh, const Positions& x) {
  Mesh out;
  out.triangles = mesh.triangles;
  out.positions.resize(x.rows());
  for (int i = 0; i < x.rows(); ++i) out.positions[i] = x.row(i).transpose();
  return out;
}

}  // namespace

Result<FairingResult> fairSurface(const Mesh& surface, const std::vector<int>& opening, const RingResult& ring,
                                  const FairingParams& params) {
  const int n = surface.vertexCount();
  if (n == 0 || surface.triangles.empty()) return invalidInput("there is no surface to optimize");
  if (ring.targets.size() != opening.size())
    return invalidInput("the ring has " + std::to_string(ring.targets.size()) + " targets for an opening of " +
                        std::to_string(opening.size()) + " vertices; fit the ring to this opening");
  if (!(params.smoothing >= 0 && params.smoothing <= 1)) return badArgument("smoothing must be between 0 and 1");
  if (!(params.smoothingScale > 0)) return badArgument("the smoothing scale must be positive");
  if (!(params.maxDistance > 0)) return badArgument("the distance bound must be positive");

  FairingResult result;
  result.opening = opening;
  EdgeTopology topology = edgeTopology(surface);
  result.featureEdge = featureEdges(surface, topology, params.featureAngle);
  std::vector<char> onFeature = featureVertices(surface, topology, result.featureEdge);
  result.before = measureOpenSurface(surface, opening, ring.centre);

  // Fixed vertices: the opening, on its targets. Everything else is solved for.
  std::vector<int> freeIndex(n, 0), fixedIndex(n, -1);
  const int fixedCount = static_cast<int>(opening.size());
  Positions fixedTargets(fixedCount, 3);
  for (int k = 0; k < fixedCount; ++k) {
    int v = opening[k];
    if (v < 0 || v >= n) return invalidInput("the opening names a vertex the surface does not have");
    if (fixedIndex[v] >= 0) return invalidInput("the opening visits a vertex twice; it is not a simple loop");
    fixedIndex[v] = k;
    freeIndex[v] = -1;
    fixedTargets.row(k) = ring.targets[k].transpose();
  }
  int freeCount = 0;
  for (int v = 0; v < n; ++v)
    if (freeIndex[v] >= 0) freeIndex[v] = freeCount++;
  if (freeCount == 0) return cannotBuild("the surface has no vertex away from its opening; refine it first");

  const Positions input = toMatrix(surface.positions);
  auto assemble = [&](const Positions& freePart) {
    Positions x(n, 3);
    for (int v = 0; v < n; ++v) {
      if (freeIndex[v] >= 0) x.row(v) = freePart.row(freeIndex[v]);
      else x.row(v) = fixedTargets.row(fixedIndex[v]);
    }
    return x;
  };

  SparseMatrix stiffness;
  Eigen::VectorXd mass;
  cotangentMatrices(surface, stiffness, mass);

  // ---- 1. Least-squares smoothing ----
  // ALGORITHMS.md scales every Laplacian coordinate by w, which also scales the mean curvature of the whole
  // shape: with w = 0.3 a sphere collapses towards the flat disk spanning its ring. Instead every vertex is
  // also softly anchored where it was, with a weight 1/ℓ⁴ that balances the bi-Laplacian at wavelength ℓ:
  //   E(x) = (Cx − W C x⁰)ᵀ M⁻¹ (Cx − W C x⁰) + Σᵢ λᵢ Mᵢ ‖xᵢ − xᵢ⁰‖².
  // A mode with Laplacian eigenvalue k keeps (w k² + λ)/(k² + λ) of its amplitude: the shape (k² ≪ λ) stays,
  // detail finer than ℓ (k² ≫ λ) is damped to w. Feature vertices and their one-ring keep w = 1, and feature
  // vertices carry a much stronger anchor, so creases keep their angle.
  const double detail = 1.0 - params.smoothing;
  const double anchor = 1.0 / std::pow(params.smoothingScale, 4);
  const double featureAnchor = 1e3 * anchor;
  std::vector<char> keepDetail = onFeature;
  for (int e = 0; e < static_cast<int>(topology.edges.size()); ++e) {
    int a = topology.edges[e][0], b = topology.edges[e][1];
    if (onFeature[a] || onFeature[b]) keepDetail[a] = keepDetail[b] = 1;
  }
  Eigen::VectorXd detailWeight(n), anchorWeight(n);
  for (int v = 0; v < n; ++v) {
    detailWeight[v] = keepDetail[v] ? 1.0 : detail;
    anchorWeight[v] = (onFeature[v] ? featureAnchor : anchor) * mass[v];
  }
  Eigen::VectorXd inverseMass = mass.cwiseInverse();
  SparseMatrix weightedStiffness = inverseMass.asDiagonal() * stiffness;  // M⁻¹ C
  SparseMatrix normal = SparseMatrix(stiffness.transpose()) * weightedStiffness;  // Cᵀ M⁻¹ C
  SparseMatrix anchorMatrix(n, n);
  anchorMatrix.setIdentity();
  anchorMatrix = anchorWeight.asDiagonal() * anchorMatrix;
  SparseMatrix smoothingMatrix = normal + anchorMatrix;
  Positions differential = detailWeight.asDiagonal() * (stiffness * input);  // W C x⁰
  Positions smoothingRight = SparseMatrix(stiffness.transpose()) * (inverseMass.asDiagonal() * differential);
  smoothingRight += anchorWeight.asDiagonal() * input;

  SparseMatrix freeBlock, coupling;
  splitSystem(smoothingMatrix, freeIndex, freeCount, fixedCount, fixedIndex, freeBlock, coupling);
  Positions freeRight(freeCount, 3);
  for (int v = 0; v < n; ++v)
    if (freeIndex[v] >= 0) freeRight.row(freeIndex[v]) = smoothingRight.row(v);
  freeRight -= coupling * fixedTargets;
  Eigen::SimplicialLDLT<SparseMatrix> smoothingSolver(freeBlock);
  if (smoothingSolver.info() != Eigen::Success)
    return cannotBuild("the smoothing system could not be factored (degenerate triangles?); re-run intake");
  Positions x = assemble(solveThree(smoothingSolver, freeRight));
  if (!x.allFinite()) return cannotBuild("the smoothing solve failed (degenerate triangles?); re-run intake");

  auto distances = [&](const Positions& positions) {
    return Eigen::VectorXd((positions - input).rowwise().norm());
  };
  const Eigen::VectorXd smoothedDistance = distances(x);

  // ---- 2. Volume-to-area flow ----
  // Implicit mean-curvature flow with a pressure term p that keeps the volume: (M + τC) x₊ = M x + τ p M n.
  // At constant volume the area falls, so V/A rises; its fixed point is a surface of constant mean curvature
  // through the ring (a spherical cap). The stiffness matrix is frozen at the smoothed surface (conformalized
  // MCF: no singularities, and one factorization for every step). Features are held by soft anchors.
  result.flowSteps = 0;
  result.flowStop = "off";
  Mesh current = withPositions(surface, x);
  SurfaceMeasures measures = measureOpenSurface(current, opening, ring.centre);
  result.smoothed = measures;
  if (params.volumeToArea > 0 && params.maxFlowSteps > 0) {
    SparseMatrix flowStiffness;
    Eigen::VectorXd flowMass;
    cotangentMatrices(current, flowStiffness, flowMass);
    const double step = 1e-3 * params.volumeToArea;
    // Feature vertices and their one-ring (every vertex of a triangle at a crease) are anchored so strongly
    // (10⁶ × their area: weaker anchors, 10³, still let fandisk's creases drift by ~3° over eight steps, the
    // cotangent weights of thin triangles being large) that the creases keep their dihedral angles; the flow
    // rounds everything else.
    Eigen::VectorXd flowAnchorWeight(n);
    for (int v = 0; v < n; ++v) flowAnchorWeight[v] = keepDetail[v] ? 1e6 * flowMass[v] : 0;
    SparseMatrix flowMatrix = step * flowStiffness;
    Eigen::VectorXd diagonal = flowMass + flowAnchorWeight;
    for (int v = 0; v < n; ++v) flowMatrix.coeffRef(v, v) += diagonal[v];
    SparseMatrix flowFree, flowCoupling;
    splitSystem(flowMatrix, freeIndex, freeCount, fixedCount, fixedIndex, flowFree, flowCoupling);
    Eigen::SimplicialLDLT<SparseMatrix> flowSolver(flowFree);
    if (flowSolver.info() != Eigen::Success)
      return cannotBuild("the flow system could not be factored (degenerate triangles?); re-run intake");
    Positions coupled = flowCoupling * fixedTargets;
    // ALGORITHMS.md stops the whole flow at the first vertex that would pass the bound; a horn or an ear
    // (high curvature, fast under MCF) then blocks the rest of the surface at once. Instead each vertex is
    // held at its bound (projected back onto the ball around where it started) and the rest keeps flowing.
    Eigen::VectorXd allowed(n);
    for (int v = 0; v < n; ++v) allowed[v] = std::max(params.maxDistance, smoothedDistance[v]);
    result.flowStop = "steps";
    bool clamped = false;
    for (int k = 0; k < params.maxFlowSteps; ++k) {
      Positions normals = vertexNormals(surface, x);
      Positions curvature = flowStiffness * x;  // 2H·n times the vertex area
      // The pressure that keeps the volume of the moving part: the mean of 2H over the vertices that flow
      // (creases would otherwise dominate it and inflate the flat faces).
      double pressure = 0, flowingArea = 0;
      for (int v = 0; v < n; ++v)
        if (freeIndex[v] >= 0 && !keepDetail[v]) {
          pressure += curvature.row(v).dot(normals.row(v));
          flowingArea += flowMass[v];
        }
      if (flowingArea <= 0) break;
      pressure /= flowingArea;
      Positions right = flowMass.asDiagonal() * (x + step * pressure * normals);
      right += flowAnchorWeight.asDiagonal() * x;
      Positions freeRightFlow(freeCount, 3);
      for (int v = 0; v < n; ++v)
        if (freeIndex[v] >= 0) freeRightFlow.row(freeIndex[v]) = right.row(v);
      freeRightFlow -= coupled;
      Positions next = assemble(solveThree(flowSolver, freeRightFlow));
      if (!next.allFinite()) break;
      bool clampedNow = false;
      for (int v = 0; v < n; ++v) {
        Eigen::RowVector3d offset = next.row(v) - input.row(v);
        double length = offset.norm();
        if (length > allowed[v]) {
          next.row(v) = input.row(v) + offset * (allowed[v] / length);
          clampedNow = true;
        }
      }
      SurfaceMeasures nextMeasures = measureOpenSurface(withPositions(surface, next), opening, ring.centre);
      if (!(nextMeasures.volumeToArea > measures.volumeToArea * (1 + 1e-5))) {
        result.flowStop = clamped || clampedNow ? "distance bound" : "no gain";
        break;
      }
      clamped = clamped || clampedNow;
      x = next;
      measures = nextMeasures;
      ++result.flowSteps;
    }
    if (result.flowStop == "steps" && clamped) result.flowStop = "steps (some vertices at the distance bound)";
  }

  result.surface = withPositions(surface, x);
  result.after = measureOpenSurface(result.surface, opening, ring.centre);
  Eigen::VectorXd distance = distances(x);
  result.vertexDistance.assign(distance.data(), distance.data() + n);
  result.maxDistance = distance.maxCoeff();
  result.rmsDistance = std::sqrt(distance.squaredNorm() / n);
  result.distanceBound = params.maxDistance;
  int farthest = -1;
  for (int v = 0; v < n; ++v)
    if (freeIndex[v] >= 0 && distance[v] > result.maxDistanceAwayFromRing) {
      result.maxDistanceAwayFromRing = distance[v];
      farthest = v;
    }
  if (farthest >= 0 && result.maxDistanceAwayFromRing > params.maxDistance * (1 + 1e-9)) {
    // Heights in the frame: the surface spans z from the ring (≈ its lowest point) to its top.
    double bottom = x.col(2).minCoeff(), top = x.col(2).maxCoeff();
    double where = (x(farthest, 2) - bottom) / std::max(top - bottom, 1e-12);
    auto percent = [](double value) { return std::to_string(static_cast<int>(std::lround(100 * value))) + "%"; };
    std::string moved = "the surface moved by up to " + percent(result.maxDistanceAwayFromRing) +
                        " of the height (at " + percent(where) + " of the way up), more than the " +
                        percent(params.maxDistance) + " bound, which holds the rounding flow";
    if (where < 0.25)
      result.warnings.push_back(moved + "; near the opening the smoothing follows the round ring (a hard "
                                "constraint) where the opening was far from round: a cut where the model is "
                                "rounder, or a fixed ring radius nearer the opening's size, moves it less");
    else
      result.warnings.push_back(moved + "; there the smoothing took away a detail finer than its scale: lower "
                                "--smoothing to keep it");
  }
  return result;
}

}  // namespace sky
