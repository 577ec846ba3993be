#include "umbra/scenario/run.hpp"

#include "internal/cost_figures.hpp"
#include "umbra/model/error.hpp"
#include "umbra/model/srp.hpp"
#include "umbra/scenario/panel_power.hpp"
#include "umbra/scenario/spacecraft_srp.hpp"
#include "umbra/scenario/solver_factory.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>
#include <utility>
#include <vector>

namespace umbra {

namespace {

SolverMethod method_of(const Scenario& scenario, const std::optional<SolverMethod>& method) {
  return method.value_or(scenario.solver.method);
}

// What is solved for a request: the cells too where a panel has an electrical layout, since its
// power needs them for the cells' mismatch (as a run solves them: run_options); they are dropped
// again when the request did not ask for them (finish_instant).
InstantRequest solved_request(const Scenario& scenario, const InstantRequest& request) {
  internal::check_spacecraft(scenario, request.spacecraft);
  InstantRequest out = request;
  const SpacecraftConfig& sc = scenario.spacecraft[request.spacecraft];
  for (size_t i = 0; i < sc.spacecraft.panels.size() && !out.cells; ++i) out.cells = sc.electrical_of(i) != nullptr;
  return out;
}

// After the solve: the reflections, the power (the snapshot's rule: evaluate_instant_power), and
// the cells only when asked for.
void finish_instant(const Scenario& scenario, const InstantRequest& request, Instant& out) {
  const SpacecraftConfig& sc = scenario.spacecraft[request.spacecraft];
  trace_step_reflections(scenario, sc, out.state, out.illumination);
  evaluate_instant_power(sc, out.state, out.illumination);
  if (!request.cells) {
    for (PanelIllumination& p : out.illumination.panels) p.cell_lit_fraction.clear();
  }
}

}  // namespace

void internal::check_spacecraft(const Scenario& scenario, size_t index) {
  if (index >= scenario.spacecraft.size()) {
    throw InputError(scenario.source, "spacecraft",
                     "no spacecraft number " + std::to_string(index) + " (the scenario has " +
                         std::to_string(scenario.spacecraft.size()) + ")");
  }
}

std::optional<Epoch> parse_instant(std::string_view text, const Scenario& scenario, const std::string& what) {
  if (text.empty()) return std::nullopt;
  if (scenario.sun.fixed() || !scenario.epoch) {
    throw InputError(
        what, "", "the scenario's Sun is fixed (sun.model \"fixed\"): it has no time, so there is no instant to pick");
  }
  const Epoch start = *scenario.epoch;
  Epoch t;
  std::string number(text);
  if (!number.empty() && number.back() == 's') number.pop_back();
  char* end = nullptr;
  const double seconds = std::strtod(number.c_str(), &end);
  if (!number.empty() && end == number.c_str() + number.size() && std::isfinite(seconds)) {
    t = start + seconds;
  } else {
    try {
      t = Epoch::from_iso8601(std::string(text));
    } catch (const std::invalid_argument& e) {
      throw InputError(what, "",
                       std::string(e.what()) + " (give an ISO-8601 UTC time or seconds since the epoch, e.g. 600)");
    }
  }
  const double since = t - start;
  // A millisecond of slack: an ISO time printed to the millisecond names the run's last step.
  if (!(since >= -1e-3 && since <= scenario.duration_s + 1e-3)) {
    throw InputError(what, "",
                     "'" + std::string(text) + "' is outside the run, which spans " + start.iso8601_utc(3) + " to " +
                         (start + scenario.duration_s).iso8601_utc(3) + " (0 to " +
                         std::to_string(static_cast<long long>(scenario.duration_s)) + " s)");
  }
  return t;
}

SolverFactory solver_factory(const Scenario& scenario, SolverMethod method) {
  return [&scenario, method](const Spacecraft& sc) { return make_solver(method, scenario, sc); };
}

// Where the instant is, as a run has it; the solve is left to the caller's solver.
Instant internal::place_instant(const Scenario& scenario, const InstantRequest& request) {
  check_spacecraft(scenario, request.spacecraft);
  const SpacecraftTimeline timeline(scenario, request.spacecraft);
  Instant out;
  out.method = method_of(scenario, request.method);
  if (request.step) {
    if (*request.step < 0 || *request.step >= timeline.step_count()) {
      throw InputError(scenario.source, "step",
                       "step " + std::to_string(*request.step) + " is outside the run's 0 ... " +
                           std::to_string(timeline.step_count() - 1));
    }
    out.state = timeline.replayed_state(*request.step);
  } else {
    out.state = timeline.replayed_state_at(request.at.value_or(timeline.start()));
  }
  return out;
}

Instant solve_instant(const Scenario& scenario, const InstantRequest& asked) {
  const InstantRequest request = solved_request(scenario, asked);
  Instant out = internal::place_instant(scenario, request);
  check_limits(estimate_instant(scenario, request, out.state), "snapshot");
  auto solver = make_solver(out.method, scenario, scenario.spacecraft[request.spacecraft].spacecraft);
  solver->solve(out.state.body, SolveOptions{request.cells, request.faces}, out.illumination);
  finish_instant(scenario, asked, out);
  return out;
}

struct InstantSolver::Pool {
  std::mutex mutex;
  // Idle solvers by (spacecraft, method).
  std::map<std::pair<size_t, SolverMethod>, std::vector<std::unique_ptr<ShadowSolver>>> idle;
  // What the estimates need of each spacecraft, worked out at its first request.
  std::map<size_t, std::shared_ptr<const internal::CraftFigures>> figures;
};

InstantSolver::InstantSolver(std::shared_ptr<const Scenario> scenario)
    : scenario_(std::move(scenario)), pool_(std::make_unique<Pool>()) {}

InstantSolver::~InstantSolver() = default;

std::shared_ptr<const internal::CraftFigures> InstantSolver::figures(size_t spacecraft) const {
  internal::check_spacecraft(*scenario_, spacecraft);
  {
    std::lock_guard lock(pool_->mutex);
    const auto it = pool_->figures.find(spacecraft);
    if (it != pool_->figures.end()) return it->second;
  }
  // Outside the lock: a large mesh takes a while, and another spacecraft's requests need not wait.
  auto f = std::make_shared<const internal::CraftFigures>(internal::craft_figures(*scenario_, spacecraft));
  std::lock_guard lock(pool_->mutex);
  return pool_->figures.emplace(spacecraft, std::move(f)).first->second;
}

WorkEstimate InstantSolver::estimate(const InstantRequest& asked) const {
  const InstantRequest request = solved_request(*scenario_, asked);
  return internal::estimate_unplaced_instant(*scenario_, request, *figures(request.spacecraft));
}

Instant InstantSolver::solve(const InstantRequest& asked) const {
  const Scenario& scenario = *scenario_;
  const InstantRequest request = solved_request(scenario, asked);
  Instant out = internal::place_instant(scenario, request);
  check_limits(internal::estimate_instant(scenario, request, *figures(request.spacecraft), &out.state), "snapshot");
  const auto key = std::make_pair(request.spacecraft, out.method);
  std::unique_ptr<ShadowSolver> solver;
  {
    std::lock_guard lock(pool_->mutex);
    auto& idle = pool_->idle[key];
    if (!idle.empty()) {
      solver = std::move(idle.back());
      idle.pop_back();
    }
  }
  if (!solver) solver = make_solver(out.method, scenario, scenario.spacecraft[request.spacecraft].spacecraft);
  solver->solve(out.state.body, SolveOptions{request.cells, request.faces}, out.illumination);
  {
    std::lock_guard lock(pool_->mutex);
    pool_->idle[key].push_back(std::move(solver));
  }
  finish_instant(scenario, asked, out);
  return out;
}

InstantComparison compare_instant(const Scenario& scenario, size_t spacecraft, const std::optional<Epoch>& at,
                                  int samples_per_cell) {
  check_limits(estimate_compare(scenario, spacecraft, samples_per_cell), "compare");
  const SpacecraftTimeline timeline(scenario, spacecraft);
  InstantComparison out;
  out.state = timeline.replayed_state_at(at.value_or(timeline.start()));
  out.samples_per_cell = samples_per_cell > 0 ? samples_per_cell : scenario.solver.samples_per_cell;
  CompareOptions options;
  options.samples_per_cell = out.samples_per_cell;
  // The rays sample receivers at the scenario's density, so the bound is taken at the same n.
  options.face_samples_per_m2 = scenario.solver.face_samples_per_m2;
  out.face_samples_per_m2 = options.face_samples_per_m2;
  options.pressure_pa = solar_flux_w_m2(out.state) / kSpeedOfLight_m_s;
  out.comparison = compare_solvers(scenario.spacecraft[spacecraft].spacecraft, out.state.body, options);
  return out;
}

RunOptions run_options(const Scenario& scenario, bool strings) {
  RunOptions options;
  // The power model needs every cell's lit fraction: ask the solvers for them when any panel has
  // an electrical layout.
  for (const SpacecraftConfig& sc : scenario.spacecraft) {
    for (size_t i = 0; i < sc.spacecraft.panels.size(); ++i)
      options.solve.cells = options.solve.cells || sc.electrical_of(i);
  }
  options.solve.faces = true;  // faces.csv and srp.csv
  options.power_strings = strings;
  return options;
}

RunResult run_to_files(const Scenario& scenario, const RunRequest& request) {
  RunResult result;
  result.method = method_of(scenario, request.method);
  result.steps_total = scenario.step_count();
  // strings.csv holds the strings of panels with an electrical layout: without one it would be an
  // empty table written without a word (issue 28 item 19), so the request is refused instead.
  if (request.strings) {
    bool any = false;
    for (const SpacecraftConfig& sc : scenario.spacecraft) {
      for (size_t i = 0; i < sc.spacecraft.panels.size(); ++i) any = any || sc.electrical_of(i) != nullptr;
    }
    if (!any)
      throw InputError(scenario.source, "strings",
                       "no panel has an electrical model (panels[].electrical), so there are no strings to write");
  }
  RunFiles files(scenario, request.out_dir, run_fingerprint(scenario, result.method, request.strings, request.tables),
                 request.resume);

  RunOptions options = run_options(scenario, request.strings);
  options.method = result.method;
  options.first_step = files.resume_step();
  // A resumed run continues the temperatures and states of charge its last rows printed.
  if (options.first_step > 0) {
    for (size_t sc = 0; sc < scenario.spacecraft.size(); ++sc) options.carried.push_back(files.summary().carried(sc));
  }
  options.cancel = request.cancel;
  options.progress = request.progress;
  result.first_step = files.resume_step();

  const auto t0 = std::chrono::steady_clock::now();
  result.steps_done = run_simulation(scenario, solver_factory(scenario, result.method), files, options);
  if (!result.complete()) {
    files.flush();
    return result;
  }
  result.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  result.summary_json = files.finish(RunInfo{result.method, scenario.source, result.solve_seconds});
  result.summary = files.summary().spacecraft();
  result.worst = files.worst();
  return result;
}

}  // namespace umbra
