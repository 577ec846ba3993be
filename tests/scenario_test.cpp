#include "umbra/model/error.hpp"
#include "umbra/scenario/scenario.hpp"
#include "umbra/flight/sun.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>

#include "support/input_error.hpp"

namespace umbra {
namespace {

using nlohmann::json;

// The example of the foundation issue, with a mesh part that tests add when they need one.
json example() {
  return json::parse(R"({
    "name": "demo",
    "sun": {"model": "fixed", "direction_body": [0.3, -0.5, 0.8]},
    "body": [ {"type": "box", "size_m": [1, 1, 1.5], "center_m": [0, 0, 0]},
              {"type": "triangles", "vertices_m": [[0,0,0],[1,0,0],[0,1,0]], "faces": [[0,1,2]]} ],
    "panels": [ {"name": "wing_py", "origin_m": [-1, 0.6, -0.5], "u": [1,0,0], "v": [0,0,1],
                 "length_m": 2.0, "width_m": 1.0, "cells": [200, 100]} ],
    "solver": {"method": "raytrace", "samples_per_cell": 1} })");
}

Scenario parse(const json& j, const std::filesystem::path& base = ".") {
  return parse_scenario(j.dump(), "demo.json", base);
}

TEST(Scenario, ParsesTheIssueExample) {
  const Scenario s = parse(example());
  EXPECT_EQ(s.name, "demo");
  EXPECT_NEAR(s.sun.direction_body.norm(), 1.0, 1e-15);
  EXPECT_TRUE(s.sun.direction_body.isApprox(Vec3(0.3, -0.5, 0.8).normalized()));
  ASSERT_EQ(s.spacecraft.size(), 1u);
  const Spacecraft& sc = s.spacecraft[0].spacecraft;
  ASSERT_EQ(sc.parts.size(), 2u);
  EXPECT_EQ(sc.parts[0].mesh.faces().size(), 12u);
  EXPECT_EQ(sc.parts[1].mesh.faces().size(), 1u);
  ASSERT_EQ(sc.panels.size(), 1u);
  const Panel& p = sc.panels[0];
  EXPECT_EQ(p.name, "wing_py");
  EXPECT_EQ(p.cells_u, 200);
  EXPECT_EQ(p.cells_v, 100);
  EXPECT_TRUE(p.normal().isApprox(Vec3(0, -1, 0)));  // n = u x v
  EXPECT_DOUBLE_EQ(p.area_m2(), 2.0);
  EXPECT_EQ(s.solver.method, SolverMethod::raytrace);
  EXPECT_TRUE(s.warnings.empty());
  EXPECT_EQ(s.step_count(), 1);
  EXPECT_EQ(s.spacecraft[0].steering[0].type, Steering::Type::fixed);
}

// The orbit keys of the simulation issue, on top of the example.
json orbiting() {
  json j = example();
  j["sun"] = {{"model", "precise"}};
  j["epoch"] = "2026-03-20T00:00:00Z";
  j["duration_s"] = 600;
  j["step_s"] = 60;
  j["eclipse"] = {{"model", "cylindrical"}, {"atmosphere_m", 23000}};
  j["orbit"] = {{"type", "keplerian"}, {"a_m", 6878137}, {"e", 0.001},  {"i_deg", 97.4},
                {"raan_deg", 10},      {"argp_deg", 0},  {"ta_deg", 0}, {"j2", true}};
  j["attitude"] = {{"type", "nadir"}};
  j["panels"][0]["steering"] = {{"type", "single_axis"}, {"axis", {1, 0, 0}}, {"hinge_m", {0, 0.5, 0}},
                                {"min_deg", -90},        {"max_deg", 90},     {"max_rate_deg_s", 1}};
  return j;
}

TEST(Scenario, ParsesOrbitEclipseAttitudeAndSteering) {
  const Scenario s = parse(orbiting());
  EXPECT_EQ(s.step_count(), 11);
  ASSERT_TRUE(s.epoch.has_value());
  EXPECT_EQ(s.epoch->iso8601_utc(0), "2026-03-20T00:00:00Z");
  EXPECT_EQ(s.eclipse.model, EclipseModel::cylindrical);
  EXPECT_DOUBLE_EQ(s.eclipse.atmosphere_m, 23000);
  const SpacecraftConfig& sc = s.spacecraft[0];
  ASSERT_TRUE(sc.orbit.has_value());
  EXPECT_DOUBLE_EQ(sc.orbit->a_m, 6878137);
  EXPECT_NEAR(sc.orbit->i_rad, 97.4 * kDegToRad, 1e-15);
  EXPECT_TRUE(sc.j2);
  EXPECT_EQ(sc.attitude.modes[0].law.type, AttitudeLaw::Type::nadir);
  EXPECT_EQ(sc.steering[0].type, Steering::Type::single_axis);
  EXPECT_NEAR(sc.steering[0].max_rad, 0.5 * std::numbers::pi, 1e-15);
  EXPECT_TRUE(sc.steering[0].rate_limited());
}

TEST(Scenario, SunSynchronousOrbitFromAltitudeAndLocalTime) {
  json j = orbiting();
  j["orbit"] = {{"type", "sun_synchronous"}, {"altitude_km", 550}, {"ltan", "10:30"}};
  const Scenario s = parse(j);
  const SpacecraftConfig& sc = s.spacecraft[0];
  ASSERT_TRUE(sc.orbit.has_value());
  EXPECT_TRUE(sc.j2);
  EXPECT_DOUBLE_EQ(sc.orbit->a_m, kEarthEquatorialRadius_m + 550e3);
  EXPECT_EQ(sc.orbit->e, 0.0);
  EXPECT_NEAR(sc.orbit->i_rad * kRadToDeg, 97.593, 0.001);
  // The RAAN puts the node at 10:30 local mean solar time at the epoch: 22.5 deg west of the mean
  // Sun, whose GCRS right ascension astropy gives as 357.205461677 deg then (sun_test.cpp).
  EXPECT_NEAR(std::remainder(sc.orbit->raan_rad * kRadToDeg - (357.205461677 - 22.5), 360.0), 0.0, 1e-6);
  EXPECT_NEAR(local_time_of_node(sc.orbit->raan_rad, *s.epoch), 10.5, 1e-9);
  // The descending node at 22:30 is the same orbit; "HH:MM:SS" and hours are read too.
  j["orbit"].erase("ltan");
  j["orbit"]["ltdn"] = "22:30:00";
  EXPECT_NEAR(parse(j).spacecraft[0].orbit->raan_rad, sc.orbit->raan_rad, 1e-12);
  j["orbit"]["ltdn"] = 22.5;
  EXPECT_NEAR(parse(j).spacecraft[0].orbit->raan_rad, sc.orbit->raan_rad, 1e-12);
  // Eccentricity, argument of perigee and of latitude at the epoch.
  j["orbit"].update({{"e", 0.001}, {"argp_deg", 90}, {"arg_lat_deg", 30}});
  const KeplerianElements el = *parse(j).spacecraft[0].orbit;
  EXPECT_EQ(el.e, 0.001);
  EXPECT_NEAR(el.argp_rad * kRadToDeg, 90.0, 1e-12);
  EXPECT_NEAR((el.argp_rad + el.ta_rad) * kRadToDeg, 30.0, 1e-12);
  EXPECT_NEAR(el.i_rad, sun_synchronous_inclination(el.a_m, 0.001), 1e-15);
}

TEST(Scenario, AttitudeModesAndEclipseSwitch) {
  json j = orbiting();
  j["attitude"] = {{"max_rate_deg_s", 2},
                   {"modes",
                    {{{"from", -10}, {"type", "nadir"}},
                     {{"from", "2026-03-20T00:05:00Z"}, {"type", "sun"}, {"axis", {0, 0, -1}}, {"secondary_axis", {0, 1, 0}}},
                     {{"from", 450.5},
                      {"type", "eclipse_switch"},
                      {"below", 1},
                      {"sunlit", {{"type", "sun"}, {"axis", {1, 0, 0}}}},
                      {"eclipse", {{"type", "inertial"}, {"q_body_gcrf", {1, 0, 0, 0}}}}}}}};
  const AttitudeProfile a = parse(j).spacecraft[0].attitude;
  ASSERT_EQ(a.modes.size(), 3u);
  EXPECT_EQ(a.modes[0].from_s, -10.0);
  EXPECT_DOUBLE_EQ(a.modes[1].from_s, 300.0);
  EXPECT_EQ(a.modes[1].law.type, AttitudeLaw::Type::sun);
  EXPECT_EQ(a.modes[2].from_s, 450.5);
  ASSERT_TRUE(a.modes[2].eclipse_law.has_value());
  EXPECT_EQ(a.modes[2].eclipse_law->type, AttitudeLaw::Type::inertial);
  EXPECT_EQ(a.modes[2].eclipse_below, 1.0);
  EXPECT_NEAR(a.max_rate_rad_s, 2.0 * kDegToRad, 1e-18);
  // Which law flies when: a mode from its start, the eclipse law below the threshold.
  EXPECT_EQ(a.law_at(299.0, 1.0).type, AttitudeLaw::Type::nadir);
  EXPECT_EQ(a.law_at(300.0, 1.0).type, AttitudeLaw::Type::sun);
  EXPECT_EQ(a.law_at(500.0, 1.0).type, AttitudeLaw::Type::sun);
  EXPECT_EQ(a.law_at(500.0, 0.999).type, AttitudeLaw::Type::inertial);
  // One eclipse switch alone; the default threshold is the middle of the penumbra.
  j["attitude"] = {{"type", "eclipse_switch"}, {"sunlit", {{"type", "sun"}, {"axis", {1, 0, 0}}}}, {"eclipse", {{"type", "nadir"}}}};
  const AttitudeProfile e = parse(j).spacecraft[0].attitude;
  ASSERT_EQ(e.modes.size(), 1u);
  EXPECT_EQ(e.modes[0].eclipse_below, 0.5);
  EXPECT_FALSE(e.rate_limited());
  EXPECT_EQ(e.law_at(0, 0.49).type, AttitudeLaw::Type::nadir);
  EXPECT_EQ(e.law_at(0, 0.5).type, AttitudeLaw::Type::sun);
}

TEST(Scenario, SeveralSpacecraft) {
  json one = orbiting();
  json j = {{"name", "pair"}, {"sun", one["sun"]}, {"epoch", one["epoch"]}, {"duration_s", 120}};
  json a = {{"name", "a"}, {"body", one["body"]}, {"panels", one["panels"]}, {"orbit", one["orbit"]}};
  json b = a;
  b["name"] = "b";
  b["attitude"] = {{"type", "inertial"}, {"q_body_gcrf", {1, 0, 0, 0}}};
  j["spacecraft"] = {a, b};
  const Scenario s = parse(j);
  ASSERT_EQ(s.spacecraft.size(), 2u);
  EXPECT_EQ(s.spacecraft_index("b"), 1u);
  EXPECT_EQ(s.spacecraft[1].attitude.modes[0].law.type, AttitudeLaw::Type::inertial);
  EXPECT_THROW(s.spacecraft_index("c"), InputError);
  j["spacecraft"][1]["name"] = "a";
  EXPECT_THROW(parse(j), InputError);
}

TEST(Scenario, DefaultScenarioParsesAndRoundTrips) {
  const Scenario s = default_scenario();
  EXPECT_EQ(s.spacecraft[0].spacecraft.panels.size(), 2u);
  EXPECT_EQ(s.spacecraft[0].spacecraft.parts.size(), 1u);
  EXPECT_GT(s.step_count(), 90);  // one orbit at 60 s steps
  const Scenario again = parse_scenario(default_scenario_json(), "copy.json", ".");
  EXPECT_EQ(again.name, s.name);
}

TEST(Scenario, BoxRotationAndDefaults) {
  json j = example();
  j["body"][0]["rotation"] = {{"axis", {0, 0, 1}}, {"angle_deg", 90}};
  j["body"][0]["size_m"] = {2, 1, 1};
  j["solver"].erase("samples_per_cell");
  const Scenario s = parse(j);
  const auto box = s.spacecraft[0].spacecraft.parts[0].mesh.bounds();
  EXPECT_NEAR(box.max().x(), 0.5, 1e-12);  // the 2 m side now lies along y
  EXPECT_NEAR(box.max().y(), 1.0, 1e-12);
  EXPECT_EQ(s.solver.samples_per_cell, 1);
}

TEST(Scenario, DegenerateTrianglesWarnNotFail) {
  json j = example();
  j["body"][1]["vertices_m"] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}};
  j["body"][1]["faces"] = {{0, 1, 2}, {0, 1, 3}};
  const Scenario s = parse(j);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("body[1]"), std::string::npos);
}

struct BadCase {
  const char* what;
  std::function<void(json&)> mutate;
  const char* location;  // expected InputError::location()
  const char* message;   // expected substring of the message
};

std::ostream& operator<<(std::ostream& os, const BadCase& c) { return os << c.what; }

// The edit that sets the value at a JSON pointer: the one-key defects of the table below.
std::function<void(json&)> set_at(const std::string& pointer, json value) {
  return [pointer, value = std::move(value)](json& j) { j[json::json_pointer(pointer)] = value; };
}

// The case's edit of a good scenario, refused with the file, the key path and the words, in a
// message of one line.
::testing::AssertionResult refused(json good, const BadCase& c) {
  c.mutate(good);
  return test::throws_input_error(
      [&] { parse(good); }, {.file = "demo.json", .location = c.location, .words = {c.message}, .one_line = true});
}

class ScenarioBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(ScenarioBadInput, NamesTheKeyPath) { EXPECT_TRUE(refused(example(), GetParam())) << GetParam().what; }

const double kInf = std::numeric_limits<double>::infinity();

INSTANTIATE_TEST_SUITE_P(
    EveryClass, ScenarioBadInput,
    ::testing::Values(
        BadCase{"missing key", [](json& j) { j["panels"][0].erase("cells"); }, "panels[0].cells",
                "missing required key"},
        BadCase{"missing top-level key", [](json& j) { j.erase("sun"); }, "sun", "missing required key"},
        BadCase{"misspelled key", set_at("/panels/0/lenght_m", 1), "panels[0].lenght_m", "did you mean 'length_m'"},
        BadCase{"unknown top-level key", set_at("/sunn", 1), "sunn", "did you mean 'sun'"},
        BadCase{"wrong type", set_at("/panels/0/length_m", "2"), "panels[0].length_m", "must be a number"},
        BadCase{"wrong container", set_at("/panels", json::object()), "panels", "must be an array"},
        BadCase{"infinite number", set_at("/panels/0/width_m", kInf), "panels[0].width_m", "must be a number"},
        BadCase{"zero size", set_at("/body/0/size_m/1", 0), "body[0].size_m[1]", "must be a positive number"},
        BadCase{"negative size", set_at("/panels/0/width_m", -1), "panels[0].width_m", "must be a positive number"},
        BadCase{"zero cells", set_at("/panels/0/cells/1", 0), "panels[0].cells[1]", "must be a positive integer"},
        BadCase{"fractional cells", set_at("/panels/0/cells/0", 2.5), "panels[0].cells[0]",
                "must be a positive integer"},
        BadCase{"cells not a pair", set_at("/panels/0/cells", {3}), "panels[0].cells", "[M, N]"},
        BadCase{"too many cells", set_at("/panels/0/cells", {5000, 5000}), "panels[0].cells", "exceed the limit"},
        BadCase{"too many rays",
                [](json& j) {
                  j["panels"][0]["cells"] = {4096, 4096};
                  j["solver"]["samples_per_cell"] = 16;
                },
                "solver.samples_per_cell", "more than the limit"},
        BadCase{"non-unit u", set_at("/panels/0/u", {2, 0, 0}), "panels[0].u", "must be a unit vector"},
        BadCase{"parallel u and v", set_at("/panels/0/v", {1, 0, 0}), "panels[0].v", "must not be parallel"},
        BadCase{"oblique u and v", set_at("/panels/0/v", {0.6, 0, 0.8}), "panels[0].v", "must be orthogonal"},
        BadCase{"zero sun", set_at("/sun/direction_body", {0, 0, 0}), "sun.direction_body", "non-zero"},
        BadCase{"unknown sun model", set_at("/sun/model", "moon"), "sun.model", "is not one of"},
        BadCase{"unknown method", set_at("/solver/method", "magic"), "solver.method", "is not one of"},
        BadCase{"unknown body type", set_at("/body/0/type", "sphere"), "body[0].type", "is not one of"},
        BadCase{"face index out of range", set_at("/body/1/faces/0/2", 7), "body[1].faces[0][2]", "out of range"},
        BadCase{"negative face index", set_at("/body/1/faces/0/0", -1), "body[1].faces[0][0]", "out of range"},
        BadCase{"face with two indices", set_at("/body/1/faces/0", {0, 1}), "body[1].faces[0]", "three vertex"},
        BadCase{"vertex with two numbers", set_at("/body/1/vertices_m/1", {1, 0}), "body[1].vertices_m[1]",
                "three numbers"},
        BadCase{"only degenerate faces", set_at("/body/1/vertices_m/2", {2, 0, 0}), "body[1]", "no triangle"},
        BadCase{"no panels", set_at("/panels", json::array()), "panels", "at least one panel"},
        BadCase{"duplicate panel name", [](json& j) { j["panels"].push_back(j["panels"][0]); }, "panels[1].name",
                "duplicate"},
        BadCase{"unsafe panel name", set_at("/panels/0/name", "../x"), "panels[0].name", "letters"},
        BadCase{"too many samples", set_at("/solver/samples_per_cell", 17), "solver.samples_per_cell", "at most 16"},
        BadCase{"adaptive not a bool", set_at("/solver/adaptive", 1), "solver.adaptive", "true or false"},
        BadCase{"adaptive spacing", set_at("/solver/adaptive_spacing", 6), "solver.adaptive_spacing", "multiple of 4"},
        BadCase{"missing mesh file", set_at("/body/0", {{"type", "mesh"}, {"file", "nowhere/bus.obj"}}), "body[0].file",
                "not found"},
        BadCase{"bad mesh scale", set_at("/body/0", {{"type", "mesh"}, {"file", "x.obj"}, {"scale", 0}}),
                "body[0].scale", "must be a positive number"}));

class OrbitBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(OrbitBadInput, NamesTheKeyPath) { EXPECT_TRUE(refused(orbiting(), GetParam())) << GetParam().what; }

INSTANTIATE_TEST_SUITE_P(
    EveryClass, OrbitBadInput,
    ::testing::Values(
        BadCase{"malformed epoch", set_at("/epoch", "2026-13-01T00:00:00Z"), "epoch", "month"},
        BadCase{"impossible date", set_at("/epoch", "2026-02-30T00:00:00Z"), "epoch", ""},
        BadCase{"epoch not a string", set_at("/epoch", 2026), "epoch", "must be a string"},
        BadCase{"missing epoch", [](json& j) { j.erase("epoch"); }, "epoch", "missing required key"},
        BadCase{"missing orbit", [](json& j) { j.erase("orbit"); }, "orbit", "missing required key"},
        BadCase{"zero step", set_at("/step_s", 0), "step_s", "must be a positive number"},
        BadCase{"negative duration", set_at("/duration_s", -1), "duration_s", "must not be negative"},
        BadCase{"too many steps", set_at("/duration_s", 1e12), "step_s", "more than"},
        BadCase{"hyperbolic", set_at("/orbit/e", 1.0), "orbit.e", "[0, 1)"},
        BadCase{"inclination", set_at("/orbit/i_deg", 200), "orbit.i_deg", "[0, 180]"},
        BadCase{"inside the Earth", set_at("/orbit/a_m", 6000000), "orbit.a_m", "inside the Earth"},
        BadCase{"orbit type", set_at("/orbit/type", "sgp8"), "orbit.type", "is not one of"},
        BadCase{"j2 not a bool", set_at("/orbit/j2", "yes"), "orbit.j2", "true or false"},
        BadCase{"first mode after the epoch",
                set_at("/attitude", {{"modes", {{{"from", 60}, {"type", "nadir"}}}}}),
                "attitude.modes[0].from", "must begin at the epoch"},
        BadCase{"modes out of order",
                set_at("/attitude", {{"modes", {{{"from", 0}, {"type", "nadir"}}, {{"from", 0}, {"type", "nadir"}}}}}),
                "attitude.modes[1].from", "later than the mode before"},
        BadCase{"mode start not a time",
                set_at("/attitude", {{"modes", {{{"from", 0}, {"type", "nadir"}}, {{"from", "soon"}, {"type", "nadir"}}}}}),
                "attitude.modes[1].from", "ISO-8601"},
        BadCase{"mode without a start",
                set_at("/attitude", {{"modes", {{{"type", "nadir"}}}}}), "attitude.modes[0].from",
                "missing required key"},
        BadCase{"no modes", set_at("/attitude", {{"modes", json::array()}}), "attitude.modes",
                "at least one mode"},
        BadCase{"eclipse switch without its eclipse law",
                set_at("/attitude", {{"type", "eclipse_switch"}, {"sunlit", {{"type", "nadir"}}}}),
                "attitude.eclipse", "missing required key"},
        BadCase{"eclipse switch in an eclipse switch",
                [](json& j) {
                  j["attitude"] = {{"type", "eclipse_switch"},
                                   {"sunlit", {{"type", "eclipse_switch"}}},
                                   {"eclipse", {{"type", "nadir"}}}};
                },
                "attitude.sunlit", "one attitude law"},
        BadCase{"eclipse threshold",
                [](json& j) {
                  j["attitude"] = {
                      {"type", "eclipse_switch"}, {"sunlit", {{"type", "nadir"}}}, {"eclipse", {{"type", "nadir"}}}, {"below", 2}};
                },
                "attitude.below", "(0, 1]"},
        BadCase{"slew rate on one law", set_at("/attitude", {{"type", "nadir"}, {"max_rate_deg_s", 1}}),
                "attitude.max_rate_deg_s", "unknown key"},
        BadCase{"zero slew rate",
                set_at("/attitude", {{"max_rate_deg_s", 0}, {"modes", {{{"from", 0}, {"type", "nadir"}}}}}),
                "attitude.max_rate_deg_s", "positive"},
        BadCase{"sso without a local time",
                set_at("/orbit", {{"type", "sun_synchronous"}, {"altitude_km", 550}}), "orbit",
                "exactly one of \"ltan\""},
        BadCase{"sso with both local times",
                set_at("/orbit", {{"type", "sun_synchronous"}, {"altitude_km", 550}, {"ltan", "10:30"}, {"ltdn", "22:30"}}),
                "orbit", "exactly one of"},
        BadCase{"sso local time malformed",
                set_at("/orbit", {{"type", "sun_synchronous"}, {"altitude_km", 550}, {"ltan", "10h30"}}),
                "orbit.ltan", "HH:MM"},
        BadCase{"sso local time out of range",
                set_at("/orbit", {{"type", "sun_synchronous"}, {"altitude_km", 550}, {"ltan", "24:10"}}),
                "orbit.ltan", "HH:MM"},
        BadCase{"sso hours out of range",
                set_at("/orbit", {{"type", "sun_synchronous"}, {"altitude_km", 550}, {"ltan", 24}}),
                "orbit.ltan", "[0, 24)"},
        BadCase{"sso too high",
                set_at("/orbit", {{"type", "sun_synchronous"}, {"altitude_km", 7000}, {"ltan", "06:00"}}),
                "orbit.altitude_km", "sun-synchronous"},
        BadCase{"sso elements",
                set_at("/orbit", {{"type", "sun_synchronous"}, {"altitude_km", 550}, {"ltan", "06:00"}, {"i_deg", 98}}),
                "orbit.i_deg", "unknown key"},
        BadCase{"sso perigee in the Earth",
                set_at("/orbit", {{"type", "sun_synchronous"}, {"altitude_km", 550}, {"ltan", "06:00"}, {"e", 0.2}}),
                "orbit.e", "inside the Earth"},
        BadCase{"eclipse model", set_at("/eclipse/model", "umbral"), "eclipse.model", "is not one of"},
        BadCase{"negative atmosphere", set_at("/eclipse/atmosphere_m", -5), "eclipse.atmosphere_m",
                "[0, 1e6]"},
        BadCase{"non-unit quaternion",
                set_at("/attitude", {{"type", "inertial"}, {"q_body_gcrf", {1, 1, 0, 0}}}),
                "attitude.q_body_gcrf", "unit quaternion"},
        BadCase{"sun axes parallel",
                set_at("/attitude", {{"type", "sun"}, {"axis", {1, 0, 0}}, {"secondary_axis", {2, 0, 0}}}),
                "attitude.secondary_axis", "parallel"},
        BadCase{"steering type", set_at("/panels/0/steering/type", "three_axis"),
                "panels[0].steering.type", "is not one of"},
        BadCase{"hinge along normal",
                set_at("/panels/0/steering/axis", {0, -1, 0}),
                "panels[0].steering.axis", "normal"},
        BadCase{"limits reversed", set_at("/panels/0/steering/min_deg", 100),
                "panels[0].steering.max_deg", "min_deg"},
        BadCase{"limit out of range", set_at("/panels/0/steering/max_deg", 270),
                "panels[0].steering.max_deg", "[-180, 180]"},
        BadCase{"zero rate", set_at("/panels/0/steering/max_rate_deg_s", 0),
                "panels[0].steering.max_rate_deg_s", "positive"},
        BadCase{"two-axis without axis2", set_at("/panels/0/steering/type", "two_axis"),
                "panels[0].steering.axis2", "missing"},
        BadCase{"orbit with a fixed sun",
                set_at("/sun", {{"model", "fixed"}, {"direction_body", {1, 0, 0}}}),
                "orbit", "moving Sun"},
        BadCase{"direction with a model",
                set_at("/sun/direction_body", {1, 0, 0}),
                "sun.direction_body", "unknown key"},
        BadCase{"body beside spacecraft", set_at("/spacecraft", json::array()), "body",
                "inside each entry"}));

TEST(ScenarioBadInput, InvalidJsonNamesLineAndColumn) {
  EXPECT_TRUE(
      test::throws_input_error([] { parse_scenario("{\n  \"name\": \"x\",\n  \"sun\": {,}\n}", "bad.json", "."); },
                               {.file = "bad.json", .location = "line 3, column 11", .words = {"invalid JSON"}}));
  EXPECT_THROW(parse_scenario("", "empty.json", "."), InputError);
  EXPECT_THROW(parse_scenario("{\"a\": NaN}", "nan.json", "."), InputError);
  EXPECT_THROW(parse_scenario("[1, 2", "cut.json", "."), InputError);
  EXPECT_THROW(parse_scenario("{\"name\": \"\xff\"}", "utf8.json", "."), InputError);
}

// A key that names an enum value refuses any other name with exactly its table's names, in the
// table's order (enum_names.hpp): the message cannot drift from what the reader accepts.
TEST(ScenarioBadInput, AnEnumChoiceListsExactlyItsTablesNames) {
  struct Choice {
    const char* key;
    std::function<void(json&)> set;  // puts "bogus" at `key`
    std::string names;               // the table's names, as the message joins them
  };
  const std::vector<Choice> choices = {
      {"sun.model", set_at("/sun/model", "bogus"), kSunModelNames.joined(" ")},
      {"solver.method", set_at("/solver/method", "bogus"), kSolverMethodNames.joined(" ")},
      {"eclipse.model", set_at("/eclipse/model", "bogus"), kEclipseModelNames.joined(" ")},
      {"eclipse.earth", set_at("/eclipse/earth", "bogus"), kEarthShapeNames.joined(" ")},
      {"attitude.type", set_at("/attitude", {{"type", "bogus"}}), kAttitudeTypeNames.joined(" ")},
      {"attitude.secondary", set_at("/attitude", {{"type", "sun"}, {"secondary", "bogus"}}),
       kAttitudeSecondaryNames.joined(" ")},
      {"panels[0].steering.type", set_at("/panels/0/steering", {{"type", "bogus"}}), kSteeringTypeNames.joined(" ")},
      {"panels[0].electrical.mode",
       [](json& j) {
         j["panels"][0]["electrical"] = {{"strings", {{"layout", "rows"}, {"cells_per_string", 100}}},
                                         {"mode", "bogus"}};
       },
       kElectricalModeNames.joined(" ")},
  };
  for (const Choice& c : choices) {
    json j = orbiting();
    c.set(j);
    try {
      parse(j);
      ADD_FAILURE() << c.key << ": accepted \"bogus\"";
    } catch (const InputError& e) {
      EXPECT_EQ(e.location(), c.key);
      EXPECT_EQ(e.message(), "'bogus' is not one of: " + c.names) << c.key;
    }
  }
}

TEST(ScenarioBadInput, HugeNumberIsNotFinite) {
  const std::string text = test::edited(example().dump(), "\"length_m\":2.0", "\"length_m\":1e999");
  EXPECT_TRUE(test::throws_input_error([&] { parse_scenario(text, "demo.json", "."); },
                                       {.file = "demo.json", .words = {"1e999"}}));
}

class ScenarioFiles : public ::testing::Test {
 protected:
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("umbra_scen_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  void SetUp() override { std::filesystem::create_directories(dir / "meshes"); }
  void TearDown() override { std::filesystem::remove_all(dir); }
};

TEST_F(ScenarioFiles, MeshPathsResolveAgainstTheScenarioFolder) {
  std::ofstream(dir / "meshes" / "tri.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  json j = example();
  j["body"][1] = {{"type", "mesh"}, {"file", "meshes/tri.obj"}, {"scale", 2.0}, {"offset_m", {0, 0, 1}}};
  std::ofstream(dir / "s.json") << j.dump();
  const Scenario s = load_scenario(dir / "s.json");
  const Spacecraft& sc = s.spacecraft[0].spacecraft;
  ASSERT_EQ(sc.parts.size(), 2u);
  EXPECT_NEAR(sc.parts[1].mesh.face_areas()[0], 2.0, 1e-12);
  EXPECT_NEAR(sc.parts[1].mesh.bounds().min().z(), 1.0, 1e-12);
}

TEST_F(ScenarioFiles, UnreadableObjNamesTheKeyAndTheMeshFile) {
  std::ofstream(dir / "meshes" / "junk.obj") << "this is not a mesh\n";
  json j = example();
  j["body"][1] = {{"type", "mesh"}, {"file", "meshes/junk.obj"}};
  std::ofstream(dir / "s.json") << j.dump();
  EXPECT_TRUE(test::throws_input_error([&] { load_scenario(dir / "s.json"); },
                                       {.location = "body[1].file", .words = {"junk.obj", "unreadable OBJ"}}));
}

TEST_F(ScenarioFiles, MissingScenarioFile) {
  EXPECT_THROW(load_scenario(dir / "nope.json"), InputError);
  EXPECT_THROW(load_scenario(dir), InputError);  // a folder, not a file
}

bool warned(const Scenario& s, const std::vector<std::string>& words) {
  for (const std::string& w : s.warnings) {
    if (std::all_of(words.begin(), words.end(), [&](const std::string& x) { return w.find(x) != std::string::npos; }))
      return true;
  }
  return false;
}

json with_panel(json j, const std::string& name, const Vec3& origin, const Vec3& u, const Vec3& v) {
  j["panels"].push_back({{"name", name},
                         {"origin_m", {origin.x(), origin.y(), origin.z()}},
                         {"u", {u.x(), u.y(), u.z()}},
                         {"v", {v.x(), v.y(), v.z()}},
                         {"length_m", 0.5},
                         {"width_m", 0.5},
                         {"cells", {2, 2}}});
  return j;
}

TEST(ScenarioWarnings, PanelInsideTheBodyWarns) {
  // The example's box spans [-0.5, 0.5] x [-0.5, 0.5] x [-0.75, 0.75]; its wing is outside.
  const Scenario inside = parse(with_panel(example(), "buried", {-0.25, -0.25, 0}, Vec3::UnitX(), Vec3::UnitY()));
  EXPECT_TRUE(warned(inside, {"'buried'", "inside body part 'part0'"}));
  EXPECT_FALSE(warned(inside, {"'wing_py'"}));
  // Flush on the top face: lit face out is meant (a body-mounted panel), lit face in is not.
  const Scenario out = parse(with_panel(example(), "top", {-0.25, -0.25, 0.75}, Vec3::UnitX(), Vec3::UnitY()));
  EXPECT_TRUE(out.warnings.empty()) << out.warnings.front();
  const Scenario in = parse(with_panel(example(), "top", {-0.25, -0.25, 0.75}, Vec3::UnitY(), Vec3::UnitX()));
  EXPECT_TRUE(warned(in, {"'top'", "inside body part"}));
}

TEST(ScenarioWarnings, CoincidentPanelsWarn) {
  // A copy of the wing on top of it, and (allowed) one back to back with it.
  json j = example();
  j["panels"].push_back(j["panels"][0]);
  j["panels"][1]["name"] = "wing_copy";
  const Scenario twice = parse(j);
  EXPECT_TRUE(warned(twice, {"'wing_py' and 'wing_copy'", "on top of each other"}));
  j["panels"][1]["origin_m"] = {-1, 0.6, 0.5};
  j["panels"][1]["v"] = {0, 0, -1};  // the same rectangle, lit face the other way
  EXPECT_TRUE(parse(j).warnings.empty());
  // Parallel but a millimetre apart is two panels, not one twice.
  j["panels"][1]["origin_m"] = {-1, 0.601, -0.5};
  j["panels"][1]["v"] = {0, 0, 1};
  EXPECT_TRUE(parse(j).warnings.empty());
}

TEST_F(ScenarioFiles, MeshScaleTooLargeBlamesTheScale) {
  // parts.gltf is in metres; "scale": 1000 (as if it were millimetres) makes a 1 m panel 1 km.
  const std::filesystem::path meshes = std::filesystem::path(UMBRA_TEST_DATA_DIR) / "meshes";
  json j = example();
  j["body"][1] = {{"type", "mesh"},
                  {"file", (meshes / "parts.gltf").string()},
                  {"scale", 1000},
                  {"panels_from_mesh", {{"match", "panel_a"}, {"cells_per_m", {50, 50}}}}};
  EXPECT_TRUE(test::throws_input_error([&] { parse(j); },
                                       {.location = "body[1].scale", .words = {"panel_a", "1000 x 1000 m", "scale"}}));
  // Without a "scale", the density is blamed, and the hint says what "scale" is for.
  j["body"][1].erase("scale");
  j["body"][1]["panels_from_mesh"]["cells_per_m"] = {50000, 50000};
  EXPECT_TRUE(test::throws_input_error(
      [&] { parse(j); }, {.location = "body[1].panels_from_mesh.cells_per_m", .words = {"1 x 1 m", "\"scale\""}}));
}

TEST_F(ScenarioFiles, SuspiciousSizesAndStepsAreWarnedAbout) {
  // A mesh in millimetres read as metres: a 1 m box becomes 1000 m; the warning names the part,
  // its size and the fix. With the scale, no warning.
  const std::filesystem::path meshes = std::filesystem::path(UMBRA_TEST_DATA_DIR) / "meshes";
  json j = example();
  j["body"][1] = {{"type", "mesh"}, {"file", (meshes / "box_mm.gltf").string()}};
  EXPECT_TRUE(warned(parse(j), {"body[1] (mesh '", "box_mm.gltf", "m across, more than 100 m", "\"scale\": 0.001"}))
      << parse(j).warnings.size();
  j["body"][1]["scale"] = 0.001;
  EXPECT_TRUE(parse(j).warnings.empty()) << parse(j).warnings.front();
  // A panel 2000 m long (a length in millimetres).
  j = example();
  j["panels"][0]["length_m"] = 2000;
  j["panels"][0]["cells"] = {20, 1};
  EXPECT_TRUE(warned(parse(j), {"panels[0] (panel 'wing_py') is 2000 m across", "metres?"}));
  // A box part as large.
  j = example();
  j["body"][0]["size_m"] = {1, 1, 150};
  EXPECT_TRUE(warned(parse(j), {"body[0] (box 'part0') is 150 m across"}));
  // A step longer than the run: the run is its first instant.
  j = orbiting();
  j["step_s"] = 900;
  EXPECT_TRUE(warned(parse(j), {"step_s", "longer than the run", "first instant only"}));
  j["step_s"] = 600;  // the run's two ends: no warning
  EXPECT_TRUE(parse(j).warnings.empty());
}

TEST(Scenario, SunAttitudeWithoutAxisIsWarnedAbout) {
  // The default, +x, is named; in a mode schedule the warning names the mode.
  json j = orbiting();
  j["attitude"] = {{"type", "sun"}};
  EXPECT_TRUE(warned(parse(j), {"attitude: a \"sun\" attitude without \"axis\" points body +x at the Sun"}));
  j["attitude"]["axis"] = {1, 0, 0};
  EXPECT_TRUE(parse(j).warnings.empty());
  j["attitude"] = {{"modes", {{{"from", 0}, {"type", "nadir"}}, {{"from", 60}, {"type", "sun"}}}}};
  ASSERT_EQ(parse(j).warnings.size(), 1u);
  EXPECT_EQ(parse(j).warnings[0].rfind("attitude.modes[1]: a \"sun\" attitude without \"axis\"", 0), 0u)
      << parse(j).warnings[0];
}

TEST_F(ScenarioFiles, FolderIsSaidToBeAFolder) {
  for (const char* type : {"mesh", "oem"}) {
    json j = std::string(type) == "mesh" ? example() : orbiting();
    if (std::string(type) == "mesh") {
      j["body"][1] = {{"type", "mesh"}, {"file", "."}};
    } else {
      j["orbit"] = {{"type", "oem"}, {"file", "."}};
    }
    std::ofstream(dir / "s.json") << j.dump();
    const std::string where = std::string(type) == "mesh" ? "body[1].file" : "orbit.file";
    EXPECT_TRUE(
        test::throws_input_error([&] { load_scenario(dir / "s.json"); }, {.location = where, .words = {"is a folder"}}))
        << type;
  }
}

}  // namespace
}  // namespace umbra
