#pragma once
// What the server keeps under DATA (uploads and job files) against --max-data-gb: counted once
// at start-up by walking the folder, then kept up to date as uploads come and go and jobs end or
// are deleted, so that admitting a new upload or job costs no walk of the disk.

#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <string>

namespace umbra::serve {

class DataQuota {
 public:
  /// `max_bytes` 0: no limit.
  explicit DataQuota(std::uintmax_t max_bytes) : max_bytes_(max_bytes) {}

  /// The bytes held under `key` ("files/ID", "jobs/ID"), replacing what it held.
  void set(const std::string& key, std::uintmax_t bytes);
  void erase(const std::string& key);
  std::uintmax_t used() const;
  std::uintmax_t max_bytes() const { return max_bytes_; }
  /// Why `more` bytes do not fit (naming the figures and --max-data-gb), or nullopt if they do.
  std::optional<std::string> refusal(std::uintmax_t more) const;

  /// The size of a file, or of every file under a folder (0 for what cannot be read).
  static std::uintmax_t size_on_disk(const std::filesystem::path& path);

 private:
  std::uintmax_t max_bytes_;
  mutable std::mutex mutex_;
  std::map<std::string, std::uintmax_t> held_;
  std::uintmax_t used_ = 0;
};

}  // namespace umbra::serve
