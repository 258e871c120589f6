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

Revolution revolve(const std::vector<std::pair<double, double>>& profile, int segments, bool capTop) {
  Revolution out;
  std::vector<int> rowStart;
  for (size_t r = 0; r < profile.size(); ++r) {
    rowStart.push_back(out.mesh.vertexCount());
    if (profile[r].first == 0) {
      out.mesh.positions.emplace_back(0, 0, profile[r].second);
      continue;
    }
    for (int s = 0; s < segments; ++s) {
      double angle = 2 * 3.14159265358979323846 * s / segments;
      out.mesh.positions.emplace_back(profile[r].first * std::cos(angle), profile[r].first * std::sin(angle),
                                      profile[r].second);
    }
  }
  for (size_t r = 0; r + 1 < profile.size(); ++r) {
    bool apex = profile[r + 1].first == 0;
    for (int s = 0; s < segments; ++s) {
      int a = rowStart[r] + s, b = rowStart[r] + (s + 1) % segments;
      if (apex) {
        out.mesh.triangles.push_back({a, b, rowStart[r + 1]});
        continue;
      }
      int c = rowStart[r + 1] + (s + 1) % segments, d = rowStart[r + 1] + s;
      out.mesh.triangles.push_back({a, b, c});
      out.mesh.triangles.push_back({a, c, d});
    }
  }
  if (capTop && profile.back().first > 0) {
    int centre = out.mesh.vertexCount();
    out.mesh.positions.emplace_back(0, 0, profile.back().second);
    int top = rowStart.back();
    for (int s = 0; s < segments; ++s) out.mesh.triangles.push_back({top + s, top + (s + 1) % segments, centre});
  }
  // The opening runs as the bottom triangles' edges do.
  for (int s = segments - 1; s >= 0; --s) out.opening.push_back(s);
  return out;
}

Revolution sphereCap(double radius, double bottomHeightFraction, int rows, int segments) {
  // Sphere of `radius` centred above the opening so the opening is at z = 0 and the apex on top.
  double bottomPolar = std::acos(2 * bottomHeightFraction - 1);  // polar angle of the bottom ring from the top
  std::vector<std::pair<double, double>> profile;
  double zBottom = radius * std::cos(bottomPolar);
  for (int r = 0; r <= rows; ++r) {
    double polar = bottomPolar * (1.0 - double(r) / rows);
    profile.push_back({r == rows ? 0.0 : radius * std::sin(polar), radius * std::cos(polar) - zBottom});
  }
  return revolve(profile, segments);
}

sky::Mesh voxelBoundary(const std::set<std::array<int, 3>>& filled, double scale) {
  sky::Mesh mesh;
  std::map<std::array<int, 3>, int> index;
  auto vertex = [&](std::array<int, 3> p) {
    auto [it, added] = index.emplace(p, mesh.vertexCount());
    if (added) mesh.positions.emplace_back(scale * p[0], scale * p[1], scale * p[2]);
    return it->second;
  };
  for (const auto& cell : filled)
    for (int axis = 0; axis < 3; ++axis)
      for (int sign : {-1, 1}) {
        auto neighbour = cell;
        neighbour[axis] += sign;
        if (filled.count(neighbour)) continue;
        int u = (axis + 1) % 3, v = (axis + 2) % 3;
        std::array<int, 3> base = cell;
        if (sign > 0) base[axis] += 1;
        std::array<std::array<int, 3>, 4> corners{base, base, base, base};
        corners[1][u] += 1;
        corners[2][u] += 1, corners[2][v] += 1;
        corners[3][v] += 1;
        if (sign < 0) std::swap(corners[1], corners[3]);  // (u × v) is +axis: reverse for the minus side
        int q[4];
        for (int k = 0; k < 4; ++k) q[k] = vertex(corners[k]);
        mesh.triangles.push_back({q[0], q[1], q[2]});
        mesh.triangles.push_back({q[0], q[2], q[3]});
      }
  return mesh;
}

sky::Mesh torus(double major, double tube, int around, int roundTube) {
  sky::Mesh mesh;
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < roundTube; ++j) {
      const double u = 2 * M_PI * i / around, v = 2 * M_PI * j / roundTube;
      mesh.positions.emplace_back((major + tube * std::cos(v)) * std::cos(u), (major + tube * std::cos(v)) * std::sin(u),
                                  tube * std::sin(v));
    }
  auto id = [&](int i, int j) { return (i % around) * roundTube + (j % roundTube); };
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < roundTube; ++j) {
      mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      mesh.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return mesh;
}

}  // namespace skytest
