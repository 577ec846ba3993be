// One solar cell: the datasheet moved to a temperature, the single-diode fit to it, the cell's
// curve and its maximum-power point.
#include "umbra/flight/power.hpp"

#include "internal/junction.hpp"
#include "internal/scalar_search.hpp"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <stdexcept>

namespace umbra {

using power_internal::golden_section_max;
using power_internal::IllinoisBracket;
using power_internal::junction;
using power_internal::solve_decreasing;

CellDatasheet CellDatasheet::at_temperature(double t_c) const {
  CellDatasheet d = *this;
  const double dt = t_c - temperature_c;
  d.isc_a += disc_dt_a_k * dt;
  d.voc_v += dvoc_dt_v_k * dt;
  d.imp_a += dimp_dt_a_k * dt;
  d.vmp_v += dvmp_dt_v_k * dt;
  d.temperature_c = t_c;
  return d;
}

double SingleDiodeCell::junction_voltage(double net_current_a) const { return junction(*this, net_current_a, nullptr); }

double SingleDiodeCell::current(double v, double iph) const {
  auto f = [&](double i, double* d) {
    double dx = 0;
    const double val = junction(*this, iph - i, &dx) - i * rs_ohm - v;
    if (d) *d = -dx - rs_ohm;
    return val;
  };
  // Expand a bracket around the photocurrent until f changes sign.
  double step = std::max(1e-6, 1e-3 * std::fabs(iph));
  double lo = iph - step, hi = iph;
  for (int k = 0; k < 200 && f(lo, nullptr) < 0; ++k) lo -= (step *= 2);
  step = std::max(1e-6, 1e-3 * std::fabs(iph));
  for (int k = 0; k < 200 && f(hi, nullptr) > 0; ++k) hi += (step *= 2);
  return solve_decreasing(f, lo, hi, 0.5 * (lo + hi));
}

SingleDiodeCell SingleDiodeCell::scaled(double s) const {
  SingleDiodeCell c = *this;
  c.iph_a *= s;
  c.i0_a *= s;
  c.rs_ohm /= s;
  c.rsh_ohm /= s;
  return c;
}

// The fit. With Rsh given, the unknowns are Iph, I0, a and Rs, and the datasheet gives four
// conditions: I(0) = Isc, I(Voc) = 0, I(Vmp) = Imp and dP/dV = 0 at (Vmp, Imp) (the classic
// "five-parameter" fit of De Soto, Klein & Beckman, Solar Energy 80 (2006) 78, with Rsh fixed
// instead of the fifth, ill-conditioned equation). The first two give I0 and Iph in closed form
// for any (a, Rs):
//   I0 = (Isc (1 + Rs/Rsh) - Voc/Rsh) / (exp(Voc/a) - exp(Isc Rs/a)),  Iph = Voc/Rsh + I0 (exp(Voc/a) - 1).
// For fixed a, the model's current at Vmp falls as Rs grows (it is Imp - ... at Rs = 0 if a is
// small enough, and -Imp at Rs = (Voc - Vmp)/Imp, where the junction sits at Voc), so Rs(a) is a
// bisection. What is left is one equation in a, dP/dV(Vmp; a, Rs(a)) = 0, found by a log-spaced
// scan for the sign change and bisection.
SingleDiodeCell fit_single_diode(const CellDatasheet& s) {
  const double isc = s.isc_a, voc = s.voc_v, imp = s.imp_a, vmp = s.vmp_v, rsh = s.shunt_ohm;
  if (!(isc > 0 && voc > 0 && imp > 0 && vmp > 0 && rsh > 0 && s.irradiance_w_m2 > 0 && s.area_m2 > 0) ||
      !std::isfinite(isc + voc + imp + vmp + rsh)) {
    throw std::invalid_argument("cell figures must be finite and positive");
  }
  if (!(imp < isc)) throw std::invalid_argument("imp_a must be less than isc_a");
  if (!(vmp < voc)) throw std::invalid_argument("vmp_v must be less than voc_v");
  if (!(vmp * imp > 0.25 * voc * isc)) throw std::invalid_argument("fill factor Vmp Imp / (Voc Isc) must exceed 0.25");
  auto params = [&](double a, double rs, double& i0, double& iph) {
    i0 = (isc * (1 + rs / rsh) - voc / rsh) / (std::exp(voc / a) - std::exp(isc * rs / a));
    iph = voc / rsh + i0 * std::expm1(voc / a);
  };
  auto mpp_current_error = [&](double a, double rs) {
    double i0, iph;
    params(a, rs, i0, iph);
    const double x = vmp + imp * rs;
    return iph - i0 * std::expm1(x / a) - x / rsh - imp;
  };
  const double rs_max = (voc - vmp) / imp;
  auto rs_of = [&](double a, bool& ok) {
    ok = mpp_current_error(a, 0.0) >= 0;
    if (!ok) return 0.0;
    double lo = 0, hi = rs_max;
    for (int k = 0; k < 200 && hi - lo > 1e-15 * rs_max; ++k) {
      const double mid = 0.5 * (lo + hi);
      (mpp_current_error(a, mid) >= 0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  // Rs(a) is the root of the decreasing mpp_current_error(a, .) on [0, rs_max]; rs_bracket narrows
  // [lo, hi] around it by regula falsi (Illinois) to 1e-9 of rs_max, a few evaluations where
  // rs_of takes ~50 bisections. rs_of's root lies in that bracket, so where dP/dV has one sign
  // well away from 0 at both ends (sure_dpdv), it has that sign at rs_of's root: the scan's and the
  // bisection's signs, hence the bracket and the fit, are the ones rs_of alone gives, bit for bit.
  // `hint`: a nearby a's root (the scan's last), which Rs(a) moves from continuously: a bracket of
  // +-5 % around it is tried first.
  auto rs_bracket = [&](double a, double hint, double& lo, double& hi) {
    double f_lo = 0, f_hi = 0;
    bool bracketed = false;
    if (hint > 0) {
      lo = 0.95 * hint;
      hi = std::min(1.05 * hint, rs_max);
      f_lo = mpp_current_error(a, lo);
      bracketed = f_lo >= 0 && (f_hi = mpp_current_error(a, hi)) < 0;
    }
    if (!bracketed) {
      lo = 0;
      hi = rs_max;
      f_lo = mpp_current_error(a, lo);
      f_hi = mpp_current_error(a, hi);
      if (!(f_lo >= 0 && f_hi < 0)) return false;
    }
    IllinoisBracket bracket{lo, hi, f_lo, f_hi};
    for (int k = 0; k < 100 && bracket.hi - bracket.lo > 1e-9 * rs_max; ++k) {
      const double x = bracket.guess();
      const double fx = mpp_current_error(a, x);
      bracket.update(x, fx, fx >= 0);
    }
    lo = bracket.lo;
    hi = bracket.hi;
    return hi - lo <= 1e-9 * rs_max;
  };
  auto dpdv = [&](double a, double rs) {
    double i0, iph;
    params(a, rs, i0, iph);
    const double x = vmp + imp * rs;
    const double g = i0 / a * std::exp(x / a) + 1.0 / rsh;
    return imp - vmp * g / (1 + g * rs);
  };
  // Past this fraction of Imp, dP/dV at the two ends of rs_bracket's 1e-9 bracket has the sign
  // it has everywhere inside it.
  constexpr double kSureSign = 1e-6;
  // dP/dV(Vmp; a, Rs(a)), or a value of its sign (see rs_bracket); `ok`: a fit with Rs >= 0 exists.
  double hint = 0;
  auto sure_dpdv = [&](double a, bool& ok) {
    ok = mpp_current_error(a, 0.0) >= 0;
    double lo = 0, hi = 0;
    if (ok && rs_bracket(a, hint, lo, hi)) {
      hint = 0.5 * (lo + hi);
      const double r_lo = dpdv(a, lo), r_hi = dpdv(a, hi);
      if (r_lo > kSureSign * imp && r_hi > kSureSign * imp) return std::min(r_lo, r_hi);
      if (r_lo < -kSureSign * imp && r_hi < -kSureSign * imp) return std::max(r_lo, r_hi);
    }
    return dpdv(a, rs_of(a, ok));
  };
  // a from Voc/600 (exp(Voc/a) stays below 1e261) to Voc/3.
  const int scan = 600;
  const double a_lo = voc / 600.0, a_hi = voc / 3.0;
  double prev_a = 0, prev_r = 0;
  bool have_prev = false, found = false;
  double lo = 0, hi = 0;
  for (int k = 0; k <= scan && !found; ++k) {
    const double a = a_lo * std::pow(a_hi / a_lo, static_cast<double>(k) / scan);
    bool ok = false;
    const double r = sure_dpdv(a, ok);
    if (!ok) {
      have_prev = false;
      continue;
    }
    if (have_prev && ((prev_r <= 0) != (r <= 0))) {
      lo = prev_a;
      hi = a;
      found = true;
    }
    prev_a = a;
    prev_r = r;
    have_prev = true;
  }
  if (!found)
    throw std::invalid_argument("no single-diode fit with Rs >= 0 matches these Isc, Voc, Imp, Vmp and shunt_ohm");
  bool ok = false;
  const double r_lo = dpdv(lo, rs_of(lo, ok));
  for (int k = 0; k < 200 && hi - lo > 1e-15 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    const double r = sure_dpdv(mid, ok);
    ((r <= 0) == (r_lo <= 0) ? lo : hi) = mid;
  }
  SingleDiodeCell c;
  c.a_v = 0.5 * (lo + hi);
  c.rs_ohm = rs_of(c.a_v, ok);
  params(c.a_v, c.rs_ohm, c.i0_a, c.iph_a);
  c.rsh_ohm = rsh;
  c.reference_irradiance_w_m2 = s.irradiance_w_m2;
  if (!(c.i0_a > 0 && c.iph_a > 0 && c.rs_ohm >= 0))
    throw std::invalid_argument("single-diode fit gave non-physical parameters");
  return c;
}

OperatingPoint cell_max_power(const SingleDiodeCell& cell, double iph) {
  if (!(iph > 0)) return {};
  // P(I) = I V(I) is unimodal on [0, Iph] (V is decreasing and concave there); golden section in I
  // needs no inner solve.
  auto p = [&](double i) { return i * cell.voltage(i, iph); };
  const auto [a, b] = golden_section_max(p, 0.0, iph, 1e-15 * iph, 200);
  const double i = 0.5 * (a + b);
  const double v = cell.voltage(i, iph);
  return {v, i, v * i};
}

std::ostream& operator<<(std::ostream& os, const SingleDiodeCell& c) {
  return os << "SingleDiodeCell{iph " << c.iph_a << " A, i0 " << c.i0_a << " A, a " << c.a_v << " V, rs " << c.rs_ohm
            << " Ohm, rsh " << c.rsh_ohm << " Ohm at " << c.reference_irradiance_w_m2 << " W/m^2}";
}

std::ostream& operator<<(std::ostream& os, const OperatingPoint& op) {
  return os << "{" << op.voltage_v << " V, " << op.current_a << " A, " << op.power_w << " W}";
}

}  // namespace umbra
