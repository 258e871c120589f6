// Stanford PLY: a text header ("ply", "format ascii|binary_little_endian|binary_big_endian 1.0",
// "element NAME COUNT", "property TYPE NAME", "property list COUNTTYPE ITEMTYPE NAME", "end_header") and the
// elements in order. Used: vertex x, y, z (any numeric type) and face vertex_indices/vertex_index (a list of
// any integer type). Every other element and property is read past. Counts are checked against the bytes
// that are really there before anything is allocated.
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/io/readers.h"
#include "core/io/text_scan.h"
#include "core/io/triangulate.h"

namespace sky::io {
namespace {

// A number read from the file, for a message: as an integer when it is one that fits, else in %g (a corrupt
// file can hold 1e300 or NaN where a count belongs, and converting those to an integer is undefined).
std::string numberText(double value) {
  if (value == std::floor(value) && std::abs(value) < 9e15) return std::to_string(static_cast<long long>(value));
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

enum class Type { Int8, Uint8, Int16, Uint16, Int32, Uint32, Float32, Float64, Invalid };

Type typeNamed(const std::string& word) {
  if (word == "char" || word == "int8") return Type::Int8;
  if (word == "uchar" || word == "uint8") return Type::Uint8;
  if (word == "short" || word == "int16") return Type::Int16;
  if (word == "ushort" || word == "uint16") return Type::Uint16;
  if (word == "int" || word == "int32") return Type::Int32;
  if (word == "uint" || word == "uint32") return Type::Uint32;
  if (word == "float" || word == "float32") return Type::Float32;
  if (word == "double" || word == "float64") return Type::Float64;
  return Type::Invalid;
}

int sizeOf(Type type) {
  switch (type) {
    case Type::Int8: case Type::Uint8: return 1;
    case Type::Int16: case Type::Uint16: return 2;
    case Type::Int32: case Type::Uint32: case Type::Float32: return 4;
    case Type::Float64: return 8;
    default: return 0;
  }
}

bool isInteger(Type type) { return type != Type::Float32 && type != Type::Float64; }

struct Property {
  std::string name;
  Type type = Type::Invalid;       // the item type
  bool list = false;
  Type countType = Type::Invalid;  // for lists
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
  int headerLine = 0;
};

enum class Encoding { Ascii, LittleEndian, BigEndian };

// Reads binary values of any PLY type, bounded by the end of the data.
class BinaryReader {
 public:
  BinaryReader(const std::uint8_t* begin, const std::uint8_t* end, bool bigEndian)
      : p_(begin), end_(end), bigEndian_(bigEndian) {}
  bool read(Type type, double& out) {
    const int size = sizeOf(type);
    if (end_ - p_ < size) return false;
    std::uint8_t raw[8];
    for (int k = 0; k < size; ++k) raw[k] = p_[bigEndian_ ? size - 1 - k : k];
    p_ += size;
    switch (type) {
      case Type::Int8: { std::int8_t v; std::memcpy(&v, raw, 1); out = v; break; }
      case Type::Uint8: out = raw[0]; break;
      case Type::Int16: { std::int16_t v; std::memcpy(&v, raw, 2); out = v; break; }
      case Type::Uint16: { std::uint16_t v; std::memcpy(&v, raw, 2); out = v; break; }
      case Type::Int32: { std::int32_t v; std::memcpy(&v, raw, 4); out = v; break; }
      case Type::Uint32: { std::uint32_t v; std::memcpy(&v, raw, 4); out = v; break; }
      case Type::Float32: { float v; std::memcpy(&v, raw, 4); out = v; break; }
      case Type::Float64: { double v; std::memcpy(&v, raw, 8); out = v; break; }
      default: return false;
    }
    return true;
  }
  bool skip(std::uint64_t bytes) {
    if (static_cast<std::uint64_t>(end_ - p_) < bytes) return false;
    p_ += bytes;
    return true;
  }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

 private:
  const std::uint8_t* p_;
  const std::uint8_t* end_;
  bool bigEndian_;
};

// Reads whitespace-separated ASCII values, ignoring line structure but tracking the line for messages.
class AsciiReader {
 public:
  AsciiReader(const char* begin, const char* end, int firstLine) : p_(begin), end_(end), line_(firstLine) {}
  bool next(double& out, std::string& token) {
    while (p_ < end_ && (isSpace(*p_) || *p_ == '\n')) {
      if (*p_ == '\n') ++line_;
      ++p_;
    }
    if (p_ == end_) {
      token.clear();
      return false;
    }
    const char* b = p_;
    while (p_ < end_ && !isSpace(*p_) && *p_ != '\n') ++p_;
    token.assign(b, p_);
    return parseDouble(b, p_, out);
  }
  int line() const { return line_; }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

 private:
  const char* p_;
  const char* end_;
  int line_;
};

}  // namespace

Result<RawModel> readPly(const std::string& name, const std::vector<std::uint8_t>& bytes) {
  RawModel model;
  model.format = "ply";
  const char* text = reinterpret_cast<const char*>(bytes.data());
  LineScanner header(text, text + bytes.size());
  auto at = [&](int line) { return name + " line " + std::to_string(line) + ": "; };
  const char *b = nullptr, *e = nullptr;
  if (!header.nextLine() || !header.nextToken(b, e) || !tokenIs(b, e, "ply"))
    return invalidInput(name + " does not start with 'ply'; it is not a PLY file");

  Encoding encoding = Encoding::Ascii;
  bool sawFormat = false, sawEnd = false;
  std::vector<Element> elements;
  while (!sawEnd && header.nextLine()) {
    const int line = header.line();
    if (!header.nextToken(b, e)) continue;
    if (tokenIs(b, e, "format")) {
      std::string word = header.nextToken(b, e) ? std::string(b, e) : "";
      if (word == "ascii") encoding = Encoding::Ascii;
      else if (word == "binary_little_endian") encoding = Encoding::LittleEndian;
      else if (word == "binary_big_endian") encoding = Encoding::BigEndian;
      else
        return invalidInput(at(line) + "unknown PLY format '" + word +
                            "' (expected ascii, binary_little_endian or binary_big_endian)");
      sawFormat = true;
    } else if (tokenIs(b, e, "comment") || tokenIs(b, e, "obj_info")) {
    } else if (tokenIs(b, e, "element")) {
      Element element;
      element.headerLine = line;
      std::int64_t count = -1;
      if (header.nextToken(b, e)) element.name.assign(b, e);
      if (!header.nextToken(b, e) || !parseInteger(b, e, count) || count < 0)
        return invalidInput(at(line) + "an element needs a name and a non-negative count "
                            "('element vertex 8'); the header is corrupt");
      element.count = static_cast<std::uint64_t>(count);
      elements.push_back(element);
    } else if (tokenIs(b, e, "property")) {
      if (elements.empty())
        return invalidInput(at(line) + "a property before any element; the header is corrupt");
      Property property;
      std::string word = header.nextToken(b, e) ? std::string(b, e) : "";
      if (word == "list") {
        property.list = true;
        property.countType = typeNamed(header.nextToken(b, e) ? std::string(b, e) : "");
        property.type = typeNamed(header.nextToken(b, e) ? std::string(b, e) : "");
        if (property.countType == Type::Invalid || property.type == Type::Invalid || !isInteger(property.countType))
          return invalidInput(at(line) + "a list property needs an integer count type and an item type "
                              "('property list uchar int vertex_indices')");
      } else {
        property.type = typeNamed(word);
        if (property.type == Type::Invalid)
          return invalidInput(at(line) + "unknown property type '" + word + "'");
      }
      if (!header.nextToken(b, e)) return invalidInput(at(line) + "a property needs a name");
      property.name.assign(b, e);
      elements.back().properties.push_back(property);
    } else if (tokenIs(b, e, "end_header")) {
      sawEnd = true;
    } else {
      return invalidInput(at(line) + "unexpected " + quoted(b, e) + " in the PLY header; the header is corrupt");
    }
  }
  if (!sawEnd) return invalidInput(name + ": the PLY header has no 'end_header'; the file is truncated or corrupt");
  if (!sawFormat) return invalidInput(name + ": the PLY header has no 'format' line; the header is corrupt");
  const std::uint8_t* data = bytes.data() + (header.position() - text);
  const std::uint8_t* dataEnd = bytes.data() + bytes.size();
  const std::size_t dataBytes = static_cast<std::size_t>(dataEnd - data);

  // Refuse counts that cannot fit in the bytes that follow, before allocating for them.
  const Element* vertexElement = nullptr;
  int xIndex = -1, yIndex = -1, zIndex = -1, faceListIndex = -1;
  const Element* faceElement = nullptr;
  for (const Element& element : elements) {
    std::uint64_t smallest = 0;
    for (const Property& property : element.properties)
      smallest += encoding == Encoding::Ascii ? 2 : sizeOf(property.list ? property.countType : property.type);
    if (element.count > 0 && smallest > 0 && element.count > dataBytes / smallest)
      return invalidInput(name + ": the header declares " + std::to_string(element.count) + " " + element.name +
                          " elements, which cannot fit in the " + std::to_string(dataBytes) +
                          " bytes of data; the file is truncated or corrupt — export it again");
    if (element.name == "vertex" && !vertexElement) {
      vertexElement = &element;
      for (int k = 0; k < static_cast<int>(element.properties.size()); ++k) {
        const Property& property = element.properties[k];
        if (property.list) continue;
        if (property.name == "x") xIndex = k;
        if (property.name == "y") yIndex = k;
        if (property.name == "z") zIndex = k;
      }
      if (xIndex < 0 || yIndex < 0 || zIndex < 0)
        return invalidInput(at(element.headerLine) + "the vertex element has no x, y and z properties");
    } else if (element.name == "face" && !faceElement) {
      faceElement = &element;
      for (int k = 0; k < static_cast<int>(element.properties.size()); ++k) {
        const Property& property = element.properties[k];
        if (property.list && (property.name == "vertex_indices" || property.name == "vertex_index")) faceListIndex = k;
      }
      if (faceListIndex < 0)
        return invalidInput(at(element.headerLine) + "the face element has no vertex_indices list");
      if (!isInteger(element.properties[faceListIndex].type))
        model.warnings.push_back("face vertex indices are stored as floating-point numbers");
    } else if (element.count > 0) {
      model.warnings.push_back("PLY element '" + element.name + "' (" + std::to_string(element.count) +
                               ") was ignored");
    }
  }
  if (vertexElement && static_cast<std::int64_t>(vertexElement->count) > 3 * kMaximumTriangles)
    return invalidInput(name + " declares " + std::to_string(vertexElement->count) + " vertices, more than a model "
                        "within skylantern's limit of " + std::to_string(kMaximumTriangles) + " triangles can use; "
                        "simplify the model first (Blender: Decimate modifier)");
  if (faceElement && static_cast<std::int64_t>(faceElement->count) > kMaximumTriangles)
    return invalidInput(tooManyTrianglesMessage(name, static_cast<std::int64_t>(faceElement->count)));
  const std::uint64_t vertexCount = vertexElement ? vertexElement->count : 0;
  if (vertexElement) model.mesh.positions.reserve(vertexCount);

  BinaryReader binary(data, dataEnd, encoding == Encoding::BigEndian);
  int headerLines = header.line();
  AsciiReader ascii(reinterpret_cast<const char*>(data), reinterpret_cast<const char*>(dataEnd), headerLines + 1);
  std::string token;
  std::vector<int> polygon, corners, polygonStart;
  double ignored = 0;
  int nonSimple = 0;
  // Reads one value; on failure says where and why.
  auto readValue = [&](Type type, double& value, const Element& element, std::uint64_t item,
                       const std::string& what) -> std::optional<Error> {
    if (encoding == Encoding::Ascii) {
      if (!ascii.next(value, token)) {
        if (token.empty())
          return invalidInput(name + ": the data ends inside " + element.name + " " + std::to_string(item) + " of " +
                              std::to_string(element.count) + "; the file is truncated — export it again");
        return invalidInput(at(ascii.line()) + quoted(token.data(), token.data() + token.size()) +
                            " is not a number (" + what + " of " + element.name + " " + std::to_string(item) +
                            "); the file is corrupt — export it again");
      }
    } else if (!binary.read(type, value)) {
      return invalidInput(name + ": the data ends inside " + element.name + " " + std::to_string(item) + " of " +
                          std::to_string(element.count) + "; the file is truncated — export it again");
    }
    return std::nullopt;
  };

  for (const Element& element : elements) {
    const bool isVertex = &element == vertexElement, isFace = &element == faceElement;
    if (element.properties.empty()) continue;
    for (std::uint64_t item = 0; item < element.count; ++item) {
      double xyz[3] = {0, 0, 0};
      polygon.clear();
      for (int k = 0; k < static_cast<int>(element.properties.size()); ++k) {
        const Property& property = element.properties[k];
        double value = 0;
        if (!property.list) {
          if (auto error = readValue(property.type, value, element, item, property.name)) return *error;
          if (isVertex) {
            if (k == xIndex) xyz[0] = value;
            if (k == yIndex) xyz[1] = value;
            if (k == zIndex) xyz[2] = value;
          }
          continue;
        }
        double length = 0;
        if (auto error = readValue(property.countType, length, element, item, property.name + " count")) return *error;
        const bool used = isFace && k == faceListIndex;
        if (length < 0 || length != std::floor(length) ||
            length * (encoding == Encoding::Ascii ? 2 : sizeOf(property.type)) >
                static_cast<double>(encoding == Encoding::Ascii ? ascii.remaining() + 1 : binary.remaining()))
          return invalidInput(name + ": " + element.name + " " + std::to_string(item) + " has a list of " +
                              numberText(length) + " entries that runs past the end of the file; the file is truncated or corrupt");
        if (used && length < 3)
          return invalidInput(name + ": face " + std::to_string(item) + " has " +
                              std::to_string(static_cast<int>(length)) +
                              " corners; a face needs at least 3 — the file is corrupt, export it again");
        if (!used && encoding != Encoding::Ascii) {
          binary.skip(static_cast<std::uint64_t>(length) * sizeOf(property.type));
          continue;
        }
        for (int j = 0; j < static_cast<int>(length); ++j) {
          if (auto error = readValue(property.type, value, element, item, property.name)) return *error;
          if (!used) continue;
          if (!(value >= 0 && value < static_cast<double>(vertexCount)) || value != std::floor(value))
            return invalidInput(name + ": face " + std::to_string(item) + " refers to vertex " +
                                numberText(value) + " but the file has " +
                                std::to_string(vertexCount) + " vertices (numbered from 0); the file is corrupt");
          polygon.push_back(static_cast<int>(value));
        }
      }
      if (isVertex) {
        Vec3 position(xyz[0], xyz[1], xyz[2]);
        if (!position.allFinite())
          return invalidInput(name + ": vertex " + std::to_string(item) +
                              " has a non-finite coordinate (NaN or infinity); repair the model and export it again");
        model.mesh.positions.push_back(position);
      } else if (isFace) {
        ++model.filePolygons;
        polygonStart.push_back(static_cast<int>(corners.size()));
        corners.insert(corners.end(), polygon.begin(), polygon.end());
      }
    }
  }
  bool trailing = binary.remaining() > 0;
  if (encoding == Encoding::Ascii) {
    ascii.next(ignored, token);
    trailing = !token.empty();
  }
  if (trailing)
    model.warnings.push_back("data after the last PLY element was ignored");
  // Triangulate at the end: a face element may come before the vertices in the file.
  polygonStart.push_back(static_cast<int>(corners.size()));
  model.mesh.triangles.reserve(corners.size() / 3);
  for (std::size_t f = 0; f + 1 < polygonStart.size(); ++f) {
    if (!triangulatePolygon(model.mesh.positions, corners.data() + polygonStart[f], polygonStart[f + 1] - polygonStart[f],
                            model.mesh.triangles))
      ++nonSimple;
    if (static_cast<std::int64_t>(model.mesh.triangles.size()) > kMaximumTriangles)  // polygons of many corners
      return invalidInput(tooManyTrianglesMessage(name, static_cast<std::int64_t>(model.mesh.triangles.size()), true));
  }
  model.fileVertices = static_cast<int>(model.mesh.positions.size());
  if (nonSimple > 0)
    model.warnings.push_back(std::to_string(nonSimple) + " polygons were not simple and were split as fans");
  return model;
}

}  // namespace sky::io
