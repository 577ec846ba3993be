// The occluder pass of ContourProjectionSolver: the exact shadow on one frame's window (a panel, or a
// receiver's plane) of every body part, by its path (convex, silhouette union, face union), and of
// every other panel, each cut at the frame's plane first.
#include "internal/contour_projection_impl.hpp"

#include "internal/clip.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>

namespace umbra {

using projection_internal::Extent;

Extent ContourProjectionSolver::Impl::extent_of(const PartState& part, const PanelFrame& frame) {
  if (part.mesh->empty()) return Extent::behind;
  // The bounding box holds the part, so the box's heights bound the part's, and the shadow of the
  // box's part above the plane holds the part's (box_shadow_outcode): O(1) settles most parts, a
  // part the plane cuts (a wing hinged on the bus) too.
  double h_min = std::numeric_limits<double>::infinity();
  double h_max = -h_min;
  for (const Vec3& c : part.box_corners) {
    const double h = frame.height(c);
    h_min = std::min(h_min, h);
    h_max = std::max(h_max, h);
  }
  if (h_max <= frame.eps) return Extent::behind;
  if (box_shadow_outcode(frame, part.box_corners.front(), part.box_corners.back(), frame.window_margin()) != 0) {
    return Extent::misses;
  }
  return h_min > frame.eps ? Extent::front : Extent::straddles;
}

void ContourProjectionSolver::Impl::compute_local(const PartState& part, const PanelFrame& frame) {
  const auto& vertices = part.mesh->vertices();
  const auto& welded = part.mesh->welded_index();
  // Faces index raw vertices; coincident raw vertices share the welded representative's value.
  for (int w : part.used_vertices) local[w] = frame.local(vertices[w]);
  for (size_t i = 0; i < vertices.size(); ++i) {
    if (welded[i] != static_cast<int>(i)) local[i] = local[welded[i]];
  }
}

const ContourLoops& ContourProjectionSolver::Impl::loops_of(PartState& part) {
  if (!part.loops_current) {
    part.extractor->extract(sun, part.loops);
    part.loops_current = true;
    part.classified_current = true;
  }
  return part.loops;
}

const ContourLoops* ContourProjectionSolver::Impl::traced_loop_of(PartState& part) {
  if (!part.traced_current) {
    part.traced_ok = part.extractor->trace_convex(sun, part.traced);
    part.traced_current = true;
  }
  return part.traced_ok ? &part.traced : nullptr;
}

std::span<const FaceSide> ContourProjectionSolver::Impl::sides_of(PartState& part) {
  if (!part.classified_current) {
    part.extractor->classify(sun);
    part.classified_current = true;
  }
  return part.extractor->face_sides();
}

void ContourProjectionSolver::Impl::start_union(const PanelFrame& frame) {
  if (union_active) return;
  polygon_union.reset(frame.window);
  union_active = true;
}

void ContourProjectionSolver::Impl::add_convex_piece(const PanelFrame& frame, size_t split) {
  // `points` holds the projection's candidate vertices; its hull is the projection of the convex
  // occluder, strictly convex as the section VII clipper needs.
  if (split < points.size()) {
    convex_hull_of_parts(points, split, hull, candidates);
  } else {
    convex_hull(points, hull);
  }
  if (hull.size() < 3) return;  // edge-on: no area
  intersect_convex_with_box(hull, frame.window, candidates, piece);
  if (piece.size() >= 3) convex_pieces.add_ring(piece);
}

void ContourProjectionSolver::Impl::clip_to_sun_side(std::span<const Vec3> in, const PanelFrame& frame,
                                                     std::vector<Vec2>& out) const {
  // Sutherland-Hodgman against the half-space h > eps, in (a_u, a_v, h): the map to the panel is
  // affine, so cutting before projecting equals cutting the 3D polygon at the plane h = eps.
  out.clear();
  const size_t n = in.size();
  Vec3 prev = in[n - 1];
  double d_prev = prev.z() - frame.eps;
  for (size_t i = 0; i < n; ++i) {
    const Vec3& cur = in[i];
    const double d_cur = cur.z() - frame.eps;
    if ((d_prev > 0.0) != (d_cur > 0.0)) {
      Vec3 x = prev + (cur - prev) * (d_prev / (d_prev - d_cur));
      x.z() = frame.eps;
      out.push_back(frame.project(x));
    }
    if (d_cur > 0.0) out.push_back(frame.project(cur));
    prev = cur;
    d_prev = d_cur;
  }
}

void ContourProjectionSolver::Impl::add_convex_body(PartState& part, const PanelFrame& frame) {
  const Extent extent = extent_of(part, frame);
  if (extent == Extent::behind || extent == Extent::misses) return;
  const TriangleMesh& mesh = *part.mesh;
  points.clear();
  const ContourLoops* traced = traced_loop_of(part);
  if (extent == Extent::front) {
    // Steps 3 and 5: the silhouette loop of a convex body, projected, is the boundary of its shadow.
    const ContourLoops& loops = traced != nullptr ? *traced : loops_of(part);
    if (loops.closed && loops.loop_count() == 1) {
      for (int v : loops.loop(0)) points.push_back(frame.project(frame.local(mesh.vertices()[v])));
    } else {
      // No single loop (a body so thin that every face is edge-on): the hull of all vertices is the
      // projection of a convex body all the same.
      for (int v : part.used_vertices) points.push_back(frame.project(frame.local(mesh.vertices()[v])));
    }
  } else if (traced != nullptr && add_cut_convex_traced(part, *traced, frame)) {
    // The loop's points and the ring's, each a convex polygon in order: hulled by merging.
    if (points.empty()) return;
    add_convex_piece(frame, cut_split);
    return;
  } else {
    points.clear();
    // The body crosses the panel's plane: only its part on the Sun side, body ∩ {h > eps}, casts a
    // shadow. That part is convex with vertices the body's vertices above the plane and the points
    // where edges cross it; the projection of a convex polytope is the hull of its projected vertices.
    // Of the body's vertices above the plane only those on its rim (tangent to a line along the Sun)
    // can be hull vertices: any other has the body's interior just before or behind it along the
    // Sun, still above the plane, so it projects inside. A rim vertex either has lit and unlit faces
    // around it, and the silhouette loop passes through it, or belongs to an edge-on face. Hulling
    // those and the crossings, not every vertex above the plane, keeps the sort to the boundary.
    const ContourLoops& loops = loops_of(part);
    compute_local(part, frame);
    bool any_above = false;
    for (int v : part.used_vertices) any_above = any_above || local[v].z() > frame.eps;
    if (!any_above) return;
    if (loops.closed && loops.loop_count() == 1) {
      for (int v : loops.loop(0)) {
        if (local[v].z() > frame.eps) points.push_back(frame.project(local[v]));
      }
      const std::span<const FaceSide> sides = part.extractor->face_sides();
      const auto& faces = mesh.faces();
      for (size_t f = 0; f < faces.size(); ++f) {
        if (sides[f] != FaceSide::edge_on) continue;
        for (int v : faces[f]) {
          if (local[v].z() > frame.eps) points.push_back(frame.project(local[v]));
        }
      }
    } else {
      for (int v : part.used_vertices) {
        if (local[v].z() > frame.eps) points.push_back(frame.project(local[v]));
      }
    }
    for (const MeshEdge& e : mesh.edges()) {
      const Vec3& a = local[e.v0];
      const Vec3& b = local[e.v1];
      const double da = a.z() - frame.eps;
      const double db = b.z() - frame.eps;
      if ((da > 0.0) == (db > 0.0)) continue;
      Vec3 x = a + (b - a) * (da / (da - db));
      x.z() = frame.eps;
      points.push_back(frame.project(x));
    }
  }
  add_convex_piece(frame);
}

void ContourProjectionSolver::Impl::add_face(const TriangleMesh::Face& face, const PanelFrame& frame) {
  const std::array<Vec3, 3> tri = {local[face[0]], local[face[1]], local[face[2]]};
  if (tri[0].z() <= frame.eps && tri[1].z() <= frame.eps && tri[2].z() <= frame.eps) return;
  clip_to_sun_side(tri, frame, polygon);
  const double area = ring_signed_area(polygon);
  if (area == 0.0) return;
  // A face blocks light whichever way it is wound: give every face the union's positive orientation.
  if (area < 0.0) std::reverse(polygon.begin(), polygon.end());
  polygon_union.add(polygon);
}

void ContourProjectionSolver::Impl::add_union_body(PartState& part, const PanelFrame& frame) {
  const Extent extent = extent_of(part, frame);
  if (extent == Extent::behind || extent == Extent::misses) return;
  // The part's sub-mesh boxes next: when none can shade the panel, neither the contour nor the
  // loops are needed for it.
  if (!part.contour->may_reach(frame, frame.window_margin())) return;
  start_union(frame);
  // The loops of the contour edges and cut segments, whose positive winding is the union of the
  // counted faces' projections. For a closed, consistently wound part wholly in front of the panel
  // these are the silhouette loops (the lit surface's boundary); the hierarchy finds them without
  // a pass over every face.
  // The first receiver of a step that needs the part's contour walks only what can shade it
  // (classify_for); a second takes the whole contour, which every later one shares. When the last
  // step took the whole contour and the Sun moved little, updating it serves every receiver.
  if (!part.contour_current) {
    if (!part.contour_for_one && !part.contour->would_update(sun)) {
      part.contour->classify_for(sun, frame);
      part.contour_for_one = true;
    } else {
      part.contour->classify(sun);
      part.contour_current = true;
    }
  }
  contour_loops.clear();
  bool closed = part.contour->loops(frame, contour_loops);
  if (!closed && part.contour->work().incremental) {
    // The loops close whenever the contour is the walk's; if an updated one does not, walk again.
    part.contour->classify_from_scratch(sun);
    contour_loops.clear();
    closed = part.contour->loops(frame, contour_loops);
  }
  if (closed) {
    for (int r = 0; r < contour_loops.ring_count(); ++r) polygon_union.add(contour_loops.ring(r));
    return;
  }
  add_faces_one_by_one(part, frame);
}

// The fallback when the contour arcs do not chain (never expected): every counted face into the union.
void ContourProjectionSolver::Impl::add_faces_one_by_one(PartState& part, const PanelFrame& frame) {
  const TriangleMesh& mesh = *part.mesh;
  compute_local(part, frame);
  const std::span<const FaceSide> sides = sides_of(part);
  // Closed and consistently wound (here: crossing the plane): the lit faces suffice, because a ray
  // from a shadowed panel point leaves the body's Sun-side part through a lit face, which lies at
  // least as far on the Sun side as where the ray entered. Otherwise every face that is not edge-on
  // counts, lit or backlit: for an open or inconsistently wound mesh the sides mean nothing.
  const bool lit_only = part.path == OccluderPath::silhouette_union;
  const auto& faces = mesh.faces();
  for (size_t f = 0; f < faces.size(); ++f) {
    const FaceSide side = sides[f];
    if (side == FaceSide::edge_on || (lit_only && side != FaceSide::lit)) continue;
    add_face(faces[f], frame);
  }
}

void ContourProjectionSolver::Impl::add_panel_occluder(const Panel& occluder, const PanelFrame& frame) {
  // A panel is a flat rectangle that blocks light from both sides: a convex occluder with four
  // vertices, cut at the receiving panel's plane like a body.
  const std::array<Vec3, 4> corners = occluder.corners();
  std::array<Vec3, 4> l;
  bool any_front = false;
  for (int c = 0; c < 4; ++c) {
    l[c] = frame.local(corners[c]);
    any_front |= l[c].z() > frame.eps;
  }
  if (!any_front) return;
  clip_to_sun_side(l, frame, points);
  add_convex_piece(frame);
}

// The exact shadow inside frame's window from every body part and every panel but `skip_panel`
// (the receiver itself, or -1), cut at the frame's plane: one pass for panels and for receivers,
// whose frame is their plane's bounding rectangle.
void ContourProjectionSolver::Impl::shadow_on(const PanelFrame& frame, int skip_panel, ShadowRegion& region) {
  convex_pieces.clear();
  union_active = false;
  for (PartState& part : parts) {
    if (part.path == OccluderPath::convex) {
      add_convex_body(part, frame);
    } else {
      add_union_body(part, frame);
    }
  }
  for (size_t j = 0; j < posed->size(); ++j) {
    if (static_cast<int>(j) != skip_panel) add_panel_occluder((*posed)[j], frame);
  }
  // One convex piece is the whole shadow (the paper's case, no library). Several pieces, or any
  // non-convex occluder, overlap in ways only a union settles.
  if (!union_active && convex_pieces.ring_count() <= 1) {
    if (convex_pieces.ring_count() == 1) region.add_ring(convex_pieces.ring(0));
    return;
  }
  start_union(frame);
  for (int r = 0; r < convex_pieces.ring_count(); ++r) polygon_union.add(convex_pieces.ring(r));
  polygon_union.compute(region);
}

}  // namespace umbra
