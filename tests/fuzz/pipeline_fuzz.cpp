// libFuzzer target for the whole pipeline on small meshes: bytes (any format readModel takes) → intake →
// prepare → cut → ring → fairing → physics → pieces → physics on the pieces → layout and pages, with the
// parameters the first byte picks (pipeline_params.h), so the fuzzer explores parameters as well as shapes.
// The output files are not written: the PDF alone takes seconds under ASan with coverage, and the exporters
// read only the pattern. Inputs over kMaximumPipelineTriangles are skipped (the reader targets cover them).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/io/read.h"
#include "core/pipeline.h"
#include "fuzz/pipeline_params.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const sky::DesignParams params = skyfuzz::pipelineParams(data[0]);
  std::vector<std::uint8_t> bytes(data + 1, data + size);
  {
    auto raw = sky::readModel("fuzz.obj", bytes);
    if (!raw || raw->mesh.triangles.size() > skyfuzz::kMaximumPipelineTriangles) return 0;
  }
  sky::Pipeline pipeline;
  pipeline.setModel("fuzz.obj", std::move(bytes));
  (void)pipeline.run(params);
  return 0;
}
