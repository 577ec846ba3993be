#pragma once
// The Earth's shadow: what fraction of the Sun's light reaches a spacecraft. A pure function of two
// positions (the engine); the scenario chooses the options.

#include "umbra/model/constants.hpp"
#include "umbra/model/enum_names.hpp"
#include "umbra/model/geometry.hpp"

#include <iosfwd>
#include <string_view>

namespace umbra {

enum class EclipseModel { none, cylindrical, conical };
enum class EarthShape { sphere, wgs84 };

/// Their names, in scenario files (`eclipse.model`, `eclipse.earth`) and outputs.
inline constexpr auto kEclipseModelNames = enum_names<EclipseModel>(
    {{EclipseModel::none, "none"}, {EclipseModel::cylindrical, "cylindrical"}, {EclipseModel::conical, "conical"}});
inline constexpr auto kEarthShapeNames =
    enum_names<EarthShape>({{EarthShape::sphere, "sphere"}, {EarthShape::wgs84, "wgs84"}});

struct EclipseOptions {
  EclipseModel model = EclipseModel::conical;
  /// Opaque layer added to the Earth's radii [m] (e.g. 50e3-90e3 for refraction/absorption by the
  /// lower atmosphere); negative values are treated as 0.
  double atmosphere_m = 0.0;
  EarthShape earth = EarthShape::sphere;
};

/// Fraction of the solar disk's light reaching the spacecraft, in [0, 1].
///  - none: 1.
///  - cylindrical: 0 inside the cylinder of the Earth's radius behind the Earth along the
///    Earth->Sun direction, else 1.
///  - conical: 0 in the umbra, 1 in full sun; in the penumbra the exact visible fraction of the solar
///    disk: the solid angle of the Sun's disk not covered by the Earth's disk, both as seen from the
///    spacecraft, from the overlap of two circles on the sky (spherical caps, so large Earth disks
///    in LEO are handled exactly), over the Sun's solid angle. The annular case (Earth's disk inside
///    the Sun's, beyond the umbra's apex ~1.38e6 km) is included. The Sun is a uniform disk: no limb
///    darkening, so the fraction is geometric, not photometric.
/// Earth: a sphere of radius kEarthEquatorialRadius_m + atmosphere_m, or for wgs84 the ellipsoid of
/// semi-axes (a + h, a + h, b + h), b = a (1 - f), f = 1/298.257223563, z along the GCRF pole. The
/// ellipsoid is made a sphere by scaling z by (a + h)/(b + h); that affine map keeps straight lines
/// straight, so every ray's occultation (and the line of sight to the Sun's centre) is exact, and
/// area ratios on the small solar disk are kept to first order. The Sun becomes a slightly prolate
/// spheroid; its apparent radius is taken as its exact half-width in the direction that matters,
/// towards the Earth's centre on the sky (eclipse.cpp).
/// Never NaN: spacecraft inside the occulting body -> 0; spacecraft at or inside the Sun, or a
/// degenerate Sun direction (zero vector) -> 1; any non-finite input -> 0.
double sunlit_fraction(const Vec3& r_sc_gcrf_m, const Vec3& r_sun_gcrf_m, const EclipseOptions& options);

std::string_view to_string(EclipseModel model);
std::string_view to_string(EarthShape shape);
std::ostream& operator<<(std::ostream& os, EclipseModel model);
std::ostream& operator<<(std::ostream& os, EarthShape shape);
std::ostream& operator<<(std::ostream& os, const EclipseOptions& options);

}  // namespace umbra
