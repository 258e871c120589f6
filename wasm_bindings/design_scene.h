// What the app draws of a finished design, as plain arrays: the worker (wasm_bindings/worker_api.cpp) makes it
// from a sky::Design and sends it to the page as one byte buffer; the UI module (src/app) reads it back.
// In: a Design. Out: a DesignScene — every mesh in the lantern frame (up +Z, height 1), the pieces with their
// colours' ids, the flattened pieces and the pattern as 2D line segments in millimetres, the flight curve —
// and its encoding: a little-endian u32 header length, a JSON header, then 4-byte aligned typed arrays (the
// labels among them, so that decoding is copying: the page's thread decodes a design while it is shown).
#pragma once
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/result.h"

namespace sky {
struct Design;
}

namespace sky::web {

// A triangle mesh as the GPU takes it.
struct SceneMesh {
  std::vector<float> positions;      // x y z per vertex
  std::vector<std::int32_t> triangles;  // i j k per triangle
  int vertexCount() const { return static_cast<int>(positions.size() / 3); }
  int triangleCount() const { return static_cast<int>(triangles.size() / 3); }
};

// Kinds of 2D segments on a sheet, for colour and for the legend.
enum class SegmentKind : int { Cut = 0, Mountain = 1, Valley = 2, TabFold = 3, Mark = 4, Page = 5 };

struct ScenePiece {
  std::string name;
  double areaM2 = 0;             // paper of the piece, without tabs
  double widthMm = 0, heightMm = 0;  // bounding box of the flattened piece
  int sheet = -1;                // 0-based sheet in the pattern, -1 when not laid out
};

struct SceneLabel {
  std::string text;
  int sheet = 0;
  float x = 0, y = 0, height = 4;  // mm on the sheet
  float directionX = 1, directionY = 0;  // the baseline's direction on the sheet (y down)
};

struct DesignScene {
  nlohmann::json header;   // scale, heightMm, cut, ring, flight, pattern sizes (see design_scene.cpp)
  SceneMesh input;         // the prepared (lantern-frame) model before the cut
  SceneMesh cut;           // the part above the plane
  SceneMesh optimized;     // after fairing
  std::vector<float> distanceMm;  // per optimized vertex: how far it moved, mm at the final size
  SceneMesh developable;   // the paper pieces, divided by the scale so they sit on the other meshes
  std::vector<std::int32_t> pieceOfTriangle;
  // The piece borders of `developable` as line ends (x y z r g b, two per edge): edges with one triangle or
  // with triangles of two pieces. Made in the worker, so the page's thread only copies them to the GPU.
  std::vector<float> seamEnds;
  // The laid-out pieces as built: each vertex on the lantern (divided by the scale, like `developable`) and
  // where it is printed on its sheet (mm, y down), so the printed pattern can be drawn onto the lantern.
  SceneMesh paper;
  std::vector<float> paperSheetMm;       // x y per paper vertex
  std::vector<std::int32_t> paperSheet;  // 0-based sheet per paper vertex
  std::vector<std::int32_t> paperPieceStart;  // the first paper vertex of each laid-out piece, then the count
  std::vector<ScenePiece> pieces;
  // The flattened pieces packed in rows: per triangle 6 floats (x y of its corners, mm) and its piece.
  std::vector<float> flatTriangles;
  std::vector<std::int32_t> flatPiece;
  float flatWidthMm = 0, flatHeightMm = 0;
  // The pattern: per segment [sheet, kind, x1, y1, x2, y2] in mm on its sheet (y down).
  std::vector<float> patternSegments;
  std::vector<SceneLabel> labels;
};

// Builds the scene of a design (any stage it did not reach is left empty).
DesignScene sceneOfDesign(const Design& design);

// The piece borders of `mesh` (see DesignScene::seamEnds): edges sorted by their vertex pair, a run of equal
// pairs being one edge, a border when it has one triangle or triangles of two pieces.
std::vector<float> pieceBorderEnds(const SceneMesh& mesh, const std::vector<std::int32_t>& pieceOfTriangle);

std::vector<std::uint8_t> encodeScene(const DesignScene& scene);
Result<DesignScene> decodeScene(const std::vector<std::uint8_t>& bytes);

}  // namespace sky::web
