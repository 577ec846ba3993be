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

// The area of `plane` lit along `direction` (which is in front of it) [m^2]. `whole_rect`: the plane
// is its rectangle (a panel side), so the lit area is the rectangle's less the shadow's, which lies
// inside it; otherwise the plane's triangles less the shadow, through Clipper when there is one.
double ContourProjectionSolver::Impl::lit_area_along(const Vec3& direction, const ReceiverPlane& plane,
                                                     int skip_panel, bool whole_rect) {
  const PanelFrame frame(plane.rect, direction, sun_side_tol);
  earth_shadow.clear();
  shadow_on(frame, skip_panel, earth_shadow);
  const double whole = whole_rect ? plane.rect.area_m2() : ring_moments(plane.area).area;
  if (earth_shadow.empty()) return whole;
  if (whole_rect) return std::clamp(whole - earth_shadow.area_m2(), 0.0, whole);
  lit_union.reset(Box2(Vec2::Zero(), Vec2(plane.rect.length_m, plane.rect.width_m)));
  for (int k = 0; k < plane.surface.ring_count(); ++k) lit_union.add(plane.surface.ring(k));
  for (int k = 0; k < earth_shadow.ring_count(); ++k) lit_union.subtract(earth_shadow.ring(k));
  lit_union.compute(face_lit);
  return std::clamp(ring_moments(face_lit).area, 0.0, whole);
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
      const double lit = lit_area_along(sun, side, static_cast<int>(s / 2), true);
      earth_side_sum[s] += (cos_in * lit / side.rect.area_m2()) * d.weight;
    }
    for (size_t r = 0; r < receiver_count; ++r) {
      const Receiver& receiver = step.receivers[r];
      if (receiver.kind != ReceiverKind::body_face || !(receiver.area_m2 > 0.0)) continue;
      const double cos_in = sun.dot(receiver.normal);
      if (!(cos_in > 0.0)) continue;
      double lit = 0.0;
      for (const ReceiverPlane& plane : receiver_planes_of[r]) lit += lit_area_along(sun, plane, -1, false);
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
