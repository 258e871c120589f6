// Object File Format (Geomview OFF, ASCII): "[ST][C][N]OFF", then "vertices faces edges", one vertex per line
// (x y z, then optional normal/colour/texture values), one face per line ("n i1 … in", then an optional
// colour). '#' starts a comment. 4OFF/nOFF (other dimensions) and binary OFF are refused with a message.
#include <cmath>

#include "core/io/readers.h"
#include "core/io/text_scan.h"
#include "core/io/triangulate.h"

namespace sky::io {

Result<RawModel> readOff(const std::string& name, const char* begin, const char* end) {
  RawModel model;
  model.format = "off";
  LineScanner lines(begin, end);
  auto at = [&](int line) { return name + " line " + std::to_string(line) + ": "; };
  const char *b = nullptr, *e = nullptr;
  // The keyword, possibly followed on the same line by the counts.
  bool found = false;
  while (!found && lines.nextLine()) found = lines.nextToken(b, e);
  if (!found) return invalidInput(name + " is empty: there is no OFF header");
  std::string keyword(b, e);
  if (keyword.size() < 3 || keyword.compare(keyword.size() - 3, 3, "OFF") != 0)
    return invalidInput(name + " does not start with an OFF keyword; it is not an OFF file");
  const std::string prefix = keyword.substr(0, keyword.size() - 3);
  if (prefix.find('4') != std::string::npos || prefix.find('n') != std::string::npos)
    return invalidInput(name + " is a " + keyword + " file (not 3-dimensional); export a 3D OFF, PLY or OBJ");
  for (char c : prefix)
    if (c != 'S' && c != 'T' && c != 'C' && c != 'N')
      return invalidInput(name + " has an unknown OFF keyword '" + keyword + "'");

  std::int64_t counts[3] = {-1, -1, 0};
  int found_counts = 0, countsLine = lines.line();
  while (found_counts < 2) {
    if (!lines.nextToken(b, e)) {
      if (found_counts > 0) break;  // the counts are on one line
      if (!lines.nextLine()) break;
      countsLine = lines.line();
      continue;
    }
    if (found_counts == 0 && tokenIs(b, e, "BINARY"))
      return invalidInput(name + " is a binary OFF file, which skylantern does not read; save it as ASCII OFF, "
                          "PLY or OBJ");
    if (!parseInteger(b, e, counts[found_counts]) || counts[found_counts] < 0)
      return invalidInput(at(countsLine) + quoted(b, e) + " is not a count; the OFF header should read "
                          "'vertices faces edges'");
    ++found_counts;
  }
  if (found_counts < 2)
    return invalidInput(at(countsLine) + "the OFF header needs the vertex and face counts; the file is truncated");
  const std::int64_t vertexCount = counts[0], faceCount = counts[1];
  // Each vertex line takes at least 6 bytes ("0 0 0\n"), each face line at least 8 ("3 0 1 2\n").
  const std::size_t remaining = lines.remainingBytes();
  if (static_cast<std::uint64_t>(vertexCount) > remaining / 6 ||
      static_cast<std::uint64_t>(faceCount) > remaining / 8)
    return invalidInput(name + ": the header declares " + std::to_string(vertexCount) + " vertices and " +
                        std::to_string(faceCount) + " faces, which cannot fit in the " + std::to_string(remaining) +
                        " bytes that follow; the file is truncated or corrupt — export it again");
  if (faceCount > kMaximumTriangles) return invalidInput(tooManyTrianglesMessage(name, faceCount));
  model.mesh.positions.reserve(static_cast<std::size_t>(vertexCount));
  while (model.mesh.vertexCount() < vertexCount) {
    if (!lines.nextLine())
      return invalidInput(name + ": the file ends after " + std::to_string(model.mesh.vertexCount()) + " of " +
                          std::to_string(vertexCount) + " vertices; it is truncated — export it again");
    double xyz[3];
    int count = 0;
    while (count < 3 && lines.nextToken(b, e)) {
      if (!parseDouble(b, e, xyz[count]) || !std::isfinite(xyz[count]))
        return invalidInput(at(lines.line()) + quoted(b, e) + " is not a finite number; fix it or export again");
      ++count;
    }
    if (count == 0) continue;  // blank or comment line
    if (count < 3)
      return invalidInput(at(lines.line()) + "a vertex needs three coordinates but has " + std::to_string(count));
    model.mesh.positions.emplace_back(xyz[0], xyz[1], xyz[2]);
  }
  std::vector<int> polygon;
  int faces = 0, nonSimple = 0;
  while (faces < faceCount) {
    if (!lines.nextLine())
      return invalidInput(name + ": the file ends after " + std::to_string(faces) + " of " +
                          std::to_string(faceCount) + " faces; it is truncated — export it again");
    if (!lines.nextToken(b, e)) continue;
    const int line = lines.line();
    std::int64_t corners = 0;
    if (!parseInteger(b, e, corners) || corners < 0)
      return invalidInput(at(line) + quoted(b, e) + " is not a corner count; a face is 'n i1 ... in'");
    if (corners < 3)
      return invalidInput(at(line) + "a face needs at least 3 corners but has " + std::to_string(corners) +
                          "; remove that face or export the model again");
    polygon.clear();
    for (std::int64_t k = 0; k < corners; ++k) {
      std::int64_t index = 0;
      if (!lines.nextToken(b, e))
        return invalidInput(at(line) + "the face lists " + std::to_string(k) + " of its " + std::to_string(corners) +
                            " corners; the file is truncated or corrupt");
      if (!parseInteger(b, e, index))
        return invalidInput(at(line) + quoted(b, e) + " is not a vertex index");
      if (index < 0 || index >= vertexCount)
        return invalidInput(at(line) + "face index " + std::to_string(index) + " is out of range: the file has " +
                            std::to_string(vertexCount) + " vertices (numbered from 0); the file is corrupt");
      polygon.push_back(static_cast<int>(index));
    }
    if (!triangulatePolygon(model.mesh.positions, polygon.data(), static_cast<int>(polygon.size()),
                            model.mesh.triangles))
      ++nonSimple;
    if (static_cast<std::int64_t>(model.mesh.triangles.size()) > kMaximumTriangles)  // polygons of many corners
      return invalidInput(tooManyTrianglesMessage(name, static_cast<std::int64_t>(model.mesh.triangles.size()), true));
    ++faces;
  }
  model.fileVertices = static_cast<int>(vertexCount);
  model.filePolygons = faces;
  if (nonSimple > 0)
    model.warnings.push_back(std::to_string(nonSimple) + " polygons were not simple and were split as fans");
  return model;
}

}  // namespace sky::io
