#pragma once
// The spacecraft's power budget: the solar array's power through a regulator onto the bus, the
// loads it feeds, and a battery that takes the surplus and covers the deficit; per step the state
// of charge, the power dissipated when the battery is full (shunt) and the load left unserved when
// it is empty. Then per orbit: the lowest state of charge and when, the depth of discharge, the
// energy margin, and the first time the state of charge falls below the battery's minimum.
//
// Over a step [t, t + dt] the array power is held at the step's value (the run's solved instant;
// zero-order hold) and the load follows its schedule exactly; both are then constant on each
// piece between the schedule's breakpoints, and the battery's energy is linear on each piece until
// it is full or empty, so the step is integrated exactly (no time-step error). The state of charge
// is the state a run carries: the one after step k is a function of the one after step k - 1 and
// step k's array power (resumable).

#include "umbra/model/enum_names.hpp"

#include <iosfwd>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

namespace umbra {

/// How the array feeds the bus. Either way the bus gets efficiency x array power; the kind says
/// at which operating point the array's power is computed: `mppt` (a maximum power point tracker:
/// each panel at its maximum power) or `direct` (direct energy transfer: the panels clamped to the
/// bus voltage, PanelElectrical::Mode::fixed_voltage), which is the caller's business.
enum class RegulatorKind { mppt, direct };
/// Their names, in scenario files (`power_system.regulator.type`) and outputs.
inline constexpr auto kRegulatorKindNames =
    enum_names<RegulatorKind>({{RegulatorKind::mppt, "mppt"}, {RegulatorKind::direct, "direct"}});

struct Regulator {
  RegulatorKind kind = RegulatorKind::mppt;
  double efficiency = 1.0;  ///< bus power / array power, in (0, 1]
};

/// The load on the bus [W] as a function of the time since the run's start, piecewise constant.
class LoadProfile {
 public:
  /// The same load at all times (the default: 0 W).
  static LoadProfile constant(double watts);
  /// A schedule of (t_s, W) entries: the load is W_i from t_i until the next entry's t, and the last
  /// entry's W after it. The first entry must be at t = 0 and the times strictly increasing, finite;
  /// every W finite and >= 0. Throws std::invalid_argument naming the entry ("load schedule entry 2: ...").
  static LoadProfile schedule(std::vector<std::pair<double, double>> entries);

  /// The load at `t_s` (at a breakpoint, the new value).
  double at(double t_s) const;
  /// The load's energy over [t0, t1] [J] (t1 >= t0).
  double energy_j(double t0_s, double t1_s) const;
  const std::vector<std::pair<double, double>>& entries() const { return entries_; }
  bool is_constant() const { return entries_.size() == 1; }

 private:
  std::vector<std::pair<double, double>> entries_{{0.0, 0.0}};  ///< (t_s, W), t increasing, first at 0
};

struct Battery {
  double capacity_wh = 0;             ///< usable energy between empty (SOC 0) and full (SOC 1) [Wh], > 0
  double initial_soc = 1.0;           ///< state of charge at the run's start, [0, 1]
  double charge_efficiency = 1.0;     ///< stored energy / energy taken from the bus, (0, 1]
  double discharge_efficiency = 1.0;  ///< energy delivered to the bus / stored energy drawn, (0, 1]
  /// The lowest state of charge the design allows, [0, 1]. A budget figure (the first time below
  /// it is reported), not a cut-off: the battery serves the load down to empty (SOC 0).
  double min_soc = 0.0;
};

struct PowerSystem {
  Regulator regulator;
  LoadProfile load;
  Battery battery;
};

/// Throw std::invalid_argument naming the first bad field (efficiency, capacity_wh, initial_soc,
/// charge_efficiency, discharge_efficiency, min_soc).
void check(const Regulator& regulator);
void check(const Battery& battery);
void check(const PowerSystem& system);

/// One step of the budget. Powers are means over the step [W]; energies are power x dt_s.
struct PowerBudgetStep {
  double t_begin_s = 0;  ///< since the run's start
  double dt_s = 0;
  double array_power_w = 0;    ///< the array's power, held over the step (negative or non-finite: 0)
  double bus_power_w = 0;      ///< regulator efficiency x array power
  double load_w = 0;           ///< the load asked for, mean over the step
  double battery_power_w = 0;  ///< from the bus into the battery, mean: + charging, - discharging
  double shunt_w = 0;          ///< surplus dissipated because the battery is full, mean
  double unmet_w = 0;          ///< load not served because the battery is empty, mean
  double soc_begin = 0;
  double soc_end = 0;
  double soc_min = 0;      ///< the lowest state of charge in the step
  double t_soc_min_s = 0;  ///< when (the first such instant)
  double soc_max = 0;      ///< the highest in the step
  double drawdown = 0;     ///< the largest fall in the step: a peak to a later trough
  /// The instant in the step at which the state of charge first falls below min_soc (the step's
  /// start when it begins below).
  std::optional<double> t_below_min_soc_s;
};

/// Integrates one step from state of charge `soc` (clamped into [0, 1]): on each piece of the
/// step between load breakpoints, with net = bus power - load, the battery charges at
/// charge_efficiency x net until full (then the rest is shunt) or discharges at net /
/// discharge_efficiency until empty (then the rest of the load is unmet). Exact; `system` must pass
/// check(). dt_s <= 0 or not finite gives a step of length 0.
PowerBudgetStep step_power_budget(const PowerSystem& system, double soc, double array_power_w, double t_begin_s,
                                  double dt_s);

/// One orbit's figures. Orbit k holds the steps that begin in [k P, (k + 1) P) from the run's start;
/// its figures are sums over whole steps, so its span (t_begin_s to t_end_s) is its steps' and may
/// differ from the period by up to a step.
struct OrbitPowerBudget {
  int orbit = 0;
  double t_begin_s = 0;   ///< the first step's start
  double t_end_s = 0;     ///< the last step's end
  bool complete = false;  ///< the steps cover [k P, (k + 1) P] (no step missing at either end)
  double soc_min = 1;
  double t_soc_min_s = 0;
  double depth_of_discharge = 0;  ///< the largest fall of the state of charge within the orbit
  double bus_energy_wh = 0;       ///< from the array through the regulator
  double load_energy_wh = 0;      ///< asked for by the load
  double margin_wh = 0;           ///< bus - load: > 0 when the array alone covers the orbit's load
  double shunt_energy_wh = 0;
  double unmet_energy_wh = 0;
};

/// The run's power figures, from its steps in time order (bounded memory: one record per orbit).
class PowerBudgetSummary {
 public:
  /// `orbit_period_s` <= 0 or not finite: the whole run is one orbit. The steps' own
  /// t_below_min_soc_s (from the battery's min_soc) give first_below_min_soc_s.
  explicit PowerBudgetSummary(double orbit_period_s);

  /// The next step (t_begin_s not before the previous step's).
  void add(const PowerBudgetStep& step);

  const std::vector<OrbitPowerBudget>& orbits() const { return orbits_; }
  bool empty() const { return orbits_.empty(); }
  double soc_min() const { return soc_min_; }
  double t_soc_min_s() const { return t_soc_min_s_; }
  /// The largest depth of discharge of any orbit.
  double max_depth_of_discharge() const;
  /// The first instant the state of charge fell below min_soc, if it did.
  const std::optional<double>& first_below_min_soc_s() const { return first_below_; }

 private:
  double period_s_;
  std::vector<OrbitPowerBudget> orbits_;
  double peak_ = 0;  ///< the running peak of the current orbit, for its depth of discharge
  double soc_min_ = 1;
  double t_soc_min_s_ = 0;
  std::optional<double> first_below_;
};

/// A name of kRegulatorKindNames; throws std::invalid_argument otherwise.
RegulatorKind parse_regulator_kind(std::string_view name);
std::string_view to_string(RegulatorKind kind);
std::ostream& operator<<(std::ostream& os, RegulatorKind kind);
std::ostream& operator<<(std::ostream& os, const PowerBudgetStep& step);
std::ostream& operator<<(std::ostream& os, const OrbitPowerBudget& orbit);

}  // namespace umbra
