#include "umbra/serve/execution.hpp"

#include "umbra/model/error.hpp"
#include "umbra/output/compare.hpp"
#include "umbra/output/render.hpp"
#include "umbra/output/result_json.hpp"
#include "umbra/output/run_outputs.hpp"
#include "umbra/raytrace/scene_renderer.hpp"
#include "umbra/scenario/srp_table.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <random>
#include <sstream>

namespace umbra::serve {

namespace {

using nlohmann::json;

constexpr const char* kRequest = "request";

[[noreturn]] void fail_input(const std::string& key, const std::string& message) {
  throw InputError(kRequest, "inputs." + key, message);
}

struct InputSpec {
  const char* name;
  const char* type;  // JSON Schema type
  std::string description;
  std::vector<std::string> choices = {};  // JSON Schema enum: the names a string may be
};

const std::vector<InputSpec>& input_specs(Process p) {
  static const InputSpec scenario{"scenario", "object",
                                  "The scenario JSON object, as in a scenario file (default: the embedded default "
                                  "scenario). Files come inline (\"data_base64\" with \"format\" for meshes, \"text\" "
                                  "for TLE, OEM and AEM) or as uploads (\"file\": \"upload:ID\")."};
  static const InputSpec at{"at", "string",
                            "Instant: ISO-8601 UTC or seconds since the epoch (\"600\"); default: the epoch"};
  static const InputSpec spacecraft{"spacecraft", "string", "Which spacecraft (default: the first)"};
  static const InputSpec method{"method", "string",
                                kSolverMethodNames.joined(" or ") + " (default: the scenario's solver.method)",
                                kSolverMethodNames.names()};
  static const std::vector<InputSpec> snapshot = {
      scenario, at, spacecraft, method, {"cells", "boolean", "Include the per-cell lit fractions"},
      {"faces", "boolean", "Include every body face and panel side: lit area, absorbed flux, SRP force and torque"}};
  static const std::vector<InputSpec> compare = {
      scenario, at, spacecraft, {"samples", "integer", "k x k rays per cell (default: the scenario's)"}};
  static const std::vector<InputSpec> render = {scenario,
                                                at,
                                                spacecraft,
                                                method,
                                                {"view", "string", join_names(kViewNames), view_names()},
                                                {"size", "string", "Image size WxH (default 1024x768)"},
                                                {"samples", "integer", "s x s samples per pixel (1-8, default 2)"}};
  static const std::vector<InputSpec> run = {
      scenario, method, {"strings", "boolean", "Also strings.csv"}, {"report", "boolean", "Also report.html"}};
  static const std::vector<InputSpec> srp_table = {
      scenario, spacecraft, method, {"step_deg", "number", "Azimuth and elevation step [deg], dividing 180 (default 5)"},
      {"format", "string", "csv (srp_table.csv) or spad (also srp_table.spad, whole-degree steps); default csv"}};
  switch (p) {
    case Process::snapshot: return snapshot;
    case Process::compare: return compare;
    case Process::render: return render;
    case Process::run: return run;
    case Process::srp_table: return srp_table;
  }
  return snapshot;
}

std::string random_name(const char* suffix) {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  std::ostringstream name;
  name << std::hex << rng() << rng() << suffix;
  return name.str();
}

std::string read_file_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw OutputError("cannot read back " + file.string());
  return std::move(text).str();
}

bool boolean_input(const json& inputs, const char* key) {
  const auto it = inputs.find(key);
  if (it == inputs.end()) return false;
  if (!it->is_boolean()) fail_input(key, "must be true or false");
  return it->get<bool>();
}

std::string string_input(const json& inputs, const char* key) {
  const auto it = inputs.find(key);
  if (it == inputs.end()) return "";
  if (!it->is_string()) fail_input(key, "must be a string");
  return it->get<std::string>();
}

std::optional<int> integer_input(const json& inputs, const char* key, int lo, int hi) {
  const auto it = inputs.find(key);
  if (it == inputs.end()) return std::nullopt;
  if (!it->is_number_integer() || it->get<long long>() < lo || it->get<long long>() > hi) {
    fail_input(key, "must be an integer in " + std::to_string(lo) + " ... " + std::to_string(hi));
  }
  return static_cast<int>(it->get<long long>());
}

}  // namespace

std::optional<Process> parse_process(std::string_view id) {
  for (Process p : all_processes()) {
    if (to_string(p) == id) return p;
  }
  return std::nullopt;
}

std::string_view to_string(Process p) {
  switch (p) {
    case Process::snapshot: return "snapshot";
    case Process::compare: return "compare";
    case Process::render: return "render";
    case Process::run: return "run";
    case Process::srp_table: return "srp-table";
  }
  return "snapshot";
}

const std::vector<Process>& all_processes() {
  static const std::vector<Process> all = {Process::snapshot, Process::compare, Process::render, Process::run,
                                           Process::srp_table};
  return all;
}

bool asynchronous_only(Process p) { return p == Process::run || p == Process::srp_table; }

json process_description(Process p) {
  json d;
  d["id"] = to_string(p);
  d["version"] = "1.0.0";
  switch (p) {
    case Process::snapshot:
      d["title"] = "Illumination at one instant";
      d["description"] = "Shadow area, lit area, lit fraction and incidence of every panel at one instant "
                         "(umbra snapshot).";
      d["outputs"] = {{"result", {{"title", "The snapshot JSON"}, {"schema", {{"type", "object"},
                                                                                {"contentMediaType", "application/json"}}}}}};
      break;
    case Process::compare:
      d["title"] = "Both algorithms at one instant";
      d["description"] = "Ray tracing and contour projection side by side, checked against the ray grid's bound "
                         "(umbra compare --json).";
      d["outputs"] = {{"result", {{"title", "The comparison JSON"}, {"schema", {{"type", "object"},
                                                                                  {"contentMediaType", "application/json"}}}}}};
      break;
    case Process::render:
      d["title"] = "Picture of the spacecraft in sunlight";
      d["description"] = "The spacecraft rendered with its shadows, cells coloured by lit fraction (umbra render).";
      d["outputs"] = {{"image", {{"title", "PNG image"}, {"schema", {{"type", "string"},
                                                                       {"contentEncoding", "binary"},
                                                                       {"contentMediaType", "image/png"}}}}}};
      break;
    case Process::run:
      d["title"] = "Time series over the scenario's span";
      d["description"] = "The main job (umbra run): timeseries.csv, faces.csv, summary.json, masks, curves, and "
                         "strings.csv and report.html when asked for.";
      d["outputs"] = {{"timeseries.csv", {{"schema", {{"type", "string"}, {"contentMediaType", "text/csv"}}}}},
                      {"faces.csv", {{"schema", {{"type", "string"}, {"contentMediaType", "text/csv"}}}}},
                      {"summary.json", {{"schema", {{"type", "object"}, {"contentMediaType", "application/json"}}}}}};
      break;
    case Process::srp_table:
      d["title"] = "SRP force and torque over attitude";
      d["description"] = "The SRP table over the Sun's direction in the body frame, per unit solar flux (umbra "
                         "srp-table): srp_table.csv, and srp_table.spad for GMAT and STK when asked for.";
      d["outputs"] = {{"srp_table.csv", {{"schema", {{"type", "string"}, {"contentMediaType", "text/csv"}}}}},
                      {"srp_table.spad", {{"schema", {{"type", "string"}, {"contentMediaType", "text/plain"}}}}}};
      break;
  }
  d["jobControlOptions"] =
      asynchronous_only(p) ? json::array({"async-execute"}) : json::array({"sync-execute", "async-execute"});
  d["outputTransmission"] = json::array({"value", "reference"});
  json inputs = json::object();
  for (const InputSpec& in : input_specs(p)) {
    json schema = {{"type", in.type}};
    if (!in.choices.empty()) schema["enum"] = in.choices;
    inputs[in.name] = {{"title", in.name}, {"description", in.description}, {"minOccurs", 0}, {"maxOccurs", 1},
                       {"schema", std::move(schema)}};
  }
  d["inputs"] = std::move(inputs);
  return d;
}

std::shared_ptr<const InstantSolver> ScenarioCache::get(const std::string& text,
                                                        const std::function<std::shared_ptr<const Scenario>()>& parse) {
  {
    std::lock_guard lock(mutex_);
    if (auto it = index_.find(text); it != index_.end()) {
      order_.splice(order_.begin(), order_, it->second);
      return it->second->second;
    }
  }
  // Parsed outside the lock: a slow parse does not hold up other scenarios' requests.
  auto solver = std::make_shared<const InstantSolver>(parse());
  std::lock_guard lock(mutex_);
  if (auto it = index_.find(text); it != index_.end()) return it->second->second;
  order_.emplace_front(text, solver);
  index_.emplace(order_.front().first, order_.begin());
  while (order_.size() > capacity_) {
    index_.erase(order_.back().first);
    order_.pop_back();
  }
  return solver;
}

size_t ScenarioCache::size() const {
  std::lock_guard lock(mutex_);
  return order_.size();
}

Execution parse_execution(Process process, std::string_view body, ScenarioCache& cache, const FileResolver& files) {
  json request;
  try {
    request = json::parse(body);
  } catch (const json::exception& e) {
    // parse_error and out_of_range alike: '1e9999' is a number no double holds.
    throw InputError(kRequest, "", std::string("malformed JSON: ") + e.what());
  }
  if (!request.is_object()) throw InputError(kRequest, "", "must be a JSON object {\"inputs\": {...}}");
  for (const auto& [key, value] : request.items()) {
    if (key != "inputs" && key != "outputs" && key != "response") {
      throw InputError(kRequest, key, "unknown key (an execution request has \"inputs\")");
    }
  }
  if (auto r = request.find("response"); r != request.end() && !(r->is_string() && (*r == "raw" || *r == "document"))) {
    throw InputError(kRequest, "response", "must be \"raw\" or \"document\"");
  }
  const json inputs = request.value("inputs", json::object());
  if (!inputs.is_object()) throw InputError(kRequest, "inputs", "must be an object");
  const std::vector<InputSpec>& specs = input_specs(process);
  for (const auto& item : inputs.items()) {
    const std::string& key = item.key();
    if (std::none_of(specs.begin(), specs.end(), [&](const InputSpec& s) { return key == s.name; })) {
      std::string known;
      for (const InputSpec& s : specs) known += (known.empty() ? "" : ", ") + std::string(s.name);
      fail_input(key, "unknown input of process '" + std::string(to_string(process)) + "' (its inputs: " + known + ")");
    }
  }

  Execution e;
  e.process = process;
  const auto scenario = inputs.find("scenario");
  if (scenario != inputs.end() && !scenario->is_object()) fail_input("scenario", "must be a scenario JSON object");
  const std::string text = scenario == inputs.end() ? std::string() : scenario->dump();
  e.solver = cache.get(text, [&]() -> std::shared_ptr<const Scenario> {
    if (text.empty()) return std::make_shared<const Scenario>(default_scenario());
    return std::make_shared<const Scenario>(parse_scenario(text, "scenario", files));
  });
  const Scenario& s = e.scenario();

  if (const std::string craft = string_input(inputs, "spacecraft"); !craft.empty()) {
    try {
      e.spacecraft = s.spacecraft_index(craft);
    } catch (const InputError& err) {
      fail_input("spacecraft", err.message());
    }
  }
  e.at = parse_instant(string_input(inputs, "at"), s, "inputs.at");
  if (const std::string m = string_input(inputs, "method"); !m.empty()) {
    e.method = parse_solver_method(m);
    if (!e.method) fail_input("method", "'" + m + "': must be " + kSolverMethodNames.joined(" or "));
  }
  e.cells = boolean_input(inputs, "cells");
  e.faces = boolean_input(inputs, "faces");
  e.strings = boolean_input(inputs, "strings");
  e.report = boolean_input(inputs, "report");
  if (process == Process::compare) e.samples = integer_input(inputs, "samples", 1, std::numeric_limits<int>::max()).value_or(0);
  if (process == Process::srp_table) {
    if (const auto it = inputs.find("step_deg"); it != inputs.end()) {
      if (!it->is_number()) fail_input("step_deg", "must be a number of degrees");
      e.step_deg = it->get<double>();
    }
    const std::string format = string_input(inputs, "format");
    if (!format.empty() && format != "csv" && format != "spad") fail_input("format", "must be csv or spad");
    e.spad = format == "spad";
    // What the table would refuse, refused now: before a job exists.
    SrpTableRequest table;
    table.spacecraft = e.spacecraft;
    table.step_deg = e.step_deg;
    try {
      check_srp_table_request(s, table, e.spad);
    } catch (const InputError& err) {
      fail_input(err.location() == "step_deg" || err.location() == "--format spad" ? "step_deg" : "scenario",
                 err.message());
    }
  }
  if (process == Process::render) {
    e.samples = integer_input(inputs, "samples", 1, 8).value_or(2);
    if (const std::string v = string_input(inputs, "view"); !v.empty()) {
      if (std::find(kViewNames.begin(), kViewNames.end(), v) == kViewNames.end()) {
        fail_input("view", "'" + v + "': unknown view (one of: " + join_names(kViewNames) + ")");
      }
      e.view = v;
    }
    if (const std::string size = string_input(inputs, "size"); !size.empty()) {
      try {
        const std::array<int, 2> wh = parse_size(size);
        e.width = wh[0];
        e.height = wh[1];
      } catch (const InputError& err) {
        fail_input("size", err.message());
      }
    }
  }
  return e;
}

InstantOutput execute_instant(const Execution& e, const std::filesystem::path& scratch) {
  const Scenario& s = e.scenario();
  InstantOutput out;
  switch (e.process) {
    case Process::snapshot: {
      InstantRequest request;
      request.spacecraft = e.spacecraft;
      request.at = e.at;
      request.method = e.method;
      request.cells = e.cells;
      request.faces = e.faces;
      const Instant instant = e.solver->solve(request);
      out = {"application/json", snapshot_to_json(s, e.spacecraft, instant, e.cells).dump(2) + "\n", "result.json"};
      break;
    }
    case Process::compare: {
      const InstantComparison ic = compare_instant(s, e.spacecraft, e.at, e.samples);
      out = {"application/json", instant_comparison_to_json(s, e.spacecraft, ic).dump(2) + "\n", "result.json"};
      break;
    }
    case Process::render: {
      const SpacecraftTimeline timeline(s, e.spacecraft);
      StepRenderer renderer(s, e.spacecraft, e.method.value_or(s.solver.method));
      const StepState st = timeline.replayed_state_at(e.at.value_or(timeline.start()));
      const StepRender r = renderer.render(st, e.view, e.width, e.height, e.samples);
      std::error_code ec;
      std::filesystem::create_directories(scratch, ec);
      const std::filesystem::path file = scratch / random_name(".png");
      write_image(r.image, file);
      out = {"image/png", read_file_bytes(file), "view.png"};
      std::filesystem::remove(file, ec);
      break;
    }
    case Process::run:
    case Process::srp_table:
      throw InputError(kRequest, "", "the " + std::string(to_string(e.process)) +
                                         " process is asynchronous only (Prefer: respond-async)");
  }
  return out;
}

RunResult execute_run(const Execution& e, const std::filesystem::path& out_dir, bool resume,
                      const std::atomic<bool>* cancel, const std::function<void(long long, long long)>& progress,
                      std::ostream& warnings) {
  const Scenario& s = e.scenario();
  RunRequest request;
  request.method = e.method.value_or(s.solver.method);
  request.out_dir = out_dir;
  request.fingerprint = run_fingerprint(s, *request.method);
  request.resume = resume;
  request.strings = e.strings;
  request.cancel = cancel;
  request.progress = progress;
  RunResult result = run_to_files(s, request);
  if (result.complete()) write_run_outputs(s, result, out_dir, RunOutputOptions{.report = e.report}, warnings);
  return result;
}

}  // namespace umbra::serve
