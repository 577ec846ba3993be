#include "internal/attitude_reader.hpp"

#include "internal/file_source.hpp"
#include "umbra/flight/aem.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>

namespace umbra::internal {

namespace {

// The keys of one law, by type; an eclipse switch and a mode add their own.
AttitudeLaw parse_law(const JsonNode& node, const FileResolver& files, std::vector<std::string>& warnings,
                      std::initializer_list<const char*> extra = {}) {
  if (!node.json().is_object()) node.fail("must be an object with a \"type\"");
  AttitudeLaw law;
  law.type = node.at("type").as_choice(kAttitudeTypeNames);
  const auto keys = [&](std::initializer_list<const char*> own) {
    std::vector<const char*> all(own);
    all.insert(all.end(), extra.begin(), extra.end());
    node.expect_object(all);
  };
  if (law.type == AttitudeLaw::Type::history) {
    keys({"type", "file", "text"});
    const FileSource source = parse_ccsds_file(node, files, "AEM");
    const ResolvedFile& file = source.file;
    try {
      law.history = std::make_shared<AemAttitude>(
          file.bytes ? parse_aem(*file.bytes, file.display) : read_aem(file.path), file.display);
    } catch (const InputError& e) {
      fail_in_file(source.key, file.display, e);
    }
  } else if (law.type == AttitudeLaw::Type::nadir) {
    keys({"type"});
  } else if (law.type == AttitudeLaw::Type::inertial) {
    keys({"type", "q_body_gcrf"});
    const JsonNode q = node.at("q_body_gcrf");
    if (!q.json().is_array() || q.size() != 4) q.fail("must be a quaternion [w, x, y, z] (scalar first)");
    const double w = q[0].as_number(), x = q[1].as_number(), y = q[2].as_number(), z = q[3].as_number();
    const double norm = std::sqrt(w * w + x * x + y * y + z * z);
    if (std::fabs(norm - 1.0) > 1e-6) q.fail("must be a unit quaternion (norm is " + std::to_string(norm) + ")");
    law.q_body_gcrf = quaternion_from_wxyz(w, x, y, z);
  } else {
    keys({"type", "axis", "secondary_axis", "secondary"});
    if (node.has("axis")) {
      law.sun_axis_body = parse_unit_axis(node.at("axis"));
    } else {
      // Kept working for old scenarios, but said: the default is rarely the axis meant.
      warnings.push_back(node.path() + ": a \"sun\" attitude without \"axis\" points body +x at the Sun (the " +
                         "default); give \"axis\" (e.g. the panels' normal) to choose");
    }
    if (node.has("secondary_axis")) law.secondary_axis_body = parse_unit_axis(node.at("secondary_axis"));
    if (law.sun_axis_body.cross(law.secondary_axis_body).norm() < 1e-6) {
      (node.has("secondary_axis") ? node.at("secondary_axis") : node).fail("must not be parallel to the Sun axis");
    }
    if (node.has("secondary")) law.secondary = node.at("secondary").as_choice(kAttitudeSecondaryNames);
  }
  return law;
}

bool is_eclipse_switch(const JsonNode& node) {
  return node.json().is_object() && node.has("type") && node.at("type").json() == "eclipse_switch";
}

// `{"type": "eclipse_switch", "sunlit": law, "eclipse": law, "below": f}` as a mode (from_s 0).
AttitudeMode parse_eclipse_switch(const JsonNode& node, const FileResolver& files, std::vector<std::string>& warnings,
                                  std::initializer_list<const char*> extra) {
  std::vector<const char*> keys{"type", "sunlit", "eclipse", "below"};
  keys.insert(keys.end(), extra.begin(), extra.end());
  node.expect_object(keys);
  AttitudeMode mode;
  for (const char* key : {"sunlit", "eclipse"}) {
    const JsonNode law = node.at(key);
    if (is_eclipse_switch(law) || law.has("modes")) law.fail("must be one attitude law (inertial, nadir, sun, aem)");
    (std::string_view(key) == "sunlit" ? mode.law : mode.eclipse_law.emplace()) = parse_law(law, files, warnings);
  }
  if (auto below = node.find("below")) {
    mode.eclipse_below = below->as_positive();
    if (mode.eclipse_below > 1.0) below->fail("must be in (0, 1]: the sunlit fraction under which the eclipse law flies");
  }
  return mode;
}

// A mode's start: seconds since the epoch, or an ISO-8601 UTC time.
double parse_mode_start(const JsonNode& node, const Epoch& epoch) {
  if (node.json().is_string()) {
    try {
      return Epoch::from_iso8601(node.as_string()) - epoch;
    } catch (const std::invalid_argument& e) {
      node.fail(std::string(e.what()) + " (give seconds since the epoch or an ISO-8601 UTC time)");
    }
  }
  return node.as_number();
}

double parse_max_rate(const JsonNode& node) { return node.at("max_rate_deg_s").as_positive() * kDegToRad; }

}  // namespace

AttitudeProfile parse_attitude(const JsonNode& node, const FileResolver& files, const Epoch& epoch,
                               std::vector<std::string>& warnings) {
  if (!node.json().is_object()) node.fail("must be an object with a \"type\" or \"modes\"");
  AttitudeProfile profile;
  if (auto modes = node.find("modes")) {
    node.expect_object({"modes", "max_rate_deg_s"});
    modes->expect_array();
    if (modes->size() == 0) modes->fail("needs at least one mode");
    for (size_t i = 0; i < modes->size(); ++i) {
      const JsonNode entry = (*modes)[i];
      if (!entry.json().is_object()) entry.fail("must be an object with \"from\" and a \"type\"");
      AttitudeMode mode;
      if (is_eclipse_switch(entry))
        mode = parse_eclipse_switch(entry, files, warnings, {"from"});
      else
        mode.law = parse_law(entry, files, warnings, {"from"});
      const JsonNode from = entry.at("from");
      mode.from_s = parse_mode_start(from, epoch);
      if (i == 0 && mode.from_s > 0.0)
        from.fail("the first mode must begin at the epoch (0) or before: nothing says how the body points before it");
      if (i > 0 && !(mode.from_s > profile.modes.back().from_s)) {
        from.fail("must be later than the mode before (" + std::to_string(profile.modes.back().from_s) +
                  " s): modes are in time order");
      }
      profile.modes.push_back(std::move(mode));
    }
  } else if (is_eclipse_switch(node)) {
    profile.modes.push_back(parse_eclipse_switch(node, files, warnings, {"max_rate_deg_s"}));
  } else {
    profile.modes.push_back({0.0, parse_law(node, files, warnings), std::nullopt, 0.5});
  }
  if (node.has("max_rate_deg_s")) profile.max_rate_rad_s = parse_max_rate(node);
  return profile;
}

}  // namespace umbra::internal
