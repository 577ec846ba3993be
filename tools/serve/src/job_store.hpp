#pragma once
// Jobs on disk: DATA/jobs/{jobID}/ holds request.json (the process and its execution body, as
// received), status.json (the OGC statusInfo without links, replaced atomically at every change)
// and out/ (the outputs). A restarted server reads them back: nothing but these files is state.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace umbra::serve {

struct JobStatus {
  std::string id;
  std::string process;
  std::string status = "accepted";  ///< accepted, running, successful, failed, dismissed
  std::string message;
  int progress = 0;  ///< 0 ... 100
  std::string created, started, finished, updated;  ///< ISO-8601 UTC; empty: not yet

  bool finished_state() const { return status == "successful" || status == "failed" || status == "dismissed"; }
  nlohmann::json to_json() const;
  /// Throws std::exception for a file that is not a status.
  static JobStatus from_json(const nlohmann::json& j);
};

/// Now as ISO-8601 UTC with milliseconds.
std::string utc_now();

class JobStore {
 public:
  /// Creates DATA/jobs. Throws OutputError.
  explicit JobStore(const std::filesystem::path& data_dir);

  /// A new job: a fresh random id, its folder, request.json ({"process", "body", "base"}: the
  /// execution body as received and the server's address it was sent to), delivery.json (how its
  /// results go back) and an `accepted` status.
  JobStatus create(const std::string& process, const nlohmann::json& body, const std::string& base,
                   const nlohmann::json& delivery);
  /// delivery.json, or nullopt (a job of an older server).
  std::optional<nlohmann::json> delivery(const std::string& id) const;
  void save(const JobStatus& status) const;
  std::optional<JobStatus> load(const std::string& id) const;
  nlohmann::json request(const std::string& id) const;
  /// request.json as text, or nullopt.
  std::optional<std::string> request_text(const std::string& id) const;
  /// Every job on disk, oldest first (a folder without a readable status is skipped).
  std::vector<JobStatus> list() const;
  /// Deletes the job's outputs (the folder keeps its status: the job stays listed as dismissed).
  void remove_outputs(const std::string& id) const;

  std::filesystem::path dir(const std::string& id) const { return jobs_ / id; }
  std::filesystem::path out_dir(const std::string& id) const { return jobs_ / id / "out"; }
  /// 32 lower-case hex digits: the only job ids a path may name.
  static bool valid_id(std::string_view id);

 private:
  std::filesystem::path jobs_;
};

}  // namespace umbra::serve
