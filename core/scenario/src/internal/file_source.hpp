#pragma once
// The files a scenario names (mesh, TLE, OEM, AEM): a `"file"` key through the caller's
// FileResolver, or the content given in the scenario itself. Every reader of a file comes through
// here, so a file is named the same way in every message and a refusal is reported at its key.

#include "internal/json_reader.hpp"
#include "umbra/model/error.hpp"
#include "umbra/scenario/scenario.hpp"

#include <filesystem>
#include <string>
#include <string_view>

namespace umbra::internal {

/// How messages name a file on disk.
std::string display_path(const std::filesystem::path& p);

/// A `"file"` key through the caller's resolver; a refusal is reported at the key.
ResolvedFile resolve(const JsonNode& file, const FileResolver& files, std::string_view kind);

/// Where a file's content comes from: given in the scenario itself ("data_base64" with "format" for
/// a mesh, "text" for a TLE, OEM or AEM file: what the service and notebooks send, so no file of
/// the machine is read), or the "file" key through the caller's resolver. `key` is the node that
/// errors about the content are reported at.
struct FileSource {
  JsonNode key;
  ResolvedFile file;
};

FileSource file_source(const JsonNode& node, const FileResolver& files, std::string_view kind);

/// `"type": "oem"` / `"type": "aem"`: a CCSDS ephemeris file, through the scenario's resolver.
FileSource parse_ccsds_file(const JsonNode& node, const FileResolver& files, const char* kind);

/// Errors inside the file keep the scenario's key path first, then the file and its line (as meshes).
[[noreturn]] void fail_in_file(const JsonNode& file, const std::string& display, const InputError& e);

}  // namespace umbra::internal
