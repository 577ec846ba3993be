#pragma once
// What a complete run writes besides run_to_files' CSVs and summary.json, the same for `umbra run`
// and the service's run process: the shadow masks at the worst-shadowed step (masks/<panel>.png,
// .exr and masks/step.json), the curves (curves/*.png by tools/plot/curves.py) and, when asked
// for, report.html.

#include "umbra/scenario/run.hpp"

#include <filesystem>
#include <iosfwd>

namespace umbra {

struct RunOutputs {
  size_t mask_count = 0;  ///< panels with a mask (0: no sunlit step had a shadow worth showing)
  bool curves = false;    ///< curves/*.png drawn (needs python3-matplotlib)
  bool report = false;    ///< report.html written
};

/// Writes them into `dir` after `result` (complete) came from run_to_files(scenario, …) there.
/// Non-fatal problems (no matplotlib) go to `warnings` as lines. Throws OutputError.
RunOutputs write_run_outputs(const Scenario& scenario, const RunResult& result, const std::filesystem::path& dir,
                             bool report, std::ostream& warnings);

}  // namespace umbra
