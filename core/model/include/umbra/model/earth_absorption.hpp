#pragma once
// The Earth's light a receiver absorbs (issue 27): its albedo is sunlight, taken with the solar
// absorptance 1 - rs - rd like the Sun's (srp.hpp absorbed_flux_w_m2); its infrared is taken with
// the infrared emissivity (Kirchhoff: absorptance = emissivity in the same band). faces.csv and the
// snapshot print these, so both read them from here.

#include "umbra/model/illumination.hpp"
#include "umbra/model/spacecraft.hpp"

#include <optional>

namespace umbra {

/// Absorbed Earth light per unit of a receiver's area [W/m^2], from FaceIllumination::earth (the
/// mean over the receiving side, the spacecraft's own shadows included).
struct AbsorbedEarthLight {
  double albedo_w_m2 = 0;
  std::optional<double> infrared_w_m2;  ///< none without an emissivity (an invented one would be an invented heat load)
};

inline AbsorbedEarthLight absorbed_earth_light(const FaceIllumination& face, const OpticalProperties& optical) {
  AbsorbedEarthLight out;
  out.albedo_w_m2 = optical.absorbed() * face.earth.solar_w_m2;
  if (optical.emissivity) out.infrared_w_m2 = *optical.emissivity * face.earth.infrared_w_m2;
  return out;
}

}  // namespace umbra
