// The face receivers of ContourProjectionSolver (SolveOptions::faces): each receiver's planes framed
// as pseudo-panels, shaded by the occluder pass, and their lit sets' area, centroid, rings and
// light-shadow boundary.
#include "internal/contour_projection_impl.hpp"

#include <vector>

namespace umbra {

namespace {

// Triangles of one face group whose heights along the normal overlap within this fraction of the
// spacecraft's size lie in one plane. The group's normals agree to 1e-6 (make_receivers), so a
// "flat" CAD face may be that far from flat; an L-shaped part's two faces are a step apart, far more.
constexpr double kPlaneTolRel = 1e-6;

// A shaded panel front whose lit area, the rectangle's less the shadow's, is at or below this
// fraction of the rectangle is wholly shaded: the difference is then the areas' rounding.
constexpr double kEmptyLitRel = 1e-12;

}  // namespace

void ContourProjectionSolver::Impl::frame_receivers(const std::vector<Receiver>& receivers) {
  const Eigen::AlignedBox3d bounds = spacecraft.bounds();
  const double scale = bounds.isEmpty() ? 1.0 : bounds.diagonal().norm();
  receiver_planes_of.resize(receivers.size());
  for (size_t r = 0; r < receivers.size(); ++r) {
    const Receiver& receiver = receivers[r];
    if (receiver.kind == ReceiverKind::body_face) {
      receiver_planes_of[r] = receiver_planes(receiver.normal, receiver.triangles, kPlaneTolRel * scale);
    } else {
      receiver_planes_of[r].resize(1);  // framed at each step's pose
    }
  }
}

// The lit set of one plane, its triangles less `shadow`, into face_lit, and its light-shadow
// boundary appended to receiver r's.
void ContourProjectionSolver::Impl::lit_of_plane(const ReceiverPlane& plane, const ShadowRegion& shadow, int r) {
  lit_union.reset(Box2(Vec2::Zero(), Vec2(plane.rect.length_m, plane.rect.width_m)));
  for (int k = 0; k < plane.surface.ring_count(); ++k) lit_union.add(plane.surface.ring(k));
  for (int k = 0; k < shadow.ring_count(); ++k) lit_union.subtract(shadow.ring(k));
  lit_union.compute(face_lit);
  append_shadow_boundary(face_lit, plane, face_boundary[static_cast<size_t>(r)]);
}

void ContourProjectionSolver::Impl::make_pending_face_rings() {
  for (size_t r = 0; r < face_rings_pending.size(); ++r) {
    const int panel = face_rings_pending[r];
    if (panel < 0) continue;
    face_rings_pending[r] = -1;
    const ReceiverPlane& plane = receiver_planes_of[r][0];
    lit_of_plane(plane, shadows[static_cast<size_t>(panel)], static_cast<int>(r));
    size_t used = 0;
    add_lit_rings(face_lit, plane.rect, face_lit_rings[r], used);
    face_lit_rings[r].resize(used);
  }
}

// The lit rings in 3D, into `rings` from index `used` on, reusing the rings' storage across steps.
void ContourProjectionSolver::Impl::add_lit_rings(const ShadowRegion& lit, const Panel& rect,
                                                  std::vector<std::vector<Vec3>>& rings, size_t& used) {
  for (int k = 0; k < lit.ring_count(); ++k, ++used) {
    if (rings.size() <= used) rings.emplace_back();
    std::vector<Vec3>& ring = rings[used];
    ring.clear();
    for (const Vec2& p : lit.ring(k)) ring.push_back(rect.point(p.x(), p.y()));
  }
}

// One receiver the Sun faces: per plane, the shadow from the same occluder pass as a panel's, and
// the lit set = the plane's triangles minus it. Area and centroid from the lit rings' moments.
// `known_shadow`: the shadow in the receiver's one plane when the step has it already (a panel's
// front is the panel, framed alike), else null.
void ContourProjectionSolver::Impl::solve_face(const Receiver& receiver, int r, const ShadowRegion* known_shadow,
                                               FaceIllumination& out) {
  const int skip_panel = receiver.kind == ReceiverKind::body_face ? -1 : receiver.index;
  if (receiver.kind != ReceiverKind::body_face) {
    panel_side_plane((*posed)[static_cast<size_t>(receiver.index)], receiver.kind == ReceiverKind::panel_back,
                     receiver_planes_of[r][0]);
  }
  std::vector<std::vector<Vec3>>& rings = face_lit_rings[r];
  size_t rings_used = 0;
  double area = 0.0;
  Vec3 moment = Vec3::Zero();
  if (known_shadow != nullptr && !known_shadow->empty() && receiver_planes_of[r].size() == 1) {
    // A shaded panel front: the shadow lies in the panel's rectangle, which is the whole plane, so
    // the lit set's area and first moment are the rectangle's less the shadow's. Its rings and
    // boundary, which only a reader of last_face_*() wants, are made when read.
    const ReceiverPlane& plane = receiver_planes_of[r][0];
    const RingMoments whole = ring_moments(plane.area);
    const RingMoments shade = ring_moments(*known_shadow);
    area = whole.area - shade.area;
    if (area <= kEmptyLitRel * whole.area) {
      area = 0.0;
    } else {
      const Vec2 first = whole.first - shade.first;
      out.lit_centroid_m = plane.rect.origin_m + (first.x() * plane.rect.u + first.y() * plane.rect.v) / area;
    }
    out.lit_area_m2 = area;
    rings.clear();
    face_rings_pending[static_cast<size_t>(r)] = receiver.index;
    return;
  }
  for (const ReceiverPlane& plane : receiver_planes_of[r]) {
    const PanelFrame frame(plane.rect, sun, sun_side_tol);
    const ShadowRegion* shadow = known_shadow;
    if (shadow == nullptr) {
      face_shadow.clear();
      shadow_on(frame, skip_panel, face_shadow);
      shadow = &face_shadow;
    }
    // Most faces are unshadowed or wholly behind every occluder: their moments are the triangles'
    // own, exact. Only a shadow needs Clipper.
    const ShadowRegion* lit = &plane.area;
    const ShadowRegion* lit_rings = &plane.surface;
    if (!shadow->empty()) {
      lit_of_plane(plane, *shadow, r);
      lit = lit_rings = &face_lit;
    }
    const RingMoments m = ring_moments(*lit);
    area += m.area;
    moment += m.area * plane.rect.origin_m + m.first.x() * plane.rect.u + m.first.y() * plane.rect.v;
    add_lit_rings(*lit_rings, plane.rect, rings, rings_used);
  }
  rings.resize(rings_used);
  out.lit_area_m2 = area;
  if (area > 0.0) out.lit_centroid_m = moment / area;
}

void ContourProjectionSolver::solve_lit_faces(const SolveStep& step, Illumination& out) {
  Impl& m = *impl_;
  if (step.receivers.empty()) {
    // Faces off: nothing to do per step, and no stale faces from an earlier step to read.
    if (!m.face_boundary.empty()) {
      m.face_boundary.clear();
      m.face_lit_rings.clear();
    }
    m.face_rings_pending.clear();
    return;
  }
  m.face_boundary.resize(step.receivers.size());
  m.face_lit_rings.resize(step.receivers.size());
  m.face_rings_pending.assign(step.receivers.size(), -1);
  for (size_t r = 0; r < step.receivers.size(); ++r) {
    m.face_boundary[r].clear();
    if (!step.face_lit[r]) {
      m.face_lit_rings[r].clear();
      continue;
    }
    const Receiver& receiver = step.receivers[r];
    // A lit panel's front is lit on the same condition and its shadow is this step's panel shadow.
    const auto panel = static_cast<size_t>(receiver.index);
    const bool front_known = receiver.kind == ReceiverKind::panel_front && step.lit[panel];
    m.solve_face(receiver, static_cast<int>(r), front_known ? &m.shadows[panel] : nullptr, out.faces[r]);
  }
}

}  // namespace umbra
