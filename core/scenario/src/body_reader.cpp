#include "internal/body_reader.hpp"

#include "internal/electrical_reader.hpp"
#include "internal/file_source.hpp"
#include "internal/optical_reader.hpp"
#include "internal/panel_fit.hpp"
#include "internal/panel_reader.hpp"
#include "umbra/model/limits.hpp"
#include "umbra/scenario/mesh_import.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <system_error>

namespace umbra::internal {

namespace {

// What to say when a mesh (or a panel from it) is too large: most likely a file in millimetres.
std::string mesh_scale_hint(const JsonNode& mesh) {
  if (mesh.has("scale")) {
    return "with \"scale\": " + std::to_string(mesh.at("scale").as_positive()) +
           "; \"scale\" multiplies the file's coordinates into metres (0.001 for a file in millimetres)";
  }
  return "is the file in millimetres? Then set \"scale\": 0.001";
}

Mat3 parse_rotation(const JsonNode& node) {
  node.expect_object({"axis", "angle_deg"});
  const Vec3 axis = node.at("axis").as_nonzero_vec3();
  const double angle = node.at("angle_deg").as_number() * kDegToRad;
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

std::string mesh_format(const ResolvedFile& r) {
  if (!r.format.empty()) return r.format;
  std::string ext = std::filesystem::path(r.display).extension().string();
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  return ext;
}

TriangleMesh parse_triangles(const JsonNode& node) {
  const JsonNode verts = node.at("vertices_m");
  verts.expect_array();
  if (verts.size() < 3) verts.fail("needs at least three vertices");
  const JsonNode faces = node.at("faces");
  faces.expect_array();
  if (faces.size() < 1) faces.fail("needs at least one face");
  if (static_cast<long long>(faces.size()) > Limits::kMaxTriangles) {
    faces.fail("more than " + std::to_string(Limits::kMaxTriangles) + " triangles");
  }
  std::vector<Vec3> vertices;
  vertices.reserve(verts.size());
  for (size_t i = 0; i < verts.size(); ++i) vertices.push_back(verts[i].as_vec3());
  std::vector<TriangleMesh::Face> tris;
  tris.reserve(faces.size());
  const long long nv = static_cast<long long>(vertices.size());
  for (size_t f = 0; f < faces.size(); ++f) {
    const JsonNode face = faces[f];
    if (!face.json().is_array() || face.size() != 3) face.fail("must be an array of three vertex indices");
    TriangleMesh::Face tri{};
    for (size_t k = 0; k < 3; ++k) {
      const JsonNode index = face[k];
      long long i = 0;
      try {
        i = index.as_integer();
      } catch (const InputError&) {
        index.fail("must be a vertex index (an integer)");
      }
      if (i < 0 || i >= nv) {
        index.fail("vertex index " + std::to_string(i) + " is out of range (0.." + std::to_string(nv - 1) + ")");
      }
      tri[k] = static_cast<int>(i);
    }
    tris.push_back(tri);
  }
  return TriangleMesh::from_triangles(std::move(vertices), tris);
}

// A mesh file's panels and body: "panels_from_mesh" turns the parts (scene nodes) whose names match
// a glob into panels, each its best-fit rectangle; everything else is body.
struct MeshFileParts {
  TriangleMesh body;
  std::vector<MeshPanel> panels;
};

// What a "panels_from_mesh" entry gives each panel it matches, read against that panel (its cells
// for the strings, its normal for the steering). An error names the entry's key and the panel
// ("body[0].panels_from_mesh[1].electrical.strings (panel 'wing_left' of craft.gltf): ..."), since
// one entry serves every panel its glob matches.
MeshPanel mesh_panel(const JsonNode& entry, Panel p, const std::string& file_name) {
  MeshPanel out;
  out.key = entry.path();
  out.origin = "panel '" + p.name + "' of " + file_name;
  try {
    if (auto optical = entry.find("optical")) p.optical = parse_optical(*optical);
    if (auto optical = entry.find("optical_back")) p.optical_back = parse_optical(*optical);
    if (auto steering = entry.find("steering")) out.steering = parse_steering(*steering, p);
    if (auto electrical = entry.find("electrical")) out.electrical = parse_panel_electrical(*electrical, p);
  } catch (const InputError& e) {
    throw InputError(e.file(), e.location() + " (" + out.origin + ")", e.message());
  }
  out.panel = std::move(p);
  return out;
}

MeshFileParts parse_mesh_file(const JsonNode& node, const FileResolver& files, std::vector<std::string>& warnings) {
  const double scale = node.has("scale") ? node.at("scale").as_positive() : 1.0;
  const Vec3 offset = node.has("offset_m") ? node.at("offset_m").as_vec3() : Vec3::Zero();
  // Scale, then rotate about the file's origin, then move: p_body = R (scale p_file) + offset.
  const Mat3 rotation = node.has("rotation") ? parse_rotation(node.at("rotation")) : Mat3::Identity();
  const FileSource source = file_source(node, files, "mesh");
  const JsonNode& file = source.key;
  const ResolvedFile& resolved = source.file;
  const std::filesystem::path path = resolved.bytes ? std::filesystem::path(resolved.display) : resolved.path;
  std::vector<NamedPart> parts;
  if (resolved.bytes) {
    try {
      parts = load_mesh_parts_from_memory(*resolved.bytes, mesh_format(resolved), resolved.display, scale);
    } catch (const InputError& e) {
      file.fail(resolved.display + ": " + e.message());
    }
  } else {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) file.fail("'" + display_path(path) + "' is a folder, not a mesh file");
    if (!std::filesystem::is_regular_file(path, ec)) file.fail("mesh file '" + display_path(path) + "' not found");
    const auto bytes = std::filesystem::file_size(path, ec);
    if (ec) file.fail("cannot read mesh file '" + display_path(path) + "'");
    if (bytes > Limits::kMaxFileBytes) {
      file.fail("mesh file '" + display_path(path) + "' is larger than the limit of " +
                std::to_string(Limits::kMaxFileBytes >> 20) + " MiB");
    }
    try {
      parts = load_mesh_parts(path, scale);  // Assimp: STL, glTF, OBJ, PLY, ...
    } catch (const InputError& e) {
      // Keep the scenario's key path first so the user sees which entry pulled the file in.
      std::string detail = display_path(path);
      if (!e.location().empty()) detail += ": " + e.location();
      file.fail(detail + ": " + e.message());
    }
  }
  long long faces = 0;
  for (const NamedPart& part : parts) faces += static_cast<long long>(part.mesh.faces().size());
  if (faces > Limits::kMaxTriangles) {
    file.fail("mesh has more than " + std::to_string(Limits::kMaxTriangles) + " triangles");
  }
  const bool moved = offset != Vec3::Zero() || rotation != Mat3::Identity();
  const auto place = [&](const TriangleMesh& mesh) {
    if (!moved) return mesh;
    std::vector<Vec3> v = mesh.vertices();
    for (Vec3& p : v) p = rotation * p + offset;
    return TriangleMesh::from_triangles(std::move(v), mesh.faces());
  };

  // "panels_from_mesh": one entry (an object) or several (an array), each a glob and what its
  // panels get: cells, and as a `panels` entry would, optics, steering and an electrical layout.
  std::vector<JsonNode> entries;
  if (const std::optional<JsonNode> pfm = node.find("panels_from_mesh")) {
    if (pfm->json().is_array()) {
      if (pfm->size() == 0) pfm->fail("needs at least one entry {\"match\": glob, ...}");
      for (size_t k = 0; k < pfm->size(); ++k) entries.push_back((*pfm)[k]);
    } else {
      entries.push_back(*pfm);
    }
  }
  std::vector<std::string> patterns;
  for (const JsonNode& entry : entries) {
    entry.expect_object({"match", "cells", "cells_per_m", "steering", "electrical", "optical", "optical_back"});
    patterns.push_back(entry.at("match").as_string());
    if (patterns.back().empty()) entry.at("match").fail("must be a glob such as \"panel*\"");
  }
  const std::string file_name = resolved.bytes ? resolved.display : display_path(path);
  const std::string short_name = std::filesystem::path(file_name).filename().string();  // for per-panel messages
  MeshFileParts out;
  std::set<std::string> taken;
  std::string all_names;
  std::vector<int> matched(entries.size(), 0);
  for (size_t i = 0; i < parts.size(); ++i) {
    const NamedPart& part = parts[i];
    all_names += (all_names.empty() ? "'" : ", '") + part.name + "'";
    const TriangleMesh placed = place(part.mesh);
    std::optional<size_t> which;
    for (size_t k = 0; k < entries.size(); ++k) {
      if (fnmatch(patterns[k].c_str(), part.name.c_str(), 0) != 0) continue;
      if (which) {
        entries[k].at("match").fail("node '" + part.name + "' matches " + entries[*which].path() +
                                    " too: a node may become one panel only");
      }
      which = k;
    }
    if (!which) {
      out.body.append(placed);
      continue;
    }
    ++matched[*which];
    if (placed.empty()) continue;
    const JsonNode& pfm = entries[*which];
    const internal::PanelFit fit = internal::fit_panel_rectangle(placed);
    Panel p = fit.panel;
    std::string base = sanitized_panel_name(part.name, out.panels.size());
    p.name = base;
    for (int k = 2; !taken.insert(p.name).second; ++k) p.name = base + "_" + std::to_string(k);
    if (p.name != part.name)
      warnings.push_back(pfm.path() + ": node '" + part.name + "' becomes panel '" + p.name + "'");
    const double size = std::max({p.length_m, p.width_m, p.origin_m.cwiseAbs().maxCoeff()});
    if (p.length_m < 1e-9 * size || p.width_m < 1e-9 * size)
      pfm.fail("node '" + part.name + "' has no extent in two directions: not a panel");
    set_mesh_panel_cells(node, pfm, p);
    warn_if_large(std::max(p.length_m, p.width_m), pfm.path() + " (panel '" + p.name + "')", mesh_scale_hint(node),
                  warnings);
    const auto mm = [](double m) { return std::to_string(std::lround(m * 1e6) / 1e3) + " mm"; };
    if (!fit.planar) {
      warnings.push_back(pfm.path() + ": node '" + part.name + "' is not planar: vertices up to " +
                         mm(fit.planarity_m) + " from its best-fit plane; the panel is that plane's rectangle");
    }
    if (!fit.rectangular) {
      warnings.push_back(pfm.path() + ": node '" + part.name + "' is not a rectangle: its triangles cover " +
                         std::to_string(std::lround(fit.fill_ratio * 100)) + " % of the best-fit " +
                         std::to_string(p.length_m) + " x " + std::to_string(p.width_m) +
                         " m rectangle that becomes the panel");
    }
    if (!fit.winding_decides) {
      warnings.push_back(pfm.path() + ": node '" + part.name +
                         "' faces both ways (closed or two-sided): lit side taken along +" +
                         "normal with a positive largest component; give it one-sided faces to choose");
    }
    out.panels.push_back(mesh_panel(pfm, std::move(p), short_name));
  }
  for (size_t k = 0; k < entries.size(); ++k) {
    if (matched[k] == 0)
      entries[k].at("match").fail("matches no node of '" + file_name + "' (it has " + all_names + ")");
  }
  return out;
}

}  // namespace

BodyPart parse_body_part(const JsonNode& node, size_t index, const FileResolver& files,
                         std::vector<std::string>& warnings, std::vector<MeshPanel>& mesh_panels) {
  if (!node.json().is_object()) node.fail("must be an object with a \"type\"");
  const std::string type = node.at("type").as_choice({"box", "triangles", "mesh"});
  BodyPart part;
  if (type == "box") {
    node.expect_object({"type", "name", "size_m", "center_m", "rotation", "two_sided", "optical"});
    const Vec3 size = node.at("size_m").as_positive_vec3();
    const Vec3 center = node.has("center_m") ? node.at("center_m").as_vec3() : Vec3::Zero();
    const Mat3 rotation = node.has("rotation") ? parse_rotation(node.at("rotation")) : Mat3::Identity();
    part.mesh = TriangleMesh::box(size, center, rotation);
    if (part.mesh.empty()) node.at("size_m").fail("box is too thin to have any area at double precision");
  } else if (type == "triangles") {
    node.expect_object({"type", "name", "vertices_m", "faces", "two_sided", "optical"});
    part.mesh = parse_triangles(node);
  } else {
    node.expect_object(
        {"type", "name", "file", "data_base64", "format", "scale", "offset_m", "rotation", "panels_from_mesh", "two_sided",
         "optical"});
    MeshFileParts file = parse_mesh_file(node, files, warnings);
    part.mesh = std::move(file.body);
    // A file of panels only leaves no body: the caller then drops the empty part.
    if (part.mesh.empty() && !file.panels.empty()) {
      part.label = node.has("name") ? node.at("name").as_string() : "part" + std::to_string(index);
      for (MeshPanel& p : file.panels) mesh_panels.push_back(std::move(p));
      return part;
    }
    for (MeshPanel& p : file.panels) mesh_panels.push_back(std::move(p));
  }
  part.label = node.has("name") ? node.at("name").as_string() : "part" + std::to_string(index);
  if (auto two = node.find("two_sided")) {
    if (!two->json().is_boolean()) two->fail("must be true or false");
    part.two_sided = two->json().get<bool>();
  }
  if (auto optical = node.find("optical")) part.optical = parse_optical(*optical);
  if (part.mesh.dropped_faces() > 0) {
    warnings.push_back(node.path() + ": dropped " + std::to_string(part.mesh.dropped_faces()) +
                       " zero-area triangle(s)");
  }
  if (part.mesh.empty()) node.fail("has no triangle with a non-zero area");
  const double size = part.mesh.bounds().sizes().maxCoeff();
  if (type == "mesh") {
    const std::string what = node.has("file") ? "mesh '" + node.at("file").as_string() + "'" : "inline mesh";
    warn_if_large(size, node.path() + " (" + what + ")", mesh_scale_hint(node), warnings);
  } else {
    warn_if_large(size, node.path() + " (" + type + " '" + part.label + "')", "are its coordinates in metres?", warnings);
  }
  return part;
}

}  // namespace umbra::internal
