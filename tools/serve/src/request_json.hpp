#pragma once
// The JSON a client sends (an execution request), parsed under the limits of every JSON document
// Umbra reads: nesting bounded by Limits::kMaxJsonDepth while parsing, so that nothing walking the
// document afterwards (a copy, a dump) can recurse without bound; a syntax error named by line
// and column, with the text it quotes cut short.

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>

namespace umbra::serve {

/// Throws InputError(`source`, "line L, column C", ...) for malformed JSON (invalid UTF-8
/// included) and InputError(`source`, "", ...) naming the limit for nesting deeper than it.
nlohmann::json parse_request_json(std::string_view text, const std::string& source);

}  // namespace umbra::serve
