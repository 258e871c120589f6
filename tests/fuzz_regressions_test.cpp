// Every input the fuzzers (tests/fuzz, scripts/fuzz) found crashing, leaking or hanging, kept as a regression
// test: tests/fuzz/regressions/TARGET-WHAT.EXT, where TARGET is the fuzz target that found it (obj, stl, ply,
// off, gltf: a reader then intake; pipeline: the whole design, first byte = the parameter choice of
// tests/fuzz/pipeline_params.h). Each must now give a result or an Error with a message — the sanitizer run
// of scripts/test is what proves no memory error is left. The expected outcome of each file is listed below,
// so a change of behaviour is seen too.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "core/intake.h"
#include "core/io/read.h"
#include "core/io/readers.h"
#include "core/pipeline.h"
#include "fuzz/pipeline_params.h"
#include "support/test_support.h"

namespace fs = std::filesystem;

namespace {

fs::path regressionsDir() { return fs::path(skytest::sourceDir()) / "tests" / "fuzz" / "regressions"; }

// The same route as the fuzz target named by the file's prefix. Returns "" on success, else the error.
std::string replay(const fs::path& file) {
  auto bytes = skytest::readFile(file.string());
  if (!bytes) return "unreadable test file";
  const std::string name = file.filename().string();
  const std::string target = name.substr(0, name.find('-'));
  const char* text = reinterpret_cast<const char*>(bytes->data());
  const char* end = text + bytes->size();
  if (target == "pipeline") {
    if (bytes->size() < 2) return "too short";
    auto design = skyfuzz::designForFuzzing((*bytes)[0], std::vector<std::uint8_t>(bytes->begin() + 1, bytes->end()));
    if (!design) return design.error().message.empty() ? "(empty message)" : design.error().message;
    return "";
  }
  sky::Result<sky::RawModel> raw = sky::invalidInput("unknown target '" + target + "'");
  if (target == "obj") raw = sky::io::readObj("fuzz.obj", text, end, {});
  else if (target == "stl") raw = sky::io::readStl("fuzz.stl", *bytes);
  else if (target == "ply") raw = sky::io::readPly("fuzz.ply", *bytes);
  else if (target == "off") raw = sky::io::readOff("fuzz.off", text, end);
  else if (target == "gltf") raw = sky::readModel("fuzz.gltf", *bytes);
  if (!raw) return raw.error().message.empty() ? "(empty message)" : raw.error().message;
  for (const auto& triangle : raw->mesh.triangles)
    for (int corner : triangle)
      if (corner < 0 || corner >= raw->mesh.vertexCount()) return "index out of range from the reader";
  auto taken = sky::intake(*raw);
  if (!taken) return taken.error().message.empty() ? "(empty message)" : taken.error().message;
  return "";
}

// What each file gives today: a piece of its error message, or "" for a finished design (pipeline) or a
// model that intake accepts (readers). A file in the folder but not here fails the test: say what it gives.
const std::map<std::string, std::string>& expectedOutcomes() {
  static const std::map<std::string, std::string> outcomes = {
      {"ply-huge-list-count-in-message.ply", "face 4 has a list of 4.66667e+61 entries that runs past the end"},
      // Timeouts of the old fuzz parameters, which designed at the optimal size: 1.6 m (56 pieces on 30
      // sheets) and 8.3 m (70 pieces on 45 sheets, 2 s natively) took over 30 s each in the fuzz build.
      {"pipeline-tetrahedron-optimal-1.6m-timeout.off", ""},
      {"pipeline-flat-octahedron-optimal-8m-timeout.obj", ""},
      // A mutated, decimated bunny whose cut keeps a 1 mm spike that the ring then spread 18 times wider
      // than tall: 120 pieces in 12 s before; now the flat shape is refused at once.
      {"pipeline-bunny-spike-spread-flat-timeout.obj", "is a flat sliver"},
  };
  return outcomes;
}

TEST(FuzzRegressions, EveryFoundInputGivesAResultOrAClearError) {
  ASSERT_TRUE(fs::is_directory(regressionsDir())) << regressionsDir();
  int replayed = 0;
  for (const auto& entry : fs::directory_iterator(regressionsDir())) {
    if (!entry.is_regular_file() || entry.path().filename().string()[0] == '.') continue;
    SCOPED_TRACE(entry.path().filename().string());
    const std::string outcome = replay(entry.path());
    EXPECT_NE(outcome, "(empty message)");
    EXPECT_NE(outcome, "index out of range from the reader");
    EXPECT_EQ(outcome.find("unknown target"), std::string::npos) << outcome;
    const auto expected = expectedOutcomes().find(entry.path().filename().string());
    if (expected == expectedOutcomes().end()) {
      ADD_FAILURE() << "no expected outcome listed for this file; it gives: " << (outcome.empty() ? "a result" : outcome);
    } else if (expected->second.empty()) {
      EXPECT_EQ(outcome, "");
    } else {
      EXPECT_NE(outcome.find(expected->second), std::string::npos) << outcome;
    }
    ++replayed;
  }
  EXPECT_EQ(replayed, static_cast<int>(expectedOutcomes().size()));
}

}  // namespace
