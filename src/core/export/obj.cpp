#include "core/export/obj.h"

#include <charconv>
#include <clocale>
#include <cstdio>

namespace sky {

namespace {

// %.9g, always with a '.' decimal point: std::to_chars never looks at the locale; where the standard library
// lacks floating-point to_chars, snprintf's output has the locale's decimal point put back to '.'.
void appendNumber(std::string& out, double value) {
  char text[40];
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
  auto [end, error] = std::to_chars(text, text + sizeof text, value, std::chars_format::general, 9);
  out.append(text, error == std::errc() ? end : text);
#else
  int length = std::snprintf(text, sizeof text, "%.9g", value);
  const char* point = std::localeconv()->decimal_point;
  for (int i = 0; i < length; ++i)
    if (text[i] == point[0] && point[0] != '.') text[i] = '.';
  out.append(text, length > 0 ? length : 0);
#endif
}

void appendObject(std::string& out, const Mesh& mesh, const std::string& name, double scale, int firstVertex) {
  if (!name.empty()) out += "o " + name + "\n";
  for (const Vec3& position : mesh.positions) {
    out += "v";
    for (int axis = 0; axis < 3; ++axis) {
      out += ' ';
      appendNumber(out, position[axis] * scale);
    }
    out += '\n';
  }
  for (const Triangle& triangle : mesh.triangles) {
    out += "f";
    for (int corner : triangle) out += ' ' + std::to_string(corner + firstVertex);
    out += '\n';
  }
}

}  // namespace

std::string writeObj(const Mesh& mesh, const std::string& objectName, double scale) {
  std::string out;
  out.reserve(mesh.positions.size() * 40 + mesh.triangles.size() * 24);
  appendObject(out, mesh, objectName, scale, 1);
  return out;
}

std::string writeObjObjects(const std::vector<std::pair<std::string, Mesh>>& objects, double scale) {
  std::string out;
  int firstVertex = 1;  // OBJ indices are 1-based and global to the file
  for (const auto& [name, mesh] : objects) {
    appendObject(out, mesh, name, scale, firstVertex);
    firstVertex += mesh.vertexCount();
  }
  return out;
}

}  // namespace sky
