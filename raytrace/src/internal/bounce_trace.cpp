#include "internal/bounce_trace.hpp"

#include <algorithm>
#include <array>
#include <limits>

namespace umbra::raytrace_internal {

namespace {

constexpr int kLanes = 16;

}  // namespace

void trace_bounce_chunk(const BounceScenes& scenes, const std::vector<BounceRay>& rays, std::size_t begin,
                        std::size_t end, std::vector<BounceHit>& hits) {
  RTCRayHit16 rh;  // RTC_ALIGN(64) by its declaration
  alignas(64) int valid[kLanes];
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;  // reflected rays fan out
  constexpr float kInf = std::numeric_limits<float>::infinity();
  for (std::size_t first = begin; first < end; first += kLanes) {
    const int lanes = static_cast<int>(std::min<std::size_t>(kLanes, end - first));
    for (int l = 0; l < kLanes; ++l) {
      // A lane past the chunk's end repeats the last ray, masked off.
      const BounceRay& r = rays[first + static_cast<std::size_t>(std::min(l, lanes - 1))];
      const Vec3 o = r.origin - scenes.centre;
      rh.ray.org_x[l] = static_cast<float>(o.x());
      rh.ray.org_y[l] = static_cast<float>(o.y());
      rh.ray.org_z[l] = static_cast<float>(o.z());
      rh.ray.dir_x[l] = static_cast<float>(r.dir.x());
      rh.ray.dir_y[l] = static_cast<float>(r.dir.y());
      rh.ray.dir_z[l] = static_cast<float>(r.dir.z());
      rh.ray.tnear[l] = 0.0f;
      rh.ray.tfar[l] = kInf;
      rh.ray.time[l] = 0.0f;
      rh.ray.mask[l] = ~0u;
      rh.ray.id[l] = static_cast<unsigned>(l);
      rh.ray.flags[l] = 0;
      rh.hit.geomID[l] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][l] = RTC_INVALID_GEOMETRY_ID;
      valid[l] = l < lanes ? -1 : 0;
    }
    std::array<unsigned, kLanes> body_prim{};
    std::array<bool, kLanes> body_hit{};
    if (scenes.through_body) {
      rtcIntersect16(valid, scenes.body, &context, &rh);
      for (int l = 0; l < lanes; ++l) {
        body_hit[l] = rh.hit.geomID[l] != RTC_INVALID_GEOMETRY_ID;
        body_prim[l] = rh.hit.primID[l];
        rh.hit.geomID[l] = RTC_INVALID_GEOMETRY_ID;  // tfar keeps the body's hit: only a nearer panel counts
      }
    }
    if (scenes.through_panels) rtcIntersect16(valid, scenes.panels, &context, &rh);
    for (int l = 0; l < lanes; ++l) {
      BounceHit& h = hits[first + static_cast<std::size_t>(l)];
      if (scenes.through_panels && rh.hit.geomID[l] != RTC_INVALID_GEOMETRY_ID) {
        h.t = rh.ray.tfar[l];
        h.panel = static_cast<int>(rh.hit.geomID[l]);
        h.prim = 0;
      } else if (body_hit[l]) {
        h.t = rh.ray.tfar[l];
        h.panel = -1;
        h.prim = body_prim[l];
      } else {
        h = BounceHit{};
      }
    }
  }
}

}  // namespace umbra::raytrace_internal
