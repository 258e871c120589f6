#include "core/layout.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include "core/pack.h"
#include "core/units.h"

namespace sky {
namespace {

constexpr double kPi = 3.14159265358979323846;


// Piece frame (y up) to sheet frame (y down) for directions: mirror, then rotate.
Vec2 directionToSheet(const Vec2& direction, double rotation) {
  return rotated(Vec2(direction.x(), -direction.y()), rotation);
}


double distanceToSegment(const Vec2& point, const Vec2& a, const Vec2& b) {
  const Vec2 along = b - a;
  const double lengthSquared = along.squaredNorm();
  const double t = lengthSquared > 0 ? std::clamp((point - a).dot(along) / lengthSquared, 0.0, 1.0) : 0.0;
  return (point - (a + t * along)).norm();
}

double distanceToOutline(const Polygon2& polygon, const Vec2& point) {
  double nearest = 1e300;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    nearest = std::min(nearest, distanceToSegment(point, polygon[i], polygon[(i + 1) % polygon.size()]));
  }
  return nearest;
}

// Signed clearance: distance to the outline inside, negative outside.
double clearance(const Polygon2& polygon, const Vec2& point) {
  const double distance = distanceToOutline(polygon, point);
  return insidePolygon(polygon, point) ? distance : -distance;
}

// The interior point farthest from the outline, among triangle centroids and edge midpoints (at most about
// 120 of them, spread over the piece) refined by a few steps of local search: where the piece id has most room.
Vec2 roomiestPoint(const Piece& piece, const Polygon2& outline, double& room) {
  Vec2 best = outline.front();
  room = -1;
  auto consider = [&](const Vec2& point) {
    const double value = clearance(outline, point);
    if (value > room) {
      room = value;
      best = point;
    }
  };
  const std::size_t stride = std::max<std::size_t>(1, piece.triangles.size() / 60);
  for (std::size_t index = 0; index < piece.triangles.size(); index += stride) {
    const Triangle& triangle = piece.triangles[index];
    const Vec2& a = piece.positions2d[triangle[0]];
    const Vec2& b = piece.positions2d[triangle[1]];
    const Vec2& c = piece.positions2d[triangle[2]];
    consider((a + b + c) / 3);
    consider((a + b) / 2);
  }
  double step = std::max(room, 1e-3) / 2;
  for (int round = 0; round < 16; ++round) {
    const Vec2 centre = best;
    for (int k = 0; k < 8; ++k) consider(centre + step * Vec2(std::cos(k * kPi / 4), std::sin(k * kPi / 4)));
    if (best == centre) step /= 2;
  }
  return best;
}

// The lantern's up direction (+Z) drawn on the piece, in its own frame: per triangle, the 2D image of the
// tangential part of +Z, summed with area weights. Zero for a piece lying flat (a horizontal top cap).
Vec2 upOnPiece(const Piece& piece) {
  Vec2 sum = Vec2::Zero();
  double weight = 0;
  for (const Triangle& triangle : piece.triangles) {
    const Vec3 e1 = piece.positions3d[triangle[1]] - piece.positions3d[triangle[0]];
    const Vec3 e2 = piece.positions3d[triangle[2]] - piece.positions3d[triangle[0]];
    const Vec2 f1 = piece.positions2d[triangle[1]] - piece.positions2d[triangle[0]];
    const Vec2 f2 = piece.positions2d[triangle[2]] - piece.positions2d[triangle[0]];
    const double area = e1.cross(e2).norm() / 2;
    if (area <= 1e-14) continue;
    // Solve up_tangent = α e1 + β e2 in the least-squares sense (the Gram system of e1, e2).
    Eigen::Matrix2d gram;
    gram << e1.dot(e1), e1.dot(e2), e1.dot(e2), e2.dot(e2);
    const Vec2 rhs(e1.z(), e2.z());
    const Vec2 coefficients = gram.ldlt().solve(rhs);
    sum += area * (coefficients.x() * f1 + coefficients.y() * f2);
    weight += area;
  }
  if (weight <= 0) return Vec2::Zero();
  return sum / weight;
}

// Reading direction in the sheet frame: left to right, or bottom to top for vertical text.
Vec2 readable(Vec2 direction) {
  direction.normalize();
  if (direction.x() < -1e-9 || (std::abs(direction.x()) <= 1e-9 && direction.y() > 0)) direction = -direction;
  return direction;
}

std::vector<OutlineChain> seamChains(const Piece& piece) {
  std::vector<OutlineChain> chains = outlineChains(piece);
  chains.erase(std::remove_if(chains.begin(), chains.end(), [](const OutlineChain& chain) { return chain.seam < 0; }),
               chains.end());
  return chains;
}

// Douglas–Peucker on the run first..last of `points` (closed loop indices taken modulo its size): marks the
// points that stay.
void keepFarthest(const Polygon2& points, int first, int last, double tolerance, std::vector<bool>& keep) {
  const int count = static_cast<int>(points.size());
  while (last - first > 1) {
    const Vec2& a = points[first % count];
    const Vec2& b = points[last % count];
    int farthest = -1;
    double distance = tolerance;
    for (int i = first + 1; i < last; ++i) {
      const double d = distanceToSegment(points[i % count], a, b);
      if (d > distance) {
        distance = d;
        farthest = i;
      }
    }
    if (farthest < 0) return;
    keep[farthest % count] = true;
    keepFarthest(points, first, farthest, tolerance, keep);
    first = farthest;
  }
}

// A closed line with the points that lie within `tolerance` of the line through their neighbours left out:
// the cut of a piece from a fine mesh has thousands of nearly collinear points, and every one of them is a
// drawing command in each file. The loop is split at its first point and the point farthest from it.
Polygon2 simplifiedLoop(const Polygon2& loop, double tolerance) {
  const int count = static_cast<int>(loop.size());
  if (count <= 4 || !(tolerance > 0)) return loop;
  int far = 0;
  for (int i = 1; i < count; ++i) {
    if ((loop[i] - loop[0]).squaredNorm() > (loop[far] - loop[0]).squaredNorm()) far = i;
  }
  std::vector<bool> keep(count, false);
  keep[0] = keep[far] = true;
  keepFarthest(loop, 0, far, tolerance, keep);
  keepFarthest(loop, far, count, tolerance, keep);
  Polygon2 out;
  for (int i = 0; i < count; ++i) {
    if (keep[i]) out.push_back(loop[i]);
  }
  return out.size() >= 3 ? out : loop;
}

// Whether two labels' boxes overlap (defined below).
bool labelsCollide(const Label& first, const Label& second);

// Seam number labels, just inside each chain, appended to `labels` (sheet coordinates): per chain the places
// worth trying, best first (the middle by arc length, then further along either way, then smaller), the first
// that stays clear of the labels already on the piece (on a narrow strip the numbers of its two long sides
// and its id otherwise print over each other). A place is worked out (shrunk to fit a narrow piece) only
// when the ones before it collide: most chains take the first. `toSheet` maps a piece-frame label.
// Only a cut stretch gets a number (see below): a slit left whole has no edge to match.
template <class ToSheet>
void addSeamLabels(const Piece& piece, const Polygon2& outline, const std::set<int>& wholeEdges, const ToSheet& toSheet,
                   std::vector<Label>& labels) {
  const int count = static_cast<int>(outline.size());
  for (OutlineChain chain : seamChains(piece)) {
    // The number goes beside the chain's longest stretch that is cut: where a slit is left whole there is
    // no edge to match (a chain left whole all along gets none).
    std::vector<int> longest, current;
    double longestLength = 0, currentLength = 0;
    for (std::size_t slot = 0; slot <= chain.edges.size(); ++slot) {
      if (slot < chain.edges.size() && !wholeEdges.count(chain.edges[slot])) {
        current.push_back(chain.edges[slot]);
        currentLength += (outline[(chain.edges[slot] + 1) % count] - outline[chain.edges[slot]]).norm();
        continue;
      }
      if (!current.empty() && currentLength > longestLength) {
        longest = current;
        longestLength = currentLength;
      }
      current.clear();
      currentLength = 0;
    }
    if (longest.empty()) continue;
    chain.edges = longest;
    double total = 0;
    for (int edge : chain.edges) total += (outline[(edge + 1) % count] - outline[edge]).norm();
    auto pointAt = [&](double position, Vec2& along) {
      double walked = 0;
      along = Vec2(1, 0);
      for (int edge : chain.edges) {
        const Vec2& a = outline[edge];
        const Vec2& b = outline[(edge + 1) % count];
        const double length = (b - a).norm();
        if (walked + length >= position && length > 0) {
          along = (b - a) / length;
          return Vec2(a + (b - a) * ((position - walked) / length));
        }
        walked += length;
      }
      return outline[chain.edges.front()];
    };
    Label first;
    bool placed = false;
    for (double scale : {1.0, 0.7}) {
      for (double fraction : {0.5, 0.3, 0.7, 0.15, 0.85}) {
        if (placed) break;
        Vec2 along;
        const Vec2 at = pointAt(total * fraction, along);
        const Vec2 inward(-along.y(), along.x());
        Label label;
        label.kind = LabelKind::Seam;
        label.seam = chain.seam;
        label.text = std::to_string(chain.seam);
        label.direction = along;
        // Large enough to read, small enough to stay near its edge; shrink inward for narrow pieces.
        label.height = scale * std::clamp(0.3 * total, 0.0025, 0.006);
        label.position = at + inward * (0.0025 + label.height / 2);
        for (int attempt = 0; attempt < 4 && clearance(outline, label.position) < label.height * 0.4; ++attempt) {
          label.height *= 0.8;
          label.position = at + inward * (0.0015 + label.height / 2);
        }
        label = toSheet(label);
        if (scale == 1.0 && fraction == 0.5) first = label;
        if (std::none_of(labels.begin(), labels.end(), [&](const Label& other) { return labelsCollide(label, other); })) {
          labels.push_back(label);
          placed = true;
        }
      }
    }
    if (!placed) labels.push_back(first);
  }
}

// Whether two labels' boxes (text width by about the cap height, with a little room) overlap: separating
// axes of two rectangles.
bool labelsCollide(const Label& first, const Label& second) {
  struct Box {
    Vec2 centre, along, across;
    double halfLength, halfHeight;
  };
  auto boxOf = [](const Label& label) {
    const Vec2 along = label.direction.norm() > 0 ? Vec2(label.direction.normalized()) : Vec2(1, 0);
    return Box{label.position, along, Vec2(-along.y(), along.x()),
               0.5 * 0.58 * label.height * double(label.text.size()) + 0.0005, 0.5 * 0.8 * label.height + 0.0003};
  };
  const Box a = boxOf(first), b = boxOf(second);
  const Vec2 offset = b.centre - a.centre;
  for (const Vec2& axis : {a.along, a.across, b.along, b.across}) {
    const double reachA = a.halfLength * std::abs(a.along.dot(axis)) + a.halfHeight * std::abs(a.across.dot(axis));
    const double reachB = b.halfLength * std::abs(b.along.dot(axis)) + b.halfHeight * std::abs(b.across.dot(axis));
    if (std::abs(offset.dot(axis)) > reachA + reachB) return false;
  }
  return true;
}

// Top piece first; then always the highest piece glued to one already placed, so the lantern grows from
// its crown down to the ring in one connected shell.
std::vector<std::string> buildOrder(const PieceSet& pieces) {
  const int count = static_cast<int>(pieces.pieces.size());
  std::vector<double> top(count, -1e300);
  std::map<int, std::set<int>> piecesOfSeam;
  for (int index = 0; index < count; ++index) {
    // The mean height: a flat cap is above the gores that share its rim.
    double sum = 0;
    for (const Vec3& point : pieces.pieces[index].positions3d) sum += point.z();
    top[index] = pieces.pieces[index].positions3d.empty() ? 0 : sum / pieces.pieces[index].positions3d.size();
    for (int seam : pieces.pieces[index].outlineSeam) {
      if (seam >= 0) piecesOfSeam[seam].insert(index);
    }
  }
  std::vector<std::set<int>> neighbours(count);
  for (const auto& entry : piecesOfSeam) {
    for (int a : entry.second) {
      for (int b : entry.second) {
        if (a != b) neighbours[a].insert(b);
      }
    }
  }
  std::vector<bool> built(count, false), reachable(count, false);
  std::vector<std::string> order;
  for (int step = 0; step < count; ++step) {
    int next = -1;
    for (int index = 0; index < count; ++index) {
      if (built[index]) continue;
      const bool connected = reachable[index];
      const bool nextConnected = next >= 0 && reachable[next];
      if (next < 0 || (connected && !nextConnected) || (connected == nextConnected && top[index] > top[next])) {
        next = index;
      }
    }
    built[next] = true;
    for (int neighbour : neighbours[next]) reachable[neighbour] = true;
    order.push_back(pieces.pieces[next].name);
  }
  return order;
}

Label pageLabel(const std::string& text, const Vec2& position, double height) {
  Label label;
  label.kind = LabelKind::Page;
  label.text = text;
  label.position = position;
  label.height = height;
  return label;
}

// Roughly the width of a Helvetica line: enough to centre a left-aligned legend.
double textWidth(const std::string& text, double height) { return 0.55 * height * double(text.size()); }

// The legend at the bottom of a page: number, model, sheet and tile on the left; the scale bar on the right.
void addLegend(Page& page, int pageCount, int sheetCount, const std::string& modelName, double left,
               double right, double bottom, double footerHeight) {
  std::string text = "page " + std::to_string(page.number) + " of " + std::to_string(pageCount);
  if (!modelName.empty()) text += "  -  " + modelName;
  text += "  -  sheet " + std::to_string(page.sheet + 1) + " of " + std::to_string(sheetCount);
  if (!page.tileName.empty()) text += "  -  tile " + page.tileName;
  const double height = std::min(0.0035, footerHeight * 0.3);
  const double baseline = bottom - footerHeight * 0.5;
  page.labels.push_back(pageLabel(text, Vec2(left + textWidth(text, height) / 2, baseline), height));
  page.scaleBarStart = Vec2(right - page.scaleBarLength, bottom - footerHeight * 0.2);
  page.labels.push_back(pageLabel("50 mm - print at 100%",
                                  Vec2(right - page.scaleBarLength / 2, bottom - footerHeight * 0.62), height));
}

// A glue strip on its sheet, with its labels: the seam number on one half, "glue strip" (on a short patch
// "glue") on the other, both along the strip at its middle, as large as the strip's length and width allow.
PatternGlueStrip placedGlueStrip(const GlueStrip& strip, const std::string& pieceId, const PackPlacement& placement,
                                 double tabWidth) {
  PatternGlueStrip placed;
  placed.seam = strip.seam;
  placed.piece = strip.piece;
  placed.pieceId = pieceId;
  placed.edges = strip.edges;
  placed.sheet = placement.sheet;
  placed.rotation = placement.rotation;
  placed.translation = placement.translation;
  placed.length = strip.length;
  for (const Vec2& point : strip.polygon) placed.polygon.push_back(placed.toSheet(point));
  for (const Vec2& point : strip.centre) placed.centre.push_back(placed.toSheet(point));
  // The middle of the centre line by arc length, and the direction there.
  double walked = 0;
  Vec2 middle = placed.centre.front(), along(1, 0);
  for (std::size_t i = 1; i < placed.centre.size(); ++i) {
    const Vec2 segment = placed.centre[i] - placed.centre[i - 1];
    const double length = segment.norm();
    if (length <= 0) continue;
    if (walked + length >= strip.length / 2) {
      along = segment / length;
      middle = placed.centre[i - 1] + segment * ((strip.length / 2 - walked) / length);
      break;
    }
    walked += length;
  }
  along = readable(along);
  const Vec2 across(-along.y(), along.x());
  const double room = std::max(strip.length, 0.008) * 0.85;  // a short seam's strip is made 8 mm long
  auto add = [&](const std::string& text, double largest, double side) {
    Label label;
    label.kind = text.rfind("glue", 0) == 0 ? LabelKind::GlueStrip : LabelKind::Seam;
    label.seam = strip.seam;
    label.text = text;
    label.height = std::min({largest, 0.55 * tabWidth, room / (0.58 * double(text.size()))});
    label.direction = along;
    label.position = middle + side * across * (tabWidth / 2);
    placed.labels.push_back(label);
  };
  add(std::to_string(strip.seam), 0.005, -1);
  // A patch under a short seam has no room for the words at a readable size.
  add(room < 0.6 * 0.0025 * 10 ? "glue" : "glue strip", 0.0032, 1);
  return placed;
}

}  // namespace

Vec2 PatternGlueStrip::toSheet(const Vec2& point) const { return rotated(point, rotation) + translation; }

Vec2 PatternPiece::toSheet(const Vec2& point) const {
  return rotated(Vec2(point.x(), -point.y()), rotation) + translation;
}

Polygon2 PatternPiece::outlinePolygon() const {
  Polygon2 polygon;
  for (int vertex : outline) polygon.push_back(positions2d[vertex]);
  return polygon;
}

// Inputs: a piece (3D and 2D positions) and the threshold. Output: its fold lines in its own frame.
// Method: the dihedral angle between the two triangles of each interior edge; the sign from where the far
// vertex of the second triangle lies relative to the first triangle's plane.
std::vector<FoldLine> pieceFolds(const Piece& piece, double thresholdDegrees) {
  Mesh mesh;
  mesh.positions = piece.positions3d;
  mesh.triangles = piece.triangles;
  const EdgeTopology topology = edgeTopology(mesh);
  std::vector<FoldLine> folds;
  for (std::size_t edge = 0; edge < topology.edges.size(); ++edge) {
    if (topology.edgeTriangles[edge].size() != 2) continue;
    const int first = topology.edgeTriangles[edge][0], second = topology.edgeTriangles[edge][1];
    const Vec3 firstNormal = triangleNormal(mesh, first), secondNormal = triangleNormal(mesh, second);
    if (firstNormal.isZero() || secondNormal.isZero()) continue;
    const double angle = std::acos(std::clamp(firstNormal.dot(secondNormal), -1.0, 1.0)) * 180 / kPi;
    if (angle <= thresholdDegrees) continue;
    const auto [a, b] = topology.edges[edge];
    int far = -1;
    for (int vertex : mesh.triangles[second]) {
      if (vertex != a && vertex != b) far = vertex;
    }
    const bool convex = firstNormal.dot(mesh.positions[far] - mesh.positions[a]) < 0;
    FoldLine fold;
    fold.from = piece.positions2d[a];
    fold.to = piece.positions2d[b];
    fold.kind = convex ? FoldKind::Mountain : FoldKind::Valley;  // seen from the printed side: outside
    fold.angleDegrees = angle;
    folds.push_back(fold);
  }
  return folds;
}

Result<std::string> printModeOf(const LayoutParams& params) {
  const bool sheetFitsPage = (params.sheetWidth <= params.pageWidth + 1e-9 && params.sheetHeight <= params.pageHeight + 1e-9) ||
                             (params.sheetWidth <= params.pageHeight + 1e-9 && params.sheetHeight <= params.pageWidth + 1e-9);
  if (params.printMode == "auto") return std::string(sheetFitsPage ? "direct" : "tiled");
  if (params.printMode != "direct" && params.printMode != "tiled") {
    return badArgument("unknown print mode \"" + params.printMode + "\"; use direct, tiled or auto");
  }
  return params.printMode;
}

TabParams tabParamsOf(const LayoutParams& params) {
  TabParams tabParams;
  tabParams.tabWidth = params.tabWidth;
  tabParams.ringTabWidth = std::max(params.tabWidth * 1.8, 0.012);
  return tabParams;
}

Result<std::pair<Vec2, Vec2>> usableSheetArea(const LayoutParams& params) {
  auto mode = printModeOf(params);
  if (!mode) return mode.error();
  const double legend = *mode == "direct" ? params.footerHeight : 0;
  return std::pair<Vec2, Vec2>{Vec2(params.sheetMargin, params.sheetMargin),
                               Vec2(params.sheetWidth - params.sheetMargin, params.sheetHeight - params.sheetMargin - legend)};
}

Result<Vec2> pieceRoomOnSheet(const LayoutParams& params) {
  auto area = usableSheetArea(params);
  if (!area) return area.error();
  const TabParams tabs = tabParamsOf(params);
  const double widestTab = std::max(tabs.tabWidth, tabs.ringTabWidth);
  return Vec2(area->second - area->first - Vec2::Constant(2 * widestTab + params.cellSize));
}

// Inputs: the pieces and the layout parameters. Output: the pattern's sheets, no pages yet. Method: tabs,
// then the rest (below).
Result<Pattern> layoutSheets(const PieceSet& pieces, const LayoutParams& params) {
  if (pieces.pieces.empty()) return invalidInput("there are no pieces to lay out");
  auto tabs = glueTabs(pieces, tabParamsOf(params));
  if (!tabs) return tabs.error();
  return layoutSheets(pieces, *tabs, params);
}

// Inputs: the pieces, their tabs and the layout parameters. Output: the pattern's sheets. Method: packing
// (pieces with their tabs, then the glue strips), labels and folds.
Result<Pattern> layoutSheets(const PieceSet& pieces, const TabsResult& tabResult, const LayoutParams& params) {
  if (pieces.pieces.empty()) return invalidInput("there are no pieces to lay out");
  if (tabResult.tabsOfPiece.size() != pieces.pieces.size()) {
    return invalidInput("the tabs were made for " + std::to_string(tabResult.tabsOfPiece.size()) + " pieces, not " +
                        std::to_string(pieces.pieces.size()) + "; make them again for these pieces");
  }
  const TabsResult* tabs = &tabResult;
  if (!(params.sheetWidth > 2 * params.sheetMargin) || !(params.sheetHeight > 2 * params.sheetMargin + params.footerHeight)) {
    return badArgument("the sheet (" + millimetreText(params.sheetWidth) + " × " + millimetreText(params.sheetHeight) +
                       " mm) is smaller than its margins; use a larger sheet or smaller margins");
  }
  auto usable = usableSheetArea(params);
  if (!usable) return usable.error();
  auto mode = printModeOf(params);

  // Pack in the mirrored frame (x, -y): what the packer rotates is what the sheet shows.
  std::vector<PackItem> items;
  for (std::size_t index = 0; index < pieces.pieces.size(); ++index) {
    PackItem item;
    item.name = pieces.pieces[index].name;
    auto mirror = [](Polygon2 polygon) {
      for (Vec2& point : polygon) point.y() = -point.y();
      return polygon;
    };
    item.polygons.push_back(mirror(outlinePolygon(pieces.pieces[index])));
    for (const Tab& tab : tabs->tabsOfPiece[index]) item.polygons.push_back(mirror(tab.polygon));
    items.push_back(std::move(item));
  }
  // Glue strips go unmirrored: they are printed seen from inside the lantern.
  for (const GlueStrip& strip : tabs->glueStrips) {
    items.push_back({"glue strip of seam " + std::to_string(strip.seam), {strip.polygon}, true});
  }
  PackParams packParams;
  packParams.usableMin = usable->first;
  packParams.usableMax = usable->second;
  packParams.cellSize = params.cellSize;
  packParams.spacing = params.pieceSpacing;
  auto packing = packOnSheets(items, packParams);
  if (!packing) return packing.error();

  Pattern pattern;
  pattern.modelName = params.modelName;
  pattern.sheetWidth = params.sheetWidth;
  pattern.sheetHeight = params.sheetHeight;
  pattern.sheetMargin = params.sheetMargin;
  pattern.sheetCount = packing->sheetCount;
  pattern.sheetFill = packing->sheetFill;
  pattern.printMode = *mode;
  pattern.seamTabCount = tabs->seamTabCount;
  pattern.ringTabCount = tabs->ringTabCount;
  pattern.droppedTabEdges = tabs->droppedEdgeCount;
  pattern.glueStripEdges = tabs->glueStripEdgeCount;
  pattern.seamCount = static_cast<int>(tabs->seamIds.size());
  pattern.seamsWithGlueStripsOnly = tabs->glueStripSeamCount;
  pattern.ungluedSeams = tabs->ungluedSeamCount;
  pattern.seamsLeftWhole = tabs->wholeSeamCount;
  pattern.wholeSlitLength = tabs->wholeLength;
  pattern.seamsWithTabs = pattern.seamCount - pattern.seamsWithGlueStripsOnly - pattern.ungluedSeams;
  pattern.buildOrder = buildOrder(pieces);

  for (std::size_t index = 0; index < pieces.pieces.size(); ++index) {
    const Piece& piece = pieces.pieces[index];
    const PackPlacement& placement = packing->placements[index];
    PatternPiece placed;
    placed.piece = static_cast<int>(index);
    placed.id = piece.name;
    placed.sheet = placement.sheet;
    placed.rotation = placement.rotation;
    placed.translation = placement.translation;
    placed.positions3d = piece.positions3d;
    placed.triangles = piece.triangles;
    placed.outline = piece.outline;
    placed.outlineSeam = piece.outlineSeam;
    for (const Vec2& point : piece.positions2d) placed.positions2d.push_back(placed.toSheet(point));

    for (const Tab& tab : tabs->tabsOfPiece[index]) {
      PlacedTab out;
      out.seam = tab.seam;
      out.outlineEdge = tab.outlineEdge;
      out.edges = tab.edges;
      for (const Vec2& point : tab.polygon) out.polygon.push_back(placed.toSheet(point));
      for (const Vec2& point : tab.fold) out.fold.push_back(placed.toSheet(point));
      out.foldFrom = placed.toSheet(tab.foldFrom);
      out.foldTo = placed.toSheet(tab.foldTo);
      out.wedgeFill = tab.wedgeFill;
      for (std::size_t k = 1; k < out.fold.size(); ++k) {
        FoldLine fold;
        fold.from = out.fold[k - 1];
        fold.to = out.fold[k];
        fold.kind = FoldKind::Tab;
        fold.angleDegrees = 180;
        placed.folds.push_back(fold);
      }
      placed.tabs.push_back(std::move(out));
      pattern.paperArea += std::abs(signedArea(tab.polygon));
    }
    {
      // The slits left whole close up: the cut goes round the piece, its tabs and those slivers.
      std::vector<Polygon2> parts = {placed.outlinePolygon()};
      for (const PlacedTab& tab : placed.tabs) parts.push_back(tab.polygon);
      for (const WholeStretch& stretch : tabs->wholeStretches) {
        if (stretch.piece != static_cast<int>(index)) continue;
        Polygon2 sliver;
        for (const Vec2& point : stretch.sliver) sliver.push_back(placed.toSheet(point));
        parts.push_back(std::move(sliver));
      }
      placed.cut = polygonUnion(parts);
      // Where flaps and the paper left whole meet at a slit's branches the union leaves specks of holes, a few
      // tenths of a millimetre across: no one can cut them, and paper that narrow is left whole anyway
      // (TabParams::wholeSlitOpening). The slots a flap leaves along a cut between two bridges are longer.
      placed.cut.erase(std::remove_if(placed.cut.begin(), placed.cut.end(),
                                      [](const Polygon2& loop) {
                                        if (loop.size() < 3) return true;  // what Clipper's cleaning left of a speck
                                        if (signedArea(loop) >= 0) return false;
                                        Vec2 low = loop.front(), high = loop.front();
                                        for (const Vec2& point : loop) {
                                          low = low.cwiseMin(point);
                                          high = high.cwiseMax(point);
                                        }
                                        return (high - low).norm() < 0.001;
                                      }),
                       placed.cut.end());
      for (Polygon2& line : placed.cut) line = simplifiedLoop(line, params.cutTolerance);
    }
    for (FoldLine fold : pieceFolds(piece, params.foldThresholdDegrees)) {
      fold.from = placed.toSheet(fold.from);
      fold.to = placed.toSheet(fold.to);
      placed.folds.push_back(fold);
      ++pattern.foldCount;
    }

    const Polygon2 outline = outlinePolygon(piece);
    pattern.paperArea += std::abs(signedArea(outline));
    // The piece id where there is most room, upright on the lantern, with an up arrow above it.
    double room = 0;
    const Vec2 centre = roomiestPoint(piece, outline, room);
    const Vec2 up = upOnPiece(piece);
    const bool hasUp = up.norm() > 0.2;  // a piece lying flat (a top cap) has no up
    const Vec2 upDirection = hasUp ? Vec2(up.normalized()) : Vec2(0, 1);
    Label idLabel;
    idLabel.kind = LabelKind::Piece;
    idLabel.text = piece.name;
    idLabel.height = std::clamp(room * 0.7, 0.003, 0.02);
    // Baseline perpendicular to up: (up.y, -up.x) in the piece frame (y up) reads left to right.
    idLabel.direction = directionToSheet(Vec2(upDirection.y(), -upDirection.x()), placed.rotation);
    idLabel.position = placed.toSheet(centre);
    if (!hasUp) idLabel.direction = Vec2(1, 0);
    placed.labels.push_back(idLabel);
    // Seam numbers, each at the first of its places that stays clear of the labels before it.
    std::set<int> wholeEdges;
    for (const WholeStretch& stretch : tabs->wholeStretches) {
      if (stretch.piece == static_cast<int>(index)) wholeEdges.insert(stretch.edges.begin(), stretch.edges.end());
    }
    addSeamLabels(piece, outline, wholeEdges, [&](Label label) {
      label.position = placed.toSheet(label.position);
      label.direction = readable(directionToSheet(label.direction, placed.rotation));
      return label;
    }, placed.labels);
    if (hasUp) {
      const double arrowLength = std::clamp(room * 0.8, 0.004, 0.02);
      for (double side : {1.0, -1.0}) {
        const Vec2 tail = centre + side * upDirection * (idLabel.height * 0.7 + 0.001) +
                          (side > 0 ? 0.0 : -arrowLength) * upDirection;
        const Vec2 head = tail + arrowLength * upDirection;
        if (clearance(outline, tail) < 0.001 || clearance(outline, head) < 0.001) continue;
        const Vec2 across(-upDirection.y(), upDirection.x());
        const double barb = arrowLength * 0.3;
        placed.marks.push_back({placed.toSheet(tail), placed.toSheet(head)});
        placed.marks.push_back({placed.toSheet(head - barb * upDirection + barb * 0.6 * across),
                                placed.toSheet(head),
                                placed.toSheet(head - barb * upDirection - barb * 0.6 * across)});
        Label upLabel;
        upLabel.kind = LabelKind::Up;
        upLabel.text = "UP";
        upLabel.height = std::clamp(arrowLength * 0.3, 0.002, 0.004);
        upLabel.direction = directionToSheet(upDirection, placed.rotation);
        upLabel.direction = readable(upLabel.direction);
        upLabel.position = placed.toSheet((tail + head) / 2 - across * (upLabel.height * 0.9));
        placed.labels.push_back(upLabel);
        break;
      }
    }
    pattern.pieces.push_back(std::move(placed));
  }
  for (std::size_t index = 0; index < tabs->glueStrips.size(); ++index) {
    pattern.glueStrips.push_back(placedGlueStrip(tabs->glueStrips[index], pieces.pieces[tabs->glueStrips[index].piece].name,
                                                 packing->placements[pieces.pieces.size() + index], params.tabWidth));
    pattern.paperArea += std::abs(signedArea(tabs->glueStrips[index].polygon));
  }
  return pattern;
}

// Inputs: a pattern's sheets and the layout parameters (the page). Output: the pattern with its pages.
// Method: direct, one page per sheet; tiled, each sheet cut into a grid of overlapping pages with marks.
Result<Pattern> paginatePattern(Pattern pattern, const LayoutParams& params) {
  auto mode = printModeOf(params);
  if (!mode) return mode.error();
  if (*mode != pattern.printMode) {
    return badArgument("the sheets were packed for " + pattern.printMode + " printing but the page asks for " + *mode +
                       "; lay the sheets out again for this page");
  }
  const bool direct = *mode == "direct";
  if (!direct && !(params.pageWidth - 2 * params.pageMargin > 2 * params.tileOverlap &&
                   params.pageHeight - 2 * params.pageMargin - params.footerHeight > 2 * params.tileOverlap)) {
    return badArgument("the page (" + millimetreText(params.pageWidth) + " × " + millimetreText(params.pageHeight) +
                       " mm) leaves no room for tiles with " + millimetreText(params.tileOverlap) +
                       " mm overlaps; use a larger page or smaller margins");
  }
  pattern.pages.clear();
  pattern.tileRows = pattern.tileColumns = 1;
  if (direct) {
    pattern.pageWidth = params.sheetWidth;
    pattern.pageHeight = params.sheetHeight;
    pattern.pageMargin = params.pageMargin;
    for (int sheet = 0; sheet < pattern.sheetCount; ++sheet) {
      Page page;
      page.number = sheet + 1;
      page.sheet = sheet;
      page.width = params.sheetWidth;
      page.height = params.sheetHeight;
      page.contentSize = Vec2(params.sheetWidth, params.sheetHeight);
      addLegend(page, pattern.sheetCount, pattern.sheetCount, params.modelName, params.sheetMargin,
                params.sheetWidth - params.sheetMargin, params.sheetHeight - params.sheetMargin, params.footerHeight);
      pattern.pages.push_back(std::move(page));
    }
    return pattern;
  }

  // Tiled: portrait or landscape, whichever takes fewer pages.
  struct Tiling {
    double width, height;
    Vec2 content, step;
    int rows, columns;
  };
  auto tiling = [&](double width, double height) {
    Tiling tiles{width, height, Vec2(width - 2 * params.pageMargin, height - 2 * params.pageMargin - params.footerHeight),
                 Vec2::Zero(), 1, 1};
    tiles.step = tiles.content - Vec2(params.tileOverlap, params.tileOverlap);
    auto count = [](double sheet, double content, double step) {
      return sheet <= content + 1e-9 ? 1 : 1 + static_cast<int>(std::ceil((sheet - content) / step - 1e-9));
    };
    tiles.columns = count(params.sheetWidth, tiles.content.x(), tiles.step.x());
    tiles.rows = count(params.sheetHeight, tiles.content.y(), tiles.step.y());
    return tiles;
  };
  const Tiling portrait = tiling(params.pageWidth, params.pageHeight);
  const Tiling landscape = tiling(params.pageHeight, params.pageWidth);
  const Tiling& tiles = landscape.rows * landscape.columns < portrait.rows * portrait.columns ? landscape : portrait;
  pattern.pageWidth = tiles.width;
  pattern.pageHeight = tiles.height;
  pattern.pageMargin = params.pageMargin;
  pattern.tileRows = tiles.rows;
  pattern.tileColumns = tiles.columns;

  // Marks in the middle of each overlap band: crosses where columns meet, triangles where rows meet. A mark
  // lies inside both tiles that share the band, so laying one tile's mark on the other's aligns them.
  std::vector<AlignmentMark> marks;
  const double markSize = params.tileOverlap * 0.7;
  for (int column = 1; column < tiles.columns; ++column) {
    for (int row = 0; row < tiles.rows; ++row) {
      for (double fraction : {0.25, 0.75}) {
        marks.push_back({Vec2(column * tiles.step.x() + params.tileOverlap / 2,
                              row * tiles.step.y() + params.tileOverlap + fraction * (tiles.content.y() - 2 * params.tileOverlap)),
                         MarkShape::Cross, markSize});
      }
    }
  }
  for (int row = 1; row < tiles.rows; ++row) {
    for (int column = 0; column < tiles.columns; ++column) {
      for (double fraction : {0.25, 0.75}) {
        marks.push_back({Vec2(column * tiles.step.x() + params.tileOverlap + fraction * (tiles.content.x() - 2 * params.tileOverlap),
                              row * tiles.step.y() + params.tileOverlap / 2),
                         MarkShape::Triangle, markSize});
      }
    }
  }
  const int pageCount = pattern.sheetCount * tiles.rows * tiles.columns;
  for (int sheet = 0; sheet < pattern.sheetCount; ++sheet) {
    for (int row = 0; row < tiles.rows; ++row) {
      for (int column = 0; column < tiles.columns; ++column) {
        Page page;
        page.number = static_cast<int>(pattern.pages.size()) + 1;
        page.sheet = sheet;
        page.row = row;
        page.column = column;
        page.tileName = std::string(1, static_cast<char>('A' + row % 26)) + std::to_string(column + 1);
        page.width = tiles.width;
        page.height = tiles.height;
        page.sheetOrigin = Vec2(column * tiles.step.x(), row * tiles.step.y());
        page.contentOrigin = Vec2(params.pageMargin, params.pageMargin);
        page.contentSize = tiles.content;
        for (const AlignmentMark& mark : marks) {
          const Vec2 local = mark.position - page.sheetOrigin;
          if (local.x() >= 0 && local.y() >= 0 && local.x() <= tiles.content.x() && local.y() <= tiles.content.y()) {
            page.marks.push_back(mark);
          }
        }
        addLegend(page, pageCount, pattern.sheetCount, params.modelName, params.pageMargin,
                  tiles.width - params.pageMargin, tiles.height - params.pageMargin, params.footerHeight);
        pattern.pages.push_back(std::move(page));
      }
    }
  }
  return pattern;
}

// Inputs: the pieces and the layout parameters. Output: the pattern. Method: sheets, then pages.
Result<Pattern> layoutPattern(const PieceSet& pieces, const LayoutParams& params) {
  auto sheets = layoutSheets(pieces, params);
  if (!sheets) return sheets.error();
  return paginatePattern(std::move(*sheets), params);
}

}  // namespace sky
