// The sample models the project generates itself (the app designs "classic" at start-up).
// In: a sample name. Out: a closed, edge-manifold, outward-oriented triangle mesh, +Z up, lowest point at
// z = 0, height 1, with 4–10k well-shaped triangles; and the exact volume and area of the smooth shape it
// approximates. Surfaces of revolution are lofted rings on a meridian made of lines and circular arcs
// (measures by Pappus' theorems); the star is a star prism with a rounded top, lofted the same way.
#pragma once
#include <string>
#include <vector>

#include "core/mesh.h"
#include "core/result.h"

namespace sky {

// "classic" (the default: a cylinder with a hemispherical dome and a rounded bottom edge), "bell", "moon"
// (a sphere with a small flat base), "star" (a five-pointed star prism with a rounded top).
std::vector<std::string> sampleNames();

// The named sample as a mesh; an unknown name is an error that lists the names.
Result<Mesh> sampleMesh(const std::string& name);

// The exact volume (m³) and area (m²) of the smooth shape the sample approximates, at height 1.
struct AnalyticMeasures {
  double volume = 0;
  double area = 0;
};
Result<AnalyticMeasures> analyticMeasures(const std::string& name);

}  // namespace sky
