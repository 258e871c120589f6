// libFuzzer target for the whole pipeline on small meshes: bytes (any format readModel takes) → intake →
// cut → ring → fairing → physics → pieces → layout (the output files are not written: the PDF alone takes
// seconds under ASan with coverage, and the exporters read only the pattern). The work is capped: inputs over
// kMaximumInputTriangles are skipped, the working resolution is small and the tolerance coarse. Even so one
// input takes seconds in this build (coverage tracing of every comparison slows Eigen code ~10x). The first byte picks a cut height and an up axis, so the
// fuzzer also explores parameters, not only shapes.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/io/read.h"
#include "core/pipeline.h"

namespace {

constexpr std::size_t kMaximumInputTriangles = 3000;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const std::uint8_t choice = data[0];
  std::vector<std::uint8_t> bytes(data + 1, data + size);
  {
    auto raw = sky::readModel("fuzz.obj", bytes);
    if (!raw || raw->mesh.triangles.size() > kMaximumInputTriangles) return 0;
  }
  sky::DesignParams params;
  params.prepare.targetTriangles = 300;
  static const char* axes[] = {"auto", "+z", "+y", "-x"};
  params.prepare.up = axes[choice & 3];
  const int cut = (choice >> 2) & 7;  // 0: auto, else 5%, 10%, ... 35%
  if (cut) params.cut.heightFraction = 0.05 * cut;
  params.toleranceMm = (choice & 0x20) ? 20 : 8;
  params.pieces = 0;
  sky::Pipeline pipeline;
  pipeline.setModel("fuzz.obj", std::move(bytes));
  (void)pipeline.run(params);
  return 0;
}
