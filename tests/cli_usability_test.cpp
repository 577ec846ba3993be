// What a new user trips over (issue 13), each through the real command line in-process: the same
// --at everywhere and refused outside the run, flags that only mean something together, the
// version, unknown subcommands, the run table's columns, scenario --check's panel list.
#include "umbra/tools/cli.hpp"
#include "support/cli_runner.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace umbra {
namespace {

using test::cli;
using test::CliResult;

const std::string kExamples = UMBRA_SOURCE_DIR "/examples/";

// A scenario file written for one test, removed after it.
std::string scenario_file(const std::string& name, const std::string& text) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / ("umbra_usability_" + name + ".json");
  std::ofstream(file, std::ios::binary) << text;
  return file.string();
}

std::string default_with(const std::string& from, const std::string& to) {
  std::ostringstream out, err;
  const char* argv[] = {"umbra", "scenario", "--print-default"};
  run_cli(3, argv, out, err);
  std::string text = out.str();
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(CliAt, SecondsAndIsoNameTheSameInstantInEverySubcommand) {
  // The default scenario starts at 2026-03-20T00:00:00Z (its epoch).
  const CliResult iso = cli({"snapshot", "--at", "2026-03-20T00:10:00Z", "--method", "projection"});
  const CliResult seconds = cli({"snapshot", "--at", "600", "--method", "projection"});
  const CliResult suffixed = cli({"snapshot", "--at", "600s", "--method", "projection"});
  ASSERT_EQ(iso.status, 0) << iso.err;
  ASSERT_EQ(seconds.status, 0) << seconds.err;
  EXPECT_EQ(iso.out, seconds.out);
  EXPECT_EQ(iso.out, suffixed.out);
  EXPECT_EQ(cli({"compare", "--at", "600"}).status, 0);
}

TEST(CliAt, InstantsOutsideTheRunAreRefusedNamingTheSpan) {
  for (const std::vector<std::string>& args : {std::vector<std::string>{"snapshot", "--at", "2025-03-21T00:00:00Z"},
                                               {"compare", "--at", "-5"},
                                               {"render", "--at", "1e9", "--out", "/nonexistent/x.png"}}) {
    const CliResult r = cli(args);
    EXPECT_EQ(r.status, kExitBadInput) << args[0];
    EXPECT_NE(r.err.find("is outside the run, which spans 2026-03-20T00:00:00.000Z to 2026-03-20T01:35:00.000Z"),
              std::string::npos)
        << r.err;
  }
}

TEST(CliAt, AFixedSunScenarioHasNoTime) {
  const CliResult r = cli({"snapshot", kExamples + "fixed_sun_snapshot.json", "--at", "600"});
  EXPECT_EQ(r.status, kExitBadInput);
  EXPECT_NE(r.err.find("has no time"), std::string::npos) << r.err;
}

TEST(CliFlags, RenderFlagsThatNeedEachOtherAreErrors) {
  const CliResult every = cli({"render", "--every", "5"});
  EXPECT_EQ(every.status, kExitBadInput);
  EXPECT_NE(every.err.find("--every"), std::string::npos) << every.err;
  const CliResult at = cli({"render", "--frames", "/nonexistent/frames", "--at", "600"});
  EXPECT_EQ(at.status, kExitBadInput);
  EXPECT_NE(at.err.find("--at"), std::string::npos) << at.err;
  const CliResult out = cli({"render", "--frames", "/nonexistent/frames", "--out", "foo.png"});
  EXPECT_EQ(out.status, kExitBadInput);
  EXPECT_NE(out.err.find("--out"), std::string::npos) << out.err;
}

TEST(CliFlags, ThreadsIsInEverySubcommandsHelp) {
  for (const char* sub : {"run", "plot", "snapshot", "compare", "render", "scenario"}) {
    const CliResult r = cli({sub, "--help"});
    EXPECT_EQ(r.status, 0) << sub;
    EXPECT_NE(r.out.find("--threads"), std::string::npos) << sub << ":\n" << r.out;
  }
}

// The README: every command takes --threads N, before or after its own arguments, and it changes
// nothing else (at 43b5760 `scenario --check FILE --threads 2` was refused, CLI11 counting --threads
// among the options of which exactly one was required, and `scenario --threads 2` looked for a
// scenario file called "").
TEST(CliFlags, EverySubcommandTakesThreadsBeforeAndAfterItsArguments) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "umbra_cli_usability_threads";
  std::filesystem::remove_all(dir);
  setenv("UMBRA_PLOT_SCRIPT", "/nonexistent", 1);
  const std::string fixed = kExamples + "fixed_sun_snapshot.json";
  const std::string png = (dir / "r.png").string();
  const std::vector<std::vector<std::string>> commands = {
      {"snapshot", fixed},
      {"compare", fixed},
      {"render", fixed, "--size", "64x48", "--out", png},
      {"scenario", "--check", fixed},
      {"scenario", "--print-default"},
      {"run", fixed, "--quiet", "--out", (dir / "run").string()},
      {"serve", "--listen", "no-port-here"},  // refused after parsing: --threads was taken
  };
  for (const std::vector<std::string>& args : commands) {
    std::vector<std::string> before = {args[0], "--threads", "2"}, after = args, top = {"--threads", "2"};
    before.insert(before.end(), args.begin() + 1, args.end());
    after.insert(after.end(), {"--threads", "2"});
    top.insert(top.end(), args.begin(), args.end());
    const CliResult plain = cli(args);
    for (const std::vector<std::string>& with : {before, after, top}) {
      const CliResult r = cli(with);
      EXPECT_EQ(r.status, plain.status) << with[0] << " " << with[1] << ": " << r.err;
      EXPECT_EQ(r.err, plain.err) << with[0] << " " << with[1];
    }
    EXPECT_EQ(plain.status, args[0] == "serve" ? kExitBadInput : kExitOk) << args[0] << ": " << plain.err;
  }
  // Neither --print-default nor --check: say what scenario wants, not "no such scenario file".
  const CliResult neither = cli({"scenario", "--threads", "2"});
  EXPECT_EQ(neither.status, kExitBadInput);
  EXPECT_NE(neither.err.find("give --print-default or --check FILE"), std::string::npos) << neither.err;
  std::filesystem::remove_all(dir);
}

TEST(CliFlags, VersionNamesTheLibraries) {
  const CliResult r = cli({"--version"});
  EXPECT_EQ(r.status, 0);
  for (const char* what : {"umbra ", "Embree ", "oneTBB ", "OpenImageIO "})
    EXPECT_NE(r.out.find(what), std::string::npos) << r.out;
}

TEST(CliFlags, AnUnknownSubcommandIsNamed) {
  const CliResult r = cli({"frobnicate"});
  EXPECT_EQ(r.status, kExitBadInput);
  EXPECT_NE(r.err.find("unknown subcommand 'frobnicate'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("run snapshot compare render scenario"), std::string::npos) << r.err;
}

TEST(CliRun, TheTableNamesIncidentAndElectricalEnergyAndFitsLongNames) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "umbra_cli_usability_table";
  std::filesystem::remove_all(dir);
  setenv("UMBRA_PLOT_SCRIPT", "/nonexistent", 1);
  // The paper's power example over two hours, under a name longer than the old fixed column.
  std::ifstream in(kExamples + "paper_single_axis_power.json");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("\"duration_s\": 86400"), 19, "\"duration_s\": 7200");
  const std::string file = scenario_file("long-spacecraft-name-for-the-table", text);
  const CliResult r = cli({"run", file, "--method", "projection", "--out", dir.string(), "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.find("energy_Wh "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("incident_Wh"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("electrical_Wh"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mismatch"), std::string::npos) << r.out;
  // Every row of the table has its columns where the header has them.
  std::istringstream lines(r.out);
  std::string line, header;
  size_t rows = 0;
  while (std::getline(lines, line)) {
    if (line.rfind("spacecraft", 0) == 0)
      header = line;
    else if (!header.empty() && !line.empty() && line[0] != ' ' && line.rfind("solved", 0) != 0 &&
             line.rfind("wrote", 0) != 0) {
      EXPECT_EQ(line.size(), header.size()) << header << "\n" << line;
      ++rows;
    }
  }
  EXPECT_GE(rows, 2u);
  std::filesystem::remove_all(dir);
  std::filesystem::remove(file);
}

TEST(CliScenarioCheck, ListsThePanels) {
  const CliResult r = cli({"scenario", "--check", kExamples + "gltf_spacecraft.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("    panel "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" cells of "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("steering "), std::string::npos) << r.out;
}

TEST(CliScenarioCheck, PrintsTheOrbit) {
  // 550 km circular: period 2 pi sqrt(a^3 / mu) = 5739.0 s = 95.65 min, the J2 sun-synchronous
  // inclination 97.59 deg, and the 10:30 node the scenario asked for.
  const CliResult r = cli({"scenario", "--check", kExamples + "sun_synchronous.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  // Beta by hand at the epoch (2026-06-21 00:00 UTC): the node at the mean Sun's RA 88.867 deg
  // (sun_test.cpp's astropy row, less 12 h of 0.9856 deg/day) - 22.5 = 66.367 deg, the Sun at
  // RA 89.23 deg, declination 23.435 deg: sin beta = sin i cos d sin(RAAN - RA) + cos i sin d,
  // beta = -23.95 deg; it moves by under 0.1 deg over the 96 minutes.
  for (const char* words : {"orbit: period 95.65 min, perigee 550.0 km, apogee 550.0 km, inclination 97.59 deg, LTAN 10:30",
                            "over the run: eclipse ", " % of the steps (umbra ", "), beta -24.0 to -23.9 deg (193 steps)"}) {
    EXPECT_NE(r.out.find(words), std::string::npos) << words << "\n" << r.out;
  }
  // A fixed Sun has no orbit to print.
  const CliResult fixed = cli({"scenario", "--check", kExamples + "fixed_sun_snapshot.json"});
  ASSERT_EQ(fixed.status, 0) << fixed.err;
  EXPECT_EQ(fixed.out.find("orbit:"), std::string::npos) << fixed.out;
}

TEST(CliInput, DuplicateKeysAreErrorsNamingTheKeyPath) {
  const std::string file =
      scenario_file("duplicate", default_with("\"duration_s\": 5700", "\"duration_s\": 5700, \"duration_s\": 60"));
  const CliResult r = cli({"scenario", "--check", file});
  EXPECT_EQ(r.status, kExitBadInput) << r.out;
  EXPECT_NE(r.err.find(": duration_s: duplicate key 'duration_s'"), std::string::npos) << r.err;
  std::filesystem::remove(file);
}

TEST(CliInput, ANumberTooLargeNamesItsKeyPath) {
  const std::string file = scenario_file("overflow", default_with("\"a_m\": 6878137", "\"a_m\": 1e999"));
  const CliResult r = cli({"scenario", "--check", file});
  EXPECT_EQ(r.status, kExitBadInput) << r.out;
  EXPECT_NE(r.err.find("orbit.a_m: invalid JSON: number overflow"), std::string::npos) << r.err;
  std::filesystem::remove(file);
}

TEST(CliInput, AFolderIsNotAMeshFile) {
  const std::string file = scenario_file(
      "folder", default_with("{\"type\": \"box\"", "{\"type\": \"mesh\", \"file\": \".\"}, {\"type\": \"box\""));
  const CliResult r = cli({"scenario", "--check", file});
  EXPECT_EQ(r.status, kExitBadInput) << r.out;
  EXPECT_NE(r.err.find("is a folder, not a mesh file"), std::string::npos) << r.err;
  std::filesystem::remove(file);
}

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(CliRun, AFixedSunRunInventsNoTimeAndNoZeroOverZero) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "umbra_cli_usability_fixed";
  std::filesystem::remove_all(dir);
  setenv("UMBRA_PLOT_SCRIPT", "/nonexistent", 1);
  const CliResult r = cli({"run", kExamples + "fixed_sun_snapshot.json", "--out", dir.string(), "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find(", 1 step\n"), std::string::npos) << r.out;  // not "1 steps of 60 s"
  const std::string series = slurp(dir / "timeseries.csv");
  const std::string row = series.substr(series.find('\n') + 1);
  EXPECT_EQ(row.rfind(",0.000,", 0), 0u) << row;            // time_utc empty, t_s 0
  EXPECT_NE(row.find(",,,,,,"), std::string::npos) << row;  // no Sun or spacecraft position in GCRF
  const std::string summary = slurp(dir / "summary.json");
  // One instant: no energy reaches the plane over zero time, so the ratio does not exist.
  EXPECT_NE(summary.find("\"energy_weighted_lit_fraction\": null"), std::string::npos) << summary;
  EXPECT_EQ(summary.find("nan"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(CliRun, TheSelfShadowAloneIsReportedOverTheSunlitSteps) {
  // The default scenario has an eclipse, so min_lit is 0; the +y wing's self-shadow alone is not.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "umbra_cli_usability_sunlit";
  std::filesystem::remove_all(dir);
  setenv("UMBRA_PLOT_SCRIPT", "/nonexistent", 1);
  const CliResult r = cli({"run", "--method", "projection", "--out", dir.string(), "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string summary = slurp(dir / "summary.json");
  for (const char* key :
       {"\"min_lit_fraction_sunlit\": 0.", "\"mean_lit_fraction_sunlit\": 0.", "\"min_lit_fraction\": 0.0,"}) {
    EXPECT_NE(summary.find(key), std::string::npos) << key << "\n" << summary;
  }
  EXPECT_NE(r.out.find("min_lit_sun"), std::string::npos) << r.out;
  std::filesystem::remove_all(dir);
}

// Issue 28 item 1: drawing is apart from the solve. --no-curves draws nothing; `umbra plot` then
// draws the curves and the report from the folder without solving (timeseries.csv untouched).
TEST(CliPlot, RunWithNoCurvesThenPlotDrawsThem) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "umbra_cli_plot";
  std::filesystem::remove_all(dir);
  setenv("UMBRA_PLOT_SCRIPT", UMBRA_SOURCE_DIR "/tools/plot/curves.py", 1);
  const CliResult run = cli({"run", kExamples + "two_spacecraft.json", "--quiet", "--no-curves", "--out", dir.string()});
  ASSERT_EQ(run.status, kExitOk) << run.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "curves")) << run.out;
  EXPECT_EQ(run.out.find("curves/"), std::string::npos) << run.out;
  const auto series_time = std::filesystem::last_write_time(dir / "timeseries.csv");
  const CliResult plot = cli({"plot", dir.string(), "--report"});
  ASSERT_EQ(plot.status, kExitOk) << plot.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "curves" / "lit_area.png")) << plot.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "report.html")) << plot.out;
  EXPECT_EQ(std::filesystem::last_write_time(dir / "timeseries.csv"), series_time);
  // Not a run's folder: said so, exit 2.
  const CliResult none = cli({"plot", (dir / "curves").string()});
  EXPECT_EQ(none.status, kExitBadInput);
  EXPECT_NE(none.err.find("no complete run there"), std::string::npos) << none.err;
  std::filesystem::remove_all(dir);
}

// Issue 28 item 5's flags in the run report: an eclipse under way at the run's start and one still
// under way at its end are marked cut, and the umbra's entry and exit give each penumbra's time.
TEST(CliReport, TheEclipseTableShowsCutIntervalsAndThePenumbra) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "umbra_cli_report_eclipses";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ifstream in(kExamples + "paper_single_axis_power.json");
  nlohmann::json s = nlohmann::json::parse(in);
  // 90 min from 158.6 deg past the epoch's position: the run starts in the Earth's shadow, leaves
  // it after ~23 min and enters the next one ~5 min before its end.
  s["duration_s"] = 5400;
  s["orbit"]["ta_deg"] = 158.6;
  std::ofstream(dir / "cut.json") << s.dump();
  const CliResult run = cli({"run", (dir / "cut.json").string(), "--quiet", "--no-curves", "--report", "--out",
                             (dir / "out").string()});
  ASSERT_EQ(run.status, kExitOk) << run.err;
  std::ifstream summary_in(dir / "out" / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(summary_in);
  const nlohmann::json& ecl = summary["spacecraft"][0]["eclipse_intervals"];
  ASSERT_EQ(ecl.size(), 2u) << ecl.dump();
  ASSERT_TRUE(ecl[0]["starts_before_run"].get<bool>() && ecl[1]["ends_after_run"].get<bool>()) << ecl.dump();
  std::ifstream report_in(dir / "out" / "report.html");
  const std::string report((std::istreambuf_iterator<char>(report_in)), std::istreambuf_iterator<char>());
  const std::string table = report.substr(report.find("<h3>Eclipse intervals"));
  EXPECT_NE(table.find(ecl[0]["entry_utc"].get<std::string>() + " (cut: under way at the run's start)"),
            std::string::npos) << table.substr(0, 2000);
  EXPECT_NE(table.find("<td>(cut: still under way at the run's end)</td>"), std::string::npos);
  EXPECT_NE(table.find("<th>umbra entry (UTC)</th><th>umbra exit (UTC)</th><th>penumbra in / out [s]</th>"),
            std::string::npos);
  EXPECT_NE(table.find("<td>" + ecl[0]["umbra_exit_utc"].get<std::string>() + "</td>"), std::string::npos);
  // The exit penumbra of the first interval and the entry penumbra of the second, to 0.1 s.
  char out_s[32], in_s[32];
  std::snprintf(out_s, sizeof out_s, "- / %.1f", ecl[0]["exit_t_s"].get<double>() - ecl[0]["umbra_exit_t_s"].get<double>());
  std::snprintf(in_s, sizeof in_s, "%.1f / -", ecl[1]["umbra_entry_t_s"].get<double>() - ecl[1]["entry_t_s"].get<double>());
  EXPECT_NE(table.find(out_s), std::string::npos) << out_s;
  EXPECT_NE(table.find(in_s), std::string::npos) << in_s;
  char total[96];
  std::snprintf(total, sizeof total, "Total eclipse time over the run: %.1f min",
                summary["spacecraft"][0]["eclipse_total_s"].get<double>() / 60.0);
  EXPECT_NE(table.find(total), std::string::npos) << total;
  std::filesystem::remove_all(dir);
}

// Ctrl-C while drawing (at 43b5760: exit 130, no message, no report, and --resume said "already
// complete"). The plot script stands in for a user pressing Ctrl-C: it sends SIGINT to this
// process while it runs, as the terminal does to both.
TEST(CliPlot, CtrlCWhileDrawingExitsThreeNamingWhatIsMissing) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "umbra_cli_plot_cancel";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::filesystem::path script = dir / "interrupting_plot.py";
  std::ofstream(script) << "import os, signal, sys\nos.kill(int(os.environ['UMBRA_TEST_PID']), signal.SIGINT)\n"
                           "sys.exit(1)\n";
  setenv("UMBRA_TEST_PID", std::to_string(getpid()).c_str(), 1);
  setenv("UMBRA_PLOT_SCRIPT", script.c_str(), 1);
  const std::string out = (dir / "out").string();
  const CliResult run = cli({"run", kExamples + "two_spacecraft.json", "--quiet", "--report", "--out", out});
  EXPECT_EQ(run.status, kExitInterrupted) << run.err;
  EXPECT_NE(run.err.find("curves/*.png and report.html are missing; draw them with: umbra plot " + out + " --report"),
            std::string::npos)
      << run.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "summary.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "report.html"));
  EXPECT_NE(run.out.find("mean_lit"), std::string::npos) << "the table is printed: " << run.out;
  // What the message says to do works.
  setenv("UMBRA_PLOT_SCRIPT", UMBRA_SOURCE_DIR "/tools/plot/curves.py", 1);
  const CliResult plot = cli({"plot", out, "--report"});
  EXPECT_EQ(plot.status, kExitOk) << plot.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "report.html"));
  std::filesystem::remove_all(dir);
}

// Issue 28 item 8: the face table held m^2 under the panel table's fraction headers and gave the
// centroid columns no unit. Every face column but the name and verdict names its unit.
TEST(CliCompare, TheFaceTableHeadersNameTheirUnits) {
  const CliResult r = cli({"compare", kExamples + "fixed_sun_snapshot.json"});
  ASSERT_EQ(r.status, kExitOk) << r.err;
  const size_t at = r.out.find("\nface ");
  ASSERT_NE(at, std::string::npos) << r.out;
  std::istringstream header(r.out.substr(at + 1, r.out.find('\n', at + 1) - at - 1));
  const std::vector<std::string> expected = {"face",     "area_m2",      "lit_raytrace_m2",  "lit_exact_m2", "difference_m2",
                                             "bound_m2", "centroid_d_m", "centroid_bound_m", "verdict"};
  std::vector<std::string> words{std::istream_iterator<std::string>(header), std::istream_iterator<std::string>()};
  EXPECT_EQ(words, expected);
}

// Issue 28 item 19: --strings without an electrical model wrote an empty strings.csv without a
// word; the "wrote" line left out srp.csv and strings.csv; --version and JPEG were not in --help.
TEST(CliRoughEdges, StringsWithoutAnElectricalModelIsRefused) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "umbra_cli_strings";
  std::filesystem::remove_all(dir);
  setenv("UMBRA_PLOT_SCRIPT", "/nonexistent", 1);
  const CliResult r = cli({"run", kExamples + "fixed_sun_snapshot.json", "--quiet", "--strings", "--out", dir.string()});
  EXPECT_EQ(r.status, kExitBadInput);
  EXPECT_NE(r.err.find("strings: no panel has an electrical model"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "strings.csv"));
  std::filesystem::remove_all(dir);
}

TEST(CliRoughEdges, TheWroteLineNamesEveryFile) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "umbra_cli_wrote";
  std::filesystem::remove_all(dir);
  setenv("UMBRA_PLOT_SCRIPT", "/nonexistent", 1);
  const CliResult srp = cli({"run", kExamples + "dish_srp.json", "--quiet", "--out", (dir / "srp").string()});
  ASSERT_EQ(srp.status, kExitOk) << srp.err;
  EXPECT_NE(srp.out.find("faces.csv, srp.csv, summary.json"), std::string::npos) << srp.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "srp" / "srp.csv"));
  const CliResult strings = cli({"run", kExamples + "paper_single_axis_power.json", "--quiet", "--strings", "--out",
                                 (dir / "strings").string()});
  ASSERT_EQ(strings.status, kExitOk) << strings.err;
  EXPECT_NE(strings.out.find("faces.csv, strings.csv, summary.json"), std::string::npos) << strings.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "strings" / "strings.csv"));
  std::filesystem::remove_all(dir);
}

// Long runs' tables (issue 28 item 18) through the command line: --columns a,b before the
// scenario (one comma-separated value, not a list eating the positional), an unknown name exits 2
// listing the valid ones, --format netcdf names its files, and neither the report nor `umbra plot`
// pretends to draw from tables they cannot read.
TEST(CliRun, ColumnsAndNetcdfTables) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "umbra_cli_tables";
  std::filesystem::remove_all(dir);
  setenv("UMBRA_PLOT_SCRIPT", "/nonexistent", 1);
  const std::string scenario = kExamples + "two_spacecraft.json";
  const CliResult cut = cli({"run", "--columns", "lit_fraction,power_w", scenario, "--quiet", "--no-curves", "--out",
                             (dir / "cut").string()});
  ASSERT_EQ(cut.status, kExitOk) << cut.err;
  std::ifstream series(dir / "cut" / "timeseries.csv");
  std::string header;
  std::getline(series, header);
  EXPECT_EQ(header, "time_utc,t_s,spacecraft,panel,lit_fraction,power_w");
  const CliResult report = cli({"plot", (dir / "cut").string(), "--report"});
  EXPECT_EQ(report.status, kExitBadInput);
  EXPECT_NE(report.err.find("kept only some columns (--columns)"), std::string::npos) << report.err;

  const CliResult bad =
      cli({"run", scenario, "--columns", "lit_fraction,shadow_aera_m2", "--out", (dir / "bad").string()});
  EXPECT_EQ(bad.status, kExitBadInput);
  EXPECT_NE(bad.err.find("--columns: no table of this run has a column 'shadow_aera_m2' (the columns are "
                         "timeseries.csv: time_utc, t_s,"),
            std::string::npos)
      << bad.err;

  const CliResult nc = cli({"run", scenario, "--format", "netcdf", "--quiet", "--out", (dir / "nc").string()});
  ASSERT_EQ(nc.status, kExitOk) << nc.err;
  EXPECT_NE(nc.out.find("timeseries.nc, faces.nc, summary.json"), std::string::npos) << nc.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "nc" / "timeseries.csv"));
  const CliResult plot = cli({"plot", (dir / "nc").string()});
  EXPECT_EQ(plot.status, kExitBadInput);
  EXPECT_NE(plot.err.find("drawn from CSV tables"), std::string::npos) << plot.err;
  const CliResult nc_report =
      cli({"run", scenario, "--format", "netcdf", "--report", "--out", (dir / "nc_report").string()});
  EXPECT_EQ(nc_report.status, kExitBadInput);
  EXPECT_FALSE(std::filesystem::exists(dir / "nc_report"));
  std::filesystem::remove_all(dir);
}

TEST(CliRoughEdges, HelpListsVersionAndJpeg) {
  const CliResult top = cli({"--help"});
  EXPECT_NE(top.out.find("--version"), std::string::npos) << top.out;
  const CliResult render = cli({"render", "--help"});
  EXPECT_NE(render.out.find(".jpg"), std::string::npos) << render.out;
}

}  // namespace
}  // namespace umbra
