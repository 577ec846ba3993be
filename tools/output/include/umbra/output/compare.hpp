#pragma once
// The JSON form of a solver comparison, as `umbra compare --json` prints it.

#include "umbra/scenario/compare.hpp"
#include "umbra/scenario/run.hpp"

#include <nlohmann/json_fwd.hpp>

namespace umbra {

nlohmann::json comparison_to_json(const Comparison& comparison);

/// What `umbra compare --json` prints: comparison_to_json plus scenario, spacecraft,
/// samples_per_cell and (not for a fixed Sun) time_utc.
nlohmann::json instant_comparison_to_json(const Scenario& scenario, size_t spacecraft, const InstantComparison& ic);

}  // namespace umbra
