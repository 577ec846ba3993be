#include "internal/scenario_inputs.hpp"

#include "umbra/model/limits.hpp"

#include <cstdio>
#include <fstream>
#include <optional>
#include <system_error>

namespace umbra::internal {

namespace {

thread_local InputLog* current_log = nullptr;

// The hash of a file on disk, read in chunks; none when it cannot be read or is over the size
// limit (its reader then refuses it with the reason).
std::optional<std::uint64_t> hash_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size > Limits::kMaxFileBytes) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::uint64_t h = kFnv1aOffset;
  std::string chunk(1 << 20, '\0');
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    h = fnv1a(std::string_view(chunk.data(), static_cast<size_t>(in.gcount())), h);
  }
  if (in.bad()) return std::nullopt;
  return h;
}

}  // namespace

std::uint64_t fnv1a(std::string_view bytes, std::uint64_t state) {
  for (const unsigned char c : bytes) state = (state ^ c) * 1099511628211ULL;
  return state;
}

std::string hash_text(std::uint64_t hash) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return std::string("fnv1a64:") + hex;
}

InputLog::InputLog() : outer_(current_log) { current_log = this; }
InputLog::~InputLog() { current_log = outer_; }

void note_input(const JsonNode& key, const ResolvedFile& file) {
  if (!current_log) return;
  const std::optional<std::uint64_t> h = file.bytes ? fnv1a(*file.bytes) : hash_file(file.path);
  current_log->inputs_.push_back({key.path(), key.as_string(), h ? hash_text(*h) : std::string("unreadable")});
}

}  // namespace umbra::internal
