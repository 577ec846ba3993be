#include "openapi.hpp"

#include <algorithm>
#include <cctype>

namespace umbra::serve {

using nlohmann::json;

namespace {

json ref(const std::string& name) { return {{"$ref", "#/components/schemas/" + name}}; }
json array_of(const json& items) { return {{"type", "array"}, {"items", items}}; }
const json kString = {{"type", "string"}};
const json kDateTime = {{"type", "string"}, {"format", "date-time"}};

json schemas() {
  json s;
  s["link"] = {{"type", "object"},
               {"required", {"href"}},
               {"properties",
                {{"href", kString}, {"rel", kString}, {"type", kString}, {"hreflang", kString}, {"title", kString}}}};
  s["landingPage"] = {{"type", "object"},
                      {"required", {"links"}},
                      {"properties", {{"title", kString}, {"description", kString}, {"links", array_of(ref("link"))}}}};
  s["confClasses"] = {{"type", "object"},
                      {"required", {"conformsTo"}},
                      {"properties", {{"conformsTo", array_of(kString)}}}};
  s["exception"] = {{"type", "object"},
                    {"required", {"type"}},
                    {"properties",
                     {{"type", kString}, {"title", kString}, {"status", {{"type", "integer"}}}, {"detail", kString},
                      {"instance", kString}}},
                    {"additionalProperties", true}};
  s["processSummary"] = {
      {"type", "object"},
      {"required", {"id", "version"}},
      {"properties",
       {{"id", kString},
        {"version", kString},
        {"title", kString},
        {"description", kString},
        {"keywords", array_of(kString)},
        {"jobControlOptions", array_of({{"type", "string"}, {"enum", {"sync-execute", "async-execute", "dismiss"}}})},
        {"outputTransmission", array_of({{"type", "string"}, {"enum", {"value", "reference"}}})},
        {"links", array_of(ref("link"))}}}};
  s["processList"] = {{"type", "object"},
                      {"required", {"processes", "links"}},
                      {"properties", {{"processes", array_of(ref("processSummary"))}, {"links", array_of(ref("link"))}}}};
  const json description = {{"title", kString}, {"description", kString}, {"keywords", array_of(kString)}};
  json input = description;
  input["minOccurs"] = {{"type", "integer"}, {"minimum", 0}};
  input["maxOccurs"] = {{"oneOf", {{{"type", "integer"}}, {{"type", "string"}, {"enum", {"unbounded"}}}}}};
  input["schema"] = {{"type", "object"}};
  json output = description;
  output["schema"] = {{"type", "object"}};
  s["inputDescription"] = {{"type", "object"}, {"required", {"schema"}}, {"properties", input}};
  s["outputDescription"] = {{"type", "object"}, {"required", {"schema"}}, {"properties", output}};
  s["process"] = {{"allOf",
                   {ref("processSummary"),
                    {{"type", "object"},
                     {"properties",
                      {{"inputs", {{"type", "object"}, {"additionalProperties", ref("inputDescription")}}},
                       {"outputs", {{"type", "object"}, {"additionalProperties", ref("outputDescription")}}}}}}}}};
  s["statusCode"] = {{"type", "string"}, {"enum", {"accepted", "running", "successful", "failed", "dismissed"}}};
  s["statusInfo"] = {{"type", "object"},
                     {"required", {"jobID", "status", "type"}},
                     {"properties",
                      {{"processID", kString},
                       {"type", {{"type", "string"}, {"enum", {"process"}}}},
                       {"jobID", kString},
                       {"status", ref("statusCode")},
                       {"message", kString},
                       {"created", kDateTime},
                       {"started", kDateTime},
                       {"finished", kDateTime},
                       {"updated", kDateTime},
                       {"progress", {{"type", "integer"}, {"minimum", 0}, {"maximum", 100}}},
                       {"links", array_of(ref("link"))}}}};
  s["jobList"] = {{"type", "object"},
                  {"required", {"jobs", "links"}},
                  {"properties", {{"jobs", array_of(ref("statusInfo"))}, {"links", array_of(ref("link"))}}}};
  s["qualifiedValue"] = {{"type", "object"},
                         {"required", {"value"}},
                         {"properties",
                          {{"value", json::object()}, {"mediaType", kString}, {"encoding", kString}, {"schema", json::object()}}}};
  s["results"] = {{"type", "object"},
                  {"additionalProperties", {{"oneOf", {ref("qualifiedValue"), ref("link")}}}}};
  s["output"] = {{"type", "object"},
                 {"properties",
                  {{"transmissionMode", {{"type", "string"}, {"enum", {"value", "reference"}}, {"default", "value"}}},
                   {"format", {{"type", "object"}, {"properties", {{"mediaType", kString}}}}}}}};
  s["execute"] = {{"type", "object"},
                  {"properties",
                   {{"inputs", {{"type", "object"}, {"additionalProperties", true}}},
                    {"outputs", {{"type", "object"}, {"additionalProperties", ref("output")}}},
                    {"response", {{"type", "string"}, {"enum", {"raw", "document"}}, {"default", "raw"}}}}}};
  // POST /app/scene (app_scene.hpp): what the browser app's 3D view draws.
  s["scene"] = {{"type", "object"},
                {"required", {"parts", "panels", "sun_body", "earth_body", "steps", "step_s", "duration_s"}},
                {"properties",
                 {{"parts", array_of({{"type", "object"}})},
                  {"panels", array_of({{"type", "object"}})},
                  {"sun_body", array_of({{"type", "number"}})},
                  {"steps", {{"type", "integer"}, {"minimum", 1}}}}}};
  s["upload"] = {{"type", "object"},
                 {"required", {"id", "name", "bytes", "reference"}},
                 {"properties",
                  {{"id", kString}, {"name", kString}, {"bytes", {{"type", "integer"}, {"minimum", 0}}},
                   {"reference", kString}, {"href", kString}}}};
  return s;
}

json parameters() {
  const auto path = [](const char* name, const char* description) {
    return json{{"name", name}, {"in", "path"}, {"required", true}, {"description", description}, {"schema", kString}};
  };
  const auto query = [](const char* name, const char* description, json schema) {
    return json{{"name", name}, {"in", "query"}, {"required", false}, {"description", description},
                {"schema", std::move(schema)}, {"style", "form"}, {"explode", false}};
  };
  json p;
  p["processID"] = path("processID", "snapshot, compare, render, run or srp-table");
  p["jobID"] = path("jobID", "32 lower-case hex digits");
  p["fileID"] = path("fileID", "32 lower-case hex digits");
  p["path"] = path("path", "An output id, or the path of a file of the job (may hold '/')");
  p["limit"] = query("limit", "How many jobs (at most 1000)",
                     {{"type", "integer"}, {"minimum", 1}, {"maximum", 1000}, {"default", 10}});
  p["offset"] = query("offset", "How many matching jobs to skip (the next link sets it)",
                      {{"type", "integer"}, {"minimum", 0}, {"default", 0}});
  p["type"] = query("type", "Job types (process)", array_of({{"type", "string"}, {"enum", {"process"}}}));
  p["processID-query"] = query("processID", "Process ids", array_of(kString));
  p["processID-query"]["name"] = "processID";
  p["status"] = query("status", "Job statuses", array_of(ref("statusCode")));
  p["datetime"] = query("datetime", "Created at an instant or in an interval (RFC 3339, '..' open: 2026-01-01T00:00:00Z/..)",
                        kString);
  p["minDuration"] = query("minDuration", "Jobs that have run at least this long [s]", {{"type", "integer"}, {"minimum", 0}});
  p["maxDuration"] = query("maxDuration", "Jobs that have run at most this long [s]", {{"type", "integer"}, {"minimum", 0}});
  p["name"] = query("name", "The file's name; its extension gives a mesh its format (bus.glb)", kString);
  p["Prefer"] = {{"name", "Prefer"}, {"in", "header"}, {"required", false},
                 {"description", "respond-async: run as a job (201 and Location); run and srp-table always are"},
                 {"schema", kString}};
  return p;
}

json headers() {
  const auto h = [](const char* description) { return json{{"description", description}, {"schema", kString}}; };
  json out;
  out["Location"] = h("The new resource (a job's status, an upload)");
  out["Preference-Applied"] = h("respond-async");
  out["Retry-After"] = h("Seconds to wait");
  out["Allow"] = h("The methods of this path");
  out["WWW-Authenticate"] = h("Bearer");
  out["Link"] = h("An output by reference: <href>; rel=\"item\"; type=\"...\"; title=\"<output id>\"");
  return out;
}

json content_of(const std::string& body) {
  const json any = json::object();
  if (body.empty()) return nullptr;
  if (body == "exception") return {{"application/problem+json", {{"schema", ref("exception")}}}};
  if (body == "openapi") return {{"application/vnd.oai.openapi+json;version=3.0", {{"schema", {{"type", "object"}}}}}};
  if (body == "events") return {{"text/event-stream", {{"schema", kString}}}};
  if (body == "output") {
    return {{"application/json", {{"schema", any}}},
            {"text/csv", {{"schema", kString}}},
            {"text/plain", {{"schema", kString}}},
            {"text/html", {{"schema", kString}}},
            {"image/png", {{"schema", {{"type", "string"}, {"format", "binary"}}}}},
            {"image/x-exr", {{"schema", {{"type", "string"}, {"format", "binary"}}}}}};
  }
  if (body == "execution") {
    // A results document, or a raw output that is JSON (the snapshot's, the comparison's).
    return {{"application/json", {{"schema", {{"anyOf", {ref("results"), {{"type", "object"}}}}}}}},
            {"image/png", {{"schema", {{"type", "string"}, {"format", "binary"}}}}}};
  }
  return {{"application/json", {{"schema", ref(body)}}}};
}

json response_object(const ResponseDoc& r, bool with_body) {
  json out = {{"description", r.description}};
  if (with_body) {
    if (json content = content_of(r.body); !content.is_null()) out["content"] = std::move(content);
  }
  if (!r.headers.empty()) {
    json hs = json::object();
    for (const std::string& h : r.headers) hs[h] = {{"$ref", "#/components/headers/" + h}};
    out["headers"] = std::move(hs);
  }
  return out;
}

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

// What every operation may meet besides its own answers: the transport's and the server's limits.
std::vector<ResponseDoc> common_responses(const OperationDoc& op, bool bearer) {
  std::vector<ResponseDoc> out;
  if (bearer) out.push_back({401, "No or a wrong bearer token", "exception", {"WWW-Authenticate"}});
  if (!op.request_body.empty()) {
    out.push_back({413,
                   "The body exceeds --max-body-mb, or an execution's estimated memory --max-request-mb or a job's "
                   "estimated output --max-job-output-gb",
                   "exception", {}});
  }
  out.push_back({431, "The headers exceed 16 KiB", "exception", {}});
  out.push_back({500, "A bug in the server", "exception", {}});
  out.push_back({503, "Too many connections (--max-connections) or requests (--max-queue)", "exception", {"Retry-After"}});
  return out;
}

json operation_object(const std::string& pattern, const OperationDoc& op, bool bearer, bool head) {
  json o;
  o["summary"] = head ? "The headers of GET " + pattern : op.summary;
  o["operationId"] = lower(head ? "HEAD" : op.method) + pattern;
  json params = json::array();
  for (const std::string& p : op.parameters) params.push_back({{"$ref", "#/components/parameters/" + p}});
  if (!params.empty()) o["parameters"] = std::move(params);
  if (op.request_body == "execute") {
    o["requestBody"] = {{"required", true}, {"content", {{"application/json", {{"schema", ref("execute")}}}}}};
  } else if (op.request_body == "file") {
    o["requestBody"] = {{"required", true},
                        {"content", {{"application/octet-stream", {{"schema", {{"type", "string"}, {"format", "binary"}}}}}}}};
  }
  json responses = json::object();
  std::vector<ResponseDoc> all = op.responses;
  for (ResponseDoc& r : common_responses(op, bearer)) {
    if (std::none_of(all.begin(), all.end(), [&](const ResponseDoc& x) { return x.status == r.status; })) {
      all.push_back(std::move(r));
    }
  }
  std::sort(all.begin(), all.end(), [](const ResponseDoc& a, const ResponseDoc& b) { return a.status < b.status; });
  for (const ResponseDoc& r : all) responses[std::to_string(r.status)] = response_object(r, !head);
  o["responses"] = std::move(responses);
  return o;
}

}  // namespace

const json& ogc_schemas() {
  static const json s = schemas();
  return s;
}

json openapi_document(const std::vector<PathDoc>& paths, bool bearer) {
  json out_paths = json::object();
  for (const PathDoc& p : paths) {
    json item = json::object();
    std::string allow;
    for (const OperationDoc& op : p.operations) {
      item[lower(op.method)] = operation_object(p.pattern, op, bearer, false);
      allow += (allow.empty() ? "" : ", ") + op.method;
      if (op.method == "GET") {
        item["head"] = operation_object(p.pattern, op, bearer, true);
        allow += ", HEAD";
      }
    }
    allow += ", OPTIONS";
    json path_parameters = json::array();
    for (size_t open = p.pattern.find('{'); open != std::string::npos; open = p.pattern.find('{', open + 1)) {
      const std::string name = p.pattern.substr(open + 1, p.pattern.find('}', open) - open - 1);
      path_parameters.push_back({{"$ref", "#/components/parameters/" + name}});
    }
    json options = {{"summary", "The methods of this path (" + allow + ")"},
                    {"operationId", "options" + p.pattern},
                    {"responses", {{"204", {{"description", "Allow lists the methods"},
                                            {"headers", {{"Allow", {{"$ref", "#/components/headers/Allow"}}}}}}}}}};
    if (bearer) {
      options["responses"]["401"] = response_object({401, "No or a wrong bearer token", "exception", {"WWW-Authenticate"}}, true);
    }
    if (!path_parameters.empty()) options["parameters"] = std::move(path_parameters);
    item["options"] = std::move(options);
    out_paths[p.pattern] = std::move(item);
  }
  json doc = {{"openapi", "3.0.3"},
              {"info",
               {{"title", "Umbra illumination service"},
                {"version", "1.0.0"},
                {"description",
                 "Sunlight and self-shadow on spacecraft panels (OGC API - Processes - Part 1: Core 1.0): the "
                 "processes snapshot, compare, render and run, jobs, uploads."}}},
              {"paths", std::move(out_paths)},
              {"components", {{"schemas", ogc_schemas()}, {"parameters", parameters()}, {"headers", headers()}}}};
  if (bearer) {
    doc["components"]["securitySchemes"] = {{"bearer", {{"type", "http"}, {"scheme", "bearer"}}}};
    doc["security"] = json::array({{{"bearer", json::array()}}});
  }
  return doc;
}

}  // namespace umbra::serve
