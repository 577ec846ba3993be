#include "umbra/flight/orbit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "support/rng.hpp"

namespace umbra {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kEps = std::numeric_limits<double>::epsilon();

/// Difference of two angles reduced to [-pi, pi].
double angle_diff(double a, double b) { return std::remainder(a - b, 2.0 * kPi); }

TEST(SolveKepler, PublishedExamples) {
  // Vallado, "Fundamentals of Astrodynamics and Applications" (4th ed.), Example 2-1:
  // M = 235.4 deg, e = 0.4 -> E = 220.512074767522 deg. Meeus, "Astronomical Algorithms" (1998),
  // Example 30.a: M = 5 deg, e = 0.1 -> E = 5.554589 deg (both to their printed digits).
  EXPECT_NEAR(solve_kepler(235.4 * kDegToRad, 0.4) * kRadToDeg - 360.0, 220.512074767522 - 360.0, 1e-12);
  EXPECT_NEAR(solve_kepler(5.0 * kDegToRad, 0.1) * kRadToDeg, 5.554589, 5e-7);
}

TEST(SolveKepler, RoundTripsForManyEccentricitiesAndAnomalies) {
  // E - e sin E must give M back to the rounding of that very expression: a few ulps of the
  // largest term (|E|, |M| up to 4 pi), so 8 eps (1 + |M| + |E|).
  const std::vector<double> eccentricities = {0.0, 0.1, 0.5, 0.9, 0.99, 0.999, 0.999999};
  std::vector<double> anomalies;
  for (int k = -2000; k <= 2000; ++k) anomalies.push_back(k * (4.0 * kPi / 2000.0) + 1e-3);  // -4 pi .. 4 pi
  for (double tiny : {1e-300, 1e-15, 1e-12, 1e-9, 1e-6, 1e-3}) {
    anomalies.push_back(tiny);
    anomalies.push_back(-tiny);
    anomalies.push_back(kPi - tiny);
  }
  anomalies.push_back(0.0);
  anomalies.push_back(kPi);
  anomalies.push_back(-kPi);
  for (double e : eccentricities) {
    for (double M : anomalies) {
      const double E = solve_kepler(M, e);
      const double residual = E - e * std::sin(E) - M;
      EXPECT_LE(std::abs(residual), 8.0 * kEps * (1.0 + std::abs(M) + std::abs(E))) << "e=" << e << " M=" << M;
      EXPECT_LE(std::abs(E - M), e + 1e-14) << "E within e of M: |E - M| = e |sin E|";
    }
  }
}

TEST(SolveKepler, IncreasingAndPeriodic) {
  // dE/dM = 1 / (1 - e cos E) > 0, and E(M + 2 pi) = E(M) + 2 pi (up to the ulp of 2 pi additions).
  for (double e : {0.1, 0.9, 0.999999}) {
    double previous = -1e9;
    for (int k = 0; k <= 4000; ++k) {
      const double M = -kPi + k * (2.0 * kPi / 4000.0);
      const double E = solve_kepler(M, e);
      EXPECT_GE(E, previous) << "e=" << e << " M=" << M;
      previous = E;
      EXPECT_NEAR(solve_kepler(M + 2.0 * kPi, e), E + 2.0 * kPi, 1e-13);
      EXPECT_NEAR(solve_kepler(-M, e), -E, 1e-15);
    }
  }
}

TEST(Anomalies, TrueMeanRoundTrip) {
  for (double e : {0.0, 0.1, 0.5, 0.9, 0.99}) {
    for (int k = -720; k <= 720; ++k) {
      const double nu = k * (kPi / 180.0) + 0.25;  // -4 pi .. 4 pi, off the grid of multiples of pi
      const double M = true_to_mean_anomaly(nu, e);
      // Conditioning: dnu/dM = (1 + e cos nu)^2 / (1 - e^2)^1.5 reaches 2e3 for e = 0.99 at
      // periapsis, so the round trip is good to ~1e-12 there.
      EXPECT_NEAR(mean_to_true_anomaly(M, e), nu, 2e-12) << "e=" << e << " nu=" << nu;
    }
  }
  // Periapsis and apoapsis are fixed points; e = 0 is the identity.
  EXPECT_EQ(true_to_mean_anomaly(0.0, 0.7), 0.0);
  EXPECT_NEAR(true_to_mean_anomaly(kPi, 0.7), kPi, 1e-15);
  EXPECT_EQ(mean_to_true_anomaly(1.234, 0.0), 1.234);
  // Kepler's second law: the spacecraft spends less mean anomaly near periapsis. For e = 0.5 and
  // nu = 90 deg, E = 60 deg, M = pi/3 - 0.5 sin(pi/3) (cos E = (e + cos nu)/(1 + e cos nu) = 0.5).
  EXPECT_NEAR(true_to_mean_anomaly(kPi / 2.0, 0.5), kPi / 3.0 - 0.5 * std::sin(kPi / 3.0), 1e-15);
}

TEST(KeplerianElements, CircularOrbitPeriod) {
  // T = 2 pi sqrt(a^3 / mu) (Kepler's third law); after one period the state repeats.
  const double a = 7000e3;
  const KeplerianPropagator p({a, 0.0, 0.5, 1.0, 0.0, 0.3}, Epoch::from_iso8601("2026-03-20T00:00:00Z"));
  const double expected = 2.0 * kPi * std::sqrt(a * a * a / kEarthMu_m3s2);
  EXPECT_NEAR(p.period_s(), expected, 1e-12 * expected);
  EXPECT_NEAR(expected, 5828.516, 1e-3);  // for the record: 97.14 min
  const StateVector s0 = p.state_gcrf(p.epoch());
  const StateVector s1 = p.state_gcrf(p.epoch() + p.period_s());
  EXPECT_LT((s1.r_m - s0.r_m).norm(), 1e-6);  // ~2 pi a eps per revolution
  EXPECT_NEAR(s0.r_m.norm(), a, 1e-6);
  EXPECT_NEAR(s0.v_mps.norm(), std::sqrt(kEarthMu_m3s2 / a), 1e-9);
  EXPECT_NEAR(s0.r_m.dot(s0.v_mps), 0.0, 1e-3);
  // Half a period later the spacecraft is on the other side.
  EXPECT_LT((p.state_gcrf(p.epoch() + 0.5 * p.period_s()).r_m + s0.r_m).norm(), 1e-6);
}

TEST(KeplerianElements, StateRoundTrip) {
  test::Rng rng(1234);  // replay: seed 1234, sample index in the message
  for (int k = 0; k < 2000; ++k) {
    KeplerianElements el;
    el.a_m = rng.uniform(6.6e6, 4.3e7);
    el.e = rng.uniform(1e-3, 0.9);
    el.i_rad = rng.uniform(0.01, kPi - 0.01);
    el.raan_rad = rng.uniform(0.0, 2.0 * kPi);
    el.argp_rad = rng.uniform(0.0, 2.0 * kPi);
    el.ta_rad = rng.uniform(0.0, 2.0 * kPi);
    const KeplerianElements back = state_to_elements(elements_to_state(el));
    EXPECT_NEAR(back.a_m, el.a_m, 1e-10 * el.a_m) << "sample " << k;
    EXPECT_NEAR(back.e, el.e, 1e-11) << "sample " << k;
    EXPECT_NEAR(back.i_rad, el.i_rad, 1e-11) << "sample " << k;
    EXPECT_NEAR(angle_diff(back.raan_rad, el.raan_rad), 0.0, 1e-10) << "sample " << k;
    // argp and nu separately are conditioned by 1/e (1e3 here): 1e-9.
    EXPECT_NEAR(angle_diff(back.argp_rad, el.argp_rad), 0.0, 1e-9) << "sample " << k;
    EXPECT_NEAR(angle_diff(back.ta_rad, el.ta_rad), 0.0, 1e-9) << "sample " << k;
    // And the state itself comes back.
    const StateVector s = elements_to_state(el), s2 = elements_to_state(back);
    EXPECT_LT((s2.r_m - s.r_m).norm(), 1e-9 * s.r_m.norm()) << "sample " << k;
    EXPECT_LT((s2.v_mps - s.v_mps).norm(), 1e-9 * s.v_mps.norm()) << "sample " << k;
  }
}

TEST(KeplerianElements, FromStateMatchesValladoExample2_5) {
  // Vallado (4th ed.), Example 2-5 (RV2COE), mu = 398600.4418 km^3/s^2:
  // r = (6524.834, 6862.875, 6448.296) km, v = (4.901327, 5.533756, -1.976341) km/s
  // -> p = 11067.790 km, a = 36127.343 km, e = 0.832853, i = 87.870 deg, RAAN = 227.89 deg,
  //    argp = 53.38 deg, nu = 92.335 deg. The printed inputs carry 7 digits: relative 1e-6 on the
  //    lengths, 1e-3 deg on the angles (RAAN and argp as printed, 1e-2 deg).
  const StateVector s{Vec3(6524.834e3, 6862.875e3, 6448.296e3), Vec3(4.901327e3, 5.533756e3, -1.976341e3)};
  const KeplerianElements el = state_to_elements(s, 398600.4418e9);
  EXPECT_NEAR(el.a_m * (1 - el.e * el.e), 11067.790e3, 1e-6 * 11067.790e3);
  EXPECT_NEAR(el.a_m, 36127.343e3, 1e-6 * 36127.343e3);
  EXPECT_NEAR(el.e, 0.832853, 1e-6);
  EXPECT_NEAR(el.i_rad * kRadToDeg, 87.870, 1e-3);
  EXPECT_NEAR(el.raan_rad * kRadToDeg, 227.89, 1e-2);
  EXPECT_NEAR(el.argp_rad * kRadToDeg, 53.38, 1e-2);
  EXPECT_NEAR(el.ta_rad * kRadToDeg, 92.335, 1e-3);
}

TEST(KeplerianElements, CircularAndEquatorialConventions) {
  // Circular inclined: argp = 0 and ta = argument of latitude.
  const KeplerianElements ci = state_to_elements(elements_to_state({7e6, 0.0, 0.9, 1.2, 0.7, 0.4}));
  EXPECT_EQ(ci.argp_rad, 0.0);
  EXPECT_NEAR(ci.raan_rad, 1.2, 1e-12);
  EXPECT_NEAR(ci.ta_rad, 0.7 + 0.4, 1e-12);
  // Equatorial elliptic: raan = 0 and argp = longitude of periapsis.
  const KeplerianElements ee = state_to_elements(elements_to_state({8e6, 0.2, 0.0, 1.0, 0.5, 2.0}));
  EXPECT_EQ(ee.raan_rad, 0.0);
  EXPECT_NEAR(ee.argp_rad, 1.5, 1e-12);
  EXPECT_NEAR(ee.ta_rad, 2.0, 1e-12);
  // Circular equatorial: ta = true longitude.
  const KeplerianElements ce = state_to_elements(elements_to_state({7e6, 0.0, 0.0, 1.0, 0.5, 2.0}));
  EXPECT_EQ(ce.raan_rad, 0.0);
  EXPECT_EQ(ce.argp_rad, 0.0);
  EXPECT_NEAR(ce.ta_rad, 3.5, 1e-12);
  // Retrograde equatorial (i = pi) keeps the longitude of periapsis measured along the motion.
  const KeplerianElements re = state_to_elements(elements_to_state({8e6, 0.2, kPi, 0.0, 0.5, 2.0}));
  EXPECT_NEAR(re.i_rad, kPi, 1e-12);
  EXPECT_NEAR(re.argp_rad, 0.5, 1e-12);
  EXPECT_NEAR(re.ta_rad, 2.0, 1e-12);
}

TEST(KeplerianElements, InvalidInputIsRejected) {
  EXPECT_THROW(elements_to_state({-7e6, 0.0, 0, 0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(elements_to_state({7e6, 1.0, 0, 0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(elements_to_state({7e6, -0.1, 0, 0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(elements_to_state({7e6, std::nan(""), 0, 0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(KeplerianPropagator({0.0, 0.0, 0, 0, 0, 0}, Epoch()), std::invalid_argument);
  // Escape speed at 7000 km: a hyperbola, not an ellipse.
  EXPECT_THROW(state_to_elements({Vec3(7e6, 0, 0), Vec3(0, 1.5 * std::sqrt(2 * kEarthMu_m3s2 / 7e6), 0)}),
               std::invalid_argument);
  EXPECT_THROW(state_to_elements({Vec3(7e6, 0, 0), Vec3(1000, 0, 0)}), std::invalid_argument);  // radial
  EXPECT_THROW(state_to_elements({Vec3::Zero(), Vec3(0, 7000, 0)}), std::invalid_argument);
}

TEST(KeplerianPropagator, ConservesEnergyAndMomentumWithoutJ2) {
  // Two-body motion: specific energy v^2/2 - mu/r = -mu/(2a) and h = r x v are constants. Each
  // sample is computed afresh from the elements, so the error is rounding only (~1e-15 relative,
  // a few dozen operations): 1e-13.
  const KeplerianElements el{9000e3, 0.3, 1.1, 0.4, 2.0, 0.0};
  const KeplerianPropagator p(el, Epoch::from_iso8601("2026-01-01T00:00:00Z"));
  const double energy0 = -kEarthMu_m3s2 / (2.0 * el.a_m);
  const StateVector s0 = p.state_gcrf(p.epoch());
  const Vec3 h0 = s0.r_m.cross(s0.v_mps);
  EXPECT_EQ(p.raan_rate_rad_s(), 0.0);
  EXPECT_EQ(p.argp_rate_rad_s(), 0.0);
  for (int k = 0; k <= 10000; ++k) {
    const StateVector s = p.state_gcrf(p.epoch() + k * (20.0 * p.period_s() / 10000.0));
    const double energy = 0.5 * s.v_mps.squaredNorm() - kEarthMu_m3s2 / s.r_m.norm();
    EXPECT_NEAR(energy, energy0, 1e-13 * std::abs(energy0)) << "sample " << k;
    EXPECT_LT((s.r_m.cross(s.v_mps) - h0).norm(), 1e-13 * h0.norm()) << "sample " << k;
  }
}

TEST(KeplerianPropagator, SunSynchronousRaanRate) {
  // A sun-synchronous orbit's node turns 360 deg per tropical year, 365.2422 d (Vallado sec. 11.4);
  // a = 7078137 m (700 km altitude), e ~ 0, i = 98.19 deg is such an orbit to within 1%.
  const KeplerianPropagator p({7078137.0, 1e-4, 98.19 * kDegToRad, 0.3, 0.0, 0.0}, Epoch(), true);
  const double sun_rate = 2.0 * kPi / (365.2422 * 86400.0);
  EXPECT_NEAR(p.raan_rate_rad_s(), sun_rate, 0.01 * sun_rate);
  // The propagated states drift the node at that rate: after 30 days, state_to_elements' RAAN is
  // the initial one plus 30 days of drift (the elements are set, so only rounding remains).
  const double dt = 30.0 * 86400.0;
  const KeplerianElements el = state_to_elements(p.state_gcrf(p.epoch() + dt));
  EXPECT_NEAR(angle_diff(el.raan_rad, 0.3 + p.raan_rate_rad_s() * dt), 0.0, 1e-9);
  EXPECT_NEAR(el.i_rad, 98.19 * kDegToRad, 1e-12);
}

TEST(SunSynchronous, InclinationMatchesPublishedValues) {
  // By hand (orbit.cpp): 550 km circular, n = 1.09483e-3 rad/s, (R/a)^2 = 0.847521,
  // cos i = -1.99106e-7 / (1.5 n J2 (R/a)^2) = -0.132130, i = 97.593 deg. 700 km: 98.188 deg, as the
  // test above. Landsat 8 (705 km, NASA's published 98.2 deg) to its printed digits.
  EXPECT_NEAR(sun_synchronous_inclination(kEarthEquatorialRadius_m + 550e3) * kRadToDeg, 97.593, 0.001);
  EXPECT_NEAR(sun_synchronous_inclination(kEarthEquatorialRadius_m + 700e3) * kRadToDeg, 98.188, 0.001);
  EXPECT_NEAR(sun_synchronous_inclination(kEarthEquatorialRadius_m + 705e3) * kRadToDeg, 98.2, 0.05);
  // Eccentricity shrinks p = a (1 - e^2), which speeds the node up: less tilt past 90 deg is needed.
  EXPECT_LT(sun_synchronous_inclination(7e6, 0.05), sun_synchronous_inclination(7e6, 0.0));
  // Higher than about 12,350 km no inclination turns the node fast enough (cos i would be < -1).
  EXPECT_GT(sun_synchronous_inclination(12.3e6) * kRadToDeg, 170.0);
  EXPECT_THROW(sun_synchronous_inclination(12.4e6), std::invalid_argument);
  EXPECT_THROW(sun_synchronous_inclination(-1.0), std::invalid_argument);
  EXPECT_THROW(sun_synchronous_inclination(7e6, 1.0), std::invalid_argument);
}

TEST(SunSynchronous, NodeTurnsAtTheSunsMeanMotion) {
  // The inclination is the one whose J2 rate, as KeplerianPropagator flies it, is the Sun's.
  for (double altitude_km : {300.0, 550.0, 800.0, 1500.0, 4000.0}) {
    for (double e : {0.0, 0.01, 0.1}) {
      const double a = kEarthEquatorialRadius_m + altitude_km * 1e3;
      if (a * (1 - e) < kEarthEquatorialRadius_m) continue;
      const KeplerianPropagator p({a, e, sun_synchronous_inclination(a, e), 1.0, 0.5, 0.0}, Epoch(), true);
      EXPECT_NEAR(p.raan_rate_rad_s(), kSunMeanMotion_rad_s, 1e-14 * kSunMeanMotion_rad_s)
          << altitude_km << " km, e " << e;
    }
  }
  EXPECT_NEAR(kSunMeanMotion_rad_s * kRadToDeg * 86400.0, 360.0 / 365.2422, 1e-15);
}

TEST(BetaAngle, IsTheSunsElevationAboveTheOrbitPlane) {
  // A polar orbit with RAAN 0: h = R3(0) R1(90 deg) z = -y. A Sun at (cos b, -sin b, 0) is b above
  // the plane on h's side; the Sun in the plane (along +-x or z) gives 0.
  const StateVector s = elements_to_state({7e6, 0.0, kPi / 2, 0.0, 0.0, 0.3});
  for (double b_deg : {-90.0, -60.0, -12.5, 0.0, 7.0, 45.0, 89.0, 90.0}) {
    const double b = b_deg * kDegToRad;
    const Vec3 sun = 1.496e11 * Vec3(std::cos(b), -std::sin(b), 0.0);
    EXPECT_NEAR(beta_angle(s.r_m, s.v_mps, sun), b, 1e-12) << b_deg;
  }
  EXPECT_NEAR(beta_angle(s.r_m, s.v_mps, Vec3::UnitZ()), 0.0, 1e-15);
  // It depends on the plane only, not on where the spacecraft is in it, nor on the Sun's distance.
  const StateVector later = elements_to_state({7e6, 0.0, kPi / 2, 0.0, 0.0, 2.1});
  const Vec3 sun(0.3, -0.8, 0.5);
  EXPECT_NEAR(beta_angle(s.r_m, s.v_mps, sun), beta_angle(later.r_m, later.v_mps, 1e9 * sun), 1e-12);
  // Degenerate inputs give 0, never NaN.
  EXPECT_EQ(beta_angle(s.r_m, s.r_m, sun), 0.0);
  EXPECT_EQ(beta_angle(s.r_m, s.v_mps, Vec3::Zero()), 0.0);
}

TEST(KeplerianPropagator, J2RatesVanishWhereTheTheorySaysSo) {
  // dRAAN/dt ~ cos i: 0 for polar orbits. dargp/dt ~ (4 - 5 sin^2 i): 0 at the critical inclination
  // asin(sqrt(4/5)) = 63.4349 deg (Molniya). The J2 part of dM/dt ~ (2 - 3 sin^2 i): 0 at
  // asin(sqrt(2/3)) = 54.7356 deg. ISS-like orbit (a = 6778 km, i = 51.64 deg): about -5 deg/day.
  const auto rates = [](double i_rad) { return KeplerianPropagator({7e6, 0.01, i_rad, 0, 0, 0}, Epoch(), true); };
  EXPECT_NEAR(rates(kPi / 2).raan_rate_rad_s(), 0.0, 1e-20);
  EXPECT_NEAR(rates(std::asin(std::sqrt(0.8))).argp_rate_rad_s(), 0.0, 1e-20);
  const KeplerianPropagator magic = rates(std::asin(std::sqrt(2.0 / 3.0)));
  EXPECT_NEAR(magic.mean_anomaly_rate_rad_s(), std::sqrt(kEarthMu_m3s2 / (7e6 * 7e6 * 7e6)), 1e-18);
  const KeplerianPropagator iss({6778137.0, 0.0005, 51.64 * kDegToRad, 0, 0, 0}, Epoch(), true);
  EXPECT_NEAR(iss.raan_rate_rad_s() * kRadToDeg * 86400.0, -5.0, 0.05);
  // Without J2 the rates are the two-body ones.
  const KeplerianPropagator plain({7e6, 0.01, 1.0, 0, 0, 0}, Epoch());
  EXPECT_EQ(plain.mean_anomaly_rate_rad_s(), std::sqrt(kEarthMu_m3s2 / (7e6 * 7e6 * 7e6)));
}

TEST(KeplerianPropagator, ElementsAtEpochAreTheInput) {
  const KeplerianElements el{7.5e6, 0.05, 0.7, 1.0, 2.0, 3.0};
  const KeplerianPropagator p(el, Epoch::from_iso8601("2026-03-20T12:00:00Z"), true);
  const KeplerianElements now = p.elements_at(p.epoch());
  EXPECT_NEAR(angle_diff(now.ta_rad, el.ta_rad), 0.0, 1e-14);
  EXPECT_NEAR(now.raan_rad, el.raan_rad, 1e-15);
  const KeplerianElements back = state_to_elements(p.state_gcrf(p.epoch()));
  EXPECT_NEAR(angle_diff(back.ta_rad, el.ta_rad), 0.0, 1e-10);
  EXPECT_NEAR(back.a_m, el.a_m, 1e-9 * el.a_m);
  // Before the epoch works too (negative dt).
  EXPECT_NO_THROW(p.state_gcrf(p.epoch() - 86400.0));
}

}  // namespace
}  // namespace umbra
