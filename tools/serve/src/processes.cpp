// The processes' tables: inputs and outputs, and the OGC process descriptions made from them.
#include "processes.hpp"

#include "umbra/model/limits.hpp"
#include "umbra/raytrace/scene_renderer.hpp"

#include <algorithm>

namespace umbra::serve {

using nlohmann::json;

namespace {

// The library's name tables and limits, never copies of them.
json method_names() { return kSolverMethodNames.names(); }
json views() { return view_names(); }

// The one place that maps a process to its entry of a per-process table (-Wswitch names a
// process a new table entry is missing for).
template <class T>
const T& per_process(Process p, const T& snapshot, const T& compare, const T& render, const T& run,
                     const T& srp_table) {
  switch (p) {
    case Process::snapshot: return snapshot;
    case Process::compare: return compare;
    case Process::render: return render;
    case Process::run: return run;
    case Process::srp_table: return srp_table;
  }
  return snapshot;
}

}  // namespace

const std::vector<InputSpec>& input_specs(Process p) {
  static const InputSpec scenario{
      "scenario",
      "The scenario JSON object, as in a scenario file (default: the embedded default scenario); also as a "
      "qualified value {\"value\": {...}, \"mediaType\": \"application/json\"} or as an upload of the file "
      "{\"href\": \"/files/ID\"}. Its files come inline (\"data_base64\" with \"format\" for meshes, \"text\" for "
      "TLE, OEM and AEM) or as uploads (\"file\": \"upload:ID\" or \"/files/ID\").",
      {{"type", "object"}, {"contentMediaType", "application/json"}}};
  static const InputSpec at{"at", "Instant: ISO-8601 UTC or seconds since the epoch (\"600\"); default: the epoch",
                            {{"type", "string"}}};
  static const InputSpec spacecraft{"spacecraft", "Which spacecraft (default: the first)", {{"type", "string"}}};
  static const InputSpec method{"method", "The solver (default: the scenario's solver.method)",
                                {{"type", "string"}, {"enum", method_names()}}};
  static const std::vector<InputSpec> snapshot = {
      scenario,
      at,
      spacecraft,
      method,
      {"cells", "Include the per-cell lit fractions", {{"type", "boolean"}, {"default", false}}},
      {"faces",
       "Include every body face and panel side: lit area, absorbed flux, SRP force and torque",
       {{"type", "boolean"}, {"default", false}}}};
  static const std::vector<InputSpec> compare = {
      scenario,
      at,
      spacecraft,
      {"samples", "k x k rays per cell (default: the scenario's)",
       {{"type", "integer"}, {"minimum", 1}, {"maximum", Limits::kMaxSamplesPerCell}}}};
  static const std::vector<InputSpec> render = {
      scenario,
      at,
      spacecraft,
      method,
      {"view", "The camera", {{"type", "string"}, {"enum", views()}, {"default", "iso"}}},
      {"size",
       "Image size WxH, each side " + std::to_string(Limits::kMinImageSide) + " ... " +
           std::to_string(Limits::kMaxImageSide) + " pixels",
       {{"type", "string"}, {"pattern", "^[0-9]+x[0-9]+$"}, {"default", "1024x768"}}},
      {"samples", "s x s samples per pixel",
       {{"type", "integer"}, {"minimum", 1}, {"maximum", Limits::kMaxPixelSamples}, {"default", 2}}}};
  static const std::vector<InputSpec> run = {
      scenario,
      method,
      {"strings", "Also strings.csv (output strings)", {{"type", "boolean"}, {"default", false}}},
      {"report", "Also report.html (output report)", {{"type", "boolean"}, {"default", false}}}};
  static const std::vector<InputSpec> srp_table = {
      scenario,
      spacecraft,
      method,
      {"step_deg", "Azimuth and elevation step [deg], dividing 180 (default 5)",
       {{"type", "number"}, {"exclusiveMinimum", 0}, {"maximum", 180}, {"default", 5}}},
      {"format", "csv (srp_table.csv) or spad (also srp_table.spad, whole-degree steps)",
       {{"type", "string"}, {"enum", json::array({"csv", "spad"})}, {"default", "csv"}}}};
  return per_process(p, snapshot, compare, render, run, srp_table);
}

const std::vector<OutputSpec>& output_specs(Process p) {
  static const std::vector<OutputSpec> snapshot = {
      {"result", "The snapshot JSON, as umbra snapshot prints it", "application/json", "result.json", ""}};
  static const std::vector<OutputSpec> compare = {
      {"result", "The comparison JSON, as umbra compare --json prints it", "application/json", "result.json", ""}};
  static const std::vector<OutputSpec> render = {
      {"image", "The PNG image, as umbra render writes it", "image/png", "view.png", ""}};
  static const std::vector<OutputSpec> run = {
      {"timeseries", "Every panel at every step", "text/csv", "timeseries.csv", ""},
      {"faces", "Every body face at every step", "text/csv", "faces.csv", ""},
      {"summary", "The run's figures per spacecraft and panel", "application/json", "summary.json", ""},
      {"strings", "Each string's operating point at every step", "text/csv", "strings.csv", "inputs.strings is true"},
      {"srp", "The solar radiation pressure at every step", "text/csv", "srp.csv", "the scenario has an srp block"},
      {"report", "The HTML report", "text/html", "report.html", "inputs.report is true"},
      {"files", "Links to every file the run wrote (masks/, curves/, renders included)", "application/json", "", ""}};
  static const std::vector<OutputSpec> srp_table = {
      {"table", "The SRP force and torque per unit flux over the Sun's direction, as umbra srp-table writes it",
       "text/csv", "srp_table.csv", ""},
      {"spad", "The same table for GMAT and STK (SPAD)", "text/plain", "srp_table.spad", "inputs.format is spad"}};
  return per_process(p, snapshot, compare, render, run, srp_table);
}

const OutputSpec* find_output(Process p, std::string_view id) {
  const auto& specs = output_specs(p);
  const auto it = std::find_if(specs.begin(), specs.end(), [&](const OutputSpec& o) { return o.id == id; });
  return it == specs.end() ? nullptr : &*it;
}

std::optional<Process> parse_process(std::string_view id) {
  for (Process p : all_processes()) {
    if (to_string(p) == id) return p;
  }
  return std::nullopt;
}

std::string_view to_string(Process p) {
  static constexpr std::string_view snapshot = "snapshot", compare = "compare", render = "render", run = "run",
                                    srp_table = "srp-table";
  return per_process(p, snapshot, compare, render, run, srp_table);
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
  struct Text {
    const char* title;
    const char* description;
  };
  static const Text snapshot{"Illumination at one instant",
                             "Shadow area, lit area, lit fraction and incidence of every panel at one instant "
                             "(umbra snapshot)."};
  static const Text compare{"Both algorithms at one instant",
                            "Ray tracing and contour projection side by side, checked against the ray grid's bound "
                            "(umbra compare --json)."};
  static const Text render{"Picture of the spacecraft in sunlight",
                           "The spacecraft rendered with its shadows, cells coloured by lit fraction (umbra render)."};
  static const Text run{"Time series over the scenario's span",
                        "The main job (umbra run): timeseries.csv, faces.csv, summary.json, masks, curves, and "
                        "strings.csv, srp.csv and report.html when they are written. Its outputs go back as links."};
  static const Text srp_table{
      "SRP force and torque over attitude",
      "The SRP table over the Sun's direction in the body frame, per unit solar flux (umbra "
      "srp-table): srp_table.csv, and srp_table.spad for GMAT and STK when asked for. A job; its "
      "outputs go back as links."};
  const Text& text = per_process(p, snapshot, compare, render, run, srp_table);
  d["title"] = text.title;
  d["description"] = text.description;
  d["jobControlOptions"] = asynchronous_only(p) ? json::array({"async-execute", "dismiss"})
                                                : json::array({"sync-execute", "async-execute", "dismiss"});
  // A job's files (a run's can be gigabytes) are offered by reference only.
  d["outputTransmission"] = asynchronous_only(p) ? json::array({"reference"}) : json::array({"value", "reference"});
  json inputs = json::object();
  for (const InputSpec& in : input_specs(p)) {
    inputs[in.name] = {{"title", in.name}, {"description", in.description}, {"minOccurs", 0}, {"maxOccurs", 1},
                       {"schema", in.schema}};
  }
  d["inputs"] = std::move(inputs);
  json outputs = json::object();
  for (const OutputSpec& o : output_specs(p)) {
    json schema = o.media_type == "application/json"
                      ? json{{"type", o.id == "files" ? "array" : "object"}, {"contentMediaType", o.media_type}}
                      : json{{"type", "string"}, {"contentMediaType", o.media_type}};
    if (o.media_type == "image/png") schema["contentEncoding"] = "binary";
    json out = {{"title", o.title}, {"schema", std::move(schema)}};
    if (!o.when.empty()) out["description"] = o.title + "; only when " + o.when;
    outputs[o.id] = std::move(out);
  }
  d["outputs"] = std::move(outputs);
  return d;
}

json Delivery::to_json() const {
  json outs = json::array();
  for (const auto& [id, mode] : outputs) {
    outs.push_back({{"id", id}, {"transmissionMode", mode == Transmission::value ? "value" : "reference"}});
  }
  return {{"response", document ? "document" : "raw"}, {"outputs", std::move(outs)}};
}

Delivery Delivery::from_json(const json& j) {
  Delivery d;
  d.document = j.at("response").get<std::string>() == "document";
  for (const json& o : j.at("outputs")) {
    d.outputs.emplace_back(o.at("id").get<std::string>(), o.at("transmissionMode").get<std::string>() == "value"
                                                              ? Transmission::value
                                                              : Transmission::reference);
  }
  return d;
}

}  // namespace umbra::serve
