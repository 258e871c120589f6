// STL, binary and ASCII. Binary: an 80-byte header, a little-endian uint32 triangle count, then 50 bytes per
// triangle (normal, three corners, attribute word); the count is believed only when the file is big enough.
// ASCII: "solid … facet normal … outer loop / vertex x y z ×3 / endloop endfacet … endsolid". Facet normals
// are ignored: the winding decides the orientation (intake makes it consistent).
#include <cmath>
#include <algorithm>
#include <cstring>

#include "core/io/readers.h"
#include "core/io/text_scan.h"
#include "core/io/triangulate.h"

namespace sky::io {
namespace {

float littleEndianFloat(const std::uint8_t* p) {
  std::uint32_t bits = std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
                       std::uint32_t(p[3]) << 24;
  float value;
  std::memcpy(&value, &bits, 4);
  return value;
}

std::uint32_t littleEndianUint32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}

// True when the text after "solid" looks like ASCII STL (a "facet" or "endsolid" keyword near the start).
bool looksLikeAsciiStl(const std::vector<std::uint8_t>& bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && (bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\r' || bytes[i] == '\n')) ++i;
  if (bytes.size() - i < 5 || std::memcmp(bytes.data() + i, "solid", 5) != 0) return false;
  const std::size_t window = std::min<std::size_t>(bytes.size(), 1024);
  std::string head(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(window));
  for (unsigned char c : head)
    if (c == 0) return false;  // binary header padding
  return head.find("facet") != std::string::npos || head.find("endsolid") != std::string::npos;
}

Result<RawModel> readBinaryStl(const std::string& name, const std::vector<std::uint8_t>& bytes) {
  RawModel model;
  model.format = "stl";
  if (bytes.size() < 84)
    return invalidInput(name + " is too short for a binary STL (" + std::to_string(bytes.size()) +
                        " bytes, the header alone takes 84); the file is truncated — export it again");
  const std::uint64_t declared = littleEndianUint32(bytes.data() + 80);
  const std::uint64_t available = (bytes.size() - 84) / 50;
  if (declared > available)
    return invalidInput(name + ": the binary STL header declares " + std::to_string(declared) +
                        " triangles (" + std::to_string(84 + 50 * declared) + " bytes) but the file has " +
                        std::to_string(bytes.size()) + " bytes; the file is truncated — export it again");
  if (static_cast<std::int64_t>(declared) > kMaximumTriangles)
    return invalidInput(tooManyTrianglesMessage(name, static_cast<std::int64_t>(declared)));
  if (84 + 50 * declared != bytes.size())
    model.warnings.push_back(std::to_string(bytes.size() - 84 - 50 * declared) +
                             " bytes after the last STL triangle were ignored");
  model.mesh.positions.reserve(3 * declared);
  model.mesh.triangles.reserve(declared);
  for (std::uint64_t t = 0; t < declared; ++t) {
    const std::uint8_t* record = bytes.data() + 84 + 50 * t;
    for (int corner = 0; corner < 3; ++corner) {
      const std::uint8_t* p = record + 12 + 12 * corner;
      Vec3 position(littleEndianFloat(p), littleEndianFloat(p + 4), littleEndianFloat(p + 8));
      if (!position.allFinite())
        return invalidInput(name + ": binary STL triangle " + std::to_string(t + 1) +
                            " has a non-finite coordinate (NaN or infinity); the exporter wrote invalid "
                            "geometry — repair the model and export it again");
      model.mesh.positions.push_back(position);
    }
    const int first = static_cast<int>(3 * t);
    model.mesh.triangles.push_back({first, first + 1, first + 2});
  }
  model.fileVertices = static_cast<int>(3 * declared);
  model.filePolygons = static_cast<int>(declared);
  return model;
}

Result<RawModel> readAsciiStl(const std::string& name, const std::vector<std::uint8_t>& bytes) {
  RawModel model;
  model.format = "stl";
  const char* begin = reinterpret_cast<const char*>(bytes.data());
  LineScanner lines(begin, begin + bytes.size());
  std::vector<int> loop;
  bool inLoop = false;
  int loopLine = 0, ignoredLines = 0, nonSimple = 0;
  auto at = [&](int line) { return name + " line " + std::to_string(line) + ": "; };
  auto closeLoop = [&](int line) -> std::optional<Error> {
    if (loop.size() < 3)
      return invalidInput(at(loopLine) + "a facet needs 3 vertices but has " + std::to_string(loop.size()) +
                          "; the file is truncated or corrupt — export it again");
    if (!triangulatePolygon(model.mesh.positions, loop.data(), static_cast<int>(loop.size()), model.mesh.triangles))
      ++nonSimple;
    ++model.filePolygons;
    loop.clear();
    inLoop = false;
    return std::nullopt;
  };
  const char *b = nullptr, *e = nullptr;
  while (lines.nextLine()) {
    if (!lines.nextToken(b, e)) continue;
    const int line = lines.line();
    if (tokenIs(b, e, "vertex")) {
      if (!inLoop) {
        inLoop = true;
        loopLine = line;
      }
      double xyz[3];
      for (int k = 0; k < 3; ++k) {
        if (!lines.nextToken(b, e))
          return invalidInput(at(line) + "a vertex needs three coordinates; the file is truncated or corrupt — "
                              "export it again");
        if (!parseDouble(b, e, xyz[k]) || !std::isfinite(xyz[k]))
          return invalidInput(at(line) + quoted(b, e) + " is not a finite number; fix it or export the model again");
      }
      if (model.mesh.positions.size() >= 3 * static_cast<std::size_t>(kMaximumTriangles))
        return invalidInput(tooManyTrianglesMessage(name, kMaximumTriangles, true));
      loop.push_back(static_cast<int>(model.mesh.positions.size()));
      model.mesh.positions.emplace_back(xyz[0], xyz[1], xyz[2]);
    } else if (tokenIs(b, e, "endloop") || tokenIs(b, e, "endfacet")) {
      if (inLoop)
        if (auto error = closeLoop(line)) return *error;
    } else if (tokenIs(b, e, "facet") || tokenIs(b, e, "outer") || tokenIs(b, e, "solid") ||
               tokenIs(b, e, "endsolid")) {
      if (inLoop)
        if (auto error = closeLoop(line)) return *error;
    } else {
      ++ignoredLines;
    }
  }
  if (inLoop)
    if (auto error = closeLoop(lines.line())) return *error;
  model.fileVertices = static_cast<int>(model.mesh.positions.size());
  if (ignoredLines > 0)
    model.warnings.push_back(std::to_string(ignoredLines) + " lines that are not ASCII STL keywords were ignored");
  if (nonSimple > 0)
    model.warnings.push_back(std::to_string(nonSimple) + " facets with more than 3 vertices were not simple "
                             "polygons and were split as fans");
  return model;
}

}  // namespace

Result<RawModel> readStl(const std::string& name, const std::vector<std::uint8_t>& bytes) {
  // The size rule first: some binary files start their header with "solid" too.
  if (bytes.size() >= 84 && 84 + 50 * std::uint64_t(littleEndianUint32(bytes.data() + 80)) == bytes.size())
    return readBinaryStl(name, bytes);
  if (looksLikeAsciiStl(bytes)) return readAsciiStl(name, bytes);
  return readBinaryStl(name, bytes);
}

}  // namespace sky::io
