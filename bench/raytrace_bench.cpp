// The ray path against raw Embree on the same rays: rtcOccluded16 over pre-generated 4 x 4 tiles
// (rays already in memory, nothing to build), rtcOccluded1 one ray per call, and Umbra's
// EmbreeShadowSolver step (rays generated, traced, mask and areas written), full and adaptive.
#include "bench_registry.hpp"
#include "bench_scenes.hpp"

#include "umbra/model/error.hpp"
#include "umbra/raytrace/embree_shadow_solver.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <memory>

namespace umbra::bench {
namespace {

constexpr int kPacketSize = 16;
// Tiles per TBB task for the raw loops: 1024 rays, the solver's own grain (kMinRaysPerTask).
constexpr size_t kRawGrainTiles = 64;

RTCDevice raw_device() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice("verbose=0");
    UMBRA_CHECK(d != nullptr);
    return d;
  }();
  return device;
}

/// How the raw scene is laid out: the question being which Embree set-up Umbra's per-step
/// flexibility (moving panels) costs against.
enum class RawLayout {
  kStatic,        ///< one static geometry, default flags: Embree at its fastest, not watertight
  kStaticRobust,  ///< one static geometry, RTC_SCENE_FLAG_ROBUST: Umbra's ray semantics
  kUmbra,         ///< Umbra's previous layout: body + one geometry per panel, DYNAMIC | ROBUST, LOW
  kBodyOnly,      ///< Umbra's body scene: the body's triangles alone, static, ROBUST
};

RTCGeometry new_triangles(RTCDevice device, const RaySet& rays, size_t first_face, size_t face_count) {
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), rays.vertices.size() / 3));
  auto* f = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), face_count));
  std::copy(rays.vertices.begin(), rays.vertices.end(), v);
  std::copy_n(rays.faces.begin() + static_cast<std::ptrdiff_t>(3 * first_face), 3 * face_count, f);
  return geometry;
}

/// A scene of the same triangles as Umbra's, centred the same way.
RTCScene build_raw_scene(const RaySet& rays, RawLayout layout) {
  RTCDevice device = raw_device();
  RTCScene scene = rtcNewScene(device);
  const size_t faces = rays.faces.size() / 3;
  if (layout == RawLayout::kUmbra) {
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_DYNAMIC | RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_LOW);
    const size_t body_faces = faces - 2;  // make_rays appends the panel's two triangles last
    RTCGeometry body = new_triangles(device, rays, 0, body_faces);
    rtcSetGeometryBuildQuality(body, RTC_BUILD_QUALITY_MEDIUM);
    RTCGeometry panel = new_triangles(device, rays, body_faces, 2);
    rtcSetGeometryBuildQuality(panel, RTC_BUILD_QUALITY_REFIT);
    for (RTCGeometry g : {body, panel}) {
      rtcCommitGeometry(g);
      rtcAttachGeometry(scene, g);
      rtcReleaseGeometry(g);
    }
  } else {
    if (layout != RawLayout::kStatic) rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
    // make_rays appends the panel's two triangles last.
    RTCGeometry geometry = new_triangles(device, rays, 0, layout == RawLayout::kBodyOnly ? faces - 2 : faces);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene, geometry);
    rtcReleaseGeometry(geometry);
  }
  rtcCommitScene(scene);
  UMBRA_CHECK(rtcGetDeviceError(device) == RTC_ERROR_NONE);
  return scene;
}

/// Lane i of the ray set as one Embree ray, unoccluded so far.
RTCRay single_ray(const RaySet& rays, size_t i) {
  RTCRay r{};
  r.org_x = rays.org_x[i];
  r.org_y = rays.org_y[i];
  r.org_z = rays.org_z[i];
  r.dir_x = rays.dir[0];
  r.dir_y = rays.dir[1];
  r.dir_z = rays.dir[2];
  r.tfar = std::numeric_limits<float>::infinity();
  r.mask = ~0u;
  return r;
}

/// Everything the ray benchmarks of one scene share, built once (outside every timed loop) and kept
/// while consecutive benchmarks use the same scene.
struct RayFixture {
  SceneConfig config;
  Spacecraft craft;
  Vec3 sun;
  RaySet rays;
  RTCScene scenes[4] = {nullptr, nullptr, nullptr, nullptr};  // by RawLayout
  std::vector<RTCRay16> packets;                              // RTC_ALIGN(64) by declaration; C++17 new honours it
  struct alignas(64) ValidMask {                              // rtcOccluded16 requires its valid mask 64-byte aligned
    std::int32_t lanes[kPacketSize];
  };
  std::vector<ValidMask> valid;
  std::vector<RTCRay> singles;
  std::unique_ptr<EmbreeShadowSolver> umbra;
  std::unique_ptr<EmbreeShadowSolver> umbra_nocull;
  std::unique_ptr<EmbreeShadowSolver> adaptive;

  ~RayFixture() {
    for (RTCScene s : scenes) {
      if (s != nullptr) rtcReleaseScene(s);
    }
  }

  RTCScene scene(RawLayout layout) {
    RTCScene& s = scenes[static_cast<int>(layout)];
    if (s == nullptr) s = build_raw_scene(rays, layout);
    return s;
  }

  std::vector<RTCRay16>& packet_rays() {
    if (packets.empty()) {
      packets.resize(static_cast<size_t>(rays.tiles));
      valid.resize(packets.size());
      for (size_t t = 0; t < valid.size(); ++t) std::copy_n(&rays.valid[t * kPacketSize], kPacketSize, valid[t].lanes);
      for (size_t t = 0; t < packets.size(); ++t) {
        RTCRay16& r = packets[t];
        for (int l = 0; l < kPacketSize; ++l) {
          const size_t i = t * kPacketSize + l;
          r.org_x[l] = rays.org_x[i];
          r.org_y[l] = rays.org_y[i];
          r.org_z[l] = rays.org_z[i];
          r.tnear[l] = 0.0f;
          r.dir_x[l] = rays.dir[0];
          r.dir_y[l] = rays.dir[1];
          r.dir_z[l] = rays.dir[2];
          r.time[l] = 0.0f;
          r.tfar[l] = std::numeric_limits<float>::infinity();
          r.mask[l] = ~0u;
          r.id[l] = static_cast<unsigned>(l);
          r.flags[l] = 0;
        }
      }
    }
    return packets;
  }

  std::vector<RTCRay>& single_rays() {
    if (singles.empty()) {
      for (size_t i = 0; i < rays.valid.size(); ++i) {
        if (rays.valid[i] == 0) continue;
        singles.push_back(single_ray(rays, i));
      }
    }
    return singles;
  }

  EmbreeShadowSolver& adaptive_solver() {
    if (!adaptive) {
      RaytraceOptions options;
      options.adaptive = true;
      adaptive = std::make_unique<EmbreeShadowSolver>(craft, options);
    }
    return *adaptive;
  }

  EmbreeShadowSolver& solver(bool cull) {
    std::unique_ptr<EmbreeShadowSolver>& s = cull ? umbra : umbra_nocull;
    if (!s) {
      RaytraceOptions options;
      options.cull = cull;
      s = std::make_unique<EmbreeShadowSolver>(craft, options);
    }
    return *s;
  }
};

RayFixture& fixture(const SceneConfig& config) {
  return cached_fixture<RayFixture>(config, [&](RayFixture& f) {
    f.craft = make_scene(config.body, config.cells);
    f.sun = bench_sun();
    f.rays = make_rays(f.craft, f.sun);
  });
}

void set_common_counters(benchmark::State& state, const RayFixture& f, long long rays_per_step, long long blocked) {
  state.SetItemsProcessed(state.iterations() * rays_per_step);
  state.counters["rays"] = static_cast<double>(rays_per_step);
  state.counters["blocked"] = static_cast<double>(blocked);
  state.counters["triangles"] = static_cast<double>(f.rays.faces.size() / 3);
}

/// rtcOccluded16 over the pre-generated tiles; tfar is reset after each trace (Embree writes -inf
/// into it for a blocked ray), which is part of consuming the result.
void bm_raw16(benchmark::State& state, SceneConfig config, int threads, RawLayout layout) {
  RayFixture& f = fixture(config);
  RTCScene scene = f.scene(layout);
  std::vector<RTCRay16>& packets = f.packet_rays();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
  long long blocked = 0;
  for (auto _ : state) {
    std::atomic<long long> step_blocked{0};
    tbb::parallel_for(tbb::blocked_range<size_t>(0, packets.size(), kRawGrainTiles),
                      [&](const tbb::blocked_range<size_t>& range) {
                        RTCIntersectContext context;
                        rtcInitIntersectContext(&context);
                        context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
                        long long local = 0;
                        for (size_t t = range.begin(); t < range.end(); ++t) {
                          RTCRay16& r = packets[t];
                          const std::int32_t* v = f.valid[t].lanes;
                          rtcOccluded16(v, scene, &context, &r);
                          for (int l = 0; l < kPacketSize; ++l) {
                            local += (v[l] != 0 && r.tfar[l] < 0.0f) ? 1 : 0;
                            r.tfar[l] = std::numeric_limits<float>::infinity();
                          }
                        }
                        step_blocked += local;
                      });
    blocked = step_blocked.load();
    benchmark::DoNotOptimize(blocked);
  }
  set_common_counters(state, f, f.rays.ray_count(), blocked);
}

/// rtcOccluded1, one pre-generated ray per call.
void bm_raw1(benchmark::State& state, SceneConfig config, int threads) {
  RayFixture& f = fixture(config);
  RTCScene scene = f.scene(RawLayout::kStaticRobust);
  std::vector<RTCRay>& rays = f.single_rays();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
  long long blocked = 0;
  for (auto _ : state) {
    std::atomic<long long> step_blocked{0};
    tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), kRawGrainTiles * kPacketSize),
                      [&](const tbb::blocked_range<size_t>& range) {
                        RTCIntersectContext context;
                        rtcInitIntersectContext(&context);
                        long long local = 0;
                        for (size_t i = range.begin(); i < range.end(); ++i) {
                          RTCRay& r = rays[i];
                          rtcOccluded1(scene, &context, &r);
                          local += r.tfar < 0.0f ? 1 : 0;
                          r.tfar = std::numeric_limits<float>::infinity();
                        }
                        step_blocked += local;
                      });
    blocked = step_blocked.load();
    benchmark::DoNotOptimize(blocked);
  }
  set_common_counters(state, f, f.rays.ray_count(), blocked);
}

/// The timed loop of the solver benchmarks: one solve() of the fixture's step per iteration on
/// `threads` threads, the mask kept when `cells`. Returns the last step's result.
Illumination time_solver_steps(benchmark::State& state, const RayFixture& f, EmbreeShadowSolver& solver, int threads,
                               bool cells) {
  BodyFrameState step;
  step.sun_body = f.sun;
  Illumination out;
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
  for (auto _ : state) {
    solver.solve(step, SolveOptions{cells}, out);
    benchmark::DoNotOptimize(out.panels[0].lit_fraction);
    benchmark::ClobberMemory();
  }
  return out;
}

/// Umbra's whole ray step: rays generated, traced, per-cell mask (when `cells`) and areas written.
/// With `cull` false every ray goes through Embree, as in the raw loops: the ratio to ray.raw16 is
/// then the cost of Umbra's own work per ray (origins, masks, sums).
void bm_umbra(benchmark::State& state, SceneConfig config, int threads, bool cells, bool cull) {
  RayFixture& f = fixture(config);
  const Illumination out = time_solver_steps(state, f, f.solver(cull), threads, cells);
  const double rays = static_cast<double>(f.rays.ray_count());
  set_common_counters(state, f, f.rays.ray_count(), std::llround((1.0 - out.panels[0].lit_fraction) * rays));
}

/// The adaptive mode's step (default spacing), mask written. Items are the cells of the step, so
/// items_per_second compares with the full step's directly; `rays` is what it actually traced.
void bm_adaptive(benchmark::State& state, SceneConfig config, int threads) {
  RayFixture& f = fixture(config);
  EmbreeShadowSolver& solver = f.adaptive_solver();
  const Illumination out = time_solver_steps(state, f, solver, threads, true);
  const double cells = static_cast<double>(f.rays.ray_count());
  set_common_counters(state, f, f.rays.ray_count(), std::llround((1.0 - out.panels[0].lit_fraction) * cells));
  state.counters["rays"] = static_cast<double>(solver.last_ray_count());
}

/// Umbra's area step over an orbit of a realistic scene (tracking_orbit()), as proj.orbit: one
/// step an iteration, the next Sun each time, 1 thread.
void bm_umbra_orbit(benchmark::State& state, SceneConfig config) {
  RayFixture& f = fixture(config);
  EmbreeShadowSolver& solver = f.solver(true);
  const std::vector<BodyFrameState> orbit = tracking_orbit();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
  time_orbit_steps(state, solver, orbit);
}

}  // namespace

std::vector<std::uint8_t> embree_reference(const RaySet& rays, const std::vector<size_t>& lanes) {
  RTCScene scene = build_raw_scene(rays, RawLayout::kStaticRobust);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  std::vector<std::uint8_t> blocked;
  for (size_t i : lanes) {
    RTCRay r = single_ray(rays, i);
    rtcOccluded1(scene, &context, &r);
    blocked.push_back(r.tfar < 0.0f ? 1 : 0);
  }
  rtcReleaseScene(scene);
  return blocked;
}

void register_raytrace(const SceneConfig& scene, const std::vector<int>& threads) {
  auto add = [](const std::string& name, auto&&... args) {
    timed(benchmark::RegisterBenchmark(name.c_str(), std::forward<decltype(args)>(args)...));
  };
  for (int t : threads) add(bench_name("ray.raw16", scene, t), bm_raw16, scene, t, RawLayout::kStaticRobust);
  // rtcOccluded1 needs its own 48 bytes a ray: left out of the 10-million-ray grid.
  if (scene.cells <= 1000) add(bench_name("ray.raw1", scene, 1), bm_raw1, scene, 1);
  for (int t : threads) add(bench_name("ray.umbra", scene, t), bm_umbra, scene, t, true, true);
  for (int t : threads) add(bench_name("ray.adaptive", scene, t), bm_adaptive, scene, t);
  if (scene.cells == 1000) {
    // Where the time goes (BENCHMARKS.md, "decomposed"): scene layouts and Umbra's own switches.
    add(bench_name("ray.raw16fast", scene, 1), bm_raw16, scene, 1, RawLayout::kStatic);
    add(bench_name("ray.raw16dyn", scene, 1), bm_raw16, scene, 1, RawLayout::kUmbra);
    add(bench_name("ray.raw16body", scene, 1), bm_raw16, scene, 1, RawLayout::kBodyOnly);
    add(bench_name("ray.umbra.nocull", scene, 1), bm_umbra, scene, 1, true, false);
    add(bench_name("ray.umbra.area", scene, 1), bm_umbra, scene, 1, false, true);
  }
}

void register_raytrace_steps(const SceneConfig& scene) {
  auto add = [](const std::string& name, auto&&... args) {
    timed(benchmark::RegisterBenchmark(name.c_str(), std::forward<decltype(args)>(args)...));
  };
  add(bench_name("ray.raw16", scene, 1), bm_raw16, scene, 1, RawLayout::kStaticRobust);
  add(bench_name("ray.umbra", scene, 1), bm_umbra, scene, 1, true, true);
  add(bench_name("ray.umbra.area", scene, 1), bm_umbra, scene, 1, false, true);
  add(bench_name("ray.orbit", scene, 1), bm_umbra_orbit, scene);
}

}  // namespace umbra::bench
