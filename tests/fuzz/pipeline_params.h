// The design parameters of the pipeline fuzz target, chosen by an input's first byte; the regression test
// (tests/fuzz_regressions_test.cpp) replays a found input with the same function, so the two cannot drift.
// The work per input is kept small so the fuzzer can afford hundreds of designs a minute under ASan and
// coverage, without skipping a stage: a working resolution of 120 triangles, a coarse tolerance (20 or 40 mm),
// and, unless bit 6 asks for the optimal size, a fixed 250 mm height (the optimal size of a small closed shape
// is about 1.5 m: 50 pieces on 30 sheets at 8 mm, most of the time spent packing them, through no code the
// smaller lantern does not reach too). Bits: 0-1 the up axis, 2-4 the cut height (0: auto, else 5%, 10%, ... 35%), 5 the tolerance,
// 6 the optimal size on a 1 m sheet, 7 bands instead of the automatic strip choice.
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/params.h"

namespace skyfuzz {

// Inputs with more triangles are skipped by the fuzz target: reading, welding and decimating them costs
// seconds under ASan and finds nothing the reader targets do not.
constexpr std::size_t kMaximumPipelineTriangles = 2000;

inline sky::DesignParams pipelineParams(std::uint8_t choice) {
  sky::DesignParams params;
  params.prepare.targetTriangles = 120;
  static const char* const axes[] = {"auto", "+z", "+y", "-x"};
  params.prepare.up = axes[choice & 3];
  if (const int cut = (choice >> 2) & 7) params.cut.heightFraction = 0.05 * cut;
  params.toleranceMm = (choice & 0x20) ? 40 : 20;
  if (choice & 0x40) {
    params.sheet = sky::PaperSize{"1000x1000", 1000, 1000};
  } else {
    params.heightMm = 250;
  }
  if (choice & 0x80) params.strips = "bands";
  return params;
}

}  // namespace skyfuzz
