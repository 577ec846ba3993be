#include "internal/panel_reader.hpp"

#include "internal/optical_reader.hpp"
#include "umbra/model/limits.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace umbra::internal {

namespace {

// Unit-length and orthogonality tolerance for the panel edge directions. Hand-written JSON rarely
// has more than 6-7 significant digits (0.7071068), so 1e-6 accepts those while rejecting real
// mistakes; the directions are then re-orthonormalised so the grid is exactly rectangular.
constexpr double kDirectionTolerance = 1e-6;

double parse_angle_limit(const JsonNode& node) {
  const double deg = node.as_number();
  if (deg < -180.0 || deg > 180.0) node.fail("must be within [-180, 180] degrees");
  return deg * kDegToRad;
}

}  // namespace

void warn_if_large(double size_m, const std::string& where, const std::string& hint,
                   std::vector<std::string>& warnings) {
  if (!(size_m > kLargeSize_m)) return;
  char size[32];
  std::snprintf(size, sizeof size, "%.4g", size_m);
  warnings.push_back(where + " is " + size + " m across, more than " + std::to_string(static_cast<int>(kLargeSize_m)) +
                     " m: " + hint);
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

Panel parse_panel(const JsonNode& node) {
  node.expect_object({"name", "origin_m", "u", "v", "length_m", "width_m", "cells", "steering", "electrical", "optical",
                      "optical_back", "thermal"});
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

Steering parse_steering(const JsonNode& node, const Panel& panel) {
  if (!node.json().is_object()) node.fail("must be an object with a \"type\"");
  Steering st;
  st.type = node.at("type").as_choice(kSteeringTypeNames);
  if (st.type == Steering::Type::fixed) {
    node.expect_object({"type"});
    return st;
  }
  if (st.type == Steering::Type::single_axis) {
    node.expect_object({"type", "axis", "hinge_m", "min_deg", "max_deg", "max_rate_deg_s"});
  } else {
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

}  // namespace umbra::internal
