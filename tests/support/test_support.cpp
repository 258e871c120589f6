#include "support/test_support.h"

#include <filesystem>
#include <fstream>
#include <iterator>

namespace skytest {

std::string testdataDir() {
  std::filesystem::path dir(SKY_TESTDATA_DIR);
  std::error_code error;
  if (std::filesystem::is_regular_file(dir / "MANIFEST.tsv", error)) return dir.lexically_normal().string();
  return {};
}

std::string testdataPath(const std::string& relative) {
  std::string dir = testdataDir();
  return dir.empty() ? dir : dir + "/" + relative;
}

std::optional<std::vector<std::uint8_t>> readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string sourceDir() { return SKY_SOURCE_DIR; }
std::string binaryDir() { return SKY_BINARY_DIR; }

}  // namespace skytest
