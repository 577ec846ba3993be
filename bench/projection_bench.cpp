// Algorithm 2's step on the same scenes as the ray benchmarks: the area only, and with the exact
// per-cell lit fractions of the whole M x N grid.
#include "bench_registry.hpp"
#include "bench_scenes.hpp"

#include "internal/contour_shadow.hpp"
#include "internal/panel_frame.hpp"
#include "umbra/projection/contour_projection_solver.hpp"

#include <map>
#include <memory>
#include <string>

namespace umbra::bench {
namespace {

struct ProjectionFixture {
  SceneConfig config;
  Spacecraft craft;
  std::unique_ptr<ContourProjectionSolver> solver;
};

ProjectionFixture& fixture(const SceneConfig& config) {
  return cached_fixture<ProjectionFixture>(config, [&](ProjectionFixture& f) {
    f.craft = make_scene(config.body, config.cells);
    f.solver = std::make_unique<ContourProjectionSolver>(f.craft);
  });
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
  time_orbit_steps(state, *f.solver, orbit);
}

/// How bm_contour_orbit takes each step's contour.
enum class ContourMode {
  walk,    // the whole contour, walked from scratch every step
  update,  // the whole contour, updated from the last step's whatever the Sun's move
  near,    // the walk for this panel alone (classify_for), what the solver takes for one panel
};

/// ContourShadow alone over the orbit in `steps` steps, the contour and the loops for the tracking
/// wing each step: the last contour updated every step (`update`) against the walk from scratch
/// every step, the measurement behind kCoherentMaxAngleDeg, and the walk of what can shade the
/// wing alone (`near`). The faces count as the solver counts them: the lit ones of a consistently
/// wound mesh (the bench's meshes are wound outward), every one otherwise.
void bm_contour_orbit(benchmark::State& state, SceneConfig config, int steps, ContourMode mode) {
  ProjectionFixture& f = fixture(config);
  const TriangleMesh& mesh = f.craft.parts[0].mesh;
  const std::vector<BodyFrameState> orbit = tracking_orbit(steps);
  std::vector<PanelFrame> frames;
  for (const BodyFrameState& step : orbit) {
    frames.emplace_back(f.craft.panels[0].transformed(step.panel_poses[0]), step.sun_body, 1e-12 * mesh.scale());
  }
  ContourShadow shadow(mesh,
                       mesh.is_consistently_wound() ? ContourShadow::Counted::lit_only : ContourShadow::Counted::all, 1,
                       180.0);
  ShadowRegion loops;
  auto step = [&](size_t k) {
    switch (mode) {
      case ContourMode::walk:
        shadow.classify_from_scratch(orbit[k].sun_body);
        break;
      case ContourMode::update:
        shadow.classify(orbit[k].sun_body);
        break;
      case ContourMode::near:
        shadow.classify_for(orbit[k].sun_body, frames[k]);
        break;
    }
    loops.clear();
    return shadow.loops(frames[k], loops);
  };
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(step(k));
    k = (k + 1) % orbit.size();
  }
  state.SetItemsProcessed(state.iterations());  // steps
  // The work of a step, averaged over one orbit (untimed): where the time goes (BENCHMARKS.md).
  std::map<std::string, double> work;
  for (size_t i = 0; i < orbit.size(); ++i) {
    step(i);
    const ContourShadow::Work& w = shadow.work();
    work["cone_nodes"] += static_cast<double>(w.cone_nodes);
    work["cross_edges"] += static_cast<double>(w.cross_edges);
    work["contour"] += static_cast<double>(shadow.contour_half_edges());
    work["box_nodes"] += static_cast<double>(w.box_nodes);
    work["cut_faces"] += static_cast<double>(shadow.cut_faces());
    work["arcs"] += static_cast<double>(w.arcs);
    work["changed_faces"] += static_cast<double>(w.changed_faces);
    work["outer_nodes"] += static_cast<double>(w.outer_nodes);
    work["chords"] += static_cast<double>(w.chords);
  }
  for (const auto& [name, total] : work) state.counters[name] = total / static_cast<double>(orbit.size());
}

}  // namespace

void register_projection(const SceneConfig& scene) {
  timed(benchmark::RegisterBenchmark(bench_name("proj.area", scene, 1).c_str(), bm_projection, scene, false));
  timed(benchmark::RegisterBenchmark(bench_name("proj.cells", scene, 1).c_str(), bm_projection, scene, true));
  if (scene.body.starts_with("cad_")) {
    timed(benchmark::RegisterBenchmark(bench_name("proj.orbit", scene, 1).c_str(), bm_projection_orbit, scene, 95));
    timed(benchmark::RegisterBenchmark(bench_name("proj.orbit5s", scene, 1).c_str(), bm_projection_orbit, scene, 1140));
    if (scene.body == "cad_sphere10k" || scene.body == "cad_sphere100k" || scene.body == "cad_torus100k" ||
        scene.body == "cad_soup200k") {
      // 60 s, 20 s and 5 s steps of the 95-minute orbit: 3.8, 1.3 and 0.32 deg.
      for (int steps : {95, 285, 1140}) {
        for (ContourMode mode : {ContourMode::walk, ContourMode::update}) {
          const std::string group =
              std::string(mode == ContourMode::update ? "contour.update" : "contour.walk") + std::to_string(steps);
          timed(benchmark::RegisterBenchmark(bench_name(group, scene, 1).c_str(), bm_contour_orbit, scene, steps, mode));
        }
      }
      timed(benchmark::RegisterBenchmark(bench_name("contour.near95", scene, 1).c_str(), bm_contour_orbit, scene, 95,
                                         ContourMode::near));
    }
  }
}

}  // namespace umbra::bench
