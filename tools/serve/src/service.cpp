#include "service.hpp"

#include "app_scene.hpp"
#include "static_app.hpp"
#include "umbra/model/output_file.hpp"
#include "umbra/model/error.hpp"

#include <boost/beast/http.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <sstream>

namespace umbra::serve {

namespace http = boost::beast::http;
using nlohmann::json;

namespace {

constexpr const char* kOgcRel = "http://www.opengis.net/def/rel/ogc/1.0/";
constexpr const char* kOgcProblem = "http://www.opengis.net/def/exceptions/ogcapi-processes-1/1.0/";

Reply json_reply(const json& j, unsigned status = 200) {
  Reply r;
  r.status = status;
  r.body = j.dump(2) + "\n";
  return r;
}

Reply not_found(const std::string& detail) {
  return problem_reply(404, "/problems/not-found", "Not Found", detail);
}

Reply no_such_job(const std::string& id) {
  return problem_reply(404, std::string(kOgcProblem) + "no-such-job", "No Such Job", "no job '" + id + "'");
}

Reply invalid_input(const std::string& detail) {
  return problem_reply(400, "/problems/invalid-input", "Bad Request", detail);
}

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

std::string content_type_of(const std::filesystem::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".csv") return "text/csv";
  if (ext == ".json") return "application/json";
  if (ext == ".png") return "image/png";
  if (ext == ".exr") return "image/x-exr";
  if (ext == ".html") return "text/html; charset=utf-8";
  return "application/octet-stream";
}

std::vector<std::string> split_path(std::string_view target) {
  const size_t query = target.find('?');
  if (query != std::string_view::npos) target = target.substr(0, query);
  std::vector<std::string> parts;
  size_t start = 1;
  while (start <= target.size()) {
    const size_t end = std::min(target.find('/', start), target.size());
    if (end > start) parts.emplace_back(target.substr(start, end - start));
    start = end + 1;
  }
  return parts;
}

std::string query_value(std::string_view target, std::string_view key) {
  const size_t q = target.find('?');
  if (q == std::string_view::npos) return "";
  std::string_view rest = target.substr(q + 1);
  while (!rest.empty()) {
    const size_t amp = rest.find('&');
    const std::string_view pair = rest.substr(0, amp);
    const size_t eq = pair.find('=');
    if (pair.substr(0, eq) == key && eq != std::string_view::npos) return std::string(pair.substr(eq + 1));
    if (amp == std::string_view::npos) break;
    rest = rest.substr(amp + 1);
  }
  return "";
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
      arena_(std::max(1, config_.workers), 0) {
  build_routes();
  for (JobStatus& s : store_.list()) jobs_.emplace(s.id, std::move(s));
}

Service::~Service() { shutdown(); }

void Service::build_routes() {
  const auto route = [&](std::string pattern, std::vector<std::pair<http::verb, std::string>> methods) {
    Route r;
    r.pattern = pattern;
    r.segments = split_path(pattern);
    r.methods = std::move(methods);
    routes_.push_back(std::move(r));
  };
  route("/", {{http::verb::get, "Landing page"}});
  route("/conformance", {{http::verb::get, "Conformance classes"}});
  route("/api", {{http::verb::get, "This API as an OpenAPI 3.0 document"}});
  route("/processes", {{http::verb::get, "The processes: snapshot, compare, render, run, srp-table"}});
  route("/processes/{processID}", {{http::verb::get, "One process: inputs, outputs, job control"}});
  route("/processes/{processID}/execution",
        {{http::verb::post, "Execute a process (synchronously, or as a job with Prefer: respond-async)"}});
  route("/jobs", {{http::verb::get, "The jobs"}});
  route("/jobs/{jobID}", {{http::verb::get, "A job's status"}, {http::verb::delete_, "Cancel a job or delete its results"}});
  route("/jobs/{jobID}/events", {{http::verb::get, "Server-Sent Events of the job's status until it ends"}});
  route("/jobs/{jobID}/results", {{http::verb::get, "The job's outputs, with hrefs"}});
  route("/jobs/{jobID}/results/{path}", {{http::verb::get, "One output file"}});
  route("/files", {{http::verb::post, "Upload a file (mesh, TLE, OEM, AEM) for scenarios to name as upload:ID"}});
  route("/files/{fileID}", {{http::verb::get, "An upload's name and size"}});
  route("/app/scene", {{http::verb::post, "The browser app's 3D view: body, posed panels, Sun and Earth at an instant "
                                          "(a snapshot's inputs)"}});
}

void Service::handle(HttpRequest&& request, Respond respond) {
  // The browser app's files are public (they are the repository's); what the page asks the API is not.
  if (auto app = app_reply(request, app_dir_)) return respond(std::move(*app));
  if (!config_.token.empty()) {
    const std::string auth(request[http::field::authorization]);
    if (!constant_time_equal(auth, "Bearer " + config_.token)) {
      Reply r = problem_reply(401, "/problems/unauthorized", "Unauthorized",
                              auth.empty() ? "this server needs Authorization: Bearer <token>" : "wrong token");
      r.headers.emplace_back("WWW-Authenticate", "Bearer");
      return respond(std::move(r));
    }
  }
  const std::vector<std::string> parts = split_path(std::string(request.target()));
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
      return dispatch(request, m, body, respond);
    } catch (const InputError& e) {
      return respond(invalid_input(e.what()));
    } catch (const std::exception& e) {
      return respond(problem_reply(500, "/problems/internal", "Internal Server Error", e.what()));
    }
  }
  respond(not_found("no route " + std::string(request.method_string()) + " " + std::string(request.target()) +
                    " (GET /api lists them)"));
}

void Service::dispatch(const HttpRequest& request, const Match& m, const std::string& body, Respond& respond) {
  const std::string& p = m.route->pattern;
  const auto param = [&](const char* name) { return m.params.at(name); };
  if (p == "/") return respond(landing());
  if (p == "/conformance") return respond(conformance());
  if (p == "/api") return respond(openapi());
  if (p == "/processes") return respond(processes());
  if (p == "/processes/{processID}") return respond(process(param("processID")));
  if (p == "/processes/{processID}/execution") return execute(param("processID"), request, body, respond);
  if (p == "/jobs") return respond(jobs());
  if (p == "/jobs/{jobID}") {
    return respond(request.method() == http::verb::delete_ ? dismiss(param("jobID")) : job(param("jobID")));
  }
  if (p == "/jobs/{jobID}/events") return respond(events(param("jobID")));
  if (p == "/jobs/{jobID}/results") return respond(results(param("jobID")));
  if (p == "/jobs/{jobID}/results/{path}") return respond(result_file(param("jobID"), param("path")));
  if (p == "/files") return respond(upload(request, body));
  if (p == "/files/{fileID}") {
    const auto u = uploads_.find(param("fileID"));
    if (!u) return respond(not_found("no upload '" + param("fileID") + "'"));
    return respond(json_reply({{"id", u->id}, {"name", u->name}, {"bytes", u->bytes}, {"reference", "upload:" + u->id}}));
  }
  if (p == "/app/scene") {
    // On the workers, as a snapshot is: a scenario's parse may take a while.
    if (!submit([this, body, respond] { respond(scene_reply(body, cache_, uploads_.resolver())); })) {
      Reply r = problem_reply(503, "/problems/busy", "Service Unavailable", "the queue is full; try again later");
      r.headers.emplace_back("Retry-After", "5");
      respond(std::move(r));
    }
    return;
  }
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
         {{"href", "/jobs"}, {"rel", std::string(kOgcRel) + "job-list"}, {"type", "application/json"}},
         {{"href", "/app/"}, {"rel", "alternate"}, {"type", "text/html"}, {"title", "The browser app"}}}}});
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
                         "no process '" + id + "' (the processes: snapshot, compare, render, run, srp-table)");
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
    if (--tasks_ == 0) tasks_done_.notify_all();
  });
  return true;
}

void Service::execute(const std::string& id, const HttpRequest& request, std::string body, Respond respond) {
  const auto p = parse_process(id);
  if (!p) return respond(process(id));
  const std::string prefer(request[http::field::prefer]);
  const bool async = asynchronous_only(*p) || prefer.find("respond-async") != std::string::npos;
  auto task = [this, process = *p, async, body = std::move(body), respond]() mutable {
    bool responded = false;
    Respond once = [&](Reply r) {
      responded = true;
      respond(std::move(r));
    };
    try {
      execute_task(process, async, body, once);
    } catch (const std::exception& err) {
      if (!responded) once(problem_reply(500, "/problems/internal", "Internal Server Error", err.what()));
      else throw;
    }
  };
  if (!submit(std::move(task))) {
    Reply r = problem_reply(503, "/problems/busy", "Service Unavailable",
                            stopping_ ? "the server is shutting down"
                                      : "the queue is full (" + std::to_string(config_.max_queue) +
                                            " requests and jobs, --max-queue); try again later");
    r.headers.emplace_back("Retry-After", "5");
    respond(std::move(r));
  }
}

void Service::execute_task(Process process, bool async, const std::string& body, Respond& respond) {
  Execution e;
  try {
    e = parse_execution(process, body, cache_, uploads_.resolver());
  } catch (const InputError& err) {
    return respond(invalid_input(err.what()));
  }
  if (!async) {
    try {
      InstantOutput out = execute_instant(e, config_.data_dir / "tmp");
      Reply r;
      r.content_type = out.content_type;
      r.body = std::move(out.body);
      return respond(std::move(r));
    } catch (const InputError& err) {
      return respond(invalid_input(err.what()));
    }
  }
  JobStatus s = store_.create(std::string(to_string(process)), json::parse(body));
  {
    std::lock_guard lock(jobs_mutex_);
    jobs_[s.id] = s;
    cancels_[s.id] = std::make_shared<std::atomic<bool>>(false);
  }
  Reply r = json_reply(status_json(s), 201);
  r.headers.emplace_back("Location", "/jobs/" + s.id);
  r.headers.emplace_back("Preference-Applied", "respond-async");
  respond(std::move(r));
  run_job(s.id, e, false);
}

void Service::run_job(const std::string& id, const Execution& e, bool resume) {
  std::shared_ptr<std::atomic<bool>> cancel;
  {
    std::lock_guard lock(jobs_mutex_);
    auto& c = cancels_[id];
    if (!c) c = std::make_shared<std::atomic<bool>>(false);
    cancel = c;
  }
  if (stopping_ || *cancel) return;
  update(id, [](JobStatus& s) {
    s.status = "running";
    if (s.started.empty()) s.started = utc_now();
    s.message = "running";
  });
  try {
    if (e.process == Process::run) {
      int last_percent = -1;
      std::ostringstream warnings;
      const RunResult r = execute_run(e, store_.out_dir(id), resume, cancel.get(),
                                      [&](long long done, long long total) {
                                        const int percent = static_cast<int>(100 * done / std::max(1LL, total));
                                        if (percent == last_percent) return;
                                        last_percent = percent;
                                        update(id, [&](JobStatus& s) {
                                          s.progress = std::min(99, percent);
                                          s.message = "step " + std::to_string(done) + " of " + std::to_string(total);
                                        });
                                      },
                                      warnings);
      if (!r.complete()) {
        // A shutdown leaves the job running on disk: the next server resumes it. A dismissal
        // already set its status.
        if (stopping_) {
          update(id, [&](JobStatus& s) {
            s.message = "interrupted at step " + std::to_string(r.steps_done) + " by a server shutdown; resumes on restart";
          });
        } else {
          store_.remove_outputs(id);
        }
        return;
      }
    } else if (e.process == Process::srp_table) {
      const bool complete = execute_srp_table(e, store_.out_dir(id), cancel.get(), [&](long long done, long long total) {
        update(id, [&](JobStatus& s) {
          s.progress = std::min(99, static_cast<int>(100 * done / std::max(1LL, total)));
          s.message = "direction " + std::to_string(done) + " of " + std::to_string(total);
        });
      });
      if (!complete) {
        if (!stopping_) store_.remove_outputs(id);  // a shutdown leaves it to the next server, which starts over
        return;
      }
    } else {
      const InstantOutput out = execute_instant(e, store_.dir(id) / "tmp");
      write_file_atomically(store_.out_dir(id) / out.file_name, out.body);
      std::error_code ec;
      std::filesystem::remove_all(store_.dir(id) / "tmp", ec);
    }
    update(id, [](JobStatus& s) {
      s.status = "successful";
      s.progress = 100;
      s.message = "done";
      s.finished = utc_now();
    });
  } catch (const std::exception& err) {
    const bool input = dynamic_cast<const InputError*>(&err) != nullptr;
    update(id, [&](JobStatus& s) {
      s.status = "failed";
      s.message = input ? err.what() : std::string("internal error: ") + err.what();
      s.finished = utc_now();
    });
  }
}

void Service::recover_jobs() {
  std::vector<JobStatus> pending;
  {
    std::lock_guard lock(jobs_mutex_);
    for (const auto& [id, s] : jobs_) {
      if (!s.finished_state()) pending.push_back(s);
    }
  }
  std::sort(pending.begin(), pending.end(), [](const JobStatus& a, const JobStatus& b) { return a.created < b.created; });
  for (const JobStatus& s : pending) {
    const bool resume = std::filesystem::exists(store_.out_dir(s.id) / "timeseries.csv.partial");
    log_ << "recovering job " << s.id << " (" << s.process << ", " << s.status << (resume ? ", resuming" : "") << ")\n";
    const bool queued = submit([this, s, resume] {
      Execution e;
      try {
        const json request = store_.request(s.id);
        e = parse_execution(*parse_process(request.at("process").get<std::string>()), request.at("body").dump(), cache_,
                            uploads_.resolver());
      } catch (const std::exception& err) {
        update(s.id, [&](JobStatus& st) {
          st.status = "failed";
          st.message = std::string("cannot restart: ") + err.what();
          st.finished = utc_now();
        });
        return;
      }
      run_job(s.id, e, resume);
    });
    if (!queued) log_ << "job " << s.id << " left for the next start: the queue is full\n";
  }
}

void Service::shutdown() {
  stopping_ = true;
  {
    std::lock_guard lock(jobs_mutex_);
    for (auto& [id, cancel] : cancels_) *cancel = true;
  }
  std::unique_lock lock(tasks_mutex_);
  tasks_done_.wait(lock, [&] { return tasks_ == 0; });
}

std::optional<JobStatus> Service::status_of(const std::string& id) const {
  std::lock_guard lock(jobs_mutex_);
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) return std::nullopt;
  return it->second;
}

void Service::update(const std::string& id, const std::function<void(JobStatus&)>& change) {
  std::lock_guard lock(jobs_mutex_);
  auto it = jobs_.find(id);
  if (it == jobs_.end() || it->second.finished_state()) return;
  change(it->second);
  it->second.updated = utc_now();
  store_.save(it->second);
}

json Service::status_json(const JobStatus& s) const {
  json j = s.to_json();
  json links = {{{"href", "/jobs/" + s.id}, {"rel", "self"}, {"type", "application/json"}},
                {{"href", "/jobs/" + s.id + "/events"}, {"rel", "monitor"}, {"type", "text/event-stream"}}};
  if (s.status == "successful") {
    links.push_back({{"href", "/jobs/" + s.id + "/results"}, {"rel", std::string(kOgcRel) + "results"},
                     {"type", "application/json"}});
  }
  j["links"] = std::move(links);
  return j;
}

Reply Service::jobs() const {
  json list = json::array();
  {
    std::lock_guard lock(jobs_mutex_);
    std::vector<const JobStatus*> sorted;
    for (const auto& [id, s] : jobs_) sorted.push_back(&s);
    std::sort(sorted.begin(), sorted.end(), [](auto* a, auto* b) { return a->created < b->created; });
    for (const JobStatus* s : sorted) list.push_back(status_json(*s));
  }
  return json_reply({{"jobs", list}, {"links", {{{"href", "/jobs"}, {"rel", "self"}}}}});
}

Reply Service::job(const std::string& id) const {
  const auto s = status_of(id);
  if (!s) return no_such_job(id);
  return json_reply(status_json(*s));
}

Reply Service::dismiss(const std::string& id) {
  std::shared_ptr<std::atomic<bool>> cancel;
  JobStatus s;
  {
    std::lock_guard lock(jobs_mutex_);
    auto it = jobs_.find(id);
    if (it == jobs_.end()) return no_such_job(id);
    if (auto c = cancels_.find(id); c != cancels_.end()) cancel = c->second;
    JobStatus& st = it->second;
    const bool was_running = !st.finished_state();
    st.status = "dismissed";
    st.message = was_running ? "cancelled" : "results deleted";
    st.updated = utc_now();
    if (st.finished.empty()) st.finished = st.updated;
    store_.save(st);
    s = st;
  }
  if (cancel) *cancel = true;
  // A running job deletes its partial files when it stops at its next batch.
  store_.remove_outputs(id);
  return json_reply(status_json(s));
}

Reply Service::events(const std::string& id) {
  if (!status_of(id)) return no_such_job(id);
  Reply r;
  r.content_type = "text/event-stream";
  auto last = std::make_shared<std::string>();
  r.events = [this, id, last](std::string& out) {
    const auto s = status_of(id);
    if (!s) return false;
    const std::string text = status_json(*s).dump();
    if (text != *last) {
      *last = text;
      out += "event: status\ndata: " + text + "\n\n";
    }
    return !s->finished_state();
  };
  return r;
}

std::vector<std::string> Service::result_files(const std::string& id) const {
  std::vector<std::string> files;
  const std::filesystem::path out = store_.out_dir(id);
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(out, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (it->is_regular_file()) files.push_back(std::filesystem::relative(it->path(), out).generic_string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

Reply Service::results(const std::string& id) const {
  const auto s = status_of(id);
  if (!s) return no_such_job(id);
  if (s->status != "successful") {
    return problem_reply(404, std::string(kOgcProblem) + "result-not-ready", "Result Not Ready",
                         "job " + id + " is " + s->status + (s->message.empty() ? "" : ": " + s->message));
  }
  json outputs = json::object();
  for (const std::string& f : result_files(id)) {
    outputs[f] = {{"href", "/jobs/" + id + "/results/" + f}, {"type", content_type_of(f)}};
  }
  return json_reply(outputs);
}

Reply Service::result_file(const std::string& id, const std::string& path) const {
  const auto s = status_of(id);
  if (!s) return no_such_job(id);
  if (s->status != "successful") {
    return problem_reply(404, std::string(kOgcProblem) + "result-not-ready", "Result Not Ready",
                         "job " + id + " is " + s->status);
  }
  // Only a file the job wrote: the listing is the whitelist, so no path can leave the job's folder.
  const std::vector<std::string> files = result_files(id);
  if (std::find(files.begin(), files.end(), path) == files.end()) {
    return not_found("job " + id + " has no output '" + path + "' (GET /jobs/" + id + "/results lists them)");
  }
  Reply r;
  r.file = store_.out_dir(id) / path;
  r.content_type = content_type_of(path);
  return r;
}

Reply Service::upload(const HttpRequest& request, std::string body) {
  if (body.empty()) return invalid_input("request: the body is empty: send the file's bytes");
  const std::string name = query_value(std::string(request.target()), "name");
  const Upload u = uploads_.add(body, name);
  Reply r = json_reply({{"id", u.id}, {"name", u.name}, {"bytes", u.bytes}, {"reference", "upload:" + u.id}}, 201);
  r.headers.emplace_back("Location", "/files/" + u.id);
  return r;
}

}  // namespace umbra::serve
