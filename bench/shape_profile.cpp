// Times the shape stages one by one (read, intake, prepare, cut, ring, fairing) on one model, calling each
// stage's function directly, and prints wall and CPU milliseconds per stage (the median over the runs).
// CPU time is what to compare on a shared machine: wall time there includes other people's work.
// Usage: shape_profile MODEL [--up +y] [--runs N] [--cut FRACTION] [--volume-to-area F (0: no flow)]; also the target for callgrind.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "profile_support.h"
#include "core/cut.h"
#include "core/fairing.h"
#include "core/intake.h"
#include "core/io/read.h"
#include "core/memory.h"
#include "core/prepare.h"
#include "core/ring.h"

namespace {

struct Clock {
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  std::clock_t cpu = std::clock();
  double wallMs() const { return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall).count(); }
  double cpuMs() const { return 1000.0 * static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC; }
};

using skybench::median;

}  // namespace

int main(int argc, char** argv) {
  sky::keepFreedMemory();  // as the CLI runs the stages
  if (argc < 2) {
    std::fprintf(stderr, "usage: shape_profile MODEL [--up +y] [--runs N] [--cut FRACTION] [--volume-to-area F]\n");
    return 2;
  }
  std::string path = argv[1], up = "+y";
  int runs = 3;
  sky::CutParams cutParams;
  sky::FairingParams fairingParams;
  for (int i = 2; i + 1 < argc; i += 2) {
    std::string option = argv[i];
    if (option == "--up") up = argv[i + 1];
    else if (option == "--runs") runs = std::max(1, std::atoi(argv[i + 1]));
    else if (option == "--cut") cutParams.heightFraction = std::atof(argv[i + 1]);
    else if (option == "--volume-to-area") fairingParams.volumeToArea = std::atof(argv[i + 1]);
  }
  std::ifstream in(path, std::ios::binary);
  std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (bytes.empty()) {
    std::fprintf(stderr, "error: cannot read %s\n", path.c_str());
    return 3;
  }
  const std::vector<std::string> stages{"read", "intake", "prepare", "cut", "ring", "fairing"};
  std::map<std::string, std::vector<double>> wall, cpu;
  std::string summary;
  for (int run = 0; run < runs; ++run) {
    auto timed = [&](const std::string& stage, auto&& compute) {
      Clock clock;
      auto result = compute();
      wall[stage].push_back(clock.wallMs());
      cpu[stage].push_back(clock.cpuMs());
      if (!result) {
        std::fprintf(stderr, "error: %s: %s\n", stage.c_str(), result.error().message.c_str());
        std::exit(4);
      }
      return std::move(result.value());
    };
    auto raw = timed("read", [&] { return sky::readModel(path, bytes); });
    auto intake = timed("intake", [&] { return sky::intake(raw); });
    sky::PrepareParams prepareParams;
    prepareParams.up = up;
    auto prepared = timed("prepare", [&] { return sky::prepareMesh(intake.mesh, prepareParams); });
    auto cut = timed("cut", [&] { return sky::cutOpen(prepared.mesh, cutParams); });
    auto ring = timed("ring", [&] { return sky::fitRing(cut.surface, cut.opening, sky::RingParams{}); });
    auto fairing = timed("fairing", [&] { return sky::fairSurface(cut.surface, cut.opening, ring, fairingParams); });
    char line[512];
    std::snprintf(line, sizeof line,
                  "%d -> %d triangles (%s), cut %.1f%%, opening %zu vertices, V/A %.5f -> %.5f, %d flow steps (%s)",
                  prepared.inputTriangles, prepared.workingTriangles, prepared.method.c_str(),
                  100 * cut.heightFraction, cut.opening.size(), fairing.before.volumeToArea,
                  fairing.after.volumeToArea, fairing.flowSteps, fairing.flowStop.c_str());
    summary = line;
  }
  std::printf("%s\n%s\n", path.c_str(), summary.c_str());
  std::printf("%-10s %10s %10s\n", "stage", "wall ms", "cpu ms");
  double totalWall = 0, totalCpu = 0;
  for (const std::string& stage : stages) {
    double w = median(wall[stage]), c = median(cpu[stage]);
    totalWall += w, totalCpu += c;
    std::printf("%-10s %10.1f %10.1f\n", stage.c_str(), w, c);
  }
  std::printf("%-10s %10.1f %10.1f\n", "total", totalWall, totalCpu);
  return 0;
}
