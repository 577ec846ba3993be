#pragma once
// The scenario's per-spacecraft "power_system" key: regulator, load and battery
// (umbra/flight/power_budget.hpp).

#include "internal/json_reader.hpp"
#include "umbra/scenario/scenario.hpp"

namespace umbra::internal {

/// `power_system` of `sc` (its panels and their electrical layouts already read): the array is the
/// sum of the panels that have an "electrical" key, at least one; a "direct" regulator needs
/// every such panel at a fixed bus voltage, "mppt" every one at its maximum power point. Throws
/// InputError with the key path.
PowerSystem parse_power_system(const JsonNode& node, const SpacecraftConfig& sc);

}  // namespace umbra::internal
