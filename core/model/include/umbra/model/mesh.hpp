#pragma once
// TriangleMesh: the body geometry both solvers consume. Meshes may be open and their winding may be
// inconsistent, as CAD exports often are; a triangle blocks light from either side, so nothing here
// assumes a closed, consistently oriented surface. Closedness is reported, not required.

#include "umbra/model/geometry.hpp"

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace umbra {

/// An undirected edge of the mesh and the faces that use it.
struct MeshEdge {
  int v0 = -1;         ///< smaller vertex index (after welding of coincident vertices)
  int v1 = -1;         ///< larger vertex index
  int face0 = -1;      ///< first face using the edge
  int face1 = -1;      ///< second face using the edge, -1 on an open boundary
  int face_count = 0;  ///< faces using the edge: 1 boundary, 2 manifold, >2 non-manifold
};

class TriangleMesh {
 public:
  using Face = std::array<int, 3>;

  TriangleMesh() = default;

  /// Builds a mesh from vertices and faces. Faces of zero area (relative to the mesh's scale) are
  /// dropped and counted in dropped_faces(); the caller decides whether to warn. Indices must be in
  /// range (checked by UMBRA_CHECK: the scenario parser validates user indices before this).
  static TriangleMesh from_triangles(std::vector<Vec3> vertices, const std::vector<Face>& faces);

  /// An axis-aligned box of the given edge lengths, rotated by `rotation` about its centre and then
  /// moved to `center`; 12 triangles, outward winding.
  static TriangleMesh box(const Vec3& size, const Vec3& center = Vec3::Zero(), const Mat3& rotation = Mat3::Identity());

  /// A UV ellipsoid of semi-axes `radii` (x, y, z) about `center`: `slices` meridians around z,
  /// `stacks` bands from pole to pole, 2 slices (stacks - 1) triangles, outward winding, with the
  /// fans of thin triangles at the poles that CAD tessellations have. Vertices: the +z pole, the
  /// rings from +z to -z (slice fastest), the -z pole. Needs slices >= 3, stacks >= 2.
  static TriangleMesh uv_ellipsoid(const Vec3& radii, int slices, int stacks, const Vec3& center = Vec3::Zero());

  /// Appends another mesh (for several parts merged into one occluder set).
  void append(const TriangleMesh& other);

  const std::vector<Vec3>& vertices() const { return vertices_; }
  const std::vector<Face>& faces() const { return faces_; }
  /// Unit normal of each face, (v1-v0)x(v2-v0) normalised: follows the stored winding.
  const std::vector<Vec3>& face_normals() const { return normals_; }
  /// Area of each face [m^2].
  const std::vector<double>& face_areas() const { return areas_; }
  /// Unique undirected edges, built once at construction.
  const std::vector<MeshEdge>& edges() const { return edges_; }
  /// For face f, face_edges()[f][k] is the index in edges() of its edge (v[k], v[(k+1)%3]).
  const std::vector<std::array<int, 3>>& face_edges() const { return face_edges_; }
  /// Welded index of each vertex: coincident vertices (bit-identical positions) share one index,
  /// so adjacency survives formats (STL, triangle soups) that repeat vertices per face.
  const std::vector<int>& welded_index() const { return welded_; }

  int dropped_faces() const { return dropped_faces_; }
  bool empty() const { return faces_.empty(); }
  /// Every edge is used by exactly two faces.
  bool is_closed() const;
  /// Closed and each edge traversed once in each direction by its two faces, so that one normal
  /// orientation (outward or inward) holds over the whole surface.
  bool is_consistently_wound() const;
  /// The boundary of one convex body: closed, consistently wound, every vertex on or behind every
  /// face plane within a tolerance scaled to the mesh size (coplanar faces allowed).
  /// Orientation-independent; a flat body (all vertices in one plane) is not convex. O(faces): see
  /// mesh.cpp for the local test and why it decides the global property.
  bool is_convex() const;
  /// For half-edge 3 f + k (edge k of face f, from vertex k to vertex (k + 1) % 3), the half-edge of
  /// the other face on the same edge, or -1 on an open or non-manifold edge.
  std::vector<int> half_edge_twins() const;
  /// Whether `p` lies inside the volume the mesh encloses: the parity of the crossings of a ray
  /// from `p` with the triangles. Meaningful for a closed mesh (is_closed()) of any winding; an
  /// open mesh gives the parity all the same. A point on the surface may go either way. O(faces).
  bool encloses(const Vec3& p) const;
  Eigen::AlignedBox3d bounds() const;
  /// Largest extent of the bounding box [m]; sets the scale of geometric tolerances.
  double scale() const;

 private:
  void rebuild();

  std::vector<Vec3> vertices_;
  std::vector<Face> faces_;
  std::vector<Vec3> normals_;
  std::vector<double> areas_;
  std::vector<MeshEdge> edges_;
  std::vector<std::array<int, 3>> face_edges_;
  std::vector<int> welded_;
  int dropped_faces_ = 0;
};

std::ostream& operator<<(std::ostream& os, const TriangleMesh& mesh);

}  // namespace umbra
