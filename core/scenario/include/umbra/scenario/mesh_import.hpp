#pragma once
// Mesh files through Assimp: STL (ASCII and binary), glTF 2.0 (.gltf / .glb), OBJ, PLY, 3MF, FBX,
// COLLADA and the rest, from a file or from bytes in memory (a mesh sent inline to the service).

#include "umbra/model/mesh.hpp"

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace umbra {

/// One named part of a mesh file: a node of its scene graph (a glTF node, an OBJ object or group,
/// an STL solid, ...) with all of that node's meshes, in the file's root frame.
struct NamedPart {
  std::string name;  ///< the node's name, or its first mesh's when the node has none (may be empty)
  TriangleMesh mesh;
};

/// Reads any format Assimp reads, triangulated, with identical vertices joined and every node's
/// transform applied (so a part placed by its glTF node lands where the CAD tool showed it), then
/// scaled by `scale` (0.001 for a model in millimetres). Points and lines are dropped: they cast no
/// shadow. Throws InputError naming the file.
std::vector<NamedPart> load_mesh_parts(const std::filesystem::path& file, double scale = 1.0);
/// load_mesh_parts() merged into one mesh.
TriangleMesh load_mesh(const std::filesystem::path& file, double scale = 1.0);

/// The same from bytes in memory. `format` is the file extension Assimp should assume ("glb",
/// "gltf", "stl", "obj", "ply"; a .gltf with external buffers cannot be read this way); `name`
/// names the input in messages.
std::vector<NamedPart> load_mesh_parts_from_memory(std::string_view bytes, std::string_view format,
                                                   const std::string& name, double scale = 1.0);

}  // namespace umbra
