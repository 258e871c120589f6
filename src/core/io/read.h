// Reading a 3D model: bytes in, a triangle soup out (no welding, no repair: that is intake's job).
// In: a file name (for its extension and for messages), the file's bytes, and a loader for companion files.
// Out: RawModel (triangles as written, polygons triangulated, glTF node transforms applied) or an Error that
// says what is wrong and what to try. Formats: OBJ, STL (ASCII and binary), PLY (ascii and binary), OFF,
// glTF 2.0 (.gltf with embedded or external buffers, .glb via tinygltf). The readers never trust a count,
// offset or index written in a file: every loop is bounded by the real byte length.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "core/result.h"

namespace sky {

// The largest model skylantern takes. Every reader refuses more triangles before it allocates for them, and
// readModel refuses more bytes; the CLI checks the file size before reading, the page before loading.
constexpr std::int64_t kMaximumModelTriangles = 2'000'000;
constexpr std::uint64_t kMaximumModelBytes = std::uint64_t(256) << 20;

// The one message for a model over the triangle limit: its count ("at least" when the reader stopped
// counting), the limit, and what to do about it.
std::string tooManyTrianglesMessage(const std::string& name, std::int64_t triangles, bool atLeast = false);
// The same for a file over the byte limit.
std::string tooManyBytesMessage(const std::string& name, std::uint64_t bytes);

// Loads companion files a model refers to (a glTF's external .bin), by the URI written in the file.
using SidecarLoader = std::function<std::optional<std::vector<std::uint8_t>>(const std::string& uri)>;

struct RawModel {
  Mesh mesh;                          // triangle soup as in the file (polygons triangulated, transforms applied)
  std::string format;                 // "obj", "gltf", "glb", "stl", "ply", "off"
  int fileVertices = 0, filePolygons = 0;  // as written in the file
  std::vector<std::string> warnings;  // things a person should know (ignored lines, missing .mtl, ...)
};

// fileName: used for its extension (the content decides first) and in messages; bytes: the whole file;
// sidecars: companion files by URI (may be empty: then external buffers are reported as missing).
Result<RawModel> readModel(const std::string& fileName, const std::vector<std::uint8_t>& bytes,
                           const SidecarLoader& sidecars = {});

// The rule every SidecarLoader should follow ("files next to the model"): the URI as a path relative to the
// model's folder, or nothing when it would leave that folder (absolute paths, "..", "scheme://", "data:").
// Percent-escapes are decoded. The CLI joins the result with the model's directory; the browser looks the
// result up among the files the user dropped together.
std::optional<std::string> sidecarPath(const std::string& uri);

}  // namespace sky
