#include "internal/attitude_reader.hpp"

#include "internal/file_source.hpp"
#include "umbra/flight/aem.hpp"

#include <cmath>
#include <memory>

namespace umbra::internal {

AttitudeLaw parse_attitude(const JsonNode& node, const FileResolver& files) {
  if (!node.json().is_object()) node.fail("must be an object with a \"type\"");
  AttitudeLaw law;
  law.type = node.at("type").as_choice(kAttitudeTypeNames);
  if (law.type == AttitudeLaw::Type::history) {
    const FileSource source = parse_ccsds_file(node, files, "AEM");
    const ResolvedFile& file = source.file;
    try {
      law.history = std::make_shared<AemAttitude>(
          file.bytes ? parse_aem(*file.bytes, file.display) : read_aem(file.path), file.display);
    } catch (const InputError& e) {
      fail_in_file(source.key, file.display, e);
    }
  } else if (law.type == AttitudeLaw::Type::nadir) {
    node.expect_object({"type"});
  } else if (law.type == AttitudeLaw::Type::inertial) {
    node.expect_object({"type", "q_body_gcrf"});
    const JsonNode q = node.at("q_body_gcrf");
    if (!q.json().is_array() || q.size() != 4) q.fail("must be a quaternion [w, x, y, z] (scalar first)");
    const double w = q[0].as_number(), x = q[1].as_number(), y = q[2].as_number(), z = q[3].as_number();
    const double norm = std::sqrt(w * w + x * x + y * y + z * z);
    if (std::fabs(norm - 1.0) > 1e-6) q.fail("must be a unit quaternion (norm is " + std::to_string(norm) + ")");
    law.q_body_gcrf = quaternion_from_wxyz(w, x, y, z);
  } else {
    node.expect_object({"type", "axis", "secondary_axis", "secondary"});
    if (node.has("axis")) law.sun_axis_body = parse_unit_axis(node.at("axis"));
    if (node.has("secondary_axis")) law.secondary_axis_body = parse_unit_axis(node.at("secondary_axis"));
    if (law.sun_axis_body.cross(law.secondary_axis_body).norm() < 1e-6) {
      (node.has("secondary_axis") ? node.at("secondary_axis") : node).fail("must not be parallel to the Sun axis");
    }
    if (node.has("secondary")) law.secondary = node.at("secondary").as_choice(kAttitudeSecondaryNames);
  }
  return law;
}

}  // namespace umbra::internal
