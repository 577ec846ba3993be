#include "umbra/flight/power_budget.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace umbra {

namespace {

constexpr double kJoulesPerWh = 3600.0;

[[noreturn]] void refuse(const std::string& field, const std::string& rule, double value) {
  std::ostringstream os;
  os << field << " must be " << rule << ", not " << value;
  throw std::invalid_argument(os.str());
}

void check_efficiency(double v, const char* field) {
  if (!(v > 0.0 && v <= 1.0)) refuse(field, "in (0, 1]", v);
}

void check_fraction(double v, const char* field) {
  if (!(v >= 0.0 && v <= 1.0)) refuse(field, "in [0, 1]", v);
}

/// Calls piece(start_offset, duration, load_w) for each piece of [t0, t0 + dt] on which the load is
/// constant, in time order. Offsets are from t0 and the last piece ends at dt exactly, so the
/// durations add up to dt to the rounding of dt, not of t0 (which may be a year of seconds).
template <class Piece>
void for_each_piece(const std::vector<std::pair<double, double>>& entries, double t0, double dt, Piece&& piece) {
  // The first breakpoint after t0; the piece before it has the previous entry's value.
  size_t j =
      static_cast<size_t>(std::upper_bound(entries.begin(), entries.end(), t0,
                                           [](double x, const std::pair<double, double>& e) { return x < e.first; }) -
                          entries.begin());
  double local = 0.0;
  while (local < dt) {
    const double end = j < entries.size() ? std::min(dt, entries[j].first - t0) : dt;
    if (end > local) {
      piece(local, end - local, entries[j == 0 ? 0 : j - 1].second);
      local = end;
    }
    ++j;
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Load.

LoadProfile LoadProfile::constant(double watts) {
  if (!(watts >= 0.0) || !std::isfinite(watts)) refuse("load_w", "finite and >= 0", watts);
  LoadProfile p;
  p.entries_ = {{0.0, watts}};
  return p;
}

LoadProfile LoadProfile::schedule(std::vector<std::pair<double, double>> entries) {
  if (entries.empty()) throw std::invalid_argument("the load schedule has no entries");
  for (size_t i = 0; i < entries.size(); ++i) {
    const std::string where = "load schedule entry " + std::to_string(i) + ": ";
    const auto [t, w] = entries[i];
    if (!std::isfinite(t)) refuse(where + "t_s", "finite", t);
    if (i == 0 && t != 0.0) refuse(where + "t_s", "0 (the schedule starts at the run's start)", t);
    if (i > 0 && !(t > entries[i - 1].first)) {
      refuse(where + "t_s", "after the previous entry's " + std::to_string(entries[i - 1].first), t);
    }
    if (!(w >= 0.0) || !std::isfinite(w)) refuse(where + "W", "finite and >= 0", w);
  }
  LoadProfile p;
  p.entries_ = std::move(entries);
  return p;
}

double LoadProfile::at(double t_s) const {
  // The last entry at or before t (the first one before the schedule's start).
  const auto it = std::upper_bound(entries_.begin(), entries_.end(), t_s,
                                   [](double t, const std::pair<double, double>& e) { return t < e.first; });
  return it == entries_.begin() ? entries_.front().second : std::prev(it)->second;
}

double LoadProfile::energy_j(double t0_s, double t1_s) const {
  double sum = 0;
  if (t1_s > t0_s) for_each_piece(entries_, t0_s, t1_s - t0_s, [&](double, double tau, double w) { sum += w * tau; });
  return sum;
}

// ---------------------------------------------------------------------------------------------
// Checks.

void check(const Regulator& r) { check_efficiency(r.efficiency, "efficiency"); }

void check(const Battery& b) {
  if (!(b.capacity_wh > 0.0) || !std::isfinite(b.capacity_wh))
    refuse("capacity_wh", "positive and finite", b.capacity_wh);
  check_fraction(b.initial_soc, "initial_soc");
  check_efficiency(b.charge_efficiency, "charge_efficiency");
  check_efficiency(b.discharge_efficiency, "discharge_efficiency");
  check_fraction(b.min_soc, "min_soc");
}

void check(const PowerSystem& s) {
  check(s.regulator);
  check(s.battery);
}

// ---------------------------------------------------------------------------------------------
// One step. The battery's stored energy E [J] moves linearly on each piece of constant net power:
//   net >= 0: dE/dt = eta_c net until E = E_full; after that the surplus goes to the shunt;
//   net <  0: dE/dt = net / eta_d until E = 0; after that the deficit is unmet load.
// So an eclipse of duration T at load L and no array power takes L T / eta_d out of the battery:
// the state of charge drops by L T / (eta_d E_full).

PowerBudgetStep step_power_budget(const PowerSystem& system, double soc, double array_power_w, double t_begin_s,
                                  double dt_s) {
  const Battery& b = system.battery;
  const double dt = dt_s > 0.0 && std::isfinite(dt_s) ? dt_s : 0.0;
  const double full = b.capacity_wh * kJoulesPerWh;
  double energy = std::clamp(std::isfinite(soc) ? soc : 0.0, 0.0, 1.0) * full;
  const double min_energy = b.min_soc * full;

  PowerBudgetStep out;
  out.t_begin_s = t_begin_s;
  out.dt_s = dt;
  out.array_power_w = array_power_w > 0.0 && std::isfinite(array_power_w) ? array_power_w : 0.0;
  out.bus_power_w = system.regulator.efficiency * out.array_power_w;
  out.soc_begin = out.soc_end = out.soc_min = out.soc_max = energy / full;
  out.t_soc_min_s = t_begin_s;
  if (energy < min_energy) out.t_below_min_soc_s = t_begin_s;

  double load_j = 0, battery_j = 0, shunt_j = 0, unmet_j = 0;
  double peak = energy, trough_drop = 0, lowest = energy;
  for_each_piece(system.load.entries(), t_begin_s, dt, [&](double offset, double tau, double load) {
    const double t = t_begin_s + offset;
    const double net = out.bus_power_w - load;
    load_j += load * tau;
    if (net >= 0.0) {
      const double rate = b.charge_efficiency * net;  // stored J/s
      const double to_full = rate > 0.0 ? (full - energy) / rate : std::numeric_limits<double>::infinity();
      if (tau <= to_full) {
        energy = std::min(full, energy + rate * tau);
        battery_j += net * tau;
      } else {
        energy = full;
        battery_j += net * to_full;
        shunt_j += net * (tau - to_full);
      }
      peak = std::max(peak, energy);
      return;
    }
    const double deficit = -net;
    const double rate = deficit / b.discharge_efficiency;  // stored J/s drawn
    const double to_empty = energy / rate;
    const double start = energy;
    if (tau <= to_empty) {
      energy = std::max(0.0, energy - rate * tau);
      battery_j -= deficit * tau;
    } else {
      energy = 0.0;
      battery_j -= deficit * to_empty;
      unmet_j += deficit * (tau - to_empty);
    }
    if (!out.t_below_min_soc_s && energy < min_energy) {
      out.t_below_min_soc_s = t + (start - min_energy) / rate;  // where the line crosses min_soc
    }
    if (energy < lowest) {
      lowest = energy;
      // The first instant at the lowest level: when the fall reaches it (empty: when it empties).
      out.t_soc_min_s = t + std::min(tau, (start - energy) / rate);
    }
    trough_drop = std::max(trough_drop, peak - energy);
  });
  out.soc_end = energy / full;
  out.soc_min = lowest / full;
  out.soc_max = peak / full;
  out.drawdown = trough_drop / full;
  if (dt > 0.0) {
    out.load_w = load_j / dt;
    out.battery_power_w = battery_j / dt;
    out.shunt_w = shunt_j / dt;
    out.unmet_w = unmet_j / dt;
  } else {
    out.load_w = system.load.at(t_begin_s);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Per-orbit figures.

PowerBudgetSummary::PowerBudgetSummary(double orbit_period_s)
    : period_s_(orbit_period_s > 0.0 && std::isfinite(orbit_period_s) ? orbit_period_s : 0.0) {}

void PowerBudgetSummary::add(const PowerBudgetStep& s) {
  const int k = period_s_ > 0.0 ? static_cast<int>(std::floor(s.t_begin_s / period_s_)) : 0;
  if (orbits_.empty() || orbits_.back().orbit != k) {
    OrbitPowerBudget o;
    o.orbit = k;
    o.t_begin_s = s.t_begin_s;
    o.soc_min = s.soc_begin;
    o.t_soc_min_s = s.t_begin_s;
    orbits_.push_back(o);
    peak_ = s.soc_begin;
    if (orbits_.size() == 1) soc_min_ = s.soc_begin, t_soc_min_s_ = s.t_begin_s;
  }
  OrbitPowerBudget& o = orbits_.back();
  const double t_end = s.t_begin_s + s.dt_s;
  o.t_end_s = t_end;
  o.complete = period_s_ > 0.0 && t_end >= (k + 1.0) * period_s_ - 1e-6;
  // Depth of discharge: a peak before this step to this step's trough, or a fall inside the step.
  o.depth_of_discharge = std::max({o.depth_of_discharge, peak_ - s.soc_min, s.drawdown});
  peak_ = std::max(peak_, s.soc_max);
  if (s.soc_min < o.soc_min) o.soc_min = s.soc_min, o.t_soc_min_s = s.t_soc_min_s;
  if (s.soc_min < soc_min_) soc_min_ = s.soc_min, t_soc_min_s_ = s.t_soc_min_s;
  const double hours = s.dt_s / kJoulesPerWh;
  o.bus_energy_wh += s.bus_power_w * hours;
  o.load_energy_wh += s.load_w * hours;
  o.margin_wh = o.bus_energy_wh - o.load_energy_wh;
  o.shunt_energy_wh += s.shunt_w * hours;
  o.unmet_energy_wh += s.unmet_w * hours;
  if (!first_below_ && s.t_below_min_soc_s) first_below_ = s.t_below_min_soc_s;
}

double PowerBudgetSummary::max_depth_of_discharge() const {
  double m = 0;
  for (const OrbitPowerBudget& o : orbits_) m = std::max(m, o.depth_of_discharge);
  return m;
}

// ---------------------------------------------------------------------------------------------

RegulatorKind parse_regulator_kind(std::string_view name) {
  if (const std::optional<RegulatorKind> kind = kRegulatorKindNames.parse(name)) return *kind;
  throw std::invalid_argument("regulator must be \"mppt\" or \"direct\", not \"" + std::string(name) + "\"");
}

std::string_view to_string(RegulatorKind kind) { return kRegulatorKindNames.name(kind); }

std::ostream& operator<<(std::ostream& os, RegulatorKind kind) { return os << to_string(kind); }

std::ostream& operator<<(std::ostream& os, const PowerBudgetStep& s) {
  os << "PowerBudgetStep{t=" << s.t_begin_s << " s, dt=" << s.dt_s << " s, array=" << s.array_power_w
     << " W, bus=" << s.bus_power_w << " W, load=" << s.load_w << " W, battery=" << s.battery_power_w
     << " W, shunt=" << s.shunt_w << " W, unmet=" << s.unmet_w << " W, soc " << s.soc_begin << " -> " << s.soc_end
     << " (min " << s.soc_min << " at " << s.t_soc_min_s << " s)}";
  return os;
}

std::ostream& operator<<(std::ostream& os, const OrbitPowerBudget& o) {
  return os << "OrbitPowerBudget{orbit " << o.orbit << ", " << o.t_begin_s << " .. " << o.t_end_s
            << " s, complete=" << o.complete << ", soc_min=" << o.soc_min << " at " << o.t_soc_min_s
            << " s, DoD=" << o.depth_of_discharge << ", bus=" << o.bus_energy_wh << " Wh, load=" << o.load_energy_wh
            << " Wh, margin=" << o.margin_wh << " Wh}";
}

}  // namespace umbra
