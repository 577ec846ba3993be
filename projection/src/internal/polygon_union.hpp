#pragma once
// Union of many polygons inside a rectangular window, for shadows that are not one convex polygon:
// non-convex bodies, several bodies, other panels, holes. The boolean operation is Clipper 6's
// (libpolyclipping), a well-kept library, not our own; Clipper stays behind this header (pimpl) and
// umbra_projection links it PRIVATE.

#include "internal/clip.hpp"
#include "umbra/projection/shadow_region.hpp"

#include <memory>
#include <span>

namespace umbra {

/// Collects polygons, clips each to the window (Sutherland-Hodgman, so far-away vertices of a grazing
/// Sun are harmless) and computes the set where the sum of their winding numbers is positive
/// (Clipper's pftPositive). Add counter-clockwise polygons for plain areas, or oriented boundary
/// loops whose winding counts covering layers (silhouette loops); clockwise input subtracts.
///
/// Clipper works on 64-bit integers: the window is mapped onto [0, 2^kResolutionBits] along its longer
/// side. Rounding moves each vertex by at most half a grid step, that is 2^-41 of the window's size,
/// so the union's area moves by at most (boundary length) * 2^-41 * (window size): for a square panel
/// and a shadow boundary of four panel sides, 5e-12 of the panel area, well inside the 1e-9 the exact
/// tests ask for. 2^40 is far below Clipper's 2^62 coordinate limit and leaves 12 bits of the double
/// mantissa for Clipper's floating-point intersection arithmetic.
///
/// Not allocation-free: Clipper allocates its edge lists on each run. The solver takes this path only
/// when the shadow is not a single convex polygon.
class PolygonUnion {
 public:
  static constexpr int kResolutionBits = 40;

  PolygonUnion();
  ~PolygonUnion();
  PolygonUnion(const PolygonUnion&) = delete;
  PolygonUnion& operator=(const PolygonUnion&) = delete;
  PolygonUnion(PolygonUnion&&) noexcept;
  PolygonUnion& operator=(PolygonUnion&&) noexcept;

  /// Starts a new union inside `window` (which must have a positive area).
  void reset(const Box2& window);
  /// Adds one closed polygon, kept with its orientation. Parts outside the window are clipped away.
  void add(std::span<const Vec2> polygon);
  /// Adds one closed polygon to take away: compute() then gives the union of add()'s polygons minus
  /// the set where subtract()'s polygons have a positive winding sum (a face minus its shadow).
  void subtract(std::span<const Vec2> polygon);
  /// Polygons added since reset() that kept some part inside the window (subtract()'s not counted).
  int size() const;
  /// The union (less what was subtracted), as rings with outer boundaries counter-clockwise and
  /// holes clockwise.
  void compute(ShadowRegion& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace umbra
