#pragma once
// The single-diode cell's junction voltage for a net current: the inner loop of every string's
// voltage (string_curves.hpp) and of the cell's own curve (single_diode.cpp), inline in both.

#include "umbra/flight/power.hpp"

#include <algorithm>
#include <cmath>

namespace umbra::power_internal {

// Junction voltage x with I0 (exp(x/a) - 1) + x / Rsh = d, and dx/dd. h(x) is increasing and
// convex, so Newton started at an upper bound descends monotonically onto the root; the bracket
// [lo, hi] and a bisection fallback make that hold in floating point too.
//  d >= 0: x in [0, min(a ln(1 + d/I0), d Rsh)] (the diode alone, or the shunt alone, carrying d);
//  d <  0: x in [d Rsh, (d + I0) Rsh] (the diode's reverse current is at most I0).
inline double junction(const SingleDiodeCell& c, double d, double* dxdd) {
  const double a = c.a_v, i0 = c.i0_a, g = 1.0 / c.rsh_ohm;
  double lo, hi;
  if (d >= 0) {
    lo = 0.0;
    hi = std::min(a * std::log1p(d / i0), d * c.rsh_ohm);
    // Where the diode carries most of d, x = F(x) = a ln(1 + (d - x/Rsh) / I0) contracts by
    // |F'| = a / (Rsh (d - x/Rsh) + a) per step (~1e-2 for a lit cell): from the upper bound hi,
    // F(hi) is a lower bound and F(F(hi)) an upper bound a hair above the root, where Newton
    // then finishes in one or two steps.
    if (d * c.rsh_ohm > hi) {
      const double x1 = a * std::log1p((d - hi * g) / i0);
      const double x2 = a * std::log1p((d - x1 * g) / i0);
      if (x1 >= lo && x2 <= hi && x1 <= x2) {
        lo = x1;
        hi = x2;
      }
    }
  } else {
    lo = d * c.rsh_ohm;
    hi = (d + i0) * c.rsh_ohm;
  }
  double x = hi;
  double dh = i0 / a * std::exp(x / a) + g;
  for (int it = 0; it < 200; ++it) {
    // I0 (e - 1) rather than expm1: the two differ by ~1e-16 I0, far below the tolerance.
    const double e = std::exp(x / a);
    const double h = i0 * (e - 1.0) + x * g - d;
    dh = i0 / a * e + g;
    if (h == 0.0) break;
    if (h > 0)
      hi = x;
    else
      lo = x;
    double xn = x - h / dh;
    if (!(xn >= lo && xn <= hi)) xn = 0.5 * (lo + hi);
    const double step = std::fabs(xn - x);
    x = xn;
    if (step <= 1e-14 * (1.0 + std::fabs(x)) || hi - lo <= 1e-15 * (1.0 + std::fabs(x))) break;
  }
  if (dxdd) *dxdd = 1.0 / dh;
  return x;
}

}  // namespace umbra::power_internal
