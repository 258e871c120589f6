// The design on screen: the scene the worker made (wasm_bindings/design_scene.h, with the seam lines of the
// pieces made there too), its report, and what the views derive from it — the colours of pieces and
// distances, picking.
// In: the scene bytes and the report JSON text from the page. Out: a ShownDesign, or an error in words.
#pragma once
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/result.h"
#include "wasm_bindings/design_scene.h"

namespace sky::app {

struct ShownDesign {
  std::string fileName;
  web::DesignScene scene;
  nlohmann::json report;       // what skylantern.report() returns
  std::vector<float> seamEnds; // LineRenderer ends (x y z r g b) along every piece border of `developable` (the worker's)
  Eigen::Vector3f boxMin = Eigen::Vector3f::Zero(), boxMax = Eigen::Vector3f::Ones();  // of the input mesh
};

Result<ShownDesign> shownDesign(std::vector<std::uint8_t> sceneBytes, const std::string& reportJson);

// A colour per piece, far apart for neighbouring ids (golden-ratio hues), never the background's.
Eigen::Vector3f pieceColour(int piece);
// Distance t in [0, 1] to a blue → yellow → red ramp (the Shape view and its legend).
Eigen::Vector3f distanceColour(float t);

// The piece hit first by the ray from `origin` along `direction` (lantern frame), or -1.
int pickPiece(const ShownDesign& design, const Eigen::Vector3f& origin, const Eigen::Vector3f& direction);

}  // namespace sky::app
