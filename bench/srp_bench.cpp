// Multiple reflections and the SRP attitude table (issue 29).
//
// srp.trace<N>: bounces 2..N of one step of the dish example (the ReflectionTracer alone, after
// the projection's solve), one thread, at the scenario's face density; items are the Embree rays
// it casts (the sources' Sun rays and the bounce rays), so items/s is rays/s on one core. The
// `dish_srp_pyrtx` scene scales the density so that the second bounce starts from about 40 401
// rays, pyRTX's published case (23 ms for 40 401 rays x 4 bounces, Embree 3, one thread).
//
// srp.table.<solver><N>: the whole table at 5 deg (2 701 rows, 2 522 distinct directions) for the
// default spacecraft with optical properties, on two threads: the projection with one bounce, the
// rays with three.
#include "bench_registry.hpp"

#include "umbra/projection/contour_projection_solver.hpp"
#include "umbra/raytrace/reflection_tracer.hpp"
#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/simulation.hpp"
#include "umbra/scenario/srp_table.hpp"

#include <tbb/global_control.h>

#include "support/srp_scenes.hpp"

#include <cmath>
#include <memory>
#include <string>

namespace umbra::bench {
namespace {

// pyRTX's case: a 201 x 201 grid of rays over the spacecraft.
constexpr double kPyrtxRays = 40401.0;

struct DishStep {
  Scenario scenario;
  StepState state;
  Illumination illumination;
};

const DishStep& dish_step() {
  static const DishStep step = [] {
    DishStep d;
    d.scenario = load_scenario(std::string(UMBRA_BENCH_EXAMPLES_DIR) + "/dish_srp.json");
    SpacecraftTimeline timeline(d.scenario, 0);
    d.state = timeline.replayed_state(26);  // as faces_bench: the dish and a wing lit
    ContourProjectionSolver solver(d.scenario.spacecraft[0].spacecraft);
    solver.solve(d.state.body, SolveOptions{false, true}, d.illumination);
    return d;
  }();
  return step;
}

ReflectedSrp trace_once(int bounces, double density) {
  const DishStep& d = dish_step();
  ReflectionOptions o;
  o.bounces = bounces;
  o.samples_per_m2 = density;
  ReflectionTracer tracer(d.scenario.spacecraft[0].spacecraft, o);
  ReflectedSrp out;
  tracer.trace(d.state.body, d.illumination, solar_flux_w_m2(d.state),
               d.scenario.spacecraft[0].spacecraft.srp->center_of_mass_m, out);
  return out;
}

// The density at which the second bounce starts from about kPyrtxRays rays: its rays grow with
// the density (one per lit sample and diffuse stratum).
double pyrtx_density() {
  const double base = dish_step().scenario.solver.face_samples_per_m2;
  const ReflectedSrp probe = trace_once(2, base);
  return base * kPyrtxRays / static_cast<double>(probe.rays);
}

void bm_trace(benchmark::State& state, int bounces, bool pyrtx) {
  tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  const DishStep& d = dish_step();
  ReflectionOptions o;
  o.bounces = bounces;
  o.samples_per_m2 = pyrtx ? pyrtx_density() : d.scenario.solver.face_samples_per_m2;
  ReflectionTracer tracer(d.scenario.spacecraft[0].spacecraft, o);
  const Vec3 com = d.scenario.spacecraft[0].spacecraft.srp->center_of_mass_m;
  const double flux = solar_flux_w_m2(d.state);
  ReflectedSrp out;
  for (auto _ : state) {
    tracer.trace(d.state.body, d.illumination, flux, com, out);
    benchmark::DoNotOptimize(out.escaped_w);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * (out.rays + out.source_rays));
  state.counters["bounce_rays"] = static_cast<double>(out.rays);
  state.counters["source_rays"] = static_cast<double>(out.source_rays);
  state.counters["samples_per_m2"] = o.samples_per_m2;
  state.counters["absorbed_share"] = out.reflected_w > 0 ? out.absorbed_w / out.reflected_w : 0.0;
}

void bm_table(benchmark::State& state, SolverMethod method, int bounces, int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
  const Scenario s = test::optical_default_scenario(bounces);
  SrpTableRequest request;
  request.step_deg = 5.0;
  request.method = method;
  long long directions = 0;
  for (auto _ : state) {
    const SrpTable table = srp_table(s, request);
    directions = table.directions;
    benchmark::DoNotOptimize(table.rows.back().force_per_flux);
  }
  state.SetItemsProcessed(state.iterations() * directions);
  state.counters["directions"] = static_cast<double>(directions);
}

}  // namespace

void register_srp(bool quick) {
  const SceneConfig dish{"dish_srp", 0};
  for (int bounces : {2, 3, 4}) {
    timed(benchmark::RegisterBenchmark(bench_name("srp.trace" + std::to_string(bounces), dish, 1).c_str(), bm_trace,
                                       bounces, false));
  }
  const SceneConfig pyrtx{"dish_srp_pyrtx", 0};
  for (int bounces : {2, 4}) {
    timed(benchmark::RegisterBenchmark(bench_name("srp.trace" + std::to_string(bounces), pyrtx, 1).c_str(), bm_trace,
                                       bounces, true));
  }
  if (quick) return;
  const SceneConfig table{"default", 5};
  timed(benchmark::RegisterBenchmark(bench_name("srp.table.proj1", table, 2).c_str(), bm_table,
                                     SolverMethod::projection, 1, 2))
      ->Iterations(3);
  timed(benchmark::RegisterBenchmark(bench_name("srp.table.ray3", table, 2).c_str(), bm_table, SolverMethod::raytrace,
                                     3, 2))
      ->Iterations(1);
}

}  // namespace umbra::bench
