#include "umbra/output/result_json.hpp"

#include "umbra/model/earth_absorption.hpp"
#include "umbra/model/shown_size.hpp"
#include "umbra/scenario/panel_power.hpp"
#include "umbra/scenario/spacecraft_srp.hpp"

#include <nlohmann/json.hpp>

namespace umbra {

nlohmann::json illumination_to_json(const Illumination& result, bool with_cells) {
  nlohmann::json panels = nlohmann::json::array();
  for (const PanelIllumination& p : result.panels) {
    nlohmann::json j = {
        {"name", p.name},
        {"area_m2", shown_size(p.area_m2)},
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

namespace {

nlohmann::json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json bands(const BandIrradiance& e) { return {{"albedo_w_m2", e.solar_w_m2}, {"ir_w_m2", e.infrared_w_m2}}; }

nlohmann::json optional_number(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

std::string_view kind_name(ReceiverKind kind) {
  switch (kind) {
    case ReceiverKind::body_face: return "body_face";
    case ReceiverKind::panel_front: return "panel_front";
    case ReceiverKind::panel_back: return "panel_back";
  }
  return "?";
}

}  // namespace

nlohmann::json faces_to_json(const Scenario& scenario, size_t spacecraft, const Instant& instant, nlohmann::json& srp) {
  const SpacecraftConfig& config = scenario.spacecraft[spacecraft];
  const std::vector<Receiver> receivers = make_receivers(config.spacecraft);
  const Illumination& ill = instant.illumination;
  srp = nullptr;
  nlohmann::json faces = nlohmann::json::array();
  if (ill.faces.size() != receivers.size()) return faces;
  const std::optional<StepSrp> step = step_srp(scenario, config, receivers, instant.state, ill);
  const double flux = solar_flux_w_m2(instant.state);
  for (size_t r = 0; r < receivers.size(); ++r) {
    const FaceIllumination& f = ill.faces[r];
    nlohmann::json j = {
        {"name", f.name},
        {"kind", kind_name(receivers[r].kind)},
        {"area_m2", shown_size(f.area_m2)},
        {"lit_area_m2", f.lit_area_m2},
        {"lit_fraction", f.lit_fraction},
        {"incidence_deg", f.incidence_rad * kRadToDeg},
        {"normal_body", vec(f.normal_body)},
        {"lit_centroid_body_m", vec(f.lit_centroid_m)},
        {"absorbed_w_m2", receivers[r].optical ? nlohmann::json(absorbed_flux_w_m2(f, *receivers[r].optical, flux))
                                               : nlohmann::json(nullptr)},
        {"srp_force_body_N", nullptr},
        {"srp_torque_body_Nm", nullptr},
    };
    if (step && step->body.receivers[r]) {
      j["srp_force_body_N"] = vec(step->body.receivers[r]->force_N);
      j["srp_torque_body_Nm"] = vec(step->body.receivers[r]->torque_Nm);
    }
    // The Earth's light only with earth_radiation, so that other snapshots stay as they were; the
    // absorbed part null without optical properties (the IR also without an emissivity).
    if (scenario.earth_radiation) {
      nlohmann::json earth = bands(f.earth);
      earth["absorbed_albedo_w_m2"] = nullptr;
      earth["absorbed_ir_w_m2"] = nullptr;
      if (receivers[r].optical) {
        const AbsorbedEarthLight a = absorbed_earth_light(f, *receivers[r].optical);
        earth["absorbed_albedo_w_m2"] = a.albedo_w_m2;
        earth["absorbed_ir_w_m2"] = optional_number(a.infrared_w_m2);
      }
      j["earth"] = std::move(earth);
    }
    faces.push_back(std::move(j));
  }
  if (step) {
    srp = {{"pressure_pa", step->pressure_pa},
           {"force_body_N", vec(step->body.total.force_N)},
           {"torque_body_Nm", vec(step->body.total.torque_Nm)},
           {"center_of_mass_m", vec(config.spacecraft.srp->center_of_mass_m)}};
    if (step->inertial) {
      srp["force_gcrf_N"] = vec(step->force_gcrf_N);
      srp["torque_gcrf_Nm"] = vec(step->torque_gcrf_Nm);
      srp["acceleration_gcrf_m_s2"] =
          step->acceleration_gcrf_m_s2 ? vec(*step->acceleration_gcrf_m_s2) : nlohmann::json(nullptr);
    }
    // The Earth radiation pressure, apart from the Sun's total (StepSrp::erp), only with earth_radiation.
    if (scenario.earth_radiation) {
      srp["erp_force_body_N"] = vec(step->erp.total.force_N);
      srp["erp_torque_body_Nm"] = vec(step->erp.total.torque_Nm);
      if (step->inertial) {
        srp["erp_force_gcrf_N"] = vec(step->erp_force_gcrf_N);
        srp["erp_torque_gcrf_Nm"] = vec(step->erp_torque_gcrf_Nm);
      }
    }
    // Only with the model's additions, so a one-bounce snapshot stays as it was.
    const SrpConfig& model = *config.spacecraft.srp;
    if (model.bounces > 1 || model.reemission != Reemission::none) {
      const SrpEnergy& e = step->body.energy;
      srp["bounces"] = model.bounces;
      srp["reemission"] = to_string(model.reemission);
      srp["reemission_force_body_N"] = vec(step->body.reemission.force_N);
      srp["reemission_torque_body_Nm"] = vec(step->body.reemission.torque_Nm);
      srp["energy_w"] = {{"incident", e.incident_w}, {"absorbed", e.absorbed_w}, {"escaped", e.escaped_w},
                         {"reemitted", e.reemitted_w}};
    }
  }
  return faces;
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
  // The Sun's irradiance on each panel's plane and, with an electrical layout, its power (null
  // without); a thermal panel's temperature, with the rule that chose it (panel_power.hpp).
  const std::vector<PanelIllumination>& solved = instant.illumination.panels;
  for (size_t i = 0; i < panels.size() && i < solved.size(); ++i) {
    nlohmann::json& p = panels[i];
    p["irradiance_w_m2"] = panel_irradiance_w_m2(st, solved[i]);
    const bool powered = i < st.power.size() && st.power[i] && i < st.power_ideal.size() && st.power_ideal[i];
    p["power_w"] = powered ? nlohmann::json(st.power[i]->power_w) : nlohmann::json(nullptr);
    p["power_ideal_w"] = powered ? nlohmann::json(st.power_ideal[i]->power_w) : nlohmann::json(nullptr);
    if (i < st.temperature_c.size() && st.temperature_c[i]) {
      p["temperature_c"] = *st.temperature_c[i];
      p["temperature_basis"] = kInstantTemperatureBasis;
    }
  }
  // The Earth's light on each side [W/m^2], only with earth_radiation (other snapshots unchanged).
  if (scenario.earth_radiation) {
    const std::vector<PanelIllumination>& lit = instant.illumination.panels;
    for (size_t i = 0; i < panels.size() && i < lit.size(); ++i) {
      panels[i]["earth_front"] = bands(lit[i].earth_front);
      panels[i]["earth_back"] = bands(lit[i].earth_back);
    }
  }
  if (!instant.illumination.faces.empty()) {
    nlohmann::json srp;
    j["faces"] = faces_to_json(scenario, spacecraft, instant, srp);
    j["srp"] = std::move(srp);
  }
  return j;
}

}  // namespace umbra
