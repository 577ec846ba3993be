#include "umbra/flight/tle.hpp"

#include "umbra/flight/eclipse.hpp"
#include "umbra/scenario/scenario.hpp"
#include "umbra/flight/sgp4.hpp"
#include "umbra/scenario/simulation.hpp"
#include "umbra/flight/sun.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "support/input_error.hpp"

namespace umbra {
namespace {

const std::string kTleDir = std::string(UMBRA_TEST_DATA_DIR) + "/tle";

// The paper's TEME example (Vallado et al. 2006, SGP4-VER.TLE, catalogue number 5), checksums valid.
const std::string kLine1 = "1 00005U 58002B   00179.78495062  .00000023  00000-0  28098-4 0  4753";
const std::string kLine2 = "2 00005  34.2682 348.7242 1859667 331.7664  19.3264 10.82419157413667";

// Replaces column `col` (1-based) and re-computes the checksum unless told not to.
std::string with(std::string line, int col, const std::string& text, bool fix_checksum = true) {
  line.replace(col - 1, text.size(), text);
  if (fix_checksum) line[68] = static_cast<char>('0' + tle_checksum(line));
  return line;
}

TleError parse_error(const std::string& l1, const std::string& l2) {
  try {
    parse_tle(l1, l2);
  } catch (const TleError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a TleError for\n" << l1 << "\n" << l2;
  return TleError("", 0, 0, 0, "");
}

TEST(Tle, ParsesEveryField) {
  const TleElements t = parse_tle(kLine1, kLine2);
  EXPECT_EQ(t.catalog_number, 5);
  EXPECT_EQ(t.classification, 'U');
  EXPECT_EQ(t.international_designator, "58002B");
  EXPECT_EQ(t.epoch_year, 2000);
  EXPECT_DOUBLE_EQ(t.epoch_day, 179.78495062);
  EXPECT_DOUBLE_EQ(t.ndot_over_2_rev_day2, 0.00000023);
  EXPECT_DOUBLE_EQ(t.nddot_over_6_rev_day3, 0.0);
  EXPECT_NEAR(t.bstar_per_er, 0.28098e-4, 1e-19);
  EXPECT_EQ(t.ephemeris_type, 0);
  EXPECT_EQ(t.element_set_number, 475);
  EXPECT_DOUBLE_EQ(t.inclination_deg, 34.2682);
  EXPECT_DOUBLE_EQ(t.raan_deg, 348.7242);
  EXPECT_DOUBLE_EQ(t.eccentricity, 0.1859667);
  EXPECT_DOUBLE_EQ(t.arg_perigee_deg, 331.7664);
  EXPECT_DOUBLE_EQ(t.mean_anomaly_deg, 19.3264);
  EXPECT_DOUBLE_EQ(t.mean_motion_rev_day, 10.82419157);
  EXPECT_EQ(t.revolution_number, 41366);
  // Day 179.78495062 of 2000 (a leap year) is June 27, 18:50:19.733568 UTC (tcppver.out prints
  // 2000-06-28 00:50:19.733571 for t = 360 min).
  EXPECT_NEAR(t.epoch - Epoch::from_utc(2000, 6, 27, 18, 50, 19.733568), 0.0, 1e-5);
  // JD 2451723.28495062 - 2433281.5
  EXPECT_NEAR(t.epoch_days_since_1950, 18441.78495062, 1e-9);
}

TEST(Tle, ExponentFieldsAndNegativeValues) {
  // SGP4-VER.TLE, catalogue number 16925: negative nddot "-30915-6", bstar "18784-3".
  const TleElements t = parse_tle("1 16925U 86065D   06151.67415771  .02550794 -30915-6  18784-3 0  4486",
                                  "2 16925  62.0906 295.0239 5596327 245.1593  47.9690  4.88511875148616");
  EXPECT_NEAR(t.nddot_over_6_rev_day3, -0.30915e-6, 1e-20);
  EXPECT_NEAR(t.bstar_per_er, 0.18784e-3, 1e-18);
  EXPECT_EQ(t.epoch_year, 2006);
  // Space-Track's current form "00000+0" and a negative B* (Sentinel-2B, epoch 2026-10-01).
  const TleElements s = parse_tle("1 42063U 17013A   26274.29142365 -.00000116  00000+0 -27532-4 0  9992",
                                  "2 42063  98.5698 347.5416 0001144  87.9623 272.1691 14.30816959499812");
  EXPECT_NEAR(s.bstar_per_er, -0.27532e-4, 1e-19);
  EXPECT_NEAR(s.ndot_over_2_rev_day2, -0.00000116, 1e-20);
  EXPECT_EQ(s.epoch_year, 2026);
  // Two-digit years 57..99 are the 1900s.
  const TleElements old = parse_tle(with(kLine1, 19, "98"), kLine2);
  EXPECT_EQ(old.epoch_year, 1998);
}

TEST(Tle, ChecksumErrorNamesLineAndColumn) {
  std::string bad1 = kLine1;
  bad1[68] = '7';  // expected 3
  TleError e = parse_error(bad1, kLine2);
  EXPECT_EQ(e.tle_line(), 1);
  EXPECT_EQ(e.column(), 69);
  EXPECT_EQ(e.location(), "line 1, column 69");
  EXPECT_EQ(e.message(), "checksum is 7, expected 3");
  EXPECT_NE(std::string(e.what()).find("line 1, column 69: checksum is 7, expected 3"), std::string::npos) << e.what();

  std::string bad2 = kLine2;
  bad2[68] = '0';  // expected 7
  e = parse_error(kLine1, bad2);
  EXPECT_EQ(e.tle_line(), 2);
  EXPECT_EQ(e.column(), 69);
  EXPECT_EQ(e.message(), "checksum is 0, expected 7");
  EXPECT_EQ(e.reason(), "checksum is 0, expected 7 (column 69)");

  // A changed digit elsewhere breaks the checksum too (the point of it).
  e = parse_error(with(kLine2, 10, "5", false), kLine2);
  EXPECT_EQ(e.tle_line(), 1);  // line 2 text given as line 1: wrong line number first
  e = parse_error(kLine1, with(kLine2, 10, "5", false));
  EXPECT_EQ(e.tle_line(), 2);
  EXPECT_NE(e.message().find("checksum"), std::string::npos);
  // '-' counts 1: "-.00000084" vs " .00000084" differ by one in the sum.
  EXPECT_EQ(tle_checksum("1 04632U 70093B   04031.91070959 -.00000084  00000-0  10000-3 0  995"), 5);
  // Without verification a wrong checksum passes (hand-edited test sets).
  EXPECT_NO_THROW(parse_tle(bad1, kLine2, TleParseOptions{false, "<test>", 1}));
}

TEST(Tle, WrongLineNumbers) {
  TleError e = parse_error(kLine2, kLine1);
  EXPECT_EQ(e.tle_line(), 1);
  EXPECT_EQ(e.column(), 1);
  EXPECT_EQ(e.message(), "line 1 must start with '1', not '2'");
  e = parse_error(kLine1, kLine1);
  EXPECT_EQ(e.tle_line(), 2);
  EXPECT_EQ(e.message(), "line 2 must start with '2', not '1'");
  e = parse_error(kLine1, "");
  EXPECT_EQ(e.tle_line(), 2);
  EXPECT_NE(e.message().find("empty"), std::string::npos);
}

TEST(Tle, MalformedFields) {
  // Short line.
  const TleError e = parse_error(kLine1.substr(0, 60), kLine2);
  EXPECT_EQ(e.tle_line(), 1);
  EXPECT_EQ(e.column(), 61);
  EXPECT_EQ(e.message(), "line has 60 characters, needs 69");
  // One bad field each, the checksum fixed so that the field check is what fails: the line and the
  // column the error names, and what its message says (if anything is asked of it).
  struct BadField {
    const char* what;
    std::string line1, line2;
    int tle_line, column;
    const char* words;
  };
  const std::vector<BadField> cases = {
      {"letters in a number", kLine1, with(kLine2, 9, " 34.2x82"), 2, 9,
       "inclination ' 34.2x82' (columns 9-16) is not a decimal number"},
      {"out-of-range angle", kLine1, with(kLine2, 9, "184.2682"), 2, 9, "must be in [0, 180] degrees"},
      {"a field shifted onto a separator", with(kLine1, 18, "000179.7849506"), kLine2, 1, 18, "must be blank"},
      {"bad exponent field", with(kLine1, 54, " 28098x4"), kLine2, 1, 54, "B* drag term"},
      {"eccentricity with a sign", kLine1, with(kLine2, 27, "-859667"), 2, 27, "eccentricity"},
      {"day 366 in a common year", with(kLine1, 19, "01366.78495062"), kLine2, 1, 21, "epoch day"},
      {"zero mean motion", kLine1, with(kLine2, 53, " 0.00000000"), 2, 53, ""},
      {"classification", with(kLine1, 8, "X"), kLine2, 1, 8, ""},
  };
  for (const BadField& c : cases) {
    const TleError bad = parse_error(c.line1, c.line2);
    EXPECT_EQ(bad.tle_line(), c.tle_line) << c.what;
    EXPECT_EQ(bad.column(), c.column) << c.what;
    EXPECT_NE(bad.message().find(c.words), std::string::npos) << c.what << ": " << bad.message();
  }
}

TEST(Tle, CatalogueNumbersMustMatch) {
  const TleError e = parse_error(kLine1, with(kLine2, 3, "00006"));
  EXPECT_EQ(e.tle_line(), 2);
  EXPECT_EQ(e.column(), 3);
  EXPECT_EQ(e.message(), "catalogue number 6 differs from line 1's 5");
}

TEST(Tle, Alpha5CatalogueNumbers) {
  // Space-Track's Alpha-5: A = 10 ... H = 17, J = 18 (no I), ..., P = 23 (no O), Z = 33.
  EXPECT_EQ(parse_tle(with(kLine1, 3, "A0005"), with(kLine2, 3, "A0005")).catalog_number, 100005);
  EXPECT_EQ(parse_tle(with(kLine1, 3, "J1234"), with(kLine2, 3, "J1234")).catalog_number, 181234);
  EXPECT_EQ(parse_tle(with(kLine1, 3, "Z9999"), with(kLine2, 3, "Z9999")).catalog_number, 339999);
  EXPECT_THROW(parse_tle(with(kLine1, 3, "I0005"), with(kLine2, 3, "I0005")), TleError);
}

TEST(TleFile, ThreeLineSetsPickedByNameOrCatalogue) {
  const std::vector<TleElements> sets = load_tle_file(kTleDir + "/sentinel2.tle");
  ASSERT_EQ(sets.size(), 2u);
  EXPECT_EQ(sets[0].name, "SENTINEL-2A");
  EXPECT_EQ(sets[1].name, "SENTINEL-2B");
  EXPECT_EQ(find_tle_by_name(sets, "SENTINEL-2B", "f").catalog_number, 42063);
  EXPECT_EQ(find_tle_by_name(sets, "  SENTINEL-2A ", "f").catalog_number, 40697);
  EXPECT_EQ(find_tle_by_catalog(sets, 42063, "f").name, "SENTINEL-2B");
  EXPECT_TRUE(test::throws_input_error(
      [&] { (void)find_tle_by_name(sets, "SENTINEL-2C", "sats.tle"); },
      {.file = "sats.tle", .words = {"no element set named 'SENTINEL-2C'", "'SENTINEL-2A' 40697"}}));
  EXPECT_THROW(find_tle_by_catalog(sets, 25544, "f"), InputError);
}

TEST(TleFile, TwoAndThreeLineFormsCommentsAndLineNumbers) {
  // Mixed: "0 NAME" titles (Space-Track 3le), a bare 2-line set, comments and blank lines.
  const std::string text = "# a comment\n\n0 FIRST\n" + kLine1 + "\r\n" + kLine2 + "\r\n" + kLine1 + "\n" + kLine2 +
                           "\nSECOND\n" + with(kLine1, 19, "01") + "\n" + with(kLine2, 9, " 34.2683") + "\n";
  const std::vector<TleElements> sets = parse_tle_text(text);
  ASSERT_EQ(sets.size(), 3u);
  EXPECT_EQ(sets[0].name, "FIRST");
  EXPECT_EQ(sets[1].name, "");
  EXPECT_EQ(sets[2].name, "SECOND");
  // Same name or number twice: the latest epoch wins.
  EXPECT_EQ(find_tle_by_catalog(sets, 5, "t").name, "SECOND");

  // Errors carry the file's line number.
  std::string broken = kLine2;
  broken[68] = '0';
  const std::string bad = "0 FIRST\n" + kLine1 + "\n" + kLine2 + "\nSECOND\n" + kLine1 + "\n" + broken + "\n";
  TleParseOptions options;
  options.source = "sats.tle";
  try {
    parse_tle_text(bad, options);
    FAIL();
  } catch (const TleError& e) {
    EXPECT_EQ(e.tle_line(), 2);
    EXPECT_STREQ(e.what(), "sats.tle: line 6, column 69: checksum is 0, expected 7");
  }
  // A title without its lines.
  EXPECT_THROW(parse_tle_text("LONELY\n" + kLine2 + "\n"), TleError);
  EXPECT_THROW(parse_tle_text(kLine1 + "\n"), TleError);
  // No such file.
  EXPECT_THROW(load_tle_file(kTleDir + "/missing.tle"), InputError);
}

TEST(TleFile, VerificationSetChecksums) {
  // Every set of SGP4-VER.TLE passes the checksum except the three the paper's authors edited by
  // hand (33333, 33334, 33335); the extra start/stop/step columns after 69 are ignored.
  std::ifstream in(kTleDir + "/SGP4-VER.TLE");
  ASSERT_TRUE(in);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  int good = 0, bad = 0;
  for (size_t k = 0; k + 1 < lines.size(); ++k) {
    if (lines[k].rfind("1 ", 0) != 0) continue;
    try {
      parse_tle(lines[k], lines[k + 1]);
      ++good;
    } catch (const TleError& e) {
      EXPECT_NE(e.message().find("checksum"), std::string::npos) << e.what();
      const int catalog = std::stoi(lines[k].substr(2, 5));
      EXPECT_TRUE(catalog == 33333 || catalog == 33334 || catalog == 33335) << e.what();
      ++bad;
    }
  }
  EXPECT_EQ(good, 30);
  EXPECT_EQ(bad, 3);
}

// ---- Scenario wiring: "orbit": {"type": "tle", ...} ----------------------------------------------

const std::string kS2aLine1 = "1 40697U 15028A   24187.21454778  .00000211  00000-0  96982-4 0  9994";
const std::string kS2aLine2 = "2 40697  98.5684 261.2278 0001234  95.4779 264.6545 14.30817758471926";

std::string scenario_with_orbit(const std::string& orbit_json, const std::string& epoch = "2024-07-05T06:00:00Z") {
  return R"({"epoch": ")" + epoch + R"(", "duration_s": 600, "step_s": 60, "sun": {"model": "precise"},
    "orbit": )" +
         orbit_json + R"(,
    "body": [{"type": "box", "size_m": [1, 1, 1]}],
    "panels": [{"name": "p", "origin_m": [-0.5, -0.5, 0.6], "u": [1, 0, 0], "v": [0, 1, 0],
                "length_m": 1, "width_m": 1, "cells": [2, 2]}]})";
}

Scenario parse_with_orbit(const std::string& orbit_json, const std::string& epoch = "2024-07-05T06:00:00Z") {
  return parse_scenario(scenario_with_orbit(orbit_json, epoch), "test.json", kTleDir);
}

InputError scenario_error(const std::string& orbit_json) {
  try {
    parse_with_orbit(orbit_json);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected an InputError for " << orbit_json;
  return InputError("", "", "");
}

TEST(TleScenario, InlineLinesGiveATlePropagator) {
  const Scenario s =
      parse_with_orbit(R"({"type": "tle", "line1": ")" + kS2aLine1 + R"(", "line2": ")" + kS2aLine2 + R"("})");
  ASSERT_EQ(s.spacecraft.size(), 1u);
  const SpacecraftConfig& sc = s.spacecraft[0];
  EXPECT_FALSE(sc.orbit.has_value()) << "the Keplerian elements stay empty for a TLE";
  const auto* tle = dynamic_cast<const TlePropagator*>(sc.propagator.get());
  ASSERT_NE(tle, nullptr);
  EXPECT_EQ(tle->elements().catalog_number, 40697);
  const TlePropagator direct(parse_tle(kS2aLine1, kS2aLine2));
  const StateVector a = sc.propagator->state_gcrf(*s.epoch), b = direct.state_gcrf(*s.epoch);
  EXPECT_EQ(a.r_m, b.r_m);
  // Sentinel-2A: 786 km altitude, ~7.45 km/s.
  EXPECT_NEAR(a.r_m.norm() - kEarthEquatorialRadius_m, 786e3, 25e3);
  EXPECT_NEAR(a.v_mps.norm(), 7450.0, 30.0);
  EXPECT_TRUE(s.warnings.empty());
}

TEST(TleScenario, FilePickedByNameOrCatalogue) {
  const Scenario by_name = parse_with_orbit(R"({"type": "tle", "file": "sentinel2.tle", "name": "SENTINEL-2B"})");
  const Scenario by_number = parse_with_orbit(R"({"type": "tle", "file": "sentinel2.tle", "catalog": 42063})");
  const auto* a = dynamic_cast<const TlePropagator*>(by_name.spacecraft[0].propagator.get());
  const auto* b = dynamic_cast<const TlePropagator*>(by_number.spacecraft[0].propagator.get());
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->elements().name, "SENTINEL-2B");
  EXPECT_EQ(b->elements().catalog_number, 42063);
  EXPECT_EQ(a->state_gcrf(*by_name.epoch).r_m, b->state_gcrf(*by_name.epoch).r_m);
}

TEST(TleScenario, NamesMatchIgnoringCase) {
  // The file lists SENTINEL-2A and SENTINEL-2B in capitals, as catalogues print them.
  for (const char* typed : {"sentinel-2b", "Sentinel-2B", " SENTINEL-2b "}) {
    const Scenario s =
        parse_with_orbit(std::string(R"({"type": "tle", "file": "sentinel2.tle", "name": ")") + typed + R"("})");
    const auto* tle = dynamic_cast<const TlePropagator*>(s.spacecraft[0].propagator.get());
    ASSERT_NE(tle, nullptr) << typed;
    EXPECT_EQ(tle->elements().name, "SENTINEL-2B") << typed;
    EXPECT_EQ(tle->elements().catalog_number, 42063) << typed;
  }
  // A name that is not there in any case is still refused, with the names that are.
  const InputError e = scenario_error(R"({"type": "tle", "file": "sentinel2.tle", "name": "sentinel-2c"})");
  EXPECT_EQ(e.location(), "orbit.name");
  EXPECT_NE(e.message().find("SENTINEL-2A"), std::string::npos) << e.what();
}

TEST(TleScenario, FolderIsSaidToBeAFolder) {
  const InputError e = scenario_error(R"({"type": "tle", "file": ".", "name": "X"})");
  EXPECT_EQ(e.location(), "orbit.file");
  EXPECT_NE(e.message().find("is a folder"), std::string::npos) << e.what();
  EXPECT_EQ(e.message().find("not found"), std::string::npos) << e.what();
}

TEST(TleScenario, ErrorsNameTheKey) {
  std::string bad2 = kS2aLine2;
  bad2[68] = '0';  // expected 6
  InputError e = scenario_error(R"({"type": "tle", "line1": ")" + kS2aLine1 + R"(", "line2": ")" + bad2 + R"("})");
  EXPECT_EQ(e.file(), "test.json");
  EXPECT_EQ(e.location(), "orbit.line2");
  EXPECT_EQ(e.message(), "checksum is 0, expected 6 (column 69)");

  e = scenario_error(R"({"type": "tle", "line1": ")" + kS2aLine2 + R"(", "line2": ")" + kS2aLine2 + R"("})");
  EXPECT_EQ(e.location(), "orbit.line1");
  EXPECT_NE(e.message().find("must start with '1'"), std::string::npos) << e.what();

  e = scenario_error(R"({"type": "tle", "line1": ")" + kS2aLine1 + R"("})");
  EXPECT_EQ(e.location(), "orbit.line2");
  EXPECT_EQ(e.message(), "missing required key");

  e = scenario_error(R"({"type": "tle", "file": "sentinel2.tle"})");
  EXPECT_EQ(e.location(), "orbit");
  EXPECT_NE(e.message().find("holds 2 element sets"), std::string::npos) << e.what();

  e = scenario_error(R"({"type": "tle", "file": "sentinel2.tle", "name": "SENTINEL-2C"})");
  EXPECT_EQ(e.location(), "orbit.name");
  EXPECT_NE(e.message().find("no element set named 'SENTINEL-2C'"), std::string::npos) << e.what();

  e = scenario_error(R"({"type": "tle", "file": "sentinel2.tle", "catalog": 25544})");
  EXPECT_EQ(e.location(), "orbit.catalog");

  e = scenario_error(R"({"type": "tle", "file": "sentinel2.tle", "name": "SENTINEL-2A", "catalog": 40697})");
  EXPECT_EQ(e.location(), "orbit.catalog");

  e = scenario_error(R"({"type": "tle", "file": "nothing_here.tle", "name": "X"})");
  EXPECT_EQ(e.location(), "orbit.file");
  EXPECT_NE(e.message().find("no such TLE file"), std::string::npos) << e.what();

  e = scenario_error(R"({"type": "tle", "line1": "x", "line2": "y", "lines": 2})");
  EXPECT_EQ(e.location(), "orbit.lines");  // stray key, with the closest allowed one suggested

  // Verification case 33334 (SGP4-VER.TLE, checksums re-computed: the authors edited it by hand)
  // fails at its epoch with error 3: the message names the orbit and the cause.
  std::ifstream in(kTleDir + "/SGP4-VER.TLE");
  std::string l1, l2;
  for (std::string l; std::getline(in, l);) {
    if (l.rfind("1 33334", 0) == 0) {
      l1 = with(l.substr(0, 69), 1, "1");
      std::getline(in, l2);
      l2 = with(l2.substr(0, 69), 1, "2");
    }
  }
  ASSERT_FALSE(l1.empty());
  e = scenario_error(R"({"type": "tle", "line1": ")" + l1 + R"(", "line2": ")" + l2 + R"("})");
  EXPECT_EQ(e.location(), "orbit");
  std::printf("%s\n", e.what());
  EXPECT_NE(e.message().find("SGP4 cannot start"), std::string::npos) << e.what();
}

TEST(TleScenario, DecayDuringTheRunIsAnInputErrorNamingTheOrbit) {
  // SGP4-VER.TLE case 28872 (perigee ~ 100 km, huge drag) decays 55 min after its epoch
  // (2005-11-29T00:28:58Z): the scenario parses, the step that reaches the decay throws an
  // InputError with the scenario's file and key path, not a NaN state.
  const Scenario s = parse_with_orbit(
      R"({"type": "tle", "line1": "1 28872U 05037B   05333.02012661  .25992681  00000-0  24476-3 0  1534",
                         "line2": "2 28872  96.4736 157.9986 0303955 244.0492 110.6523 16.46015938 10708"})",
      "2005-11-29T00:29:00Z");
  const SpacecraftTimeline timeline(s, 0);
  EXPECT_NO_THROW(timeline.state(0, {}));
  try {
    timeline.state_at(*s.epoch + 3600.0);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "test.json");
    EXPECT_EQ(e.location(), "orbit");
    EXPECT_NE(e.message().find("28872"), std::string::npos) << e.what();
    EXPECT_NE(e.message().find("decayed"), std::string::npos) << e.what();
    const auto* sgp4 = dynamic_cast<const Sgp4Error*>(&e);
    ASSERT_NE(sgp4, nullptr);
    EXPECT_EQ(sgp4->status(), Sgp4Status::decayed);
  }
}

TEST(TleScenario, OldElementSetWarns) {
  const Scenario s = parse_with_orbit(
      R"({"type": "tle", "line1": ")" + kS2aLine1 + R"(", "line2": ")" + kS2aLine2 + R"("})", "2024-09-05T00:00:00Z");
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("days from the TLE epoch"), std::string::npos) << s.warnings[0];
}

// ---- Done-when: eclipse times of the real-TLE example against an independent conical shadow ----

// The conical shadow from first principles, for one instant: the Earth (sphere of the WGS 84
// equatorial radius, as the scenario's default "sphere") and the Sun (IAU nominal radius) as disks
// on the spacecraft's sky. Contact of the disks' edges is where the separation of their centres
// equals the sum (first/last contact: penumbra) or difference (umbra) of their angular radii.
struct DiskGeometry {
  double separation;  // angle between the Earth's and the Sun's centres seen from the spacecraft
  double rho_earth;   // angular radius of the Earth
  double rho_sun;     // angular radius of the Sun
};

DiskGeometry disks(const Vec3& r_sc, const Vec3& r_sun) {
  const Vec3 to_earth = -r_sc;
  const Vec3 to_sun = r_sun - r_sc;
  return {std::atan2(to_earth.cross(to_sun).norm(), to_earth.dot(to_sun)),
          std::asin(kEarthEquatorialRadius_m / to_earth.norm()), std::asin(kSunRadius_m / to_sun.norm())};
}

// Bisection of a sign change of f in [a, b] (seconds from t0) to 1 ms.
double bisect(const std::function<double(double)>& f, double a, double b) {
  double fa = f(a);
  for (int k = 0; k < 60 && b - a > 1e-3; ++k) {
    const double m = 0.5 * (a + b);
    const double fm = f(m);
    if ((fm > 0) == (fa > 0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

TEST(TleScenario, EclipseTimesAgreeWithAnIndependentConicalShadow) {
  const Scenario s = load_scenario(std::string(UMBRA_TEST_DATA_DIR) + "/../../examples/tle_sentinel2a.json");
  ASSERT_TRUE(s.epoch.has_value());
  ASSERT_EQ(s.eclipse.model, EclipseModel::conical);
  const auto* tle = dynamic_cast<const TlePropagator*>(s.spacecraft[0].propagator.get());
  ASSERT_NE(tle, nullptr);
  const SpacecraftTimeline timeline(s, 0);
  const PreciseSun sun;
  const Epoch t0 = *s.epoch;

  // Independent side: our own propagation and geometry, events by bisection on the disk angles.
  auto penumbra_gap = [&](double t_s) {  // > 0 in full sun
    const Epoch t = t0 + t_s;
    const DiskGeometry d = disks(tle->state_gcrf(t).r_m, sun.position_gcrf_m(t));
    return d.separation - (d.rho_earth + d.rho_sun);
  };
  auto umbra_gap = [&](double t_s) {  // < 0 in the umbra
    const Epoch t = t0 + t_s;
    const DiskGeometry d = disks(tle->state_gcrf(t).r_m, sun.position_gcrf_m(t));
    return d.separation - (d.rho_earth - d.rho_sun);
  };
  // The engine's side: sunlit_fraction of every step, events found between steps by bisection on
  // the engine's own fraction (state_at), then compared with the independent events.
  auto engine_fraction = [&](double t_s) { return timeline.state_at(t0 + t_s).body.sunlit_fraction; };

  const long long n = s.step_count();
  std::vector<double> fraction(static_cast<size_t>(n));
  for (long long k = 0; k < n; ++k) fraction[static_cast<size_t>(k)] = timeline.state(k, {}).body.sunlit_fraction;

  int entries = 0, exits = 0;
  double max_dt = 0, total_umbra_s = 0, umbra_start = -1;
  int umbra_intervals = 0;
  for (long long k = 0; k + 1 < n; ++k) {
    const double a = k * s.step_s, b = (k + 1) * s.step_s;
    const double fa = fraction[static_cast<size_t>(k)], fb = fraction[static_cast<size_t>(k + 1)];
    // The independent sign of each gap must agree with the engine at every step.
    EXPECT_EQ(penumbra_gap(a) > 0, fa == 1.0) << "step " << k;
    EXPECT_EQ(umbra_gap(a) < 0, fa == 0.0) << "step " << k;
    const bool penumbra_event = (fa == 1.0) != (fb == 1.0);
    const bool umbra_event = (fa == 0.0) != (fb == 0.0);
    if (penumbra_event) {
      const double independent = bisect(penumbra_gap, a, b);
      const double engine = bisect([&](double t) { return engine_fraction(t) == 1.0 ? 1.0 : -1.0; }, a, b);
      max_dt = std::max(max_dt, std::abs(independent - engine));
      EXPECT_NEAR(engine, independent, 0.05) << "penumbra contact near step " << k;
      (fa == 1.0 ? entries : exits) += 1;
    }
    if (umbra_event) {
      const double independent = bisect(umbra_gap, a, b);
      const double engine = bisect([&](double t) { return engine_fraction(t) == 0.0 ? -1.0 : 1.0; }, a, b);
      max_dt = std::max(max_dt, std::abs(independent - engine));
      EXPECT_NEAR(engine, independent, 0.05) << "umbra contact near step " << k;
      if (fb == 0.0) {
        umbra_start = independent;
      } else if (umbra_start >= 0) {
        total_umbra_s += independent - umbra_start;
        ++umbra_intervals;
      }
    }
  }
  // Sentinel-2A (14.31 rev/day, 10:30 descending node) in July: an eclipse on every revolution of
  // the day, about 30-35 min of umbra each: at 786 km the Earth's disk spans 2 asin(6378 / 7164) =
  // 125.8 deg of the 100.6 min orbit, 35.2 min at beta = 0, less for the day's beta of ~20 deg.
  EXPECT_GE(entries, 14);
  EXPECT_LE(entries, 15);
  EXPECT_NEAR(entries, exits, 1);
  ASSERT_GE(umbra_intervals, 13);
  const double mean_umbra_min = total_umbra_s / 60.0 / umbra_intervals;
  EXPECT_GT(mean_umbra_min, 30.0);
  EXPECT_LT(mean_umbra_min, 35.2);
  std::printf(
      "Sentinel-2A over a day: %d eclipse entries, %d exits, mean umbra %.2f min, "
      "max |engine - independent| contact time %.4f s\n",
      entries, exits, mean_umbra_min, max_dt);
}

}  // namespace
}  // namespace umbra
