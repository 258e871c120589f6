// Glue tabs for a flattened paper model.
// In: a PieceSet (each piece in its own 2D frame, outline counter-clockwise, a seam id per outline edge or -1
// on the ring). Out: per piece, continuous tabs on one side of every seam and a row of notched ring tabs along
// the opening (they fold around the bamboo ring). Method (papercraft practice, as in Pepakura): a seam chain
// is cut into runs where the outline turns by more than `splitAngleDegrees`; each run gets one tab whose inner
// side is the outline itself and whose outer side is the outline offset by the tab width (mitred joins),
// with slanted ends (45° at the chain's ends, mitred where the outline bends inward). The ring chain is cut
// into stretches of about `ringTabLength` the same way. Each tab is checked against its own piece (bounding
// boxes and segment tests first, Clipper only where they cannot decide) and the piece's other tabs; a tab that
// collides gets steeper ends, then narrower, then is clipped: cut back to `tabClearance` short of its piece
// and the other tabs, less every part narrower than the minimum width (in a wedge, a tapered tab that follows
// the far side of the gap), then dropped. The side of a seam that keeps more tab area carries it; ties go to
// the piece with fewer tabs, so tabs alternate.
// A slit (a seam whose two sides lie on one piece) is not cut next to its closed end while its sides stay
// within `wholeSlitOpening` of each other on the paper: that stretch needs no glue (WholeStretch).
// Where no tab fits (a slit's narrow wedge, a seam too short or too cramped for any tab), the stretch gets a
// glue strip instead: a loose strip of paper twice the tab width that follows the seam's shape and is glued
// under both sides, so every seam is glued somewhere.
#pragma once
#include <vector>

#include "core/pieces.h"
#include "core/result.h"

namespace sky {

using Polygon2 = std::vector<Vec2>;

// Whether `point` lies inside the closed `polygon` (even-odd rule, by crossings of a horizontal ray).
bool insidePolygon(const Polygon2& polygon, const Vec2& point);

struct TabParams {
  double tabWidth = 0.008;        // metres, seam tabs
  double ringTabWidth = 0.015;    // metres, enough to wrap a 3–5 mm bamboo ring and glue back on the paper
  double ringTabLength = 0.03;    // metres: ring tabs are short so they follow the ring's curve
  double ringTabGap = 0.003;      // metres between neighbouring ring tabs
  double minimumTabWidth = 0.003; // narrower tabs are not worth gluing: the edge gets none
  // A tab cut back by its own piece (in a wedge, tapered to follow the far side) keeps this far from it, so
  // the cut between tab and piece stays a line of its own.
  double tabClearance = 0.001;
  double splitAngleDegrees = 30;  // a tab ends where the outline turns more sharply than this
  double maximumTabTurnDegrees = 30;  // a tab whose seam curls more than this in all is cut into shorter tabs
  // A run of a seam shorter than this that gets no tab of its own is taken into the tab beside it, where that
  // lengthened tab fits (rather than a loose glue strip of a few millimetres).
  double absorbRunLength = 0.016;
  // A stretch of seam no tab covers gets a glue strip, unless it is shorter than this and its seam has tabs
  // elsewhere (the corners the slanted tab ends leave bare; the tabs beside them hold it).
  double minimumBareLength = 0.004;
  // The same for a stretch next to the paper left whole (a slit's closed end or its uncut part, see
  // WholeStretch): held at that end by the paper itself, like the short ends papercraft tools leave.
  double closedEndBareLength = 0.010;
  double minimumGlueStripLength = 0.008;  // metres: a strip under a shorter seam is made this long (a glue patch)
  // Where a slit's two sides leave its closed end closer than this on the paper, the slit is not cut there
  // (see WholeStretch). 0 cuts every slit to its end.
  double wholeSlitOpening = 0.001;
  // A slit that opens wider than wholeSlitOpening but too narrow for a tab beside it (a dart's wedge of 1 to
  // about 9 mm: a tab needs its minimum width plus the clearance, and even then leaves a strip of waste as
  // thin as the clearance to cut out) keeps the wedge's paper as a flap on one side and is cut along the
  // other side only: the flap fills the gap up to this kerf short of the other side, so the two are one cut
  // line on the paper yet never touch (Clipper measures no overlap), and when the dart is closed it slides
  // under that side as a tapered glue flap (Tab::wedgeFill). Its narrow end needs no cut of its own, so it
  // is kept however narrow; no wedge needs a loose strip. 0 makes no flaps (such wedges get glue strips).
  double wedgeKerf = 0.0002;
};

// One tab, in its piece's own 2D frame. It hangs on a run of consecutive outline edges (a ring tab may begin
// and end inside an edge); `fold` is that stretch of the outline, from `foldFrom` to `foldTo`. `polygon` is
// counter-clockwise; unless the tab had to be clipped, it begins with the fold walked backwards (foldTo first).
struct Tab {
  int seam = -1;            // seam id, or -1 for a ring tab
  int outlineEdge = -1;     // index into Piece::outline of the first edge it hangs on
  std::vector<int> edges;   // every outline edge it hangs on, in outline order (outlineEdge first)
  Polygon2 polygon;
  Polygon2 fold;            // the fold polyline on the outline
  Vec2 foldFrom = Vec2::Zero(), foldTo = Vec2::Zero();
  bool clipped = false;     // cut back where it would have overlapped its piece or another tab
  bool wedgeFill = false;   // fills a slit's wedge up to its other side (see TabParams::wedgeKerf)
};

// A loose strip of paper glued under both sides of a stretch of seam that has no tab, in the frame of the
// piece whose outline it follows. `centre` is that stretch of the outline (the seam: both sides' edges butt
// against it); `polygon` (counter-clockwise) reaches the tab width to either side of it, with square ends.
struct GlueStrip {
  int seam = -1;
  int piece = -1;           // index into PieceSet::pieces: the piece whose edges `centre` runs along
  std::vector<int> edges;   // the outline edges of that piece it lies under, in outline order
  Polygon2 centre;
  Polygon2 polygon;
  double length = 0;        // metres along `centre`
};

// A stretch of a slit (a seam joining a piece to itself) next to its closed end, where the two sides lie
// within wholeSlitOpening of each other on the paper: it is left uncut, so it needs no glue (the paper is
// whole there) and the cut outline bridges it. `sliver` is the thin region between the two sides (one side
// from the closed end outward, then the other back), in the piece's frame.
struct WholeStretch {
  int seam = -1;
  int piece = -1;
  std::vector<int> edges;  // the outline edges of both sides left uncut
  Polygon2 sliver;
  double length = 0;       // metres along one side
};

struct TabsResult {
  std::vector<std::vector<Tab>> tabsOfPiece;  // indexed like PieceSet::pieces
  std::vector<GlueStrip> glueStrips;
  std::vector<WholeStretch> wholeStretches;
  std::vector<int> seamIds;                   // every seam id cut somewhere on the outlines, ascending
  std::vector<int> tabPieceOfSeam;            // per entry of seamIds: the piece carrying its tabs (-1: none fit)
  std::vector<int> glueStripsOfSeam;          // per entry of seamIds: how many glue strips it has
  int seamTabCount = 0;
  int ringTabCount = 0;
  int narrowedTabCount = 0;     // tabs made narrower than asked so they fit
  int clippedTabCount = 0;      // tabs cut back by what they would have overlapped
  int droppedEdgeCount = 0;     // seam edges on the chosen side that no tab covers
  int glueStripEdgeCount = 0;   // of those, the edges a glue strip covers
  int glueStripSeamCount = 0;   // seams glued by strips alone (no tab fitted anywhere on them)
  int ungluedSeamCount = 0;     // seams with neither a tab nor a glue strip (expected 0)
  int wholeSeamCount = 0;       // slits left uncut all along (not in seamIds: nothing to cut or glue)
  double wholeLength = 0;       // metres of slit left uncut
  int coveredSeamEdgeCount = 0; // seam edges on the chosen side that a tab covers
  // m², the largest overlap of an accepted tab with its piece or another tab, as Clipper measured it where the
  // segment tests could not prove them disjoint (≈ 0)
  double largestOverlapArea = 0;
};

// Tabs for every seam (on one side) and along the ring. Errors: a piece without an outline or with an
// outlineSeam of the wrong length.
Result<TabsResult> glueTabs(const PieceSet& pieces, const TabParams& params = {});

// Geometry helpers shared by layout, packing and the tests.
double signedArea(const Polygon2& polygon);  // counter-clockwise (y up) is positive
// Area of (∪ first) ∩ (∪ second), computed by Clipper in integer coordinates (1e7 per metre).
double intersectionArea(const std::vector<Polygon2>& first, const std::vector<Polygon2>& second);
// Area of ∪ polygons minus the part inside the axis-aligned rectangle [low, high].
double areaOutsideRectangle(const std::vector<Polygon2>& polygons, const Vec2& low, const Vec2& high);
// The boundary of ∪ polygons (any orientation in, counter-clockwise outer boundaries and clockwise holes
// out, y up): a piece with its tabs becomes the one line a cutter follows.
std::vector<Polygon2> polygonUnion(const std::vector<Polygon2>& polygons);
// The piece's outline as a polygon in its own frame.
Polygon2 outlinePolygon(const Piece& piece);

// A run of consecutive outline edges on one seam (or on the ring, seam -1). A seam that joins a piece to
// itself shows up as two chains; where such a pair meets at a vertex (the apex of a cone cut along one
// ruling) the run folds back on itself in 3D, and it is split there.
struct OutlineChain {
  int seam = -1;
  std::vector<int> edges;  // outline edge indices, in outline order
};
std::vector<OutlineChain> outlineChains(const Piece& piece);

}  // namespace sky
