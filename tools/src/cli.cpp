#include "umbra/tools/cli.hpp"

#include "commands.hpp"
#include "srp_table_command.hpp"
#include "umbra/model/error.hpp"
#include "umbra/model/limits.hpp"
#include "umbra/raytrace/scene_renderer.hpp"
#include "umbra/scenario/run_files.hpp"
#include "umbra/version.hpp"

#include <CLI/CLI.hpp>
#include <OpenImageIO/oiioversion.h>
#include <embree3/rtcore_config.h>
#include <oneapi/tbb/version.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <limits>
#include <new>
#include <optional>
#include <ostream>
#include <string>

// The command line: each subcommand's arguments bound with CLI11 here (add_<name>), its work done
// by its function in tools/src/<name>_command.cpp (commands.hpp); run_cli parses and dispatches.

namespace umbra {

namespace {

using cli::CommonOptions;

void add_common(CLI::App& cmd, CommonOptions& o) {
  cmd.add_option("scenario", o.scenario_file, "Scenario JSON file (default: the embedded default scenario)");
  cmd.add_option("--method", o.method, "Shadow algorithm, overriding the scenario's solver.method")
      ->check(CLI::IsMember(kSolverMethodNames.names()));
}

CLI::App* add_snapshot(CLI::App& app, cli::SnapshotArgs& a) {
  CLI::App* snap = app.add_subcommand("snapshot", "Solve one instant and print the result as JSON");
  snap->fallthrough();
  add_common(*snap, a.common);
  snap->add_flag("--cells", a.cells, "Include the per-cell lit fractions (index j*M + i)");
  snap->add_flag("--faces", a.faces,
                 "Also every body face and panel side: lit area, absorbed flux, SRP force and torque (with \"srp\")");
  snap->add_option("--masks", a.masks_dir, "Write <panel>.png and <panel>.exr shadow masks into this folder");
  snap->add_option("--at", a.at,
                   "Instant: ISO-8601 UTC (2026-03-20T06:00:00Z) or seconds since the epoch (600); default: the epoch");
  snap->add_option("--spacecraft", a.spacecraft, "Which spacecraft of the scenario (default: the first)");
  return snap;
}

CLI::App* add_run(CLI::App& app, cli::RunArgs& a) {
  CLI::App* run = app.add_subcommand("run", "The main job: the time series over the scenario's span, with curves");
  run->fallthrough();
  add_common(*run, a.common);
  run->add_option("--out", a.out_dir, "Output folder")->capture_default_str();
  run->add_flag("--quiet", a.quiet, "No progress line on stderr");
  run->add_flag("--strings", a.strings, "Also write strings.csv: each string's voltage, current and power per step");
  run->add_flag("--resume", a.resume, "Continue an interrupted run in --out from its last complete step");
  run->add_flag("--report", a.report, "Also write report.html (self-contained: curves, tables, renders, masks)");
  run->add_flag("--no-curves", a.no_curves, "Do not draw curves/*.png (umbra plot OUT draws them later)");
  run->add_option("--columns", a.columns,
                  "Write only these columns of the tables (comma-separated; time and name columns are always kept)");
  run->add_option("--format", a.format,
                  "The tables' format: csv, or netcdf (NetCDF-4, CF conventions; no curves are drawn from it)")
      ->check(CLI::IsMember(kTableFormatNames.names()))
      ->capture_default_str();
  return run;
}

CLI::App* add_plot(CLI::App& app, cli::PlotArgs& a) {
  CLI::App* plot = app.add_subcommand("plot", "Draw the curves (and the report) of a finished run's output folder, no solve");
  plot->fallthrough();
  plot->add_option("out", a.out_dir, "The run's output folder (umbra run --out)")->required();
  plot->add_flag("--report", a.report, "Also write report.html");
  plot->add_option("--scenario", a.scenario_file,
                   "The run's scenario file (default: the one its summary.json names)");
  return plot;
}

CLI::App* add_compare(CLI::App& app, cli::CompareArgs& a) {
  CLI::App* cmp = app.add_subcommand("compare", "Run both solvers on the same input and check them against each other");
  cmp->fallthrough();
  cmp->add_option("scenario", a.common.scenario_file, "Scenario JSON file (default: the embedded default scenario)");
  cmp->add_option("--at", a.at,
                  "Instant: ISO-8601 UTC (2026-03-20T06:00:00Z) or seconds since the epoch (600); default: the epoch");
  cmp->add_option("--spacecraft", a.spacecraft, "Which spacecraft of the scenario (default: the first)");
  // A positive count here; its limit is the library's (compare_instant refuses beyond it).
  cmp->add_option("--samples", a.samples,
                  "k x k rays per cell, k at most " + std::to_string(Limits::kMaxSamplesPerCell) +
                      " (default: the scenario's samples_per_cell)")
      ->check(CLI::Range(1, std::numeric_limits<int>::max()).description("POSITIVE"));
  cmp->add_flag("--json", a.json, "Print the comparison as JSON");
  return cmp;
}

CLI::App* add_render(CLI::App& app, cli::RenderArgs& render_args) {
  CLI::App* rnd =
      app.add_subcommand("render", "Render the spacecraft in sunlight with its shadows (PNG, or EXR for .exr)");
  rnd->fallthrough();
  rnd->add_option("scenario", render_args.scenario_file, "Scenario JSON file (default: the embedded default scenario)");
  rnd->add_option("--method", render_args.method, "Solver whose cell lit fractions colour the panels")
      ->check(CLI::IsMember(kSolverMethodNames.names()));
  rnd->add_option("--at", render_args.at,
                  "Instant: ISO-8601 UTC (2026-03-20T06:00:00Z) or seconds since the epoch (600); default: the epoch");
  rnd->add_option("--spacecraft", render_args.spacecraft, "Which spacecraft of the scenario (default: the first)");
  rnd->add_option("--out", render_args.out, "Image file (.png, .jpg / .jpeg, .exr)")->capture_default_str();
  rnd->add_option("--size", render_args.size, "Image size WxH")->capture_default_str();
  rnd->add_option("--view", render_args.view, join_names(kViewNames))->capture_default_str();
  rnd->add_option("--samples", render_args.samples, "s x s samples per pixel")
      ->check(CLI::Range(1, Limits::kMaxPixelSamples))
      ->capture_default_str();
  rnd->add_option("--frames", render_args.frames_dir, "Write one frame per step into this folder, and a contact sheet");
  rnd->add_option("--every", render_args.every, "With --frames: every k-th step")->check(CLI::Range(1, 1000000));
  rnd->add_option("--video", render_args.video,
                  "With --frames: assemble an MP4 with ffmpeg (skipped if not installed)");
  return rnd;
}

CLI::App* add_scenario(CLI::App& app, cli::ScenarioArgs& a) {
  CLI::App* scen = app.add_subcommand("scenario", "Print the default scenario or validate a scenario file");
  scen->fallthrough();
  auto* pd = scen->add_flag("--print-default", a.print_default, "Write the embedded default scenario to stdout");
  auto* ck = scen->add_option("--check", a.check_file, "Validate a scenario file and summarise it");
  pd->excludes(ck);
  // Not require_option(1): it would count --threads, which every subcommand takes; one of the two
  // is asked for in scenario_command instead.
  return scen;
}

CLI::App* add_serve(CLI::App& app, cli::ServeArgs& a) {
  CLI::App* srv = app.add_subcommand("serve", "Run the illumination service: HTTP/JSON (OGC API - Processes)");
  srv->fallthrough();
  // The server's options live beside ServeOptions (tools/serve), its policy's one home.
  serve::add_serve_options(*srv, a.options);
  return srv;
}

constexpr const char* kSubcommands[] = {"run", "snapshot", "compare", "render", "scenario", "plot", "serve", "srp-table"};

// `umbra --version`: ours, and the versions of the libraries whose behaviour the results depend on.
std::string version_text() {
  return std::string("umbra ") + UMBRA_VERSION + " (Embree " + RTC_VERSION_STRING + ", oneTBB " +
         TBB_runtime_version() + ", OpenImageIO " + OIIO_VERSION_STRING + ")\n";
}

// The first word that is not an option (nor the value of --threads): the subcommand the user meant.
// CLI11 only says "A subcommand is required" for a word it does not know; name it instead.
std::optional<std::string> unknown_subcommand(int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word == "--threads") {
      ++i;
      continue;
    }
    if (word.empty() || word[0] == '-') continue;
    for (const char* known : kSubcommands) {
      if (word == known) return std::nullopt;
    }
    return word;
  }
  return std::nullopt;
}

// Flags that only mean something together: say so instead of ignoring one.
void check_render_flags(const CLI::App& rnd, const cli::RenderArgs& a) {
  if (a.frames_dir.empty()) {
    if (rnd.count("--every") > 0)
      throw InputError("--every", "", "only applies with --frames DIR (one frame per k-th step)");
    return;
  }
  if (rnd.count("--at") > 0)
    throw InputError("--at", "", "--frames renders every step of the run; --at picks one instant, for a single image");
  if (rnd.count("--out") > 0)
    throw InputError("--out", "", "--frames writes frame_NNNNN.png into its folder; --out names a single image");
}

}  // namespace

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--version") {
      out << version_text();
      return kExitOk;
    }
  }
  if (const auto word = unknown_subcommand(argc, argv)) {
    err << "umbra: unknown subcommand '" << *word << "'; the subcommands are:";
    for (const char* known : kSubcommands) err << " " << known;
    err << " (umbra --help says what each does)\n";
    return kExitBadInput;
  }
  CLI::App app{"umbra: sunlight and self-shadow on spacecraft solar panels"};
  app.require_subcommand(1);
  // Handled before parsing (above); declared so that --help lists it.
  bool version_listed = false;
  app.add_flag("--version", version_listed, "Print umbra's version and its libraries' (Embree, oneTBB, OpenImageIO)");
  int threads = 0;
  app.add_option("--threads", threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  cli::SnapshotArgs snapshot_args;
  cli::RunArgs run_args;
  cli::CompareArgs compare_args;
  cli::RenderArgs render_args;
  cli::ScenarioArgs scenario_args;
  cli::ServeArgs serve_args;
  CLI::App* const snap = add_snapshot(app, snapshot_args);
  CLI::App* const run = add_run(app, run_args);
  cli::PlotArgs plot_args;
  CLI::App* const plot = add_plot(app, plot_args);
  CLI::App* const cmp = add_compare(app, compare_args);
  CLI::App* const rnd = add_render(app, render_args);
  CLI::App* const scen = add_scenario(app, scenario_args);
  CLI::App* const srv = add_serve(app, serve_args);
  SrpTableArgs table_args;
  CLI::App* const table = add_srp_table_command(app, table_args);
  // In every subcommand's --help too (the top-level option also works before the subcommand).
  for (CLI::App* sub : {snap, run, plot, cmp, rnd, scen, srv, table}) {
    sub->add_option("--threads", threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e, out, err);
    return code == 0 ? kExitOk : kExitBadInput;
  }

  try {
    std::optional<tbb::global_control> limit;
    if (threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
    if (*snap) return cli::snapshot_command(snapshot_args, out, err);
    if (*run) return cli::run_command(run_args, out, err);
    if (*plot) {
      cli::StopSignals signals;
      return cli::plot_command(plot_args, out, err);
    }
    if (*rnd) {
      check_render_flags(*rnd, render_args);
      if (render_args.frames_dir.empty()) return cli::render_command(render_args, out, err);
      // Ctrl-C between frames stops the render with the frames so far, as it stops a run.
      cli::StopSignals signals;
      render_args.cancel = cli::stop_flag();
      return cli::render_command(render_args, out, err);
    }
    if (*srv) return cli::serve_command(serve_args, threads, out, err);
    if (*cmp) return cli::compare_command(compare_args, out, err);
    if (*table) {
      cli::StopSignals signals;
      table_args.cancel = cli::stop_flag();
      return srp_table_command(table_args, out, err);
    }
    if (*scen) return cli::scenario_command(scenario_args, out, err);
    return kExitBadInput;
  } catch (const InputError& e) {
    err << e.what() << "\n";
    return kExitBadInput;
  } catch (const StorageError& e) {  // a full disk: what was written stays, --resume continues
    err << e.what() << "\n";
    return kExitStorage;
  } catch (const OutputError& e) {
    err << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    err << "internal error: out of memory\n";
    return kExitInternal;
  } catch (const std::exception& e) {
    err << "internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}

}  // namespace umbra
