// Umbra's benchmark program: both algorithms, the raw Embree baselines and the peers, timed in one
// run on the same scenes, so that their ratios come from one measurement. The documented way to
// run it (table with the ratio columns, and JSON) is bench/run_benchmarks.sh; see BENCHMARKS.md.
//
//   build/bench/solver_bench                      the full sweep
//   build/bench/solver_bench --quick              1000^2 cells only, box and 100k sphere
//   build/bench/solver_bench --benchmark_filter=ray.umbra/   any Google Benchmark flag
#include "bench_registry.hpp"
#include "bench_scenes.hpp"

#include <cstring>

namespace umbra::bench {

std::string bench_name(const std::string& group, const SceneConfig& scene, int threads) {
  return group + "/" + scene.body + "/" + std::to_string(scene.cells) + "/t" + std::to_string(threads);
}

benchmark::internal::Benchmark* timed(benchmark::internal::Benchmark* b) {
  return b->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
}

void time_orbit_steps(benchmark::State& state, ShadowSolver& solver, const std::vector<BodyFrameState>& orbit) {
  Illumination out;
  size_t k = 0;
  for (auto _ : state) {
    solver.solve(orbit[k], SolveOptions{false}, out);
    benchmark::DoNotOptimize(out.panels[0].lit_fraction);
    k = (k + 1) % orbit.size();
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());  // steps
  double lit = 0.0;
  for (const BodyFrameState& step : orbit) {
    solver.solve(step, SolveOptions{false}, out);
    lit += out.panels[0].lit_fraction;
  }
  state.counters["mean_lit_fraction"] = lit / static_cast<double>(orbit.size());
}

namespace {

void register_all(bool quick) {
  const std::vector<int> threads = {1, 2};
  std::vector<SceneConfig> scenes;
  // The cell sweep on the smallest and the largest body, then the triangle sweep at 1000^2.
  const std::vector<int> cell_sweep = quick ? std::vector<int>{1000} : std::vector<int>{100, 316, 1000, 3162};
  for (const char* body : {"box12", "sphere100k"}) {
    for (int cells : cell_sweep) scenes.push_back({body, cells});
  }
  if (!quick) {
    for (const char* body : {"sphere1k", "sphere10k"}) scenes.push_back({body, 1000});
  }
  for (const SceneConfig& scene : scenes) {
    register_raytrace(scene, threads);
#if UMBRA_BENCH_HAVE_PROJECTION_SOLVER
    register_projection(scene);
#endif
    if (scene.cells == 1000) register_peers(scene);
  }
  // The realistic scenes (the wing's plane through the body): one thread, 1000^2 cells.
  for (const std::string& body : tracking_body_names()) {
    const SceneConfig scene{body, 1000};
    register_raytrace_steps(scene);
#if UMBRA_BENCH_HAVE_PROJECTION_SOLVER
    register_projection(scene);
#endif
  }
#if UMBRA_BENCH_HAVE_PROJECTION_SOLVER
  register_faces(quick ? std::vector<std::string>{"default", "dish_srp"}
                       : std::vector<std::string>{"default", "dish_srp", "cad_box12", "cad_dish25k", "cad_soup200k"});
  register_srp(quick);
  register_earth();
#endif
  register_power();
  register_runs(quick);
}

}  // namespace
}  // namespace umbra::bench

int main(int argc, char** argv) {
  bool quick = false;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
    } else {
      args.push_back(argv[i]);
    }
  }
  int count = static_cast<int>(args.size());
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
  umbra::bench::register_all(quick);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
