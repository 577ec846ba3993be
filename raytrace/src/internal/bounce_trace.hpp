#pragma once
// The reflection tracer's kernel: closest hits of reflected rays through the body's scene, then
// the panels' (with the body's hit as the far limit), as 16-ray packets (rtcIntersect16). A ray's
// result depends on the ray alone: chunks are cut by index, so any thread may trace any chunk.

#include "umbra/model/geometry.hpp"

#include <embree3/rtcore.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace umbra::raytrace_internal {

/// One reflected ray of a bounce.
struct BounceRay {
  Vec3 origin = Vec3::Zero();  ///< body frame, already lifted off the surface it leaves [m]
  Vec3 dir = Vec3::UnitZ();    ///< unit travel direction, body frame
  double power_w = 0.0;        ///< the power it carries [W]
  std::uint64_t path = 0;      ///< the path it belongs to: the key of its random numbers
};

/// Where it ends: t < 0 for no hit; else the distance, and the panel (-1: the body's triangle `prim`).
struct BounceHit {
  float t = -1.0f;
  int panel = -1;
  unsigned prim = 0;
};

/// Rays per chunk: whole packets, enough that a task's overhead is small.
constexpr std::size_t kBounceChunkRays = 256;

/// The scenes of one trace and the frame their coordinates are in.
struct BounceScenes {
  RTCScene body = nullptr;
  RTCScene panels = nullptr;
  bool through_body = false;
  bool through_panels = false;
  Vec3 centre = Vec3::Zero();  ///< subtracted from origins before rounding to float
};

/// Traces rays[begin, end) into hits[begin, end).
void trace_bounce_chunk(const BounceScenes& scenes, const std::vector<BounceRay>& rays, std::size_t begin,
                        std::size_t end, std::vector<BounceHit>& hits);

}  // namespace umbra::raytrace_internal
