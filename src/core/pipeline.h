// The whole job, read top-down: bytes → intake → working resolution → cut → ring → fairing → physics (size)
// → developable pieces → physics on the paper actually built → pattern → files.
// In: a model's bytes and DesignParams. Out: a Design holding every stage's result with its measures, the
// report and the output files. The Pipeline caches each stage with the parameters it was made from and re-runs
// only what a change invalidates; it reports progress and honours cancellation between and inside stages.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/io/read.h"
#include "core/params.h"
#include "core/layout.h"
#include "core/physics.h"
#include "core/strips.h"
#include "core/result.h"

namespace sky {

struct StageTiming {
  std::string stage;
  double milliseconds = 0;
  bool cached = false;  // reused from the previous run
};

struct Design {
  std::string modelName;
  DesignParams params;
  IntakeResult intake;
  std::string upAxis;  // the axis used (the guess when params said auto)
  PrepareResult prepared;
  CutResult cut;
  RingResult ring;
  FairingResult fairing;
  Flight flight;  // of the optimized surface: it fixes the final size
  StripsResult pieces;  // at the final size (metres)
  Flight builtFlight;   // again, on the paper actually built, at the same size
  Pattern pattern;
  std::vector<StageTiming> timings;
  std::vector<std::string> warnings;
};

// Called between and inside stages with the stage's name and the fraction of the whole job done;
// returning false cancels the run (it then ends with an Error of kind Cancelled).
using ProgressCallback = std::function<bool(const std::string& stage, double fraction)>;

class Pipeline {
 public:
  // A new model: every cached stage is dropped.
  void setModel(std::string name, std::vector<std::uint8_t> bytes, SidecarLoader sidecars = {});
  bool hasModel() const { return !bytes_.empty() || !name_.empty(); }
  // Runs (or reuses) every stage for these parameters.
  Result<std::shared_ptr<const Design>> run(const DesignParams& params, const ProgressCallback& progress = {});

 private:
  template <class T>
  struct Cached {
    std::string key;
    std::shared_ptr<const T> value;
  };
  std::string name_;
  std::vector<std::uint8_t> bytes_;
  SidecarLoader sidecars_;
  Cached<RawModel> raw_;
  Cached<IntakeResult> intake_;
  Cached<PrepareResult> prepared_;
  Cached<CutResult> cut_;
  Cached<RingResult> ring_;
  Cached<FairingResult> fairing_;
  Cached<Flight> flight_;
  Cached<StripsResult> pieces_;
  Cached<Flight> builtFlight_;
  Cached<Pattern> sheets_;   // packed sheets: depend on the sheet, the tabs and the print mode
  Cached<Pattern> pattern_;  // the sheets with their pages: a new page size re-runs only this
};

// report.json: input summary, cut and ring, shape measures before/after, physics, timings (DESIGN.md).
nlohmann::json reportJson(const Design& design);

struct OutputFile {
  std::string name;  // "report.json", "optimized.obj", ...
  std::vector<std::uint8_t> bytes;
};
// Every output file of DESIGN.md that the design has reached, lengths in mm at the final size.
Result<std::vector<OutputFile>> designFiles(const Design& design);
// The names designFiles would write, in its order, without making any of them ("sheet-1.svg" … per sheet).
std::vector<std::string> designFileNames(const Design& design);
// One file of designFiles by name, made only now: an app renders the PDF when it is downloaded, not on
// every parameter change. Error: a name that is not one of designFileNames.
Result<OutputFile> designFile(const Design& design, const std::string& name);

}  // namespace sky
