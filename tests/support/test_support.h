// Helpers shared by the tests: where the shared test meshes are, reading a file into bytes.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace skytest {

// The shared/testdata folder, or empty when it is absent (tests then GTEST_SKIP with a message).
std::string testdataDir();
// testdataDir() + "/" + relative, or empty when the folder is absent.
std::string testdataPath(const std::string& relative);
std::optional<std::vector<std::uint8_t>> readFile(const std::string& path);
std::string sourceDir();
std::string binaryDir();

}  // namespace skytest

// Skips the current test, with a message, when ../shared/testdata is not there.
#define SKY_REQUIRE_TESTDATA()                                                                   \
  do {                                                                                           \
    if (skytest::testdataDir().empty()) GTEST_SKIP() << "../shared/testdata is absent: skipped"; \
  } while (0)
