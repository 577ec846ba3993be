#include "umbra/flight/sun.hpp"

#include "umbra/flight/orbit.hpp"

#include <erfa.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <vector>

namespace umbra {
namespace {

constexpr double kArcsec = kDegToRad / 3600.0;

double hms_to_rad(double h, double m, double s) { return (h + m / 60.0 + s / 3600.0) * 15.0 * kDegToRad; }
double dms_to_rad(double sign, double d, double m, double s) { return sign * (d + m / 60.0 + s / 3600.0) * kDegToRad; }

Mat3 to_mat(const double m[3][3]) {
  Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m[i][j];
  return r;
}

/// GCRF -> true equator and equinox of date (IAU 2006/2000A bias-precession-nutation, eraPnm06a).
Vec3 gcrf_to_true_of_date(const Vec3& r, const Epoch& t) {
  const JulianDate tt = t.tt();
  double rnpb[3][3];
  eraPnm06a(tt.jd1, tt.jd2, rnpb);
  return to_mat(rnpb) * r;
}

/// GCRF -> mean equator and equinox of date (eraPmat06), the frame of PaperSun's angles.
Vec3 gcrf_to_mean_of_date(const Vec3& r, const Epoch& t) {
  const JulianDate tt = t.tt();
  double rbp[3][3];
  eraPmat06(tt.jd1, tt.jd2, rbp);
  return to_mat(rbp) * r;
}

struct RaDec {
  double ra, dec;
};

RaDec ra_dec(const Vec3& r) {
  double ra = std::atan2(r.y(), r.x());
  if (ra < 0) ra += 2.0 * std::numbers::pi;
  return {ra, std::atan2(r.z(), std::hypot(r.x(), r.y()))};
}

/// Apparent ecliptic longitude of date [rad, -pi..pi]: true equator of date rotated by the true
/// obliquity (IAU 2006 mean obliquity + IAU 2000A nutation in obliquity).
double apparent_ecliptic_longitude(const Vec3& r_gcrf, const Epoch& t) {
  const JulianDate tt = t.tt();
  double dpsi = 0, deps = 0;
  eraNut06a(tt.jd1, tt.jd2, &dpsi, &deps);
  const double eps = eraObl06(tt.jd1, tt.jd2) + deps;
  const Vec3 q = gcrf_to_true_of_date(r_gcrf, t);
  return std::atan2(q.y() * std::cos(eps) + q.z() * std::sin(eps), q.x());
}

/// Angular separation of two RA/Dec points [rad].
double separation(const RaDec& a, const RaDec& b) {
  const auto unit = [](const RaDec& p) {
    return Vec3(std::cos(p.dec) * std::cos(p.ra), std::cos(p.dec) * std::sin(p.ra), std::sin(p.dec));
  };
  return angle_between(unit(a), unit(b));
}

// ---------------------------------------------------------------------------------------------
// PreciseSun against published apparent positions.

TEST(PreciseSun, MatchesMeeusExample25b) {
  // Meeus, "Astronomical Algorithms", 2nd ed. (1998), ch. 25, p. 165: the Sun on 1992 October 13.0
  // TD (JDE 2448908.5) from the full VSOP87 theory, apparent, true equator and equinox of date:
  // RA 13h13m30.749s, Dec -7 deg 47' 01.74". Meeus works in FK5 with IAU 1980 nutation, we in ICRS
  // with IAU 2006/2000A: the frames and theories agree to a few hundredths of an arcsecond.
  const Epoch t = Epoch::from_tt({2448908.5, 0.0});
  const RaDec got = ra_dec(gcrf_to_true_of_date(PreciseSun().position_gcrf_m(t), t));
  const RaDec want{hms_to_rad(13, 13, 30.749), dms_to_rad(-1, 7, 47, 1.74)};
  EXPECT_NEAR((got.ra - want.ra) * std::cos(want.dec) / kArcsec, 0.0, 0.1);
  EXPECT_NEAR((got.dec - want.dec) / kArcsec, 0.0, 0.1);
}

// USNO "Earth's Seasons: Equinoxes, Solstices" tables, to the minute of UT (as reproduced in the
// Wikipedia articles on the solstices): the instants when the apparent geocentric ecliptic
// longitude of the Sun is 0, 90, 180, 270 deg.
struct Season {
  const char* utc;
  double longitude_deg;
};
const Season kUsnoSeasons[] = {
    {"2016-03-20T04:30:00Z", 0},   {"2016-06-20T22:34:00Z", 90},  {"2016-09-22T14:21:00Z", 180},
    {"2016-12-21T10:44:00Z", 270}, {"2018-03-20T16:15:00Z", 0},   {"2018-06-21T10:07:00Z", 90},
    {"2018-09-23T01:54:00Z", 180}, {"2018-12-21T22:23:00Z", 270}, {"2019-03-20T21:58:00Z", 0},
    {"2019-06-21T15:54:00Z", 90},  {"2019-09-23T07:50:00Z", 180}, {"2019-12-22T04:19:00Z", 270},
    {"2020-03-20T03:50:00Z", 0},   {"2020-06-20T21:44:00Z", 90},  {"2020-09-22T13:31:00Z", 180},
    {"2020-12-21T10:02:00Z", 270},
};

TEST(PreciseSun, EquinoxesAndSolsticesMatchUsno) {
  // The minute rounding is +-30 s; the Sun's apparent longitude moves at most 1.019 deg/day
  // (perihelion) = 0.0425"/s, so +-1.27"; UT1 - UTC < 0.9 s adds < 0.04". Tolerance 1.4".
  // Measured: |diff| <= 1.13" over the 16 instants, mean -0.26".
  for (const Season& s : kUsnoSeasons) {
    const Epoch t = Epoch::from_iso8601(s.utc);
    const double lon = apparent_ecliptic_longitude(PreciseSun().position_gcrf_m(t), t);
    const double diff = std::remainder(lon - s.longitude_deg * kDegToRad, 2.0 * std::numbers::pi);
    EXPECT_NEAR(diff / kArcsec, 0.0, 1.4) << s.utc;
  }
}

TEST(PreciseSun, EquinoxesAndSolsticesMatchDe405ToTheSecond) {
  // 2022 seasons to the second of TT from J. Tanner's DE405-based "Equinoxes and Solstices
  // Calculator" (neoprogrammics.com): Mar 20 15:34:33, Jun 21 09:15:00, Dec 21 21:49:22 TT.
  // +-0.5 s of rounding is +-0.02"; the tolerance adds eraEpv00's error against DE405 (0.015" max)
  // and nutation-model differences. Measured: -0.04", -0.00", -0.01". (Its September equinox,
  // Sep 23 01:05:35 TT, is 43 s (1.8") from ours; USNO's minute, 01:04 UT, fits both, so it is left
  // out as a third-party value we cannot confirm.)
  const struct {
    int month, day, hour, minute, second;
    double longitude_deg;
  } kSeasons2022[] = {{3, 20, 15, 34, 33, 0}, {6, 21, 9, 15, 0, 90}, {12, 21, 21, 49, 22, 270}};
  for (const auto& s : kSeasons2022) {
    double tt1 = 0, tt2 = 0;
    ASSERT_EQ(eraDtf2d("TT", 2022, s.month, s.day, s.hour, s.minute, s.second, &tt1, &tt2), 0);
    const Epoch t = Epoch::from_tt({tt1, tt2});
    const double lon = apparent_ecliptic_longitude(PreciseSun().position_gcrf_m(t), t);
    const double diff = std::remainder(lon - s.longitude_deg * kDegToRad, 2.0 * std::numbers::pi);
    EXPECT_NEAR(diff / kArcsec, 0.0, 0.1) << "2022-" << s.month << "-" << s.day;
  }
}

// astropy get_sun (GCRS) from tests/reference/sun_reference.py, pasted verbatim.
struct AstropySun {
  double jd1, jd2, x_au, y_au, z_au;
};
// astropy 5.2.1, pyerfa 2.0.0.1: get_sun(Time(jd1, jd2, scale='tt')).cartesian [au]
const AstropySun kAstropySun[] = {
    {2448908.5, 0.0, -0.937431044827604, -0.313081702462668, -0.135741216982952},    // 1992-10-13T00:00:00.000 TT
    {2451544.5, 0.5, 0.177037360461690, -0.887444937502175, -0.384750004927162},     // 2000-01-01T12:00:00.000 TT
    {2455000.5, 0.25, 0.053025049624706, 0.930945890652155, 0.403593106595506},      // 2009-06-18T06:00:00.000 TT
    {2457754.5, 0.75, 0.192400066467970, -0.884761664887896, -0.383551803862752},    // 2017-01-01T18:00:00.000 TT
    {2460754.5, 0.6154, 0.995955105852371, -0.001837739543844, -0.000806125022414},  // 2025-03-20T14:46:10.560 TT
    {2461122.5, 0.35, 0.995836227207061, 0.037454156355722, 0.016232580842000},      // 2026-03-23T08:24:00.000 TT
    {2461300.5, 0.125, -0.999499671034915, 0.098303922724093, 0.042616294275883},    // 2026-09-17T03:00:00.000 TT
    {2462502.5, 0.9, 0.189233860341749, -0.885364679154490, -0.383782788896588},     // 2030-01-01T21:36:00.000 TT
    {2469807.5, 0.5, 0.180116587453020, -0.886975620866039, -0.384431677665093},     // 2050-01-01T12:00:00.000 TT
};

TEST(PreciseSun, MatchesAstropyGcrs) {
  // Same ephemeris (eraEpv00) and aberration (eraAb); astropy skips the light-time iteration, which
  // moves the Sun by its barycentric motion over ~499 s (<= 15 m/s: 7.5 km, 0.01"). Tolerances:
  // 0.02" in direction, 10 km in distance.
  for (const AstropySun& ref : kAstropySun) {
    const Epoch t = Epoch::from_tt({ref.jd1, ref.jd2});
    const Vec3 want = Vec3(ref.x_au, ref.y_au, ref.z_au) * kAstronomicalUnit_m;
    const Vec3 got = PreciseSun().position_gcrf_m(t);
    EXPECT_LT(angle_between(got, want) / kArcsec, 0.02) << t;
    EXPECT_NEAR(got.norm() - want.norm(), 0.0, 10e3) << t;
  }
}

TEST(PreciseSun, AberrationIsAbout20Arcseconds) {
  // Annual aberration: kappa = 20.49552" (IERS Conventions 2010 constant of aberration), times
  // sin(angle between the Sun and the Earth's velocity) ~ 1; the apparent Sun lags the geometric one
  // along the ecliptic. Band 19.8"..21.2" covers the orbit's eccentricity (v varies +-1.7%).
  for (int month = 1; month <= 12; ++month) {
    const Epoch t = Epoch::from_utc(2026, month, 15, 0, 0, 0.0);
    const PreciseSun sun;
    const double shift = angle_between(sun.position_gcrf_m(t), sun.geometric_position_gcrf_m(t)) / kArcsec;
    EXPECT_GT(shift, 19.8) << t;
    EXPECT_LT(shift, 21.2) << t;
  }
}

TEST(PreciseSun, DistanceSpansPerihelionToAphelion) {
  // Earth's orbit: 0.98329 au at perihelion (early January), 1.01671 au at aphelion (early July),
  // a (1 -+ e) with e = 0.0167.
  const PreciseSun sun;
  double lo = 2, hi = 0;
  for (int day = 0; day < 365; ++day) {
    const double r =
        sun.position_gcrf_m(Epoch::from_utc(2026, 1, 1, 0, 0, 0.0) + day * 86400.0).norm() / kAstronomicalUnit_m;
    lo = std::min(lo, r);
    hi = std::max(hi, r);
  }
  EXPECT_NEAR(lo, 0.98329, 2e-4);
  EXPECT_NEAR(hi, 1.01671, 2e-4);
}

// ---------------------------------------------------------------------------------------------
// PaperSun.

TEST(PaperSun, MeanSunEquationsAsPrinted) {
  // Eq. (1): at 12:00 Beijing time (04:00 UTC) the mean sun is over 120 deg E, and it moves 15 deg
  // west per hour. Eq. (2): alpha_m0 = lambda_m0 + 15 (t_h - 20) = 0 for every t_h.
  const PaperSun sun;
  const PaperSunAngles noon = sun.angles(Epoch::from_iso8601("2026-05-01T04:00:00Z"));
  EXPECT_NEAR(noon.beijing_hour, 12.0, 1e-9);
  EXPECT_NEAR(noon.lambda_m0 * kRadToDeg, 120.0, 1e-9);
  const PaperSunAngles later = sun.angles(Epoch::from_iso8601("2026-05-01T06:30:00Z"));
  EXPECT_NEAR(later.lambda_m0 * kRadToDeg, 120.0 - 2.5 * 15.0, 1e-9);
  EXPECT_NEAR(sun.angles(Epoch::from_iso8601("2026-05-01T12:00:00Z")).lambda_m0 * kRadToDeg, 0.0, 1e-9);
  for (int hour = 0; hour < 48; ++hour) {
    const PaperSunAngles a = sun.angles(Epoch::from_utc(2026, 1, 1, 0, 0, 0.0) + hour * 1800.0 + 0.37);
    EXPECT_NEAR(a.alpha_m0, 0.0, 1e-12);
    EXPECT_NEAR(std::remainder(a.alpha_t - (a.alpha_s + a.delta_omega), 2 * std::numbers::pi), 0.0, 1e-12);
    EXPECT_EQ(a.phi_t, a.delta_delta);
    EXPECT_EQ(a.delta_t, a.delta_delta);
  }
}

TEST(PaperSun, PositionIsTheAnglesRotatedIntoGcrf) {
  // position_gcrf_m = R au along (alpha_t, delta_t) of date, precessed to GCRF: undoing the
  // precession must give the angles back to rounding (1e-15 rad per operation, a few of them).
  const PaperSun sun;
  for (int k = 0; k < 50; ++k) {
    const Epoch t = Epoch::from_utc(1990, 1, 1, 0, 0, 0.0) + k * 3.7e7;  // 1990 .. 2047
    const PaperSunAngles a = sun.angles(t);
    const Vec3 r = sun.position_gcrf_m(t);
    EXPECT_LT(separation(ra_dec(gcrf_to_mean_of_date(r, t)), {a.alpha_t, a.delta_t}), 1e-13) << t;
    EXPECT_NEAR(r.norm() / kAstronomicalUnit_m, a.distance_au, 1e-14);
  }
}

TEST(PaperSun, MatchesMeeusLowAccuracyExample25a) {
  // Meeus (1998), example 25.a, the low-accuracy method (stated to 0.01 deg), 1992 October 13.0 TD:
  // apparent RA 13h13m31.4s, Dec -7 deg 47' 06". PaperSun's angles are of date, like Meeus'; it lacks
  // nutation (Meeus' correction is -0.00478 sin(Omega) deg here) and uses UT for n (TD - UT = 59 s,
  // 2.4" of solar motion): 0.01 deg covers both formulae's stated accuracy.
  const PaperSunAngles a = PaperSun().angles(Epoch::from_tt({2448908.5, 0.0}));
  const RaDec want{hms_to_rad(13, 13, 31.4), dms_to_rad(-1, 7, 47, 6)};
  EXPECT_LT(separation({a.alpha_t, a.delta_t}, want) * kRadToDeg, 0.01);
  EXPECT_NEAR(a.distance_au, 0.99766, 1e-4);  // Meeus 25.a: R = 0.99766 au
}

TEST(PaperSun, EquationOfTimeExtremes) {
  // The equation of time E = -Delta-Omega (as time, 4 min per degree) reaches about -14.2 min in
  // mid-February and +16.4 min in early November (Astronomical Almanac; Meeus ch. 28).
  const PaperSun sun;
  double lo = 1e9, hi = -1e9;
  for (int day = 0; day < 365; ++day) {
    const double e_min =
        -sun.angles(Epoch::from_utc(2026, 1, 1, 12, 0, 0.0) + day * 86400.0).delta_omega * kRadToDeg * 4.0;
    lo = std::min(lo, e_min);
    hi = std::max(hi, e_min);
  }
  EXPECT_NEAR(lo, -14.2, 0.3);
  EXPECT_NEAR(hi, 16.4, 0.3);
}

TEST(PaperSun, SubsolarLongitudeMatchesPreciseSun) {
  // Eq. (3) gives the subsolar point's longitude; the precise one is the true-of-date RA minus the
  // Greenwich apparent sidereal time (eraGst06a, UT1 taken as UTC: < 0.9 s = 0.004 deg).
  const PaperSun paper;
  const PreciseSun precise;
  for (int k = 0; k < 200; ++k) {
    const Epoch t = Epoch::from_utc(2026, 1, 1, 0, 0, 0.0) + k * 157931.0;  // ~1.8 days apart, all hours
    const PaperSunAngles a = paper.angles(t);
    const JulianDate u = t.utc(), tt = t.tt();
    const double gast = eraGst06a(u.jd1, u.jd2, tt.jd1, tt.jd2);
    const double ra = ra_dec(gcrf_to_true_of_date(precise.position_gcrf_m(t), t)).ra;
    const double lon = std::remainder(ra - gast, 2 * std::numbers::pi);
    EXPECT_NEAR(std::remainder(a.lambda_t - lon, 2 * std::numbers::pi) * kRadToDeg, 0.0, 0.02) << t;
    EXPECT_NEAR(a.phi_t * kRadToDeg, ra_dec(gcrf_to_true_of_date(precise.position_gcrf_m(t), t)).dec * kRadToDeg, 0.01)
        << t;
  }
}

// The paper model's error, measured: every hour of 2026, the angle between PaperSun and PreciseSun
// (both GCRF, both apparent) and the difference in distance. Measured (g++ 12, Release, 8760 hours):
//   max 0.01013 deg (36.5"), RMS 0.00496 deg (17.9"), distance max 12901 km (8.6e-5 au).
// The Almanac states 0.01 deg for its formulae; the assertions leave ~20% over the measured values.
TEST(PaperSun, ErrorOverAYear) {
  const PaperSun paper;
  const PreciseSun precise;
  const Epoch start = Epoch::from_iso8601("2026-01-01T00:00:00Z");
  double max_deg = 0, sum_sq = 0, max_km = 0;
  int n = 0;
  for (int hour = 0; hour < 365 * 24; ++hour, ++n) {
    const Epoch t = start + hour * 3600.0;
    const Vec3 p = paper.position_gcrf_m(t), q = precise.position_gcrf_m(t);
    const double err = angle_between(p, q) * kRadToDeg;
    max_deg = std::max(max_deg, err);
    sum_sq += err * err;
    max_km = std::max(max_km, std::abs(p.norm() - q.norm()) / 1e3);
  }
  const double rms_deg = std::sqrt(sum_sq / n);
  std::printf(
      "PaperSun vs PreciseSun, 2026 hourly (%d samples): max %.5f deg (%.1f\"), RMS %.5f deg (%.1f\"), "
      "distance max %.0f km\n",
      n, max_deg, max_deg * 3600, rms_deg, rms_deg * 3600, max_km);
  RecordProperty("max_error_deg", std::to_string(max_deg));
  RecordProperty("rms_error_deg", std::to_string(rms_deg));
  EXPECT_LT(max_deg, 0.012);
  EXPECT_LT(rms_deg, 0.006);
  EXPECT_LT(max_km, 15000.0);
}

// astropy's mean Sun in GCRS, from tests/reference/sso_reference.py, pasted verbatim.
struct MeanSunRow {
  const char* iso_utc;
  double ra_mean_deg;
  double ra_apparent_deg;
};
// astropy 5.2.1: {ISO UTC, mean Sun RA GCRS [deg], apparent Sun RA GCRS [deg]}
constexpr MeanSunRow kAstropyMeanSun[] = {
    {"2026-03-20T00:00:00Z", 357.205461677, 359.101281568},
    {"2026-06-21T12:00:00Z", 89.360220657, 89.750286472},
    {"2024-12-01T06:30:00Z", 250.292235261, 247.517010960},
    {"2030-09-23T18:45:00Z", 182.264541349, 180.324348952},
    {"2001-01-01T00:00:00Z", 280.701909585, 281.554739314},
};

double wrap_deg(double d) { return std::remainder(d, 360.0); }

TEST(MeanSun, MatchesAstropy) {
  for (const MeanSunRow& row : kAstropyMeanSun) {
    const Epoch t = Epoch::from_iso8601(row.iso_utc);
    EXPECT_NEAR(wrap_deg(mean_sun_right_ascension_gcrf(t) * kRadToDeg - row.ra_mean_deg), 0.0, 1e-6) << row.iso_utc;
    // The apparent Sun is where PreciseSun is; the two differ by the equation of time (at most
    // 16.5 min, 4.1 deg), which is why a node's local time is not counted on the apparent Sun.
    const Vec3 sun = PreciseSun().position_gcrf_m(t);
    EXPECT_NEAR(wrap_deg(std::atan2(sun.y(), sun.x()) * kRadToDeg - row.ra_apparent_deg), 0.0, 1e-5) << row.iso_utc;
    EXPECT_LT(std::abs(wrap_deg(row.ra_mean_deg - row.ra_apparent_deg)), 4.2) << row.iso_utc;
  }
}

TEST(MeanSun, LocalTimeAndRaanAreInverse) {
  const Epoch t = Epoch::from_iso8601("2026-06-21T12:00:00Z");
  // 12:00 puts the node under the mean Sun, 18:00 90 deg east of it.
  EXPECT_NEAR(raan_for_local_time(12.0, t), mean_sun_right_ascension_gcrf(t), 1e-15);
  EXPECT_NEAR(wrap_deg((raan_for_local_time(18.0, t) - mean_sun_right_ascension_gcrf(t)) * kRadToDeg), 90.0, 1e-12);
  for (double h : {0.0, 6.0, 10.5, 13.75, 22.5, 23.99}) {
    EXPECT_NEAR(local_time_of_node(raan_for_local_time(h, t), t), h, 1e-12) << h;
  }
}

// Local mean solar time at the sub-satellite point, by the definition of UT1 (mean solar time at
// Greenwich, taken as UTC): UT + longitude / 15 deg/h, the longitude from the spacecraft's right
// ascension on the mean equator of date minus ERFA's GMST.
double local_mean_solar_time_h(const Vec3& r_gcrf, const Epoch& t) {
  const Vec3 of_date = gcrf_to_mean_of_date(r_gcrf, t);
  const JulianDate u = t.utc(), tt = t.tt();
  const double longitude = std::atan2(of_date.y(), of_date.x()) - eraGmst06(u.jd1, u.jd2, tt.jd1, tt.jd2);
  double day_fraction = (u.jd1 - 0.5 - std::floor(u.jd1 - 0.5)) + u.jd2;
  day_fraction -= std::floor(day_fraction);
  const double h = std::fmod(24.0 * day_fraction + longitude * kRadToDeg / 15.0, 24.0);
  return h < 0 ? h + 24.0 : h;
}

// The first equator crossing (ascending: z from - to +, or descending) after t, to a millisecond.
Epoch node_crossing(const Propagator& p, Epoch t, bool ascending) {
  const auto z = [&](const Epoch& e) { return (ascending ? 1.0 : -1.0) * p.state_gcrf(e).r_m.z(); };
  while (!(z(t) < 0 && z(t + 10.0) >= 0)) t = t + 10.0;
  double lo = 0, hi = 10.0;
  while (hi - lo > 1e-3) {
    const double mid = 0.5 * (lo + hi);
    (z(t + mid) < 0 ? lo : hi) = mid;
  }
  return t + hi;
}

TEST(SunSynchronous, TheNodeCrossesAtItsLocalTimeAllRun) {
  // A 550 km orbit built for a 10:30 ascending node: every ascending crossing over 90 days is at
  // 10:30 local mean solar time at the point crossed, and every descending one at 22:30. The node
  // turns with the mean Sun, so the local time does not drift (the true Sun would move it by the
  // equation of time, up to 16 min, over the same months).
  const Epoch epoch = Epoch::from_iso8601("2026-03-20T00:00:00Z");
  const double a = kEarthEquatorialRadius_m + 550e3;
  const KeplerianPropagator p({a, 0.0, sun_synchronous_inclination(a), raan_for_local_time(10.5, epoch), 0.0, 1.0},
                              epoch, true);
  for (double day : {0.0, 1.0, 10.0, 45.0, 90.0}) {
    const Epoch up = node_crossing(p, epoch + day * 86400.0, true);
    EXPECT_NEAR(local_mean_solar_time_h(p.state_gcrf(up).r_m, up), 10.5, 0.1 / 60.0) << "day " << day;
    const Epoch down = node_crossing(p, up, false);
    EXPECT_NEAR(local_mean_solar_time_h(p.state_gcrf(down).r_m, down), 22.5, 0.1 / 60.0) << "day " << day;
  }
}

TEST(SunModel, FactoryNamesAndErrors) {
  EXPECT_EQ(make_sun_model(SunModelKind::paper)->name(), "paper");
  EXPECT_EQ(make_sun_model(SunModelKind::precise)->name(), "precise");
  EXPECT_THROW(make_sun_model(SunModelKind::fixed), std::invalid_argument);
  // Both models put the Sun about 1 au away in the same direction.
  const Epoch t = Epoch::from_iso8601("2026-06-21T08:24:00Z");
  const Vec3 a = make_sun_model(SunModelKind::paper)->position_gcrf_m(t);
  const Vec3 b = make_sun_model(SunModelKind::precise)->position_gcrf_m(t);
  EXPECT_NEAR(a.norm() / kAstronomicalUnit_m, 1.0, 0.02);
  EXPECT_LT(angle_between(a, b) * kRadToDeg, 0.05);
}

// The interpolant against the model it samples, over a year at 6 h nodes: the header's bound of
// ~0.3 m from the Hermite remainder plus the velocity's finite difference. Asserted at 5 m and
// 1e-10 rad (2e-5"), far below anything an illumination result can see (the Sun's disk is 1e-2 rad).
TEST(InterpolatedSun, WithinAMetreOfPreciseSunOverAYear) {
  const Epoch start = Epoch::from_iso8601("2026-01-01T00:00:00Z");
  const double year_s = 365.25 * 86400.0;
  const InterpolatedSun sun(std::make_unique<PreciseSun>(), start, year_s);
  const PreciseSun exact;
  EXPECT_EQ(sun.name(), "precise");
  double max_m = 0, max_rad = 0;
  for (int k = 0; k <= 20000; ++k) {
    // 20,001 instants, most between nodes (the stride is not a multiple of 6 h).
    const Epoch t = start + year_s * k / 20000.0;
    const Vec3 a = sun.position_gcrf_m(t), b = exact.position_gcrf_m(t);
    max_m = std::max(max_m, (a - b).norm());
    max_rad = std::max(max_rad, angle_between(a, b));
  }
  std::printf("InterpolatedSun vs PreciseSun over a year: max %.3f m, %.2e rad\n", max_m, max_rad);
  RecordProperty("max_error_m", std::to_string(max_m));
  EXPECT_LT(max_m, 5.0);
  EXPECT_LT(max_rad, 1e-10);
}

TEST(InterpolatedSun, ExactAtNodesAndOutsideTheSpan) {
  const Epoch start = Epoch::from_iso8601("2026-03-20T00:00:00Z");
  const InterpolatedSun sun(std::make_unique<PaperSun>(), start, 3 * 86400.0);
  const PaperSun exact;
  EXPECT_EQ(sun.name(), "paper");
  for (double s : {0.0, 6 * 3600.0, 3 * 86400.0}) {
    EXPECT_LT((sun.position_gcrf_m(start + s) - exact.position_gcrf_m(start + s)).norm(), 1e-3) << s;
  }
  // Before and after the span the wrapped model answers, bit for bit.
  for (double s : {-3600.0, 3 * 86400.0 + 1.0, 40 * 86400.0}) {
    EXPECT_EQ(sun.position_gcrf_m(start + s), exact.position_gcrf_m(start + s)) << s;
  }
  EXPECT_THROW(InterpolatedSun(nullptr, start, 86400.0), std::invalid_argument);
  EXPECT_THROW(InterpolatedSun(std::make_unique<PaperSun>(), start, 86400.0, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace umbra
