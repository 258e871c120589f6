// Packing pieces (with their tabs) onto sheets.
// In: items, each a set of polygons (a piece's outline and its tabs) in one frame; the usable rectangle of a
// sheet. Out: per item a sheet and a rigid placement (rotation, then translation). Method: first-fit
// decreasing with bottom-left placement on raster occupancy grids (each item covers every cell its real
// outline touches, grown by half the spacing, so placed items keep the spacing and nest into each other's
// hollows), rotations 0/90/180/270° of the item's own frame and of its principal axes plus every
// `rotationStepDegrees` for long items; an item goes on the first sheet where it fits, so sheets are few.
// Sheets are rows of 64-bit words with a dilation pyramid per row (level k marks cells within 2^k of an
// occupied one): one candidate row is tested against all columns at once, two shifted words per item span,
// and rows that cannot hold the item's widest spans are skipped from a per-row longest-free-run table.
// Items go largest first (three orders are packed: by bounding box, by its longer side, by the mean of box and
// area; the fewest sheets win, an order stopping as soon as it cannot win); each goes on the first sheet that
// takes it in a quarter turn, in the
// one that puts it highest up (then leftmost); only when no open sheet does are the in-between angles tried
// (rasterized then, once), and only then is a sheet added. Rasters are drawn into bitmaps; a quarter turn of
// an angle already drawn is its cells transposed.
#pragma once
#include <string>
#include <vector>

#include "core/result.h"
#include "core/tabs.h"

namespace sky {

struct PackParams {
  Vec2 usableMin = Vec2(0.01, 0.01);  // metres, the usable rectangle on every sheet (inside the margins)
  Vec2 usableMax = Vec2(0.49, 0.74);
  double cellSize = 0.001;            // metres, the occupancy grid's resolution
  double spacing = 0.002;             // metres kept free between items
  int maximumSheets = 500;
  double rotationStepDegrees = 7.5;   // extra rotations for elongated items (0: quarter turns and principal axes only)
};

struct PackItem {
  std::string name;                 // for error messages ("piece A3 ...")
  std::vector<Polygon2> polygons;   // counter-clockwise in the frame they are given in
  // Only the quarter turns of the principal axes: for simple strips, whose own frame means nothing.
  bool principalAxesOnly = false;
};

// sheetPoint = R(rotation) · itemPoint + translation.
struct PackPlacement {
  int sheet = -1;
  double rotation = 0;  // radians
  Vec2 translation = Vec2::Zero();
  Vec2 apply(const Vec2& point) const;
};

struct PackResult {
  std::vector<PackPlacement> placements;  // indexed like the items
  int sheetCount = 0;
  std::vector<double> sheetFill;          // per sheet: the items' area / the usable area
};

// Errors: an item that does not fit an empty sheet in any rotation (says its size and the sheet's), an empty
// usable rectangle, more sheets than maximumSheets.
Result<PackResult> packOnSheets(const std::vector<PackItem>& items, const PackParams& params = {});

}  // namespace sky
