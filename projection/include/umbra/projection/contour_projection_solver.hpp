#pragma once
// Algorithm 2: exact shadows by contour-edge projection (paper section III, per-cell detail after
// sections VI-VII). For each panel, every occluder (each body part, every other panel) is cut at the
// panel's plane so that only what lies on the Sun side counts, projected along the Sun onto the
// panel's plane in the panel's own (s, t) frame, and intersected with the panel rectangle. A convex
// body gives one convex polygon (its silhouette loop), intersected with the paper's method; anything
// else goes through a polygon union (Clipper 6). The per-cell fractions are exact areas.
//
// Dependencies stay behind this wall: the header includes no Clipper header and umbra_projection
// links Clipper 6 (libpolyclipping) PRIVATE.

#include "umbra/model/illumination.hpp"
#include "umbra/model/spacecraft.hpp"
#include "umbra/projection/shadow_region.hpp"

#include <array>
#include <iosfwd>
#include <memory>
#include <string_view>
#include <vector>

namespace umbra {

/// How the solver turns one body part into a shadow; decided once per part in the constructor.
enum class OccluderPath {
  /// Closed, consistently wound and convex: one silhouette loop, one convex polygon, the paper's
  /// convex intersection with the panel (steps 3, 5, 6); no polygon library, no allocation.
  convex,
  /// Closed and consistently wound but not convex: the silhouette loops, projected, have a winding
  /// number that counts the lit faces above each point, so their union (Clipper) is the shadow; cut
  /// by the panel's plane, the loops of the lit faces' contour and cut (ContourShadow, lit only).
  silhouette_union,
  /// Open, non-manifold or inconsistently wound: every face that is not edge-on counts, oriented to
  /// project counter-clockwise (a triangle blocks light from either side), through the loops of
  /// the edges where those orientations do not cancel and of the plane cut (ContourShadow, all
  /// faces); never face by face, except as the fallback if the loops do not close.
  face_union,
};

std::ostream& operator<<(std::ostream& os, OccluderPath path);

/// The contour-projection solver bound to one spacecraft (copied in: the solver owns its data).
/// The constructor decides each part's path and builds the silhouette extractors and, for parts that
/// are not convex, the ContourShadow hierarchy (edge adjacency comes from TriangleMesh, built when
/// the mesh was made). solve() then costs, per panel and part, O(silhouette + cross-section) for a
/// convex part whose traced silhouette certifies itself (the loop followed from the last step's
/// start, SilhouetteExtractor::trace_convex), about O(contour x log faces) through the hierarchy
/// for the others; with cells, O(boundary cells + N) plus one write of the M x N fractions.
///
/// With SolveOptions::faces, each receiver the Sun faces (receiver.hpp) is shaded the same way, one
/// plane of its triangles at a time: the plane's bounding rectangle stands in for the panel, and the
/// lit set is the plane's triangles minus that shadow (Clipper), whose rings give the lit area and
/// centroid exactly. A panel's front reuses the panel's shadow; faces off costs nothing.
///
/// Not thread-safe (solve() reuses scratch buffers); use one solver per thread. A convex-only scene
/// allocates nothing in the steady state; a step that needs the polygon union allocates inside Clipper.
class ContourProjectionSolver final : public ShadowSolver {
 public:
  explicit ContourProjectionSolver(const Spacecraft& spacecraft);
  ~ContourProjectionSolver() override;

  ContourProjectionSolver(const ContourProjectionSolver&) = delete;
  ContourProjectionSolver& operator=(const ContourProjectionSolver&) = delete;
  ContourProjectionSolver(ContourProjectionSolver&&) noexcept;
  ContourProjectionSolver& operator=(ContourProjectionSolver&&) noexcept;

  std::string_view method() const override { return "projection"; }

  /// The exact shadow of each panel from the last solve(), in scenario panel order, in that panel's
  /// (s, t) frame [m]. A panel the Sun does not reach (Sun behind it, in its plane, or full
  /// eclipse) holds the whole panel rectangle, matching its shadow_area_m2. Empty before solve().
  const std::vector<ShadowRegion>& last_shadow() const;

  /// Per receiver (receivers() order), the exact light-shadow boundary inside it from the last
  /// solve() with SolveOptions::faces, as body-frame segments: the lit set's edges that do not run
  /// along the receiver's own outline. Empty for a receiver fully lit, fully shaded or facing away,
  /// and as a whole after a solve() without faces. Each of the receiver's triangles takes it whole
  /// in triangle_sample_area_bound() (receiver.hpp), the bound on a sampled lit area.
  const std::vector<std::vector<std::array<Vec3, 2>>>& last_face_boundary() const;
  /// Per receiver, the same solve()'s lit set as body-frame rings in the receiver's planes (outer
  /// rings counter-clockwise seen from the receiving side, holes clockwise), for a renderer. Empty
  /// where nothing is lit.
  const std::vector<std::vector<std::vector<Vec3>>>& last_face_lit_polygons() const;

  /// The path chosen for body part `part` (index into Spacecraft::parts).
  OccluderPath occluder_path(int part) const;

 private:
  /// The exact shadow of every panel the Sun reaches, against the panels at the step's pose.
  void solve_lit_panels(const SolveStep& step, Illumination& out) override;
  /// The lit area and centroid of every receiver the Sun faces (SolveStep::face_lit), each plane of
  /// it shaded by the same occluder pass as a panel.
  void solve_lit_faces(const SolveStep& step, Illumination& out);

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace umbra
