#pragma once
// The JSON form of a solver step, as printed by `umbra snapshot`.

#include "umbra/model/illumination.hpp"

#include <nlohmann/json_fwd.hpp>

namespace umbra {

/// {"sun_body": [...], "sunlit_fraction": f, "panels": [{name, area_m2, shadow_area_m2, lit_area_m2,
/// lit_fraction, incidence_deg, cells, [cell_lit_fraction]}]}; cell values only when `with_cells`.
nlohmann::json illumination_to_json(const Illumination& result, bool with_cells);

}  // namespace umbra
