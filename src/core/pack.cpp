#include "core/pack.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numeric>
#include <string>

#include "core/units.h"

namespace sky {
namespace {

constexpr double kPi = 3.14159265358979323846;

using Span = std::pair<int, int>;  // [first, last] cell, inclusive

// A row's spans, as a view into a raster's flat span list.
struct SpanRange {
  const Span* first = nullptr;
  const Span* past = nullptr;
  const Span* begin() const { return first; }
  const Span* end() const { return past; }
};

// An item in one rotation, as rows of occupied cell spans relative to its own grid origin.
struct Raster {
  double rotation = 0;
  bool fine = false;           // one of the in-between angles, tried only where the quarter turns fail
  Vec2 origin = Vec2::Zero();  // the rotated frame's point at the corner of cell (0, 0)
  int width = 0, height = 0;   // cells
  std::vector<Span> spans;     // row by row, each row's spans sorted and disjoint
  std::vector<int> rowStart;   // row r holds spans[rowStart[r] … rowStart[r + 1])
  int cellCount = 0;
  int widestRow = 0, widestSpan = 0;  // the row holding the longest span, and its length in cells
  // Rows worth a cheap look first: (row, its longest span), the longest spans first.
  std::vector<std::pair<int, int>> screeningRows;
  // The order in which a candidate position tests the rows: spread out over the item (a blocker is found
  // after a few rows instead of after walking down to it).
  std::vector<int> probeOrder;
  // Per span (as `spans`): k = ⌊log₂ length⌋, the pyramid level whose two windows cover it (see Finder).
  std::vector<std::uint8_t> spanLevel;

  SpanRange row(int index) const { return {spans.data() + rowStart[index], spans.data() + rowStart[index + 1]}; }
};

// The longest run of clear bits among the first `width` bits of a bit row (bit x of word x / 64 is cell x):
// a sheet row's longest free run.
int longestFreeRun(const std::uint64_t* line, int width) {
  const int words = (width + 63) / 64;
  int longest = 0, run = 0;
  for (int word = 0; word < words; ++word) {
    std::uint64_t value = ~line[word];
    const int bits = std::min(64, width - word * 64);
    if (bits < 64) value &= (std::uint64_t(1) << bits) - 1;
    if (value == ~std::uint64_t(0)) {
      run += 64;
      continue;
    }
    if (!value) {
      longest = std::max(longest, run);
      run = 0;
      continue;
    }
    // Runs inside the word: the low run continues the previous word's, the high one carries on.
    const int low = __builtin_ctzll(~value);
    longest = std::max(longest, run + low);
    // The longest run inside the word: and with itself shifted until nothing is left.
    int inner = 0;
    for (std::uint64_t rest = value; rest; rest &= rest >> 1) ++inner;
    longest = std::max(longest, inner);
    run = (value >> 63) ? __builtin_clzll(~value) : 0;
  }
  return std::max(longest, run);
}

// Marks every cell the rotated polygons touch, then every cell within `halo` cells of those (a square
// dilation), so two rasters that do not share a cell keep their polygons at least 2·halo cells apart.
// Per row band [y0, y1] a polygon covers at most its cross-sections at y0 and y1 plus the x extent of its
// edges inside the band (a point inside either sees the polygon to the band's top or bottom, or the boundary
// on its way): the union of those is a conservative cover, found from each edge's own rows only.
// A raster's spans read off a bitmap of its cells (rows of 64-bit words, bit x of a row is cell x).
void spansFromBits(const std::vector<std::uint64_t>& bits, Raster& raster) {
  using Bits = std::uint64_t;
  const int width = raster.width, height = raster.height, words = (width + 63) / 64;
  raster.spans.clear();
  raster.rowStart.assign(height + 1, 0);
  for (int row = 0; row < height; ++row) {
    const Bits* line = &bits[std::size_t(row) * words];
    int cell = 0;
    while (cell < width) {
      // The next set bit from `cell`, then the next clear one.
      int word = cell >> 6;
      Bits value = line[word] & (~Bits(0) << (cell & 63));
      while (!value && ++word < words) value = line[word];
      if (!value) break;
      const int first = word * 64 + __builtin_ctzll(value);
      word = first >> 6;
      Bits clear = ~line[word] & (~Bits(0) << (first & 63));
      while (!clear && ++word < words) clear = ~line[word];
      const int past = clear ? std::min(width, word * 64 + __builtin_ctzll(clear)) : width;
      raster.spans.emplace_back(first, past - 1);
      cell = past;
    }
    raster.rowStart[row + 1] = static_cast<int>(raster.spans.size());
  }
}

void finishRaster(Raster& raster);

Raster rasterize(const std::vector<Polygon2>& polygons, double rotation, int halo, double cellSize) {
  using Bits = std::uint64_t;
  Raster raster;
  raster.rotation = rotation;
  const double cosine = std::cos(rotation), sine = std::sin(rotation);
  std::vector<Vec2> turned;
  std::vector<std::size_t> polygonEnd;
  double minX = 1e300, minY = 1e300, maxX = -1e300, maxY = -1e300;
  for (const Polygon2& polygon : polygons) {
    if (polygon.size() < 3) continue;
    for (const Vec2& point : polygon) {
      const Vec2 p(cosine * point.x() - sine * point.y(), sine * point.x() + cosine * point.y());
      turned.push_back(p);
      minX = std::min(minX, p.x());
      maxX = std::max(maxX, p.x());
      minY = std::min(minY, p.y());
      maxY = std::max(maxY, p.y());
    }
    polygonEnd.push_back(turned.size());
  }
  raster.rowStart.assign(1, 0);
  if (turned.empty()) return raster;
  // The grid starts `halo` cells before the polygons' corner, so the dilation stays inside it.
  raster.origin = Vec2(minX, minY) - Vec2::Constant(halo * cellSize);
  const int innerWidth = std::max(1, static_cast<int>(std::ceil((maxX - minX) / cellSize - 1e-9)));
  const int innerHeight = std::max(1, static_cast<int>(std::ceil((maxY - minY) / cellSize - 1e-9)));
  raster.width = innerWidth + 2 * halo;
  raster.height = innerHeight + 2 * halo;
  const int height = raster.height, width = raster.width;
  // The cover is drawn into a bitmap (rows of 64-bit words): ranges are set word by word, the dilation is
  // shifts and ors, and the spans are read off at the end; no sorting of spans.
  const int words = (width + 63) / 64;
  std::vector<Bits> bits(std::size_t(height) * words, 0);
  auto setRange = [&](int row, int first, int last) {  // cells first … last, inclusive
    Bits* target = &bits[std::size_t(row) * words];
    const int firstWord = first >> 6, lastWord = last >> 6;
    const Bits firstMask = ~Bits(0) << (first & 63), lastMask = ~Bits(0) >> (63 - (last & 63));
    if (firstWord == lastWord) {
      target[firstWord] |= firstMask & lastMask;
      return;
    }
    target[firstWord] |= firstMask;
    for (int word = firstWord + 1; word < lastWord; ++word) target[word] = ~Bits(0);
    target[lastWord] |= lastMask;
  };
  auto column = [&](double x) { return std::clamp(static_cast<int>(std::floor((x - raster.origin.x()) / cellSize)), 0, width - 1); };
  const double top = raster.origin.y();
  // Crossings of the row boundaries y = top + k·cell, bucketed by boundary (a counting sort: each bucket
  // holds a few crossings, sorted by x on their own).
  std::vector<std::pair<int, double>> crossings;
  std::vector<int> bucketStart(height + 2, 0);
  std::vector<double> sorted;
  std::vector<int> next;
  std::size_t polygonBegin = 0;
  for (std::size_t end : polygonEnd) {
    crossings.clear();
    int lowestBoundary = height + 1, highestBoundary = -1;  // the boundaries this polygon crosses
    const std::size_t count = end - polygonBegin;
    for (std::size_t i = 0; i < count; ++i) {
      const Vec2& a = turned[polygonBegin + i];
      const Vec2& b = turned[polygonBegin + (i + 1) % count];
      const double low = std::min(a.y(), b.y()), high = std::max(a.y(), b.y());
      const int firstRow = std::clamp(static_cast<int>(std::floor((low - top) / cellSize)), 0, height - 1);
      const int lastRow = std::clamp(static_cast<int>(std::floor((high - top) / cellSize)), 0, height - 1);
      for (int row = firstRow; row <= lastRow; ++row) {
        // The edge's part inside this band.
        const double y0 = top + row * cellSize, y1 = y0 + cellSize;
        double x0 = a.x(), x1 = b.x();
        if (high > low) {
          const double t0 = std::clamp((std::max(low, y0) - a.y()) / (b.y() - a.y()), 0.0, 1.0);
          const double t1 = std::clamp((std::min(high, y1) - a.y()) / (b.y() - a.y()), 0.0, 1.0);
          x0 = a.x() + t0 * (b.x() - a.x());
          x1 = a.x() + t1 * (b.x() - a.x());
        }
        setRange(row, column(std::min(x0, x1)), column(std::max(x0, x1)));
      }
      // Half-open, so a vertex on a boundary counts once.
      if (high > low) {
        const int firstBoundary = static_cast<int>(std::ceil((low - top) / cellSize));
        for (int boundary = std::max(firstBoundary, 0); boundary <= height; ++boundary) {
          const double y = top + boundary * cellSize;
          if (y >= high) break;
          if (y < low) continue;
          crossings.emplace_back(boundary, a.x() + (y - a.y()) / (b.y() - a.y()) * (b.x() - a.x()));
          lowestBoundary = std::min(lowestBoundary, boundary);
          highestBoundary = std::max(highestBoundary, boundary);
        }
      }
    }
    polygonBegin = end;
    if (crossings.empty()) continue;
    // The counting sort over this polygon's own boundaries only (a tab crosses a few of the raster's rows).
    const int span = highestBoundary - lowestBoundary + 1;
    std::fill(bucketStart.begin(), bucketStart.begin() + span + 1, 0);
    for (const auto& crossing : crossings) ++bucketStart[crossing.first - lowestBoundary + 1];
    for (int bucket = 0; bucket < span; ++bucket) bucketStart[bucket + 1] += bucketStart[bucket];
    sorted.resize(crossings.size());
    next.assign(bucketStart.begin(), bucketStart.begin() + span);
    for (const auto& crossing : crossings) sorted[next[crossing.first - lowestBoundary]++] = crossing.second;
    // Between pairs of crossings of one boundary the polygon is inside: the band above and the one below
    // both hold that cross-section.
    for (int boundary = lowestBoundary; boundary <= highestBoundary; ++boundary) {
      const int from = bucketStart[boundary - lowestBoundary], to = bucketStart[boundary - lowestBoundary + 1];
      if (to - from < 2) continue;
      std::sort(sorted.begin() + from, sorted.begin() + to);
      for (int k = from; k + 1 < to; k += 2) {
        const int first = column(sorted[k]), last = column(sorted[k + 1]);
        if (boundary < height) setRange(boundary, first, last);
        if (boundary > 0) setRange(boundary - 1, first, last);
      }
    }
  }
  // Square dilation by `halo` cells: sideways by shifts within each row, then each row takes the rows within
  // `halo` of it.
  const Bits lastWordMask = (width & 63) ? (Bits(1) << (width & 63)) - 1 : ~Bits(0);
  for (int step = 0; step < halo; ++step) {
    for (int row = 0; row < height; ++row) {
      Bits* line = &bits[std::size_t(row) * words];
      Bits carryLeft = 0;
      for (int word = 0; word < words; ++word) {
        const Bits value = line[word];
        const Bits fromRight = word + 1 < words ? line[word + 1] << 63 : 0;
        line[word] = value | (value << 1) | carryLeft | (value >> 1) | fromRight;
        carryLeft = value >> 63;
      }
      line[words - 1] &= lastWordMask;
    }
  }
  std::vector<Bits> dilated(bits.size(), 0);
  for (int row = 0; row < height; ++row) {
    Bits* out = &dilated[std::size_t(row) * words];
    for (int other = std::max(0, row - halo); other <= std::min(height - 1, row + halo); ++other) {
      const Bits* line = &bits[std::size_t(other) * words];
      for (int word = 0; word < words; ++word) out[word] |= line[word];
    }
  }
  spansFromBits(dilated, raster);
  finishRaster(raster);
  return raster;
}

// The measures and probe orders a raster's search uses, from its spans.
void finishRaster(Raster& raster) {
  const int height = raster.height;
  raster.cellCount = 0;
  raster.widestRow = raster.widestSpan = 0;
  raster.screeningRows.clear();
  raster.probeOrder.clear();
  std::vector<int> widestOfRow(height, 0);
  raster.spanLevel.resize(raster.spans.size());
  for (std::size_t span = 0; span < raster.spans.size(); ++span) {
    const int length = raster.spans[span].second - raster.spans[span].first + 1;
    int k = 0;
    while ((2 << k) <= length) ++k;
    raster.spanLevel[span] = static_cast<std::uint8_t>(k);
  }
  for (int row = 0; row < height; ++row) {
    for (const auto& [first, last] : raster.row(row)) {
      raster.cellCount += last - first + 1;
      widestOfRow[row] = std::max(widestOfRow[row], last - first + 1);
    }
    if (widestOfRow[row] > raster.widestSpan) {
      raster.widestSpan = widestOfRow[row];
      raster.widestRow = row;
    }
  }
  std::vector<std::pair<int, int>> longest;
  for (int row = 0; row < height; ++row) {
    if (widestOfRow[row] > 0) longest.emplace_back(widestOfRow[row], row);
  }
  const std::size_t screening = std::min<std::size_t>(6, longest.size());
  std::partial_sort(longest.begin(), longest.begin() + screening, longest.end(), std::greater<>());
  for (std::size_t i = 0; i < screening; ++i) raster.screeningRows.emplace_back(longest[i].second, longest[i].first);
  // Probe order: the widest row, then halves, quarters, eighths … of the height (each row once).
  std::vector<char> taken(height, 0);
  auto take = [&](int row) {
    if (row >= 0 && row < height && !taken[row] && widestOfRow[row] > 0) {
      taken[row] = 1;
      raster.probeOrder.push_back(row);
    }
  };
  take(raster.widestRow);
  for (int step = 1 << 14; step >= 1; step /= 2) {
    for (int row = step / 2; row < height; row += step) take(row);
  }
}

// The raster of the same polygons turned a quarter turn further (p → (−y, x)), from the raster's cells
// instead of the polygons: cell (column i, row j) becomes (column H − 1 − j, row i). The cells cover the turned
// polygons exactly as the originals covered them (the grid is the original one turned), so the cover stays
// conservative; it is a transposition of the cells, much cheaper than rasterizing a long outline again.
Raster quarterTurned(const Raster& raster, double cellSize) {
  Raster turned;
  turned.rotation = std::fmod(raster.rotation + kPi / 2, 2 * kPi);
  turned.width = raster.height;
  turned.height = raster.width;
  turned.origin = Vec2(-(raster.origin.y() + raster.height * cellSize), raster.origin.x());
  // Cell (i, j) of the original sets bit H − 1 − j of new row i, in a bitmap read off like rasterize's.
  const int words = (turned.width + 63) / 64;
  std::vector<std::uint64_t> bits(std::size_t(turned.height) * words, 0);
  for (int j = 0; j < raster.height; ++j) {
    const int column = raster.height - 1 - j;
    const std::uint64_t bit = std::uint64_t(1) << (column & 63);
    for (const auto& [first, last] : raster.row(j)) {
      for (int i = first; i <= last; ++i) bits[std::size_t(i) * words + (column >> 6)] |= bit;
    }
  }
  spansFromBits(bits, turned);
  finishRaster(turned);
  return turned;
}

// Bit rows: bit (x mod 64) of word (x / 64) is cell x.
using Word = std::uint64_t;

// Cells x + shift … x + shift + 63 of a bit row, as one word (zeros past the end).
inline Word wordAt(const Word* row, int words, int index, int shift) {
  const int source = index + (shift >> 6), bit = shift & 63;
  if (source >= words) return 0;
  Word value = row[source] >> bit;
  if (bit && source + 1 < words) value |= row[source + 1] << (64 - bit);
  return value;
}

// One sheet's occupancy as bit rows, with a dilation pyramid per row (level k: cell x is set when any of
// cells x … x + 2^k − 1 is occupied), so the columns where a span of any length meets an occupied cell are
// two shifted words away, and each row's longest free run (a cheap test that a row can take a span at all).
struct SheetGrid {
  int width = 0, height = 0, words = 0, levels = 1;
  std::vector<Word> pyramid;  // [row][level][word]
  std::vector<int> longestFree;
  int occupiedCount = 0;
  int longestFreeAnywhere = 0;
  // Sizes (shorter side, longer side, in cells) of simple items that found no place here: a simple item at
  // least as large both ways finds none either (a heuristic for rectangles, which is what they are; it can
  // only cost a place, never overlap anything), so it skips the sheet without a scan. Pareto-minimal.
  std::vector<std::pair<int, int>> simpleFailures;
  bool simpleWouldFail(const std::pair<int, int>& size) const {
    return std::any_of(simpleFailures.begin(), simpleFailures.end(), [&](const std::pair<int, int>& failed) {
      return failed.first <= size.first && failed.second <= size.second;
    });
  }
  void simpleFailed(const std::pair<int, int>& size) {
    if (simpleWouldFail(size)) return;
    simpleFailures.erase(std::remove_if(simpleFailures.begin(), simpleFailures.end(),
                                        [&](const std::pair<int, int>& failed) {
                                          return size.first <= failed.first && size.second <= failed.second;
                                        }),
                         simpleFailures.end());
    simpleFailures.push_back(size);
  }

  // Each pyramid row is stored with as many zero words after it as it has words: a window that starts
  // anywhere in the row reads its words without a test for the row's end (see Finder::narrow).
  int stride = 0;

  SheetGrid(int gridWidth, int gridHeight)
      : width(gridWidth), height(gridHeight), words((gridWidth + 63) / 64), longestFree(gridHeight, gridWidth),
        longestFreeAnywhere(gridWidth), stride(2 * words) {
    while ((1 << levels) <= gridWidth) ++levels;
    pyramid.assign(std::size_t(gridHeight) * levels * stride, 0);
  }

  const Word* level(int rowIndex, int k) const { return &pyramid[(std::size_t(rowIndex) * levels + k) * stride]; }
  Word* level(int rowIndex, int k) { return &pyramid[(std::size_t(rowIndex) * levels + k) * stride]; }
  void place(const Raster& raster, int column, int rowIndex) {
    for (int itemRow = 0; itemRow < raster.height; ++itemRow) {
      const int sheetRow = rowIndex + itemRow;
      Word* target = level(sheetRow, 0);
      for (const auto& [first, last] : raster.row(itemRow)) {
        const int from = column + first, to = column + last;  // inclusive
        for (int word = from >> 6; word <= to >> 6; ++word) {
          const int low = std::max(from, word * 64) & 63, high = std::min(to, word * 64 + 63) & 63;
          const Word mask = (~Word(0) << low) & (~Word(0) >> (63 - high));
          occupiedCount += __builtin_popcountll(mask & ~target[word]);
          target[word] |= mask;
        }
      }
      for (int k = 1; k < levels; ++k) {
        const Word* previous = level(sheetRow, k - 1);
        Word* out = level(sheetRow, k);
        for (int i = 0; i < words; ++i) out[i] = previous[i] | wordAt(previous, words, i, 1 << (k - 1));
      }
      longestFree[sheetRow] = longestFreeRun(target, width);
    }
    longestFreeAnywhere = *std::max_element(longestFree.begin(), longestFree.end());
  }
};

// Finds the first free position of one rotation on one sheet in scan order (top row first, then leftmost),
// with its top row below `rowLimit`. Per candidate row every item row rules out, in one sweep of bit
// operations, every column where one of its spans meets an occupied cell: a span first … last of length L
// meets one at column x exactly when level k = ⌊log₂ L⌋ of the pyramid is set at x + first or at
// x + last − 2^k + 1 (two windows of 2^k cells cover the span). A candidate row is dead as soon as no column
// is left, which on a full sheet is after a few item rows (probed spread out over the item).
class Finder {
 public:
  struct Position {
    int column = -1, row = -1;
  };

  Position firstFit(const SheetGrid& grid, const Raster& raster, int rowLimit) {
    if (raster.width > grid.width || raster.height > grid.height) return {};
    if (raster.widestSpan > grid.longestFreeAnywhere) return {};
    // The row loop compiled for the common numbers of words per row (sheets up to 512 cells wide).
    switch (grid.words) {
      case 1: return search<1>(grid, raster, rowLimit);
      case 2: return search<2>(grid, raster, rowLimit);
      case 3: return search<3>(grid, raster, rowLimit);
      case 4: return search<4>(grid, raster, rowLimit);
      case 5: return search<5>(grid, raster, rowLimit);
      case 6: return search<6>(grid, raster, rowLimit);
      case 7: return search<7>(grid, raster, rowLimit);
      case 8: return search<8>(grid, raster, rowLimit);
      default: return search<0>(grid, raster, rowLimit);
    }
  }

 private:
  // Words = 0: any number of words (grid.words).
  template <int Words>
  Position search(const SheetGrid& grid, const Raster& raster, int rowLimit) {
    const int words = Words > 0 ? Words : grid.words;
    initial_.resize(words);
    allowed_.resize(words);
    // Columns 0 … lastColumn are candidates.
    const int lastColumn = grid.width - raster.width;
    for (int i = 0; i < words; ++i) {
      const int low = i * 64;
      initial_[i] = low > lastColumn ? 0 : (lastColumn - low >= 63 ? ~Word(0) : (Word(2) << (lastColumn - low)) - 1);
    }
    // The item rows that ended the last candidates, the latest first: blockers are usually where they were
    // one row up.
    constexpr int kHints = 4;
    int hints[kHints] = {-1, -1, -1, -1};
    const int lastRow = std::min(grid.height - raster.height, rowLimit - 1);
    for (int row = 0; row <= lastRow; ++row) {
      bool screened = true;
      for (const auto& [itemRow, span] : raster.screeningRows) screened = screened && grid.longestFree[row + itemRow] >= span;
      if (!screened) continue;
      std::copy(initial_.begin(), initial_.end(), allowed_.begin());
      bool alive = true;
      int killer = -1, slot = 0;
      for (; slot < kHints && hints[slot] >= 0 && alive; ++slot) alive = narrow<Words>(grid, raster, hints[slot], row + hints[slot]);
      if (!alive) {
        killer = hints[slot - 1];
        slot -= 1;
      }
      for (std::size_t step = 0; step < raster.probeOrder.size() && alive; ++step) {
        const int itemRow = raster.probeOrder[step];
        if (std::find(hints, hints + kHints, itemRow) != hints + kHints) continue;
        alive = narrow<Words>(grid, raster, itemRow, row + itemRow);
        if (!alive) {
          killer = itemRow;
          slot = kHints - 1;
        }
      }
      if (!alive) {
        // Move the killer to the front.
        for (int i = slot; i > 0; --i) hints[i] = hints[i - 1];
        hints[0] = killer;
        continue;
      }
      for (int i = 0; i < words; ++i) {
        if (allowed_[i]) return {i * 64 + __builtin_ctzll(allowed_[i]), row};
      }
    }
    return {};
  }

  // allowed &= columns where none of the spans of item row `itemRow` meets an occupied cell of sheet row
  // `sheetRow`; false when no column is left. A window of the padded pyramid row (SheetGrid::stride) is read
  // without tests: bits = row[source] >> bit, with the next word's low bits above (shifted in two steps, so a
  // shift of 0 stays defined).
  template <int Words>
  bool narrow(const SheetGrid& grid, const Raster& raster, int itemRow, int sheetRow) {
    const int words = Words > 0 ? Words : grid.words;
    Word* allowed = allowed_.data();
    for (int span = raster.rowStart[itemRow]; span < raster.rowStart[itemRow + 1]; ++span) {
      const int first = raster.spans[span].first, k = raster.spanLevel[span];
      const int second = raster.spans[span].second - (1 << k) + 1;
      const Word* dilated = grid.level(sheetRow, k);
      const Word* firstWords = dilated + (first >> 6);
      const Word* secondWords = dilated + (second >> 6);
      const int firstBit = first & 63, secondBit = second & 63;
      Word any = 0;
      for (int i = 0; i < words; ++i) {
        const Word atFirst = (firstWords[i] >> firstBit) | ((firstWords[i + 1] << 1) << (63 - firstBit));
        const Word atSecond = (secondWords[i] >> secondBit) | ((secondWords[i + 1] << 1) << (63 - secondBit));
        allowed[i] &= ~(atFirst | atSecond);
        any |= allowed[i];
      }
      if (!any) return false;
    }
    return true;
  }

  std::vector<Word> initial_;
  std::vector<Word> allowed_;
};

// Quarter turns of the item's own frame and of its principal axes, and every `stepDegrees` in between for
// items long and thin enough that a slanted placement can matter (curved gores and bands).
// `coarseCount` says how many of the returned angles (the first ones) are quarter turns.
std::vector<double> candidateRotations(const std::vector<Polygon2>& polygons, double stepDegrees, std::size_t& coarseCount,
                                       bool principalAxesOnly) {
  std::vector<double> rotations;
  if (!principalAxesOnly) rotations = {0, kPi / 2, kPi, 3 * kPi / 2};
  auto add = [&](double angle) {
    angle = std::fmod(angle + 4 * kPi, 2 * kPi);
    for (double existing : rotations) {
      if (std::abs(std::remainder(angle - existing, 2 * kPi)) < 1e-3) return;
    }
    rotations.push_back(angle);
  };
  Vec2 mean = Vec2::Zero();
  int count = 0;
  for (const auto& polygon : polygons) {
    for (const auto& point : polygon) {
      mean += point;
      ++count;
    }
  }
  coarseCount = rotations.size();
  if (count < 3) {
    if (rotations.empty()) rotations = {0, kPi / 2, kPi, 3 * kPi / 2};
    coarseCount = rotations.size();
    return rotations;
  }
  mean /= count;
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  for (const auto& polygon : polygons) {
    for (const auto& point : polygon) covariance += (point - mean) * (point - mean).transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(covariance);
  const Vec2 major = solver.eigenvectors().col(1);
  const double alignMajorWithX = -std::atan2(major.y(), major.x());
  for (int quarter = 0; quarter < 4; ++quarter) add(alignMajorWithX + quarter * kPi / 2);
  coarseCount = rotations.size();
  if (principalAxesOnly) return rotations;
  const double elongation = std::sqrt(std::max(solver.eigenvalues()(1), 0.0) / std::max(solver.eigenvalues()(0), 1e-30));
  if (stepDegrees > 0 && elongation > 2) {
    const int steps = std::max(4, static_cast<int>(std::lround(360 / stepDegrees)));
    for (int step = 1; step < steps; ++step) add(alignMajorWithX + step * 2 * kPi / steps);
  }
  return rotations;
}

// An item's rasters: the quarter turns made at once, the in-between angles only when first needed (most
// items never need them, and they are most of the rasterizing).
struct ItemRasters {
  std::vector<double> rotations;
  std::size_t coarseCount = 0;
  std::vector<Raster> coarse, fine;
  bool fineMade = false;
};

// Where an item goes on one sheet among the given rasters: the one that puts it highest up (then leftmost).
bool bestOnSheet(Finder& finder, const SheetGrid& sheet, const std::vector<Raster>& rasters, int gridWidth,
                 int gridHeight, const Raster*& bestRaster, Finder::Position& bestPosition) {
  bestRaster = nullptr;
  long long bestScore = 0;
  const int freeCells = gridWidth * gridHeight - sheet.occupiedCount;
  for (const Raster& raster : rasters) {
    if (raster.cellCount > freeCells) continue;  // cannot fit: no scan needed
    // A later rotation only wins by starting higher up (or as high and further left): no need to look
    // below the best so far.
    const int rowLimit = bestRaster ? bestPosition.row + 1 : gridHeight + 1;
    const Finder::Position position = finder.firstFit(sheet, raster, rowLimit);
    if (position.column < 0) continue;
    const long long score = (long long)position.row * (gridWidth + 1) + position.column;
    if (!bestRaster || score < bestScore) {
      bestScore = score;
      bestPosition = position;
      bestRaster = &raster;
    }
  }
  return bestRaster != nullptr;
}

// One complete packing in the given order: every item on the first sheet that takes it in a quarter turn
// (of its frame or its principal axes), in the rotation that puts it highest up there; failing every open
// sheet, the first that takes it in an in-between angle (a slanted piece is harder to cut along the sheet's
// edge and only worth it when it saves a sheet); failing that, a new sheet.
Result<PackResult> packOnce(const std::vector<PackItem>& items, std::vector<ItemRasters>& rasters,
                            const std::vector<double>& itemArea, const std::vector<std::size_t>& order,
                            const PackParams& params, int gridWidth, int gridHeight, int halo, const Vec2& gridOrigin,
                            int sheetLimit = 1 << 30) {
  const Vec2 usable = params.usableMax - params.usableMin;
  PackResult result;
  result.placements.resize(items.size());
  std::vector<SheetGrid> sheets;
  Finder finder;
  for (std::size_t index : order) {
    ItemRasters& item = rasters[index];
    auto fine = [&]() -> const std::vector<Raster>& {
      if (!item.fineMade) {
        item.fine.reserve(item.rotations.size() - item.coarseCount);
        for (std::size_t option = item.coarseCount; option < item.rotations.size(); ++option) {
          // As for the quarter turns: a quarter turn of an angle already rasterized is its cells turned.
          const double rotation = item.rotations[option];
          const Raster* base = nullptr;
          for (const std::vector<Raster>* made : {&item.coarse, &item.fine}) {
            for (const Raster& raster : *made) {
              if (std::abs(std::remainder(rotation - raster.rotation - kPi / 2, 2 * kPi)) < 1e-9) base = &raster;
            }
          }
          item.fine.push_back(base ? quarterTurned(*base, params.cellSize)
                                   : rasterize(items[index].polygons, rotation, halo, params.cellSize));
          item.fine.back().rotation = rotation;
          item.fine.back().fine = true;
        }
        item.fineMade = true;
      }
      return item.fine;
    };
    const Raster* raster = nullptr;
    Finder::Position position;
    std::size_t sheet = 0;
    const bool simple = items[index].principalAxesOnly;
    const std::pair<int, int> simpleSize = std::minmax(item.coarse[0].width, item.coarse[0].height);
    for (int pass = 0; pass < 2 && !raster; ++pass) {
      if (pass == 1 && item.rotations.size() == item.coarseCount) break;
      const std::vector<Raster>& options = pass == 0 ? item.coarse : fine();
      for (sheet = 0; sheet < sheets.size(); ++sheet) {
        if (simple && sheets[sheet].simpleWouldFail(simpleSize)) continue;
        if (bestOnSheet(finder, sheets[sheet], options, gridWidth, gridHeight, raster, position)) break;
        if (simple) sheets[sheet].simpleFailed(simpleSize);
      }
    }
    if (!raster) {
      // Another order already packed into as few sheets: this one cannot do better.
      if (static_cast<int>(sheets.size()) >= sheetLimit) return cannotBuild("no fewer sheets");
      if (static_cast<int>(sheets.size()) >= params.maximumSheets) {
        return cannotBuild("the pieces need more than " + std::to_string(params.maximumSheets) +
                           " sheets; use a larger sheet or a smaller lantern");
      }
      sheets.emplace_back(gridWidth, gridHeight);
      sheet = sheets.size() - 1;
      if (!bestOnSheet(finder, sheets[sheet], item.coarse, gridWidth, gridHeight, raster, position) &&
          !bestOnSheet(finder, sheets[sheet], fine(), gridWidth, gridHeight, raster, position)) {
        const Raster& upright = item.coarse[0];
        return cannotBuild("piece " + items[index].name + " (" +
                           millimetreText((upright.width - 2 * halo) * params.cellSize) + " × " +
                           millimetreText((upright.height - 2 * halo) * params.cellSize) +
                           " mm with its tabs) does not fit the sheet's usable " + millimetreText(usable.x()) +
                           " × " + millimetreText(usable.y()) +
                           " mm in any rotation; use a larger sheet (Sheet in the Pattern panel, --sheet), narrower tabs (Tab "
                           "width, --tab-mm) or a template printed in tiles (Print: tiled, --print tiled)");
      }
    }
    sheets[sheet].place(*raster, position.column, position.row);
    PackPlacement& placement = result.placements[index];
    placement.sheet = static_cast<int>(sheet);
    placement.rotation = raster->rotation;
    placement.translation = gridOrigin + Vec2(position.column, position.row) * params.cellSize - raster->origin;
  }
  result.sheetCount = static_cast<int>(sheets.size());
  result.sheetFill.assign(sheets.size(), 0);
  for (std::size_t index = 0; index < items.size(); ++index) {
    result.sheetFill[result.placements[index].sheet] += itemArea[index] / (usable.x() * usable.y());
  }
  return result;
}

}  // namespace

Vec2 PackPlacement::apply(const Vec2& point) const { return rotated(point, rotation) + translation; }

// Inputs: items (polygons in their frames) and the sheet's usable rectangle. Output: a placement per item.
// Method: first-fit on bit-row occupancy rasters, several orders and placement rules, the fewest sheets
// kept (see the header).
Result<PackResult> packOnSheets(const std::vector<PackItem>& items, const PackParams& params) {
  const Vec2 usable = params.usableMax - params.usableMin;
  if (!(params.cellSize > 0) || !(usable.x() > params.cellSize) || !(usable.y() > params.cellSize)) {
    return badArgument("the sheet has no usable area inside its margins (" + millimetreText(usable.x()) + " × " +
                       millimetreText(usable.y()) + " mm); use a larger sheet or smaller margins");
  }
  // Rasters cover every cell their polygons touch, grown by half the spacing (see rasterize).
  const int halo = std::max(0, static_cast<int>(std::ceil(params.spacing / 2 / params.cellSize - 1e-9)));
  // The grid reaches `halo` cells beyond the usable rectangle on every side: an item's halo may lie in the
  // margin (the spacing is between items), while what it covers itself stays inside the rectangle.
  const int gridWidth = static_cast<int>(std::floor(usable.x() / params.cellSize + 1e-9)) + 2 * halo;
  const int gridHeight = static_cast<int>(std::floor(usable.y() / params.cellSize + 1e-9)) + 2 * halo;
  const Vec2 gridOrigin = params.usableMin - Vec2::Constant(halo * params.cellSize);

  std::vector<ItemRasters> rasters(items.size());
  std::vector<double> itemArea(items.size(), 0), boxArea(items.size(), 1e300);
  for (std::size_t index = 0; index < items.size(); ++index) {
    ItemRasters& item = rasters[index];
    item.rotations = candidateRotations(items[index].polygons, params.rotationStepDegrees, item.coarseCount,
                                        items[index].principalAxesOnly);
    for (std::size_t option = 0; option < item.coarseCount; ++option) {
      // A quarter turn of a rotation already rasterized is that raster's cells turned.
      const Raster* base = nullptr;
      for (const Raster& made : item.coarse) {
        if (std::abs(std::remainder(item.rotations[option] - made.rotation - kPi / 2, 2 * kPi)) < 1e-9) base = &made;
      }
      item.coarse.push_back(base ? quarterTurned(*base, params.cellSize)
                                 : rasterize(items[index].polygons, item.rotations[option], halo, params.cellSize));
      item.coarse.back().rotation = item.rotations[option];
      boxArea[index] = std::min(boxArea[index], double(item.coarse.back().width) * item.coarse.back().height);
    }
    for (const auto& polygon : items[index].polygons) itemArea[index] += std::abs(signedArea(polygon));
  }
  // Largest first, in three senses, and the packing with the fewest sheets kept (the first on a tie):
  // - by the smallest box the item fits in, not by its own area: a long curved band has little area but
  //   needs an emptier sheet than its area says (on penguin's 264 pieces, area order took 40 sheets of
  //   tissue, box order 36);
  // - by the longer side of that box: the bands as long as the sheet go first, each opening a sheet, and
  //   the rest fill round them (Duck 28 -> 27 sheets, koala 30 -> 28, penguin 30 -> 32);
  // - by the geometric mean of its area and its box's: between the two (spot 33 -> 32).
  // No one order wins on every mesh; the rasters are shared, so each more order costs only its placements.
  // (A placement rule, lowest bottom edge first, packed penguin and spot into as many or more sheets at twice
  // the time, so scan order alone is used.)
  std::vector<double> longSide(items.size(), 0);
  for (std::size_t index = 0; index < items.size(); ++index) {
    double shortest = 1e300;
    for (const Raster& raster : rasters[index].coarse) shortest = std::min(shortest, double(std::max(raster.width, raster.height)));
    longSide[index] = shortest;
  }
  const std::vector<std::function<double(std::size_t)>> sizes = {
      [&](std::size_t index) { return boxArea[index]; },
      [&](std::size_t index) { return longSide[index]; },
      [&](std::size_t index) { return std::sqrt(itemArea[index] * boxArea[index]); },
  };
  Result<PackResult> best = badArgument("no packing");
  for (const auto& size : sizes) {
    std::vector<std::size_t> order(items.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return size(a) > size(b); });
    const int limit = best ? best->sheetCount - 1 : 1 << 30;
    auto packed = packOnce(items, rasters, itemArea, order, params, gridWidth, gridHeight, halo, gridOrigin, limit);
    if (!packed) {
      if (!best && limit == (1 << 30)) best = packed;  // the error of the first order, unless another order packs
      continue;
    }
    if (!best || packed->sheetCount < best->sheetCount) best = std::move(packed);
  }
  return best;
}

}  // namespace sky
