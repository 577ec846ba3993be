#include "internal/optical_reader.hpp"

#include "umbra/model/limits.hpp"
#include "umbra/model/receiver.hpp"
#include "umbra/model/srp.hpp"

#include <algorithm>
#include <string>

namespace umbra::internal {

OpticalProperties parse_optical(const JsonNode& node) {
  if (!node.json().is_object()) node.fail("must be an object {\"specular\": rs, \"diffuse\": rd}");
  node.expect_object({"specular", "diffuse", "emissivity"});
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
  if (auto e = node.find("emissivity")) {
    const double v = e->as_number();
    if (v < 0.0 || v > 1.0) e->fail("must be within [0, 1] (the infrared emissivity)");
    o.emissivity = v;
  }
  return o;
}

namespace {

// The SRP model's keys (issue 29): "bounces": N (1 ... Limits::kMaxSrpBounces, default 1: the
// direct light alone) and "reemission": "none" | "instant". Instant re-emission divides a panel's
// re-emitted heat between its sides by their emissivities, so both of every panel's sides need one.
// `panel_keys[i]` names where panel i was given.
void parse_srp_model(const JsonNode& node, const std::vector<std::string>& panel_keys, const Spacecraft& spacecraft,
                     SrpConfig& srp) {
  if (auto b = node.find("bounces")) {
    const long long bounces = b->as_integer();
    srp.bounces = static_cast<int>(std::clamp<long long>(bounces, 0, Limits::kMaxSrpBounces + 1));
    if (bounces < 1 || bounces > Limits::kMaxSrpBounces) {
      b->fail("must be 1 ... " + std::to_string(Limits::kMaxSrpBounces) +
              " (1: the direct light alone; N: its reflections followed onto other surfaces N - 1 times)");
    }
  }
  if (auto r = node.find("reemission")) {
    srp.reemission = *parse_reemission(r->as_choice({"none", "instant"}));
  }
  if (srp.reemission != Reemission::instant) return;
  for (size_t i = 0; i < spacecraft.panels.size(); ++i) {
    const Panel& p = spacecraft.panels[i];
    const std::string& panels_key = panel_keys[i];
    const bool front = p.optical && p.optical->emissivity;
    const bool back = p.optical_back && p.optical_back->emissivity;
    if (!front || !back) {
      node.at("reemission").fail("\"instant\" needs \"emissivity\" in \"optical\" and \"optical_back\" of every panel (the "
                                 "re-emitted heat divides between its sides by them); panel '" +
                                 p.name + "' (" + panels_key + ") has none in " + (front ? "optical_back" : "optical"));
    }
    if (!(*p.optical->emissivity + *p.optical_back->emissivity > 0.0)) {
      node.at("reemission").fail("\"instant\" needs a positive emissivity on one side of panel '" + p.name + "' (" +
                                 panels_key + "): with none the plate could not radiate");
    }
  }
}

}  // namespace

SrpConfig parse_srp(const JsonNode& node, const std::string& prefix, const Spacecraft& spacecraft,
                    const std::vector<std::string>& panel_keys, std::vector<std::string>& warnings) {
  if (!node.json().is_object()) node.fail("must be an object {\"center_of_mass_m\": [x, y, z], \"mass_kg\": m}");
  node.expect_object({"center_of_mass_m", "mass_kg", "bounces", "reemission"});
  SrpConfig srp;
  srp.center_of_mass_m = node.at("center_of_mass_m").as_vec3();
  if (auto mass = node.find("mass_kg")) srp.mass_kg = mass->as_positive();
  const std::string body_key = prefix + "body";
  for (size_t i = 0; i < spacecraft.parts.size(); ++i) {
    if (!spacecraft.parts[i].optical) {
      node.fail("needs \"optical\" on every surface that receives light; body part '" + spacecraft.parts[i].label +
                "' (" + body_key + ") has none");
    }
  }
  std::vector<std::string> keys = panel_keys;  // where each panel was given
  keys.resize(spacecraft.panels.size(), prefix + "panels");
  for (size_t i = 0; i < spacecraft.panels.size(); ++i) {
    const Panel& p = spacecraft.panels[i];
    if (!p.optical || !p.optical_back) {
      const std::string& key = keys[i];
      node.fail("needs \"optical\" and \"optical_back\" on every panel (both sides receive light); panel '" +
                p.name + "' (" + key + ") lacks " + (p.optical ? "optical_back" : "optical"));
    }
  }
  parse_srp_model(node, keys, spacecraft, srp);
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
