// The run API in umbra::scenario, as a front end other than the CLI uses it: file references
// through a resolver, instants, the step stream with cancellation, the summary from step states
// against the one RunFiles writes, and the solver contract's penumbra applied exactly once.
#include "umbra/flight/sun.hpp"
#include "umbra/model/error.hpp"
#include "umbra/scenario/run.hpp"
#include "umbra/scenario/solver_factory.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>

#include "support/compare.hpp"
#include "support/interrupted_run.hpp"
#include "support/temp_dir.hpp"

namespace umbra {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = test::fresh_temp_dir("run_api_" + name);
  fs::create_directories(dir);
  return dir;
}

const std::string kMeshScenario = R"({
  "name": "mesh", "sun": {"model": "fixed", "direction_body": [0.3, 0.2, 1]},
  "body": [{"type": "mesh", "file": "box.glb"}],
  "panels": [{"name": "p", "origin_m": [-2, -2, -1], "u": [1, 0, 0], "v": [0, 1, 0],
              "length_m": 4, "width_m": 4, "cells": [8, 8]}]
})";

TEST(FileResolver, BytesFromTheCallerGiveTheSameScenarioAsTheFile) {
  const fs::path meshes = fs::path(UMBRA_TEST_DATA_DIR) / "meshes";
  const Scenario from_disk = parse_scenario(kMeshScenario, "mesh.json", meshes);
  const std::string bytes = test::read_file(meshes / "box.glb");
  int calls = 0;
  const FileResolver in_memory = [&](const std::string& reference, std::string_view kind) {
    ++calls;
    EXPECT_EQ(reference, "box.glb");
    EXPECT_EQ(kind, "mesh");
    return ResolvedFile{{}, bytes, "upload:box.glb", ""};
  };
  const Scenario from_bytes = parse_scenario(kMeshScenario, "mesh.json", in_memory);
  EXPECT_EQ(calls, 1);
  const TriangleMesh& a = from_disk.spacecraft[0].spacecraft.parts[0].mesh;
  const TriangleMesh& b = from_bytes.spacecraft[0].spacecraft.parts[0].mesh;
  EXPECT_EQ(a.vertices(), b.vertices());
  EXPECT_EQ(a.faces(), b.faces());
}

TEST(FileResolver, ARefusalIsAnInputErrorAtTheKey) {
  const FileResolver refuse = [](const std::string&, std::string_view) -> ResolvedFile {
    throw InputError("", "", "server paths are not allowed; upload the file");
  };
  try {
    (void)parse_scenario(kMeshScenario, "request", refuse);
    FAIL() << "accepted a refused file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.location(), "body[0].file");
    EXPECT_NE(e.message().find("server paths are not allowed"), std::string::npos) << e.what();
  }
}

TEST(FileResolver, TleAndEphemerisTextFromTheCaller) {
  const fs::path data = fs::path(UMBRA_SOURCE_DIR) / "examples";
  const Scenario on_disk = load_scenario(data / "oem_orbit.json");
  const FileResolver bytes = [&](const std::string& reference, std::string_view) {
    return ResolvedFile{{}, test::read_file(data / reference), "upload:" + reference, ""};
  };
  const Scenario in_memory = parse_scenario(test::read_file(data / "oem_orbit.json"), "oem_orbit.json", bytes);
  const Epoch t = *on_disk.epoch + 600.0;
  const StateVector a = on_disk.spacecraft[0].propagator->state_gcrf(t);
  const StateVector b = in_memory.spacecraft[0].propagator->state_gcrf(t);
  EXPECT_EQ(a.r_m, b.r_m);
  EXPECT_EQ(a.v_mps, b.v_mps);
}

// An instant in the Earth's penumbra must come out scaled once: the lit area equals the
// full-Sun lit area times the sunlit fraction (the default scenario's shadowed first step, with
// 40 % of the Sun left, as a step entering the Earth's shadow would have it).
TEST(SolverContract, PenumbraIsAppliedOnceForEveryMethod) {
  const Scenario s = default_scenario();
  StepState st = SpacecraftTimeline(s, 0).state(0, {});
  ASSERT_EQ(st.body.sunlit_fraction, 1.0);
  st.body.sunlit_fraction = 0.4;
  for (const SolverMethod method : {SolverMethod::raytrace, SolverMethod::projection}) {
    auto solver = make_solver(method, s, s.spacecraft[0].spacecraft);
    const Illumination partial = solver->solve(st.body, SolveOptions{true});
    BodyFrameState full = st.body;
    full.sunlit_fraction = 1.0;
    const Illumination whole = solver->solve(full, SolveOptions{true});
    for (size_t p = 0; p < partial.panels.size(); ++p) {
      EXPECT_NEAR(partial.panels[p].lit_area_m2, whole.panels[p].lit_area_m2 * st.body.sunlit_fraction, 1e-12)
          << to_string(method) << " " << partial.panels[p].name;
      EXPECT_GT(whole.panels[p].lit_area_m2, 0.0);
      EXPECT_NEAR(partial.panels[p].cell_lit_fraction[0],
                  whole.panels[p].cell_lit_fraction[0] * st.body.sunlit_fraction, 1e-15);
    }
    EXPECT_EQ(partial.sunlit_fraction, st.body.sunlit_fraction);
  }
}

TEST(SolverContract, ASunWithoutDirectionDarkensEveryPanelWithoutNaN) {
  const Scenario s = default_scenario();
  for (const SolverMethod method : {SolverMethod::raytrace, SolverMethod::projection}) {
    auto solver = make_solver(method, s, s.spacecraft[0].spacecraft);
    for (const Vec3& sun : {Vec3(Vec3::Zero()), Vec3(std::nan(""), 0.0, 1.0)}) {
      BodyFrameState state;
      state.sun_body = sun;
      const Illumination r = solver->solve(state, SolveOptions{true});
      for (const PanelIllumination& p : r.panels) {
        EXPECT_EQ(p.lit_area_m2, 0.0);
        EXPECT_TRUE(std::isfinite(p.incidence_rad)) << to_string(method);
      }
    }
  }
}

TEST(SolverContract, WrongPoseCountIsAnInternalError) {
  const Scenario s = default_scenario();
  auto solver = make_solver(SolverMethod::projection, s, s.spacecraft[0].spacecraft);
  BodyFrameState state;
  state.panel_poses.resize(s.spacecraft[0].spacecraft.panels.size() + 1, Eigen::Isometry3d::Identity());
  EXPECT_THROW((void)solver->solve(state), InternalError);
}

// Collects what a sink is handed.
struct Collect final : StepSink {
  std::vector<long long> steps;
  RunSummary* summary = nullptr;
  void write(size_t sc, const StepState& st, const Illumination& r) override {
    steps.push_back(st.index);
    if (summary) summary->add_step(sc, st, r);
  }
};

TEST(StepRunner, PullsBatchesInOrderAndStopsWhenCancelled) {
  const Scenario s = default_scenario();
  std::atomic<bool> cancel{false};
  RunOptions options;
  options.batch_steps = 16;
  options.cancel = &cancel;
  StepRunner runner(s, solver_factory(s, SolverMethod::projection), options);
  Collect sink;
  ASSERT_TRUE(runner.next_batch(sink));
  ASSERT_TRUE(runner.next_batch(sink));
  EXPECT_EQ(runner.done(), 32);
  cancel = true;
  EXPECT_FALSE(runner.next_batch(sink));
  EXPECT_EQ(runner.done(), 32);
  ASSERT_EQ(sink.steps.size(), 32u);
  for (size_t k = 0; k < sink.steps.size(); ++k) EXPECT_EQ(sink.steps[k], static_cast<long long>(k));
  cancel = false;
  while (runner.next_batch(sink)) {
  }
  EXPECT_TRUE(runner.finished());
  EXPECT_EQ(static_cast<long long>(sink.steps.size()), s.step_count());
}

// A front end that keeps no files gets the summary RunFiles writes, to the byte.
TEST(RunSummary, FromStepStatesEqualsTheFilesSummary) {
  // The paper's power example over its first two hours (an eclipse, shadowed steps, power).
  const fs::path examples = fs::path(UMBRA_SOURCE_DIR) / "examples";
  std::string text = test::read_file(examples / "paper_single_axis_power.json");
  const size_t at = text.find("\"duration_s\": 86400");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 19, "\"duration_s\": 7200");
  const Scenario s = parse_scenario(text, "paper_single_axis_power.json", examples);
  const fs::path dir = scratch("summary");
  RunRequest request;
  request.method = SolverMethod::projection;
  request.out_dir = dir;
  const RunResult files = run_to_files(s, request);
  ASSERT_TRUE(files.complete());

  RunSummary summary(s);
  Collect sink;
  sink.summary = &summary;
  const RunOptions options = run_options(s);  // cells for the power model, faces, as run_to_files asks
  run_simulation(s, solver_factory(s, SolverMethod::projection), sink, options);
  const RunInfo info{SolverMethod::projection, s.source, files.solve_seconds};
  EXPECT_EQ(summary.json(info), files.summary_json);
  EXPECT_EQ(summary.json(info), test::read_file(dir / "summary.json"));
  EXPECT_EQ(summary.worst().step, files.worst.step);
  const std::vector<SpacecraftSummary> figures = summary.spacecraft();
  ASSERT_EQ(figures.size(), 1u);
  ASSERT_TRUE(figures[0].panels[0].power.has_value());
  EXPECT_GT(figures[0].panels[0].power->energy_Wh, 0.0);
  EXPECT_FALSE(figures[0].eclipse_intervals.empty());
  fs::remove_all(dir);
}

// Rows as timeseries.csv prints them for panel 0 of the default scenario's first spacecraft.
TimeseriesRow panel_row(const Scenario& s, long long step, double sunlit, double incidence_deg, double lit) {
  TimeseriesRow r;
  r.step = step;
  r.t_s = static_cast<double>(step) * s.step_s;
  r.time_utc = "t" + std::to_string(step);
  r.sunlit_fraction = sunlit;
  r.incidence_deg = incidence_deg;
  r.lit_fraction = lit;
  r.lit_area_m2 = lit * s.spacecraft[0].spacecraft.panels[0].area_m2();
  r.irradiance_w_m2 = incidence_deg < 90 ? 1361.0 * std::cos(incidence_deg * kDegToRad) * sunlit : 0.0;
  return r;
}

TEST(RunSummary, SelfShadowIsOverTheStepsWithTheSunInFrontAndOutsideEclipse) {
  // A fixed wing never shadowed by the body: lit wherever the Sun is in front of it and up. The
  // Sun behind it (incidence > 90, lit fraction 0) and the eclipse are not self-shadow; the
  // old statistics counted them and read 0.0 (min) and below 1 (mean) for such a wing.
  Scenario s = default_scenario();
  s.duration_s = 6 * s.step_s;
  ASSERT_EQ(s.step_count(), 7);
  RunSummary summary(s);
  const std::vector<TimeseriesRow> rows = {
      panel_row(s, 0, 1.0, 30.0, 1.0),  panel_row(s, 1, 1.0, 120.0, 0.0), panel_row(s, 2, 1.0, 150.0, 0.0),
      panel_row(s, 3, 0.0, 60.0, 0.0),  panel_row(s, 4, 0.5, 60.0, 0.5),  panel_row(s, 5, 1.0, 89.0, 1.0),
      panel_row(s, 6, 1.0, 100.0, 0.0)};
  for (const TimeseriesRow& r : rows) summary.add(r);
  const PanelSummary p = summary.spacecraft()[0].panels[0];
  ASSERT_TRUE(p.min_lit_fraction_sunlit && p.mean_lit_fraction_sunlit);
  EXPECT_EQ(*p.min_lit_fraction_sunlit, 1.0);
  EXPECT_EQ(*p.mean_lit_fraction_sunlit, 1.0);
  // Sun behind: steps 1 and 2 (a full step each) and 6 (the run's end, half a step).
  EXPECT_DOUBLE_EQ(p.sun_behind_time_s, 2.5 * s.step_s);
  EXPECT_NE(summary.json({}).find("\"sun_behind_time_s\": " + std::to_string(static_cast<int>(2.5 * s.step_s))),
            std::string::npos);
}

// A circular orbit with the Sun in its plane, cylindrical shadow: the eclipse is the arc of
// half-angle asin(R/a) about the anti-Sun direction (the cylinder of radius R seen from the
// centre), swept at the spacecraft's rate relative to the Sun's, n - w_sun (w_sun ~ 2e-7 rad/s,
// 0.4 s of the eclipse's 2100). The orbit's plane is the one the library's Sun moves in (its
// positions now and an hour later), so the Sun stays in it to second order.
struct InPlaneEclipse {
  static constexpr double a_m = 7000e3;
  double n = 0, w_sun = 0, phase0 = 0;  // phase0: the spacecraft's angle from the anti-Sun direction at t = 0
  std::string json;

  InPlaneEclipse(const std::string& epoch_utc, double duration_s, double ta_deg) {
    const Epoch epoch = Epoch::from_iso8601(epoch_utc);
    const std::unique_ptr<SunModel> sun = make_sun_model(SunModelKind::precise);
    const Vec3 s0 = sun->position_gcrf_m(epoch).normalized(), s1 = sun->position_gcrf_m(epoch + 3600.0).normalized();
    const Vec3 h = s0.cross(s1).normalized();
    w_sun = std::asin(s0.cross(s1).norm()) / 3600.0;
    n = std::sqrt(kEarthMu_m3s2 / (a_m * a_m * a_m));
    const double i_deg = std::acos(h.z()) * 180.0 / M_PI, raan_deg = std::atan2(h.x(), -h.y()) * 180.0 / M_PI;
    char text[1024];
    std::snprintf(text, sizeof text, R"({
  "name": "in-plane", "epoch": "%s", "duration_s": %.3f, "step_s": 30,
  "sun": {"model": "precise"}, "eclipse": {"model": "cylindrical"},
  "spacecraft": [{"name": "sat",
    "orbit": {"type": "keplerian", "a_m": %.1f, "e": 0, "i_deg": %.12f, "raan_deg": %.12f,
              "argp_deg": 0, "ta_deg": %.6f, "j2": false},
    "attitude": {"type": "nadir"},
    "body": [{"type": "box", "name": "bus", "size_m": [0.5, 0.5, 0.5]}],
    "panels": [{"name": "p", "origin_m": [0.3, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0],
                "length_m": 1, "width_m": 1, "cells": [2, 2]}]}],
  "solver": {"method": "projection"}})",
                  epoch_utc.c_str(), duration_s, a_m, i_deg, raan_deg, ta_deg);
    json = text;
    const Scenario s = parse_scenario(json, "in_plane.json", fs::path("."));
    const StepState st = SpacecraftTimeline(s, 0).state(0, {});
    const Vec3 r = st.sc_gcrf.r_m.normalized(), anti_sun = -st.sun_gcrf;
    phase0 = std::atan2(anti_sun.cross(r).dot(h), anti_sun.dot(r));  // in the orbit's direction of motion
  }
  double half_angle() const { return std::asin(kEarthEquatorialRadius_m / a_m); }
  double rate() const { return n - w_sun; }
  /// The k-th entry and exit after t = 0 (k = 0 the first), seconds since the epoch.
  double entry_s(int k) const { return t_of_phase(-half_angle(), k); }
  double exit_s(int k) const { return t_of_phase(half_angle(), k); }
  double t_of_phase(double phase, int k) const {
    double t = (phase - phase0) / rate();
    const double period = 2 * M_PI / rate();
    while (t < 0) t += period;
    return t + k * period;
  }
};

// A projection run of the orbit's scenario: its one spacecraft's summary, and summary.json's text.
struct SummarisedRun {
  SpacecraftSummary sc;
  std::string json;
};
SummarisedRun summarised_run(const InPlaneEclipse& orbit) {
  const Scenario s = parse_scenario(orbit.json, "in_plane.json", fs::path("."));
  RunSummary summary(s);
  Collect sink;
  sink.summary = &summary;
  run_simulation(s, solver_factory(s, SolverMethod::projection), sink, run_options(s));
  return {summary.spacecraft()[0], summary.json({})};
}

TEST(RunSummary, EclipseEntryAndExitAreRefinedToTheCylindersAnalyticTimes) {
  // Three orbits from sunlight: the refined entries and exits within 0.01 s of the closed form
  // (the steps alone put them up to 30 s late).
  const InPlaneEclipse orbit("2026-03-20T00:00:00Z", 17000.0, 0.0);
  const auto [sc, summary_json] = summarised_run(orbit);
  ASSERT_GE(sc.eclipse_intervals.size(), 2u);
  const double duration_s = orbit.half_angle() * 2 / orbit.rate();  // T asin(R/a) / pi, T relative to the Sun
  double total_s = 0;
  for (size_t k = 0; k < sc.eclipse_intervals.size(); ++k) {
    const EclipseInterval& e = sc.eclipse_intervals[k];
    total_s += e.duration_s;
    EXPECT_FALSE(e.starts_before_run);
    EXPECT_NEAR(e.entry_t_s, orbit.entry_s(static_cast<int>(k)), 0.01) << k;
    if (e.ends_after_run) continue;
    ASSERT_TRUE(e.exit_t_s.has_value());
    EXPECT_NEAR(*e.exit_t_s, orbit.exit_s(static_cast<int>(k)), 0.01) << k;
    EXPECT_NEAR(e.duration_s, duration_s, 0.01) << k;
    // The cylinder's shadow is all umbra.
    ASSERT_TRUE(e.umbra_entry_t_s && e.umbra_exit_t_s);
    EXPECT_EQ(*e.umbra_entry_t_s, e.entry_t_s);
    EXPECT_EQ(*e.umbra_exit_t_s, *e.exit_t_s);
    // The UTC is the refined instant, to the ms.
    EXPECT_EQ(e.entry_utc, (Epoch::from_iso8601("2026-03-20T00:00:00Z") + e.entry_t_s).iso8601_utc(3));
  }
  EXPECT_DOUBLE_EQ(sc.eclipse_total_s, total_s);
  EXPECT_NE(summary_json.find("\"eclipse_total_s\""), std::string::npos);
}

TEST(RunSummary, EclipsesCutByTheRunsStartAndEndAreFlagged) {
  // One orbit from 100 s into an eclipse: the first interval starts before the run (its entry is
  // the run's start), the next one is still under way when the run ends.
  const InPlaneEclipse reference("2026-03-20T00:00:00Z", 6000.0, 0.0);
  const double start_s = reference.entry_s(0) + 100.0;
  const Epoch start = Epoch::from_iso8601("2026-03-20T00:00:00Z") + start_s;
  // The same orbit from the later epoch: its true anomaly moved by n start_s.
  const double ta_deg = std::fmod(reference.n * start_s * 180.0 / M_PI, 360.0);
  const InPlaneEclipse orbit(start.iso8601_utc(3), 2 * M_PI / reference.rate(), ta_deg);
  const auto [sc, summary_json] = summarised_run(orbit);
  ASSERT_EQ(sc.eclipse_intervals.size(), 2u);
  const EclipseInterval &first = sc.eclipse_intervals[0], &last = sc.eclipse_intervals[1];
  EXPECT_TRUE(first.starts_before_run);
  EXPECT_FALSE(first.ends_after_run);
  EXPECT_EQ(first.entry_t_s, 0.0);
  EXPECT_FALSE(first.umbra_entry_t_s.has_value());  // cut: not seen
  ASSERT_TRUE(first.exit_t_s.has_value());
  EXPECT_NEAR(*first.exit_t_s, orbit.exit_s(0), 0.01);
  EXPECT_FALSE(last.starts_before_run);
  EXPECT_TRUE(last.ends_after_run);
  EXPECT_FALSE(last.exit_t_s.has_value());
  EXPECT_FALSE(last.exit_utc.has_value());
  EXPECT_NE(summary_json.find("\"starts_before_run\": true"), std::string::npos);
  EXPECT_NE(summary_json.find("\"ends_after_run\": true"), std::string::npos);
}

TEST(RunSummary, AResumedRunsEclipseTimesEqualTheUninterruptedRuns) {
  // Cut after the first batch (256 steps, inside the second orbit) and resumed: the refined
  // times come from the orbit, not from where the run was cut.
  const InPlaneEclipse orbit("2026-03-20T00:00:00Z", 17000.0, 0.0);
  const Scenario s = parse_scenario(orbit.json, "in_plane.json", fs::path("."));
  const fs::path whole = scratch("eclipse_whole"), cut = scratch("eclipse_cut");
  RunRequest request;
  request.method = SolverMethod::projection;
  request.out_dir = whole;
  ASSERT_TRUE(run_to_files(s, request).complete());
  std::atomic<bool> cancel{false};
  request.out_dir = cut;
  request.cancel = &cancel;
  request.progress = [&cancel](long long, long long) { cancel = true; };
  ASSERT_FALSE(run_to_files(s, request).complete());
  cancel = false;
  request.progress = nullptr;
  request.resume = true;
  ASSERT_TRUE(run_to_files(s, request).complete());
  nlohmann::json a = nlohmann::json::parse(test::read_file(whole / "summary.json"));
  nlohmann::json b = nlohmann::json::parse(test::read_file(cut / "summary.json"));
  a.erase("run_seconds");
  b.erase("run_seconds");
  EXPECT_GE(a["spacecraft"][0]["eclipse_intervals"].size(), 2u);
  EXPECT_EQ(a, b);
  fs::remove_all(whole);
  fs::remove_all(cut);
}

TEST(SolveInstant, ReplaysSteeringAndRefusesStepsOutsideTheRun) {
  const Scenario s = default_scenario();
  InstantRequest request;
  request.step = 10;
  request.method = SolverMethod::projection;
  const Instant at_step = solve_instant(s, request);
  EXPECT_EQ(at_step.state.index, 10);
  request.step = s.step_count();
  EXPECT_THROW((void)solve_instant(s, request), InputError);
  request.step.reset();
  request.spacecraft = 7;
  EXPECT_THROW((void)solve_instant(s, request), InputError);
}

// RFC 4648 base64, as a client encodes a file for an inline "data_base64".
std::string base64(const std::string& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int k = 18; k >= 0; k -= 6) out += kAlphabet[(v >> k) & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string with_inline_mesh(const std::string& data, const std::string& format) {
  std::string text = kMeshScenario;
  const std::string file = R"("file": "box.glb")";
  return text.replace(text.find(file), file.size(), R"("data_base64": ")" + data + R"(", "format": ")" + format + "\"");
}

TEST(InlineFiles, ABase64MeshEqualsTheFileInEveryFormat) {
  const fs::path meshes = fs::path(UMBRA_TEST_DATA_DIR) / "meshes";
  const FileResolver none = [](const std::string&, std::string_view) -> ResolvedFile {
    throw InputError("", "", "no files");
  };
  for (const char* name : {"box.glb", "box.gltf", "box.stl", "box_binary.stl", "box.obj", "box.ply"}) {
    std::string text = kMeshScenario;
    text.replace(text.find("box.glb"), 7, name);
    const Scenario from_disk = parse_scenario(text, "mesh.json", meshes);
    const std::string ext = fs::path(name).extension().string().substr(1);
    const Scenario inline_mesh =
        parse_scenario(with_inline_mesh(base64(test::read_file(meshes / name)), ext), "mesh.json", none);
    const TriangleMesh& a = from_disk.spacecraft[0].spacecraft.parts[0].mesh;
    const TriangleMesh& b = inline_mesh.spacecraft[0].spacecraft.parts[0].mesh;
    EXPECT_EQ(a.vertices(), b.vertices()) << name;
    EXPECT_EQ(a.faces(), b.faces()) << name;
  }
}

TEST(InlineFiles, BadBase64AndAStrayFormatAreErrorsAtTheirKeys) {
  const auto error_of = [](const std::string& text) {
    try {
      (void)parse_scenario(text, "request", fs::temp_directory_path());
    } catch (const InputError& e) {
      return std::string(e.location()) + ": " + e.message();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(error_of(with_inline_mesh("not base64!", "glb")).rfind("body[0].data_base64: is not base64", 0), 0u);
  EXPECT_EQ(error_of(with_inline_mesh("", "glb")), "body[0].data_base64: is empty");
  EXPECT_EQ(error_of(with_inline_mesh("AAAA", "dwg")).rfind("body[0].format: ", 0), 0u) << error_of(with_inline_mesh("AAAA", "dwg"));
  std::string both = kMeshScenario;
  both.replace(both.find(R"("file")"), 6, R"("data_base64": "AAAA", "format": "glb", "file")");
  EXPECT_NE(error_of(both).find("not both"), std::string::npos) << error_of(both);
  std::string stray = kMeshScenario;
  stray.replace(stray.find(R"("file")"), 6, R"("format": "glb", "file")");
  EXPECT_EQ(error_of(stray).rfind("body[0].format: goes with \"data_base64\"", 0), 0u) << error_of(stray);
}

TEST(InlineFiles, TleAndEphemerisTextEqualTheFiles) {
  const fs::path data = fs::path(UMBRA_SOURCE_DIR) / "examples";
  const Scenario on_disk = load_scenario(data / "oem_orbit.json");
  std::string text = test::read_file(data / "oem_orbit.json");
  const auto inline_text = [&](const std::string& file) {
    const std::string key = "\"file\": \"" + file + "\"";
    const size_t at = text.find(key);
    ASSERT_NE(at, std::string::npos) << key;
    text.replace(at, key.size(), "\"text\": " + nlohmann::json(test::read_file(data / file)).dump());
  };
  inline_text("data/leo_sso.oem");
  inline_text("data/leo_sso_nadir.aem");
  const Scenario in_memory = parse_scenario(text, "oem_orbit.json", fs::temp_directory_path());
  const Epoch t = *on_disk.epoch + 600.0;
  EXPECT_EQ(on_disk.spacecraft[0].propagator->state_gcrf(t).r_m, in_memory.spacecraft[0].propagator->state_gcrf(t).r_m);
  InstantRequest request;
  request.at = t;
  const Instant a = solve_instant(on_disk, request);
  const Instant b = solve_instant(in_memory, request);
  EXPECT_EQ(a.state.body.sun_body, b.state.body.sun_body);  // the attitude from the AEM text
  EXPECT_EQ(a.illumination.panels[0].lit_area_m2, b.illumination.panels[0].lit_area_m2);
}

TEST(InlineFiles, TleTextPicksTheSetAsTheFileDoes) {
  const fs::path tle = fs::path(UMBRA_TEST_DATA_DIR) / "tle" / "sentinel2.tle";
  const std::string head = R"({"name": "t", "epoch": "2024-07-05T06:00:00Z", "duration_s": 600, "step_s": 60,
    "sun": {"model": "precise"},
    "body": [{"type": "box", "size_m": [1, 1, 1]}],
    "panels": [{"name": "p", "origin_m": [-1, -1, 0.6], "u": [1, 0, 0], "v": [0, 1, 0], "length_m": 2, "width_m": 2,
                "cells": [4, 4]}],
    "orbit": {"type": "tle", "name": "SENTINEL-2A", )";
  const Scenario from_file = parse_scenario(head + R"("file": "sentinel2.tle"}})", "t.json", tle.parent_path());
  const Scenario from_text = parse_scenario(head + "\"text\": " + nlohmann::json(test::read_file(tle)).dump() + "}}",
                                            "t.json", fs::temp_directory_path());
  const Epoch t = *from_file.epoch + 300.0;
  EXPECT_EQ(from_file.spacecraft[0].propagator->state_gcrf(t).r_m,
            from_text.spacecraft[0].propagator->state_gcrf(t).r_m);
}

// --resume continues only the same run. Two spacecraft read every kind of file (a mesh, an OEM
// orbit, an AEM attitude, a TLE file); a run is interrupted after its first batch, and each
// change since is refused, naming what changed, before the partial files are touched.
class ResumeFingerprint : public ::testing::Test {
 protected:
  fs::path dir = scratch(::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::path scenario = dir / "inputs.json";
  std::string text = R"({"name": "inputs", "epoch": "2026-03-20T00:00:00Z", "duration_s": 5940, "step_s": 10,
    "sun": {"model": "precise"}, "solver": {"method": "projection"},
    "spacecraft": [
      {"name": "oem", "orbit": {"type": "oem", "file": "leo_sso.oem"},
       "attitude": {"type": "aem", "file": "leo_sso_nadir.aem"},
       "body": [{"type": "mesh", "file": "box.obj"}],
       "panels": [{"name": "p", "origin_m": [-2, -2, -1], "u": [1, 0, 0], "v": [0, 1, 0],
                   "length_m": 4, "width_m": 4, "cells": [8, 8],
                   "electrical": {"strings": {"layout": "rows", "cells_per_string": 8}}}]},
      {"name": "tle", "orbit": {"type": "tle", "name": "SENTINEL-2A", "file": "sentinel2.tle"},
       "body": [{"type": "box", "size_m": [1, 1, 1]}],
       "panels": [{"name": "p", "origin_m": [-2, -2, -1], "u": [1, 0, 0], "v": [0, 1, 0],
                   "length_m": 4, "width_m": 4, "cells": [8, 8]}]}]})";

  void SetUp() override {
    const fs::path examples = fs::path(UMBRA_SOURCE_DIR) / "examples" / "data";
    const fs::path data(UMBRA_TEST_DATA_DIR);
    for (const fs::path& f : {examples / "leo_sso.oem", examples / "leo_sso_nadir.aem", data / "meshes" / "box.obj",
                              data / "tle" / "sentinel2.tle"})
      fs::copy_file(f, dir / f.filename());
    std::ofstream(scenario) << text;
  }
  void TearDown() override { fs::remove_all(dir); }

  // A run of the scenario as it is on disk now; `interrupt`: stopped after its first batch.
  RunResult run(const fs::path& out, bool resume, bool interrupt = false, std::optional<SolverMethod> method = {},
                bool strings = false) {
    RunRequest request;
    request.method = method;
    request.strings = strings;
    return test::run_maybe_interrupted(load_scenario(scenario), out, resume, interrupt, request);
  }

  // The message of the InputError a resume of `out` gives; "" when it resumes.
  std::string refusal(const fs::path& out, std::optional<SolverMethod> method = {}, bool strings = false) {
    try {
      run(out, true, true, method, strings);
    } catch (const InputError& e) {
      EXPECT_EQ(e.location(), "--resume");
      return e.message();
    }
    return "";
  }
};

TEST_F(ResumeFingerprint, EveryFileTheScenarioReadsIsAnInput) {
  const Scenario s = load_scenario(scenario);
  std::map<std::string, std::string> names;
  for (const ScenarioInput& i : s.inputs) {
    names[i.key] = i.name;
    EXPECT_EQ(i.hash.rfind("fnv1a64:", 0), 0u) << i.hash;
    EXPECT_EQ(i.hash.size(), 24u) << i.hash;
  }
  const std::map<std::string, std::string> expected = {{"spacecraft[0].body[0].file", "box.obj"},
                                                       {"spacecraft[0].orbit.file", "leo_sso.oem"},
                                                       {"spacecraft[0].attitude.file", "leo_sso_nadir.aem"},
                                                       {"spacecraft[1].orbit.file", "sentinel2.tle"}};
  EXPECT_EQ(names, expected);
  EXPECT_EQ(s.inputs.size(), expected.size());
  // Inline data is part of the scenario's text, not an input.
  EXPECT_TRUE(default_scenario().inputs.empty());
}

TEST_F(ResumeFingerprint, AChangedFileIsRefusedByItsKeyAndTheUnchangedRunResumesByteIdentical) {
  ASSERT_TRUE(run(dir / "full", false).complete());
  const RunResult cut = run(dir / "cut", false, true);
  ASSERT_FALSE(cut.complete());
  ASSERT_GT(cut.steps_done, 0);
  const std::vector<std::pair<std::string, std::string>> files = {{"spacecraft[0].body[0].file", "box.obj"},
                                                                  {"spacecraft[0].orbit.file", "leo_sso.oem"},
                                                                  {"spacecraft[0].attitude.file", "leo_sso_nadir.aem"},
                                                                  {"spacecraft[1].orbit.file", "sentinel2.tle"}};
  for (const auto& [key, name] : files) {
    const std::string original = test::read_file(dir / name);
    std::ofstream(dir / name, std::ios::app) << "\n";  // one byte more: the rows may not change, the input has
    EXPECT_NE(refusal(dir / "cut").find(key + " " + name + " changed since the interrupted run"), std::string::npos)
        << refusal(dir / "cut");
    std::ofstream(dir / name, std::ios::binary | std::ios::trunc) << original;
  }
  const RunResult resumed = run(dir / "cut", true);
  ASSERT_TRUE(resumed.complete());
  EXPECT_EQ(resumed.first_step, cut.steps_done);
  for (const char* file : {"timeseries.csv", "faces.csv"}) {
    EXPECT_EQ(test::read_file(dir / "cut" / file), test::read_file(dir / "full" / file)) << file;
  }
  auto summary = [](const fs::path& p) {
    nlohmann::json j = nlohmann::json::parse(test::read_file(p / "summary.json"));
    j.erase("run_seconds");
    return j;
  };
  EXPECT_EQ(summary(dir / "cut"), summary(dir / "full"));
}

TEST_F(ResumeFingerprint, ChangedOptionsTextOrVersionAreNamed) {
  ASSERT_FALSE(run(dir / "cut", false, true).complete());
  EXPECT_NE(refusal(dir / "cut", SolverMethod::raytrace).find("--method changed from projection to raytrace"),
            std::string::npos);
  EXPECT_NE(refusal(dir / "cut", {}, true).find("--strings is given now but was not to the interrupted run"),
            std::string::npos);
  std::ofstream(scenario) << text << "\n";
  EXPECT_NE(refusal(dir / "cut").find("the scenario text changed since the interrupted run"), std::string::npos);
  std::ofstream(scenario) << text;

  // .umbra-run is JSON a person can read; another version's partial files are refused by version.
  const fs::path fingerprint = dir / "cut" / ".umbra-run";
  nlohmann::json j = nlohmann::json::parse(test::read_file(fingerprint));
  EXPECT_EQ(j.at("method"), "projection");
  EXPECT_EQ(j.at("inputs").size(), 4u);
  EXPECT_EQ(j.at("inputs")[0].at("key"), load_scenario(scenario).inputs[0].key);
  const std::string version = j.at("umbra");
  j["umbra"] = "0.0.1";
  std::ofstream(fingerprint) << j.dump(2);
  EXPECT_NE(refusal(dir / "cut").find("umbra 0.0.1 wrote the partial files, this is " + version), std::string::npos)
      << refusal(dir / "cut");
  std::ofstream(fingerprint) << "0123456789abcdef\n";  // what umbra 0.1.0 wrote before
  EXPECT_NE(refusal(dir / "cut").find("cannot tell what the interrupted run there was"), std::string::npos);
}

// summary.json's run_seconds is the wall time of every segment of an interrupted and resumed run:
// each interruption records its segment's in .umbra-run, and the last adds its own.
TEST_F(ResumeFingerprint, RunSecondsIsTheSumOverTheSegments) {
  const auto recorded = [&] {
    return nlohmann::json::parse(test::read_file(dir / "cut" / ".umbra-run")).at("run_seconds").get<double>();
  };
  ASSERT_FALSE(run(dir / "cut", false, true).complete());
  const double first = recorded();
  EXPECT_GT(first, 0.0);
  const RunResult second = run(dir / "cut", true, true);
  ASSERT_FALSE(second.complete());
  ASSERT_GT(second.steps_done, second.first_step);
  const double two = recorded();
  EXPECT_GT(two, first);
  const RunResult last = run(dir / "cut", true);
  ASSERT_TRUE(last.complete());
  const double total =
      nlohmann::json::parse(test::read_file(dir / "cut" / "summary.json")).at("run_seconds").get<double>();
  EXPECT_EQ(total, two + last.solve_seconds);
  EXPECT_EQ(nlohmann::json::parse(last.summary_json).at("run_seconds").get<double>(), total);
}

TEST(InstantSolver, KeepsItsSolversAndAnswersAsSolveInstant) {
  auto s = std::make_shared<const Scenario>(default_scenario());
  const InstantSolver solver(s);
  for (SolverMethod m : {SolverMethod::raytrace, SolverMethod::projection}) {
    for (long long step : {0LL, 40LL, 10LL, 40LL}) {
      InstantRequest request;
      request.step = step;
      request.method = m;
      const Instant a = solve_instant(*s, request);
      const Instant b = solver.solve(request);
      ASSERT_EQ(a.illumination.panels.size(), b.illumination.panels.size());
      for (size_t p = 0; p < a.illumination.panels.size(); ++p) {
        EXPECT_EQ(a.illumination.panels[p].lit_area_m2, b.illumination.panels[p].lit_area_m2);
        EXPECT_EQ(a.illumination.panels[p].cell_lit_fraction, b.illumination.panels[p].cell_lit_fraction);
      }
    }
  }
  InstantRequest outside;
  outside.step = s->step_count();
  EXPECT_THROW((void)solver.solve(outside), InputError);
}

}  // namespace
}  // namespace umbra
