// The skylantern web app: a GLFW window on the page's canvas (WebGL2), Dear ImGui panels over a 3D view,
// driven by emscripten_set_main_loop. Start-up shows the built-in sample, then announces "ready" to the page.
#include <GLFW/glfw3.h>
#include <emscripten.h>
#include <emscripten/html5.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "app/app_state.h"
#include "app/page_host.h"
#include "app/panels.h"

namespace sky::app {

void showModel(AppState& state, ShownModel model) {
  state.renderer.upload(model.mesh);
  state.model = std::move(model);
  // A new model is seen from the usual three-quarter view; "Fit to view" later keeps the user's direction.
  const OrbitCamera fresh;
  state.camera.yaw = fresh.yaw;
  state.camera.pitch = fresh.pitch;
  state.fitPending = true;
}

namespace {

constexpr const char* kCanvas = "#canvas";
constexpr float kBaseFontPixels = 13.0f;

// The canvas is laid out by CSS; its framebuffer follows at the device pixel ratio, so lines stay sharp.
void matchCanvasToPage(AppState& state) {
  Surface& surface = state.surface;
  double cssWidth = 0.0;
  double cssHeight = 0.0;
  emscripten_get_element_css_size(kCanvas, &cssWidth, &cssHeight);
  surface.cssWidth = static_cast<float>(std::max(cssWidth, 1.0));
  surface.cssHeight = static_cast<float>(std::max(cssHeight, 1.0));
  surface.pixelRatio = static_cast<float>(std::max(emscripten_get_device_pixel_ratio(), 0.5));
  const int width = static_cast<int>(std::lround(surface.cssWidth * surface.pixelRatio));
  const int height = static_cast<int>(std::lround(surface.cssHeight * surface.pixelRatio));
  // Not glfwSetWindowSize: emscripten's GLFW takes a size equal to the screen's as a request for fullscreen.
  int currentWidth = 0;
  int currentHeight = 0;
  emscripten_get_canvas_element_size(kCanvas, &currentWidth, &currentHeight);
  if (currentWidth != width || currentHeight != height) emscripten_set_canvas_element_size(kCanvas, width, height);
  surface.framebufferWidth = width;
  surface.framebufferHeight = height;
}

// ImGui lays out in CSS pixels and rasterizes its font at the device resolution.
void matchFontToPixelRatio(Surface& surface) {
  if (surface.fontPixelRatio == surface.pixelRatio) return;
  ImGuiIO& io = ImGui::GetIO();
  io.Fonts->Clear();
  ImFontConfig config;
  config.SizePixels = std::round(kBaseFontPixels * surface.pixelRatio);
  io.Fonts->AddFontDefault(&config);
  io.FontGlobalScale = 1.0f / surface.pixelRatio;
  ImGui_ImplOpenGL3_DestroyFontsTexture();
  ImGui_ImplOpenGL3_CreateFontsTexture();
  surface.fontPixelRatio = surface.pixelRatio;
}

// GLFW on emscripten reports the cursor in canvas (framebuffer) pixels and keeps the window size it was
// created with; ImGui works in CSS pixels at the real canvas size.
void useCssPixelsInImGui(AppState& state) {
  const Surface& surface = state.surface;
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(surface.cssWidth, surface.cssHeight);
  io.DisplayFramebufferScale = ImVec2(surface.pixelRatio, surface.pixelRatio);
  if (io.MousePos.x != -FLT_MAX) io.MousePos = ImVec2(io.MousePos.x / surface.pixelRatio, io.MousePos.y / surface.pixelRatio);
  TouchPointer& touch = state.touchPointer;
  if (!touch.active) return;
  double cursorX = 0.0;
  double cursorY = 0.0;
  glfwGetCursorPos(state.window, &cursorX, &cursorY);
  if (cursorX != touch.cursorX || cursorY != touch.cursorY) {
    touch.active = false;  // a real mouse took over
    return;
  }
  io.MousePos = ImVec2(touch.x, touch.y);
}

void handleMouse(AppState& state) {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantCaptureMouse || state.touchPointer.active) return;  // touches move the camera in onTouch
  const bool panning = io.MouseDown[1] || io.MouseDown[2] || (io.MouseDown[0] && io.KeyShift);
  if (panning) {
    pan(state.camera, io.MouseDelta.x, io.MouseDelta.y, state.surface.cssHeight);
  } else if (io.MouseDown[0]) {
    orbit(state.camera, io.MouseDelta.x, io.MouseDelta.y);
  }
  if (io.MouseWheel != 0.0f) zoom(state.camera, std::pow(0.88f, io.MouseWheel));
}

bool overPanel(const PanelTrace& trace, float x, float y) {
  for (const auto& panel : trace.panels) {
    const auto rect = panel.find("rect");
    if (rect == panel.end()) continue;
    const float left = (*rect)[0].get<float>();
    const float top = (*rect)[1].get<float>();
    if (x >= left && y >= top && x <= left + (*rect)[2].get<float>() && y <= top + (*rect)[3].get<float>()) return true;
  }
  return false;
}

// The fingers still down, at most two: touchend lists the lifted finger too, marked as changed.
TouchGesture gestureOf(int eventType, const EmscriptenTouchEvent& event) {
  const bool lifting = eventType == EMSCRIPTEN_EVENT_TOUCHEND || eventType == EMSCRIPTEN_EVENT_TOUCHCANCEL;
  float x[2] = {};
  float y[2] = {};
  TouchGesture gesture;
  for (int index = 0; index < event.numTouches && gesture.fingers < 2; ++index) {
    const EmscriptenTouchPoint& point = event.touches[index];
    if (lifting && point.isChanged) continue;
    x[gesture.fingers] = static_cast<float>(point.targetX);
    y[gesture.fingers] = static_cast<float>(point.targetY);
    ++gesture.fingers;
  }
  if (gesture.fingers == 0) return gesture;
  gesture.centreX = gesture.fingers == 2 ? 0.5f * (x[0] + x[1]) : x[0];
  gesture.centreY = gesture.fingers == 2 ? 0.5f * (y[0] + y[1]) : y[0];
  gesture.spread = gesture.fingers == 2 ? std::hypot(x[1] - x[0], y[1] - y[0]) : 0.0f;
  return gesture;
}

EM_BOOL onTouch(int eventType, const EmscriptenTouchEvent* event, void* userData) {
  AppState& state = *static_cast<AppState*>(userData);
  const TouchGesture now = gestureOf(eventType, *event);
  const TouchGesture& before = state.touch;
  TouchPointer& pointer = state.touchPointer;
  if (before.fingers == 0 && now.fingers > 0) pointer.onPanel = overPanel(state.lastFrame, now.centreX, now.centreY);
  if (now.fingers > 0) {
    pointer.x = now.centreX;
    pointer.y = now.centreY;
  }
  pointer.active = true;
  glfwGetCursorPos(state.window, &pointer.cursorX, &pointer.cursorY);
  // A change in the number of fingers starts a new gesture rather than jumping by the difference.
  if (eventType == EMSCRIPTEN_EVENT_TOUCHMOVE && before.fingers == now.fingers && !pointer.onPanel) {
    if (now.fingers == 1) {
      orbit(state.camera, now.centreX - before.centreX, now.centreY - before.centreY);
    } else if (now.fingers == 2) {
      if (before.spread > 1.0f && now.spread > 1.0f) zoom(state.camera, before.spread / now.spread);
      pan(state.camera, now.centreX - before.centreX, now.centreY - before.centreY, state.surface.cssHeight);
    }
  }
  state.touch = now;
  return EM_TRUE;  // no page scroll, no pinch-zoom of the page, no emulated mouse events
}

// Emscripten 3.1.6's GLFW hands scroll callbacks the raw DOM deltas (down positive, in pixels or lines), so
// the wheel is read from the DOM event itself, where the unit is known, and given to ImGui in notches.
EM_BOOL onWheel(int eventType, const EmscriptenWheelEvent* event, void* userData) {
  auto notches = [mode = event->deltaMode](double delta) {
    if (mode == DOM_DELTA_PIXEL) return delta / 100.0;
    if (mode == DOM_DELTA_LINE) return delta / 3.0;
    return delta * 10.0;  // pages
  };
  ImGuiIO& io = ImGui::GetIO();
  io.MouseWheel -= static_cast<float>(notches(event->deltaY));
  io.MouseWheelH -= static_cast<float>(notches(event->deltaX));
  return EM_TRUE;
}

void ignoreGlfwScroll(GLFWwindow*, double, double) {}

void handlePanelRequests(AppState& state, const PanelRequests& requests) {
  if (requests.openFile) web::notifyPage("open-file");
  if (requests.fitView) state.fitPending = true;
  if (requests.saveReport && state.model) {
    const std::string text = state.model->reportJson.dump(2);
    web::offerDownload(web::ExportedFile{"report.json", "application/json", web::Bytes(text.begin(), text.end())});
  }
}

void frame(void* userData) {
  AppState& state = *static_cast<AppState*>(userData);
  glfwPollEvents();
  matchCanvasToPage(state);
  matchFontToPixelRatio(state.surface);

  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  useCssPixelsInImGui(state);
  ImGui::NewFrame();

  PanelRequests requests;
  PanelTrace trace;
  PanelColumn column;
  drawModelPanel(state.model, requests, column, trace);
  drawViewPanel(state.style, requests, column, trace);
  drawErrorBox(state.status, state.errorBoxOpen, trace);
  drawStatusLine(state.status, state.model, trace);
  state.lastFrame = std::move(trace);
  handleMouse(state);
  handlePanelRequests(state, requests);
  if (state.fitPending && state.model) {
    fitToView(state.camera, boundingBox(state.model->mesh), state.surface.cssWidth / state.surface.cssHeight);
    state.fitPending = false;
  }
  ImGui::Render();

  const Surface& surface = state.surface;
  glViewport(0, 0, surface.framebufferWidth, surface.framebufferHeight);
  const Eigen::Vector3f& background = state.style.backgroundColour;
  glClearColor(background.x(), background.y(), background.z(), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  state.renderer.draw(state.camera, surface.framebufferWidth, surface.framebufferHeight, state.style);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

  // After a frame with the sample drawn, or with the reason there is none.
  if (!state.readyAnnounced) {
    state.readyAnnounced = true;
    web::notifyPage(state.model ? "ready" : "error:" + state.status.error);
  }
}

}  // namespace
}  // namespace sky::app

int main() {
  using namespace sky::app;
  if (!glfwInit()) {
    emscripten_log(EM_LOG_ERROR, "skylantern: GLFW could not start");
    return 1;
  }
  glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_ES_API);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 0);
  // The state outlives main: the browser calls frame() after main returns.
  AppState* state = new AppState;
  state->window = glfwCreateWindow(1280, 800, "skylantern", nullptr, nullptr);
  if (!state->window) {
    sky::web::notifyPage("error:this browser offers no WebGL2, which the 3D view needs");
    return 1;
  }
  glfwMakeContextCurrent(state->window);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // no file system to keep window positions in
  ImGui::StyleColorsDark();
  ImGui::GetStyle().WindowRounding = 4.0f;
  // The browser owns the cursor: on the web, GLFW maps its cursor modes to pointer lock, which the app never wants.
  io.ConfigFlags |= ImGuiConfigFlags_NoMouseCursorChange;
  ImGui_ImplGlfw_InitForOpenGL(state->window, true);
  glfwSetScrollCallback(state->window, ignoreGlfwScroll);
  ImGui_ImplOpenGL3_Init("#version 300 es");

  std::string message;
  if (!state->renderer.create(message)) {
    sky::web::notifyPage("error:" + message);
    return 1;
  }
  sky::Result<ShownModel> sample = loadSample("classic");
  if (sample) {
    showModel(*state, std::move(*sample));
    state->status = JobStatus{"classic", Stage::Done, 1.0, {}};
  } else {
    state->status = JobStatus{"classic", Stage::Error, 0.0, sample.error().message};
    state->errorBoxOpen = true;
  }

  sky::web::setPageHost(new AppPageHost(*state));
  emscripten_set_wheel_callback(kCanvas, state, EM_TRUE, onWheel);
  emscripten_set_touchstart_callback(kCanvas, state, EM_TRUE, onTouch);
  emscripten_set_touchmove_callback(kCanvas, state, EM_TRUE, onTouch);
  emscripten_set_touchend_callback(kCanvas, state, EM_TRUE, onTouch);
  emscripten_set_touchcancel_callback(kCanvas, state, EM_TRUE, onTouch);
  emscripten_set_main_loop_arg(frame, state, 0, false);
  return 0;
}
