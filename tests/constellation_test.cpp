// Constellations in the scenario (issue 17): the Walker delta pattern against its definition, each
// member a copy of the template, TLE files picked by a case-insensitive glob, and a refusal with
// its key path for every constellation key.
#include "umbra/model/error.hpp"
#include "umbra/scenario/scenario.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "support/input_error.hpp"

namespace umbra {
namespace {

using nlohmann::json;

constexpr double kPi = std::numbers::pi;

json walker_scenario(int total, int planes, int phasing) {
  json j = json::parse(R"({
    "name": "demo", "epoch": "2026-03-20T00:00:00Z", "duration_s": 600, "step_s": 60,
    "sun": {"model": "precise"}, "eclipse": {"model": "conical"},
    "constellation": {
      "walker": {"a_m": 7000000, "e": 0, "i_deg": 53, "raan0_deg": 10, "argp_deg": 0},
      "template": {
        "attitude": {"type": "nadir"},
        "body": [{"type": "box", "name": "bus", "size_m": [1, 1, 1]}],
        "panels": [{"name": "wing", "origin_m": [0, 0.55, -0.5], "u": [0, 1, 0], "v": [0, 0, 1],
                    "length_m": 2, "width_m": 1, "cells": [4, 2],
                    "steering": {"type": "single_axis", "axis": [0, 1, 0]}}]}}})");
  j["constellation"]["walker"]["total"] = total;
  j["constellation"]["walker"]["planes"] = planes;
  j["constellation"]["walker"]["phasing"] = phasing;
  return j;
}

Scenario parse(const json& j, const FileResolver& files = directory_resolver(".")) {
  return parse_scenario(j.dump(), "walker.json", files);
}

// The angle a - b in (-pi, pi].
double angle_diff(double a, double b) { return std::remainder(a - b, 2 * kPi); }

// RAAN and argument of latitude of a circular orbit from its state alone (independent of the
// elements the scenario stores): the node from h = r x v, the latitude argument from r.
struct Node {
  double raan, u;
};
Node node_of(const StateVector& s) {
  const Vec3 h = s.r_m.cross(s.v_mps);
  const Vec3 n = Vec3::UnitZ().cross(h).normalized();  // toward the ascending node
  const double raan = std::atan2(n.y(), n.x());
  const Vec3 r = s.r_m.normalized();
  const double u = std::atan2(h.normalized().dot(n.cross(r)), n.dot(r));
  return {raan, u};
}

TEST(Constellation, WalkerPlacesEverySatelliteByItsDefinition) {
  for (const auto& [t, p, f] :
       {std::tuple{24, 3, 1}, std::tuple{24, 4, 2}, std::tuple{12, 12, 11}, std::tuple{7, 1, 0}}) {
    SCOPED_TRACE("Walker " + std::to_string(t) + "/" + std::to_string(p) + "/" + std::to_string(f));
    const Scenario s = parse(walker_scenario(t, p, f));
    ASSERT_EQ(s.spacecraft.size(), static_cast<size_t>(t));
    const int per_plane = t / p;
    for (int plane = 0; plane < p; ++plane) {
      for (int slot = 0; slot < per_plane; ++slot) {
        const SpacecraftConfig& sc = s.spacecraft[static_cast<size_t>(plane * per_plane + slot)];
        const double raan = (10.0 + 360.0 * plane / p) * kPi / 180.0;
        const double u = 2 * kPi * slot / per_plane + 2 * kPi * f * plane / t;
        const Node got = node_of(sc.propagator->state_gcrf(*s.epoch));
        EXPECT_NEAR(angle_diff(got.raan, raan), 0.0, 1e-9) << sc.name;
        EXPECT_NEAR(angle_diff(got.u, u), 0.0, 1e-9) << sc.name;
        ASSERT_TRUE(sc.orbit.has_value());
        EXPECT_NEAR(sc.orbit->i_rad, 53.0 * kPi / 180.0, 1e-15);
      }
    }
  }
}

TEST(Constellation, AdjacentPlanesArePhasedByFTimes360OverT) {
  // Walker 24/3/1: the first satellite of each plane leads the previous plane's by 15 deg.
  const Scenario s = parse(walker_scenario(24, 3, 1));
  for (int plane = 1; plane < 3; ++plane) {
    const double u0 = node_of(s.spacecraft[static_cast<size_t>((plane - 1) * 8)].propagator->state_gcrf(*s.epoch)).u;
    const double u1 = node_of(s.spacecraft[static_cast<size_t>(plane * 8)].propagator->state_gcrf(*s.epoch)).u;
    EXPECT_NEAR(angle_diff(u1, u0), 15.0 * kPi / 180.0, 1e-9);
  }
}

TEST(Constellation, NamesArePlaneAndSlotOneBasedAndZeroPadded) {
  const Scenario s12 = parse(walker_scenario(24, 12, 0));  // 12 planes of 2
  EXPECT_EQ(s12.spacecraft.front().name, "demo-P01-S1");
  EXPECT_EQ(s12.spacecraft[1].name, "demo-P01-S2");
  EXPECT_EQ(s12.spacecraft.back().name, "demo-P12-S2");
  const Scenario s2 = parse(walker_scenario(20, 2, 1));  // 2 planes of 10
  EXPECT_EQ(s2.spacecraft.front().name, "demo-P1-S01");
  EXPECT_EQ(s2.spacecraft[9].name, "demo-P1-S10");
  EXPECT_EQ(s2.spacecraft[10].name, "demo-P2-S01");
}

TEST(Constellation, EveryMemberIsACopyOfTheTemplate) {
  const Scenario s = parse(walker_scenario(6, 2, 1));
  for (const SpacecraftConfig& sc : s.spacecraft) {
    ASSERT_EQ(sc.spacecraft.panels.size(), 1u);
    EXPECT_EQ(sc.spacecraft.panels[0].name, "wing");
    EXPECT_EQ(sc.spacecraft.panels[0].cells_u, 4);
    ASSERT_EQ(sc.spacecraft.parts.size(), 1u);
    EXPECT_EQ(sc.spacecraft.parts[0].mesh.faces().size(), 12u);
    ASSERT_EQ(sc.steering.size(), 1u);
    EXPECT_EQ(sc.steering[0].type, Steering::Type::single_axis);
    EXPECT_EQ(sc.attitude.type, AttitudeLaw::Type::nadir);
    EXPECT_EQ(sc.key_path, "constellation");
  }
}

// A resolver that serves one TLE text as bytes, whatever the reference.
FileResolver tle_bytes(std::string text) {
  return [text = std::move(text)](const std::string& reference, std::string_view) {
    return ResolvedFile{{}, text, reference, ""};
  };
}

std::string sentinel_tle() {
  std::ifstream in(std::string(UMBRA_SOURCE_DIR) + "/tests/data/tle/sentinel2.tle");
  std::stringstream ss;
  ss << in.rdbuf();
  // The same elements once more under a title with characters a spacecraft name may not hold.
  const std::string text = ss.str();
  const size_t line1 = text.find("\n1 40697");
  const size_t end = text.find("SENTINEL-2B");
  return text + "ISS (ZARYA)" + text.substr(line1, end - line1);
}

json tle_scenario(const std::string& glob) {
  json j = walker_scenario(1, 1, 0);
  j["epoch"] = "2024-07-05T06:00:00Z";
  j["constellation"].erase("walker");
  j["constellation"]["tle_file"] = "sats.tle";
  j["constellation"]["names"] = glob;
  return j;
}

TEST(Constellation, TleFileMembersAreTheSetsTheGlobMatchesIgnoringCase) {
  const Scenario both = parse(tle_scenario("sentinel-2*"), tle_bytes(sentinel_tle()));
  ASSERT_EQ(both.spacecraft.size(), 2u);
  EXPECT_EQ(both.spacecraft[0].name, "SENTINEL-2A");
  EXPECT_EQ(both.spacecraft[1].name, "SENTINEL-2B");
  EXPECT_FALSE(both.spacecraft[0].orbit.has_value());  // SGP4, not Keplerian elements
  // The 2A and 2B element sets are different satellites: their positions at the epoch differ.
  const Vec3 a = both.spacecraft[0].propagator->state_gcrf(*both.epoch).r_m;
  const Vec3 b = both.spacecraft[1].propagator->state_gcrf(*both.epoch).r_m;
  EXPECT_GT((a - b).norm(), 1e5);

  const Scenario one = parse(tle_scenario("*2b"), tle_bytes(sentinel_tle()));
  ASSERT_EQ(one.spacecraft.size(), 1u);
  EXPECT_EQ(one.spacecraft[0].name, "SENTINEL-2B");

  const Scenario all = parse(tle_scenario("*"), tle_bytes(sentinel_tle()));
  ASSERT_EQ(all.spacecraft.size(), 3u);
  EXPECT_EQ(all.spacecraft[2].name, "ISS__ZARYA_");
  // Same elements as SENTINEL-2A under another title: the same orbit.
  EXPECT_LT((all.spacecraft[2].propagator->state_gcrf(*all.epoch).r_m - a).norm(), 1e-6);
}

TEST(Constellation, TleFileFromDisk) {
  json j = tle_scenario("SENTINEL-2A");
  j["constellation"]["tle_file"] = "tests/data/tle/sentinel2.tle";
  const Scenario s = parse(j, directory_resolver(UMBRA_SOURCE_DIR));
  ASSERT_EQ(s.spacecraft.size(), 1u);
  EXPECT_EQ(s.spacecraft[0].name, "SENTINEL-2A");
  // The file is one of the scenario's inputs, which a resumed run checks (run_files.hpp).
  ASSERT_EQ(s.inputs.size(), 1u);
  EXPECT_EQ(s.inputs[0].key, "constellation.tle_file");
  EXPECT_EQ(s.inputs[0].name, "tests/data/tle/sentinel2.tle");
}

struct BadKey {
  const char* what;
  std::function<void(json&)> edit;
  const char* location;
  const char* words;
};

TEST(Constellation, EveryKeyIsValidatedWithItsKeyPath) {
  const std::vector<BadKey> cases = {
      {"planes do not divide T", [](json& j) { j["constellation"]["walker"]["planes"] = 5; },
       "constellation.walker.planes", "must divide total"},
      {"F = P", [](json& j) { j["constellation"]["walker"]["phasing"] = 3; }, "constellation.walker.phasing", "[0, 2]"},
      {"F < 0", [](json& j) { j["constellation"]["walker"]["phasing"] = -1; }, "constellation.walker.phasing",
       "[0, 2]"},
      {"T = 0", [](json& j) { j["constellation"]["walker"]["total"] = 0; }, "constellation.walker.total", "positive"},
      {"T too large", [](json& j) { j["constellation"]["walker"]["total"] = 100000; }, "constellation.walker.total",
       ""},
      {"no planes", [](json& j) { j["constellation"]["walker"].erase("planes"); }, "constellation.walker.planes", ""},
      {"e = 1", [](json& j) { j["constellation"]["walker"]["e"] = 1.0; }, "constellation.walker.e", "[0, 1)"},
      {"i > 180", [](json& j) { j["constellation"]["walker"]["i_deg"] = 190; }, "constellation.walker.i_deg",
       "[0, 180]"},
      {"inside the Earth", [](json& j) { j["constellation"]["walker"]["a_m"] = 6000000; }, "constellation.walker.a_m",
       "inside the Earth"},
      {"misspelt key", [](json& j) { j["constellation"]["walker"]["phase"] = 1; }, "constellation.walker.phase", ""},
      {"j2 not a flag", [](json& j) { j["constellation"]["walker"]["j2"] = 1; }, "constellation.walker.j2",
       "true or false"},
      {"walker and tle_file", [](json& j) { j["constellation"]["tle_file"] = "x.tle"; }, "constellation",
       "exactly one"},
      {"neither", [](json& j) { j["constellation"].erase("walker"); }, "constellation", "exactly one"},
      {"names with walker", [](json& j) { j["constellation"]["names"] = "*"; }, "constellation.names", "tle_file"},
      {"no template", [](json& j) { j["constellation"].erase("template"); }, "constellation.template", ""},
      {"orbit in the template", [](json& j) { j["constellation"]["template"]["orbit"] = json::object(); },
       "constellation.template.orbit", ""},
      {"name in the template", [](json& j) { j["constellation"]["template"]["name"] = "x"; },
       "constellation.template.name", ""},
      {"bad panel in the template",
       [](json& j) {
         j["constellation"]["template"]["panels"][0]["cells"] = json::array({0, 2});
       },
       "constellation.template.panels[0].cells[0]", ""},
      {"spacecraft list as well", [](json& j) { j["spacecraft"] = json::array(); }, "spacecraft", "constellation"},
      {"top-level panels as well", [](json& j) { j["panels"] = json::array(); }, "panels", "constellation"},
      {"fixed Sun",
       [](json& j) {
         j["sun"] = {{"model", "fixed"}, {"direction_body", {0, 0, 1}}};
       },
       "constellation", "moving Sun"},
      {"unportable scenario name", [](json& j) { j["name"] = "my constellation"; }, "name", "my constellation-P3-S8"},
      {"not an object", [](json& j) { j["constellation"] = 3; }, "constellation", ""},
  };
  for (const BadKey& c : cases) {
    json j = walker_scenario(24, 3, 1);
    c.edit(j);
    test::Refusal want{.file = "walker.json", .location = c.location};
    if (*c.words) want.words = {c.words};
    EXPECT_TRUE(test::throws_input_error([&] { parse(j); }, want)) << c.what;
  }
}

TEST(Constellation, TleKeysAreValidatedWithTheirKeyPath) {
  const std::vector<BadKey> cases = {
      {"no names", [](json& j) { j["constellation"].erase("names"); }, "constellation.names", ""},
      {"empty glob", [](json& j) { j["constellation"]["names"] = ""; }, "constellation.names", "glob"},
      {"glob matches nothing", [](json& j) { j["constellation"]["names"] = "STARLINK-*"; }, "constellation.names",
       "SENTINEL-2A"},
      {"empty file name", [](json& j) { j["constellation"]["tle_file"] = ""; }, "constellation.tle_file", ""},
  };
  for (const BadKey& c : cases) {
    json j = tle_scenario("sentinel*");
    c.edit(j);
    test::Refusal want{.file = "walker.json", .location = c.location};
    if (*c.words) want.words = {c.words};
    EXPECT_TRUE(test::throws_input_error([&] { parse(j, tle_bytes(sentinel_tle())); }, want)) << c.what;
  }
  json missing = tle_scenario("*");
  EXPECT_TRUE(test::throws_input_error([&] { parse(missing, directory_resolver("no-such-dir")); },
                                       {.location = "constellation.tle_file", .words = {"not found"}}));
  EXPECT_TRUE(test::throws_input_error([&] { parse(tle_scenario("*"), tle_bytes("1 garbage\n2 garbage\n")); },
                                       {.location = "constellation.tle_file"}));
}

// "tle_file" goes through the scenario's one resolution of a "file" key (file_source.cpp), as
// orbit.file does: a folder is called a folder, not a missing file.
TEST(Constellation, TleFileIsResolvedAsEveryFileKey) {
  json j = tle_scenario("*");
  j["constellation"]["tle_file"] = "tests/data/tle";
  EXPECT_TRUE(test::throws_input_error(
      [&] { parse(j, directory_resolver(UMBRA_SOURCE_DIR)); },
      {.location = "constellation.tle_file", .words = {"is a folder, not a TLE file"}}));
}

}  // namespace
}  // namespace umbra
