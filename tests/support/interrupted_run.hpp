#pragma once
// A run to files that the tests of resume stop after its first batch. Header-only: the tests that
// include it link umbra::scenario.

#include "umbra/scenario/run.hpp"

#include <atomic>
#include <filesystem>

namespace umbra::test {

/// run_to_files of `request` into `out` (resumed with `resume`); with `interrupt`, cancelled after
/// its first batch (the progress callback raises the flag the run checks between batches), as
/// Ctrl-C would.
inline RunResult run_maybe_interrupted(const Scenario& scenario, const std::filesystem::path& out, bool resume,
                                       bool interrupt, RunRequest request = {}) {
  request.out_dir = out;
  request.resume = resume;
  std::atomic<bool> cancel{false};
  request.cancel = &cancel;
  if (interrupt) request.progress = [&cancel](long long, long long) { cancel = true; };
  return run_to_files(scenario, request);
}

}  // namespace umbra::test
