// Geodesic distance on a triangle mesh from a set of source vertices (the field of the "geodesic" strips).
// In: a manifold triangle mesh (open or closed) and source vertices. Out: per vertex the distance along the
// surface to the nearest source (0 at the sources). Method: the heat method of Crane, Weischedel & Wardetzky
// 2013 ("Geodesics in heat"): a short heat flow from the sources (backward Euler, t = h² for the mean edge
// length h), its normalized negative gradient per face, then the Poisson equation Δφ = ∇·X with φ = 0 at the
// sources; two sparse Cholesky solves with the cotangent Laplacian and lumped masses.
#pragma once
#include <vector>

#include "core/mesh.h"
#include "core/result.h"

namespace sky {

struct GeodesicParams {
  double timeFactor = 1;  // t = timeFactor · h²: larger smooths the distance more (Crane et al. use 1)
};

// Distance per vertex from `sources` (vertex indices). Vertices not connected to any source get the largest
// distance found (so a field over them stays finite). Fails when there are no sources or a solve fails.
Result<std::vector<double>> geodesicDistance(const Mesh& mesh, const std::vector<int>& sources,
                                             const GeodesicParams& params = {});

}  // namespace sky
