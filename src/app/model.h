// What the app shows: a model read from bytes (or generated as a sample), welded and checked by intake.
// In: a file name and its bytes (plus any files dropped with it), or a sample's name. Out: the intake mesh
// turned so its guessed up axis is +Z (the lantern frame's up), the intake report as the core computes it
// (core/io/read.h, core/intake.h, core/samples.h), and that report as the page's JSON.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "core/intake.h"
#include "core/mesh.h"
#include "core/result.h"
#include "wasm_bindings/page_api.h"

namespace sky::app {

struct ShownModel {
  std::string fileName;
  Mesh mesh;                // intake's mesh, rotated up-axis → +Z; counts and box as in the report
  IntakeReport report;      // in file units and axes
  nlohmann::json reportJson;  // toJson(report) plus "file": what skylantern.report() returns
};

// readModel + intake. Sidecars are looked up by the path the model names (sidecarPath: relative, decoded),
// then by its last part, so a .gltf that refers to "buffers/scene.bin" finds the scene.bin chosen with it.
Result<ShownModel> loadModel(const web::LoadRequest& request);

// A generated sample (core/samples.h), run through intake like any file so the panel reads the same.
Result<ShownModel> loadSample(const std::string& name);

}  // namespace sky::app
