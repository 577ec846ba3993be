#include "internal/optical_reader.hpp"

#include "umbra/model/receiver.hpp"

namespace umbra::internal {

OpticalProperties parse_optical(const JsonNode& node) {
  if (!node.json().is_object()) node.fail("must be an object {\"specular\": rs, \"diffuse\": rd}");
  node.expect_object({"specular", "diffuse"});
  OpticalProperties o;
  for (const char* key : {"specular", "diffuse"}) {
    const JsonNode k = node.at(key);
    const double v = k.as_number();
    if (v < 0.0 || v > 1.0) k.fail("must be within [0, 1] (a fraction of the incoming light)");
    (std::string_view(key) == "specular" ? o.specular : o.diffuse) = v;
  }
  if (o.specular + o.diffuse > 1.0 + 1e-12) {
    node.fail("specular + diffuse = " + std::to_string(o.specular + o.diffuse) +
              " exceeds 1: more light would leave the surface than reaches it");
  }
  return o;
}

SrpConfig parse_srp(const JsonNode& node, const std::string& prefix, const Spacecraft& spacecraft,
                    std::vector<std::string>& warnings) {
  if (!node.json().is_object()) node.fail("must be an object {\"center_of_mass_m\": [x, y, z], \"mass_kg\": m}");
  node.expect_object({"center_of_mass_m", "mass_kg"});
  SrpConfig srp;
  srp.center_of_mass_m = node.at("center_of_mass_m").as_vec3();
  if (auto mass = node.find("mass_kg")) srp.mass_kg = mass->as_positive();
  const std::string body_key = prefix + "body";
  const std::string panels_key = prefix + "panels";
  for (size_t i = 0; i < spacecraft.parts.size(); ++i) {
    if (!spacecraft.parts[i].optical) {
      node.fail("needs \"optical\" on every surface that receives light; body part '" + spacecraft.parts[i].label +
                "' (" + body_key + ") has none");
    }
  }
  for (const Panel& p : spacecraft.panels) {
    if (!p.optical || !p.optical_back) {
      node.fail("needs \"optical\" and \"optical_back\" on every panel (both sides receive light); panel '" +
                p.name + "' (" + panels_key + ") lacks " + (p.optical ? "optical_back" : "optical"));
    }
  }
  std::vector<std::string> skipped;
  make_receivers(spacecraft, kMaxFaceGroupsPerPart, &skipped);
  for (const std::string& label : skipped) {
    warnings.push_back(node.path() + ": body part '" + label + "' has more than " +
                       std::to_string(kMaxFaceGroupsPerPart) +
                       " face orientations (a curved surface): it casts shadows but is no receiver, so its own "
                       "SRP is not counted");
  }
  return srp;
}

}  // namespace umbra::internal
