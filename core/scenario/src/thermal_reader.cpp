#include "internal/thermal_reader.hpp"

namespace umbra::internal {

ThinPlateThermal parse_panel_thermal(const JsonNode& node) {
  node.expect_object({"absorptance_front", "absorptance_back", "emissivity_front", "emissivity_back",
                      "heat_capacity_j_m2_k", "initial_c"});
  ThinPlateThermal t;
  const auto fraction = [&](const char* key, const char* what) {
    const JsonNode k = node.at(key);
    const double v = k.as_number();
    if (v < 0 || v > 1) k.fail(std::string("must be within [0, 1] (") + what + ")");
    return v;
  };
  t.absorptance_front = fraction("absorptance_front", "the share of the sunlight the front absorbs");
  t.absorptance_back = fraction("absorptance_back", "the share of the sunlight the back absorbs");
  t.emissivity_front = fraction("emissivity_front", "the front's infrared emissivity");
  t.emissivity_back = fraction("emissivity_back", "the back's infrared emissivity");
  if (!(t.emissivity_front + t.emissivity_back > 0)) {
    node.at("emissivity_back").fail("emissivity_front + emissivity_back must be > 0: the plate could not radiate its heat away");
  }
  t.heat_capacity_j_m2_k = node.at("heat_capacity_j_m2_k").as_positive();
  const JsonNode initial = node.at("initial_c");
  const double c = initial.as_number();
  if (!(c > -kZeroCelsius_K) || c > 5000) initial.fail("must be above -273.15 C and at most 5000 C");
  t.initial_temperature_k = c + kZeroCelsius_K;
  return t;
}

}  // namespace umbra::internal
