#include "umbra/scenario/run.hpp"

#include "umbra/model/error.hpp"
#include "umbra/scenario/solver_factory.hpp"

#include <chrono>

namespace umbra {

namespace {

SolverMethod method_of(const Scenario& scenario, const std::optional<SolverMethod>& method) {
  return method.value_or(scenario.solver.method);
}

void check_spacecraft(const Scenario& scenario, size_t index) {
  if (index >= scenario.spacecraft.size()) {
    throw InputError(scenario.source, "spacecraft",
                     "no spacecraft number " + std::to_string(index) + " (the scenario has " +
                         std::to_string(scenario.spacecraft.size()) + ")");
  }
}

}  // namespace

SolverFactory solver_factory(const Scenario& scenario, SolverMethod method) {
  return [&scenario, method](const Spacecraft& sc) { return make_solver(method, scenario, sc); };
}

Instant solve_instant(const Scenario& scenario, const InstantRequest& request) {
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
  auto solver = make_solver(out.method, scenario, scenario.spacecraft[request.spacecraft].spacecraft);
  solver->solve(out.state.body, SolveOptions{request.cells}, out.illumination);
  return out;
}

InstantComparison compare_instant(const Scenario& scenario, size_t spacecraft, const std::optional<Epoch>& at,
                                  int samples_per_cell) {
  check_spacecraft(scenario, spacecraft);
  const SpacecraftTimeline timeline(scenario, spacecraft);
  InstantComparison out;
  out.state = timeline.replayed_state_at(at.value_or(timeline.start()));
  out.samples_per_cell = samples_per_cell > 0 ? samples_per_cell : scenario.solver.samples_per_cell;
  out.comparison = compare_solvers(scenario.spacecraft[spacecraft].spacecraft, out.state.body, out.samples_per_cell);
  return out;
}

RunResult run_to_files(const Scenario& scenario, const RunRequest& request) {
  RunResult result;
  result.method = method_of(scenario, request.method);
  result.steps_total = scenario.step_count();
  RunFiles files(scenario, request.out_dir, request.fingerprint, request.resume);
  if (request.strings) files.write_strings_csv();

  RunOptions options;
  // The power model needs every cell's lit fraction: ask the solvers for them when any panel has
  // an electrical layout.
  for (const SpacecraftConfig& sc : scenario.spacecraft) {
    for (size_t i = 0; i < sc.spacecraft.panels.size(); ++i) options.solve.cells = options.solve.cells || sc.electrical_of(i);
  }
  options.power_strings = request.strings;
  options.first_step = files.resume_step();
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
