#pragma once
// The one bounded file read behind the text readers (scenario, TLE, CCSDS; the mesh importer
// checks the same limit before Assimp reads the file): the size limit holds for every caller, the
// read stops at the limit even when a file grows while it is read or reports no size (/proc), and
// every failure is an InputError naming the file.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace umbra {

struct ReadFileOptions {
  std::uintmax_t max_bytes = 0;  ///< 0: Limits::kMaxFileBytes
  bool text = true;              ///< refuse NUL bytes (binary data in a text format)
};

/// Reads `file` whole. `kind` names the format in messages ("TLE", "scenario", "mesh", ...):
/// "no such TLE file", "TLE file is larger than the limit of 1024 MiB", "not a TLE text file
/// (binary data)". The file name in the error is `file` as given.
std::string read_input_file(const std::filesystem::path& file, std::string_view kind,
                            const ReadFileOptions& options = {});

}  // namespace umbra
