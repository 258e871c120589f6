// Orbit camera and mesh renderer of the 3D view (see viewer.h).
#include "app/viewer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace sky::app {
namespace {

constexpr float kMaxPitch = 1.55f;  // just short of the poles, where yaw would flip the view

const char* kVertexShader = R"(#version 300 es
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 barycentric;
layout(location = 3) in vec3 colour;
uniform mat4 viewProjection;
out vec3 worldPosition;
out vec3 worldNormal;
out vec3 edgeCoordinates;
out vec3 paperColour;
void main() {
  worldPosition = position;
  paperColour = colour;
  worldNormal = normal;
  edgeCoordinates = barycentric;
  gl_Position = viewProjection * vec4(position, 1.0);
}
)";

// Two-sided: an open lantern shows its inside, drawn darker so the opening reads as an opening.
// The light rides above the eye, so whatever the user looks at is lit; the hemisphere term keeps the faces
// that turn away from it readable (sky blue from above, a warm bounce from below, like a lantern at dusk).
const char* kFragmentShader = R"(#version 300 es
precision highp float;
in vec3 worldPosition;
in vec3 worldNormal;
in vec3 edgeCoordinates;
in vec3 paperColour;
uniform vec3 eye;
uniform float showEdges;
out vec4 fragmentColour;
void main() {
  vec3 normal = normalize(worldNormal);
  vec3 toEye = normalize(eye - worldPosition);
  bool inside = !gl_FrontFacing;
  if (inside) normal = -normal;
  vec3 ambient = mix(vec3(0.32, 0.27, 0.24), vec3(0.50, 0.56, 0.72), 0.5 + 0.5 * normal.z);
  vec3 toLight = normalize(toEye + vec3(0.0, 0.0, 0.5));
  float diffuse = max(dot(normal, toLight), 0.0);
  float specular = pow(max(dot(normal, normalize(toLight + toEye)), 0.0), 40.0) * 0.18;
  vec3 base = inside ? paperColour * 0.5 : paperColour;
  vec3 colour = base * (0.6 * ambient + 0.7 * diffuse) + vec3(specular);
  if (showEdges > 0.5) {
    vec3 coverage = smoothstep(vec3(0.0), 1.2 * fwidth(edgeCoordinates), edgeCoordinates);
    float edge = 1.0 - min(min(coverage.x, coverage.y), coverage.z);
    colour = mix(colour, colour * 0.6, edge);
  }
  fragmentColour = vec4(min(colour, vec3(1.0)), 1.0);
}
)";

}  // namespace

PendingProgram startProgram(const char* vertexSource, const char* fragmentSource) {
  PendingProgram pending;
  pending.vertexShader = glCreateShader(GL_VERTEX_SHADER);
  glShaderSource(pending.vertexShader, 1, &vertexSource, nullptr);
  glCompileShader(pending.vertexShader);
  pending.fragmentShader = glCreateShader(GL_FRAGMENT_SHADER);
  glShaderSource(pending.fragmentShader, 1, &fragmentSource, nullptr);
  glCompileShader(pending.fragmentShader);
  pending.program = glCreateProgram();
  glAttachShader(pending.program, pending.vertexShader);
  glAttachShader(pending.program, pending.fragmentShader);
  glLinkProgram(pending.program);
  return pending;
}

GLuint finishProgram(PendingProgram& pending, const char* what, std::string& message) {
  if (!pending.program) {
    message = std::string(what) + " was never started";
    return 0;
  }
  const GLuint program = pending.program;
  GLint linked = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &linked);
  if (linked != GL_TRUE) {
    // A shader that did not compile says why; otherwise the link does.
    char log[1024] = {};
    bool compiled = true;
    for (const GLuint shader : {pending.vertexShader, pending.fragmentShader}) {
      GLint status = GL_FALSE;
      glGetShaderiv(shader, GL_COMPILE_STATUS, &status);
      if (status == GL_TRUE) continue;
      compiled = false;
      glGetShaderInfoLog(shader, sizeof log, nullptr, log);
      message = std::string(what) + ": " + (shader == pending.vertexShader ? "vertex" : "fragment") + " shader: " + log;
      break;
    }
    if (compiled) {
      glGetProgramInfoLog(program, sizeof log, nullptr, log);
      message = std::string(what) + " did not link: " + log;
    }
    glDeleteProgram(program);
  }
  glDeleteShader(pending.vertexShader);
  glDeleteShader(pending.fragmentShader);
  pending = PendingProgram();
  return linked == GL_TRUE ? program : 0;
}

namespace {

// A program started and never finished.
void discard(PendingProgram& pending) {
  if (!pending.program) return;
  glDeleteProgram(pending.program);
  glDeleteShader(pending.vertexShader);
  glDeleteShader(pending.fragmentShader);
  pending = PendingProgram();
}

}  // namespace

GLuint linkProgram(const char* vertexSource, const char* fragmentSource, const char* what, std::string& message) {
  PendingProgram pending = startProgram(vertexSource, fragmentSource);
  return finishProgram(pending, what, message);
}

namespace {

// A vertex array over one interleaved buffer of `attributes` vec3 attributes (locations 0, 1, ...).
void interleavedVertexArray(GLuint& vertexArray, GLuint& vertexBuffer, GLuint attributes) {
  glGenVertexArrays(1, &vertexArray);
  glGenBuffers(1, &vertexBuffer);
  glBindVertexArray(vertexArray);
  glBindBuffer(GL_ARRAY_BUFFER, vertexBuffer);
  const GLsizei stride = static_cast<GLsizei>(3 * attributes * sizeof(float));
  for (GLuint attribute = 0; attribute < attributes; ++attribute) {
    glEnableVertexAttribArray(attribute);
    glVertexAttribPointer(attribute, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(static_cast<std::uintptr_t>(3 * attribute * sizeof(float))));
  }
  glBindVertexArray(0);
}

Eigen::Matrix4f lookAt(const Eigen::Vector3f& eye, const Eigen::Vector3f& target, const Eigen::Vector3f& up) {
  const Eigen::Vector3f forward = (target - eye).normalized();
  const Eigen::Vector3f side = forward.cross(up).normalized();
  const Eigen::Vector3f trueUp = side.cross(forward);
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity();
  view.block<1, 3>(0, 0) = side.transpose();
  view.block<1, 3>(1, 0) = trueUp.transpose();
  view.block<1, 3>(2, 0) = -forward.transpose();
  view(0, 3) = -side.dot(eye);
  view(1, 3) = -trueUp.dot(eye);
  view(2, 3) = forward.dot(eye);
  return view;
}

// Looking straight down at the origin from above: the pixel at the centre of a 1 x 1 viewport sees the
// warm-up triangle (or line) around the origin.
OrbitCamera warmUpCamera() {
  OrbitCamera camera;
  camera.target = Eigen::Vector3f::Zero();
  camera.distance = 2.0f;
  camera.pitch = 1.5f;
  return camera;
}

}  // namespace

Eigen::Vector3f OrbitCamera::eye() const {
  const Eigen::Vector3f direction(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
  return target + distance * direction;
}

Eigen::Matrix4f OrbitCamera::view() const { return lookAt(eye(), target, Eigen::Vector3f::UnitZ()); }

Eigen::Matrix4f OrbitCamera::projection(float aspect) const {
  // Planes that hug the scene keep depth precision where the mesh is, however far the user zooms.
  const float nearPlane = std::max(distance - 2.0f * sceneRadius, 0.01f * sceneRadius);
  const float farPlane = distance + 2.0f * sceneRadius;
  const float focal = 1.0f / std::tan(0.5f * verticalFieldOfView);
  Eigen::Matrix4f projection = Eigen::Matrix4f::Zero();
  projection(0, 0) = focal / aspect;
  projection(1, 1) = focal;
  projection(2, 2) = (farPlane + nearPlane) / (nearPlane - farPlane);
  projection(2, 3) = 2.0f * farPlane * nearPlane / (nearPlane - farPlane);
  projection(3, 2) = -1.0f;
  return projection;
}

void fitToView(OrbitCamera& camera, const BoundingBox& box, float aspect) {
  const Eigen::Vector3f centre = (0.5 * (box.min + box.max)).cast<float>();
  const float radius = std::max(0.5f * static_cast<float>(box.diagonal()), 1e-6f);
  // The bounding sphere must fit the narrower of the two fields of view, with a margin for the panels.
  const float halfVertical = 0.5f * camera.verticalFieldOfView;
  const float halfHorizontal = std::atan(std::tan(halfVertical) * aspect);
  const float halfField = std::min(halfVertical, halfHorizontal);
  camera.target = centre;
  camera.sceneRadius = radius;
  camera.distance = 1.1f * radius / std::sin(halfField);
}

void orbit(OrbitCamera& camera, float deltaX, float deltaY) {
  constexpr float radiansPerPixel = 0.008f;
  camera.yaw -= deltaX * radiansPerPixel;
  camera.pitch = std::clamp(camera.pitch + deltaY * radiansPerPixel, -kMaxPitch, kMaxPitch);
}

void pan(OrbitCamera& camera, float deltaX, float deltaY, float viewportHeight) {
  // One pixel of drag moves the target by one pixel's worth of the view at the target's depth.
  const float unitsPerPixel =
      2.0f * camera.distance * std::tan(0.5f * camera.verticalFieldOfView) / std::max(viewportHeight, 1.0f);
  const Eigen::Matrix4f view = camera.view();
  const Eigen::Vector3f side = view.block<1, 3>(0, 0).transpose();
  const Eigen::Vector3f up = view.block<1, 3>(1, 0).transpose();
  camera.target += unitsPerPixel * (-deltaX * side + deltaY * up);
}

void zoom(OrbitCamera& camera, float factor) {
  camera.distance = std::clamp(camera.distance * factor, 0.2f * camera.sceneRadius, 50.0f * camera.sceneRadius);
}

MeshRenderer::~MeshRenderer() {
  discard(pending_);
  if (vertexBuffer_) glDeleteBuffers(1, &vertexBuffer_);
  if (vertexArray_) glDeleteVertexArrays(1, &vertexArray_);
  if (program_) glDeleteProgram(program_);
}

void MeshRenderer::start() {
  if (!program_ && !pending_.program) pending_ = startProgram(kVertexShader, kFragmentShader);
}

bool MeshRenderer::create(std::string& message) {
  if (program_) return true;
  start();
  program_ = finishProgram(pending_, "shader program", message);
  if (!program_) return false;
  viewProjectionLocation_ = glGetUniformLocation(program_, "viewProjection");
  eyeLocation_ = glGetUniformLocation(program_, "eye");
  edgesLocation_ = glGetUniformLocation(program_, "showEdges");
  interleavedVertexArray(vertexArray_, vertexBuffer_, 4);  // position, normal, barycentric, colour
  return true;
}

void MeshRenderer::upload(const std::vector<float>& positions, const std::vector<std::int32_t>& triangles,
                          const CornerColour& colour) {
  std::vector<float> vertices;
  vertices.reserve(triangles.size() * 12);
  static const float corners[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int vertexTotal = static_cast<int>(positions.size() / 3);
  auto at = [&](int vertex) { return Eigen::Vector3f(positions[3 * vertex], positions[3 * vertex + 1], positions[3 * vertex + 2]); };
  for (int triangle = 0; triangle * 3 + 2 < static_cast<int>(triangles.size()); ++triangle) {
    const int* corner = &triangles[3 * triangle];
    if (corner[0] < 0 || corner[1] < 0 || corner[2] < 0 || corner[0] >= vertexTotal || corner[1] >= vertexTotal ||
        corner[2] >= vertexTotal)
      continue;
    const Eigen::Vector3f normal = (at(corner[1]) - at(corner[0])).cross(at(corner[2]) - at(corner[0])).normalized();
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f position = at(corner[k]);
      const Eigen::Vector3f shade = colour(triangle, corner[k]);
      vertices.insert(vertices.end(), {position.x(), position.y(), position.z(), normal.x(), normal.y(), normal.z(),
                                       corners[k][0], corners[k][1], corners[k][2], shade.x(), shade.y(), shade.z()});
    }
  }
  glBindBuffer(GL_ARRAY_BUFFER, vertexBuffer_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(),
               GL_STATIC_DRAW);
  vertexCount_ = static_cast<int>(vertices.size() / 12);
  ++version_;
}

void MeshRenderer::upload(const Mesh& mesh, const Eigen::Vector3f& colour) {
  std::vector<float> positions;
  for (const Vec3& p : mesh.positions) positions.insert(positions.end(), {float(p.x()), float(p.y()), float(p.z())});
  std::vector<std::int32_t> triangles;
  for (const Triangle& t : mesh.triangles) triangles.insert(triangles.end(), {t[0], t[1], t[2]});
  upload(positions, triangles, [&](int, int) { return colour; });
}

void MeshRenderer::draw(const OrbitCamera& camera, int framebufferWidth, int framebufferHeight,
                        const ViewStyle& style) const {
  drawArrays(vertexArray_, vertexCount_, camera, framebufferWidth, framebufferHeight, style);
}

void MeshRenderer::drawArrays(GLuint vertexArray, int vertexCount, const OrbitCamera& camera, int framebufferWidth,
                              int framebufferHeight, const ViewStyle& style) const {
  if (!program_ || vertexCount == 0 || framebufferWidth <= 0 || framebufferHeight <= 0) return;
  const float aspect = static_cast<float>(framebufferWidth) / static_cast<float>(framebufferHeight);
  const Eigen::Matrix4f viewProjection = camera.projection(aspect) * camera.view();
  const Eigen::Vector3f eye = camera.eye();
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  glUseProgram(program_);
  glUniformMatrix4fv(viewProjectionLocation_, 1, GL_FALSE, viewProjection.data());  // Eigen is column-major
  glUniform3f(eyeLocation_, eye.x(), eye.y(), eye.z());
  glUniform1f(edgesLocation_, style.showEdges ? 1.0f : 0.0f);
  glBindVertexArray(vertexArray);
  glDrawArrays(GL_TRIANGLES, 0, vertexCount);
  glBindVertexArray(0);
  glDisable(GL_DEPTH_TEST);
}

void MeshRenderer::warmUp() const {
  GLuint vertexArray = 0, vertexBuffer = 0;
  interleavedVertexArray(vertexArray, vertexBuffer, 4);
  const float vertices[] = {-1, -1, 0, 0, 0, 1, 1, 0, 0, 1, 1, 1, 3, -1, 0, 0, 0, 1, 0, 1, 0, 1, 1, 1,
                            -1, 3, 0, 0, 0, 1, 0, 0, 1, 1, 1, 1};
  glBindBuffer(GL_ARRAY_BUFFER, vertexBuffer);
  glBufferData(GL_ARRAY_BUFFER, sizeof vertices, vertices, GL_STATIC_DRAW);
  glViewport(0, 0, 1, 1);
  drawArrays(vertexArray, 3, warmUpCamera(), 1, 1, ViewStyle{});
  glDeleteVertexArrays(1, &vertexArray);
  glDeleteBuffers(1, &vertexBuffer);
}

const char* kLineVertexShader = R"(#version 300 es
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 colour;
uniform mat4 viewProjection;
out vec3 lineColour;
void main() {
  lineColour = colour;
  gl_Position = viewProjection * vec4(position, 1.0);
  gl_Position.z -= 0.002 * gl_Position.w;  // in front of the surface the line lies on
}
)";

const char* kLineFragmentShader = R"(#version 300 es
precision highp float;
in vec3 lineColour;
out vec4 fragmentColour;
void main() { fragmentColour = vec4(lineColour, 1.0); }
)";

LineRenderer::~LineRenderer() {
  discard(pending_);
  if (vertexBuffer_) glDeleteBuffers(1, &vertexBuffer_);
  if (vertexArray_) glDeleteVertexArrays(1, &vertexArray_);
  if (program_) glDeleteProgram(program_);
}

void LineRenderer::start() {
  if (!program_ && !pending_.program) pending_ = startProgram(kLineVertexShader, kLineFragmentShader);
}

bool LineRenderer::create(std::string& message) {
  if (program_) return true;
  start();
  program_ = finishProgram(pending_, "line shader program", message);
  if (!program_) return false;
  viewProjectionLocation_ = glGetUniformLocation(program_, "viewProjection");
  interleavedVertexArray(vertexArray_, vertexBuffer_, 2);  // position, colour
  return true;
}

void LineRenderer::upload(const std::vector<float>& ends) {
  glBindBuffer(GL_ARRAY_BUFFER, vertexBuffer_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(ends.size() * sizeof(float)), ends.data(), GL_DYNAMIC_DRAW);
  vertexCount_ = static_cast<int>(ends.size() / 6);
  ++version_;
}

void LineRenderer::draw(const OrbitCamera& camera, int framebufferWidth, int framebufferHeight) const {
  drawArrays(vertexArray_, vertexCount_, camera, framebufferWidth, framebufferHeight);
}

void LineRenderer::drawArrays(GLuint vertexArray, int vertexCount, const OrbitCamera& camera, int framebufferWidth,
                              int framebufferHeight) const {
  if (!program_ || vertexCount == 0 || framebufferWidth <= 0 || framebufferHeight <= 0) return;
  const float aspect = static_cast<float>(framebufferWidth) / static_cast<float>(framebufferHeight);
  const Eigen::Matrix4f viewProjection = camera.projection(aspect) * camera.view();
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glUseProgram(program_);
  glUniformMatrix4fv(viewProjectionLocation_, 1, GL_FALSE, viewProjection.data());
  glBindVertexArray(vertexArray);
  glDrawArrays(GL_LINES, 0, vertexCount);
  glBindVertexArray(0);
  glDisable(GL_DEPTH_TEST);
}

void LineRenderer::warmUp() const {
  GLuint vertexArray = 0, vertexBuffer = 0;
  interleavedVertexArray(vertexArray, vertexBuffer, 2);
  const float ends[] = {-1, 0, 0, 1, 1, 1, 1, 0, 0, 1, 1, 1};
  glBindBuffer(GL_ARRAY_BUFFER, vertexBuffer);
  glBufferData(GL_ARRAY_BUFFER, sizeof ends, ends, GL_STATIC_DRAW);
  glViewport(0, 0, 1, 1);
  drawArrays(vertexArray, 2, warmUpCamera(), 1, 1);
  glDeleteVertexArrays(1, &vertexArray);
  glDeleteBuffers(1, &vertexBuffer);
}

}  // namespace sky::app
