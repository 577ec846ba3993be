#pragma once
// The processes of the service and their execution requests: the body of
// POST /processes/{id}/execution ({"inputs": {...}}) validated into an Execution, and the code
// that executes one, through the same library calls and output formats as the CLI subcommand of
// the same name, so the bytes are the CLI's.

#include "umbra/scenario/run.hpp"

#include <nlohmann/json_fwd.hpp>

#include <atomic>
#include <filesystem>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace umbra::serve {

enum class Process { snapshot, compare, render, run, srp_table };
std::optional<Process> parse_process(std::string_view id);
std::string_view to_string(Process p);
const std::vector<Process>& all_processes();
/// run and srp-table: jobs only (Prefer: respond-async is implied).
bool asynchronous_only(Process p);
/// The OGC process description of `p` (title, description, inputs, outputs, jobControlOptions).
nlohmann::json process_description(Process p);

/// Parsed scenarios with their solvers, most recently used first, keyed by the scenario's
/// canonical JSON text: a client sweeping times over one scenario pays its parse and its BVH once.
class ScenarioCache {
 public:
  explicit ScenarioCache(size_t capacity = 8) : capacity_(capacity) {}
  /// The cached solver for `text`, or the one `parse` makes (which may throw: nothing is cached).
  std::shared_ptr<const InstantSolver> get(const std::string& text,
                                           const std::function<std::shared_ptr<const Scenario>()>& parse);
  size_t size() const;

 private:
  size_t capacity_;
  mutable std::mutex mutex_;
  std::list<std::pair<std::string, std::shared_ptr<const InstantSolver>>> order_;
  std::unordered_map<std::string_view, decltype(order_)::iterator> index_;
};

/// A validated execution request.
struct Execution {
  Process process = Process::snapshot;
  std::shared_ptr<const InstantSolver> solver;  ///< the scenario (and, for snapshots, its solvers)
  size_t spacecraft = 0;
  std::optional<Epoch> at;
  std::optional<SolverMethod> method;
  bool cells = false;              ///< snapshot
  bool faces = false;              ///< snapshot: every receiver and the SRP
  int samples = 0;                 ///< compare: rays per cell (0: the scenario's); render: per pixel
  std::string view = "iso";        ///< render
  int width = 1024, height = 768;  ///< render
  bool strings = false;            ///< run: also strings.csv
  bool report = false;             ///< run: also report.html
  double step_deg = 5.0;           ///< srp-table: the grid step
  bool spad = false;               ///< srp-table: also srp_table.spad (format "spad")

  const Scenario& scenario() const { return solver->scenario(); }
};

/// Validates `body` (JSON text) for `process`. Every error is an InputError: malformed JSON names
/// line and column, an unknown or wrong input names `inputs.KEY`, an invalid scenario keeps the
/// scenario's own key path (`scenario: panels[0].cells[1]: ...`). Files of the scenario go through
/// `files`.
Execution parse_execution(Process process, std::string_view body, ScenarioCache& cache, const FileResolver& files);

/// The result of a synchronous process: what the CLI prints (JSON) or writes (PNG).
struct InstantOutput {
  std::string content_type;
  std::string body;
  std::string file_name;  ///< as a job's result: result.json or view.png
};

/// snapshot, compare or render. `scratch` is a folder for the render's image file.
InstantOutput execute_instant(const Execution& e, const std::filesystem::path& scratch);

/// run, into `out_dir` as `umbra run --out out_dir` writes it (masks, curves and, when asked,
/// the report included); `resume` continues partial files left by an interrupted run.
RunResult execute_run(const Execution& e, const std::filesystem::path& out_dir, bool resume,
                      const std::atomic<bool>* cancel, const std::function<void(long long, long long)>& progress,
                      std::ostream& warnings);

/// srp-table, into `out_dir` as `umbra srp-table --out out_dir` writes it (srp_table_process.cpp);
/// false when cancelled, with nothing written.
bool execute_srp_table(const Execution& e, const std::filesystem::path& out_dir, const std::atomic<bool>* cancel,
                       const std::function<void(long long, long long)>& progress);

}  // namespace umbra::serve
