#pragma once
// The scenario's `solver`: the shadow algorithm and its settings.

#include "internal/json_reader.hpp"
#include "umbra/scenario/scenario.hpp"

namespace umbra::internal {

/// `solver`: the method and its settings (after the panels, whose ray counts it bounds).
void parse_solver(const JsonNode& root, Scenario& s);

}  // namespace umbra::internal
