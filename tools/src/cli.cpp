#include "umbra/tools/cli.hpp"

#include "umbra/cluster/cluster.hpp"
#include "umbra/model/error.hpp"
#include "umbra/scenario/run.hpp"
#include "umbra/scenario/scenario.hpp"
#include "umbra/serve/serve.hpp"
#include "umbra/output/compare.hpp"
#include "umbra/output/mask_writer.hpp"
#include "umbra/output/render_command.hpp"
#include "umbra/output/report.hpp"
#include "umbra/output/result_json.hpp"
#include "umbra/output/run_outputs.hpp"

#include <CLI/CLI.hpp>
#include <OpenImageIO/oiioversion.h>
#include <embree3/rtcore_config.h>
#include <oneapi/tbb/version.h>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>

#include <signal.h>

namespace umbra {

namespace {

struct CommonOptions {
  std::string scenario_file;  // empty: the embedded default
  std::string method;         // empty: the scenario's solver.method
};

Scenario load(const CommonOptions& o, std::ostream& err) {
  Scenario s = o.scenario_file.empty() ? default_scenario() : load_scenario(o.scenario_file);
  for (const std::string& w : s.warnings) err << "warning: " << s.source << ": " << w << "\n";
  return s;
}

SolverMethod method_for(const CommonOptions& o, const Scenario& s) {
  return o.method.empty() ? s.solver.method : *parse_solver_method(o.method);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void add_common(CLI::App& cmd, CommonOptions& o) {
  cmd.add_option("scenario", o.scenario_file, "Scenario JSON file (default: the embedded default scenario)");
  cmd.add_option("--method", o.method, "Shadow algorithm, overriding the scenario's solver.method")
      ->check(CLI::IsMember({"raytrace", "projection"}));
}

int snapshot(const CommonOptions& o, const std::string& at, const std::string& craft, bool cells, bool faces,
             const std::string& masks_dir, std::ostream& out, std::ostream& err) {
  const Scenario s = load(o, err);
  InstantRequest request;
  request.spacecraft = craft.empty() ? 0 : s.spacecraft_index(craft);
  request.at = parse_instant(at, s);
  request.method = method_for(o, s);
  request.cells = cells || !masks_dir.empty();
  request.faces = faces;
  const Instant instant = solve_instant(s, request);
  if (!masks_dir.empty()) write_masks(instant.illumination, masks_dir);
  out << snapshot_to_json(s, request.spacecraft, instant, cells).dump(2) << "\n";
  return kExitOk;
}

// Set from a signal handler (lock-free atomic stores are async-signal-safe); the run checks it
// between batches of steps.
std::atomic<bool> g_cancel{false};
extern "C" void on_stop_signal(int) { g_cancel.store(true); }

// Installs SIGINT/SIGTERM handlers for the lifetime of a run and restores the previous ones.
class StopSignals {
 public:
  StopSignals() {
    g_cancel.store(false);
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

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
  std::snprintf(line, sizeof line, "%-*s  %-*s %10s %10s %11s %10s %10s %12s %15s", w1, "spacecraft", w2, "panel",
                "mean_lit", "min_lit", "min_lit_sun", "mean_lit_sun", "lit_time_h", "incident_Wh", "energy_lit_frac");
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
      std::snprintf(line, sizeof line, "%-*s  %-*s %10.4f %10.4f %s %s %10.3f %12.2f %s", w1, sc.name.c_str(), w2,
                    p.name.c_str(), p.mean_lit_fraction, p.min_lit_fraction,
                    cell(p.min_lit_fraction_sunlit, 11, "%*.4f").c_str(),
                    cell(p.mean_lit_fraction_sunlit, 12, "%*.4f").c_str(), p.lit_time_s / 3600.0, p.incident_energy_Wh,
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
    out << "  " << sc.name << ": " << sc.eclipse_intervals.size() << " eclipse interval(s)\n";
  }
  const long long solved = r.steps_total - r.first_step;
  std::snprintf(line, sizeof line, "\nsolved %lld steps in %.3f s (%.1f steps/s)\n", solved, r.solve_seconds,
                static_cast<double>(solved) / std::max(r.solve_seconds, 1e-9));
  out << line;
}

int run_job(const CommonOptions& o, const std::string& out_dir, bool quiet, bool resume, bool report, bool strings,
            std::ostream& out, std::ostream& err) {
  const auto t0 = std::chrono::steady_clock::now();
  const Scenario s = load(o, err);
  const std::filesystem::path dir(out_dir);
  RunRequest request;
  request.method = method_for(o, s);
  request.out_dir = dir;
  request.resume = resume;
  request.strings = strings;
  request.cancel = &g_cancel;
  auto last_report = std::chrono::steady_clock::now();
  bool reported = false;
  request.progress = [&](long long done, long long total) {
    // A progress line only for runs long enough to wonder about (after 2 s), at most twice a second.
    const auto now = std::chrono::steady_clock::now();
    if (quiet || seconds_since(t0) < 2.0 || std::chrono::duration<double>(now - last_report).count() < 0.5) return;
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
  RunResult result;
  {
    StopSignals signals;
    result = cluster::run_to_files(s, request);
  }
  if (!world.root()) return kExitOk;
  if (reported) err << "\n";
  if (!result.complete()) {
    err << "umbra run: interrupted after step " << result.steps_done << " of " << result.steps_total
        << "; the rows so far are in " << (dir / "timeseries.csv.partial").string()
        << "; continue with the same command and --resume\n";
    return kExitInterrupted;
  }
  if (reported) err << "\n";

  const RunOutputs extras = write_run_outputs(s, result, dir, report, err);

  print_run_table(result, out);
  out << "wrote " << (dir / "timeseries.csv").string() << ", faces.csv, summary.json";
  if (extras.mask_count) out << ", masks/ (worst-shadowed step)";
  if (extras.curves) out << ", curves/*.png";
  if (report) out << ", report.html";
  out << "\n";
  return kExitOk;
}

int compare(const CommonOptions& o, const std::string& at, const std::string& craft, int samples, bool as_json,
            std::ostream& out, std::ostream& err) {
  const Scenario s = load(o, err);
  const size_t index = craft.empty() ? 0 : s.spacecraft_index(craft);
  const InstantComparison ic = compare_instant(s, index, parse_instant(at, s), samples);
  const StepState& st = ic.state;
  const Comparison& c = ic.comparison;
  const int k = ic.samples_per_cell;
  if (as_json) {
    out << instant_comparison_to_json(s, index, ic).dump(2) << "\n";
  } else {
    out << "umbra compare: scenario '" << s.name << "', spacecraft '" << s.spacecraft[index].name << "'";
    if (!s.sun.fixed()) out << " at " << st.t.iso8601_utc(3);
    out << ", " << k << "x" << k << " rays per cell, " << ic.face_samples_per_m2 << " face samples per m^2\n\n";
    char line[512];
    std::snprintf(line, sizeof line, "%-16s %12s %12s %12s %11s %10s %9s  %s\n", "panel", "lit_raytrace", "lit_exact",
                  "difference", "bound", "max_cell", "interior", "verdict");
    out << line;
    for (const PanelComparison& p : c.panels) {
      std::snprintf(line, sizeof line, "%-16s %12.8f %12.8f %12.3e %11.3e %10.4f %9lld  %s\n", p.name.c_str(),
                    p.lit_raytrace, p.lit_projection, p.difference, p.bound, p.max_cell_difference,
                    p.interior_mismatches, p.within() ? "ok" : "EXCEEDS BOUND");
      out << line;
    }
    std::snprintf(line, sizeof line, "\n%-22s %10s %12s %12s %11s %11s %10s %10s  %s\n", "face", "area_m2",
                  "lit_raytrace", "lit_exact", "difference", "bound", "centroid", "c_bound", "verdict");
    out << line;
    for (const FaceComparison& f : c.faces) {
      std::snprintf(line, sizeof line, "%-22s %10.5f %12.8f %12.8f %11.3e %11.3e %10.3e %10.3e  %s\n", f.name.c_str(),
                    f.area_m2, f.raytrace_lit_m2, f.projection_lit_m2, f.difference_m2, f.bound_m2,
                    f.centroid_distance_m, f.centroid_bound_m, f.within() ? "ok" : "EXCEEDS BOUND");
      out << line;
    }
    if (c.srp) {
      const SrpComparison& r = *c.srp;
      std::snprintf(line, sizeof line,
                    "\nsrp: |force| %.6e N, difference %.3e N, bound %.3e N; |torque| %.6e N m, difference %.3e N m, "
                    "bound %.3e N m  %s\n",
                    r.projection_force_N.norm(), r.force_difference_N, r.force_bound_N, r.projection_torque_Nm.norm(),
                    r.torque_difference_Nm, r.torque_bound_Nm, r.within() ? "ok" : "EXCEEDS BOUND");
      out << line;
    }
    std::snprintf(line, sizeof line, "\nsolve: raytrace %.3f ms, projection %.3f ms (setup %.3f / %.3f ms)\n",
                  c.raytrace_ms, c.projection_ms, c.raytrace_setup_ms, c.projection_setup_ms);
    out << line;
  }
  return c.within() ? kExitOk : kExitDisagree;
}

constexpr const char* kSubcommands[] = {"run", "snapshot", "compare", "render", "scenario", "serve"};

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
void check_render_flags(const CLI::App& rnd, const RenderArgs& a) {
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
  int threads = 0;
  app.add_option("--threads", threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));

  CommonOptions snap_opts;
  bool cells = false, faces = false;
  std::string masks_dir, at, craft;
  CLI::App* snap = app.add_subcommand("snapshot", "Solve one instant and print the result as JSON");
  snap->fallthrough();
  add_common(*snap, snap_opts);
  snap->add_flag("--cells", cells, "Include the per-cell lit fractions (index j*M + i)");
  snap->add_flag("--faces", faces,
                 "Also every body face and panel side: lit area, absorbed flux, SRP force and torque (with \"srp\")");
  snap->add_option("--masks", masks_dir, "Write <panel>.png and <panel>.exr shadow masks into this folder");
  snap->add_option("--at", at,
                   "Instant: ISO-8601 UTC (2026-03-20T06:00:00Z) or seconds since the epoch (600); default: the epoch");
  snap->add_option("--spacecraft", craft, "Which spacecraft of the scenario (default: the first)");

  CommonOptions run_opts;
  std::string out_dir = "umbra-out";
  bool quiet = false;
  CLI::App* run = app.add_subcommand("run", "The main job: the time series over the scenario's span, with curves");
  run->fallthrough();
  add_common(*run, run_opts);
  run->add_option("--out", out_dir, "Output folder")->capture_default_str();
  run->add_flag("--quiet", quiet, "No progress line on stderr");
  bool resume = false;
  bool strings_csv = false;
  run->add_flag("--strings", strings_csv, "Also write strings.csv: each string's voltage, current and power per step");
  run->add_flag("--resume", resume, "Continue an interrupted run in --out from its last complete step");
  bool report = false;
  run->add_flag("--report", report, "Also write report.html (self-contained: curves, tables, renders, masks)");

  CommonOptions cmp_opts;
  std::string cmp_at, cmp_craft;
  int cmp_samples = 0;
  bool cmp_json = false;
  CLI::App* cmp = app.add_subcommand("compare", "Run both solvers on the same input and check them against each other");
  cmp->fallthrough();
  cmp->add_option("scenario", cmp_opts.scenario_file, "Scenario JSON file (default: the embedded default scenario)");
  cmp->add_option("--at", cmp_at,
                  "Instant: ISO-8601 UTC (2026-03-20T06:00:00Z) or seconds since the epoch (600); default: the epoch");
  cmp->add_option("--spacecraft", cmp_craft, "Which spacecraft of the scenario (default: the first)");
  cmp->add_option("--samples", cmp_samples, "k x k rays per cell (default: the scenario's samples_per_cell)")
      ->check(CLI::Range(1, 64));
  cmp->add_flag("--json", cmp_json, "Print the comparison as JSON");

  RenderArgs render_args;
  CLI::App* rnd =
      app.add_subcommand("render", "Render the spacecraft in sunlight with its shadows (PNG, or EXR for .exr)");
  rnd->fallthrough();
  rnd->add_option("scenario", render_args.scenario_file, "Scenario JSON file (default: the embedded default scenario)");
  rnd->add_option("--method", render_args.method, "Solver whose cell lit fractions colour the panels")
      ->check(CLI::IsMember({"raytrace", "projection"}));
  rnd->add_option("--at", render_args.at,
                  "Instant: ISO-8601 UTC (2026-03-20T06:00:00Z) or seconds since the epoch (600); default: the epoch");
  rnd->add_option("--spacecraft", render_args.spacecraft, "Which spacecraft of the scenario (default: the first)");
  rnd->add_option("--out", render_args.out, "Image file (.png, .exr)")->capture_default_str();
  rnd->add_option("--size", render_args.size, "Image size WxH")->capture_default_str();
  rnd->add_option("--view", render_args.view, "iso, sun, +x, -x, +y, -y, +z, -z")->capture_default_str();
  rnd->add_option("--samples", render_args.samples, "s x s samples per pixel")
      ->check(CLI::Range(1, 8))
      ->capture_default_str();
  rnd->add_option("--frames", render_args.frames_dir, "Write one frame per step into this folder, and a contact sheet");
  rnd->add_option("--every", render_args.every, "With --frames: every k-th step")->check(CLI::Range(1, 1000000));
  rnd->add_option("--video", render_args.video,
                  "With --frames: assemble an MP4 with ffmpeg (skipped if not installed)");

  bool print_default = false;
  std::string check_file;
  CLI::App* scen = app.add_subcommand("scenario", "Print the default scenario or validate a scenario file");
  scen->fallthrough();
  auto* pd = scen->add_flag("--print-default", print_default, "Write the embedded default scenario to stdout");
  auto* ck = scen->add_option("--check", check_file, "Validate a scenario file and summarise it");
  pd->excludes(ck);
  scen->require_option(1);

  serve::ServeOptions serve_opts;
  std::string listen = "127.0.0.1:8080", data_dir = "umbra-data", token_file;
  double max_body_mb = 64;
  CLI::App* srv = app.add_subcommand("serve", "Run the illumination service: HTTP/JSON (OGC API - Processes)");
  srv->fallthrough();
  srv->add_option("--listen", listen, "HOST:PORT to listen on (port 0: any free one)")->capture_default_str();
  srv->add_option("--data", data_dir, "Folder for jobs and uploads (kept across restarts)")->capture_default_str();
  srv->add_option("--workers", serve_opts.workers, "Solver threads (default: all cores)")->check(CLI::Range(1, 1024));
  srv->add_option("--max-queue", serve_opts.max_queue, "Requests and jobs waiting or running before 503")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  srv->add_option("--max-body-mb", max_body_mb, "Largest request body [MiB]")
      ->check(CLI::Range(0.001, 4096.0))
      ->capture_default_str();
  srv->add_option("--request-timeout-s", serve_opts.request_timeout_s, "Time to read one request [s]")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  srv->add_option("--token-file", token_file,
                  "File holding a bearer token every request must carry (required off loopback)");

  // In every subcommand's --help too (the top-level option also works before the subcommand).
  for (CLI::App* sub : {snap, run, cmp, rnd, scen, srv}) {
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

    if (*snap) return snapshot(snap_opts, at, craft, cells, faces, masks_dir, out, err);
    if (*run) return run_job(run_opts, out_dir, quiet, resume, report, strings_csv, out, err);
    if (*rnd) {
      check_render_flags(*rnd, render_args);
      if (render_args.frames_dir.empty()) return render_command(render_args, out, err);
      // Ctrl-C between frames stops the render with the frames so far, as it stops a run.
      static_assert(kRenderInterrupted == kExitInterrupted);
      StopSignals signals;
      render_args.cancel = &g_cancel;
      return render_command(render_args, out, err);
    }
    if (*srv) {
      serve::parse_listen(listen, serve_opts);
      serve_opts.data_dir = data_dir;
      serve_opts.token_file = token_file;
      serve_opts.max_body_bytes = static_cast<size_t>(max_body_mb * 1024 * 1024);
      if (threads > 0 && serve_opts.workers == 0) serve_opts.workers = threads;
      return serve::serve(serve_opts, out, err);
    }
    if (*cmp) return compare(cmp_opts, cmp_at, cmp_craft, cmp_samples, cmp_json, out, err);
    if (*scen) {
      if (print_default) {
        out << default_scenario_json();
        return kExitOk;
      }
      const Scenario s = load_scenario(check_file);
      for (const std::string& w : s.warnings) err << "warning: " << s.source << ": " << w << "\n";
      out << s.source << ": ok: scenario '" << s.name << "', " << s.step_count() << " step(s)\n";
      for (const SpacecraftConfig& sc : s.spacecraft) {
        size_t triangles = 0;
        for (const BodyPart& p : sc.spacecraft.parts) triangles += p.mesh.faces().size();
        out << "  " << sc.name << ": " << sc.spacecraft.parts.size() << " body part(s), " << triangles << " triangles, "
            << sc.spacecraft.panels.size() << " panel(s)\n";
        // What panels_from_mesh found, and how each panel is gridded and steered.
        for (size_t i = 0; i < sc.spacecraft.panels.size(); ++i) {
          const Panel& p = sc.spacecraft.panels[i];
          char line[256];
          std::snprintf(line, sizeof line,
                        "    panel %s: %.4g x %.4g m, %d x %d cells of %.4g x %.4g mm, steering %s, %s\n",
                        p.name.c_str(), p.length_m, p.width_m, p.cells_u, p.cells_v, 1e3 * p.cell_length_m(),
                        1e3 * p.cell_width_m(), std::string(to_string(sc.steering[i].type)).c_str(),
                        sc.electrical_of(i) ? "electrical model" : "no electrical model");
          out << line;
        }
      }
      return kExitOk;
    }
    return kExitBadInput;
  } catch (const InputError& e) {
    err << e.what() << "\n";
    return kExitBadInput;
  } catch (const StorageError& e) {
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
