// Receivers and SRP through the scenario and the run (issue 18): the keys refused with their key
// path, a cube whose top is half shaded by a plate with the force and torque worked out by hand in
// srp.csv and faces.csv for both solvers, the accumulated momentum of summary.json against the
// trapezoid rule over srp.csv, and the Earth's penumbra scaling every lit area.
#include "umbra/flight/power.hpp"
#include "umbra/model/srp.hpp"
#include "umbra/scenario/run.hpp"
#include "umbra/scenario/simulation.hpp"
#include "umbra/scenario/solver_factory.hpp"
#include "umbra/scenario/spacecraft_srp.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "support/input_error.hpp"
#include "support/scenario_json.hpp"

namespace umbra {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A unit cube at the origin; a plate 1 m up over its -x half (x in [-0.5, 0], wider than the cube
// in y), wound up; a 1 x 1 panel far off facing the Sun. The Sun straight down the cube's +z.
json half_shaded_cube() {
  return json::parse(R"({
    "name": "half-shaded",
    "sun": {"model": "fixed", "direction_body": [0, 0, 1]},
    "body": [
      {"type": "box", "name": "bus", "size_m": [1, 1, 1], "optical": {"specular": 0.2, "diffuse": 0.3}},
      {"type": "triangles", "name": "plate",
       "vertices_m": [[-0.5, -0.6, 1], [0, -0.6, 1], [0, 0.6, 1], [-0.5, 0.6, 1]], "faces": [[0, 1, 2], [0, 2, 3]],
       "optical": {"specular": 0.0, "diffuse": 0.0}}
    ],
    "panels": [{"name": "wing", "origin_m": [10, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0], "length_m": 1, "width_m": 1,
                "cells": [4, 4], "optical": {"specular": 0.1, "diffuse": 0.1},
                "optical_back": {"specular": 0.0, "diffuse": 0.5}}],
    "srp": {"center_of_mass_m": [0, 0, 0], "mass_kg": 100}
  })");
}

Scenario parse(const json& j) { return parse_scenario(j.dump(), "srp.json", fs::path(".")); }

TEST(SrpScenario, RefusesBadOpticsAndSrpWithTheKeyPath) {
  const std::vector<test::BadKey> cases = {
      {"specular above 1", [](json& j) { j["body"][0]["optical"]["specular"] = 1.2; }, "body[0].optical.specular",
       "[0, 1]"},
      {"negative diffuse on a panel's back", [](json& j) { j["panels"][0]["optical_back"]["diffuse"] = -0.1; },
       "panels[0].optical_back.diffuse", "[0, 1]"},
      {"sum above 1",
       [](json& j) {
         j["body"][0]["optical"] = {{"specular", 0.7}, {"diffuse", 0.4}};
       },
       "body[0].optical", "exceeds 1"},
      {"a missing coefficient", [](json& j) { j["body"][0]["optical"].erase("diffuse"); },
       "body[0].optical.diffuse", "missing"},
      {"optical not an object", [](json& j) { j["body"][1]["optical"] = 0.5; }, "body[1].optical", "specular"},
      {"a stray key", [](json& j) { j["body"][1]["optical"]["absorbed"] = 0.5; }, "body[1].optical.absorbed",
       "unknown key"},
      {"srp without a centre of mass", [](json& j) { j["srp"].erase("center_of_mass_m"); }, "srp.center_of_mass_m",
       "missing"},
      {"srp with a body part without optics", [](json& j) { j["body"][1].erase("optical"); }, "srp", "plate"},
      {"srp with a panel without its back's optics", [](json& j) { j["panels"][0].erase("optical_back"); }, "srp",
       "optical_back"},
      {"a negative mass", [](json& j) { j["srp"]["mass_kg"] = -1; }, "srp.mass_kg", "positive"},
      {"two_sided not a boolean", [](json& j) { j["body"][1]["two_sided"] = "yes"; }, "body[1].two_sided",
       "true or false"},
      {"a zero face density", [](json& j) { j["solver"] = {{"face_samples_per_m2", 0}}; },
       "solver.face_samples_per_m2", "positive"},
      {"a face density past 1 mm", [](json& j) { j["solver"] = {{"face_samples_per_m2", 1e7}}; },
       "solver.face_samples_per_m2", "must not exceed"},
  };
  test::expect_each_key_refused(cases, half_shaded_cube(), [](const json& j) { return parse(j); }, "srp.json");
  EXPECT_NO_THROW(parse(half_shaded_cube()));
}

TEST(SrpScenario, ACurvedPartWithSrpIsNamedInAWarning) {
  json j = half_shaded_cube();
  // 100 facets of distinct normals: a fan (a cone's side) is no receiver.
  json vertices = json::array({{0, 0, 3}}), faces = json::array();
  for (int k = 0; k < 100; ++k) {
    const double a = 2 * std::acos(-1.0) * k / 100;
    vertices.push_back({3 + std::cos(a), std::sin(a), 2});
    faces.push_back({0, 1 + k, 1 + (k + 1) % 100});
  }
  j["body"].push_back({{"type", "triangles"}, {"name", "cone"}, {"vertices_m", vertices}, {"faces", faces},
                       {"optical", {{"specular", 0.1}, {"diffuse", 0.1}}}});
  const Scenario s = parse(j);
  ASSERT_FALSE(s.warnings.empty());
  EXPECT_NE(s.warnings.back().find("'cone'"), std::string::npos) << s.warnings.back();
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::vector<std::vector<std::string>> csv(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(slurp(p));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::string field;
    std::istringstream ls(line);
    while (std::getline(ls, field, ',')) f.push_back(field);
    if (!line.empty() && line.back() == ',') f.emplace_back();
    rows.push_back(f);
  }
  return rows;
}

fs::path run(const Scenario& s, SolverMethod method, const std::string& tag) {
  const fs::path dir = fs::temp_directory_path() / ("umbra_srp_run_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  RunRequest request;
  request.method = method;
  request.out_dir = dir;
  EXPECT_TRUE(run_to_files(s, request).complete());
  return dir;
}

TEST(SrpRun, HalfShadedCubeForceAndTorqueByHand) {
  const Scenario s = parse(half_shaded_cube());
  const double p = kSolarFluxAt1Au_W_m2 / kSpeedOfLight_m_s;
  // Sun = n = +z, cos = 1: F_z = -P A (1 - rs + 2 rs + 2 rd / 3) on each lit receiver.
  const auto fz = [&](double area, double rs, double rd) { return -p * area * (1 + rs + 2 * rd / 3); };
  const double f_top = fz(0.5, 0.2, 0.3);    // bus:+z, lit over x in [0, 0.5], centroid (0.25, 0, 0.5)
  const double f_plate = fz(0.6, 0.0, 0.0);  // plate:+z, 0.5 x 1.2, centroid (-0.25, 0, 1)
  const double f_wing = fz(1.0, 0.1, 0.1);   // wing:front, centroid (10.5, 0.5, 0)
  const Vec3 force(0, 0, f_top + f_plate + f_wing);
  // Torque r x F for F along z: (r_y F, -r_x F, 0).
  const Vec3 torque(0.5 * f_wing, -(0.25 * f_top - 0.25 * f_plate + 10.5 * f_wing), 0.0);

  for (const SolverMethod method : {SolverMethod::projection, SolverMethod::raytrace}) {
    const bool exact = method == SolverMethod::projection;
    const fs::path dir = run(s, method, std::string(to_string(method)));
    const auto srp = csv(dir / "srp.csv");
    ASSERT_EQ(srp.size(), 2u);
    ASSERT_EQ(srp[1].size(), 18u);
    // Printed to 9 significant digits; the rays' bound on the top face's 0.5 m^2 at 400 samples per
    // m^2 is loose, so they are held to the exact force within their own sampling error only.
    const double rel = exact ? 1e-8 : 2e-2;
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(std::stod(srp[1][3 + k]), force[k], rel * force.norm()) << to_string(method) << " force " << k;
      EXPECT_NEAR(std::stod(srp[1][6 + k]), torque[k], rel * torque.norm()) << to_string(method) << " torque " << k;
    }
    // A fixed Sun has no inertial frame: the GCRF fields and the acceleration stay empty.
    for (int k = 9; k < 18; ++k) EXPECT_EQ(srp[1][k], "") << k;
    const auto faces = csv(dir / "faces.csv");
    bool saw_top = false;
    for (const auto& row : faces) {
      if (row.size() < 9 || row[3] != "bus:+z") continue;
      saw_top = true;
      EXPECT_NEAR(std::stod(row[6]), 0.5, exact ? 1e-9 : 0.05);
      EXPECT_NEAR(std::stod(row[8]), 0.5 * kSolarFluxAt1Au_W_m2 * 0.5, exact ? 1e-6 : 0.05 * kSolarFluxAt1Au_W_m2);
    }
    EXPECT_TRUE(saw_top);
    const json summary = json::parse(slurp(dir / "summary.json"));
    const json& srp_summary = summary["spacecraft"][0]["srp"];
    EXPECT_NEAR(srp_summary["peak_torque_Nm"].get<double>(), torque.norm(), rel * torque.norm());
    EXPECT_TRUE(srp_summary["momentum"].is_null());
    fs::remove_all(dir);
  }
}

TEST(SrpRun, TheMomentumIsTheTrapezoidIntegralOfTheGcrfTorque) {
  json j = half_shaded_cube();
  j["sun"] = {{"model", "precise"}};
  j["epoch"] = "2026-03-20T00:00:00Z";
  j["duration_s"] = 3000;
  j["step_s"] = 60;
  j["eclipse"] = {{"model", "conical"}};
  j["orbit"] = {{"type", "keplerian"}, {"a_m", 7.0e6}, {"e", 0.001}, {"i_deg", 97.8}, {"raan_deg", 10},
                {"argp_deg", 0}, {"ta_deg", 0}};
  const Scenario s = parse(j);
  const fs::path dir = run(s, SolverMethod::projection, "momentum");
  const auto srp = csv(dir / "srp.csv");
  ASSERT_EQ(srp.size(), 52u);
  Vec3 h = Vec3::Zero();
  double peak = 0;
  for (size_t r = 1; r < srp.size(); ++r) {
    const double w = (r == 1 || r + 1 == srp.size()) ? 30.0 : 60.0;
    Vec3 t, tb;
    for (int k = 0; k < 3; ++k) {
      t[k] = std::stod(srp[r][12 + k]);
      tb[k] = std::stod(srp[r][6 + k]);
    }
    // The GCRF torque is the body torque turned: the same length.
    EXPECT_NEAR(t.norm(), tb.norm(), 1e-8 * tb.norm() + 1e-30);
    // With a mass the acceleration is F / m.
    EXPECT_NEAR(std::stod(srp[r][15]), std::stod(srp[r][9]) / 100.0, 1e-8 * std::fabs(std::stod(srp[r][9])) + 1e-30);
    h += w * t;
    peak = std::max(peak, tb.norm());
  }
  const json summary = json::parse(slurp(dir / "summary.json"));
  const json& m = summary["spacecraft"][0]["srp"]["momentum"];
  ASSERT_TRUE(m.is_object());
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(m["gcrf_Nms"][k].get<double>(), h[k], 1e-12 * h.norm() + 1e-30);
  EXPECT_NEAR(m["magnitude_Nms"].get<double>(), h.norm(), 1e-12 * h.norm());
  EXPECT_DOUBLE_EQ(summary["spacecraft"][0]["srp"]["peak_torque_Nm"].get<double>(), peak);
  EXPECT_GT(h.norm(), 0.0);
  fs::remove_all(dir);
}

TEST(SrpRun, TheEarthsPenumbraScalesEveryLitAreaAndSoTheForce) {
  const Scenario s = parse(half_shaded_cube());
  const Spacecraft& craft = s.spacecraft[0].spacecraft;
  for (const SolverMethod method : {SolverMethod::projection, SolverMethod::raytrace}) {
    auto solver = make_solver(method, s, craft);
    BodyFrameState state;
    state.sun_body = Vec3(0.1, 0.2, 1.0);
    const Illumination full = solver->solve(state, SolveOptions{false, true});
    state.sunlit_fraction = 0.3;
    const Illumination part = solver->solve(state, SolveOptions{false, true});
    ASSERT_EQ(full.faces.size(), part.faces.size());
    for (size_t r = 0; r < full.faces.size(); ++r) {
      EXPECT_NEAR(part.faces[r].lit_area_m2, 0.3 * full.faces[r].lit_area_m2, 1e-15) << full.faces[r].name;
      EXPECT_EQ(part.faces[r].lit_centroid_m, full.faces[r].lit_centroid_m) << full.faces[r].name;
    }
    SpacecraftSrp a, b;
    spacecraft_srp(solver->receivers(), full, state.sun_body, 4.5e-6, Vec3::Zero(), a);
    spacecraft_srp(solver->receivers(), part, state.sun_body, 4.5e-6, Vec3::Zero(), b);
    EXPECT_NEAR((b.total.force_N - 0.3 * a.total.force_N).norm(), 0.0, 1e-15 * a.total.force_N.norm());
    EXPECT_NEAR((b.total.torque_Nm - 0.3 * a.total.torque_Nm).norm(), 0.0, 1e-15 * a.total.torque_Nm.norm());
  }
}

TEST(SrpRun, TheEarthsRadiationPressureIsAPartOfItsOwn) {
  // One Earth direction along -x (toward the Earth) of 100 W/m^2 albedo and 50 W/m^2 IR reaches
  // only the bus's -x face (area 1, rs 0.2, rd 0.3) head-on, unshadowed: the force is
  // (w A / c) [-(1 - rs) d - (2 rs + 2 rd / 3) n] with d = n = -x, i.e. 150 / c (0.8 + 0.4 + 0.2)
  // along +x, through the face's centre (-0.5, 0, 0): no torque about the origin.
  const Scenario s = parse(half_shaded_cube());
  const SpacecraftConfig& config = s.spacecraft[0];
  SpacecraftTimeline timeline(s, 0);
  StepState st = timeline.state_toward(Vec3::UnitZ());
  for (const SolverMethod method : {SolverMethod::projection, SolverMethod::raytrace}) {
    auto solver = make_solver(method, s, config.spacecraft);
    st.body.earth = {};
    const Illumination sun_only = solver->solve(st.body, SolveOptions{false, true});
    const std::optional<StepSrp> without = step_srp(s, config, solver->receivers(), st, sun_only);
    st.body.earth = DirectionalSource::parallel(-Vec3::UnitX(), BandIrradiance{100.0, 50.0});
    const Illumination lit = solver->solve(st.body, SolveOptions{false, true});
    const std::optional<StepSrp> with = step_srp(s, config, solver->receivers(), st, lit);
    ASSERT_TRUE(without && with);
    EXPECT_EQ(without->erp.total.force_N, Vec3::Zero());
    EXPECT_EQ(with->body.total.force_N, without->body.total.force_N);  // the Sun's part untouched
    const double expected = 150.0 / kSpeedOfLight_m_s * (0.8 + 0.4 + 0.2);
    EXPECT_NEAR((with->erp.total.force_N - expected * Vec3::UnitX()).norm(), 0.0, 1e-12 * expected);
    EXPECT_NEAR(with->erp.total.torque_Nm.norm(), 0.0, 1e-12 * expected);
    EXPECT_NEAR((with->erp_force_gcrf_N - st.q_body_gcrf.conjugate() * with->erp.total.force_N).norm(), 0.0, 1e-20);
  }
}

}  // namespace
}  // namespace umbra
