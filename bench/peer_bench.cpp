// Peers a C++ engineer would otherwise reach for, on the same rays as the Embree benchmarks: CGAL's
// AABB tree (exact predicates, inexact constructions; only built when CGAL is found) and a
// brute-force Moller-Trumbore loop over every triangle. Both are far slower, so each traces an
// evenly spaced subsample of the scene's rays and reports per-ray throughput (items = rays); the
// `disagree` counter is how many sampled rays it answers differently from Embree (robust mode).
#include "bench_registry.hpp"
#include "bench_scenes.hpp"

#if UMBRA_BENCH_HAVE_CGAL
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#endif

#include <algorithm>
#include <cmath>
#include <memory>

namespace umbra::bench {
namespace {

// Subsample sizes: enough rays for a stable rate, few enough that one iteration stays near 10 ms.
constexpr long long kCgalRays = 20000;
constexpr double kBruteRayTriangleTests = 2e7;

/// Indices (into RaySet's lanes) of about `target` valid rays spread evenly over the panel; the
/// stride is odd so the samples do not line up with the 4-lane tile rows.
std::vector<size_t> subsample(const RaySet& rays, long long target) {
  std::vector<size_t> valid;
  for (size_t i = 0; i < rays.valid.size(); ++i) {
    if (rays.valid[i] != 0) valid.push_back(i);
  }
  const size_t stride = std::max<size_t>(1, valid.size() / static_cast<size_t>(std::max(1LL, target))) | 1;
  std::vector<size_t> picked;
  for (size_t i = 0; i < valid.size(); i += stride) picked.push_back(valid[i]);
  return picked;
}

struct PeerFixture {
  SceneConfig config;
  RaySet rays;
};

PeerFixture& fixture(const SceneConfig& config) {
  return cached_fixture<PeerFixture>(config, [&](PeerFixture& f) {
    const Spacecraft craft = make_scene(config.body, config.cells);
    f.rays = make_rays(craft, bench_sun());
  });
}

void set_peer_counters(benchmark::State& state, const RaySet& rays, const std::vector<size_t>& sample,
                       const std::vector<std::uint8_t>& answer) {
  const std::vector<std::uint8_t> reference = embree_reference(rays, sample);
  long long disagree = 0;
  long long blocked = 0;
  for (size_t i = 0; i < sample.size(); ++i) {
    disagree += answer[i] != reference[i] ? 1 : 0;
    blocked += answer[i];
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long long>(sample.size()));
  state.counters["rays"] = static_cast<double>(sample.size());
  state.counters["blocked"] = static_cast<double>(blocked);
  state.counters["disagree"] = static_cast<double>(disagree);
  state.counters["triangles"] = static_cast<double>(rays.faces.size() / 3);
}

/// Moller and Trumbore (1997), "Fast, minimum storage ray-triangle intersection", two-sided, any
/// hit with t > 0, in float like Embree. Triangles in structure-of-arrays form: v0, e1, e2.
struct BruteForce {
  std::vector<float> v0x, v0y, v0z, e1x, e1y, e1z, e2x, e2y, e2z;

  explicit BruteForce(const RaySet& rays) {
    for (size_t f = 0; f < rays.faces.size(); f += 3) {
      const float* a = &rays.vertices[3 * rays.faces[f]];
      const float* b = &rays.vertices[3 * rays.faces[f + 1]];
      const float* c = &rays.vertices[3 * rays.faces[f + 2]];
      v0x.push_back(a[0]), v0y.push_back(a[1]), v0z.push_back(a[2]);
      e1x.push_back(b[0] - a[0]), e1y.push_back(b[1] - a[1]), e1z.push_back(b[2] - a[2]);
      e2x.push_back(c[0] - a[0]), e2y.push_back(c[1] - a[1]), e2z.push_back(c[2] - a[2]);
    }
  }

  bool occluded(float ox, float oy, float oz, float dx, float dy, float dz) const {
    const size_t n = v0x.size();
    for (size_t i = 0; i < n; ++i) {
      const float px = dy * e2z[i] - dz * e2y[i];
      const float py = dz * e2x[i] - dx * e2z[i];
      const float pz = dx * e2y[i] - dy * e2x[i];
      const float det = e1x[i] * px + e1y[i] * py + e1z[i] * pz;
      if (std::abs(det) < 1e-12f) continue;  // ray parallel to the triangle's plane
      const float inv = 1.0f / det;
      const float tx = ox - v0x[i], ty = oy - v0y[i], tz = oz - v0z[i];
      const float u = (tx * px + ty * py + tz * pz) * inv;
      if (u < 0.0f || u > 1.0f) continue;
      const float qx = ty * e1z[i] - tz * e1y[i];
      const float qy = tz * e1x[i] - tx * e1z[i];
      const float qz = tx * e1y[i] - ty * e1x[i];
      const float v = (dx * qx + dy * qy + dz * qz) * inv;
      if (v < 0.0f || u + v > 1.0f) continue;
      const float t = (e2x[i] * qx + e2y[i] * qy + e2z[i] * qz) * inv;
      if (t > 0.0f) return true;
    }
    return false;
  }
};

void bm_brute(benchmark::State& state, SceneConfig config) {
  PeerFixture& f = fixture(config);
  const RaySet& rays = f.rays;
  const BruteForce brute(rays);
  const auto target = static_cast<long long>(kBruteRayTriangleTests / static_cast<double>(brute.v0x.size()));
  const std::vector<size_t> sample = subsample(rays, std::clamp(target, 200LL, 200000LL));
  std::vector<std::uint8_t> answer(sample.size());
  for (auto _ : state) {
    for (size_t i = 0; i < sample.size(); ++i) {
      const size_t r = sample[i];
      answer[i] = brute.occluded(rays.org_x[r], rays.org_y[r], rays.org_z[r], rays.dir[0], rays.dir[1], rays.dir[2]);
    }
    benchmark::DoNotOptimize(answer.data());
    benchmark::ClobberMemory();
  }
  set_peer_counters(state, rays, sample, answer);
}

#if UMBRA_BENCH_HAVE_CGAL
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangles = std::vector<Kernel::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

void bm_cgal(benchmark::State& state, SceneConfig config) {
  PeerFixture& f = fixture(config);
  const RaySet& rays = f.rays;
  Triangles triangles;
  auto point = [&](std::uint32_t v) {
    return Kernel::Point_3(rays.vertices[3 * v], rays.vertices[3 * v + 1], rays.vertices[3 * v + 2]);
  };
  for (size_t i = 0; i < rays.faces.size(); i += 3) {
    triangles.emplace_back(point(rays.faces[i]), point(rays.faces[i + 1]), point(rays.faces[i + 2]));
  }
  Tree tree(triangles.begin(), triangles.end());
  tree.build();
  const Kernel::Vector_3 dir(rays.dir[0], rays.dir[1], rays.dir[2]);
  const std::vector<size_t> sample = subsample(rays, kCgalRays);
  std::vector<std::uint8_t> answer(sample.size());
  for (auto _ : state) {
    for (size_t i = 0; i < sample.size(); ++i) {
      const size_t r = sample[i];
      const Kernel::Ray_3 ray(Kernel::Point_3(rays.org_x[r], rays.org_y[r], rays.org_z[r]), dir);
      answer[i] = tree.do_intersect(ray) ? 1 : 0;
    }
    benchmark::DoNotOptimize(answer.data());
    benchmark::ClobberMemory();
  }
  set_peer_counters(state, rays, sample, answer);
}
#endif

}  // namespace

void register_peers(const SceneConfig& scene) {
#if UMBRA_BENCH_HAVE_CGAL
  timed(benchmark::RegisterBenchmark(bench_name("peer.cgal", scene, 1).c_str(), bm_cgal, scene));
#endif
  timed(benchmark::RegisterBenchmark(bench_name("peer.brute", scene, 1).c_str(), bm_brute, scene));
}

}  // namespace umbra::bench
