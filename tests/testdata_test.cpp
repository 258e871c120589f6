// Every row of ../shared/testdata/MANIFEST.tsv through readModel + intake: the good meshes give the listed
// counts and flags; the bad ones give their expected behaviour (a specific error, or acceptance where the
// manifest says so).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "core/intake.h"
#include "core/io/read.h"
#include "support/test_support.h"

namespace {

using Row = std::map<std::string, std::string>;

std::vector<Row> readManifest() {
  std::ifstream in(skytest::testdataPath("MANIFEST.tsv"));
  std::vector<Row> rows;
  std::string line;
  std::vector<std::string> header;
  auto split = [](const std::string& text) {
    std::vector<std::string> fields;
    std::stringstream stream(text);
    std::string field;
    while (std::getline(stream, field, '\t')) fields.push_back(field);
    if (!text.empty() && text.back() == '\t') fields.emplace_back();
    return fields;
  };
  if (std::getline(in, line)) header = split(line);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> fields = split(line);
    Row row;
    for (std::size_t i = 0; i < header.size(); ++i) row[header[i]] = i < fields.size() ? fields[i] : "";
    rows.push_back(row);
  }
  return rows;
}

// The CLI's rule: companion files are looked up next to the model, and only there.
sky::SidecarLoader nextTo(const std::string& modelPath) {
  const std::string directory = std::filesystem::path(modelPath).parent_path().string();
  return [directory](const std::string& uri) -> std::optional<std::vector<std::uint8_t>> {
    std::optional<std::string> relative = sky::sidecarPath(uri);
    if (!relative) return std::nullopt;
    return skytest::readFile(directory + "/" + *relative);
  };
}

struct Outcome {
  bool read = false, intook = false;
  std::string error;  // of whichever step failed
  sky::RawModel raw;
  sky::IntakeResult result;
};

Outcome run(const std::string& relative) {
  Outcome outcome;
  const std::string path = skytest::testdataPath(relative);
  auto bytes = skytest::readFile(path);
  if (!bytes) {
    outcome.error = "cannot open " + path;
    return outcome;
  }
  auto raw = sky::readModel(path, *bytes, nextTo(path));
  if (!raw) {
    outcome.error = raw.error().message;
    return outcome;
  }
  outcome.read = true;
  outcome.raw = raw.value();
  auto result = sky::intake(outcome.raw);
  if (!result) {
    outcome.error = result.error().message;
    return outcome;
  }
  outcome.intook = true;
  outcome.result = std::move(result.value());
  return outcome;
}

int number(const std::string& text) { return std::stoi(text); }

// "degenerate_faces(after weld)=200" in the stats_parser column; 0 when absent.
int statistic(const Row& row, const std::string& name) {
  const std::string& stats = row.at("stats_parser");
  std::size_t at = stats.find(name + "=");
  return at == std::string::npos ? 0 : std::stoi(stats.substr(at + name.size() + 1));
}

// How each bad file must behave: either an error whose message holds all of `mentions`, or acceptance with
// the listed properties.
struct Expectation {
  bool accept = false;
  std::vector<std::string> mentions;  // for errors
  bool failsAtIntake = false;         // read fine, but intake refuses it (no surface)
};

const std::map<std::string, Expectation>& badExpectations() {
  static const std::map<std::string, Expectation> table = {
      {"bad/glTF-Validator/json/invalid_syntax.gltf", {false, {"not valid JSON"}}},
      {"bad/glTF-Validator/asset/1_0_version.gltf", {false, {"'1.0'", "glTF 2.0"}}},
      {"bad/glTF-Validator/glb/invalid_magic.glb", {false, {"magic"}}},
      {"bad/glTF-Validator/glb/length_mismatch.glb", {false, {"49 bytes", "48"}}},
      {"bad/glTF-Validator/buffer/invalid_uri_data.gltf", {false, {"data: URI"}}},
      {"bad/glTF-Validator/buffer/not_found.gltf", {false, {"'not_found.bin'", "not found"}}},
      {"bad/glTF-Validator/buffer/wrong_bytelength.glb", {false, {"declares 17 bytes", "binary chunk has 16"}}},
      {"bad/glTF-Validator/buffer_view/invalid_length.gltf", {false, {"bufferView 0", "past the end of buffer 0"}}},
      {"bad/glTF-Validator/mesh_data/index_buffer_oob.gltf", {false, {"index 5", "out of range", "4 vertices"}}},
      {"bad/tinygltf/BoundsChecking/integer-out-of-bounds.gltf", {false, {"byteLength", "not a whole number"}}},
      {"bad/assimp/glTF2/RecursiveNodes/RecursiveNodes.gltf", {false, {"cycle"}}},
      {"bad/assimp/glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", {false, {"non-finite"}}},
      {"bad/tinyobjloader/test-nan.obj", {false, {"line 12", "'nan' is not a finite number"}}},
      {"bad/assimp/invalid/malformed.obj", {false, {"line 28", "index 0"}}},
      {"bad/trimesh/notenoughindices.obj", {false, {"line 9", "at least 3 corners"}}},
      {"bad/assimp/OBJ/box_UTF16BE.obj", {true, {}}},
      {"bad/assimp/invalid/empty.obj", {false, {"empty"}}},
      {"bad/trimesh/emptyIO/obj_points.obj", {false, {"8 vertices but no faces"}, true}},
      {"bad/assimp/OBJ/number_formats.obj", {false, {"line 11", "'3.1+e2'", "not a number"}}},
      {"bad/common-3d-test-models/stanford-bunny.obj", {true, {}}},
      {"bad/odedstein-meshes/cube_no_bottom.obj", {true, {}}},
      {"bad/trimesh/joined_tetrahedra.obj", {true, {}}},
      {"bad/trimesh/negative_indices.obj", {true, {}}},
  };
  return table;
}

// The counts the manifest lists (welded vertices, triangles, closed, manifold, components, genus) against
// the intake report.
void expectManifestCounts(const Row& row, const Outcome& outcome) {
  const sky::IntakeReport& report = outcome.result.report;
  const std::string& file = row.at("file");
  // The manifest counts vertices no face uses too (the bunny has 1113); intake drops them.
  EXPECT_EQ(report.vertices + report.unusedVertices, number(row.at("welded_vertices"))) << file;
  EXPECT_EQ(report.inputTriangles, number(row.at("triangles"))) << file;
  EXPECT_EQ(report.degenerateDropped, statistic(row, "degenerate_faces(after weld)")) << file;
  EXPECT_EQ(report.triangles, report.inputTriangles - report.degenerateDropped - report.duplicateFacesDropped) << file;
  EXPECT_EQ(report.closed, row.at("closed").rfind("yes", 0) == 0) << file;
  EXPECT_EQ(report.manifold, row.at("manifold").rfind("yes", 0) == 0) << file;
  EXPECT_EQ(report.components, number(row.at("components"))) << file;
  const std::string& boundary = row.at("boundary_edges(welded)");
  if (!boundary.empty() && boundary != "n/a") EXPECT_EQ(report.boundaryEdges, number(boundary)) << file;
  if (!row.at("genus").empty()) EXPECT_EQ(report.genus, number(row.at("genus"))) << file;
  if (report.closed) EXPECT_GT(report.volume, 0) << file << ": a closed mesh must come out facing outward";
}

TEST(Testdata, EveryManifestRow) {
  SKY_REQUIRE_TESTDATA();
  const std::vector<Row> rows = readManifest();
  ASSERT_GE(rows.size(), 30u);
  for (const Row& row : rows) {
    const std::string& file = row.at("file");
    SCOPED_TRACE(file);
    const Outcome outcome = run(file);
    if (row.at("kind") == "good") {
      ASSERT_TRUE(outcome.intook) << file << ": " << outcome.error;
      expectManifestCounts(row, outcome);
      EXPECT_FALSE(sky::checkDesignable(outcome.result.report).has_value()) << file;
      EXPECT_EQ(outcome.raw.fileVertices, number(row.at("vertices"))) << file;
      continue;
    }
    auto expectation = badExpectations().find(file);
    ASSERT_NE(expectation, badExpectations().end()) << file << " has no expectation in this test: add one";
    if (expectation->second.accept) {
      ASSERT_TRUE(outcome.intook) << file << ": " << outcome.error;
      expectManifestCounts(row, outcome);
      continue;
    }
    EXPECT_FALSE(outcome.intook) << file << " should be refused";
    EXPECT_EQ(outcome.read, expectation->second.failsAtIntake) << file << ": " << outcome.error;
    EXPECT_GT(outcome.error.size(), 30u) << file << ": the message should say what is wrong and what to try";
    for (const std::string& mention : expectation->second.mentions)
      EXPECT_NE(outcome.error.find(mention), std::string::npos) << file << ": '" << outcome.error << "' lacks '" << mention << "'";
  }
  // Every expectation names a file that is in the manifest (no stale entries).
  for (const auto& [file, expectation] : badExpectations()) {
    bool listed = false;
    for (const Row& row : rows) listed = listed || row.at("file") == file;
    EXPECT_TRUE(listed) << file;
  }
}

TEST(Testdata, SpecialCases) {
  SKY_REQUIRE_TESTDATA();
  {  // a valid closed cube written with negative indices and quads
    Outcome cube = run("bad/trimesh/negative_indices.obj");
    ASSERT_TRUE(cube.intook) << cube.error;
    EXPECT_EQ(cube.result.report.vertices, 8);
    EXPECT_EQ(cube.result.report.triangles, 12);
    EXPECT_EQ(cube.result.report.genus, 0);
    EXPECT_NEAR(cube.result.report.volume, 8.0, 1e-9);
    EXPECT_FALSE(sky::checkDesignable(cube.result.report).has_value());
  }
  {  // UTF-16 big-endian text: decoded, a closed unit box
    Outcome box = run("bad/assimp/OBJ/box_UTF16BE.obj");
    ASSERT_TRUE(box.intook) << box.error;
    EXPECT_TRUE(box.result.report.closed);
    EXPECT_NEAR(box.result.report.volume, 1.0, 1e-9);
  }
  {  // reads, but non-manifold: the shared face written twice leaves three edges of three faces
    Outcome joined = run("bad/trimesh/joined_tetrahedra.obj");
    ASSERT_TRUE(joined.intook) << joined.error;
    EXPECT_EQ(joined.result.report.nonManifoldEdges, 3);
    EXPECT_EQ(joined.result.report.nonManifoldVertices, 0);
    EXPECT_EQ(joined.result.report.duplicateFacesDropped, 1);
    auto refusal = sky::checkDesignable(joined.result.report);
    ASSERT_TRUE(refusal.has_value());
    EXPECT_EQ(refusal->kind, sky::Error::Kind::CannotBuild);
    EXPECT_NE(refusal->message.find("non-manifold"), std::string::npos);
  }
  {  // open box: one hole of 8 edges, still designable (the cut removes the hole)
    Outcome box = run("bad/odedstein-meshes/cube_no_bottom.obj");
    ASSERT_TRUE(box.intook) << box.error;
    EXPECT_EQ(box.result.report.boundaryLoops, 1);
    EXPECT_EQ(box.result.report.boundaryEdges, 8);
    EXPECT_FALSE(box.result.report.closed);
    EXPECT_FALSE(sky::checkDesignable(box.result.report).has_value());
  }
  {  // the scanned bunny is open in its base
    Outcome bunny = run("bad/common-3d-test-models/stanford-bunny.obj");
    ASSERT_TRUE(bunny.intook) << bunny.error;
    EXPECT_FALSE(bunny.result.report.closed);
    EXPECT_GE(bunny.result.report.boundaryLoops, 1);
    EXPECT_TRUE(bunny.result.report.manifold);
  }
  {  // the Duck's node matrix scales it by 0.01: its size is in the manifest
    Outcome duck = run("good/trimesh/Duck.glb");
    ASSERT_TRUE(duck.intook) << duck.error;
    const sky::Vec3 size = duck.result.report.box.extent();
    EXPECT_NEAR(size.x(), 1.6548, 1e-3);
    EXPECT_NEAR(size.y(), 1.5404, 1e-3);
    EXPECT_NEAR(size.z(), 1.1525, 1e-3);
    EXPECT_EQ(duck.result.report.upGuess, "+y");
  }
  {  // quad torus knot: genus 1
    Outcome knot = run("good/trimesh/quadknot.obj");
    ASSERT_TRUE(knot.intook) << knot.error;
    EXPECT_EQ(knot.result.report.genus, 1);
  }
}

// The up-axis guess on meshes whose orientation the manifest states (a guess: reported, not enforced
// beyond these clear cases).
TEST(Testdata, UpGuess) {
  SKY_REQUIRE_TESTDATA();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"good/odedstein-meshes/spot.obj", "+y"},
      {"good/odedstein-meshes/penguin.obj", "+y"},
      {"good/odedstein-meshes/koala.obj", "+y"},
      {"good/trimesh/capsule.obj", "+z"},  // no flat base: its round ends stand a little steadier than its sides
      {"bad/common-3d-test-models/stanford-bunny.obj", "+y"},
  };
  for (const auto& [file, up] : cases) {
    Outcome outcome = run(file);
    ASSERT_TRUE(outcome.intook) << file << ": " << outcome.error;
    EXPECT_EQ(outcome.result.report.upGuess, up) << file;
    // The shape decided these, not the format's habit.
    bool fromShape = false;
    for (const std::string& warning : outcome.result.report.warnings)
      fromShape = fromShape || warning.find("from how the model stands") != std::string::npos;
    EXPECT_TRUE(fromShape) << file;
  }
}

// Not a timing assertion: the figure is printed for the record (bench/ holds the benchmarks).
TEST(Testdata, KoalaReadAndIntakeTime) {
  SKY_REQUIRE_TESTDATA();
  const std::string path = skytest::testdataPath("good/odedstein-meshes/koala.obj");
  auto bytes = skytest::readFile(path);
  ASSERT_TRUE(bytes.has_value());
  const auto start = std::chrono::steady_clock::now();
  auto raw = sky::readModel(path, *bytes);
  ASSERT_TRUE(raw.ok()) << raw.error().message;
  const auto read = std::chrono::steady_clock::now();
  auto result = sky::intake(raw.value());
  ASSERT_TRUE(result.ok()) << result.error().message;
  const auto done = std::chrono::steady_clock::now();
  auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
  std::cout << "koala.obj: read " << ms(start, read) << " ms, intake " << ms(read, done) << " ms, "
            << result->report.triangles << " triangles\n";
  EXPECT_EQ(result->report.triangles, 99994);
}

}  // namespace
