#include "core/io/triangulate.h"

#include <Eigen/Geometry>
#include <cmath>

namespace sky::io {
namespace {

// Ear clipping is O(n^3) in the worst case; bigger polygons (rare in mesh files) are fanned.
constexpr int kLargestClippedPolygon = 96;

double cross2(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

void appendFan(const int* polygon, int count, std::vector<Triangle>& out) {
  for (int k = 1; k + 1 < count; ++k) out.push_back({polygon[0], polygon[k], polygon[k + 1]});
}

}  // namespace

bool triangulatePolygon(const std::vector<Vec3>& positions, const int* polygon, int count,
                        std::vector<Triangle>& out) {
  if (count < 3) return false;
  if (count == 3) {
    out.push_back({polygon[0], polygon[1], polygon[2]});
    return true;
  }
  if (count > kLargestClippedPolygon) {
    appendFan(polygon, count, out);
    return false;
  }
  // Newell's normal: robust for non-planar and concave polygons.
  Vec3 normal = Vec3::Zero();
  for (int k = 0; k < count; ++k) {
    const Vec3& a = positions[polygon[k]];
    const Vec3& b = positions[polygon[(k + 1) % count]];
    normal += Vec3((a.y() - b.y()) * (a.z() + b.z()), (a.z() - b.z()) * (a.x() + b.x()),
                   (a.x() - b.x()) * (a.y() + b.y()));
  }
  if (!(normal.norm() > 0) || !std::isfinite(normal.norm())) {
    appendFan(polygon, count, out);
    return false;
  }
  normal.normalize();
  Vec3 axisU = normal.unitOrthogonal();
  Vec3 axisV = normal.cross(axisU);
  std::vector<Vec2> flat(count);
  for (int k = 0; k < count; ++k) {
    const Vec3& p = positions[polygon[k]];
    flat[k] = Vec2(p.dot(axisU), p.dot(axisV));
  }
  // With (u, v, n) right-handed, a polygon wound counter-clockwise around n is counter-clockwise in 2D.
  std::vector<int> remaining(count);
  for (int k = 0; k < count; ++k) remaining[k] = k;
  const std::size_t firstOut = out.size();
  while (remaining.size() > 3) {
    const int n = static_cast<int>(remaining.size());
    bool clipped = false;
    for (int i = 0; i < n && !clipped; ++i) {
      int previous = remaining[(i + n - 1) % n], current = remaining[i], next = remaining[(i + 1) % n];
      const Vec2 &a = flat[previous], &b = flat[current], &c = flat[next];
      if (cross2(a, b, c) <= 0) continue;  // reflex or flat corner: not an ear
      bool empty = true;
      for (int j = 0; j < n && empty; ++j) {
        int other = remaining[j];
        if (other == previous || other == current || other == next) continue;
        const Vec2& p = flat[other];
        if (cross2(a, b, p) >= 0 && cross2(b, c, p) >= 0 && cross2(c, a, p) >= 0) empty = false;
      }
      if (!empty) continue;
      out.push_back({polygon[previous], polygon[current], polygon[next]});
      remaining.erase(remaining.begin() + i);
      clipped = true;
    }
    if (!clipped) {  // not a simple polygon: undo and fan it
      out.resize(firstOut);
      appendFan(polygon, count, out);
      return false;
    }
  }
  out.push_back({polygon[remaining[0]], polygon[remaining[1]], polygon[remaining[2]]});
  return true;
}

}  // namespace sky::io
