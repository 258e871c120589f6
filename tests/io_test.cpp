// The readers on hand-written files of every format (with known geometry), their truncated and corrupted
// variants (an error or a model, never a crash or a hang), and every shared test file cut short.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>

#include "core/intake.h"
#include "core/io/read.h"
#include "core/io/text_scan.h"
#include "support/test_support.h"

namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes bytesOf(const std::string& text) { return Bytes(text.begin(), text.end()); }

sky::RawModel mustRead(const std::string& name, const Bytes& bytes, const sky::SidecarLoader& sidecars = {}) {
  auto result = sky::readModel(name, bytes, sidecars);
  EXPECT_TRUE(result.ok()) << name << ": " << (result.ok() ? "" : result.error().message);
  return result.ok() ? result.value() : sky::RawModel{};
}

std::string mustFail(const std::string& name, const Bytes& bytes, const sky::SidecarLoader& sidecars = {}) {
  auto result = sky::readModel(name, bytes, sidecars);
  EXPECT_FALSE(result.ok()) << name << " should be refused";
  if (result.ok()) return "";
  EXPECT_EQ(result.error().kind, sky::Error::Kind::InvalidInput);
  EXPECT_GT(result.error().message.size(), 20u);
  return result.error().message;
}

double volumeOf(const sky::Mesh& mesh) { return sky::signedVolume(mesh); }

// Every prefix of the bytes (all of them for small files) and some corrupted copies: the reader returns,
// whatever it returns. Returns how many variants were read successfully (for a sanity check).
int survivesDamage(const std::string& name, const Bytes& bytes, int corruptions = 200) {
  int accepted = 0;
  const std::size_t step = std::max<std::size_t>(1, bytes.size() / 400);
  for (std::size_t length = 0; length < bytes.size(); length += step) {
    Bytes prefix(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(length));
    auto result = sky::readModel(name, prefix);
    if (result.ok()) {
      ++accepted;
      (void)sky::intake(result.value());
    } else {
      EXPECT_FALSE(result.error().message.empty());
    }
  }
  std::mt19937 random(12345);
  for (int k = 0; k < corruptions && !bytes.empty(); ++k) {
    Bytes damaged = bytes;
    for (int flips = 0; flips < 1 + k % 4; ++flips) {
      const std::size_t at = random() % damaged.size();
      damaged[at] = static_cast<std::uint8_t>(k % 3 == 0 ? random() : damaged[at] ^ (1u << (random() % 8)));
    }
    auto result = sky::readModel(name, damaged);
    if (result.ok()) (void)sky::intake(result.value());
    else EXPECT_FALSE(result.error().message.empty());
  }
  return accepted;
}

// ---- little binary writers ----

void putUint32(Bytes& out, std::uint32_t v, bool big = false) {
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<std::uint8_t>(v >> (big ? 24 - 8 * k : 8 * k)));
}
void putFloat(Bytes& out, float f, bool big = false) {
  std::uint32_t bits;
  std::memcpy(&bits, &f, 4);
  putUint32(out, bits, big);
}
void putUint16(Bytes& out, std::uint16_t v, bool big = false) {
  if (big) out.push_back(static_cast<std::uint8_t>(v >> 8));
  out.push_back(static_cast<std::uint8_t>(v));
  if (!big) out.push_back(static_cast<std::uint8_t>(v >> 8));
}

std::string base64(const Bytes& data) {
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < data.size(); i += 3) {
    std::uint32_t chunk = data[i] << 16;
    if (i + 1 < data.size()) chunk |= data[i + 1] << 8;
    if (i + 2 < data.size()) chunk |= data[i + 2];
    out.push_back(alphabet[(chunk >> 18) & 63]);
    out.push_back(alphabet[(chunk >> 12) & 63]);
    out.push_back(i + 1 < data.size() ? alphabet[(chunk >> 6) & 63] : '=');
    out.push_back(i + 2 < data.size() ? alphabet[chunk & 63] : '=');
  }
  return out;
}

// The unit right tetrahedron, outward: volume 1/6.
const float kTetrahedron[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
const int kTetrahedronFaces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

// The unit cube [0,1]^3 as six outward quads.
const char* kCubeVertices = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n";
const int kCubeQuads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};

// ---- number parsing ----

TEST(TextScan, NumbersAreStrictAndExact) {
  auto parse = [](const std::string& text, double& value) {
    return sky::io::parseDouble(text.data(), text.data() + text.size(), value);
  };
  double value = 0;
  for (const char* good : {"1", "-2.5", "+3.", ".5", "1e3", "2.E-1", "0.000123", "12345678901234567890123", "1e-30"}) {
    ASSERT_TRUE(parse(good, value)) << good;
    EXPECT_EQ(value, std::strtod(good, nullptr)) << good;  // correctly rounded, like strtod
  }
  for (const char* bad : {"", "-", ".", "e5", "3.1+e2", "1e", "1e+", "nan", "inf", "1.#IND", "0x10", "1,5", "--1"})
    EXPECT_FALSE(parse(bad, value)) << bad;
  std::int64_t integer = 0;
  EXPECT_TRUE(sky::io::parseInteger("-17", "-17" + 3, integer));
  EXPECT_EQ(integer, -17);
  EXPECT_FALSE(sky::io::parseInteger("99999999999999999999", "99999999999999999999" + 20, integer));
}

// ---- OBJ ----

TEST(Obj, QuadsNegativeIndicesCommentsAndExtras) {
  std::string text = "\xEF\xBB\xBF# a cube\nmtllib cube.mtl\no cube\n";
  std::istringstream vertices(kCubeVertices);
  std::string line;
  while (std::getline(vertices, line)) text += "v " + line + " 1.0\n";  // with the optional w
  text += "vt 0 0\nvn 0 0 1\ng side\nusemtl paper\ns off\n";
  for (int q = 0; q < 6; ++q) {
    text += "f";
    for (int k = 0; k < 4; ++k) {
      int v = kCubeQuads[q][k];
      text += q % 2 ? " " + std::to_string(v - 8) + "/1/1" : " " + std::to_string(v + 1) + "//1";
    }
    text += "   # quad " + std::to_string(q) + "\n";
  }
  text += "l 1 2\nweird statement\n";
  sky::RawModel model = mustRead("cube.obj", bytesOf(text), [](const std::string&) { return std::nullopt; });
  EXPECT_EQ(model.format, "obj");
  EXPECT_EQ(model.fileVertices, 8);
  EXPECT_EQ(model.filePolygons, 6);
  EXPECT_EQ(model.mesh.triangleCount(), 12);
  EXPECT_NEAR(volumeOf(model.mesh), 1.0, 1e-12);
  std::string warnings;
  for (const auto& w : model.warnings) warnings += w + "\n";
  EXPECT_NE(warnings.find("cube.mtl"), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("'weird'"), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("point/line"), std::string::npos) << warnings;
}

TEST(Obj, ConcavePolygonIsEarClipped) {
  // An L-shaped hexagon (area 3) whose fan from vertex 0 would leave the polygon.
  const std::string text = "v 1 1 0\nv 1 2 0\nv 0 2 0\nv 0 0 0\nv 2 0 0\nv 2 1 0\nf 1 2 3 4 5 6\n";
  sky::RawModel model = mustRead("l.obj", bytesOf(text));
  ASSERT_EQ(model.mesh.triangleCount(), 4);
  double area = 0;
  for (int t = 0; t < 4; ++t) {
    EXPECT_GT(sky::triangleNormal(model.mesh, t).z(), 0.99) << "triangle " << t << " keeps the polygon's winding";
    area += sky::triangleArea(model.mesh, t);
  }
  EXPECT_NEAR(area, 3.0, 1e-12);
}

TEST(Obj, LineContinuationAndCrLf) {
  const std::string text = "v 0 0 0\r\nv 1 0 0\r\nv 0 1 \\\r\n 0\r\nf 1 2 \\\n 3\r\n";
  sky::RawModel model = mustRead("c.obj", bytesOf(text));
  ASSERT_EQ(model.mesh.vertexCount(), 3);
  EXPECT_EQ(model.mesh.positions[2], sky::Vec3(0, 1, 0));
  EXPECT_EQ(model.mesh.triangleCount(), 1);
}

TEST(Obj, ErrorsNameTheLine) {
  EXPECT_NE(mustFail("a.obj", bytesOf("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n")).find("line 4"), std::string::npos);
  EXPECT_NE(mustFail("a.obj", bytesOf("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n")).find("index 0"), std::string::npos);
  EXPECT_NE(mustFail("a.obj", bytesOf("v 0 0 0\nv 1 0 0\nf -1 -2 -3\n")).find("line 3"), std::string::npos);
  EXPECT_NE(mustFail("a.obj", bytesOf("v 0 0 0\nv 1 0 0\nf 1 2\n")).find("at least 3"), std::string::npos);
  EXPECT_NE(mustFail("a.obj", bytesOf("\n\nv 1 2 3.1+e2\n")).find("line 3: '3.1+e2'"), std::string::npos);
  EXPECT_NE(mustFail("a.obj", bytesOf("v 1 nan 0\n")).find("not a finite number"), std::string::npos);
  EXPECT_NE(mustFail("a.obj", bytesOf("v 1 2\n")).find("three coordinates"), std::string::npos);
  EXPECT_NE(mustFail("a.obj", bytesOf("v 1e999 0 0\n")).find("too large"), std::string::npos);
  EXPECT_NE(mustFail("a.obj", bytesOf("v 0 0 0\nf 1/x 1 1\n")).find("not a number"), std::string::npos);
}

TEST(Obj, Utf16IsDecoded) {
  const std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  Bytes big{0xFE, 0xFF}, little{0xFF, 0xFE};
  for (char c : text) {
    big.push_back(0), big.push_back(static_cast<std::uint8_t>(c));
    little.push_back(static_cast<std::uint8_t>(c)), little.push_back(0);
  }
  EXPECT_EQ(mustRead("u.obj", big).mesh.triangleCount(), 1);
  EXPECT_EQ(mustRead("u.obj", little).mesh.triangleCount(), 1);
  Bytes odd = big;
  odd.push_back(0);
  mustFail("u.obj", odd);
}

TEST(Obj, DamagedVariantsNeverCrash) {
  std::string text = "# cube\n";
  std::istringstream vertices(kCubeVertices);
  std::string line;
  while (std::getline(vertices, line)) text += "v " + line + "\n";
  for (auto& q : kCubeQuads) text += "f " + std::to_string(q[0] + 1) + "/1 " + std::to_string(q[1] + 1) + "/1 " +
                                     std::to_string(q[2] + 1) + " " + std::to_string(q[3] - 8) + "\n";
  ASSERT_EQ(mustRead("cube.obj", bytesOf(text)).mesh.triangleCount(), 12);
  EXPECT_GT(survivesDamage("cube.obj", bytesOf(text)), 0);
}

// ---- STL ----

Bytes binaryStlTetrahedron(const std::string& header = "binary tetrahedron") {
  Bytes out(80, 0);
  std::memcpy(out.data(), header.data(), std::min<std::size_t>(header.size(), 80));
  putUint32(out, 4);
  for (auto& face : kTetrahedronFaces) {
    for (int k = 0; k < 3; ++k) putFloat(out, 0);  // the normal is ignored
    for (int corner : face)
      for (float c : kTetrahedron[corner]) putFloat(out, c);
    putUint16(out, 0);
  }
  return out;
}

TEST(Stl, Binary) {
  Bytes stl = binaryStlTetrahedron();
  ASSERT_EQ(stl.size(), 84u + 4 * 50);
  sky::RawModel model = mustRead("t.stl", stl);
  EXPECT_EQ(model.format, "stl");
  EXPECT_EQ(model.mesh.triangleCount(), 4);
  EXPECT_NEAR(volumeOf(model.mesh), 1.0 / 6, 1e-7);
  // A binary header that starts with "solid" is still binary (the size rule decides).
  EXPECT_EQ(mustRead("t.stl", binaryStlTetrahedron("solid but binary")).mesh.triangleCount(), 4);
  // Welded by intake: 12 corners, 4 vertices, closed.
  auto result = sky::intake(model);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result->report.vertices, 4);
  EXPECT_TRUE(result->report.closed);
}

TEST(Stl, BinaryTruncatedOrLyingAboutItsCount) {
  Bytes stl = binaryStlTetrahedron();
  Bytes truncated(stl.begin(), stl.end() - 10);
  EXPECT_NE(mustFail("t.stl", truncated).find("truncated"), std::string::npos);
  Bytes lying = stl;
  lying[83] = 0x7F;  // claims 2 billion triangles
  EXPECT_NE(mustFail("t.stl", lying).find("declares"), std::string::npos);
  Bytes infinite = stl;
  const float inf = INFINITY;
  std::memcpy(infinite.data() + 84 + 12, &inf, 4);
  EXPECT_NE(mustFail("t.stl", infinite).find("non-finite"), std::string::npos);
  survivesDamage("t.stl", stl);
}

TEST(Stl, Ascii) {
  std::string text = "solid tetra\n";
  for (auto& face : kTetrahedronFaces) {
    text += "  facet normal 0 0 0\n    outer loop\n";
    for (int corner : face)
      text += "      vertex " + std::to_string(kTetrahedron[corner][0]) + " " + std::to_string(kTetrahedron[corner][1]) +
              " " + std::to_string(kTetrahedron[corner][2]) + "\n";
    text += "    endloop\n  endfacet\n";
  }
  text += "endsolid tetra\n";
  sky::RawModel model = mustRead("t.stl", bytesOf(text));
  EXPECT_EQ(model.mesh.triangleCount(), 4);
  EXPECT_NEAR(volumeOf(model.mesh), 1.0 / 6, 1e-12);
  const std::string broken = "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\n";
  EXPECT_NE(mustFail("x.stl", bytesOf(broken)).find("line 4: a facet needs 3 vertices but has 2"), std::string::npos);
  EXPECT_NE(mustFail("x.stl", bytesOf("solid x\nfacet\nouter loop\nvertex 0 0 zero\n")).find("line 4"), std::string::npos);
  survivesDamage("t.stl", bytesOf(text));
}

// ---- PLY ----

Bytes plyCube(const std::string& format) {
  const bool big = format == "binary_big_endian";
  std::string header = "ply\nformat " + format + " 1.0\ncomment a unit cube\nelement vertex 8\n"
                       "property float x\nproperty float y\nproperty float z\nproperty uchar red\n"
                       "element face 6\nproperty list uchar int vertex_indices\nproperty short flags\n"
                       "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  Bytes out = bytesOf(header);
  std::istringstream vertices(kCubeVertices);
  float x, y, z;
  std::string body;
  while (vertices >> x >> y >> z) {
    if (format == "ascii") body += std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(z) + " 255\n";
    else {
      putFloat(out, x, big), putFloat(out, y, big), putFloat(out, z, big);
      out.push_back(255);
    }
  }
  for (auto& q : kCubeQuads) {
    if (format == "ascii") body += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " +
                                   std::to_string(q[2]) + " " + std::to_string(q[3]) + " 0\n";
    else {
      out.push_back(4);
      for (int v : q) putUint32(out, static_cast<std::uint32_t>(v), big);
      putUint16(out, 0, big);
    }
  }
  if (format == "ascii") {
    body += "0 1\n";
    out.insert(out.end(), body.begin(), body.end());
  } else {
    putUint32(out, 0, big), putUint32(out, 1, big);
  }
  return out;
}

TEST(Ply, ThreeEncodings) {
  for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    SCOPED_TRACE(format);
    sky::RawModel model = mustRead("cube.ply", plyCube(format));
    EXPECT_EQ(model.format, "ply");
    EXPECT_EQ(model.fileVertices, 8);
    EXPECT_EQ(model.filePolygons, 6);
    EXPECT_EQ(model.mesh.triangleCount(), 12);
    EXPECT_NEAR(volumeOf(model.mesh), 1.0, 1e-7);
    survivesDamage("cube.ply", plyCube(format), 100);
  }
}

TEST(Ply, AbsurdCountsAndBadIndices) {
  std::string header = "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
                       "property float y\nproperty float z\nend_header\n";
  EXPECT_NE(mustFail("a.ply", bytesOf(header + "abcdefghijkl")).find("cannot fit"), std::string::npos);
  Bytes cube = plyCube("binary_little_endian");
  Bytes truncated(cube.begin(), cube.end() - 20);
  EXPECT_NE(mustFail("a.ply", truncated).find("truncated"), std::string::npos);
  std::string ascii = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n";
  EXPECT_NE(mustFail("a.ply", bytesOf(ascii)).find("refers to vertex 3"), std::string::npos);
  std::string noEnd = "ply\nformat ascii 1.0\nelement vertex 3\n";
  EXPECT_NE(mustFail("a.ply", bytesOf(noEnd)).find("end_header"), std::string::npos);
  std::string badNumber = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                          "property float z\nend_header\n0 zero 0\n";
  EXPECT_NE(mustFail("a.ply", bytesOf(badNumber)).find("line 8"), std::string::npos);
}

// ---- OFF ----

std::string offCube() {
  std::string text = "OFF\n# a unit cube\n8 6 12\n";
  std::istringstream vertices(kCubeVertices);
  std::string line;
  while (std::getline(vertices, line)) text += line + "\n";
  for (auto& q : kCubeQuads)
    text += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) + " " +
            std::to_string(q[3]) + " 0.5 0.5 0.5\n";  // with a face colour
  return text;
}

TEST(Off, CubeWithColours) {
  sky::RawModel model = mustRead("cube.off", bytesOf(offCube()));
  EXPECT_EQ(model.format, "off");
  EXPECT_EQ(model.mesh.triangleCount(), 12);
  EXPECT_NEAR(volumeOf(model.mesh), 1.0, 1e-12);
  EXPECT_EQ(mustRead("cube.off", bytesOf("COFF 3 1 0\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n0 1 0 1 1 1 1\n3 0 1 2\n"))
                .mesh.triangleCount(), 1);
  survivesDamage("cube.off", bytesOf(offCube()));
}

TEST(Off, Errors) {
  EXPECT_NE(mustFail("a.off", bytesOf("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n")).find("out of range"), std::string::npos);
  EXPECT_NE(mustFail("a.off", bytesOf("OFF\n300000000 1 0\n0 0 0\n")).find("cannot fit"), std::string::npos);
  EXPECT_NE(mustFail("a.off", bytesOf("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n")).find("truncated"), std::string::npos);
  EXPECT_NE(mustFail("a.off", bytesOf("OFF BINARY\n")).find("binary OFF"), std::string::npos);
  EXPECT_NE(mustFail("a.off", bytesOf("4OFF\n")).find("not 3-dimensional"), std::string::npos);
}

// ---- glTF ----

// A tetrahedron: 4 float positions (48 bytes) then 12 unsigned-short indices (24 bytes).
Bytes tetrahedronBuffer() {
  Bytes buffer;
  for (auto& p : kTetrahedron)
    for (float c : p) putFloat(buffer, c);
  for (auto& face : kTetrahedronFaces)
    for (int corner : face) putUint16(buffer, static_cast<std::uint16_t>(corner));
  return buffer;
}

// The glTF JSON around that buffer, with a node that scales by 2 and moves by (1, 2, 3).
std::string tetrahedronGltf(const std::string& bufferUri, int byteLength = 72) {
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
  "nodes":[{"children":[1],"translation":[1,2,3]},{"mesh":0,"scale":[2,2,2]}],
  "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,"mode":4}]}],
  "accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,1]},
               {"bufferView":1,"componentType":5123,"count":12,"type":"SCALAR"}],
  "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48},{"buffer":0,"byteOffset":48,"byteLength":24}],
  "buffers":[{)" + (bufferUri.empty() ? std::string() : "\"uri\":\"" + bufferUri + "\",") +
         "\"byteLength\":" + std::to_string(byteLength) + "}]}";
}

Bytes glb(const std::string& json, const Bytes& binary) {
  std::string paddedJson = json;
  while (paddedJson.size() % 4) paddedJson.push_back(' ');
  Bytes paddedBinary = binary;
  while (paddedBinary.size() % 4) paddedBinary.push_back(0);
  Bytes out = bytesOf("glTF");
  putUint32(out, 2);
  putUint32(out, static_cast<std::uint32_t>(12 + 8 + paddedJson.size() + 8 + paddedBinary.size()));
  putUint32(out, static_cast<std::uint32_t>(paddedJson.size()));
  putUint32(out, 0x4E4F534A);
  out.insert(out.end(), paddedJson.begin(), paddedJson.end());
  putUint32(out, static_cast<std::uint32_t>(paddedBinary.size()));
  putUint32(out, 0x004E4942);
  out.insert(out.end(), paddedBinary.begin(), paddedBinary.end());
  return out;
}

void expectTransformedTetrahedron(const sky::RawModel& model) {
  ASSERT_EQ(model.mesh.triangleCount(), 4);
  ASSERT_EQ(model.mesh.vertexCount(), 4);
  EXPECT_NEAR((model.mesh.positions[0] - sky::Vec3(1, 2, 3)).norm(), 0, 1e-12);
  EXPECT_NEAR((model.mesh.positions[3] - sky::Vec3(1, 2, 5)).norm(), 0, 1e-12);
  EXPECT_NEAR(volumeOf(model.mesh), 8.0 / 6, 1e-9);
  EXPECT_EQ(model.fileVertices, 4);
  EXPECT_EQ(model.filePolygons, 4);
}

TEST(Gltf, EmbeddedBase64BufferAndNodeTransforms) {
  const std::string json = tetrahedronGltf("data:application/octet-stream;base64," + base64(tetrahedronBuffer()));
  sky::RawModel model = mustRead("t.gltf", bytesOf(json));
  EXPECT_EQ(model.format, "gltf");
  expectTransformedTetrahedron(model);
  auto result = sky::intake(model);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result->report.upGuess, "+y");
  survivesDamage("t.gltf", bytesOf(json), 300);
}

TEST(Gltf, ExternalBufferThroughTheSidecarLoader) {
  const std::string json = tetrahedronGltf("tetra%20data.bin");
  std::vector<std::string> asked;
  auto loader = [&](const std::string& uri) -> std::optional<Bytes> {
    asked.push_back(uri);
    if (uri == "tetra data.bin") return tetrahedronBuffer();
    return std::nullopt;
  };
  expectTransformedTetrahedron(mustRead("t.gltf", bytesOf(json), loader));
  ASSERT_FALSE(asked.empty());
  EXPECT_EQ(asked.front(), "tetra data.bin");
  EXPECT_NE(mustFail("t.gltf", bytesOf(json)).find("'tetra data.bin'"), std::string::npos);  // no loader
  auto shortLoader = [](const std::string&) -> std::optional<Bytes> { return Bytes(40, 0); };
  EXPECT_NE(mustFail("t.gltf", bytesOf(json), shortLoader).find("does not belong"), std::string::npos);
}

TEST(Gltf, Glb) {
  const Bytes file = glb(tetrahedronGltf(""), tetrahedronBuffer());
  sky::RawModel model = mustRead("t.glb", file);
  EXPECT_EQ(model.format, "glb");
  expectTransformedTetrahedron(model);
  // The content decides: the same bytes named .obj are still a GLB (with a warning).
  sky::RawModel misnamed = mustRead("t.obj", file);
  EXPECT_EQ(misnamed.format, "glb");
  EXPECT_FALSE(misnamed.warnings.empty());
  survivesDamage("t.glb", file, 300);
}

TEST(Gltf, GlbContainerErrors) {
  const Bytes file = glb(tetrahedronGltf(""), tetrahedronBuffer());
  Bytes wrongLength = file;
  wrongLength[8] ^= 4;
  EXPECT_NE(mustFail("t.glb", wrongLength).find("header says"), std::string::npos);
  Bytes truncated(file.begin(), file.end() - 8);
  EXPECT_NE(mustFail("t.glb", truncated).find("header says"), std::string::npos);
  EXPECT_NE(mustFail("t.glb", glb(tetrahedronGltf("", 80), tetrahedronBuffer())).find("declares 80 bytes"),
            std::string::npos);
  Bytes version1 = file;
  version1[4] = 1;
  EXPECT_NE(mustFail("t.glb", version1).find("version 1"), std::string::npos);
}

TEST(Gltf, ValidatesRangesIndicesAndHierarchy) {
  const std::string uri = "data:application/octet-stream;base64," + base64(tetrahedronBuffer());
  auto variant = [&](const std::string& from, const std::string& to) {
    std::string json = tetrahedronGltf(uri);
    const std::size_t at = json.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return bytesOf(json.replace(at, from.size(), to));
  };
  EXPECT_NE(mustFail("t.gltf", variant("\"count\":4", "\"count\":5")).find("accessor 0"), std::string::npos);
  EXPECT_NE(mustFail("t.gltf", variant("\"byteOffset\":48,\"byteLength\":24", "\"byteOffset\":56,\"byteLength\":24"))
                .find("bufferView 1"), std::string::npos);
  // An accessor with no data behind it may not claim more elements than the file has bytes.
  EXPECT_NE(mustFail("t.gltf", variant("{\"bufferView\":0,\"componentType\":5126,\"count\":4",
                                       "{\"componentType\":5126,\"count\":1000000"))
                .find("no data behind them"), std::string::npos);
  // An index past the vertices: corner 3 of the last face becomes 9.
  Bytes buffer = tetrahedronBuffer();
  buffer[48 + 22] = 9;
  std::string json = tetrahedronGltf("data:application/octet-stream;base64," + base64(buffer));
  EXPECT_NE(mustFail("t.gltf", bytesOf(json)).find("out of range"), std::string::npos);
  EXPECT_NE(mustFail("t.gltf", variant("\"children\":[1]", "\"children\":[1,0]")).find("cycle"), std::string::npos);
  EXPECT_NE(mustFail("t.gltf", variant("\"version\":\"2.0\"", "\"version\":\"1.0\"")).find("'1.0'"), std::string::npos);
  EXPECT_NE(mustFail("t.gltf", variant("\"asset\":{\"version\":\"2.0\"}", "\"asset\":{\"version\":\"2.0\"},"
                                       "\"extensionsRequired\":[\"KHR_draco_mesh_compression\"]"))
                .find("cannot decode"), std::string::npos);
  // Points are skipped with a warning (and then there are no faces).
  sky::RawModel points = mustRead("t.gltf", variant("\"mode\":4", "\"mode\":0"));
  EXPECT_EQ(points.mesh.triangleCount(), 0);
  EXPECT_FALSE(points.warnings.empty());
}

TEST(Gltf, DeepHierarchyIsRefused) {
  std::string nodes;
  for (int n = 0; n < 100; ++n) nodes += std::string(n ? "," : "") + "{\"children\":[" + std::to_string(n + 1) + "]}";
  nodes += ",{}";
  const std::string json = R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[)" + nodes + "]}";
  EXPECT_NE(mustFail("deep.gltf", bytesOf(json)).find("levels deep"), std::string::npos);
}

TEST(Gltf, TriangleStripAndFan) {
  // A unit square as a strip (0,1,2,3) and as a fan (0,1,2,3): two triangles each, both facing +z.
  Bytes buffer;
  const float square[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  for (auto& p : square)
    for (float c : p) putFloat(buffer, c);
  for (std::uint16_t i : {0, 1, 2, 3}) putUint16(buffer, i);   // strip
  for (std::uint16_t i : {0, 1, 3, 2}) putUint16(buffer, i);   // fan
  const std::string json = R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
    "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,"mode":5},
                             {"attributes":{"POSITION":0},"indices":2,"mode":6}]}],
    "accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3"},
                 {"bufferView":1,"componentType":5123,"count":4,"type":"SCALAR"},
                 {"bufferView":1,"byteOffset":8,"componentType":5123,"count":4,"type":"SCALAR"}],
    "bufferViews":[{"buffer":0,"byteLength":48},{"buffer":0,"byteOffset":48,"byteLength":16}],
    "buffers":[{"uri":"data:application/octet-stream;base64,)" + base64(buffer) + R"(","byteLength":64}]})";
  sky::RawModel model = mustRead("s.gltf", bytesOf(json));
  ASSERT_EQ(model.mesh.triangleCount(), 4);
  for (int t = 0; t < 4; ++t) EXPECT_NEAR(sky::triangleNormal(model.mesh, t).z(), 1.0, 1e-12) << t;
}

// ---- detection and companions ----

TEST(Read, FormatFromContentThenExtension) {
  EXPECT_EQ(mustRead("cube.off", bytesOf(offCube())).format, "off");
  EXPECT_EQ(mustRead("noextension", bytesOf(offCube())).format, "off");
  EXPECT_EQ(mustRead("cube.txt", plyCube("ascii")).format, "ply");
  EXPECT_NE(mustFail("notes.txt", bytesOf("hello world\n")).find("not a model"), std::string::npos);
  EXPECT_NE(mustFail("x.obj", Bytes{}).find("empty"), std::string::npos);
  EXPECT_NE(mustFail("x.glb", Bytes(12, 0)).find("magic"), std::string::npos);
}

TEST(Read, SidecarPathStaysNextToTheModel) {
  EXPECT_EQ(sky::sidecarPath("model.bin").value_or(""), "model.bin");
  EXPECT_EQ(sky::sidecarPath("./textures/a%20b.png").value_or(""), "textures/a b.png");
  EXPECT_EQ(sky::sidecarPath("sub\\x.bin").value_or(""), "sub/x.bin");
  for (const char* refused : {"../secret.bin", "/etc/passwd", "C:/x.bin", "http://example.com/x.bin",
                              "data:application/octet-stream;base64,AA==", "a/../../b", "", "%2e%2e/x"})
    EXPECT_FALSE(sky::sidecarPath(refused).has_value()) << refused;
}

// ---- the model limits: 2,000,000 triangles (every reader) and 256 MB (readModel) ----

// The limit message names the count, the limit and what to do; every reader uses it.
void expectLimitMessage(const std::string& message, const std::string& count) {
  EXPECT_NE(message.find(count + " triangles, over skylantern's limit of 2,000,000"), std::string::npos) << message;
  EXPECT_NE(message.find("simplify"), std::string::npos) << message;
}

TEST(Limits, ConstantsAreThoseOfTheIssue) {
  EXPECT_EQ(sky::kMaximumModelTriangles, 2'000'000);
  EXPECT_EQ(sky::kMaximumModelBytes, 256u << 20);
  expectLimitMessage(sky::tooManyTrianglesMessage("big.obj", 3'000'000), "big.obj has 3,000,000");
  EXPECT_NE(sky::tooManyBytesMessage("big.obj", 300u << 20).find("300 MB, over skylantern's limit of 256 MB"),
            std::string::npos);
}

TEST(Limits, ObjOverTheTriangleLimitIsRefusedWhileReading) {
  std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n";
  std::string faces;
  for (int f = 0; f < 2'000'001; ++f) faces += "f 1 2 3\n";
  expectLimitMessage(mustFail("faces.obj", bytesOf(text + faces)), "at least 2,000,001");
  // Quads count twice: 1,000,001 of them are 2,000,002 triangles.
  std::string quads;
  for (int f = 0; f < 1'000'001; ++f) quads += "f 1 2 4 3\n";
  expectLimitMessage(mustFail("quads.obj", bytesOf(text + quads)), "at least 2,000,002");
  // Exactly at the limit is still read.
  faces.resize(8 * 2'000'000);
  EXPECT_EQ(mustRead("limit.obj", bytesOf(text + faces)).mesh.triangleCount(), 2'000'000);
}

TEST(Limits, StlPlyAndOffHeadersOverTheLimitAreRefused) {
  const std::uint32_t count = 2'000'001;
  Bytes stl(84 + 50 * std::size_t(count), 0);  // zeros: finite coordinates, degenerate but readable
  std::memcpy(stl.data() + 80, &count, 4);     // little-endian on every machine this builds for
  expectLimitMessage(mustFail("big.stl", stl), "big.stl has 2,000,001");
  std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 2000001\nproperty list uchar int vertex_indices\nend_header\n";
  Bytes plyBytes = bytesOf(ply);
  plyBytes.resize(plyBytes.size() + 36 + 13 * std::size_t(count), 0);
  expectLimitMessage(mustFail("big.ply", plyBytes), "big.ply has 2,000,001");
  std::string off = "OFF\n3 2000001 0\n0 0 0\n1 0 0\n0 1 0\n";
  for (std::uint32_t f = 0; f < count; ++f) off += "3 0 1 2\n";
  expectLimitMessage(mustFail("big.off", bytesOf(off)), "big.off has 2,000,001");
}

// ---- every shared test file, cut short ----

TEST(Read, EveryTestdataFileTruncatedNeverCrashes) {
  SKY_REQUIRE_TESTDATA();
  int files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(skytest::testdataDir())) {
    if (!entry.is_regular_file()) continue;
    const std::string extension = entry.path().extension().string();
    if (extension != ".obj" && extension != ".gltf" && extension != ".glb" && extension != ".stl" &&
        extension != ".ply" && extension != ".off")
      continue;
    ++files;
    auto bytes = skytest::readFile(entry.path().string());
    ASSERT_TRUE(bytes.has_value());
    const std::string directory = entry.path().parent_path().string();
    auto loader = [&](const std::string& uri) -> std::optional<Bytes> {
      auto relative = sky::sidecarPath(uri);
      return relative ? skytest::readFile(directory + "/" + *relative) : std::nullopt;
    };
    for (double fraction : {0.0, 0.001, 0.1, 0.37, 0.5, 0.9, 0.999}) {
      const std::size_t length = static_cast<std::size_t>(fraction * static_cast<double>(bytes->size()));
      Bytes prefix(bytes->begin(), bytes->begin() + static_cast<std::ptrdiff_t>(length));
      auto result = sky::readModel(entry.path().string(), prefix, loader);
      if (result.ok()) (void)sky::intake(result.value());
      else EXPECT_FALSE(result.error().message.empty()) << entry.path();
    }
  }
  EXPECT_GE(files, 30);
}

}  // namespace
