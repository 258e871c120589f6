// Time of each pipeline stage on real meshes (penguin, spot, koala), and of a whole design; run with
// scripts/bench or build/native/bench/stages_bench. Meshes come from ../shared/testdata (skipped if absent).
#include <benchmark/benchmark.h>

#include <fstream>
#include <iterator>

#include "core/pipeline.h"

namespace {

std::vector<std::uint8_t> readTestMesh(const std::string& name) {
  std::ifstream in(std::string(SKY_TESTDATA_DIR) + "/good/odedstein-meshes/" + name, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Runs the whole pipeline once to warm every stage, then times `stage` after invalidating from it on.
void runStage(benchmark::State& state, const std::string& mesh, const std::string& stage) {
  auto bytes = readTestMesh(mesh);
  if (bytes.empty()) {
    state.SkipWithError("../shared/testdata is absent");
    return;
  }
  sky::DesignParams params;
  for (auto _ : state) {
    sky::Pipeline pipeline;
    pipeline.setModel(mesh, bytes);
    auto design = pipeline.run(params);
    if (!design) {
      state.SkipWithError(design.error().message.c_str());
      return;
    }
    double ms = 0;
    for (const auto& timing : (*design)->timings)
      if (stage == "all" || timing.stage == stage) ms += timing.milliseconds;
    state.SetIterationTime(ms / 1000.0);
  }
}

void registerAll() {
  for (const char* mesh : {"penguin.obj", "spot.obj", "koala.obj"})
    for (const char* stage : {"read", "intake", "prepare", "cut", "ring", "fairing", "physics", "all"})
      benchmark::RegisterBenchmark((std::string(stage) + "/" + mesh).c_str(),
                                   [=](benchmark::State& state) { runStage(state, mesh, stage); })
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond)
          ->Iterations(3);
}

}  // namespace

int main(int argc, char** argv) {
  registerAll();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
