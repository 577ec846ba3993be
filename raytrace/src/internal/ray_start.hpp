#pragma once
// Where a ray leaves a surface: a little above it, up the ray, so it never meets the surface it
// leaves. Shared by the shadow solver's cells and receivers and the reflection tracer's bounces.

#include "umbra/model/geometry.hpp"

#include <algorithm>

namespace umbra::raytrace_internal {

// Rays start this far (relative to the spacecraft's extent L) above the panel, so a ray can never
// hit its own panel: after centring, coordinates are at most ~L, where a float ulp is 2^-23 L =
// 1.2e-7 L, and Embree's robust triangle test and our float origins are each off by a few ulps.
// 1e-5 L is ~80 ulps, a wide margin, yet only 10 um on a 1 m spacecraft, far below any cell pitch,
// so occluders are practically never missed. A ray leaving at height h above the plane only climbs
// (dot(n, sun) > 0), so the margin holds at any incidence, even grazing. The start is moved up the
// ray through the cell centre, not along the normal: lifted along the normal by h, the ray would
// pass h tan(incidence) beside the centre (573 h at 89.9 deg, a shadow edge 6 mm off on a 1 m
// spacecraft, an error that does not shrink with the grid; tests/cross_validation_test.cpp).
// See start_offset().
constexpr double kOriginOffsetRel = 1e-5;

/// Where a panel's rays start, relative to their cell centres: up the ray through the centre to
/// the height `lift` above the panel (kOriginOffsetRel), so the ray is the one through the centre.
/// That point is lift / dot(n, sun) away, which a Sun nearly in the panel's plane makes large; it
/// is kept within `extent` (so that float origins stay as precise as the geometry), and the
/// height still missing then comes from a step along the normal. Only a Sun within
/// kOriginOffsetRel rad (2 arcsec) of the plane takes that second branch.
inline Vec3 start_offset(const Vec3& n, const Vec3& sun, double lift, double extent) {
  const double n_sun = n.dot(sun);
  const double along = std::min(lift / n_sun, extent);
  return along * sun + std::max(0.0, lift - along * n_sun) * n;
}

}  // namespace umbra::raytrace_internal
