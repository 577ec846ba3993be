// The Service's executions and jobs (service.hpp): a request solved on the arena, answered at
// once or kept as a job on disk; its status, events and results; dismissal and retention.
#include "service.hpp"

#include "umbra/model/output_file.hpp"
#include "job_list.hpp"
#include "request_budget.hpp"
#include "replies.hpp"
#include "results.hpp"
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

std::string hours_text(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", seconds / 3600.0);
  return text;
}

}  // namespace

void Service::execute(const Call& call, const std::string& id, std::string body, Respond respond) {
  const auto p = parse_process(id);
  if (!p) return respond(process(call, id));
  const std::string prefer(call.request[http::field::prefer]);
  const bool async = asynchronous_only(*p) || prefer.find("respond-async") != std::string::npos;
  if (async) {
    if (const auto why = quota_.refusal(0)) return respond(insufficient_storage(*why));
  }
  auto task = [this, process = *p, async, base = call.base, body = std::move(body), respond]() mutable {
    bool responded = false;
    Respond once = [&](Reply r) {
      responded = true;
      respond(std::move(r));
    };
    try {
      execute_task(process, async, body, base, once);
    } catch (const std::exception& err) {
      if (!responded) once(problem_reply(500, "/problems/internal", "Internal Server Error", err.what()));
      else throw;
    }
  };
  if (!submit(std::move(task))) respond(busy(stopping_, config_.max_queue));
}

void Service::execute_task(Process process, bool async, const std::string& body, const std::string& base,
                           Respond& respond) {
  Execution e;
  try {
    e = parse_execution(process, body, cache_, uploads_.resolver(base));
  } catch (const InputError& err) {
    return respond(invalid_input(err.what()));
  }
  const auto& outs = e.delivery.outputs;
  const bool by_value = std::all_of(outs.begin(), outs.end(), [](const auto& o) { return o.second == Transmission::value; });
  // A job: asked for, or needed to keep what a reference points at.
  const bool job = async || !by_value;
  // Bounded before anything is solved, by the library's estimate of what it will cost.
  WorkEstimate cost;
  try {
    cost = estimate_execution(e);
  } catch (const InputError& err) {
    return respond(invalid_input(err.what()));
  }
  const std::string what = process == Process::run ? "the run" : std::string(to_string(process));
  const bool instant = !asynchronous_only(process);
  if (auto refusal = refuse_over_budget(cost, what, instant, job, config_.budget, free_disk_bytes())) {
    return respond(std::move(*refusal));
  }
  if (!job) {
    try {
      InstantOutput out = execute_instant(e, cost.output_bytes);
      return respond(results_reply({process, {}, &out, ""}, e.delivery));
    } catch (const InputError& err) {
      return respond(invalid_input(err.what()));
    }
  }
  if (const auto why = quota_.refusal(cost.output_bytes)) return respond(insufficient_storage(*why));
  const JobStatus s = registry_.add(std::string(to_string(process)), json::parse(body), base, e.delivery.to_json());
  if (async) {
    Reply r = json_reply(status_json(s, base), 201);
    r.headers.emplace_back("Location", base + "/jobs/" + s.id);
    r.headers.emplace_back("Preference-Applied", "respond-async");
    respond(std::move(r));
    return run_job(s.id, e, false);
  }
  run_job(s.id, e, false);
  const auto done = registry_.get(s.id);
  if (done && done->status == "successful") {
    return respond(results_reply({process, store_.out_dir(s.id), nullptr, base + "/jobs/" + s.id + "/results"},
                                 e.delivery));
  }
  if (stopping_ && done && !done->finished_state()) return respond(busy(true, config_.max_queue));
  const std::string why = done ? done->message : "the job is gone";
  respond(why.rfind("internal error", 0) == 0 ? problem_reply(500, "/problems/internal", "Internal Server Error", why)
                                              : invalid_input(why));
}

std::uintmax_t Service::free_disk_bytes() const {
  std::error_code ec;
  const std::filesystem::space_info space = std::filesystem::space(config_.data_dir, ec);
  // Unknown (a file system that does not say): the writes themselves will fail if it is full.
  return ec ? UINTMAX_MAX : space.available;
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
      // Once every step is solved the job stays at 99 % while the masks, curves and report are drawn
      // (seconds): the message says which, and that the steps are done.
      const auto phase = [&](const std::string& what) {
        registry_.update(id, [&](JobStatus& s) {
          s.progress = 99;
          s.message = "steps solved; " + what;
        });
      };
      const RunResult r = execute_run(e, store_.out_dir(id), resume, cancel, progress, warnings, phase);
      complete = r.complete();
      // A shutdown leaves the job running on disk: the next server resumes it.
      if (!complete && stopping_) {
        registry_.update(id, [&](JobStatus& s) {
          s.message = "interrupted at step " + std::to_string(r.steps_done) + " by a server shutdown; resumes on restart";
        });
      }
    } else if (e.process == Process::srp_table) {
      const auto progress = [&](long long done, long long total) {
        registry_.update(
            id,
            [&](JobStatus& s) {
              s.progress = std::min(99, static_cast<int>(100 * done / std::max(1LL, total)));
              s.message = "direction " + std::to_string(done) + " of " + std::to_string(total);
            },
            JobRegistry::Save::throttled);
      };
      complete = execute_srp_table(e, store_.out_dir(id), cancel, progress);
      // Nothing is written until the table is whole: a shutdown leaves the job to the next server,
      // which starts it over.
      if (!complete && !stopping_) store_.remove_outputs(id);
    } else {
      const InstantOutput out = execute_instant(e);
      write_file_atomically(store_.out_dir(id) / find_output(e.process, out.output)->file, out.body);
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
                            uploads_.resolver(request.value("base", std::string())));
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
    const auto finished = parse_rfc3339(s.finished);
    if (!finished || now - *finished < config_.job_retention_s) continue;
    const std::string reason = "its files were deleted " + hours_text(config_.job_retention_s) +
                               " h after it ended (--job-retention-h); it was " + s.status +
                               (s.message.empty() ? "" : ": " + s.message);
    const auto d = registry_.dismiss(s.id, [&](const JobStatus&) { return reason; });
    if (d && d->delete_files) delete_job_files(s.id, reason);
  }
}

json Service::status_json(const JobStatus& s, const std::string& base) const {
  json j = s.to_json();
  const std::string self = base + "/jobs/" + s.id;
  json links = {{{"href", self}, {"rel", "self"}, {"type", "application/json"}, {"title", "The job's status"}},
                {{"href", self + "/events"}, {"rel", "monitor"}, {"type", "text/event-stream"},
                 {"title", "The status as Server-Sent Events"}}};
  if (s.status == "successful") {
    links.push_back({{"href", self + "/results"}, {"rel", std::string(kOgcRel) + "results"},
                     {"type", "application/json"}, {"title", "The results"}});
  }
  j["links"] = std::move(links);
  return j;
}

Reply Service::jobs(const Call& call) const {
  const JobQuery q = parse_job_query(call.target);
  size_t matched = 0;
  const std::vector<JobStatus> page =
      select_jobs(registry_.all(), q, static_cast<double>(std::time(nullptr)), matched);
  json list = json::array();
  for (const JobStatus& s : page) list.push_back(status_json(s, call.base));
  const std::string url = call.base + "/jobs";
  json links = {{{"href", url + q.query_string(q.offset)}, {"rel", "self"}, {"type", "application/json"}}};
  if (q.offset + q.limit < static_cast<long long>(matched)) {
    links.push_back({{"href", url + q.query_string(q.offset + q.limit)}, {"rel", "next"}, {"type", "application/json"}});
  }
  if (q.offset > 0) {
    links.push_back({{"href", url + q.query_string(std::max(0LL, q.offset - q.limit))}, {"rel", "prev"},
                     {"type", "application/json"}});
  }
  return json_reply({{"jobs", std::move(list)}, {"links", std::move(links)}, {"numberMatched", matched}});
}

Reply Service::job(const Call& call, const std::string& id) const {
  const auto s = registry_.get(id);
  if (!s) return no_such_job(id);
  return json_reply(status_json(*s, call.base));
}

Reply Service::dismiss(const Call& call, const std::string& id) {
  const auto d = registry_.dismiss(id, [](const JobStatus& s) {
    return s.finished_state() ? "dismissed: its results are deleted" : "dismissed: cancelled";
  });
  if (!d) return no_such_job(id);
  // A running job deletes its own files once it has stopped (run_job); otherwise a worker does.
  if (d->delete_files) {
    submit_housekeeping([this, id, message = d->status.message] { delete_job_files(id, message + "; files deleted"); });
  }
  return json_reply(status_json(d->status, call.base));
}

Reply Service::events(const Call& call, const std::string& id) {
  if (!registry_.get(id)) return no_such_job(id);
  Reply r;
  r.content_type = "text/event-stream";
  auto last = std::make_shared<std::string>();
  r.events = [this, id, last, base = call.base](std::string& out) {
    const auto s = registry_.get(id);
    if (!s) return false;
    const std::string text = status_json(*s, base).dump(-1, ' ', false, json::error_handler_t::replace);
    if (text != *last) {
      *last = text;
      out += "event: status\ndata: " + text + "\n\n";
    }
    return !s->finished_state();
  };
  return r;
}

std::optional<Reply> Service::results_not_ready(const std::string& id) const {
  const auto s = registry_.get(id);
  if (!s) return no_such_job(id);
  if (s->status == "successful") return std::nullopt;
  // A dismissed job's results are gone for good, not "not ready": still 404 (OGC's status for a
  // job without results; a client that only reads the status works as before), but its own type
  // and a detail that say so.
  if (s->status == "dismissed") {
    return problem_reply(404, "/problems/job-dismissed", "Job Dismissed",
                         "job " + id + " was dismissed (DELETE /jobs/" + id + ")" +
                             (s->message.empty() ? "" : ": " + s->message) + "; it has no results");
  }
  return problem_reply(404, std::string(kOgcProblem) + "result-not-ready", "Result Not Ready",
                       "job " + id + " is " + s->status + (s->message.empty() ? "" : ": " + s->message));
}

Delivery Service::delivery_of(const JobStatus& s) const {
  if (const auto d = store_.delivery(s.id)) {
    try {
      return Delivery::from_json(*d);
    } catch (const std::exception&) {
    }
  }
  // A job of an older server: a document of every output by reference.
  Delivery d;
  d.document = true;
  const Process p = parse_process(s.process).value_or(Process::run);
  for (const OutputSpec& o : output_specs(p)) {
    if (o.file.empty() || std::filesystem::exists(store_.out_dir(s.id) / o.file)) {
      d.outputs.emplace_back(o.id, Transmission::reference);
    }
  }
  return d;
}

Reply Service::results(const Call& call, const std::string& id) const {
  if (auto r = results_not_ready(id)) return *r;
  const JobStatus s = *registry_.get(id);
  const ResultSource source{*parse_process(s.process), store_.out_dir(id), nullptr, call.base + "/jobs/" + id + "/results"};
  return results_reply(source, delivery_of(s));
}

Reply Service::result(const Call& call, const std::string& id, const std::string& name) const {
  if (auto r = results_not_ready(id)) return *r;
  const JobStatus s = *registry_.get(id);
  const ResultSource source{*parse_process(s.process), store_.out_dir(id), nullptr, call.base + "/jobs/" + id + "/results"};
  if (auto r = output_reply(source, name)) return *r;
  return not_found("job " + id + " has no output or file '" + name + "' (GET /jobs/" + id + "/results/files lists them)");
}

}  // namespace umbra::serve
