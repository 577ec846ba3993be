#pragma once
// Orbits: classical elements, the Kepler equation, and a two-body propagator with optional J2
// secular drift. Everything in GCRF, metres, seconds, radians.

#include "umbra/model/geometry.hpp"
#include "umbra/flight/time.hpp"

#include <numbers>
#include <optional>

#include <iosfwd>

namespace umbra {

/// Earth's gravitational parameter GM including the atmosphere [m^3/s^2]: WGS 84 (NIMA TR8350.2,
/// 3rd ed. 2000, table 3.1: 3986004.418e8), the same value as EGM96 and the IERS Conventions 2010.
constexpr double kEarthMu_m3s2 = 3.986004418e14;
/// Earth's equatorial radius [m]: WGS 84 semi-major axis a (NIMA TR8350.2, table 3.1).
constexpr double kEarthEquatorialRadius_m = 6378137.0;
/// Earth's flattening: WGS 84, f = 1 / 298.257223563 (NIMA TR8350.2, table 3.1).
constexpr double kEarthFlattening = 1.0 / 298.257223563;
/// Earth's second zonal harmonic J2 (unnormalised): EGM96, J2 = -sqrt(5) C20 with the normalised
/// C20 = -0.484165371736e-3 (Lemoine et al. 1998, NASA/TP-1998-206861), = 1.0826267e-3.
constexpr double kEarthJ2 = 1.08262668e-3;

/// The Sun's mean motion, 360 deg per tropical year of 365.2422 days [rad/s]: the nodal
/// precession rate that makes an orbit sun-synchronous.
constexpr double kSunMeanMotion_rad_s = 2.0 * std::numbers::pi / (365.2422 * 86400.0);

/// Position and velocity, GCRF.
struct StateVector {
  Vec3 r_m = Vec3::Zero();    ///< position [m]
  Vec3 v_mps = Vec3::Zero();  ///< velocity [m/s]
};

std::ostream& operator<<(std::ostream& os, const StateVector& s);

/// Spacecraft trajectory: KeplerianPropagator (below), TlePropagator (SGP4, sgp4.hpp) and
/// OemPropagator (an interpolated CCSDS OEM, oem.hpp) implement it.
class Propagator {
 public:
  virtual ~Propagator() = default;
  virtual StateVector state_gcrf(const Epoch& t) const = 0;
  /// The span over which state_gcrf is valid (an ephemeris file's usable span); none for
  /// propagators valid at any time. The scenario checks its run against this before it starts.
  virtual std::optional<TimeSpan> valid_span() const { return std::nullopt; }
};

/// Classical (Keplerian) elements of an elliptic orbit, referred to the GCRF equator and equinox.
/// Conventions for the singular cases, used by state_to_elements: circular (e = 0) -> argp = 0 and
/// ta is the argument of latitude; equatorial (i = 0 or pi) -> raan = 0 and argp is the longitude of
/// periapsis; both -> raan = argp = 0 and ta is the true longitude.
struct KeplerianElements {
  double a_m = 0;       ///< semi-major axis [m], > 0
  double e = 0;         ///< eccentricity, 0 <= e < 1
  double i_rad = 0;     ///< inclination [rad], 0..pi
  double raan_rad = 0;  ///< right ascension of the ascending node [rad]
  double argp_rad = 0;  ///< argument of periapsis [rad]
  double ta_rad = 0;    ///< true anomaly [rad]
};

std::ostream& operator<<(std::ostream& os, const KeplerianElements& el);

/// Eccentric anomaly E [rad] solving Kepler's equation E - e sin E = M, for 0 <= e < 1: Newton's
/// method from a start value that makes it converge monotonically for every M and e (tested up to
/// e = 0.999999); the start value and the proof are at the definition. E is in the same revolution
/// as M: E(M + 2 pi) = E(M) + 2 pi. Precondition 0 <= e < 1 and finite M (UMBRA_CHECK).
double solve_kepler(double mean_anomaly_rad, double e);
/// Mean anomaly from true anomaly, same revolution.
double true_to_mean_anomaly(double ta_rad, double e);
/// True anomaly from mean anomaly, same revolution.
double mean_to_true_anomaly(double M_rad, double e);

/// Elements to position and velocity (two-body). Throws std::invalid_argument for a <= 0,
/// e outside [0, 1), or non-finite values.
StateVector elements_to_state(const KeplerianElements& el, double mu = kEarthMu_m3s2);
/// Position and velocity to elements, with the conventions of KeplerianElements for circular and
/// equatorial orbits (e below 1e-11, sin i below 1e-11). Throws std::invalid_argument if the
/// state is not an elliptic orbit (zero position, energy >= 0, zero angular momentum).
KeplerianElements state_to_elements(const StateVector& s, double mu = kEarthMu_m3s2);

/// The inclination [rad, 90..180 deg] of a sun-synchronous orbit of semi-major axis a_m and
/// eccentricity e: the one whose first-order secular J2 nodal precession (the rate
/// KeplerianPropagator flies, -(3/2) n J2 (R/p)^2 cos i) equals kSunMeanMotion_rad_s; derivation
/// in orbit.cpp and docs/models.md. Throws std::invalid_argument for invalid a or e, or when the
/// orbit is too high for any inclination to precess that fast (a above about 12,350 km at e = 0).
double sun_synchronous_inclination(double a_m, double e = 0.0);

/// The beta angle [rad, -pi/2..pi/2]: the angle between the orbit plane and the direction to the
/// Sun, positive when the Sun is on the side of the orbit's angular momentum r x v.
/// beta = asin(h_hat . s_hat), with `sun` the Sun's position (or any vector toward it) from the
/// Earth's centre, GCRF. 0 for a zero angular momentum or a zero Sun vector.
double beta_angle(const Vec3& r_m, const Vec3& v_mps, const Vec3& sun);

/// Two-body propagation from elements at an epoch, optionally with the J2 secular drift of the RAAN,
/// the argument of perigee and the mean anomaly. The rates are the first-order secular J2 rates
/// (Vallado, "Fundamentals of Astrodynamics and Applications", 3rd ed. 2007, sec. 9.6 and
/// Algorithm 64 PKEPLER; the RAAN and perigee rates are also Curtis, "Orbital Mechanics for
/// Engineering Students", sec. 4.7), written out in orbit.cpp. The elements are taken as mean
/// elements; short-period J2 terms (km-level in LEO) are not modelled. The J2 equator is the GCRF
/// equator (the true equator of date differs by the precession of the pole, 0.14 deg in 2026).
class KeplerianPropagator final : public Propagator {
 public:
  /// Throws std::invalid_argument for invalid elements (see elements_to_state).
  KeplerianPropagator(const KeplerianElements& elements, const Epoch& epoch, bool j2 = false);
  StateVector state_gcrf(const Epoch& t) const override;
  /// Two-body (Keplerian) period 2 pi sqrt(a^3 / mu) [s], also with J2.
  double period_s() const;
  double raan_rate_rad_s() const;  // 0 without J2
  double argp_rate_rad_s() const;  ///< 0 without J2
  /// dM/dt [rad/s]: the mean motion sqrt(mu/a^3), plus the J2 secular term when enabled.
  double mean_anomaly_rate_rad_s() const;
  /// The osculating (two-body) elements at t: the ones state_gcrf(t) is computed from.
  KeplerianElements elements_at(const Epoch& t) const;
  const KeplerianElements& elements() const { return elements_; }
  const Epoch& epoch() const { return epoch_; }

 private:
  KeplerianElements elements_;
  Epoch epoch_;
  double mean_anomaly0_rad_ = 0;
  double mean_motion_rad_s_ = 0;
  double raan_rate_rad_s_ = 0;
  double argp_rate_rad_s_ = 0;
  double mean_anomaly_rate_rad_s_ = 0;
};

}  // namespace umbra
