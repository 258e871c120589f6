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
constexpr float kMostPixelsPerMm = 2.0f;
constexpr int kLargestAtlas = 4096;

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

// Unlit, the paper is shaded like the other views, its colour times the print. Lit, the flame is the light:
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
  vec3 normal = normalize(worldNormal);
  vec3 toEye = normalize(eye - worldPosition);
  bool inside = !gl_FrontFacing;
  if (inside) normal = -normal;
  vec3 ink = bamboo > 0.5 ? vec3(1.0) : texture(pattern, atlasCoordinate).rgb;
  vec3 base = bamboo > 0.5 ? vec3(0.62, 0.47, 0.26) : paperColour * ink;
  vec3 ambient = mix(vec3(0.32, 0.27, 0.24), vec3(0.50, 0.56, 0.72), 0.5 + 0.5 * normal.z);
  vec3 toLight = normalize(toEye + vec3(0.0, 0.0, 0.5));
  float diffuse = max(dot(normal, toLight), 0.0);
  float specular = pow(max(dot(normal, normalize(toLight + toEye)), 0.0), 40.0) * 0.18;
  vec3 day = (inside ? base * 0.5 : base) * (0.6 * ambient + 0.7 * diffuse) + vec3(specular);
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

ImU32 inkOf(int kind) {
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

// The bamboo ring: a tube around the ring's circle, thin against the lantern.
void addRing(std::vector<float>& vertices, const Eigen::Vector3f& centre, const Eigen::Vector3f& axis, float radius) {
  if (radius <= 0.0f || axis.norm() < 0.5f) return;
  const Eigen::Vector3f normal = axis.normalized();
  Eigen::Vector3f u = normal.cross(std::abs(normal.z()) < 0.9f ? Eigen::Vector3f::UnitZ() : Eigen::Vector3f::UnitX());
  u.normalize();
  const Eigen::Vector3f v = normal.cross(u);
  const float tube = std::max(0.006f, 0.025f * radius);
  const int around = 96, across = 8;
  auto point = [&](int i, int j, Eigen::Vector3f& outward) {
    const float angle = 2.0f * static_cast<float>(M_PI) * i / around;
    const float tubeAngle = 2.0f * static_cast<float>(M_PI) * j / across;
    const Eigen::Vector3f radial = std::cos(angle) * u + std::sin(angle) * v;
    outward = std::cos(tubeAngle) * radial + std::sin(tubeAngle) * normal;
    return Eigen::Vector3f(centre + radius * radial + tube * outward);
  };
  for (int i = 0; i < around; ++i) {
    for (int j = 0; j < across; ++j) {
      Eigen::Vector3f n00, n10, n11, n01;
      const Eigen::Vector3f p00 = point(i, j, n00), p10 = point(i + 1, j, n10), p11 = point(i + 1, j + 1, n11),
                            p01 = point(i, j + 1, n01);
      for (const auto& [p, n] : {std::pair{p00, n00}, {p10, n10}, {p11, n11}, {p00, n00}, {p11, n11}, {p01, n01}})
        addVertex(vertices, p, n, 0.0f, 0.0f, 1.0f);
    }
  }
}

}  // namespace

LanternRenderer::~LanternRenderer() {
  if (framebuffer_) glDeleteFramebuffers(1, &framebuffer_);
  if (texture_) glDeleteTextures(1, &texture_);
  if (vertexBuffer_) glDeleteBuffers(1, &vertexBuffer_);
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
  glGenVertexArrays(1, &vertexArray_);
  glGenBuffers(1, &vertexBuffer_);
  glBindVertexArray(vertexArray_);
  glBindBuffer(GL_ARRAY_BUFFER, vertexBuffer_);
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
  glGenTextures(1, &texture_);
  glGenFramebuffers(1, &framebuffer_);
  warmUp();
  return true;
}

// A software renderer (SwiftShader) compiles a program's code at its first draw, which would otherwise fall
// in the frame that first shows a lantern. One pixel drawn now, with the atlas's sampler state, lets the GPU
// process compile while the page fetches and decodes the design.
void LanternRenderer::warmUp() {
  const std::uint8_t white[4] = {255, 255, 255, 255};
  glBindTexture(GL_TEXTURE_2D, texture_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 1, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, white);
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  std::vector<float> vertices;
  const Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  for (const Eigen::Vector3f& corner : {Eigen::Vector3f(-1, -1, 0), Eigen::Vector3f(3, -1, 0), Eigen::Vector3f(-1, 3, 0)})
    addVertex(vertices, corner, normal, 0.5f, 0.5f, 0.0f);
  glBindBuffer(GL_ARRAY_BUFFER, vertexBuffer_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(), GL_STATIC_DRAW);
  vertexCount_ = 3;
  OrbitCamera camera;
  camera.target = Eigen::Vector3f::Zero();
  camera.distance = 2.0f;
  camera.pitch = 1.5f;
  glViewport(0, 0, 1, 1);
  draw(camera, 1, 1, ViewStyle{}, false);
  draw(camera, 1, 1, ViewStyle{}, true);
  vertexCount_ = 0;
  glBindTexture(GL_TEXTURE_2D, 0);
}

void LanternRenderer::upload(const web::DesignScene& scene) {
  const nlohmann::json& pattern = scene.header.value("pattern", nlohmann::json::object());
  sheetCount_ = pattern.value("sheets", 0);
  sheetsDrawn_ = 0;
  const web::SceneMesh& paper = scene.paper;
  const int vertexTotal = paper.vertexCount();
  const std::vector<std::int32_t>& starts = scene.paperPieceStart;
  const bool printable = sheetCount_ > 0 && static_cast<int>(scene.paperSheetMm.size()) == 2 * vertexTotal &&
                         static_cast<int>(scene.paperSheet.size()) == vertexTotal && starts.size() >= 2 &&
                         starts.back() == vertexTotal;
  if (!printable) sheetCount_ = 0;

  // The tiles: each piece's rectangle on its sheet with a margin for the texture filter, packed in shelves
  // (tallest first) about as wide as the packing is tall.
  tiles_.clear();
  std::vector<int> tileOfVertex(vertexTotal, -1);
  constexpr float margin = 2.0f, gap = 2.0f;
  double area = 0;
  for (size_t piece = 0; printable && piece + 1 < starts.size(); ++piece) {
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
    tiles_.push_back(tile);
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
    tile.atlasX = x;
    tile.atlasY = y;
    x += width + gap;
    usedWidth = std::max(usedWidth, x);
    shelfHeight = std::max(shelfHeight, height);
  }
  const float usedHeight = y + shelfHeight;

  // As sharp as the largest texture allows, up to about two pixels per millimetre of paper.
  GLint largest = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &largest);
  const float limit = static_cast<float>(std::min(kLargestAtlas, std::max(largest, 256)));
  if (sheetCount_ > 0 && usedWidth > 0 && usedHeight > 0) {
    pixelsPerMm_ = std::min({kMostPixelsPerMm, limit / usedWidth, limit / usedHeight});
    const int width = std::max(1, static_cast<int>(std::ceil(usedWidth * pixelsPerMm_)));
    const int height = std::max(1, static_cast<int>(std::ceil(usedHeight * pixelsPerMm_)));
    glBindTexture(GL_TEXTURE_2D, texture_);
    if (width != atlasWidth_ || height != atlasHeight_) {
      atlasWidth_ = width;
      atlasHeight_ = height;
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
      glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
      glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);
    } else {
      glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    }
    // Until every sheet is drawn the atlas has no mipmaps: plain linear filtering.
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glViewport(0, 0, atlasWidth_, atlasHeight_);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(0.98f, 0.97f, 0.94f, 1.0f);  // blank paper until its sheet is printed
    glClear(GL_COLOR_BUFFER_BIT);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glBindTexture(GL_TEXTURE_2D, 0);
  } else {
    sheetCount_ = 0;
  }

  // The paper: unshared corners, so each face keeps its own normal (paper is flat between folds).
  std::vector<float> vertices;
  vertices.reserve(paper.triangles.size() * kFloatsPerVertex + 96 * 8 * 6 * kFloatsPerVertex);
  auto at = [&](int vertex) {
    return Eigen::Vector3f(paper.positions[3 * vertex], paper.positions[3 * vertex + 1], paper.positions[3 * vertex + 2]);
  };
  for (int triangle = 0; triangle * 3 + 2 < static_cast<int>(paper.triangles.size()); ++triangle) {
    const std::int32_t* corner = &paper.triangles[3 * triangle];
    if (std::min({corner[0], corner[1], corner[2]}) < 0 || std::max({corner[0], corner[1], corner[2]}) >= vertexTotal) continue;
    const Eigen::Vector3f normal = (at(corner[1]) - at(corner[0])).cross(at(corner[2]) - at(corner[0])).normalized();
    for (int k = 0; k < 3; ++k) {
      float u = 0.5f, v = 0.5f;
      const int tileIndex = sheetCount_ > 0 ? tileOfVertex[corner[k]] : -1;
      if (tileIndex >= 0) {
        const Tile& tile = tiles_[tileIndex];
        const float xMm = tile.atlasX + scene.paperSheetMm[2 * corner[k]] - tile.minX;
        const float yMm = tile.atlasY + scene.paperSheetMm[2 * corner[k] + 1] - tile.minY;
        // The atlas is drawn y down (ImGui's screen) into a framebuffer whose rows go up.
        u = xMm * pixelsPerMm_ / atlasWidth_;
        v = 1.0f - yMm * pixelsPerMm_ / atlasHeight_;
      }
      addVertex(vertices, at(corner[k]), normal, u, v, 0.0f);
    }
  }
  paperVertexCount_ = static_cast<int>(vertices.size() / kFloatsPerVertex);

  const nlohmann::json& ring = scene.header.value("ring", nlohmann::json::object());
  Eigen::Vector3f centre = Eigen::Vector3f::Zero(), axis = Eigen::Vector3f::UnitZ();
  float radius = 0.0f;
  if (ring.contains("centre") && ring.contains("radius")) {
    for (int i = 0; i < 3; ++i) centre[i] = ring["centre"][i].get<float>();
    radius = ring["radius"].get<float>();
    const nlohmann::json& cut = scene.header.value("cut", nlohmann::json::object());
    if (ring.contains("normal")) {
      for (int i = 0; i < 3; ++i) axis[i] = ring["normal"][i].get<float>();
    } else if (cut.contains("normal")) {
      for (int i = 0; i < 3; ++i) axis[i] = cut["normal"][i].get<float>();
    }
  }
  if (paperVertexCount_ > 0) addRing(vertices, centre, axis, radius);
  // The fuel cell hangs at the ring's centre, a little inside; its flame burns just above it.
  flame_ = centre + 0.12f * axis.normalized();

  glBindBuffer(GL_ARRAY_BUFFER, vertexBuffer_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(), GL_STATIC_DRAW);
  vertexCount_ = static_cast<int>(vertices.size() / kFloatsPerVertex);
}

bool LanternRenderer::drawNextSheet(const web::DesignScene& scene) {
  if (sheetsDrawn_ >= sheetCount_) return false;
  const int sheet = sheetsDrawn_++;
  const float scale = pixelsPerMm_;
  ImDrawList list(ImGui::GetDrawListSharedData());
  list._ResetForNewFrame();
  ImFont* font = ImGui::GetFont();
  list.PushTextureID(font->ContainerAtlas->TexID);
  // Lines about half a millimetre wide, as printed; never thinner than a pixel and a half.
  const float width = std::max(1.5f, 0.5f * scale);
  for (const Tile& tile : tiles_) {
    if (tile.sheet != sheet) continue;
    auto at = [&](float xMm, float yMm) {
      return ImVec2(scale * (tile.atlasX + xMm - tile.minX), scale * (tile.atlasY + yMm - tile.minY));
    };
    list.PushClipRect(at(tile.minX, tile.minY), at(tile.maxX, tile.maxY));
    for (size_t s = 0; s + 5 < scene.patternSegments.size(); s += 6) {
      const float* segment = &scene.patternSegments[s];
      if (static_cast<int>(segment[0]) != sheet) continue;
      if (std::max(segment[2], segment[4]) < tile.minX || std::min(segment[2], segment[4]) > tile.maxX ||
          std::max(segment[3], segment[5]) < tile.minY || std::min(segment[3], segment[5]) > tile.maxY)
        continue;
      const ImU32 ink = inkOf(static_cast<int>(segment[1]));
      if (ink == 0) continue;
      list.AddLine(at(segment[2], segment[3]), at(segment[4], segment[5]), ink, width);
    }
    for (const web::SceneLabel& label : scene.labels) {
      if (label.sheet != sheet || label.text.empty()) continue;
      if (label.x < tile.minX || label.x > tile.maxX || label.y < tile.minY || label.y > tile.maxY) continue;
      const float size = std::max(label.height * scale, 4.0f);
      const ImVec2 extent = font->CalcTextSizeA(size, FLT_MAX, 0.0f, label.text.c_str());
      const ImVec2 centre = at(label.x, label.y);
      const int first = list.VtxBuffer.Size;
      list.AddText(font, size, ImVec2(centre.x - 0.5f * extent.x, centre.y - 0.5f * extent.y), IM_COL32(40, 36, 32, 255),
                   label.text.c_str());
      // Turned to the label's direction about its centre (y down, as on the sheet).
      const float cosine = label.directionX, sine = label.directionY;
      if (std::abs(cosine - 1.0f) > 1e-4f || std::abs(sine) > 1e-4f) {
        for (int index = first; index < list.VtxBuffer.Size; ++index) {
          ImVec2& p = list.VtxBuffer[index].pos;
          const float dx = p.x - centre.x, dy = p.y - centre.y;
          p = ImVec2(centre.x + cosine * dx - sine * dy, centre.y + sine * dx + cosine * dy);
        }
      }
    }
    list.PopClipRect();
  }
  list.PopTextureID();

  if (list.VtxBuffer.Size > 0) {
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
    ImGui_ImplOpenGL3_RenderDrawData(&data);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }
  if (sheetsDrawn_ == sheetCount_) {
    glBindTexture(GL_TEXTURE_2D, texture_);
    glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glBindTexture(GL_TEXTURE_2D, 0);
  }
  return true;
}

void LanternRenderer::draw(const OrbitCamera& camera, int framebufferWidth, int framebufferHeight,
                           const ViewStyle& style, bool lit) const {
  if (!program_ || vertexCount_ == 0 || framebufferWidth <= 0 || framebufferHeight <= 0) return;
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
  glBindTexture(GL_TEXTURE_2D, texture_);
  glUniform1i(patternLocation_, 0);
  glBindVertexArray(vertexArray_);
  glDrawArrays(GL_TRIANGLES, 0, vertexCount_);
  glBindVertexArray(0);
  glBindTexture(GL_TEXTURE_2D, 0);
  glDisable(GL_DEPTH_TEST);
}

}  // namespace sky::app
