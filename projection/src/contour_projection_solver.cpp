// ContourProjectionSolver: each body part's path and state, set up once (the occluder set-up),
// and the step over the panels, each shaded by the occluder pass and its cells covered exactly.
#include "umbra/projection/contour_projection_solver.hpp"

#include "internal/contour_projection_impl.hpp"
#include "umbra/model/error.hpp"

#include <algorithm>
#include <array>
#include <ostream>

namespace umbra {

using projection_internal::PartState;

namespace {

// Body points closer to a panel's plane than this fraction of the spacecraft's size count as behind
// the panel. A panel mounted flush on a body face has that face in its own plane, where the computed
// height is rounding, ~1e-16 of the distances involved; without a margin such a face would project
// onto the panel and shadow all of it. The price is a slab of this thickness ignored in front of the
// panel, whose shadow is at most 1e-12 * tan(incidence) of the size wide: 6e-10 at 89.9 deg.
constexpr double kSunSideTolRel = 1e-12;

// +1 when the stored normals of a closed, consistently wound mesh point outward (positive enclosed
// volume by the divergence theorem, V = sum over faces of a.(b x c) / 6), -1 when inward. Taken about
// the box centre so the triple products stay small for bodies far from the origin.
int outward_sign(const TriangleMesh& mesh) {
  const Vec3 c = mesh.bounds().center();
  double six_volume = 0.0;
  for (const auto& f : mesh.faces()) {
    const Vec3 a = mesh.vertices()[f[0]] - c;
    const Vec3 b = mesh.vertices()[f[1]] - c;
    const Vec3 d = mesh.vertices()[f[2]] - c;
    six_volume += a.dot(b.cross(d));
  }
  return six_volume >= 0.0 ? 1 : -1;
}

}  // namespace

std::ostream& operator<<(std::ostream& os, OccluderPath path) {
  switch (path) {
    case OccluderPath::convex: return os << "convex";
    case OccluderPath::silhouette_union: return os << "silhouette-union";
    case OccluderPath::face_union: return os << "face-union";
  }
  return os << "?";
}

ContourProjectionSolver::Impl::Impl(const Spacecraft& sc) : spacecraft(sc) {
  const Eigen::AlignedBox3d bounds = spacecraft.bounds();
  const double scale = bounds.isEmpty() ? 1.0 : std::max(bounds.diagonal().norm(), 1e-300);
  sun_side_tol = kSunSideTolRel * scale;

  size_t max_vertices = 0;
  parts.resize(spacecraft.parts.size());
  for (size_t p = 0; p < parts.size(); ++p) {
    PartState& part = parts[p];
    const TriangleMesh& mesh = spacecraft.parts[p].mesh;
    part.mesh = &mesh;
    const bool consistent = mesh.is_consistently_wound();
    const int sign = consistent ? outward_sign(mesh) : 1;
    part.path = !consistent ? OccluderPath::face_union
                            : (mesh.is_convex() ? OccluderPath::convex : OccluderPath::silhouette_union);
    part.extractor.emplace(mesh, sign);
    if (part.path != OccluderPath::convex) {
      part.contour.emplace(mesh, consistent ? ContourShadow::Counted::lit_only : ContourShadow::Counted::all, sign);
    }
    std::vector<char> seen(mesh.vertices().size(), 0);
    for (const auto& f : mesh.faces()) {
      for (int i : f) {
        const int w = mesh.welded_index()[i];
        if (!seen[w]) part.used_vertices.push_back(w);
        seen[w] = 1;
      }
    }
    const Eigen::AlignedBox3d box = mesh.bounds();
    for (int c = 0; c < 8; ++c) {
      part.box_corners[c] = mesh.empty() ? Vec3::Zero() : box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c));
    }
    max_vertices = std::max(max_vertices, mesh.vertices().size());
  }
  local.resize(max_vertices);
  stamp.assign(max_vertices, 0u);
  shadows.resize(spacecraft.panels.size());
}

ContourProjectionSolver::ContourProjectionSolver(const Spacecraft& spacecraft)
    : ShadowSolver(spacecraft), impl_(std::make_unique<Impl>(spacecraft)) {
  impl_->frame_receivers(receivers());
}
ContourProjectionSolver::~ContourProjectionSolver() = default;
ContourProjectionSolver::ContourProjectionSolver(ContourProjectionSolver&&) noexcept = default;
ContourProjectionSolver& ContourProjectionSolver::operator=(ContourProjectionSolver&&) noexcept = default;

const std::vector<ShadowRegion>& ContourProjectionSolver::last_shadow() const { return impl_->shadows; }

const std::vector<std::vector<std::array<Vec3, 2>>>& ContourProjectionSolver::last_face_boundary() const {
  impl_->make_pending_face_rings();
  return impl_->face_boundary;
}

const std::vector<std::vector<std::vector<Vec3>>>& ContourProjectionSolver::last_face_lit_polygons() const {
  impl_->make_pending_face_rings();
  return impl_->face_lit_rings;
}

OccluderPath ContourProjectionSolver::occluder_path(int part) const {
  UMBRA_CHECK(part >= 0 && part < static_cast<int>(impl_->parts.size()));
  return impl_->parts[part].path;
}

void ContourProjectionSolver::solve_lit_panels(const SolveStep& step, Illumination& out) {
  Impl& m = *impl_;
  m.sun = step.sun;
  m.posed = &step.panels;
  for (PartState& part : m.parts) {
    part.loops_current = part.classified_current = part.traced_current = part.contour_current = false;
    part.contour_for_one = false;
  }

  for (size_t k = 0; k < step.panels.size(); ++k) {
    const Panel& panel = step.panels[k];
    PanelIllumination& result = out.panels[k];
    ShadowRegion& region = m.shadows[k];
    region.clear();
    if (!step.lit[k]) {
      const std::array<Vec2, 4> whole = {Vec2(0.0, 0.0), Vec2(panel.length_m, 0.0), Vec2(panel.length_m, panel.width_m),
                                         Vec2(0.0, panel.width_m)};
      region.add_ring(whole);
      continue;
    }
    const PanelFrame frame(panel, m.sun, m.sun_side_tol);
    m.shadow_on(frame, static_cast<int>(k), region);
    result.shadow_area_m2 = region.area_m2();
    if (!step.options.cells) continue;
    std::vector<double>& lit = result.cell_lit_fraction;
    if (region.empty()) {
      std::fill(lit.begin(), lit.end(), 1.0);
      continue;
    }
    m.coverage.reset(panel.cells_u, panel.cells_v, panel.length_m, panel.width_m);
    for (int r = 0; r < region.ring_count(); ++r) m.coverage.add_ring(region.ring(r));
    m.coverage.write_lit(lit);
  }
  solve_lit_faces(step, out);
  m.solve_earth(step, out);
}

}  // namespace umbra
