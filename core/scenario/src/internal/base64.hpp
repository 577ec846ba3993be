#pragma once
// Base64 decoding, for the mesh bytes a scenario carries itself ("data_base64").

#include <optional>
#include <string>
#include <string_view>

namespace umbra::internal {

/// RFC 4648 base64 (padding optional, no whitespace inside); nullopt for anything else.
std::optional<std::string> base64_decode(std::string_view text);

}  // namespace umbra::internal
