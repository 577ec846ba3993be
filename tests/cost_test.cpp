// The cost model (umbra/scenario/cost.hpp) and the limits it enforces: the functions that do the
// work refuse a request beyond Limits with the figure and the limit named, before they allocate;
// the estimates bound the real sizes of what is returned and written, closely.
#include "umbra/model/error.hpp"
#include "umbra/model/limits.hpp"
#include "umbra/output/compare.hpp"
#include "umbra/output/result_json.hpp"
#include "umbra/scenario/cost.hpp"
#include "umbra/scenario/run.hpp"
#include "umbra/scenario/solver_factory.hpp"

#include "support/compare.hpp"
#include "support/input_error.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <malloc.h>
#include <unistd.h>

namespace umbra {
namespace {

namespace fs = std::filesystem;
using test::throws_input_error;


// The default scenario with its JSON edited (a key path set to a value).
Scenario default_with(const std::function<void(nlohmann::json&)>& edit, const std::string& source = "edited.json") {
  nlohmann::json j = nlohmann::json::parse(default_scenario_json());
  edit(j);
  return parse_scenario(j.dump(), source, fs::current_path());
}

// An example of examples/ with its span cut to `duration_s` (0: as it is).
Scenario example(const std::string& name, double duration_s = 0) {
  const fs::path dir = fs::path(UMBRA_SOURCE_DIR) / "examples";
  nlohmann::json j = nlohmann::json::parse(test::read_file(dir / name));
  if (duration_s > 0) j["duration_s"] = duration_s;
  return parse_scenario(j.dump(), name, dir);
}

// Panel `index` of `m` x `n` cells, beside the default bus.
nlohmann::json wide_panel(int index, int m, int n) {
  std::string name = "p";
  name += std::to_string(index);
  return {{"name", name}, {"origin_m", {0.0, 0.55 + 0.01 * index, -0.5}}, {"u", {0, 1, 0}}, {"v", {0, 0, 1}},
          {"length_m", 2.0}, {"width_m", 1.0}, {"cells", {m, n}}};
}

// ---------------------------------------------------------------------------------------------
// Refusals, by the library functions themselves

TEST(Limits, CompareRefusesMoreSamplesPerCellThanTheLimit) {
  const Scenario s = default_scenario();
  // The CLI, the service and Python accepted 64 before: the library now says no, once.
  EXPECT_TRUE(throws_input_error([&] { (void)compare_instant(s, 0, std::nullopt, 32); },
                                 {.file = "<default scenario>",
                                  .words = {"compare asks for 32 x 32 samples per cell", "1 ... 16",
                                            "Limits::kMaxSamplesPerCell"},
                                  .one_line = true}));
  EXPECT_TRUE(throws_input_error([&] { (void)compare_instant(s, 0, std::nullopt, -2); },
                                 {.words = {"-2 x -2 samples per cell"}}));
  // The limit itself is allowed.
  EXPECT_NO_THROW(check_limits(estimate_compare(s, 0, Limits::kMaxSamplesPerCell), "compare"));
}

TEST(Limits, OnePanelsRaysAtTheComparisonsSamples) {
  // k = 16 is allowed, but not on a 4096 x 4096 panel (4.3e9 rays; the per-panel limit is 2.7e8).
  const Scenario s = default_with([](nlohmann::json& j) { j["panels"][0]["cells"] = {4096, 4096}; });
  EXPECT_TRUE(throws_input_error([&] { (void)compare_instant(s, 0, std::nullopt, 16); },
                                 {.file = "edited.json",
                                  .words = {"compare asks for 4.3e9 rays on one panel (1.7e7 cells x 16^2 samples)",
                                            "Limits::kMaxSamplesPerPanel"}}));
}

TEST(Limits, TheTotalRaysOfOneSolveAreBoundedOverEveryPanel) {
  // 32 panels of 1024 x 1024 cells at k = 16: each panel is within its limit (2^28 rays), their
  // sum (8.6e9) is not.
  const Scenario s = default_with([](nlohmann::json& j) {
    j["panels"] = nlohmann::json::array();
    for (int p = 0; p < 32; ++p) j["panels"].push_back(wide_panel(p, 1024, 1024));
  });
  EXPECT_TRUE(throws_input_error(
      [&] { (void)compare_instant(s, 0, std::nullopt, 16); },
      {.words = {"compare asks for 8.6e9 rays (3.4e7 cells over 32 panels x 16^2 samples per cell)",
                 "the limit is 4.3e9 (Limits::kMaxRaysPerSolve)"}}));
  // The same through a solar disk of 1024 directions at the scenario's k = 1: 8.4e6 rays a
  // direction, 8.6e9 in all.
  const Scenario disk = default_with([](nlohmann::json& j) {
    j["panels"] = nlohmann::json::array();
    for (int p = 0; p < 8; ++p) j["panels"].push_back(wide_panel(p, 1024, 1024));
    j["solver"]["sun_disk"] = true;
    j["solver"]["sun_disk_samples"] = 1024;
  });
  InstantRequest request;
  request.cells = false;
  EXPECT_TRUE(throws_input_error([&] { (void)solve_instant(disk, request); },
                                 {.words = {"snapshot asks for 8.6e9 rays (8.4e6 cells over 8 panels x 1^2 samples per cell x 1024 sun-disk directions)",
                                            "Limits::kMaxRaysPerSolve"}}));
  InstantSolver pooled(std::make_shared<const Scenario>(disk));
  EXPECT_TRUE(throws_input_error([&] { (void)pooled.solve(request); }, {.words = {"Limits::kMaxRaysPerSolve"}}));
  // The projection casts no rays: the same request is within the limits.
  request.method = SolverMethod::projection;
  EXPECT_NO_THROW(check_limits(estimate_instant(disk, request), "snapshot"));
}

TEST(Limits, PerCellResultsAreBoundedPerSolveAndPerRun) {
  // Five panels of 4096 x 4096 cells: 8.4e7 per-cell results at once, over the 6.7e7 limit;
  // without cells the same snapshot is allowed.
  const Scenario s = default_with([](nlohmann::json& j) {
    j["panels"] = nlohmann::json::array();
    for (int p = 0; p < 5; ++p) j["panels"].push_back(wide_panel(p, 4096, 4096));
  });
  InstantRequest request;
  request.method = SolverMethod::projection;
  EXPECT_TRUE(throws_input_error([&] { (void)solve_instant(s, request); },
                                 {.words = {"snapshot asks for 8.4e7 per-cell results (over 5 panels)",
                                            "Limits::kMaxCellsPerSolve"}}));
  request.cells = false;
  EXPECT_NO_THROW(check_limits(estimate_instant(s, request), "snapshot"));

  // A run that asks for cells (a power model's) over 100 000 steps of one 4096 x 4096 panel: 1.7e12
  // per-cell results, over the run's limit; StepRunner refuses it before solving anything.
  const Scenario year = default_with([](nlohmann::json& j) {
    j["panels"] = nlohmann::json::array({wide_panel(0, 4096, 4096)});
    j["duration_s"] = 60.0 * 100000;
  });
  RunOptions options = run_options(year);
  options.solve.cells = true;
  options.method = SolverMethod::projection;
  EXPECT_TRUE(throws_input_error(
      [&] { StepRunner runner(year, solver_factory(year, SolverMethod::projection), options); },
      {.words = {"the run asks for 1.7e12 per-cell results (1.0e5 steps x 1.7e7 cells)",
                 "Limits::kMaxCellStepsPerRun"}}));
}

TEST(Limits, MessagesNameTheRunsOutput) {
  WorkEstimate e;
  e.source = "big.json";
  e.steps = 10'000'000;
  e.output_bytes = 5ULL << 40;
  EXPECT_TRUE(throws_input_error([&] { check_limits(e, "the run"); },
                                 {.file = "big.json",
                                  .words = {"the run asks for 5.5e12 bytes of output (1.0e7 steps)",
                                            "Limits::kMaxRunOutputBytes"}}));
}

// ---------------------------------------------------------------------------------------------
// The estimates against what is really returned and written

void expect_close_bound(std::uint64_t estimate, size_t actual, double slack, const std::string& what) {
  EXPECT_GE(estimate, actual) << what;
  EXPECT_LT(static_cast<double>(estimate), slack * static_cast<double>(actual)) << what;
}

size_t snapshot_bytes(const Scenario& s, const InstantRequest& request) {
  const Instant instant = solve_instant(s, request);
  return snapshot_to_json(s, request.spacecraft, instant, request.cells).dump(2).size() + 1;
}

TEST(Estimates, BoundTheSnapshotsDocumentWithCells) {
  const Scenario s = default_scenario();
  const Scenario k2 = default_with([](nlohmann::json& j) { j["solver"]["samples_per_cell"] = 2; });
  const Scenario k4 = default_with([](nlohmann::json& j) { j["solver"]["samples_per_cell"] = 4; });
  // The wing's root in the bus's shadow (1200 s), the Earth's penumbra (1930 s: 59 % of the Sun)
  // and its umbra (3000 s): the ray tracer's cells are m / k^2 times the sunlit fraction.
  for (const Scenario* scenario : {&s, &k2, &k4}) {
    for (const char* at : {"0", "1200", "1930", "3000"}) {
      InstantRequest request;
      request.at = parse_instant(at, *scenario);
      request.faces = std::string(at) == "1200";
      const std::string what = "raytrace k=" + std::to_string(scenario->solver.samples_per_cell) + " at " + at;
      expect_close_bound(estimate_instant(*scenario, request).output_bytes, snapshot_bytes(*scenario, request), 2.0,
                         what);
    }
  }
  // The projection's cells are exact fractions, up to 22 characters each where the shadow's edge
  // crosses them and 3 ("1.0") elsewhere: the bound allows every cell to be crossed.
  InstantRequest request;
  request.at = parse_instant("1200", s);
  request.method = SolverMethod::projection;
  expect_close_bound(estimate_instant(s, request).output_bytes, snapshot_bytes(s, request), 2.5, "projection");
}

// The service's estimate: the same figures, worked out once per spacecraft of the scenario.
TEST(Estimates, InstantSolverEstimatesAsEstimateInstant) {
  const auto s = std::make_shared<const Scenario>(example("two_spacecraft.json"));
  const InstantSolver pooled(s);
  for (size_t craft = 0; craft < s->spacecraft.size(); ++craft) {
    for (const char* at : {"0", "1200"}) {
      InstantRequest request;
      request.spacecraft = craft;
      request.at = parse_instant(at, *s);
      request.method = SolverMethod::raytrace;
      request.faces = craft == 1;
      const WorkEstimate a = pooled.estimate(request), b = estimate_instant(*s, request);
      EXPECT_EQ(a.output_bytes, b.output_bytes);
      EXPECT_EQ(a.memory_bytes, b.memory_bytes);
      EXPECT_EQ(a.panel_rays, b.panel_rays);
      EXPECT_EQ(a.face_samples, b.face_samples);
    }
  }
  InstantRequest request;
  request.spacecraft = 2;
  EXPECT_TRUE(throws_input_error([&] { (void)pooled.estimate(request); }, {.location = "spacecraft"}));
}

TEST(Estimates, BoundTheDocumentsWithFacesAndTheComparison) {
  const Scenario dish = example("dish_srp.json");
  InstantRequest request;
  request.at = parse_instant("780", dish);
  request.faces = true;
  request.cells = false;
  expect_close_bound(estimate_instant(dish, request).output_bytes, snapshot_bytes(dish, request), 2.0,
                     "dish, faces and srp");
  for (const Scenario* s : {&dish}) {
    const InstantComparison ic = compare_instant(*s, 0, parse_instant("780", *s), 2);
    const size_t actual = instant_comparison_to_json(*s, 0, ic).dump(2).size() + 1;
    expect_close_bound(estimate_compare(*s, 0, 2).output_bytes, actual, 2.0, "compare");
  }
}

size_t csv_bytes(const fs::path& dir) {
  size_t bytes = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".csv") bytes += static_cast<size_t>(entry.file_size());
  }
  return bytes;
}

TEST(Estimates, BoundTheCsvFilesOfARun) {
  struct Case {
    std::string name;
    Scenario scenario;
    bool strings;
  };
  std::vector<Case> cases;
  cases.push_back({"default", default_scenario(), false});
  cases.push_back({"dish_srp", example("dish_srp.json", 1800), false});
  {  // with earth_radiation: the Earth's columns of timeseries.csv, faces.csv and srp.csv
    const fs::path dir = fs::path(UMBRA_SOURCE_DIR) / "examples";
    nlohmann::json j = nlohmann::json::parse(test::read_file(dir / "dish_srp.json"));
    j["duration_s"] = 1800;
    j["earth_radiation"] = {{"albedo", {{"model", "constant"}, {"value", 0.3}}},
                            {"ir", {{"model", "constant"}, {"olr_w_m2", 237}}},
                            {"directions", 64}};
    cases.push_back({"dish_srp_earth", parse_scenario(j.dump(), "dish_srp.json", dir), false});
  }
  cases.push_back({"power_strings", example("paper_single_axis_power.json", 3600), true});
  cases.push_back({"two_spacecraft", example("two_spacecraft.json", 1800), false});
  cases.push_back({"fixed_sun", example("fixed_sun_snapshot.json"), false});
  cases.push_back({"tle", example("tle_sentinel2a.json", 1800), false});
  for (const Case& c : cases) {
    const fs::path dir = fs::path(::testing::TempDir()) / ("umbra_cost_" + c.name);
    fs::remove_all(dir);
    RunRequest request;
    request.method = SolverMethod::projection;
    request.out_dir = dir;
    request.strings = c.strings;
    ASSERT_TRUE(run_to_files(c.scenario, request).complete()) << c.name;
    RunOptions options = run_options(c.scenario, c.strings);
    options.method = SolverMethod::projection;
    expect_close_bound(estimate_run(c.scenario, options).output_bytes, csv_bytes(dir), 2.0, c.name);
    fs::remove_all(dir);
  }
}

TEST(Estimates, ARunsStepsAndRaysAreThoseOfItsSpacecraft) {
  const Scenario s = example("two_spacecraft.json");
  RunOptions options = run_options(s);
  options.method = SolverMethod::raytrace;
  const WorkEstimate run = estimate_run(s, options);
  EXPECT_EQ(run.steps, s.step_count());
  long long cells = 0, rays = 0;
  for (const SpacecraftConfig& sc : s.spacecraft) {
    for (const Panel& p : sc.spacecraft.panels) cells += p.cell_count();
    rays += receiver_samples(sc.spacecraft, s.solver.face_samples_per_m2);
  }
  EXPECT_EQ(run.cells, cells);
  EXPECT_EQ(run.panel_rays, cells * s.solver.samples_per_cell * s.solver.samples_per_cell);
  EXPECT_EQ(run.face_samples, rays);
  options.first_step = 10;
  EXPECT_EQ(estimate_run(s, options).steps, s.step_count() - 10);
}

// The resident memory of this process and the heap's bytes in use (the heap may reuse pages that
// earlier tests freed, which hides growth from the first; the second misses memory mapped apart).
long long resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  long long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * ::sysconf(_SC_PAGESIZE);
}
long long heap_bytes() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<long long>(m.uordblks + m.hblkhd);
}

TEST(Estimates, BoundTheSolversMemoryOnALargeMesh) {
  // The default scenario with a 100k-triangle sphere for a bus: the solvers' set-up dominates.
  Scenario s = default_scenario();
  s.spacecraft[0].spacecraft.parts[0].mesh = TriangleMesh::uv_ellipsoid(Vec3(0.5, 0.5, 0.75), 250, 200);
  const long long triangles = static_cast<long long>(s.spacecraft[0].spacecraft.parts[0].mesh.faces().size());
  ASSERT_GT(triangles, 99'000);
  for (const SolverMethod method : {SolverMethod::raytrace, SolverMethod::projection}) {
    InstantRequest request;
    request.method = method;
    const WorkEstimate e = estimate_instant(s, request);
    const long long resident = resident_bytes(), heap = heap_bytes();
    auto solver = make_solver(method, s, s.spacecraft[0].spacecraft);
    const Illumination result = solver->solve(SpacecraftTimeline(s, 0).state(0, {}).body, SolveOptions{true, false});
    EXPECT_LE(resident_bytes() - resident, static_cast<long long>(e.memory_bytes)) << to_string(method);
    EXPECT_LE(heap_bytes() - heap, static_cast<long long>(e.memory_bytes)) << to_string(method);
    EXPECT_FALSE(result.panels.empty());
  }
}

}  // namespace
}  // namespace umbra
