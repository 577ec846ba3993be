#pragma once
// The scenario's `earth_radiation` key: the Earth's albedo and infrared models and the directions
// of the cap quadrature (umbra/flight/earth_radiation.hpp).

#include "internal/json_reader.hpp"
#include "umbra/scenario/scenario.hpp"

namespace umbra::internal {

/// `earth_radiation` at the top level, into s.earth_radiation (left empty when the key is absent).
/// Needs a moving Sun (the Earth's sunlit side and the spacecraft's position). A grid model's CSV
/// file comes through `files` (a "file" key) or is given inline ("text"). Throws InputError.
void parse_earth_radiation(const JsonNode& root, const FileResolver& files, Scenario& s);

}  // namespace umbra::internal
