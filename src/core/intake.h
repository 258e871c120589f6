// Intake: from the triangle soup a reader produced to a welded, cleaned, consistently oriented mesh, with a
// report of what the file holds (counts, topology, size, a guess of its up axis).
// In: RawModel (core/io/read.h). Out: IntakeResult (mesh + IntakeReport), or an error when the input is not a
// surface at all. Method: spatial-hash welding at a tolerance relative to the mean edge length; zero-area and
// duplicate faces dropped; orientation made consistent by a breadth-first walk over manifold edges and made
// outward (positive signed volume) for closed parts; genus from Euler's formula (Lin et al. 2014, §"input":
// a closed upright mesh; here the checks are reported, and the design stage refuses what it cannot build).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/io/read.h"
#include "core/mesh.h"
#include "core/result.h"

namespace sky {

struct IntakeParams {
  double weldTolerance = 1e-3;  // relative to the mean edge length of the file's faces (0: exact positions)
  bool keepLargestComponent = true;  // largest by surface area; the others are dropped with a warning
};

struct IntakeReport {
  std::string format;
  int fileVertices = 0, filePolygons = 0, inputTriangles = 0;
  int vertices = 0, triangles = 0;  // after welding and dropping degenerate faces
  int weldedAway = 0, degenerateDropped = 0, duplicateFacesDropped = 0;
  double weldDistance = 0;         // vertices closer than this were merged (file units)
  int unusedVertices = 0;          // vertices no face uses (dropped)
  int components = 0;              // connected parts in the file (through shared edges), before keeping one
  int keptComponentTriangles = 0;  // triangles of the largest part in the output (== triangles for one part)
  int boundaryEdges = 0, boundaryLoops = 0;
  int nonManifoldEdges = 0;    // edges of more than two faces
  int nonManifoldVertices = 0; // vertices (on no non-manifold edge) whose faces form more than one fan
  // Where they are (file units): the first few non-manifold vertices, and the midpoints of such edges.
  std::vector<Vec3> nonManifoldVertexPositions, nonManifoldEdgePositions;
  bool closed = false, manifold = false, orientable = false;
  int genus = -1;  // -1 if undefined (not closed, manifold and orientable)
  bool orientationFlipped = false;  // some faces were turned to make the orientation consistent and outward
  int trianglesFlipped = 0;
  BoundingBox box;      // of the output mesh, in file units
  std::string upGuess;  // "+y", "+z", ... (glTF: +y by the specification; otherwise a guess from the shape)
  std::string upGuessNote;  // the warning that says how it was guessed (also in `warnings`; "" for glTF)
  // What decided the guess: "file" (glTF: +y by the specification), "shape" (it stands clearly on that side,
  // better than on any other axis) or "convention" (it stands about as well on another axis: the format's habit
  // or a near tie decided).
  std::string upGuessBasis;
  double volume = 0, area = 0;  // of the output mesh, file units (volume meaningful when closed)
  std::vector<std::string> warnings;
};

struct IntakeResult {
  Mesh mesh;
  IntakeReport report;
};

// raw model → welded, cleaned, consistently oriented mesh (positive signed volume when closed) + report.
// Fails (InvalidInput) only when there is no surface: no faces, non-finite coordinates, all faces degenerate.
Result<IntakeResult> intake(const RawModel& raw, const IntakeParams& params = {});

// The "input" section of report.json, snake_case keys.
nlohmann::json toJson(const IntakeReport& report);

// The checks a design needs beyond intake (edge-manifold, orientable, one part, a surface at all); holes
// are checked after the cut. Returns a CannotBuild error that says what to repair, or nothing.
std::optional<Error> checkDesignable(const IntakeReport& report);

}  // namespace sky
