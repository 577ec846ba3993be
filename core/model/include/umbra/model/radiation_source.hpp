#pragma once
// A light source as the solvers see it: a set of parallel directions, each carrying the
// irradiance it delivers on a surface normal to it, split by spectral band. The Sun is one
// direction; the solar disk's quadrature is D directions; the Earth's albedo and infrared are a
// quadrature over the visible Earth cap (umbra/flight/earth_radiation.hpp). A solver that can
// shade one parallel direction (the ray tracer's occlusion rays, the projection's exact lit area)
// can shade them all alike and sum the weights: an unshadowed plate of unit normal n receives
//
//   E(n) = sum_i w_i max(0, n . d_i)   [W/m^2]
//
// and a shadowed one the same sum with each term times its lit fraction along d_i.
//
// Why bands: a consumer treats the two kinds of light differently. Solar-spectrum light (the Sun
// and the sunlight the Earth reflects) is absorbed with a surface's solar absorptance and drives a
// solar cell's photocurrent; the Earth's infrared (a ~255 K body's thermal emission, peak near
// 11 um) is absorbed with the surface's infrared emissivity (Kirchhoff) and generates no current.
// One direction carries both, because the albedo and the infrared of one Earth point arrive along
// the same line: one occlusion test (or one exact lit area) serves both bands.

#include "umbra/model/geometry.hpp"

#include <iosfwd>
#include <vector>

namespace umbra {

/// Irradiance split by spectral band [W/m^2].
struct BandIrradiance {
  double solar_w_m2 = 0;     ///< solar spectrum: the Sun and the Earth's albedo
  double infrared_w_m2 = 0;  ///< thermal infrared: the Earth's emission

  double total_w_m2() const { return solar_w_m2 + infrared_w_m2; }
  BandIrradiance& operator+=(const BandIrradiance& o) {
    solar_w_m2 += o.solar_w_m2;
    infrared_w_m2 += o.infrared_w_m2;
    return *this;
  }
  friend BandIrradiance operator+(BandIrradiance a, const BandIrradiance& b) { return a += b; }
  friend BandIrradiance operator*(double s, const BandIrradiance& a) { return {s * a.solar_w_m2, s * a.infrared_w_m2}; }
  friend bool operator==(const BandIrradiance&, const BandIrradiance&) = default;
};

/// One parallel direction of a source.
struct SourceDirection {
  /// Unit vector from the receiver toward the source along this direction, in the frame of the
  /// source that holds it (GCRF as built, body frame after DirectionalSource::rotated).
  Vec3 direction = Vec3::UnitZ();
  /// Irradiance this direction delivers on a surface normal to it: radiance x the direction's
  /// solid angle, per band [W/m^2]. Both bands are >= 0.
  BandIrradiance weight;
};

/// A source made of weighted parallel directions (see the header comment). A value type: copy it,
/// rotate it into the body frame, hand it to a solver. Empty means no light.
struct DirectionalSource {
  std::vector<SourceDirection> directions;

  /// One parallel direction of `irradiance_w_m2` in one band (the Sun: solar, flux x sunlit fraction).
  static DirectionalSource parallel(const Vec3& direction, const BandIrradiance& irradiance);

  bool empty() const { return directions.empty(); }
  /// Sum of the weights: what a sphere's cross-section (or a plate facing every direction at
  /// once) would receive per m^2.
  BandIrradiance total_weight() const;
  /// Irradiance on an unshadowed plate of unit normal `normal` (same frame as the directions):
  /// sum_i w_i max(0, n . d_i). Only the plate's front side receives.
  BandIrradiance irradiance_on(const Vec3& normal) const;
  /// The same source with every direction turned by `rotation` (e.g. body_from_gcrf); the weights
  /// are unchanged.
  DirectionalSource rotated(const Mat3& rotation) const;
  /// rotated() into `out`, reusing its storage (no allocation in the steady state).
  void rotate_into(const Mat3& rotation, DirectionalSource& out) const;
};

std::ostream& operator<<(std::ostream& os, const BandIrradiance& e);
std::ostream& operator<<(std::ostream& os, const DirectionalSource& source);

}  // namespace umbra
