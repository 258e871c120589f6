// Everything the running app holds, in one struct: the model shown, where the current job stands, the view.
// The parameters of each stage will live here as the core's own <Stage>Params structs, which the panels edit
// in place (immediate mode: no copy of UI state beside them).
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "app/model.h"
#include "app/viewer.h"

struct GLFWwindow;

namespace sky::app {

enum class Stage { Idle, Loading, Done, Error };

// What the page reads through skylantern.state(); `file` is the file of the latest job, which is not the
// model shown when that job failed (a failed load keeps the previous model).
struct JobStatus {
  std::string file;
  Stage stage = Stage::Idle;
  double progress = 0.0;
  std::string error;
};

// The touch gesture in progress: one finger orbits, two pinch to zoom and move together to pan.
struct TouchGesture {
  int fingers = 0;
  float centreX = 0.0f;
  float centreY = 0.0f;
  float spread = 0.0f;
};

// Where the last touch was, for ImGui: emscripten's GLFW presses its mouse button on a touch but leaves the
// cursor where the mouse last was, so taps on the panels would land elsewhere. Active until the mouse moves.
struct TouchPointer {
  bool active = false;
  bool onPanel = false;  // the gesture began on a panel: it drives the panel, not the camera
  float x = 0.0f;        // CSS pixels
  float y = 0.0f;
  double cursorX = 0.0;  // GLFW's cursor when the touch happened
  double cursorY = 0.0;
};

// The canvas in CSS pixels and in device pixels (the framebuffer), for a sharp picture on high-DPI screens.
struct Surface {
  float cssWidth = 0.0f;
  float cssHeight = 0.0f;
  float pixelRatio = 1.0f;
  int framebufferWidth = 0;
  int framebufferHeight = 0;
  float fontPixelRatio = 0.0f;  // the ratio the font atlas was built for
};

// What the panels drew in the last frame: each panel's rectangle (CSS pixels), its buttons' rectangles and
// the text of its rows, as {"Model": {"rect": [x, y, width, height], "widgets": {"Save report": [x, y, w, h]},
// "rows": {"vertices": "3362", …}}, …}. ImGui draws into the
// canvas, so this is how the page (and the browser tests) can read what a person sees and where.
struct PanelTrace {
  nlohmann::json panels = nlohmann::json::object();
};

struct AppState {
  GLFWwindow* window = nullptr;
  std::optional<ShownModel> model;
  JobStatus status;
  OrbitCamera camera;
  ViewStyle style;
  MeshRenderer renderer;
  Surface surface;
  PanelTrace lastFrame;
  TouchGesture touch;
  TouchPointer touchPointer;
  bool errorBoxOpen = false;
  bool fitPending = false;       // frame the model on the next frame, once the canvas size is known
  bool readyAnnounced = false;   // the page's skylantern.ready resolves after the first frame with a model
};

// Shows a freshly loaded model: uploads it and frames it. The previous model stays until this is called.
void showModel(AppState& state, ShownModel model);

}  // namespace sky::app
