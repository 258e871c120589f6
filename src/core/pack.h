// Packing pieces (with their tabs) onto sheets.
// In: items, each a set of polygons (a piece's outline and its tabs) in one frame; the usable rectangle of a
// sheet. Out: per item a sheet and a rigid placement (rotation, then translation). Method: bottom-left fill
// on a raster occupancy grid (default 1 mm cells; each item covers every cell it touches, grown by half the
// spacing, so placed items keep the spacing between them), larger items first, rotations 0/90/180/270° of the item's
// own frame and of its principal axes; an item goes on the first sheet where it fits, so sheets are few.
// Candidate positions skip ahead past the blocking cell of each row (a per-row "last occupied" table).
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
};

struct PackItem {
  std::string name;                 // for error messages ("piece A3 ...")
  std::vector<Polygon2> polygons;   // counter-clockwise in the frame they are given in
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
