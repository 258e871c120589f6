// The kept picture of the 3D view (see scene_cache.h).
#include "app/scene_cache.h"

#include "app/viewer.h"

#include <algorithm>
#include <cmath>

namespace sky::app {
namespace {

// One triangle over the whole canvas; the picture fills `extent` of the texture (less than all of it when
// it was drawn coarse).
const char* kCopyVertexShader = R"(#version 300 es
uniform vec2 extent;
out vec2 pictureCoordinate;
void main() {
  vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  pictureCoordinate = corner * extent;
  gl_Position = vec4(2.0 * corner - 1.0, 0.0, 1.0);
}
)";

const char* kCopyFragmentShader = R"(#version 300 es
precision mediump float;
uniform sampler2D picture;
in vec2 pictureCoordinate;
out vec4 fragmentColour;
void main() { fragmentColour = vec4(texture(picture, pictureCoordinate).rgb, 1.0); }
)";

}  // namespace

SceneCache::~SceneCache() {
  if (copyProgram_) glDeleteProgram(copyProgram_);
  if (copyVertexArray_) glDeleteVertexArrays(1, &copyVertexArray_);
  if (framebuffer_) glDeleteFramebuffers(1, &framebuffer_);
  if (colour_) glDeleteTextures(1, &colour_);
  if (depth_) glDeleteRenderbuffers(1, &depth_);
}

bool SceneCache::prepare(std::string& message) {
  if (copyProgram_) return true;
  copyProgram_ = linkProgram(kCopyVertexShader, kCopyFragmentShader, "the 3D view's copy program", message);
  if (!copyProgram_) return false;
  extentLocation_ = glGetUniformLocation(copyProgram_, "extent");
  glUseProgram(copyProgram_);
  glUniform1i(glGetUniformLocation(copyProgram_, "picture"), 0);
  glUseProgram(0);
  glGenVertexArrays(1, &copyVertexArray_);  // no attributes: the corners come from gl_VertexID
  // A texture like the picture's (RGBA8, one level), copied sharp and coarse.
  GLuint texture = 0;
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, 1, 1);
  glViewport(0, 0, 1, 1);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glUseProgram(copyProgram_);
  glUniform2f(extentLocation_, 1.0f, 1.0f);
  glBindVertexArray(copyVertexArray_);
  for (const GLint filter : {GL_NEAREST, GL_LINEAR}) {
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }
  glBindVertexArray(0);
  glUseProgram(0);
  glBindTexture(GL_TEXTURE_2D, 0);
  glDeleteTextures(1, &texture);
  return true;
}

void SceneCache::bindForWarmUp() const {
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glViewport(0, 0, 1, 1);
  glDisable(GL_SCISSOR_TEST);
}

bool SceneCache::create(int width, int height, std::string& message) {
  glGenFramebuffers(1, &framebuffer_);
  allocate(std::max(width, 1), std::max(height, 1));
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  // Not prepared before: the copy's warm-up pixel goes into the cache's picture (cleared before it is first
  // drawn), never onto the canvas, which keeps its pixels.
  const bool prepared = status == GL_FRAMEBUFFER_COMPLETE && prepare(message);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (prepared) return true;
  if (status != GL_FRAMEBUFFER_COMPLETE)
    message = "the 3D view's framebuffer is incomplete (status " + std::to_string(status) + ")";
  glDeleteFramebuffers(1, &framebuffer_);
  framebuffer_ = 0;
  return false;
}

// Immutable storage, made again at a new size: a resize is rare (the window or the pixel ratio changed).
void SceneCache::allocate(int width, int height) {
  if (colour_) glDeleteTextures(1, &colour_);
  if (depth_) glDeleteRenderbuffers(1, &depth_);
  glGenTextures(1, &colour_);
  glBindTexture(GL_TEXTURE_2D, colour_);
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, width, height);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glBindTexture(GL_TEXTURE_2D, 0);
  glGenRenderbuffers(1, &depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour_, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  width_ = width;
  height_ = height;
  hasPicture_ = false;
}

bool SceneCache::holds(const SceneKey& key, float scale, int width, int height) const {
  return hasPicture_ && key == key_ && scale == drawnScale_ && width == canvasWidth_ && height == canvasHeight_;
}

void SceneCache::beginPicture(int width, int height, float scale, const float background[3], int& drawWidth,
                              int& drawHeight) {
  width = std::max(width, 1);
  height = std::max(height, 1);
  if (width != width_ || height != height_) allocate(width, height);
  drawWidth = std::max(1, static_cast<int>(std::lround(width * scale)));
  drawHeight = std::max(1, static_cast<int>(std::lround(height * scale)));
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glViewport(0, 0, drawWidth, drawHeight);
  // Only the part drawn: a clear ignores the viewport but obeys the scissor (which ImGui's pass leaves on).
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, 0, drawWidth, drawHeight);
  glClearColor(background[0], background[1], background[2], 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  drawnWidth_ = drawWidth;
  drawnHeight_ = drawHeight;
  drawnScale_ = scale;
  canvasWidth_ = width;
  canvasHeight_ = height;
}

void SceneCache::endPicture(const SceneKey& key) {
  key_ = key;
  hasPicture_ = true;
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void bindCanvas(int width, int height, const PixelBox* box) {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, width, height);
  if (box) {
    glEnable(GL_SCISSOR_TEST);
    glScissor(box->x, box->y, box->width, box->height);
  } else {
    glDisable(GL_SCISSOR_TEST);
  }
}

// A textured triangle rather than glBlitFramebuffer: in headless Chromium on SwiftShader a blit from this
// framebuffer onto the canvas's (which has no alpha) left the 3D view black in the views after the first.
void SceneCache::present(int width, int height, const PixelBox* box) const {
  bindCanvas(width, height, box);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glUseProgram(copyProgram_);
  glUniform2f(extentLocation_, static_cast<float>(drawnWidth_) / static_cast<float>(width_),
              static_cast<float>(drawnHeight_) / static_cast<float>(height_));
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, colour_);
  // A sharp picture is copied pixel for pixel (no filtering to pay for); a coarse one is scaled up smoothly.
  const GLint filter = drawnWidth_ == width && drawnHeight_ == height ? GL_NEAREST : GL_LINEAR;
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
  glBindVertexArray(copyVertexArray_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glBindTexture(GL_TEXTURE_2D, 0);
  glUseProgram(0);
  glDisable(GL_SCISSOR_TEST);
}

}  // namespace sky::app
