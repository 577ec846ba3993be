// The run over MPI ranks. Every rank holds the scenario and computes the same Partition; rank r
// solves its units (StepRunner over one spacecraft's block of steps, oneTBB on its own cores) and
// prints their rows (RowPrinter) as bytes, which it sends to rank 0. Rank 0 takes the units in the
// writer's order, solving its own and receiving the others', and appends a block at a time to
// RunFiles, step by step and spacecraft by spacecraft, as one process writes them: the files are
// the same bytes, and the totals are read back from the same lines. Memory on rank 0 is one block
// of rows (Partition::block_steps) plus what MPI buffers; on a solver rank, the unit in hand.
#include "umbra/cluster/cluster.hpp"

#include "umbra/model/error.hpp"
#include "umbra/scenario/run_files.hpp"
#include "umbra/scenario/simulation.hpp"

#include <mpi.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <map>
#include <optional>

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

// StepRows as one message: [steps, then each text's length][one end offset per step and text][texts].
constexpr size_t kTexts = 4;
std::array<const std::string*, kTexts> texts(const StepRows& rows) {
  return {&rows.series, &rows.faces, &rows.srp, &rows.strings};
}
std::array<std::string*, kTexts> texts(StepRows& rows) { return {&rows.series, &rows.faces, &rows.srp, &rows.strings}; }
std::array<const std::vector<size_t>*, kTexts> ends(const StepRows& rows) {
  return {&rows.series_end, &rows.faces_end, &rows.srp_end, &rows.strings_end};
}
std::array<std::vector<size_t>*, kTexts> ends(StepRows& rows) {
  return {&rows.series_end, &rows.faces_end, &rows.srp_end, &rows.strings_end};
}

std::vector<char> pack(const StepRows& rows) {
  std::uint64_t head[1 + kTexts] = {rows.steps()};
  size_t bytes = sizeof head + kTexts * rows.steps() * sizeof(std::uint64_t);
  for (size_t t = 0; t < kTexts; ++t) {
    head[1 + t] = texts(rows)[t]->size();
    bytes += texts(rows)[t]->size();
  }
  std::vector<char> buf(bytes);
  char* p = buf.data();
  const auto put = [&p](const void* data, size_t n) {
    if (n) std::memcpy(p, data, n);
    p += n;
  };
  put(head, sizeof head);
  for (const std::vector<size_t>* e : ends(rows)) {
    for (size_t v : *e) {
      const std::uint64_t w = v;
      put(&w, sizeof w);
    }
  }
  for (const std::string* text : texts(rows)) put(text->data(), text->size());
  return buf;
}

StepRows unpack(const std::vector<char>& buf) {
  StepRows rows;
  const char* p = buf.data();
  const auto get = [&p](void* data, size_t n) {
    if (n) std::memcpy(data, p, n);
    p += n;
  };
  std::uint64_t head[1 + kTexts];
  get(head, sizeof head);
  for (std::vector<size_t>* e : ends(rows)) {
    e->resize(head[0]);
    for (size_t& v : *e) {
      std::uint64_t w = 0;
      get(&w, sizeof w);
      v = w;
    }
  }
  for (size_t t = 0; t < kTexts; ++t) {
    texts(rows)[t]->assign(p, head[1 + t]);
    p += head[1 + t];
  }
  return rows;
}

StepRows receive(int source) {
  MPI_Status status;
  MPI_Probe(source, kRowsTag, MPI_COMM_WORLD, &status);
  int bytes = 0;
  MPI_Get_count(&status, MPI_BYTE, &bytes);
  std::vector<char> buf(static_cast<size_t>(bytes));
  MPI_Recv(buf.data(), bytes, MPI_BYTE, source, kRowsTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return unpack(buf);
}

// Keeps the steps of one unit: a batch capped by memory may run past the unit's end.
class UnitSink final : public StepSink {
 public:
  UnitSink(RowPrinter& printer, long long end) : printer_(printer), end_(end) {}
  void write(size_t sc, const StepState& state, const Illumination& result) override {
    if (state.index < end_) printer_.write(sc, state, result);
  }

 private:
  RowPrinter& printer_;
  long long end_;
};

// The units of one rank: each spacecraft it solves as a scenario of its own (same span and
// settings), so a StepRunner solves that spacecraft alone.
class UnitSolver {
 public:
  UnitSolver(const Scenario& scenario, const RunRequest& request, SolverMethod method)
      : scenario_(scenario), method_(method), strings_(request.strings) {
    options_ = run_options(scenario, request.strings);
  }

  StepRows solve(const WorkUnit& unit) {
    const Scenario& sub = single(unit.spacecraft);
    RunOptions options = options_;
    options.first_step = unit.first_step;
    options.batch_steps = static_cast<int>(unit.end_step - unit.first_step);
    StepRunner runner(sub, solver_factory(sub, method_), options);
    RowPrinter printer(sub, strings_);
    UnitSink sink(printer, unit.end_step);
    while (runner.done() < unit.end_step && runner.next_batch(sink)) {
    }
    return std::move(printer.rows());
  }

 private:
  const Scenario& single(size_t index) {
    auto it = singles_.find(index);
    if (it != singles_.end()) return it->second;
    Scenario s;
    s.name = scenario_.name;
    s.source = scenario_.source;
    s.epoch = scenario_.epoch;
    s.duration_s = scenario_.duration_s;
    s.step_s = scenario_.step_s;
    s.sun = scenario_.sun;
    s.eclipse = scenario_.eclipse;
    s.solver = scenario_.solver;
    s.text_hash = scenario_.text_hash;
    s.spacecraft.push_back(scenario_.spacecraft[index]);
    return singles_.emplace(index, std::move(s)).first->second;
  }

  const Scenario& scenario_;
  SolverMethod method_;
  bool strings_;
  RunOptions options_;
  std::map<size_t, Scenario> singles_;  // node-based: the runners keep references
};

// A blocking send: Open MPI moves a large message only while both ends are inside MPI (no
// progress thread), so a send left in flight while the next unit is solved would hold rank 0 in
// its receive until then. Rank 0 receives in the order the ranks send, so the send returns as
// soon as rank 0 reaches the unit.
void solve_and_send(const World& w, const Partition& part, UnitSolver& solver) {
  for (const WorkUnit& unit : part.units) {
    if (unit.rank != w.rank) continue;
    const std::vector<char> buffer = pack(solver.solve(unit));
    MPI_Send(buffer.data(), static_cast<int>(buffer.size()), MPI_BYTE, 0, kRowsTag, MPI_COMM_WORLD);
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
  // Rank 0 opens the files (or the partial ones of --resume) and tells every rank where to start;
  // -1: it could not, and reports why itself.
  std::optional<RunFiles> files;
  long long first = 0;
  std::exception_ptr refused;
  if (w.root()) {
    try {
      const RunFingerprint fingerprint = run_fingerprint(scenario, result.method, request.strings);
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
    const Partition part = partition_run(scenario, result.method, first, w.size);
    UnitSolver solver(scenario, request, result.method);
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
