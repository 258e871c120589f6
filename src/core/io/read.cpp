// readModel: decides the format from the content first (GLB magic, JSON, the binary STL size rule, "ply",
// "OFF", ASCII STL, OBJ statements) and the file extension second, normalises text encodings (UTF-8 BOM,
// UTF-16 with a BOM is decoded), and hands the bytes to the reader for that format.
#include <algorithm>
#include <cctype>
#include <cstring>

#include "core/io/read.h"
#include "core/io/readers.h"
#include "core/io/text_scan.h"

namespace sky {
namespace {

std::string lowercase(std::string text) {
  for (char& c : text)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return text;
}

std::string extensionOf(const std::string& fileName) {
  const std::size_t slash = fileName.find_last_of("/\\");
  const std::size_t dot = fileName.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  return lowercase(fileName.substr(dot + 1));
}

std::string baseName(const std::string& fileName) {
  const std::size_t slash = fileName.find_last_of("/\\");
  std::string name = slash == std::string::npos ? fileName : fileName.substr(slash + 1);
  return name.empty() ? "the model" : name;
}

// UTF-16 (either byte order, with its BOM) to UTF-8; false when the text is not valid UTF-16.
bool decodeUtf16(const std::vector<std::uint8_t>& bytes, bool bigEndian, std::vector<std::uint8_t>& out) {
  out.clear();
  out.reserve(bytes.size() / 2);
  auto unit = [&](std::size_t i) {
    return bigEndian ? static_cast<std::uint32_t>(bytes[i] << 8 | bytes[i + 1])
                     : static_cast<std::uint32_t>(bytes[i + 1] << 8 | bytes[i]);
  };
  for (std::size_t i = 2; i + 1 < bytes.size(); i += 2) {
    std::uint32_t code = unit(i);
    if (code >= 0xD800 && code < 0xDC00) {
      if (i + 3 >= bytes.size()) return false;
      std::uint32_t low = unit(i + 2);
      if (low < 0xDC00 || low >= 0xE000) return false;
      code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00);
      i += 2;
    } else if (code >= 0xDC00 && code < 0xE000) {
      return false;
    }
    if (code < 0x80) {
      out.push_back(static_cast<std::uint8_t>(code));
    } else if (code < 0x800) {
      out.push_back(static_cast<std::uint8_t>(0xC0 | code >> 6));
      out.push_back(static_cast<std::uint8_t>(0x80 | (code & 0x3F)));
    } else if (code < 0x10000) {
      out.push_back(static_cast<std::uint8_t>(0xE0 | code >> 12));
      out.push_back(static_cast<std::uint8_t>(0x80 | ((code >> 6) & 0x3F)));
      out.push_back(static_cast<std::uint8_t>(0x80 | (code & 0x3F)));
    } else {
      out.push_back(static_cast<std::uint8_t>(0xF0 | code >> 18));
      out.push_back(static_cast<std::uint8_t>(0x80 | ((code >> 12) & 0x3F)));
      out.push_back(static_cast<std::uint8_t>(0x80 | ((code >> 6) & 0x3F)));
      out.push_back(static_cast<std::uint8_t>(0x80 | (code & 0x3F)));
    }
  }
  return bytes.size() % 2 == 0;
}

bool startsWith(const std::uint8_t* data, std::size_t size, const char* word) {
  const std::size_t length = std::strlen(word);
  return size >= length && std::memcmp(data, word, length) == 0;
}

// The first line's first word and whether it is followed by a line end (for "ply" and "OFF").
std::string firstWord(const std::uint8_t* data, std::size_t size) {
  std::size_t i = 0;
  while (i < size && (data[i] == ' ' || data[i] == '\t' || data[i] == '\r' || data[i] == '\n')) ++i;
  std::size_t start = i;
  while (i < size && i - start < 32 && data[i] > ' ') ++i;
  return std::string(reinterpret_cast<const char*>(data) + start, i - start);
}

// True when some early line starts with an OBJ statement that carries geometry.
bool looksLikeObj(const std::uint8_t* data, std::size_t size) {
  const char* text = reinterpret_cast<const char*>(data);
  io::LineScanner lines(text, text + std::min<std::size_t>(size, 64 * 1024));
  const char *b = nullptr, *e = nullptr;
  for (int count = 0; count < 2000 && lines.nextLine(); ++count) {
    if (!lines.nextToken(b, e)) continue;
    if (io::tokenIs(b, e, "v") || io::tokenIs(b, e, "f") || io::tokenIs(b, e, "vn") || io::tokenIs(b, e, "vt") ||
        io::tokenIs(b, e, "mtllib") || io::tokenIs(b, e, "usemtl") || io::tokenIs(b, e, "o") || io::tokenIs(b, e, "g"))
      return true;
    return false;  // the first statement decides
  }
  return false;
}

std::string formatFromContent(const std::uint8_t* data, std::size_t size) {
  if (startsWith(data, size, "glTF")) return "glb";
  std::size_t i = 0;
  while (i < size && (data[i] == ' ' || data[i] == '\t' || data[i] == '\r' || data[i] == '\n')) ++i;
  if (i < size && data[i] == '{') return "gltf";
  if (size >= 84) {
    std::uint32_t count = std::uint32_t(data[80]) | std::uint32_t(data[81]) << 8 | std::uint32_t(data[82]) << 16 |
                          std::uint32_t(data[83]) << 24;
    if (84 + 50 * std::uint64_t(count) == size) return "stl";
  }
  const std::string word = firstWord(data, size);
  if (word == "ply") return "ply";
  if (word.size() >= 3 && word.size() <= 8 && word.compare(word.size() - 3, 3, "OFF") == 0) return "off";
  if (word == "solid") return "stl";
  if (looksLikeObj(data, size)) return "obj";
  return "";
}

}  // namespace

Result<RawModel> readModel(const std::string& fileName, const std::vector<std::uint8_t>& bytes,
                           const SidecarLoader& sidecars) {
  const std::string name = baseName(fileName);
  const std::string extension = extensionOf(fileName);
  if (bytes.empty())
    return invalidInput(name + " is empty (0 bytes): there is nothing to read; check that the file was saved "
                        "or downloaded completely");
  if (bytes.size() > kMaximumModelBytes) return invalidInput(tooManyBytesMessage(name, bytes.size()));
  std::vector<std::string> warnings;
  // Text encodings: UTF-16 is decoded (its geometry is plain ASCII), a UTF-8 BOM is skipped.
  const std::vector<std::uint8_t>* content = &bytes;
  std::vector<std::uint8_t> decoded;
  if (bytes.size() >= 2 && ((bytes[0] == 0xFE && bytes[1] == 0xFF) || (bytes[0] == 0xFF && bytes[1] == 0xFE))) {
    if (!decodeUtf16(bytes, bytes[0] == 0xFE, decoded))
      return invalidInput(name + " starts with a UTF-16 byte-order mark but is not valid UTF-16 text; save it "
                          "as UTF-8 (or plain ASCII) and try again");
    content = &decoded;
    warnings.push_back("the file is UTF-16 text; it was decoded (UTF-8 is the usual encoding)");
  } else if (bytes.size() >= 3 && bytes[0] == 0xEF && bytes[1] == 0xBB && bytes[2] == 0xBF) {
    decoded.assign(bytes.begin() + 3, bytes.end());
    content = &decoded;
  }
  const std::uint8_t* data = content->data();
  const std::size_t size = content->size();

  std::string format = formatFromContent(data, size);
  static const char* known[] = {"obj", "stl", "ply", "off", "gltf", "glb"};
  const bool knownExtension = std::find(std::begin(known), std::end(known), extension) != std::end(known);
  if (format.empty()) {
    if (!knownExtension)
      return invalidInput(name + " is not a model skylantern can read (the content is not glTF, GLB, OBJ, STL, "
                          "PLY or OFF" + (extension.empty() ? "" : ", and '." + extension + "' is not one of them") +
                          "); export the model as .glb, .gltf or .obj");
    format = extension;
  } else if (knownExtension && format != extension && !(format == "gltf" && extension == "glb")) {
    warnings.push_back("the file is named ." + extension + " but holds " + format + "; it was read as " + format);
  }
  if (format == "gltf" && extension == "glb")  // JSON in a .glb: read it as what it is
    warnings.push_back("the file is named .glb but holds a JSON glTF; it was read as .gltf");

  const char* text = reinterpret_cast<const char*>(data);
  Result<RawModel> result = invalidInput("");
  if (format == "obj") result = io::readObj(name, text, text + size, sidecars);
  else if (format == "stl") result = io::readStl(name, *content);
  else if (format == "ply") result = io::readPly(name, *content);
  else if (format == "off") result = io::readOff(name, text, text + size);
  else result = io::readGltf(name, *content, format == "glb", sidecars);
  if (!result) return result;
  RawModel& model = result.value();
  // Every reader checks as it goes; this is the backstop for whatever a reader's own count missed.
  if (static_cast<std::int64_t>(model.mesh.triangles.size()) > kMaximumModelTriangles)
    return invalidInput(tooManyTrianglesMessage(name, static_cast<std::int64_t>(model.mesh.triangles.size())));
  model.warnings.insert(model.warnings.begin(), warnings.begin(), warnings.end());
  return result;
}

namespace {

// 2000000 -> "2,000,000": limits are read by people.
std::string grouped(std::uint64_t value) {
  std::string digits = std::to_string(value), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out.push_back(',');
    out.push_back(digits[i]);
  }
  return out;
}

}  // namespace

std::string tooManyTrianglesMessage(const std::string& name, std::int64_t triangles, bool atLeast) {
  return name + " has " + (atLeast ? "at least " : "") + grouped(static_cast<std::uint64_t>(triangles)) +
         " triangles, over skylantern's limit of " + grouped(kMaximumModelTriangles) +
         "; simplify the model to fewer triangles first (Blender: Decimate modifier; MeshLab: Quadric Edge "
         "Collapse Decimation) — a paper lantern needs far fewer";
}

std::string tooManyBytesMessage(const std::string& name, std::uint64_t bytes) {
  // Whole megabytes, rounded up, so that a file just over the limit never reads as equal to it.
  return name + " is " + grouped((bytes + (1u << 20) - 1) >> 20) + " MB, over skylantern's limit of " +
         grouped(kMaximumModelBytes >> 20) + " MB; simplify the model first (Blender: Decimate modifier) or "
         "save it in a compact format (.glb or binary .stl)";
}

std::optional<std::string> sidecarPath(const std::string& uri) {
  if (uri.empty() || uri.rfind("data:", 0) == 0 || uri.find("://") != std::string::npos) return std::nullopt;
  std::string path;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
      auto hex = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) ? c - '0' : (c | 0x20) - 'a' + 10; };
      path.push_back(static_cast<char>(hex(uri[i + 1]) * 16 + hex(uri[i + 2])));
      i += 2;
    } else {
      path.push_back(uri[i] == '\\' ? '/' : uri[i]);
    }
  }
  if (path.find('\0') != std::string::npos || path[0] == '/' || (path.size() > 1 && path[1] == ':')) return std::nullopt;
  // Every segment must stay inside the model's folder.
  std::string normalized;
  std::size_t start = 0;
  while (start <= path.size()) {
    std::size_t slash = path.find('/', start);
    if (slash == std::string::npos) slash = path.size();
    const std::string segment = path.substr(start, slash - start);
    if (segment == "..") return std::nullopt;
    if (!segment.empty() && segment != ".") normalized += (normalized.empty() ? "" : "/") + segment;
    start = slash + 1;
  }
  if (normalized.empty()) return std::nullopt;
  return normalized;
}

}  // namespace sky
