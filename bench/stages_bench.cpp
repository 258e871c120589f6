// Time of each pipeline stage on real meshes (penguin, spot, koala) through sky::Pipeline, the way the CLI
// and the browser run them; run with scripts/bench or build/native/bench/stages_bench.
// - design/MESH: one whole run per iteration from a fresh Pipeline; the manual time is the sum of the stages,
//   and every stage's own time is a counter (ms, averaged over the iterations). One run gives all stages, so
//   a koala costs a few runs, not one per stage.
// - recut/MESH: the model designed once, then each iteration moves the cut (alternating two heights), so only
//   cut, ring, fairing and the later stages run again: what a user dragging the cut slider waits for.
// - resheet/MESH, repage/MESH: the model designed once, then each iteration changes the material sheet (500 × 750
//   ↔ 600 × 800 mm) or the printer's page (A4 ↔ letter): only the pattern stages run again.
// - layout/MESH: the model designed once, then the layout stage alone (layoutSheets on the design's pieces and
//   sheet), CPU time; the counters (CPU ms, made again outside the timed part) split it into its tabs (glueTabs)
//   and the rest (layoutSheets from those tabs: packing, labels, folds, cut lines).
// Meshes come from ../shared/testdata (each benchmark is skipped with a message when it is absent).
#include <benchmark/benchmark.h>

#include <ctime>
#include <fstream>
#include <iterator>
#include <map>
#include <vector>

#include "core/cut.h"
#include "core/layout.h"
#include "core/memory.h"
#include "core/pipeline.h"

namespace {

std::vector<std::uint8_t> readTestMesh(const std::string& name) {
  std::ifstream in(std::string(SKY_TESTDATA_DIR) + "/good/odedstein-meshes/" + name, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Gives `pipeline` the test mesh `name`; false (the benchmark skipped, saying why) when ../shared/testdata is
// absent.
bool openTestMesh(benchmark::State& state, const std::string& name, sky::Pipeline& pipeline) {
  auto bytes = readTestMesh(name);
  if (bytes.empty()) {
    state.SkipWithError("../shared/testdata is absent");
    return false;
  }
  pipeline.setModel(name, bytes);
  return true;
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
  sky::Pipeline pipeline;
  if (!openTestMesh(state, mesh, pipeline)) return;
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

// The layout stage alone, on the pieces and sheet of one design (its LayoutParams rebuilt as the pipeline makes
// them from the default parameters).
void layoutBenchmark(benchmark::State& state, const std::string& mesh) {
  sky::Pipeline pipeline;
  if (!openTestMesh(state, mesh, pipeline)) return;
  sky::DesignParams params;
  auto design = pipeline.run(params);
  if (!design) {
    state.SkipWithError(design.error().message.c_str());
    return;
  }
  const sky::PieceSet& pieces = (*design)->pieces.pieces;
  const sky::Pattern& made = (*design)->pattern;
  sky::LayoutParams layoutParams;
  layoutParams.sheetWidth = made.sheetWidth;
  layoutParams.sheetHeight = made.sheetHeight;
  layoutParams.sheetMargin = made.sheetMargin;
  layoutParams.printMode = params.printMode;
  layoutParams.pageWidth = params.page.widthMm / 1000;
  layoutParams.pageHeight = params.page.heightMm / 1000;
  layoutParams.tabWidth = params.tabMm / 1000;
  layoutParams.modelName = mesh;
  double tabsMs = 0, restMs = 0;
  for (auto _ : state) {
    auto pattern = sky::layoutSheets(pieces, layoutParams);
    if (!pattern) {
      state.SkipWithError(pattern.error().message.c_str());
      return;
    }
    benchmark::DoNotOptimize(pattern->sheetCount);
    state.PauseTiming();
    // CPU time, like the benchmark's own (the machine is shared).
    const std::clock_t start = std::clock();
    auto tabs = sky::glueTabs(pieces, sky::tabParamsOf(layoutParams));
    const std::clock_t made = std::clock();
    auto again = sky::layoutSheets(pieces, *tabs, layoutParams);
    const std::clock_t end = std::clock();
    benchmark::DoNotOptimize(again->sheetCount);
    tabsMs += 1000.0 * double(made - start) / CLOCKS_PER_SEC;
    restMs += 1000.0 * double(end - made) / CLOCKS_PER_SEC;
    state.ResumeTiming();
  }
  state.counters["tabs_ms"] = tabsMs / static_cast<double>(state.iterations());
  state.counters["rest_ms"] = restMs / static_cast<double>(state.iterations());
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
    benchmark::RegisterBenchmark((std::string("layout/") + mesh).c_str(),
                                 [=](benchmark::State& state) { layoutBenchmark(state, mesh); })
        ->MeasureProcessCPUTime()
        ->Unit(benchmark::kMillisecond)
        ->Iterations(3);
  }
}

}  // namespace

int main(int argc, char** argv) {
  sky::keepFreedMemory();  // as the CLI runs the stages
  registerAll();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
