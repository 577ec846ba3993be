#pragma once
// The JSON form of a solver step, as printed by `umbra snapshot` and returned by the service.

#include "umbra/model/illumination.hpp"
#include "umbra/scenario/run.hpp"

#include <nlohmann/json_fwd.hpp>

namespace umbra {

/// {"sun_body": [...], "sunlit_fraction": f, "panels": [{name, area_m2, shadow_area_m2, lit_area_m2,
/// lit_fraction, incidence_deg, cells, [cell_lit_fraction]}]}; cell values only when `with_cells`.
nlohmann::json illumination_to_json(const Illumination& result, bool with_cells);

/// Every receiver of an instant solved with faces: [{name, kind, area_m2, lit_area_m2, lit_fraction,
/// incidence_deg, normal_body, lit_centroid_body_m, absorbed_w_m2, srp_force_body_N,
/// srp_torque_body_Nm}] (absorbed flux null without optical properties, SRP null without `srp`), and
/// in `srp` the spacecraft's total (null without an `srp` block). With earth_radiation each receiver
/// also has `earth` {albedo_w_m2, ir_w_m2, absorbed_albedo_w_m2, absorbed_ir_w_m2} and `srp` the
/// Earth radiation pressure (erp_force_body_N, erp_torque_body_Nm, and in GCRF for a moving Sun).
nlohmann::json faces_to_json(const Scenario& scenario, size_t spacecraft, const Instant& instant, nlohmann::json& srp);

/// What `umbra snapshot` prints (and the service's snapshot process returns): illumination_to_json
/// plus scenario, spacecraft, method, time_utc, sun_gcrf and sc_gcrf_m (not for a fixed Sun, which
/// has no time), each panel's hinge_deg, irradiance_w_m2 (panel_irradiance_w_m2), power_w and
/// power_ideal_w (null without an electrical layout), with a "thermal" key temperature_c and
/// temperature_basis ("equilibrium": evaluate_instant_power), with earth_radiation earth_front and
/// earth_back ({albedo_w_m2, ir_w_m2}), and with faces solved `faces` and `srp` (faces_to_json).
nlohmann::json snapshot_to_json(const Scenario& scenario, size_t spacecraft, const Instant& instant, bool with_cells);

}  // namespace umbra
