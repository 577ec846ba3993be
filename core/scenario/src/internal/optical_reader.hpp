#pragma once
// Optical properties of the surfaces ("optical", "optical_back") and the spacecraft's "srp" key,
// which needs them on every surface that receives light.

#include "internal/json_reader.hpp"
#include "umbra/model/spacecraft.hpp"

#include <string>
#include <vector>

namespace umbra::internal {

/// "optical": {"specular": rs, "diffuse": rd, "emissivity": e}: the fractions of the light reflected each way; the
/// rest, 1 - rs - rd, is absorbed, so neither may be negative and they may not add up past 1.
OpticalProperties parse_optical(const JsonNode& node);

/// "srp": {"center_of_mass_m": [x, y, z], "mass_kg": m, "bounces": N, "reemission": "none"}. SRP is the sum over every surface that
/// receives light, so each of them needs its optical properties: a surface left without would add
/// an invented force (or none), and the total would be wrong without a word. `panel_keys` names
/// where each panel was given ("panels[0]", "body[0].panels_from_mesh (panel 'w' of craft.gltf)").
SrpConfig parse_srp(const JsonNode& node, const std::string& prefix, const Spacecraft& spacecraft,
                    const std::vector<std::string>& panel_keys, std::vector<std::string>& warnings);

}  // namespace umbra::internal
