#pragma once
// `"constellation"`: many spacecraft from one template, either a Walker delta pattern T/P/F or every
// element set of a TLE file whose name matches a glob. This module reads the constellation's own
// keys and builds each member's orbit; the template (body, panels, attitude) is parsed once by the
// scenario reader and copied into every member, so a member is exactly the template elsewhere.

#include "internal/json_reader.hpp"
#include "umbra/flight/orbit.hpp"
#include "umbra/flight/time.hpp"
#include "umbra/scenario/scenario.hpp"

#include <nlohmann/json.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace umbra::internal {

struct ConstellationMember {
  std::string name;
  std::optional<KeplerianElements> elements;  ///< Walker members; empty for TLE members
  bool j2 = false;
  std::shared_ptr<const Propagator> propagator;
};

struct Constellation {
  /// The template with an `"orbit"` added (the first Walker member's elements, or a stand-in for a
  /// TLE constellation), so the spacecraft reader validates it as a complete spacecraft; every
  /// member then replaces the orbit with its own.
  nlohmann::json spacecraft_template;
  std::vector<ConstellationMember> members;  ///< in the order of the scenario's spacecraft list
};

/// Reads `constellation` (key path "constellation"); `scenario_name` prefixes Walker member names.
/// Throws InputError naming the key path for every invalid key.
Constellation parse_constellation(const JsonNode& node, const std::string& scenario_name, const FileResolver& files,
                                  const Epoch& epoch, std::vector<std::string>& warnings);

}  // namespace umbra::internal
