// The assembled lantern: the laid-out pieces on the lantern, each carrying its printed sheet as a texture,
// the bamboo ring as a tube, and, when lit, the warm light of a flame at the ring's centre shining through the
// paper (brighter near the flame). The printed sheets — cut lines, folds, marks and labels, as the Sheets view
// draws them — are drawn once per design into a texture atlas with ImGui's own draw lists into a framebuffer:
// one tile per piece (its rectangle on its sheet, packed in shelves, so the atlas holds paper, not the empty
// sheet between pieces), one sheet's pieces per frame so that no frame carries them all. Each paper vertex
// takes its texture coordinate from its place on its sheet, which is the piece's own 2D position (isometric
// to the 3D one), moved into its piece's tile.
#pragma once
#include <Eigen/Core>
#include <GLES3/gl3.h>

#include <string>
#include <vector>

#include "app/viewer.h"
#include "wasm_bindings/design_scene.h"

namespace sky::app {

class LanternRenderer {
 public:
  LanternRenderer() = default;
  LanternRenderer(const LanternRenderer&) = delete;
  LanternRenderer& operator=(const LanternRenderer&) = delete;
  ~LanternRenderer();

  // Compiles the shaders and makes the atlas's framebuffer; false (with the log in `message`) on refusal.
  bool create(std::string& message);
  // A new design: the paper with its atlas coordinates and the ring go to the GPU; the atlas starts blank
  // (paper white) and fills as drawNextSheet is called.
  void upload(const web::DesignScene& scene);
  // Draws the next sheet of `scene` into the atlas; call between ImGui::NewFrame and ImGui::Render (the text
  // uses ImGui's font). False when there was nothing left to draw.
  bool drawNextSheet(const web::DesignScene& scene);
  bool sheetsPending() const { return sheetsDrawn_ < sheetCount_; }
  bool hasPaper() const { return paperVertexCount_ > 0; }
  int sheetsDrawn() const { return sheetsDrawn_; }
  int atlasWidth() const { return atlasWidth_; }
  int atlasHeight() const { return atlasHeight_; }
  // lit: the flame burns (the paper glows from inside); otherwise the lantern is lit like the other views.
  void draw(const OrbitCamera& camera, int framebufferWidth, int framebufferHeight, const ViewStyle& style,
            bool lit) const;

 private:
  void warmUp();

  GLuint program_ = 0;
  GLuint vertexArray_ = 0;
  GLuint vertexBuffer_ = 0;
  GLuint texture_ = 0;
  GLuint framebuffer_ = 0;
  GLint viewProjectionLocation_ = -1, eyeLocation_ = -1, paperLocation_ = -1, litLocation_ = -1,
        flameLocation_ = -1, patternLocation_ = -1;
  int paperVertexCount_ = 0;  // the ring's vertices follow the paper's in the buffer
  int vertexCount_ = 0;
  // A piece's rectangle on its sheet (mm) and where it sits in the atlas (mm of atlas, before pixelsPerMm_).
  struct Tile {
    int sheet = 0;
    float minX = 0, minY = 0, maxX = 0, maxY = 0;
    float atlasX = 0, atlasY = 0;
  };
  std::vector<Tile> tiles_;
  int atlasWidth_ = 0, atlasHeight_ = 0;
  float pixelsPerMm_ = 1.0f;
  int sheetCount_ = 0, sheetsDrawn_ = 0;
  Eigen::Vector3f flame_ = Eigen::Vector3f::Zero();
};

}  // namespace sky::app
