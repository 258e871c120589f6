// The skylantern command-line tool: `info` (what a model file holds), `design` (the whole pipeline to files),
// `sample` (the generated sample shapes). The same program runs natively and as WebAssembly under node.
// Exit codes (DESIGN.md): 0 done, 2 bad arguments, 3 input unreadable or invalid, 4 valid input that cannot
// become a lantern; on 2, 3 and 4 one line on stderr starting "error: ".
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <optional>

#include "core/export/obj.h"
#include "core/intake.h"
#include "core/io/read.h"
#include "core/memory.h"
#include "core/params.h"
#include "core/pipeline.h"
#include "core/samples.h"

namespace fs = std::filesystem;

namespace {

enum Exit { Done = 0, BadArguments = 2, InvalidInput = 3, CannotBuild = 4 };

int fail(int code, const std::string& message) {
  std::string line = message;
  for (char& c : line)
    if (c == '\n') c = ' ';
  std::fprintf(stderr, "error: %s\n", line.c_str());
  return code;
}

int exitCodeOf(const sky::Error& error) {
  switch (error.kind) {
    case sky::Error::Kind::BadArgument: return BadArguments;
    case sky::Error::Kind::InvalidInput: return InvalidInput;
    default: return CannotBuild;
  }
}

std::optional<std::vector<std::uint8_t>> readBytes(const fs::path& path) {
  std::error_code error;
  if (!fs::is_regular_file(path, error)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Companion files (a glTF's .bin) are looked up next to the model, never outside its folder.
sky::SidecarLoader sidecarsNextTo(const fs::path& model) {
  fs::path folder = model.parent_path();
  return [folder](const std::string& uri) -> std::optional<std::vector<std::uint8_t>> {
    auto relative = sky::sidecarPath(uri);
    if (!relative) return std::nullopt;
    return readBytes(folder / *relative);
  };
}

// Reads INPUT, or explains why not.
std::optional<int> loadInput(const std::string& input, std::vector<std::uint8_t>& bytes) {
  std::error_code error;
  if (!fs::exists(input, error)) return fail(InvalidInput, "cannot open '" + input + "': no such file; check the path");
  if (fs::is_directory(input, error)) return fail(InvalidInput, "'" + input + "' is a folder; give a model file (.obj, .gltf, .glb, .stl, .ply, .off)");
  auto size = fs::file_size(input, error);
  // Checked before reading: a file over the limit is never loaded into memory.
  if (!error && size > sky::kMaximumModelBytes)
    return fail(InvalidInput, sky::tooManyBytesMessage("'" + input + "'", size));
  auto read = readBytes(input);
  if (!read) return fail(InvalidInput, "cannot read '" + input + "'; check that the file exists and is readable");
  bytes = std::move(*read);
  return std::nullopt;
}

void printInfo(const sky::IntakeReport& report, const std::string& name) {
  nlohmann::json j = sky::toJson(report);
  std::printf("%s (%s)\n", name.c_str(), report.format.c_str());
  std::printf("  vertices %d (file %d), triangles %d (file %d polygons)\n", report.vertices, report.fileVertices,
              report.triangles, report.filePolygons);
  std::printf("  components %d, boundary loops %d (%d edges), non-manifold edges %d, vertices %d\n", report.components,
              report.boundaryLoops, report.boundaryEdges, report.nonManifoldEdges, report.nonManifoldVertices);
  std::printf("  closed %s, manifold %s, genus %s\n", report.closed ? "yes" : "no", report.manifold ? "yes" : "no",
              report.genus >= 0 ? std::to_string(report.genus).c_str() : "n/a");
  sky::Vec3 e = report.box.extent();
  std::printf("  size %.6g x %.6g x %.6g, up axis (guess) %s\n", e.x(), e.y(), e.z(), report.upGuess.c_str());
  for (const std::string& warning : report.warnings) std::printf("  note: %s\n", warning.c_str());
}

int runInfo(const std::string& input, bool json) {
  std::vector<std::uint8_t> bytes;
  if (auto code = loadInput(input, bytes)) return *code;
  std::string name = fs::path(input).filename().string();
  auto raw = sky::readModel(name, bytes, sidecarsNextTo(input));
  if (!raw) return fail(exitCodeOf(raw.error()), raw.error().message);
  sky::IntakeParams params;
  params.keepLargestComponent = false;  // info reports the file as it is
  auto result = sky::intake(*raw, params);
  if (!result) return fail(exitCodeOf(result.error()), result.error().message);
  // `design` keeps the largest part: say what it will count there, so the two never disagree unexplained.
  std::optional<sky::IntakeReport> kept;
  if (result->report.components > 1) {
    params.keepLargestComponent = true;
    auto largest = sky::intake(*raw, params);
    if (largest) kept = largest->report;
  }
  if (json) {
    nlohmann::json j = sky::toJson(result->report);
    if (kept) j["design_keeps"] = sky::toJson(*kept);
    j["file"] = name;
    std::printf("%s\n", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  } else {
    printInfo(result->report, name);
    if (kept)
      std::printf("  design keeps the largest part: triangles %d, boundary loops %d, non-manifold edges %d, vertices %d\n",
                  kept->triangles, kept->boundaryLoops, kept->nonManifoldEdges, kept->nonManifoldVertices);
  }
  return Done;
}

int runSample(const std::string& name, const std::string& out, bool list) {
  if (list || name.empty()) {
    for (const std::string& sample : sky::sampleNames()) std::printf("%s\n", sample.c_str());
    return Done;
  }
  auto mesh = sky::sampleMesh(name);
  if (!mesh) return fail(BadArguments, mesh.error().message);
  std::string text = sky::writeObj(*mesh, name);
  if (out.empty() || out == "-") {
    std::fwrite(text.data(), 1, text.size(), stdout);
    return Done;
  }
  std::ofstream file(out, std::ios::binary);
  if (!(file << text)) return fail(InvalidInput, "cannot write '" + out + "'; check the folder exists and is writable");
  return Done;
}

int runDesign(const std::string& input, const std::string& outDir, const sky::DesignParams& params, bool quiet) {
  std::vector<std::uint8_t> bytes;
  if (auto code = loadInput(input, bytes)) return *code;
  std::error_code error;
  fs::create_directories(outDir, error);
  if (error || !fs::is_directory(outDir))
    return fail(BadArguments, "cannot create the output folder '" + outDir + "': " + error.message());
  sky::Pipeline pipeline;
  pipeline.setModel(fs::path(input).filename().string(), std::move(bytes), sidecarsNextTo(input));
  auto design = pipeline.run(params);
  if (!design) return fail(exitCodeOf(design.error()), design.error().message);
  auto files = sky::designFiles(**design);
  if (!files) return fail(exitCodeOf(files.error()), files.error().message);
  for (const sky::OutputFile& file : *files) {
    std::ofstream out(fs::path(outDir) / file.name, std::ios::binary);
    out.write(reinterpret_cast<const char*>(file.bytes.data()), static_cast<std::streamsize>(file.bytes.size()));
    if (!out) return fail(CannotBuild, "cannot write '" + (fs::path(outDir) / file.name).string() + "'; is the disk full?");
  }
  if (!quiet) {
    const sky::Design& d = **design;
    // A half percent as the cut's notes give it (the search rounds to half percents).
    const double cutPercent = d.cut.heightFraction * 100;
    const bool whole = std::abs(cutPercent - std::round(cutPercent)) < 1e-6;
    std::printf("%s: cut at %.*f%%%s, ring diameter %.0f mm\n", d.modelName.c_str(), whole ? 0 : 1, cutPercent,
                d.cut.automatic ? " (auto)" : "", 2 * d.ring.radius * d.flight.scale * 1000);
    std::printf("%s\n", d.flight.verdict.c_str());
    for (const std::string& warning : d.warnings) std::printf("note: %s\n", warning.c_str());
    // The pieces stage's own notes (a piece budget it could not meet, parts kept as the model's triangles)
    // are in report.json's approximation; a person reading the terminal needs them as much.
    for (const std::string& note : d.pieces.notes) std::printf("note: %s\n", note.c_str());
    std::printf("wrote %zu files to %s\n", files->size(), outDir.c_str());
  }
  return Done;
}

}  // namespace

int main(int argc, char** argv) {
  sky::keepFreedMemory();  // a design runs several stages, each freeing what the next allocates again
  CLI::App app{"skylantern — turn a 3D model into a paper sky lantern that flies (Lin et al. 2014)", "skylantern"};
  app.set_version_flag("--version", std::string("skylantern ") + SKY_VERSION);
  app.require_subcommand(1, 1);
  app.failure_message(CLI::FailureMessage::simple);

  std::string input, outDir;
  bool json = false, quiet = false, list = false;
  auto* info = app.add_subcommand("info", "Read a model and print what it holds (counts, closed, manifold, genus, up axis)");
  info->add_option("INPUT", input, "Model file: .obj .gltf .glb .stl .ply .off")->required();
  info->add_flag("--json", json, "Print the report as JSON");

  auto* design = app.add_subcommand("design", "Design a lantern from a model and write report.json, patterns and meshes into DIR");
  design->add_option("INPUT", input, "Model file: .obj .gltf .glb .stl .ply .off")->required();
  design->add_option("--out", outDir, "Output folder (created if missing)")->required();
  design->add_flag("--quiet", quiet, "Print nothing on success");
  std::map<std::string, std::string> values;
  for (const sky::ParamInfo& param : sky::paramTable())
    design->add_option("--" + param.cliName, values[param.cliName], param.help)->type_name(param.valueName);

  std::string sampleName, sampleOut;
  auto* sample = app.add_subcommand("sample", "Write a generated sample shape as OBJ (" + [] {
    std::string names;
    for (const std::string& n : sky::sampleNames()) names += (names.empty() ? "" : ", ") + n;
    return names;
  }() + ")");
  sample->add_option("NAME", sampleName, "Sample name");
  sample->add_option("--out", sampleOut, "Output file (default: standard output)");
  sample->add_flag("--list", list, "List the sample names");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    std::cout << app.help();
    return Done;
  } catch (const CLI::CallForAllHelp& e) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return Done;
  } catch (const CLI::CallForVersion& e) {
    std::cout << e.what() << "\n";
    return Done;
  } catch (const CLI::ParseError& e) {
    std::string message = e.what();
    if (argc < 2) message = "no command given; use one of info, design, sample (see skylantern --help)";
    return fail(BadArguments, message + " (see skylantern --help)");
  }

  if (*info) return runInfo(input, json);
  if (*sample) return runSample(sampleName, sampleOut, list);
  sky::DesignParams params;
  // The preset first: the other options then edit it.
  if (!values["preset"].empty())
    if (auto error = sky::setParam(params, "preset", values["preset"])) return fail(BadArguments, error->message);
  for (const sky::ParamInfo& param : sky::paramTable()) {
    if (param.cliName == "preset" || values[param.cliName].empty()) continue;
    if (auto error = sky::setParam(params, param.cliName, values[param.cliName])) return fail(BadArguments, error->message);
  }
  return runDesign(input, outDir, params, quiet);
}
