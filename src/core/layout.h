// The printable pattern: pieces with tabs, labels and fold lines, packed on sheets and cut into pages.
// In: a PieceSet (metres at the final size) and LayoutParams. Out: a Pattern — sheets of placed pieces
// (origin top-left, y down, like SVG) and the pages to print, direct (page = sheet) or tiled (each sheet cut
// into a grid of overlapping pages with alignment marks). Method: tabs (tabs.h), then bottom-left packing on
// an occupancy raster (pack.h), then labels and folds placed on each piece (layoutSheets), then the pages
// (paginatePattern); papercraft practice (Pepakura, rodrigorc/papercraft) for what a pattern shows. Glue
// strips (for seams where no tab fits) are packed like pieces and drawn with them.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "core/pieces.h"
#include "core/result.h"
#include "core/tabs.h"

namespace sky {

struct LayoutParams {
  double sheetWidth = 0.5, sheetHeight = 0.75, sheetMargin = 0.01;  // the material, metres
  std::string printMode = "auto";  // direct|tiled|auto: direct when the sheet fits the page
  double pageWidth = 0.210, pageHeight = 0.297, pageMargin = 0.008;  // the printer's paper, metres
  double tabWidth = 0.008;
  double foldThresholdDegrees = 10;  // interior edges bent less than this get no fold line
  double tileOverlap = 0.01;         // metres shared by neighbouring tiles (glued over each other)
  std::string modelName;
  double footerHeight = 0.012;       // metres kept free at the bottom of every page for its legend
  double pieceSpacing = 0.003;       // metres between packed pieces (room for the scissors)
  double cellSize = 0.002;           // packing raster resolution, metres (the spacing is kept exactly at any size)
  double cutTolerance = 0.00002;     // metres a drawn cut line may leave out of its outline (0.02 mm, under a printer dot)
};

enum class FoldKind { Mountain, Valley, Tab };

struct FoldLine {
  Vec2 from = Vec2::Zero(), to = Vec2::Zero();  // sheet coordinates
  FoldKind kind = FoldKind::Valley;
  double angleDegrees = 0;  // dihedral bend; 180 for a tab (folded flat under its neighbour)
};

enum class LabelKind { Piece, Seam, Up, Page, GlueStrip };

// Text centred on `position`, its baseline along `direction` (a unit vector in the same y-down frame).
struct Label {
  std::string text;
  Vec2 position = Vec2::Zero();
  Vec2 direction = Vec2(1, 0);
  double height = 0.004;  // metres, the font size (em); exporters use Helvetica-like metrics
  LabelKind kind = LabelKind::Piece;
  int seam = -1;          // for seam labels
};

struct PlacedTab {
  int seam = -1;  // -1: a ring tab
  int outlineEdge = -1;  // index into PatternPiece::outline of the first edge it hangs on
  std::vector<int> edges;  // every outline edge it hangs on (see Tab)
  Polygon2 polygon;  // sheet coordinates
  Polygon2 fold;     // the fold polyline along the outline, sheet coordinates
  Vec2 foldFrom = Vec2::Zero(), foldTo = Vec2::Zero();
  bool wedgeFill = false;  // a slit's wedge kept as a flap (see TabParams::wedgeKerf)
};

// A piece on its sheet. sheetPoint = R(rotation) · (x, -y) + translation for a point (x, y) of the piece's
// own frame: the mirror makes the printed side the lantern's outside (the piece's frame is y up).
struct PatternPiece {
  int piece = -1;  // index into the PieceSet
  std::string id;
  int sheet = -1;
  double rotation = 0;
  Vec2 translation = Vec2::Zero();
  std::vector<Vec3> positions3d;
  std::vector<Vec2> positions2d;  // sheet coordinates
  std::vector<Triangle> triangles;
  std::vector<int> outline;
  std::vector<int> outlineSeam;
  std::vector<PlacedTab> tabs;
  std::vector<Polygon2> cut;    // closed lines the scissors follow: the outline of the piece with its tabs
  std::vector<FoldLine> folds;  // interior folds and the tabs' fold lines (one per segment of a tab's fold)
  std::vector<Label> labels;    // the piece id, one seam number per seam chain, "UP"
  std::vector<Polygon2> marks;  // open polylines: the up arrow
  Polygon2 outlinePolygon() const;  // sheet coordinates
  Vec2 toSheet(const Vec2& pieceFramePoint) const;
};

// A loose glue strip on its sheet (see GlueStrip in tabs.h): glued under both sides of a seam that has no
// tab there. It is printed seen from inside the lantern (its blank side goes against the pieces' blank
// insides), so sheetPoint = R(rotation) · (x, y) + translation, without the pieces' mirror.
struct PatternGlueStrip {
  int seam = -1;
  int piece = -1;          // index into the PieceSet: the piece whose edges it follows
  std::string pieceId;
  std::vector<int> edges;  // that piece's outline edges it lies under
  int sheet = -1;
  double rotation = 0;
  Vec2 translation = Vec2::Zero();
  Polygon2 polygon;        // sheet coordinates: the line to cut
  Polygon2 centre;         // sheet coordinates: the seam, where the two pieces' edges meet
  double length = 0;       // metres along the centre
  std::vector<Label> labels;  // the seam number and "glue strip"
  Vec2 toSheet(const Vec2& pieceFramePoint) const;
};

enum class MarkShape { Cross, Triangle };

struct AlignmentMark {
  Vec2 position = Vec2::Zero();  // sheet coordinates, inside the overlap of two neighbouring tiles
  MarkShape shape = MarkShape::Cross;
  double size = 0.008;
};

// One printed page. Direct: the page is the sheet. Tiled: the page shows the sheet's rectangle
// [sheetOrigin, sheetOrigin + contentSize] at contentOrigin on the page: pagePoint = toPage(sheetPoint).
struct Page {
  int number = 1;  // 1-based, among the pattern pages
  int sheet = 0;
  int row = 0, column = 0;
  std::string tileName;  // "B2": row letter, column number ("" when direct)
  double width = 0, height = 0;  // metres, the page (landscape when that takes fewer pages)
  Vec2 sheetOrigin = Vec2::Zero();
  Vec2 contentOrigin = Vec2::Zero();
  Vec2 contentSize = Vec2::Zero();
  std::vector<AlignmentMark> marks;  // sheet coordinates (the same marks appear on both tiles that share them)
  std::vector<Label> labels;         // page coordinates: number, model, sheet, tile, "print at 100%"
  Vec2 scaleBarStart = Vec2::Zero(); // page coordinates; the bar is 50 mm long
  double scaleBarLength = 0.05;
  Vec2 toPage(const Vec2& sheetPoint) const { return sheetPoint - sheetOrigin + contentOrigin; }
};

struct Pattern {
  std::string modelName;
  double sheetWidth = 0, sheetHeight = 0, sheetMargin = 0;
  int sheetCount = 0;
  std::string printMode;  // "direct" or "tiled"
  double pageWidth = 0, pageHeight = 0, pageMargin = 0;  // as printed (tiled pages may be landscape)
  int tileRows = 1, tileColumns = 1;  // pages per sheet in tiled mode
  std::vector<PatternPiece> pieces;
  std::vector<PatternGlueStrip> glueStrips;  // packed on the sheets among the pieces
  std::vector<Page> pages;
  std::vector<std::string> buildOrder;  // piece ids, top first, each glued to one already built
  // Measures.
  int seamTabCount = 0, ringTabCount = 0, foldCount = 0;
  int droppedTabEdges = 0;  // seam edges where no tab fits on the chosen side
  int glueStripEdges = 0;   // of those, the edges under a glue strip
  int seamCount = 0, seamsWithTabs = 0, seamsWithGlueStripsOnly = 0, ungluedSeams = 0;  // seams cut in the paper
  int seamsLeftWhole = 0;      // slits whose sides nearly touch all along: not cut, so not in seamCount
  double wholeSlitLength = 0;  // metres of slit left uncut next to their closed ends (see WholeStretch)
  double paperArea = 0;     // m², pieces and tabs
  std::vector<double> sheetFill;
};

// Inputs: the pieces and the layout parameters. Output: the pattern, or an error (a piece larger than the
// sheet, an unknown print mode, a sheet smaller than its margins). Method: layoutSheets, then paginatePattern.
Result<Pattern> layoutPattern(const PieceSet& pieces, const LayoutParams& params = {});

// The two halves of layoutPattern, so a new page re-prints without re-packing.
// layoutSheets: tabs, packing, labels and folds; the pattern's sheets, `pages` empty. It depends on the page
// only through the print mode (a direct sheet keeps room for the page's legend), see printModeOf.
Result<Pattern> layoutSheets(const PieceSet& pieces, const LayoutParams& params = {});
// The same from tabs made beforehand (glueTabs(pieces, tabParamsOf(params))): tabs depend only on the pieces
// and the tab width, so a caller that keeps them re-packs a new sheet size without making them again (they are
// about 40% of layoutSheets). Error: tabs made for a different number of pieces.
Result<Pattern> layoutSheets(const PieceSet& pieces, const TabsResult& tabs, const LayoutParams& params);
// The tab sizes layoutSheets uses: the seam tab width, and ring tabs 1.8 times as wide (at least 12 mm).
TabParams tabParamsOf(const LayoutParams& params);
// The rectangle (min, max corners, sheet coordinates, metres) that pieces with their tabs are packed into:
// inside the margins and, printed direct, above the page's legend. Error: an unknown print mode.
Result<std::pair<Vec2, Vec2>> usableSheetArea(const LayoutParams& params);
// The room (width, height) a piece's own outline may take so that, with its widest tabs all round, it packs
// into usableSheetArea: that less two ring tabs and one packing cell each way (a piece's raster can be a cell
// larger than the piece). The pieces stage sizes pieces to it, so every piece it makes fits.
Result<Vec2> pieceRoomOnSheet(const LayoutParams& params);
// paginatePattern: the pages for sheets laid out with the same print mode (an error otherwise).
Result<Pattern> paginatePattern(Pattern sheets, const LayoutParams& params = {});
// "direct" or "tiled": auto is direct when the sheet fits the page (either way round).
Result<std::string> printModeOf(const LayoutParams& params);

// Fold lines of one piece, in its own frame: interior edges whose dihedral angle exceeds the threshold,
// mountain where the surface bends outward seen from the lantern's outside, valley where it bends inward.
std::vector<FoldLine> pieceFolds(const Piece& piece, double thresholdDegrees);

}  // namespace sky
