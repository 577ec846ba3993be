#include "umbra/model/illumination.hpp"
#include "umbra/scenario/scenario.hpp"
#include "umbra/tools/cli.hpp"
#include "support/cli_runner.hpp"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <map>
#include <vector>
#include <algorithm>
#include <sstream>

#include "support/compare.hpp"

namespace umbra {
namespace {

using nlohmann::json;

using test::cli;
using test::CliResult;

class Cli : public ::testing::Test {
 protected:
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("umbra_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  void SetUp() override {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir / name, std::ios::binary) << text;
    return (dir / name).string();
  }
};

const std::string kFixedSun = std::string(UMBRA_TEST_DATA_DIR) + "/fixed_sun_smallsat.json";

// tests/data/fixed_sun_smallsat.json, derived by hand: the +y wing lies in the plane x = 0 for y in [0.55, 2.55],
// z in [-0.5, 0.5]; the bus is the box |x| <= 0.5, |y| <= 0.5, |z| <= 0.75; the Sun direction is
// (0.6, -0.7, 0.2) (unnormalised). A ray (0, y, z) + t (0.6, -0.7, 0.2) stays inside the bus's x
// slab for t <= 5/6 and enters its y slab for t >= (y - 0.5)/0.7; z + 0.2 t never leaves
// [-0.75, 0.75]. So the ray is blocked exactly when y <= 0.5 + 0.7 * 5/6: the shadow is the strip
// s = y - 0.55 in [0, 0.53333...] over the full width, 0.53333 m^2 of 2 m^2: lit fraction 11/15.
// The -y wing sends its rays away from the bus and is fully lit.
constexpr double kDefaultWingPyLit = 11.0 / 15.0;

TEST_F(Cli, SnapshotOfTheFixedSunScenarioMatchesTheHandDerivedShadow) {
  const CliResult r = cli({"snapshot", kFixedSun});
  ASSERT_EQ(r.status, kExitOk) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["panels"].size(), 2u);
  const json& py = j["panels"][0];
  EXPECT_EQ(py["name"], "wing_py");
  // The boundary is one straight segment across the width: bound from core's raster bound.
  const Scenario s = load_scenario(kFixedSun);
  const double bound =
      raster_lit_fraction_bound(s.spacecraft[0].spacecraft.panels[0], 1, {{Vec2(0.53333, 0), Vec2(0.53333, 1)}});
  EXPECT_NEAR(py["lit_fraction"].get<double>(), kDefaultWingPyLit, bound);
  EXPECT_DOUBLE_EQ(py["area_m2"].get<double>(), 2.0);
  EXPECT_NEAR(py["lit_area_m2"].get<double>() + py["shadow_area_m2"].get<double>(), 2.0, 1e-12);
  const double cos_incidence = 0.6 / std::sqrt(0.36 + 0.49 + 0.04);
  EXPECT_NEAR(py["incidence_deg"].get<double>(), std::acos(cos_incidence) * 180 / M_PI, 1e-9);
  EXPECT_DOUBLE_EQ(j["panels"][1]["lit_fraction"].get<double>(), 1.0);
  EXPECT_FALSE(py.contains("cell_lit_fraction"));
}

// tests/data/l_plate_triangles.json: a non-convex, open `triangles` body (an L-shaped plate of
// four triangles, fanned from its reflex corner, one of them wound the other way) 1 m above a
// 2 m x 1 m panel. The L is the rectangle [0.2, 1.2] x [0.2, 0.8] less [0.7, 1.2] x [0.5, 0.8]:
// 0.6 - 0.15 = 0.45 m^2. Sun along the normal: the shadow is the L itself, lit 1 - 0.45/2 =
// 0.775. Sun along (0.3, 0, 1): the shadow moves by -0.3 m in x and loses the strip x in
// [-0.1, 0] of the L's 0.6 m tall bar: 0.45 - 0.06 = 0.39 m^2, lit 0.805.
TEST_F(Cli, NonConvexTrianglesBodyWithinTheBoundForBothMethods) {
  const std::string base = std::string(UMBRA_TEST_DATA_DIR) + "/l_plate_triangles.json";
  json scenario = json::parse(std::ifstream(base));
  const Scenario s = load_scenario(base);
  const Panel& panel = s.spacecraft[0].spacecraft.panels[0];
  struct Case {
    Vec3 sun;
    double shift;
    double exact_lit;
  };
  for (const Case& c : {Case{{0, 0, 1}, 0.0, 0.775}, Case{{0.3, 0, 1}, -0.3, 0.805}}) {
    scenario["sun"]["direction_body"] = {c.sun.x(), c.sun.y(), c.sun.z()};
    const std::string file = write("l.json", scenario.dump());
    // The L's outline moved by the shift: a superset of the boundary inside the panel, so the raster
    // bound computed from it is still a bound.
    const std::vector<Vec2> l = {{0.2, 0.2}, {1.2, 0.2}, {1.2, 0.5}, {0.7, 0.5}, {0.7, 0.8}, {0.2, 0.8}};
    std::vector<std::array<Vec2, 2>> outline;
    for (size_t k = 0; k < l.size(); ++k) {
      outline.push_back({l[k] + Vec2(c.shift, 0), l[(k + 1) % l.size()] + Vec2(c.shift, 0)});
    }
    const double bound = raster_lit_fraction_bound(panel, 1, outline);
    const CliResult ray = cli({"snapshot", file, "--method", "raytrace"});
    const CliResult exact = cli({"snapshot", file, "--method", "projection"});
    ASSERT_EQ(ray.status, kExitOk) << ray.err;
    ASSERT_EQ(exact.status, kExitOk) << exact.err;
    EXPECT_NEAR(json::parse(ray.out)["panels"][0]["lit_fraction"].get<double>(), c.exact_lit, bound);
    EXPECT_NEAR(json::parse(exact.out)["panels"][0]["lit_fraction"].get<double>(), c.exact_lit, 1e-9);
    EXPECT_LT(bound, 0.02);  // the bound is tight enough to mean something at 200 x 100 cells
    EXPECT_EQ(cli({"compare", file}).status, kExitOk);
  }
}

// At 43b5760 `umbra compare examples/dish_srp.json` exited 4 at the epoch: a face group lit
// edge-on (+x: 1.3e-11 m^2 by the rays, 0 exact) had its centroids compared against a zero bound,
// and the fully lit curved groups' centroids (1e-9 m apart) against 3e-10 m of tolerance.
TEST_F(Cli, CompareOfTheDishExampleIsWithinItsBounds) {
  const CliResult r = cli({"compare", std::string(UMBRA_SOURCE_DIR) + "/examples/dish_srp.json"});
  EXPECT_EQ(r.status, kExitOk) << r.out << r.err;
  EXPECT_EQ(r.out.find("EXCEEDS"), std::string::npos) << r.out;
}

TEST_F(Cli, MasksMatchTheCellFractions) {
  const std::string masks = (dir / "masks").string();
  const CliResult r = cli({"snapshot", kFixedSun, "--cells", "--masks", masks});
  ASSERT_EQ(r.status, kExitOk) << r.err;
  const json j = json::parse(r.out);
  for (const json& p : j["panels"]) {
    const int m = p["cells"][0], n = p["cells"][1];
    const auto cells = p["cell_lit_fraction"].get<std::vector<double>>();
    ASSERT_EQ(cells.size(), static_cast<size_t>(m * n));
    for (const char* ext : {".png", ".exr"}) {
      const std::string file = masks + "/" + p["name"].get<std::string>() + ext;
      auto in = OIIO::ImageInput::open(file);
      ASSERT_TRUE(in) << file << ": " << OIIO::geterror();
      const OIIO::ImageSpec& spec = in->spec();
      ASSERT_EQ(spec.width, m);
      ASSERT_EQ(spec.height, n);
      ASSERT_EQ(spec.nchannels, 1);
      std::vector<float> pixels(static_cast<size_t>(m * n));
      ASSERT_TRUE(in->read_image(0, 0, 0, 1, OIIO::TypeDesc::FLOAT, pixels.data()));
      for (int jj = 0; jj < n; ++jj) {
        for (int i = 0; i < m; ++i) {
          const double expected = cells[static_cast<size_t>(jj * m + i)];
          const double tol = std::string(ext) == ".png" ? 0.5 / 255 + 1e-6 : 1e-7;
          ASSERT_NEAR(pixels[static_cast<size_t>(jj * m + i)], expected, tol) << file << " pixel " << i << "," << jj;
        }
      }
    }
  }
}

TEST_F(Cli, ThreadCountDoesNotChangeTheResult) {
  const CliResult one = cli({"--threads", "1", "snapshot", kFixedSun, "--cells"});
  const CliResult two = cli({"snapshot", kFixedSun, "--cells", "--threads", "2"});
  ASSERT_EQ(one.status, kExitOk) << one.err;
  ASSERT_EQ(two.status, kExitOk) << two.err;
  EXPECT_TRUE(test::same_text(one.out, two.out));
}

TEST_F(Cli, RunOfTheDefaultScenarioWritesSeriesSummaryMasksAndCurves) {
  const CliResult r = cli({"run", "--quiet", "--method", "projection", "--out", (dir / "out").string()});
  ASSERT_EQ(r.status, kExitOk) << r.err;
  for (const char* f : {"timeseries.csv", "faces.csv", "summary.json", "masks/wing_py.png", "masks/wing_my.exr",
                        "curves/shadow_area.png", "curves/lit_area.png", "curves/sun_body_incidence.png",
                        "curves/sun_panel_incidence.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / f)) << f << "\n" << r.err;
  }
  std::ifstream csv(dir / "out" / "timeseries.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(
      header.rfind("time_utc,t_s,spacecraft,panel,sunlit_fraction,sun_gcrf_x,sun_gcrf_y,sun_gcrf_z,sc_gcrf_x_m,", 0),
      0u);
  size_t rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  const Scenario s = default_scenario();
  EXPECT_EQ(rows, static_cast<size_t>(s.step_count()) * 2);  // two panels
  const json summary = json::parse(std::ifstream(dir / "out" / "summary.json"));
  EXPECT_EQ(summary["spacecraft"][0]["eclipse_intervals"].size(), 1u);  // one orbit, one night
  EXPECT_NE(r.out.find("wing_py"), std::string::npos);
  // The run table's eclipse line gives summary.json's total.
  const double total_s = summary["spacecraft"][0]["eclipse_total_s"].get<double>();
  EXPECT_GT(total_s, 0.0);
  char eclipse_line[96];
  std::snprintf(eclipse_line, sizeof eclipse_line, "1 eclipse interval(s), %.3f s in eclipse", total_s);
  EXPECT_NE(r.out.find(eclipse_line), std::string::npos) << r.out;
}

TEST_F(Cli, SnapshotAtAnInstant) {
  const CliResult r = cli({"snapshot", "--at", "2026-03-20T00:10:00Z"});
  ASSERT_EQ(r.status, kExitOk) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["time_utc"], "2026-03-20T00:10:00.000Z");
  EXPECT_EQ(cli({"snapshot", "--at", "2026-02-30T00:00:00Z"}).status, kExitBadInput);
  EXPECT_EQ(cli({"snapshot", "--spacecraft", "nobody"}).status, kExitBadInput);
}

// A 0.1 x 0.1 x 0.3 m bus nadir-pointing in a circular 550 km orbit with the Earth's infrared only,
// its wing in the bus's y-z plane: nothing rises past the +z (nadir) face, which sees the whole
// Earth, OLR (R / r)^2 (the quadrature is exact for it), and absorbs its emissivity's share.
TEST_F(Cli, SnapshotGivesTheEarthsLightPerPanelAndFaceOnlyWithEarthRadiation) {
  json scenario = json::parse(R"({
    "name": "nadir-bus", "epoch": "2026-03-20T00:00:00Z", "duration_s": 600, "step_s": 60,
    "sun": {"model": "precise"}, "eclipse": {"model": "cylindrical"},
    "orbit": {"type": "keplerian", "a_m": 6928137, "e": 0.0, "i_deg": 97.6, "raan_deg": 0, "argp_deg": 0, "ta_deg": 0},
    "attitude": {"type": "nadir"},
    "earth_radiation": {"ir": {"model": "constant", "olr_w_m2": 237}, "directions": 256},
    "body": [{"type": "box", "name": "bus", "size_m": [0.1, 0.1, 0.3],
              "optical": {"specular": 0.1, "diffuse": 0.2, "emissivity": 0.8}}],
    "panels": [{"name": "wing", "origin_m": [0, 0.06, -0.15], "u": [0, 1, 0], "v": [0, 0, 1],
                "length_m": 0.2, "width_m": 0.3, "cells": [2, 6],
                "optical": {"specular": 0, "diffuse": 0}, "optical_back": {"specular": 0, "diffuse": 0}}],
    "srp": {"center_of_mass_m": [0, 0, 0]}
  })");
  const std::string path = write("earth.json", scenario.dump());
  const CliResult r = cli({"snapshot", path, "--faces"});
  ASSERT_EQ(r.status, kExitOk) << r.err;
  const json j = json::parse(r.out);
  const double ratio = 6378137.0 / 6928137.0;
  const double nadir_ir = 237 * ratio * ratio;
  const json& wing = j["panels"][0];
  ASSERT_TRUE(wing.contains("earth_front") && wing.contains("earth_back")) << wing.dump();
  EXPECT_EQ(wing["earth_front"]["albedo_w_m2"].get<double>(), 0.0);  // no albedo band
  // The wing stands edge-on to the Earth: each side sees half of it, alike to the quadrature.
  const double front = wing["earth_front"]["ir_w_m2"].get<double>(), back = wing["earth_back"]["ir_w_m2"].get<double>();
  EXPECT_GT(front, 0.0);
  EXPECT_LT(front, nadir_ir);
  EXPECT_NEAR(front, back, 0.05 * front);
  bool nadir_seen = false;
  for (const json& f : j["faces"]) {
    ASSERT_TRUE(f.contains("earth")) << f.dump();
    const json& e = f["earth"];
    if (f["kind"] != "body_face") {
      EXPECT_TRUE(e["absorbed_ir_w_m2"].is_null());  // the wing's optics have no emissivity
      EXPECT_EQ(e["absorbed_albedo_w_m2"].get<double>(), 0.0);
      continue;
    }
    EXPECT_NEAR(e["absorbed_ir_w_m2"].get<double>(), 0.8 * e["ir_w_m2"].get<double>(), 1e-12 * nadir_ir);
    EXPECT_EQ(e["absorbed_albedo_w_m2"].get<double>(), 0.0);
    const std::string name = f["name"];
    if (name.size() >= 2 && name.substr(name.size() - 2) == "+z") {
      nadir_seen = true;
      EXPECT_NEAR(e["ir_w_m2"].get<double>(), nadir_ir, 1e-6 * nadir_ir);
    }
  }
  EXPECT_TRUE(nadir_seen);
  // The Earth's push is away from it: along -z, the nadir axis.
  const json& erp = j["srp"]["erp_force_body_N"];
  ASSERT_TRUE(erp.is_array()) << j["srp"].dump();
  EXPECT_LT(erp[2].get<double>(), 0.0);
  EXPECT_TRUE(j["srp"].contains("erp_force_gcrf_N"));

  scenario.erase("earth_radiation");
  const CliResult plain = cli({"snapshot", write("plain.json", scenario.dump()), "--faces"});
  ASSERT_EQ(plain.status, kExitOk) << plain.err;
  EXPECT_EQ(plain.out.find("earth"), std::string::npos) << plain.out;
  EXPECT_EQ(plain.out.find("erp_"), std::string::npos);
}

// Issue 28 item 10: a snapshot gives each panel's irradiance and power, as the run's timeseries.csv
// has them at that step, and says at which temperature a thermal panel's power was taken.
TEST_F(Cli, SnapshotGivesTheRunsIrradianceAndPower) {
  std::ifstream in(std::string(UMBRA_SOURCE_DIR) + "/examples/paper_single_axis_power.json");
  json scenario = json::parse(in);
  scenario["duration_s"] = 1200;
  const std::string file = write("power.json", scenario.dump());
  const std::string out = (dir / "out").string();
  const CliResult run = cli({"run", file, "--out", out, "--quiet", "--no-curves"});
  ASSERT_EQ(run.status, kExitOk) << run.err;
  // timeseries.csv: the rows of step 10 (t = 600 s), one per panel.
  std::ifstream rows(dir / "out" / "timeseries.csv");
  std::string line;
  std::getline(rows, line);
  std::vector<std::string> header;
  for (std::stringstream cols(line); std::getline(cols, line, ',');) header.push_back(line);
  const auto column = [&](const std::string& name) {
    return static_cast<size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  std::map<std::string, std::vector<std::string>> at_600;
  while (std::getline(rows, line)) {
    std::vector<std::string> f;
    for (std::stringstream cols(line); std::getline(cols, line, ',');) f.push_back(line);
    if (f.size() == header.size() && f[column("t_s")] == "600.000") at_600[f[column("panel")]] = f;
  }
  ASSERT_EQ(at_600.size(), 2u);
  const CliResult snap = cli({"snapshot", file, "--at", "600"});
  ASSERT_EQ(snap.status, kExitOk) << snap.err;
  const json j = json::parse(snap.out);
  for (const json& p : j["panels"]) {
    const std::vector<std::string>& row = at_600.at(p["name"].get<std::string>());
    for (const char* key : {"irradiance_w_m2", "power_w", "power_ideal_w"}) {
      ASSERT_TRUE(p[key].is_number()) << key << " in " << p.dump();
      const double csv = std::stod(row[column(key)]);  // printed to 9 significant digits
      EXPECT_NEAR(p[key].get<double>(), csv, 1e-8 * std::abs(csv) + 1e-12) << key;
    }
    EXPECT_GT(p["power_w"].get<double>(), 1.0);
    EXPECT_FALSE(p.contains("temperature_c"));
  }
  // Without an electrical layout the power is null; the irradiance is still there.
  for (json& p : scenario["panels"]) p.erase("electrical");
  const json plain = json::parse(cli({"snapshot", write("plain.json", scenario.dump()), "--at", "600"}).out);
  EXPECT_TRUE(plain["panels"][0]["power_w"].is_null());
  EXPECT_EQ(plain["panels"][0]["irradiance_w_m2"], j["panels"][0]["irradiance_w_m2"]);
  // A thermal panel: its temperature and the rule that chose it.
  const CliResult thermal =
      cli({"snapshot", std::string(UMBRA_SOURCE_DIR) + "/examples/leo_power_budget.json", "--at", "1200", "--faces"});
  ASSERT_EQ(thermal.status, kExitOk) << thermal.err;
  const json t = json::parse(thermal.out);
  for (const json& p : t["panels"]) {
    EXPECT_EQ(p["temperature_basis"], "equilibrium") << p.dump();
    EXPECT_TRUE(p["temperature_c"].is_number());
    EXPECT_TRUE(p["power_w"].is_number());
  }
  EXPECT_FALSE(t["faces"].empty());
}

// Issue 28 item 19: a mesh panel's area is shown to the digits its float32 vertices hold (2, not
// 1.9999998807907104).
TEST_F(Cli, MeshPanelAreasAreShownToFloat32Digits) {
  const CliResult r = cli({"snapshot", std::string(UMBRA_SOURCE_DIR) + "/examples/gltf_spacecraft.json", "--faces"});
  ASSERT_EQ(r.status, kExitOk) << r.err;
  const json j = json::parse(r.out);
  for (const json& p : j["panels"]) EXPECT_EQ(p["area_m2"].get<double>(), 2.0) << p.dump();
  for (const json& f : j["faces"]) {
    const double a = f["area_m2"].get<double>();
    EXPECT_EQ(a, std::stod(std::to_string(a).substr(0, 9))) << f.dump();  // a short decimal
  }
}

TEST_F(Cli, PrintDefaultGivesAScenarioThatLoads) {
  const CliResult r = cli({"scenario", "--print-default"});
  ASSERT_EQ(r.status, kExitOk);
  const std::string file = write("default.json", r.out);
  const CliResult check = cli({"scenario", "--check", file});
  EXPECT_EQ(check.status, kExitOk) << check.err;
  const CliResult snap = cli({"snapshot", file});
  const CliResult builtin = cli({"snapshot"});
  json a = json::parse(snap.out), b = json::parse(builtin.out);
  EXPECT_EQ(a["panels"], b["panels"]);
}

TEST_F(Cli, BadInputExitsTwoWithOneLineNamingFileAndKey) {
  const std::string good(default_scenario_json());
  struct Case {
    std::string text;
    std::string expected;  // substring after "<file>: "
  };
  json missing = json::parse(good);
  missing["panels"][0].erase("cells");
  json bad_face = json::parse(good);
  bad_face["body"].push_back(
      {{"type", "triangles"}, {"vertices_m", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}}, {"faces", {{0, 1, 3}}}});
  json no_mesh = json::parse(good);
  no_mesh["body"][0] = {{"type", "mesh"}, {"file", "bus.obj"}};
  json zero_cells = json::parse(good);
  zero_cells["panels"][1]["cells"][1] = 0;
  const std::vector<Case> cases = {
      {"{ \"name\": ", "line 1, column 11: invalid JSON"},
      {missing.dump(), "panels[0].cells: missing required key"},
      {bad_face.dump(), "body[1].faces[0][2]: vertex index 3 is out of range"},
      {no_mesh.dump(), "body[0].file: mesh file"},
      {zero_cells.dump(), "panels[1].cells[1]: must be a positive integer"},
  };
  for (size_t k = 0; k < cases.size(); ++k) {
    const std::string file = write("bad" + std::to_string(k) + ".json", cases[k].text);
    const CliResult r = cli({"snapshot", file});
    EXPECT_EQ(r.status, kExitBadInput) << cases[k].expected;
    EXPECT_EQ(r.err.find(file + ": " + cases[k].expected), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
}

TEST_F(Cli, BadUsageExitsTwo) {
  EXPECT_EQ(cli({}).status, kExitBadInput);
  EXPECT_EQ(cli({"snapshot", "--no-such-flag"}).status, kExitBadInput);
  EXPECT_EQ(cli({"snapshot", "--method", "magic"}).status, kExitBadInput);
  EXPECT_EQ(cli({"--threads", "0", "snapshot"}).status, kExitBadInput);
  EXPECT_EQ(cli({"snapshot", (dir / "missing.json").string()}).status, kExitBadInput);
  EXPECT_EQ(cli({"--help"}).status, kExitOk);
}

// The limit of samples per cell is the library's (Limits::kMaxSamplesPerCell, 16), refused by
// compare_instant with its message: the command line once allowed 64 on its own.
TEST_F(Cli, CompareRefusesMoreSamplesPerCellThanTheLibraryAllows) {
  const CliResult r = cli({"compare", kFixedSun, "--samples", "32"});
  EXPECT_EQ(r.status, kExitBadInput) << r.out;
  EXPECT_EQ(r.err.find(kFixedSun + ": compare asks for 32 x 32 samples per cell; the limit is 1 ... 16 "
                                    "(Limits::kMaxSamplesPerCell)"),
            0u)
      << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(cli({"compare", kFixedSun, "--samples", "0"}).status, kExitBadInput);  // not a count of samples
  EXPECT_EQ(cli({"compare", kFixedSun, "--samples", "16"}).status, kExitOk);
}

TEST_F(Cli, UnwritableMaskFolderExitsTwo) {
  const std::string blocker = write("file", "x");
  const CliResult r = cli({"snapshot", kFixedSun, "--masks", blocker + "/masks"});
  EXPECT_EQ(r.status, kExitBadInput) << r.err;
}

TEST_F(Cli, TheProgramItselfReturnsTwoOnBadInput) {
  const std::string cmd = std::string(UMBRA_EXE) + " snapshot " + (dir / "missing.json").string() + " 2>/dev/null";
  const int raw = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), kExitBadInput);
}

}  // namespace
}  // namespace umbra
