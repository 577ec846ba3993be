#include "umbra/scenario/srp_table.hpp"

#include "internal/spad_step.hpp"
#include "umbra/model/error.hpp"
#include "umbra/model/limits.hpp"
#include "umbra/scenario/simulation.hpp"
#include "umbra/scenario/solver_factory.hpp"
#include "umbra/scenario/spacecraft_srp.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <memory>
#include <string>
#include <utility>

namespace umbra {

namespace {

// Directions solved in parallel between two looks at the cancel flag and the progress callback.
constexpr long long kBatchDirections = 256;

// sin of an angle in degrees, exact at the multiples of 90 (so the grid's axes are exact).
double sin_deg(double deg) {
  const double quarter = deg / 90.0;
  if (quarter == std::round(quarter)) {
    static constexpr double kValues[4] = {0.0, 1.0, 0.0, -1.0};
    const long long k = static_cast<long long>(std::round(quarter));
    return kValues[((k % 4) + 4) % 4];
  }
  return std::sin(deg * kDegToRad);
}

double cos_deg(double deg) {
  const double quarter = deg / 90.0;
  if (quarter == std::round(quarter)) return sin_deg(deg + 90.0);
  return std::cos(deg * kDegToRad);
}

// Grid steps of 180 / step: an integer, or 0 when the step does not divide 180.
long long steps_in_half_turn(double step_deg) {
  const double n = 180.0 / step_deg;
  const double rounded = std::round(n);
  return std::fabs(n - rounded) <= 1e-9 * rounded ? static_cast<long long>(rounded) : 0;
}

}  // namespace

Vec3 sun_direction_body(double azimuth_deg, double elevation_deg) {
  const double ce = cos_deg(elevation_deg);
  return {ce * cos_deg(azimuth_deg), ce * sin_deg(azimuth_deg), sin_deg(elevation_deg)};
}

void check_srp_table_request(const Scenario& scenario, const SrpTableRequest& request, bool spad) {
  if (request.spacecraft >= scenario.spacecraft.size()) {
    throw InputError(scenario.source, "spacecraft",
                     "no spacecraft " + std::to_string(request.spacecraft) + " (the scenario has " +
                         std::to_string(scenario.spacecraft.size()) + ")");
  }
  const SpacecraftConfig& config = scenario.spacecraft[request.spacecraft];
  if (!config.spacecraft.srp) {
    throw InputError(scenario.source, config.key_path.empty() ? "srp" : config.key_path + ".srp",
                     "the SRP table needs an \"srp\" block (the centre of mass, and optical properties on every "
                     "surface)");
  }
  const double step = request.step_deg;
  const long long half = std::isfinite(step) && step > 0.0 ? steps_in_half_turn(step) : 0;
  if (!(step >= Limits::kMinSrpTableStepDeg) || !(step <= 90.0) || half == 0) {
    throw InputError(scenario.source, "step_deg",
                     "must divide 180 into whole steps between " + std::to_string(Limits::kMinSrpTableStepDeg) +
                         " and 90 degrees (it is " + std::to_string(step) + ")");
  }
  if (spad) internal::check_spad_step(step);
}

SrpTable srp_table(const Scenario& scenario, const SrpTableRequest& request) {
  check_srp_table_request(scenario, request);
  const SpacecraftConfig& config = scenario.spacecraft[request.spacecraft];
  const double step = request.step_deg;
  const long long half = steps_in_half_turn(step);

  SrpTable table;
  table.scenario = scenario.name;
  table.spacecraft = config.name;
  table.method = request.method.value_or(scenario.solver.method);
  table.bounces = config.spacecraft.srp->bounces;
  table.reemission = config.spacecraft.srp->reemission;
  table.step_deg = step;
  table.center_of_mass_m = config.spacecraft.srp->center_of_mass_m;
  const long long n_az = 2 * half;  // azimuth steps: -180 + i step, i = 0 ... n_az
  const long long n_el = half;      // elevation steps: -90 + j step, j = 0 ... n_el
  table.rows.resize(static_cast<size_t>((n_az + 1) * (n_el + 1)));
  for (long long i = 0; i <= n_az; ++i) {
    for (long long j = 0; j <= n_el; ++j) {
      SrpTableRow& row = table.rows[static_cast<size_t>(i * (n_el + 1) + j)];
      row.azimuth_deg = -180.0 + static_cast<double>(i) * step;
      row.elevation_deg = -90.0 + static_cast<double>(j) * step;
    }
  }
  // The distinct directions: azimuth -180 ... 180 - step between the poles, and each pole once.
  std::vector<size_t> solve;
  solve.push_back(0);                            // (-180, -90): the south pole
  solve.push_back(static_cast<size_t>(n_el));    // (-180, 90): the north pole
  for (long long i = 0; i < n_az; ++i) {
    for (long long j = 1; j < n_el; ++j) solve.push_back(static_cast<size_t>(i * (n_el + 1) + j));
  }
  table.directions = static_cast<long long>(solve.size());

  const SpacecraftTimeline timeline(scenario, request.spacecraft);
  const std::vector<Receiver> receivers = make_receivers(config.spacecraft);
  tbb::enumerable_thread_specific<std::unique_ptr<ShadowSolver>> solvers;
  tbb::enumerable_thread_specific<std::unique_ptr<SrpTracer>> tracers;
  const bool traced = traces_reflections(config);
  const auto one = [&](SrpTableRow& row) {
    StepState state = timeline.state_toward(sun_direction_body(row.azimuth_deg, row.elevation_deg));
    auto& solver = solvers.local();
    if (!solver) solver = make_solver(table.method, scenario, config.spacecraft);
    Illumination result;
    // Isolation keeps this thread from picking up another direction (and re-entering its own
    // solver) while it waits inside the solver's nested parallel loop.
    tbb::this_task_arena::isolate([&] { solver->solve(state.body, SolveOptions{false, true}, result); });
    if (traced) {
      auto& tracer = tracers.local();
      if (!tracer) tracer = std::make_unique<SrpTracer>(scenario, config);
      tbb::this_task_arena::isolate([&] { tracer->trace(state, result); });
    }
    const std::optional<StepSrp> srp = step_srp(scenario, config, receivers, state, result);
    const double flux = solar_flux_w_m2(state);
    row.force_per_flux = srp->body.total.force_N / flux;
    row.torque_per_flux = srp->body.total.torque_Nm / flux;
    row.cross_section_m2 = srp->body.energy.incident_w / flux;
    row.lit_area_m2 = 0.0;
    for (const FaceIllumination& f : result.faces) row.lit_area_m2 += f.lit_area_m2;
  };

  const auto total = static_cast<long long>(solve.size());
  for (long long begin = 0; begin < total; begin += kBatchDirections) {
    if (request.cancel && request.cancel->load()) return table;
    const long long end = std::min(total, begin + kBatchDirections);
    tbb::parallel_for(begin, end, [&](long long k) { one(table.rows[solve[static_cast<size_t>(k)]]); });
    if (request.progress) request.progress(end, total);
  }
  // The copies: azimuth 180 is -180, and a pole is the same direction at every azimuth.
  const auto copy = [&](size_t to, size_t from) {
    SrpTableRow& row = table.rows[to];
    const double az = row.azimuth_deg;
    const double el = row.elevation_deg;
    row = table.rows[from];
    row.azimuth_deg = az;
    row.elevation_deg = el;
  };
  for (long long j = 1; j < n_el; ++j) copy(static_cast<size_t>(n_az * (n_el + 1) + j), static_cast<size_t>(j));
  for (long long i = 1; i <= n_az; ++i) {
    copy(static_cast<size_t>(i * (n_el + 1)), 0);
    copy(static_cast<size_t>(i * (n_el + 1) + n_el), static_cast<size_t>(n_el));
  }
  table.complete = true;
  return table;
}

}  // namespace umbra
