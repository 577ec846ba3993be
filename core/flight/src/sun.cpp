#include "umbra/flight/sun.hpp"

#include <erfa.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <ostream>
#include <stdexcept>
#include <string>

namespace umbra {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kSecondsPerDay = 86400.0;
/// Speed of light in au/day, for ERFA's au and au/day units.
constexpr double kSpeedOfLight_au_per_day = kSpeedOfLight_mps * kSecondsPerDay / kAstronomicalUnit_m;

/// Angle reduced to [0, 2 pi).
double wrap_two_pi(double x) {
  const double r = std::fmod(x, kTwoPi);
  return r < 0 ? r + kTwoPi : r;
}

/// Angle reduced to [-pi, pi].
double wrap_pi(double x) { return std::remainder(x, kTwoPi); }

Vec3 from_erfa(const double p[3]) { return {p[0], p[1], p[2]}; }

/// Rotates a vector referred to the mean equator and equinox of date (TT) into GCRF, with the
/// transpose of ERFA's IAU 2006 frame-bias-and-precession matrix (eraPmat06: GCRS -> mean of date).
Vec3 mean_of_date_to_gcrf(const Vec3& r, const Epoch& t) {
  const JulianDate tt = t.tt();
  double rbp[3][3];
  eraPmat06(tt.jd1, tt.jd2, rbp);
  Mat3 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = rbp[i][j];
  return m.transpose() * r;
}

}  // namespace

std::ostream& operator<<(std::ostream& os, const PaperSunAngles& a) {
  return os << "PaperSunAngles{t_h=" << a.beijing_hour << " h, lambda_m0=" << a.lambda_m0 * kRadToDeg
            << " deg, alpha_m0=" << a.alpha_m0 * kRadToDeg << " deg, L=" << a.mean_longitude * kRadToDeg
            << " deg, dOmega=" << a.delta_omega * kRadToDeg << " deg, dDelta=" << a.delta_delta * kRadToDeg
            << " deg, lambda_t=" << a.lambda_t * kRadToDeg << " deg, alpha_t=" << a.alpha_t * kRadToDeg
            << " deg, delta_t=" << a.delta_t * kRadToDeg << " deg, R=" << a.distance_au << " au}";
}

// ---------------------------------------------------------------------------------------------
// PaperSun: the paper's eqs. (1)-(4), read literally, with every assumption written down.
//
// (1)  lambda_m0 = 120 deg + 15 (12 - t_h),  phi_m0 = 0
//      The "mean sun at the equator" is the fictitious sun that keeps mean solar time: it is on the
//      meridian (local mean noon) where the mean solar time is 12 h, and moves west 15 deg per hour.
//      120 deg E is the central meridian of China Standard Time (Beijing time, UTC+8), so the formula
//      says "at t_h = 12 h the mean sun is over 120 deg E": t_h must be Beijing time, t_h = UTC + 8 h.
//      Then lambda_m0 = 180 deg - 15 UT, the mean sun over Greenwich at 12 h UT, as it must be.
//      We take t_h as the hour of the day in Beijing time, fractional, from UTC (UT1 - UTC < 0.9 s,
//      i.e. < 0.004 deg, is neglected).
// (2)  alpha_m0 = lambda_m0 + 15 (t_h - 20),  delta_m0 = 0
//      Right ascension = geographic longitude + Greenwich sidereal time, so 15 (t_h - 20) plays the
//      part of the Greenwich sidereal time. With UT = t_h - 8 that is 15 (UT + 12 h - 24 h): the
//      sidereal time on the day the mean sun is at the vernal equinox (GMST = 12 h at 0 h UT when the
//      mean sun's RA is 0; "20" = 8 h zone + 12 h). Substituting (1), alpha_m0 = 120 + 180 - 300 = 0
//      deg for every t_h: eq. (2) is the mean sun on that reference day only. It lacks the mean sun's
//      annual motion, 360 deg per tropical year, which we add: the mean sun's RA on the date is
//      alpha_s = alpha_m0 + L, L the Sun's mean longitude (corrected for aberration) from the
//      Astronomical Almanac (below). alpha_s is what eq. (4) calls alpha_s.
// (3)  lambda_t = lambda_m + Delta-Omega,  phi_t = Delta-delta
// (4)  alpha_t = alpha_s + Delta-Omega,  delta_t = Delta-delta
//      The paper does not define Delta-Omega and Delta-delta. As the paper says, true minus mean sun
//      is the same difference in RA and in longitude, so Delta-Omega = alpha_true - alpha_s, the
//      equation of time as an angle (with the sign that makes alpha_t the true sun: Delta-Omega = -E,
//      E = L - alpha the Almanac's equation of time), and Delta-delta = delta_true - delta_m0 =
//      delta_true. Both come from the Astronomical Almanac's "low-precision formulas for the Sun"
//      (Astronomical Almanac, section C; also U.S. Naval Observatory, "Approximate Solar
//      Coordinates"), stated to 0.01 deg in RA and Dec for 1950-2050:
//        n = JD(UT) - 2451545.0
//        L = 280.460 + 0.9856474 n deg     (mean longitude, aberration included)
//        g = 357.528 + 0.9856003 n deg     (mean anomaly)
//        lambda = L + 1.915 sin g + 0.020 sin 2g deg,  beta = 0
//        epsilon = 23.439 - 0.0000004 n deg
//        alpha = atan2(cos epsilon sin lambda, cos lambda),  delta = asin(sin epsilon sin lambda)
//        R = 1.00014 - 0.01671 cos g - 0.00014 cos 2g au
//      Eq. (3) needs no annual term: the mean sun's longitude (1) is right on every date by the
//      definition of mean solar time, and lambda_t is the subsolar longitude.
// Frame: alpha_t, delta_t are apparent (aberration is in L) but referred to the mean equator and
// equinox of date (no nutation: up to 17" in longitude). The paper's "sun-earth coordinate system"
// is of date; Umbra works in GCRF, so the unit vector from (alpha_t, delta_t) is rotated into GCRF by
// the IAU 2006 precession (and frame bias) from ERFA. Without that rotation the error would grow by
// 50" per year from J2000 (0.36 deg in 2026). The position is R au along that direction.
PaperSunAngles PaperSun::angles(const Epoch& t) const {
  const JulianDate u = t.utc();
  // Fraction of the UTC day from the two parts separately (jd1 is a TAI midnight, jd2 small).
  double day_fraction = (u.jd1 - 0.5 - std::floor(u.jd1 - 0.5)) + u.jd2;
  day_fraction -= std::floor(day_fraction);
  const double ut_h = 24.0 * day_fraction;
  const double n = (u.jd1 - 2451545.0) + u.jd2;

  PaperSunAngles a;
  a.beijing_hour = std::fmod(ut_h + 8.0, 24.0);
  const double th = a.beijing_hour;
  a.lambda_m0 = wrap_pi((120.0 + 15.0 * (12.0 - th)) * kDegToRad);         // eq. (1)
  a.alpha_m0 = wrap_two_pi(a.lambda_m0 + 15.0 * (th - 20.0) * kDegToRad);  // eq. (2), = 0
  if (a.alpha_m0 > kPi) a.alpha_m0 -= kTwoPi;                              // -1e-15, not 2 pi

  // Astronomical Almanac low-precision Sun.
  const double L = wrap_two_pi((280.460 + 0.9856474 * n) * kDegToRad);
  const double g = wrap_two_pi((357.528 + 0.9856003 * n) * kDegToRad);
  const double lambda = L + (1.915 * std::sin(g) + 0.020 * std::sin(2.0 * g)) * kDegToRad;
  const double eps = (23.439 - 0.0000004 * n) * kDegToRad;
  const double alpha_true = std::atan2(std::cos(eps) * std::sin(lambda), std::cos(lambda));
  const double delta_true = std::asin(std::sin(eps) * std::sin(lambda));

  a.mean_longitude = L;
  a.alpha_s = wrap_two_pi(a.alpha_m0 + L);
  a.delta_omega = wrap_pi(alpha_true - a.alpha_s);    // -(equation of time), within +-4.5 deg
  a.delta_delta = delta_true - 0.0;                   // delta_m0 = 0
  a.lambda_t = wrap_pi(a.lambda_m0 + a.delta_omega);  // eq. (3)
  a.phi_t = a.delta_delta;
  a.alpha_t = wrap_two_pi(a.alpha_s + a.delta_omega);  // eq. (4)
  a.delta_t = a.delta_delta;
  a.distance_au = 1.00014 - 0.01671 * std::cos(g) - 0.00014 * std::cos(2.0 * g);
  return a;
}

Vec3 PaperSun::position_gcrf_m(const Epoch& t) const {
  const PaperSunAngles a = angles(t);
  const double cd = std::cos(a.delta_t);
  const Vec3 of_date(cd * std::cos(a.alpha_t), cd * std::sin(a.alpha_t), std::sin(a.delta_t));
  return mean_of_date_to_gcrf(of_date, t) * (a.distance_au * kAstronomicalUnit_m);
}

// ---------------------------------------------------------------------------------------------
// PreciseSun: the apparent geocentric Sun, GCRS axes.
//
// Included:
//  - Ephemeris: eraEpv00, ERFA's (SOFA's) fit to the planetary theory VSOP2000 anchored to JPL
//    DE405, heliocentric and barycentric Earth in BCRS axes (= GCRS axes; the 1.5e-8 relativistic
//    scale between the two is neglected). Stated error against DE405 for 1900-2100 (eraEpv00 note
//    4): heliocentric position 3.7 km RMS, 11.2 km max (0.015" max); barycentric velocity 1.4 mm/s
//    RMS. Errors roughly double by 1800 and 2200.
//  - Light time: the Sun's barycentric position (Earth bary - Earth helio) at t - tau, tau = |r|/c
//    (~499 s), iterated twice; the Sun moves ~13 m/s about the barycentre, so this is ~6 km, 0.01".
//  - Annual aberration: eraAb with the Earth's barycentric velocity (and ERFA's small solar
//    potential term): ~20.5". For illumination the apparent direction is the right one, since it is
//    the direction from which the light arrives at the (Earth-bound) observer, and the Earth's
//    shadow is cast along it in the geocentric frame.
// Not included:
//  - Diurnal / orbital aberration of the spacecraft itself (its velocity, up to ~8 km/s in LEO,
//    changes the apparent direction by up to 5.5"): the model is geocentric by interface.
//  - Gravitational deflection of light: nil for light leaving the Sun's own centre.
//  - TDB - TT (< 1.7 ms; the Sun moves 7e-5" in that time): TT is passed to eraEpv00 as TDB.
//  - Nutation / precession: none needed, the result is in GCRF, not of date.
Vec3 PreciseSun::geometric_position_gcrf_m(const Epoch& t) const {
  const JulianDate tt = t.tt();
  double pvh[2][3], pvb[2][3];
  eraEpv00(tt.jd1, tt.jd2, pvh, pvb);
  return -from_erfa(pvh[0]) * kAstronomicalUnit_m;
}

Vec3 PreciseSun::position_gcrf_m(const Epoch& t) const {
  const JulianDate tt = t.tt();
  double pvh[2][3], pvb[2][3];
  eraEpv00(tt.jd1, tt.jd2, pvh, pvb);  // status +1 outside 1900-2100: still ~km-level, accepted
  const Vec3 earth_b = from_erfa(pvb[0]);
  const Vec3 earth_v = from_erfa(pvb[1]);  // au/day, barycentric
  // Light time: the Sun as it was tau ~ 499 s ago. Its barycentric motion (~13 m/s, turning over
  // years) is linear to far below a millimetre over tau, so one ephemeris call with the Sun's
  // barycentric velocity replaces re-evaluating eraEpv00 at t - tau (which tripled the cost of a
  // step of a long run).
  const Vec3 sun_b = from_erfa(pvb[0]) - from_erfa(pvh[0]);  // Sun barycentric at t, au
  const Vec3 sun_v = from_erfa(pvb[1]) - from_erfa(pvh[1]);  // au/day
  Vec3 r = sun_b - earth_b;                                  // geometric Sun - Earth, au
  for (int iteration = 0; iteration < 2; ++iteration) {
    const double tau_d = r.norm() / kSpeedOfLight_au_per_day;
    r = (sun_b - tau_d * sun_v) - earth_b;
  }
  const double distance_au = r.norm();
  const Vec3 natural = r / distance_au;
  const Vec3 v = earth_v / kSpeedOfLight_au_per_day;  // units of c
  const double bm1 = std::sqrt(1.0 - v.squaredNorm());
  double pnat[3] = {natural.x(), natural.y(), natural.z()};
  double vc[3] = {v.x(), v.y(), v.z()};
  double ppr[3];
  eraAb(pnat, vc, distance_au, bm1, ppr);
  return from_erfa(ppr) * (distance_au * kAstronomicalUnit_m);
}

// ---------------------------------------------------------------------------------------------
// InterpolatedSun.
//
// Velocities by a central difference of +-kDerivativeStep_s: its error delta^2/6 |x^(3)| (~1e-9
// m/s^3 for the annual term) is ~2e-5 m/s, which moves the interpolant by well under a metre over
// h. The step is long enough that the difference of two 1.5e11 m positions keeps ~8 digits.
namespace {
constexpr double kDerivativeStep_s = 300.0;
}

InterpolatedSun::InterpolatedSun(std::unique_ptr<SunModel> exact, const Epoch& start, double span_s,
                                 double node_spacing_s)
    : exact_(std::move(exact)), start_(start), span_s_(std::max(0.0, span_s)), h_(node_spacing_s) {
  if (!exact_) throw std::invalid_argument("InterpolatedSun: no model to interpolate");
  if (!(h_ > 0.0) || !std::isfinite(span_s_)) throw std::invalid_argument("InterpolatedSun: bad span or spacing");
  const size_t nodes = static_cast<size_t>(std::ceil(span_s_ / h_)) + 1;
  position_m_.resize(nodes);
  velocity_mps_.resize(nodes);
  for (size_t i = 0; i < nodes; ++i) {
    const Epoch t = start_ + static_cast<double>(i) * h_;
    position_m_[i] = exact_->position_gcrf_m(t);
    velocity_mps_[i] =
        (exact_->position_gcrf_m(t + kDerivativeStep_s) - exact_->position_gcrf_m(t - kDerivativeStep_s)) /
        (2.0 * kDerivativeStep_s);
  }
}

Vec3 InterpolatedSun::position_gcrf_m(const Epoch& t) const {
  const double s = t - start_;
  if (!(s >= 0.0 && s <= span_s_) || position_m_.size() < 2) return exact_->position_gcrf_m(t);
  const size_t i = std::min(static_cast<size_t>(s / h_), position_m_.size() - 2);
  const double x = (s - static_cast<double>(i) * h_) / h_;  // in [0, 1] within the interval
  const double x2 = x * x, x3 = x2 * x;
  const double h00 = 2 * x3 - 3 * x2 + 1, h10 = x3 - 2 * x2 + x, h01 = -2 * x3 + 3 * x2, h11 = x3 - x2;
  return h00 * position_m_[i] + (h10 * h_) * velocity_mps_[i] + h01 * position_m_[i + 1] +
         (h11 * h_) * velocity_mps_[i + 1];
}

// ---------------------------------------------------------------------------------------------
// The mean Sun. Mean solar time is the hour angle of the mean Sun + 12 h, and UT1 is mean solar
// time at Greenwich, so the mean Sun's Greenwich hour angle is 15 deg/h (UT1 - 12 h) and its right
// ascension of date GMST - 15 deg/h (UT1 - 12 h). With the IAU 2006 GMST at UT1 = 0 h on J2000
// (100.4606 deg) that is 280.4606 deg, and it grows by 0.98564736 deg/day: the Astronomical
// Almanac's mean longitude of the Sun (L, sun.cpp's PaperSun), as it must be. It is on the mean
// equator of date; its GCRF right ascension comes from the direction rotated into GCRF.
double mean_sun_right_ascension_gcrf(const Epoch& t) {
  const JulianDate u = t.utc();  // UT1 = UTC (|UT1 - UTC| < 0.9 s, 0.004 deg)
  const JulianDate tt = t.tt();
  double day_fraction = (u.jd1 - 0.5 - std::floor(u.jd1 - 0.5)) + u.jd2;
  day_fraction -= std::floor(day_fraction);
  const double gmst = eraGmst06(u.jd1, u.jd2, tt.jd1, tt.jd2);
  const double ra_of_date = gmst - (kTwoPi * day_fraction - kPi);
  const Vec3 gcrf = mean_of_date_to_gcrf(Vec3(std::cos(ra_of_date), std::sin(ra_of_date), 0.0), t);
  return wrap_two_pi(std::atan2(gcrf.y(), gcrf.x()));
}

double raan_for_local_time(double local_time_h, const Epoch& t) {
  return wrap_two_pi(mean_sun_right_ascension_gcrf(t) + (local_time_h - 12.0) * (kTwoPi / 24.0));
}

double local_time_of_node(double raan_rad, const Epoch& t) {
  const double h = 12.0 + wrap_pi(raan_rad - mean_sun_right_ascension_gcrf(t)) * (24.0 / kTwoPi);
  return h >= 24.0 ? h - 24.0 : h;
}

std::string_view to_string(SunModelKind kind) { return kSunModelNames.name(kind); }

std::unique_ptr<SunModel> make_sun_model(SunModelKind kind) {
  switch (kind) {
    case SunModelKind::paper: return std::make_unique<PaperSun>();
    case SunModelKind::precise: return std::make_unique<PreciseSun>();
    case SunModelKind::fixed: break;
  }
  throw std::invalid_argument("a fixed Sun (sun.model \"fixed\") is given in the body frame and has no model");
}

}  // namespace umbra
