// Lengths as people read them: the core works in metres, messages and printed text speak whole millimetres.
#pragma once
#include <cmath>
#include <cstdio>
#include <string>

namespace sky {

// "212" for 0.2124 m: whole millimetres, no unit (the caller says "mm" where the sentence needs it).
inline std::string millimetreText(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.0f", std::round(metres * 1000) + 0.0);
  return text;
}

}  // namespace sky
