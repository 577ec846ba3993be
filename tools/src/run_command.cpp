#include "commands.hpp"

#include "umbra/cluster/cluster.hpp"
#include "umbra/model/error.hpp"
#include "umbra/output/run_outputs.hpp"
#include "umbra/scenario/run.hpp"
#include "umbra/scenario/run_files.hpp"
#include "umbra/tools/cli.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>

namespace umbra::cli {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The run's table on stdout: one line per panel, from the run's summary. The name columns are as
// wide as the longest name; the electrical columns appear when some panel has an electrical model.
void print_run_table(const RunResult& r, std::ostream& out) {
  size_t sc_width = std::string_view("spacecraft").size(), panel_width = std::string_view("panel").size();
  bool power = false;
  for (const SpacecraftSummary& sc : r.summary) {
    sc_width = std::max(sc_width, sc.name.size());
    for (const PanelSummary& p : sc.panels) {
      panel_width = std::max(panel_width, p.name.size());
      power = power || p.power.has_value();
    }
  }
  const int w1 = static_cast<int>(sc_width), w2 = static_cast<int>(panel_width);
  char line[512];
  std::snprintf(line, sizeof line, "%-*s  %-*s %10s %10s %11s %10s %10s %12s %12s %15s", w1, "spacecraft", w2,
                "panel", "mean_lit", "min_lit", "min_lit_sun", "mean_lit_sun", "lit_time_h", "sun_behind_h",
                "incident_Wh", "energy_lit_frac");
  out << line;
  if (power) {
    std::snprintf(line, sizeof line, " %13s %9s", "electrical_Wh", "mismatch");
    out << line;
  }
  out << "\n";
  for (const SpacecraftSummary& sc : r.summary) {
    for (const PanelSummary& p : sc.panels) {
      // A quantity that does not exist (the Sun never up, 0 / 0) is '-', never a made-up 0.
      const auto cell = [](const std::optional<double>& v, int width, const char* format) {
        char buf[32];
        if (v)
          std::snprintf(buf, sizeof buf, format, width, *v);
        else
          std::snprintf(buf, sizeof buf, "%*s", width, "-");
        return std::string(buf);
      };
      std::snprintf(line, sizeof line, "%-*s  %-*s %10.4f %10.4f %s %s %10.3f %12.3f %12.2f %s", w1, sc.name.c_str(),
                    w2, p.name.c_str(), p.mean_lit_fraction, p.min_lit_fraction,
                    cell(p.min_lit_fraction_sunlit, 11, "%*.4f").c_str(),
                    cell(p.mean_lit_fraction_sunlit, 12, "%*.4f").c_str(), p.lit_time_s / 3600.0,
                    p.sun_behind_time_s / 3600.0, p.incident_energy_Wh,
                    cell(p.energy_weighted_lit_fraction, 15, "%*.4f").c_str());
      out << line;
      if (p.power) {
        std::snprintf(line, sizeof line, " %13.2f %9.4f", p.power->energy_Wh, p.power->mismatch_loss_fraction);
        out << line;
      } else if (power) {
        std::snprintf(line, sizeof line, " %13s %9s", "-", "-");
        out << line;
      }
      out << "\n";
    }
    // The total, and which intervals the run cuts: '<' one under way at the run's start (its entry
    // is the start), '>' one still under way at the end (no exit).
    std::snprintf(line, sizeof line, "  %s: %zu eclipse interval(s), %.3f s in eclipse", sc.name.c_str(),
                  sc.eclipse_intervals.size(), sc.eclipse_total_s);
    out << line;
    if (!sc.eclipse_intervals.empty() && sc.eclipse_intervals.front().starts_before_run)
      out << " <first started before the run";
    if (!sc.eclipse_intervals.empty() && sc.eclipse_intervals.back().ends_after_run)
      out << " >last ends after the run";
    out << "\n";
  }
  const long long solved = r.steps_total - r.first_step;
  std::snprintf(line, sizeof line, "\nsolved %lld steps in %.3f s (%.1f steps/s)\n", solved, r.solve_seconds,
                static_cast<double>(solved) / std::max(r.solve_seconds, 1e-9));
  out << line;
}

}  // namespace

int run_command(const RunArgs& a, std::ostream& out, std::ostream& err) {
  const auto t0 = std::chrono::steady_clock::now();
  const Scenario s = load(a.common.scenario_file, err);
  const std::filesystem::path dir(a.out_dir);
  RunRequest request;
  request.method = method_for(a.common.method, s);
  request.out_dir = dir;
  request.resume = a.resume;
  request.strings = a.strings;
  request.tables.format = kTableFormatNames.parse(a.format).value_or(TableFormat::csv);
  for (size_t begin = 0; !a.columns.empty();) {  // "a,b,c"; the library checks each name
    const size_t end = std::min(a.columns.find(',', begin), a.columns.size());
    request.tables.columns.push_back(a.columns.substr(begin, end - begin));
    if (end == a.columns.size()) break;
    begin = end + 1;
  }
  // The curves and the report read the CSV tables: a NetCDF run has none to read.
  const bool netcdf = request.tables.format == TableFormat::netcdf;
  if (netcdf && a.report)
    throw InputError(s.source, "--report", "the report is drawn from the CSV tables, not from --format netcdf");
  request.cancel = stop_flag();
  auto last_report = std::chrono::steady_clock::now();
  bool reported = false;
  request.progress = [&](long long done, long long total) {
    // A progress line only for runs long enough to wonder about (after 2 s), at most twice a second.
    const auto now = std::chrono::steady_clock::now();
    if (a.quiet || seconds_since(t0) < 2.0 || std::chrono::duration<double>(now - last_report).count() < 0.5) return;
    last_report = now;
    reported = true;
    char line[128];
    std::snprintf(line, sizeof line, "\rstep %lld / %lld (%.0f%%), %.1f s", done, total, 100.0 * done / total,
                  seconds_since(t0));
    err << line << std::flush;
  };
  // Under mpirun / srun every rank runs this; rank 0 alone prints and writes (tools/cluster).
  const cluster::World world = cluster::world();
  // The header first, flushed: an interrupted run (or one piped into another program) shows it.
  if (world.root()) {
    out << "umbra run: scenario '" << s.name << "' (" << s.source << "), method " << to_string(*request.method)
        << ", " << s.step_count() << (s.step_count() == 1 ? " step" : " steps");
    if (s.step_count() > 1) out << " of " << s.step_s << " s";
    if (world.size > 1) out << " on " << world.size << " MPI ranks";
    out << "\n\n" << std::flush;
  }
  // Ctrl-C stops the solve between batches and the drawing after it (the plot script gets it too).
  StopSignals signals;
  const RunResult result = cluster::run_to_files(s, request);
  if (!world.root()) return kExitOk;
  if (reported) err << "\n";
  if (!result.complete()) {
    err << "umbra run: interrupted after step " << result.steps_done << " of " << result.steps_total
        << "; the rows so far are in " << (dir / "timeseries.csv.partial").string()
        << "; continue with the same command and --resume\n";
    return kExitInterrupted;
  }
  if (reported) err << "\n";

  // summary.json is written: the results are complete whatever happens while drawing.
  const RunOutputs extras =
      write_run_outputs(s, result, dir, RunOutputOptions{.curves = !a.no_curves && !netcdf, .report = a.report, .cancel = stop_flag()}, err);

  print_run_table(result, out);
  // Every file the run wrote (issue 28 item 19: srp.csv, strings.csv and the renders were left out).
  const auto table = [&](const char* csv) { return table_file_name(csv, request.tables.format); };
  out << "wrote " << (dir / table("timeseries.csv")).string() << ", " << table("faces.csv");
  if (writes_srp(s)) out << ", " << table("srp.csv");
  if (a.strings) out << ", " << table("strings.csv");
  out << ", summary.json";
  if (writes_power_budget(s)) out << ", " << table("power_budget.csv");
  if (extras.mask_count) out << ", masks/ (worst-shadowed step)";
  if (extras.curves) out << ", curves/*.png";
  if (extras.report) out << ", report.html";
  if (extras.report && result.worst.step >= 0) out << ", render_worst_iso.png, render_worst_sun.png";
  out << "\n";
  if (extras.interrupted) {
    const bool curves_missing = !a.no_curves && !extras.curves;
    err << "umbra run: interrupted while drawing; the results are complete in " << dir.string()
        << " (CSVs, summary.json), but " << (curves_missing ? "curves/*.png" : "")
        << (curves_missing && a.report ? " and " : "") << (a.report ? "report.html" : "")
        << (curves_missing && a.report ? " are" : " is") << " missing; draw them with: umbra plot " << dir.string()
        << (a.report ? " --report" : "") << "\n";
    return kExitInterrupted;
  }
  return kExitOk;
}

}  // namespace umbra::cli
