// Internal to io/: one reader per format, called by readModel once it has decided the format.
// Each takes the file's display name (for messages), its bytes, and the companion-file loader.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/io/read.h"

namespace sky::io {

// A model larger than this (after glTF instancing) is refused before it exhausts memory.
constexpr std::int64_t kMaximumTriangles = kMaximumModelTriangles;

Result<RawModel> readObj(const std::string& name, const char* begin, const char* end, const SidecarLoader& sidecars);
Result<RawModel> readStl(const std::string& name, const std::vector<std::uint8_t>& bytes);
Result<RawModel> readPly(const std::string& name, const std::vector<std::uint8_t>& bytes);
Result<RawModel> readOff(const std::string& name, const char* begin, const char* end);
Result<RawModel> readGltf(const std::string& name, const std::vector<std::uint8_t>& bytes, bool binary,
                          const SidecarLoader& sidecars);

}  // namespace sky::io
