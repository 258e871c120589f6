// libFuzzer target for one model reader (SKY_FUZZ_FORMAT: obj, stl, ply, off, gltf) followed by intake,
// since a reader's output is only as safe as what the next stage does with it. Companion files (a glTF's
// external .bin) are answered with a small fixed buffer so the external-buffer paths run too.
// What it checks: no crash, leak, hang or undefined behaviour on any bytes; and that a reader which says
// yes gives triangles whose indices point at vertices (the contract intake relies on).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "core/intake.h"
#include "core/io/read.h"
#include "core/io/readers.h"

#ifndef SKY_FUZZ_FORMAT
#error "define SKY_FUZZ_FORMAT to obj, stl, ply, off or gltf"
#endif

namespace {

sky::Result<sky::RawModel> readAs(const std::string& format, const std::vector<std::uint8_t>& bytes) {
  const char* text = reinterpret_cast<const char*>(bytes.data());
  if (format == "obj") return sky::io::readObj("fuzz.obj", text, text + bytes.size(), {});
  if (format == "stl") return sky::io::readStl("fuzz.stl", bytes);
  if (format == "ply") return sky::io::readPly("fuzz.ply", bytes);
  if (format == "off") return sky::io::readOff("fuzz.off", text, text + bytes.size());
  // glTF and GLB through readModel: the content (magic or '{') picks the reader, as for a dropped file.
  sky::SidecarLoader sidecars = [](const std::string& uri) -> std::optional<std::vector<std::uint8_t>> {
    if (uri.empty() || uri[0] == 'm') return std::nullopt;  // some sidecars are missing, as in real life
    std::vector<std::uint8_t> buffer(96);
    for (std::size_t i = 0; i < buffer.size(); ++i) buffer[i] = static_cast<std::uint8_t>(i * 7);
    return buffer;
  };
  return sky::readModel("fuzz.gltf", bytes, sidecars);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::uint8_t> bytes(data, data + size);
  auto raw = readAs(SKY_FUZZ_FORMAT, bytes);
  if (!raw) return 0;
  const sky::Mesh& mesh = raw->mesh;
  const int vertices = static_cast<int>(mesh.positions.size());
  for (const auto& triangle : mesh.triangles)
    for (int corner : triangle)
      if (corner < 0 || corner >= vertices) std::abort();  // a reader handed intake an index out of range
  auto taken = sky::intake(*raw);
  if (taken) (void)sky::checkDesignable(taken->report);
  return 0;
}
