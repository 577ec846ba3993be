// Receivers (issue 18): the per-step cost of every body face and panel side with the panels, for
// both solvers, on the default spacecraft, the dish example, and the realistic CAD scenes, one
// thread. The rays are timed at several face densities, each with the largest lit-area error it
// makes against the exact projection on that step (counter max_err_m2) and its rays per step, so a
// reader can match the error; bench/report.py scales the step's time to 40 000 face rays, beside
// pyRTX's published 23 ms per 40 000-ray evaluation (4 bounces there, one here). On the default
// spacecraft the projection is also timed over a turn of the Sun, faces on and off.
#include "bench_registry.hpp"
#include "bench_scenes.hpp"

#include "umbra/projection/contour_projection_solver.hpp"
#include "umbra/raytrace/embree_shadow_solver.hpp"
#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/simulation.hpp"

#include <tbb/global_control.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

namespace umbra::bench {
namespace {

struct FacesScene {
  std::string name;
  Spacecraft craft;
  BodyFrameState state;
};

// A scenario's spacecraft at one of its steps (hinges and Sun as the run has them).
FacesScene from_scenario(const std::string& name, const Scenario& s, long long step) {
  SpacecraftTimeline timeline(s, 0);
  return {name, s.spacecraft[0].spacecraft, timeline.replayed_state(step).body};
}

const FacesScene& scene(const std::string& name) {
  static std::unique_ptr<FacesScene> cached;
  if (cached && cached->name == name) return *cached;
  cached.reset();
  if (name == "default") {
    cached = std::make_unique<FacesScene>(from_scenario(name, default_scenario(), 10));
  } else if (name == "dish_srp") {
    cached = std::make_unique<FacesScene>(
        from_scenario(name, load_scenario(std::string(UMBRA_BENCH_EXAMPLES_DIR) + "/dish_srp.json"), 26));
  } else {
    // The realistic scenes: the wing's plane through the body, 1000^2 cells.
    Spacecraft craft = make_scene(name, 1000);
    BodyFrameState state;
    state.sun_body = bench_sun();
    cached = std::make_unique<FacesScene>(FacesScene{name, std::move(craft), state});
  }
  return *cached;
}

double max_error_m2(const Illumination& a, const Illumination& b) {
  double worst = 0;
  for (size_t r = 0; r < a.faces.size(); ++r)
    worst = std::max(worst, std::abs(a.faces[r].lit_area_m2 - b.faces[r].lit_area_m2));
  return worst;
}

void bm_faces(benchmark::State& state, std::string name, int density, bool faces) {
  tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  const FacesScene& sc = scene(name);
  const SolveOptions options{false, faces};
  ContourProjectionSolver exact(sc.craft);
  const Illumination reference = exact.solve(sc.state, SolveOptions{false, true});
  std::unique_ptr<ShadowSolver> solver;
  EmbreeShadowSolver* rays = nullptr;
  if (density == 0) {
    solver = std::make_unique<ContourProjectionSolver>(sc.craft);
  } else {
    RaytraceOptions o;
    o.face_samples_per_m2 = density;
    auto r = std::make_unique<EmbreeShadowSolver>(sc.craft, o);
    rays = r.get();
    solver = std::move(r);
  }
  Illumination out;
  for (auto _ : state) {
    solver->solve(sc.state, options, out);
    benchmark::DoNotOptimize(out.panels[0].lit_fraction);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());  // steps
  state.counters["receivers"] = static_cast<double>(solver->receivers().size());
  if (faces && rays != nullptr) {
    const double face_rays = static_cast<double>(rays->last_face_ray_count());
    state.counters["face_rays"] = face_rays;
    state.counters["max_err_m2"] = max_error_m2(out, reference);
  }
}

// The projection over one turn of the Sun about the body's z axis (elevation 0.3) in 2000 steps, one
// step an iteration, with the receivers (`faces`) or the panels alone: the faces' per-step cost on
// a scene whose shadows move, where bm_faces repeats one step. The scene's panels stay at their pose
// of that step.
void bm_faces_turn(benchmark::State& state, std::string name, bool faces) {
  tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  const FacesScene& sc = scene(name);
  constexpr int kSteps = 2000;
  std::vector<BodyFrameState> turn(kSteps, sc.state);
  for (int i = 0; i < kSteps; ++i) {
    const double a = 2.0 * std::numbers::pi * i / kSteps;
    turn[static_cast<size_t>(i)].sun_body = Vec3(std::cos(a), std::sin(a), 0.3).normalized();
    turn[static_cast<size_t>(i)].sunlit_fraction = 1.0;  // the turn in full Sun, whatever the Earth does at that step
  }
  const SolveOptions options{false, faces};
  ContourProjectionSolver solver(sc.craft);
  Illumination out;
  size_t k = 0;
  for (auto _ : state) {
    solver.solve(turn[k], options, out);
    benchmark::DoNotOptimize(out.panels[0].lit_fraction);
    benchmark::ClobberMemory();
    k = (k + 1) % turn.size();
  }
  state.SetItemsProcessed(state.iterations());  // steps
  state.counters["receivers"] = static_cast<double>(solver.receivers().size());
  double lit = 0.0, shaded = 0.0;
  for (const BodyFrameState& step : turn) {
    solver.solve(step, options, out);
    lit += out.panels[0].lit_fraction;
    shaded += out.panels[0].shadow_area_m2 > 0 && out.panels[0].lit_fraction > 0 ? 1 : 0;
  }
  state.counters["mean_lit_fraction"] = lit / static_cast<double>(turn.size());
  state.counters["partly_shaded"] = shaded / static_cast<double>(turn.size());
}

}  // namespace

void register_faces(const std::vector<std::string>& scenes) {
  for (const std::string& name : scenes) {
    const SceneConfig config{name, 0};
    timed(benchmark::RegisterBenchmark(bench_name("panels.proj", config, 1).c_str(), bm_faces, name, 0, false));
    timed(benchmark::RegisterBenchmark(bench_name("faces.proj", config, 1).c_str(), bm_faces, name, 0, true));
    timed(benchmark::RegisterBenchmark(bench_name("panels.ray", config, 1).c_str(), bm_faces, name, 400, false));
    for (int density : {400, 2500, 10000}) {
      timed(benchmark::RegisterBenchmark(bench_name("faces.ray" + std::to_string(density), config, 1).c_str(),
                                         bm_faces, name, density, true));
    }
    if (name == "default") {
      for (bool faces : {false, true}) {
        const std::string group = faces ? "faces.proj.turn" : "panels.proj.turn";
        timed(benchmark::RegisterBenchmark(bench_name(group, config, 1).c_str(), bm_faces_turn, name, faces));
      }
    }
  }
}

}  // namespace umbra::bench
