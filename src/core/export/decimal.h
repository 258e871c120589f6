// Fixed-point decimal text for the exporters: millions of coordinates go into an SVG or DXF, and snprintf's
// general formatting was most of writing them. In: a number and the decimals wanted. Out: its text appended,
// rounded half away from zero ("%.Nf" up to ties in the last place), with the trailing zeros (and a bare
// point) dropped when `trim` is set, and no "-0".
#pragma once
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

namespace sky {

inline void appendDecimal(std::string& out, double value, int decimals, bool trim) {
  static const double kScale[] = {1, 10, 100, 1000, 10000, 100000, 1000000};
  if (decimals < 0 || decimals > 6 || !std::isfinite(value) || std::abs(value) >= 1e12) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals < 0 ? 0 : decimals, value);
    out += buffer;
    return;
  }
  const std::int64_t units = std::llround(std::abs(value) * kScale[decimals]);
  std::int64_t whole = units, fraction = 0, unit = 1;
  for (int k = 0; k < decimals; ++k) unit *= 10;
  whole = units / unit;
  fraction = units % unit;
  char digits[40];
  int length = 0;
  int places = decimals;
  if (trim) {
    while (places > 0 && fraction % 10 == 0) {
      fraction /= 10;
      --places;
    }
  }
  for (int k = 0; k < places; ++k) {
    digits[length++] = static_cast<char>('0' + fraction % 10);
    fraction /= 10;
  }
  if (places > 0) digits[length++] = '.';
  do {
    digits[length++] = static_cast<char>('0' + whole % 10);
    whole /= 10;
  } while (whole > 0);
  if (value < 0 && units != 0) digits[length++] = '-';
  while (length > 0) out += digits[--length];
}

}  // namespace sky
