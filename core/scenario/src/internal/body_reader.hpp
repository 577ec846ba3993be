#pragma once
// The scenario's `body` entries: a box, triangles given inline, or a mesh file (or its bytes) whose
// parts matching "panels_from_mesh" become panels.

#include "internal/json_reader.hpp"
#include "umbra/model/spacecraft.hpp"
#include "umbra/scenario/scenario.hpp"

#include <string>
#include <vector>

namespace umbra::internal {

/// body[index]. The panels of a mesh file's "panels_from_mesh" are appended to `mesh_panels`; a
/// file of panels only leaves a part with an empty mesh, which the caller drops.
BodyPart parse_body_part(const JsonNode& node, size_t index, const FileResolver& files,
                         std::vector<std::string>& warnings, std::vector<Panel>& mesh_panels);

}  // namespace umbra::internal
