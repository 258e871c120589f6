// Test meshes shared by the shape-stage tests: a tiny OBJ reader (independent of the intake stage) and an
// icosphere with a known radius.
#pragma once
#include <string>

#include "core/mesh.h"

namespace skytest {

// The testdata OBJ at `relative` (v and f lines; polygons fanned; vertices welded by exact position), or an
// empty mesh when it cannot be read.
sky::Mesh loadObj(const std::string& relative);
// An icosphere of the given radius centred at (0, 0, radius): subdivided `levels` times, outward.
sky::Mesh icosphere(double radius, int levels);

}  // namespace skytest
