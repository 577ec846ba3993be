#include "umbra/model/illumination.hpp"

#include "umbra/model/error.hpp"

#include <algorithm>
#include <cmath>
#include <ostream>

namespace umbra {

ShadowSolver::ShadowSolver(const Spacecraft& spacecraft)
    : panels_(spacecraft.panels),
      posed_(spacecraft.panels),
      lit_(spacecraft.panels.size(), 0),
      receivers_(make_receivers(spacecraft)),
      face_lit_(receivers_.size(), 0) {}

Illumination ShadowSolver::solve(const BodyFrameState& state, const SolveOptions& options) {
  Illumination out;
  solve(state, options, out);
  return out;
}

void ShadowSolver::solve(const BodyFrameState& state, const SolveOptions& options, Illumination& out) {
  const size_t n = panels_.size();
  UMBRA_CHECK(state.panel_poses.empty() || state.panel_poses.size() == n);
  // One rule for every algorithm: a unit vector, or zero (no light at all) when the input has no
  // direction. prepare_panel_result sees the input itself, so a zero or NaN Sun darkens every panel.
  const double norm = state.sun_body.norm();
  const bool no_sun = !(norm > 0.0 && std::isfinite(norm));
  const Vec3 sun = no_sun ? Vec3::Zero() : Vec3(state.sun_body / norm);
  out.panels.resize(n);
  for (size_t k = 0; k < n; ++k) {
    // Panel::transformed() field by field, without copying the name (no allocation per step).
    const Panel& base = panels_[k];
    Panel& p = posed_[k];
    if (state.panel_poses.empty()) {
      p.origin_m = base.origin_m;
      p.u = base.u;
      p.v = base.v;
    } else {
      const Eigen::Isometry3d& pose = state.panel_poses[k];
      p.origin_m = pose * base.origin_m;
      p.u = pose.linear() * base.u;
      p.v = pose.linear() * base.v;
    }
    const bool reached = prepare_panel_result(p, state, options, out.panels[k]);
    lit_[k] = static_cast<char>(reached && !no_sun);
    // A Sun without a direction has no angle to the panel either: say "in its plane", not NaN.
    if (no_sun && !std::isfinite(out.panels[k].incidence_rad)) out.panels[k].incidence_rad = 0.5 * std::acos(-1.0);
  }
  static const std::vector<Receiver> no_receivers;
  static const std::vector<char> no_flags;
  if (options.faces) {
    out.faces.resize(receivers_.size());
    for (size_t r = 0; r < receivers_.size(); ++r) {
      Vec3 normal;
      receiver_geometry(receivers_[r], posed_, normal, triangles_);
      const bool reached = prepare_face_result(receivers_[r], normal, triangles_, state, out.faces[r]);
      face_lit_[r] = static_cast<char>(reached && !no_sun);
      if (no_sun && !std::isfinite(out.faces[r].incidence_rad)) out.faces[r].incidence_rad = 0.5 * std::acos(-1.0);
    }
  } else {
    out.faces.clear();
  }
  solve_lit_panels(SolveStep{state, sun, options, posed_, lit_, options.faces ? receivers_ : no_receivers,
                             options.faces ? face_lit_ : no_flags},
                   out);
  for (size_t k = 0; k < n; ++k) {
    if (lit_[k]) finish_panel_result(out.panels[k].shadow_area_m2, out.panels[k]);
  }
  for (size_t r = 0; r < out.faces.size(); ++r) {
    FaceIllumination& f = out.faces[r];
    if (!face_lit_[r]) continue;
    if (!std::isfinite(f.lit_area_m2)) f.lit_area_m2 = 0.0;
    f.lit_area_m2 = std::clamp(f.lit_area_m2, 0.0, f.area_m2);
    f.lit_fraction = f.area_m2 > 0 ? std::clamp(f.lit_area_m2 / f.area_m2, 0.0, 1.0) : 0.0;
  }
  out.sun_body = state.sun_body;
  apply_sunlit_fraction(state.sunlit_fraction, out);
}

void apply_sunlit_fraction(double sunlit_fraction, Illumination& result) {
  result.sunlit_fraction = sunlit_fraction;
  if (!(sunlit_fraction < 1.0)) return;
  const double f = std::clamp(sunlit_fraction, 0.0, 1.0);
  for (PanelIllumination& p : result.panels) {
    for (double& c : p.cell_lit_fraction) c *= f;
    finish_panel_result(p.area_m2 - p.lit_area_m2 * f, p);
  }
  for (FaceIllumination& face : result.faces) {
    face.lit_area_m2 *= f;
    face.lit_fraction *= f;
  }
}

bool prepare_face_result(const Receiver& receiver, const Vec3& normal, std::span<const Triangle3> triangles,
                         const BodyFrameState& state, FaceIllumination& out) {
  out.name = receiver.name;
  out.area_m2 = receiver.area_m2;
  out.normal_body = normal;
  out.incidence_rad = angle_between(normal, state.sun_body);
  out.lit_centroid_m = triangles_centroid(triangles);
  out.lit_area_m2 = 0.0;
  out.lit_fraction = 0.0;
  out.earth = {};  // the algorithm sets it when the step has an Earth source
  return normal.dot(state.sun_body) > 0.0 && state.sunlit_fraction > 0.0;
}

bool prepare_panel_result(const Panel& panel, const BodyFrameState& state, const SolveOptions& options,
                          PanelIllumination& out) {
  out.name = panel.name;
  out.area_m2 = panel.area_m2();
  out.cells_u = panel.cells_u;
  out.cells_v = panel.cells_v;
  out.incidence_rad = angle_between(panel.normal(), state.sun_body);
  out.earth_front = {};  // the algorithm sets them when the step has an Earth source
  out.earth_back = {};
  if (options.cells) {
    out.cell_lit_fraction.resize(static_cast<size_t>(panel.cell_count()));
  } else {
    out.cell_lit_fraction.clear();
  }
  // The paper's I_a = P_a - S_a: with the Sun behind the panel or exactly in its plane no light
  // reaches the lit face, so the whole panel counts as shadow. Likewise in full Earth eclipse.
  const bool sun_in_front = panel.normal().dot(state.sun_body) > 0.0;
  if (!sun_in_front || !(state.sunlit_fraction > 0.0)) {
    std::fill(out.cell_lit_fraction.begin(), out.cell_lit_fraction.end(), 0.0);
    finish_panel_result(out.area_m2, out);
    return false;
  }
  return true;
}

void finish_panel_result(double shadow_area_m2, PanelIllumination& out) {
  out.shadow_area_m2 = std::clamp(shadow_area_m2, 0.0, out.area_m2);
  out.lit_area_m2 = out.area_m2 - out.shadow_area_m2;
  out.lit_fraction = out.area_m2 > 0 ? std::clamp(out.lit_area_m2 / out.area_m2, 0.0, 1.0) : 0.0;
}

double raster_lit_fraction_bound(const Panel& panel, int samples_per_cell,
                                 const std::vector<std::array<Vec2, 2>>& boundary_segments) {
  const double hu = panel.cell_length_m() / samples_per_cell;
  const double hv = panel.cell_width_m() / samples_per_cell;
  double subcells = 0.0;
  for (const auto& seg : boundary_segments) {
    const Vec2 d = (seg[1] - seg[0]).cwiseAbs();
    // A segment meets at most du/hu + 1 vertical and dv/hv + 1 horizontal grid lines, so it visits
    // at most du/hu + dv/hv + 3 sub-cells.
    subcells += d.x() / hu + d.y() / hv + 3.0;
  }
  const double total = static_cast<double>(panel.cell_count()) * samples_per_cell * samples_per_cell;
  return std::min(1.0, subcells / total);
}

std::ostream& operator<<(std::ostream& os, const PanelIllumination& r) {
  return os << "PanelIllumination{" << r.name << ", P_a=" << r.area_m2 << ", S_a=" << r.shadow_area_m2
            << ", I_a=" << r.lit_area_m2 << ", I_r=" << r.lit_fraction << ", incidence=" << r.incidence_rad * kRadToDeg
            << " deg, cells " << r.cells_u << " x " << r.cells_v << "}";
}

}  // namespace umbra
