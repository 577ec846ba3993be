#include "umbra/flight/eclipse.hpp"

#include "umbra/flight/orbit.hpp"
#include "umbra/flight/sun.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "support/rng.hpp"

// Geometry used throughout: the Sun frozen at 1 au on +x (the Earth's orbital motion over one
// eclipse, ~0.04 deg, would only blur the analytic values), spacecraft on circular orbits of radius
// r = 7000 km in a plane containing the Sun. Let theta be the spacecraft's angle from the anti-Sun
// axis, R the Earth's radius, D the Sun's distance. Derivation of the shadow boundaries:
//  - Cylinder (radius R around the anti-Sun axis): r sin(theta) = R, theta_c = asin(R / r).
//  - Umbra: bounded by the cone of the common external tangents of the Sun and the Earth, which
//    meets the axis behind the Earth at half-angle f_u, sin f_u = (R_sun - R) / D. A point is on it
//    when its distance to a tangent line through the Earth's limb vanishes: r sin(theta + f_u) = R,
//    theta_u = asin(R / r) - f_u. From the point, the Earth's limb then touches the Sun's limb from
//    outside-in (separation c = b - a), which is what sunlit_fraction tests.
//  - Penumbra: the cone of the internal tangents, sin f_p = (R_sun + R) / D,
//    r sin(theta - f_p) = R, theta_p = asin(R / r) + f_p (there c = a + b).
// On a circular orbit with mean motion n these angles are times: the umbra lasts 2 theta_u / n, the
// cylindrical shadow 2 theta_c / n, so the cylinder overstates the umbra by 2 f_u / n (8.55 s at
// 7000 km), and each penumbra lasts (f_u + f_p) / n (8.63 s).

namespace umbra {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kD = kAstronomicalUnit_m;
constexpr double kR = kEarthEquatorialRadius_m;
constexpr double kOrbitRadius = 7000e3;
const Vec3 kSun(kD, 0.0, 0.0);

double mean_motion(double r) { return std::sqrt(kEarthMu_m3s2 / (r * r * r)); }

/// Where pred switches from false (at lo) to true (at hi), to 1e-10 s.
double bisect(double lo, double hi, const std::function<bool(double)>& pred) {
  EXPECT_FALSE(pred(lo));
  EXPECT_TRUE(pred(hi));
  for (int i = 0; i < 200 && hi - lo > 1e-10; ++i) {
    const double mid = 0.5 * (lo + hi);
    (pred(mid) ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

struct Crossings {
  double penumbra_entry, umbra_entry, umbra_exit, penumbra_exit;  // seconds after the epoch
};

/// The four shadow crossings of the pass around t = T/2 (the orbit starts at the subsolar point).
Crossings crossings(const KeplerianPropagator& p, const EclipseOptions& options) {
  const double T = p.period_s();
  const auto f = [&](double t) { return sunlit_fraction(p.state_gcrf(p.epoch() + t).r_m, kSun, options); };
  return {bisect(0.25 * T, 0.5 * T, [&](double t) { return f(t) < 1.0; }),
          bisect(0.25 * T, 0.5 * T, [&](double t) { return f(t) == 0.0; }),
          bisect(0.5 * T, 0.75 * T, [&](double t) { return f(t) > 0.0; }),
          bisect(0.5 * T, 0.75 * T, [&](double t) { return f(t) == 1.0; })};
}

KeplerianPropagator equatorial_orbit(double r = kOrbitRadius) {
  return KeplerianPropagator({r, 0.0, 0.0, 0.0, 0.0, 0.0}, Epoch::from_iso8601("2026-03-20T00:00:00Z"));
}

KeplerianPropagator polar_orbit(double r = kOrbitRadius) {
  // raan = 0, i = 90 deg: the orbit is the x-z plane, r (cos u, 0, sin u); over the poles at u = 90 deg.
  return KeplerianPropagator({r, 0.0, kPi / 2, 0.0, 0.0, 0.0}, Epoch::from_iso8601("2026-03-20T00:00:00Z"));
}

// Times are compared to 1e-6 s: the bisection is at 1e-10 s, and the fraction's rounding blurs a
// boundary by < 1e-12 rad (its deficit grows like the 3/2 power of the distance to it), i.e.
// 1e-9 s at n = 1.08e-3 rad/s.
constexpr double kTimeTolerance_s = 1e-6;

TEST(ConicalShadow, UmbraAndPenumbraTimesMatchTheTangentCones) {
  const KeplerianPropagator p = equatorial_orbit();
  const double n = mean_motion(kOrbitRadius);
  const double f_u = std::asin((kSunRadius_m - kR) / kD), f_p = std::asin((kSunRadius_m + kR) / kD);
  const double theta_c = std::asin(kR / kOrbitRadius);
  const Crossings c = crossings(p, {EclipseModel::conical, 0.0, EarthShape::sphere});
  EXPECT_NEAR(c.penumbra_entry, (kPi - theta_c - f_p) / n, kTimeTolerance_s);
  EXPECT_NEAR(c.umbra_entry, (kPi - theta_c + f_u) / n, kTimeTolerance_s);
  EXPECT_NEAR(c.umbra_exit, (kPi + theta_c - f_u) / n, kTimeTolerance_s);
  EXPECT_NEAR(c.penumbra_exit, (kPi + theta_c + f_p) / n, kTimeTolerance_s);
  EXPECT_NEAR(c.umbra_entry - c.penumbra_entry, (f_u + f_p) / n, kTimeTolerance_s);
  EXPECT_NEAR((f_u + f_p) / n, 8.628, 1e-3);  // for the record, at 7000 km
}

TEST(CylindricalShadow, DurationExceedsTheConicalUmbraByTwoConeAngles) {
  const KeplerianPropagator p = equatorial_orbit();
  const double n = mean_motion(kOrbitRadius);
  const double f_u = std::asin((kSunRadius_m - kR) / kD);
  const double theta_c = std::asin(kR / kOrbitRadius);
  const auto f = [&](double t) {
    return sunlit_fraction(p.state_gcrf(p.epoch() + t).r_m, kSun, {EclipseModel::cylindrical, 0.0, EarthShape::sphere});
  };
  const double T = p.period_s();
  const double entry = bisect(0.25 * T, 0.5 * T, [&](double t) { return f(t) == 0.0; });
  const double exit = bisect(0.5 * T, 0.75 * T, [&](double t) { return f(t) == 1.0; });
  EXPECT_NEAR(entry, (kPi - theta_c) / n, kTimeTolerance_s);
  EXPECT_NEAR(exit, (kPi + theta_c) / n, kTimeTolerance_s);
  const Crossings c = crossings(p, {EclipseModel::conical, 0.0, EarthShape::sphere});
  const double difference = (exit - entry) - (c.umbra_exit - c.umbra_entry);
  EXPECT_NEAR(difference, 2.0 * f_u / n, 2.0 * kTimeTolerance_s);
  EXPECT_NEAR(difference, 8.549, 1e-3);  // for the record, at 7000 km
}

TEST(ConicalShadow, PenumbraIsContinuousAndMonotonic) {
  // Walk from full sun into the umbra in 20000 steps of theta. The visible fraction must fall
  // monotonically (to the rounding of the lens formula, ~1e-14), and never jump: for a uniform
  // disk of angular radius a it changes with the separation c at most at the rate
  // (longest chord) / (area) = 2a / (pi a^2) (the Earth's limb is nearly straight across the Sun).
  const double f_u = std::asin((kSunRadius_m - kR) / kD), f_p = std::asin((kSunRadius_m + kR) / kD);
  const double theta_c = std::asin(kR / kOrbitRadius);
  const double from = theta_c + f_p + 1e-4, to = theta_c - f_u - 1e-4;
  const EclipseOptions options{EclipseModel::conical, 0.0, EarthShape::sphere};
  const auto position = [](double theta) {
    return Vec3(-kOrbitRadius * std::cos(theta), kOrbitRadius * std::sin(theta), 0);
  };
  const double a = std::asin(kSunRadius_m / kD);
  const int steps = 20000;
  double previous = sunlit_fraction(position(from), kSun, options);
  double previous_c = angle_between(kSun - position(from), -position(from));
  EXPECT_EQ(previous, 1.0);
  int inside = 0;
  for (int k = 1; k <= steps; ++k) {
    const Vec3 r = position(from + (to - from) * k / steps);
    const double f = sunlit_fraction(r, kSun, options);
    const double c = angle_between(kSun - r, -r);
    EXPECT_LE(f, previous + 1e-13) << "step " << k;
    EXPECT_LE(previous - f, 1.01 * 2.0 / (kPi * a) * std::abs(c - previous_c) + 1e-13) << "step " << k;
    if (f > 0.0 && f < 1.0) ++inside;
    previous = f;
    previous_c = c;
  }
  EXPECT_EQ(previous, 0.0);
  EXPECT_GT(inside, steps / 4);  // the walk really crossed the penumbra
}

/// Visible fraction by direct integration over the solar disk: rings of angular radius rho about
/// the Sun's centre, each covered over the arc where its points are within b of the Earth's centre
/// (spherical law of cosines: cos b = cos c cos rho + sin c sin rho cos psi), weighted by
/// sin(rho) d rho. An independent route to the lens formula; 20000 midpoint rings give ~2e-8
/// (measured: the lens formula and this agree to <= 2e-8, and to 1e-13 at half depth, where the
/// midpoint errors cancel by symmetry).
double integrated_fraction(double a, double b, double c) {
  const int rings = 20000;
  double covered = 0, total = 0;
  for (int i = 0; i < rings; ++i) {
    const double rho = (i + 0.5) * a / rings;
    const double w = std::sin(rho);
    const double cos_psi = (std::cos(b) - std::cos(c) * std::cos(rho)) / (std::sin(c) * std::sin(rho));
    const double psi = cos_psi >= 1 ? 0.0 : (cos_psi <= -1 ? kPi : std::acos(cos_psi));
    covered += w * psi / kPi;
    total += w;
  }
  return 1.0 - covered / total;
}

/// Montenbruck & Gill (2000), eqs. (3.85)-(3.87): the planar two-disk overlap.
double planar_fraction(double a, double b, double c) {
  const double x = (c * c + a * a - b * b) / (2 * c), y = std::sqrt(a * a - x * x);
  const double area = a * a * std::acos(x / a) + b * b * std::acos((c - x) / b) - c * y;
  return 1.0 - area / (kPi * a * a);
}

TEST(ConicalShadow, PenumbraFractionMatchesDirectIntegration) {
  // LEO (Earth's disk 66 deg in radius) and a far spacecraft (2e8 m, ~1.8 deg), at several depths.
  for (double r : {kOrbitRadius, 2e8}) {
    const double b = std::asin(kR / r);
    for (double depth : {0.05, 0.25, 0.5, 0.75, 0.95}) {
      // Place the spacecraft so that the Sun's centre is (a + b) - depth * 2a from the Earth's.
      // Solve for theta numerically: c(theta) is monotonic in the penumbra.
      const auto pos = [&](double theta) { return Vec3(-r * std::cos(theta), r * std::sin(theta), 0); };
      const auto c_of = [&](double theta) { return angle_between(kSun - pos(theta), -pos(theta)); };
      const auto a_of = [&](double theta) { return std::asin(kSunRadius_m / (kSun - pos(theta)).norm()); };
      double lo = 0.0, hi = kPi / 2;
      for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (c_of(mid) - (a_of(mid) + b - depth * 2 * a_of(mid)) > 0 ? hi : lo) = mid;
      }
      const Vec3 p = pos(0.5 * (lo + hi));
      const double a = std::asin(kSunRadius_m / (kSun - p).norm()), c = angle_between(kSun - p, -p);
      const double f = sunlit_fraction(p, kSun, {EclipseModel::conical, 0.0, EarthShape::sphere});
      EXPECT_NEAR(f, integrated_fraction(a, b, c), 1e-7) << "r=" << r << " depth=" << depth;
      // The planar formula is close, off by the limb's curvature on the sphere (the sagitta
      // difference across the Sun's disk, a^2 (1/b - cot b) / 2, over its radius): measured up to
      // 2.1e-4 in LEO, 5.2e-6 at 2e8 m.
      EXPECT_NEAR(f, planar_fraction(a, b, c), r < 1e8 ? 3e-4 : 1e-5) << "r=" << r << " depth=" << depth;
    }
  }
}

TEST(ConicalShadow, AnnularBeyondTheUmbraApex) {
  // The umbra cone closes at R / sin f_u = 1.384e9 m behind the Earth. On the axis before it: umbra;
  // beyond it the Earth's disk sits inside the Sun's: visible fraction = 1 - cap(b)/cap(a), the
  // ratio of solid angles 2 pi (1 - cos x), ~ 1 - (b/a)^2 (uniform disk).
  const EclipseOptions options{EclipseModel::conical, 0.0, EarthShape::sphere};
  const double apex = kR / ((kSunRadius_m - kR) / kD);
  EXPECT_NEAR(apex, 1.3842e9, 1e5);
  EXPECT_EQ(sunlit_fraction(Vec3(-0.999 * apex, 0, 0), kSun, options), 0.0);
  const double just_beyond = sunlit_fraction(Vec3(-1.001 * apex, 0, 0), kSun, options);
  EXPECT_GT(just_beyond, 0.0);
  EXPECT_LT(just_beyond, 0.005);
  const double x = 2e9;
  const double a = std::asin(kSunRadius_m / (kD + x)), b = std::asin(kR / x);
  const double f = sunlit_fraction(Vec3(-x, 0, 0), kSun, options);
  // (1 - cos a ~ 1e-5 loses ~1e-11 to cancellation in this form; the code uses 2 sin^2(x/2).)
  EXPECT_NEAR(f, (std::cos(b) - std::cos(a)) / (1 - std::cos(a)), 1e-10);
  EXPECT_NEAR(f, 1 - (b / a) * (b / a), 1e-5);  // small-angle form, O(a^2) apart
  EXPECT_NEAR(f, 0.517, 1e-3);
  // Continuous through the annular/penumbra boundary c = a - b: step sideways across it.
  double previous = f;
  for (int k = 1; k <= 4000; ++k) {
    const Vec3 r(-x, k * 2.5e4, 0);  // up to 1e8 m off axis: c from 0 to ~2 deg... past a + b
    const double g = sunlit_fraction(r, kSun, options);
    const double c_step = 2.5e4 / x;  // d c per step, to first order
    EXPECT_LE(std::abs(g - previous), 1.01 * 2.0 / (kPi * a) * c_step * 1.5 + 1e-12) << "step " << k;
    EXPECT_GE(g, previous - 1e-13) << "step " << k;  // moving out of the shadow
    previous = g;
  }
  EXPECT_EQ(previous, 1.0);
}

TEST(ConicalShadow, AtmosphereEnlargesTheShadow) {
  // An opaque layer h = 50 km: R -> R + h in the cones, theta_u = asin((R+h)/r) - asin((R_sun-R-h)/D).
  const double h = 50e3;
  const KeplerianPropagator p = equatorial_orbit();
  const double n = mean_motion(kOrbitRadius);
  const Crossings bare = crossings(p, {EclipseModel::conical, 0.0, EarthShape::sphere});
  const Crossings thick = crossings(p, {EclipseModel::conical, h, EarthShape::sphere});
  const double theta_u = std::asin((kR + h) / kOrbitRadius) - std::asin((kSunRadius_m - kR - h) / kD);
  const double theta_p = std::asin((kR + h) / kOrbitRadius) + std::asin((kSunRadius_m + kR + h) / kD);
  EXPECT_NEAR(thick.umbra_entry, (kPi - theta_u) / n, kTimeTolerance_s);
  EXPECT_NEAR(thick.penumbra_entry, (kPi - theta_p) / n, kTimeTolerance_s);
  EXPECT_LT(thick.penumbra_entry, bare.penumbra_entry);
  EXPECT_GT(thick.penumbra_exit, bare.penumbra_exit);
  // d theta_c / dR = 1 / sqrt(r^2 - R^2): 50 km widens the umbra by ~2 x 50e3 / 2.9e6 / n = 32 s.
  const double widening = (thick.umbra_exit - thick.umbra_entry) - (bare.umbra_exit - bare.umbra_entry);
  EXPECT_NEAR(widening,
              2.0 *
                  (std::asin((kR + h) / kOrbitRadius) - std::asin(kR / kOrbitRadius) +
                   std::asin((kSunRadius_m - kR) / kD) - std::asin((kSunRadius_m - kR - h) / kD)) /
                  n,
              2 * kTimeTolerance_s);
  EXPECT_GT(widening, 30.0);
  // Cylindrical too.
  const Vec3 edge(-kOrbitRadius * std::cos(std::asin((kR + 0.5 * h) / kOrbitRadius)), kR + 0.5 * h, 0);
  EXPECT_EQ(sunlit_fraction(edge, kSun, {EclipseModel::cylindrical, 0.0, EarthShape::sphere}), 1.0);
  EXPECT_EQ(sunlit_fraction(edge, kSun, {EclipseModel::cylindrical, h, EarthShape::sphere}), 0.0);
}

TEST(EarthShape, Wgs84ShortensAPolarShadow) {
  // Polar orbit, Sun in its plane: the spacecraft enters and leaves the shadow over high latitudes,
  // where the ellipsoid's limb is the polar radius b_e = a_e (1 - f) = 6356752.3 m, not a_e.
  const double b_e = kR * (1.0 - kEarthFlattening);
  EXPECT_NEAR(b_e, 6356752.314, 1e-3);  // WGS 84 semi-minor axis (NIMA TR8350.2, table 3.1)
  const KeplerianPropagator p = polar_orbit();
  const double n = mean_motion(kOrbitRadius);
  const double T = p.period_s();
  const auto shadow_entry = [&](const EclipseOptions& options, bool umbra) {
    const auto f = [&](double t) { return sunlit_fraction(p.state_gcrf(p.epoch() + t).r_m, kSun, options); };
    return bisect(0.25 * T, 0.5 * T, [&](double t) { return umbra ? f(t) == 0.0 : f(t) < 1.0; });
  };
  // Cylindrical: exact, the ellipse's extent along z is b_e.
  const double cyl_sphere = shadow_entry({EclipseModel::cylindrical, 0.0, EarthShape::sphere}, true);
  const double cyl_wgs84 = shadow_entry({EclipseModel::cylindrical, 0.0, EarthShape::wgs84}, true);
  EXPECT_NEAR(cyl_sphere, (kPi - std::asin(kR / kOrbitRadius)) / n, kTimeTolerance_s);
  EXPECT_NEAR(cyl_wgs84, (kPi - std::asin(b_e / kOrbitRadius)) / n, kTimeTolerance_s);
  EXPECT_NEAR(cyl_wgs84 - cyl_sphere, 6.822, 1e-3);  // x 2 for the whole shadow: 13.6 s shorter

  // Conical: in the z-scaled space (k = a_e / b_e) the Earth is the circle a_e and the Sun an
  // ellipse (R_sun, k R_sun) at (-D, 0) seen along +x. The umbra's boundary line n.P' = a_e,
  // n = (sin f, cos f), is tangent to the Sun's ellipse on the same side:
  //   -D sin f + R_sun sqrt(sin^2 f + k^2 cos^2 f) = a_e,
  // and the spacecraft P' = (r cos theta, k r sin theta) (theta from the anti-Sun axis) meets it at
  //   r cos(theta) sin f + k r sin(theta) cos f = a_e.
  // Both solved here by bisection. sunlit_fraction takes the Sun ellipse's half-width along u, the
  // sky direction to the Earth's centre, where the exact tangent uses the line's normal, a' = 0.0047
  // rad away. Here u is close to the z axis, where the half-width R_sun sqrt(1 + (k^2 - 1) u_z^2) is
  // stationary, so the difference is second order: (k^2 - 1) a'^2 / 2 x a' ~ 3e-10 rad (measured
  // 3.3e-10). Tolerance 2e-9 rad, 2 us. (Off the poles it would be first order, ~1e-7 rad.)
  const double k = kR / b_e;
  double lo = 0, hi = 0.01;
  for (int i = 0; i < 200; ++i) {
    const double f = 0.5 * (lo + hi);
    (-kD * std::sin(f) + kSunRadius_m * std::sqrt(std::sin(f) * std::sin(f) + k * k * std::cos(f) * std::cos(f)) < kR
         ? hi
         : lo) = f;
  }
  const double f_u = 0.5 * (lo + hi);
  lo = 0;
  hi = kPi / 2;
  for (int i = 0; i < 200; ++i) {
    const double theta = 0.5 * (lo + hi);
    (kOrbitRadius * (std::cos(theta) * std::sin(f_u) + k * std::sin(theta) * std::cos(f_u)) > kR ? hi : lo) = theta;
  }
  const double theta_u = 0.5 * (lo + hi);
  const double con_wgs84 = shadow_entry({EclipseModel::conical, 0.0, EarthShape::wgs84}, true);
  const double con_sphere = shadow_entry({EclipseModel::conical, 0.0, EarthShape::sphere}, true);
  EXPECT_NEAR(con_wgs84, (kPi - theta_u) / n, 2e-9 / n);
  EXPECT_NEAR(con_wgs84 - con_sphere, cyl_wgs84 - cyl_sphere, 0.05);
  EXPECT_GT(shadow_entry({EclipseModel::conical, 0.0, EarthShape::wgs84}, false),
            shadow_entry({EclipseModel::conical, 0.0, EarthShape::sphere}, false));
}

TEST(EarthShape, Wgs84EqualsTheSphereInTheEquatorialPlane) {
  // With the spacecraft and the Sun at z = 0 the z scaling changes nothing (but rounding: the
  // Sun's half-width goes through a square root of u_x^2 + u_y^2 = 1).
  for (int k = 0; k < 1000; ++k) {
    const double theta = 0.9 + k * 0.0003;  // through the whole penumbra and umbra
    const Vec3 r(-kOrbitRadius * std::cos(theta), kOrbitRadius * std::sin(theta), 0);
    EXPECT_NEAR(sunlit_fraction(r, kSun, {EclipseModel::conical, 0.0, EarthShape::wgs84}),
                sunlit_fraction(r, kSun, {EclipseModel::conical, 0.0, EarthShape::sphere}), 1e-12);
  }
}

TEST(SunlitFraction, DegenerateInputsHaveDefinedValues) {
  const EclipseOptions conical{EclipseModel::conical, 0.0, EarthShape::sphere};
  const EclipseOptions cylindrical{EclipseModel::cylindrical, 0.0, EarthShape::sphere};
  const EclipseOptions none{EclipseModel::none, 0.0, EarthShape::sphere};
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  // Inside the Earth: dark (except with no eclipse model at all).
  EXPECT_EQ(sunlit_fraction(Vec3(1e6, 0, 0), kSun, conical), 0.0);
  EXPECT_EQ(sunlit_fraction(Vec3::Zero(), kSun, cylindrical), 0.0);
  EXPECT_EQ(sunlit_fraction(Vec3(6.0e6, 0, 0), kSun, {EclipseModel::conical, 0.0, EarthShape::wgs84}), 0.0);
  EXPECT_EQ(sunlit_fraction(Vec3::Zero(), kSun, none), 1.0);
  // Sun at the spacecraft, or a zero Sun vector: lit.
  EXPECT_EQ(sunlit_fraction(kSun, kSun, conical), 1.0);
  EXPECT_EQ(sunlit_fraction(Vec3(7e6, 0, 0), Vec3::Zero(), conical), 1.0);
  EXPECT_EQ(sunlit_fraction(Vec3(7e6, 0, 0), Vec3::Zero(), cylindrical), 1.0);
  // Not finite: 0.
  EXPECT_EQ(sunlit_fraction(Vec3(nan, 0, 0), kSun, conical), 0.0);
  EXPECT_EQ(sunlit_fraction(Vec3(7e6, 0, 0), Vec3(inf, 0, 0), cylindrical), 0.0);
  EXPECT_EQ(sunlit_fraction(Vec3(-7e6, 0, 0), kSun, {EclipseModel::conical, nan, EarthShape::sphere}), 0.0);
  EXPECT_EQ(sunlit_fraction(Vec3(-7e6, 0, 0), kSun, {EclipseModel::conical, -1e5, EarthShape::sphere}), 0.0);
  // Subsolar and antisolar points in LEO.
  for (const EclipseOptions& o : {conical, cylindrical}) {
    EXPECT_EQ(sunlit_fraction(Vec3(7e6, 0, 0), kSun, o), 1.0);
    EXPECT_EQ(sunlit_fraction(Vec3(-7e6, 0, 0), kSun, o), 0.0);
  }
  // Never NaN, always in [0, 1], for random geometry from just above the surface to beyond the Sun.
  test::Rng rng(99);
  for (int i = 0; i < 100000; ++i) {
    const Vec3 r_direction = rng.unit_vector();
    const Vec3 r = r_direction * std::pow(10.0, rng.uniform(6.4, 11.5));
    const Vec3 s = rng.unit_vector() * kD;
    for (EarthShape shape : {EarthShape::sphere, EarthShape::wgs84}) {
      const double f = sunlit_fraction(r, s, {EclipseModel::conical, 100e3 * (i % 2), shape});
      ASSERT_TRUE(f >= 0.0 && f <= 1.0) << "seed 99, sample " << i << ": " << f;
    }
  }
}

// The names themselves are enum_names_test's; here what the options print.
TEST(EclipseModel, Print) {
  std::ostringstream os;
  os << EclipseOptions{};
  EXPECT_EQ(os.str(), "EclipseOptions{model=conical, atmosphere_m=0, earth=sphere}");
}

}  // namespace
}  // namespace umbra
