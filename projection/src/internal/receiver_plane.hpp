#pragma once
// A receiver (receiver.hpp: a body face group or a panel side) as the contour projection sees it:
// one pseudo-panel per plane of its triangles, so the occluder pass that shades a panel shades a
// face unchanged, and the face's lit set is its triangles minus that shadow, in the plane's frame.

#include "umbra/model/receiver.hpp"
#include "umbra/model/spacecraft.hpp"
#include "umbra/projection/shadow_region.hpp"

#include <array>
#include <span>
#include <vector>

namespace umbra {

/// One plane of a receiver. `rect` is the bounding rectangle of the plane's triangles as a Panel
/// (corner `origin_m`, edges u and v with u x v = the receiving normal, so the occluder pass puts the
/// Sun side where light arrives from); `area` and `outline` are in rect's (s, t) frame [m].
struct ReceiverPlane {
  Panel rect;
  /// The plane's triangles, one counter-clockwise ring each (a panel side: its rectangle as one
  /// ring): the exact area and moments of the unshadowed plane.
  ShadowRegion area;
  /// Their union (outer rings counter-clockwise, holes clockwise): what a shadow is taken from, so
  /// that edges between the triangles (a box face's diagonal) never reach the lit set.
  ShadowRegion surface;
  /// The edges of `surface`: where the receiver ends, not where light meets shadow.
  std::vector<std::array<Vec2, 2>> outline;
};

/// Splits a face group's triangles (wound along `normal`, unit) into planes: triangles whose
/// heights along the normal overlap within `tol` [m] share one. Each plane sits at its highest
/// vertex, so every triangle of the receiver is at or behind it and none can shade its own plane.
/// Triangles without area are left out, and so are planes whose rectangle has no area.
std::vector<ReceiverPlane> receiver_planes(const Vec3& normal, std::span<const Triangle3> triangles, double tol);

/// A panel side as its one plane, in the panel's own edges (front: u, v; back: v, u), so the
/// rectangle is the panel exactly. Reuses `out`'s storage.
void panel_side_plane(const Panel& panel, bool back, ReceiverPlane& out);

/// Area and first moments (integrals of 1, s and t) of a ring set whose winding number is 1 inside
/// (outer rings counter-clockwise, holes clockwise) [m^2, m^3].
struct RingMoments {
  double area = 0.0;
  Vec2 first = Vec2::Zero();
};
RingMoments ring_moments(const ShadowRegion& rings);

/// Appends the edges of `lit` (rings in plane's frame) that do not run along the plane's outline
/// (within 1e-9 of the rectangle's size) as body-frame segments: the light-shadow boundary inside
/// the receiver.
void append_shadow_boundary(const ShadowRegion& lit, const ReceiverPlane& plane,
                            std::vector<std::array<Vec3, 2>>& out);

}  // namespace umbra
