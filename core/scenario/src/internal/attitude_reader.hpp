#pragma once
// A spacecraft's `attitude`: inertial, nadir (LVLH), Sun-pointing, or a CCSDS AEM attitude history;
// an eclipse switch (one law in sunlight, another in eclipse); or a schedule of such modes, each
// from a time on, with an optional slew-rate limit.

#include "internal/json_reader.hpp"
#include "umbra/flight/attitude.hpp"
#include "umbra/flight/time.hpp"
#include "umbra/scenario/scenario.hpp"

#include <string>
#include <vector>

namespace umbra::internal {

/// `attitude` of a run starting at `epoch` (modes may begin at an ISO time); an AEM file goes
/// through `files`. A `sun` law without `axis` adds a warning.
AttitudeProfile parse_attitude(const JsonNode& node, const FileResolver& files, const Epoch& epoch,
                               std::vector<std::string>& warnings);

}  // namespace umbra::internal
