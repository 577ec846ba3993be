#include "internal/budget_stats.hpp"

#include "umbra/flight/orbit.hpp"

#include <algorithm>
#include <cmath>

namespace umbra::internal {

int orbit_of(double t_s, double period_s) {
  return period_s > 0 && std::isfinite(t_s) ? std::max(0, static_cast<int>(std::floor(t_s / period_s))) : 0;
}

double orbit_period_s(const SpacecraftConfig& sc) {
  return sc.orbit ? 2.0 * std::acos(-1.0) * std::sqrt(std::pow(sc.orbit->a_m, 3) / kEarthMu_m3s2) : 0.0;
}

void BudgetStats::Sums::add(double a, double i) {
  albedo += a;
  ir += i;
  albedo_peak = steps == 0 ? a : std::max(albedo_peak, a);
  ir_peak = steps == 0 ? i : std::max(ir_peak, i);
  ++steps;
}

EarthLightFigures BudgetStats::Sums::figures() const {
  const double n = static_cast<double>(std::max(1LL, steps));
  return {albedo / n, albedo_peak, ir / n, ir_peak};
}

BudgetStats::BudgetStats(const Scenario& scenario) : scenario_(&scenario) {
  for (const SpacecraftConfig& sc : scenario.spacecraft) {
    Craft c;
    c.period_s = orbit_period_s(sc);
    c.panels.resize(sc.spacecraft.panels.size());
    if (sc.power_system) c.battery.emplace(c.period_s);
    craft_.push_back(std::move(c));
  }
}

void BudgetStats::add(const TimeseriesRow& row) {
  if (row.spacecraft >= craft_.size() || row.panel >= craft_[row.spacecraft].panels.size()) return;
  Craft& c = craft_[row.spacecraft];
  Panel& p = c.panels[row.panel];
  if (row.albedo_w_m2 || row.earth_ir_w_m2) {
    const double a = row.albedo_w_m2.value_or(0.0), i = row.earth_ir_w_m2.value_or(0.0);
    p.earth = true;
    p.run.add(a, i);
    const auto k = static_cast<size_t>(orbit_of(row.t_s, c.period_s));
    if (p.orbits.size() <= k) p.orbits.resize(k + 1);
    p.orbits[k].add(a, i);
  }
  if (row.temperature_c) {
    const double t = *row.temperature_c;
    p.temperature_c = t;
    p.min_c = p.min_c ? std::min(*p.min_c, t) : t;
    p.max_c = p.max_c ? std::max(*p.max_c, t) : t;
  }
}

void BudgetStats::add(const PowerBudgetRow& row) {
  if (row.spacecraft >= craft_.size() || !craft_[row.spacecraft].battery) return;
  Craft& c = craft_[row.spacecraft];
  const PowerSystem& system = *scenario_->spacecraft[row.spacecraft].power_system;
  const double soc = c.soc.value_or(system.battery.initial_soc);
  const PowerBudgetStep step = step_power_budget(system, soc, row.array_power_w, row.t_s, scenario_->step_s);
  c.battery->add(step);
  c.soc = row.soc;
}

CarriedState BudgetStats::carried(size_t sc) const {
  CarriedState out;
  if (sc >= craft_.size()) return out;
  for (const Panel& p : craft_[sc].panels) out.temperature_c.push_back(p.temperature_c);
  out.soc = craft_[sc].soc;
  return out;
}

void BudgetStats::fill(size_t sc, SpacecraftSummary& out) const {
  if (sc >= craft_.size()) return;
  const Craft& c = craft_[sc];
  for (size_t i = 0; i < c.panels.size() && i < out.panels.size(); ++i) {
    const Panel& p = c.panels[i];
    PanelSummary& s = out.panels[i];
    if (p.earth) {
      EarthLightSummary e;
      e.run = p.run.figures();
      for (const Sums& o : p.orbits) e.orbits.push_back(o.figures());
      s.earth = std::move(e);
    }
    s.min_temperature_c = p.min_c;
    s.max_temperature_c = p.max_c;
  }
  if (c.battery && !c.battery->empty()) {
    BatterySummary b;
    b.min_soc = c.battery->soc_min();
    b.t_min_soc_s = c.battery->t_soc_min_s();
    if (scenario_->epoch && !scenario_->sun.fixed()) b.min_soc_utc = (*scenario_->epoch + b.t_min_soc_s).iso8601_utc(3);
    b.max_depth_of_discharge = c.battery->max_depth_of_discharge();
    b.first_below_min_soc_s = c.battery->first_below_min_soc_s();
    b.orbits = c.battery->orbits();
    out.battery = std::move(b);
  }
}

}  // namespace umbra::internal
