#pragma once
// What the files of ContourProjectionSolver share: the solver's state (Impl) and each body part's
// (PartState). The solver is set up and steps its panels in contour_projection_solver.cpp, casts
// the occluders' shadow on a frame in contour_projection_occluders.cpp (the cut of a convex part
// from its traced silhouette in contour_projection_convex_cut.cpp), and shades the face receivers
// in contour_projection_faces.cpp.

#include "internal/cell_coverage.hpp"
#include "internal/contour_shadow.hpp"
#include "internal/panel_frame.hpp"
#include "internal/polygon_union.hpp"
#include "internal/receiver_plane.hpp"
#include "internal/silhouette.hpp"
#include "umbra/projection/contour_projection_solver.hpp"
#include "umbra/projection/shadow_region.hpp"

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace umbra {

namespace projection_internal {

// Where a body part lies relative to one panel, from its bounding box first.
enum class Extent { behind, misses, front, straddles };

struct PartState {
  const TriangleMesh* mesh = nullptr;
  OccluderPath path = OccluderPath::face_union;
  std::optional<SilhouetteExtractor> extractor;
  std::optional<ContourShadow> contour;  // non-convex parts: the shadow from contour edges
  bool contour_current = false;  // the whole contour toward this step's Sun
  bool contour_for_one = false;  // a receiver's own contour was taken this step (classify_for)
  ContourLoops loops;
  std::vector<int> used_vertices;  // welded representatives referenced by faces
  std::array<Vec3, 8> box_corners;
  bool loops_current = false;
  bool classified_current = false;
  ContourLoops traced;  // SilhouetteExtractor::trace_convex(), convex parts only
  bool traced_ok = false;
  bool traced_current = false;
};

}  // namespace projection_internal

struct ContourProjectionSolver::Impl {
  using Extent = projection_internal::Extent;
  using PartState = projection_internal::PartState;

  Spacecraft spacecraft;
  std::vector<PartState> parts;
  const std::vector<Panel>* posed = nullptr;  // panels at the current step's pose (ShadowSolver's)
  std::vector<ShadowRegion> shadows;
  double sun_side_tol = 0.0;
  Vec3 sun = Vec3::UnitZ();

  // Scratch, reused across panels and steps.
  std::vector<Vec3> local;      // per vertex (a_u, a_v, h) for the current panel
  std::vector<unsigned> stamp;  // add_cut_convex_traced(): local[v] is current when stamp[v] == stamp_now
  unsigned stamp_now = 0;
  size_t cut_split = 0;  // add_cut_convex_traced(): points before it are the loop's, after it the ring's
  std::vector<Vec2> points, hull, candidates, piece, polygon;
  ShadowRegion convex_pieces;
  ShadowRegion contour_loops;  // ContourShadow::loops() of one part
  PolygonUnion polygon_union;
  bool union_active = false;
  CellCoverage coverage;

  // Face receivers: per receiver its planes (body faces framed once here; a panel side's one plane
  // at each step's pose), and the last step's boundary and lit rings, per receiver.
  std::vector<std::vector<ReceiverPlane>> receiver_planes_of;
  std::vector<std::vector<std::array<Vec3, 2>>> face_boundary;
  std::vector<std::vector<std::vector<Vec3>>> face_lit_rings;
  // Per receiver: its boundary and lit rings are still to be made from this step's panel shadow
  // (a shaded panel front, whose area and centroid need no polygon operation): made when read.
  std::vector<int> face_rings_pending;  // the panel whose shadow it is, or -1
  ShadowRegion face_shadow, face_lit;
  PolygonUnion lit_union;

  // The Earth's light (contour_projection_earth.cpp): each panel side as one plane (2k front, 2k + 1
  // back) at the step's pose, each body-face plane's unshadowed area, and the running sums per
  // panel side and per receiver over the step's directions.
  std::vector<ReceiverPlane> earth_sides;
  std::vector<std::vector<double>> plane_area_of;  // per receiver, per plane: its triangles' area [m^2]
  std::vector<std::vector<char>> plane_is_rect_of;  // per receiver, per plane: the area is the rectangle's
  std::vector<BandIrradiance> earth_side_sum, earth_face_sum;
  std::vector<char> side_shadable;                 // per panel side: can_be_shaded()
  std::vector<std::vector<char>> plane_shadable_of;  // per receiver, per plane: can_be_shaded()
  ShadowRegion earth_shadow;

  explicit Impl(const Spacecraft& sc);
  void frame_receivers(const std::vector<Receiver>& receivers);
  void solve_face(const Receiver& receiver, int r, const ShadowRegion* known_shadow, FaceIllumination& out);
  void lit_of_plane(const ReceiverPlane& plane, const ShadowRegion& shadow, int r);
  void make_pending_face_rings();
  void solve_earth(const SolveStep& step, Illumination& out);
  double lit_area_along(const Vec3& direction, const ReceiverPlane& plane, int skip_panel, bool whole_rect,
                        double whole);
  void invalidate_part_caches();
  bool can_be_shaded(const ReceiverPlane& plane, int skip_panel) const;
  static void add_lit_rings(const ShadowRegion& lit, const Panel& rect, std::vector<std::vector<Vec3>>& rings,
                            size_t& used);
  void shadow_on(const PanelFrame& frame, int skip_panel, ShadowRegion& region);
  Extent extent_of(const PartState& part, const PanelFrame& frame);
  void compute_local(const PartState& part, const PanelFrame& frame);
  const ContourLoops& loops_of(PartState& part);
  const ContourLoops* traced_loop_of(PartState& part);
  bool add_cut_convex_traced(PartState& part, const ContourLoops& loop, const PanelFrame& frame);
  std::span<const FaceSide> sides_of(PartState& part);
  void add_convex_body(PartState& part, const PanelFrame& frame);
  void add_union_body(PartState& part, const PanelFrame& frame);
  void add_faces_one_by_one(PartState& part, const PanelFrame& frame);
  void add_panel_occluder(const Panel& occluder, const PanelFrame& frame);
  void add_face(const TriangleMesh::Face& face, const PanelFrame& frame);
  void clip_to_sun_side(std::span<const Vec3> local_polygon, const PanelFrame& frame, std::vector<Vec2>& out) const;
  void add_convex_piece(const PanelFrame& frame, size_t split = static_cast<size_t>(-1));
  void start_union(const PanelFrame& frame);
};

}  // namespace umbra
