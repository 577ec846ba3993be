#include "umbra/flight/eclipse.hpp"

#include "umbra/flight/orbit.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <ostream>
#include <stdexcept>
#include <string>

namespace umbra {
namespace {

constexpr double kPi = std::numbers::pi;

double sin_half_squared(double x) {
  const double s = std::sin(0.5 * x);
  return s * s;
}

// Visible fraction of a uniform disk of angular radius a (the Sun) partly covered by a disk of
// angular radius b (the Earth) whose centre is c away, all angles on the sky [rad], with b < pi/2.
//
// Both disks are circles on the unit sphere of directions (spherical caps), and the fraction is a
// ratio of solid angles. A cap of radius x has solid angle 2 pi (1 - cos x) = 4 pi sin^2(x/2).
// Overlap ("lens") of the two caps, by Gauss-Bonnet on the region bounded by the two arcs: with P
// one of the two points where the circles cross, and the spherical triangle Sun centre A, Earth
// centre B, P (sides AP = a, BP = b, AB = c; angles phi_a at A, phi_b at B, gamma at P):
//   lens = 2 (pi - gamma) - 2 phi_a cos a - 2 phi_b cos b
// (the arcs have geodesic curvature cot a and cot b and lengths 2 phi_a sin a and 2 phi_b sin b; the
// lens' corners are pi - gamma). With the spherical excess E = phi_a + phi_b + gamma - pi this is
//   lens = 4 phi_a sin^2(a/2) + 4 phi_b sin^2(b/2) - 2 E,
// which avoids differences of angles near pi. The angles come from the half-angle formulas of
// spherical trigonometry and E from L'Huilier's theorem, both well conditioned where the law of
// cosines (acos near +-1) is not; s = (a + b + c) / 2:
//   tan(phi_a / 2) = sqrt(sin(s-a) sin(s-c) / (sin s sin(s-b)))
//   tan(phi_b / 2) = sqrt(sin(s-b) sin(s-c) / (sin s sin(s-a)))
//   tan(E / 4) = sqrt(tan(s/2) tan((s-a)/2) tan((s-b)/2) tan((s-c)/2))
// For small angles this is the planar two-circle overlap a^2 phi_a + b^2 phi_b - a c sin(phi_a) used by
// Montenbruck & Gill, "Satellite Orbits" (2000), sec. 3.4.2, eqs. (3.85)-(3.87); in LEO the Earth's
// disk is ~65 deg in radius, and the planar form is off by up to 2e-4 in the fraction (eclipse_test).
// The cases: c >= a + b no overlap (1); c <= b - a the Sun is hidden (0); c <= a - b the Earth is
// inside the Sun's disk (annular: 1 - cap(b)/cap(a)); else the lens.
double visible_disk_fraction(double a, double b, double c) {
  if (c >= a + b) return 1.0;
  if (c <= b - a) return 0.0;
  const double sun = sin_half_squared(a);  // cap solid angles over 4 pi
  if (c <= a - b) return std::clamp(1.0 - sin_half_squared(b) / sun, 0.0, 1.0);
  const double s = 0.5 * (a + b + c);
  const double sa = s - a, sb = s - b, sc = s - c;  // all > 0 in this branch
  const double phi_a = 2.0 * std::atan2(std::sqrt(std::sin(sa) * std::sin(sc)), std::sqrt(std::sin(s) * std::sin(sb)));
  const double phi_b = 2.0 * std::atan2(std::sqrt(std::sin(sb) * std::sin(sc)), std::sqrt(std::sin(s) * std::sin(sa)));
  const double excess =
      4.0 * std::atan(std::sqrt(std::tan(0.5 * s) * std::tan(0.5 * sa) * std::tan(0.5 * sb) * std::tan(0.5 * sc)));
  // lens / (4 pi) over sun = lens over the Sun's full solid angle.
  const double lens = phi_a * sun + phi_b * sin_half_squared(b) - 0.5 * excess;  // = lens solid angle / 4
  return std::clamp(1.0 - lens / (kPi * sun), 0.0, 1.0);
}

}  // namespace

// The geometry, with r the spacecraft and s the Sun (both geocentric), after the wgs84 map if any:
//  - cylindrical (Vallado, Algorithm 34 SHADOW, "cylindrical"): shadow iff r . s_hat < 0 and the
//    distance of r from the Earth-Sun line is below the Earth's radius R.
//  - conical: the Sun's apparent radius a = asin(R_sun / |s - r|), the Earth's b = asin(R / |r|), and
//    their separation c = angle(s - r, -r), then visible_disk_fraction(a, b, c).
// wgs84: z is scaled by k = (a_e + h) / (b_e + h), so the ellipsoid (a_e + h, a_e + h, b_e + h) maps
// to the sphere of radius R = a_e + h. An affine map keeps lines and incidence, so "does this ray
// from the spacecraft to this point of the Sun meet the Earth" is answered exactly in the mapped
// space; the map's Jacobian on the sky over the 0.27-deg solar disk is constant to ~f a ~ 2e-5, so
// covered area ratios are kept to that order. The mapped Sun is a spheroid (R_sun, R_sun, k R_sun); the
// covered fraction of an ellipse cut by a (nearly straight) limb depends only on its half-width across
// the limb, so a is taken from the spheroid's exact half-width along u, the direction on the sky from
// the Sun's centre towards the Earth's centre: w = R_sun |diag(1, 1, k) u| (the support function of
// the spheroid). When u is undefined (centres aligned) the area-equivalent radius is used.
// (The ellipsoid of an atmosphere h above the WGS 84 ellipsoid is not exactly an ellipsoid; using
// semi-axes + h differs from the true offset surface by < f h, 0.3 km for h = 100 km.)
double sunlit_fraction(const Vec3& r_sc_gcrf_m, const Vec3& r_sun_gcrf_m, const EclipseOptions& options) {
  if (options.model == EclipseModel::none) return 1.0;
  if (!r_sc_gcrf_m.allFinite() || !r_sun_gcrf_m.allFinite()) return 0.0;
  const double h = options.atmosphere_m > 0.0 ? options.atmosphere_m : 0.0;  // also maps NaN to 0
  const double radius = kEarthEquatorialRadius_m + h;
  const double k =
      options.earth == EarthShape::wgs84 ? radius / (kEarthEquatorialRadius_m * (1.0 - kEarthFlattening) + h) : 1.0;
  const Vec3 r(r_sc_gcrf_m.x(), r_sc_gcrf_m.y(), k * r_sc_gcrf_m.z());
  const Vec3 s(r_sun_gcrf_m.x(), r_sun_gcrf_m.y(), k * r_sun_gcrf_m.z());
  const double rn = r.norm();
  if (rn <= radius) return 0.0;  // inside the occulting body

  if (options.model == EclipseModel::cylindrical) {
    const double sn = s.norm();
    if (sn == 0.0) return 1.0;
    const Vec3 s_hat = s / sn;
    const double along = r.dot(s_hat);
    if (along >= 0.0) return 1.0;
    return (r - along * s_hat).squaredNorm() < radius * radius ? 0.0 : 1.0;
  }

  const Vec3 to_sun = s - r;
  const double d = to_sun.norm();
  if (d == 0.0) return 1.0;
  double sun_half_width = kSunRadius_m;
  if (k != 1.0) {
    const Vec3 d_hat = to_sun / d;
    const Vec3 to_earth = -r / rn;
    const Vec3 across = to_earth - to_earth.dot(d_hat) * d_hat;
    const auto stretch = [k](const Vec3& u) {
      return std::sqrt(u.x() * u.x() + u.y() * u.y() + k * k * u.z() * u.z());
    };
    const double an = across.norm();
    if (an > 1e-9) {
      sun_half_width = kSunRadius_m * stretch(across / an);
    } else {
      const Vec3 p1 = d_hat.unitOrthogonal();
      const Vec3 p2 = d_hat.cross(p1);
      sun_half_width = kSunRadius_m * std::sqrt(stretch(p1) * stretch(p2));
    }
  }
  if (d <= sun_half_width) return 1.0;  // at or inside the Sun
  const double a_sun = std::asin(sun_half_width / d);
  const double b_earth = std::asin(radius / rn);
  const double c = angle_between(to_sun, -r);
  return visible_disk_fraction(a_sun, b_earth, c);
}

std::string_view to_string(EclipseModel model) { return kEclipseModelNames.name(model); }
std::string_view to_string(EarthShape shape) { return kEarthShapeNames.name(shape); }

std::ostream& operator<<(std::ostream& os, EclipseModel model) { return os << to_string(model); }
std::ostream& operator<<(std::ostream& os, EarthShape shape) { return os << to_string(shape); }
std::ostream& operator<<(std::ostream& os, const EclipseOptions& options) {
  return os << "EclipseOptions{model=" << options.model << ", atmosphere_m=" << options.atmosphere_m
            << ", earth=" << options.earth << "}";
}

}  // namespace umbra
