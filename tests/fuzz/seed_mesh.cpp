// Makes a small seed for the pipeline fuzz target from a real model: `fuzz_seed_mesh IN OUT TRIANGLES`
// reads IN (any format readModel takes, companion files from IN's folder), welds and checks it (intake),
// decimates it to about TRIANGLES (the quadric collapses of core/decimate.h, the same the pipeline's prepare
// uses) and writes it as OBJ in the model's own axes and units. scripts/fuzz runs it on ../shared/testdata,
// so the fuzzer starts from a cow, a penguin or a koala of a few hundred triangles, which it can afford to
// design tens of times a second, instead of from the full meshes, which take seconds each under ASan.
// Exit 0: written; 1: the model is not designable (nothing written: such inputs are seeded as they are).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/decimate.h"
#include "core/export/obj.h"
#include "core/intake.h"
#include "core/io/read.h"

namespace {

std::optional<std::vector<std::uint8_t>> readBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: fuzz_seed_mesh IN OUT TRIANGLES\n");
    return 2;
  }
  const std::filesystem::path input = argv[1];
  const int triangles = std::atoi(argv[3]);
  auto bytes = readBytes(input);
  if (!bytes || triangles < 4) {
    std::fprintf(stderr, "fuzz_seed_mesh: cannot read %s\n", argv[1]);
    return 2;
  }
  const std::filesystem::path folder = input.parent_path();
  sky::SidecarLoader sidecars = [&](const std::string& uri) -> std::optional<std::vector<std::uint8_t>> {
    auto relative = sky::sidecarPath(uri);
    if (!relative) return std::nullopt;
    return readBytes(folder / *relative);
  };
  auto raw = sky::readModel(input.filename().string(), *bytes, sidecars);
  if (!raw) return 1;
  auto taken = sky::intake(*raw);
  if (!taken || sky::checkDesignable(taken->report)) return 1;
  sky::Mesh mesh = taken->mesh;
  if (mesh.triangleCount() > triangles) {
    sky::DecimateParams params;
    params.targetTriangles = triangles;
    auto decimated = sky::decimateMesh(mesh, params);
    if (!decimated) return 1;
    mesh = decimated->mesh;
  }
  std::ofstream out(argv[2], std::ios::binary);
  out << "# " << input.filename().string() << " decimated to " << mesh.triangleCount()
      << " triangles for the pipeline fuzz target\n"
      << sky::writeObj(mesh, input.stem().string());
  return out ? 0 : 2;
}
