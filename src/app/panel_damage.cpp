// What the panels changed on the canvas (see panel_damage.h).
#include "app/panel_damage.h"

#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <cfloat>
#include <cstring>

namespace sky::app {
namespace {

// FNV-1a over raw bytes: a changed vertex, colour, index or command changes it.
std::uint64_t mix(std::uint64_t hash, const void* bytes, std::size_t size) {
  const auto* byte = static_cast<const unsigned char*>(bytes);
  for (std::size_t i = 0; i < size; ++i) hash = (hash ^ byte[i]) * 1099511628211ull;
  return hash;
}

CanvasRect unite(const CanvasRect& a, const CanvasRect& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.left, b.left), std::min(a.top, b.top), std::max(a.right, b.right), std::max(a.bottom, b.bottom)};
}

CanvasRect intersect(const CanvasRect& a, const CanvasRect& b) {
  return {std::max(a.left, b.left), std::max(a.top, b.top), std::min(a.right, b.right), std::min(a.bottom, b.bottom)};
}

bool overlap(const CanvasRect& a, const CanvasRect& b) { return !intersect(a, b).empty(); }

// Changes on several windows at once (a progress bar and the button beside it) merge while the union of two
// is not much larger than both: a few rectangles, each drawn with the picture under it.
void addMerged(std::vector<CanvasRect>& rects, CanvasRect rect) {
  if (rect.empty()) return;
  bool merged = true;
  while (merged) {
    merged = false;
    for (std::size_t i = 0; i < rects.size(); ++i) {
      const CanvasRect united = unite(rects[i], rect);
      // Near ones too: each is drawn a pixel or two wider (app.cpp), and the panels must not be drawn twice
      // where two meet.
      const CanvasRect wider{rect.left - 3.0f, rect.top - 3.0f, rect.right + 3.0f, rect.bottom + 3.0f};
      if (overlap(rects[i], wider) || united.area() <= 1.5f * (rects[i].area() + rect.area())) {
        rect = united;
        rects.erase(rects.begin() + static_cast<std::ptrdiff_t>(i));
        merged = true;
        break;
      }
    }
  }
  rects.push_back(rect);
}

}  // namespace

PanelDamage::ListOnScreen PanelDamage::describe(const ImDrawList& list) {
  ListOnScreen described;
  described.list = &list;
  std::uint64_t hash = 1469598103934665603ull;
  hash = mix(hash, list.VtxBuffer.Data, static_cast<std::size_t>(list.VtxBuffer.Size) * sizeof(ImDrawVert));
  hash = mix(hash, list.IdxBuffer.Data, static_cast<std::size_t>(list.IdxBuffer.Size) * sizeof(ImDrawIdx));
  CanvasRect clip;
  for (const ImDrawCmd& command : list.CmdBuffer) {
    if (command.UserCallback) hash = mix(hash, &command.UserCallback, sizeof command.UserCallback);
    hash = mix(hash, &command.ClipRect, sizeof command.ClipRect);
    hash = mix(hash, &command.TextureId, sizeof command.TextureId);
    hash = mix(hash, &command.VtxOffset, sizeof command.VtxOffset);
    hash = mix(hash, &command.IdxOffset, sizeof command.IdxOffset);
    hash = mix(hash, &command.ElemCount, sizeof command.ElemCount);
    if (command.ElemCount > 0)
      clip = unite(clip, {command.ClipRect.x, command.ClipRect.y, command.ClipRect.z, command.ClipRect.w});
  }
  described.signature = hash;
  // What the list can touch: its vertices' extent (a pixel wider, for antialiased edges) within its clips.
  CanvasRect extent{FLT_MAX, FLT_MAX, -FLT_MAX, -FLT_MAX};
  for (const ImDrawVert& vertex : list.VtxBuffer) {
    extent.left = std::min(extent.left, vertex.pos.x - 1.0f);
    extent.top = std::min(extent.top, vertex.pos.y - 1.0f);
    extent.right = std::max(extent.right, vertex.pos.x + 1.0f);
    extent.bottom = std::max(extent.bottom, vertex.pos.y + 1.0f);
  }
  described.bounds = extent.empty() || clip.empty() ? CanvasRect{} : intersect(extent, clip);
  return described;
}

PanelDamage::Damage PanelDamage::compare(const ImDrawData& data, const std::vector<CanvasRect>& alsoChanged) const {
  Damage damage;
  if (!known_) {
    damage.whole = true;
    return damage;
  }
  std::vector<ListOnScreen> now;
  now.reserve(static_cast<std::size_t>(data.CmdListsCount));
  for (int index = 0; index < data.CmdListsCount; ++index) now.push_back(describe(*data.CmdLists[index]));
  // The windows on screen before and now, in stacking order: one that moved before another covers it
  // differently wherever they overlap, which is simplest drawn whole (a click that raises a window).
  std::vector<const ImDrawList*> stillShown;
  for (const ListOnScreen& before : shown_)
    for (const ListOnScreen& current : now)
      if (current.list == before.list) stillShown.push_back(before.list);
  std::size_t next = 0;
  for (const ListOnScreen& current : now) {
    if (next < stillShown.size() && current.list == stillShown[next]) {
      ++next;
    } else if (std::find(stillShown.begin(), stillShown.end(), current.list) != stillShown.end()) {
      damage.whole = true;
      return damage;
    }
  }
  for (const ListOnScreen& current : now) {
    const auto before = std::find_if(shown_.begin(), shown_.end(),
                                     [&](const ListOnScreen& old) { return old.list == current.list; });
    if (before == shown_.end()) {
      addMerged(damage.rects, current.bounds);
    } else if (before->signature != current.signature) {
      addMerged(damage.rects, current.bounds);
      addMerged(damage.rects, before->bounds);
    }
  }
  for (const CanvasRect& rect : alsoChanged) addMerged(damage.rects, rect);
  for (const ListOnScreen& before : shown_) {
    const bool gone = std::none_of(now.begin(), now.end(), [&](const ListOnScreen& current) { return current.list == before.list; });
    if (gone) addMerged(damage.rects, before.bounds);
  }
  const CanvasRect canvas{data.DisplayPos.x, data.DisplayPos.y, data.DisplayPos.x + data.DisplaySize.x,
                          data.DisplayPos.y + data.DisplaySize.y};
  float area = 0;
  for (CanvasRect& rect : damage.rects) {
    rect = intersect(rect, canvas);
    area += rect.area();
  }
  damage.rects.erase(std::remove_if(damage.rects.begin(), damage.rects.end(), [](const CanvasRect& rect) { return rect.empty(); }),
                     damage.rects.end());
  // Past half the canvas, or many separate places, one whole frame costs less than the parts.
  if (area > 0.5f * canvas.area() || damage.rects.size() > 8) {
    damage.whole = true;
    damage.rects.clear();
  }
  return damage;
}

void PanelDamage::shown(const ImDrawData& data) {
  shown_.clear();
  known_ = true;
  for (int index = 0; index < data.CmdListsCount; ++index) shown_.push_back(describe(*data.CmdLists[index]));
}

void renderDrawDataIn(ImDrawData& data, const std::vector<CanvasRect>& rects) {
  std::vector<ImVector<ImDrawCmd>> original(static_cast<std::size_t>(data.CmdListsCount));
  for (int index = 0; index < data.CmdListsCount; ++index) {
    ImDrawList& list = *data.CmdLists[index];
    original[static_cast<std::size_t>(index)].swap(list.CmdBuffer);
    for (const CanvasRect& rect : rects)
      for (const ImDrawCmd& command : original[static_cast<std::size_t>(index)]) {
        const CanvasRect clipped =
            intersect({command.ClipRect.x, command.ClipRect.y, command.ClipRect.z, command.ClipRect.w}, rect);
        if (clipped.empty() && !command.UserCallback) continue;
        ImDrawCmd narrowed = command;
        narrowed.ClipRect = ImVec4(clipped.left, clipped.top, clipped.right, clipped.bottom);
        list.CmdBuffer.push_back(narrowed);
      }
  }
  ImGui_ImplOpenGL3_RenderDrawData(&data);
  for (int index = 0; index < data.CmdListsCount; ++index) data.CmdLists[index]->CmdBuffer.swap(original[static_cast<std::size_t>(index)]);
}

}  // namespace sky::app
