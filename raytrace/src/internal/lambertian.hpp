#pragma once
// The reflection tracer's random numbers and directions. A number is a hash of a key (which path,
// which bounce, which draw), never a stream, so every ray's directions depend on the ray alone and
// are the same, bit for bit, for any thread count and on any standard library (no std::
// distribution, whose output differs between implementations).

#include "umbra/model/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace umbra::raytrace_internal {

/// SplitMix64's finaliser (Steele, Lea and Flood, "Fast splittable pseudorandom number
/// generators", OOPSLA 2014): a bijection of 64-bit words whose output bits each depend on every
/// input bit.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// The number for (path, bounce, draw) in [0, 1): the hash's top 53 bits as a double.
inline double uniform01(std::uint64_t path, std::uint32_t bounce, std::uint32_t draw) {
  const std::uint64_t h = mix64(mix64(path) ^ ((static_cast<std::uint64_t>(bounce) << 32) | draw));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

/// An orthonormal basis (t1, t2, n) for a unit n, continuous except where n.z changes sign (Duff
/// et al., "Building an orthonormal basis, revisited", JCGT 6(1), 2017).
inline void tangent_basis(const Vec3& n, Vec3& t1, Vec3& t2) {
  const double sign = std::copysign(1.0, n.z());
  const double a = -1.0 / (sign + n.z());
  const double b = n.x() * n.y() * a;
  t1 = Vec3(1.0 + sign * n.x() * n.x() * a, sign * b, -sign * n.x());
  t2 = Vec3(b, sign + n.y() * n.y() * a, -n.y());
}

/// A direction of the Lambertian (cosine-weighted) hemisphere about n for (u1, u2) in [0, 1)^2:
/// sin^2(theta) = u1, phi = 2 pi u2 (Malley's method: the unit square maps with uniform density
/// onto the unit disk, lifted to the hemisphere). The map preserves measure, so equal cells of
/// the square are equally likely directions, and stratifying (u1, u2) stratifies the hemisphere.
/// The expected cos(theta) is the integral of sqrt(1 - u1) over [0, 1], 2/3: the mean recoil of a
/// Lambertian reflection that flat_plate_srp and incident_light_force (srp.hpp) use.
inline Vec3 lambertian_direction(const Vec3& n, const Vec3& t1, const Vec3& t2, double u1, double u2) {
  const double r = std::sqrt(u1);
  const double phi = 2.0 * std::numbers::pi * u2;
  const double z = std::sqrt(std::max(0.0, 1.0 - u1));
  return r * std::cos(phi) * t1 + r * std::sin(phi) * t2 + z * n;
}

}  // namespace umbra::raytrace_internal
