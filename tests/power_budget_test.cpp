#include "umbra/flight/power_budget.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include "support/input_error.hpp"
#include "support/rng.hpp"

// Closed forms the budget is held to (E the capacity in J, eta_r the regulator's efficiency):
//  - constant array power P and load L, surplus s = eta_r P - L >= 0: the state of charge rises as
//    soc0 + eta_c s t / E until 1, reached at t_full = (1 - soc0) E / (eta_c s); after it the shunt
//    takes s. Deficit d = L - eta_r P > 0: it falls as soc0 - d t / (eta_d E) until 0, reached at
//    t_empty = soc0 eta_d E / d; after it d is unmet.
//  - across an eclipse of duration T (P = 0) it drops by L T / (eta_d E).

namespace umbra {
namespace {

PowerSystem system_with(double capacity_wh, double soc0, double eta_c, double eta_d, double eta_r = 0.95,
                        double load_w = 20.0, double min_soc = 0.3) {
  PowerSystem s;
  s.regulator = {RegulatorKind::mppt, eta_r};
  s.load = LoadProfile::constant(load_w);
  s.battery = {capacity_wh, soc0, eta_c, eta_d, min_soc};
  check(s);
  return s;
}

/// Runs `steps` steps of `dt` at constant array power; returns the steps.
std::vector<PowerBudgetStep> run(const PowerSystem& s, double array_w, double dt, int steps, double t0 = 0.0,
                                 double soc = -1) {
  std::vector<PowerBudgetStep> out;
  double state = soc < 0 ? s.battery.initial_soc : soc;
  for (int i = 0; i < steps; ++i) {
    out.push_back(step_power_budget(s, state, array_w, t0 + i * dt, dt));
    state = out.back().soc_end;
  }
  return out;
}

TEST(PowerBudget, ConstantPowerFollowsTheClosedFormToFullAndShunt) {
  const double e_j = 40.0 * 3600.0;
  const PowerSystem s = system_with(40.0, 0.2, 0.9, 0.95, 0.95, 20.0);
  const double array = 60.0;
  const double surplus = 0.95 * array - 20.0;  // 37 W
  const double t_full = (1.0 - 0.2) * e_j / (0.9 * surplus);
  const std::vector<PowerBudgetStep> steps = run(s, array, 37.0, 400);
  double shunt_j = 0;
  for (const PowerBudgetStep& st : steps) {
    const double t = st.t_begin_s + st.dt_s;
    const double want = std::min(1.0, 0.2 + 0.9 * surplus * t / e_j);
    ASSERT_NEAR(st.soc_end, want, 1e-12) << t;
    shunt_j += st.shunt_w * st.dt_s;
    // The bus's power goes to the load, the battery and the shunt.
    ASSERT_NEAR(st.bus_power_w, st.load_w - st.unmet_w + st.battery_power_w + st.shunt_w, 1e-9);
  }
  const double t_end = 400 * 37.0;
  EXPECT_NEAR(shunt_j, surplus * (t_end - t_full), 1e-6 * surplus * t_end);
}

TEST(PowerBudget, DeficitFollowsTheClosedFormToEmptyAndUnmetLoad) {
  const double e_j = 10.0 * 3600.0;
  const PowerSystem s = system_with(10.0, 0.9, 0.9, 0.92, 0.95, 25.0);
  const double array = 5.0;
  const double deficit = 25.0 - 0.95 * array;
  const double t_empty = 0.9 * 0.92 * e_j / deficit;
  const std::vector<PowerBudgetStep> steps = run(s, array, 61.0, 30);
  double unmet_j = 0;
  for (const PowerBudgetStep& st : steps) {
    const double t = st.t_begin_s + st.dt_s;
    ASSERT_NEAR(st.soc_end, std::max(0.0, 0.9 - deficit * t / (0.92 * e_j)), 1e-12) << t;
    unmet_j += st.unmet_w * st.dt_s;
    ASSERT_NEAR(st.bus_power_w, st.load_w - st.unmet_w + st.battery_power_w + st.shunt_w, 1e-9);
  }
  EXPECT_NEAR(unmet_j, deficit * (30 * 61.0 - t_empty), 1e-6 * deficit * 30 * 61.0);
  // The step that empties says when it reached empty (its lowest point).
  for (const PowerBudgetStep& st : steps) {
    if (st.soc_begin > 0.0 && st.soc_end == 0.0) {
      EXPECT_NEAR(st.t_soc_min_s, t_empty, 1e-9);
    }
  }
}

TEST(PowerBudget, EclipseDropsTheChargeByLoadTimesDurationOverDischargeEfficiency) {
  const double cap_wh = 30.0, load = 18.0, eta_d = 0.93, duration = 2134.0;
  const PowerSystem s = system_with(cap_wh, 0.97, 0.9, eta_d, 0.95, load);
  // Any step length: the exact integration does not depend on it.
  for (double dt : {1.0, 60.0, 97.0, duration}) {
    const int n = static_cast<int>(std::round(duration / dt));
    const std::vector<PowerBudgetStep> steps = run(s, 0.0, duration / n, n);
    EXPECT_NEAR(0.97 - steps.back().soc_end, load * duration / (eta_d * cap_wh * 3600.0), 1e-12) << dt;
  }
}

TEST(PowerBudget, ClampsAtFullAndEmpty) {
  const PowerSystem s = system_with(20.0, 1.0, 0.9, 0.9, 1.0, 10.0);
  const PowerBudgetStep full = step_power_budget(s, 1.0, 50.0, 0.0, 60.0);
  EXPECT_EQ(full.soc_end, 1.0);
  EXPECT_EQ(full.battery_power_w, 0.0);
  EXPECT_DOUBLE_EQ(full.shunt_w, 40.0);
  const PowerBudgetStep empty = step_power_budget(s, 0.0, 0.0, 0.0, 60.0);
  EXPECT_EQ(empty.soc_end, 0.0);
  EXPECT_DOUBLE_EQ(empty.unmet_w, 10.0);
  EXPECT_EQ(empty.battery_power_w, 0.0);
  // Out-of-range or non-finite states and inputs are held inside [0, 1] and read as 0 W.
  EXPECT_EQ(step_power_budget(s, 1.7, 50.0, 0.0, 60.0).soc_end, 1.0);
  EXPECT_EQ(step_power_budget(s, -0.5, 0.0, 0.0, 60.0).soc_end, 0.0);
  EXPECT_EQ(step_power_budget(s, 0.5, NAN, 0.0, 60.0).array_power_w, 0.0);
  EXPECT_EQ(step_power_budget(s, 0.5, -3.0, 0.0, 60.0).array_power_w, 0.0);
  EXPECT_EQ(step_power_budget(s, 0.5, 10.0, 0.0, NAN).dt_s, 0.0);
}

TEST(PowerBudget, ScheduledLoadIsPiecewiseConstantAndStepsSplitExactly) {
  const LoadProfile load = LoadProfile::schedule({{0.0, 10.0}, {100.0, 40.0}, {130.0, 5.0}});
  EXPECT_EQ(load.at(-1.0), 10.0);
  EXPECT_EQ(load.at(0.0), 10.0);
  EXPECT_EQ(load.at(99.999), 10.0);
  EXPECT_EQ(load.at(100.0), 40.0);  // at a breakpoint, the new value
  EXPECT_EQ(load.at(1e9), 5.0);
  EXPECT_DOUBLE_EQ(load.energy_j(50.0, 200.0), 10.0 * 50 + 40.0 * 30 + 5.0 * 70);
  PowerSystem s = system_with(5.0, 0.5, 0.9, 0.9, 1.0);
  s.load = load;
  // One step over both breakpoints against three steps that stop at them.
  const PowerBudgetStep one = step_power_budget(s, 0.5, 20.0, 50.0, 150.0);
  double soc = 0.5;
  for (const auto& [t, dt] : {std::pair{50.0, 50.0}, std::pair{100.0, 30.0}, std::pair{130.0, 70.0}}) {
    soc = step_power_budget(s, soc, 20.0, t, dt).soc_end;
  }
  EXPECT_NEAR(one.soc_end, soc, 1e-14);
  EXPECT_DOUBLE_EQ(one.load_w, load.energy_j(50.0, 200.0) / 150.0);
  // Inside the step the charge rose (10 W), fell (40 W) and rose again: its lowest is at 130 s and
  // its fall is the 30 s at 40 - 20 = 20 W.
  const double e_j = 5.0 * 3600.0;
  EXPECT_NEAR(one.t_soc_min_s, 130.0, 1e-9);
  EXPECT_NEAR(one.drawdown, 20.0 * 30.0 / (0.9 * e_j), 1e-14);
  EXPECT_NEAR(one.soc_max, one.soc_end, 1e-15);  // the last rise (70 s at 15 W) ends above the first peak
  EXPECT_GT(one.soc_end, 0.5 + 0.9 * 10.0 * 50.0 / e_j);

  const auto refuses = [](std::vector<std::pair<double, double>> entries, const std::string& words) {
    try {
      LoadProfile::schedule(std::move(entries));
      ADD_FAILURE() << words << ": accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  refuses({}, "no entries");
  refuses({{5.0, 1.0}}, "entry 0: t_s must be 0");
  refuses({{0.0, 1.0}, {10.0, 2.0}, {10.0, 3.0}}, "entry 2: t_s must be after");
  refuses({{0.0, 1.0}, {10.0, -2.0}}, "entry 1: W must be finite and >= 0");
  refuses({{0.0, 1.0}, {INFINITY, 2.0}}, "entry 1: t_s must be finite");
  EXPECT_THROW(LoadProfile::constant(-1.0), std::invalid_argument);
}

TEST(PowerBudget, EnergyIsConservedInEveryStep) {
  test::Rng rng(2027);
  PowerSystem s = system_with(12.0, 0.5, 0.92, 0.95, 0.9);
  std::vector<std::pair<double, double>> entries{{0.0, 8.0}};
  for (int i = 1; i < 40; ++i) {
    const double t = entries.back().first + rng.uniform(1.0, 400.0);
    const double w = rng.uniform(0.0, 60.0);
    entries.emplace_back(t, w);
  }
  s.load = LoadProfile::schedule(entries);
  double soc = 0.5, t = 0;
  for (int i = 0; i < 5000; ++i) {
    const double dt = rng.uniform(0.1, 300.0);
    const double array = rng.chance(0.35) ? 0.0 : rng.uniform(0.0, 80.0);
    const PowerBudgetStep st = step_power_budget(s, soc, array, t, dt);
    ASSERT_NEAR(st.bus_power_w, st.load_w - st.unmet_w + st.battery_power_w + st.shunt_w, 1e-9) << i;
    ASSERT_GE(st.soc_end, 0.0);
    ASSERT_LE(st.soc_end, 1.0);
    ASSERT_LE(st.soc_min, std::min(st.soc_begin, st.soc_end));
    ASSERT_GE(st.soc_max, std::max(st.soc_begin, st.soc_end));
    ASSERT_GE(st.drawdown, 0.0);
    ASSERT_TRUE(st.unmet_w == 0.0 || st.soc_min == 0.0) << i;  // the battery emptied in the step
    ASSERT_TRUE(st.shunt_w == 0.0 || st.soc_max == 1.0) << i;
    soc = st.soc_end;
    t += dt;
  }
}

TEST(PowerBudgetSummary, OrbitFiguresAgainstTheClosedForm) {
  // Period 6000 s: in each orbit sunlit at 60 W of array, eclipsed over [2000, 4000) s, sunlit
  // again; load 20 W; 50 s steps (so that the eclipse begins and ends on a step). The battery (40 Wh) starts full; an
  // eclipse draws 20 x 2000 / 0.9 = 44.4 kJ from it, which the Sun's surplus (0.95 x 60 - 20 = 37 W, stored at 0.9)
  // puts back in 1335 s of the 2000 after it, so every orbit starts full and alike and the depth of discharge is the
  // eclipse's drop.
  const double period = 6000.0, eclipse = 2000.0, cap = 40.0, load = 20.0, eta_d = 0.9, eta_r = 0.95;
  const double min_soc = 0.75;
  const PowerSystem s = system_with(cap, 1.0, 0.9, eta_d, eta_r, load, min_soc);
  PowerBudgetSummary summary(period);
  double soc = 1.0;
  for (int i = 0; i < 3 * 120; ++i) {
    const double t = i * 50.0;
    const double in_orbit = std::fmod(t, period);
    const double array = in_orbit < 2000.0 || in_orbit >= 2000.0 + eclipse ? 60.0 : 0.0;
    const PowerBudgetStep st = step_power_budget(s, soc, array, t, 50.0);
    summary.add(st);
    soc = st.soc_end;
  }
  ASSERT_EQ(summary.orbits().size(), 3u);
  const double dod = load * eclipse / (eta_d * cap * 3600.0);  // 0.3086
  for (const OrbitPowerBudget& o : summary.orbits()) {
    EXPECT_TRUE(o.complete) << o;
    EXPECT_NEAR(o.depth_of_discharge, dod, 1e-12) << o;
    EXPECT_NEAR(o.soc_min, 1.0 - dod, 1e-12) << o;
    EXPECT_NEAR(o.t_soc_min_s, o.orbit * period + 2000.0 + eclipse, 1e-9) << o;
    EXPECT_NEAR(o.bus_energy_wh, eta_r * 60.0 * (period - eclipse) / 3600.0, 1e-9) << o;
    EXPECT_NEAR(o.load_energy_wh, load * period / 3600.0, 1e-9) << o;
    EXPECT_NEAR(o.margin_wh, (eta_r * 60.0 * (period - eclipse) - load * period) / 3600.0, 1e-9) << o;
  }
  EXPECT_NEAR(summary.soc_min(), 1.0 - dod, 1e-12);
  EXPECT_NEAR(summary.t_soc_min_s(), 2000.0 + eclipse, 1e-9);
  EXPECT_NEAR(summary.max_depth_of_discharge(), dod, 1e-12);
  // Below 0.75 first where the eclipse's straight fall crosses it: t = 2000 + 0.25 eta_d E / L.
  ASSERT_TRUE(summary.first_below_min_soc_s().has_value());
  EXPECT_NEAR(*summary.first_below_min_soc_s(), 2000.0 + (1.0 - min_soc) * eta_d * cap * 3600.0 / load, 1e-9);
  // The last orbit cut short is not complete; a run that never dips below min_soc has no time.
  PowerBudgetSummary partial(period);
  partial.add(step_power_budget(s, 1.0, 60.0, 0.0, 60.0));
  EXPECT_FALSE(partial.orbits().front().complete);
  EXPECT_FALSE(partial.first_below_min_soc_s().has_value());
}

TEST(PowerBudget, ChecksNameTheBadField) {
  const auto refuses = [](const std::function<void(PowerSystem&)>& spoil, const char* field) {
    PowerSystem s = system_with(10.0, 0.5, 0.9, 0.9);
    spoil(s);
    EXPECT_TRUE(test::throws_invalid_argument_naming([&] { check(s); }, field));
  };
  refuses([](PowerSystem& s) { s.regulator.efficiency = 0.0; }, "efficiency");
  refuses([](PowerSystem& s) { s.battery.capacity_wh = 0.0; }, "capacity_wh");
  refuses([](PowerSystem& s) { s.battery.initial_soc = 1.1; }, "initial_soc");
  refuses([](PowerSystem& s) { s.battery.charge_efficiency = 1.5; }, "charge_efficiency");
  refuses([](PowerSystem& s) { s.battery.discharge_efficiency = NAN; }, "discharge_efficiency");
  refuses([](PowerSystem& s) { s.battery.min_soc = -0.1; }, "min_soc");
  EXPECT_EQ(parse_regulator_kind("direct"), RegulatorKind::direct);
  EXPECT_EQ(to_string(RegulatorKind::mppt), "mppt");
  EXPECT_THROW(parse_regulator_kind("pwm"), std::invalid_argument);
}

}  // namespace
}  // namespace umbra
