// The ImGui panels. Each draws a value the app already holds and returns whether the user changed it;
// later stages add one function each (Cut, Shape, Pieces, Flight, Pattern, Export) drawing the core's
// <Stage>Params in place, and the main loop re-runs the pipeline when one returns true.
#pragma once
#include "app/app_state.h"

namespace sky::app {

// What the page's "Open model" and the panels' buttons ask the main loop to do.
struct PanelRequests {
  bool openFile = false;
  bool fitView = false;
  bool saveReport = false;
};

// The stage panels stack in a column down the left edge, each as tall as its content; collapsing one
// moves the ones below it up.
struct PanelColumn {
  float left = 10.0f;
  float nextTop = 10.0f;
  float width = 300.0f;
};

// "Model": the intake report of the model shown (read only: file, format, counts, topology, up, box).
void drawModelPanel(const std::optional<ShownModel>& model, PanelRequests& requests, PanelColumn& column,
                    PanelTrace& trace);
// "View": how the 3D view draws; true when a style changed.
bool drawViewPanel(ViewStyle& style, PanelRequests& requests, PanelColumn& column, PanelTrace& trace);
// The status line along the bottom: the job's stage and file.
void drawStatusLine(const JobStatus& status, const std::optional<ShownModel>& model, PanelTrace& trace);
// A load error in words, until dismissed; the previous model stays on screen behind it.
void drawErrorBox(const JobStatus& status, bool& open, PanelTrace& trace);

}  // namespace sky::app
