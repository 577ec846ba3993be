#include "umbra/output/run_outputs.hpp"

#include "umbra/output/mask_writer.hpp"
#include "umbra/model/error.hpp"
#include "umbra/output/report.hpp"
#include "umbra/model/output_file.hpp"
#include "umbra/scenario/run_files.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <system_error>

namespace umbra {

namespace {

// The plot script: $UMBRA_PLOT_SCRIPT, else curves.py at UMBRA_DATA_FROM_BIN from the running
// program's folder, where `cmake --install` and the build tree both put it (tools/output/CMakeLists.txt).
std::string plot_script() {
  if (const char* env = std::getenv("UMBRA_PLOT_SCRIPT"); env && *env) return env;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "<program folder>/" UMBRA_DATA_FROM_BIN "/curves.py";  // no /proc: named, not found
  return (exe.parent_path() / UMBRA_DATA_FROM_BIN / "curves.py").lexically_normal().string();
}

// Runs `tools/plot/curves.py` on the output folder. The curves are a convenience on top of the
// CSVs, so a machine without python3-matplotlib gets a warning, not a failed run.
bool plot_curves(const std::filesystem::path& dir, std::ostream& err) {
  const std::string script = plot_script();
  if (!std::filesystem::exists(script)) {
    err << "warning: plot script " << script << " not found; curves not drawn\n";
    return false;
  }
  // Debian's interpreter first: python3-matplotlib is installed for it, whatever else is on PATH.
  const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd = python + " '" + script + "' '" + dir.string() + "' 2>&1";
  std::FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) {
    err << "warning: cannot start python3; curves not drawn\n";
    return false;
  }
  std::string text;
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe)) text += buf;
  const int status = ::pclose(pipe);
  if (status != 0) {
    err << "warning: plotting failed (needs python3-matplotlib); curves not drawn\n" << text;
    return false;
  }
  return true;
}

bool cancelled(const RunOutputOptions& options) { return options.cancel && options.cancel->load(); }

void say(const RunOutputOptions& options, const std::string& phase) {
  if (options.phase) options.phase(phase);
}

// The curves then the report (which embeds them), each only if not cancelled before it; a
// cancel that arrives while the plot script runs (Ctrl-C reaches it too) counts as cancelled.
void draw(const Scenario& s, SolverMethod method, const std::filesystem::path& dir, const WorstStep& worst,
          const RunOutputOptions& options, std::ostream& warnings, RunOutputs& outputs) {
  if (options.curves && !cancelled(options)) {
    say(options, "drawing the curves");
    outputs.curves = plot_curves(dir, warnings) && !cancelled(options);
  }
  if (options.report && !cancelled(options)) {
    say(options, "writing the report");
    std::ifstream in(dir / "summary.json");
    if (!in) throw InputError((dir / "summary.json").string(), "", "no complete run there (umbra run writes it)");
    write_report(s, method, nlohmann::json::parse(in), worst, dir);
    outputs.report = true;
  }
  outputs.interrupted = cancelled(options);
}

}  // namespace

RunOutputs write_run_outputs(const Scenario& s, const RunResult& result, const std::filesystem::path& dir,
                             const RunOutputOptions& options, std::ostream& warnings) {
  RunOutputs outputs;
  // The shadow masks at the worst-shadowed sunlit step, re-solved with per-cell detail.
  const WorstStep& worst = result.worst;
  if (worst.step >= 0) {
    say(options, "drawing the masks of the worst-shadowed step");
    InstantRequest at_worst;
    at_worst.spacecraft = worst.spacecraft;
    at_worst.step = worst.step;
    at_worst.method = result.method;
    const Instant instant = solve_instant(s, at_worst);
    outputs.mask_count = write_masks(instant.illumination, dir / "masks").size();
    const nlohmann::json step = {
        {"step", worst.step},
        {"time_utc", s.sun.fixed() ? nlohmann::json(nullptr) : nlohmann::json(instant.state.t.iso8601_utc(3))},
        {"spacecraft", s.spacecraft[worst.spacecraft].name}};
    write_file_atomically(dir / "masks" / "step.json", step.dump(2) + "\n");
  }
  draw(s, result.method, dir, worst, options, warnings, outputs);
  return outputs;
}

RunOutputs redraw_run_outputs(const Scenario& s, SolverMethod method, const std::filesystem::path& dir,
                              const RunOutputOptions& options, std::ostream& warnings) {
  RunOutputs outputs;
  if (!std::filesystem::exists(dir / "summary.json"))
    throw InputError((dir / "summary.json").string(), "", "no complete run there (umbra run writes it)");
  const WorstStep worst = options.report ? worst_step_of_run(s, dir) : WorstStep{};
  draw(s, method, dir, worst, options, warnings, outputs);
  return outputs;
}

}  // namespace umbra
