#pragma once
// What a complete run writes besides run_to_files' CSVs and summary.json, the same for `umbra run`
// and the service's run process: the shadow masks at the worst-shadowed step (masks/<panel>.png,
// .exr and masks/step.json), the curves (curves/*.png by tools/plot/curves.py) and, when asked
// for, report.html. The run's CSVs and summary.json are written before any of these, so a run
// stopped while drawing keeps its results and `umbra plot` draws the rest from the folder.

#include "umbra/scenario/run.hpp"

#include <atomic>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>

namespace umbra {

/// Which of them to draw.
struct RunOutputOptions {
  bool curves = true;                         ///< false: no curves/*.png (`umbra run --no-curves`)
  bool report = false;                        ///< also report.html
  const std::atomic<bool>* cancel = nullptr;  ///< checked before each drawing; set: stop there
  /// Called before each part is drawn, with what it draws ("drawing the masks of the worst-shadowed
  /// step", "drawing the curves", "writing the report"): a service job's status says it while the
  /// solve is done but the job is not. May be empty.
  std::function<void(const std::string&)> phase = {};
};

struct RunOutputs {
  size_t mask_count = 0;     ///< panels with a mask (0: no sunlit step had a shadow worth showing)
  bool curves = false;       ///< curves/*.png drawn (needs python3-matplotlib)
  bool report = false;       ///< report.html written
  bool interrupted = false;  ///< cancel was set: what was asked for and is not drawn is missing
};

/// Writes them into `dir` after `result` (complete) came from run_to_files(scenario, …) there.
/// Non-fatal problems (no matplotlib) go to `warnings` as lines. Throws OutputError.
RunOutputs write_run_outputs(const Scenario& scenario, const RunResult& result, const std::filesystem::path& dir,
                             const RunOutputOptions& options, std::ostream& warnings);

/// `umbra plot`: the curves and (options.report) report.html of the complete run of `scenario`
/// with `method` already in `dir`, without solving it again (the masks are kept as the run wrote
/// them; the worst step is read back from timeseries.csv). Throws InputError / OutputError.
RunOutputs redraw_run_outputs(const Scenario& scenario, SolverMethod method, const std::filesystem::path& dir,
                              const RunOutputOptions& options, std::ostream& warnings);

}  // namespace umbra
