// pattern.json: the pattern as data for scripts (the "Outputs in DIR" contract of DESIGN.md).
// In: a Pattern. Out: {"units":"mm","sheet":{width,height,margin},"sheets":N,"print":{"mode","page":{width,
// height,margin},"pages":M},"pieces":[{"id","sheet","vertices3d","vertices2d","triangles","outline",
// "tabs":[{"edge","edges","seam","polygon","fold"}]}]} ("edge" is the first outline edge a tab hangs on, "edges"
// all of them, "seam" its seam number (-1 on the ring), "fold" the polyline it folds along). A glue strip (a
// loose strip for a seam stretch no tab fits on) is a tab of the piece whose edges it follows with
// "glue_strip":true, its own "sheet" and "centre" (the seam line on the strip) in place of "fold". Lengths in mm at the final size; vertices2d on the piece's sheet (origin
// top-left, y down); "sheet" counts from 1 like sheet-1.svg; "pages" counts the pattern pages (the PDF has
// one assembly guide page before them).
#pragma once
#include <nlohmann/json.hpp>

#include "core/layout.h"

namespace sky {

// Inputs: the pattern. Output: the JSON document.
nlohmann::json patternJson(const Pattern& pattern);

}  // namespace sky
