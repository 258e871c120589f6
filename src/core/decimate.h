// Decimation to a working resolution: fewer triangles, same shape, same topology.
// In: a manifold triangle mesh (closed, or with holes whose boundaries must stay exactly as they are) and a
// target triangle count. Out: the coarser mesh, still manifold with the same genus and the same boundary
// loops, and what the decimation did. Method: Garland & Heckbert 1997 (quadric error metrics, area-weighted
// plane quadrics, optimal placement with an endpoint/midpoint fallback), edge collapses from an addressable
// min-heap of edges (a collapse re-keys its neighbours in place),
// the link condition of Dey et al. 1999 (no collapse changes the topology), a normal-deviation guard (no
// face turns by more than a given angle, so no fold) and boundary vertices locked.
//
// Why not OpenMesh's Decimater (which prepare used first): on koala (100k → 20k triangles) the heap
// Decimater with quadric + normal-flip modules took 1.8 s of CPU, 80% of it in TriConnectivity::
// is_collapse_ok — 1.6 M legality checks (every outgoing half-edge of every re-heaped vertex), and in
// Debian's shared libOpenMeshCore 9.0 each circulator step there builds and frees a std::string (36 M
// allocations, measured with callgrind). The multiple-choice McDecimaterT is faster but draws from the
// global rand(), hidden state the core must not have. This one is deterministic (ties broken by vertex
// index), allocation-light and takes some tens of milliseconds for koala.
#pragma once
#include "core/mesh.h"
#include "core/result.h"

namespace sky {

struct DecimateParams {
  int targetTriangles = 20000;
  // A collapse may turn no surviving face by more than this; 60° lets creases move a little (quadrics need
  // that) and still forbids folds.
  double maxNormalDeviationDegrees = 60;
};

struct DecimateResult {
  Mesh mesh;                // unused vertices dropped, triangles renumbered
  int collapses = 0;
  int rejectedTopology = 0;  // collapses refused by the link condition
  int rejectedNormals = 0;   // collapses refused by the normal guard (folds, degenerate faces)
  int passes = 0;            // heap rebuilds (a refused edge is looked at again only in a later pass)
  double largestError = 0;   // the largest quadric error (squared distance, mesh units²) of a collapse made
};

// In: a manifold mesh and the parameters. Out: the decimated mesh (as close to the target as the guards
// allow; never below it), or an error for a non-manifold input. Boundary vertices never move or go.
Result<DecimateResult> decimateMesh(const Mesh& mesh, const DecimateParams& params);

}  // namespace sky
