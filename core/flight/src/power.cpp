#include "umbra/flight/power.hpp"

#include "umbra/model/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <tuple>
#include <utility>

#include <tbb/parallel_for.h>

namespace umbra {

namespace {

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
// Panel voltage grid of the global maximum-power search. The local maxima that bypass diodes
// create are each a fraction of a string's open-circuit voltage wide, so 512 points over the
// panel's voltage range cannot step over one.
constexpr int kVoltageGrid = 512;
// Uniform part of each string's current grid; the knees get extra points (kKneeOffsets).
constexpr int kCurrentGrid = 48;
// Relative offsets below each photocurrent level where a cell's V(I) bends from its maximum-power
// voltage to zero (Isc - Imp is 3 % of Isc for the 3G30C): points clustered there keep the sampled
// curve within ~1e-4 of the exact one where it matters.
constexpr double kKneeOffsets[] = {0.3,   0.2,   0.15,  0.12,  0.1,    0.08,   0.07,   0.06,  0.05,
                                   0.045, 0.04,  0.035, 0.03,  0.026,  0.022,  0.019,  0.016, 0.013,
                                   0.01,  0.008, 0.006, 0.004, 0.0025, 0.0012, 0.0005, 0.0};
// Half-width of the exact refinement around the best grid point, in grid steps: the sampled
// curves are within ~1e-4 of the exact power, which can move the best grid point by a few steps
// on the flat top of a peak.
constexpr int kRefineHalfWidth = 8;

// Junction voltage x with I0 (exp(x/a) - 1) + x / Rsh = d, and dx/dd. h(x) is increasing and
// convex, so Newton started at an upper bound descends monotonically onto the root; the bracket
// [lo, hi] and a bisection fallback make that hold in floating point too.
//  d >= 0: x in [0, min(a ln(1 + d/I0), d Rsh)] (the diode alone, or the shunt alone, carrying d);
//  d <  0: x in [d Rsh, (d + I0) Rsh] (the diode's reverse current is at most I0).
double junction(const SingleDiodeCell& c, double d, double* dxdd) {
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

// One distinct string: its photocurrent levels and its bypass groups as level counts.
struct Curve {
  std::vector<double> levels;  // distinct photocurrents [A]
  struct Group {
    std::vector<std::pair<int, int>> counts;  // (level index, cells)
    int cells = 0;
    int multiplicity = 0;
  };
  std::vector<Group> groups;
  double max_level = 0;
  int strings = 0;                // physical strings sharing this curve
  int representative = 0;         // one of them
  std::vector<double> i_samples;  // ascending
  std::vector<double> v_samples;  // V(i), non-increasing
};

// Distinct strings are independent: above this many, they are sampled and solved in parallel
// (each into its own slot, summed in order afterwards, so the result does not depend on threads).
constexpr size_t kParallelCurves = 8;

template <class F>
void for_each_curve(size_t n, const F& f) {
  if (n < kParallelCurves) {
    for (size_t t = 0; t < n; ++t) f(t);
  } else {
    tbb::parallel_for(size_t{0}, n, [&](size_t t) { f(t); });
  }
}

struct Context {
  const SingleDiodeCell& cell;
  bool bypass;
  double v_bypass;

  // String voltage at current i (before any blocking diode) and dV/di.
  double voltage(const Curve& c, double i, double* dvdi) const {
    thread_local std::vector<double> x, dx;  // per level scratch
    x.resize(c.levels.size());
    dx.resize(c.levels.size());
    for (size_t k = 0; k < c.levels.size(); ++k) x[k] = junction(cell, c.levels[k] - i, &dx[k]);
    double v = 0, dv = 0;
    for (const Curve::Group& g : c.groups) {
      double vg = -g.cells * i * cell.rs_ohm, dg = -g.cells * cell.rs_ohm;
      for (const auto& [k, n] : g.counts) {
        vg += n * x[static_cast<size_t>(k)];
        dg -= n * dx[static_cast<size_t>(k)];
      }
      if (bypass && vg < -v_bypass) {
        vg = -v_bypass;
        dg = 0;
      }
      v += g.multiplicity * vg;
      dv += g.multiplicity * dg;
    }
    if (dvdi) *dvdi = dv;
    return v;
  }

  // Exact string current at string voltage u (bracketed by the samples).
  // Exact string current at string voltage u (bracketed by the samples), and dI/du if asked.
  double current(const Curve& c, double u, double* didu = nullptr) const {
    const auto& is = c.i_samples;
    const auto& vs = c.v_samples;
    if (didu) *didu = 0;
    if (u >= vs.front()) return is.front();
    if (u <= vs.back()) return is.back();
    // First sample with v < u (vs is non-increasing).
    const auto it = std::upper_bound(vs.begin(), vs.end(), u, [](double a, double b) { return a > b; });
    const size_t k = static_cast<size_t>(it - vs.begin());
    const double i0 = is[k - 1], i1 = is[k];
    const double t = vs[k - 1] == vs[k] ? 0.5 : (vs[k - 1] - u) / (vs[k - 1] - vs[k]);
    const double i =
        solve_decreasing([&](double x, double* d) { return voltage(c, x, d) - u; }, i0, i1, i0 + t * (i1 - i0));
    if (didu) {
      double dvdi = 0;
      voltage(c, i, &dvdi);
      *didu = dvdi < 0 ? 1.0 / dvdi : 0.0;
    }
    return i;
  }
};

Curve build_curve(const std::vector<int>& cells, const std::vector<double>& level_of_cell, int cells_per_group) {
  Curve c;
  const size_t n = cells.size();
  const size_t chunk = cells_per_group > 0 ? static_cast<size_t>(cells_per_group) : n;
  std::vector<std::pair<int, int>> counts;
  for (size_t start = 0; start < n; start += chunk) {
    counts.clear();
    const size_t end = std::min(n, start + chunk);
    for (size_t q = start; q < end; ++q) {
      const double level = level_of_cell[static_cast<size_t>(cells[q])];
      size_t k = 0;
      while (k < c.levels.size() && c.levels[k] != level) ++k;
      if (k == c.levels.size()) c.levels.push_back(level);
      auto hit =
          std::find_if(counts.begin(), counts.end(), [&](const auto& p) { return p.first == static_cast<int>(k); });
      if (hit == counts.end())
        counts.emplace_back(static_cast<int>(k), 1);
      else
        ++hit->second;
    }
    std::sort(counts.begin(), counts.end());
    auto g = std::find_if(c.groups.begin(), c.groups.end(), [&](const Curve::Group& x) { return x.counts == counts; });
    if (g == c.groups.end()) {
      c.groups.push_back({counts, static_cast<int>(end - start), 1});
    } else {
      ++g->multiplicity;
    }
  }
  for (double l : c.levels) c.max_level = std::max(c.max_level, l);
  return c;
}

// A cell's lit fraction in one step, clamped to [0, 1]: from the per-cell fractions, or the
// uniform one when there are none.
struct CellFractions {
  const std::vector<double>& fractions;
  bool use_cells;
  double uniform;
  double operator()(int c) const {
    return use_cells ? std::clamp(fractions[static_cast<size_t>(c)], 0.0, 1.0) : uniform;
  }
};

// Groups identical strings: strings whose cells all have one lit fraction share a curve per (cell
// count, fraction); the others share one per multiset of (bypass group, sorted fractions). Each
// curve gets its representative string and how many strings it stands for; type_of[s] is string
// s's curve.
std::vector<Curve> group_strings(const PanelElectrical& el, const CellFractions& frac, std::vector<int>& type_of) {
  const size_t ns = el.strings.size();
  type_of.assign(ns, -1);
  std::vector<Curve> curves;
  struct UniformKey {
    size_t n;
    double f;
    int type;
  };
  std::vector<UniformKey> uniform_keys;
  std::map<std::vector<double>, int> mixed_keys;
  std::vector<std::vector<double>> groups;
  std::vector<double> key;
  const int chunk = el.cells_per_diode;
  for (size_t s = 0; s < ns; ++s) {
    const auto& cells = el.strings[s];
    const double f0 = frac(cells[0]);
    bool uniform_string = true;
    for (int c : cells) {
      if (frac(c) != f0) {
        uniform_string = false;
        break;
      }
    }
    int type = -1;
    if (uniform_string) {
      for (const UniformKey& k : uniform_keys) {
        if (k.n == cells.size() && k.f == f0) type = k.type;
      }
      if (type < 0) {
        type = static_cast<int>(curves.size());
        uniform_keys.push_back({cells.size(), f0, type});
        curves.emplace_back().representative = static_cast<int>(s);
      }
    } else {
      const size_t g = chunk > 0 ? static_cast<size_t>(chunk) : cells.size();
      groups.clear();
      for (size_t start = 0; start < cells.size(); start += g) {
        std::vector<double> grp;
        for (size_t q = start; q < std::min(cells.size(), start + g); ++q) grp.push_back(frac(cells[q]));
        std::sort(grp.begin(), grp.end());
        grp.insert(grp.begin(), static_cast<double>(grp.size()));
        groups.push_back(std::move(grp));
      }
      std::sort(groups.begin(), groups.end());
      key.clear();
      for (const auto& grp : groups) key.insert(key.end(), grp.begin(), grp.end());
      auto [it, inserted] = mixed_keys.try_emplace(key, static_cast<int>(curves.size()));
      if (inserted) curves.emplace_back().representative = static_cast<int>(s);
      type = it->second;
    }
    type_of[s] = type;
    ++curves[static_cast<size_t>(type)].strings;
  }
  return curves;
}

// Each curve's photocurrent levels and bypass groups, from its representative string's cells.
void build_curves(std::vector<Curve>& curves, const PanelElectrical& el, const CellFractions& frac, double iph_full,
                  int cell_count) {
  // Photocurrent of every cell that a representative string uses.
  std::vector<double> level(static_cast<size_t>(cell_count), 0.0);
  for (Curve& c : curves) {
    const auto& cells = el.strings[static_cast<size_t>(c.representative)];
    for (int q : cells) level[static_cast<size_t>(q)] = iph_full * frac(q);
    const int strings = c.strings, rep = c.representative;
    c = build_curve(cells, level, el.cells_per_diode);
    c.strings = strings;
    c.representative = rep;
  }
}

// Samples a curve's V(I) from I_lo (V >= v_max + vb, or 0 behind a blocking diode: no reverse
// current) to its largest photocurrent (where V <= 0), on kCurrentGrid uniform points and the
// points clustered below each photocurrent level (kKneeOffsets).
void sample_curve(Curve& c, const Context& ctx, double v_max, double iph_full, bool blocking) {
  double i_lo = 0;
  if (!blocking) {
    double step = 1e-3 * std::max(iph_full, 1e-12);
    for (int k = 0; k < 300 && ctx.voltage(c, i_lo, nullptr) < v_max; ++k) i_lo -= (step *= 2);
  }
  const double i_hi = c.max_level;
  std::vector<double>& is = c.i_samples;
  is.clear();
  for (int k = 0; k <= kCurrentGrid; ++k) is.push_back(i_lo + (i_hi - i_lo) * k / kCurrentGrid);
  for (double l : c.levels) {
    if (!(l > 0)) continue;
    for (double off : kKneeOffsets) {
      const double i = l * (1.0 - off);
      if (i > i_lo && i < i_hi) is.push_back(i);
    }
  }
  std::sort(is.begin(), is.end());
  is.erase(std::unique(is.begin(), is.end()), is.end());
  c.v_samples.resize(is.size());
  for (size_t k = 0; k < is.size(); ++k) c.v_samples[k] = ctx.voltage(c, is[k], nullptr);
}

// The exact panel current at a panel voltage: a root solve per distinct string, its current and
// slope kept per curve (type_current, type_slope) for the per-string results.
struct PanelCurrents {
  const Context& ctx;
  const std::vector<Curve>& curves;
  double vb;  // blocking diode drop [V], 0 without one
  std::vector<double> type_current, type_slope;

  PanelCurrents(const Context& context, const std::vector<Curve>& c, double v_blocking)
      : ctx(context), curves(c), vb(v_blocking), type_current(c.size()), type_slope(c.size()) {}

  void solve_currents(double v) {
    for_each_curve(curves.size(), [&](size_t t) { type_current[t] = ctx.current(curves[t], v + vb, &type_slope[t]); });
  }
  double panel_current(double v) {
    solve_currents(v);
    double total = 0;
    for (size_t t = 0; t < curves.size(); ++t) total += curves[t].strings * type_current[t];
    return total;
  }
  // dP/dV = I + V dI/dV.
  double dp(double v) {
    solve_currents(v);
    double i = 0, di = 0;
    for (size_t t = 0; t < curves.size(); ++t) {
      i += curves[t].strings * type_current[t];
      di += curves[t].strings * type_slope[t];
    }
    return i + v * di;
  }
};

// The global search on the sampled curves: the panel current at each point j v_max / kVoltageGrid
// of the voltage grid, each string's I(V) by linear interpolation of its samples, walked once
// along the ascending grid.
std::vector<double> sampled_panel_current(const std::vector<Curve>& curves, double v_max, double vb) {
  std::vector<double> total(kVoltageGrid + 1, 0.0);
  for (const Curve& c : curves) {
    const auto& is = c.i_samples;
    const auto& vs = c.v_samples;
    size_t k = vs.size() - 1;  // vs[k] <= u, moving toward lower currents as u grows
    for (int j = 0; j <= kVoltageGrid; ++j) {
      const double u = v_max * j / kVoltageGrid + vb;
      while (k > 0 && vs[k] < u) --k;
      double i;
      if (vs[k] < u) {
        i = is[k];  // u above the sampled range (behind a blocking diode): no current
      } else if (k + 1 < vs.size() && vs[k] != vs[k + 1]) {
        const double t = (vs[k] - u) / (vs[k] - vs[k + 1]);
        i = is[k] + t * (is[k + 1] - is[k]);
      } else {
        i = is[k];
      }
      total[static_cast<size_t>(j)] += c.strings * i;
    }
  }
  return total;
}

// The grid point of the largest sampled power (the first of equals).
int best_grid_point(const std::vector<double>& total, double v_max) {
  int best = 0;
  for (int j = 1; j <= kVoltageGrid; ++j) {
    if (v_max * j / kVoltageGrid * total[static_cast<size_t>(j)] >
        v_max * best / kVoltageGrid * total[static_cast<size_t>(best)]) {
      best = j;
    }
  }
  return best;
}

// The refinement of the best grid point on the exact curves, to 1e-6 of the voltage range.
// Where the sampled P rises then falls across the window (one peak), the peak is the root of
// dP/dV = I + V dI/dV, which regula falsi (Illinois) finds in a handful of exact evaluations.
// Otherwise (several peaks in the window, or the window at the end of the range) a golden-section
// search does it.
double refine_maximum_power(PanelCurrents& currents, const std::vector<double>& total, int best, double v_max) {
  double v_op = 0;
  auto p = [&](double v) { return v * currents.panel_current(v); };
  const double h = v_max / kVoltageGrid;
  double centre = h * best;
  double a = 0, b = 0;
  const int j0 = std::max(0, best - kRefineHalfWidth), j1 = std::min(kVoltageGrid, best + kRefineHalfWidth);
  auto grid_p = [&](int j) { return v_max * j / kVoltageGrid * total[static_cast<size_t>(j)]; };
  bool unimodal = j0 > 0 && j1 < kVoltageGrid;
  for (int j = j0; j < j1 && unimodal; ++j)
    unimodal = (j < best) ? grid_p(j) < grid_p(j + 1) : grid_p(j) > grid_p(j + 1);
  bool done = false;
  if (unimodal) {
    auto dp = [&](double v) { return currents.dp(v); };
    a = h * j0;
    b = h * j1;
    double fa = dp(a), fb = dp(b);
    if (fa > 0 && fb < 0) {
      int side = 0;
      double v = 0.5 * (a + b);
      for (int it = 0; it < 60 && b - a > 1e-6 * v_max; ++it) {
        v = (a * fb - b * fa) / (fb - fa);
        if (!(v > a && v < b)) v = 0.5 * (a + b);
        const double fv = dp(v);
        if (fv == 0) break;
        if (fv > 0) {
          a = v;
          fa = fv;
          if (side == 1) fb *= 0.5;
          side = 1;
        } else {
          b = v;
          fb = fv;
          if (side == -1) fa *= 0.5;
          side = -1;
        }
        if (std::fabs(fv) * v_max < 1e-10 * (std::fabs(a * fa) + 1e-300)) break;
      }
      v_op = v;
      done = true;
    }
  }
  // Golden-section refinement on the exact curve around the best grid point; if the maximum
  // sits at an inner edge of the bracket, the bracket moves there and the search repeats.
  for (int round = 0; round < 8 && !done; ++round) {
    a = std::max(0.0, centre - kRefineHalfWidth * h);
    b = std::min(v_max, centre + kRefineHalfWidth * h);
    const double a0 = a, b0 = b;
    std::tie(a, b) = golden_section_max(p, a, b, 1e-6 * v_max, std::numeric_limits<int>::max());
    centre = 0.5 * (a + b);
    const bool at_low = a0 > 0 && centre - a0 < 1e-4 * v_max;
    const bool at_high = b0 < v_max && b0 - centre < 1e-4 * v_max;
    if (!at_low && !at_high) break;
  }
  if (!done) v_op = 0.5 * (a + b);
  return v_op;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Cell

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
  auto dpdv = [&](double a, double rs) {
    double i0, iph;
    params(a, rs, i0, iph);
    const double x = vmp + imp * rs;
    const double g = i0 / a * std::exp(x / a) + 1.0 / rsh;
    return imp - vmp * g / (1 + g * rs);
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
    const double rs = rs_of(a, ok);
    if (!ok) {
      have_prev = false;
      continue;
    }
    const double r = dpdv(a, rs);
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
    const double r = dpdv(mid, rs_of(mid, ok));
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

// ---------------------------------------------------------------------------------------------
// Layouts

std::vector<std::vector<int>> make_strings(const std::string& layout, int n, int mu, int nv, int bu, int bv) {
  if (mu <= 0 || nv <= 0) throw std::invalid_argument("panel has no cells");
  std::vector<std::vector<int>> strings;
  if (layout == "blocks") {
    if (bu <= 0 || bv <= 0) throw std::invalid_argument("blocks need a block size [bu, bv]");
    if (mu % bu != 0 || nv % bv != 0) {
      throw std::invalid_argument("block " + std::to_string(bu) + " x " + std::to_string(bv) + " must divide the " +
                                  std::to_string(mu) + " x " + std::to_string(nv) + " cells");
    }
    for (int j0 = 0; j0 < nv; j0 += bv) {
      for (int i0 = 0; i0 < mu; i0 += bu) {
        std::vector<int> s;
        for (int j = 0; j < bv; ++j) {
          for (int k = 0; k < bu; ++k) s.push_back((j0 + j) * mu + i0 + (j % 2 == 0 ? k : bu - 1 - k));
        }
        strings.push_back(std::move(s));
      }
    }
    return strings;
  }
  std::vector<int> order;
  order.reserve(static_cast<size_t>(mu) * static_cast<size_t>(nv));
  if (layout == "rows") {
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i < mu; ++i) order.push_back(j * mu + i);
  } else if (layout == "columns") {
    for (int i = 0; i < mu; ++i)
      for (int j = 0; j < nv; ++j) order.push_back(j * mu + i);
  } else if (layout == "serpentine") {
    for (int j = 0; j < nv; ++j)
      for (int k = 0; k < mu; ++k) order.push_back(j * mu + (j % 2 == 0 ? k : mu - 1 - k));
  } else {
    throw std::invalid_argument("unknown layout '" + layout + "'");
  }
  if (n <= 0 || order.size() % static_cast<size_t>(n) != 0) {
    throw std::invalid_argument("cells_per_string " + std::to_string(n) + " must divide the panel's " +
                                std::to_string(order.size()) + " cells");
  }
  for (size_t s = 0; s < order.size(); s += static_cast<size_t>(n)) {
    strings.emplace_back(order.begin() + static_cast<long>(s), order.begin() + static_cast<long>(s) + n);
  }
  return strings;
}

// ---------------------------------------------------------------------------------------------
// Panel

PanelPowerModel::PanelPowerModel(const PanelElectrical& electrical, const Panel& panel)
    : electrical_(electrical), cells_(panel.cell_count()) {
  for (const auto& s : electrical_.strings) {
    if (s.empty()) throw std::invalid_argument("a string has no cells");
    for (int c : s) {
      if (c < 0 || c >= cells_)
        throw std::invalid_argument("cell index " + std::to_string(c) + " is outside the panel");
    }
  }
  if (!(electrical_.active_fraction > 0 && electrical_.active_fraction <= 1)) {
    throw std::invalid_argument("active_fraction must be in (0, 1]");
  }
  const SingleDiodeCell sheet_cell = fit_single_diode(electrical_.cell.at_temperature(electrical_.temperature_c));
  const double cell_area = panel.cell_length_m() * panel.cell_width_m() * electrical_.active_fraction;
  cell_ = sheet_cell.scaled(cell_area / electrical_.cell.area_m2);
}

PanelPower PanelPowerModel::evaluate(const std::vector<double>& fractions, double irradiance, double uniform,
                                     bool per_string) const {
  return solve(fractions, irradiance, uniform, per_string,
               electrical_.mode == PanelElectrical::Mode::fixed_voltage
                   ? std::optional<double>(electrical_.bus_voltage_v)
                   : std::nullopt);
}

PanelPower PanelPowerModel::evaluate_at(const std::vector<double>& fractions, double irradiance, double bus_voltage_v,
                                        double uniform) const {
  return solve(fractions, irradiance, uniform, false, bus_voltage_v);
}

PanelPower PanelPowerModel::solve(const std::vector<double>& fractions, double irradiance, double uniform,
                                  bool per_string, std::optional<double> fixed_v) const {
  const PanelElectrical& el = electrical_;
  PanelPower out;
  const size_t ns = el.strings.size();
  if (per_string) out.strings.assign(ns, {});
  if (!(irradiance > 0) || ns == 0) return out;
  const bool use_cells = !fractions.empty();
  UMBRA_CHECK(!use_cells || static_cast<int>(fractions.size()) == cells_);
  const double iph_full = cell_.photocurrent(irradiance);
  const CellFractions frac{fractions, use_cells, std::clamp(uniform, 0.0, 1.0)};

  std::vector<int> type_of;
  std::vector<Curve> curves = group_strings(el, frac, type_of);
  build_curves(curves, el, frac, iph_full, cells_);

  const Context ctx{cell_, el.cells_per_diode > 0, el.bypass_v_forward};
  const double vb = el.blocking ? el.blocking_v_forward : 0.0;
  double v_max = 0;
  bool any_light = false;
  for (const Curve& c : curves) {
    any_light = any_light || c.max_level > 0;
    v_max = std::max(v_max, ctx.voltage(c, 0.0, nullptr) - vb);
  }
  out.distinct_strings = static_cast<int>(curves.size());
  if (!any_light || !(v_max > 0)) return out;

  for_each_curve(curves.size(), [&](size_t t) { sample_curve(curves[t], ctx, v_max, iph_full, el.blocking); });

  PanelCurrents currents(ctx, curves, vb);
  double v_op = 0;
  if (fixed_v) {
    v_op = *fixed_v;
  } else {
    const std::vector<double> total = sampled_panel_current(curves, v_max, vb);
    v_op = refine_maximum_power(currents, total, best_grid_point(total, v_max), v_max);
  }

  out.voltage_v = v_op;
  out.current_a = 0;
  currents.solve_currents(v_op);
  for (size_t t = 0; t < curves.size(); ++t) out.current_a += curves[t].strings * currents.type_current[t];
  out.power_w = out.voltage_v * out.current_a;
  if (per_string) {
    for (size_t s = 0; s < ns; ++s) {
      const double i = currents.type_current[static_cast<size_t>(type_of[s])];
      out.strings[s] = {v_op, i, v_op * i};
    }
  }
  return out;
}

PanelPower PanelPowerModel::evaluate(const PanelIllumination& r, double irradiance, bool per_string) const {
  return evaluate(r.cell_lit_fraction, irradiance, r.lit_fraction, per_string);
}

PanelPower PanelPowerModel::evaluate_ideal(const PanelIllumination& r, double irradiance) const {
  return evaluate({}, irradiance, r.lit_fraction, false);
}

PanelPower panel_power(const PanelElectrical& electrical, const Panel& panel, const PanelIllumination& result,
                       double irradiance_w_m2) {
  return PanelPowerModel(electrical, panel).evaluate(result, irradiance_w_m2);
}

std::string_view to_string(PanelElectrical::Mode mode) { return kElectricalModeNames.name(mode); }

std::ostream& operator<<(std::ostream& os, PanelElectrical::Mode mode) { return os << to_string(mode); }

std::ostream& operator<<(std::ostream& os, const SingleDiodeCell& c) {
  return os << "SingleDiodeCell{iph " << c.iph_a << " A, i0 " << c.i0_a << " A, a " << c.a_v << " V, rs " << c.rs_ohm
            << " Ohm, rsh " << c.rsh_ohm << " Ohm at " << c.reference_irradiance_w_m2 << " W/m^2}";
}

std::ostream& operator<<(std::ostream& os, const OperatingPoint& op) {
  return os << "{" << op.voltage_v << " V, " << op.current_a << " A, " << op.power_w << " W}";
}

std::ostream& operator<<(std::ostream& os, const PanelPower& p) {
  return os << "PanelPower{" << p.power_w << " W at " << p.voltage_v << " V, " << p.current_a << " A, "
            << p.distinct_strings << " distinct strings}";
}

}  // namespace umbra
