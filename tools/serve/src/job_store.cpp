#include "job_store.hpp"

#include "atomic_file.hpp"
#include "umbra/model/error.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <random>

namespace umbra::serve {

nlohmann::json JobStatus::to_json() const {
  nlohmann::json j = {{"jobID", id},       {"processID", process}, {"type", "process"},
                      {"status", status},  {"message", message},   {"progress", progress},
                      {"created", created}, {"updated", updated}};
  // OGC statusInfo: times that have not happened are left out, not invented.
  if (!started.empty()) j["started"] = started;
  if (!finished.empty()) j["finished"] = finished;
  return j;
}

JobStatus JobStatus::from_json(const nlohmann::json& j) {
  JobStatus s;
  s.id = j.at("jobID").get<std::string>();
  s.process = j.at("processID").get<std::string>();
  s.status = j.at("status").get<std::string>();
  s.message = j.value("message", "");
  s.progress = j.value("progress", 0);
  s.created = j.value("created", "");
  s.started = j.value("started", "");
  s.finished = j.value("finished", "");
  s.updated = j.value("updated", "");
  return s;
}

std::string utc_now() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  // Room for the widest int in every field (78 bytes), not just a real date's 24, so the output is
  // never cut and GCC's -Wformat-truncation has nothing to report.
  char text[80];
  std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
  return text;
}

JobStore::JobStore(const std::filesystem::path& data_dir) : jobs_(data_dir / "jobs") {
  std::error_code ec;
  std::filesystem::create_directories(jobs_, ec);
  if (ec) throw OutputError("cannot create the data folder " + jobs_.string() + ": " + ec.message());
}

bool JobStore::valid_id(std::string_view id) {
  return id.size() == 32 && std::all_of(id.begin(), id.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

JobStatus JobStore::create(const std::string& process, const nlohmann::json& body, const std::string& base,
                           const nlohmann::json& delivery) {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  JobStatus s;
  char id[33];
  std::snprintf(id, sizeof id, "%016llx%016llx", static_cast<unsigned long long>(rng()),
                static_cast<unsigned long long>(rng()));
  s.id = id;
  s.process = process;
  s.created = s.updated = utc_now();
  std::error_code ec;
  std::filesystem::create_directories(out_dir(s.id), ec);
  if (ec) throw OutputError("cannot create " + out_dir(s.id).string() + ": " + ec.message());
  write_file_atomically(dir(s.id) / "request.json",
                        nlohmann::json{{"process", process}, {"body", body}, {"base", base}}.dump());
  write_file_atomically(dir(s.id) / "delivery.json", delivery.dump());
  save(s);
  return s;
}

void JobStore::save(const JobStatus& status) const {
  write_file_atomically(dir(status.id) / "status.json",
                        status.to_json().dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

std::optional<JobStatus> JobStore::load(const std::string& id) const {
  if (!valid_id(id)) return std::nullopt;
  const auto text = read_whole_file(dir(id) / "status.json");
  if (!text) return std::nullopt;
  try {
    return JobStatus::from_json(nlohmann::json::parse(*text));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

nlohmann::json JobStore::request(const std::string& id) const {
  const auto text = read_whole_file(dir(id) / "request.json");
  if (!text) throw OutputError("job " + id + ": request.json is missing");
  return nlohmann::json::parse(*text);
}

std::optional<nlohmann::json> JobStore::delivery(const std::string& id) const {
  if (!valid_id(id)) return std::nullopt;
  const auto text = read_whole_file(dir(id) / "delivery.json");
  if (!text) return std::nullopt;
  try {
    return nlohmann::json::parse(*text);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<std::string> JobStore::request_text(const std::string& id) const {
  if (!valid_id(id)) return std::nullopt;
  return read_whole_file(dir(id) / "request.json");
}

std::vector<JobStatus> JobStore::list() const {
  std::vector<JobStatus> jobs;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(jobs_, ec)) {
    if (auto s = load(entry.path().filename().string())) jobs.push_back(std::move(*s));
  }
  std::sort(jobs.begin(), jobs.end(), [](const JobStatus& a, const JobStatus& b) {
    return a.created != b.created ? a.created < b.created : a.id < b.id;
  });
  return jobs;
}

void JobStore::remove_outputs(const std::string& id) const {
  std::error_code ec;
  std::filesystem::remove_all(out_dir(id), ec);
}

}  // namespace umbra::serve
