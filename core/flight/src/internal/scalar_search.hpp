#pragma once
// The one-dimensional searches of the power model, shared by the cell (single_diode.cpp) and the
// panel (string_curves.hpp, power.cpp): in a header, so that they inline where they are called.

#include <algorithm>
#include <cmath>
#include <utility>

namespace umbra::power_internal {

// Golden-section ratio (sqrt(5) - 1) / 2.
constexpr double kGolden = 0.6180339887498949;

// Narrows [a, b] around the maximum of a unimodal f by golden section until it is no wider than
// `width` (or after max_steps), and returns the last bracket: the one search behind the panel's
// operating-point refinement and a cell's maximum-power point.
template <class F>
std::pair<double, double> golden_section_max(F&& f, double a, double b, double width, int max_steps) {
  double c = b - kGolden * (b - a), d = a + kGolden * (b - a);
  double fc = f(c), fd = f(d);
  for (int k = 0; k < max_steps && b - a > width; ++k) {
    if (fc > fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - kGolden * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + kGolden * (b - a);
      fd = f(d);
    }
  }
  return {a, b};
}

// Root of a non-increasing f on [lo, hi] with f(lo) >= 0 >= f(hi): Newton (f and f' from `eval`),
// falling back to bisection whenever a step leaves the bracket or f' vanishes.
template <class Eval>
double solve_decreasing(const Eval& eval, double lo, double hi, double start) {
  double x = std::clamp(start, lo, hi);
  const double tol = 1e-14 * (std::fabs(lo) + std::fabs(hi) + 1e-30);
  for (int it = 0; it < 200 && hi - lo > tol; ++it) {
    double df = 0;
    const double f = eval(x, &df);
    if (f == 0.0) return x;
    if (f > 0)
      lo = x;
    else
      hi = x;
    double xn = df < 0 ? x - f / df : 0.5 * (lo + hi);
    if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);
    if (std::fabs(xn - x) <= tol) return xn;
    x = xn;
  }
  return x;
}

// A bracket [lo, hi] of a root of f, f(lo) on one side of 0 and f(hi) on the other, narrowed by
// the Illinois variant of regula falsi: the next guess is the secant's root (the midpoint when that
// leaves the bracket), and an end kept twice in a row has its value halved, so the bracket closes
// from both sides. The loop around it (when to stop) is the caller's: a cell's series-resistance
// fit (single_diode.cpp) and the panel's operating point (power.cpp).
struct IllinoisBracket {
  double lo, hi, f_lo, f_hi;
  int side = 0;  // which end the last update moved: 1 lo, -1 hi

  double guess() const {
    const double x = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    return x > lo && x < hi ? x : 0.5 * (lo + hi);
  }
  /// x with f(x) = fx replaces lo when `on_lo_side` (fx has f(lo)'s sign), else hi.
  void update(double x, double fx, bool on_lo_side) {
    if (on_lo_side) {
      lo = x;
      f_lo = fx;
      if (side == 1) f_hi *= 0.5;
      side = 1;
    } else {
      hi = x;
      f_hi = fx;
      if (side == -1) f_lo *= 0.5;
      side = -1;
    }
  }
};

}  // namespace umbra::power_internal
