// The assembled lantern: the laid-out pieces on the lantern, each carrying its printed sheet as a texture,
// the bamboo ring as a tube, and, when lit, the warm light of a flame at the ring's centre shining through the
// paper (brighter near the flame). The printed sheets — cut lines, folds, marks and labels, as the Sheets view
// draws them — are drawn once per design into a texture atlas with ImGui's own draw lists into a framebuffer:
// one tile per piece (its rectangle on its sheet, packed in shelves, so the atlas holds paper, not the empty
// sheet between pieces). Each paper vertex takes its texture coordinate from its place on its sheet, which is
// the piece's own 2D position (isometric to the 3D one), moved into its piece's tile.
// A software renderer (SwiftShader, headless browsers, machines without a GPU) takes long over big textures,
// so the atlas is made a slice per frame: a few tiles at a time within a budget of pixels and lines, then its
// mip levels one band at a time (glGenerateMipmap would do the whole chain in one frame). Until it is done,
// the lantern is shown in plain paper. A tiled print leaves the tissue unprinted (the pattern is printed on
// the template pages): its lantern shows only the pieces' edges, where they overlap their neighbours' tabs.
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
  // A new design: the paper with its atlas coordinates and the ring go to the GPU; the atlas is made by
  // later calls of printNextSlice, and the lantern is plain paper until then.
  void upload(const web::DesignScene& scene);
  // The next slice of the atlas of `scene` (the design last uploaded): tiles within this frame's budget, or
  // a band of a mip level; call between ImGui::NewFrame and ImGui::Render (the text uses ImGui's font).
  // False when there was nothing left to do.
  bool printNextSlice(const web::DesignScene& scene);
  bool printing() const { return printable_ && !printed_; }
  // The next slice is the first and makes the atlas's storage (a fill of the whole mip chain on a software
  // renderer: ~0.2-0.3 s of the GPU process when profiled), best done in a frame that presents nothing.
  bool nextSliceMakesStorage() const {
    return printing() && tilesPrinted_ == 0 &&
           (!texture_ || allocatedWidth_ != storageWidth_ || allocatedHeight_ != storageHeight_);
  }
  // The time from the last frame to this one: the slices shrink while frames are late, and grow again.
  void paceSlices(double frameIntervalMs);
  float pace() const { return pace_; }
  // The atlas is complete and on the lantern.
  bool printed() const { return printed_; }
  // The print is tiled: the lantern shows the pieces' edges, not the pattern.
  bool tiledPrint() const { return tiledPrint_; }
  bool hasPaper() const { return paperIndexCount_ > 0; }
  int tilesPrinted() const { return tilesPrinted_; }
  int tileCount() const { return static_cast<int>(tiles_.size()); }
  int slicesDrawn() const { return slicesDrawn_; }
  // Counts the changes to what draw() shows (a new design, the print completed): a picture of the scene
  // kept from before one is stale (scene_cache.h).
  int version() const { return version_; }
  int atlasWidth() const { return atlasWidth_; }
  int atlasHeight() const { return atlasHeight_; }
  // lit: the flame burns (the paper glows from inside); otherwise the lantern is lit like the other views.
  void draw(const OrbitCamera& camera, int framebufferWidth, int framebufferHeight, const ViewStyle& style,
            bool lit) const;
  // Draws a triangle lit and unlit at one pixel of the framebuffer bound (and leaves the lantern's buffers
  // alone), so that the GPU process compiles the program's code for that target now (see lantern_view.cpp).
  void warmUp();

 private:
  void drawArrays(GLuint vertexArray, int indexCount, const OrbitCamera& camera, int framebufferWidth,
                  int framebufferHeight, const ViewStyle& style, bool lit, GLuint pattern) const;
  void allocateAtlas();
  void printTiles(const web::DesignScene& scene);
  void reduceMipBand();
  bool sliceFinished();
  void fenceSlice();

  GLuint program_ = 0;
  GLuint vertexArray_ = 0;
  GLuint vertexBuffer_ = 0;
  GLuint indexBuffer_ = 0;
  GLuint texture_ = 0;
  GLuint blankTexture_ = 0;  // one white texel: the lantern before its atlas is printed
  GLuint framebuffer_ = 0;     // the atlas level drawn into
  GLuint mipFramebuffer_ = 0;  // the level a mip level is made from
  GLint viewProjectionLocation_ = -1, eyeLocation_ = -1, paperLocation_ = -1, litLocation_ = -1,
        flameLocation_ = -1, patternLocation_ = -1;
  int paperIndexCount_ = 0;  // the ring's triangles follow the paper's
  int indexCount_ = 0;
  int largestTexture_ = 2048;
  // A piece's rectangle on its sheet (mm), where it sits in the atlas (mm of atlas, before pixelsPerMm_),
  // and the pattern's segments and labels that fall in it (indices into the scene's).
  struct Tile {
    int sheet = 0;
    float minX = 0, minY = 0, maxX = 0, maxY = 0;
    float atlasX = 0, atlasY = 0;
    std::vector<int> segments;
    std::vector<int> labels;
  };
  std::vector<Tile> tiles_;
  int atlasWidth_ = 0, atlasHeight_ = 0;      // the corner of the storage the design's atlas takes
  int storageWidth_ = 0, storageHeight_ = 0;  // the storage that holds every atlas so far
  int allocatedWidth_ = 0, allocatedHeight_ = 0, atlasLevels_ = 0;  // the texture made (at the first slice)
  int version_ = 0;
  float pixelsPerMm_ = 1.0f;
  bool printable_ = false;  // this design has an atlas to print
  bool tiledPrint_ = false;
  bool printed_ = false;
  int tilesPrinted_ = 0;
  int mipLevel_ = 0;    // the level being made (1 …), 0 while tiles are printed
  int mipRowsDone_ = 0; // rows of that level made
  int slicesDrawn_ = 0;
  GLsync sliceFence_ = nullptr;  // the last slice's commands, until the GPU has done them
  float pace_ = 1.0f;   // the share of the slice budgets (kTilePixelsPerSlice, ...) a slice takes now
  Eigen::Vector3f flame_ = Eigen::Vector3f::Zero();
};

}  // namespace sky::app
