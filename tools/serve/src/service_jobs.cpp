// The Service's executions and jobs (service.hpp): a request solved on the arena, answered at
// once or kept as a job on disk; its status, events and results; dismissal and retention.
#include "service.hpp"

#include "atomic_file.hpp"
#include "replies.hpp"
#include "umbra/model/error.hpp"

#include <boost/beast/http.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <sstream>

namespace umbra::serve {

namespace http = boost::beast::http;
using nlohmann::json;

namespace {

// "2026-01-02T03:04:05.678Z" as seconds since 1970 (nullopt for anything else).
std::optional<double> utc_seconds(const std::string& iso) {
  std::tm tm{};
  int ms = 0;
  if (std::sscanf(iso.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d.%3dZ", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour,
                  &tm.tm_min, &tm.tm_sec, &ms) != 7) {
    return std::nullopt;
  }
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  return static_cast<double>(timegm(&tm)) + ms / 1000.0;
}

std::string hours_text(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", seconds / 3600.0);
  return text;
}

}  // namespace

void Service::execute(const std::string& id, const HttpRequest& request, std::string body, Respond respond) {
  const auto p = parse_process(id);
  if (!p) return respond(process(id));
  const std::string prefer(request[http::field::prefer]);
  const bool async = *p == Process::run || prefer.find("respond-async") != std::string::npos;
  if (async) {
    if (const auto why = quota_.refusal(0)) return respond(insufficient_storage(*why));
  }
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
  if (!submit(std::move(task))) respond(busy(stopping_, config_.max_queue));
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
  const JobStatus s = registry_.add(std::string(to_string(process)), json::parse(body));
  Reply r = json_reply(status_json(s), 201);
  r.headers.emplace_back("Location", "/jobs/" + s.id);
  r.headers.emplace_back("Preference-Applied", "respond-async");
  respond(std::move(r));
  run_job(s.id, e, false);
}

void Service::run_job(const std::string& id, const Execution& e, bool resume) {
  if (stopping_) return;
  const std::atomic<bool>* cancel = registry_.begin(id);
  if (!cancel) return;
  registry_.update(id, [](JobStatus& s) {
    s.status = "running";
    if (s.started.empty()) s.started = utc_now();
    s.message = "running";
  });
  bool complete = true;
  try {
    if (e.process == Process::run) {
      int last_percent = -1;
      std::ostringstream warnings;
      const auto progress = [&](long long done, long long total) {
        const int percent = static_cast<int>(100 * done / std::max(1LL, total));
        if (percent == last_percent) return;
        last_percent = percent;
        registry_.update(
            id,
            [&](JobStatus& s) {
              s.progress = std::min(99, percent);
              s.message = "step " + std::to_string(done) + " of " + std::to_string(total);
            },
            JobRegistry::Save::throttled);
      };
      const RunResult r = execute_run(e, store_.out_dir(id), resume, cancel, progress, warnings);
      complete = r.complete();
      // A shutdown leaves the job running on disk: the next server resumes it.
      if (!complete && stopping_) {
        registry_.update(id, [&](JobStatus& s) {
          s.message = "interrupted at step " + std::to_string(r.steps_done) + " by a server shutdown; resumes on restart";
        });
      }
    } else {
      const InstantOutput out = execute_instant(e, store_.dir(id) / "tmp");
      write_file_atomically(store_.out_dir(id) / out.file_name, out.body);
      std::error_code ec;
      std::filesystem::remove_all(store_.dir(id) / "tmp", ec);
    }
    if (complete) {
      // Counted before the job is seen to have ended, so that what follows it sees its files.
      quota_.set("jobs/" + id, DataQuota::size_on_disk(store_.dir(id)));
      registry_.update(id, [](JobStatus& s) {
        s.status = "successful";
        s.progress = 100;
        s.message = "done";
        s.finished = utc_now();
      });
    }
  } catch (const std::exception& err) {
    const bool input = dynamic_cast<const InputError*>(&err) != nullptr;
    registry_.update(id, [&](JobStatus& s) {
      s.status = "failed";
      s.message = input ? err.what() : std::string("internal error: ") + err.what();
      s.finished = utc_now();
    });
  }
  // Nothing writes the job's files any more: a dismissal meanwhile left their deletion to us.
  if (registry_.end(id)) {
    delete_job_files(id, "dismissed: cancelled; files deleted");
  } else {
    quota_.set("jobs/" + id, DataQuota::size_on_disk(store_.dir(id)));
  }
}

void Service::delete_job_files(const std::string& id, const std::string& message) {
  store_.remove_outputs(id);
  quota_.set("jobs/" + id, DataQuota::size_on_disk(store_.dir(id)));
  registry_.note(id, message);
}

void Service::recover_jobs() {
  std::vector<JobStatus> pending;
  for (const JobStatus& s : registry_.all()) {
    if (!s.finished_state()) pending.push_back(s);
    // Dismissed, but a crash came before its files were deleted.
    if (s.status == "dismissed" && std::filesystem::exists(store_.out_dir(s.id))) {
      submit_housekeeping([this, id = s.id, message = s.message] { delete_job_files(id, message); });
    }
  }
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
        registry_.update(s.id, [&](JobStatus& st) {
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
  sweep_retention();
}

std::chrono::milliseconds Service::retention_sweep_interval() const {
  // Often enough that a file outlives its retention by a small part of it, at most once a minute.
  const double s = std::clamp(config_.job_retention_s / 8, 0.25, 60.0);
  return std::chrono::milliseconds(static_cast<long long>(s * 1000));
}

void Service::sweep_retention() {
  if (config_.job_retention_s <= 0 || stopping_) return;
  submit_housekeeping([this] { sweep_retention_now(); });
}

void Service::sweep_retention_now() {
  const double now = static_cast<double>(std::time(nullptr));
  for (const JobStatus& s : registry_.all()) {
    if (s.status != "successful" && s.status != "failed") continue;
    const auto finished = utc_seconds(s.finished);
    if (!finished || now - *finished < config_.job_retention_s) continue;
    const std::string reason = "its files were deleted " + hours_text(config_.job_retention_s) +
                               " h after it ended (--job-retention-h); it was " + s.status +
                               (s.message.empty() ? "" : ": " + s.message);
    const auto d = registry_.dismiss(s.id, [&](const JobStatus&) { return reason; });
    if (d && d->delete_files) delete_job_files(s.id, reason);
  }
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
  for (const JobStatus& s : registry_.all()) list.push_back(status_json(s));
  return json_reply({{"jobs", list}, {"links", {{{"href", "/jobs"}, {"rel", "self"}}}}});
}

Reply Service::job(const std::string& id) const {
  const auto s = registry_.get(id);
  if (!s) return no_such_job(id);
  return json_reply(status_json(*s));
}

Reply Service::dismiss(const std::string& id) {
  const auto d = registry_.dismiss(id, [](const JobStatus& s) {
    return s.finished_state() ? "dismissed: its results are deleted" : "dismissed: cancelled";
  });
  if (!d) return no_such_job(id);
  // A running job deletes its own files once it has stopped (run_job); otherwise a worker does.
  if (d->delete_files) {
    submit_housekeeping([this, id, message = d->status.message] { delete_job_files(id, message + "; files deleted"); });
  }
  return json_reply(status_json(d->status));
}

Reply Service::events(const std::string& id) {
  if (!registry_.get(id)) return no_such_job(id);
  Reply r;
  r.content_type = "text/event-stream";
  auto last = std::make_shared<std::string>();
  r.events = [this, id, last](std::string& out) {
    const auto s = registry_.get(id);
    if (!s) return false;
    const std::string text = status_json(*s).dump(-1, ' ', false, json::error_handler_t::replace);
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
  const auto s = registry_.get(id);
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
  const auto s = registry_.get(id);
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

}  // namespace umbra::serve
