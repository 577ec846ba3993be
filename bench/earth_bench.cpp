// The Earth's light (issue 27): the default scenario's step with every receiver (faces on, cells
// off as its run has them, and on), for both solvers, with and without the Earth's albedo and infrared at the default quadrature
// (kDefaultEarthDirections directions), one thread, so that the Earth's cost reads as a ratio to the
// Sun-only step in one run: issue 27 asks <= 5x for the projection and <= 10x for the rays
// (BENCHMARKS.md, "Earth radiation").
#include "bench_registry.hpp"

#include "umbra/flight/earth_radiation.hpp"
#include "umbra/flight/earth_surface.hpp"
#include "umbra/projection/contour_projection_solver.hpp"
#include "umbra/raytrace/embree_shadow_solver.hpp"
#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/simulation.hpp"

#include <tbb/global_control.h>

#include <memory>
#include <string>

namespace umbra::bench {
namespace {

// Step 10 of the default scenario (the faces bench's step), with its Earth source in the body frame.
struct EarthScene {
  Spacecraft craft;
  BodyFrameState sun_only;
  BodyFrameState with_earth;
  double face_samples_per_m2 = kDefaultFaceSamplesPerM2;
};

const EarthScene& earth_scene() {
  static const EarthScene scene = [] {
    const Scenario s = default_scenario();
    SpacecraftTimeline timeline(s, 0);
    const StepState st = timeline.replayed_state(10);
    EarthScene out;
    out.craft = s.spacecraft[0].spacecraft;
    out.sun_only = st.body;
    out.with_earth = st.body;
    out.face_samples_per_m2 = s.solver.face_samples_per_m2;
    const EarthRadiation earth(std::make_shared<ConstantAlbedo>(0.3), std::make_shared<ConstantEmission>(237.0));
    const Vec3 r_sun = st.sc_gcrf.r_m + st.sun_distance_m * (st.q_body_gcrf.conjugate() * st.body.sun_body);
    earth.source_gcrf(EarthRadiationInput::at(st.t, st.sc_gcrf.r_m, r_sun))
        .rotate_into(st.q_body_gcrf.toRotationMatrix(), out.with_earth.earth);
    return out;
  }();
  return scene;
}

void bm_earth(benchmark::State& state, bool rays, bool earth, bool cells, double earth_density) {
  tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  const EarthScene& sc = earth_scene();
  std::unique_ptr<ShadowSolver> solver;
  EmbreeShadowSolver* tracer = nullptr;
  if (rays) {
    RaytraceOptions o;
    o.face_samples_per_m2 = sc.face_samples_per_m2;
    o.earth_samples_per_m2 = earth_density;
    auto r = std::make_unique<EmbreeShadowSolver>(sc.craft, o);
    tracer = r.get();
    solver = std::move(r);
  } else {
    solver = std::make_unique<ContourProjectionSolver>(sc.craft);
  }
  const BodyFrameState& step = earth ? sc.with_earth : sc.sun_only;
  const SolveOptions options{cells, true};
  Illumination out;
  for (auto _ : state) {
    solver->solve(step, options, out);
    benchmark::DoNotOptimize(out.panels[0].earth_front);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());  // steps
  state.counters["directions"] = static_cast<double>(step.earth.directions.size());
  state.counters["receivers"] = static_cast<double>(solver->receivers().size());
  if (tracer != nullptr) state.counters["earth_rays"] = static_cast<double>(tracer->last_earth_ray_count());
  state.counters["front_w_m2"] = out.panels[0].earth_front.total_w_m2();
}

}  // namespace

void register_earth() {
  const SceneConfig config{"default", 0};
  // As `umbra run` solves the default scenario (faces on, no cells: it has no electrical layout),
  // and with the per-cell fractions as well.
  for (bool cells : {false, true}) {
    for (bool rays : {false, true}) {
      const std::string method = std::string(rays ? ".ray" : ".proj") + (cells ? ".cells" : "");
      timed(benchmark::RegisterBenchmark(bench_name("sun" + method, config, 1).c_str(), bm_earth, rays, false, cells,
                                         kDefaultEarthSamplesPerM2));
      timed(benchmark::RegisterBenchmark(bench_name("earth" + method, config, 1).c_str(), bm_earth, rays, true, cells,
                                         kDefaultEarthSamplesPerM2));
    }
  }
  // The rays on a coarser Earth grid (20 cm), for the trade of rays against the bound.
  timed(benchmark::RegisterBenchmark(bench_name("earth.ray.grid25", config, 1).c_str(), bm_earth, true, true, false, 25.0));
}

}  // namespace umbra::bench
