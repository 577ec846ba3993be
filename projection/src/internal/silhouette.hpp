#pragma once
// Paper step 3: the silhouette ("maximum outer contour edges", ContEdge) of a mesh seen from the Sun,
// as closed, oriented loops of mesh vertices.

#include "umbra/model/geometry.hpp"
#include "umbra/model/mesh.hpp"

#include <iosfwd>
#include <span>
#include <vector>

namespace umbra {

/// How a face sees the Sun.
enum class FaceSide : signed char {
  backlit = -1,  ///< outward normal away from the Sun
  edge_on = 0,   ///< |cos| of the angle to the Sun below SilhouetteExtractor::kEdgeOnCos
  lit = 1,       ///< outward normal toward the Sun
};

std::ostream& operator<<(std::ostream& os, FaceSide side);

/// The silhouette loops (the paper's ContEdge): vertex indices of the mesh, loops concatenated.
struct ContourLoops {
  std::vector<int> vertices;      ///< mesh vertex indices (welded representatives)
  std::vector<int> loop_offsets;  ///< loop k is vertices[loop_offsets[k], loop_offsets[k + 1]); empty or starts at 0
  /// Every loop came back to its first vertex. Always true for closed, consistently wound meshes;
  /// false flags a mesh the loops are not defined for (the solver then projects faces instead).
  bool closed = true;

  int loop_count() const { return loop_offsets.empty() ? 0 : static_cast<int>(loop_offsets.size()) - 1; }
  std::span<const int> loop(int k) const {
    return std::span<const int>(vertices).subspan(loop_offsets[k], loop_offsets[k + 1] - loop_offsets[k]);
  }
  void clear();
};

std::ostream& operator<<(std::ostream& os, const ContourLoops& loops);

/// Extracts the silhouette of one mesh for any Sun direction. Bound to a mesh that must outlive
/// it; sizes its buffers once from the mesh's edge adjacency (TriangleMesh::edges(),
/// face_edges(), welded_index(), built once per scenario), so that extract() costs O(faces) and
/// allocates nothing after the first call with the same output object.
class SilhouetteExtractor {
 public:
  /// Faces with |dot(unit normal, unit sun)| at or below this are edge-on: they belong to neither
  /// the lit nor the backlit set. The computed dot of a face that is exactly edge-on is rounding,
  /// |dot| <~ 1e-16 for unit vectors, so 1e-12 leaves four orders of margin; leaving out a face
  /// whose true |cos| is below 1e-12 changes the shadow by at most (face area) * 1e-12 / cos(panel
  /// incidence), far below the 1e-9 the tests ask for.
  static constexpr double kEdgeOnCos = 1e-12;

  /// `outward_sign` is +1 when the mesh's stored normals point out of the body and -1 when they
  /// point in (an inside-out but consistently wound mesh); "lit" always means the outward normal
  /// faces the Sun.
  explicit SilhouetteExtractor(const TriangleMesh& mesh, int outward_sign = 1);

  /// Classifies every face against the Sun (steps 3.1-3.3) without building loops.
  void classify(const Vec3& sun_body);

  /// Steps 3.1-3.5 and the chaining into loops: classifies the faces, keeps every edge of a lit face
  /// that is not shared with another lit face (the edge list with the shared edges removed), and
  /// chains those edges into loops. Each edge is directed as its lit face traverses it with the
  /// outward normal, so each loop runs counter-clockwise seen from the Sun and, for a closed mesh,
  /// the winding number of the loops' projection at a point counts the lit faces above it. Edge-on
  /// faces are not lit, so the loops run along the lit faces' edges and never through an edge-on
  /// face; a loop stays closed whatever faces are edge-on. Where a non-convex silhouette touches
  /// itself at a vertex the loops are split there; each is still closed.
  /// Loops are guaranteed closed for closed, consistently wound meshes (out.closed says so).
  void extract(const Vec3& sun_body, ContourLoops& out);

  /// For a convex mesh (TriangleMesh::is_convex()) only: the same loop as extract(), found without
  /// classifying every face. A climb over vertices, from where the last call started, to the vertex
  /// farthest across the Sun finds one edge of the lit region's boundary and the loop is followed
  /// from there, rotating about each of its vertices through the lit faces: O(loop length x vertex
  /// degree) instead of O(faces) when the Sun moves little between steps. Returns true only when the loop certifies
  /// itself: each of its edges lies between a lit and a backlit face, so on a convex body the plane through it along
  /// the Sun supports the body, and the loop projected along the Sun is a convex polygon wound once,
  /// hence the boundary of the body's projection. Returns false (out unspecified) when the climb
  /// fails, the loop does not certify, or a face next to the loop is edge-on (a lit region touched
  /// by edge-on faces may have other components that no walk from here sees); the caller then uses
  /// extract(). face_sides() is not updated.
  /// A small mesh (up to kLoopCacheFaces faces) keeps the loops it traced, keyed by which faces are
  /// lit: with no face edge-on, the walk visits faces by that alone, so a Sun with the same lit set
  /// gets the same loop (perhaps from another start vertex, which no use of it depends on) and only
  /// the certificate is checked again. The Earth's 256 directions and a run's steps mostly share a
  /// handful of lit sets.
  bool trace_convex(const Vec3& sun_body, ContourLoops& out);
  static constexpr size_t kLoopCacheFaces = 64;

  /// After a successful trace_convex(): for loop edge i (from loop vertex i to vertex i + 1), a
  /// half-edge of the mesh on that edge (from either of its two faces).
  std::span<const int> loop_half_edges() const { return loop_half_edges_; }
  /// Cosine between face f's outward normal and the unit `sun_body`: lit above kEdgeOnCos.
  double lit_cosine(int f, const Vec3& sun_body) const {
    return outward_sign_ * mesh_->face_normals()[f].dot(sun_body);
  }
  /// Half-edge adjacency for walks on the surface: see TriangleMesh::half_edge_twins().
  const std::vector<int>& twins() const { return twins_; }
  /// One half-edge leaving welded vertex v (-1 for a vertex no face uses).
  int out_half_edge(int v) const { return out_half_edge_[v]; }

  /// Face classes from the last classify() or extract(), indexed like mesh.faces().
  std::span<const FaceSide> face_sides() const { return sides_; }
  const TriangleMesh& mesh() const { return *mesh_; }

 private:
  int pop_outgoing(int vertex);
  // The parts of trace_convex(), in order (silhouette.cpp).
  int climb_to_rim(const Vec3& sun_body) const;
  int boundary_half_edge_at(int u, const Vec3& sun_body) const;
  bool walk_loop(int h0, const Vec3& sun_body, ContourLoops& out);
  bool loop_certifies(const Vec3& sun_body, const ContourLoops& out);

  const TriangleMesh* mesh_;
  int outward_sign_;
  std::vector<FaceSide> sides_;
  // Directed silhouette edges of the current extraction and, per vertex, a list of the outgoing ones.
  std::vector<std::array<int, 2>> directed_;
  std::vector<int> next_outgoing_;
  std::vector<char> used_;
  std::vector<int> first_outgoing_;  // per vertex, -1 when none
  std::vector<int> touched_;         // vertices whose first_outgoing_ must be reset
  std::vector<int> twins_;
  std::vector<int> loop_half_edges_;
  std::vector<Vec2> flat_;  // trace_convex(): the loop projected across the Sun
  std::vector<int> out_half_edge_;
  int hint_vertex_ = -1;  // the rim vertex where the last trace_convex() started
  // trace_convex()'s loops by lit set (bit f: face f lit), for meshes of kLoopCacheFaces faces or fewer.
  struct TracedLoop {
    unsigned long long lit = 0;
    std::vector<int> vertices;
    std::vector<int> half_edges;
  };
  bool lit_set(const Vec3& sun_body, unsigned long long& lit) const;
  bool trace_convex_walk(const Vec3& sun_body, ContourLoops& out);  // trace_convex() without the cache
  std::vector<TracedLoop> loop_cache_;
  size_t loop_cache_next_ = 0;  // the entry the next new lit set replaces once the cache is full
};

}  // namespace umbra
