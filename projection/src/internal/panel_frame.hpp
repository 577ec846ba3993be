#pragma once
// The receiving panel's plane and the projection onto it along the Sun, shared by the solver and
// the contour-shadow builder.

#include "internal/clip.hpp"
#include "umbra/model/spacecraft.hpp"

#include <algorithm>

namespace umbra {

// Floor on dot(sun, n) in the projection. Only a Sun within 1e-100 rad of the panel's plane reaches
// it; the shadow is then stretched by 1e100 instead of more, which changes nothing inside the panel,
// and keeps projected coordinates (<= 1e100 * size) and their cross products (<= 1e200) finite.
inline constexpr double kMinSunCos = 1e-100;

/// The window is grown by this fraction of its diagonal when bounds are tested against it, so that
/// a bound's rounding can only keep a part, never drop one that reaches the panel.
inline constexpr double kWindowMarginRel = 1e-9;

// Why the panel's own frame. The paper (step 6.1-6.2) projects the shadow polygon and the panel
// onto whichever coordinate plane the panel faces most (YOZ, XOZ or XOY, with 80-deg thresholds),
// intersects there, and divides the area by cos(m_Rad), the angle between the panel normal and that
// axis, to undo the coordinate plane's foreshortening. The panel's orthonormal edge directions
// (u, v) are an isometry of its plane onto R^2: areas measured in (s, t) are true panel areas, so
// there is no plane to choose, no threshold, and no division at the end.
//
// The one cosine that remains is that of the projection itself. A body point X = o + a_u u + a_v v + h n
// at height h above the plane reaches it along -d at P = X - d h / dot(d, n); dotting P - o with u
// and v (u.n = v.n = 0) gives (s, t) = (a_u - h ku, a_v - h kv) with ku = dot(d,u)/dot(d,n),
// kv = dot(d,v)/dot(d,n). dot(d, n) is the cosine of the Sun's incidence on the panel, positive here
// because prepare_panel_result() has already set panels with the Sun behind or in-plane dark. Near
// grazing it is small and (s, t) are large but finite; the clip window absorbs them.
struct PanelFrame {
  Vec3 origin = Vec3::Zero();
  Vec3 u = Vec3::UnitX();
  Vec3 v = Vec3::UnitY();
  Vec3 n = Vec3::UnitZ();
  double ku = 0.0;
  double kv = 0.0;
  double eps = 0.0;  // sun-side tolerance on the height [m]: points at or below it count as behind
  Box2 window;

  PanelFrame(const Panel& panel, const Vec3& sun, double sun_side_tol)
      : origin(panel.origin_m),
        u(panel.u),
        v(panel.v),
        n(panel.normal()),
        eps(sun_side_tol),
        window(Vec2(0.0, 0.0), Vec2(panel.length_m, panel.width_m)) {
    const double dn = std::max(sun.dot(n), kMinSunCos);
    ku = sun.dot(u) / dn;
    kv = sun.dot(v) / dn;
  }
  /// (a_u, a_v, h): panel coordinates of the orthogonal foot and height above the plane.
  Vec3 local(const Vec3& x) const {
    const Vec3 r = x - origin;
    return {r.dot(u), r.dot(v), r.dot(n)};
  }
  double height(const Vec3& x) const { return (x - origin).dot(n); }
  Vec2 project(const Vec3& l) const { return {l.x() - l.z() * ku, l.y() - l.z() * kv}; }
  /// How far the window is grown for tests of bounds against it (kWindowMarginRel).
  double window_margin() const { return kWindowMarginRel * window.diagonal().norm(); }
};

/// The box [lo, hi]'s part above the plane (h > eps), projected: the window outcode bits (kOut*)
/// that every point of its shadow has, for the window grown by `margin` on every side; all four when
/// no part is above. That part is a convex polytope, the hull of the corners above the plane and of
/// the points where the plane crosses the box's edges, and the projection is affine, so its shadow
/// is the hull of those points' projections: all of them beyond one side of the window puts the
/// whole shadow there. Nonzero: nothing inside the box can shade the panel. A box the plane cuts (a
/// wing hinged on the bus) is thus rejected when its upper part's shadow misses, not only when the
/// whole box's does.
unsigned box_shadow_outcode(const PanelFrame& frame, const Vec3& lo, const Vec3& hi, double margin);

/// The bounding rectangle of the shadow of the box's part above the plane (empty when none is).
Box2 box_shadow_bounds(const PanelFrame& frame, const Vec3& lo, const Vec3& hi);

/// The side of the window (one kOut* bit) beyond which the largest part of `shadow` (a bounding
/// rectangle in the panel's frame) lies, or 0 when none of it lies beyond any side.
unsigned outer_side(const PanelFrame& frame, const Box2& shadow);

}  // namespace umbra
