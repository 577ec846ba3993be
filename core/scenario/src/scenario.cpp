#include "umbra/scenario/scenario.hpp"

#include "internal/constellation.hpp"
#include "internal/electrical_reader.hpp"
#include "internal/json_reader.hpp"
#include "internal/panel_fit.hpp"
#include "internal/scenario_inputs.hpp"
#include "umbra/model/error.hpp"
#include "umbra/model/receiver.hpp"
#include "umbra/model/text_file.hpp"
#include "umbra/scenario/mesh_import.hpp"
#include "umbra/flight/sgp4.hpp"
#include "umbra/flight/tle.hpp"
#include "umbra/flight/aem.hpp"
#include "umbra/flight/oem.hpp"

#include <fnmatch.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

namespace umbra {

namespace {

using internal::JsonNode;

// Unit-length and orthogonality tolerance for the panel edge directions. Hand-written JSON rarely
// has more than 6-7 significant digits (0.7071068), so 1e-6 accepts those while rejecting real
// mistakes; the directions are then re-orthonormalised so the grid is exactly rectangular.
constexpr double kDirectionTolerance = 1e-6;

Mat3 parse_rotation(const JsonNode& node) {
  node.expect_object({"axis", "angle_deg"});
  const Vec3 axis = node.at("axis").as_nonzero_vec3();
  const double angle = node.at("angle_deg").as_number() * kDegToRad;
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

std::string display_path(const std::filesystem::path& p) { return p.lexically_normal().string(); }

// A `"file"` key through the caller's resolver; a refusal is reported at the key.
ResolvedFile resolve(const JsonNode& file, const FileResolver& files, std::string_view kind) {
  ResolvedFile r;
  try {
    r = files(file.as_string(), kind);
    if (r.display.empty()) r.display = r.bytes ? file.as_string() : display_path(r.path);
  } catch (const InputError& e) {
    file.fail(e.message());
  }
  // Said here for every kind of file, before a reader would call a folder "not found".
  std::error_code ec;
  if (!r.bytes && std::filesystem::is_directory(r.path, ec)) {
    const bool vowel = !kind.empty() && std::string_view("aeiouAEIOU").find(kind[0]) != std::string_view::npos;
    file.fail("'" + r.display + "' is a folder, not " + (vowel ? "an " : "a ") + std::string(kind) + " file");
  }
  internal::note_input(file, r);  // for --resume: Scenario::inputs
  return r;
}

// RFC 4648 base64 (padding optional, no whitespace inside); nullopt for anything else.
std::optional<std::string> base64_decode(std::string_view text) {
  static constexpr std::string_view kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  while (!text.empty() && text.back() == '=') text.remove_suffix(1);
  if (text.size() % 4 == 1) return std::nullopt;
  std::string out;
  out.reserve(text.size() * 3 / 4);
  unsigned int buffer = 0;
  int bits = 0;
  for (const char c : text) {
    const size_t v = kAlphabet.find(c);
    if (v == std::string_view::npos) return std::nullopt;
    buffer = (buffer << 6) | static_cast<unsigned int>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((buffer >> bits) & 0xFFu));
    }
  }
  return out;
}

// Where a file's content comes from: given in the scenario itself ("data_base64" with "format" for
// a mesh, "text" for a TLE, OEM or AEM file: what the service and notebooks send, so no file of
// the machine is read), or the "file" key through the caller's resolver. `key` is the node that
// errors about the content are reported at.
struct FileSource {
  JsonNode key;
  ResolvedFile file;
};

FileSource file_source(const JsonNode& node, const FileResolver& files, std::string_view kind) {
  const bool mesh = kind == "mesh";
  const char* inline_key = mesh ? "data_base64" : "text";
  if (auto data = node.find(inline_key)) {
    if (node.has("file")) data->fail(std::string("give either \"file\" or \"") + inline_key + "\", not both");
    ResolvedFile r;
    if (mesh) {
      r.format = node.at("format").as_choice({"glb", "gltf", "stl", "obj", "ply"});
      std::optional<std::string> bytes = base64_decode(data->as_string());
      if (!bytes) data->fail("is not base64 (RFC 4648: A-Z a-z 0-9 + /, '=' padding)");
      r.bytes = std::move(*bytes);
      r.display = "inline " + r.format;
    } else {
      r.bytes = data->as_string();
      r.display = "inline " + std::string(kind);
    }
    if (r.bytes->empty()) data->fail("is empty");
    if (r.bytes->size() > Limits::kMaxFileBytes) {
      data->fail("holds more than the limit of " + std::to_string(Limits::kMaxFileBytes >> 20) + " MiB");
    }
    return {*data, std::move(r)};
  }
  if (mesh && node.has("format")) {
    node.at("format").fail("goes with \"data_base64\"; a mesh file's format is its extension");
  }
  const JsonNode file = node.at("file");
  if (file.as_string().empty()) file.fail("must name " + std::string(mesh ? "a mesh" : "an " + std::string(kind)) + " file");
  return {file, resolve(file, files, kind)};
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
  std::vector<Panel> panels;
};

// Panel names become file names (masks/<name>.png): keep [A-Za-z0-9_.-], replace the rest by '_'.
std::string sanitized_panel_name(const std::string& raw, size_t index) {
  std::string out;
  for (char c : raw) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
    out.push_back(ok ? c : '_');
  }
  if (out.size() > 64) out.resize(64);
  if (out.empty() || out == "." || out == "..") out = "panel" + std::to_string(index);
  return out;
}

// Cells of a mesh panel: "cells": [M, N] (M along u, the rectangle's longer side) or
// "cells_per_m": [cu, cv] (M = round(length * cu), N = round(width * cv), at least 1 each). `mesh`
// is the body entry: a density gives too many cells mostly because the panel is far larger than
// meant (a file in millimetres read as metres, or a "scale" the wrong way up), so the error names
// the panel's size and blames "scale" when there is one.
void set_mesh_panel_cells(const JsonNode& mesh, const JsonNode& pfm, Panel& p) {
  if (pfm.has("cells") == pfm.has("cells_per_m"))
    pfm.fail("needs exactly one of \"cells\": [M, N] or \"cells_per_m\": [cu, cv]");
  if (auto cells = pfm.find("cells")) {
    if (!cells->json().is_array() || cells->size() != 2)
      cells->fail("must be an array [M, N] of two positive integers");
    p.cells_u = (*cells)[0].as_positive_int(Limits::kMaxCellsPerSide);
    p.cells_v = (*cells)[1].as_positive_int(Limits::kMaxCellsPerSide);
  } else {
    const JsonNode density = pfm.at("cells_per_m");
    if (!density.json().is_array() || density.size() != 2)
      density.fail("must be an array [cu, cv] of two positive numbers [cells/m]");
    const double cu = density[0].as_positive(), cv = density[1].as_positive();
    const double m = std::max(1.0, std::round(p.length_m * cu)), n = std::max(1.0, std::round(p.width_m * cv));
    if (m > Limits::kMaxCellsPerSide || n > Limits::kMaxCellsPerSide || m * n > Limits::kMaxCellsPerPanel) {
      const auto g = [](double x) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.4g", x);
        return std::string(buf);
      };
      const std::string what = "panel '" + p.name + "' is " + g(p.length_m) + " x " + g(p.width_m) + " m, which at " +
                               g(cu) + " x " + g(cv) + " cells/m is " + g(m) + " x " + g(n) +
                               " cells, more than the limit of " + std::to_string(Limits::kMaxCellsPerSide) +
                               " along a side and " + std::to_string(Limits::kMaxCellsPerPanel) + " in all";
      if (auto scale = mesh.find("scale")) {
        scale->fail("makes " + what + ": \"scale\" multiplies the file's coordinates into metres (0.001 for a file " +
                    "in millimetres)");
      }
      density.fail(what + ": is the file in metres? If not, set the mesh's \"scale\" (0.001 for millimetres)");
    }
    p.cells_u = static_cast<int>(m);
    p.cells_v = static_cast<int>(n);
  }
  if (static_cast<long long>(p.cells_u) * p.cells_v > Limits::kMaxCellsPerPanel) {
    pfm.fail(std::to_string(p.cells_u) + " x " + std::to_string(p.cells_v) + " cells of panel '" + p.name +
             "' exceed the limit of " + std::to_string(Limits::kMaxCellsPerPanel) + " cells per panel");
  }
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

  const std::optional<JsonNode> pfm = node.find("panels_from_mesh");
  std::string pattern;
  if (pfm) {
    pfm->expect_object({"match", "cells", "cells_per_m"});
    pattern = pfm->at("match").as_string();
    if (pattern.empty()) pfm->at("match").fail("must be a glob such as \"panel*\"");
  }
  MeshFileParts out;
  std::set<std::string> taken;
  std::string all_names;
  for (size_t i = 0; i < parts.size(); ++i) {
    const NamedPart& part = parts[i];
    all_names += (all_names.empty() ? "'" : ", '") + part.name + "'";
    const TriangleMesh placed = place(part.mesh);
    if (!pfm || fnmatch(pattern.c_str(), part.name.c_str(), 0) != 0) {
      out.body.append(placed);
      continue;
    }
    if (placed.empty()) continue;
    const internal::PanelFit fit = internal::fit_panel_rectangle(placed);
    Panel p = fit.panel;
    std::string base = sanitized_panel_name(part.name, out.panels.size());
    p.name = base;
    for (int k = 2; !taken.insert(p.name).second; ++k) p.name = base + "_" + std::to_string(k);
    if (p.name != part.name)
      warnings.push_back(pfm->path() + ": node '" + part.name + "' becomes panel '" + p.name + "'");
    const double size = std::max({p.length_m, p.width_m, p.origin_m.cwiseAbs().maxCoeff()});
    if (p.length_m < 1e-9 * size || p.width_m < 1e-9 * size)
      pfm->fail("node '" + part.name + "' has no extent in two directions: not a panel");
    set_mesh_panel_cells(node, *pfm, p);
    const auto mm = [](double m) { return std::to_string(std::lround(m * 1e6) / 1e3) + " mm"; };
    if (!fit.planar) {
      warnings.push_back(pfm->path() + ": node '" + part.name + "' is not planar: vertices up to " +
                         mm(fit.planarity_m) + " from its best-fit plane; the panel is that plane's rectangle");
    }
    if (!fit.rectangular) {
      warnings.push_back(pfm->path() + ": node '" + part.name + "' is not a rectangle: its triangles cover " +
                         std::to_string(std::lround(fit.fill_ratio * 100)) + " % of the best-fit " +
                         std::to_string(p.length_m) + " x " + std::to_string(p.width_m) +
                         " m rectangle that becomes the panel");
    }
    if (!fit.winding_decides) {
      warnings.push_back(pfm->path() + ": node '" + part.name +
                         "' faces both ways (closed or two-sided): lit side taken along +" +
                         "normal with a positive largest component; give it one-sided faces to choose");
    }
    out.panels.push_back(std::move(p));
  }
  if (pfm && out.panels.empty())
    pfm->at("match").fail("matches no node of '" + display_path(path) + "' (it has " + all_names + ")");
  return out;
}

// "optical": {"specular": rs, "diffuse": rd}: the fractions of the light reflected each way; the
// rest, 1 - rs - rd, is absorbed, so neither may be negative and they may not add up past 1.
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

BodyPart parse_body_part(const JsonNode& node, size_t index, const FileResolver& files,
                         std::vector<std::string>& warnings, std::vector<Panel>& mesh_panels) {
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
      for (Panel& p : file.panels) mesh_panels.push_back(std::move(p));
      return part;
    }
    for (Panel& p : file.panels) mesh_panels.push_back(std::move(p));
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
  return part;
}

bool is_safe_name(const std::string& s) {
  if (s.empty() || s.size() > 64 || s == "." || s == "..") return false;
  for (char c : s) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

Panel parse_panel(const JsonNode& node) {
  node.expect_object({"name", "origin_m", "u", "v", "length_m", "width_m", "cells", "steering", "electrical", "optical",
                      "optical_back"});
  Panel p;
  if (auto optical = node.find("optical")) p.optical = parse_optical(*optical);
  if (auto optical = node.find("optical_back")) p.optical_back = parse_optical(*optical);
  const JsonNode name = node.at("name");
  p.name = name.as_string();
  // The name becomes a file name (masks/<name>.png), so it is restricted to portable characters.
  if (!is_safe_name(p.name)) name.fail("must be 1-64 characters of letters, digits, '_', '-' or '.'");
  p.origin_m = node.at("origin_m").as_vec3();
  const JsonNode u = node.at("u");
  const JsonNode v = node.at("v");
  const Vec3 uu = u.as_nonzero_vec3();
  const Vec3 vv = v.as_nonzero_vec3();
  if (std::fabs(uu.norm() - 1.0) > kDirectionTolerance)
    u.fail("must be a unit vector (length is " + std::to_string(uu.norm()) + ")");
  if (std::fabs(vv.norm() - 1.0) > kDirectionTolerance)
    v.fail("must be a unit vector (length is " + std::to_string(vv.norm()) + ")");
  if (uu.cross(vv).norm() < 1e-9) v.fail("must not be parallel to u");
  if (std::fabs(uu.dot(vv)) > kDirectionTolerance)
    v.fail("must be orthogonal to u (u.v = " + std::to_string(uu.dot(vv)) + ")");
  p.u = uu.normalized();
  p.v = (vv - p.u * p.u.dot(vv)).normalized();
  p.length_m = node.at("length_m").as_positive();
  p.width_m = node.at("width_m").as_positive();
  const JsonNode cells = node.at("cells");
  if (!cells.json().is_array() || cells.size() != 2) cells.fail("must be an array [M, N] of two positive integers");
  p.cells_u = cells[0].as_positive_int(Limits::kMaxCellsPerSide);
  p.cells_v = cells[1].as_positive_int(Limits::kMaxCellsPerSide);
  if (static_cast<long long>(p.cells_u) * p.cells_v > Limits::kMaxCellsPerPanel) {
    cells.fail(std::to_string(p.cells_u) + " x " + std::to_string(p.cells_v) + " cells exceed the limit of " +
               std::to_string(Limits::kMaxCellsPerPanel) + " cells per panel");
  }
  const double scale = std::max({p.length_m, p.width_m, p.origin_m.cwiseAbs().maxCoeff()});
  if (p.length_m < 1e-9 * scale || p.width_m < 1e-9 * scale)
    node.fail("panel is too small for its distance from the body origin");
  return p;
}

Vec3 parse_unit_axis(const JsonNode& node) { return node.as_nonzero_vec3().normalized(); }

double parse_angle_limit(const JsonNode& node) {
  const double deg = node.as_number();
  if (deg < -180.0 || deg > 180.0) node.fail("must be within [-180, 180] degrees");
  return deg * kDegToRad;
}

Steering parse_steering(const JsonNode& node, const Panel& panel) {
  if (!node.json().is_object()) node.fail("must be an object with a \"type\"");
  Steering st;
  const std::string type = node.at("type").as_choice({"fixed", "single_axis", "two_axis"});
  if (type == "fixed") {
    node.expect_object({"type"});
    return st;
  }
  if (type == "single_axis") {
    st.type = Steering::Type::single_axis;
    node.expect_object({"type", "axis", "hinge_m", "min_deg", "max_deg", "max_rate_deg_s"});
  } else {
    st.type = Steering::Type::two_axis;
    node.expect_object(
        {"type", "axis", "hinge_m", "min_deg", "max_deg", "max_rate_deg_s", "axis2", "min2_deg", "max2_deg"});
  }
  st.axis_body = parse_unit_axis(node.at("axis"));
  st.hinge_m = node.has("hinge_m") ? node.at("hinge_m").as_vec3() : Vec3::Zero();
  if (node.has("min_deg")) st.min_rad = parse_angle_limit(node.at("min_deg"));
  if (node.has("max_deg")) st.max_rad = parse_angle_limit(node.at("max_deg"));
  if (st.min_rad > st.max_rad) node.at("max_deg").fail("must not be less than min_deg");
  if (node.has("max_rate_deg_s")) st.max_rate_rad_s = node.at("max_rate_deg_s").as_positive() * kDegToRad;
  // A hinge along the panel normal would spin the panel in its own plane: nothing to track.
  if (std::fabs(st.axis_body.dot(panel.normal())) > 1.0 - 1e-9)
    node.at("axis").fail("must not be along the panel's normal");
  if (st.type == Steering::Type::two_axis) {
    const JsonNode a2 = node.at("axis2");
    st.axis2_panel = parse_unit_axis(a2);
    if (std::fabs(st.axis2_panel.dot(st.axis_body)) > kDirectionTolerance) a2.fail("must be orthogonal to axis");
    if (std::fabs(st.axis2_panel.dot(panel.normal())) > kDirectionTolerance)
      a2.fail("must lie in the panel's plane (orthogonal to u x v)");
    if (node.has("min2_deg")) st.min2_rad = parse_angle_limit(node.at("min2_deg"));
    if (node.has("max2_deg")) st.max2_rad = parse_angle_limit(node.at("max2_deg"));
    if (st.min2_rad > st.max2_rad) node.at("max2_deg").fail("must not be less than min2_deg");
  }
  return st;
}

// Catalogues print names in capitals ("SENTINEL-2A"); users type them as they like. A name is
// matched ignoring ASCII case; an exact match wins over one that differs only in case.
std::string tle_name_as_listed(const std::vector<TleElements>& sets, const std::string& wanted) {
  const auto trimmed = [](std::string_view text) {
    const size_t b = text.find_first_not_of(" \t\n\r\v\f"), e = text.find_last_not_of(" \t\n\r\v\f");
    return std::string(b == std::string_view::npos ? std::string_view() : text.substr(b, e - b + 1));
  };
  const auto folded = [&](std::string_view text) {
    std::string out = trimmed(text);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
  };
  const std::string exact = trimmed(wanted), key = folded(wanted);
  for (const TleElements& t : sets) {
    if (trimmed(t.name) == exact) return exact;
  }
  for (const TleElements& t : sets) {
    if (folded(t.name) == key) return t.name;
  }
  return wanted;
}
// `"type": "tle"`: the two lines inline, or a TLE file (relative to the scenario's folder) and a
// pick by "name" or "catalog". TLE errors keep the key path ("orbit.line2: checksum is 7, expected 3
// (column 69)"). SGP4 degrades by km per day away from the element set's epoch, so a run that
// starts far from it gets a warning.
std::shared_ptr<const Propagator> parse_tle_orbit(const JsonNode& node, const FileResolver& files, const Epoch& epoch,
                                                  std::vector<std::string>& warnings) {
  node.expect_object({"type", "line1", "line2", "file", "text", "name", "catalog"});
  TleElements tle;
  if (node.has("file") || node.has("text")) {
    for (const char* key : {"line1", "line2"}) {
      if (node.has(key)) node.at(key).fail("give either \"line1\" and \"line2\" or \"file\" / \"text\", not both");
    }
    const FileSource source = file_source(node, files, "TLE");
    const JsonNode& file = source.key;
    const ResolvedFile& resolved = source.file;
    const std::filesystem::path path = resolved.bytes ? std::filesystem::path(resolved.display) : resolved.path;
    std::vector<TleElements> sets;
    try {
      if (resolved.bytes) {
        TleParseOptions options;
        options.source = resolved.display;
        sets = parse_tle_text(*resolved.bytes, options);
        if (sets.empty()) throw InputError(resolved.display, "", "no element sets in the file");
      } else {
        sets = load_tle_file(path);
      }
    } catch (const InputError& e) {
      file.fail(display_path(path) + (e.location().empty() ? "" : ": " + e.location()) + ": " + e.message());
    }
    if (node.has("name") && node.has("catalog"))
      node.at("catalog").fail("give either \"name\" or \"catalog\", not both");
    if (auto name = node.find("name")) {
      try {
        tle = find_tle_by_name(sets, tle_name_as_listed(sets, name->as_string()), display_path(path));
      } catch (const InputError& e) {
        name->fail(display_path(path) + ": " + e.message());
      }
    } else if (auto catalog = node.find("catalog")) {
      const long long number = catalog->as_integer();
      if (number < 1 || number > 339999) catalog->fail("must be a catalogue number in 1..339999");
      try {
        tle = find_tle_by_catalog(sets, static_cast<int>(number), display_path(path));
      } catch (const InputError& e) {
        catalog->fail(display_path(path) + ": " + e.message());
      }
    } else if (sets.size() == 1) {
      tle = sets.front();
    } else {
      node.fail("the file '" + display_path(path) + "' holds " + std::to_string(sets.size()) +
                " element sets: pick one with \"name\" or \"catalog\"");
    }
  } else {
    for (const char* key : {"name", "catalog"}) {
      if (node.has(key)) node.at(key).fail("picks an element set from a \"file\"; there is none");
    }
    const JsonNode line1 = node.at("line1");
    const JsonNode line2 = node.at("line2");
    try {
      tle = parse_tle(line1.as_string(), line2.as_string(), TleParseOptions{true, node.source(), 1});
    } catch (const TleError& e) {
      (e.tle_line() == 1 ? line1 : line2).fail(e.reason());
    }
  }
  // Sgp4Error is an InputError naming this file and key, at construction and during the run.
  std::shared_ptr<const Propagator> propagator = std::make_shared<TlePropagator>(tle, node.source(), node.path());
  const double days = std::fabs(epoch - tle.epoch) / 86400.0;
  if (days > 30.0) {
    warnings.push_back(node.path() + ": the run starts " + std::to_string(static_cast<long long>(days)) +
                       " days from the TLE epoch " + tle.epoch.iso8601_utc(0) +
                       "; SGP4 errors grow by about a kilometre per day, use a newer element set");
  }
  return propagator;
}

// `"type": "oem"` / `"type": "aem"`: a CCSDS ephemeris file, through the scenario's resolver.
FileSource parse_ccsds_file(const JsonNode& node, const FileResolver& files, const char* kind) {
  node.expect_object({"type", "file", "text"});
  FileSource source = file_source(node, files, kind);
  if (source.file.bytes) return source;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(source.file.path, ec)) {
    source.key.fail(std::string(kind) + " file '" + display_path(source.file.path) + "' not found");
  }
  return source;
}

// Errors inside the file keep the scenario's key path first, then the file and its line (as meshes).
[[noreturn]] void fail_in_file(const JsonNode& file, const std::string& display, const InputError& e) {
  file.fail(display + (e.location().empty() ? "" : ": " + e.location()) + ": " + e.message());
}

std::shared_ptr<const Propagator> parse_oem_orbit(const JsonNode& node, const FileResolver& files) {
  const FileSource source = parse_ccsds_file(node, files, "OEM");
  const ResolvedFile& file = source.file;
  try {
    return std::make_shared<OemPropagator>(file.bytes ? parse_oem(*file.bytes, file.display) : read_oem(file.path),
                                           file.display);
  } catch (const InputError& e) {
    fail_in_file(source.key, file.display, e);
  }
}

KeplerianElements parse_orbit(const JsonNode& node, bool& j2) {
  if (!node.json().is_object()) node.fail("must be an object with a \"type\"");
  node.at("type").as_choice({"keplerian", "tle", "oem"});
  node.expect_object({"type", "a_m", "e", "i_deg", "raan_deg", "argp_deg", "ta_deg", "j2"});
  KeplerianElements el;
  el.a_m = node.at("a_m").as_positive();
  const JsonNode e = node.at("e");
  el.e = e.as_number();
  if (el.e < 0.0 || el.e >= 1.0) e.fail("must be in [0, 1) (closed orbits only)");
  const JsonNode inc = node.at("i_deg");
  el.i_rad = inc.as_number() * kDegToRad;
  if (inc.as_number() < 0.0 || inc.as_number() > 180.0) inc.fail("must be in [0, 180] degrees");
  el.raan_rad = node.at("raan_deg").as_number() * kDegToRad;
  el.argp_rad = node.at("argp_deg").as_number() * kDegToRad;
  el.ta_rad = node.at("ta_deg").as_number() * kDegToRad;
  if (auto flag = node.find("j2")) {
    if (!flag->json().is_boolean()) flag->fail("must be true or false");
    j2 = flag->json().get<bool>();
  }
  if (el.a_m * (1.0 - el.e) < kEarthEquatorialRadius_m) {
    node.at("a_m").fail("perigee radius " + std::to_string(el.a_m * (1.0 - el.e)) + " m is inside the Earth");
  }
  return el;
}

AttitudeLaw parse_attitude(const JsonNode& node, const FileResolver& files) {
  if (!node.json().is_object()) node.fail("must be an object with a \"type\"");
  AttitudeLaw law;
  const std::string type = node.at("type").as_choice({"inertial", "nadir", "sun", "aem"});
  if (type == "aem") {
    const FileSource source = parse_ccsds_file(node, files, "AEM");
    const ResolvedFile& file = source.file;
    law.type = AttitudeLaw::Type::history;
    try {
      law.history = std::make_shared<AemAttitude>(
          file.bytes ? parse_aem(*file.bytes, file.display) : read_aem(file.path), file.display);
    } catch (const InputError& e) {
      fail_in_file(source.key, file.display, e);
    }
  } else if (type == "nadir") {
    node.expect_object({"type"});
    law.type = AttitudeLaw::Type::nadir;
  } else if (type == "inertial") {
    node.expect_object({"type", "q_body_gcrf"});
    law.type = AttitudeLaw::Type::inertial;
    const JsonNode q = node.at("q_body_gcrf");
    if (!q.json().is_array() || q.size() != 4) q.fail("must be a quaternion [w, x, y, z] (scalar first)");
    const double w = q[0].as_number(), x = q[1].as_number(), y = q[2].as_number(), z = q[3].as_number();
    const double norm = std::sqrt(w * w + x * x + y * y + z * z);
    if (std::fabs(norm - 1.0) > 1e-6) q.fail("must be a unit quaternion (norm is " + std::to_string(norm) + ")");
    law.q_body_gcrf = quaternion_from_wxyz(w, x, y, z);
  } else {
    node.expect_object({"type", "axis", "secondary_axis", "secondary"});
    law.type = AttitudeLaw::Type::sun;
    if (node.has("axis")) law.sun_axis_body = parse_unit_axis(node.at("axis"));
    if (node.has("secondary_axis")) law.secondary_axis_body = parse_unit_axis(node.at("secondary_axis"));
    if (law.sun_axis_body.cross(law.secondary_axis_body).norm() < 1e-6) {
      (node.has("secondary_axis") ? node.at("secondary_axis") : node).fail("must not be parallel to the Sun axis");
    }
    if (node.has("secondary")) {
      law.secondary = node.at("secondary").as_choice({"orbit_normal", "north"}) == "north"
                          ? AttitudeLaw::Secondary::north
                          : AttitudeLaw::Secondary::orbit_normal;
    }
  }
  return law;
}

// "srp": {"center_of_mass_m": [x, y, z], "mass_kg": m}. SRP is the sum over every surface that
// receives light, so each of them needs its optical properties: a surface left without would add
// an invented force (or none), and the total would be wrong without a word.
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

// One spacecraft: `node` is either the document root (single spacecraft) or spacecraft[i].
SpacecraftConfig parse_spacecraft(const JsonNode& node, const FileResolver& files, const std::optional<Epoch>& epoch,
                                  std::vector<std::string>& warnings, long long& triangles) {
  const bool fixed_sun = !epoch.has_value();
  SpacecraftConfig sc;
  sc.key_path = node.path();
  sc.name = node.has("name") ? node.at("name").as_string() : std::string("spacecraft");
  const JsonNode body = node.at("body");
  body.expect_array();
  std::vector<Panel> mesh_panels;            // from "panels_from_mesh", after the "panels" list
  std::vector<std::string> mesh_panel_keys;  // the body entry each came from
  for (size_t i = 0; i < body.size(); ++i) {
    BodyPart part = parse_body_part(body[i], i, files, warnings, mesh_panels);
    mesh_panel_keys.resize(mesh_panels.size(), body[i].path() + ".panels_from_mesh");
    triangles += static_cast<long long>(part.mesh.faces().size());
    if (!part.mesh.empty()) sc.spacecraft.parts.push_back(std::move(part));
    if (triangles > Limits::kMaxTriangles) {
      body[i].fail("the scenario has more than " + std::to_string(Limits::kMaxTriangles) + " triangles in all");
    }
  }

  // Panels from mesh files count too: with some, "panels" may be left out.
  const nlohmann::json no_panels = nlohmann::json::array();
  const JsonNode panels =
      node.has("panels") || mesh_panels.empty()
          ? node.at("panels")
          : JsonNode(no_panels, node.path().empty() ? "panels" : node.path() + ".panels", node.source());
  panels.expect_array();
  if (panels.size() + mesh_panels.size() == 0) panels.fail("needs at least one panel");
  if (panels.size() + mesh_panels.size() > static_cast<size_t>(Limits::kMaxPanels)) {
    panels.fail("more than " + std::to_string(Limits::kMaxPanels) + " panels");
  }
  std::set<std::string> names;
  for (size_t i = 0; i < panels.size(); ++i) {
    Panel p = parse_panel(panels[i]);
    if (!names.insert(p.name).second) panels[i].at("name").fail("duplicate panel name '" + p.name + "'");
    sc.steering.push_back(panels[i].has("steering") ? parse_steering(panels[i].at("steering"), p) : Steering{});
    sc.steering_keys.push_back(panels[i].path() + ".steering");
    if (auto el = panels[i].find("electrical")) {
      sc.electrical.resize(i + 1);
      sc.electrical[i] = internal::parse_panel_electrical(*el, p);
    }
    sc.spacecraft.panels.push_back(std::move(p));
  }
  for (size_t i = 0; i < mesh_panels.size(); ++i) {
    if (!names.insert(mesh_panels[i].name).second) {
      throw InputError(node.source(), mesh_panel_keys[i],
                       "panel name '" + mesh_panels[i].name + "' from the mesh is taken already");
    }
    sc.steering.emplace_back();  // fixed: mesh panels are body-mounted
    sc.steering_keys.push_back(mesh_panel_keys[i]);
    sc.spacecraft.panels.push_back(std::move(mesh_panels[i]));
  }

  if (auto orbit = node.find("orbit")) {
    if (fixed_sun) orbit->fail("an orbit needs a moving Sun: set sun.model to \"precise\" or \"paper\" with an epoch");
    if (orbit->has("type") && orbit->at("type").json() == "tle") {
      sc.propagator = parse_tle_orbit(*orbit, files, *epoch, warnings);  // `orbit` stays empty
    } else if (orbit->has("type") && orbit->at("type").json() == "oem") {
      sc.propagator = parse_oem_orbit(*orbit, files);  // `orbit` stays empty
    } else {
      sc.orbit = parse_orbit(*orbit, sc.j2);
      sc.propagator = std::make_shared<KeplerianPropagator>(*sc.orbit, *epoch, sc.j2);
    }
  } else if (!fixed_sun) {
    node.at("orbit");  // throws: missing required key
  }
  if (auto srp = node.find("srp"))
    sc.spacecraft.srp = parse_srp(*srp, node.path().empty() ? "" : node.path() + ".", sc.spacecraft, warnings);
  sc.attitude.type = AttitudeLaw::Type::nadir;
  if (auto att = node.find("attitude")) {
    if (fixed_sun) att->fail("with sun.model \"fixed\" the Sun is given in the body frame; an attitude has no effect");
    sc.attitude = parse_attitude(*att, files);
  }
  return sc;
}

// `sun`: the model, and for a fixed Sun its direction in the body frame.
void parse_sun(const JsonNode& root, Scenario& s) {
  const JsonNode sun = root.at("sun");
  if (!sun.json().is_object()) sun.fail("must be an object with a \"model\"");
  const std::string model = sun.at("model").as_choice({"fixed", "paper", "precise"});
  s.sun.model = model == "fixed" ? SunModelKind::fixed : model == "paper" ? SunModelKind::paper : SunModelKind::precise;
  if (s.sun.fixed()) {
    sun.expect_object({"model", "direction_body"});
    s.sun.direction_body = sun.at("direction_body").as_nonzero_vec3().normalized();
  } else {
    sun.expect_object({"model"});
  }
}

// `epoch`, `duration_s`, `step_s` and the step-count limit.
void parse_timing(const JsonNode& root, Scenario& s) {
  const bool fixed_sun = s.sun.fixed();
  if (auto epoch = root.find("epoch")) {
    try {
      s.epoch = Epoch::from_iso8601(epoch->as_string());
    } catch (const std::invalid_argument& e) {
      epoch->fail(e.what());
    }
  } else if (!fixed_sun) {
    root.at("epoch");  // throws: missing required key
  }
  if (auto d = root.find("duration_s")) {
    s.duration_s = d->as_number();
    if (s.duration_s < 0) d->fail("must not be negative");
  }
  if (auto st = root.find("step_s")) s.step_s = st->as_positive();
  if (static_cast<double>(s.duration_s) / s.step_s > static_cast<double>(Limits::kMaxSteps)) {
    (root.has("step_s") ? root.at("step_s") : root.at("duration_s"))
        .fail("the run would have more than " + std::to_string(Limits::kMaxSteps) + " steps");
  }
}

// `eclipse`: the Earth's shadow model.
void parse_eclipse(const JsonNode& root, Scenario& s) {
  if (auto ecl = root.find("eclipse")) {
    ecl->expect_object({"model", "atmosphere_m", "earth"});
    if (ecl->has("model")) {
      const JsonNode m = ecl->at("model");
      s.eclipse.model = parse_eclipse_model(m.as_choice({"none", "cylindrical", "conical"}));
    }
    if (auto atm = ecl->find("atmosphere_m")) {
      s.eclipse.atmosphere_m = atm->as_number();
      if (s.eclipse.atmosphere_m < 0 || s.eclipse.atmosphere_m > 1e6) atm->fail("must be in [0, 1e6] m");
    }
    if (auto earth = ecl->find("earth")) {
      s.eclipse.earth = earth->as_choice({"sphere", "wgs84"}) == "wgs84" ? EarthShape::wgs84 : EarthShape::sphere;
    }
  }
}

// `constellation` (constellation.cpp): the template parsed once as a spacecraft, then copied into
// every member with the member's name and orbit.
void add_constellation(const JsonNode& node, const JsonNode& root, const FileResolver& files,
                       const std::optional<Epoch>& epoch, Scenario& s, long long& triangles) {
  for (const char* key : {"spacecraft", "body", "panels", "orbit", "attitude", "srp"}) {
    if (root.has(key)) root.at(key).fail("cannot be given with \"constellation\" (its template holds the spacecraft)");
  }
  if (!epoch) node.fail("needs a moving Sun: set sun.model to \"precise\" or \"paper\" with an epoch");
  const internal::Constellation c = internal::parse_constellation(node, s.name, files, *epoch, s.warnings);
  const JsonNode tmpl(c.spacecraft_template, node.path() + ".template", node.source());
  const SpacecraftConfig proto = parse_spacecraft(tmpl, files, epoch, s.warnings, triangles);
  if (triangles * static_cast<long long>(c.members.size()) > Limits::kMaxTriangles) {
    tmpl.fail("the constellation has more than " + std::to_string(Limits::kMaxTriangles) + " triangles in all");
  }
  for (const internal::ConstellationMember& m : c.members) {
    SpacecraftConfig sc = proto;
    sc.name = m.name;
    sc.orbit = m.elements;
    sc.j2 = m.j2;
    sc.propagator = m.propagator;
    sc.key_path = node.path();
    s.spacecraft.push_back(std::move(sc));
  }
}

// `spacecraft` (a list) or the single spacecraft's keys at the top level.
void parse_all_spacecraft(const JsonNode& root, const FileResolver& files, Scenario& s) {
  const bool fixed_sun = s.sun.fixed();
  // The epoch that orbits start from, set only when the Sun moves (a fixed Sun has no orbit).
  const std::optional<Epoch> moving_sun_epoch = fixed_sun ? std::nullopt : s.epoch;
  long long triangles = 0;
  if (auto constellation = root.find("constellation")) {
    add_constellation(*constellation, root, files, moving_sun_epoch, s, triangles);
    return;
  }
  if (auto list = root.find("spacecraft")) {
    for (const char* key : {"body", "panels", "orbit", "attitude", "srp"}) {
      if (root.has(key)) root.at(key).fail("belongs inside each entry of \"spacecraft\" when that list is given");
    }
    list->expect_array();
    if (list->size() == 0) list->fail("needs at least one spacecraft");
    if (list->size() > static_cast<size_t>(Limits::kMaxSpacecraft)) {
      list->fail("more than " + std::to_string(Limits::kMaxSpacecraft) + " spacecraft");
    }
    std::set<std::string> names;
    for (size_t i = 0; i < list->size(); ++i) {
      const JsonNode entry = (*list)[i];
      entry.expect_object({"name", "body", "panels", "orbit", "attitude", "srp"});
      const JsonNode name = entry.at("name");
      if (!is_safe_name(name.as_string())) name.fail("must be 1-64 characters of letters, digits, '_', '-' or '.'");
      if (!names.insert(name.as_string()).second) name.fail("duplicate spacecraft name '" + name.as_string() + "'");
      s.spacecraft.push_back(parse_spacecraft(entry, files, moving_sun_epoch, s.warnings, triangles));
    }
  } else {
    SpacecraftConfig sc = parse_spacecraft(root, files, moving_sun_epoch, s.warnings, triangles);
    sc.name = s.name;
    s.spacecraft.push_back(std::move(sc));
  }
}

// Ephemeris files and attitude tables cover a finite span: the whole run must lie inside it.
void check_spans(Scenario& s) {
  const bool fixed_sun = s.sun.fixed();
  if (s.epoch && !fixed_sun) {
    const TimeSpan run{*s.epoch, *s.epoch + s.duration_s};
    for (const SpacecraftConfig& sc : s.spacecraft) {
      const std::string prefix = sc.key_path.empty() ? "" : sc.key_path + ".";
      auto check = [&](const std::optional<TimeSpan>& span, const char* key) {
        if (span && !(span->contains(run.begin) && span->contains(run.end))) {
          throw InputError(s.source, prefix + key,
                           "covers " + span->begin.iso8601_utc(3) + " to " + span->end.iso8601_utc(3) +
                               ", not the whole run " + run.begin.iso8601_utc(3) + " to " + run.end.iso8601_utc(3));
        }
      };
      if (sc.propagator) check(sc.propagator->valid_span(), "orbit");
      if (sc.attitude.history) check(sc.attitude.history->valid_span(), "attitude");
    }
  }
}

// `solver`: the method and its settings (after the panels, whose ray counts it bounds).
void parse_solver(const JsonNode& root, Scenario& s) {
  if (auto solver = root.find("solver")) {
    solver->expect_object({"method", "samples_per_cell", "adaptive", "adaptive_spacing", "sun_disk", "sun_disk_samples",
                           "sun_disk_seed", "face_samples_per_m2"});
    if (auto density = solver->find("face_samples_per_m2")) {
      s.solver.face_samples_per_m2 = density->as_positive();
      if (s.solver.face_samples_per_m2 > Limits::kMaxFaceSamplesPerM2) {
        density->fail("must not exceed " + std::to_string(static_cast<long long>(Limits::kMaxFaceSamplesPerM2)) +
                      " (1 mm pitch)");
      }
    }
    if (solver->has("method"))
      s.solver.method = *parse_solver_method(solver->at("method").as_choice({"raytrace", "projection"}));
    if (auto adaptive = solver->find("adaptive")) {
      if (!adaptive->json().is_boolean()) adaptive->fail("must be true or false");
      s.solver.adaptive = adaptive->json().get<bool>();
    }
    if (auto spacing = solver->find("adaptive_spacing")) {
      s.solver.adaptive_spacing = spacing->as_positive_int(1024);
      // Blocks are whole 4 x 4 ray packets, so the lattice pitch is a multiple of 4.
      if (s.solver.adaptive_spacing % 4 != 0) spacing->fail("must be a multiple of 4");
    }
    if (auto disk = solver->find("sun_disk")) {
      if (!disk->json().is_boolean()) disk->fail("must be true or false");
      s.solver.sun_disk = disk->json().get<bool>();
    }
    if (auto samples = solver->find("sun_disk_samples")) {
      s.solver.sun_disk_samples = samples->as_positive_int(Limits::kMaxSunDiskSamples);
    }
    if (auto seed = solver->find("sun_disk_seed")) {
      // Any 64-bit seed; JSON keeps integers up to 2^64 - 1 exactly (a double would round them).
      if (!seed->json().is_number_unsigned()) seed->fail("must be a non-negative integer");
      s.solver.sun_disk_seed = seed->json().get<std::uint64_t>();
    }
    if (solver->has("samples_per_cell")) {
      const JsonNode k = solver->at("samples_per_cell");
      s.solver.samples_per_cell = k.as_positive_int(Limits::kMaxSamplesPerCell);
      for (const SpacecraftConfig& sc : s.spacecraft) {
        for (const Panel& p : sc.spacecraft.panels) {
          const long long samples =
              static_cast<long long>(p.cell_count()) * s.solver.samples_per_cell * s.solver.samples_per_cell;
          if (samples > Limits::kMaxSamplesPerPanel) {
            k.fail("panel '" + p.name + "' would need " + std::to_string(samples) + " rays, more than the limit of " +
                   std::to_string(Limits::kMaxSamplesPerPanel));
          }
        }
      }
    }
  }
}

// Whether `p` lies inside the closed mesh: the parity of a ray's crossings of its triangles. The
// ray's direction is skewed to no axis, so it passes through an edge or vertex of a modelled
// (axis-aligned, symmetric) body only by accident.
bool inside_closed_mesh(const TriangleMesh& mesh, const Vec3& p) {
  const Vec3 dir = Vec3(0.5381, 0.6194, 0.5716).normalized();
  int crossings = 0;
  for (const TriangleMesh::Face& f : mesh.faces()) {
    const Vec3& a = mesh.vertices()[f[0]];
    const Vec3 e1 = mesh.vertices()[f[1]] - a, e2 = mesh.vertices()[f[2]] - a;
    const Vec3 q = dir.cross(e2);
    const double det = e1.dot(q);
    if (std::abs(det) < 1e-300) continue;
    const Vec3 s = p - a;
    const double u = s.dot(q) / det;
    if (u < 0 || u > 1) continue;
    const Vec3 r = s.cross(e1);
    const double v = dir.dot(r) / det;
    if (v < 0 || u + v > 1) continue;
    if (e2.dot(r) / det > 0) ++crossings;
  }
  return crossings % 2 == 1;
}

// Panels the user probably did not mean, at their scenario poses: a lit face buried in a closed
// body part (always lit fraction 0), or two panels on top of each other facing the same way (a
// shadow ray leaves a panel's plane before it could meet the other, so both are lit: the area
// counts twice). Both are accepted silently by the solvers; they may still be meant (a stowed
// panel, a copy for a second electrical model), so they are warnings, not errors.
void check_panel_placement(Scenario& s) {
  for (const SpacecraftConfig& sc : s.spacecraft) {
    const std::string where = sc.key_path.empty() ? "" : sc.key_path + ": ";
    const std::vector<Panel>& panels = sc.spacecraft.panels;
    double extent = 0;
    for (const Panel& p : panels) extent = std::max({extent, p.length_m, p.width_m, p.origin_m.cwiseAbs().maxCoeff()});
    for (const BodyPart& part : sc.spacecraft.parts) extent = std::max(extent, part.mesh.scale());
    const double tol = 1e-6 * extent;
    std::vector<bool> buried(panels.size(), false);
    for (const BodyPart& part : sc.spacecraft.parts) {
      const Eigen::AlignedBox3d bounds = part.mesh.bounds();
      // Just in front of the centre: a panel mounted flush on a face (lit side out) is outside.
      std::vector<size_t> candidates;
      for (size_t i = 0; i < panels.size(); ++i) {
        const Panel& p = panels[i];
        if (!buried[i] && bounds.contains(p.point(0.5 * p.length_m, 0.5 * p.width_m) + tol * p.normal()))
          candidates.push_back(i);
      }
      // A warning is not worth seconds of parsing: huge meshes with many candidates go unchecked.
      if (candidates.empty() || static_cast<double>(candidates.size()) * part.mesh.faces().size() > 2e8) continue;
      if (!part.mesh.is_closed()) continue;
      for (size_t i : candidates) {
        const Panel& p = panels[i];
        if (!inside_closed_mesh(part.mesh, p.point(0.5 * p.length_m, 0.5 * p.width_m) + tol * p.normal())) continue;
        buried[i] = true;
        s.warnings.push_back(where + "the lit face of panel '" + p.name + "' is inside body part '" + part.label +
                             "' at its centre: the body shades it, its lit fraction stays 0");
      }
    }
    for (size_t i = 0; i < panels.size(); ++i) {
      for (size_t j = i + 1; j < panels.size(); ++j) {
        const Panel &a = panels[i], &b = panels[j];
        if (a.normal().dot(b.normal()) < 1 - 1e-9) continue;  // back to back (two-sided) is fine
        const Vec3 centre_b = b.point(0.5 * b.length_m, 0.5 * b.width_m);
        if (std::abs((centre_b - a.origin_m).dot(a.normal())) > tol) continue;  // parallel planes
        const Vec2 st = a.coordinates(centre_b);
        const Vec2 ts = b.coordinates(a.point(0.5 * a.length_m, 0.5 * a.width_m));
        const bool b_on_a = st.x() >= -tol && st.x() <= a.length_m + tol && st.y() >= -tol && st.y() <= a.width_m + tol;
        const bool a_on_b = ts.x() >= -tol && ts.x() <= b.length_m + tol && ts.y() >= -tol && ts.y() <= b.width_m + tol;
        if (!b_on_a && !a_on_b) continue;
        s.warnings.push_back(where + "panels '" + a.name + "' and '" + b.name +
                             "' lie on top of each other in the same plane, facing the same way: neither shades "
                             "the other, so the same area and its power are counted twice");
      }
    }
  }
}

}  // namespace

std::string_view to_string(SunModelKind kind) {
  static constexpr std::string_view kNames[] = {"fixed", "paper", "precise"};  // in enum order
  return kNames[static_cast<int>(kind)];
}

std::string_view to_string(SolverMethod method) {
  return method == SolverMethod::projection ? "projection" : "raytrace";
}

std::optional<SolverMethod> parse_solver_method(std::string_view name) {
  if (name == "raytrace") return SolverMethod::raytrace;
  if (name == "projection") return SolverMethod::projection;
  return std::nullopt;
}

long long Scenario::step_count() const { return static_cast<long long>(std::floor(duration_s / step_s + 1e-9)) + 1; }

size_t Scenario::spacecraft_index(const std::string& wanted) const {
  for (size_t i = 0; i < spacecraft.size(); ++i) {
    if (spacecraft[i].name == wanted) return i;
  }
  std::string known;
  for (const auto& sc : spacecraft) known += (known.empty() ? "" : ", ") + sc.name;
  throw InputError(source, "spacecraft", "no spacecraft named '" + wanted + "' (have: " + known + ")");
}

FileResolver directory_resolver(std::filesystem::path base_dir) {
  return [base = std::move(base_dir)](const std::string& reference, std::string_view) {
    std::filesystem::path path(reference);
    if (path.is_relative()) path = base / path;
    return ResolvedFile{path, std::nullopt, display_path(path), ""};
  };
}

Scenario parse_scenario(std::string_view json_text, const std::string& source, const std::filesystem::path& base_dir) {
  return parse_scenario(json_text, source, directory_resolver(base_dir));
}

Scenario parse_scenario(std::string_view json_text, const std::string& source, const FileResolver& files) {
  const nlohmann::json doc = internal::parse_json_text(json_text, source);
  const JsonNode root(doc, "", source);
  root.expect_object({"name", "epoch", "duration_s", "step_s", "sun", "eclipse", "solver", "spacecraft", "body",
                      "panels", "orbit", "attitude", "srp", "constellation"});

  internal::InputLog inputs;  // what resolve() reads, into s.inputs
  Scenario s;
  s.source = source;
  s.text_hash = 1469598103934665603ULL;
  for (unsigned char c : json_text) s.text_hash = (s.text_hash ^ c) * 1099511628211ULL;
  s.name = root.has("name") ? root.at("name").as_string() : std::string("unnamed");
  parse_sun(root, s);
  parse_timing(root, s);
  parse_eclipse(root, s);
  parse_all_spacecraft(root, files, s);
  check_spans(s);
  check_panel_placement(s);
  parse_solver(root, s);
  s.inputs = inputs.take();
  return s;
}

Scenario load_scenario(const std::filesystem::path& file) {
  const std::string text = read_input_file(file, "scenario");
  return parse_scenario(text, file.string(),
                        file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path());
}

}  // namespace umbra
