#pragma once
// 2D clipping for the contour projection: the paper's convex-polygon intersection (section III.C,
// steps 6.3-6.5) and the two line clippers it compares (section VI.D Cohen-Sutherland, section VII
// the convex-polygon clipper with its early exit at two intersection points), plus
// Sutherland-Hodgman polygon clipping and a convex hull.
//
// Each function has one job on the solver's path, so none is kept only for comparison:
//   outcode                  quick rejects of whole occluders and triangles against the panel
//   clip_segment_to_box      (Cohen-Sutherland / Liang-Barsky) the edges of the projected silhouette vs the panel
//   clip_segment_to_convex   (section VII) the edges of the panel vs the projected silhouette
//   intersect_convex_with_box  steps 6.3-6.5 built from the two clippers and the hull
//   clip_polygon_to_box      (Sutherland-Hodgman) non-convex loops and triangles vs the panel,
//                            before they reach the polygon library's integer grid
//   convex_hull              step 6.5's sort, and the projection of a convex body cut by a plane
//
// All functions write into caller-owned vectors and allocate only when those must grow, so the
// solver's steady state does not allocate. Coordinates are any consistent 2D frame; the solver
// uses the panel's (s, t) in metres.

#include "umbra/model/geometry.hpp"

#include <span>
#include <vector>

namespace umbra {

/// Axis-aligned clip window (the panel rectangle in panel coordinates).
using Box2 = Eigen::AlignedBox2d;

/// Cohen-Sutherland region-code bits, in the paper's order (bit 1 = above ... bit 4 = left).
enum OutcodeBit : unsigned {
  kOutAbove = 1u,  ///< y > y_max
  kOutBelow = 2u,  ///< y < y_min
  kOutRight = 4u,  ///< x > x_max
  kOutLeft = 8u,   ///< x < x_min
};

/// Cohen-Sutherland region code of p against the window; 0 means inside or on the boundary.
unsigned outcode(const Vec2& p, const Box2& window);

/// Line clipping against the window (paper section VI.D, Fig. 4): Cohen-Sutherland outcodes for
/// the trivial accept and reject, Liang-Barsky's parametric form for the crossing points. Returns
/// false when no part of [a, b] lies in the closed window; otherwise a and b are replaced by the
/// endpoints of the visible part (unchanged where they were inside, inside the window always).
bool clip_segment_to_box(Vec2& a, Vec2& b, const Box2& window);

/// The paper's section VII clipper: the visible part of segment [p, q] in a convex polygon.
/// Each vertex is classified by the sign of o_i = a x_i + b y_i + c on the line through p and q;
/// intersection points are computed only on polygon edges whose ends have opposite signs, and the
/// scan stops at the second intersection point (Theorem 2: a line meets a convex polygon at most
/// twice). Points of the line outside [p, q] are then dropped. Returns false when nothing is
/// visible; a line that only touches the polygon gives p == q at the touching point.
/// Precondition: `convex` is strictly convex (no three collinear vertices, as convex_hull() makes
/// it), in either orientation; otherwise the early exit may stop at a collinear middle vertex.
bool clip_segment_to_convex(Vec2& p, Vec2& q, std::span<const Vec2> convex);

/// Sutherland-Hodgman clipping of any closed polygon (convex or not, either orientation, possibly
/// self-intersecting) against the window. Inside the window the result has the same winding number
/// as the input everywhere, which is all the union and the area need; it may have zero-width
/// spikes along the window's sides. Polygons entirely inside are copied and polygons entirely
/// outside one side are dropped from their outcodes alone. `out` gets fewer than 3 points when
/// nothing is left; `scratch` is a work buffer.
void clip_polygon_to_box(std::span<const Vec2> polygon, const Box2& window, std::vector<Vec2>& out,
                         std::vector<Vec2>& scratch);

/// Convex hull by Andrew's monotone chain: counter-clockwise, strictly convex (collinear and
/// duplicate points removed), no repeated first vertex. `points` is sorted in place. Fewer than
/// three distinct points, or all collinear, give a hull of fewer than three vertices.
void convex_hull(std::vector<Vec2>& points, std::vector<Vec2>& hull);

/// convex_hull() of points[0, split) and points[split, end) together, the same hull, faster when
/// each part is a convex polygon in order (either orientation): each is then sorted in O(n) and the
/// two merged. `points` ends sorted (and may have swapped storage with `scratch`, which may be the
/// same vector as `hull`).
void convex_hull_of_parts(std::vector<Vec2>& points, size_t split, std::vector<Vec2>& hull, std::vector<Vec2>& scratch);

/// The paper's steps 6.3-6.5: intersection of a convex polygon with the window.
/// Candidate vertices are collected from both sides: the visible parts of the polygon's edges in the
/// window (Cohen-Sutherland; gives the polygon's vertices inside the window and the edge-edge
/// intersections) and the visible parts of the window's edges in the polygon (section VII; gives
/// the window corners inside the polygon and the same edge-edge intersections again). Every vertex
/// of the intersection is among them and every candidate lies on its boundary, so their convex hull
/// (the step 6.5 sort) is the intersection. Collinear edges, shared vertices and touching polygons
/// need no special case: they only add duplicate or collinear candidates, which the hull removes.
/// `convex` must be strictly convex (see clip_segment_to_convex); `out` is counter-clockwise, with
/// fewer than 3 vertices when the intersection has no area.
void intersect_convex_with_box(std::span<const Vec2> convex, const Box2& window, std::vector<Vec2>& candidates,
                               std::vector<Vec2>& out);

/// Signed area of a closed ring by the shoelace formula, positive when counter-clockwise.
double ring_signed_area(std::span<const Vec2> ring);

}  // namespace umbra
