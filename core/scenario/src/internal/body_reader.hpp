#pragma once
// The scenario's `body` entries: a box, triangles given inline, or a mesh file (or its bytes) whose
// parts matching "panels_from_mesh" become panels.

#include "internal/json_reader.hpp"
#include "umbra/flight/attitude.hpp"
#include "umbra/flight/power.hpp"
#include "umbra/model/spacecraft.hpp"
#include "umbra/scenario/scenario.hpp"

#include <optional>
#include <string>
#include <vector>

namespace umbra::internal {

/// A panel that a mesh file's "panels_from_mesh" entry made, with what the entry gave it.
struct MeshPanel {
  Panel panel;         ///< with the entry's "optical" and "optical_back"
  std::string key;     ///< the entry: "body[0].panels_from_mesh" or "body[0].panels_from_mesh[1]"
  std::string origin;  ///< "panel 'wing_left' of craft.gltf", for messages
  Steering steering;   ///< the entry's "steering"; fixed (body-mounted) without
  std::optional<PanelElectrical> electrical;  ///< the entry's "electrical"
};

/// body[index]. The panels of a mesh file's "panels_from_mesh" are appended to `mesh_panels`; a
/// file of panels only leaves a part with an empty mesh, which the caller drops.
BodyPart parse_body_part(const JsonNode& node, size_t index, const FileResolver& files,
                         std::vector<std::string>& warnings, std::vector<MeshPanel>& mesh_panels);

}  // namespace umbra::internal
