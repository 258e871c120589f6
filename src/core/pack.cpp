#include "core/pack.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <string>

#include "clipper.hpp"

namespace sky {
namespace {

constexpr double kClipperScale = 1e7;
constexpr double kPi = 3.14159265358979323846;

std::string millimetres(double metres) { return std::to_string(static_cast<int>(std::lround(metres * 1000))); }

Vec2 rotated(const Vec2& point, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * point.x() - s * point.y(), s * point.x() + c * point.y()};
}

// An item in one rotation, as rows of occupied cell spans relative to its own grid origin.
struct Raster {
  double rotation = 0;
  Vec2 origin = Vec2::Zero();  // the rotated frame's point at the corner of cell (0, 0)
  int width = 0, height = 0;   // cells
  std::vector<std::vector<std::pair<int, int>>> rows;  // per row: [first, last] cell, inclusive
  int cellCount = 0;
};

// Grows the rotated polygons by `grow` (Clipper, round joins), then marks every cell whose centre lies inside.
Raster rasterize(const std::vector<Polygon2>& polygons, double rotation, double grow, double cellSize) {
  ClipperLib::Paths paths;
  for (const Polygon2& polygon : polygons) {
    if (polygon.size() < 3) continue;
    ClipperLib::Path path;
    for (const Vec2& point : polygon) {
      const Vec2 turned = rotated(point, rotation);
      path.emplace_back(static_cast<ClipperLib::cInt>(std::llround(turned.x() * kClipperScale)),
                        static_cast<ClipperLib::cInt>(std::llround(turned.y() * kClipperScale)));
    }
    paths.push_back(std::move(path));
  }
  ClipperLib::Paths grown;
  ClipperLib::ClipperOffset offset(2.0, 0.1 * cellSize * kClipperScale);
  offset.AddPaths(paths, ClipperLib::jtRound, ClipperLib::etClosedPolygon);
  offset.Execute(grown, grow * kClipperScale);

  Raster raster;
  raster.rotation = rotation;
  if (grown.empty()) return raster;
  double minX = 1e300, minY = 1e300, maxX = -1e300, maxY = -1e300;
  for (const auto& path : grown) {
    for (const auto& point : path) {
      minX = std::min(minX, point.X / kClipperScale);
      maxX = std::max(maxX, point.X / kClipperScale);
      minY = std::min(minY, point.Y / kClipperScale);
      maxY = std::max(maxY, point.Y / kClipperScale);
    }
  }
  raster.origin = Vec2(minX, minY);
  raster.width = std::max(1, static_cast<int>(std::ceil((maxX - minX) / cellSize)));
  raster.height = std::max(1, static_cast<int>(std::ceil((maxY - minY) / cellSize)));
  raster.rows.resize(raster.height);
  std::vector<double> crossings;
  for (int row = 0; row < raster.height; ++row) {
    const double y = minY + (row + 0.5) * cellSize;
    crossings.clear();
    for (const auto& path : grown) {
      for (std::size_t i = 0; i < path.size(); ++i) {
        const auto& a = path[i];
        const auto& b = path[(i + 1) % path.size()];
        const double ay = a.Y / kClipperScale, by = b.Y / kClipperScale;
        if ((ay <= y) == (by <= y)) continue;
        const double t = (y - ay) / (by - ay);
        crossings.push_back(a.X / kClipperScale + t * (b.X - a.X) / kClipperScale);
      }
    }
    std::sort(crossings.begin(), crossings.end());
    for (std::size_t i = 0; i + 1 < crossings.size(); i += 2) {
      const int first = static_cast<int>(std::ceil((crossings[i] - minX) / cellSize - 0.5));
      const int last = static_cast<int>(std::floor((crossings[i + 1] - minX) / cellSize - 0.5));
      if (last < first) continue;
      raster.rows[row].emplace_back(std::max(0, first), std::min(raster.width - 1, last));
      raster.cellCount += last - first + 1;
    }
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
  const int gridWidth = static_cast<int>(std::floor(usable.x() / params.cellSize + 1e-9));
  const int gridHeight = static_cast<int>(std::floor(usable.y() / params.cellSize + 1e-9));
  // Growing by half the spacing plus a cell's half diagonal makes the raster conservative (see the header).
  const double grow = params.spacing / 2 + 0.75 * params.cellSize;

  std::vector<std::vector<Raster>> rasters(items.size());
  std::vector<double> itemArea(items.size(), 0);
  for (std::size_t index = 0; index < items.size(); ++index) {
    for (double rotation : candidateRotations(items[index].polygons)) {
      rasters[index].push_back(rasterize(items[index].polygons, rotation, grow, params.cellSize));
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
            return cannotBuild("piece " + items[index].name + " (" + millimetres(upright.width * params.cellSize) +
                               " × " + millimetres(upright.height * params.cellSize) +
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
            params.usableMin + Vec2(bestPosition.column, bestPosition.row) * params.cellSize - raster.origin;
        placed = true;
      }
    }
    result.sheetCount = static_cast<int>(sheets.size());
    for (const SheetGrid& sheet : sheets) {
      result.sheetFill.push_back(double(sheet.occupiedCount) / (double(gridWidth) * gridHeight));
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
