// Mesh files through Assimp (Debian's libassimp-dev): one well-kept reader for STL, glTF 2.0, OBJ,
// PLY and the rest, instead of one hand-written parser per format. Linked PRIVATE into scenario: no
// Assimp type appears in a public header.
#include "umbra/model/error.hpp"
#include "umbra/model/limits.hpp"
#include "umbra/scenario/mesh_import.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <unordered_map>

namespace umbra {

namespace {

// Vertices closer than this fraction of the part's bounding-box diagonal are one vertex. CAD exports
// often write triangle soups (every triangle its own three vertices), and their per-face transforms
// leave the copies of one corner a rounding apart, so that Assimp's exact join leaves no edge
// shared and the projection solver cannot find contour edges. Assimp keeps 32-bit floats (6e-8 of
// a coordinate); 1e-6 of the diagonal is well above that and far below any real feature (10 um on
// a 10 m spacecraft).
constexpr double kWeldTolRel = 1e-6;

// Moves every vertex within the tolerance of an earlier one onto it, so that the exact welding of
// TriangleMesh joins them (a face that collapses is then dropped as zero-area). Grid hashing with
// cells of the tolerance: a neighbour within it lies in one of the 27 cells around.
void weld_near_vertices(std::vector<Vec3>& vertices) {
  if (vertices.size() < 2) return;
  Eigen::AlignedBox3d box;
  for (const Vec3& p : vertices) box.extend(p);
  const double tol = kWeldTolRel * box.diagonal().norm();
  if (!(tol > 0.0)) return;
  auto cell_of = [&](const Vec3& p) {
    return Eigen::Vector3<std::int64_t>(static_cast<std::int64_t>(std::floor((p.x() - box.min().x()) / tol)),
                                        static_cast<std::int64_t>(std::floor((p.y() - box.min().y()) / tol)),
                                        static_cast<std::int64_t>(std::floor((p.z() - box.min().z()) / tol)));
  };
  auto key = [](std::int64_t x, std::int64_t y, std::int64_t z) {
    return (static_cast<std::uint64_t>(x) * 73856093u) ^ (static_cast<std::uint64_t>(y) * 19349663u) ^
           (static_cast<std::uint64_t>(z) * 83492791u);
  };
  std::unordered_multimap<std::uint64_t, int> representatives;
  representatives.reserve(vertices.size());
  for (size_t i = 0; i < vertices.size(); ++i) {
    const Eigen::Vector3<std::int64_t> c = cell_of(vertices[i]);
    int found = -1;
    for (int dz = -1; dz <= 1 && found < 0; ++dz) {
      for (int dy = -1; dy <= 1 && found < 0; ++dy) {
        for (int dx = -1; dx <= 1 && found < 0; ++dx) {
          const auto range = representatives.equal_range(key(c.x() + dx, c.y() + dy, c.z() + dz));
          for (auto it = range.first; it != range.second; ++it) {
            if ((vertices[it->second] - vertices[i]).norm() <= tol) {
              found = it->second;
              break;
            }
          }
        }
      }
    }
    if (found >= 0) {
      vertices[i] = vertices[found];
    } else {
      representatives.emplace(key(c.x(), c.y(), c.z()), static_cast<int>(i));
    }
  }
}

// Walks the node tree depth first, accumulating node transforms (parent * child: Assimp matrices
// act on column vectors, like Eigen's), and emits one part per node that holds meshes.
void collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, double scale, const std::string& file,
             std::vector<NamedPart>& out) {
  const aiMatrix4x4 world = parent * node.mTransformation;
  if (node.mNumMeshes > 0) {
    std::vector<Vec3> vertices;
    std::vector<TriangleMesh::Face> faces;
    std::string name = node.mName.C_Str();
    for (unsigned k = 0; k < node.mNumMeshes; ++k) {
      const aiMesh& m = *scene.mMeshes[node.mMeshes[k]];
      if (name.empty()) name = m.mName.C_Str();
      const int base = static_cast<int>(vertices.size());
      for (unsigned i = 0; i < m.mNumVertices; ++i) {
        const aiVector3D p = world * m.mVertices[i];
        const Vec3 q = scale * Vec3(p.x, p.y, p.z);
        if (!q.allFinite()) throw InputError(file, "node '" + name + "'", "vertex coordinates must be finite numbers");
        vertices.push_back(q);
      }
      for (unsigned f = 0; f < m.mNumFaces; ++f) {
        const aiFace& face = m.mFaces[f];
        if (face.mNumIndices != 3) continue;  // points and lines (kept if SortByPType could not split them)
        TriangleMesh::Face tri{};
        for (int j = 0; j < 3; ++j) {
          if (face.mIndices[j] >= m.mNumVertices)
            throw InputError(file, "node '" + name + "'", "face refers to a vertex that does not exist");
          tri[j] = base + static_cast<int>(face.mIndices[j]);
        }
        faces.push_back(tri);
      }
    }
    weld_near_vertices(vertices);
    if (!faces.empty()) out.push_back({name, TriangleMesh::from_triangles(std::move(vertices), faces)});
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) collect(scene, *node.mChildren[c], world, scale, file, out);
}

// "OBJ", "STL", "GLTF", ...: the format as the user named it, for messages ("unreadable OBJ: ...").
std::string format_of(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  for (char& c : ext) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return ext.empty() ? std::string("mesh") : ext;
}

// The scene's parts, or an InputError naming the input: shared by the file and memory readers.
std::vector<NamedPart> parts_of(const aiScene* scene, const Assimp::Importer& importer, const std::string& name,
                                const std::string& unreadable, double scale) {
  if (scene == nullptr) {
    std::string why = importer.GetErrorString();
    if (why.empty()) why = "unknown format";
    throw InputError(name, "", unreadable + why);
  }
  if (scene->mRootNode == nullptr || scene->mNumMeshes == 0)
    throw InputError(name, "", unreadable + "the file holds no mesh");
  std::vector<NamedPart> parts;
  collect(*scene, *scene->mRootNode, aiMatrix4x4(), scale, name, parts);
  if (parts.empty()) throw InputError(name, "", unreadable + "the file holds no triangles");
  return parts;
}

constexpr unsigned kImportFlags =
    aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType | aiProcess_ValidateDataStructure;

void check_scale(const std::string& name, double scale) {
  if (!(scale > 0) || !std::isfinite(scale)) throw InputError(name, "", "scale must be a positive number");
}

// Debian's Assimp 5.2.5 loops without end on a PLY whose header never ends (fuzz_mesh found a
// 254-byte one), so a PLY must show its end_header line before Assimp sees it.
void check_ply_header(std::string_view bytes, const std::string& name) {
  const std::string_view head = bytes.substr(0, 1 << 16);
  if (head.find("\nend_header") == std::string_view::npos) {
    throw InputError(name, "", "unreadable PLY: no end_header line in its first 64 KiB");
  }
}

void configure(Assimp::Importer& importer) {
  // Drop points and lines entirely: they have no area and cast no shadow.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
}

}  // namespace

std::vector<NamedPart> load_mesh_parts(const std::filesystem::path& file, double scale) {
  const std::string name = file.string();
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw InputError(name, "", "is a folder, not a mesh file");
  if (!std::filesystem::is_regular_file(file, ec)) throw InputError(name, "", "no such mesh file");
  check_scale(name, scale);
  // The stated file-size limit, for every caller (Assimp reads the whole file into memory).
  const auto bytes = std::filesystem::file_size(file, ec);
  if (ec) throw InputError(name, "", "cannot read mesh file");
  if (bytes > Limits::kMaxFileBytes) throw InputError(name, "", "mesh file is larger than the limit of 1 GiB");
  if (format_of(file) == "PLY") {
    std::ifstream in(file, std::ios::binary);
    std::string head(1 << 16, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<size_t>(in.gcount()));
    check_ply_header(head, name);
  }
  Assimp::Importer importer;
  configure(importer);
  const aiScene* scene = importer.ReadFile(name, kImportFlags);
  return parts_of(scene, importer, name, "unreadable " + format_of(file) + ": ", scale);
}

std::vector<NamedPart> load_mesh_parts_from_memory(std::string_view bytes, std::string_view format,
                                                   const std::string& name, double scale) {
  check_scale(name, scale);
  if (bytes.empty()) throw InputError(name, "", "the mesh data is empty");
  if (bytes.size() > Limits::kMaxFileBytes) throw InputError(name, "", "mesh data is larger than the limit of 1 GiB");
  const std::string hint(format);
  std::string lower = hint;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == "ply") check_ply_header(bytes, name);
  Assimp::Importer importer;
  configure(importer);
  const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), kImportFlags, hint.c_str());
  return parts_of(scene, importer, name, "unreadable " + format_of(std::filesystem::path("x." + hint)) + ": ", scale);
}

TriangleMesh load_mesh(const std::filesystem::path& file, double scale) {
  std::vector<NamedPart> parts = load_mesh_parts(file, scale);
  TriangleMesh merged = std::move(parts.front().mesh);
  for (size_t i = 1; i < parts.size(); ++i) merged.append(parts[i].mesh);
  return merged;
}

}  // namespace umbra
