#include "job_registry.hpp"

#include <algorithm>

namespace umbra::serve {

namespace {
constexpr std::chrono::seconds kProgressSaveInterval{1};
}  // namespace

JobRegistry::JobRegistry(JobStore& store) : store_(store) {
  for (JobStatus& s : store_.list()) {
    auto e = std::make_unique<Entry>();
    e->status = std::move(s);
    jobs_.emplace(e->status.id, std::move(e));
  }
}

JobStatus JobRegistry::add(const std::string& process, const nlohmann::json& body, const std::string& base,
                           const nlohmann::json& delivery) {
  JobStatus s = store_.create(process, body, base, delivery);
  auto e = std::make_unique<Entry>();
  e->status = s;
  std::lock_guard lock(mutex_);
  jobs_.emplace(s.id, std::move(e));
  return s;
}

std::optional<JobStatus> JobRegistry::get(const std::string& id) const {
  std::lock_guard lock(mutex_);
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) return std::nullopt;
  return it->second->status;
}

std::vector<JobStatus> JobRegistry::all() const {
  std::vector<JobStatus> list;
  {
    std::lock_guard lock(mutex_);
    list.reserve(jobs_.size());
    for (const auto& [id, e] : jobs_) list.push_back(e->status);
  }
  std::sort(list.begin(), list.end(), [](const JobStatus& a, const JobStatus& b) {
    return a.created != b.created ? a.created < b.created : a.id < b.id;
  });
  return list;
}

void JobRegistry::save(Entry& e, const JobStatus& status, long long revision) {
  std::lock_guard lock(e.save_mutex);
  if (revision <= e.saved_revision) return;  // a newer one is on disk already
  store_.save(status);
  e.saved_revision = revision;
  e.saved_at = std::chrono::steady_clock::now();
}

bool JobRegistry::update(const std::string& id, const std::function<void(JobStatus&)>& change, Save mode) {
  Entry* e = nullptr;
  JobStatus copy;
  long long revision = 0;
  {
    std::lock_guard lock(mutex_);
    const auto it = jobs_.find(id);
    if (it == jobs_.end() || it->second->status.finished_state()) return false;
    e = it->second.get();
    change(e->status);
    e->status.updated = utc_now();
    revision = ++e->revision;
    // Throttled changes wait for the next write; the state on disk stays resumable meanwhile.
    if (mode == Save::throttled && std::chrono::steady_clock::now() - e->saved_at < kProgressSaveInterval) return true;
    copy = e->status;
  }
  // Entries are never erased, so `e` outlives the lock.
  save(*e, copy, revision);
  return true;
}

const std::atomic<bool>* JobRegistry::begin(const std::string& id) {
  std::lock_guard lock(mutex_);
  const auto it = jobs_.find(id);
  if (it == jobs_.end() || it->second->status.status == "dismissed" || it->second->cancel) return nullptr;
  it->second->active = true;
  return &it->second->cancel;
}

bool JobRegistry::end(const std::string& id) {
  std::lock_guard lock(mutex_);
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) return false;
  it->second->active = false;
  return it->second->status.status == "dismissed";
}

std::optional<JobRegistry::Dismissal> JobRegistry::dismiss(const std::string& id,
                                                           const std::function<std::string(const JobStatus&)>& reason) {
  Entry* e = nullptr;
  Dismissal d;
  long long revision = 0;
  {
    std::lock_guard lock(mutex_);
    const auto it = jobs_.find(id);
    if (it == jobs_.end()) return std::nullopt;
    e = it->second.get();
    e->cancel = true;
    JobStatus& s = e->status;
    s.message = reason(s);
    s.status = "dismissed";
    s.updated = utc_now();
    if (s.finished.empty()) s.finished = s.updated;
    revision = ++e->revision;
    d.status = s;
    d.delete_files = !e->active;
  }
  save(*e, d.status, revision);
  return d;
}

void JobRegistry::note(const std::string& id, const std::string& message) {
  Entry* e = nullptr;
  JobStatus copy;
  long long revision = 0;
  {
    std::lock_guard lock(mutex_);
    const auto it = jobs_.find(id);
    if (it == jobs_.end()) return;
    e = it->second.get();
    e->status.message = message;
    e->status.updated = utc_now();
    revision = ++e->revision;
    copy = e->status;
  }
  save(*e, copy, revision);
}

void JobRegistry::cancel_all() {
  std::lock_guard lock(mutex_);
  for (auto& [id, e] : jobs_) e->cancel = true;
}

}  // namespace umbra::serve
