// What the profile tools in bench/ share.
#pragma once
#include <algorithm>
#include <vector>

namespace skybench {

// The middle value (the upper one of the two middle values for an even count); 0 for none.
inline double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values.empty() ? 0 : values[values.size() / 2];
}

}  // namespace skybench
