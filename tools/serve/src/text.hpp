#pragma once
// Text from the network as the service handles it: UTF-8 checked (JSON cannot carry anything
// else, so a path, a name or a message with invalid bytes is refused or escaped before it reaches
// a JSON document), percent-decoding, and messages cut to a readable length.

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace umbra::serve {

/// Well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF).
bool valid_utf8(std::string_view text);
/// The offset of the first byte that is not part of well-formed UTF-8, or text.size().
size_t invalid_utf8_at(std::string_view text);

/// `text` with every byte that is not part of well-formed UTF-8 written as \xNN.
std::string printable_utf8(std::string_view text);

/// The longest prefix (suffix) of `text` of at most `max_bytes` that does not cut a character.
std::string utf8_prefix(std::string_view text, size_t max_bytes);
std::string utf8_suffix(std::string_view text, size_t max_bytes);

/// `text` if it is at most `max_chars` bytes; otherwise its start and its end with what was left
/// out counted between them (an error quoting a 60 MB input stays a line).
std::string shorten(std::string_view text, size_t max_chars = 240);

/// %XX decoded once ('+' is left as it is: it is a plus in a path). nullopt for a malformed
/// escape or a decoded NUL.
std::optional<std::string> percent_decode(std::string_view text);

/// The query of a request target ("?a=1&b=x%20y") as decoded (key, value) pairs in order; a key
/// without '=' has an empty value. nullopt when a part is malformed or not UTF-8; `bad_part` then
/// gets its key as it was sent (printable).
std::optional<std::vector<std::pair<std::string, std::string>>> parse_query(std::string_view target,
                                                                            std::string* bad_part = nullptr);

}  // namespace umbra::serve
