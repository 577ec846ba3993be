#pragma once
// The JSON form of a solver comparison, as `umbra compare --json` prints it.

#include "umbra/scenario/compare.hpp"

#include <nlohmann/json_fwd.hpp>

namespace umbra {

nlohmann::json comparison_to_json(const Comparison& comparison);

}  // namespace umbra
