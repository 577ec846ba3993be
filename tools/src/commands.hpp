#pragma once
// The subcommands of `umbra`, one function each (tools/src/<name>_command.cpp; render's in
// render_command.hpp), and what they share: the scenario argument, the stop signals. cli.cpp binds their arguments to the command line
// with CLI11 and calls them; they load, call the library and format.

#include "render_command.hpp"
#include "umbra/scenario/scenario.hpp"
#include "umbra/serve/serve.hpp"

#include <atomic>
#include <iosfwd>
#include <string>

#include <signal.h>

namespace umbra::cli {

/// The scenario and solver arguments most subcommands take.
struct CommonOptions {
  std::string scenario_file;  ///< empty: the embedded default
  std::string method;         ///< empty: the scenario's solver.method
};

/// The scenario file (or the embedded default when `file` is empty), its warnings printed on `err`.
Scenario load(const std::string& file, std::ostream& err);
/// `method` ("raytrace", "projection", already checked by CLI11), or the scenario's when empty.
SolverMethod method_for(const std::string& method, const Scenario& scenario);

/// The flag Ctrl-C (SIGINT) and SIGTERM set while a StopSignals is alive: a run checks it between
/// batches of steps, a render between frames.
const std::atomic<bool>* stop_flag();

/// Installs the SIGINT/SIGTERM handlers that set stop_flag() for its lifetime (clearing the flag)
/// and restores the previous ones.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

/// `umbra snapshot`: one instant solved, printed as JSON (and shadow masks written with `masks_dir`).
struct SnapshotArgs {
  CommonOptions common;
  std::string at;
  std::string spacecraft;
  bool cells = false;
  bool faces = false;
  std::string masks_dir;
};
int snapshot_command(const SnapshotArgs& args, std::ostream& out, std::ostream& err);

/// `umbra run`: the time series into `out_dir` (over the ranks of an MPI job when there is one),
/// the masks, curves and report after, and the summary table on `out`. Ctrl-C stops it with
/// kExitInterrupted, the rows so far kept for --resume.
struct RunArgs {
  CommonOptions common;
  std::string out_dir = "umbra-out";
  bool quiet = false;
  bool resume = false;
  bool report = false;
  bool strings = false;
  bool no_curves = false;
  std::string columns;         ///< --columns a,b,c: only these (and the time and name) columns; empty: all
  std::string format = "csv";  ///< --format: csv or netcdf (kTableFormatNames)
};
int run_command(const RunArgs& args, std::ostream& out, std::ostream& err);

/// `umbra plot`: the curves and (report) report.html of a complete run's output folder, without
/// solving it again; the scenario is the one summary.json names, or `scenario_file`.
struct PlotArgs {
  std::string out_dir;
  std::string scenario_file;
  bool report = false;
};
int plot_command(const PlotArgs& args, std::ostream& out, std::ostream& err);

/// `umbra compare`: both solvers at one instant, as a table or JSON; kExitDisagree beyond the bound.
struct CompareArgs {
  CommonOptions common;
  std::string at;
  std::string spacecraft;
  int samples = 0;  ///< k; 0: the scenario's samples_per_cell
  bool json = false;
};
int compare_command(const CompareArgs& args, std::ostream& out, std::ostream& err);

/// `umbra scenario`: the embedded default scenario printed, or a file checked and summarised.
struct ScenarioArgs {
  bool print_default = false;
  std::string check_file;
};
int scenario_command(const ScenarioArgs& args, std::ostream& out, std::ostream& err);

/// `umbra serve`: the service until SIGTERM. `threads` (--threads) stands in for --workers.
struct ServeArgs {
  serve::ServeOptions options;  ///< bound by serve::add_serve_options
};
int serve_command(const ServeArgs& args, int threads, std::ostream& out, std::ostream& err);

}  // namespace umbra::cli
