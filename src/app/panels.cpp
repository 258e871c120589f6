// The ImGui panels (see panels.h).
#include "app/panels.h"

#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <cstdio>

namespace sky::app {
namespace {

using nlohmann::json;

const ImVec4 kErrorColour(1.0f, 0.45f, 0.4f, 1.0f);
const ImVec4 kWarningColour(1.0f, 0.8f, 0.4f, 1.0f);

std::string yesNo(bool value) { return value ? "yes" : "no"; }

std::string describeBox(const BoundingBox& box) {
  const Vec3 size = box.extent();
  char text[96];
  std::snprintf(text, sizeof text, "%.4g x %.4g x %.4g", size.x(), size.y(), size.z());
  return text;
}

// Records the window ImGui is drawing now (call between Begin and End).
json& traceWindow(PanelTrace& trace, const char* name) {
  const ImVec2 position = ImGui::GetWindowPos();
  const ImVec2 size = ImGui::GetWindowSize();
  json& entry = trace.panels[name];
  entry["rect"] = {position.x, position.y, size.x, size.y};
  entry["widgets"] = json::object();
  entry["rows"] = json::object();
  return entry["rows"];
}

// Records where the widget just drawn is, by its label, so a test can press it as a person would.
bool traced(PanelTrace& trace, const char* panel, const char* label, bool pressed) {
  const ImVec2 low = ImGui::GetItemRectMin();
  const ImVec2 high = ImGui::GetItemRectMax();
  trace.panels[panel]["widgets"][label] = {low.x, low.y, high.x - low.x, high.y - low.y};
  return pressed;
}

void row(json& rows, const char* label, const std::string& value) {
  ImGui::TableNextRow();
  ImGui::TableNextColumn();
  ImGui::TextDisabled("%s", label);
  ImGui::TableNextColumn();
  ImGui::TextWrapped("%s", value.c_str());
  rows[label] = value;
}

// Begin/End of a panel in the column; End moves the column below it.
bool beginColumnPanel(const char* name, const PanelColumn& column) {
  ImGui::SetNextWindowPos(ImVec2(column.left, column.nextTop), ImGuiCond_Always);
  ImGui::SetNextWindowSizeConstraints(ImVec2(column.width, 0.0f), ImVec2(column.width, FLT_MAX));
  return ImGui::Begin(name, nullptr, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove);
}

void endColumnPanel(PanelColumn& column) {
  column.nextTop = ImGui::GetWindowPos().y + ImGui::GetWindowSize().y + 8.0f;
  ImGui::End();
}

}  // namespace

void drawModelPanel(const std::optional<ShownModel>& model, PanelRequests& requests, PanelColumn& column,
                    PanelTrace& trace) {
  if (!beginColumnPanel("Model", column)) {
    endColumnPanel(column);
    return;
  }
  json& rows = traceWindow(trace, "Model");
  if (traced(trace, "Model", "Open model...", ImGui::Button("Open model..."))) requests.openFile = true;
  ImGui::SameLine();
  ImGui::BeginDisabled(!model);
  if (traced(trace, "Model", "Save report", ImGui::Button("Save report"))) requests.saveReport = true;
  ImGui::EndDisabled();
  if (!model) {
    ImGui::TextWrapped("No model yet: open a glTF, GLB, OBJ, STL, PLY or OFF file, or drop one here.");
    endColumnPanel(column);
    return;
  }
  const IntakeReport& report = model->report;
  if (ImGui::BeginTable("report", 2, ImGuiTableFlags_SizingStretchProp)) {
    row(rows, "file", model->fileName);
    row(rows, "format", report.format);
    row(rows, "vertices", std::to_string(report.vertices));
    row(rows, "triangles", std::to_string(report.triangles));
    row(rows, "components", std::to_string(report.components));
    row(rows, "closed", yesNo(report.closed));
    row(rows, "manifold", yesNo(report.manifold));
    row(rows, "genus", report.genus >= 0 ? std::to_string(report.genus) : "- (not closed)");
    row(rows, "boundary loops", std::to_string(report.boundaryLoops));
    row(rows, "up guess", report.upGuess);
    row(rows, "bounding box", describeBox(report.box));
    ImGui::EndTable();
  }
  for (const std::string& warning : report.warnings) {
    ImGui::PushStyleColor(ImGuiCol_Text, kWarningColour);
    ImGui::TextWrapped("%s", warning.c_str());
    ImGui::PopStyleColor();
  }
  if (!report.warnings.empty()) rows["warnings"] = report.warnings;
  endColumnPanel(column);
}

bool drawViewPanel(ViewStyle& style, PanelRequests& requests, PanelColumn& column, PanelTrace& trace) {
  bool changed = false;
  if (beginColumnPanel("View", column)) {
    json& rows = traceWindow(trace, "View");
    changed |= traced(trace, "View", "Edges", ImGui::Checkbox("Edges", &style.showEdges));
    ImGui::SameLine();
    changed |= ImGui::ColorEdit3("Paper", style.paperColour.data(), ImGuiColorEditFlags_NoInputs);
    ImGui::SameLine();
    if (traced(trace, "View", "Fit to view", ImGui::Button("Fit to view"))) requests.fitView = true;
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyle().Colors[ImGuiCol_TextDisabled]);
    ImGui::TextWrapped("drag: orbit, right- or shift-drag: pan, wheel: zoom; touch: one finger orbits, two pinch");
    ImGui::PopStyleColor();
    rows["edges"] = style.showEdges ? "yes" : "no";
  }
  endColumnPanel(column);
  return changed;
}

void drawStatusLine(const JobStatus& status, const std::optional<ShownModel>& model, PanelTrace& trace) {
  const ImGuiViewport* viewport = ImGui::GetMainViewport();
  const float height = ImGui::GetFrameHeightWithSpacing();
  ImGui::SetNextWindowPos(ImVec2(viewport->WorkPos.x, viewport->WorkPos.y + viewport->WorkSize.y - height));
  ImGui::SetNextWindowSize(ImVec2(viewport->WorkSize.x, height));
  ImGui::SetNextWindowBgAlpha(0.55f);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                                 ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing |
                                 ImGuiWindowFlags_NoBringToFrontOnFocus;
  if (ImGui::Begin("##status", nullptr, flags)) {
    std::string line;
    switch (status.stage) {
      case Stage::Idle: line = "Ready."; break;
      case Stage::Loading: line = "Loading " + status.file + " ..."; break;
      case Stage::Done:
        if (model) {
          line = "Showing " + model->fileName + ": " + std::to_string(model->mesh.vertexCount()) + " vertices, " +
                 std::to_string(model->mesh.triangleCount()) + " triangles.";
        }
        break;
      case Stage::Error:
        line = "Could not load " + status.file + (model ? "; still showing " + model->fileName + "." : ".");
        break;
    }
    if (status.stage == Stage::Error) {
      ImGui::TextColored(kErrorColour, "%s", line.c_str());
    } else {
      ImGui::TextUnformatted(line.c_str());
    }
    traceWindow(trace, "Status")["line"] = line;
  }
  ImGui::End();
}

void drawErrorBox(const JobStatus& status, bool& open, PanelTrace& trace) {
  if (!open || status.error.empty()) return;
  const ImGuiViewport* viewport = ImGui::GetMainViewport();
  const float width = std::min(440.0f, viewport->WorkSize.x - 20.0f);
  ImGui::SetNextWindowPos(ImVec2(viewport->WorkPos.x + 0.5f * viewport->WorkSize.x, viewport->WorkPos.y + 10.0f),
                          ImGuiCond_Always, ImVec2(0.5f, 0.0f));
  ImGui::SetNextWindowSize(ImVec2(width, 0));
  ImGui::PushStyleColor(ImGuiCol_Border, kErrorColour);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowBorderSize, 2.0f);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings |
                                 ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove;
  if (ImGui::Begin("Error", nullptr, flags)) {
    json& rows = traceWindow(trace, "Error");
    ImGui::TextColored(kErrorColour, "Could not load %s", status.file.c_str());
    ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + width - 2.0f * ImGui::GetStyle().WindowPadding.x);
    ImGui::TextUnformatted(status.error.c_str());
    ImGui::PopTextWrapPos();
    if (traced(trace, "Error", "Dismiss", ImGui::Button("Dismiss"))) open = false;
    rows["file"] = status.file;
    rows["message"] = status.error;
  }
  ImGui::End();
  ImGui::PopStyleVar();
  ImGui::PopStyleColor();
}

}  // namespace sky::app
