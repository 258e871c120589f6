// PDF export: the pages to print, vector only, at their exact size, after an assembly guide page.
// In: a Pattern and the GuideInfo (what the guide page says about the frame, the flight and the build
// order, passed in so this file does not depend on the physics). Out: the PDF bytes. The guide page shows a
// line drawing of the lantern's pieces in 3D (an axonometric view, far pieces in grey), the build order, the
// frame specification, the flight analysis in plain words and the safety notes; then come the pattern
// pages (direct or tiled), each with its number, the model's name and a 50 mm scale bar. Written with
// libharu (sky::hpdf: Debian's libhpdf natively, compiled from source for the web), Helvetica text.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/layout.h"
#include "core/result.h"

namespace sky {

struct GuideInfo {
  std::string modelName;            // empty: the pattern's
  double lanternHeight = 0;         // metres at the final size (0: from the pieces)
  double ringDiameter = 0;          // metres, the bamboo ring (0: not stated)
  double ringLength = 0;            // metres of bamboo to cut (circumference plus the overlap that binds it)
  std::vector<std::string> wires;   // e.g. "2 cross wires of 320 mm, twisted round the ring at 4 points"
  std::string fuelCell;             // where the fuel cell hangs
  std::string flightVerdict;        // one sentence: does it fly, and how well
  std::vector<std::string> flightDetails;  // lift, weight, margin, temperature ... in plain words
  std::vector<std::string> pieceOrder;     // empty: the pattern's build order
};

// Inputs: the pattern and the guide's facts. Output: the PDF (1 guide page + pattern.pages.size() pages),
// or an error when libharu fails (out of memory).
Result<std::vector<std::uint8_t>> writePdf(const Pattern& pattern, const GuideInfo& guide = {});

}  // namespace sky
