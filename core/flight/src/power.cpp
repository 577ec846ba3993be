// The panel's power model: its operating point (the global search on the sampled curves, refined on
// the exact ones, or a fixed bus voltage) for one step's lit fractions, and the model's names.
#include "umbra/flight/power.hpp"

#include "internal/string_curves.hpp"
#include "umbra/model/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace umbra {

using power_internal::build_curves;
using power_internal::CellFractions;
using power_internal::Context;
using power_internal::Curve;
using power_internal::for_each_curve;
using power_internal::golden_section_max;
using power_internal::IllinoisBracket;
using power_internal::group_strings;
using power_internal::sample_curve;

namespace {

// Panel voltage grid of the global maximum-power search. The local maxima that bypass diodes
// create are each a fraction of a string's open-circuit voltage wide, so 512 points over the
// panel's voltage range cannot step over one.
constexpr int kVoltageGrid = 512;
// Half-width of the exact refinement around the best grid point, in grid steps: the sampled
// curves are within ~1e-4 of the exact power, which can move the best grid point by a few steps
// on the flat top of a peak.
constexpr int kRefineHalfWidth = 8;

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
      IllinoisBracket bracket{a, b, fa, fb};
      double v = 0.5 * (a + b);
      for (int it = 0; it < 60 && bracket.hi - bracket.lo > 1e-6 * v_max; ++it) {
        v = bracket.guess();
        const double fv = dp(v);
        if (fv == 0) break;
        bracket.update(v, fv, fv > 0);
        if (std::fabs(fv) * v_max < 1e-10 * (std::fabs(bracket.lo * bracket.f_lo) + 1e-300)) break;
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

PanelPowerModel::PanelPowerModel(const PanelElectrical& electrical, const Panel& panel)
    : electrical_(electrical), cells_(panel.cell_count()), shadow_cells_(panel.cell_count()) {
  double solar_length_m = panel.cell_length_m(), solar_width_m = panel.cell_width_m();
  if (electrical_.solar_cells_u != 0 || electrical_.solar_cells_v != 0) {
    solar_grid_.emplace(panel.cells_u, panel.cells_v, electrical_.solar_cells_u, electrical_.solar_cells_v);
    cells_ = solar_grid_->solar_count();
    solar_length_m = panel.length_m / electrical_.solar_cells_u;
    solar_width_m = panel.width_m / electrical_.solar_cells_v;
  }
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
  cell_area_m2_ = solar_length_m * solar_width_m * electrical_.active_fraction;
  set_temperature(electrical_.temperature_c);
}

void PanelPowerModel::set_temperature(double t_c) {
  const SingleDiodeCell sheet_cell = fit_single_diode(electrical_.cell.at_temperature(t_c));
  electrical_.temperature_c = t_c;
  cell_ = sheet_cell.scaled(cell_area_m2_ / electrical_.cell.area_m2);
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
  UMBRA_CHECK(!use_cells || static_cast<int>(fractions.size()) == shadow_cells_);
  std::vector<double> solar_fractions;  // the solar cells' own, when they are not the shadow grid's
  if (use_cells && solar_grid_) solar_grid_->lit_fractions(fractions, solar_fractions);
  const double iph_full = cell_.photocurrent(irradiance);
  const CellFractions frac{solar_grid_ ? solar_fractions : fractions, use_cells, std::clamp(uniform, 0.0, 1.0)};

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

std::ostream& operator<<(std::ostream& os, const PanelPower& p) {
  return os << "PanelPower{" << p.power_w << " W at " << p.voltage_v << " V, " << p.current_a << " A, "
            << p.distinct_strings << " distinct strings}";
}

}  // namespace umbra
