#include "umbra/model/output_file.hpp"

#include "umbra/model/error.hpp"

#include <atomic>
#include <cerrno>
#include <fstream>
#include <sstream>
#include <system_error>
#include <utility>

#include <fcntl.h>
#include <unistd.h>

namespace umbra {

namespace {

// "out/summary.json: cannot write: No space left on device". Callers read errno at once, before
// building a message can change it.
[[noreturn]] void fail_at(const std::filesystem::path& file, const std::string& what, int error) {
  const std::string message = file.string() + ": cannot " + what + ": " + std::generic_category().message(error);
  // The storage failing (no room, a limit, the device) is told apart from a folder that cannot be
  // written (no such folder, no permission): the user frees space for one, names another for the other.
  if (error == ENOSPC || error == EDQUOT || error == EFBIG || error == EIO) throw StorageError(message);
  throw OutputError(message);
}

}  // namespace

OutputFile::OutputFile(std::filesystem::path file, Mode mode) : path_(std::move(file)) {
  const int flags = O_WRONLY | O_CLOEXEC | (mode == Mode::append ? O_APPEND : O_CREAT | O_TRUNC);
  const int fd = ::open(path_.c_str(), flags, 0666);
  if (fd < 0) {
    const int error = errno;
    fail_at(path_, mode == Mode::append ? "reopen" : "create", error);
  }
  file_ = ::fdopen(fd, mode == Mode::append ? "a" : "w");
  if (!file_) {
    const int error = errno;
    ::close(fd);
    fail_at(path_, "open", error);
  }
}

OutputFile::~OutputFile() {
  if (file_) std::fclose(file_);
}

OutputFile::OutputFile(OutputFile&& other) noexcept
    : path_(std::move(other.path_)), file_(std::exchange(other.file_, nullptr)) {}

OutputFile& OutputFile::operator=(OutputFile&& other) noexcept {
  if (this != &other) {
    if (file_) std::fclose(file_);
    path_ = std::move(other.path_);
    file_ = std::exchange(other.file_, nullptr);
  }
  return *this;
}

void OutputFile::fail(const char* what) const {
  const int error = errno;
  fail_at(path_, what, error);
}

void OutputFile::write(std::string_view bytes) {
  UMBRA_CHECK(file_ != nullptr);
  if (bytes.empty()) return;
  errno = 0;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) fail("write");
}

void OutputFile::flush() {
  UMBRA_CHECK(file_ != nullptr);
  errno = 0;
  if (std::fflush(file_) != 0) fail("write");
}

void OutputFile::sync() {
  flush();
  if (::fsync(::fileno(file_)) != 0) fail("sync");
}

void OutputFile::commit(const std::filesystem::path& target) {
  sync();
  // fclose's own error (NFS reports some write errors only at close) counts too.
  const int closed = std::fclose(std::exchange(file_, nullptr));
  if (closed != 0) fail("close");
  if (::rename(path_.c_str(), target.c_str()) != 0) {
    const int error = errno;
    fail_at(path_, "rename it to " + target.string(), error);
  }
  sync_folder(target.parent_path());
}

void sync_folder(const std::filesystem::path& folder) {
  const std::filesystem::path dir = folder.empty() ? std::filesystem::path(".") : folder;
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    fail_at(dir, "open folder", error);
  }
  const int rc = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (rc != 0) fail_at(dir, "sync folder", error);
}

void write_file_atomically(const std::filesystem::path& file, std::string_view bytes) {
  // A name of its own per writer (process and call): two threads replacing one file never write
  // into each other's temporary file.
  static std::atomic<unsigned long long> counter{0};
  const std::filesystem::path tmp =
      file.string() + "." + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".tmp";
  try {
    OutputFile out(tmp);
    out.write(bytes);
    out.commit(file);
  } catch (const OutputError&) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
}

std::optional<std::string> read_whole_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return std::move(text).str();
}

}  // namespace umbra
