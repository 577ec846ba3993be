#include "commands.hpp"

#include "umbra/model/error.hpp"
#include "umbra/output/run_outputs.hpp"
#include "umbra/scenario/run_files.hpp"
#include "umbra/tools/cli.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>

namespace umbra::cli {

namespace {

// The scenario and method summary.json records; the embedded default's source is not a file.
struct RunMade {
  std::string source;
  SolverMethod method = SolverMethod::raytrace;
};

RunMade read_summary(const std::filesystem::path& dir) {
  const auto file = dir / "summary.json";
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "", "no complete run there (umbra run --out " + dir.string() + " writes it)");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("source") || !j["source"].is_string() ||
      !j.contains("method") || !j["method"].is_string() || !parse_solver_method(j["method"].get<std::string>()))
    throw InputError(file.string(), "", "not a summary.json written by umbra run");
  return {j["source"].get<std::string>(), *parse_solver_method(j["method"].get<std::string>())};
}

}  // namespace

int plot_command(const PlotArgs& a, std::ostream& out, std::ostream& err) {
  const std::filesystem::path dir(a.out_dir);
  const RunMade made = read_summary(dir);
  const std::string netcdf = table_file_name("timeseries.csv", TableFormat::netcdf);
  if (!std::filesystem::exists(dir / "timeseries.csv") && std::filesystem::exists(dir / netcdf))
    throw InputError((dir / netcdf).string(), "",
                     "the curves and the report are drawn from CSV tables, and this run wrote NetCDF "
                     "(--format netcdf): run it again without --format netcdf to draw them");
  std::string file = a.scenario_file;
  if (file.empty() && made.source != "<default scenario>") {
    file = made.source;
    if (!std::filesystem::exists(file))
      throw InputError((dir / "summary.json").string(), "source",
                       "the run's scenario " + file + " is not there any more; give it with --scenario FILE");
  }
  const Scenario s = load(file, err);
  const RunOutputs drawn =
      redraw_run_outputs(s, made.method, dir, RunOutputOptions{.curves = true, .report = a.report, .cancel = stop_flag()}, err);
  if (drawn.interrupted) {
    err << "umbra plot: interrupted; run it again to draw the rest\n";
    return kExitInterrupted;
  }
  if (!drawn.curves && !drawn.report) {
    err << "umbra plot: nothing drawn (see the warning above)\n";
    return kExitInternal;
  }
  out << "wrote " << (drawn.curves ? (dir / "curves").string() + "/*.png" : std::string("no curves"));
  if (drawn.report) out << ", " << (dir / "report.html").string();
  out << "\n";
  return kExitOk;
}

}  // namespace umbra::cli
