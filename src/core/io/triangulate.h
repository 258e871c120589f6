// Internal to the readers: splitting one planar-ish polygon of a mesh file into triangles.
// In: the mesh positions and the polygon's vertex indices in file order. Out: triangles appended to `out`,
// wound like the polygon. Method: ear clipping in the polygon's Newell plane (so concave faces come out
// right); a fan for polygons the ear clipper cannot finish (self-intersecting) or that are too large for
// its quadratic cost.
#pragma once
#include <vector>

#include "core/mesh.h"

namespace sky::io {

// Returns false (and appends a fan) when the polygon was not a simple polygon in its own plane.
bool triangulatePolygon(const std::vector<Vec3>& positions, const int* polygon, int count,
                        std::vector<Triangle>& out);

}  // namespace sky::io
