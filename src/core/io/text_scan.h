// Internal to the readers: strict, fast scanning of text model files (OBJ, ASCII STL, ASCII PLY, OFF).
// Numbers are parsed by hand because std::from_chars<double> is missing from Emscripten's libc++ and strtod
// wants a NUL-terminated string and follows the global locale; the exact cases use Clinger's fast path
// (at most 19 digits and a power of ten up to 22), the rest fall back to strtod on a private copy.
#pragma once
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

namespace sky::io {

inline bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// Parses all of [begin, end) as a decimal number ([+-] digits [. digits] [e [+-] digits]); false if any
// character is left over or there is no digit. nan/inf spellings are not numbers here.
inline bool parseDouble(const char* begin, const char* end, double& out) {
  static const double powers[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                  1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  const char* p = begin;
  bool negative = false;
  if (p < end && (*p == '+' || *p == '-')) negative = (*p++ == '-');
  std::uint64_t mantissa = 0;
  int significant = 0, exponent = 0, digits = 0;
  bool inexact = false;
  for (; p < end && *p >= '0' && *p <= '9'; ++p, ++digits) {
    if (significant < 19) {
      mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
      if (mantissa) ++significant;
    } else {
      ++exponent;
      if (*p != '0') inexact = true;
    }
  }
  if (p < end && *p == '.') {
    ++p;
    for (; p < end && *p >= '0' && *p <= '9'; ++p, ++digits) {
      if (significant < 19) {
        mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
        if (mantissa) ++significant;
        --exponent;
      } else if (*p != '0') {
        inexact = true;
      }
    }
  }
  if (digits == 0) return false;
  if (p < end && (*p == 'e' || *p == 'E')) {
    ++p;
    bool negativeExponent = false;
    if (p < end && (*p == '+' || *p == '-')) negativeExponent = (*p++ == '-');
    if (p == end || *p < '0' || *p > '9') return false;
    int value = 0;
    for (; p < end && *p >= '0' && *p <= '9'; ++p)
      if (value < 100000) value = value * 10 + (*p - '0');
    exponent += negativeExponent ? -value : value;
  }
  if (p != end) return false;
  if (!inexact && mantissa < (std::uint64_t(1) << 53) && exponent >= -22 && exponent <= 22) {
    double value = static_cast<double>(mantissa);
    value = exponent >= 0 ? value * powers[exponent] : value / powers[-exponent];
    out = negative ? -value : value;
    return true;
  }
  std::string copy(begin, end);  // validated above, so strtod sees only a plain decimal number
  out = std::strtod(copy.c_str(), nullptr);
  return true;
}

// Parses all of [begin, end) as a decimal integer with an optional sign; false when it is not one or does
// not fit in 64 bits.
inline bool parseInteger(const char* begin, const char* end, std::int64_t& out) {
  const char* p = begin;
  bool negative = false;
  if (p < end && (*p == '+' || *p == '-')) negative = (*p++ == '-');
  if (p == end) return false;
  std::uint64_t value = 0;
  for (; p < end; ++p) {
    if (*p < '0' || *p > '9') return false;
    if (value > (UINT64_C(1) << 62)) return false;
    value = value * 10 + static_cast<unsigned>(*p - '0');
  }
  if (value > (UINT64_C(1) << 62)) return false;
  out = negative ? -static_cast<std::int64_t>(value) : static_cast<std::int64_t>(value);
  return true;
}

// True for the ways exporters spell a non-finite number: nan, -nan(ind), inf, infinity, 1.#IND, 1.#INF...
inline bool looksNonFinite(const char* begin, const char* end) {
  std::string lower;
  for (const char* p = begin; p < end && lower.size() < 32; ++p)
    lower.push_back(static_cast<char>(*p >= 'A' && *p <= 'Z' ? *p - 'A' + 'a' : *p));
  return lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos ||
         lower.find("#ind") != std::string::npos || lower.find("#qnan") != std::string::npos;
}

// A token for messages: at most 40 characters, quoted.
inline std::string quoted(const char* begin, const char* end) {
  std::string text(begin, static_cast<std::size_t>(end - begin) > 40 ? begin + 40 : end);
  for (char& c : text)
    if (static_cast<unsigned char>(c) < 32) c = '?';
  return "'" + text + (end - begin > 40 ? "...'" : "'");
}

// Walks a text buffer line by line and each line token by token; tracks the 1-based line number.
class LineScanner {
 public:
  LineScanner(const char* begin, const char* end) : next_(begin), end_(end) {}
  // Moves to the next line; false at the end of the buffer.
  bool nextLine() {
    if (next_ >= end_) return false;
    ++line_;
    const char* newline = static_cast<const char*>(std::memchr(next_, '\n', static_cast<std::size_t>(end_ - next_)));
    lineBegin_ = next_;
    lineEnd_ = newline ? newline : end_;
    next_ = newline ? newline + 1 : end_;
    cursor_ = lineBegin_;
    return true;
  }
  // The next whitespace-separated token of the current line; false at the end of the line or at a '#'
  // that starts a token (a comment). "1.#IND" stays one token.
  bool nextToken(const char*& begin, const char*& end) {
    while (cursor_ < lineEnd_ && isSpace(*cursor_)) ++cursor_;
    if (cursor_ >= lineEnd_ || *cursor_ == '#') return false;
    begin = cursor_;
    while (cursor_ < lineEnd_ && !isSpace(*cursor_)) ++cursor_;
    end = cursor_;
    return true;
  }
  // The rest of the line without surrounding blanks (for names and messages).
  std::string rest() {
    while (cursor_ < lineEnd_ && isSpace(*cursor_)) ++cursor_;
    const char* e = lineEnd_;
    while (e > cursor_ && isSpace(e[-1])) --e;
    return std::string(cursor_, e);
  }
  int line() const { return line_; }
  const char* lineBegin() const { return lineBegin_; }
  const char* lineEnd() const { return lineEnd_; }
  const char* position() const { return next_; }
  std::size_t remainingBytes() const { return static_cast<std::size_t>(end_ - next_); }

 private:
  const char* next_;
  const char* end_;
  const char* lineBegin_ = nullptr;
  const char* lineEnd_ = nullptr;
  const char* cursor_ = nullptr;
  int line_ = 0;
};

inline bool tokenIs(const char* begin, const char* end, const char* word) {
  std::size_t length = std::strlen(word);
  return static_cast<std::size_t>(end - begin) == length && std::memcmp(begin, word, length) == 0;
}

}  // namespace sky::io
