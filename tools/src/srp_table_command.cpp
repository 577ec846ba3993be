#include "srp_table_command.hpp"

#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/srp_table.hpp"
#include "umbra/tools/cli.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>

namespace umbra {

CLI::App* add_srp_table_command(CLI::App& app, SrpTableArgs& args) {
  CLI::App* cmd = app.add_subcommand(
      "srp-table", "Tabulate the SRP force and torque over the Sun's direction in the body frame (GMAT/STK SPAD)");
  cmd->fallthrough();
  cmd->add_option("scenario", args.scenario_file, "Scenario JSON file (default: the embedded default scenario)");
  cmd->add_option("--method", args.method, "Shadow algorithm, overriding the scenario's solver.method")
      ->check(CLI::IsMember({"raytrace", "projection"}));
  cmd->add_option("--spacecraft", args.spacecraft, "Which spacecraft of the scenario (default: the first)");
  cmd->add_option("--step-deg", args.step_deg, "Azimuth and elevation step [deg]; divides 180")->capture_default_str();
  cmd->add_option("--out", args.out, "Output folder")->capture_default_str();
  cmd->add_option("--format", args.format, "csv: srp_table.csv; spad: also srp_table.spad (whole-degree steps)")
      ->check(CLI::IsMember({"csv", "spad"}))
      ->capture_default_str();
  cmd->add_flag("--quiet", args.quiet, "No progress line on stderr");
  return cmd;
}

int srp_table_command(const SrpTableArgs& args, std::ostream& out, std::ostream& err) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  const Scenario s = args.scenario_file.empty() ? default_scenario() : load_scenario(args.scenario_file);
  for (const std::string& w : s.warnings) err << "warning: " << s.source << ": " << w << "\n";
  SrpTableRequest request;
  request.spacecraft = args.spacecraft.empty() ? 0 : s.spacecraft_index(args.spacecraft);
  request.step_deg = args.step_deg;
  if (!args.method.empty()) request.method = *parse_solver_method(args.method);
  request.cancel = args.cancel;
  bool reported = false;
  auto last = std::chrono::steady_clock::now();
  request.progress = [&](long long done, long long total) {
    // As `umbra run`: a progress line only after 2 s, at most twice a second.
    const auto now = std::chrono::steady_clock::now();
    if (args.quiet || seconds() < 2.0 || std::chrono::duration<double>(now - last).count() < 0.5) return;
    last = now;
    reported = true;
    char line[128];
    std::snprintf(line, sizeof line, "\rdirection %lld / %lld (%.0f%%), %.1f s", done, total, 100.0 * done / total,
                  seconds());
    err << line << std::flush;
  };
  const SrpTable table = srp_table(s, request);
  if (reported) err << "\n";
  if (!table.complete) {
    err << "umbra srp-table: interrupted; nothing written\n";
    return kExitInterrupted;
  }
  const auto files = write_srp_table(table, args.out, args.format == "spad");
  char line[256];
  std::snprintf(line, sizeof line, "umbra srp-table: scenario '%s', spacecraft '%s', method %s, %d bounce%s, %g deg: ",
                s.name.c_str(), table.spacecraft.c_str(), std::string(to_string(table.method)).c_str(), table.bounces,
                table.bounces == 1 ? "" : "s", table.step_deg);
  out << line << table.rows.size() << " rows (" << table.directions << " directions) in ";
  std::snprintf(line, sizeof line, "%.3f s\n", seconds());
  out << line;
  for (const auto& f : files) out << "wrote " << f.string() << "\n";
  return kExitOk;
}

}  // namespace umbra
