#pragma once
// The scenario's per-panel "electrical" key (power.hpp), read through JsonNode so its errors name
// the key path like every other scenario key.

#include "internal/json_reader.hpp"
#include "umbra/flight/power.hpp"
#include "umbra/model/spacecraft.hpp"

namespace umbra::internal {

/// Parses panels[i].electrical for `panel` (whose grid, or the layout's own solar_cells grid over
/// it, the string layout must fit) and checks that the cell figures admit a single-diode fit.
/// Throws InputError with the key path.
PanelElectrical parse_panel_electrical(const JsonNode& node, const Panel& panel);

}  // namespace umbra::internal
