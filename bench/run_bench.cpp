// Whole runs through the time loop (core/simulation.hpp, run_simulation): the paper's single-axis
// day (examples/paper_single_axis_day.json: the default bus and wings, nadir, single-axis
// tracking, 60 s steps) and the same scenario over a year, with each solver, every step's totals
// handed to a sink that only counts them. This is the engine's cost; `umbra run` adds writing the CSV rows,
// which bench/run_benchmarks.sh times separately with the peak memory of the process.
#include "bench_registry.hpp"

#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/simulation.hpp"
#include "umbra/projection/contour_projection_solver.hpp"
#include "umbra/raytrace/embree_shadow_solver.hpp"

#include <tbb/global_control.h>

#include "umbra/model/error.hpp"

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

namespace umbra::bench {
namespace {

class CountingSink final : public StepSink {
 public:
  void write(size_t, const StepState&, const Illumination& result) override {
    ++rows_;
    for (const PanelIllumination& p : result.panels) lit_ += p.lit_area_m2;
  }
  long long rows() const { return rows_; }
  double lit() const { return lit_; }

 private:
  long long rows_ = 0;
  double lit_ = 0;
};

enum class RunSolver { kProjection, kRaytrace, kAdaptive };

const char* solver_name(RunSolver solver) {
  switch (solver) {
    case RunSolver::kProjection: return "projection";
    case RunSolver::kRaytrace: return "raytrace";
    case RunSolver::kAdaptive: return "adaptive";
  }
  return "?";
}

constexpr const char* kDayFile = "paper_single_axis_day.json";
constexpr const char* kDayDuration = "\"duration_s\": 86400";
constexpr const char* kYearDuration = "\"duration_s\": 31536000";

/// The day scenario, or (`year`) the same one over 365 days, with every panel's grid set to
/// `cells` x `cells` (0 keeps the file's 100 x 50).
Scenario run_scenario(bool year, int cells) {
  const std::filesystem::path file = std::filesystem::path(UMBRA_BENCH_EXAMPLES_DIR) / kDayFile;
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  std::string json = text.str();
  if (year) {
    const size_t at = json.find(kDayDuration);
    UMBRA_CHECK(at != std::string::npos);
    json.replace(at, std::string(kDayDuration).size(), kYearDuration);
  }
  Scenario s = parse_scenario(json, file.string(), file.parent_path());
  if (cells > 0) {
    for (SpacecraftConfig& sc : s.spacecraft) {
      for (Panel& p : sc.spacecraft.panels) p.cells_u = p.cells_v = cells;
    }
  }
  return s;
}

void bm_run(benchmark::State& state, bool year, RunSolver solver, int cells, int threads) {
  const Scenario scenario = run_scenario(year, cells);
  const SolverFactory factory = [solver](const Spacecraft& craft) -> std::unique_ptr<ShadowSolver> {
    if (solver == RunSolver::kProjection) return std::make_unique<ContourProjectionSolver>(craft);
    RaytraceOptions options;
    options.adaptive = solver == RunSolver::kAdaptive;
    return std::make_unique<EmbreeShadowSolver>(craft, options);
  };
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
  long long rows = 0;
  double lit = 0;
  for (auto _ : state) {
    CountingSink sink;
    run_simulation(scenario, factory, sink);
    rows = sink.rows();
    lit = sink.lit();
  }
  state.SetItemsProcessed(state.iterations() * scenario.step_count());  // steps
  state.counters["steps"] = static_cast<double>(scenario.step_count());
  state.counters["rows"] = static_cast<double>(rows);
  state.counters["mean_lit_m2"] = rows > 0 ? lit / static_cast<double>(rows) : 0.0;
  const Spacecraft& craft = scenario.spacecraft.at(0).spacecraft;
  state.counters["cells"] = static_cast<double>(craft.panels.empty() ? 0 : craft.panels[0].cell_count());
}

}  // namespace

void register_runs(bool quick) {
  struct Run {
    const char* label;
    bool year;
    int iterations;
  };
  const std::vector<Run> runs =
      quick ? std::vector<Run>{{"day", false, 3}} : std::vector<Run>{{"day", false, 3}, {"year", true, 1}};
  for (const Run& run : runs) {
    for (RunSolver solver : {RunSolver::kProjection, RunSolver::kRaytrace, RunSolver::kAdaptive}) {
      // The setting: the file's grids (100 x 50) for projection, 100 x 100 for the rays.
      const int cells = solver == RunSolver::kProjection ? 0 : 100;
      for (int threads : {1, 2}) {
        if (run.iterations == 1 && threads == 1) continue;  // a year on one thread: too long to repeat
        const std::string name = std::string("run.") + solver_name(solver) + "/" + run.label + "/" +
                                 std::to_string(cells) + "/t" + std::to_string(threads);
        timed(benchmark::RegisterBenchmark(name.c_str(), bm_run, run.year, solver, cells, threads))
            ->Unit(benchmark::kSecond)
            ->Iterations(run.iterations);
      }
    }
  }
}

}  // namespace umbra::bench
