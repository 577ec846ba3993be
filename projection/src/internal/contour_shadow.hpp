#pragma once
// The shadow of any mesh (open, non-convex, inconsistently wound, cut by the panel's plane) as the
// oriented loops of its contour edges, for the positive-winding union: the general path of
// Algorithm 2, at a cost that follows the outline instead of the faces.

#include "internal/panel_frame.hpp"
#include "umbra/model/mesh.hpp"
#include "umbra/projection/shadow_region.hpp"

#include <array>
#include <cmath>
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
/// Cost. A cone hierarchy of the faces, built once by median splits of their normals (its nodes are
/// patches of the Gauss sphere), carries for each node a cone that holds its faces' normals, its
/// "cross" edges (the edges between a face of its left child and one of its right child: each
/// manifold edge is the cross edge of exactly one node, the lowest that holds both faces, or lies
/// inside a leaf) and its "special" half-edges (no twin, or a twin that runs the same way).
/// classify() walks it from the root: a node whose cone lies wholly on one side of the plane across
/// the Sun has one orientation for all its faces, so every edge inside it cancels and only its
/// specials are looked at; a node the terminator's great circle passes through looks at its cross
/// edges (none when both children are uniform alike) and opens its children. loops() then touches
/// the contour arcs and, through a second hierarchy of boxes in space, only the faces whose boxes
/// straddle the plane. Both follow the outline, not the face count.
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

  /// Bound to `mesh`, which must outlive it. Builds the twin table and the face hierarchies.
  /// `coherent_max_angle_deg`: the largest Sun step classify() updates the last contour across
  /// (kCoherentMaxAngleDeg; the benchmarks set others to measure the update against the walk).
  ContourShadow(const TriangleMesh& mesh, Counted counted, int outward_sign = 1,
                double coherent_max_angle_deg = kCoherentMaxAngleDeg);

  /// Per step: the contour half-edges toward `sun_body` (unit). When the last call's Sun is within
  /// the coherent angle (kCoherentMaxAngleDeg unless the constructor was given another), the last contour is updated across the faces whose orientation changed
  /// (those with normals between the two terminators, found through the normal cones); otherwise,
  /// or when more than an eighth of the faces changed, the cone walk starts from scratch.
  void classify(const Vec3& sun_body);
  /// The cone walk from the root, whatever the last step was (the fallback classify() takes, and
  /// what a caller takes when the loops of an incremental step do not close).
  void classify_from_scratch(const Vec3& sun_body);
  /// Largest angle between consecutive Suns across which classify() updates the last contour, by
  /// default. The update costs what the faces between the two terminators cost, the walk what the
  /// terminator's path through the hierarchy costs: over an orbit of the realistic scenes (bench
  /// contour.update<N> against contour.walk<N>, N steps an orbit) the update is cheaper at 0.32 deg
  /// a step (5 s steps in low orbit) and dearer at 1.3 and 3.8 deg (20 s and 60 s steps).
  static constexpr double kCoherentMaxAngleDeg = 1.0;
  /// Per panel, in place of classify() when one panel takes the contour this step: the contour
  /// toward `sun_body` without the parts that cannot matter to `frame`. The walk does not open the
  /// nodes whose faces' boxes lie wholly beyond one side of the window (outer_side() of the mesh's
  /// shadow; for a wing hinged on the bus, the side toward the body), and loops() then closes the
  /// arcs it keeps by chords beyond that side (see loops()). The result serves loops() for this
  /// frame only; the next classify() walks from scratch.
  void classify_for(const Vec3& sun_body, const PanelFrame& frame);
  /// Whether classify(sun_body) would update the last contour rather than walk from the root.
  bool would_update(const Vec3& sun_body) const { return coherent_ && coherent_sun_.dot(sun_body) >= coherent_min_cos_; }
  /// The same set by one pass over every face (the reference classify() is checked against).
  void classify_every_face(const Vec3& sun_body);
  /// The contour half-edges of the last classify(), in no particular order.
  const std::vector<int>& contour() const { return contour_; }

  /// Per panel, before classify(): false when no face's part above the plane can project onto the
  /// window grown by `margin`, decided on the box hierarchy (each node's box cut at the plane and
  /// projected, box_shadow_outcode; a node that cannot shade is not opened). The mesh then
  /// casts no shadow on this panel, and neither classify() nor loops() is needed for it. True as
  /// soon as one leaf's box may shade.
  bool may_reach(const PanelFrame& frame, double margin);

  /// Per panel, after classify() (or classify_for() with the same frame): appends the loops,
  /// projected to the panel's (s, t), to `out` (as rings; they may overlap and wind several times),
  /// exact inside the window. False when the arcs do not close into loops (never expected; the
  /// caller then falls back to a face-by-face union).
  ///
  /// Arcs that lie beyond one side of the window need not be the true ones. Any chain of arcs in
  /// the half-plane H beyond that side may be replaced by another chain in H with the same end
  /// points: the two differ by a cycle in H, which winds zero times around every point outside H,
  /// so every winding number inside the window stays. loops() therefore skips the plane cut of the
  /// boxes lying in H (and classify_for() the contour there) and joins the arcs it keeps at their
  /// loose ends, which then lie in H, by straight chords, which stay in it.
  bool loops(const PanelFrame& frame, ShadowRegion& out);

  /// Contour half-edges of the last classify() and straddling faces of the last loops().
  size_t contour_half_edges() const { return contour_.size(); }
  size_t cut_faces() const { return cut_faces_; }

  /// The work of the last classify() and loops(), for the benchmarks' account of where time goes.
  struct Work {
    size_t cone_nodes = 0;     ///< hierarchy nodes classify() visited
    size_t cross_edges = 0;    ///< cross edges of mixed nodes it looked at one by one
    size_t cross_chunks = 0;   ///< runs of cross edges whose cones it tested
    size_t special_edges = 0;  ///< special half-edges it looked at
    size_t leaf_faces = 0;     ///< faces of mixed leaves it classified one by one
    size_t box_nodes = 0;      ///< hierarchy nodes loops() tested against the plane
    size_t reach_nodes = 0;    ///< hierarchy nodes may_reach() tested against the window
    size_t outer_nodes = 0;    ///< nodes classify_for() and loops() left closed, lying beyond the window
    size_t chords = 0;         ///< chords loops() joined loose ends with
    size_t arcs = 0;           ///< arcs chained into loops
    bool incremental = false;  ///< classify() updated the last step's contour
    size_t changed_faces = 0;  ///< faces whose orientation changed since the last step (incremental)
    size_t abandoned_after = 0;  ///< an update given up after this many changed faces for the walk, or 0
  };
  const Work& work() const { return work_; }

 private:
  // A node of the cone hierarchy (classify()).
  struct Node {
    int first = 0;       // leaf: faces order_[first, first + count); inner: the left child
    int count = 0;       // 0 for an inner node
    int right = -1;      // inner: the right child
    int face_begin = 0;  // faces order_[face_begin, face_end) under this node
    int face_end = 0;
    Vec3 cone_axis = Vec3::UnitZ();
    double cone_cos = -1.0;  // cosine and sine of the cone's half-angle; cone_cos <= 0: wider than a
    double cone_sin = 1.0;   // half-space, never one orientation
    int cross_begin = 0;     // cross_[cross_begin, cross_end): half-edges from the left child's side
    int cross_end = 0;
    int chunk_begin = 0;  // chunks_[chunk_begin, chunk_end) cover its cross edges
    int chunk_end = 0;
    int special_begin = 0;  // special_[special_begin, special_end)
    int special_end = 0;
  };
  // A node of the box hierarchy (loops()), depth first: an inner node's left child follows it.
  struct BoxNode {
    std::array<float, 3> lo;  // the box, rounded outward
    std::array<float, 3> hi;
    int first = 0;  // leaf: faces box_order_[first, first + count); inner: the right child
    int count = 0;  // 0 for an inner node
  };
  // The half-plane beyond one side of the window, as a set of points in space that project into
  // it: {x : g.x < bound} (the projection is affine). side 0: none.
  struct OuterHalfPlane {
    unsigned side = 0;
    Vec3 g = Vec3::Zero();
    double bound = 0.0;
    // Every point of the box [lo, hi] projects into the half-plane (whether above the plane or not,
    // which is more than asked).
    // The test's own rounding is paid for by a relative slack far above it, so that a Sun near
    // grazing (ku, kv up to 1e100) cannot round a box into the half-plane.
    bool holds(const std::array<float, 3>& lo, const std::array<float, 3>& hi) const {
      const Vec3 l(lo[0], lo[1], lo[2]);
      const Vec3 h(hi[0], hi[1], hi[2]);
      const Vec3 c = 0.5 * (l + h);
      const Vec3 r = 0.5 * (h - l);
      const Vec3 ag = g.cwiseAbs();
      const double reach = g.dot(c) + ag.dot(r);
      return reach < bound - 1e-12 * (ag.dot(c.cwiseAbs() + r) + std::abs(bound));
    }
  };
  // A node's cone is taken as one orientation only when every direction in it has a cosine to the
  // Sun beyond +-kConeMargin: then every face's computed cosine is beyond +-1e-7 less the rounding
  // of the cone's own arithmetic (~1e-15), far outside the edge-on band, so the node's faces get the
  // orientation each would get alone. The cone's cosine is widened by kConeSlack for the same reason.
  static constexpr double kConeMargin = 1e-7;
  static constexpr double kConeSlack = 1e-12;
  OuterHalfPlane outer_half_plane(const PanelFrame& frame) const;
  int build(int begin, int end, const std::vector<Vec3>& keys);
  int build_boxes(int begin, int end, const std::vector<Vec3>& centroids);
  int vertex_of(int h) const { return welded_[faces_[h / 3][h % 3]]; }
  int node_of_crossing(int edge) const { return vertex_count_ + edge; }
  void build_cones_and_edge_lists();
  int uniform_orientation(const Node& node) const;
  int uniform_orientation(const Vec3& axis, double cone_cos, double cone_sin) const;
  void check_cross_range(int begin, int end);
  void add_if_contour(int h);
  void check_cross_edges(const Node& node);
  int orientation(int f);
  int orientation_of_normal(const Vec3& normal) const;
  int orientation_toward(const Vec3& normal, const Vec3& sun) const;
  int uniform_orientation_toward(const Vec3& axis, double cone_cos, double cone_sin, const Vec3& sun) const;
  void next_step(const Vec3& sun_body);
  void walk_from_root(const OuterHalfPlane& outer);
  bool classify_incremental(const Vec3& sun_body);
  size_t ordered_half_edge(int h) const { return 3 * static_cast<size_t>(position_[h / 3]) + h % 3; }
  void add_contour_of_face(int f);
  double height(int v, const PanelFrame& frame);
  Vec2 position(int node, const PanelFrame& frame);
  void add_arc(int from, int to);
  void add_face_cut(int f, const PanelFrame& frame);
  void close_loose_ends();
  template <class Open, class Leaf>
  bool walk_boxes(Open&& open, Leaf&& leaf);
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
  std::vector<std::array<std::array<float, 3>, 2>> node_boxes_;  // per cone node: its faces' box, rounded outward
  std::vector<int> order_;  // faces in the cone hierarchy's order
  std::vector<BoxNode> box_nodes_;
  std::vector<int> box_order_;  // faces in the box hierarchy's order
  std::vector<std::array<float, 9>> box_face_points_;  // per face in box_order_: its vertices, as floats
  Vec3 center_ = Vec3::Zero();
  double scale_ = 0.0;

  std::vector<int> position_;  // per face: its index in order_
  // Cross edges (a leaf's: the pairs inside it) with both faces' normals inline, as columns: a
  // mixed node checks its cross edges in one vectorisable pass over contiguous memory instead of
  // gathering faces scattered over the mesh's storage.
  struct CrossEdges {
    std::array<std::vector<double>, 6> normal;  // left x, y, z, right x, y, z
    std::vector<int> h;                         // half-edge of the face on the left
    std::vector<int> t;                         // its twin, the right face's
  };
  CrossEdges cross_;
  // Runs of up to kChunkEdges cross edges of one node, in the hierarchy's (spatially coherent) face
  // order, each with the cone of both sides' normals: a run whose cone has one orientation cancels
  // whole, so a mixed node checks edge by edge only the runs the contour crosses.
  struct Chunk {
    Vec3 cone_axis = Vec3::UnitZ();
    double cone_cos = -1.0;
    double cone_sin = 1.0;
    int begin = 0;  // cross edges [begin, end)
    int end = 0;
  };
  std::vector<Chunk> chunks_;
  std::vector<signed char> cross_side_;  // classify(): per cross edge of a node, scratch
  std::vector<int> special_;

  // Per step.
  unsigned step_now_ = 0;
  Vec3 sun_ = Vec3::UnitZ();
  // A value with the step (or panel) it was computed for, side by side so that a lookup scattered
  // over the mesh costs one cache line, not two.
  template <class T>
  struct Stamped {
    unsigned stamp = 0;
    T value{};
  };
  std::vector<Stamped<signed char>> orientation_;  // per face: +1 stored winding, -1 reversed, 0 not counted
  std::vector<int> contour_;              // contour half-edges
  // Coherence: the last contour as a set, and the faces in the cone hierarchy's order (a half-edge
  // there is 3 * position + k).
  double coherent_min_cos_ = 1.0;  // cos of the coherent angle
  bool coherent_ = false;  // contour_ holds the contour toward coherent_sun_
  Vec3 coherent_sun_ = Vec3::UnitZ();
  // Per ordered half-edge: its index in contour_ (or -1) when its epoch is member_epoch_ and
  // members_current_; an entry of an older epoch means "not in the contour".
  struct Member {
    unsigned epoch = 0;
    int index = -1;
  };
  std::vector<Member> member_;
  unsigned member_epoch_ = 0;
  bool members_current_ = false;
  std::vector<Vec3> ordered_normals_;
  std::vector<int> ordered_twin_;  // per ordered half-edge: (twin's ordered half-edge << 1) | same direction, or -1

  // Per panel; node arrays are indexed by vertex, then by V + edge (crossing points), valid when
  // their stamp is current. A crossing point's position is computed from its edge each time it is
  // needed, so both faces of the edge see the same point.
  unsigned stamp_now_ = 0;
  std::vector<Stamped<double>> height_;
  struct NodeArcs {
    unsigned stamp = 0;
    int first_out = -1;  // the last arc added from this node; next_out_ chains the others
    int degree = 0;      // arcs out minus arcs in
  };
  std::vector<NodeArcs> node_arcs_;
  std::vector<int> touched_;  // nodes with arcs this panel
  OuterHalfPlane pruned_;     // the half-plane classify_for() left out of contour_ (side 0: none)
  std::vector<std::array<int, 2>> arcs_;
  std::vector<int> next_out_;
  std::vector<char> used_;
  std::vector<int> stack_;
  std::vector<std::array<int, 2>> walk_;  // classify(): (node, its uniform_orientation())
  std::vector<Vec2> ring_;
  std::vector<int> ends_;
  std::vector<int> starts_;
  size_t cut_faces_ = 0;
  Work work_;
};

// The one place a face's orientation is computed, so that every path agrees bit for bit; inline, as
// the walk (contour_walk.cpp) and the loops (contour_loops.cpp) ask it face by face.
inline int ContourShadow::orientation_of_normal(const Vec3& normal) const { return orientation_toward(normal, sun_); }

inline int ContourShadow::orientation_toward(const Vec3& normal, const Vec3& sun) const {
  const double c = normal.x() * sun.x() + normal.y() * sun.y() + normal.z() * sun.z();
  const int o = c > kEdgeOnCos ? 1 : (c < -kEdgeOnCos ? -1 : 0);
  return counted_ == Counted::lit_only && o != outward_sign_ ? 0 : o;
}

inline int ContourShadow::orientation(int f) {
  Stamped<signed char>& o = orientation_[f];
  if (o.stamp != step_now_) {
    o.value = static_cast<signed char>(orientation_of_normal(mesh_->face_normals()[f]));
    o.stamp = step_now_;
  }
  return o.value;
}

}  // namespace umbra
