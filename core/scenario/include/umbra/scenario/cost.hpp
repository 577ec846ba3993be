#pragma once
// What a request or a run will cost, known before it is done: the work (cells, rays, receiver
// samples, steps), the peak working memory and the size of what it returns or writes. Every
// library function that does the work checks its estimate against the totals of Limits
// (check_limits): solve_instant, InstantSolver::solve, compare_instant, StepRunner (and so
// run_to_files), and the render's StepRenderer (tools/output). A front end calls the estimate for its own bounds
// (the service's request memory and job output) and never re-checks a limit.
//
// The figures are upper bounds, close where the format allows: see each function.

#include "umbra/scenario/run.hpp"
#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/simulation.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace umbra {

/// What one request or run will do, before it does it. The work figures are those of one solve:
/// one instant of the spacecraft asked, or one step of a run over all its spacecraft; `steps`
/// says how many solves.
struct WorkEstimate {
  long long cells = 0;         ///< panel cells over all panels (of every spacecraft asked)
  long long panel_rays = 0;    ///< ray tracing: cells x k^2 x sun-disk directions; 0 for the projection
  long long face_samples = 0;  ///< ray tracing with faces: receiver samples x sun-disk directions
  long long steps = 1;
  std::uint64_t memory_bytes = 0;  ///< peak working memory of the solve(s): cell arrays, solvers, batches
  std::uint64_t output_bytes = 0;  ///< what is returned or written: the JSON document, the CSV files

  // How the figures were made, for the per-panel and per-cell limits and for messages.
  std::string source;               ///< the scenario (Scenario::source)
  int panels = 0;                   ///< panels solved (over the spacecraft asked)
  int samples_per_cell = 0;         ///< k of the ray tracer; 0 when nothing is ray traced
  int sun_disk_directions = 1;      ///< solves per step over the solar disk (1: a point Sun)
  long long largest_panel_cells = 0;
  bool cells_asked = false;         ///< per-cell results are computed (and held, for one solve)
};

/// One instant (solve_instant, InstantSolver::solve, a render's solve). output_bytes bounds the
/// size of snapshot_to_json(...).dump(2) with cells when request.cells (and faces when
/// request.faces). A cell's number takes 3 characters ("1.0") when it is whole and up to 22 for
/// an exact fraction; the ray tracer's cells can only be m / k^2 (times the Earth's sunlit
/// fraction), so for it the bound is their widest number (and the instant is placed to know the
/// sunlit fraction), while the projection's and the solar disk's could all be 22 wide although
/// few are (so the bound is up to 2.5 x the size of a mostly unshadowed panel's). Throws
/// InputError for a spacecraft or step outside the scenario, as solve_instant does.
WorkEstimate estimate_instant(const Scenario& scenario, const InstantRequest& request);
/// The same for an instant already placed (`state`, as solve_instant places it).
WorkEstimate estimate_instant(const Scenario& scenario, const InstantRequest& request, const StepState& state);

/// compare_instant: both solvers with cells and faces, k x k rays per cell (0: the scenario's
/// samples_per_cell). output_bytes bounds instant_comparison_to_json(...).dump(2).
WorkEstimate estimate_compare(const Scenario& scenario, size_t spacecraft, int samples_per_cell);

/// A run with `options` (as run_options() makes them, with options.method the solver), from
/// options.first_step to the end: per-step work, and output_bytes the CSV files' bytes still to
/// write (timeseries.csv, faces.csv, srp.csv, and strings.csv with options.power_strings; with
/// the headers when first_step is 0). Every field's width is bounded by what its format can print
/// for its range (names and areas exactly), so the bound is within 2 x of the files' size.
WorkEstimate estimate_run(const Scenario& scenario, const RunOptions& options);

/// Throws InputError naming the scenario, the figure and the limit of Limits it exceeds, e.g.
/// "demo.json: compare asks for 7.0e10 rays (4.3e9 cells over 16 panels x 16^2 samples per cell);
/// the limit is 4.3e9 (Limits::kMaxRaysPerSolve)". `what` names the request: "snapshot",
/// "compare", "the run", "render".
void check_limits(const WorkEstimate& estimate, std::string_view what);

/// The ray tracer's receiver samples in one solve of `spacecraft` at `samples_per_m2` (every body
/// face group's triangles and both sides of every panel, triangle_subdivisions() each).
long long receiver_samples(const Spacecraft& spacecraft, double samples_per_m2);

}  // namespace umbra
