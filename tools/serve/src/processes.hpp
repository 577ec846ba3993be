#pragma once
// The tables of the processes' inputs (the process descriptions and parse_execution read the
// same table, so a new input is declared once).

#include "umbra/serve/execution.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace umbra::serve {

struct InputSpec {
  std::string name;
  std::string description;
  nlohmann::json schema;  ///< JSON Schema of the value
};
const std::vector<InputSpec>& input_specs(Process p);

}  // namespace umbra::serve
