// glTF 2.0 (.gltf and .glb) through tinygltf, which parses the JSON and decodes the buffers; its file access
// is routed to the SidecarLoader (no real file is opened) and images are not decoded. tinygltf is lenient, so
// everything this reader uses is validated here before it is read: buffer/bufferView/accessor ranges,
// component types, indices, the node hierarchy (cycles, depth). Then the triangle primitives of the default
// scene (or scene 0) are collected with their node transforms (matrix or TRS) applied.
#define TINYGLTF_IMPLEMENTATION
#include "tiny_gltf.h"

#include <algorithm>
#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <map>
#include <set>

#include "core/io/readers.h"

namespace sky::io {
namespace {

constexpr int kMaximumNodeDepth = 64;

// ---- companion files through the SidecarLoader ----

struct Sidecars {
  const SidecarLoader* loader = nullptr;
  std::map<std::string, std::optional<std::vector<std::uint8_t>>> files;
  std::vector<std::string> missing;

  const std::optional<std::vector<std::uint8_t>>& get(const std::string& path) {
    std::string uri = path.rfind("./", 0) == 0 ? path.substr(2) : path;  // tinygltf also tries "./uri"
    auto found = files.find(uri);
    if (found != files.end()) return found->second;
    std::optional<std::vector<std::uint8_t>> content;
    if (loader && *loader) content = (*loader)(uri);
    if (!content && std::find(missing.begin(), missing.end(), uri) == missing.end()) missing.push_back(uri);
    return files.emplace(uri, std::move(content)).first->second;
  }
};

bool sidecarExists(const std::string& path, void* user) { return static_cast<Sidecars*>(user)->get(path).has_value(); }
std::string sidecarExpand(const std::string& path, void*) { return path; }
bool sidecarRead(std::vector<unsigned char>* out, std::string* error, const std::string& path, void* user) {
  const auto& content = static_cast<Sidecars*>(user)->get(path);
  if (!content) {
    if (error) *error = "not found";
    return false;
  }
  out->assign(content->begin(), content->end());
  return true;
}
bool sidecarWrite(std::string* error, const std::string&, const std::vector<unsigned char>&, void*) {
  if (error) *error = "writing is not allowed";
  return false;
}
// Images are not needed for a paper model: accept them undecoded.
bool skipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

std::uint32_t littleEndianUint32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}

// The GLB container (header and chunk table), checked before tinygltf sees it, so that its errors can say
// exactly what is wrong.
std::optional<Error> checkGlbContainer(const std::string& name, const std::vector<std::uint8_t>& bytes,
                                       std::size_t& binaryChunkLength) {
  const std::string reexport = "; the file is truncated or corrupt — re-export it";
  binaryChunkLength = 0;
  if (bytes.size() < 12 || std::memcmp(bytes.data(), "glTF", 4) != 0)
    return invalidInput(name + " is not a binary glTF: it does not start with the 'glTF' magic bytes" +
                        (bytes.size() < 12 ? " (it has only " + std::to_string(bytes.size()) + " bytes)" : "") +
                        "; export the model again as .glb or .gltf");
  const std::uint32_t version = littleEndianUint32(bytes.data() + 4);
  if (version != 2)
    return invalidInput(name + " is a GLB container of version " + std::to_string(version) +
                        "; only glTF 2.0 is supported — convert it to glTF 2.0 (for example in Blender)");
  const std::uint32_t length = littleEndianUint32(bytes.data() + 8);
  if (length != bytes.size())
    return invalidInput(name + ": the GLB header says the file has " + std::to_string(length) + " bytes but it has " +
                        std::to_string(bytes.size()) + reexport);
  if (bytes.size() < 20)
    return invalidInput(name + ": the GLB file has no JSON chunk" + reexport);
  const std::uint64_t jsonLength = littleEndianUint32(bytes.data() + 12);
  if (littleEndianUint32(bytes.data() + 16) != 0x4E4F534Au)
    return invalidInput(name + ": the first GLB chunk is not the JSON chunk" + reexport);
  if (20 + jsonLength > bytes.size())
    return invalidInput(name + ": the GLB JSON chunk declares " + std::to_string(jsonLength) +
                        " bytes but only " + std::to_string(bytes.size() - 20) + " follow" + reexport);
  std::uint64_t offset = 20 + jsonLength;
  if (offset + 8 <= bytes.size()) {
    const std::uint64_t chunkLength = littleEndianUint32(bytes.data() + offset);
    const std::uint32_t chunkType = littleEndianUint32(bytes.data() + offset + 4);
    if (offset + 8 + chunkLength > bytes.size())
      return invalidInput(name + ": the GLB binary chunk declares " + std::to_string(chunkLength) +
                          " bytes but only " + std::to_string(bytes.size() - offset - 8) + " follow" + reexport);
    if (chunkType == 0x004E4942u) binaryChunkLength = static_cast<std::size_t>(chunkLength);
  }
  return std::nullopt;
}

// ---- accessors ----

int componentSize(int componentType) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT: case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_INT: case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    case TINYGLTF_COMPONENT_TYPE_DOUBLE: return 8;  // not in glTF 2.0, but tinygltf knows it
    default: return 0;
  }
}

int componentsOf(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}

// One component at p, as stored (normalized integers mapped to [-1, 1] or [0, 1] as the spec says).
double readComponent(const std::uint8_t* p, int componentType, bool normalized) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: { std::int8_t v; std::memcpy(&v, p, 1); return normalized ? std::max(v / 127.0, -1.0) : v; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[0] / 255.0 : p[0];
    case TINYGLTF_COMPONENT_TYPE_SHORT: { std::int16_t v; std::memcpy(&v, p, 2); return normalized ? std::max(v / 32767.0, -1.0) : v; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { std::uint16_t v; std::memcpy(&v, p, 2); return normalized ? v / 65535.0 : v; }
    case TINYGLTF_COMPONENT_TYPE_INT: { std::int32_t v; std::memcpy(&v, p, 4); return v; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
    case TINYGLTF_COMPONENT_TYPE_FLOAT: { float v; std::memcpy(&v, p, 4); return v; }
    case TINYGLTF_COMPONENT_TYPE_DOUBLE: { double v; std::memcpy(&v, p, 8); return v; }
    default: return 0;
  }
}

class GltfReader {
 public:
  GltfReader(const std::string& name, const tinygltf::Model& gltf) : name_(name), gltf_(gltf) {}

  // Every buffer view and accessor lies inside the data it refers to.
  std::optional<Error> validate() const {
    const std::string corrupt = "; the file is corrupt — re-export it";
    for (std::size_t v = 0; v < gltf_.bufferViews.size(); ++v) {
      const tinygltf::BufferView& view = gltf_.bufferViews[v];
      const std::string what = name_ + ": glTF bufferView " + std::to_string(v);
      if (view.buffer < 0 || view.buffer >= static_cast<int>(gltf_.buffers.size()))
        return invalidInput(what + " refers to buffer " + std::to_string(view.buffer) + " but the file has " +
                            std::to_string(gltf_.buffers.size()) + corrupt);
      const std::uint64_t size = gltf_.buffers[view.buffer].data.size();
      if (view.byteOffset > size || view.byteLength > size - view.byteOffset)
        return invalidInput(what + " (bytes " + std::to_string(view.byteOffset) + " to " +
                            std::to_string(static_cast<double>(view.byteOffset) + static_cast<double>(view.byteLength)) +
                            ") runs past the end of buffer " + std::to_string(view.buffer) + " (" +
                            std::to_string(size) + " bytes)" + corrupt);
      if (view.byteStride != 0 && (view.byteStride < 4 || view.byteStride > 252))
        return invalidInput(what + " has a byteStride of " + std::to_string(view.byteStride) +
                            " (glTF allows 4 to 252)" + corrupt);
    }
    for (std::size_t a = 0; a < gltf_.accessors.size(); ++a)
      if (auto error = validateAccessor(static_cast<int>(a))) return error;
    return std::nullopt;
  }

  // Reads accessor `index` as `components`-vectors of doubles, with sparse substitution.
  std::vector<double> read(int index) const {
    const tinygltf::Accessor& accessor = gltf_.accessors[index];
    const int components = componentsOf(accessor.type);
    const int size = componentSize(accessor.componentType);
    std::vector<double> values(accessor.count * components, 0.0);
    if (accessor.bufferView >= 0) {
      const tinygltf::BufferView& view = gltf_.bufferViews[accessor.bufferView];
      const std::size_t stride = view.byteStride ? view.byteStride : static_cast<std::size_t>(size * components);
      const std::uint8_t* base = gltf_.buffers[view.buffer].data.data() + view.byteOffset + accessor.byteOffset;
      for (std::size_t i = 0; i < accessor.count; ++i)
        for (int c = 0; c < components; ++c)
          values[i * components + c] = readComponent(base + i * stride + c * size, accessor.componentType, accessor.normalized);
    }
    if (accessor.sparse.isSparse) {
      const auto& sparse = accessor.sparse;
      const tinygltf::BufferView& indexView = gltf_.bufferViews[sparse.indices.bufferView];
      const tinygltf::BufferView& valueView = gltf_.bufferViews[sparse.values.bufferView];
      const std::uint8_t* indexBase = gltf_.buffers[indexView.buffer].data.data() + indexView.byteOffset + sparse.indices.byteOffset;
      const std::uint8_t* valueBase = gltf_.buffers[valueView.buffer].data.data() + valueView.byteOffset + sparse.values.byteOffset;
      const int indexSize = componentSize(sparse.indices.componentType);
      for (int i = 0; i < sparse.count; ++i) {
        const std::size_t target = static_cast<std::size_t>(readComponent(indexBase + i * indexSize, sparse.indices.componentType, false));
        for (int c = 0; c < components; ++c)
          values[target * components + c] =
              readComponent(valueBase + (static_cast<std::size_t>(i) * components + c) * size, accessor.componentType, accessor.normalized);
      }
    }
    return values;
  }

 private:
  std::optional<Error> validateAccessor(int index) const {
    const tinygltf::Accessor& accessor = gltf_.accessors[index];
    const std::string what = name_ + ": glTF accessor " + std::to_string(index);
    const std::string corrupt = "; the file is corrupt — re-export it";
    const int size = componentSize(accessor.componentType), components = componentsOf(accessor.type);
    if (size == 0 || components == 0)
      return invalidInput(what + " has an unknown component type or element type" + corrupt);
    const std::uint64_t elementSize = static_cast<std::uint64_t>(size) * components;
    auto checkRange = [&](int viewIndex, std::uint64_t offset, std::uint64_t count, std::uint64_t element,
                          const std::string& part) -> std::optional<Error> {
      if (viewIndex < 0 || viewIndex >= static_cast<int>(gltf_.bufferViews.size()))
        return invalidInput(what + part + " refers to bufferView " + std::to_string(viewIndex) + " but the file has " +
                            std::to_string(gltf_.bufferViews.size()) + corrupt);
      const tinygltf::BufferView& view = gltf_.bufferViews[viewIndex];
      const std::uint64_t stride = view.byteStride ? view.byteStride : element;
      if (count == 0) return std::nullopt;
      if (count > view.byteLength || offset > view.byteLength ||
          (count - 1) * stride + element > view.byteLength - offset)
        return invalidInput(what + part + " needs " + std::to_string(count) + " elements of " + std::to_string(element) +
                            " bytes from byte " + std::to_string(offset) + " of bufferView " + std::to_string(viewIndex) +
                            ", which has only " + std::to_string(view.byteLength) + " bytes" + corrupt);
      return std::nullopt;
    };
    if (accessor.count > static_cast<std::size_t>(3 * kMaximumTriangles))
      return invalidInput(what + " has " + std::to_string(accessor.count) + " elements, more than a model within "
                          "skylantern's limit of " + std::to_string(kMaximumTriangles) + " triangles uses; simplify "
                          "the model first (Blender: Decimate modifier)");
    if (accessor.bufferView >= 0) {
      if (auto error = checkRange(accessor.bufferView, accessor.byteOffset, accessor.count, elementSize, "")) return error;
    } else {
      // No data behind it (zeros, or sparse values on zeros): more elements than the file has bytes is absurd.
      std::uint64_t bytes = 0;
      for (const tinygltf::Buffer& buffer : gltf_.buffers) bytes += buffer.data.size();
      if (accessor.count > bytes + 16)
        return invalidInput(what + " declares " + std::to_string(accessor.count) + " elements with no data behind them" +
                            corrupt);
    }
    if (accessor.sparse.isSparse) {
      const auto& sparse = accessor.sparse;
      if (sparse.count < 0 || static_cast<std::size_t>(sparse.count) > accessor.count)
        return invalidInput(what + " has " + std::to_string(sparse.count) + " sparse values for " +
                            std::to_string(accessor.count) + " elements" + corrupt);
      const int indexSize = componentSize(sparse.indices.componentType);
      if (indexSize == 0 || sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT ||
          sparse.indices.byteOffset < 0 || sparse.values.byteOffset < 0)
        return invalidInput(what + " has malformed sparse indices" + corrupt);
      if (auto error = checkRange(sparse.indices.bufferView, sparse.indices.byteOffset, sparse.count, indexSize, " (sparse indices)"))
        return error;
      if (auto error = checkRange(sparse.values.bufferView, sparse.values.byteOffset, sparse.count, elementSize, " (sparse values)"))
        return error;
      // Sparse views are tightly packed by the spec; a stride there would break the reads below.
      if (gltf_.bufferViews[sparse.indices.bufferView].byteStride != 0 || gltf_.bufferViews[sparse.values.bufferView].byteStride != 0)
        return invalidInput(what + " has sparse data in a strided bufferView" + corrupt);
      const tinygltf::BufferView& indexView = gltf_.bufferViews[sparse.indices.bufferView];
      const std::uint8_t* base = gltf_.buffers[indexView.buffer].data.data() + indexView.byteOffset + sparse.indices.byteOffset;
      for (int i = 0; i < sparse.count; ++i) {
        const double target = readComponent(base + i * indexSize, sparse.indices.componentType, false);
        if (target < 0 || target >= static_cast<double>(accessor.count))
          return invalidInput(what + " has sparse index " + std::to_string(static_cast<long long>(target)) +
                              " outside its " + std::to_string(accessor.count) + " elements" + corrupt);
      }
    }
    return std::nullopt;
  }

  const std::string& name_;
  const tinygltf::Model& gltf_;
};

bool isFinite(const std::vector<double>& values) {
  for (double v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

// The node's local transform: its matrix, or translation × rotation × scale.
Eigen::Matrix4d localTransform(const tinygltf::Node& node) {
  Eigen::Matrix4d transform = Eigen::Matrix4d::Identity();
  if (node.matrix.size() == 16) {
    for (int column = 0; column < 4; ++column)
      for (int row = 0; row < 4; ++row) transform(row, column) = node.matrix[column * 4 + row];
    return transform;
  }
  Eigen::Affine3d affine = Eigen::Affine3d::Identity();
  if (node.translation.size() == 3) affine.translate(Vec3(node.translation[0], node.translation[1], node.translation[2]));
  if (node.rotation.size() == 4) {
    Eigen::Quaterniond rotation(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
    if (rotation.norm() > 0) affine.rotate(rotation.normalized());
  }
  if (node.scale.size() == 3) affine.scale(Vec3(node.scale[0], node.scale[1], node.scale[2]));
  return affine.matrix();
}

// The first line of tinygltf's message, for the rare failures not diagnosed more precisely.
std::string firstLine(const std::string& text) {
  std::string line = text.substr(0, text.find('\n'));
  return line.size() > 200 ? line.substr(0, 200) + "..." : line;
}

}  // namespace

Result<RawModel> readGltf(const std::string& name, const std::vector<std::uint8_t>& bytes, bool binary,
                          const SidecarLoader& loader) {
  RawModel model;
  model.format = binary ? "glb" : "gltf";
  const std::string reexport = "; the file is corrupt — re-export it";
  std::size_t binaryChunkLength = 0;
  if (binary)
    if (auto error = checkGlbContainer(name, bytes, binaryChunkLength)) return *error;

  Sidecars sidecars;
  sidecars.loader = &loader;
  tinygltf::TinyGLTF parser;
  parser.SetFsCallbacks({&sidecarExists, &sidecarExpand, &sidecarRead, &sidecarWrite, &sidecars});
  parser.SetImageLoader(&skipImage, nullptr);
  tinygltf::Model gltf;
  std::string error, warning;
  bool loaded = false;
  if (bytes.empty()) return invalidInput(name + " is empty (0 bytes); export the model again");
  if (binary)
    loaded = parser.LoadBinaryFromMemory(&gltf, &error, &warning, bytes.data(), static_cast<unsigned>(bytes.size()), "");
  else
    loaded = parser.LoadASCIIFromString(&gltf, &error, &warning, reinterpret_cast<const char*>(bytes.data()),
                                        static_cast<unsigned>(bytes.size()), "");
  if (!loaded) {
    // Say precisely what failed where we can tell.
    if (!sidecars.missing.empty() && sidecars.missing.front().rfind("data:", 0) == 0)
      return invalidInput(name + ": a glTF buffer has a malformed data: URI ('" + sidecars.missing.front().substr(0, 40) +
                          "...'; it should read 'data:application/octet-stream;base64,...')" + reexport);
    if (!sidecars.missing.empty())
      return invalidInput(name + " refers to '" + sidecars.missing.front() +
                          "', which was not found next to it; put that file beside the model (or use a .glb, "
                          "which carries its data inside)");
    if (error.find("Failed to decode 'uri'") != std::string::npos)
      return invalidInput(name + ": a glTF buffer has a malformed data: URI (it should read "
                          "'data:application/octet-stream;base64,...' with the declared byteLength)" + reexport);
    std::size_t mismatch = error.find("File size mismatch");
    if (mismatch != std::string::npos)
      return invalidInput(name + ": " + firstLine(error.substr(mismatch)) +
                          " — the .bin file does not belong to this .gltf or is truncated; re-export both");
    if (error.find("Invalid `byteLength'") != std::string::npos && binary) {
      // tinygltf compares the first buffer with the GLB binary chunk.
      std::size_t declaredAt = error.find("= ");
      std::string declared = declaredAt == std::string::npos ? "more" : error.substr(declaredAt + 2, error.find(',', declaredAt) - declaredAt - 2);
      return invalidInput(name + ": glTF buffer 0 declares " + declared + " bytes but the GLB binary chunk has " +
                          std::to_string(binaryChunkLength) + "; the file is truncated or corrupt — re-export it");
    }
    if (error.find("'byteLength' property is not a positive integer") != std::string::npos)
      return invalidInput(name + ": a glTF buffer or bufferView has a byteLength that is not a whole number of bytes "
                          "in range" + reexport);
    if (error.find("JSON") != std::string::npos || error.find("json") != std::string::npos)
      return invalidInput(name + " is not valid JSON (" + firstLine(error) +
                          "); the file is damaged or not a glTF — re-export it");
    return invalidInput(name + " could not be read as glTF 2.0: " + firstLine(error) +
                        "; check it with the Khronos glTF Validator or re-export it");
  }
  if (gltf.asset.version.rfind("2.", 0) != 0)
    return invalidInput(name + " is glTF version '" + gltf.asset.version +
                        "'; only glTF 2.x is supported — convert it to glTF 2.0 (for example by importing and "
                        "exporting it in Blender)");
  for (const std::string& extension : gltf.extensionsRequired) {
    if (extension == "KHR_mesh_quantization") continue;
    if (extension == "KHR_draco_mesh_compression" || extension == "EXT_meshopt_compression")
      return invalidInput(name + " requires " + extension +
                          ", a compression skylantern cannot decode; export it again without mesh compression");
    model.warnings.push_back("the glTF requires extension " + extension + ", which was ignored");
  }
  GltfReader reader(name, gltf);
  if (auto problem = reader.validate()) return *problem;

  // Which nodes to draw, with their world transforms: a guarded walk of the scene's hierarchy.
  struct Instance {
    int mesh;
    Eigen::Matrix4d transform;
  };
  std::vector<Instance> instances;
  const int nodeCount = static_cast<int>(gltf.nodes.size());
  int sceneIndex = gltf.defaultScene;
  if (sceneIndex >= static_cast<int>(gltf.scenes.size()))
    return invalidInput(name + ": the default scene " + std::to_string(sceneIndex) + " does not exist" + reexport);
  if (sceneIndex < 0 && !gltf.scenes.empty()) sceneIndex = 0;
  if (sceneIndex < 0) {
    if (!gltf.meshes.empty())
      model.warnings.push_back("the glTF has no scene: all its meshes were taken untransformed");
    for (int m = 0; m < static_cast<int>(gltf.meshes.size()); ++m) instances.push_back({m, Eigen::Matrix4d::Identity()});
  } else {
    std::vector<char> visited(nodeCount, 0);
    struct Visit {
      int node, depth;
      Eigen::Matrix4d parent;
      std::vector<int> path;
    };
    std::vector<Visit> stack;
    for (int root : gltf.scenes[sceneIndex].nodes) stack.push_back({root, 1, Eigen::Matrix4d::Identity(), {}});
    while (!stack.empty()) {
      Visit visit = std::move(stack.back());
      stack.pop_back();
      if (visit.node < 0 || visit.node >= nodeCount)
        return invalidInput(name + ": the glTF scene refers to node " + std::to_string(visit.node) +
                            " but the file has " + std::to_string(nodeCount) + reexport);
      if (std::find(visit.path.begin(), visit.path.end(), visit.node) != visit.path.end()) {
        std::string cycle;
        for (int n : visit.path) cycle += std::to_string(n) + " → ";
        return invalidInput(name + ": the glTF node hierarchy has a cycle (" + cycle + std::to_string(visit.node) +
                            "); a node cannot be its own ancestor" + reexport);
      }
      if (visited[visit.node])
        return invalidInput(name + ": glTF node " + std::to_string(visit.node) +
                            " has more than one parent; the node hierarchy must be a tree" + reexport);
      if (visit.depth > kMaximumNodeDepth)
        return invalidInput(name + ": the glTF node hierarchy is more than " + std::to_string(kMaximumNodeDepth) +
                            " levels deep" + reexport);
      visited[visit.node] = 1;
      const tinygltf::Node& node = gltf.nodes[visit.node];
      const Eigen::Matrix4d world = visit.parent * localTransform(node);
      if (!world.allFinite())
        return invalidInput(name + ": glTF node " + std::to_string(visit.node) + " has a non-finite transform" + reexport);
      if (node.mesh >= static_cast<int>(gltf.meshes.size()))
        return invalidInput(name + ": glTF node " + std::to_string(visit.node) + " refers to mesh " +
                            std::to_string(node.mesh) + " but the file has " + std::to_string(gltf.meshes.size()) + reexport);
      if (node.mesh >= 0) instances.push_back({node.mesh, world});
      std::vector<int> path = visit.path;
      path.push_back(visit.node);
      for (int child : node.children) stack.push_back({child, visit.depth + 1, world, path});
    }
  }

  // Collect the triangle primitives.
  std::set<int> countedMeshes;
  int skippedPrimitives = 0, leftoverIndices = 0;
  std::int64_t totalTriangles = 0;
  for (const Instance& instance : instances) {
    const tinygltf::Mesh& mesh = gltf.meshes[instance.mesh];
    const bool firstUse = countedMeshes.insert(instance.mesh).second;
    const Eigen::Matrix3d linear = instance.transform.topLeftCorner<3, 3>();
    const Vec3 translation = instance.transform.topRightCorner<3, 1>();
    const bool mirrored = linear.determinant() < 0;  // a mirroring transform reverses the winding
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
      const tinygltf::Primitive& primitive = mesh.primitives[p];
      const std::string where = name + ": mesh " + std::to_string(instance.mesh) + " primitive " + std::to_string(p);
      const int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
      if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        ++skippedPrimitives;
        continue;
      }
      auto positionAttribute = primitive.attributes.find("POSITION");
      if (positionAttribute == primitive.attributes.end()) {
        ++skippedPrimitives;
        continue;
      }
      const int positionAccessor = positionAttribute->second;
      if (positionAccessor < 0 || positionAccessor >= static_cast<int>(gltf.accessors.size()))
        return invalidInput(where + " refers to POSITION accessor " + std::to_string(positionAccessor) +
                            " but the file has " + std::to_string(gltf.accessors.size()) + reexport);
      const tinygltf::Accessor& accessor = gltf.accessors[positionAccessor];
      if (accessor.type != TINYGLTF_TYPE_VEC3)
        return invalidInput(where + ": POSITION must be a VEC3 accessor" + reexport);
      const std::vector<double> coordinates = reader.read(positionAccessor);
      if (!isFinite(coordinates)) {
        std::size_t bad = 0;
        while (bad < coordinates.size() && std::isfinite(coordinates[bad])) ++bad;
        return invalidInput(where + ": vertex " + std::to_string(bad / 3) +
                            " has a non-finite coordinate (NaN or infinity); the exporter wrote invalid geometry — "
                            "repair the model and export it again");
      }
      const std::size_t vertexCount = accessor.count;
      std::vector<std::uint32_t> indices;
      if (primitive.indices >= 0) {
        if (primitive.indices >= static_cast<int>(gltf.accessors.size()))
          return invalidInput(where + " refers to index accessor " + std::to_string(primitive.indices) +
                              " but the file has " + std::to_string(gltf.accessors.size()) + reexport);
        const tinygltf::Accessor& indexAccessor = gltf.accessors[primitive.indices];
        if (indexAccessor.type != TINYGLTF_TYPE_SCALAR ||
            (indexAccessor.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
             indexAccessor.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
             indexAccessor.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
          return invalidInput(where + ": indices must be unsigned byte, short or int scalars" + reexport);
        const std::vector<double> values = reader.read(primitive.indices);
        indices.reserve(values.size());
        for (std::size_t i = 0; i < values.size(); ++i) {
          if (values[i] >= static_cast<double>(vertexCount))
            return invalidInput(where + ": index " + std::to_string(static_cast<long long>(values[i])) +
                                " (entry " + std::to_string(i) + ") is out of range: POSITION has " +
                                std::to_string(vertexCount) + " vertices" + reexport);
          indices.push_back(static_cast<std::uint32_t>(values[i]));
        }
      } else {
        indices.resize(vertexCount);
        for (std::size_t i = 0; i < vertexCount; ++i) indices[i] = static_cast<std::uint32_t>(i);
      }
      std::vector<std::array<std::uint32_t, 3>> corners;
      if (mode == TINYGLTF_MODE_TRIANGLES) {
        for (std::size_t i = 0; i + 2 < indices.size(); i += 3) corners.push_back({indices[i], indices[i + 1], indices[i + 2]});
        leftoverIndices += static_cast<int>(indices.size() % 3);
      } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        for (std::size_t i = 0; i + 2 < indices.size(); ++i)
          corners.push_back(i % 2 == 0 ? std::array<std::uint32_t, 3>{indices[i], indices[i + 1], indices[i + 2]}
                                       : std::array<std::uint32_t, 3>{indices[i + 1], indices[i], indices[i + 2]});
      } else {
        for (std::size_t i = 1; i + 1 < indices.size(); ++i) corners.push_back({indices[0], indices[i], indices[i + 1]});
      }
      totalTriangles += static_cast<std::int64_t>(corners.size());
      if (totalTriangles > kMaximumTriangles)
        return invalidInput(tooManyTrianglesMessage(name, totalTriangles, true) +
                            " (every instance of a mesh counts)");
      if (firstUse) {
        model.fileVertices += static_cast<int>(vertexCount);
        model.filePolygons += static_cast<int>(corners.size());
      }
      const int first = model.mesh.vertexCount();
      for (std::size_t v = 0; v < vertexCount; ++v) {
        Vec3 position = linear * Vec3(coordinates[3 * v], coordinates[3 * v + 1], coordinates[3 * v + 2]) + translation;
        model.mesh.positions.push_back(position);
      }
      for (const auto& c : corners) {
        Triangle triangle{first + static_cast<int>(c[0]), first + static_cast<int>(c[1]), first + static_cast<int>(c[2])};
        if (mirrored) std::swap(triangle[1], triangle[2]);
        model.mesh.triangles.push_back(triangle);
      }
    }
  }
  if (skippedPrimitives > 0)
    model.warnings.push_back(std::to_string(skippedPrimitives) +
                             " glTF primitives that are points or lines (or have no POSITION) were skipped");
  if (leftoverIndices > 0)
    model.warnings.push_back(std::to_string(leftoverIndices) + " trailing indices that do not make a whole triangle were ignored");
  if (!warning.empty()) model.warnings.push_back("tinygltf: " + firstLine(warning));
  return model;
}

}  // namespace sky::io
