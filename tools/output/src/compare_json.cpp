#include "umbra/output/compare.hpp"

#include <nlohmann/json.hpp>

namespace umbra {

nlohmann::json comparison_to_json(const Comparison& c) {
  nlohmann::json panels = nlohmann::json::array();
  for (const PanelComparison& p : c.panels) {
    panels.push_back({{"name", p.name},
                      {"lit_fraction_raytrace", p.lit_raytrace},
                      {"lit_fraction_projection", p.lit_projection},
                      {"difference", p.difference},
                      {"bound", p.bound},
                      {"max_cell_difference", p.max_cell_difference},
                      {"interior_cell_mismatches", p.interior_mismatches},
                      {"within_bound", p.within()}});
  }
  return {{"panels", std::move(panels)},
          {"raytrace_ms", c.raytrace_ms},
          {"projection_ms", c.projection_ms},
          {"raytrace_setup_ms", c.raytrace_setup_ms},
          {"projection_setup_ms", c.projection_setup_ms},
          {"within_bound", c.within()}};
}

nlohmann::json instant_comparison_to_json(const Scenario& scenario, size_t spacecraft, const InstantComparison& ic) {
  nlohmann::json j = comparison_to_json(ic.comparison);
  j["scenario"] = scenario.name;
  j["spacecraft"] = scenario.spacecraft[spacecraft].name;
  j["samples_per_cell"] = ic.samples_per_cell;
  if (!scenario.sun.fixed()) j["time_utc"] = ic.state.t.iso8601_utc(3);
  return j;
}

}  // namespace umbra
