// The 3D view: an orbit camera around +Z (the lantern frame's up axis), a WebGL2 renderer that draws a
// mesh flat-shaded with two-sided Blinn–Phong over a sky/ground hemisphere light, coloured per corner (paper,
// piece or distance colours), edges optional (barycentric wireframe, after Bærentzen et al. 2006,
// "Single-pass wireframe rendering"), and a line renderer for seams, the ring and the cut plane.
#pragma once
#include <Eigen/Core>
#include <GLES3/gl3.h>

#include <functional>
#include <string>
#include <vector>

#include <cstdint>

#include "core/mesh.h"

namespace sky::app {

// Spherical coordinates around a target point; z is up. Angles in radians, lengths in model units.
struct OrbitCamera {
  Eigen::Vector3f target = Eigen::Vector3f::Zero();
  float distance = 3.0f;
  float yaw = 0.6f;     // around +Z, from +X
  float pitch = 0.35f;  // elevation above the XY plane
  float verticalFieldOfView = 0.75f;
  float sceneRadius = 1.0f;  // of what was fitted: sets the clipping planes and the pan and zoom limits

  Eigen::Vector3f eye() const;
  Eigen::Matrix4f view() const;
  Eigen::Matrix4f projection(float aspect) const;
};

// Frames the whole bounding box, looking from the current direction (a fresh camera's on first load).
void fitToView(OrbitCamera& camera, const BoundingBox& box, float aspect);
// Drags in CSS pixels of a viewport `viewportHeight` pixels tall.
void orbit(OrbitCamera& camera, float deltaX, float deltaY);
void pan(OrbitCamera& camera, float deltaX, float deltaY, float viewportHeight);
// factor > 1 moves away.
void zoom(OrbitCamera& camera, float factor);

struct ViewStyle {
  Eigen::Vector3f paperColour{0.96f, 0.58f, 0.24f};  // a warm lantern orange, lit from inside and out
  Eigen::Vector3f backgroundColour{0.07f, 0.09f, 0.16f};
  bool showEdges = true;
};

// A program handed to the GPU process to compile and link, not yet asked about: every status query (and the
// first use of a program, which WebGL checks) waits until the GPU process has done all it was given, so a
// program started early and finished when needed costs the page's thread no waiting in between.
struct PendingProgram {
  GLuint program = 0;
  GLuint vertexShader = 0;
  GLuint fragmentShader = 0;
};
PendingProgram startProgram(const char* vertexSource, const char* fragmentSource);
// Asks how the link went (waiting for it): the program, or 0 with the log in `message` (the shader that did
// not compile, else the link's). `pending` is spent either way.
GLuint finishProgram(PendingProgram& pending, const char* what, std::string& message);
// Both at once; 0 (with the log in `message`) when the context refuses.
GLuint linkProgram(const char* vertexSource, const char* fragmentSource, const char* what, std::string& message);

// GPU copy of one mesh and the program that draws it. Needs a current WebGL2 context.
class MeshRenderer {
 public:
  MeshRenderer() = default;
  MeshRenderer(const MeshRenderer&) = delete;
  MeshRenderer& operator=(const MeshRenderer&) = delete;
  ~MeshRenderer();

  // Hands the shaders to the GPU process (startProgram); create finishes them. Neither is needed before the
  // first view that draws this renderer (the start-up view is the assembled lantern: LanternRenderer).
  void start();
  // The program (started now unless it was) and the buffers; false (with the log in `message`) when the
  // context refuses them. Done once: true at once afterwards.
  bool create(std::string& message);
  bool created() const { return program_ != 0; }
  // Replaces what is drawn. Vertices are unshared so each face keeps its own normal: paper is flat.
  // positions: x y z per vertex; triangles: i j k; colour(triangle, vertex) gives each corner's colour.
  using CornerColour = std::function<Eigen::Vector3f(int triangle, int vertex)>;
  void upload(const std::vector<float>& positions, const std::vector<std::int32_t>& triangles, const CornerColour& colour);
  void upload(const Mesh& mesh, const Eigen::Vector3f& colour);
  void draw(const OrbitCamera& camera, int framebufferWidth, int framebufferHeight, const ViewStyle& style) const;
  // Draws a triangle at one pixel of the framebuffer bound, from buffers of its own (the mesh uploaded stays),
  // so that a software renderer compiles the program's code for that target now rather than in a later frame.
  void warmUp() const;
  int triangleCount() const { return vertexCount_ / 3; }
  // Counts the uploads: a picture of the scene kept from before one is stale (scene_cache.h).
  int version() const { return version_; }

 private:
  void drawArrays(GLuint vertexArray, int vertexCount, const OrbitCamera& camera, int framebufferWidth,
                  int framebufferHeight, const ViewStyle& style) const;
  PendingProgram pending_;
  GLuint program_ = 0;
  GLuint vertexArray_ = 0;
  GLuint vertexBuffer_ = 0;
  GLint viewProjectionLocation_ = -1;
  GLint eyeLocation_ = -1;
  GLint edgesLocation_ = -1;
  int vertexCount_ = 0;
  int version_ = 0;
};

// Line segments with a colour per end, drawn a hair in front of the surface they lie on.
class LineRenderer {
 public:
  LineRenderer() = default;
  LineRenderer(const LineRenderer&) = delete;
  LineRenderer& operator=(const LineRenderer&) = delete;
  ~LineRenderer();
  void start();  // as MeshRenderer's
  bool create(std::string& message);
  bool created() const { return program_ != 0; }
  // Six floats per end: x y z r g b; two ends per segment.
  void upload(const std::vector<float>& ends);
  void draw(const OrbitCamera& camera, int framebufferWidth, int framebufferHeight) const;
  // A line at one pixel of the framebuffer bound (see MeshRenderer::warmUp).
  void warmUp() const;
  int segmentCount() const { return vertexCount_ / 2; }
  int version() const { return version_; }  // counts the uploads

 private:
  void drawArrays(GLuint vertexArray, int vertexCount, const OrbitCamera& camera, int framebufferWidth,
                  int framebufferHeight) const;
  PendingProgram pending_;
  GLuint program_ = 0;
  GLuint vertexArray_ = 0;
  GLuint vertexBuffer_ = 0;
  GLint viewProjectionLocation_ = -1;
  int vertexCount_ = 0;
  int version_ = 0;
};

}  // namespace sky::app
