#pragma once
// The shadow of any mesh (open, non-convex, inconsistently wound, cut by the panel's plane) as the
// oriented loops of its contour edges, for the positive-winding union: the general path of
// Algorithm 2, at a cost that follows the outline instead of the faces.

#include "umbra/model/mesh.hpp"
#include "umbra/projection/panel_frame.hpp"
#include "umbra/projection/shadow_region.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace umbra {

/// Builds, for one mesh and one panel, closed oriented loops in the panel's (s, t) frame whose
/// winding number at every point counts the counted faces' parts above the panel's plane (h > eps)
/// that project onto it. The set where it is positive is the union of those projections, which is
/// the mesh's shadow: the caller fills the loops with the positive rule (PolygonUnion).
///
/// Why the loops are exact. Give each counted face the orientation that projects counter-clockwise
/// (its stored winding when its normal faces the Sun, reversed otherwise) and cut it at h = eps: the
/// sum of the cut faces' boundaries has the sum of their winding numbers. In that sum an edge
/// shared by two counted faces that traverse it in opposite directions cancels, so what remains is:
/// edges between faces of opposite orientation (the contour: lit against backlit, or a flip of the
/// stored winding), edges next to an uncounted (edge-on) face, boundary and non-manifold edges, each
/// cut at the plane, and the cut segments of the faces that straddle the plane. Those arcs, chained
/// at shared vertices and crossing points, are the loops; no face is unioned one by one.
///
/// Cost. One bounding-volume hierarchy of the faces, built once, carries for each node its box, a
/// cone that holds its faces' normals, and its "seam": the half-edges whose twin lies outside the
/// node (or has none, or runs the same way). classify() walks it from the root: a node whose cone
/// lies wholly on one side of the plane across the Sun has one orientation for all its faces, so
/// its inner edges cancel and only its seam is looked at; only nodes the contour passes through are
/// opened down to their faces. loops() then touches the contour arcs and, through the boxes, only
/// the faces whose boxes straddle the plane. Both follow the outline, not the face count.
class ContourShadow {
 public:
  /// Which faces count. `all`: every face not edge-on, for open or inconsistently wound meshes (a
  /// triangle blocks light from either side). `lit_only`: the faces whose outward normal faces the
  /// Sun, for a closed, consistently wound mesh (`outward_sign` +1 when its stored normals point out,
  /// -1 when in): a ray from the panel leaves the body's Sun-side part through a lit face.
  enum class Counted { all, lit_only };

  /// Faces with |cos| to the Sun at or below this are edge-on and not counted (as
  /// SilhouetteExtractor::kEdgeOnCos).
  static constexpr double kEdgeOnCos = 1e-12;

  /// Bound to `mesh`, which must outlive it. Builds the twin table and the face hierarchy.
  ContourShadow(const TriangleMesh& mesh, Counted counted, int outward_sign = 1);

  /// Per step: the contour half-edges toward `sun_body` (unit), through the normal cones.
  void classify(const Vec3& sun_body);
  /// The same set by one pass over every face (the reference classify() is checked against).
  void classify_every_face(const Vec3& sun_body);
  /// The contour half-edges of the last classify(), in no particular order.
  const std::vector<int>& contour() const { return contour_; }

  /// Per panel, after classify(): appends the loops, projected to the panel's (s, t), to `out` (as
  /// rings; they may overlap and wind several times). False when the arcs do not close into loops
  /// (never expected; the caller then falls back to a face-by-face union).
  bool loops(const PanelFrame& frame, ShadowRegion& out);

  /// Contour half-edges of the last classify() and straddling faces of the last loops().
  size_t contour_half_edges() const { return contour_.size(); }
  size_t cut_faces() const { return cut_faces_; }

 private:
  struct Node {
    Vec3 center;
    Vec3 half;
    int first = 0;  // leaf: faces order_[first, first + count); inner: the left child
    int count = 0;  // 0 for an inner node
    int right = -1;  // inner: the right child
    int face_begin = 0;  // faces order_[face_begin, face_end) under this node
    int face_end = 0;
    Vec3 cone_axis = Vec3::UnitZ();
    double cone_angle = 4.0;  // half-angle [rad]; above pi the cone holds every direction
    int seam_begin = 0;       // seam_[seam_begin, seam_end)
    int seam_end = 0;
  };
  int build(int begin, int end, std::vector<Vec3>& centroids);
  int vertex_of(int h) const { return welded_[faces_[h / 3][h % 3]]; }
  int node_of_crossing(int edge) const { return vertex_count_ + edge; }
  void build_cones_and_seams();
  int orientation(int f);
  void add_contour_of_face(int f);
  double height(int v, const PanelFrame& frame);
  Vec2 position(int node, const PanelFrame& frame);
  void add_arc(int from, int to);
  void add_face_cut(int f, const PanelFrame& frame);
  bool chain(const PanelFrame& frame, ShadowRegion& out);

  const TriangleMesh* mesh_;
  const std::vector<TriangleMesh::Face>& faces_;
  const std::vector<int>& welded_;
  Counted counted_;
  int outward_sign_;
  int vertex_count_ = 0;
  std::vector<int> twins_;
  std::vector<std::uint8_t> twin_same_direction_;  // per half-edge: the twin runs the same way
  std::vector<Node> nodes_;
  std::vector<int> order_;  // faces in hierarchy order
  Vec3 center_ = Vec3::Zero();
  double scale_ = 0.0;

  std::vector<int> seam_;

  // Per step.
  unsigned step_now_ = 0;
  std::vector<unsigned> orientation_stamp_;
  Vec3 sun_ = Vec3::UnitZ();
  std::vector<signed char> orientation_;  // per face: +1 stored winding, -1 reversed, 0 not counted
  std::vector<int> contour_;              // contour half-edges

  // Per panel; node arrays are indexed by vertex, then by V + edge (crossing points), valid when
  // their stamp is current. A crossing point's position is computed from its edge each time it is
  // needed, so both faces of the edge see the same point.
  unsigned stamp_now_ = 0;
  std::vector<unsigned> height_stamp_;
  std::vector<double> height_;
  std::vector<unsigned> node_stamp_;
  std::vector<int> first_out_;
  std::vector<std::array<int, 2>> arcs_;
  std::vector<int> next_out_;
  std::vector<char> used_;
  std::vector<int> stack_;
  std::vector<Vec2> ring_;
  size_t cut_faces_ = 0;
};

}  // namespace umbra
