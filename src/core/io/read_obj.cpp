// Wavefront OBJ: `v` positions and `f` polygons (v, v/vt, v//vn, v/vt/vn; negative indices count back from
// the last vertex so far); everything else (normals, texture coordinates, groups, materials, smoothing) is
// read past. Strict on what it uses: a malformed number, a zero or out-of-range index or a face with fewer
// than three corners is an error naming the line.
#include <cmath>
#include <string>

#include "core/io/readers.h"
#include "core/io/text_scan.h"
#include "core/io/triangulate.h"

namespace sky::io {
namespace {

std::string at(const std::string& name, int line) { return name + " line " + std::to_string(line) + ": "; }

// Free-form geometry statements: a lantern needs polygons, so these are skipped with one warning.
bool isFreeForm(const char* b, const char* e) {
  static const char* words[] = {"cstype", "deg", "bmat", "step", "curv", "curv2", "surf", "parm",
                                "trim",   "hole", "scrv", "sp",  "end",  "con",   "vp"};
  for (const char* word : words)
    if (tokenIs(b, e, word)) return true;
  return false;
}

bool isIgnoredStatement(const char* b, const char* e) {
  static const char* words[] = {"vt", "vn", "o", "g", "s", "usemtl", "mg", "maplib", "usemap", "lod",
                                "bevel", "c_interp", "d_interp", "shadow_obj", "trace_obj", "ctech", "stech"};
  for (const char* word : words)
    if (tokenIs(b, e, word)) return true;
  return false;
}

// Reads one corner "v[/vt[/vn]]" and returns its vertex index (0-based, resolved against `vertexCount` for
// negative indices), or an error message.
bool parseCorner(const char* b, const char* e, int vertexCount, std::int64_t& index, std::string& problem) {
  const char* slash = b;
  while (slash < e && *slash != '/') ++slash;
  std::int64_t value = 0;
  if (!parseInteger(b, slash, value)) {
    problem = "face corner " + quoted(b, e) + " does not start with a vertex number";
    return false;
  }
  // The texture and normal references must at least be integers (or empty, as in "1//3").
  const char* part = slash;
  for (int k = 0; k < 2 && part < e; ++k) {
    const char* partBegin = part + 1;
    const char* partEnd = partBegin;
    while (partEnd < e && *partEnd != '/') ++partEnd;
    std::int64_t ignored = 0;
    if (partEnd > partBegin && !parseInteger(partBegin, partEnd, ignored)) {
      problem = "face corner " + quoted(b, e) + " has a texture/normal reference that is not a number";
      return false;
    }
    part = partEnd;
  }
  if (part < e) {
    problem = "face corner " + quoted(b, e) + " has more than three '/'-separated parts";
    return false;
  }
  if (value == 0) {
    problem = "face index 0 is invalid (OBJ counts vertices from 1, or from -1 backwards)";
    return false;
  }
  if (value < 0) {
    if (-value > vertexCount) {
      problem = "face index " + std::to_string(value) + " reaches back past the first vertex (only " +
                std::to_string(vertexCount) + " vertices so far)";
      return false;
    }
    index = vertexCount + value;
  } else {
    index = value - 1;  // checked against the final vertex count later: forward references are allowed
  }
  return true;
}

}  // namespace

Result<RawModel> readObj(const std::string& name, const char* begin, const char* end, const SidecarLoader& sidecars) {
  RawModel model;
  model.format = "obj";
  std::vector<Vec3>& positions = model.mesh.positions;
  std::vector<int> corners, polygonStart, polygonLine;
  positions.reserve(static_cast<std::size_t>(end - begin) / 40);
  corners.reserve(static_cast<std::size_t>(end - begin) / 10);
  polygonStart.reserve(static_cast<std::size_t>(end - begin) / 30);
  polygonLine.reserve(static_cast<std::size_t>(end - begin) / 30);

  int extraCoordinates = 0, pointsAndLines = 0, freeForm = 0, unknown = 0, firstUnknownLine = 0;
  std::string firstUnknown;
  std::vector<std::string> materialLibraries;
  std::string joined;  // a line continued with '\' is assembled here
  LineScanner lines(begin, end);
  const char *b = nullptr, *e = nullptr;
  while (lines.nextLine()) {
    const int line = lines.line();
    LineScanner* scanner = &lines;
    LineScanner continued(nullptr, nullptr);
    auto endsWithBackslash = [](const char* lineBegin, const char* lineEnd) {
      while (lineEnd > lineBegin && isSpace(lineEnd[-1])) --lineEnd;
      return lineEnd > lineBegin && lineEnd[-1] == '\\';
    };
    if (endsWithBackslash(lines.lineBegin(), lines.lineEnd())) {
      // Line continuation (rare): join this line and the ones it continues into a private buffer.
      joined.clear();
      bool more = true;
      while (more) {
        const char* lineEnd = lines.lineEnd();
        more = endsWithBackslash(lines.lineBegin(), lineEnd);
        if (more) {
          while (isSpace(lineEnd[-1])) --lineEnd;
          --lineEnd;  // the backslash
        }
        joined.append(lines.lineBegin(), lineEnd).push_back(' ');
        if (more && !lines.nextLine()) break;
      }
      continued = LineScanner(joined.data(), joined.data() + joined.size());
      continued.nextLine();
      scanner = &continued;
    }
    if (!scanner->nextToken(b, e)) continue;  // blank line or comment
    if (tokenIs(b, e, "v")) {
      double xyz[3] = {0, 0, 0};
      int count = 0;
      while (scanner->nextToken(b, e)) {
        double value = 0;
        if (!parseDouble(b, e, value)) {
          if (looksNonFinite(b, e))
            return invalidInput(at(name, line) + "vertex coordinate " + quoted(b, e) +
                                " is not a finite number; the exporter wrote invalid geometry — fix or remove "
                                "that vertex in a modeller and export again");
          return invalidInput(at(name, line) + quoted(b, e) +
                              " is not a number (a vertex is 'v x y z'); fix the number in a text editor or "
                              "export the model again");
        }
        if (count < 3 && !std::isfinite(value))
          return invalidInput(at(name, line) + "vertex coordinate " + quoted(b, e) +
                              " is too large to represent; scale the model down and export it again");
        if (count < 3) xyz[count] = value;
        ++count;
      }
      if (count < 3)
        return invalidInput(at(name, line) + "a vertex needs three coordinates ('v x y z') but has " +
                            std::to_string(count) + "; the file is truncated or corrupt — export it again");
      if (count > 4) ++extraCoordinates;  // vertex colours (v x y z r g b): harmless
      positions.emplace_back(xyz[0], xyz[1], xyz[2]);
    } else if (tokenIs(b, e, "f") || tokenIs(b, e, "fo")) {
      const std::size_t start = corners.size();
      std::string problem;
      while (scanner->nextToken(b, e)) {
        std::int64_t index = 0;
        if (!parseCorner(b, e, static_cast<int>(positions.size()), index, problem))
          return invalidInput(at(name, line) + problem + "; fix the face in a text editor or export the model again");
        if (index > INT32_MAX)
          return invalidInput(at(name, line) + "face index " + std::to_string(index + 1) +
                              " is impossibly large; the file is corrupt — export it again");
        corners.push_back(static_cast<int>(index));
      }
      const std::size_t count = corners.size() - start;
      if (count < 3)
        return invalidInput(at(name, line) + "a face needs at least 3 corners but has " + std::to_string(count) +
                            "; remove that line or export the model again");
      if (static_cast<std::int64_t>(polygonLine.size()) >= kMaximumTriangles)
        return invalidInput(tooManyTrianglesMessage(name, kMaximumTriangles + 1, true));
      polygonStart.push_back(static_cast<int>(start));
      polygonLine.push_back(line);
    } else if (tokenIs(b, e, "l") || tokenIs(b, e, "p")) {
      ++pointsAndLines;
    } else if (tokenIs(b, e, "mtllib")) {
      std::string library = scanner->rest();
      if (!library.empty()) materialLibraries.push_back(library);
    } else if (isIgnoredStatement(b, e)) {
      // normals, texture coordinates, groups, materials, smoothing: not needed for a paper model
    } else if (isFreeForm(b, e)) {
      ++freeForm;
    } else {
      if (unknown++ == 0) {
        firstUnknown = quoted(b, e);
        firstUnknownLine = line;
      }
    }
  }

  // Resolve forward references now that every vertex is known, then triangulate.
  const int vertexCount = static_cast<int>(positions.size());
  polygonStart.push_back(static_cast<int>(corners.size()));
  const int polygonCount = static_cast<int>(polygonLine.size());
  for (int f = 0; f < polygonCount; ++f)
    for (int k = polygonStart[f]; k < polygonStart[f + 1]; ++k)
      if (corners[k] < 0 || corners[k] >= vertexCount)
        return invalidInput(at(name, polygonLine[f]) + "face index " + std::to_string(corners[k] + 1) +
                            " is out of range: the file has only " + std::to_string(vertexCount) +
                            " vertices; the file is truncated or corrupt — export it again");
  std::vector<Triangle>& triangles = model.mesh.triangles;
  triangles.reserve(corners.size() > 2 * static_cast<std::size_t>(polygonCount)
                        ? corners.size() - 2 * static_cast<std::size_t>(polygonCount)
                        : 0);
  int nonSimple = 0;
  for (int f = 0; f < polygonCount; ++f) {
    const int count = polygonStart[f + 1] - polygonStart[f];
    if (!triangulatePolygon(positions, corners.data() + polygonStart[f], count, triangles)) ++nonSimple;
    if (static_cast<std::int64_t>(triangles.size()) > kMaximumTriangles)  // polygons of many corners
      return invalidInput(tooManyTrianglesMessage(name, static_cast<std::int64_t>(triangles.size()), true));
  }
  model.fileVertices = vertexCount;
  model.filePolygons = polygonCount;

  if (extraCoordinates > 0)
    model.warnings.push_back(std::to_string(extraCoordinates) +
                             " vertices carry extra values after x y z (vertex colours?); they were ignored");
  if (pointsAndLines > 0)
    model.warnings.push_back(std::to_string(pointsAndLines) + " point/line statements ('p', 'l') were ignored: "
                             "only faces make paper");
  if (freeForm > 0)
    model.warnings.push_back(std::to_string(freeForm) + " free-form curve/surface statements were ignored; "
                             "convert curves and surfaces to polygons before exporting");
  if (unknown > 0)
    model.warnings.push_back(std::to_string(unknown) + " lines with unknown statements were ignored (first: " +
                             firstUnknown + " on line " + std::to_string(firstUnknownLine) + ")");
  if (nonSimple > 0)
    model.warnings.push_back(std::to_string(nonSimple) + " polygons were not simple (self-intersecting or "
                             "degenerate) and were split as fans");
  for (const std::string& library : materialLibraries) {
    if (!sidecars) break;
    if (!sidecarPath(library) || !sidecars(library))
      model.warnings.push_back("material library '" + library + "' was not found; materials are not needed "
                               "for the paper model, so this is harmless");
  }
  return model;
}

}  // namespace sky::io
