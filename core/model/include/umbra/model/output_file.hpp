#pragma once
// Every file a run or a job leaves behind is written through here, so none is lost or left half
// written without an error saying so:
//   - every write is checked, and a failure is an OutputError naming the file and the system's
//     reason; a StorageError when the storage failed (a full disk: ENOSPC, a quota, a file size
//     limit: EFBIG, an I/O error);
//   - a file that must survive a crash or a power cut whole or not at all is written beside its
//     name, synced, renamed over it, and the folder synced (a rename is durable only once its
//     folder is): write_file_atomically, or OutputFile::commit for a file streamed over a run.
// The mirror of text_file.hpp, the one bounded read behind every input.

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace umbra {

/// A file being written, with every write checked. Not committed, it keeps what was written (a
/// run's partial files, which --resume continues).
class OutputFile {
 public:
  enum class Mode {
    replace,  ///< created, or emptied if it exists
    append,   ///< an existing file, written at its end
  };
  /// Opens `file`. Throws OutputError.
  explicit OutputFile(std::filesystem::path file, Mode mode = Mode::replace);
  /// Closes the file; never throws (an error then is lost: call commit() or sync() to see it).
  ~OutputFile();
  OutputFile(OutputFile&& other) noexcept;
  OutputFile& operator=(OutputFile&& other) noexcept;
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// Writes `bytes` (buffered). Throws OutputError.
  void write(std::string_view bytes);
  /// Hands what is buffered to the system: a process killed afterwards keeps it. Throws OutputError.
  void flush();
  /// flush() and fsync: the content survives a power cut. Throws OutputError.
  void sync();
  /// sync(), close, rename onto `target` (same folder) and sync the folder: after a crash `target`
  /// is the old file or the whole new one. The OutputFile is closed afterwards. Throws OutputError.
  void commit(const std::filesystem::path& target);

  const std::filesystem::path& path() const { return path_; }
  bool is_open() const { return file_ != nullptr; }

 private:
  [[noreturn]] void fail(const char* what) const;
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
};

/// Replaces `file` by `bytes` atomically (a temporary file beside it, synced, renamed over it, the
/// folder synced); on failure `file` is unchanged and the temporary file removed. Throws OutputError.
void write_file_atomically(const std::filesystem::path& file, std::string_view bytes);

/// fsync of a folder, which makes the renames and new names in it durable. Throws OutputError.
void sync_folder(const std::filesystem::path& folder);

/// The whole content of a file this program wrote, or nullopt when it cannot be read (no size limit:
/// user input goes through read_input_file instead).
std::optional<std::string> read_whole_file(const std::filesystem::path& file);

}  // namespace umbra
