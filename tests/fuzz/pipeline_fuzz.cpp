// libFuzzer target for the whole pipeline on small meshes: bytes (any format readModel takes) → intake →
// prepare → cut → ring → fairing → physics → pieces → physics on the pieces → layout and pages, with the
// parameters the first byte picks, sometimes twice (pipeline_params.h), so the fuzzer explores parameters
// and the pipeline's cache as well as shapes.
// Of the output files only the cheap ones are made (report.json, the OBJs, the DXF): the PDF alone takes
// seconds under ASan with coverage. Inputs over kMaximumPipelineTriangles are skipped (the reader targets cover them).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/io/read.h"
#include "fuzz/pipeline_params.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  std::vector<std::uint8_t> model(data + 1, data + size);
  {
    auto raw = sky::readModel("fuzz.obj", model);
    if (!raw || raw->mesh.triangles.size() > skyfuzz::kMaximumPipelineTriangles) return 0;
  }
  (void)skyfuzz::designForFuzzing(data[0], std::move(model));
  return 0;
}
