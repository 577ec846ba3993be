#pragma once
// The run API: what every front end (the CLI, `umbra serve`, the Python module, an MPI rank) calls,
// so none of them re-implements a step of it. Load a scenario (scenario.hpp), then
//   - solve_instant: one instant of one spacecraft (snapshot, render, the run's worst step);
//   - compare_instant: both algorithms at one instant, checked against each other;
//   - StepRunner (simulation.hpp): the steps of a run as a stream of StepStates, cancellable,
//     with progress, in bounded memory; RunSummary (run_summary.hpp) accumulates its statistics;
//   - run_to_files: a whole run into the files `umbra run` writes (RunFiles), resumable.

#include "umbra/scenario/compare.hpp"
#include "umbra/scenario/run_files.hpp"
#include "umbra/scenario/run_summary.hpp"
#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/simulation.hpp"

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace umbra {

struct WorkEstimate;  // cost.hpp
namespace internal {
struct CraftFigures;
}

/// An instant of the run as a user writes it: ISO-8601 UTC ("2026-03-20T06:00:00Z") or seconds
/// since the scenario's epoch ("600", "600s", "90.5"). Empty: none (the run's start). `what`
/// names the input in errors ("--at", "inputs.at"). Throws InputError for text that is neither,
/// for an instant outside the run's span (naming the span), and for any instant at all when the
/// Sun is fixed (such a scenario has no time).
std::optional<Epoch> parse_instant(std::string_view text, const Scenario& scenario, const std::string& what = "--at");

/// The solver factory run_simulation / StepRunner take, for `method` and the scenario's settings.
SolverFactory solver_factory(const Scenario& scenario, SolverMethod method);

/// One instant of one spacecraft, solved.
struct Instant {
  /// Where everything is (steering replayed as a run has it), and the power of the panels with an
  /// electrical layout, the thermal ones at their equilibrium temperature (evaluate_instant_power,
  /// panel_power.hpp).
  StepState state;
  Illumination illumination;  ///< complete: the Earth's penumbra applied
  SolverMethod method = SolverMethod::raytrace;
};

struct InstantRequest {
  size_t spacecraft = 0;
  std::optional<Epoch> at;             ///< none: the scenario's start
  std::optional<long long> step;       ///< instead of `at`: step k of the run
  std::optional<SolverMethod> method;  ///< none: the scenario's solver.method
  bool cells = true;                   ///< per-cell lit fractions (solved anyway for the power, but kept only when asked)
  bool faces = false;                  ///< every receiver's lit area (Illumination::faces)
};

/// Solves one instant. Throws InputError for a spacecraft index or step out of range, and for a
/// request beyond the limits (check_limits, cost.hpp).
Instant solve_instant(const Scenario& scenario, const InstantRequest& request);

/// solve_instant for many requests on one scenario (a client sweeping times through the service):
/// the solvers (the BVH, the silhouette set-up) are built once per spacecraft and method and kept
/// in a pool, so only the first request pays the set-up. Thread-safe: concurrent calls take
/// separate solvers from the pool; results equal solve_instant's.
class InstantSolver {
 public:
  explicit InstantSolver(std::shared_ptr<const Scenario> scenario);
  ~InstantSolver();
  InstantSolver(const InstantSolver&) = delete;
  InstantSolver& operator=(const InstantSolver&) = delete;

  const Scenario& scenario() const { return *scenario_; }
  Instant solve(const InstantRequest& request) const;
  /// estimate_instant (cost.hpp) of a request, from figures of the spacecraft worked out at its
  /// first request and kept (a front end bounds a request by it before solving). Like
  /// estimate_instant it places the instant when that tightens the bound (ray-traced cells).
  WorkEstimate estimate(const InstantRequest& request) const;

 private:
  struct Pool;
  std::shared_ptr<const internal::CraftFigures> figures(size_t spacecraft) const;
  std::shared_ptr<const Scenario> scenario_;
  std::unique_ptr<Pool> pool_;
};

/// Both algorithms at one instant with k x k rays per cell (0: the scenario's samples_per_cell),
/// every receiver at the scenario's solver.face_samples_per_m2, the SRP at the step's flux.
/// Throws InputError for a k outside 1 ... Limits::kMaxSamplesPerCell and for a comparison beyond
/// the limits' totals (check_limits, cost.hpp).
struct InstantComparison {
  StepState state;
  Comparison comparison;
  int samples_per_cell = 1;
  double face_samples_per_m2 = 0;
};
InstantComparison compare_instant(const Scenario& scenario, size_t spacecraft, const std::optional<Epoch>& at,
                                  int samples_per_cell = 0);

/// What a run's files need from the solvers (every front end that prints a run's rows uses these):
/// per-cell results where a panel has an electrical layout, every receiver's lit area (faces.csv,
/// srp.csv), each string's operating point with `strings`.
RunOptions run_options(const Scenario& scenario, bool strings = false);

/// A whole run into `out_dir`, as `umbra run` makes it.
struct RunRequest {
  std::optional<SolverMethod> method;  ///< none: the scenario's solver.method
  std::filesystem::path out_dir;
  bool resume = false;                        ///< continue the partial files in out_dir (same run_fingerprint())
  bool strings = false;                       ///< also strings.csv
  TableOptions tables;                        ///< which columns, CSV or NetCDF (check_table_options)
  const std::atomic<bool>* cancel = nullptr;  ///< checked between batches
  std::function<void(long long done, long long total)> progress;
};

struct RunResult {
  SolverMethod method = SolverMethod::raytrace;
  long long first_step = 0;  ///< where this run started (resume)
  long long steps_done = 0;  ///< == steps_total unless cancelled
  long long steps_total = 0;
  double solve_seconds = 0;
  bool complete() const { return steps_done >= steps_total; }
  /// Complete runs only: summary.json's text, its figures, and the worst-shadowed step.
  std::string summary_json;
  std::vector<SpacecraftSummary> summary;
  WorstStep worst;
};

/// Runs the scenario into the files of RunFiles. An interrupted run (cancel) leaves the partial
/// files flushed for a later resume and returns with complete() false. Throws InputError /
/// OutputError as RunFiles does.
RunResult run_to_files(const Scenario& scenario, const RunRequest& request);

}  // namespace umbra
