// Time of each pipeline stage on real meshes (penguin, spot, koala) through sky::Pipeline, the way the CLI
// and the browser run them; run with scripts/bench or build/native/bench/stages_bench.
// - design/MESH: one whole run per iteration from a fresh Pipeline; the manual time is the sum of the stages,
//   and every stage's own time is a counter (ms, averaged over the iterations). One run gives all stages, so
//   a koala costs a few runs, not one per stage.
// - recut/MESH: the model designed once, then each iteration moves the cut (alternating two heights), so only
//   cut, ring, fairing and the later stages run again: what a user dragging the cut slider waits for.
// - resheet/MESH, repage/MESH: the model designed once, then each iteration changes the material sheet (500 × 750
//   ↔ 600 × 800 mm) or the printer's page (A4 ↔ letter): only the pattern stages run again.
// Meshes come from ../shared/testdata (each benchmark is skipped with a message when it is absent).
#include <benchmark/benchmark.h>

#include <fstream>
#include <iterator>
#include <map>
#include <vector>

#include "core/cut.h"
#include "core/pipeline.h"

namespace {

std::vector<std::uint8_t> readTestMesh(const std::string& name) {
  std::ifstream in(std::string(SKY_TESTDATA_DIR) + "/good/odedstein-meshes/" + name, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Adds this run's stage times to the counters; returns the milliseconds of the stages that really ran.
double recordStages(const sky::Design& design, std::map<std::string, double>& sums) {
  double total = 0;
  for (const sky::StageTiming& timing : design.timings) {
    if (timing.cached) continue;
    sums[timing.stage] += timing.milliseconds;
    total += timing.milliseconds;
  }
  return total;
}

void publish(benchmark::State& state, const std::map<std::string, double>& sums) {
  const double runs = static_cast<double>(state.iterations());
  for (const auto& [stage, sum] : sums) state.counters[stage + "_ms"] = sum / runs;
}

// One timed run inside a benchmark loop: the stages that ran are added to `sums` and their time is the
// iteration's. False (the benchmark marked skipped, with the error) when the design fails.
bool timedRun(benchmark::State& state, sky::Pipeline& pipeline, const sky::DesignParams& params,
              std::map<std::string, double>& sums) {
  auto design = pipeline.run(params);
  if (!design) {
    state.SkipWithError(design.error().message.c_str());
    return false;
  }
  state.SetIterationTime(recordStages(**design, sums) / 1000.0);
  return true;
}

void designBenchmark(benchmark::State& state, const std::string& mesh) {
  auto bytes = readTestMesh(mesh);
  if (bytes.empty()) {
    state.SkipWithError("../shared/testdata is absent");
    return;
  }
  sky::DesignParams params;
  std::map<std::string, double> sums;
  for (auto _ : state) {
    sky::Pipeline pipeline;
    pipeline.setModel(mesh, bytes);
    if (!timedRun(state, pipeline, params, sums)) return;
  }
  publish(state, sums);
}

// The model designed once; then each iteration applies one of two edits, alternating, so that only the stages
// after the edited parameter run again. `edit(params, which, first)`: which = -1 before the first design (set
// up), else 0 or 1; `first` is the first design (null while setting up).
using Edit = void (*)(sky::DesignParams&, int which, const sky::Design* first);

void changeBenchmark(benchmark::State& state, const std::string& mesh, Edit edit) {
  auto bytes = readTestMesh(mesh);
  if (bytes.empty()) {
    state.SkipWithError("../shared/testdata is absent");
    return;
  }
  sky::Pipeline pipeline;
  pipeline.setModel(mesh, bytes);
  sky::DesignParams params;
  edit(params, -1, nullptr);
  auto first = pipeline.run(params);
  if (!first) {
    state.SkipWithError(first.error().message.c_str());
    return;
  }
  std::map<std::string, double> sums;
  int k = 0;
  for (auto _ : state) {
    edit(params, k++ % 2, first->get());
    if (!timedRun(state, pipeline, params, sums)) return;
  }
  publish(state, sums);
}

// The two lowest heights at least 2% above the automatic one that leave one opening (checked with the cut's own
// count: a little above the automatic cut is not always valid, e.g. penguin at 12% leaves two openings).
void editCut(sky::DesignParams& params, int which, const sky::Design* first) {
  if (which < 0) return;
  std::vector<double> valid;
  for (double f = first->cut.heightFraction + 0.02; f <= 0.9 && valid.size() < 2; f += 0.01)
    if (sky::countCut(first->prepared.mesh, f, params.cut).good()) valid.push_back(f);
  if (valid.empty()) valid.push_back(std::min(first->cut.heightFraction + 0.02, 0.9));
  params.cut.heightFraction = valid[std::min<size_t>(which, valid.size() - 1)];
}

void editSheet(sky::DesignParams& params, int which, const sky::Design*) {
  params.sheet = *sky::paperSizeFromName(which == 0 ? "600x800" : "500x750");
}

void editPage(sky::DesignParams& params, int which, const sky::Design*) {
  params.page = *sky::paperSizeFromName(which == 0 ? "letter" : "a4");
}

void registerAll() {
  for (const char* mesh : {"penguin.obj", "spot.obj", "koala.obj"}) {
    benchmark::RegisterBenchmark((std::string("design/") + mesh).c_str(),
                                 [=](benchmark::State& state) { designBenchmark(state, mesh); })
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->Iterations(2);
    benchmark::RegisterBenchmark((std::string("recut/") + mesh).c_str(),
                                 [=](benchmark::State& state) { changeBenchmark(state, mesh, editCut); })
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->Iterations(2);
    benchmark::RegisterBenchmark((std::string("resheet/") + mesh).c_str(),
                                 [=](benchmark::State& state) { changeBenchmark(state, mesh, editSheet); })
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->Iterations(4);
    benchmark::RegisterBenchmark((std::string("repage/") + mesh).c_str(),
                                 [=](benchmark::State& state) { changeBenchmark(state, mesh, editPage); })
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->Iterations(4);
  }
}

}  // namespace

int main(int argc, char** argv) {
  registerAll();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
