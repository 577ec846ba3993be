// The Earth's light in ContourProjectionSolver (BodyFrameState::earth): each of the source's
// directions is a parallel source, and the exact lit area of every panel side and receiver plane
// along it comes from the occluder pass that shades the Sun's. The irradiance on a side is then
//
//   E = sum_i w_i max(0, n . d_i) A_lit,i / A,
//
// exact for the given directions: the only error is the source's quadrature (earth_radiation.hpp).
#include "internal/contour_projection_impl.hpp"

#include <algorithm>
#include <cmath>

namespace umbra {

void ContourProjectionSolver::Impl::invalidate_part_caches() {
  for (PartState& part : parts) {
    part.loops_current = part.classified_current = part.traced_current = part.contour_current = false;
    part.contour_for_one = false;
  }
}

// A plane whose triangles' area is its bounding rectangle's to this fraction is that rectangle (a
// box face): the shadow, clipped to the rectangle, then comes off its area without Clipper.
constexpr double kRectangleRel = 1e-12;

// The area of `plane` lit along `direction` (which is in front of it) [m^2]; `whole` is the plane's
// unshadowed area. `whole_rect`: the plane is its rectangle (a panel side, a box face), so the lit
// area is the rectangle's less the shadow's, which lies inside it; otherwise the plane's triangles
// less the shadow, through Clipper when there is one.
double ContourProjectionSolver::Impl::lit_area_along(const Vec3& direction, const ReceiverPlane& plane,
                                                     int skip_panel, bool whole_rect, double whole) {
  const PanelFrame frame(plane.rect, direction, sun_side_tol);
  earth_shadow.clear();
  shadow_on(frame, skip_panel, earth_shadow);
  if (earth_shadow.empty()) return whole;
  if (whole_rect) return std::clamp(whole - earth_shadow.area_m2(), 0.0, whole);
  lit_union.reset(Box2(Vec2::Zero(), Vec2(plane.rect.length_m, plane.rect.width_m)));
  for (int k = 0; k < plane.surface.ring_count(); ++k) lit_union.add(plane.surface.ring(k));
  for (int k = 0; k < earth_shadow.ring_count(); ++k) lit_union.subtract(earth_shadow.ring(k));
  lit_union.compute(face_lit);
  return std::clamp(ring_moments(face_lit).area, 0.0, whole);
}

// Whether anything can shade `plane` along some direction: a part (its box) or another panel with a
// point above the plane (beyond the sun-side tolerance). Nothing behind a plane shades it along any
// direction in front of it, so such a plane is lit whole along every direction without a pass.
bool ContourProjectionSolver::Impl::can_be_shaded(const ReceiverPlane& plane, int skip_panel) const {
  const Vec3 n = plane.rect.normal();
  const auto above = [&](const Vec3& x) { return (x - plane.rect.origin_m).dot(n) > sun_side_tol; };
  for (const PartState& part : parts) {
    if (part.mesh->empty()) continue;
    for (const Vec3& c : part.box_corners) {
      if (above(c)) return true;
    }
  }
  for (size_t j = 0; j < posed->size(); ++j) {
    if (static_cast<int>(j) == skip_panel) continue;
    for (const Vec3& c : (*posed)[j].corners()) {
      if (above(c)) return true;
    }
  }
  return false;
}

void ContourProjectionSolver::Impl::solve_earth(const SolveStep& step, Illumination& out) {
  const DirectionalSource& source = step.state.earth;
  if (source.empty()) return;  // prepare_*_result() left every earth_* at zero
  const size_t panel_count = step.panels.size();
  earth_sides.resize(2 * panel_count);
  earth_side_sum.assign(2 * panel_count, BandIrradiance{});
  for (size_t k = 0; k < panel_count; ++k) {
    panel_side_plane(step.panels[k], false, earth_sides[2 * k]);
    panel_side_plane(step.panels[k], true, earth_sides[2 * k + 1]);
  }
  const size_t receiver_count = step.options.faces ? step.receivers.size() : 0;
  earth_face_sum.assign(receiver_count, BandIrradiance{});
  if (plane_area_of.size() != receiver_planes_of.size()) {
    // The body faces' planes are fixed: their areas once.
    plane_area_of.resize(receiver_planes_of.size());
    plane_is_rect_of.resize(receiver_planes_of.size());
    for (size_t r = 0; r < receiver_planes_of.size(); ++r) {
      for (const ReceiverPlane& plane : receiver_planes_of[r]) {
        const double area = ring_moments(plane.area).area;
        plane_area_of[r].push_back(area);
        plane_is_rect_of[r].push_back(
            static_cast<char>(std::abs(area - plane.rect.area_m2()) <= kRectangleRel * plane.rect.area_m2()));
      }
    }
  }
  // Per panel side and per body-face plane: whether any direction needs a pass at all.
  side_shadable.resize(earth_sides.size());
  for (size_t k = 0; k < earth_sides.size(); ++k)
    side_shadable[k] = static_cast<char>(can_be_shaded(earth_sides[k], static_cast<int>(k / 2)));
  plane_shadable_of.resize(receiver_count);
  for (size_t r = 0; r < receiver_count; ++r) {
    plane_shadable_of[r].clear();
    for (const ReceiverPlane& plane : receiver_planes_of[r])
      plane_shadable_of[r].push_back(static_cast<char>(can_be_shaded(plane, -1)));
  }
  const Vec3 step_sun = sun;
  for (const SourceDirection& d : source.directions) {
    if (!(d.weight.total_w_m2() > 0.0)) continue;  // a night-side direction without infrared
    const double norm = d.direction.norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) continue;
    sun = d.direction / norm;
    invalidate_part_caches();  // the parts' silhouettes are per direction
    for (size_t s = 0; s < earth_sides.size(); ++s) {
      const ReceiverPlane& side = earth_sides[s];
      const double cos_in = sun.dot(side.rect.normal());
      if (!(cos_in > 0.0) || !(side.rect.area_m2() > 0.0)) continue;  // below the side's plane: 0
      const double lit = side_shadable[s] ? lit_area_along(sun, side, static_cast<int>(s / 2), true, side.rect.area_m2())
                                          : side.rect.area_m2();
      earth_side_sum[s] += (cos_in * lit / side.rect.area_m2()) * d.weight;
    }
    for (size_t r = 0; r < receiver_count; ++r) {
      const Receiver& receiver = step.receivers[r];
      if (receiver.kind != ReceiverKind::body_face || !(receiver.area_m2 > 0.0)) continue;
      const double cos_in = sun.dot(receiver.normal);
      if (!(cos_in > 0.0)) continue;
      double lit = 0.0;
      const std::vector<ReceiverPlane>& planes = receiver_planes_of[r];
      for (size_t q = 0; q < planes.size(); ++q) {
        lit += plane_shadable_of[r][q]
                   ? lit_area_along(sun, planes[q], -1, plane_is_rect_of[r][q] != 0, plane_area_of[r][q])
                   : plane_area_of[r][q];
      }
      earth_face_sum[r] += (cos_in * std::min(lit / receiver.area_m2, 1.0)) * d.weight;
    }
  }
  // Leave the parts' caches as a Sun step would find them: stale, to be rebuilt for the next Sun.
  sun = step_sun;
  invalidate_part_caches();
  for (size_t k = 0; k < panel_count; ++k) {
    out.panels[k].earth_front = earth_side_sum[2 * k];
    out.panels[k].earth_back = earth_side_sum[2 * k + 1];
  }
  for (size_t r = 0; r < receiver_count; ++r) {
    const Receiver& receiver = step.receivers[r];
    const auto panel = static_cast<size_t>(receiver.index);
    switch (receiver.kind) {
      case ReceiverKind::body_face: out.faces[r].earth = earth_face_sum[r]; break;
      case ReceiverKind::panel_front: out.faces[r].earth = earth_side_sum[2 * panel]; break;
      case ReceiverKind::panel_back: out.faces[r].earth = earth_side_sum[2 * panel + 1]; break;
    }
  }
}

}  // namespace umbra
