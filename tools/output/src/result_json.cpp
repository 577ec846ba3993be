#include "umbra/output/result_json.hpp"

#include <nlohmann/json.hpp>

namespace umbra {

nlohmann::json illumination_to_json(const Illumination& result, bool with_cells) {
  nlohmann::json panels = nlohmann::json::array();
  for (const PanelIllumination& p : result.panels) {
    nlohmann::json j = {
        {"name", p.name},
        {"area_m2", p.area_m2},
        {"shadow_area_m2", p.shadow_area_m2},
        {"lit_area_m2", p.lit_area_m2},
        {"lit_fraction", p.lit_fraction},
        {"incidence_deg", p.incidence_rad * kRadToDeg},
        {"cells", {p.cells_u, p.cells_v}},
    };
    if (with_cells) j["cell_lit_fraction"] = p.cell_lit_fraction;
    panels.push_back(std::move(j));
  }
  return {
      {"sun_body", {result.sun_body.x(), result.sun_body.y(), result.sun_body.z()}},
      {"sunlit_fraction", result.sunlit_fraction},
      {"panels", std::move(panels)},
  };
}

nlohmann::json snapshot_to_json(const Scenario& scenario, size_t spacecraft, const Instant& instant, bool with_cells) {
  const StepState& st = instant.state;
  nlohmann::json j = illumination_to_json(instant.illumination, with_cells);
  j["scenario"] = scenario.name;
  j["spacecraft"] = scenario.spacecraft[spacecraft].name;
  j["method"] = to_string(instant.method);
  if (!scenario.sun.fixed()) {
    j["time_utc"] = st.t.iso8601_utc(3);
    j["sun_gcrf"] = {st.sun_gcrf.x(), st.sun_gcrf.y(), st.sun_gcrf.z()};
    j["sc_gcrf_m"] = {st.sc_gcrf.r_m.x(), st.sc_gcrf.r_m.y(), st.sc_gcrf.r_m.z()};
  }
  nlohmann::json& panels = j["panels"];
  for (size_t i = 0; i < panels.size() && i < st.hinges.size(); ++i) panels[i]["hinge_deg"] = st.hinges[i].angle_rad * kRadToDeg;
  return j;
}

}  // namespace umbra
