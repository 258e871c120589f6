#include "core/pack.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <string>


namespace sky {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string millimetres(double metres) { return std::to_string(static_cast<int>(std::lround(metres * 1000))); }


// An item in one rotation, as rows of occupied cell spans relative to its own grid origin.
struct Raster {
  double rotation = 0;
  Vec2 origin = Vec2::Zero();  // the rotated frame's point at the corner of cell (0, 0)
  int width = 0, height = 0;   // cells
  std::vector<std::vector<std::pair<int, int>>> rows;  // per row: [first, last] cell, inclusive
  int cellCount = 0;
};

// Intervals [first, last] of cells, merged where they overlap or touch.
void mergeSpans(std::vector<std::pair<int, int>>& spans) {
  if (spans.empty()) return;
  std::sort(spans.begin(), spans.end());
  std::size_t kept = 0;
  for (std::size_t i = 1; i < spans.size(); ++i) {
    if (spans[i].first <= spans[kept].second + 1) {
      spans[kept].second = std::max(spans[kept].second, spans[i].second);
    } else {
      spans[++kept] = spans[i];
    }
  }
  spans.resize(kept + 1);
}

// Marks every cell the rotated polygons touch, then every cell within `halo` cells of those (a square
// dilation), so two rasters that do not share a cell keep their polygons at least 2·halo cells apart.
// Per row band [y0, y1] a polygon covers at most its cross-sections at y0 and y1 plus the x extent of its
// edges inside the band (a point inside either sees the polygon to the band's top or bottom, or the boundary
// on its way): the union of those is a conservative cover, found from each edge's own rows only.
Raster rasterize(const std::vector<Polygon2>& polygons, double rotation, int halo, double cellSize) {
  Raster raster;
  raster.rotation = rotation;
  std::vector<Polygon2> turned;
  double minX = 1e300, minY = 1e300, maxX = -1e300, maxY = -1e300;
  for (const Polygon2& polygon : polygons) {
    if (polygon.size() < 3) continue;
    turned.emplace_back();
    for (const Vec2& point : polygon) {
      const Vec2 p = rotated(point, rotation);
      turned.back().push_back(p);
      minX = std::min(minX, p.x());
      maxX = std::max(maxX, p.x());
      minY = std::min(minY, p.y());
      maxY = std::max(maxY, p.y());
    }
  }
  if (turned.empty()) return raster;
  // The grid starts `halo` cells before the polygons' corner, so the dilation stays inside it.
  raster.origin = Vec2(minX, minY) - Vec2::Constant(halo * cellSize);
  const int innerWidth = std::max(1, static_cast<int>(std::ceil((maxX - minX) / cellSize - 1e-9)));
  const int innerHeight = std::max(1, static_cast<int>(std::ceil((maxY - minY) / cellSize - 1e-9)));
  raster.width = innerWidth + 2 * halo;
  raster.height = innerHeight + 2 * halo;
  auto column = [&](double x) { return std::clamp(static_cast<int>(std::floor((x - raster.origin.x()) / cellSize)), 0, raster.width - 1); };
  const double top = raster.origin.y();
  std::vector<std::vector<std::pair<int, int>>> cover(raster.height);
  std::vector<std::vector<double>> crossings(raster.height + 1);  // per row boundary
  for (const Polygon2& polygon : turned) {
    for (auto& list : crossings) list.clear();
    int lowestBoundary = raster.height, highestBoundary = 0;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      const Vec2& a = polygon[i];
      const Vec2& b = polygon[(i + 1) % polygon.size()];
      const double low = std::min(a.y(), b.y()), high = std::max(a.y(), b.y());
      const int firstRow = std::clamp(static_cast<int>(std::floor((low - top) / cellSize)), 0, raster.height - 1);
      const int lastRow = std::clamp(static_cast<int>(std::floor((high - top) / cellSize)), 0, raster.height - 1);
      for (int row = firstRow; row <= lastRow; ++row) {
        // The edge's part inside this band, and where it crosses the band's lower boundary.
        const double y0 = top + row * cellSize, y1 = y0 + cellSize;
        double x0 = a.x(), x1 = b.x();
        if (high > low) {
          const double t0 = std::clamp((std::max(low, y0) - a.y()) / (b.y() - a.y()), 0.0, 1.0);
          const double t1 = std::clamp((std::min(high, y1) - a.y()) / (b.y() - a.y()), 0.0, 1.0);
          x0 = a.x() + t0 * (b.x() - a.x());
          x1 = a.x() + t1 * (b.x() - a.x());
        }
        cover[row].emplace_back(column(std::min(x0, x1)), column(std::max(x0, x1)));
      }
      // Crossings of the row boundaries y = top + k·cell (half-open, so a vertex on a boundary counts once).
      if (high > low) {
        const int firstBoundary = static_cast<int>(std::ceil((low - top) / cellSize));
        for (int boundary = std::max(firstBoundary, 0); boundary <= raster.height; ++boundary) {
          const double y = top + boundary * cellSize;
          if (y >= high) break;
          if (y < low) continue;
          crossings[boundary].push_back(a.x() + (y - a.y()) / (b.y() - a.y()) * (b.x() - a.x()));
          lowestBoundary = std::min(lowestBoundary, boundary);
          highestBoundary = std::max(highestBoundary, boundary);
        }
      }
    }
    for (int boundary = lowestBoundary; boundary <= highestBoundary; ++boundary) {
      auto& list = crossings[boundary];
      std::sort(list.begin(), list.end());
      for (std::size_t i = 0; i + 1 < list.size(); i += 2) {
        const std::pair<int, int> span(column(list[i]), column(list[i + 1]));
        if (boundary < raster.height) cover[boundary].push_back(span);  // the top of band `boundary`
        if (boundary > 0) cover[boundary - 1].push_back(span);          // the bottom of the band above
      }
    }
  }
  for (auto& spans : cover) mergeSpans(spans);
  // Square dilation by `halo` cells: spans grow sideways, then each row takes its neighbours' spans.
  raster.rows.assign(raster.height, {});
  for (int row = 0; row < raster.height; ++row) {
    auto& out = raster.rows[row];
    for (int other = std::max(0, row - halo); other <= std::min(raster.height - 1, row + halo); ++other) {
      for (const auto& [first, last] : cover[other]) {
        out.emplace_back(std::max(0, first - halo), std::min(raster.width - 1, last + halo));
      }
    }
    mergeSpans(out);
    for (const auto& [first, last] : out) raster.cellCount += last - first + 1;
  }
  return raster;
}

// One sheet's occupancy; `lastOccupied[row][column]` is the largest occupied column ≤ column (or -1), which
// lets a failed position jump straight past the cell that blocked it.
struct SheetGrid {
  int width = 0, height = 0;
  std::vector<std::uint8_t> occupied;
  std::vector<int> lastOccupied;
  int occupiedCount = 0;

  SheetGrid(int gridWidth, int gridHeight)
      : width(gridWidth), height(gridHeight), occupied(std::size_t(gridWidth) * gridHeight, 0),
        lastOccupied(std::size_t(gridWidth) * gridHeight, -1) {}

  // -1 when the raster fits at (column, row); otherwise the next column worth trying.
  int conflict(const Raster& raster, int column, int row, int& hintRow) const {
    for (int step = 0; step < raster.height; ++step) {
      const int itemRow = (hintRow + step) % raster.height;
      const int* last = &lastOccupied[std::size_t(row + itemRow) * width];
      for (const auto& [first, lastCell] : raster.rows[itemRow]) {
        const int blocker = last[column + lastCell];
        if (blocker >= column + first) {
          hintRow = itemRow;
          return blocker - first + 1;
        }
      }
    }
    return -1;
  }

  void place(const Raster& raster, int column, int row) {
    for (int itemRow = 0; itemRow < raster.height; ++itemRow) {
      const std::size_t base = std::size_t(row + itemRow) * width;
      for (const auto& [first, lastCell] : raster.rows[itemRow]) {
        for (int cell = column + first; cell <= column + lastCell; ++cell) {
          if (!occupied[base + cell]) ++occupiedCount;
          occupied[base + cell] = 1;
        }
      }
      int last = -1;
      for (int cell = 0; cell < width; ++cell) {
        if (occupied[base + cell]) last = cell;
        lastOccupied[base + cell] = last;
      }
    }
  }
};

struct Position {
  int column = -1, row = -1;
};

// The first position in scan order (top row first, then leftmost) whose bottom stays above `bottomLimit`.
Position firstFit(const SheetGrid& grid, const Raster& raster, int bottomLimit) {
  if (raster.width > grid.width || raster.height > grid.height) return {};
  int hintRow = 0;
  for (int row = 0; row + raster.height <= grid.height && row + raster.height < bottomLimit; ++row) {
    int column = 0;
    while (column + raster.width <= grid.width) {
      const int next = grid.conflict(raster, column, row, hintRow);
      if (next < 0) return {column, row};
      column = std::max(next, column + 1);
    }
  }
  return {};
}

std::vector<double> candidateRotations(const std::vector<Polygon2>& polygons) {
  std::vector<double> rotations = {0, kPi / 2, kPi, 3 * kPi / 2};
  Vec2 mean = Vec2::Zero();
  int count = 0;
  for (const auto& polygon : polygons) {
    for (const auto& point : polygon) {
      mean += point;
      ++count;
    }
  }
  if (count >= 3) {
    mean /= count;
    Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
    for (const auto& polygon : polygons) {
      for (const auto& point : polygon) covariance += (point - mean) * (point - mean).transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(covariance);
    const Vec2 major = solver.eigenvectors().col(1);
    const double alignMajorWithX = -std::atan2(major.y(), major.x());
    for (int quarter = 0; quarter < 4; ++quarter) {
      double angle = std::fmod(alignMajorWithX + quarter * kPi / 2 + 4 * kPi, 2 * kPi);
      bool known = false;
      for (double existing : rotations) {
        const double difference = std::abs(std::remainder(angle - existing, 2 * kPi));
        known = known || difference < 1e-3;
      }
      if (!known) rotations.push_back(angle);
    }
  }
  return rotations;
}

}  // namespace

Vec2 PackPlacement::apply(const Vec2& point) const { return rotated(point, rotation) + translation; }

// Inputs: items (polygons in their frames) and the sheet's usable rectangle. Output: a placement per item.
// Method: bottom-left fill on an occupancy raster, larger items first, several rotations, first sheet that
// takes the item (see the header).
Result<PackResult> packOnSheets(const std::vector<PackItem>& items, const PackParams& params) {
  const Vec2 usable = params.usableMax - params.usableMin;
  if (!(params.cellSize > 0) || !(usable.x() > params.cellSize) || !(usable.y() > params.cellSize)) {
    return badArgument("the sheet has no usable area inside its margins (" + millimetres(usable.x()) + " × " +
                       millimetres(usable.y()) + " mm); use a larger sheet or smaller margins");
  }
  // Rasters cover every cell their polygons touch, grown by half the spacing (see rasterize).
  const int halo = std::max(0, static_cast<int>(std::ceil(params.spacing / 2 / params.cellSize - 1e-9)));
  // The grid reaches `halo` cells beyond the usable rectangle on every side: an item's halo may lie in the
  // margin (the spacing is between items), while what it covers itself stays inside the rectangle.
  const int gridWidth = static_cast<int>(std::floor(usable.x() / params.cellSize + 1e-9)) + 2 * halo;
  const int gridHeight = static_cast<int>(std::floor(usable.y() / params.cellSize + 1e-9)) + 2 * halo;
  const Vec2 gridOrigin = params.usableMin - Vec2::Constant(halo * params.cellSize);

  std::vector<std::vector<Raster>> rasters(items.size());
  std::vector<double> itemArea(items.size(), 0);
  for (std::size_t index = 0; index < items.size(); ++index) {
    for (double rotation : candidateRotations(items[index].polygons)) {
      rasters[index].push_back(rasterize(items[index].polygons, rotation, halo, params.cellSize));
    }
    for (const auto& polygon : items[index].polygons) itemArea[index] += std::abs(signedArea(polygon));
  }
  std::vector<std::size_t> order(items.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return itemArea[a] > itemArea[b]; });

  // Bottom-left fill decides well for some shapes and badly for others (it likes to lay a tall piece down),
  // so three placement rules run and the one with the fewest sheets (then the emptiest last sheet) wins.
  enum class Rule { LowestBottom, ScanOrder, LeftmostRight };
  std::optional<PackResult> best;
  double bestLastFill = 0;
  for (Rule rule : {Rule::ScanOrder, Rule::LowestBottom, Rule::LeftmostRight}) {
    PackResult result;
    result.placements.resize(items.size());
    std::vector<SheetGrid> sheets;
    for (std::size_t index : order) {
      bool placed = false;
      for (std::size_t sheet = 0; sheet <= sheets.size() && !placed; ++sheet) {
        if (sheet == sheets.size()) {
          if (static_cast<int>(sheets.size()) >= params.maximumSheets) {
            return cannotBuild("the pieces need more than " + std::to_string(params.maximumSheets) +
                               " sheets; use a larger sheet or a smaller lantern");
          }
          sheets.emplace_back(gridWidth, gridHeight);
        }
        int bestRaster = -1;
        Position bestPosition;
        long long bestScore = 0;
        for (std::size_t option = 0; option < rasters[index].size(); ++option) {
          const Raster& raster = rasters[index][option];
          // A sheet with fewer free cells than the item covers cannot take it: no scan needed.
          if (raster.cellCount > gridWidth * gridHeight - sheets[sheet].occupiedCount) continue;
          const int bottomLimit = rule == Rule::LowestBottom && bestRaster >= 0 ? int(bestScore / (gridWidth + 1)) + 1
                                                                               : gridHeight + 1;
          const Position position = firstFit(sheets[sheet], raster, bottomLimit);
          if (position.column < 0) continue;
          long long score = 0;
          switch (rule) {
            case Rule::LowestBottom:
              score = (long long)(position.row + raster.height) * (gridWidth + 1) + position.column;
              break;
            case Rule::ScanOrder:
              score = (long long)position.row * (gridWidth + 1) + position.column;
              break;
            case Rule::LeftmostRight:
              score = (long long)(position.column + raster.width) * (gridHeight + 1) + position.row;
              break;
          }
          if (bestRaster < 0 || score < bestScore) {
            bestScore = score;
            bestPosition = position;
            bestRaster = static_cast<int>(option);
          }
        }
        if (bestRaster < 0) {
          if (sheets[sheet].occupiedCount == 0) {
            const Raster& upright = rasters[index][0];
            return cannotBuild("piece " + items[index].name + " (" + millimetres((upright.width - 2 * halo) * params.cellSize) +
                               " × " + millimetres((upright.height - 2 * halo) * params.cellSize) +
                               " mm with its tabs) does not fit the sheet's usable " + millimetres(usable.x()) +
                               " × " + millimetres(usable.y()) +
                               " mm in any rotation; use a larger sheet or more, smaller pieces");
          }
          continue;
        }
        const Raster& raster = rasters[index][bestRaster];
        sheets[sheet].place(raster, bestPosition.column, bestPosition.row);
        PackPlacement& placement = result.placements[index];
        placement.sheet = static_cast<int>(sheet);
        placement.rotation = raster.rotation;
        placement.translation =
            gridOrigin + Vec2(bestPosition.column, bestPosition.row) * params.cellSize - raster.origin;
        placed = true;
      }
    }
    result.sheetCount = static_cast<int>(sheets.size());
    result.sheetFill.assign(sheets.size(), 0);
    for (std::size_t index = 0; index < items.size(); ++index) {
      result.sheetFill[result.placements[index].sheet] += itemArea[index] / (usable.x() * usable.y());
    }
    const double lastFill = result.sheetFill.empty() ? 0 : result.sheetFill.back();
    if (!best || result.sheetCount < best->sheetCount ||
        (result.sheetCount == best->sheetCount && lastFill < bestLastFill)) {
      best = std::move(result);
      bestLastFill = lastFill;
    }
  }
  return std::move(*best);
}

}  // namespace sky
