// Test meshes shared by the shape-stage tests: a tiny OBJ reader (independent of the intake stage) and an
// icosphere with a known radius.
#pragma once
#include <array>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/mesh.h"

namespace skytest {

// An OBJ text as written (`v x y z` and `f a b c ...`; slashes, negative indices, polygons fanned), vertices
// not welded: the pipeline's own output files and the testdata meshes, read independently of the core.
sky::Mesh parseObj(const std::string& text);
// The testdata OBJ at `relative` (v and f lines; polygons fanned; vertices welded by exact position), or an
// empty mesh when it cannot be read.
sky::Mesh loadObj(const std::string& relative);
// An icosphere of the given radius centred at (0, 0, radius): subdivided `levels` times, outward.
sky::Mesh icosphere(double radius, int levels);

// A surface of revolution around +Z from a profile of (radius, height) rows, bottom row first (the opening).
// A last row of radius 0 becomes a single apex vertex; `capTop` closes the top row with a flat fan.
struct Revolution {
  sky::Mesh mesh;
  std::vector<int> opening;  // the bottom row, running as the bottom triangles' edges do
};
Revolution revolve(const std::vector<std::pair<double, double>>& profile, int segments, bool capTop = false);
// A sphere of `radius` cut at `bottomHeightFraction` of its height (opening at z = 0, apex on top), `rows`
// rows of latitude and `segments` around.
Revolution sphereCap(double radius, double bottomHeightFraction, int rows, int segments);
// A torus around the z axis centred at the origin (major radius `major`, tube radius `tube`), `around` ×
// `roundTube` quads each split in two, outward.
sky::Mesh torus(double major, double tube, int around, int roundTube);
// The boundary of a union of unit voxels (outward quads, each split in two), scaled by `scale`.
sky::Mesh voxelBoundary(const std::set<std::array<int, 3>>& filled, double scale = 1);

}  // namespace skytest
