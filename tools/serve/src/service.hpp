#pragma once
// The API of `umbra serve` (OGC API - Processes - Part 1: Core): the routes, the jobs and their
// execution on a oneTBB arena, independent of the transport (http_server.hpp) so that each is
// small. Every route is in one table, which also produces the OpenAPI document at /api.
// service.cpp: the routes and the documents; service_jobs.cpp: executions, jobs and their files.

#include "data_quota.hpp"
#include "http_server.hpp"
#include "job_registry.hpp"
#include "job_store.hpp"
#include "openapi.hpp"
#include "request_budget.hpp"
#include "static_app.hpp"
#include "umbra/serve/execution.hpp"
#include "uploads.hpp"

#include <tbb/task_arena.h>

#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <memory>
#include <mutex>
#include <ostream>
#include <string>
#include <vector>

namespace umbra::serve {

struct ServiceConfig {
  std::filesystem::path data_dir;
  int workers = 1;
  int max_queue = 64;
  std::string token;                 ///< empty: no authentication (loopback only)
  std::string base_url;              ///< http://HOST:PORT listened on: links when a request has no Host
  std::uintmax_t max_data_bytes = 0;  ///< uploads and job files; 0: no limit
  double job_retention_s = 0;         ///< finished jobs' files deleted after it; 0: kept
  RequestBudget budget;               ///< --max-request-mb, --max-job-output-gb
};

class Service {
 public:
  Service(ServiceConfig config, std::ostream& log);
  ~Service();
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  void handle(HttpRequest&& request, Respond respond);
  /// The address links start with when a request names none (Host): known once bound.
  void set_base_url(std::string url) { config_.base_url = std::move(url); }
  /// Restarts what the last server left: accepted jobs start, running ones resume; the files of
  /// dismissed jobs that a crash left are deleted.
  void recover_jobs();
  /// Deletes the files of jobs that ended longer than --job-retention-h ago (their status stays,
  /// dismissed, with the reason). Called periodically; the deletions run on the workers.
  void sweep_retention();
  /// How often sweep_retention is worth calling.
  std::chrono::milliseconds retention_sweep_interval() const;
  /// Stops taking work; running jobs stop at their next batch with their files flushed (status
  /// left `running`, so the next server resumes them); waits for every task.
  void shutdown();

 private:
  struct Route;
  struct Match;
  /// One request as the routes see it: its target and the address the client reached us at
  /// (http://HOST:PORT, from Host), which every link of an answer starts with.
  struct Call {
    const HttpRequest& request;
    std::string target;
    std::string base;
  };
  void build_routes();
  void dispatch(const Call& call, const Match& match, std::string body, Respond& respond);
  std::string base_of(const HttpRequest& request) const;

  Reply landing(const Call& call) const;
  Reply conformance() const;
  Reply openapi() const;
  Reply processes(const Call& call) const;
  Reply process(const Call& call, const std::string& id) const;
  void execute(const Call& call, const std::string& id, std::string body, Respond respond);
  void execute_task(Process process, bool async, const std::string& body, const std::string& base, Respond& respond);
  Reply jobs(const Call& call) const;
  Reply job(const Call& call, const std::string& id) const;
  Reply dismiss(const Call& call, const std::string& id);
  Reply events(const Call& call, const std::string& id);
  Reply results(const Call& call, const std::string& id) const;
  Reply result(const Call& call, const std::string& id, const std::string& name) const;
  void upload(const Call& call, std::string body, Respond respond);
  Reply upload_info(const Call& call, const std::string& id) const;
  Reply delete_upload(const std::string& id);

  // Work on the arena, counted against --max-queue; false when the queue is full.
  bool submit(std::function<void()> task);
  // Housekeeping (deleting files) on the arena, never refused: it only frees.
  void submit_housekeeping(std::function<void()> task);
  // Runs a task already counted in `counter` (tasks_ or chores_) and uncounts it when done; an
  // exception is logged as an internal error in `what`.
  void enqueue_counted(int& counter, const char* what, std::function<void()> task);
  void run_job(const std::string& id, const Execution& e, bool resume);
  /// Free space on the data folder's disk (the largest value when it cannot be known).
  std::uintmax_t free_disk_bytes() const;
  void delete_job_files(const std::string& id, const std::string& message);
  void sweep_retention_now();
  nlohmann::json status_json(const JobStatus& s, const std::string& base) const;
  /// Not ready (404) unless the job is successful.
  std::optional<Reply> results_not_ready(const std::string& id) const;
  Delivery delivery_of(const JobStatus& s) const;

  ServiceConfig config_;
  std::ostream& log_;
  JobStore store_;
  UploadStore uploads_;
  DataQuota quota_;
  JobRegistry registry_;
  ScenarioCache cache_;
  std::vector<Route> routes_;
  std::filesystem::path app_dir_ = find_app_dir();  ///< the browser app's files (static_app.hpp), or empty

  tbb::task_arena arena_;
  std::mutex tasks_mutex_;
  std::condition_variable tasks_done_;
  int tasks_ = 0;      // counted against --max-queue
  int chores_ = 0;     // housekeeping, not counted
  std::atomic<bool> stopping_{false};
};

}  // namespace umbra::serve
