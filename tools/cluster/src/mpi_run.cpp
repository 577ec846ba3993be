// The run over MPI ranks. Every rank holds the scenario (each loads it; before any step the ranks
// check through the run's fingerprint that it is rank 0's) and computes the same Partition; rank r
// solves its units (StepRunner over one spacecraft's block of steps, oneTBB on its own cores) and
// prints their rows (RowPrinter) as bytes, which it sends to rank 0. Rank 0 takes the units in the
// writer's order, solving its own and receiving the others', and appends a block at a time to
// RunFiles, step by step and spacecraft by spacecraft, as one process writes them: the files are
// the same bytes, and the totals are read back from the same lines. Memory on rank 0 is one block
// of rows (Partition::block_steps) plus what MPI buffers; on a solver rank, the unit in hand. A
// spacecraft that carries state from step to step (thermal panels, a power_system) is solved on
// one rank, block after block, the state handed from each unit to the next (UnitSolver).
#include "umbra/cluster/cluster.hpp"

#include "umbra/model/error.hpp"
#include "umbra/scenario/cost.hpp"
#include "umbra/scenario/run_files.hpp"
#include "umbra/scenario/simulation.hpp"

#include <mpi.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace umbra::cluster {

namespace {

constexpr int kRowsTag = 17;

bool launched_by_mpi() {
  // Open MPI's mpirun sets OMPI_COMM_WORLD_SIZE; srun and other PMIx / PMI launchers set these.
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(name)) return true;
  }
  return false;
}

[[noreturn]] void abort_job(const World& w, const std::string& what, int code) {
  std::fprintf(stderr, "umbra run: MPI rank %d of %d failed: %s\n", w.rank, w.size, what.c_str());
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

// StepRows crosses to rank 0 as its own members, each in one message of MPI's type for it: the
// five texts (the run files' lines, as RowPrinter printed them) and, for each, where every step's
// lines end. Both ends walk this one table, in its order; a member added to StepRows must be
// added to it, which the size check below enforces, so a new file's rows cannot stay on a rank.
struct RowsMember {
  std::string StepRows::*text;
  std::vector<size_t> StepRows::*end;
};
// power_budget's rows are those of the spacecraft with a power_system, printed on the rank the
// spacecraft is pinned to (partition.cpp).
constexpr std::array<RowsMember, 5> kRowsMembers = {{{&StepRows::series, &StepRows::series_end},
                                                     {&StepRows::faces, &StepRows::faces_end},
                                                     {&StepRows::srp, &StepRows::srp_end},
                                                     {&StepRows::strings, &StepRows::strings_end},
                                                     {&StepRows::power_budget, &StepRows::power_budget_end}}};
static_assert(sizeof(StepRows) == kRowsMembers.size() * (sizeof(std::string) + sizeof(std::vector<size_t>)),
              "StepRows has a member kRowsMembers does not carry to rank 0");
static_assert(sizeof(size_t) == sizeof(std::uint64_t), "the row ends travel as MPI_UINT64_T");

int message_count(size_t n) {
  if (n > static_cast<size_t>(std::numeric_limits<int>::max()))
    throw InternalError("a block of rows of " + std::to_string(n) + " elements is too large for one MPI message");
  return static_cast<int>(n);
}

void send(const StepRows& rows) {
  for (const RowsMember& m : kRowsMembers) {
    const std::vector<size_t>& end = rows.*m.end;
    const std::string& text = rows.*m.text;
    MPI_Send(end.data(), message_count(end.size()), MPI_UINT64_T, 0, kRowsTag, MPI_COMM_WORLD);
    MPI_Send(text.data(), message_count(text.size()), MPI_CHAR, 0, kRowsTag, MPI_COMM_WORLD);
  }
}

// The next message from `source` into `into`, sized by what arrives (messages between two ranks
// on one tag arrive in the order they were sent).
template <class Buffer>
void receive_into(int source, MPI_Datatype type, Buffer& into) {
  MPI_Status status;
  MPI_Probe(source, kRowsTag, MPI_COMM_WORLD, &status);
  int count = 0;
  MPI_Get_count(&status, type, &count);
  into.resize(static_cast<size_t>(count));
  MPI_Recv(into.data(), count, type, source, kRowsTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
}

StepRows receive(int source) {
  StepRows rows;
  for (const RowsMember& m : kRowsMembers) {
    receive_into(source, MPI_UINT64_T, rows.*m.end);
    receive_into(source, MPI_CHAR, rows.*m.text);
  }
  return rows;
}

// The carried state of every spacecraft after step `first` - 1, as rank 0's RunFiles read it back
// from the partial rows of an interrupted run: what umbra::run_to_files resumes with, so a resumed
// MPI run continues from the same values. Broadcast to every rank (the rank a spacecraft is pinned
// to starts its first unit from it) as doubles: per spacecraft, its number of panel entries, then
// for each entry and for the state of charge a flag (1: set) and the value.
std::vector<CarriedState> broadcast_carried(const World& w, const Scenario& scenario, const RunFiles* files) {
  std::vector<double> packed;
  if (w.root()) {
    auto put = [&](const std::optional<double>& v) {
      packed.push_back(v ? 1.0 : 0.0);
      packed.push_back(v.value_or(0.0));
    };
    for (size_t sc = 0; sc < scenario.spacecraft.size(); ++sc) {
      const CarriedState c = scenario.spacecraft[sc].carries_state() ? files->summary().carried(sc) : CarriedState{};
      packed.push_back(static_cast<double>(c.temperature_c.size()));
      for (const std::optional<double>& t : c.temperature_c) put(t);
      put(c.soc);
    }
  }
  std::uint64_t size = packed.size();
  MPI_Bcast(&size, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  packed.resize(size);
  MPI_Bcast(packed.data(), message_count(size), MPI_DOUBLE, 0, MPI_COMM_WORLD);
  std::vector<CarriedState> out(scenario.spacecraft.size());
  size_t at = 0;
  auto take = [&]() {
    if (at >= packed.size()) throw InternalError("the carried state from rank 0 is shorter than its spacecraft");
    return packed[at++];
  };
  auto get = [&]() -> std::optional<double> {
    const double set = take(), value = take();
    return set != 0.0 ? std::optional<double>(value) : std::nullopt;
  };
  for (CarriedState& c : out) {
    c.temperature_c.resize(static_cast<size_t>(take()));
    for (std::optional<double>& t : c.temperature_c) t = get();
    c.soc = get();
  }
  return out;
}

// Prints the steps of a unit's single-spacecraft scenario as the rows of spacecraft `index` of the
// whole scenario: the tables' columns follow the whole scenario (timeseries.csv has a temperature
// column when any spacecraft has a thermal panel), which the copy of one spacecraft may not show.
class WholeScenarioRows final : public StepSink {
 public:
  WholeScenarioRows(RowPrinter& printer, size_t index) : printer_(printer), index_(index) {}
  void write(size_t, const StepState& state, const Illumination& result) override {
    printer_.write(index_, state, result);
  }

 private:
  RowPrinter& printer_;
  size_t index_;
};

// The units of one rank: each spacecraft it solves as a scenario of its own (same span and
// settings), so a StepRunner solves that spacecraft alone, from the unit's first step to its end
// exactly (StepRunner::next_batch's limit), and the rows are printed as the whole scenario's.
//
// A spacecraft that carries state (a thermal panel's temperature, a battery's state of charge) has
// every unit on this rank (partition.cpp), in step order: each unit starts from the state the
// previous one ended with, the run's first unit from the initial state or, resumed, from the state
// rank 0 read back from the rows (broadcast_carried). The state is handed on as a value
// (StepRunner::carried into RunOptions::carried of the next unit's runner) rather than by keeping
// the runner alive: a runner holds its timelines, its power models, a solver per worker thread and
// a batch of results, and a rank may own many such spacecraft of a constellation, whereas the
// carried state is a few numbers; and a runner started at a step with that state continues bit
// for bit (the carried values are the doubles themselves, the electrical models are refitted from
// the temperature alone), which is also what --resume relies on. Memory stays what it was: one
// runner, the unit in hand, at a time.
class UnitSolver {
 public:
  UnitSolver(const Scenario& scenario, const RunRequest& request, SolverMethod method, long long first_step,
             std::vector<CarriedState> resumed)
      : scenario_(scenario),
        method_(method),
        first_step_(first_step),
        resumed_(std::move(resumed)),
        printer_(scenario, request.strings) {
    options_ = run_options(scenario, request.strings);
  }

  StepRows solve(const WorkUnit& unit) {
    const Scenario& sub = single(unit.spacecraft);
    const bool carries = scenario_.spacecraft[unit.spacecraft].carries_state();
    RunOptions options = options_;
    options.first_step = unit.first_step;
    options.batch_steps = static_cast<int>(unit.end_step - unit.first_step);
    if (carries && unit.first_step > 0) options.carried = {state_before(unit)};
    StepRunner runner(sub, solver_factory(sub, method_), options);
    printer_.rows().clear();
    WholeScenarioRows rows(printer_, unit.spacecraft);
    while (runner.done() < unit.end_step && runner.next_batch(rows, unit.end_step - runner.done())) {
    }
    if (carries) handed_on_[unit.spacecraft] = {runner.done(), runner.carried(0)};
    StepRows out = std::move(printer_.rows());
    printer_.rows().clear();  // moved from: empty again for the next unit
    return out;
  }

 private:
  struct HandedOn {
    long long step = 0;  ///< the first step not yet solved
    CarriedState state;  ///< the state after step - 1
  };

  // The state a carrying spacecraft's unit starts from: the run's start (resumed: rank 0's), or
  // where this rank's previous unit of that spacecraft stopped, which must be this unit's first step.
  CarriedState state_before(const WorkUnit& unit) const {
    if (unit.first_step == first_step_) return resumed_.at(unit.spacecraft);
    const auto it = handed_on_.find(unit.spacecraft);
    if (it == handed_on_.end() || it->second.step != unit.first_step) {
      throw InternalError(
          "spacecraft " + std::to_string(unit.spacecraft) + " carries state, but its block from step " +
          std::to_string(unit.first_step) + " does not follow a block solved on this rank (" +
          (it == handed_on_.end() ? std::string("none") : "the last ended at step " + std::to_string(it->second.step)) +
          ")");
    }
    return it->second.state;
  }

  // Spacecraft `index` alone with every other setting of the scenario: a copy of the whole
  // struct (made once, without its spacecraft), so every field of Scenario, and any added to it
  // later, reaches the units as the rank loaded it.
  const Scenario& single(size_t index) {
    auto it = singles_.find(index);
    if (it != singles_.end()) return it->second;
    if (!settings_) {
      settings_.emplace(scenario_);
      settings_->spacecraft.clear();
      settings_->spacecraft.shrink_to_fit();
    }
    Scenario s = *settings_;
    s.spacecraft.push_back(scenario_.spacecraft[index]);
    return singles_.emplace(index, std::move(s)).first->second;
  }

  const Scenario& scenario_;
  SolverMethod method_;
  long long first_step_;                  // where this run starts (--resume: the partial files' end)
  std::vector<CarriedState> resumed_;     // per spacecraft, the state before first_step_ (if > 0)
  std::map<size_t, HandedOn> handed_on_;  // per carrying spacecraft, where its last unit here ended
  RowPrinter printer_;                    // the whole scenario's, for every unit
  RunOptions options_;
  std::optional<Scenario> settings_;    // the scenario without its spacecraft
  std::map<size_t, Scenario> singles_;  // node-based: the runners keep references
};

// A blocking send: Open MPI moves a large message only while both ends are inside MPI (no
// progress thread), so a send left in flight while the next unit is solved would hold rank 0 in
// its receive until then. Rank 0 receives in the order the ranks send, so the send returns as
// soon as rank 0 reaches the unit.
void solve_and_send(const World& w, const Partition& part, UnitSolver& solver) {
  for (const WorkUnit& unit : part.units) {
    if (unit.rank != w.rank) continue;
    send(solver.solve(unit));
  }
}

// What rank 0's merge costs (UMBRA_MPI_STATS=1 prints it): the figures of the cluster model in
// BENCHMARKS.md.
struct MergeStats {
  double solve_s = 0, wait_s = 0, append_s = 0;
  long long rows = 0;
};

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void gather_and_write(const Partition& part, UnitSolver& solver, RunFiles& files, const RunRequest& request,
                      long long total, MergeStats& stats) {
  for (size_t i = 0; i < part.units.size();) {
    size_t j = i;
    while (j < part.units.size() && part.units[j].first_step == part.units[i].first_step) ++j;
    std::vector<StepRows> block(j - i);
    for (size_t u = i; u < j; ++u) {
      const WorkUnit& unit = part.units[u];
      const auto t0 = std::chrono::steady_clock::now();
      block[u - i] = unit.rank == 0 ? solver.solve(unit) : receive(unit.rank);
      (unit.rank == 0 ? stats.solve_s : stats.wait_s) += since(t0);
      if (block[u - i].steps() != static_cast<size_t>(unit.end_step - unit.first_step)) {
        throw InternalError("rank " + std::to_string(unit.rank) + " returned " + std::to_string(block[u - i].steps()) +
                            " steps of spacecraft " + std::to_string(unit.spacecraft) + " for a block of " +
                            std::to_string(unit.end_step - unit.first_step));
      }
    }
    const long long steps = part.units[i].end_step - part.units[i].first_step;
    const auto t0 = std::chrono::steady_clock::now();
    for (long long k = 0; k < steps; ++k) {
      for (size_t u = i; u < j; ++u) files.append(part.units[u].spacecraft, block[u - i], static_cast<size_t>(k));
    }
    stats.append_s += since(t0);
    // Ctrl-C / SIGTERM (mpirun passes them on as SIGTERM): keep what is written for --resume and
    // end every rank now, with the single process's status for an interrupted run.
    if (request.cancel && request.cancel->load()) {
      files.flush();
      std::fprintf(stderr,
                   "\numbra run: interrupted after step %lld of %lld; the rows so far are in %s; continue with the "
                   "same command and --resume\n",
                   part.units[i].end_step, total, (request.out_dir / "timeseries.csv.partial").string().c_str());
      std::fflush(stderr);
      MPI_Abort(MPI_COMM_WORLD, 3);
    }
    for (size_t u = i; u < j; ++u)
      stats.rows += static_cast<long long>(
          block[u - i].series_end.empty() ? 0
                                          : std::count(block[u - i].series.begin(), block[u - i].series.end(), '\n'));
    if (request.progress) request.progress(part.units[i].end_step, total);
    i = j;
  }
}

// Rank 0 writes the rows of every rank as the rows of its own scenario, so every rank must have
// loaded the same scenario, files and settings: each loads them itself (the CLI, from the same
// path), which a node may see otherwise (another copy, a file edited in between, other options in
// a script). The run's fingerprint (the library's record of what changes the rows: the version,
// the scenario's text, the content of the files it read, the method and the strings switch) says;
// rank 0 learns which ranks differ from its own.
std::vector<int> ranks_unlike_root(const World& w, const RunFingerprint& fingerprint) {
  const std::string key = fingerprint.json();
  std::uint64_t size = key.size();
  MPI_Bcast(&size, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  std::string root_key = key;
  root_key.resize(size);
  MPI_Bcast(root_key.data(), message_count(size), MPI_CHAR, 0, MPI_COMM_WORLD);
  int unlike = root_key != key ? 1 : 0;
  std::vector<int> all(w.root() ? static_cast<size_t>(w.size) : 0);
  MPI_Gather(&unlike, 1, MPI_INT, all.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<int> out;
  for (int r = 0; r < static_cast<int>(all.size()); ++r) {
    if (all[static_cast<size_t>(r)]) out.push_back(r);
  }
  return out;
}

std::string rank_list(const std::vector<int>& ranks) {
  std::string out = ranks.size() == 1 ? "MPI rank " : "MPI ranks ";
  for (size_t i = 0; i < ranks.size(); ++i) out += (i ? ", " : "") + std::to_string(ranks[i]);
  return out;
}

}  // namespace

World world() {
  static const World w = [] {
    World out;
    if (!launched_by_mpi()) return out;
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    std::atexit([] {
      int finalized = 0;
      MPI_Finalized(&finalized);
      if (!finalized) MPI_Finalize();
    });
    MPI_Comm_rank(MPI_COMM_WORLD, &out.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &out.size);
    return out;
  }();
  return w;
}

RunResult run_to_files(const Scenario& scenario, const RunRequest& request) {
  const World w = world();
  if (w.size == 1) return umbra::run_to_files(scenario, request);

  RunResult result;
  result.method = request.method.value_or(scenario.solver.method);
  result.steps_total = scenario.step_count();
  // The whole run against the limits (each unit's StepRunner sees one spacecraft only): every rank
  // refuses alike, before any opens or solves anything.
  RunOptions whole = run_options(scenario, request.strings);
  whole.method = result.method;
  check_limits(estimate_run(scenario, whole), "the run");
  // Rank 0 opens the files (or the partial ones of --resume) and tells every rank where to start;
  // -1: it could not, or some rank loaded another scenario, and it reports why itself.
  const RunFingerprint fingerprint = run_fingerprint(scenario, result.method, request.strings, request.tables);
  const std::vector<int> unlike = ranks_unlike_root(w, fingerprint);
  std::optional<RunFiles> files;
  long long first = 0;
  std::exception_ptr refused;
  if (w.root()) {
    try {
      if (!unlike.empty()) {
        throw InputError(scenario.source, "",
                         rank_list(unlike) + " of " + std::to_string(w.size) +
                             " loaded another scenario, other files it names or other settings than rank 0 (the "
                             "run's fingerprint differs): every rank must read the same files with the same options");
      }
      files.emplace(scenario, request.out_dir, fingerprint, request.resume);
      first = files->resume_step();
    } catch (...) {
      refused = std::current_exception();
      first = -1;
    }
  }
  MPI_Bcast(&first, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  if (refused) std::rethrow_exception(refused);
  if (first < 0) return result;
  result.first_step = first;

  const auto t0 = std::chrono::steady_clock::now();
  try {
    std::vector<CarriedState> resumed(scenario.spacecraft.size());
    const bool carries = std::any_of(scenario.spacecraft.begin(), scenario.spacecraft.end(),
                                     [](const SpacecraftConfig& sc) { return sc.carries_state(); });
    if (first > 0 && carries) resumed = broadcast_carried(w, scenario, w.root() ? &*files : nullptr);
    const Partition part = partition_run(scenario, result.method, first, w.size);
    UnitSolver solver(scenario, request, result.method, first, std::move(resumed));
    if (!w.root()) {
      solve_and_send(w, part, solver);
      result.steps_done = result.steps_total;
      return result;
    }
    MergeStats stats;
    gather_and_write(part, solver, *files, request, result.steps_total, stats);
    if (const char* on = std::getenv("UMBRA_MPI_STATS"); on && *on == '1') {
      std::fprintf(stderr,
                   "umbra run: rank 0 solved its units in %.3f s, waited %.3f s for the other ranks' rows, appended "
                   "%lld timeseries rows in %.3f s (%.2f us per row)\n",
                   stats.solve_s, stats.wait_s, stats.rows, stats.append_s,
                   1e6 * stats.append_s / std::max(1LL, stats.rows));
    }
    result.steps_done = result.steps_total;
    result.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    result.summary_json = files->finish(RunInfo{result.method, scenario.source, result.solve_seconds});
  } catch (const InputError& e) {
    abort_job(w, e.what(), 2);
  } catch (const StorageError& e) {
    abort_job(w, e.what(), 1);
  } catch (const OutputError& e) {
    abort_job(w, e.what(), 2);
  } catch (const std::exception& e) {
    abort_job(w, std::string("internal error: ") + e.what(), 1);
  }
  result.summary = files->summary().spacecraft();
  result.worst = files->worst();
  return result;
}

}  // namespace umbra::cluster
