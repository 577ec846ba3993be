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
                      {"tolerance", p.tolerance},
                      {"max_cell_difference", p.max_cell_difference},
                      {"interior_cell_mismatches", p.interior_mismatches},
                      {"within_bound", p.within()}});
  }
  nlohmann::json faces = nlohmann::json::array();
  for (const FaceComparison& f : c.faces) {
    faces.push_back({{"name", f.name},
                     {"area_m2", f.area_m2},
                     {"lit_area_m2_raytrace", f.raytrace_lit_m2},
                     {"lit_area_m2_projection", f.projection_lit_m2},
                     {"difference_m2", f.difference_m2},
                     {"bound_m2", f.bound_m2},
                     {"tolerance_m2", f.tolerance_m2},
                     {"centroid_distance_m", f.centroid_distance_m},
                     {"centroid_bound_m", f.centroid_bound_m},
                     {"within_bound", f.within()}});
  }
  const auto vec = [](const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  nlohmann::json srp = nullptr;
  if (c.srp) {
    const SrpComparison& s = *c.srp;
    srp = {{"pressure_pa", s.pressure_pa},
           {"force_N_raytrace", vec(s.raytrace_force_N)},
           {"force_N_projection", vec(s.projection_force_N)},
           {"force_difference_N", s.force_difference_N},
           {"force_bound_N", s.force_bound_N},
           {"torque_Nm_raytrace", vec(s.raytrace_torque_Nm)},
           {"torque_Nm_projection", vec(s.projection_torque_Nm)},
           {"torque_difference_Nm", s.torque_difference_Nm},
           {"torque_bound_Nm", s.torque_bound_Nm},
           {"within_bound", s.within()}};
  }
  nlohmann::json out = {{"panels", std::move(panels)},
                         {"faces", std::move(faces)},
                         {"srp", std::move(srp)},
                         {"raytrace_ms", c.raytrace_ms},
                         {"projection_ms", c.projection_ms},
                         {"raytrace_setup_ms", c.raytrace_setup_ms},
                         {"projection_setup_ms", c.projection_setup_ms},
                         {"within_bound", c.within()}};
  // Only with an Earth source, so that a comparison without one prints what it did before.
  if (!c.earth.empty()) {
    const auto bands = [](const BandIrradiance& e) {
      return nlohmann::json{{"albedo_w_m2", e.solar_w_m2}, {"ir_w_m2", e.infrared_w_m2}};
    };
    nlohmann::json earth = nlohmann::json::array();
    for (const EarthComparison& e : c.earth) {
      earth.push_back({{"name", e.name},
                       {"raytrace", bands(e.raytrace)},
                       {"projection", bands(e.projection)},
                       {"difference", bands(e.difference)},
                       {"bound", bands(e.bound)},
                       {"unshadowed", bands(e.unshadowed)},
                       {"tolerance", bands(e.tolerance)},
                       {"within_bound", e.within()}});
    }
    out["earth"] = std::move(earth);
  }
  return out;
}

nlohmann::json instant_comparison_to_json(const Scenario& scenario, size_t spacecraft, const InstantComparison& ic) {
  nlohmann::json j = comparison_to_json(ic.comparison);
  j["scenario"] = scenario.name;
  j["spacecraft"] = scenario.spacecraft[spacecraft].name;
  j["samples_per_cell"] = ic.samples_per_cell;
  j["face_samples_per_m2"] = ic.face_samples_per_m2;
  if (!scenario.sun.fixed()) j["time_utc"] = ic.state.t.iso8601_utc(3);
  return j;
}

}  // namespace umbra
