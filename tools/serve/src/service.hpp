#pragma once
// The API of `umbra serve` (OGC API - Processes - Part 1: Core): the routes, the jobs and their
// execution on a oneTBB arena, independent of the transport (http_server.hpp) so that each is
// small. Every route is in one table, which also produces the OpenAPI document at /api.

#include "http_server.hpp"
#include "job_store.hpp"
#include "static_app.hpp"
#include "umbra/serve/execution.hpp"
#include "uploads.hpp"

#include <tbb/task_arena.h>

#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <map>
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
  std::string token;  ///< empty: no authentication (loopback only)
};

class Service {
 public:
  Service(ServiceConfig config, std::ostream& log);
  ~Service();
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  void handle(HttpRequest&& request, Respond respond);
  /// Restarts what the last server left: accepted jobs start, running ones resume.
  void recover_jobs();
  /// Stops taking work; running jobs stop at their next batch with their files flushed (status
  /// left `running`, so the next server resumes them); waits for every task.
  void shutdown();

 private:
  struct Route;
  struct Match;
  void build_routes();
  void dispatch(const HttpRequest& request, const Match& match, const std::string& body, Respond& respond);

  Reply landing() const;
  Reply conformance() const;
  Reply openapi() const;
  Reply processes() const;
  Reply process(const std::string& id) const;
  void execute(const std::string& id, const HttpRequest& request, std::string body, Respond respond);
  void execute_task(Process process, bool async, const std::string& body, Respond& respond);
  Reply jobs() const;
  Reply job(const std::string& id) const;
  Reply dismiss(const std::string& id);
  Reply events(const std::string& id);
  Reply results(const std::string& id) const;
  Reply result_file(const std::string& id, const std::string& path) const;
  Reply upload(const HttpRequest& request, std::string body);

  // Work on the arena, counted against --max-queue; false when the queue is full.
  bool submit(std::function<void()> task);
  void run_job(const std::string& id, const Execution& e, bool resume);
  std::optional<JobStatus> status_of(const std::string& id) const;
  /// Applies `change` unless the job has already ended (a dismissed job stays dismissed); saves it.
  void update(const std::string& id, const std::function<void(JobStatus&)>& change);
  nlohmann::json status_json(const JobStatus& s) const;
  std::vector<std::string> result_files(const std::string& id) const;

  ServiceConfig config_;
  std::ostream& log_;
  JobStore store_;
  UploadStore uploads_;
  ScenarioCache cache_;
  std::vector<Route> routes_;
  std::filesystem::path app_dir_ = find_app_dir();  ///< the browser app's files (static_app.hpp), or empty

  tbb::task_arena arena_;
  std::mutex tasks_mutex_;
  std::condition_variable tasks_done_;
  int tasks_ = 0;
  std::atomic<bool> stopping_{false};

  mutable std::mutex jobs_mutex_;
  std::map<std::string, JobStatus> jobs_;
  std::map<std::string, std::shared_ptr<std::atomic<bool>>> cancels_;
};

}  // namespace umbra::serve
