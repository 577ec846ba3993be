#include "umbra/serve/execution.hpp"

#include "processes.hpp"
#include "request_json.hpp"
#include "umbra/model/error.hpp"
#include "umbra/output/compare.hpp"
#include "umbra/output/render.hpp"
#include "umbra/output/result_json.hpp"
#include "umbra/output/run_outputs.hpp"
#include "umbra/raytrace/scene_renderer.hpp"
#include "umbra/scenario/srp_table.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <limits>

namespace umbra::serve {

namespace {

using nlohmann::json;

constexpr const char* kRequest = "request";

[[noreturn]] void fail_input(const std::string& key, const std::string& message) {
  throw InputError(kRequest, "inputs." + key, message);
}

bool only_keys(const json& j, std::initializer_list<const char*> keys) {
  return std::all_of(j.items().begin(), j.items().end(), [&](const auto& item) {
    return std::any_of(keys.begin(), keys.end(), [&](const char* k) { return item.key() == k; });
  });
}

// OGC 1.0 qualifiedInputValue: {"value": ..., "mediaType": ..., "encoding": ..., "schema": ...}.
bool is_qualified(const json& v) {
  return v.is_object() && v.contains("value") && only_keys(v, {"value", "mediaType", "encoding", "schema"});
}

// OGC 1.0 link: {"href": ..., "rel"?, "type"?, "hreflang"?, "title"?}.
bool is_reference(const json& v) {
  return v.is_object() && v.contains("href") && only_keys(v, {"href", "rel", "type", "hreflang", "title"});
}

// The value of an input given plainly or qualified (whose media type, if given, must be one the
// input takes).
const json& plain_value(const json& v, const std::string& key, const char* media_type = "application/json") {
  if (!is_qualified(v)) return v;
  if (const auto m = v.find("mediaType"); m != v.end()) {
    if (!m->is_string() || (m->get<std::string>() != media_type && key == "scenario")) {
      fail_input(key + ".mediaType", std::string("must be ") + media_type);
    }
  }
  return v.at("value");
}

bool boolean_input(const json& inputs, const char* key) {
  const auto it = inputs.find(key);
  if (it == inputs.end()) return false;
  const json& v = plain_value(*it, key);
  if (!v.is_boolean()) fail_input(key, "must be true or false");
  return v.get<bool>();
}

std::string string_input(const json& inputs, const char* key) {
  const auto it = inputs.find(key);
  if (it == inputs.end()) return "";
  const json& v = plain_value(*it, key);
  if (!v.is_string()) fail_input(key, "must be a string");
  return v.get<std::string>();
}

std::optional<int> integer_input(const json& inputs, const char* key, int lo, int hi) {
  const auto it = inputs.find(key);
  if (it == inputs.end()) return std::nullopt;
  const json& v = plain_value(*it, key);
  if (!v.is_number_integer() || v.get<long long>() < lo || v.get<long long>() > hi) {
    fail_input(key, "must be an integer in " + std::to_string(lo) + " ... " + std::to_string(hi));
  }
  return static_cast<int>(v.get<long long>());
}

// The scenario input: absent (the default), an object, a qualified value (an object, or its JSON
// text), or a link to an upload of the file. Parsed once per distinct text (the cache).
std::shared_ptr<const InstantSolver> scenario_input(const json& inputs, ScenarioCache& cache,
                                                    const FileResolver& files) {
  const auto it = inputs.find("scenario");
  if (it == inputs.end()) {
    return cache.get("", [] { return std::make_shared<const Scenario>(default_scenario()); });
  }
  std::string text;
  std::string source = "scenario";
  if (is_reference(*it)) {
    const json& href = it->at("href");
    if (!href.is_string()) fail_input("scenario.href", "must be a string");
    ResolvedFile file;
    try {
      file = files(href.get<std::string>(), "scenario");
    } catch (const InputError& err) {
      fail_input("scenario.href", err.message());
    }
    if (!file.bytes) fail_input("scenario.href", "cannot be read");
    text = std::move(*file.bytes);
    source = "scenario (" + file.display + ")";
  } else {
    const json& v = plain_value(*it, "scenario");
    if (v.is_string() && is_qualified(*it)) {
      text = v.get<std::string>();
    } else if (v.is_object()) {
      text = v.dump();
    } else {
      fail_input("scenario", "must be a scenario JSON object, a qualified value or {\"href\": \"/files/ID\"}");
    }
  }
  return cache.get(text, [&]() -> std::shared_ptr<const Scenario> {
    return std::make_shared<const Scenario>(parse_scenario(text, source, files));
  });
}

// "response" and "outputs" of the request: which outputs go back, each by value or reference.
Delivery parse_delivery(Process process, const json& request) {
  Delivery d;
  if (const auto r = request.find("response"); r != request.end()) {
    if (!r->is_string() || (*r != "raw" && *r != "document")) {
      throw InputError(kRequest, "response", "must be \"raw\" or \"document\"");
    }
    d.document = *r == "document";
  }
  // Offered by value unless the process offers only references (a run's files).
  const Transmission fallback = asynchronous_only(process) ? Transmission::reference : Transmission::value;
  const auto outs = request.find("outputs");
  if (outs == request.end() || (outs->is_object() && outs->empty())) {
    for (const OutputSpec& o : output_specs(process)) d.outputs.emplace_back(o.id, fallback);
    return d;
  }
  if (!outs->is_object()) throw InputError(kRequest, "outputs", "must be an object {\"<output id>\": {...}}");
  for (const OutputSpec& o : output_specs(process)) {
    const auto it = outs->find(o.id);
    if (it == outs->end()) continue;
    const std::string key = "outputs." + o.id;
    if (!it->is_object() || !only_keys(*it, {"transmissionMode", "format"})) {
      throw InputError(kRequest, key, "must be an object with \"transmissionMode\" and/or \"format\"");
    }
    Transmission mode = fallback;
    if (const auto m = it->find("transmissionMode"); m != it->end()) {
      if (*m == "value") {
        mode = Transmission::value;
      } else if (*m == "reference") {
        mode = Transmission::reference;
      } else {
        throw InputError(kRequest, key + ".transmissionMode", "must be \"value\" or \"reference\"");
      }
    }
    if (mode == Transmission::value && asynchronous_only(process)) {
      throw InputError(kRequest, key + ".transmissionMode",
                       "the " + std::string(to_string(process)) +
                           " process's outputs are offered by reference only (outputTransmission)");
    }
    if (const auto f = it->find("format"); f != it->end()) {
      const auto media = f->is_object() ? f->find("mediaType") : f->end();
      if (!f->is_object() || (media != f->end() && *media != o.media_type)) {
        throw InputError(kRequest, key + ".format", "output '" + o.id + "' is " + o.media_type + " only");
      }
    }
    d.outputs.emplace_back(o.id, mode);
  }
  for (const auto& item : outs->items()) {
    if (!find_output(process, item.key())) {
      std::string known;
      for (const OutputSpec& o : output_specs(process)) known += (known.empty() ? "" : ", ") + o.id;
      throw InputError(kRequest, "outputs." + item.key(),
                       "unknown output of process '" + std::string(to_string(process)) + "' (its outputs: " + known + ")");
    }
  }
  return d;
}

}  // namespace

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
  const json request = parse_request_json(body, kRequest);
  if (!request.is_object()) throw InputError(kRequest, "", "must be a JSON object {\"inputs\": {...}}");
  for (const auto& [key, value] : request.items()) {
    if (key != "inputs" && key != "outputs" && key != "response") {
      throw InputError(kRequest, key, "unknown key (an execution request has \"inputs\", \"outputs\" and \"response\")");
    }
  }
  // A reference, not a copy: nothing here walks the document more often than it must.
  static const json kNoInputs = json::object();
  const auto found = request.find("inputs");
  const json& inputs = found == request.end() ? kNoInputs : *found;
  if (!inputs.is_object()) throw InputError(kRequest, "inputs", "must be an object");
  const std::vector<InputSpec>& specs = input_specs(process);
  for (const auto& item : inputs.items()) {
    const std::string& key = item.key();
    if (std::none_of(specs.begin(), specs.end(), [&](const InputSpec& s) { return key == s.name; })) {
      std::string known;
      for (const InputSpec& s : specs) known += (known.empty() ? "" : ", ") + s.name;
      fail_input(key, "unknown input of process '" + std::string(to_string(process)) + "' (its inputs: " + known + ")");
    }
  }

  Execution e;
  e.process = process;
  e.delivery = parse_delivery(process, request);
  e.solver = scenario_input(inputs, cache, files);
  const Scenario& s = e.scenario();

  if (const std::string craft = string_input(inputs, "spacecraft"); !craft.empty()) {
    try {
      e.instant.spacecraft = s.spacecraft_index(craft);
    } catch (const InputError& err) {
      fail_input("spacecraft", err.message());
    }
  }
  e.instant.at = parse_instant(string_input(inputs, "at"), s, "inputs.at");
  if (const std::string m = string_input(inputs, "method"); !m.empty()) {
    e.instant.method = parse_solver_method(m);
    if (!e.instant.method) fail_input("method", "'" + m + "': must be " + kSolverMethodNames.joined(" or "));
  }
  e.instant.cells = boolean_input(inputs, "cells");
  e.instant.faces = boolean_input(inputs, "faces");
  e.strings = boolean_input(inputs, "strings");
  e.report = boolean_input(inputs, "report");
  // The library refuses samples, sizes and views beyond its limits (cost.hpp, render.hpp): only
  // the type is checked here.
  if (process == Process::compare) {
    e.samples = integer_input(inputs, "samples", 1, std::numeric_limits<int>::max()).value_or(0);
  }
  if (process == Process::srp_table) {
    if (const auto it = inputs.find("step_deg"); it != inputs.end()) {
      const json& v = plain_value(*it, "step_deg");
      if (!v.is_number()) fail_input("step_deg", "must be a number of degrees");
      e.step_deg = v.get<double>();
    }
    const std::string format = string_input(inputs, "format");
    if (!format.empty() && format != "csv" && format != "spad") fail_input("format", "must be csv or spad");
    e.spad = format == "spad";
    // What the table would refuse, refused now: before a job exists.
    SrpTableRequest table;
    table.spacecraft = e.instant.spacecraft;
    table.step_deg = e.step_deg;
    try {
      check_srp_table_request(s, table, e.spad);
    } catch (const InputError& err) {
      fail_input(err.location() == "step_deg" || err.location() == "--format spad" ? "step_deg" : "scenario",
                 err.message());
    }
  }
  if (process == Process::render) {
    RenderRequest& r = e.render;
    r.spacecraft = e.instant.spacecraft;
    r.at = e.instant.at;
    r.method = e.instant.method;
    r.samples = integer_input(inputs, "samples", 1, std::numeric_limits<int>::max()).value_or(r.samples);
    if (const std::string v = string_input(inputs, "view"); !v.empty()) {
      if (std::find(kViewNames.begin(), kViewNames.end(), v) == kViewNames.end()) {
        fail_input("view", "'" + v + "': unknown view (one of: " + join_names(kViewNames) + ")");
      }
      r.view = v;
    }
    if (const std::string size = string_input(inputs, "size"); !size.empty()) {
      try {
        const std::array<int, 2> wh = parse_size(size);
        r.width = wh[0];
        r.height = wh[1];
      } catch (const InputError& err) {
        fail_input("size", err.message());
      }
    }
  }
  // Exactly the outputs asked for: one the inputs do not make is an error, not an absence.
  const std::vector<std::string> produced = produced_outputs(e);
  const bool named = request.contains("outputs") && !request.at("outputs").empty();
  auto& outs = e.delivery.outputs;
  for (const auto& [id, mode] : outs) {
    if (named && std::find(produced.begin(), produced.end(), id) == produced.end()) {
      throw InputError(kRequest, "outputs." + id, "this execution does not make it (only when " +
                                                       find_output(process, id)->when + ")");
    }
  }
  outs.erase(std::remove_if(outs.begin(), outs.end(),
                            [&](const auto& o) {
                              return std::find(produced.begin(), produced.end(), o.first) == produced.end();
                            }),
             outs.end());
  return e;
}

std::vector<std::string> produced_outputs(const Execution& e) {
  std::vector<std::string> ids;
  for (const OutputSpec& o : output_specs(e.process)) {
    if (o.id == "strings" && !e.strings) continue;
    if (o.id == "report" && !e.report) continue;
    if (o.id == "srp" && !writes_srp(e.scenario())) continue;
    if (o.id == "spad" && !e.spad) continue;
    ids.push_back(o.id);
  }
  return ids;
}

WorkEstimate estimate_execution(const Execution& e) {
  const Scenario& s = e.scenario();
  switch (e.process) {
    case Process::snapshot: return e.solver->estimate(e.instant);
    case Process::compare: return estimate_compare(s, e.instant.spacecraft, e.samples);
    case Process::render: {
      // What StepRenderer solves before it draws (render.hpp).
      InstantRequest solve;
      solve.spacecraft = e.render.spacecraft;
      solve.at = e.render.at;
      solve.method = e.render.method;
      solve.cells = true;
      solve.faces = true;
      return estimate_instant(s, solve);
    }
    case Process::run: {
      RunOptions options = run_options(s, e.strings);
      options.method = e.instant.method.value_or(s.solver.method);
      return estimate_run(s, options);
    }
    case Process::srp_table: {
      // The table solves one instant per direction, with every receiver: one such solve's memory
      // (the library has no estimate of the table's file, a row per direction: a few MB at most).
      InstantRequest solve;
      solve.spacecraft = e.instant.spacecraft;
      solve.method = e.instant.method;
      solve.cells = false;
      solve.faces = true;
      WorkEstimate w = estimate_instant(s, solve);
      w.output_bytes = 0;
      return w;
    }
  }
  return {};
}

InstantOutput execute_instant(const Execution& e, std::uint64_t answer_bytes) {
  const Scenario& s = e.scenario();
  const size_t craft = e.instant.spacecraft;
  InstantOutput out;
  switch (e.process) {
    case Process::snapshot: {
      // One of the solve's cells, the document and its text at a time where they are large.
      json doc;
      {
        const Instant instant = e.solver->solve(e.instant);
        doc = snapshot_to_json(s, craft, instant, e.instant.cells);
      }
      // The library's bound on the text: no doubling as it grows (pages never written stay unused).
      std::string text;
      text.reserve(static_cast<size_t>(std::min<std::uint64_t>(answer_bytes, 1ULL << 34)));
      // What doc.dump(2) does, into that string (dump has no way to size its result).
      nlohmann::detail::serializer<json> serializer(nlohmann::detail::output_adapter<char, std::string>(text), ' ');
      serializer.dump(doc, true, false, 2);
      doc = json();
      text += '\n';
      out = {"application/json", std::move(text), "result"};
      break;
    }
    case Process::compare: {
      const InstantComparison ic = compare_instant(s, craft, e.instant.at, e.samples);
      out = {"application/json", instant_comparison_to_json(s, craft, ic).dump(2) + "\n", "result"};
      break;
    }
    case Process::render: {
      // In memory: the PNG's bytes are those umbra render writes to its file.
      const StepRender r = render_instant(s, e.render);
      const std::vector<unsigned char> png = encode_image(r.image, ImageFormat::png);
      out = {"image/png", std::string(png.begin(), png.end()), "image"};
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
                      std::ostream& warnings, const std::function<void(const std::string&)>& phase) {
  const Scenario& s = e.scenario();
  RunRequest request;
  request.method = e.instant.method.value_or(s.solver.method);
  request.out_dir = out_dir;
  request.resume = resume;
  request.strings = e.strings;
  request.cancel = cancel;
  request.progress = progress;
  RunResult result = run_to_files(s, request);
  if (result.complete()) {
    write_run_outputs(s, result, out_dir, RunOutputOptions{.report = e.report, .phase = phase}, warnings);
  }
  return result;
}

}  // namespace umbra::serve
