#pragma once
// The panel's strings and diodes as curves: identical strings grouped into one curve each, and a
// curve's V(I) through its cells and bypass diodes, sampled for the panel's global search and
// solved exactly for its refinement (power.cpp). Context's members are defined here, in the
// class, so that they inline into both files that call them.

#include "internal/junction.hpp"
#include "internal/scalar_search.hpp"
#include "umbra/flight/power.hpp"

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include <tbb/parallel_for.h>

namespace umbra::power_internal {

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

// A cell's lit fraction in one step, clamped to [0, 1]: from the per-cell fractions, or the
// uniform one when there are none. Passed by value: the loops over every cell then keep its fields
// in registers, as they did when the functions below were local to power.cpp (by reference across
// the file boundary they reload them, ~6 % more instructions in a fully lit step's grouping).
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
std::vector<Curve> group_strings(const PanelElectrical& el, CellFractions frac, std::vector<int>& type_of);

// Each curve's photocurrent levels and bypass groups, from its representative string's cells.
void build_curves(std::vector<Curve>& curves, const PanelElectrical& el, CellFractions frac, double iph_full,
                  int cell_count);

// Samples a curve's V(I) from I_lo (V >= v_max + vb, or 0 behind a blocking diode: no reverse
// current) to its largest photocurrent (where V <= 0), on kCurrentGrid uniform points and the
// points clustered below each photocurrent level (kKneeOffsets; both in string_curves.cpp).
void sample_curve(Curve& c, const Context& ctx, double v_max, double iph_full, bool blocking);

}  // namespace umbra::power_internal
