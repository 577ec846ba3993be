#pragma once
// The files a scenario reads, recorded as parse_scenario reads them (Scenario::inputs): each
// `"file"` key's path, the reference as written and a hash of the content, so that a resumed run
// can tell which input changed since it was interrupted. Inline data ("data_base64", "text") is
// part of the scenario's text and is not recorded.
//
// The record is kept per thread for the parse under way (InputLog), so the readers that resolve
// files need no extra parameter: resolve() notes what it resolved, parse_scenario collects it.

#include "internal/json_reader.hpp"
#include "umbra/scenario/scenario.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace umbra::internal {

/// FNV-1a, 64 bits: `state` carried on over `bytes` (start with kFnv1aOffset).
inline constexpr std::uint64_t kFnv1aOffset = 1469598103934665603ULL;
std::uint64_t fnv1a(std::string_view bytes, std::uint64_t state = kFnv1aOffset);
/// "fnv1a64:" and 16 hex digits: how a hash is written in `.umbra-run`.
std::string hash_text(std::uint64_t hash);

/// Collects what note_input() records on this thread while it lives (parse_scenario holds one);
/// nested logs are kept apart.
class InputLog {
 public:
  InputLog();
  ~InputLog();
  InputLog(const InputLog&) = delete;
  InputLog& operator=(const InputLog&) = delete;
  std::vector<ScenarioInput> take() { return std::move(inputs_); }

 private:
  friend void note_input(const JsonNode& key, const ResolvedFile& file);
  std::vector<ScenarioInput> inputs_;
  InputLog* outer_;
};

/// Records the file `key` resolved to, with its content's hash (read here, in chunks, for a file on
/// disk; a file that cannot be read is left to its reader to report). Nothing without an InputLog.
void note_input(const JsonNode& key, const ResolvedFile& file);

}  // namespace umbra::internal
