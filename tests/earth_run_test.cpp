// The Earth's light, panel temperature and the power budget through the scenario and the run
// (issue 27, the run side): the keys refused with their key path; the Earth source in the body
// frame against the nadir plate's closed form; a plate's temperature against its radiative
// equilibrium and its linearised time constant; a thermal panel's power at its carried
// temperature; the battery against its closed forms, in sunlight and across an eclipse.
#include "umbra/flight/power.hpp"
#include "umbra/flight/power_budget.hpp"
#include "umbra/flight/thermal.hpp"
#include "umbra/model/constants.hpp"
#include "umbra/scenario/run.hpp"
#include "umbra/scenario/simulation.hpp"
#include "umbra/scenario/solver_factory.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>
#include <functional>
#include <vector>

#include "support/input_error.hpp"
#include "support/scenario_json.hpp"

namespace umbra {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

Scenario parse(const json& j) { return parse_scenario(j.dump(), "earth.json", fs::path(".")); }

// A small cubesat in a 550 km sun-synchronous orbit with Earth radiation, a thermal wing and a battery.
json orbiting() {
  return json::parse(R"({
    "name": "earth-run",
    "epoch": "2026-03-20T00:00:00Z", "duration_s": 5760, "step_s": 60,
    "sun": {"model": "precise"}, "eclipse": {"model": "cylindrical"},
    "orbit": {"type": "keplerian", "a_m": 6928137, "e": 0.0, "i_deg": 97.6, "raan_deg": 0,
              "argp_deg": 0, "ta_deg": 0},
    "attitude": {"type": "nadir"},
    "earth_radiation": {"albedo": {"model": "constant", "value": 0.3}, "ir": {"model": "constant", "olr_w_m2": 237},
                        "directions": 256},
    "body": [{"type": "box", "name": "bus", "size_m": [0.1, 0.1, 0.3]}],
    "panels": [{"name": "wing", "origin_m": [0, 0.06, -0.15], "u": [0, 1, 0], "v": [0, 0, 1],
                "length_m": 0.2, "width_m": 0.3, "cells": [2, 6],
                "steering": {"type": "single_axis", "axis": [0, 1, 0], "hinge_m": [0, 0.06, 0]},
                "electrical": {"strings": {"layout": "rows", "cells_per_string": 6}},
                "thermal": {"absorptance_front": 0.9, "absorptance_back": 0.3, "emissivity_front": 0.85,
                            "emissivity_back": 0.8, "heat_capacity_j_m2_k": 2000, "initial_c": 20}}],
    "power_system": {"regulator": {"type": "mppt", "efficiency": 0.95}, "load_w": 2.0,
                     "battery": {"capacity_wh": 20, "initial_soc": 0.9, "charge_efficiency": 0.95,
                                 "discharge_efficiency": 0.9, "min_soc": 0.3}}
  })");
}

TEST(EarthRunScenario, ReadsTheKeys) {
  const Scenario s = parse(orbiting());
  ASSERT_TRUE(s.earth_radiation);
  EXPECT_EQ(s.earth_radiation->albedo, EarthSurfaceModel::constant);
  EXPECT_EQ(s.earth_radiation->ir, EarthSurfaceModel::constant);
  EXPECT_EQ(s.earth_radiation->source->quadrature().size(), 256);
  const SpacecraftConfig& sc = s.spacecraft[0];
  ASSERT_NE(sc.thermal_of(0), nullptr);
  EXPECT_DOUBLE_EQ(sc.thermal_of(0)->initial_temperature_k, 293.15);
  ASSERT_TRUE(sc.power_system);
  EXPECT_EQ(sc.power_system->regulator.kind, RegulatorKind::mppt);
  EXPECT_DOUBLE_EQ(sc.power_system->battery.capacity_wh, 20);
  EXPECT_TRUE(sc.carries_state());
  json plain = orbiting();
  plain.erase("earth_radiation");
  plain.erase("power_system");
  plain["panels"][0].erase("thermal");
  const Scenario p = parse(plain);
  EXPECT_FALSE(p.earth_radiation);
  EXPECT_FALSE(p.spacecraft[0].carries_state());
}

TEST(EarthRunScenario, RefusesBadKeysWithTheKeyPath) {
  const std::vector<test::BadKey> cases = {
      {"an unknown albedo model", [](json& j) { j["earth_radiation"]["albedo"]["model"] = "ceres"; },
       "earth_radiation.albedo.model", "knocke"},
      {"an albedo above 1", [](json& j) { j["earth_radiation"]["albedo"]["value"] = 1.5; },
       "earth_radiation.albedo.value", "[0, 1]"},
      {"a constant albedo without its value", [](json& j) { j["earth_radiation"]["albedo"].erase("value"); },
       "earth_radiation.albedo.value", "missing"},
      {"a negative OLR", [](json& j) { j["earth_radiation"]["ir"]["olr_w_m2"] = -1; }, "earth_radiation.ir.olr_w_m2",
       "[0, 10000]"},
      {"knocke with a value", [](json& j) { j["earth_radiation"]["ir"] = {{"model", "knocke"}, {"olr_w_m2", 1}}; },
       "earth_radiation.ir.olr_w_m2", "unknown key"},
      {"too many directions", [](json& j) { j["earth_radiation"]["directions"] = 5000; },
       "earth_radiation.directions", "4096"},
      {"zero directions", [](json& j) { j["earth_radiation"]["directions"] = 0; }, "earth_radiation.directions",
       "positive"},
      {"neither band", [](json& j) { j["earth_radiation"] = {{"directions", 64}}; }, "earth_radiation", "albedo"},
      {"a grid without a file", [](json& j) { j["earth_radiation"]["albedo"] = {{"model", "grid"}}; },
       "earth_radiation.albedo.file", "missing"},
      {"a grid file that is not there",
       [](json& j) { j["earth_radiation"]["albedo"] = {{"model", "grid"}, {"file", "no-such-map.csv"}}; },
       "earth_radiation.albedo.file", "not found"},
      {"a bad line in an inline grid",
       [](json& j) {
         j["earth_radiation"]["albedo"] = {{"model", "grid"},
                                           {"text", "latitude_deg,longitude_deg,albedo\n0,0,2\n"}};
       },
       "earth_radiation.albedo.text", "line 2"},
      {"a grid IR without emissivity",
       [](json& j) {
         j["earth_radiation"]["ir"] = {
             {"model", "grid"},
             {"text", "latitude_deg,longitude_deg,albedo\n-90,0,0.3\n-90,180,0.3\n90,0,0.3\n90,180,0.3\n"}};
       },
       "earth_radiation.ir.text", "emissivity"},
      {"a stray thermal key", [](json& j) { j["panels"][0]["thermal"]["absorptance"] = 0.5; },
       "panels[0].thermal.absorptance", "unknown key"},
      {"an absorptance above 1", [](json& j) { j["panels"][0]["thermal"]["absorptance_front"] = 1.1; },
       "panels[0].thermal.absorptance_front", "[0, 1]"},
      {"no emissivity at all",
       [](json& j) {
         j["panels"][0]["thermal"]["emissivity_front"] = 0;
         j["panels"][0]["thermal"]["emissivity_back"] = 0;
       },
       "panels[0].thermal.emissivity_back", "radiate"},
      {"a zero heat capacity", [](json& j) { j["panels"][0]["thermal"]["heat_capacity_j_m2_k"] = 0; },
       "panels[0].thermal.heat_capacity_j_m2_k", "positive"},
      {"below absolute zero", [](json& j) { j["panels"][0]["thermal"]["initial_c"] = -300; },
       "panels[0].thermal.initial_c", "-273.15"},
      {"a missing initial temperature", [](json& j) { j["panels"][0]["thermal"].erase("initial_c"); },
       "panels[0].thermal.initial_c", "missing"},
      {"an unknown regulator", [](json& j) { j["power_system"]["regulator"]["type"] = "pwm"; },
       "power_system.regulator.type", "mppt"},
      {"a regulator efficiency of 0", [](json& j) { j["power_system"]["regulator"]["efficiency"] = 0; },
       "power_system.regulator.efficiency", "(0, 1]"},
      {"direct with panels at their maximum power",
       [](json& j) { j["power_system"]["regulator"]["type"] = "direct"; }, "power_system.regulator.type",
       "fixed_voltage"},
      {"a negative load", [](json& j) { j["power_system"]["load_w"] = -1; }, "power_system.load_w", ">= 0"},
      {"a schedule not from 0", [](json& j) { j["power_system"]["load_w"] = {{10, 1}, {20, 2}}; },
       "power_system.load_w[0][0]", "t_s = 0"},
      {"a schedule going back", [](json& j) { j["power_system"]["load_w"] = {{0, 1}, {20, 2}, {20, 3}}; },
       "power_system.load_w[2][0]", "strictly increasing"},
      {"a schedule entry not a pair", [](json& j) { j["power_system"]["load_w"] = {{0, 1, 2}}; },
       "power_system.load_w[0]", "[t_s, W]"},
      {"a battery without capacity", [](json& j) { j["power_system"]["battery"].erase("capacity_wh"); },
       "power_system.battery.capacity_wh", "missing"},
      {"a state of charge above 1", [](json& j) { j["power_system"]["battery"]["initial_soc"] = 1.2; },
       "power_system.battery.initial_soc", "[0, 1]"},
      {"a discharge efficiency of 0", [](json& j) { j["power_system"]["battery"]["discharge_efficiency"] = 0; },
       "power_system.battery.discharge_efficiency", "(0, 1]"},
      {"a power system without an electrical panel",
       [](json& j) { j["panels"][0].erase("electrical"); }, "power_system", "electrical"},
      {"earth radiation with a fixed Sun",
       [](json& j) {
         j["sun"] = {{"model", "fixed"}, {"direction_body", {0, 0, 1}}};
         j.erase("epoch");
         j.erase("orbit");
         j.erase("attitude");
       },
       "earth_radiation", "moving Sun"},
  };
  test::expect_each_key_refused(cases, orbiting(), [](const json& j) { return parse(j); }, "earth.json");
}

// Every step of spacecraft 0, in the order the sink got them.
struct Recorder : StepSink {
  std::vector<StepState> states;
  std::vector<Illumination> results;
  void write(size_t sc, const StepState& state, const Illumination& result) override {
    if (sc != 0) return;
    states.push_back(state);
    results.push_back(result);
  }
};

Recorder run(const Scenario& s, SolverMethod method = SolverMethod::projection) {
  Recorder r;
  RunOptions o;
  o.solve.faces = true;
  o.batch_steps = 7;  // several batches, so the carried state crosses them
  run_simulation(s, [&](const Spacecraft& sc) { return make_solver(method, s, sc); }, r, o);
  return r;
}

TEST(EarthRunTimeline, BuildsTheEarthSourceInTheBodyFrameOnlyWhenAsked) {
  const Scenario s = parse(orbiting());
  const SpacecraftTimeline tl(s, 0);
  const StepState st = tl.state(3, {});
  ASSERT_EQ(st.body.earth.directions.size(), 256u);
  // A nadir plate's IR is OLR (R / r)^2 (the quadrature is exact for it: earth_radiation.hpp).
  const Vec3 nadir_body = st.q_body_gcrf * (-st.sc_gcrf.r_m.normalized());
  const double ratio = kEarthRadiationRadius_m / st.sc_gcrf.r_m.norm();
  EXPECT_NEAR(st.body.earth.irradiance_on(nadir_body).infrared_w_m2, 237 * ratio * ratio, 1e-9 * 237);
  // Rotated, not rebuilt: the body-frame source is the GCRF one turned by the attitude.
  const DirectionalSource gcrf = s.earth_radiation->source->source_gcrf(
      EarthRadiationInput::at(st.t, st.sc_gcrf.r_m, st.sun_gcrf * kAstronomicalUnit_m));
  EXPECT_NEAR(gcrf.total_weight().infrared_w_m2, st.body.earth.total_weight().infrared_w_m2, 1e-9);
  json plain = orbiting();
  plain.erase("earth_radiation");
  const Scenario p = parse(plain);
  EXPECT_TRUE(SpacecraftTimeline(p, 0).state(3, {}).body.earth.empty());
}

double equilibrium_k(double a, double ef, double eb) {
  return std::pow(a * kSolarFluxAt1Au_W_m2 / (kStefanBoltzmann_W_m2_K4 * (ef + eb)), 0.25);
}

TEST(EarthRunThermal, APlateInAFixedSunReachesItsRadiativeEquilibrium) {
  for (const SolverMethod method : {SolverMethod::projection, SolverMethod::raytrace}) {
    const Recorder r = run(parse(test::sun_facing_thermal_plate()), method);
    ASSERT_EQ(r.states.size(), 121u);
    const double eq = equilibrium_k(0.9, 0.85, 0.75);
    ASSERT_TRUE(r.states.back().temperature_c[0]);
    EXPECT_NEAR((*r.states.back().temperature_c[0] + kZeroCelsius_K), eq, 0.5) << to_string(method);
    // Warming monotonically from -40 C, never past the equilibrium.
    double last = 233.15;
    for (const StepState& st : r.states) {
      const double t = *st.temperature_c[0] + kZeroCelsius_K;
      EXPECT_GE(t, last - 1e-9);
      EXPECT_LE(t, eq + 1e-9);
      last = t;
    }
  }
}

TEST(EarthRunThermal, NearEquilibriumTheOffsetDecaysWithTheLinearisedTimeConstant) {
  json j = test::sun_facing_thermal_plate();
  const double eq = equilibrium_k(0.9, 0.85, 0.75);
  const double tau = 1500 / (4 * kStefanBoltzmann_W_m2_K4 * (0.85 + 0.75) * eq * eq * eq);
  j["panels"][0]["thermal"]["initial_c"] = eq + 0.5 - kZeroCelsius_K;
  j["step_s"] = tau;
  j["duration_s"] = 2 * tau;
  const Recorder r = run(parse(j));
  ASSERT_EQ(r.states.size(), 3u);
  // After one and two time constants: 0.5 K e^-1 and 0.5 K e^-2, to the linearisation's error
  // (the offset is 0.15 % of T, so the quartic's curvature moves it by well under 1 %).
  EXPECT_NEAR(*r.states[0].temperature_c[0] + kZeroCelsius_K - eq, 0.5 * std::exp(-1.0), 0.01 * 0.5 * std::exp(-1.0));
  EXPECT_NEAR(*r.states[1].temperature_c[0] + kZeroCelsius_K - eq, 0.5 * std::exp(-2.0), 0.01 * 0.5 * std::exp(-2.0));
}

TEST(EarthRunThermal, AThermalPanelsPowerIsTakenAtItsCarriedTemperature) {
  json j = test::sun_facing_thermal_plate();
  j["panels"][0]["electrical"] = {{"strings", {{"layout", "rows"}, {"cells_per_string", 4}}}};
  j["duration_s"] = 600;
  const Scenario s = parse(j);
  const Recorder r = run(s);
  const Panel& panel = s.spacecraft[0].spacecraft.panels[0];
  double t_start = 233.15;
  double previous_power = 0;
  for (size_t k = 0; k < r.states.size(); ++k) {
    PanelElectrical at = *s.spacecraft[0].electrical_of(0);
    at.temperature_c = t_start - kZeroCelsius_K;
    const double expected = panel_power(at, panel, r.results[k].panels[0], kSolarFluxAt1Au_W_m2).power_w;
    ASSERT_TRUE(r.states[k].power[0]);
    EXPECT_DOUBLE_EQ(r.states[k].power[0]->power_w, expected) << "step " << k;
    // Warming cells lose voltage: the power falls step by step.
    if (k > 0) {
      EXPECT_LT(r.states[k].power[0]->power_w, previous_power);
    }
    previous_power = r.states[k].power[0]->power_w;
    t_start = *r.states[k].temperature_c[0] + kZeroCelsius_K;
  }
  // Without the thermal block the layout's constant 28 C holds.
  j["panels"][0].erase("thermal");
  const Recorder cold = run(parse(j));
  EXPECT_TRUE(cold.states[0].temperature_c.empty() || !cold.states[0].temperature_c[0]);
  EXPECT_NEAR(cold.states[0].power[0]->power_w, cold.states.back().power[0]->power_w, 1e-12);
}

// A solver that leaves every panel unshadowed and reports a given Earth light on its front: the
// run's side of the Earth's light (the cells' current, the plate's balance) checked with inputs
// that do not depend on the solvers' shading of the Earth.
class GivenEarthSolver final : public ShadowSolver {
 public:
  GivenEarthSolver(const Spacecraft& sc, BandIrradiance front) : ShadowSolver(sc), front_(front) {}
  std::string_view method() const override { return "given-earth"; }

 private:
  void solve_lit_panels(const SolveStep& step, Illumination& out) override {
    for (size_t k = 0; k < out.panels.size(); ++k) {
      out.panels[k].earth_front = front_;
      if (!step.lit[k]) continue;
      out.panels[k].shadow_area_m2 = 0;
      if (step.options.cells) out.panels[k].cell_lit_fraction.assign(step.panels[k].cell_count(), 1.0);
    }
    for (size_t r = 0; r < step.face_lit.size(); ++r) {
      if (!step.face_lit[r]) continue;
      out.faces[r].lit_area_m2 = out.faces[r].area_m2;
    }
  }
  BandIrradiance front_;
};

Recorder run_given_earth(const Scenario& s, BandIrradiance front) {
  Recorder r;
  RunOptions o;
  o.solve.faces = true;
  run_simulation(s, [&](const Spacecraft& sc) { return std::make_unique<GivenEarthSolver>(sc, front); }, r, o);
  return r;
}

// What MPI's step blocks need (tools/cluster, UnitSolver): a runner stops at the step asked, and a
// runner started there from its carried state continues the temperatures and the state of charge
// bit for bit, as the uninterrupted run has them.
TEST(EarthRunThermal, ARunnerStopsAtTheStepAskedAndHandsItsCarriedStateOnBitForBit) {
  const Scenario s = parse(orbiting());
  const Recorder whole = run(s);
  ASSERT_EQ(static_cast<long long>(whole.states.size()), s.step_count());
  RunOptions o;
  o.solve.faces = true;
  o.batch_steps = 7;
  const SolverFactory factory = [&](const Spacecraft& sc) { return make_solver(SolverMethod::projection, s, sc); };
  Recorder cut;
  StepRunner first(s, factory, o);
  const CarriedState start = first.carried(0);
  ASSERT_EQ(start.temperature_c.size(), 1u);
  ASSERT_TRUE(start.temperature_c[0]);
  EXPECT_NEAR(*start.temperature_c[0], 20.0, 1e-12);  // initial_c before any step
  EXPECT_EQ(start.soc, 0.9);
  ASSERT_TRUE(first.next_batch(cut, 10));  // the batch of 7
  ASSERT_TRUE(first.next_batch(cut, 3));   // 3 of the next 7
  ASSERT_EQ(first.done(), 10);
  const CarriedState after = first.carried(0);
  ASSERT_TRUE(after.temperature_c[0] && after.soc);
  EXPECT_EQ(*after.temperature_c[0], *whole.states[9].temperature_c[0]);
  EXPECT_EQ(*after.soc, whole.states[9].power_budget->soc_end);

  o.first_step = first.done();
  o.carried = {after};
  StepRunner rest(s, factory, o);
  while (rest.next_batch(cut)) {
  }
  ASSERT_EQ(cut.states.size(), whole.states.size());
  for (size_t k = 0; k < whole.states.size(); ++k) {
    ASSERT_EQ(cut.states[k].index, static_cast<long long>(k));
    EXPECT_EQ(*cut.states[k].temperature_c[0], *whole.states[k].temperature_c[0]) << "step " << k;
    EXPECT_EQ(cut.states[k].power[0]->power_w, whole.states[k].power[0]->power_w) << "step " << k;
    EXPECT_EQ(cut.states[k].power_budget->soc_end, whole.states[k].power_budget->soc_end) << "step " << k;
  }
  // The state of charge moved (eclipse and sunlight), so the hand-off was tested with a live state.
  EXPECT_NE(whole.states.back().power_budget->soc_end, 0.9);

  // A spacecraft that carries nothing hands on nothing.
  json plain = orbiting();
  plain.erase("power_system");
  plain["panels"][0].erase("thermal");
  const Scenario p = parse(plain);
  const StepRunner none(p, [&](const Spacecraft& sc) { return make_solver(SolverMethod::projection, p, sc); }, o);
  EXPECT_TRUE(none.carried(0).temperature_c.empty());
  EXPECT_FALSE(none.carried(0).soc);
}

TEST(EarthRunThermal, AlbedoHeatsTheFrontWithItsAbsorptanceAndTheInfraredWithItsEmissivity) {
  const BandIrradiance earth{200.0, 150.0};
  const Recorder r = run_given_earth(parse(test::sun_facing_thermal_plate()), earth);
  const double q = 0.9 * (kSolarFluxAt1Au_W_m2 + 200.0) + 0.85 * 150.0;
  const double eq = std::pow(q / (kStefanBoltzmann_W_m2_K4 * (0.85 + 0.75)), 0.25);
  EXPECT_NEAR((*r.states.back().temperature_c[0] + kZeroCelsius_K), eq, 0.5);
  EXPECT_GT(eq, equilibrium_k(0.9, 0.85, 0.75) + 10);  // the Earth's light matters here
}

TEST(EarthRunPower, AlbedoDrivesTheCellsLikeSunlightAndTheInfraredDoesNot) {
  json j = test::sun_facing_thermal_plate();
  j["panels"][0].erase("thermal");
  j["panels"][0]["electrical"] = {{"strings", {{"layout", "rows"}, {"cells_per_string", 4}}}};
  j["duration_s"] = 60;
  const Scenario s = parse(j);
  const Panel& panel = s.spacecraft[0].spacecraft.panels[0];
  const PanelElectrical& el = *s.spacecraft[0].electrical_of(0);
  const Recorder with = run_given_earth(s, {200.0, 150.0});
  const Recorder ir_only = run_given_earth(s, {0.0, 150.0});
  EXPECT_DOUBLE_EQ(with.states[0].power[0]->power_w,
                   panel_power(el, panel, with.results[0].panels[0], kSolarFluxAt1Au_W_m2 + 200.0).power_w);
  EXPECT_DOUBLE_EQ(ir_only.states[0].power[0]->power_w,
                   panel_power(el, panel, ir_only.results[0].panels[0], kSolarFluxAt1Au_W_m2).power_w);
  EXPECT_GT(with.states[0].power[0]->power_w, 1.1 * ir_only.states[0].power[0]->power_w);
}

// The battery in a fixed Sun: the array's power is the same at every step, so the state of charge
// is linear in time until the battery is full.
TEST(EarthRunBattery, WithConstantArrayPowerAndLoadTheStateOfChargeFollowsTheClosedForm) {
  json j = test::sun_facing_thermal_plate();
  j["panels"][0].erase("thermal");
  j["panels"][0]["electrical"] = {{"strings", {{"layout", "rows"}, {"cells_per_string", 4}}}};
  j["duration_s"] = 3600;
  for (const double load : {10.0, 400.0}) {
    j["power_system"] = json::parse(R"({"regulator": {"type": "mppt", "efficiency": 0.9},
        "battery": {"capacity_wh": 50, "initial_soc": 0.5, "charge_efficiency": 0.95, "discharge_efficiency": 0.8}})");
    j["power_system"]["load_w"] = load;
    const Recorder r = run(parse(j));
    const double array = r.states[0].power[0]->power_w;
    ASSERT_GT(array, 50.0);
    const double net = 0.9 * array - load;
    const double rate = (net > 0 ? 0.95 * net : net / 0.8) / (50 * 3600);  // per second
    for (size_t k = 0; k < r.states.size(); ++k) {
      const PowerBudgetStep& b = *r.states[k].power_budget;
      EXPECT_DOUBLE_EQ(b.array_power_w, array);
      const double expected = std::clamp(0.5 + rate * 60.0 * static_cast<double>(k + 1), 0.0, 1.0);
      EXPECT_NEAR(b.soc_end, expected, 1e-12) << "load " << load << " step " << k;
    }
    EXPECT_NEAR(r.states.back().power_budget->soc_end, load < 100 ? 1.0 : 0.0, 1e-12) << load;
  }
}

// Across an eclipse the array gives nothing, so the battery alone carries the load:
// its state of charge drops by load x duration / (discharge_efficiency x capacity).
TEST(EarthRunBattery, AcrossAnEclipseTheStateOfChargeDropsByTheLoadOverTheDischargeEfficiency) {
  const Recorder r = run(parse(orbiting()));
  double drop = 0;
  double dark_s = 0;
  for (const StepState& st : r.states) {
    if (st.body.sunlit_fraction != 0) continue;
    const PowerBudgetStep& b = *st.power_budget;
    EXPECT_EQ(b.array_power_w, 0.0);
    drop += b.soc_begin - b.soc_end;
    dark_s += b.dt_s;
  }
  ASSERT_GT(dark_s, 1200.0);  // a 550 km orbit at the equinox spends ~35 min in the shadow
  EXPECT_NEAR(drop, 2.0 * dark_s / (0.9 * 20 * 3600), 1e-12);
  // The steps hand the state of charge on: each begins where the one before ended.
  for (size_t k = 1; k < r.states.size(); ++k) {
    EXPECT_EQ(r.states[k].power_budget->soc_begin, r.states[k - 1].power_budget->soc_end);
  }
}

// The files: timeseries.csv's new columns only with their keys, power_budget.csv, and a run
// interrupted after its first batch and resumed (the temperatures and the state of charge read
// back from its last rows) that ends with an uninterrupted run's bytes.
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("umbra_earth_run_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

TEST(EarthRunFiles, AnInterruptedRunResumesWithTheCarriedStateToTheSameBytes) {
  json j = orbiting();
  j["duration_s"] = 3 * 5760;  // 289 steps: two batches of run_options' 256
  const Scenario s = parse(j);
  const fs::path whole = scratch("whole"), cut = scratch("cut");
  RunRequest r;
  r.out_dir = whole;
  ASSERT_TRUE(run_to_files(s, r).complete());

  std::atomic<bool> stop{false};
  r.out_dir = cut;
  r.cancel = &stop;
  r.progress = [&](long long done, long long) {
    if (done > 0) stop = true;
  };
  const RunResult first = run_to_files(s, r);
  ASSERT_FALSE(first.complete());
  ASSERT_GT(first.steps_done, 0);
  stop = false;
  r.progress = nullptr;
  r.resume = true;
  const RunResult rest = run_to_files(s, r);
  ASSERT_TRUE(rest.complete());
  EXPECT_EQ(rest.first_step, first.steps_done);
  for (const char* f : {"timeseries.csv", "faces.csv", "power_budget.csv"}) {
    ASSERT_TRUE(fs::exists(whole / f)) << f;
    EXPECT_EQ(slurp(whole / f), slurp(cut / f)) << f;
  }
  const json a = json::parse(slurp(whole / "summary.json")), b = json::parse(slurp(cut / "summary.json"));
  EXPECT_EQ(a["spacecraft"][0]["battery"], b["spacecraft"][0]["battery"]);
  EXPECT_EQ(a["spacecraft"][0]["panels"], b["spacecraft"][0]["panels"]);
  // The columns and the file: the header names them, the summary has the battery's figures.
  const std::string series = slurp(whole / "timeseries.csv");
  const std::string header = series.substr(0, series.find('\n'));
  EXPECT_NE(header.find(",albedo_w_m2,earth_ir_w_m2,temperature_c"), std::string::npos) << header;
  const json& battery = a["spacecraft"][0]["battery"];
  // The eclipses' drop, 2 W x ~35 min / (0.9 x 20 Wh) = 0.065, is the orbit's depth of discharge
  // at least; the lowest state of charge is no higher than the start's.
  EXPECT_GT(battery["max_depth_of_discharge"].get<double>(), 0.05);
  EXPECT_LE(battery["min_soc"].get<double>(), 0.9);
  EXPECT_GE(battery["orbits"].size(), 3u);
  fs::remove_all(whole);
  fs::remove_all(cut);
}

TEST(EarthRunFiles, WithoutTheNewKeysTheFilesHaveNoNewColumnsOrFile) {
  json j = orbiting();
  j.erase("earth_radiation");
  j.erase("power_system");
  j["panels"][0].erase("thermal");
  const fs::path out = scratch("plain");
  RunRequest r;
  r.out_dir = out;
  ASSERT_TRUE(run_to_files(parse(j), r).complete());
  const std::string series = slurp(out / "timeseries.csv");
  const std::string header = series.substr(0, series.find('\n'));
  EXPECT_EQ(header.find("albedo"), std::string::npos);
  EXPECT_EQ(header.find("temperature_c"), std::string::npos);
  EXPECT_FALSE(fs::exists(out / "power_budget.csv"));
  EXPECT_FALSE(json::parse(slurp(out / "summary.json"))["spacecraft"][0].contains("battery"));
  fs::remove_all(out);
}

// A CSV file as its header's names and its rows' fields.
struct Csv {
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> rows;
  size_t column(const std::string& name) const {
    const auto it = std::find(names.begin(), names.end(), name);
    EXPECT_NE(it, names.end()) << name;
    return static_cast<size_t>(it - names.begin());
  }
  double number(size_t row, const std::string& name) const { return std::stod(rows[row][column(name)]); }
};

Csv read_csv(const fs::path& p) {
  std::istringstream in(slurp(p));
  Csv csv;
  std::string line;
  const auto split = [](const std::string& l) {
    std::vector<std::string> fields;
    std::stringstream ls(l);
    for (std::string f; std::getline(ls, f, ',');) fields.push_back(f);
    if (!l.empty() && l.back() == ',') fields.emplace_back();
    return fields;
  };
  if (std::getline(in, line)) csv.names = split(line);
  while (std::getline(in, line)) csv.rows.push_back(split(line));
  return csv;
}

// The wing fixed in the bus's y-z plane (no steering): nothing rises past the bus's +z (nadir)
// face, which then sees the whole Earth; the Earth's infrared only, black optics with an emissivity.
json earth_facing_bus() {
  json j = orbiting();
  j.erase("power_system");
  j["panels"][0].erase("steering");
  j["panels"][0].erase("electrical");
  j["panels"][0].erase("thermal");
  j["panels"][0]["optical"] = {{"specular", 0.0}, {"diffuse", 0.0}};
  j["panels"][0]["optical_back"] = {{"specular", 0.0}, {"diffuse", 0.0}};
  j["body"][0]["optical"] = {{"specular", 0.1}, {"diffuse", 0.2}, {"emissivity", 0.8}};
  j["earth_radiation"].erase("albedo");
  j["srp"] = {{"center_of_mass_m", {0, 0, 0}}, {"mass_kg", 4}};
  j["duration_s"] = 600;
  return j;
}

TEST(EarthRunFiles, FacesAbsorbTheEarthsInfraredWithTheirEmissivityAndSrpHasTheEarthsPush) {
  const Scenario s = parse(earth_facing_bus());
  const fs::path out = scratch("erp");
  RunRequest r;
  r.out_dir = out;
  ASSERT_TRUE(run_to_files(s, r).complete());
  const double ratio = kEarthRadiationRadius_m / 6928137.0;
  const double nadir_ir = 237 * ratio * ratio;  // OLR (R / r)^2 on the nadir face (quadrature exact)

  const Csv faces = read_csv(out / "faces.csv");
  ASSERT_GT(faces.rows.size(), 0u);
  size_t nadir_rows = 0;
  for (size_t k = 0; k < faces.rows.size(); ++k) {
    const std::string& face = faces.rows[k][faces.column("face")];
    const double ir = faces.number(k, "absorbed_earth_ir_w_m2");
    const double albedo = faces.number(k, "absorbed_albedo_w_m2");
    EXPECT_EQ(albedo, 0.0) << "no albedo band";
    EXPECT_GE(ir, 0.0);
    EXPECT_LE(ir, 0.8 * nadir_ir * (1 + 1e-9)) << face;  // no face sees more of the Earth than the nadir one
    if (face.size() >= 2 && face.substr(face.size() - 2) == "+z") {
      ++nadir_rows;
      EXPECT_NEAR(ir, 0.8 * nadir_ir, 1e-6 * nadir_ir) << k;
    }
    if (face.size() >= 2 && face.substr(face.size() - 2) == "-z") {
      EXPECT_LT(ir, 1e-9 * nadir_ir) << k;
    }
  }
  EXPECT_EQ(nadir_rows, 11u);

  // srp.csv: the Earth's push in columns of its own, away from the Earth, in both frames alike;
  // the Sun's columns as a run without the Earth prints them.
  const Csv srp = read_csv(out / "srp.csv");
  ASSERT_EQ(srp.rows.size(), 11u);
  const Csv series = read_csv(out / "timeseries.csv");
  double area = 0.2 * 0.3 * 2;  // the wing's two sides
  area += 2 * (0.1 * 0.1 + 2 * 0.1 * 0.3);
  for (size_t k = 0; k < srp.rows.size(); ++k) {
    const Vec3 body(srp.number(k, "erp_force_body_x_N"), srp.number(k, "erp_force_body_y_N"),
                    srp.number(k, "erp_force_body_z_N"));
    const Vec3 gcrf(srp.number(k, "erp_force_gcrf_x_N"), srp.number(k, "erp_force_gcrf_y_N"),
                    srp.number(k, "erp_force_gcrf_z_N"));
    const Vec3 r_m(series.number(k, "sc_gcrf_x_m"), series.number(k, "sc_gcrf_y_m"), series.number(k, "sc_gcrf_z_m"));
    EXPECT_NEAR(body.norm(), gcrf.norm(), 1e-6 * body.norm()) << k;
    EXPECT_GT(body.norm(), 0.0);
    // At most every surface's whole IR, reflected straight back: 2 E A / c.
    EXPECT_LT(body.norm(), 2 * nadir_ir * area / kSpeedOfLight_mps) << k;
    EXPECT_GT(-body.z(), 0.9 * body.norm()) << k;            // +z is nadir: pushed toward -z
    EXPECT_GT(gcrf.dot(r_m.normalized()), 0.9 * gcrf.norm()) << k;  // away from the Earth
    const Vec3 torque(srp.number(k, "erp_torque_body_x_Nm"), srp.number(k, "erp_torque_body_y_Nm"),
                      srp.number(k, "erp_torque_body_z_Nm"));
    EXPECT_GT(torque.norm(), 0.0) << k;  // the wing off the centre of mass
  }
  json j = earth_facing_bus();
  j.erase("earth_radiation");
  const fs::path plain = scratch("erp_plain");
  r.out_dir = plain;
  ASSERT_TRUE(run_to_files(parse(j), r).complete());
  const Csv sun = read_csv(plain / "srp.csv");
  ASSERT_EQ(sun.rows.size(), srp.rows.size());
  for (size_t k = 0; k < sun.rows.size(); ++k) {
    for (size_t c = 0; c < sun.names.size(); ++c) EXPECT_EQ(srp.rows[k][c], sun.rows[k][c]) << sun.names[c];
  }
  EXPECT_EQ(sun.names, std::vector<std::string>(srp.names.begin(), srp.names.begin() + sun.names.size()));
  EXPECT_EQ(srp.names.size(), sun.names.size() + 12);
  EXPECT_EQ(slurp(plain / "srp.csv").find("erp"), std::string::npos);
  EXPECT_EQ(slurp(plain / "faces.csv").find("absorbed_albedo"), std::string::npos);
  fs::remove_all(out);
  fs::remove_all(plain);
}

}  // namespace
}  // namespace umbra
