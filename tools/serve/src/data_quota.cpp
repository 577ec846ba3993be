#include "data_quota.hpp"

#include <cstdio>

namespace umbra::serve {

void DataQuota::set(const std::string& key, std::uintmax_t bytes) {
  std::lock_guard lock(mutex_);
  std::uintmax_t& held = held_[key];
  used_ = used_ - held + bytes;
  held = bytes;
}

void DataQuota::erase(const std::string& key) {
  std::lock_guard lock(mutex_);
  const auto it = held_.find(key);
  if (it == held_.end()) return;
  used_ -= it->second;
  held_.erase(it);
}

std::uintmax_t DataQuota::used() const {
  std::lock_guard lock(mutex_);
  return used_;
}

std::optional<std::string> DataQuota::refusal(std::uintmax_t more) const {
  if (max_bytes_ == 0) return std::nullopt;
  const std::uintmax_t used = this->used();
  if (used + more <= max_bytes_) return std::nullopt;
  const auto gib = [](std::uintmax_t b) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g GiB", static_cast<double>(b) / (1024.0 * 1024.0 * 1024.0));
    return std::string(text);
  };
  return "the data folder holds " + gib(used) + (more > 0 ? " and this needs " + gib(more) : std::string()) +
         " of the " + gib(max_bytes_) + " allowed (--max-data-gb): delete uploads (DELETE /files/ID) or jobs "
         "(DELETE /jobs/ID) first";
}

std::uintmax_t DataQuota::size_on_disk(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) {
    const std::uintmax_t n = std::filesystem::file_size(path, ec);
    return ec ? 0 : n;
  }
  std::uintmax_t total = 0;
  for (auto it = std::filesystem::recursive_directory_iterator(path, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    std::error_code e;
    if (it->is_regular_file(e)) {
      const std::uintmax_t n = it->file_size(e);
      if (!e) total += n;
    }
  }
  return total;
}

}  // namespace umbra::serve
