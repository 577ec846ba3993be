#pragma once
// The jobs a server knows, in memory, and on disk through the JobStore: the status every route
// reads, the cancel flag a job polls, and whether a job's task is running, so that exactly one
// party deletes a dismissed job's files, and only once nothing writes them any more (the job
// itself when it stops, or whoever dismissed it when it was not running). Status files are
// written outside the lock, the newest last, and progress at most once a second: a solve does not
// wait on fsync, and no route waits on a solve's disk.

#include "job_store.hpp"

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace umbra::serve {

class JobRegistry {
 public:
  /// Reads every job the store holds.
  explicit JobRegistry(JobStore& store);

  /// A new job (store.create), accepted.
  JobStatus add(const std::string& process, const nlohmann::json& body, const std::string& base,
                const nlohmann::json& delivery);
  std::optional<JobStatus> get(const std::string& id) const;
  /// Every job, oldest first.
  std::vector<JobStatus> all() const;

  /// How a change reaches the disk: at once (a new state), or at most once a second (progress).
  enum class Save { now, throttled };
  /// Applies `change` unless the job has ended (a dismissed job stays dismissed). False when it
  /// was not applied.
  bool update(const std::string& id, const std::function<void(JobStatus&)>& change, Save save = Save::now);

  /// The job's task starts: its cancel flag, or nullptr when the job has been dismissed (or is
  /// unknown) and must not run.
  const std::atomic<bool>* begin(const std::string& id);
  /// The job's task has stopped writing. True when the job was dismissed meanwhile: the caller
  /// (the job) deletes its files.
  bool end(const std::string& id);

  struct Dismissal {
    JobStatus status;
    bool delete_files = false;  ///< true: the job is not running, the caller deletes its files
  };
  /// Marks the job dismissed (whatever its state), with the message `reason` gives for the status
  /// it had, and cancels it if it runs.
  std::optional<Dismissal> dismiss(const std::string& id, const std::function<std::string(const JobStatus&)>& reason);
  /// Sets the message of a job that has ended (the files of a dismissed job are gone).
  void note(const std::string& id, const std::string& message);

  /// Asks every running job to stop.
  void cancel_all();

 private:
  struct Entry {
    JobStatus status;
    std::atomic<bool> cancel{false};
    bool active = false;
    long long revision = 0;        // of `status`, counted up at every change
    long long saved_revision = 0;  // the newest on disk
    std::chrono::steady_clock::time_point saved_at{};
    std::mutex save_mutex;  // one writer of this job's status file at a time
  };
  void save(Entry& entry, const JobStatus& status, long long revision);

  JobStore& store_;
  mutable std::mutex mutex_;
  std::map<std::string, std::unique_ptr<Entry>> jobs_;
};

}  // namespace umbra::serve
