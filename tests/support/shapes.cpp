#include "support/shapes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <vector>

#include "support/test_support.h"

namespace skytest {

sky::Mesh parseObj(const std::string& text) {
  sky::Mesh mesh;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string kind;
    words >> kind;
    if (kind == "v") {
      double x, y, z;
      words >> x >> y >> z;
      mesh.positions.emplace_back(x, y, z);
    } else if (kind == "f") {
      std::vector<int> polygon;
      std::string corner;
      while (words >> corner) {
        int index = std::stoi(corner.substr(0, corner.find('/')));
        polygon.push_back(index > 0 ? index - 1 : mesh.vertexCount() + index);
      }
      for (size_t k = 2; k < polygon.size(); ++k) mesh.triangles.push_back({polygon[0], polygon[k - 1], polygon[k]});
    }
  }
  return mesh;
}

// So the shape stages can be tested on the real meshes without depending on the intake stage: parsed, then
// welded by exact position (first occurrence keeps its place), dropping the triangles that weld collapses.
sky::Mesh loadObj(const std::string& relative) {
  auto bytes = readFile(testdataPath(relative));
  if (!bytes) return sky::Mesh{};
  sky::Mesh parsed = parseObj(std::string(bytes->begin(), bytes->end()));
  sky::Mesh mesh;
  std::vector<int> weld;
  std::map<std::array<double, 3>, int> byPosition;
  for (const sky::Vec3& p : parsed.positions) {
    auto [it, added] = byPosition.emplace(std::array<double, 3>{p.x(), p.y(), p.z()}, mesh.vertexCount());
    if (added) mesh.positions.push_back(p);
    weld.push_back(it->second);
  }
  for (const sky::Triangle& original : parsed.triangles) {
    sky::Triangle t{weld[original[0]], weld[original[1]], weld[original[2]]};
    if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) mesh.triangles.push_back(t);
  }
  return mesh;
}

sky::Mesh icosphere(double radius, int levels) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  sky::Mesh mesh;
  for (auto p : std::vector<sky::Vec3>{{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                       {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}})
    mesh.positions.push_back(p.normalized());
  mesh.triangles = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                    {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                    {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> middle;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = middle.find(key);
      if (it != middle.end()) return it->second;
      mesh.positions.push_back((mesh.positions[a] + mesh.positions[b]).normalized());
      return middle[key] = mesh.vertexCount() - 1;
    };
    std::vector<sky::Triangle> finer;
    for (const auto& tri : mesh.triangles) {
      int ab = midpoint(tri[0], tri[1]), bc = midpoint(tri[1], tri[2]), ca = midpoint(tri[2], tri[0]);
      finer.push_back({tri[0], ab, ca});
      finer.push_back({tri[1], bc, ab});
      finer.push_back({tri[2], ca, bc});
      finer.push_back({ab, bc, ca});
    }
    mesh.triangles = std::move(finer);
  }
  for (auto& p : mesh.positions) p = radius * p + sky::Vec3(0, 0, radius);
  return mesh;
}

}  // namespace skytest
