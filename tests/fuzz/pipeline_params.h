// What the pipeline fuzz target does with one input, shared with the regression test
// (tests/fuzz_regressions_test.cpp), so a found input is replayed exactly: the parameters come from the
// first byte, the model from the rest.
// The work per input is kept small so the fuzzer can afford hundreds of designs a minute under ASan and
// coverage, without skipping a stage: a working resolution of 120 triangles, a coarse tolerance (20 or 40 mm)
// and a fixed 250 mm height. The optimal size is reached only in a second run (bit 6), and only when it is at
// most 1 m tall: a flat shape's optimum can be 8 m (70 pieces on 45 sheets, 2 s natively, 30 s in the fuzz
// build), physics allows up to 20 m, and a bigger lantern runs no code a smaller one does not.
// Bits: 0-1 the up axis, 2-4 the cut height (0: auto, else 5%, 10%, ... 35%), 5 the tolerance, 6 the second
// run at the optimal size with light materials, 7 bands instead of the automatic strip choice.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/params.h"
#include "core/pipeline.h"

namespace skyfuzz {

// Inputs with more triangles are skipped by the fuzz target: reading, welding and decimating them costs
// seconds under ASan and finds nothing the reader targets do not.
constexpr std::size_t kMaximumPipelineTriangles = 2000;
// The tallest optimal size the second run designs.
constexpr double kMaximumOptimalHeightM = 1.0;

inline sky::DesignParams pipelineParams(std::uint8_t choice) {
  sky::DesignParams params;
  params.prepare.targetTriangles = 120;
  static const char* const axes[] = {"auto", "+z", "+y", "-x"};
  params.prepare.up = axes[choice & 3];
  if (const int cut = (choice >> 2) & 7) params.cut.heightFraction = 0.05 * cut;
  params.toleranceMm = (choice & 0x20) ? 40 : 20;
  params.heightMm = 250;
  if (choice & 0x40) {
    // Light paper and a small fuel cell: most small closed shapes then fly below 1 m.
    params.materials.paperGsm = 8;
    params.materials.fuelG = 5;
  }
  if (choice & 0x80) params.strips = "bands";
  return params;
}

// The height physics picks when none is fixed (physics.cpp analyseFlight: the optimum, moved to the middle of
// the heat balance's range when outside it; 1 m when nothing buildable flies), bounded above by both choices.
inline double automaticHeightBound(const sky::Flight& flight) {
  const double height = flight.unitShape.height;
  if (!flight.optimalScale || !(*flight.optimalScale > 0) || *flight.optimalScale * height > 20) return 1.0;
  double bound = *flight.optimalScale * height;
  if (flight.flyableHeightRangeM)
    bound = std::max(bound, 0.5 * (flight.flyableHeightRangeM->first + flight.flyableHeightRangeM->second));
  return bound;
}

// The output files made of every fuzzed design: the cheap ones (a few ms natively). pattern.json and the SVG
// take 20 ms each and the PDF 60 ms on a 14-piece design, as much as the design itself.
inline const std::vector<std::string>& fuzzedFileNames() {
  static const std::vector<std::string> names = {"report.json", "optimized.obj", "lantern.obj", "pattern.dxf"};
  return names;
}

// One fuzz input through the pipeline: the design at 250 mm, then (bit 6) the same Pipeline again without the
// fixed height, as the app re-runs after one change (the stages up to the fairing come from its cache); then
// the files of fuzzedFileNames. Returns the last run's result, or the first file's error.
inline sky::Result<std::shared_ptr<const sky::Design>> designForFuzzing(std::uint8_t choice,
                                                                        std::vector<std::uint8_t> model) {
  sky::DesignParams params = pipelineParams(choice);
  sky::Pipeline pipeline;
  pipeline.setModel("fuzz.obj", std::move(model));
  auto design = pipeline.run(params);
  if (design && (choice & 0x40) && automaticHeightBound(design.value()->flight) <= kMaximumOptimalHeightM) {
    params.heightMm.reset();
    design = pipeline.run(params);
  }
  if (!design) return design;
  for (const std::string& name : fuzzedFileNames()) {
    auto file = sky::designFile(*design.value(), name);
    if (!file) return file.error();
  }
  return design;
}

}  // namespace skyfuzz
