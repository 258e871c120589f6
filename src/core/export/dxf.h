// DXF export for cutting plotters and CAD.
// In: a Pattern. Out: one ASCII DXF (AutoCAD R12, the dialect every reader takes) with the layers CUT (the
// outline of each piece with its tabs), FOLD (interior and tab fold lines; mountain folds in linetype
// DASHDOT, valley folds DASHED) and LABEL (text, up arrows, sheet borders). Millimetres, y up; the sheets
// lie side by side along x, 20 mm apart.
#pragma once
#include <string>

#include "core/layout.h"

namespace sky {

// Inputs: the pattern. Output: the DXF text.
std::string writeDxf(const Pattern& pattern);

}  // namespace sky
