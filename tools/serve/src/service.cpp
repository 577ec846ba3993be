#include "service.hpp"

#include "app_scene.hpp"
#include "replies.hpp"
#include "text.hpp"
#include "static_app.hpp"
#include "umbra/model/output_file.hpp"
#include "umbra/model/error.hpp"

#include <boost/beast/http.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <map>

namespace umbra::serve {

namespace http = boost::beast::http;
using nlohmann::json;

namespace {

// Compares in time independent of where the strings differ (a token must not leak by timing).
bool constant_time_equal(std::string_view a, std::string_view b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  const size_t n = std::max(a.size(), b.size());
  for (size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff |= static_cast<unsigned char>(x ^ y);
  }
  return diff == 0;
}

// The target's path as segments, each percent-decoded once (so "%2e%2e" is the segment "..",
// which no route's whitelist holds, and "%2F" stays inside its segment). nullopt for a malformed
// escape or a segment that is not UTF-8.
std::optional<std::vector<std::string>> split_path(std::string_view target) {
  const size_t query = target.find('?');
  if (query != std::string_view::npos) target = target.substr(0, query);
  std::vector<std::string> parts;
  size_t start = 1;
  while (start <= target.size()) {
    const size_t end = std::min(target.find('/', start), target.size());
    if (end > start) {
      auto segment = percent_decode(target.substr(start, end - start));
      if (!segment || !valid_utf8(*segment)) return std::nullopt;
      parts.push_back(std::move(*segment));
    }
    start = end + 1;
  }
  return parts;
}

// The query parameter `key`, percent-decoded ("" when absent); InputError for a malformed query.
std::string query_value(std::string_view target, std::string_view key) {
  std::string bad;
  const auto pairs = parse_query(target, &bad);
  if (!pairs) throw InputError("request", bad, "the query parameter is not percent-encoded UTF-8");
  for (const auto& [k, v] : *pairs) {
    if (k == key) return v;
  }
  return "";
}

json upload_json(const Upload& u, const std::string& base) {
  return {{"id", u.id}, {"name", u.name}, {"bytes", u.bytes}, {"reference", "upload:" + u.id},
          {"href", base + "/files/" + u.id}};
}

}  // namespace

// A route: a path pattern of literal segments and {parameters} ({path} takes the rest) and its
// operations, which also make the OpenAPI document.
struct Service::Route {
  PathDoc doc;
  std::vector<std::string> segments;
};

struct Service::Match {
  const Route* route = nullptr;
  std::map<std::string, std::string> params;
};

Service::Service(ServiceConfig config, std::ostream& log)
    : config_(std::move(config)),
      log_(log),
      store_(config_.data_dir),
      uploads_(config_.data_dir),
      quota_(config_.max_data_bytes),
      registry_(store_),
      arena_(std::max(1, config_.workers), 0) {
  build_routes();
  for (const Upload& u : uploads_.all()) quota_.set("files/" + u.id, u.bytes);
  for (const JobStatus& s : registry_.all()) quota_.set("jobs/" + s.id, DataQuota::size_on_disk(store_.dir(s.id)));
}

Service::~Service() { shutdown(); }

void Service::build_routes() {
  using R = ResponseDoc;
  const R bad_path{400, "A path parameter that is not percent-encoded UTF-8", "exception", {}};
  const R no_job{404, "No such job (" + std::string(kOgcProblem) + "no-such-job)", "exception", {}};
  const R not_ready{404, "No such job, its results are not ready (result-not-ready), or it was dismissed (job-dismissed)",
                    "exception", {}};
  const R invalid{400, "Invalid input: the detail names the key", "exception", {}};
  const R busy_queue{503, "The queue is full (--max-queue) or the server is stopping", "exception", {"Retry-After"}};
  const R full{507, "The data folder is full (--max-data-gb), or its disk has no room for a job's estimated output", "exception", {}};
  const auto route = [&](std::string pattern, std::vector<OperationDoc> operations) {
    Route r;
    r.doc.pattern = pattern;
    r.segments = *split_path(pattern);
    r.doc.operations = std::move(operations);
    routes_.push_back(std::move(r));
  };
  route("/", {{"GET", "Landing page", {}, "", {{200, "Links to the API, conformance, processes, jobs", "landingPage", {}}}}});
  route("/conformance", {{"GET", "Conformance classes", {}, "", {{200, "The classes", "confClasses", {}}}}});
  route("/api", {{"GET", "This API as an OpenAPI 3.0 document", {}, "", {{200, "The document", "openapi", {}}}}});
  route("/processes", {{"GET", "The processes: snapshot, compare, render, run, srp-table", {}, "",
                        {{200, "The process summaries", "processList", {}}}}});
  route("/processes/{processID}",
        {{"GET", "One process: inputs, outputs, job control", {"processID"}, "",
          {{200, "The process description", "process", {}}, bad_path,
           {404, "No such process (no-such-process)", "exception", {}}}}});
  route("/processes/{processID}/execution",
        {{"POST",
          "Execute a process: synchronously (snapshot, compare, render), or as a job with Prefer: respond-async",
          {"processID", "Prefer"},
          "execute",
          {{200, "Synchronous: the raw output (response raw, the default) or the results document", "execution", {}},
           {201, "A job: its status", "statusInfo", {"Location", "Preference-Applied"}},
           {204, "Synchronous, raw, by reference: a Link header per output", "", {"Link"}},
           invalid,
           {404, "No such process (no-such-process)", "exception", {}},
           busy_queue,
           full}}});
  route("/jobs", {{"GET", "The jobs, filtered, a page at a time (the next link)",
                   {"limit", "offset", "type", "processID-query", "status", "datetime", "minDuration", "maxDuration"},
                   "",
                   {{200, "The jobs", "jobList", {}}, {400, "A malformed query parameter", "exception", {}}}}});
  route("/jobs/{jobID}", {{"GET", "A job's status", {"jobID"}, "", {{200, "The status", "statusInfo", {}}, bad_path, no_job}},
                          {"DELETE", "Dismiss a job: cancel it, delete its files (its status stays, dismissed)",
                           {"jobID"}, "", {{200, "The status, dismissed", "statusInfo", {}}, bad_path, no_job}}});
  route("/jobs/{jobID}/events", {{"GET", "Server-Sent Events of the job's status until it ends", {"jobID"}, "",
                                  {{200, "The stream", "events", {}}, bad_path, no_job}}});
  route("/jobs/{jobID}/results",
        {{"GET", "The job's results: the raw output (response raw, one output by value), the results document, "
                 "or Link headers (raw, by reference)",
          {"jobID"}, "",
          {{200, "The raw output or the results document", "execution", {}},
           {204, "Raw by reference: a Link header per output", "", {"Link"}}, bad_path, not_ready}}});
  route("/jobs/{jobID}/results/{path}",
        {{"GET", "One output by its id, or a file of the job by its path (the files output lists them)",
          {"jobID", "path"}, "", {{200, "The output's bytes", "output", {}}, bad_path,
                                  {404, "No such job, output or file, not ready, or dismissed", "exception", {}}}}});
  route("/files", {{"POST", "Upload a file (scenario, mesh, TLE, OEM, AEM) for scenarios to name as /files/ID",
                    {"name"}, "file",
                    {{201, "The upload", "upload", {"Location"}}, {400, "No body, or a name that is not a plain file name", "exception", {}},
                     busy_queue, full}}});
  route("/files/{fileID}", {{"GET", "An upload's name and size", {"fileID"}, "",
                             {{200, "The upload", "upload", {}}, bad_path, {404, "No such upload", "exception", {}}}},
                            {"DELETE", "Delete an upload", {"fileID"}, "",
                             {{204, "Deleted", "", {}}, bad_path, {404, "No such upload", "exception", {}},
                              {409, "A job that has not ended names it", "exception", {}}}}});
  route("/app/scene", {{"POST",
                        "The browser app's 3D view: body, posed panels, Sun and Earth at an instant (a snapshot's "
                        "inputs)",
                        {}, "execute", {{200, "The scene", "scene", {}}, invalid, busy_queue}}});
}

namespace {

// RFC 7235: the scheme is case-insensitive, then one or more spaces, then the credentials.
std::string bearer_token(std::string_view header) {
  constexpr std::string_view kScheme = "bearer";
  if (header.size() <= kScheme.size()) return "";
  for (size_t i = 0; i < kScheme.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(header[i])) != kScheme[i]) return "";
  }
  if (header[kScheme.size()] != ' ') return "";
  std::string_view token = header.substr(kScheme.size());
  while (!token.empty() && token.front() == ' ') token.remove_prefix(1);
  while (!token.empty() && token.back() == ' ') token.remove_suffix(1);
  return std::string(token);
}

// The methods a path answers, as Allow lists them.
std::string allow_of(const PathDoc& doc) {
  std::string allow;
  for (const OperationDoc& op : doc.operations) {
    allow += (allow.empty() ? "" : ", ") + op.method;
    if (op.method == "GET") allow += ", HEAD";
  }
  return allow + ", OPTIONS";
}

}  // namespace

std::string Service::base_of(const HttpRequest& request) const {
  // Host as the client wrote it, if it is a plain host[:port]: links are absolute (an OGC client
  // resolves them against nothing), and never carry a header's stray bytes.
  const std::string host(request[http::field::host]);
  const bool plain = !host.empty() && host.size() < 256 && std::all_of(host.begin(), host.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == ':' || c == '[' || c == ']';
  });
  return plain ? "http://" + host : config_.base_url;
}

void Service::handle(HttpRequest&& request, Respond respond) {
  // The browser app's files are public (they are the repository's); what the page asks the API is not.
  if (auto app = app_reply(request, app_dir_)) return respond(std::move(*app));
  if (!config_.token.empty()) {
    const std::string auth(request[http::field::authorization]);
    if (!constant_time_equal(bearer_token(auth), config_.token)) {
      Reply r = problem_reply(401, "/problems/unauthorized", "Unauthorized",
                              auth.empty() ? "this server needs Authorization: Bearer <token>" : "wrong token");
      r.headers.emplace_back("WWW-Authenticate", "Bearer");
      return respond(std::move(r));
    }
  }
  // RFC 7230 5.3.2: a server accepts the absolute form (http://HOST/path) as well as the path.
  std::string target(request.target());
  for (const char* scheme : {"http://", "https://"}) {
    if (target.rfind(scheme, 0) == 0) {
      const size_t slash = target.find('/', std::strlen(scheme));
      target = slash == std::string::npos ? "/" : target.substr(slash);
    }
  }
  const Call call{request, std::move(target), base_of(request)};
  const std::string method(request.method_string());
  if (call.target == "*" && request.method() == http::verb::options) {
    Reply r;
    r.status = 204;
    r.content_type.clear();
    r.headers.emplace_back("Allow", "GET, HEAD, POST, DELETE, OPTIONS");
    return respond(std::move(r));
  }
  const auto split = split_path(call.target);
  if (!split) {
    return respond(problem_reply(400, "/problems/bad-path", "Bad Request",
                                 "the path is not percent-encoded UTF-8: " + printable_utf8(call.target)));
  }
  const std::vector<std::string>& parts = *split;
  for (const Route& route : routes_) {
    const bool rest = !route.segments.empty() && route.segments.back() == "{path}";
    if (rest ? parts.size() < route.segments.size() : parts.size() != route.segments.size()) continue;
    Match m;
    m.route = &route;
    bool ok = true;
    for (size_t i = 0; i < route.segments.size() && ok; ++i) {
      const std::string& seg = route.segments[i];
      if (seg == "{path}") {
        std::string tail;
        for (size_t k = i; k < parts.size(); ++k) tail += (k > i ? "/" : "") + parts[k];
        m.params["path"] = tail;
      } else if (seg.front() == '{') {
        m.params[seg.substr(1, seg.size() - 2)] = parts[i];
      } else {
        ok = seg == parts[i];
      }
    }
    if (!ok) continue;
    if (request.method() == http::verb::options) {
      Reply r;
      r.status = 204;
      r.content_type.clear();
      r.headers.emplace_back("Allow", allow_of(route.doc));
      return respond(std::move(r));
    }
    // HEAD is GET without the body (the transport leaves it out).
    const std::string as = request.method() == http::verb::head ? "GET" : method;
    const auto& ops = route.doc.operations;
    if (std::none_of(ops.begin(), ops.end(), [&](const OperationDoc& op) { return op.method == as; })) {
      Reply r = problem_reply(405, "/problems/method-not-allowed", "Method Not Allowed",
                              printable_utf8(method) + " is not allowed on " + route.doc.pattern);
      r.headers.emplace_back("Allow", allow_of(route.doc));
      return respond(std::move(r));
    }
    std::string body = std::move(request.body());
    try {
      return dispatch(call, m, std::move(body), respond);
    } catch (const InputError& e) {
      return respond(invalid_input(e.what()));
    } catch (const std::exception& e) {
      return respond(problem_reply(500, "/problems/internal", "Internal Server Error", e.what()));
    }
  }
  respond(not_found("no route " + printable_utf8(method) + " " + printable_utf8(call.target) +
                    " (GET /api lists them)"));
}

void Service::dispatch(const Call& call, const Match& m, std::string body, Respond& respond) {
  const std::string& p = m.route->doc.pattern;
  const auto param = [&](const char* name) { return m.params.at(name); };
  const bool del = call.request.method() == http::verb::delete_;
  if (p == "/") return respond(landing(call));
  if (p == "/conformance") return respond(conformance());
  if (p == "/api") return respond(openapi());
  if (p == "/processes") return respond(processes(call));
  if (p == "/processes/{processID}") return respond(process(call, param("processID")));
  if (p == "/processes/{processID}/execution") return execute(call, param("processID"), std::move(body), respond);
  if (p == "/jobs") return respond(jobs(call));
  if (p == "/jobs/{jobID}") return respond(del ? dismiss(call, param("jobID")) : job(call, param("jobID")));
  if (p == "/jobs/{jobID}/events") return respond(events(call, param("jobID")));
  if (p == "/jobs/{jobID}/results") return respond(results(call, param("jobID")));
  if (p == "/jobs/{jobID}/results/{path}") return respond(result(call, param("jobID"), param("path")));
  if (p == "/files") return upload(call, std::move(body), respond);
  if (p == "/files/{fileID}") return respond(del ? delete_upload(param("fileID")) : upload_info(call, param("fileID")));
  if (p == "/app/scene") {
    // On the workers, as a snapshot is: a scenario's parse may take a while.
    if (!submit([this, body = std::move(body), respond, base = call.base] {
          respond(scene_reply(body, cache_, uploads_.resolver(base)));
        })) {
      respond(busy(stopping_, config_.max_queue));
    }
    return;
  }
  respond(not_found("no route " + p));
}

Reply Service::landing(const Call& call) const {
  const std::string& b = call.base;
  return json_reply(
      {{"title", "Umbra illumination service"},
       {"description", "Sunlight and self-shadow on spacecraft solar panels over an orbit (OGC API - Processes)"},
       {"links",
        {{{"href", b + "/"}, {"rel", "self"}, {"type", "application/json"}, {"title", "This document"}},
         {{"href", b + "/api"}, {"rel", "service-desc"}, {"type", "application/vnd.oai.openapi+json;version=3.0"},
          {"title", "The API definition"}},
         {{"href", b + "/conformance"}, {"rel", std::string(kOgcRel) + "conformance"}, {"type", "application/json"},
          {"title", "Conformance classes"}},
         {{"href", b + "/processes"}, {"rel", std::string(kOgcRel) + "processes"}, {"type", "application/json"},
          {"title", "The processes"}},
         {{"href", b + "/jobs"}, {"rel", std::string(kOgcRel) + "job-list"}, {"type", "application/json"},
          {"title", "The jobs"}},
         {{"href", b + "/app/"}, {"rel", "alternate"}, {"type", "text/html"}, {"title", "The browser app"}}}}});
}

Reply Service::conformance() const {
  return json_reply({{"conformsTo",
                      {"http://www.opengis.net/spec/ogcapi-processes-1/1.0/conf/core",
                       "http://www.opengis.net/spec/ogcapi-processes-1/1.0/conf/ogc-process-description",
                       "http://www.opengis.net/spec/ogcapi-processes-1/1.0/conf/json",
                       "http://www.opengis.net/spec/ogcapi-processes-1/1.0/conf/oas30",
                       "http://www.opengis.net/spec/ogcapi-processes-1/1.0/conf/job-list",
                       "http://www.opengis.net/spec/ogcapi-processes-1/1.0/conf/dismiss"}}});
}

Reply Service::openapi() const {
  std::vector<PathDoc> paths;
  for (const Route& r : routes_) paths.push_back(r.doc);
  Reply r = json_reply(openapi_document(paths, !config_.token.empty()));
  r.content_type = "application/vnd.oai.openapi+json;version=3.0";
  return r;
}

Reply Service::processes(const Call& call) const {
  json list = json::array();
  for (Process p : all_processes()) {
    json d = process_description(p);
    d.erase("inputs");
    d.erase("outputs");
    d["links"] = {{{"href", call.base + "/processes/" + std::string(to_string(p))},
                   {"rel", "self"}, {"type", "application/json"}, {"title", "The process description"}}};
    list.push_back(std::move(d));
  }
  return json_reply({{"processes", list},
                     {"links", {{{"href", call.base + "/processes"}, {"rel", "self"}, {"type", "application/json"}}}}});
}

Reply Service::process(const Call& call, const std::string& id) const {
  const auto p = parse_process(id);
  if (!p) {
    return problem_reply(404, std::string(kOgcProblem) + "no-such-process", "No Such Process",
                         "no process '" + id + "' (the processes: snapshot, compare, render, run, srp-table)");
  }
  json d = process_description(*p);
  d["links"] = {{{"href", call.base + "/processes/" + id}, {"rel", "self"}, {"type", "application/json"}},
                {{"href", call.base + "/processes/" + id + "/execution"}, {"rel", std::string(kOgcRel) + "execute"},
                 {"title", "Execute"}}};
  return json_reply(d);
}

bool Service::submit(std::function<void()> task) {
  {
    std::lock_guard lock(tasks_mutex_);
    if (stopping_ || tasks_ >= config_.max_queue) return false;
    ++tasks_;
  }
  enqueue_counted(tasks_, "a task", std::move(task));
  return true;
}

void Service::submit_housekeeping(std::function<void()> task) {
  {
    std::lock_guard lock(tasks_mutex_);
    ++chores_;
  }
  enqueue_counted(chores_, "housekeeping", std::move(task));
}

void Service::enqueue_counted(int& counter, const char* what, std::function<void()> task) {
  arena_.enqueue([this, &counter, what, task = std::move(task)] {
    try {
      task();
    } catch (const std::exception& e) {
      log_ << "internal error in " << what << ": " << e.what() << "\n";
    }
    std::lock_guard lock(tasks_mutex_);
    --counter;
    tasks_done_.notify_all();
  });
}

void Service::shutdown() {
  stopping_ = true;
  registry_.cancel_all();
  std::unique_lock lock(tasks_mutex_);
  tasks_done_.wait(lock, [&] { return tasks_ == 0 && chores_ == 0; });
}

// --- uploads ---------------------------------------------------------------------------------

void Service::upload(const Call& call, std::string body, Respond respond) {
  if (body.empty()) return respond(invalid_input("request: the body is empty: send the file's bytes"));
  const std::string name = query_value(call.target, "name");
  if (const auto why = quota_.refusal(body.size())) return respond(insufficient_storage(*why));
  // Written (and fsync'ed) on a worker: the I/O threads never wait on the disk.
  auto task = [this, name, base = call.base, body = std::move(body), respond]() mutable {
    try {
      const Upload u = uploads_.add(body, name);
      quota_.set("files/" + u.id, u.bytes);
      Reply r = json_reply(upload_json(u, base), 201);
      r.headers.emplace_back("Location", base + "/files/" + u.id);
      respond(std::move(r));
    } catch (const InputError& e) {
      respond(invalid_input(e.what()));
    } catch (const std::exception& e) {
      respond(problem_reply(500, "/problems/internal", "Internal Server Error", e.what()));
    }
  };
  if (!submit(std::move(task))) respond(busy(stopping_, config_.max_queue));
}

Reply Service::upload_info(const Call& call, const std::string& id) const {
  const auto u = uploads_.find(id);
  if (!u) return not_found("no upload '" + id + "'");
  return json_reply(upload_json(*u, call.base));
}

Reply Service::delete_upload(const std::string& id) {
  if (!uploads_.find(id)) return not_found("no upload '" + id + "'");
  // A job that has not ended may still read it (a restarted server parses the request again).
  for (const JobStatus& s : registry_.all()) {
    if (s.finished_state()) continue;
    const auto text = store_.request_text(s.id);
    // Named as upload:ID, /files/ID or by its URL: the id itself is in the text.
    if (text && text->find(id) != std::string::npos) {
      return problem_reply(409, "/problems/in-use", "Conflict",
                           "upload '" + id + "' is named by job " + s.id + ", which is " + s.status +
                               ": delete it after the job has ended");
    }
  }
  uploads_.remove(id);
  quota_.erase("files/" + id);
  Reply r;
  r.status = 204;
  r.content_type.clear();
  return r;
}

}  // namespace umbra::serve
