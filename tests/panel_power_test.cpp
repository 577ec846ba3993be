// The electrical side of a solved step (panel_power.hpp), one home for the run and the snapshot:
// a snapshot at a run's step gives that step's irradiance and power, bit for bit; a thermal
// panel's snapshot sits at its plate's equilibrium, the fixed point of its energy balance with its
// electrical power taken out, which a long run under the same light reaches.
#include "umbra/scenario/panel_power.hpp"

#include "umbra/flight/power.hpp"
#include "umbra/flight/thermal.hpp"
#include "umbra/model/constants.hpp"
#include "umbra/scenario/run.hpp"
#include "umbra/scenario/solver_factory.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "support/scenario_json.hpp"

namespace umbra {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kExamples = fs::path(UMBRA_SOURCE_DIR) / "examples";

json example(const std::string& name) {
  std::ifstream in(kExamples / name);
  std::stringstream text;
  text << in.rdbuf();
  return json::parse(text.str());
}

Scenario parse(const json& j) { return parse_scenario(j.dump(), "power.json", kExamples); }

struct Recorder : StepSink {
  std::vector<StepState> states;
  void write(size_t sc, const StepState& state, const Illumination&) override {
    if (sc == 0) states.push_back(state);
  }
};

Recorder run(const Scenario& s, SolverMethod method) {
  Recorder r;
  run_simulation(s, solver_factory(s, method), r, run_options(s));
  return r;
}

TEST(PanelPower, TheIrradianceIsTheFluxOnThePlaneInTheEarthsShadow) {
  StepState st;
  st.sun_distance_m = 2 * kAstronomicalUnit_m;
  st.body.sunlit_fraction = 0.5;
  PanelIllumination p;
  p.incidence_rad = std::acos(0.6);
  EXPECT_NEAR(panel_irradiance_w_m2(st, p), kSolarFluxAt1Au_W_m2 / 4 * 0.6 * 0.5, 1e-12);
  p.incidence_rad = 2.0;  // the Sun behind the panel
  EXPECT_EQ(panel_irradiance_w_m2(st, p), 0.0);
}

// The paper's wings with cells and bypass diodes over 100 minutes: sunlit, shadowed by the bus,
// and in eclipse. The snapshot of each step is the run's step.
TEST(PanelPower, ASnapshotAtAStepHasTheRunsPowerThere) {
  json j = example("paper_single_axis_power.json");
  j["duration_s"] = 6000;
  const Scenario s = parse(j);
  for (const SolverMethod method : {SolverMethod::projection, SolverMethod::raytrace}) {
    const Recorder r = run(s, method);
    ASSERT_EQ(r.states.size(), 101u);
    int mismatched = 0, dark = 0;
    for (long long k = 0; k < 101; k += 4) {
      InstantRequest request;
      request.step = k;
      request.method = method;
      request.cells = (k % 8) == 0;  // the power takes the cells whether or not they are asked for
      const Instant snap = solve_instant(s, request);
      const StepState& step = r.states[static_cast<size_t>(k)];
      ASSERT_EQ(snap.state.power.size(), 2u);
      for (size_t i = 0; i < 2; ++i) {
        ASSERT_TRUE(snap.state.power[i] && snap.state.power_ideal[i]) << "step " << k;
        EXPECT_EQ(snap.state.power[i]->power_w, step.power[i]->power_w) << to_string(method) << " step " << k;
        EXPECT_EQ(snap.state.power_ideal[i]->power_w, step.power_ideal[i]->power_w) << "step " << k;
        EXPECT_EQ(snap.illumination.panels[i].cell_lit_fraction.empty(), !request.cells);
        mismatched += snap.state.power[i]->power_w < snap.state.power_ideal[i]->power_w - 1e-9;
        dark += snap.state.power[i]->power_w == 0;
      }
      EXPECT_TRUE(snap.state.temperature_c.empty() || !snap.state.temperature_c[0]);
    }
    // The steps checked cover the cases: some in partial shadow (mismatch), some dark.
    EXPECT_GT(mismatched, 0) << to_string(method);
    EXPECT_GT(dark, 0) << to_string(method);
  }
}

TEST(PanelPower, TheServicesSolverGivesTheSamePower) {
  json j = example("paper_single_axis_power.json");
  j["duration_s"] = 600;
  const auto s = std::make_shared<const Scenario>(parse(j));
  const InstantSolver pool(s);
  InstantRequest request;
  request.step = 5;
  request.cells = false;
  const Instant a = pool.solve(request);
  const Instant b = solve_instant(*s, request);
  ASSERT_TRUE(a.state.power[0]);
  EXPECT_GT(a.state.power[0]->power_w, 0);
  EXPECT_EQ(a.state.power[0]->power_w, b.state.power[0]->power_w);
  EXPECT_TRUE(a.illumination.panels[0].cell_lit_fraction.empty());
}

// (Q / (sigma (e_f + e_b)))^(1/4) with Q = a_f S - P / A.
double equilibrium_k(double electrical_w_m2) {
  return std::pow((0.9 * kSolarFluxAt1Au_W_m2 - electrical_w_m2) / (kStefanBoltzmann_W_m2_K4 * (0.85 + 0.75)), 0.25);
}

TEST(PanelPower, AThermalPlateWithoutCellsIsAtItsRadiativeEquilibrium) {
  const Scenario s = parse(test::sun_facing_thermal_plate());
  const Instant snap = solve_instant(s, InstantRequest{});
  ASSERT_TRUE(snap.state.temperature_c.at(0));
  EXPECT_NEAR(*snap.state.temperature_c[0] + kZeroCelsius_K, equilibrium_k(0), 1e-9 * equilibrium_k(0));
  EXPECT_FALSE(snap.state.power.at(0));
}

TEST(PanelPower, AThermalPanelsSnapshotIsTheFixedPointOfItsBalanceAndWhereALongRunSettles) {
  const Scenario s = parse(test::sun_facing_thermal_plate(true));
  const Instant snap = solve_instant(s, InstantRequest{});
  ASSERT_TRUE(snap.state.temperature_c.at(0));
  ASSERT_TRUE(snap.state.power.at(0));
  const double t_c = *snap.state.temperature_c[0];
  const double p_w = snap.state.power[0]->power_w;
  EXPECT_GT(p_w, 100);  // ~1361 W on 1 m^2 of cells
  // The fixed point: the plate radiates what it absorbs less the power its cells deliver at that
  // temperature, and that power is the cell model's at it.
  EXPECT_NEAR(t_c + kZeroCelsius_K, equilibrium_k(p_w), 1e-5);
  EXPECT_LT(t_c + kZeroCelsius_K, equilibrium_k(0) - 5);  // the cells' power is taken out
  PanelElectrical at = *s.spacecraft[0].electrical_of(0);
  at.temperature_c = t_c;
  const Panel& panel = s.spacecraft[0].spacecraft.panels[0];
  EXPECT_DOUBLE_EQ(p_w, panel_power(at, panel, snap.illumination.panels[0], kSolarFluxAt1Au_W_m2).power_w);
  // A run under the same light from -40 C: two hours are about a hundred time constants.
  const Recorder r = run(s, SolverMethod::projection);
  EXPECT_NEAR(*r.states.back().temperature_c[0], t_c, 1e-4);
  EXPECT_NEAR(r.states.back().power[0]->power_w, p_w, 1e-6 * p_w);
}

TEST(PanelPower, AThermalPanelWithTheSunBehindItDeliversNothing) {
  json j = test::sun_facing_thermal_plate(true);
  j["sun"]["direction_body"] = {0, 0, -1};
  const Scenario s = parse(j);
  const Instant snap = solve_instant(s, InstantRequest{});
  ASSERT_TRUE(snap.state.power.at(0));
  EXPECT_EQ(snap.state.power[0]->power_w, 0.0);
  // The back's absorptance alone warms it: (a_b S / (sigma (e_f + e_b)))^(1/4).
  const double back_k = std::pow(0.2 * kSolarFluxAt1Au_W_m2 / (kStefanBoltzmann_W_m2_K4 * 1.6), 0.25);
  EXPECT_NEAR(*snap.state.temperature_c.at(0) + kZeroCelsius_K, back_k, 1e-9 * back_k);
}

}  // namespace
}  // namespace umbra
