// Times the pieces stage (developablePieces) on its own and by phase, on one model at the default settings:
// the model is designed once through sky::Pipeline, then the stage runs again N times on the same optimized
// surface, at the same size and with the same parameters the pipeline gave it. Prints the median CPU and wall
// milliseconds of the whole stage and the median wall milliseconds of each phase (StripsResult::phasesMs).
// CPU time is what to compare on a shared machine with one thread; with more, the wall time (the stage lofts
// and measures on every hardware thread by default). Usage: pieces_profile MODEL [--runs N] [--threads N];
// also the target for callgrind (`valgrind --tool=callgrind bench/pieces_profile MODEL --runs 1 --threads 1`).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "profile_support.h"
#include "core/layout.h"
#include "core/memory.h"
#include "core/pipeline.h"
#include "core/strips.h"

using skybench::median;

int main(int argc, char** argv) {
  sky::keepFreedMemory();  // as the CLI runs the stages
  if (argc < 2) {
    std::fprintf(stderr, "usage: pieces_profile MODEL [--runs N] [--threads N]\n");
    return 2;
  }
  const std::string path = argv[1];
  int runs = 3, threads = 0;
  for (int i = 2; i + 1 < argc; i += 2) {
    if (std::string(argv[i]) == "--runs") runs = std::max(1, std::atoi(argv[i + 1]));
    if (std::string(argv[i]) == "--threads") threads = std::max(0, std::atoi(argv[i + 1]));
  }
  std::ifstream in(path, std::ios::binary);
  std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (bytes.empty()) {
    std::fprintf(stderr, "error: cannot read %s\n", path.c_str());
    return 3;
  }
  sky::Pipeline pipeline;
  pipeline.setModel(path, bytes);
  sky::DesignParams params;
  auto design = pipeline.run(params);
  if (!design.ok()) {
    std::fprintf(stderr, "error: design failed: %s\n", design.error().message.c_str());
    return 4;
  }
  const sky::Design& d = **design;
  // The stage's inputs as the pipeline sets them (src/core/pipeline.cpp): pieces sized to the room the
  // layout keeps for each on the default sheet, the optimized surface at the final size.
  sky::LayoutParams layout;
  layout.sheetWidth = params.materials.sheetWidthMm / 1000;
  layout.sheetHeight = params.materials.sheetHeightMm / 1000;
  layout.sheetMargin = params.materials.sheetMarginMm / 1000;
  layout.printMode = params.printMode;
  layout.pageWidth = params.page.widthMm / 1000;
  layout.pageHeight = params.page.heightMm / 1000;
  layout.tabWidth = params.tabMm / 1000;
  auto room = sky::pieceRoomOnSheet(layout);
  if (!room.ok()) {
    std::fprintf(stderr, "error: %s\n", room.error().message.c_str());
    return 4;
  }
  sky::StripParams strips;
  strips.tolerance = params.toleranceMm / 1000;
  strips.pieceBudget = params.pieces;
  strips.sheetWidth = room->x();
  strips.sheetHeight = room->y();
  strips.sheetMargin = 0;
  strips.tabWidth = 0;
  strips.featureAngle = params.fairing.featureAngle;
  strips.threads = threads;
  sky::Mesh surface = d.fairing.surface;
  for (auto& p : surface.positions) p *= d.flight.scale;
  std::vector<double> wall, cpu, setup, refinement, check, build, assembly;
  sky::StripsResult last;
  for (int run = 0; run < runs; ++run) {
    const auto wallStart = std::chrono::steady_clock::now();
    const std::clock_t cpuStart = std::clock();
    auto result = sky::developablePieces(surface, d.fairing.opening, d.fairing.featureEdge, strips);
    cpu.push_back(1000.0 * static_cast<double>(std::clock() - cpuStart) / CLOCKS_PER_SEC);
    wall.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wallStart).count());
    if (!result.ok()) {
      std::fprintf(stderr, "error: pieces: %s\n", result.error().message.c_str());
      return 4;
    }
    const auto& phases = result->phasesMs;
    setup.push_back(phases.setup);
    refinement.push_back(phases.refinement);
    check.push_back(phases.check);
    build.push_back(phases.build);
    assembly.push_back(phases.assembly);
    last = std::move(*result);
  }
  std::printf("%s\n", path.c_str());
  std::printf("%zu surface triangles at %.2f m tall: %d pieces (the pipeline's: %d), %d strips, %d levels, "
              "Hausdorff %.3f mm\n",
              surface.triangles.size(), d.flight.scale, last.pieceCount, d.pieces.pieceCount, last.stripCount,
              last.levels, last.hausdorff * 1000);
  std::printf("median of %d runs on %s: %.1f ms cpu, %.1f ms wall\n", runs,
              threads == 0 ? "every hardware thread" : (std::to_string(threads) + " thread(s)").c_str(), median(cpu),
              median(wall));
  std::printf("%-12s %8s\n", "phase", "wall ms");
  std::printf("%-12s %8.1f  subdivision, segmentation, fields, search tree\n", "setup", median(setup));
  std::printf("%-12s %8.1f  levels split band by band until within the tolerance\n", "refinement", median(refinement));
  std::printf("%-12s %8.1f  the parts above it found part by part; a result within it measured exactly\n", "check", median(check));
  std::printf("%-12s %8.1f  the final strips (windows of lofts that missed)\n", "build", median(build));
  std::printf("%-12s %8.1f  unfolded, split to fit the sheet, merged into pieces; the final measure beside\n", "assembly", median(assembly));
  return 0;
}
