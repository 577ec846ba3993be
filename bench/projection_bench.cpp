// Algorithm 2's step on the same scenes as the ray benchmarks: the area only, and with the exact
// per-cell lit fractions of the whole M x N grid.
#include "bench_registry.hpp"
#include "bench_scenes.hpp"

#include "umbra/projection/contour_projection_solver.hpp"

#include <memory>

namespace umbra::bench {
namespace {

struct ProjectionFixture {
  SceneConfig config;
  Spacecraft craft;
  std::unique_ptr<ContourProjectionSolver> solver;
};

ProjectionFixture& fixture(const SceneConfig& config) {
  static std::unique_ptr<ProjectionFixture> cached;
  if (!cached || cached->config.body != config.body || cached->config.cells != config.cells) {
    cached.reset();
    cached = std::make_unique<ProjectionFixture>();
    cached->config = config;
    cached->craft = make_scene(config.body, config.cells);
    cached->solver = std::make_unique<ContourProjectionSolver>(cached->craft);
  }
  return *cached;
}

void bm_projection(benchmark::State& state, SceneConfig config, bool cells) {
  ProjectionFixture& f = fixture(config);
  BodyFrameState step;
  step.sun_body = bench_sun();
  Illumination out;
  for (auto _ : state) {
    f.solver->solve(step, SolveOptions{cells}, out);
    benchmark::DoNotOptimize(out.panels[0].lit_fraction);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());  // steps
  state.counters["lit_fraction"] = out.panels[0].lit_fraction;
  state.counters["triangles"] = static_cast<double>(f.craft.parts[0].mesh.faces().size() + 2);
}

/// The area step over an orbit of a realistic scene (tracking_orbit()) in `steps` steps: one step
/// an iteration, the next Sun each time (95: 60 s steps of a 95-minute orbit, 3.8 deg; 1140: 5 s
/// steps, 0.32 deg, where the contour is updated from the last step's).
void bm_projection_orbit(benchmark::State& state, SceneConfig config, int steps) {
  ProjectionFixture& f = fixture(config);
  const std::vector<BodyFrameState> orbit = tracking_orbit(steps);
  Illumination out;
  size_t k = 0;
  for (auto _ : state) {
    f.solver->solve(orbit[k], SolveOptions{false}, out);
    benchmark::DoNotOptimize(out.panels[0].lit_fraction);
    k = (k + 1) % orbit.size();
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());  // steps
  // The mean over exactly one orbit, untimed, so that both solvers report the same steps.
  double lit = 0.0;
  for (const BodyFrameState& step : orbit) {
    f.solver->solve(step, SolveOptions{false}, out);
    lit += out.panels[0].lit_fraction;
  }
  state.counters["mean_lit_fraction"] = lit / static_cast<double>(orbit.size());
}

}  // namespace

void register_projection(const SceneConfig& scene) {
  timed(benchmark::RegisterBenchmark(bench_name("proj.area", scene, 1).c_str(), bm_projection, scene, false));
  timed(benchmark::RegisterBenchmark(bench_name("proj.cells", scene, 1).c_str(), bm_projection, scene, true));
  if (scene.body.starts_with("cad_")) {
    timed(benchmark::RegisterBenchmark(bench_name("proj.orbit", scene, 1).c_str(), bm_projection_orbit, scene, 95));
    timed(benchmark::RegisterBenchmark(bench_name("proj.orbit5s", scene, 1).c_str(), bm_projection_orbit, scene, 1140));
  }
}

}  // namespace umbra::bench
