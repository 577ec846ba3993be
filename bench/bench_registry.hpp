#pragma once
// How the benchmark files of this folder register themselves, so that main() controls the order
// (the scenes are built once and shared by consecutive benchmarks) and the sweep.

#include <benchmark/benchmark.h>

#include "umbra/model/illumination.hpp"

#include <memory>
#include <string>
#include <vector>

namespace umbra::bench {

/// One scene of the sweep: a body (bench_scenes.hpp) and the panel's cells per side.
struct SceneConfig {
  std::string body;
  int cells = 0;
};

/// The fixture of `config`'s scene, built by build(fixture) when the scene changes and kept for the
/// benchmarks of the same scene that follow (main() registers them consecutively). The previous
/// scene's fixture is freed first, so that two large scenes never sit in memory at once. Each call
/// site (its `build`) has its own cache.
template <class Fixture, class Build>
Fixture& cached_fixture(const SceneConfig& config, Build build) {
  static std::unique_ptr<Fixture> cached;
  if (!cached || cached->config.body != config.body || cached->config.cells != config.cells) {
    cached.reset();
    cached = std::make_unique<Fixture>();
    cached->config = config;
    build(*cached);
  }
  return *cached;
}

/// Benchmark names read `<group>/<body>/<cells>/t<threads>`; bench/report.py parses them.
std::string bench_name(const std::string& group, const SceneConfig& scene, int threads);

/// Every benchmark here reports wall-clock time (the solvers run on several threads, and Google
/// Benchmark's CPU time would count only the calling one), in milliseconds, and the CPU time of
/// the whole process: on a shared machine the wall-clock ratio of 2 to 1 thread depends on
/// whether the second core is free, the CPU-time ratio shows what the second thread cost.
benchmark::internal::Benchmark* timed(benchmark::internal::Benchmark* b);

/// Times `solver` one step an iteration over `orbit` (the next Sun each time; totals only), then
/// solves exactly one orbit untimed for the `mean_lit_fraction` counter, so that every solver
/// reports the same steps whatever its iteration count.
void time_orbit_steps(benchmark::State& state, ShadowSolver& solver, const std::vector<BodyFrameState>& orbit);

/// Each adds its benchmarks for one scene, at each thread count of `threads` where that matters.
void register_raytrace(const SceneConfig& scene, const std::vector<int>& threads);
void register_projection(const SceneConfig& scene);
/// The ray step alone (raw rtcOccluded16, Umbra with the mask, Umbra with totals only), 1 thread.
void register_raytrace_steps(const SceneConfig& scene);
/// CGAL AABB tree and brute-force peers (1 thread, a subsample of the scene's rays).
void register_peers(const SceneConfig& scene);
/// Receivers (body faces and panel sides) with the panels, both solvers, rays at several face
/// densities with their error against the projection, 1 thread; `scenes` are "default",
/// "dish_srp" (the example) or realistic scene names.
void register_faces(const std::vector<std::string>& scenes);
/// The power model's step on a 200 x 100-cell panel, fully lit and with a slanted shadow edge.
void register_power();
/// Whole runs through the time loop: a day and (unless `quick`) a year at 60 s steps.
void register_runs(bool quick);
/// Multiple reflections on the dish example (bounces 2..4, one thread, and at pyRTX's ray count)
/// and (unless `quick`) the SRP table at 5 deg on two threads.
void register_srp(bool quick);
/// The default scenario's step with faces, with and without the Earth's light, both solvers, 1 thread.
void register_earth();

}  // namespace umbra::bench
