#include "internal/file_source.hpp"

#include "internal/base64.hpp"
#include "internal/scenario_inputs.hpp"
#include "umbra/model/limits.hpp"

#include <system_error>

namespace umbra {

namespace internal {

std::string display_path(const std::filesystem::path& p) { return p.lexically_normal().string(); }

ResolvedFile resolve(const JsonNode& file, const FileResolver& files, std::string_view kind) {
  ResolvedFile r;
  try {
    r = files(file.as_string(), kind);
    if (r.display.empty()) r.display = r.bytes ? file.as_string() : display_path(r.path);
  } catch (const InputError& e) {
    file.fail(e.message());
  }
  // Said here for every kind of file, before a reader would call a folder "not found".
  std::error_code ec;
  if (!r.bytes && std::filesystem::is_directory(r.path, ec)) {
    const bool vowel = !kind.empty() && std::string_view("aeiouAEIOU").find(kind[0]) != std::string_view::npos;
    file.fail("'" + r.display + "' is a folder, not " + (vowel ? "an " : "a ") + std::string(kind) + " file");
  }
  note_input(file, r);  // for --resume: Scenario::inputs
  return r;
}

FileSource file_source(const JsonNode& node, const FileResolver& files, std::string_view kind) {
  const bool mesh = kind == "mesh";
  const char* inline_key = mesh ? "data_base64" : "text";
  if (auto data = node.find(inline_key)) {
    if (node.has("file")) data->fail(std::string("give either \"file\" or \"") + inline_key + "\", not both");
    ResolvedFile r;
    if (mesh) {
      r.format = node.at("format").as_choice({"glb", "gltf", "stl", "obj", "ply"});
      std::optional<std::string> bytes = base64_decode(data->as_string());
      if (!bytes) data->fail("is not base64 (RFC 4648: A-Z a-z 0-9 + /, '=' padding)");
      r.bytes = std::move(*bytes);
      r.display = "inline " + r.format;
    } else {
      r.bytes = data->as_string();
      r.display = "inline " + std::string(kind);
    }
    if (r.bytes->empty()) data->fail("is empty");
    if (r.bytes->size() > Limits::kMaxFileBytes) {
      data->fail("holds more than the limit of " + std::to_string(Limits::kMaxFileBytes >> 20) + " MiB");
    }
    return {*data, std::move(r)};
  }
  if (mesh && node.has("format")) {
    node.at("format").fail("goes with \"data_base64\"; a mesh file's format is its extension");
  }
  const JsonNode file = node.at("file");
  if (file.as_string().empty()) file.fail("must name " + std::string(mesh ? "a mesh" : "an " + std::string(kind)) + " file");
  return {file, resolve(file, files, kind)};
}

FileSource parse_ccsds_file(const JsonNode& node, const FileResolver& files, const char* kind) {
  node.expect_object({"type", "file", "text"});
  FileSource source = file_source(node, files, kind);
  if (source.file.bytes) return source;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(source.file.path, ec)) {
    source.key.fail(std::string(kind) + " file '" + display_path(source.file.path) + "' not found");
  }
  return source;
}

[[noreturn]] void fail_in_file(const JsonNode& file, const std::string& display, const InputError& e) {
  file.fail(display + (e.location().empty() ? "" : ": " + e.location()) + ": " + e.message());
}

}  // namespace internal

FileResolver directory_resolver(std::filesystem::path base_dir) {
  return [base = std::move(base_dir)](const std::string& reference, std::string_view) {
    std::filesystem::path path(reference);
    if (path.is_relative()) path = base / path;
    return ResolvedFile{path, std::nullopt, internal::display_path(path), ""};
  };
}

}  // namespace umbra
