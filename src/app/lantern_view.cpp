// The assembled lantern (see lantern_view.h).
#include "app/lantern_view.h"

#include <imgui.h>
#include <imgui_impl_opengl3.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <vector>

namespace sky::app {
namespace {

constexpr int kFloatsPerVertex = 9;  // position, normal, sheet coordinate, material (0 paper, 1 bamboo)
// About three times what the default view shows of the paper (a lantern of a metre or two on a few hundred
// pixels): sharp when zoomed in a little, and a fraction of the pixels of the printer's 2 px/mm.
constexpr float kMostPixelsPerMm = 1.5f;
constexpr int kLargestAtlas = 2048;
// What one frame gives the atlas on a software renderer: measured with window.skyProfileGpu (app.cpp) in
// headless Chromium on SwiftShader, a slice of 200 000 atlas pixels took 30-230 ms on this shared two-core
// machine at a load average of 5-7 (the lantern and the panels together take as long again per drawn frame).
constexpr float kTilePixelsPerSlice = 200000.0f;
constexpr int kSegmentsPerSlice = 2500;
constexpr int kMipPixelsPerSlice = 400000;
constexpr int kSmallestMip = 16;  // the mip chain stops at a level this many pixels across

const char* kVertexShader = R"(#version 300 es
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec2 sheetCoordinate;
layout(location = 3) in float material;
uniform mat4 viewProjection;
out vec3 worldPosition;
out vec3 worldNormal;
out vec2 atlasCoordinate;
out float bamboo;
void main() {
  worldPosition = position;
  worldNormal = normal;
  atlasCoordinate = sheetCoordinate;
  bamboo = material;
  gl_Position = viewProjection * vec4(position, 1.0);
}
)";

// Unlit, the paper is shaded like the other views (without their highlight: tissue is matte, and a software
// renderer pays for every instruction of this shader on every pixel), its colour times the print. Lit, the flame is the light:
// tissue passes most of it, so each point glows with what reaches it (falling off with the distance from the
// flame), the ink blocks it, and the inside seen through the opening is brighter still; a little of the day
// light stays so the shape reads.
const char* kFragmentShader = R"(#version 300 es
precision highp float;
in vec3 worldPosition;
in vec3 worldNormal;
in vec2 atlasCoordinate;
in float bamboo;
uniform vec3 eye;
uniform vec3 paperColour;
uniform vec3 flame;
uniform float lit;
uniform sampler2D pattern;
out vec4 fragmentColour;
void main() {
  vec3 toEye = normalize(eye - worldPosition);
  bool inside = !gl_FrontFacing;
  // Paper is flat between folds: its vertices are shared within a piece (an indexed mesh, a third of the
  // vertices to shade) and each face's normal comes from the position's screen derivatives, which face the
  // eye on either side. The bamboo ring keeps its smooth normals.
  vec3 normal = bamboo > 0.5 ? normalize(inside ? -worldNormal : worldNormal)
                             : normalize(cross(dFdx(worldPosition), dFdy(worldPosition)));
  vec3 ink = bamboo > 0.5 ? vec3(1.0) : texture(pattern, atlasCoordinate).rgb;
  vec3 base = bamboo > 0.5 ? vec3(0.62, 0.47, 0.26) : paperColour * ink;
  vec3 ambient = mix(vec3(0.32, 0.27, 0.24), vec3(0.50, 0.56, 0.72), 0.5 + 0.5 * normal.z);
  vec3 toLight = normalize(toEye + vec3(0.0, 0.0, 0.5));
  float diffuse = max(dot(normal, toLight), 0.0);
  vec3 day = (inside ? base * 0.5 : base) * (0.6 * ambient + 0.7 * diffuse);
  vec3 colour = day;
  if (lit > 0.5) {
    vec3 fromFlame = worldPosition - flame;
    float distanceSquared = dot(fromFlame, fromFlame);
    float glow = 0.25 + 2.2 / (1.0 + 10.0 * distanceSquared);
    vec3 warm = vec3(1.0, 0.74, 0.42);
    vec3 through = bamboo > 0.5 ? base * 0.35 * glow : paperColour * warm * ink * glow * (inside ? 1.3 : 1.0);
    // Near the flame the paper bleaches towards the flame's own yellow-white.
    if (bamboo < 0.5) through += vec3(1.0, 0.9, 0.7) * max(glow - 1.0, 0.0) * 0.6 * ink;
    colour = 0.12 * day + through;
  }
  fragmentColour = vec4(min(colour, vec3(1.0)), 1.0);
}
)";

// The colour a segment leaves on the lantern's paper, 0 for none. A tiled print puts the pattern on template
// pages, not on the tissue: what shows of it on the lantern are the pieces' edges, where each overlaps its
// neighbour's glue tab (a double layer of tissue, a little darker).
ImU32 inkOf(int kind, bool tiled) {
  if (tiled) return static_cast<web::SegmentKind>(kind) == web::SegmentKind::Cut ? IM_COL32(196, 184, 170, 255) : 0;
  switch (static_cast<web::SegmentKind>(kind)) {
    case web::SegmentKind::Cut: return IM_COL32(30, 28, 26, 255);
    case web::SegmentKind::Mountain: return IM_COL32(190, 55, 45, 255);
    case web::SegmentKind::Valley: return IM_COL32(45, 80, 190, 255);
    case web::SegmentKind::TabFold: return IM_COL32(110, 110, 110, 255);
    case web::SegmentKind::Mark: return IM_COL32(50, 130, 50, 255);
    case web::SegmentKind::Page: return 0;  // the printer's pages are not printed on the lantern
  }
  return IM_COL32(0, 0, 0, 255);
}

void addVertex(std::vector<float>& vertices, const Eigen::Vector3f& position, const Eigen::Vector3f& normal, float u,
               float v, float material) {
  vertices.insert(vertices.end(), {position.x(), position.y(), position.z(), normal.x(), normal.y(), normal.z(), u, v,
                                   material});
}

// The bamboo ring: a tube around the ring's circle, thin against the lantern, as an indexed grid of
// (around + 1) x (across + 1) vertices appended to `vertices` and `indices`.
void addRing(std::vector<float>& vertices, std::vector<std::uint32_t>& indices, const Eigen::Vector3f& centre,
             const Eigen::Vector3f& axis, float radius) {
  if (radius <= 0.0f || axis.norm() < 0.5f) return;
  const Eigen::Vector3f normal = axis.normalized();
  Eigen::Vector3f u = normal.cross(std::abs(normal.z()) < 0.9f ? Eigen::Vector3f::UnitZ() : Eigen::Vector3f::UnitX());
  u.normalize();
  const Eigen::Vector3f v = normal.cross(u);
  const float tube = std::max(0.006f, 0.025f * radius);
  const int around = 96, across = 8;
  const std::uint32_t first = static_cast<std::uint32_t>(vertices.size() / kFloatsPerVertex);
  for (int i = 0; i <= around; ++i) {
    for (int j = 0; j <= across; ++j) {
      const float angle = 2.0f * static_cast<float>(M_PI) * i / around;
      const float tubeAngle = 2.0f * static_cast<float>(M_PI) * j / across;
      const Eigen::Vector3f radial = std::cos(angle) * u + std::sin(angle) * v;
      const Eigen::Vector3f outward = std::cos(tubeAngle) * radial + std::sin(tubeAngle) * normal;
      addVertex(vertices, centre + radius * radial + tube * outward, outward, 0.0f, 0.0f, 1.0f);
    }
  }
  const auto at = [&](int i, int j) { return first + static_cast<std::uint32_t>(i * (across + 1) + j); };
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < across; ++j)
      indices.insert(indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i, j + 1)});
}

// The lantern's vertex layout (kFloatsPerVertex floats: position, normal, sheet coordinate, material) over
// a new buffer, with a new index buffer in the vertex array's state.
void makeVertexArray(GLuint& vertexArray, GLuint& vertexBuffer, GLuint& indexBuffer) {
  glGenVertexArrays(1, &vertexArray);
  glGenBuffers(1, &vertexBuffer);
  glGenBuffers(1, &indexBuffer);
  glBindVertexArray(vertexArray);
  glBindBuffer(GL_ARRAY_BUFFER, vertexBuffer);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indexBuffer);  // part of the vertex array's state
  const GLsizei stride = kFloatsPerVertex * sizeof(float);
  const int sizes[] = {3, 3, 2, 1};
  int offset = 0;
  for (GLuint attribute = 0; attribute < 4; ++attribute) {
    glEnableVertexAttribArray(attribute);
    glVertexAttribPointer(attribute, sizes[attribute], GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(static_cast<std::uintptr_t>(offset * sizeof(float))));
    offset += sizes[attribute];
  }
  glBindVertexArray(0);
}

}  // namespace

LanternRenderer::~LanternRenderer() {
  if (framebuffer_) glDeleteFramebuffers(1, &framebuffer_);
  if (texture_) glDeleteTextures(1, &texture_);
  if (blankTexture_) glDeleteTextures(1, &blankTexture_);
  if (mipFramebuffer_) glDeleteFramebuffers(1, &mipFramebuffer_);
  if (sliceFence_) glDeleteSync(sliceFence_);
  if (vertexBuffer_) glDeleteBuffers(1, &vertexBuffer_);
  if (indexBuffer_) glDeleteBuffers(1, &indexBuffer_);
  if (vertexArray_) glDeleteVertexArrays(1, &vertexArray_);
  if (program_) glDeleteProgram(program_);
}

bool LanternRenderer::create(std::string& message) {
  program_ = linkProgram(kVertexShader, kFragmentShader, "lantern shader program", message);
  if (!program_) return false;
  viewProjectionLocation_ = glGetUniformLocation(program_, "viewProjection");
  eyeLocation_ = glGetUniformLocation(program_, "eye");
  paperLocation_ = glGetUniformLocation(program_, "paperColour");
  litLocation_ = glGetUniformLocation(program_, "lit");
  flameLocation_ = glGetUniformLocation(program_, "flame");
  patternLocation_ = glGetUniformLocation(program_, "pattern");
  // Asked once: a glGet that the browser does not cache waits for the GPU process to catch up, which on a
  // software renderer is the whole of the previous frame's drawing.
  GLint largest = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &largest);
  largestTexture_ = std::max(static_cast<int>(largest), 2048);  // WebGL 2 guarantees 2048
  makeVertexArray(vertexArray_, vertexBuffer_, indexBuffer_);
  glGenFramebuffers(1, &framebuffer_);
  glGenFramebuffers(1, &mipFramebuffer_);
  warmUp();
  return true;
}

// A software renderer (SwiftShader) compiles the code of each combination of program and state (down to the
// sampler's filter and mip levels, and the target's format) when it is first drawn, which would otherwise
// fall in the frame that first shows a lantern or its print. A triangle drawn into the bound framebuffer at
// one pixel, lit and unlit, with a blank texture that has the atlas's format, filter and a mip chain (so the
// lantern is drawn the same way before and after its print), lets the GPU process compile while the page
// fetches and decodes the design. Its own buffers, in the same layout: the lantern's stay as they are.
void LanternRenderer::warmUp() {
  constexpr int blankSize = 16, blankLevels = 5;
  if (!blankTexture_) {
    glGenTextures(1, &blankTexture_);
    const std::vector<std::uint8_t> white(4 * blankSize * blankSize, 255);
    glBindTexture(GL_TEXTURE_2D, blankTexture_);
    glTexStorage2D(GL_TEXTURE_2D, blankLevels, GL_RGBA8, blankSize, blankSize);
    for (int level = 0; level < blankLevels; ++level)
      glTexSubImage2D(GL_TEXTURE_2D, level, 0, 0, blankSize >> level, blankSize >> level, GL_RGBA, GL_UNSIGNED_BYTE,
                      white.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glBindTexture(GL_TEXTURE_2D, 0);
  }
  std::vector<float> vertices;
  const Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  for (const Eigen::Vector3f& corner : {Eigen::Vector3f(-1, -1, 0), Eigen::Vector3f(3, -1, 0), Eigen::Vector3f(-1, 3, 0)})
    addVertex(vertices, corner, normal, 0.5f, 0.5f, 0.0f);
  const std::uint32_t indices[] = {0, 1, 2};
  GLuint vertexArray = 0, vertexBuffer = 0, indexBuffer = 0;
  makeVertexArray(vertexArray, vertexBuffer, indexBuffer);
  glBindVertexArray(vertexArray);
  glBindBuffer(GL_ARRAY_BUFFER, vertexBuffer);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(), GL_STATIC_DRAW);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof indices, indices, GL_STATIC_DRAW);
  glBindVertexArray(0);
  OrbitCamera camera;
  camera.target = Eigen::Vector3f::Zero();
  camera.distance = 2.0f;
  camera.pitch = 1.5f;
  glViewport(0, 0, 1, 1);
  for (const bool lit : {false, true}) drawArrays(vertexArray, 3, camera, 1, 1, ViewStyle{}, lit, blankTexture_);
  glDeleteVertexArrays(1, &vertexArray);
  glDeleteBuffers(1, &vertexBuffer);
  glDeleteBuffers(1, &indexBuffer);
}

// The atlas's storage with its mip chain down to kSmallestMip, at least as large as every atlas so far
// (storageWidth_ x storageHeight_): a design's atlas takes its lower left corner, so the next design reuses
// the texture (its contents are painted over tile by tile) unless it needs more room. Made by the first slice
// of the print, not with the design: a software renderer clears the whole chain when it is made (WebGL's
// textures start zeroed), which took ~0.2 s of the GPU process's time per design.
void LanternRenderer::allocateAtlas() {
  if (storageWidth_ != allocatedWidth_ || storageHeight_ != allocatedHeight_ || !texture_) {
    if (texture_) glDeleteTextures(1, &texture_);
    glGenTextures(1, &texture_);
    allocatedWidth_ = storageWidth_;
    allocatedHeight_ = storageHeight_;
    atlasLevels_ = 1;
    while (std::max(allocatedWidth_ >> atlasLevels_, allocatedHeight_ >> atlasLevels_) >= kSmallestMip) ++atlasLevels_;
    const int width = allocatedWidth_, height = allocatedHeight_;
    glBindTexture(GL_TEXTURE_2D, texture_);
    glTexStorage2D(GL_TEXTURE_2D, atlasLevels_, GL_RGBA8, width, height);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, atlasLevels_ - 1);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glBindTexture(GL_TEXTURE_2D, 0);
  }
}

void LanternRenderer::upload(const web::DesignScene& scene) {
  static const nlohmann::json none = nlohmann::json::object();
  const auto sectionOf = [&](const char* key) -> const nlohmann::json& {
    const auto found = scene.header.find(key);
    return found != scene.header.end() && found->is_object() ? *found : none;
  };
  const nlohmann::json& pattern = sectionOf("pattern");
  const int sheetCount = pattern.value("sheets", 0);
  printed_ = false;
  if (sliceFence_) glDeleteSync(sliceFence_);
  sliceFence_ = nullptr;
  tilesPrinted_ = 0;
  mipLevel_ = 0;
  mipRowsDone_ = 0;
  slicesDrawn_ = 0;
  const web::SceneMesh& paper = scene.paper;
  const int vertexTotal = paper.vertexCount();
  const std::vector<std::int32_t>& starts = scene.paperPieceStart;
  tiledPrint_ = pattern.value("print_mode", std::string()) == "tiled";
  printable_ = sheetCount > 0 && static_cast<int>(scene.paperSheetMm.size()) == 2 * vertexTotal &&
               static_cast<int>(scene.paperSheet.size()) == vertexTotal && starts.size() >= 2 &&
               starts.back() == vertexTotal;

  // The tiles: each piece's rectangle on its sheet with a margin for the texture filter, packed in shelves
  // (tallest first) about as wide as the packing is tall.
  tiles_.clear();
  std::vector<int> tileOfVertex(vertexTotal, -1);
  constexpr float margin = 2.0f, gap = 2.0f;
  double area = 0;
  for (size_t piece = 0; printable_ && piece + 1 < starts.size(); ++piece) {
    Tile tile;
    tile.minX = tile.minY = FLT_MAX;
    tile.maxX = tile.maxY = -FLT_MAX;
    for (int vertex = starts[piece]; vertex < starts[piece + 1] && vertex < vertexTotal; ++vertex) {
      tile.sheet = scene.paperSheet[vertex];
      tile.minX = std::min(tile.minX, scene.paperSheetMm[2 * vertex] - margin);
      tile.maxX = std::max(tile.maxX, scene.paperSheetMm[2 * vertex] + margin);
      tile.minY = std::min(tile.minY, scene.paperSheetMm[2 * vertex + 1] - margin);
      tile.maxY = std::max(tile.maxY, scene.paperSheetMm[2 * vertex + 1] + margin);
      tileOfVertex[vertex] = static_cast<int>(tiles_.size());
    }
    if (tile.maxX < tile.minX) continue;
    area += (tile.maxX - tile.minX + gap) * (tile.maxY - tile.minY + gap);
    tiles_.push_back(std::move(tile));
  }
  std::vector<int> order(tiles_.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return tiles_[a].maxY - tiles_[a].minY > tiles_[b].maxY - tiles_[b].minY;
  });
  float widest = 0;
  for (const Tile& tile : tiles_) widest = std::max(widest, tile.maxX - tile.minX + gap);
  const float shelfWidth = std::max(widest, static_cast<float>(std::sqrt(area) * 1.1));
  float x = 0, y = 0, shelfHeight = 0, usedWidth = 0;
  for (int index : order) {
    Tile& tile = tiles_[index];
    const float width = tile.maxX - tile.minX, height = tile.maxY - tile.minY;
    if (x > 0 && x + width > shelfWidth) {
      x = 0;
      y += shelfHeight + gap;
      shelfHeight = 0;
    }
    tile.atlasX = x + 0.5f * gap;
    tile.atlasY = y + 0.5f * gap;
    x += width + gap;
    usedWidth = std::max(usedWidth, x);
    shelfHeight = std::max(shelfHeight, height);
  }
  const float usedHeight = y + shelfHeight + gap;

  // Each tile's share of the pattern, found once through the sheets (a tile reads only its sheet's lines).
  if (printable_) {
    std::vector<std::vector<int>> tilesOfSheet(sheetCount);
    for (size_t index = 0; index < tiles_.size(); ++index)
      if (tiles_[index].sheet >= 0 && tiles_[index].sheet < sheetCount) tilesOfSheet[tiles_[index].sheet].push_back(static_cast<int>(index));
    for (size_t s = 0; s + 5 < scene.patternSegments.size(); s += 6) {
      const float* segment = &scene.patternSegments[s];
      const int sheet = static_cast<int>(segment[0]);
      if (sheet < 0 || sheet >= sheetCount || inkOf(static_cast<int>(segment[1]), tiledPrint_) == 0) continue;
      for (int index : tilesOfSheet[sheet]) {
        const Tile& tile = tiles_[index];
        if (std::max(segment[2], segment[4]) < tile.minX || std::min(segment[2], segment[4]) > tile.maxX ||
            std::max(segment[3], segment[5]) < tile.minY || std::min(segment[3], segment[5]) > tile.maxY)
          continue;
        tiles_[index].segments.push_back(static_cast<int>(s / 6));
      }
    }
    for (size_t l = 0; !tiledPrint_ && l < scene.labels.size(); ++l) {
      const web::SceneLabel& label = scene.labels[l];
      if (label.sheet < 0 || label.sheet >= sheetCount || label.text.empty()) continue;
      for (int index : tilesOfSheet[label.sheet]) {
        const Tile& tile = tiles_[index];
        if (label.x >= tile.minX && label.x <= tile.maxX && label.y >= tile.minY && label.y <= tile.maxY)
          tiles_[index].labels.push_back(static_cast<int>(l));
      }
    }
  }

  // As sharp as the largest texture allows, up to kMostPixelsPerMm.
  const float limit = static_cast<float>(std::min(kLargestAtlas, largestTexture_));
  if (printable_ && !tiles_.empty() && usedWidth > 0 && usedHeight > 0) {
    pixelsPerMm_ = std::min({kMostPixelsPerMm, limit / usedWidth, limit / usedHeight});
    atlasWidth_ = std::min(static_cast<int>(limit), std::max(1, static_cast<int>(std::ceil(usedWidth * pixelsPerMm_))));
    atlasHeight_ = std::min(static_cast<int>(limit), std::max(1, static_cast<int>(std::ceil(usedHeight * pixelsPerMm_))));
    storageWidth_ = std::max(storageWidth_, atlasWidth_);
    storageHeight_ = std::max(storageHeight_, atlasHeight_);
  } else {
    printable_ = false;
    tiles_.clear();
  }

  // The paper: its own vertices, shared by the triangles of a piece (each piece has its own copy of a corner
  // it shares with another, since the two are printed in different places).
  std::vector<float> vertices;
  vertices.reserve(static_cast<size_t>(vertexTotal + 97 * 9) * kFloatsPerVertex);
  const Eigen::Vector3f noNormal = Eigen::Vector3f::Zero();  // the fragment shader takes the face's
  for (int vertex = 0; vertex < vertexTotal; ++vertex) {
    float u = 0.5f, v = 0.5f;
    const int tileIndex = printable_ ? tileOfVertex[vertex] : -1;
    if (tileIndex >= 0) {
      const Tile& tile = tiles_[tileIndex];
      const float xMm = tile.atlasX + scene.paperSheetMm[2 * vertex] - tile.minX;
      const float yMm = tile.atlasY + scene.paperSheetMm[2 * vertex + 1] - tile.minY;
      // The atlas is drawn y down (ImGui's screen) into the lower left corner of the storage, whose rows go up.
      u = xMm * pixelsPerMm_ / storageWidth_;
      v = (atlasHeight_ - yMm * pixelsPerMm_) / storageHeight_;
    }
    const Eigen::Vector3f position(paper.positions[3 * vertex], paper.positions[3 * vertex + 1], paper.positions[3 * vertex + 2]);
    addVertex(vertices, position, noNormal, u, v, 0.0f);
  }
  std::vector<std::uint32_t> indices;
  indices.reserve(paper.triangles.size() + 96 * 8 * 6);
  for (int triangle = 0; triangle * 3 + 2 < static_cast<int>(paper.triangles.size()); ++triangle) {
    const std::int32_t* corner = &paper.triangles[3 * triangle];
    if (std::min({corner[0], corner[1], corner[2]}) < 0 || std::max({corner[0], corner[1], corner[2]}) >= vertexTotal) continue;
    indices.insert(indices.end(), {static_cast<std::uint32_t>(corner[0]), static_cast<std::uint32_t>(corner[1]),
                                   static_cast<std::uint32_t>(corner[2])});
  }
  paperIndexCount_ = static_cast<int>(indices.size());

  const nlohmann::json& ring = sectionOf("ring");
  Eigen::Vector3f centre = Eigen::Vector3f::Zero(), axis = Eigen::Vector3f::UnitZ();
  float radius = 0.0f;
  if (ring.contains("centre") && ring.contains("radius")) {
    for (int i = 0; i < 3; ++i) centre[i] = ring["centre"][i].get<float>();
    radius = ring["radius"].get<float>();
    const nlohmann::json& cut = sectionOf("cut");
    if (ring.contains("normal")) {
      for (int i = 0; i < 3; ++i) axis[i] = ring["normal"][i].get<float>();
    } else if (cut.contains("normal")) {
      for (int i = 0; i < 3; ++i) axis[i] = cut["normal"][i].get<float>();
    }
  }
  if (paperIndexCount_ > 0) addRing(vertices, indices, centre, axis, radius);
  // The fuel cell hangs at the ring's centre, a little inside; its flame burns just above it.
  flame_ = centre + 0.12f * axis.normalized();

  glBindBuffer(GL_ARRAY_BUFFER, vertexBuffer_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(), GL_STATIC_DRAW);
  glBindVertexArray(vertexArray_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)), indices.data(),
               GL_STATIC_DRAW);
  glBindVertexArray(0);
  indexCount_ = static_cast<int>(indices.size());
  ++version_;
}

void LanternRenderer::paceSlices(double frameIntervalMs) {
  // Halve the slices while frames come late, grow them back while they come on time: the slowest frames are
  // those that both draw the lantern and print, and their cost is the GPU's, which the page cannot time.
  if (frameIntervalMs > 70.0) pace_ = std::max(0.1f, 0.5f * pace_);
  else if (frameIntervalMs < 40.0) pace_ = std::min(1.0f, 1.25f * pace_);
}

// A slice's GPU work is not done when its commands are issued: a frame that only prints presents nothing,
// so nothing waits for it, and the work of many such frames would pile up until the next frame that draws
// the picture (whose canvas the browser reads back, waiting for all of it: half a second on SwiftShader).
// Each slice is therefore fenced, and the next one waits until the GPU has finished it.
bool LanternRenderer::sliceFinished() {
  if (!sliceFence_) return true;
  if (glClientWaitSync(sliceFence_, 0, 0) == GL_TIMEOUT_EXPIRED) return false;
  glDeleteSync(sliceFence_);
  sliceFence_ = nullptr;
  return true;
}

void LanternRenderer::fenceSlice() {
  if (sliceFence_) glDeleteSync(sliceFence_);
  sliceFence_ = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
  glFlush();
}

bool LanternRenderer::printNextSlice(const web::DesignScene& scene) {
  if (!printing()) return false;
  if (!sliceFinished()) return true;
  if (mipLevel_ >= atlasLevels_ && tilesPrinted_ == static_cast<int>(tiles_.size())) {
    printed_ = true;  // the whole chain is made and drawn: the lantern samples it from now on
    ++version_;
    return true;
  }
  ++slicesDrawn_;
  // New storage is a slice of its own: the GPU process clears the whole chain while this thread goes on (the
  // fence lets the next slice wait for it without blocking), rather than while the first tiles' draw, whose
  // state queries wait for the GPU process, holds the page's thread (~0.1 s, traced).
  if (nextSliceMakesStorage()) {
    allocateAtlas();
    fenceSlice();
    return true;
  }
  if (tilesPrinted_ < static_cast<int>(tiles_.size())) {
    printTiles(scene);
    if (tilesPrinted_ == static_cast<int>(tiles_.size())) {
      mipLevel_ = 1;
      mipRowsDone_ = 0;
    }
  } else {
    reduceMipBand();
  }
  fenceSlice();
  return true;
}

// Paints tiles from the next one on until this slice's budget of atlas pixels or lines is spent (at least
// one tile): the tile's paper (with half the gap around it, so coarse mip levels do not darken its edges),
// then its lines and its labels.
void LanternRenderer::printTiles(const web::DesignScene& scene) {
  const float scale = pixelsPerMm_;
  ImDrawList list(ImGui::GetDrawListSharedData());
  list._ResetForNewFrame();
  ImFont* font = ImGui::GetFont();
  list.PushTextureID(font->ContainerAtlas->TexID);
  // Lines about half a millimetre wide, as printed; never thinner than a pixel and a half.
  const float width = std::max(1.5f, 0.5f * scale);
  constexpr float halfGap = 1.0f;
  float pixels = 0;
  int segments = 0;
  const int first = tilesPrinted_;
  while (tilesPrinted_ < static_cast<int>(tiles_.size())) {
    const Tile& tile = tiles_[tilesPrinted_];
    const float tilePixels = scale * scale * (tile.maxX - tile.minX + 2 * halfGap) * (tile.maxY - tile.minY + 2 * halfGap);
    const int tileSegments = static_cast<int>(tile.segments.size()) + 4 * static_cast<int>(tile.labels.size());
    if (tilesPrinted_ > first && (pixels + tilePixels > pace_ * kTilePixelsPerSlice ||
                                  segments + tileSegments > pace_ * kSegmentsPerSlice))
      break;
    pixels += tilePixels;
    segments += tileSegments;
    ++tilesPrinted_;
    auto at = [&](float xMm, float yMm) {
      return ImVec2(scale * (tile.atlasX + xMm - tile.minX), scale * (tile.atlasY + yMm - tile.minY));
    };
    const ImVec2 low = at(tile.minX - halfGap, tile.minY - halfGap), high = at(tile.maxX + halfGap, tile.maxY + halfGap);
    list.PushClipRect(low, high);
    list.AddRectFilled(low, high, IM_COL32(250, 247, 240, 255));  // blank paper, then its print
    for (int index : tile.segments) {
      const float* segment = &scene.patternSegments[6 * static_cast<size_t>(index)];
      list.AddLine(at(segment[2], segment[3]), at(segment[4], segment[5]), inkOf(static_cast<int>(segment[1]), tiledPrint_), width);
    }
    for (int index : tile.labels) {
      const web::SceneLabel& label = scene.labels[index];
      const float size = std::max(label.height * scale, 4.0f);
      const ImVec2 extent = font->CalcTextSizeA(size, FLT_MAX, 0.0f, label.text.c_str());
      const ImVec2 centre = at(label.x, label.y);
      const int firstVertex = list.VtxBuffer.Size;
      list.AddText(font, size, ImVec2(centre.x - 0.5f * extent.x, centre.y - 0.5f * extent.y), IM_COL32(40, 36, 32, 255),
                   label.text.c_str());
      // Turned to the label's direction about its centre (y down, as on the sheet).
      const float cosine = label.directionX, sine = label.directionY;
      if (std::abs(cosine - 1.0f) > 1e-4f || std::abs(sine) > 1e-4f) {
        for (int vertex = firstVertex; vertex < list.VtxBuffer.Size; ++vertex) {
          ImVec2& p = list.VtxBuffer[vertex].pos;
          const float dx = p.x - centre.x, dy = p.y - centre.y;
          p = ImVec2(centre.x + cosine * dx - sine * dy, centre.y + sine * dx + cosine * dy);
        }
      }
    }
    list.PopClipRect();
  }
  list.PopTextureID();
  if (list.VtxBuffer.Size == 0) return;
  ImDrawList* lists[] = {&list};
  ImDrawData data;
  data.Valid = true;
  data.CmdLists = lists;
  data.CmdListsCount = 1;
  data.TotalVtxCount = list.VtxBuffer.Size;
  data.TotalIdxCount = list.IdxBuffer.Size;
  data.DisplayPos = ImVec2(0.0f, 0.0f);
  data.DisplaySize = ImVec2(static_cast<float>(atlasWidth_), static_cast<float>(atlasHeight_));
  data.FramebufferScale = ImVec2(1.0f, 1.0f);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);
  ImGui_ImplOpenGL3_RenderDrawData(&data);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

// The next band of rows of mip level mipLevel_, from level mipLevel_ - 1 by a linear blit (a 2:1 linear
// blit averages each 2 x 2 block), over the design's corner of the storage only; on to the next level when
// the band ends this one. A blit between two
// levels of one texture needs no shader and leaves the texture's base and top levels alone (changing them
// makes some drivers rebuild the texture's views), and the atlas is not sampled until its chain is complete.
void LanternRenderer::reduceMipBand() {
  if (mipLevel_ < 1 || mipLevel_ >= atlasLevels_) return;
  const int levelWidth = std::max(1, atlasWidth_ >> mipLevel_), levelHeight = std::max(1, atlasHeight_ >> mipLevel_);
  const int sourceWidth = std::max(1, atlasWidth_ >> (mipLevel_ - 1)), sourceHeight = std::max(1, atlasHeight_ >> (mipLevel_ - 1));
  const int rows = std::max(1, std::min(levelHeight - mipRowsDone_, static_cast<int>(pace_ * kMipPixelsPerSlice) / levelWidth));
  const int sourceFirst = static_cast<int>(static_cast<long long>(mipRowsDone_) * sourceHeight / levelHeight);
  const int sourceEnd = static_cast<int>(static_cast<long long>(mipRowsDone_ + rows) * sourceHeight / levelHeight);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, mipFramebuffer_);
  glFramebufferTexture2D(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, mipLevel_ - 1);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer_);
  glFramebufferTexture2D(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, mipLevel_);
  glDisable(GL_SCISSOR_TEST);
  glBlitFramebuffer(0, sourceFirst, sourceWidth, sourceEnd, 0, mipRowsDone_, levelWidth, mipRowsDone_ + rows,
                    GL_COLOR_BUFFER_BIT, GL_LINEAR);
  glFramebufferTexture2D(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  mipRowsDone_ += rows;
  if (mipRowsDone_ >= levelHeight) {
    ++mipLevel_;
    mipRowsDone_ = 0;
  }
}

void LanternRenderer::draw(const OrbitCamera& camera, int framebufferWidth, int framebufferHeight,
                           const ViewStyle& style, bool lit) const {
  if (indexCount_ == 0) return;
  drawArrays(vertexArray_, indexCount_, camera, framebufferWidth, framebufferHeight, style, lit,
             printed_ ? texture_ : blankTexture_);
}

void LanternRenderer::drawArrays(GLuint vertexArray, int indexCount, const OrbitCamera& camera, int framebufferWidth,
                                 int framebufferHeight, const ViewStyle& style, bool lit, GLuint pattern) const {
  if (!program_ || indexCount == 0 || framebufferWidth <= 0 || framebufferHeight <= 0) return;
  const float aspect = static_cast<float>(framebufferWidth) / static_cast<float>(framebufferHeight);
  const Eigen::Matrix4f viewProjection = camera.projection(aspect) * camera.view();
  const Eigen::Vector3f eye = camera.eye();
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  glUseProgram(program_);
  glUniformMatrix4fv(viewProjectionLocation_, 1, GL_FALSE, viewProjection.data());
  glUniform3f(eyeLocation_, eye.x(), eye.y(), eye.z());
  glUniform3f(paperLocation_, style.paperColour.x(), style.paperColour.y(), style.paperColour.z());
  glUniform3f(flameLocation_, flame_.x(), flame_.y(), flame_.z());
  glUniform1f(litLocation_, lit ? 1.0f : 0.0f);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, pattern);
  glUniform1i(patternLocation_, 0);
  glBindVertexArray(vertexArray);
  // One pass over both sides. Drawing the faces towards the eye first and the others after (two passes,
  // each culling one side) saved shading when every frame drew the lantern; now the picture is kept
  // (scene_cache.h) and drawn mostly at half the resolution while it changes, where the second pass over the
  // vertices cost more than it saved (spot's coarse picture, profiled on SwiftShader: 57-63 ms in two
  // passes, 30-33 ms in one; its sharp picture 65-68 against 59-93 ms).
  glDrawElements(GL_TRIANGLES, indexCount, GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
  glBindTexture(GL_TEXTURE_2D, 0);
  glDisable(GL_DEPTH_TEST);
}

}  // namespace sky::app
