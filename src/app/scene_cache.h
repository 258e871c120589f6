// The 3D view's picture, kept between frames. In: what the picture depends on (a SceneKey: the camera, the
// canvas size, what is shown and how) and, when that changed, the drawing of the scene into the cache's
// framebuffer. Out: the picture copied onto the canvas under the panels by one textured triangle, all of it
// or the rectangles that changed (panel_damage.h). A software renderer (SwiftShader) shades every pixel of the
// scene again in each frame that draws it (~100 ms for the lantern at 1366 x 768 on two cores), so a frame
// that changes only the panels — a progress bar while the worker designs, a hover over a button — costs a
// copy of the kept picture under what changed instead. While the camera moves, and in the frame that brings a new
// design in place of one on screen, the scene is drawn at half the resolution (a quarter of the pixels) and
// scaled up; the frame after draws it sharp. The cache is made once the first design is on screen and the
// page rests (its storage and programs cost the GPU process ~0.2 s, which would delay the first lantern);
// until then the scene is drawn straight onto the canvas in every frame.
#pragma once
#include <GLES3/gl3.h>

#include <string>
#include <vector>

namespace sky::app {

// A rectangle of the canvas in framebuffer pixels, as GL takes it (origin at the lower left).
struct PixelBox {
  int x = 0, y = 0, width = 0, height = 0;
};

// Draws onto the canvas (the default framebuffer) over its whole `width` × `height`, only within `box` when
// given (the scissor test on), everywhere otherwise.
void bindCanvas(int width, int height, const PixelBox* box);

// What one picture of the scene depends on, as numbers: equal keys give the same picture.
struct SceneKey {
  std::vector<double> values;
  bool operator==(const SceneKey& other) const { return values == other.values; }
  bool operator!=(const SceneKey& other) const { return !(*this == other); }
};

class SceneCache {
 public:
  SceneCache() = default;
  SceneCache(const SceneCache&) = delete;
  SceneCache& operator=(const SceneCache&) = delete;
  ~SceneCache();

  // The copy program, drawn once at one pixel of the framebuffer bound with either filter, so that a software
  // renderer compiles its code then and not in the first frame that copies a picture. False with the log in
  // `message` on refusal.
  bool prepare(std::string& message);
  // The framebuffer (a colour texture and a depth buffer) at the canvas size, and the program unless
  // prepared (its warm-up pixel drawn into the new picture, which is cleared before it is drawn: the canvas
  // keeps its pixels, so nothing is drawn on it); false with the reason in `message` when the context
  // refuses them.
  bool create(int width, int height, std::string& message);
  // Binds the framebuffer at a one-pixel viewport, for the renderers' warm-ups (its picture is drawn after).
  void bindForWarmUp() const;
  bool created() const { return framebuffer_ != 0; }
  // The picture kept is that of `key`, drawn at `scale` of a width x height canvas.
  bool holds(const SceneKey& key, float scale, int width, int height) const;
  bool hasPicture() const { return hasPicture_; }
  // The picture kept was drawn at less than full resolution.
  bool coarse() const { return drawnScale_ < 1.0f; }
  // The picture kept is that of `key` at some resolution (the camera and the content have not changed).
  bool sameScene(const SceneKey& key) const { return hasPicture_ && key == key_; }
  // Binds the framebuffer to draw a new picture at `scale` of a width x height canvas (resized when the
  // canvas was), cleared to `background`; the viewport is set, and drawWidth x drawHeight is the size drawn.
  void beginPicture(int width, int height, float scale, const float background[3], int& drawWidth, int& drawHeight);
  // The picture drawn since beginPicture is that of `key`; the canvas's framebuffer is bound again.
  void endPicture(const SceneKey& key);
  // Copies the kept picture onto the canvas's framebuffer, scaled to width x height: all of it, or only the
  // part inside `box` (where the panels changed, see panel_damage.h).
  void present(int width, int height, const PixelBox* box = nullptr) const;

 private:
  void allocate(int width, int height);

  GLuint copyProgram_ = 0;
  GLuint copyVertexArray_ = 0;
  GLint extentLocation_ = -1;
  GLuint framebuffer_ = 0;
  GLuint colour_ = 0;
  GLuint depth_ = 0;
  int width_ = 0, height_ = 0;           // the storage
  int drawnWidth_ = 0, drawnHeight_ = 0;  // the part of it the picture fills
  float drawnScale_ = 1.0f;
  int canvasWidth_ = 0, canvasHeight_ = 0;
  SceneKey key_;
  bool hasPicture_ = false;
};

}  // namespace sky::app
