// Exactly developable paper pieces for the optimized lantern surface (ALGORITHMS.md §4–5; issue 5).
// In: the open surface at its final size (metres, up +Z, the opening `opening` near z = 0), its feature edges
// (per edge of edgeTopology(surface), may be empty) and a tolerance. Out: a PieceSet whose pieces are
// triangulated strips with every vertex on the piece boundary (or intrinsically flat patches), each flattened
// exactly (2D edge lengths = 3D), without overlap, fitting the material sheet; neighbouring pieces meet
// conformingly (the same 3D points on both sides of a seam) and together close the surface up to its ring.
//
// Method, after Mitani & Suzuki 2004 "Making papercraft toys from meshes using strip-based approximate
// unfolding", with these choices of ours:
//  1. Regions bounded by feature lines (segment.h). Intrinsically flat regions are kept as they are.
//  2. A scalar field per region: height z (horizontal bands) or the angle around the ring's axis (vertical
//     gores; the axis pierces the top at a pole vertex, inserted when no vertex lies there, where every gore
//     border meets). The surface is cut exactly along the field's level sets (new vertices on mesh edges), so
//     strip borders are polylines on the surface shared by both neighbours: seams are conforming by
//     construction. Auto builds both and keeps the one with fewer pieces (then the smaller distance); gores
//     only when 95% of the surface faces away from the axis (elsewhere the angle field folds over itself).
//     A third field, `geodesic`, is the distance along the surface from the ring (heat method, geodesic.h):
//     its levels are evenly spaced on the paper also where the surface runs nearly level; asked for only
//     (on the testdata it gave more pieces than bands on koala and penguin).
//  3. Each connected part between two consecutive levels (an edge of the field's Reeb graph) becomes a strip
//     with no interior vertex: an annulus or a band crossing a region is lofted between its two border chains
//     by a dynamic program minimizing the total dihedral angle (a minimum-twist developable loft); a part
//     holding a maximum is a cone fan to its apex, cut along one ruling. A band part crossing its region has
//     sides (region borders, the ring): each side goes whole into one chain and no rung joins two vertices
//     of one side, so no triangle folds over a side onto the neighbouring region. A saddle of the field
//     inside a closed band (a pair of pants: one loop on one level, two on the other; or two on each) is slit
//     from loop to loop on one level along the shortest path through its inside, which leaves an annulus
//     lofted like a closed band with the slit kept cut (spot 190 → 182 pieces). A saddle in a part with
//     sides (its border touching the levels in three or more runs) is split along a tree of shortest paths
//     from its centre to each run, and each piece lofted. A band whose loft has a rung too long for the
//     sheet (a wide floor that runs nearly level) is narrowed like a band holding a large saddle part (star
//     sample 298 → 231 pieces, under 50 cm² 147 → 34). Parts of any other
//     topology (saddles, islands, a level touched in several runs) keep the input's own triangles and are
//     flattened like a papercraft unfolder (a spanning tree of them). A loft still above the tolerance after
//     refinement is lofted again in windows: the part is cut across along natural rungs (edges of its own
//     triangles from its low level to its high one, lying on the surface), into halves of equal area while a
//     window's loft misses 0.9ε (measured against the window's own triangles); only a window with no rung
//     left to cut keeps its own triangles. The misfit of a long band is mostly local (a curl by the ring, a
//     chin): its windows elsewhere stay lofts and join again as pieces (koala 350 → 267 pieces, pieces under
//     50 cm² 213 → 77).
//  4. Level spacing starts at the sagitta bound w = √(8Rε) (R of the sphere of equal area; gores: the widest
//     radius) and is refined band by band — each band whose measured distance exceeds 0.9ε is halved — until
//     all are within the tolerance, but never below `minStripWidth` (1 cm) on the paper — a band's gap over
//     the largest gradient of the field along the surface in it, so a band over a nearly level dome top is
//     still split where it is wide on the paper (classic sample: its top cap a loft, not a papercraft patch):
//     where a tight curl (a horn, an ear, the flare by the ring) would need slivers, its parts are lofted in
//     windows (3, above) instead. The distance is exact point-to-triangle, both directions: from the input's
//     vertices and centroids and from the surface cut along the levels (centroids, quarter points of edges:
//     where input triangles are larger than a band the distance peaks part way along their edges), and from
//     every eighth along the lofts' edges (a rung is farthest where it passes over an input edge). Only split
//     bands and their neighbours are measured again; the pieces are made once, from the measures kept.
//     Edges longer than a quarter of the sheet are first split at their midpoints.
//  5. Pieces are trees of triangles: each strip (split along rulings where it would overlap itself or not fit
//     the sheet), then neighbouring strips joined through single hinge edges (plus any other shared edges that
//     land in the same place, so flat strips glue along their whole border) while the union still flattens
//     without overlap (outline crossings deeper than 1 µm) and fits the sheet less margins and tabs. The
//     hinge is tried in the middle of the shared border and then at both its ends: two strips hinged at a
//     point turn apart by the difference of their border's geodesic curvature, so from the right end the
//     whole border opens where from the middle one half would close onto the other strip. A join is
//     decided on the two works' rims (their outlines, kept per work): the union is a simple disc exactly
//     when the edges that land on each other form one run along each rim, and it overlaps only where an edge
//     of one crosses one of the other, inside both boxes — the same decision as re-assembling the union,
//     in time proportional to the outlines. Pieces under `smallPieceArea` (10 cm²) left at the end are
//     dissolved into their neighbours triangle by triangle where every triangle finds one. Closed
//     bands and cone caps are cut along the ruling at the back of the lantern: the −Y side in the lantern frame
//     (the app shows +Y to the camera); the first gore border is at −Y too. Region borders (features) are
//     never joined, so they are always seams.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "core/pieces.h"
#include "core/result.h"

namespace sky {

enum class StripMode { Auto, Bands, Gores, Geodesic };

struct StripParams {
  StripMode mode = StripMode::Auto;
  double tolerance = 0.002;   // metres at the final size (Hausdorff bound aimed for)
  int pieceBudget = 0;        // 0: no budget; otherwise the tolerance is relaxed until the count fits
  double sheetWidth = 0.5, sheetHeight = 0.75, sheetMargin = 0.01, tabWidth = 0.008;  // metres
  double featureAngle = 35;   // degrees, used only when no feature edges are given
  double minRegionFraction = 0.002;  // feature-bounded regions smaller than this share of the area join a
                                     // neighbour (their border then is no seam)
  int maxRefinements = 8;     // rounds of band splitting while the measured error is above tolerance
  // From this round on, splitting goes on only while the round before split at most a quarter of the bands.
  // When most bands still miss the tolerance after being halved twice, what misses is relief finer than any
  // band: the parts that miss are lofted in windows instead, which costs about as many pieces as halving every
  // band again, in far fewer levels (so far less work); where few still miss (a crease, a box's edge), they
  // are halved on. Designs of the nine test meshes at 2, 3 and 4 mm: 3,390 pieces in all instead of 3,508
  // (from −21% to +20% per design), within the tolerance everywhere; koala at 2 mm 38 levels instead of 56.
  // (On the tests' raw koala lantern, 0.6 m tall, 498 pieces instead of 481.)
  int broadRefinements = 2;
  // Bands (height or ring distance) are not split below this width (metres of field: height or distance);
  // where a band part still misses the tolerance it keeps the surface's own triangles, unfolded like a
  // papercraft model, rather than becoming a sliver of paper thinner than its glue tabs.
  double minStripWidth = 0.01;
  // Pieces smaller than this (m² at the final size) are dissolved into their neighbours, triangle by
  // triangle, where every triangle finds a neighbour to hang on: scraps of a few square centimetres are
  // fiddly to cut out and glue.
  double smallPieceArea = 0.001;
  // Threads for the independent work (the parts' lofts, the measure's samples): 0 for every hardware thread
  // there is (1 in a wasm build without threads). The pieces are the same, bit for bit, whatever it is.
  int threads = 0;
};

struct StripsResult {
  PieceSet pieces;
  Mesh developable;                  // every piece's 3D triangles as one conforming mesh
  std::vector<int> pieceOfTriangle;  // per triangle of `developable`
  std::string modeUsed;              // "bands", "gores" or "geodesic"
  double tolerance = 0;              // the tolerance finally used (relaxed for a piece budget)
  double hausdorff = 0, rms = 0;     // metres, both directions, developable vs surface
  double maxStrain = 0;              // largest relative edge-length change in the flattening
  double featureEdgesOnSeams = 1;    // share of the feature edges' length that lies on seams or the ring
  int pieceCount = 0;
  int stripCount = 0;                // strips before merging
  int levels = 0;                    // level sets used (bands) or gores
  int fallbackParts = 0;             // parts that kept the input's triangles (saddles of the field)
  int keptWindows = 0;               // stretches of lofted parts that missed the tolerance however short
                                     // they were cut, kept as the input's triangles
  std::vector<std::string> notes;    // what a person should know (budget not met, fallbacks, ...)
  // Where the time went, wall milliseconds (for bench/pieces_profile; not written to any file): the
  // subdivision, segmentation and fields; the refinement rounds; the check, part by part, of which parts of the
  // bands still above the tolerance miss it (and, rarely, those bands measured whole), or the exact measure
  // of a result well within it; the final strips (windows included) and their measure; the pieces
  // unfolded, split to fit and merged. Summed over the fields tried (bands and gores run side by side, so
  // the sum can exceed the stage's wall time).
  struct Phases {
    double setup = 0, refinement = 0, check = 0, build = 0, assembly = 0;
  } phasesMs;
};

// Pieces for `surface` (see the top of this file). Fails with an actionable message when the surface has no
// triangles, the sheet is too small for a single triangle, or nothing can be built.
Result<StripsResult> developablePieces(const Mesh& surface, const std::vector<int>& opening,
                                       const std::vector<char>& featureEdge, const StripParams& params);

// The "approximation" section of report.json: pieces, tolerance_mm, hausdorff_mm, rms_mm, max_strain,
// feature_edges_on_seams, mode (plus strips, levels and notes).
nlohmann::json toJson(const StripsResult& result);

}  // namespace sky
