#pragma once
// The scenario's per-panel "thermal" key: a thin plate's optical and thermal properties
// (umbra/flight/thermal.hpp).

#include "internal/json_reader.hpp"
#include "umbra/flight/thermal.hpp"

namespace umbra::internal {

/// panels[i].thermal: {"absorptance_front", "absorptance_back", "emissivity_front",
/// "emissivity_back", "heat_capacity_j_m2_k", "initial_c"}, all required. Throws InputError with
/// the key path.
ThinPlateThermal parse_panel_thermal(const JsonNode& node);

}  // namespace umbra::internal
