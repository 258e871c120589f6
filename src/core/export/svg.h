// SVG export: one document per sheet, at full size in millimetres.
// In: a Pattern. Out: one SVG string per sheet (`width="500mm" height="750mm"`, viewBox in mm) with the
// groups cutting machines and people need apart: `cut` (outline of each piece with its tabs), `fold-mountain`
// (dash-dot), `fold-valley` (dashed), `tab` (the glue areas, shaded) and `label` (ids, seam numbers, up
// arrows, as SVG text). Layers after the papercraft convention (rodrigorc/papercraft).
#pragma once
#include <string>
#include <vector>

#include "core/layout.h"

namespace sky {

// Inputs: the pattern. Output: sheet-1.svg, sheet-2.svg, ... contents, in sheet order.
std::vector<std::string> writeSheetSvgs(const Pattern& pattern);
// One of them: sheet `sheet` (0-based).
std::string writeSheetSvg(const Pattern& pattern, int sheet);

}  // namespace sky
