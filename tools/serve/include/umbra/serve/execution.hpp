#pragma once
// The processes of the service and their execution requests: the body of
// POST /processes/{id}/execution ({"inputs": {...}, "outputs": {...}, "response": ...}) validated
// into an Execution, and the code that executes one, through the same library calls and output
// formats as the CLI subcommand of the same name, so the bytes are the CLI's.

#include "umbra/output/render.hpp"
#include "umbra/scenario/cost.hpp"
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
/// The OGC process description of `p` (title, description, inputs, outputs, jobControlOptions,
/// outputTransmission), from the tables of inputs and outputs below.
nlohmann::json process_description(Process p);

/// An output a process declares: its id (the key of the results document), the media type, and
/// the file of the job's folder that holds it (none: `files`, the listing of every file a run
/// wrote, made when it is asked for).
struct OutputSpec {
  std::string id;
  std::string title;
  std::string media_type;
  std::string file;
  std::string when;  ///< "" always; otherwise the condition, for the description
};
const std::vector<OutputSpec>& output_specs(Process p);
const OutputSpec* find_output(Process p, std::string_view id);

enum class Transmission { value, reference };

/// How the results go back (OGC 1.0 execute: "response" and "outputs"): raw (the default, the
/// output's own bytes) or a results document, and each output by value or as a link.
struct Delivery {
  bool document = false;
  /// The outputs asked for, in the order of the process's table; every output the execution
  /// produces when the request names none.
  std::vector<std::pair<std::string, Transmission>> outputs;
  nlohmann::json to_json() const;
  /// Throws std::exception for a document that is not one.
  static Delivery from_json(const nlohmann::json& j);
};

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
  /// The instant, spacecraft and method of snapshot, compare and render (compare and render use
  /// spacecraft and at; a run uses method), as the library takes them.
  InstantRequest instant;
  int samples = 0;                 ///< compare: rays per cell (0: the scenario's)
  RenderRequest render;            ///< render: the instant's, and the picture's view, size and samples
  bool strings = false;            ///< run: also strings.csv
  bool report = false;             ///< run: also report.html
  double step_deg = 5.0;           ///< srp-table: the grid step
  bool spad = false;               ///< srp-table: also srp_table.spad (format "spad")
  Delivery delivery;

  const Scenario& scenario() const { return solver->scenario(); }
};

/// Validates `body` (JSON text) for `process`. Every error is an InputError: malformed JSON names
/// line and column, an unknown or wrong input names `inputs.KEY`, an invalid scenario keeps the
/// scenario's own key path (`scenario: panels[0].cells[1]: ...`). An input may be given as a
/// qualified value ({"value": ..., "mediaType": ...}); the scenario also by reference to an
/// upload ({"href": "/files/ID"}). Files go through `files` (kind "scenario" for the scenario).
Execution parse_execution(Process process, std::string_view body, ScenarioCache& cache, const FileResolver& files);

/// The outputs `e` produces (a run's strings, srp and report only when they are written).
std::vector<std::string> produced_outputs(const Execution& e);

/// The result of a synchronous process: what the CLI prints (JSON) or writes (PNG).
struct InstantOutput {
  std::string content_type;
  std::string body;
  std::string output;  ///< its output id: result or image
};

/// What `e` will cost, from the library's estimates (umbra/scenario/cost.hpp) and before anything
/// is solved: a snapshot its solver's estimate, a compare estimate_compare, a render the solve it
/// draws (cells and every receiver), a run estimate_run of the whole run. The front end bounds
/// its own resources by it (--max-request-mb, --max-job-output-gb); the library's limits are
/// checked by the functions that do the work. Throws InputError as the estimates do.
WorkEstimate estimate_execution(const Execution& e);

/// snapshot, compare or render, in memory. `answer_bytes`: room kept for a snapshot's text at
/// once (its estimate's output_bytes), so that it is not copied as it grows.
InstantOutput execute_instant(const Execution& e, std::uint64_t answer_bytes = 0);

/// run, into `out_dir` as `umbra run --out out_dir` writes it (masks, curves and, when asked,
/// the report included); `resume` continues partial files left by an interrupted run. `phase`
/// (may be empty) hears what is drawn once the steps are solved (RunOutputOptions::phase).
RunResult execute_run(const Execution& e, const std::filesystem::path& out_dir, bool resume,
                      const std::atomic<bool>* cancel, const std::function<void(long long, long long)>& progress,
                      std::ostream& warnings, const std::function<void(const std::string&)>& phase = {});

/// srp-table, into `out_dir` as `umbra srp-table --out out_dir` writes it (srp_table_process.cpp);
/// false when cancelled, with nothing written.
bool execute_srp_table(const Execution& e, const std::filesystem::path& out_dir, const std::atomic<bool>* cancel,
                       const std::function<void(long long, long long)>& progress);

}  // namespace umbra::serve
