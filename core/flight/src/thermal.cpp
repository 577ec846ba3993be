#include "umbra/flight/thermal.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <ostream>
#include <sstream>
#include <stdexcept>

// The exact step. With Q >= 0 held constant and eps = e_f + e_b, write T_eq = (Q / (eps sigma))^(1/4),
// x = T / T_eq and k = eps sigma T_eq^3 / C. The balance becomes dx/dt = k (1 - x^4), separable:
//
//   int dx / (1 - x^4) = k t,   1 / (1 - x^4) = [1 / (1 - x^2) + 1 / (1 + x^2)] / 2,
//   F(x) = [artanh(x) + atan(x)] / 2          for x < 1 (heating toward T_eq),
//   F(x) = [arcoth(x) + atan(x)] / 2          for x > 1 (cooling toward T_eq),
//
// both with F' = 1 / (1 - x^4), and F(x(t)) = F(x0) + k t. x never crosses 1 (T_eq is a fixed
// point), so each branch stays on its side: that is the no-overshoot property. Inverting F:
//  - x < 1: z = artanh(x), G(z) = [z + atan(tanh z)] / 2, G'(z) = [1 + 1 / cosh(2z)] / 2 in (1/2, 1].
//    G is concave and increasing, so Newton from z0 (left of the root) climbs monotonically to it.
//  - x > 1: w = arcoth(x), and atan(coth w) = pi/2 - atan(tanh w), so F = pi/4 + K(w) with
//    K(w) = [w - atan(tanh w)] / 2, K'(w) = sinh^2(w) / cosh(2w) in [0, 1/2): K is convex and
//    increasing, so Newton from a start right of the root descends monotonically to it. A right
//    start: K(w) >= (w - pi/4) / 2 gives w = 2c + pi/4 for K(w) = c; a closer one, (3c)^(1/3) x 1.1
//    (K ~ w^3 / 3 for small w), is taken when it is right of the root too.
//    For small w, K is its series w^3/3 - w^5/3 + 122 w^7/315 (the direct form would cancel).
// With Q = 0 the balance is C dT/dt = -eps sigma T^4: 1 / T^3 = 1 / T0^3 + 3 eps sigma t / C.
// Far above a tiny T_eq (x > 1e6 at the step's end) that law is used as well: the neglected Q
// changes the rate by x^-4 < 1e-24.

namespace umbra {

namespace {

constexpr double kPi = std::numbers::pi;

void check_fraction(double v, const char* name) {
  if (!(v >= 0.0 && v <= 1.0)) {
    std::ostringstream os;
    os << name << " must be in [0, 1], not " << v;
    throw std::invalid_argument(os.str());
  }
}

void check_positive(double v, const char* name) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    std::ostringstream os;
    os << name << " must be positive and finite, not " << v;
    throw std::invalid_argument(os.str());
  }
}

double finite_or_zero(double v) { return std::isfinite(v) ? v : 0.0; }

double emissivity_sum(const ThinPlateThermal& p) { return p.emissivity_front + p.emissivity_back; }

/// K(w) = [w - atan(tanh w)] / 2 without cancellation for small w.
double k_of_w(double w) {
  if (w < 1e-2) {
    const double w2 = w * w;
    return w * w2 * (1.0 / 3.0 - w2 * (1.0 / 3.0 - w2 * (122.0 / 315.0)));
  }
  return 0.5 * (w - std::atan(std::tanh(w)));
}

double dk_of_w(double w) {
  const double s = std::sinh(w);
  return s * s / std::cosh(2.0 * w);
}

/// The cooling law with no input: 1 / T^3 = 1 / T0^3 + 3 eps sigma t / C.
double radiate_only(double t0_k, double eps_sigma, double c, double dt_s) {
  return t0_k / std::cbrt(1.0 + 3.0 * eps_sigma * t0_k * t0_k * t0_k * dt_s / c);
}

constexpr int kMaxNewton = 100;

}  // namespace

void check(const ThinPlateThermal& p) {
  check_fraction(p.absorptance_front, "absorptance_front");
  check_fraction(p.absorptance_back, "absorptance_back");
  check_fraction(p.emissivity_front, "emissivity_front");
  check_fraction(p.emissivity_back, "emissivity_back");
  if (!(emissivity_sum(p) > 0.0)) {
    throw std::invalid_argument("emissivity_front + emissivity_back must be positive: the plate could not cool");
  }
  check_positive(p.heat_capacity_j_m2_k, "heat_capacity_j_m2_k");
  check_positive(p.initial_temperature_k, "initial_temperature_k");
}

double absorbed_w_m2(const ThinPlateThermal& p, const PlateHeatInput& in) {
  const double absorbed = p.absorptance_front * finite_or_zero(in.front.solar_w_m2) +
                          p.emissivity_front * finite_or_zero(in.front.infrared_w_m2) +
                          p.absorptance_back * finite_or_zero(in.back.solar_w_m2) +
                          p.emissivity_back * finite_or_zero(in.back.infrared_w_m2);
  return std::max(0.0, absorbed - std::max(0.0, finite_or_zero(in.electrical_w_m2)));
}

double equilibrium_temperature_k(const ThinPlateThermal& p, const PlateHeatInput& in) {
  return std::pow(absorbed_w_m2(p, in) / (emissivity_sum(p) * kStefanBoltzmann_W_m2_K4), 0.25);
}

double thermal_time_constant_s(const ThinPlateThermal& p, double temperature_k) {
  const double t = temperature_k;
  return p.heat_capacity_j_m2_k / (4.0 * kStefanBoltzmann_W_m2_K4 * emissivity_sum(p) * t * t * t);
}

double step_plate_temperature(const ThinPlateThermal& p, double temperature_k, const PlateHeatInput& in, double dt_s) {
  const double q = absorbed_w_m2(p, in);
  const double eps_sigma = emissivity_sum(p) * kStefanBoltzmann_W_m2_K4;
  const double c = p.heat_capacity_j_m2_k;
  const double t_eq = std::pow(q / eps_sigma, 0.25);
  const double t0 = temperature_k;
  if (!(t0 > 0.0) || !std::isfinite(t0)) return t_eq;
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return t0;
  if (q == 0.0) return radiate_only(t0, eps_sigma, c, dt_s);
  const double x0 = t0 / t_eq;
  if (x0 == 1.0) return t0;
  const double k = eps_sigma * t_eq * t_eq * t_eq / c;
  const double delta = k * dt_s;  // the advance of F, k t

  double x = 1.0;
  if (x0 < 1.0) {
    // Heating: G(z) = G(z0) + delta, Newton from z0 upward.
    const auto g = [](double z) { return 0.5 * (z + std::atan(std::tanh(z))); };
    double z = std::atanh(x0);
    const double target = g(z) + delta;
    for (int i = 0; i < kMaxNewton; ++i) {
      const double step = (target - g(z)) / (0.5 * (1.0 + 1.0 / std::cosh(2.0 * z)));
      if (!(step > 1e-16 * std::max(1.0, z))) break;  // converged (or rounding turned it back)
      z += step;
    }
    x = std::tanh(z);
  } else {
    // Cooling: far above a tiny equilibrium the input does not matter (see the top of the file).
    const double t_radiated = radiate_only(t0, eps_sigma, c, dt_s);
    if (t_radiated > 1e6 * t_eq) return t_radiated;
    // K(w) = K(w0) + delta, Newton from the right downward.
    const double target = k_of_w(std::atanh(1.0 / x0)) + delta;
    double w = 2.0 * target + kPi / 4.0;
    const double close = 1.1 * std::cbrt(3.0 * target);
    if (close < w && k_of_w(close) >= target) w = close;
    for (int i = 0; i < kMaxNewton; ++i) {
      const double slope = dk_of_w(w);
      if (!(slope > 0.0)) break;
      const double step = (k_of_w(w) - target) / slope;
      if (!(step > 1e-16 * w)) break;
      w -= step;
    }
    x = 1.0 / std::tanh(w);
  }
  // Rounding may land a hair beyond either end; the exact solution lies between them.
  return std::clamp(t_eq * x, std::min(t0, t_eq), std::max(t0, t_eq));
}

std::ostream& operator<<(std::ostream& os, const ThinPlateThermal& p) {
  return os << "ThinPlateThermal{a_f=" << p.absorptance_front << ", a_b=" << p.absorptance_back
            << ", e_f=" << p.emissivity_front << ", e_b=" << p.emissivity_back << ", C=" << p.heat_capacity_j_m2_k
            << " J/(m^2 K), T0=" << p.initial_temperature_k << " K}";
}

std::ostream& operator<<(std::ostream& os, const PlateHeatInput& in) {
  return os << "PlateHeatInput{front=" << in.front << ", back=" << in.back << ", P_el/A=" << in.electrical_w_m2
            << " W/m^2}";
}

}  // namespace umbra
