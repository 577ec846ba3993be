#pragma once
// The exact shadow on one panel as a set of closed rings in the panel's own (s, t) frame [m], the
// output of the contour projection that the per-cell rasteriser, the CLI's raster-error bound and
// the renderer's outline all read.

#include "umbra/model/geometry.hpp"
#include "umbra/model/spacecraft.hpp"

#include <array>
#include <iosfwd>
#include <span>
#include <vector>

namespace umbra {

/// Shadow inside a panel: rings in panel coordinates (s along u, t along v, metres, origin at the
/// panel corner), each with its last vertex joined to its first. Outer boundaries run
/// counter-clockwise and holes clockwise, and the interiors do not overlap, so the shadowed set is
/// where the rings' winding number is 1 and its area is the sum of the rings' signed areas.
/// The 3D shadow (the paper's step 6.6 back-projection) is panel.point(s, t) of these points: the
/// (s, t) frame lies in the panel's plane, so no ray casting back into 3D is needed.
/// Points are stored flat so that reusing a region across steps does not allocate.
struct ShadowRegion {
  std::vector<Vec2> points;       ///< ring vertices [m], rings concatenated
  std::vector<int> ring_offsets;  ///< ring k is points[ring_offsets[k], ring_offsets[k + 1]); empty or starts at 0

  void clear();
  /// Appends a ring (ignored when it has fewer than three vertices).
  void add_ring(std::span<const Vec2> ring);
  int ring_count() const { return ring_offsets.empty() ? 0 : static_cast<int>(ring_offsets.size()) - 1; }
  std::span<const Vec2> ring(int k) const {
    return std::span<const Vec2>(points).subspan(ring_offsets[k], ring_offsets[k + 1] - ring_offsets[k]);
  }
  bool empty() const { return ring_count() == 0; }
  /// Shadow area [m^2]: the sum of the rings' signed areas.
  double area_m2() const;
  /// The rings as separate polygons (for printing, rendering, tests).
  std::vector<Polygon2> polygons() const;
  /// The shadow's boundary inside the panel as 2D segments [m], leaving out ring edges that run
  /// along the panel's own border (within 1e-9 of the panel's size): light and shadow do not meet
  /// there, so a raster of the panel cannot be wrong because of them. This is the input of
  /// raster_lit_fraction_bound() (umbra/model/illumination.hpp) and the outline a renderer draws.
  std::vector<std::array<Vec2, 2>> boundary_segments(const Panel& panel) const;
};

std::ostream& operator<<(std::ostream& os, const ShadowRegion& region);

}  // namespace umbra
