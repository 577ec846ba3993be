#include "service.hpp"

#include "replies.hpp"
#include "text.hpp"
#include "umbra/model/error.hpp"

#include <boost/beast/http.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>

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

// The query parameter `key`, percent-decoded; InputError for one that is malformed or not UTF-8.
std::string query_value(std::string_view target, std::string_view key) {
  const size_t q = target.find('?');
  if (q == std::string_view::npos) return "";
  std::string_view rest = target.substr(q + 1);
  while (!rest.empty()) {
    const size_t amp = rest.find('&');
    const std::string_view pair = rest.substr(0, amp);
    const size_t eq = pair.find('=');
    if (pair.substr(0, eq) == key && eq != std::string_view::npos) {
      const auto value = percent_decode(pair.substr(eq + 1));
      if (!value || !valid_utf8(*value)) {
        throw InputError("request", std::string(key), "the query parameter is not percent-encoded UTF-8");
      }
      return *value;
    }
    if (amp == std::string_view::npos) break;
    rest = rest.substr(amp + 1);
  }
  return "";
}

json upload_json(const Upload& u) {
  return {{"id", u.id}, {"name", u.name}, {"bytes", u.bytes}, {"reference", "upload:" + u.id}};
}

}  // namespace

// A route: a path pattern of literal segments and {parameters} ({path} takes the rest), the
// methods it answers and what each does.
struct Service::Route {
  std::string pattern;
  std::vector<std::string> segments;
  std::vector<std::pair<http::verb, std::string>> methods;  // verb, summary for /api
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
  const auto route = [&](std::string pattern, std::vector<std::pair<http::verb, std::string>> methods) {
    Route r;
    r.pattern = pattern;
    r.segments = *split_path(pattern);
    r.methods = std::move(methods);
    routes_.push_back(std::move(r));
  };
  route("/", {{http::verb::get, "Landing page"}});
  route("/conformance", {{http::verb::get, "Conformance classes"}});
  route("/api", {{http::verb::get, "This API as an OpenAPI 3.0 document"}});
  route("/processes", {{http::verb::get, "The processes: snapshot, compare, render, run"}});
  route("/processes/{processID}", {{http::verb::get, "One process: inputs, outputs, job control"}});
  route("/processes/{processID}/execution",
        {{http::verb::post, "Execute a process (synchronously, or as a job with Prefer: respond-async)"}});
  route("/jobs", {{http::verb::get, "The jobs"}});
  route("/jobs/{jobID}", {{http::verb::get, "A job's status"}, {http::verb::delete_, "Cancel a job or delete its results"}});
  route("/jobs/{jobID}/events", {{http::verb::get, "Server-Sent Events of the job's status until it ends"}});
  route("/jobs/{jobID}/results", {{http::verb::get, "The job's outputs, with hrefs"}});
  route("/jobs/{jobID}/results/{path}", {{http::verb::get, "One output file"}});
  route("/files", {{http::verb::post, "Upload a file (mesh, TLE, OEM, AEM) for scenarios to name as upload:ID"}});
  route("/files/{fileID}", {{http::verb::get, "An upload's name and size"}, {http::verb::delete_, "Delete an upload"}});
}

void Service::handle(HttpRequest&& request, Respond respond) {
  if (!config_.token.empty()) {
    const std::string auth(request[http::field::authorization]);
    if (!constant_time_equal(auth, "Bearer " + config_.token)) {
      Reply r = problem_reply(401, "/problems/unauthorized", "Unauthorized",
                              auth.empty() ? "this server needs Authorization: Bearer <token>" : "wrong token");
      r.headers.emplace_back("WWW-Authenticate", "Bearer");
      return respond(std::move(r));
    }
  }
  const std::string target(request.target());
  const auto split = split_path(target);
  if (!split) {
    return respond(problem_reply(400, "/problems/bad-path", "Bad Request",
                                 "the path is not percent-encoded UTF-8: " + printable_utf8(target)));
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
    const bool allowed = std::any_of(route.methods.begin(), route.methods.end(),
                                     [&](const auto& v) { return v.first == request.method(); });
    if (!allowed) {
      std::string allow;
      for (const auto& [verb, summary] : route.methods) allow += (allow.empty() ? "" : ", ") + std::string(http::to_string(verb));
      Reply r = problem_reply(405, "/problems/method-not-allowed", "Method Not Allowed",
                              std::string(request.method_string()) + " is not allowed on " + route.pattern);
      r.headers.emplace_back("Allow", allow);
      return respond(std::move(r));
    }
    std::string body = std::move(request.body());
    try {
      return dispatch(request, m, std::move(body), respond);
    } catch (const InputError& e) {
      return respond(invalid_input(e.what()));
    } catch (const std::exception& e) {
      return respond(problem_reply(500, "/problems/internal", "Internal Server Error", e.what()));
    }
  }
  respond(not_found("no route " + std::string(request.method_string()) + " " + printable_utf8(target) +
                    " (GET /api lists them)"));
}

void Service::dispatch(const HttpRequest& request, const Match& m, std::string body, Respond& respond) {
  const std::string& p = m.route->pattern;
  const auto param = [&](const char* name) { return m.params.at(name); };
  const bool del = request.method() == http::verb::delete_;
  if (p == "/") return respond(landing());
  if (p == "/conformance") return respond(conformance());
  if (p == "/api") return respond(openapi());
  if (p == "/processes") return respond(processes());
  if (p == "/processes/{processID}") return respond(process(param("processID")));
  if (p == "/processes/{processID}/execution") return execute(param("processID"), request, std::move(body), respond);
  if (p == "/jobs") return respond(jobs());
  if (p == "/jobs/{jobID}") return respond(del ? dismiss(param("jobID")) : job(param("jobID")));
  if (p == "/jobs/{jobID}/events") return respond(events(param("jobID")));
  if (p == "/jobs/{jobID}/results") return respond(results(param("jobID")));
  if (p == "/jobs/{jobID}/results/{path}") return respond(result_file(param("jobID"), param("path")));
  if (p == "/files") return upload(request, std::move(body), respond);
  if (p == "/files/{fileID}") return respond(del ? delete_upload(param("fileID")) : upload_info(param("fileID")));
  respond(not_found("no route " + p));
}

Reply Service::landing() const {
  return json_reply(
      {{"title", "Umbra illumination service"},
       {"description", "Sunlight and self-shadow on spacecraft solar panels over an orbit (OGC API - Processes)"},
       {"links",
        {{{"href", "/"}, {"rel", "self"}, {"type", "application/json"}, {"title", "This document"}},
         {{"href", "/api"}, {"rel", "service-desc"}, {"type", "application/vnd.oai.openapi+json;version=3.0"},
          {"title", "The API definition"}},
         {{"href", "/conformance"}, {"rel", std::string(kOgcRel) + "conformance"}, {"type", "application/json"}},
         {{"href", "/processes"}, {"rel", std::string(kOgcRel) + "processes"}, {"type", "application/json"}},
         {{"href", "/jobs"}, {"rel", std::string(kOgcRel) + "job-list"}, {"type", "application/json"}}}}});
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
  json paths = json::object();
  for (const Route& r : routes_) {
    json item = json::object();
    for (const auto& [verb, summary] : r.methods) {
      json op = {{"summary", summary}, {"responses", {{"default", {{"description", "JSON, or application/problem+json"}}}}}};
      json params = json::array();
      for (const std::string& seg : r.segments) {
        if (seg.front() == '{') {
          params.push_back({{"name", seg.substr(1, seg.size() - 2)}, {"in", "path"}, {"required", true},
                            {"schema", {{"type", "string"}}}});
        }
      }
      if (!params.empty()) op["parameters"] = params;
      if (verb == http::verb::post) {
        op["requestBody"] = {{"required", true},
                             {"content", {{r.pattern == "/files" ? "application/octet-stream" : "application/json",
                                           {{"schema", {{"type", r.pattern == "/files" ? "string" : "object"}}}}}}}};
      }
      std::string method(http::to_string(verb));
      std::transform(method.begin(), method.end(), method.begin(), [](unsigned char c) { return std::tolower(c); });
      item[method] = std::move(op);
    }
    paths[r.pattern] = std::move(item);
  }
  json doc = {{"openapi", "3.0.3"},
              {"info", {{"title", "Umbra illumination service"}, {"version", "1.0.0"},
                        {"description", "OGC API - Processes - Part 1: Core"}}},
              {"paths", std::move(paths)}};
  if (!config_.token.empty()) {
    doc["components"] = {{"securitySchemes", {{"bearer", {{"type", "http"}, {"scheme", "bearer"}}}}}};
    doc["security"] = json::array({{{"bearer", json::array()}}});
  }
  Reply r = json_reply(doc);
  r.content_type = "application/vnd.oai.openapi+json;version=3.0";
  return r;
}

Reply Service::processes() const {
  json list = json::array();
  for (Process p : all_processes()) {
    json d = process_description(p);
    d.erase("inputs");
    d.erase("outputs");
    d["links"] = {{{"href", "/processes/" + std::string(to_string(p))}, {"rel", "self"}, {"type", "application/json"}}};
    list.push_back(std::move(d));
  }
  return json_reply({{"processes", list}, {"links", {{{"href", "/processes"}, {"rel", "self"}}}}});
}

Reply Service::process(const std::string& id) const {
  const auto p = parse_process(id);
  if (!p) {
    return problem_reply(404, std::string(kOgcProblem) + "no-such-process", "No Such Process",
                         "no process '" + id + "' (the processes: snapshot, compare, render, run)");
  }
  json d = process_description(*p);
  d["links"] = {{{"href", "/processes/" + id + "/execution"}, {"rel", std::string(kOgcRel) + "execute"},
                 {"title", "Execute"}}};
  return json_reply(d);
}

bool Service::submit(std::function<void()> task) {
  {
    std::lock_guard lock(tasks_mutex_);
    if (stopping_ || tasks_ >= config_.max_queue) return false;
    ++tasks_;
  }
  arena_.enqueue([this, task = std::move(task)] {
    try {
      task();
    } catch (const std::exception& e) {
      log_ << "internal error in a task: " << e.what() << "\n";
    }
    std::lock_guard lock(tasks_mutex_);
    --tasks_;
    tasks_done_.notify_all();
  });
  return true;
}

void Service::submit_housekeeping(std::function<void()> task) {
  {
    std::lock_guard lock(tasks_mutex_);
    ++chores_;
  }
  arena_.enqueue([this, task = std::move(task)] {
    try {
      task();
    } catch (const std::exception& e) {
      log_ << "internal error in housekeeping: " << e.what() << "\n";
    }
    std::lock_guard lock(tasks_mutex_);
    --chores_;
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

void Service::upload(const HttpRequest& request, std::string body, Respond respond) {
  if (body.empty()) return respond(invalid_input("request: the body is empty: send the file's bytes"));
  const std::string name = query_value(std::string(request.target()), "name");
  if (const auto why = quota_.refusal(body.size())) return respond(insufficient_storage(*why));
  // Written (and fsync'ed) on a worker: the I/O threads never wait on the disk.
  auto task = [this, name, body = std::move(body), respond]() mutable {
    try {
      const Upload u = uploads_.add(body, name);
      quota_.set("files/" + u.id, u.bytes);
      Reply r = json_reply(upload_json(u), 201);
      r.headers.emplace_back("Location", "/files/" + u.id);
      respond(std::move(r));
    } catch (const InputError& e) {
      respond(invalid_input(e.what()));
    } catch (const std::exception& e) {
      respond(problem_reply(500, "/problems/internal", "Internal Server Error", e.what()));
    }
  };
  if (!submit(std::move(task))) respond(busy(stopping_, config_.max_queue));
}

Reply Service::upload_info(const std::string& id) const {
  const auto u = uploads_.find(id);
  if (!u) return not_found("no upload '" + id + "'");
  return json_reply(upload_json(*u));
}

Reply Service::delete_upload(const std::string& id) {
  if (!uploads_.find(id)) return not_found("no upload '" + id + "'");
  // A job that has not ended may still read it (a restarted server parses the request again).
  const std::string reference = "upload:" + id;
  for (const JobStatus& s : registry_.all()) {
    if (s.finished_state()) continue;
    const auto text = store_.request_text(s.id);
    if (text && text->find(reference) != std::string::npos) {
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
