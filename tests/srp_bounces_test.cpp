// Multiple reflections and thermal re-emission through the scenario (issue 29): the keys refused
// with their key path, the dihedral retro-reflector through both solvers, the flat plate's instant
// re-emission, energy conserved at every step of a run, and the second bounce's share on the dish
// example.
#include "umbra/model/error.hpp"
#include "umbra/model/srp.hpp"
#include "umbra/model/text_file.hpp"
#include "umbra/scenario/run.hpp"
#include "umbra/scenario/spacecraft_srp.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "support/input_error.hpp"
#include "support/scenario_json.hpp"
#include "support/srp_scenes.hpp"

namespace umbra {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Two perpendicular L x L mirrors meeting along z (normals +x and +y), the Sun along (1, 1, 0).
json dihedral(double side, int bounces) {
  json j = json::parse(R"({
    "name": "dihedral",
    "sun": {"model": "fixed", "direction_body": [1, 1, 0]},
    "body": [],
    "panels": [
      {"name": "a", "origin_m": [0, 0, 0], "u": [0, 1, 0], "v": [0, 0, 1], "length_m": 1, "width_m": 1,
       "cells": [8, 8], "optical": {"specular": 1, "diffuse": 0}, "optical_back": {"specular": 0, "diffuse": 0}},
      {"name": "b", "origin_m": [0, 0, 0], "u": [0, 0, 1], "v": [1, 0, 0], "length_m": 1, "width_m": 1,
       "cells": [8, 8], "optical": {"specular": 1, "diffuse": 0}, "optical_back": {"specular": 0, "diffuse": 0}}
    ],
    "srp": {"center_of_mass_m": [0, 0, 0]}
  })");
  for (auto& p : j["panels"]) p["length_m"] = p["width_m"] = side;
  j["srp"]["bounces"] = bounces;
  return j;
}

Scenario parse(const json& j) { return test::parse_scenario_json(j, "srp.json"); }

TEST(SrpBouncesScenario, RefusesBadKeysWithTheKeyPath) {
  const std::vector<test::BadKey> cases = {
      {"no bounce", [](json& j) { j["srp"]["bounces"] = 0; }, "srp.bounces", "1 ... 8"},
      {"too many", [](json& j) { j["srp"]["bounces"] = 9; }, "srp.bounces", "1 ... 8"},
      {"not a whole number", [](json& j) { j["srp"]["bounces"] = 2.5; }, "srp.bounces", "integer"},
      {"an unknown re-emission", [](json& j) { j["srp"]["reemission"] = "later"; }, "srp.reemission", "instant"},
      {"an emissivity above 1", [](json& j) { j["panels"][0]["optical"]["emissivity"] = 1.2; },
       "panels[0].optical.emissivity", "[0, 1]"},
      {"instant without the panels' emissivities", [](json& j) { j["srp"]["reemission"] = "instant"; },
       "srp.reemission", "emissivity"},
      {"instant with a black body on neither side",
       [](json& j) {
         j["srp"]["reemission"] = "instant";
         for (auto& p : j["panels"]) p["optical"]["emissivity"] = p["optical_back"]["emissivity"] = 0.0;
       },
       "srp.reemission", "positive emissivity"},
  };
  test::expect_each_key_refused(cases, dihedral(1.0, 2), parse);
}

TEST(SrpBouncesScenario, DihedralRetroReflectorThroughBothSolvers) {
  // -2 sqrt(2) P L^2 s with bounces >= 2, twice the one-bounce -sqrt(2) P L^2 s (the derivation
  // is in reflection_test.cpp). The projection's lit areas are exact and every path is: 1e-9.
  // The rays' lit areas are sampled: within 0.5 %.
  const double side = 1.2;
  const Vec3 s = Vec3(1.0, 1.0, 0.0).normalized();
  for (SolverMethod method : {SolverMethod::projection, SolverMethod::raytrace}) {
    const double tol = method == SolverMethod::projection ? 1e-9 : 5e-3;
    const StepSrp one = test::snapshot_srp(parse(dihedral(side, 1)), method);
    const double p = one.pressure_pa;
    const Vec3 want_one = -std::sqrt(2.0) * p * side * side * s;
    EXPECT_LE((one.body.total.force_N - want_one).norm(), tol * want_one.norm()) << to_string(method);
    for (int bounces : {2, 4}) {
      const StepSrp two = test::snapshot_srp(parse(dihedral(side, bounces)), method);
      EXPECT_LE((two.body.total.force_N - 2.0 * want_one).norm(), 2.0 * tol * want_one.norm())
          << to_string(method) << " bounces " << bounces << ": " << two.body.total.force_N.transpose();
      // All of the light leaves again: incident = escaped.
      EXPECT_NEAR(two.body.energy.escaped_w, two.body.energy.incident_w, 1e-12 * two.body.energy.incident_w);
    }
  }
}

TEST(SrpBouncesScenario, StepSrpRefusesAStepWithoutItsReflections) {
  const Scenario s = parse(dihedral(1.0, 3));
  InstantRequest request;
  request.faces = true;
  Instant instant = solve_instant(s, request);
  ASSERT_TRUE(instant.state.reflections.has_value());
  instant.state.reflections.reset();
  EXPECT_THROW(step_srp(s, s.spacecraft[0], make_receivers(s.spacecraft[0].spacecraft), instant.state,
                        instant.illumination),
               InternalError);
}

// A black 2 m x 1 m panel facing the Sun, re-emitting instantly by its sides' emissivities.
json black_panel(double eps_front, double eps_back) {
  json j = json::parse(R"({
    "name": "black-panel",
    "sun": {"model": "fixed", "direction_body": [0, 0, 1]},
    "body": [],
    "panels": [{"name": "p", "origin_m": [-1, -0.5, 0], "u": [1, 0, 0], "v": [0, 1, 0], "length_m": 2, "width_m": 1,
                "cells": [4, 2], "optical": {"specular": 0, "diffuse": 0}, "optical_back": {"specular": 0, "diffuse": 0}}],
    "srp": {"center_of_mass_m": [0, 0, 0], "reemission": "instant"}
  })");
  j["panels"][0]["optical"]["emissivity"] = eps_front;
  j["panels"][0]["optical_back"]["emissivity"] = eps_back;
  return j;
}

TEST(SrpBouncesScenario, FlatPlateInstantReemission) {
  // Front only: F = -P A (1 + 2/3) n; both sides equally: -P A n.
  for (SolverMethod method : {SolverMethod::projection, SolverMethod::raytrace}) {
    const StepSrp front = test::snapshot_srp(parse(black_panel(0.9, 0.0)), method);
    const double pa = front.pressure_pa * 2.0;
    EXPECT_NEAR(front.body.total.force_N.z(), -pa * (1.0 + 2.0 / 3.0), 1e-12 * pa) << to_string(method);
    EXPECT_NEAR(front.body.reemission.force_N.z(), -pa * 2.0 / 3.0, 1e-12 * pa);
    EXPECT_LT(front.body.total.torque_Nm.norm(), 1e-12 * pa);
    const StepSrp both = test::snapshot_srp(parse(black_panel(0.7, 0.7)), method);
    EXPECT_NEAR(both.body.total.force_N.z(), -pa, 1e-12 * pa);
    EXPECT_NEAR(both.body.reemission.force_N.norm(), 0.0, 1e-12 * pa);
  }
}

// Collects every step's SRP of a run and checks its energy balance.
class EnergySink final : public StepSink {
 public:
  explicit EnergySink(const Scenario& s) : s_(s), receivers_(make_receivers(s.spacecraft[0].spacecraft)) {}
  void write(size_t sc, const StepState& state, const Illumination& result) override {
    const auto srp = step_srp(s_, s_.spacecraft[sc], receivers_, state, result);
    ASSERT_TRUE(srp.has_value());
    const SrpEnergy& e = srp->body.energy;
    EXPECT_NEAR(e.absorbed_w + e.escaped_w, e.incident_w, 1e-12 * std::max(1.0, e.incident_w)) << state.index;
    if (state.reflections) {
      const ReflectedSrp& r = *state.reflections;
      EXPECT_NEAR(r.absorbed_w + r.escaped_w, r.reflected_w, 1e-12 * std::max(1.0, r.reflected_w));
      second_bounce_ += (srp->body.total.force_N - first_bounce(state, result)).norm();
      rays_ += r.rays;
    }
    total_ += srp->body.total.force_N.norm();
    ++steps_;
  }
  Vec3 first_bounce(const StepState& state, const Illumination& result) const {
    SpacecraftSrp one;
    spacecraft_srp(receivers_, result, state.body.sun_body, solar_flux_w_m2(state) / kSpeedOfLight_m_s,
                   s_.spacecraft[0].spacecraft.srp->center_of_mass_m, one);
    return one.total.force_N;
  }
  const Scenario& s_;
  std::vector<Receiver> receivers_;
  long long steps_ = 0;
  long long rays_ = 0;
  double total_ = 0.0;
  double second_bounce_ = 0.0;
};

Scenario dish_example(int bounces, long long steps) {
  json j = json::parse(read_input_file(fs::path(UMBRA_SOURCE_DIR) / "examples" / "dish_srp.json", "scenario"));
  j["srp"]["bounces"] = bounces;
  j["duration_s"] = static_cast<double>(steps - 1) * j["step_s"].get<double>();
  return parse_scenario(j.dump(), "dish_srp.json", fs::path(UMBRA_SOURCE_DIR) / "examples");
}

TEST(SrpBouncesScenario, EnergyIsConservedAtEveryStepOfARun) {
  for (SolverMethod method : {SolverMethod::projection, SolverMethod::raytrace}) {
    const Scenario s = dish_example(3, 40);
    EnergySink sink(s);
    RunOptions options = run_options(s);
    run_simulation(s, solver_factory(s, method), sink, options);
    EXPECT_EQ(sink.steps_, 40);
    EXPECT_GT(sink.rays_, 0);
    // The dish's inside and the wing's light on the bus: the reflections add something.
    EXPECT_GT(sink.second_bounce_, 0.0);
    RecordProperty(std::string("second_bounce_share_") + std::string(to_string(method)),
                   std::to_string(sink.second_bounce_ / sink.total_));
  }
}

}  // namespace
}  // namespace umbra
