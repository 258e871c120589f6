// What the panels changed on the canvas since the frame last shown. In: ImGui's draw data of this frame
// (each window's draw list). Out: the rectangles of the canvas to draw again — the windows whose draw lists
// differ from those on screen, where they are now and where they were — or "all of it". The canvas keeps
// its pixels between frames (preserveDrawingBuffer), so a frame that changes a progress bar or a button's
// hover draws that window's rectangle again (the 3D view's picture under it, then the panels clipped to it)
// instead of the whole canvas, which a software renderer (SwiftShader) would shade again pixel by pixel and
// the browser then reads back. A frame in which nothing changed draws nothing at all.
#pragma once
#include <imgui.h>

#include <cstdint>
#include <vector>

namespace sky::app {

// A rectangle of the canvas in ImGui's display coordinates (CSS pixels, y down).
struct CanvasRect {
  float left = 0, top = 0, right = 0, bottom = 0;
  bool empty() const { return right <= left || bottom <= top; }
  float area() const { return empty() ? 0.0f : (right - left) * (bottom - top); }
};

class PanelDamage {
 public:
  // The rectangles where this frame's draw lists differ from those last shown (merged where they overlap),
  // or `whole` set when the canvas must be drawn entire (a window changed its place in the stacking order,
  // or the changes cover most of it).
  struct Damage {
    bool whole = false;
    std::vector<CanvasRect> rects;
  };
  // `alsoChanged`: other parts of the canvas to draw again (where the 3D view's picture changed), merged
  // with the windows' changes.
  Damage compare(const ImDrawData& data, const std::vector<CanvasRect>& alsoChanged = {}) const;
  // This frame's draw lists are what the canvas shows now.
  void shown(const ImDrawData& data);
  // The canvas no longer shows what was remembered (it was resized, or drawn without the panels).
  void forget() {
    shown_.clear();
    known_ = false;
  }

 private:
  struct ListOnScreen {
    const ImDrawList* list = nullptr;
    std::uint64_t signature = 0;
    CanvasRect bounds;
  };
  static ListOnScreen describe(const ImDrawList& list);
  std::vector<ListOnScreen> shown_;
  // shown_ is what the canvas shows (possibly no window at all: ImGui hides an auto-sized window in its first
  // frame, so the first frame shows only the 3D view, and the panels then need only their own rectangles).
  bool known_ = false;
};

// Draws the draw data clipped to `rects` (display coordinates, not overlapping) in one pass: each command is
// drawn once per rectangle, its clip narrowed to it, and the data is left as ImGui made it. One pass, since
// each pass of the backend uploads the vertices again and asks the context for its state.
void renderDrawDataIn(ImDrawData& data, const std::vector<CanvasRect>& rects);

}  // namespace sky::app
