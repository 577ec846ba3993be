#pragma once
// Files the server keeps must survive kill -9 and power loss whole or not at all: written to a
// temporary file beside them, fsync'ed, renamed over the old one, and the folder fsync'ed.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace umbra::serve {

/// Replaces `file` by `text` atomically. Throws OutputError.
void write_file_atomically(const std::filesystem::path& file, std::string_view text);

/// The whole content of `file`, or nullopt when it cannot be read.
std::optional<std::string> read_whole_file(const std::filesystem::path& file);

}  // namespace umbra::serve
