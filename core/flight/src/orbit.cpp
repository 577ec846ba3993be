#include "umbra/flight/orbit.hpp"

#include "umbra/model/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <ostream>
#include <stdexcept>
#include <string>

namespace umbra {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kEps = std::numeric_limits<double>::epsilon();
/// Below these, state_to_elements treats the orbit as circular / equatorial (KeplerianElements).
constexpr double kCircularEccentricity = 1e-11;
constexpr double kEquatorialSinInclination = 1e-11;

double wrap_two_pi(double x) {
  const double r = std::fmod(x, kTwoPi);
  return r < 0 ? r + kTwoPi : r;
}

void check_elements(const KeplerianElements& el, double mu) {
  const bool finite = std::isfinite(el.a_m) && std::isfinite(el.e) && std::isfinite(el.i_rad) &&
                      std::isfinite(el.raan_rad) && std::isfinite(el.argp_rad) && std::isfinite(el.ta_rad);
  if (!finite) throw std::invalid_argument("orbital elements must be finite numbers");
  if (!(el.a_m > 0))
    throw std::invalid_argument("semi-major axis must be positive (got " + std::to_string(el.a_m) + " m)");
  if (!(el.e >= 0 && el.e < 1)) {
    throw std::invalid_argument("eccentricity must be in [0, 1) for an elliptic orbit (got " + std::to_string(el.e) +
                                ")");
  }
  if (!(mu > 0) || !std::isfinite(mu)) throw std::invalid_argument("gravitational parameter must be positive");
}

}  // namespace

std::ostream& operator<<(std::ostream& os, const StateVector& s) {
  return os << "StateVector{r_m=(" << s.r_m.x() << ", " << s.r_m.y() << ", " << s.r_m.z() << "), v_mps=(" << s.v_mps.x()
            << ", " << s.v_mps.y() << ", " << s.v_mps.z() << ")}";
}

std::ostream& operator<<(std::ostream& os, const KeplerianElements& el) {
  return os << "KeplerianElements{a_m=" << el.a_m << ", e=" << el.e << ", i_deg=" << el.i_rad * kRadToDeg
            << ", raan_deg=" << el.raan_rad * kRadToDeg << ", argp_deg=" << el.argp_rad * kRadToDeg
            << ", ta_deg=" << el.ta_rad * kRadToDeg << "}";
}

// Kepler's equation g(E) = E - e sin E - M = 0, solved by Newton's method.
//
// By symmetry (E(-M) = -E(M)) and periodicity we solve for x = |M| reduced to [0, pi]; the root E*
// is then in [0, pi] too. On [0, pi], g' = 1 - e cos E > 0 and g'' = e sin E >= 0: g is increasing
// and convex. Newton's method on an increasing convex function, started anywhere right of the root,
// moves monotonically down to the root and never overshoots it (each tangent lies below the curve),
// so it converges for every e < 1, however close to 1.
//
// Start value: E0 = min(x + e, pi). x + e is the classic start of Vallado, "Fundamentals of
// Astrodynamics and Applications", Algorithm 2 (KepEqtnE: E0 = M + e for 0 < M < pi), and is right
// of the root because g(x + e) = e (1 - sin(x + e)) >= 0; the clamp to pi, where g(pi) = pi - x >= 0,
// keeps the start inside the convex half-period, which is what the argument above needs. (Danby,
// "Fundamentals of Celestial Mechanics", 1988, sec. 6.6, discusses start values and the near-
// parabolic case.) Near e = 1 and M = 0 the first steps shrink the error only by about 2/3 each (the
// cubic regime E^3 / 6 = M); the worst case seen, e = 0.999999, takes about 30 iterations.
//
// Stop: when the residual is at the rounding level of its own evaluation, or the step is below an
// ulp of E. For e near 1 and small E, E - e sin E loses digits to cancellation; the result is then
// as accurate as the equation itself is conditioned (dE = dg / (1 - e cos E)).
double solve_kepler(double mean_anomaly_rad, double e) {
  UMBRA_CHECK(std::isfinite(mean_anomaly_rad) && e >= 0.0 && e < 1.0);
  const double m = std::remainder(mean_anomaly_rad, kTwoPi);  // exact, in [-pi, pi]
  const double revolutions = mean_anomaly_rad - m;            // a multiple of 2 pi
  if (e == 0.0 || m == 0.0) return mean_anomaly_rad;
  const double sign = m < 0 ? -1.0 : 1.0;
  const double x = std::abs(m);
  double E = std::min(x + e, kPi);
  for (int iteration = 0; iteration < 200; ++iteration) {
    const double g = E - e * std::sin(E) - x;
    const double step = g / (1.0 - e * std::cos(E));
    E -= step;
    if (std::abs(g) <= 2.0 * kEps * (E + x) || std::abs(step) <= kEps * E) break;
  }
  return revolutions + sign * E;
}

double true_to_mean_anomaly(double ta_rad, double e) {
  UMBRA_CHECK(std::isfinite(ta_rad) && e >= 0.0 && e < 1.0);
  const double nu = std::remainder(ta_rad, kTwoPi);
  const double revolutions = ta_rad - nu;
  // tan(E/2) = sqrt((1-e)/(1+e)) tan(nu/2), in the atan2 form that keeps E in nu's half-plane.
  const double E = 2.0 * std::atan2(std::sqrt(1.0 - e) * std::sin(0.5 * nu), std::sqrt(1.0 + e) * std::cos(0.5 * nu));
  return revolutions + (E - e * std::sin(E));
}

double mean_to_true_anomaly(double M_rad, double e) {
  UMBRA_CHECK(std::isfinite(M_rad) && e >= 0.0 && e < 1.0);
  const double m = std::remainder(M_rad, kTwoPi);
  const double revolutions = M_rad - m;
  const double E = solve_kepler(m, e);  // in [-pi, pi]
  return revolutions + 2.0 * std::atan2(std::sqrt(1.0 + e) * std::sin(0.5 * E), std::sqrt(1.0 - e) * std::cos(0.5 * E));
}

StateVector elements_to_state(const KeplerianElements& el, double mu) {
  check_elements(el, mu);
  // Perifocal frame (x to periapsis, z along the angular momentum), then the 3-1-3 rotation
  // R3(raan) R1(i) R3(argp) into GCRF (Vallado, Algorithm 10 COE2RV).
  const double p = el.a_m * (1.0 - el.e * el.e);
  const double c = std::cos(el.ta_rad), s = std::sin(el.ta_rad);
  const double r = p / (1.0 + el.e * c);
  const double vscale = std::sqrt(mu / p);
  const Vec3 r_pf(r * c, r * s, 0.0);
  const Vec3 v_pf(-vscale * s, vscale * (el.e + c), 0.0);
  const Mat3 q = (Eigen::AngleAxisd(el.raan_rad, Vec3::UnitZ()) * Eigen::AngleAxisd(el.i_rad, Vec3::UnitX()) *
                  Eigen::AngleAxisd(el.argp_rad, Vec3::UnitZ()))
                     .toRotationMatrix();
  return {q * r_pf, q * v_pf};
}

KeplerianElements state_to_elements(const StateVector& s, double mu) {
  const Vec3& r = s.r_m;
  const Vec3& v = s.v_mps;
  if (!r.allFinite() || !v.allFinite()) throw std::invalid_argument("state vector must be finite");
  if (!(mu > 0)) throw std::invalid_argument("gravitational parameter must be positive");
  const double rn = r.norm();
  if (rn == 0.0) throw std::invalid_argument("state vector has zero position");
  const Vec3 h = r.cross(v);
  const double hn = h.norm();
  if (!(hn > 1e-14 * rn * v.norm())) {
    throw std::invalid_argument("state vector has no angular momentum (rectilinear motion)");
  }
  const double energy = 0.5 * v.squaredNorm() - mu / rn;
  if (!(energy < 0.0)) throw std::invalid_argument("state vector is not on an elliptic orbit (energy >= 0)");

  KeplerianElements el;
  el.a_m = -mu / (2.0 * energy);
  // Eccentricity vector (Vallado, Algorithm 9 RV2COE), points to periapsis.
  const Vec3 e_vec = ((v.squaredNorm() - mu / rn) * r - r.dot(v) * v) / mu;
  el.e = e_vec.norm();
  const Vec3 h_hat = h / hn;
  el.i_rad = std::atan2(std::hypot(h.x(), h.y()), h.z());
  // Angles measured about h_hat with atan2, accurate in every quadrant and near 0 and pi.
  const auto angle_about_h = [&](const Vec3& from, const Vec3& to) {
    return wrap_two_pi(std::atan2(from.cross(to).dot(h_hat), from.dot(to)));
  };
  const Vec3 node(-h.y(), h.x(), 0.0);  // z x h, toward the ascending node
  const bool equatorial = node.norm() < kEquatorialSinInclination * hn;
  const bool circular = el.e < kCircularEccentricity;
  // Reference direction in the orbit plane: the ascending node, or the x axis for equatorial orbits.
  const Vec3 reference = equatorial ? Vec3::UnitX() : Vec3(node / node.norm());
  el.raan_rad = equatorial ? 0.0 : wrap_two_pi(std::atan2(node.y(), node.x()));
  if (circular) {
    el.argp_rad = 0.0;
    el.ta_rad = angle_about_h(reference, r);  // argument of latitude (or true longitude)
  } else {
    el.argp_rad = angle_about_h(reference, e_vec);
    el.ta_rad = angle_about_h(e_vec, r);
  }
  return el;
}

// Sun-synchronous inclination (Vallado, "Fundamentals of Astrodynamics and Applications", 3rd ed.
// 2007, ch. 11, sun-synchronous orbits; Wertz & Larson, "Space Mission Analysis and Design", 3rd
// ed. 1999, sec. 6.2): the node must precess eastward at the Sun's mean motion n_sun,
//   dRAAN/dt = -(3/2) n J2 (R/p)^2 cos i = n_sun   ->   cos i = -n_sun / ((3/2) n J2 (R/p)^2),
// with n = sqrt(mu / a^3) (the same rate KeplerianPropagator flies, so its node keeps the local
// time). 550 km circular: n = 1.0948e-3 rad/s, (R/a)^2 = 0.8475, cos i = -0.13213, i = 97.59 deg.
double sun_synchronous_inclination(double a_m, double e) {
  if (!(std::isfinite(a_m) && a_m > 0)) throw std::invalid_argument("semi-major axis must be positive");
  if (!(e >= 0 && e < 1)) throw std::invalid_argument("eccentricity must be in [0, 1)");
  const double n = std::sqrt(kEarthMu_m3s2 / (a_m * a_m * a_m));
  const double p = a_m * (1.0 - e * e);
  const double rate_per_cos_i = 1.5 * n * kEarthJ2 * (kEarthEquatorialRadius_m / p) * (kEarthEquatorialRadius_m / p);
  const double cos_i = -kSunMeanMotion_rad_s / rate_per_cos_i;
  if (cos_i < -1.0) {
    throw std::invalid_argument("no inclination makes an orbit of a = " + std::to_string(a_m / 1e3) +
                                " km sun-synchronous: J2 turns its node at most " +
                                std::to_string(rate_per_cos_i / kSunMeanMotion_rad_s) + " times the Sun's rate");
  }
  return std::acos(cos_i);
}

double beta_angle(const Vec3& r_m, const Vec3& v_mps, const Vec3& sun) {
  const Vec3 h = r_m.cross(v_mps);
  const double hn = h.norm(), sn = sun.norm();
  if (!(hn > 0) || !(sn > 0) || !std::isfinite(hn) || !std::isfinite(sn)) return 0.0;
  return std::asin(std::clamp(h.dot(sun) / (hn * sn), -1.0, 1.0));
}

// First-order secular J2 rates (Vallado 3rd ed. sec. 9.6, Algorithm 64 PKEPLER), p = a (1 - e^2),
// n = sqrt(mu / a^3):
//   dRAAN/dt = -(3/2) n J2 (R/p)^2 cos i
//   dargp/dt =  (3/4) n J2 (R/p)^2 (4 - 5 sin^2 i)
//   dM/dt    =  n + (3/4) n J2 (R/p)^2 sqrt(1 - e^2) (2 - 3 sin^2 i)
// (the last is Vallado's perturbed mean motion n-bar; PKEPLER's listing keeps dM/dt = n, which
// leaves an along-track drift of up to ~0.5 deg per orbit in LEO unmodelled).
KeplerianPropagator::KeplerianPropagator(const KeplerianElements& elements, const Epoch& epoch, bool j2)
    : elements_(elements), epoch_(epoch) {
  check_elements(elements, kEarthMu_m3s2);
  const double a = elements.a_m, e = elements.e;
  mean_motion_rad_s_ = std::sqrt(kEarthMu_m3s2 / (a * a * a));
  mean_anomaly0_rad_ = true_to_mean_anomaly(elements.ta_rad, e);
  mean_anomaly_rate_rad_s_ = mean_motion_rad_s_;
  if (j2) {
    const double p = a * (1.0 - e * e);
    const double k =
        1.5 * mean_motion_rad_s_ * kEarthJ2 * (kEarthEquatorialRadius_m / p) * (kEarthEquatorialRadius_m / p);
    const double s2 = std::sin(elements.i_rad) * std::sin(elements.i_rad);
    raan_rate_rad_s_ = -k * std::cos(elements.i_rad);
    argp_rate_rad_s_ = 0.5 * k * (4.0 - 5.0 * s2);
    mean_anomaly_rate_rad_s_ += 0.5 * k * std::sqrt(1.0 - e * e) * (2.0 - 3.0 * s2);
  }
}

double KeplerianPropagator::period_s() const { return kTwoPi / mean_motion_rad_s_; }
double KeplerianPropagator::raan_rate_rad_s() const { return raan_rate_rad_s_; }
double KeplerianPropagator::argp_rate_rad_s() const { return argp_rate_rad_s_; }
double KeplerianPropagator::mean_anomaly_rate_rad_s() const { return mean_anomaly_rate_rad_s_; }

KeplerianElements KeplerianPropagator::elements_at(const Epoch& t) const {
  const double dt = t - epoch_;
  KeplerianElements el = elements_;
  el.raan_rad = wrap_two_pi(elements_.raan_rad + raan_rate_rad_s_ * dt);
  el.argp_rad = wrap_two_pi(elements_.argp_rad + argp_rate_rad_s_ * dt);
  // Reduce M before converting so that the true anomaly comes back in [0, 2 pi).
  const double M = wrap_two_pi(mean_anomaly0_rad_ + mean_anomaly_rate_rad_s_ * dt);
  el.ta_rad = wrap_two_pi(mean_to_true_anomaly(M, elements_.e));
  return el;
}

StateVector KeplerianPropagator::state_gcrf(const Epoch& t) const {
  return elements_to_state(elements_at(t), kEarthMu_m3s2);
}

}  // namespace umbra
