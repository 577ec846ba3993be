#pragma once
// A spacecraft's `attitude`: inertial, nadir (LVLH), Sun-pointing, or a CCSDS AEM attitude history.

#include "internal/json_reader.hpp"
#include "umbra/flight/attitude.hpp"
#include "umbra/scenario/scenario.hpp"

namespace umbra::internal {

/// `attitude`; an AEM file goes through `files`.
AttitudeLaw parse_attitude(const JsonNode& node, const FileResolver& files);

}  // namespace umbra::internal
