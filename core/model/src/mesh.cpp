#include "umbra/model/mesh.hpp"

#include "umbra/model/error.hpp"

#include <algorithm>
#include <numbers>
#include <cmath>
#include <map>
#include <ostream>
#include <unordered_map>

namespace umbra {

namespace {

// A face whose area is below this fraction of scale^2 carries no area at double precision: its
// normal is noise and its edges would break the adjacency, so it is dropped.
constexpr double kDegenerateAreaRel = 1e-14;

struct PositionHash {
  size_t operator()(const Vec3& p) const {
    size_t h = 0;
    for (int k = 0; k < 3; ++k) {
      double x = p[k] == 0.0 ? 0.0 : p[k];  // -0 and +0 weld together
      h ^= std::hash<double>{}(x) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    }
    return h;
  }
};
struct PositionEqual {
  bool operator()(const Vec3& a, const Vec3& b) const { return a == b; }
};

}  // namespace

TriangleMesh TriangleMesh::from_triangles(std::vector<Vec3> vertices, const std::vector<Face>& faces) {
  TriangleMesh mesh;
  mesh.vertices_ = std::move(vertices);
  const int nv = static_cast<int>(mesh.vertices_.size());
  for (const Face& f : faces) {
    for (int k = 0; k < 3; ++k) UMBRA_CHECK(f[k] >= 0 && f[k] < nv);
  }
  Eigen::AlignedBox3d box;
  for (const Vec3& p : mesh.vertices_) box.extend(p);
  const double scale = mesh.vertices_.empty() ? 0.0 : box.diagonal().maxCoeff();
  const double min_area = kDegenerateAreaRel * scale * scale;
  mesh.faces_.reserve(faces.size());
  for (const Face& f : faces) {
    const Vec3& a = mesh.vertices_[f[0]];
    const double area = 0.5 * (mesh.vertices_[f[1]] - a).cross(mesh.vertices_[f[2]] - a).norm();
    if (!(area > min_area) || f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) {
      ++mesh.dropped_faces_;
      continue;
    }
    mesh.faces_.push_back(f);
  }
  mesh.rebuild();
  return mesh;
}

TriangleMesh TriangleMesh::box(const Vec3& size, const Vec3& center, const Mat3& rotation) {
  std::vector<Vec3> vertices;
  vertices.reserve(8);
  for (int k = 0; k < 8; ++k) {
    const Vec3 corner((k & 1) ? 0.5 : -0.5, (k & 2) ? 0.5 : -0.5, (k & 4) ? 0.5 : -0.5);
    vertices.push_back(center + rotation * corner.cwiseProduct(size));
  }
  // Outward winding: each quad listed counter-clockwise seen from outside.
  const std::vector<Face> faces = {
      {0, 2, 3}, {0, 3, 1},  // -z
      {4, 5, 7}, {4, 7, 6},  // +z
      {0, 1, 5}, {0, 5, 4},  // -y
      {2, 6, 7}, {2, 7, 3},  // +y
      {0, 4, 6}, {0, 6, 2},  // -x
      {1, 3, 7}, {1, 7, 5},  // +x
  };
  return from_triangles(std::move(vertices), faces);
}

TriangleMesh TriangleMesh::uv_ellipsoid(const Vec3& radii, int slices, int stacks, const Vec3& center) {
  UMBRA_CHECK(slices >= 3 && stacks >= 2);
  std::vector<Vec3> vertices;
  vertices.reserve(static_cast<size_t>(slices) * static_cast<size_t>(stacks - 1) + 2);
  vertices.push_back(center + Vec3(0, 0, radii.z()));
  for (int r = 1; r < stacks; ++r) {
    const double theta = std::numbers::pi * r / stacks;
    for (int s = 0; s < slices; ++s) {
      const double phi = 2.0 * std::numbers::pi * s / slices;
      const Vec3 unit(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      vertices.push_back(center + unit.cwiseProduct(radii));
    }
  }
  const int south = static_cast<int>(vertices.size());
  vertices.push_back(center - Vec3(0, 0, radii.z()));
  std::vector<Face> faces;
  faces.reserve(2 * static_cast<size_t>(slices) * static_cast<size_t>(stacks - 1));
  auto ring = [&](int r, int s) { return 1 + (r - 1) * slices + (s % slices); };  // r in 1..stacks-1
  for (int s = 0; s < slices; ++s) faces.push_back({0, ring(1, s), ring(1, s + 1)});
  for (int r = 1; r + 1 < stacks; ++r) {
    for (int s = 0; s < slices; ++s) {
      faces.push_back({ring(r, s), ring(r + 1, s), ring(r + 1, s + 1)});
      faces.push_back({ring(r, s), ring(r + 1, s + 1), ring(r, s + 1)});
    }
  }
  for (int s = 0; s < slices; ++s) faces.push_back({south, ring(stacks - 1, s + 1), ring(stacks - 1, s)});
  return from_triangles(std::move(vertices), faces);
}

void TriangleMesh::append(const TriangleMesh& other) {
  const int offset = static_cast<int>(vertices_.size());
  vertices_.insert(vertices_.end(), other.vertices_.begin(), other.vertices_.end());
  for (Face f : other.faces_) {
    for (int& i : f) i += offset;
    faces_.push_back(f);
  }
  dropped_faces_ += other.dropped_faces_;
  rebuild();
}

void TriangleMesh::rebuild() {
  const size_t nf = faces_.size();
  normals_.resize(nf);
  areas_.resize(nf);
  for (size_t f = 0; f < nf; ++f) {
    const Vec3& a = vertices_[faces_[f][0]];
    const Vec3 c = (vertices_[faces_[f][1]] - a).cross(vertices_[faces_[f][2]] - a);
    const double n = c.norm();
    areas_[f] = 0.5 * n;
    normals_[f] = n > 0 ? Vec3(c / n) : Vec3::Zero();
  }

  std::unordered_map<Vec3, int, PositionHash, PositionEqual> first_index;
  first_index.reserve(vertices_.size());
  welded_.resize(vertices_.size());
  for (size_t i = 0; i < vertices_.size(); ++i) {
    welded_[i] = first_index.try_emplace(vertices_[i], static_cast<int>(i)).first->second;
  }

  edges_.clear();
  face_edges_.assign(nf, {-1, -1, -1});
  std::unordered_map<uint64_t, int> edge_of;
  edge_of.reserve(nf * 2);
  for (size_t f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      int a = welded_[faces_[f][k]];
      int b = welded_[faces_[f][(k + 1) % 3]];
      if (a > b) std::swap(a, b);
      const uint64_t key = (static_cast<uint64_t>(a) << 32) | static_cast<uint32_t>(b);
      auto [it, inserted] = edge_of.try_emplace(key, static_cast<int>(edges_.size()));
      if (inserted) edges_.push_back(MeshEdge{a, b, static_cast<int>(f), -1, 0});
      MeshEdge& e = edges_[it->second];
      if (e.face_count == 1) e.face1 = static_cast<int>(f);
      ++e.face_count;
      face_edges_[f][k] = it->second;
    }
  }
}

bool TriangleMesh::is_closed() const {
  if (faces_.empty()) return false;
  return std::all_of(edges_.begin(), edges_.end(), [](const MeshEdge& e) { return e.face_count == 2; });
}

bool TriangleMesh::is_consistently_wound() const {
  if (!is_closed()) return false;
  // The two faces of every edge traverse it in opposite directions.
  std::vector<int> forward(edges_.size(), 0);
  for (size_t f = 0; f < faces_.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = welded_[faces_[f][k]];
      const int b = welded_[faces_[f][(k + 1) % 3]];
      forward[face_edges_[f][k]] += a < b ? 1 : -1;
    }
  }
  return std::all_of(forward.begin(), forward.end(), [](int c) { return c == 0; });
}

std::vector<int> TriangleMesh::half_edge_twins() const {
  std::vector<int> twin(3 * faces_.size(), -1);
  auto slot = [&](int f, int e) {
    for (int k = 0; k < 3; ++k) {
      if (face_edges_[f][k] == e) return 3 * f + k;
    }
    return -1;
  };
  for (size_t e = 0; e < edges_.size(); ++e) {
    const MeshEdge& edge = edges_[e];
    if (edge.face_count != 2) continue;
    const int h0 = slot(edge.face0, static_cast<int>(e));
    const int h1 = slot(edge.face1, static_cast<int>(e));
    twin[h0] = h1;
    twin[h1] = h0;
  }
  return twin;
}

namespace {

// The parts of TriangleMesh::is_convex(); half-edge h is edge h % 3 of face h / 3.
int next_half_edge(int h) { return 3 * (h / 3) + (h % 3 + 1) % 3; }
int prev_half_edge(int h) { return 3 * (h / 3) + (h % 3 + 2) % 3; }

// One shell: every face reached from face 0 across its edges. Two convex boxes in one mesh pass
// every local test.
bool is_one_shell(size_t face_count, const std::vector<int>& twin) {
  std::vector<char> seen(face_count, 0);
  std::vector<int> stack = {0};
  seen[0] = 1;
  size_t reached = 1;
  while (!stack.empty()) {
    const int f = stack.back();
    stack.pop_back();
    for (int k = 0; k < 3; ++k) {
      const int g = twin[3 * f + k] / 3;
      if (!seen[g]) {
        seen[g] = 1;
        ++reached;
        stack.push_back(g);
      }
    }
  }
  return reached == face_count;
}

// Every vertex within tol of the plane of the largest face.
bool is_flat(const TriangleMesh& mesh, double tol) {
  const std::vector<double>& areas = mesh.face_areas();
  const size_t big = static_cast<size_t>(std::max_element(areas.begin(), areas.end()) - areas.begin());
  const Vec3& p0 = mesh.vertices()[mesh.faces()[big][0]];
  bool flat = true;
  for (const TriangleMesh::Face& f : mesh.faces()) {
    for (int i : f) flat = flat && std::abs(mesh.face_normals()[big].dot(mesh.vertices()[i] - p0)) <= tol;
  }
  return flat;
}

// +1 when the stored normals point outward, -1 inward: the sign of the enclosed volume
// (divergence theorem), about the box centre.
double outward_orientation(const TriangleMesh& mesh) {
  const std::vector<Vec3>& vertices = mesh.vertices();
  const Vec3 c = mesh.bounds().center();
  double six_volume = 0.0;
  for (const TriangleMesh::Face& f : mesh.faces()) {
    six_volume += (vertices[f[0]] - c).dot((vertices[f[1]] - c).cross(vertices[f[2]] - c));
  }
  return six_volume >= 0.0 ? 1.0 : -1.0;
}

// Edges: the far vertex of the neighbour across each half-edge on the inner side of this face
// (within tol).
bool edges_are_convex(const TriangleMesh& mesh, const std::vector<int>& twin, double out, double tol) {
  const auto& faces = mesh.faces();
  const auto& welded = mesh.welded_index();
  const auto& vertices = mesh.vertices();
  auto pos = [&](int h) -> const Vec3& { return vertices[welded[faces[h / 3][h % 3]]]; };
  for (size_t h = 0; h < 3 * faces.size(); ++h) {
    const int f = static_cast<int>(h / 3);
    const Vec3& far = pos(prev_half_edge(twin[h]));
    if (out * mesh.face_normals()[f].dot(far - pos(static_cast<int>(h))) > tol) return false;
  }
  return true;
}

// Vertices: walk each vertex's fan (twin of the previous half-edge is the next one out of the
// vertex); a fan that does not use every incident face is a non-manifold vertex. The ring of
// neighbours must wind once around an axis that every incident face sees from outside.
bool vertices_are_convex(const TriangleMesh& mesh, const std::vector<int>& twin, double out) {
  const auto& faces = mesh.faces();
  const auto& welded = mesh.welded_index();
  const auto& vertices = mesh.vertices();
  const auto& normals = mesh.face_normals();
  const size_t nf = faces.size();
  auto vertex_of = [&](int h) { return welded[faces[h / 3][h % 3]]; };  // start of half-edge h
  auto pos = [&](int h) -> const Vec3& { return vertices[welded[faces[h / 3][h % 3]]]; };
  std::vector<int> first_out(vertices.size(), -1);
  std::vector<int> degree(vertices.size(), 0);
  for (size_t h = 0; h < 3 * nf; ++h) {
    const int v = vertex_of(static_cast<int>(h));
    if (first_out[v] == -1) first_out[v] = static_cast<int>(h);
    ++degree[v];
  }
  std::vector<Vec3> ring, normal;
  std::vector<Vec2> flat_ring;
  for (size_t v = 0; v < vertices.size(); ++v) {
    if (first_out[v] == -1) continue;
    const Vec3& p = vertices[v];
    ring.clear();
    normal.clear();
    Vec3 spread = Vec3::Zero();       // sum of unit directions to the neighbours: inside the tangent cone
    Vec3 mean_normal = Vec3::Zero();  // angle-weighted outward normal
    int h = first_out[v];
    do {
      const Vec3 d = pos(next_half_edge(h)) - p;
      ring.push_back(d);
      normal.push_back(out * normals[h / 3]);
      spread += d.normalized();
      const Vec3 d2 = pos(prev_half_edge(h)) - p;
      mean_normal += std::acos(std::clamp(d.normalized().dot(d2.normalized()), -1.0, 1.0)) * normal.back();
      h = twin[prev_half_edge(h)];
    } while (h != first_out[v] && static_cast<int>(ring.size()) <= degree[v]);
    if (static_cast<int>(ring.size()) != degree[v]) return false;

    // The axis must be seen from outside by every incident face. For a convex vertex one of the two
    // candidates is: the spread lies inside the tangent cone (a positive combination of all its edge
    // directions), which fails only when the cone is nearly a half-space, where the mean normal does.
    auto winds_once = [&](const Vec3& axis) {
      if (!(axis.squaredNorm() > 0.0)) return false;
      const Vec3 a = axis.normalized();
      for (const Vec3& n : normal) {
        if (!(n.dot(a) < -1e-12)) return false;
      }
      // Frame with e1 x e2 = -a: a face wound counter-clockwise seen from outside (looking along a)
      // is counter-clockwise in (e1, e2). The fan turns that way for outward storage, the other way
      // for inward.
      const Vec3 e1 = a.unitOrthogonal();
      const Vec3 e2 = out * (-a).cross(e1);
      flat_ring.clear();
      for (const Vec3& d : ring) flat_ring.emplace_back(d.dot(e1), d.dot(e2));
      // Every sector strictly counter-clockwise, then the winding number about the vertex is the
      // count of upward crossings of the positive x axis (Sunday's rule with all isLeft > 0).
      int winding = 0;
      const size_t n = flat_ring.size();
      for (size_t i = 0; i < n; ++i) {
        const Vec2& q0 = flat_ring[i];
        const Vec2& q1 = flat_ring[(i + 1) % n];
        if (!(q0.x() * q1.y() - q0.y() * q1.x() > 0.0)) return false;
        winding += q0.y() <= 0.0 && q1.y() > 0.0;
      }
      return winding == 1;
    };
    if (!winds_once(spread) && !winds_once(-mean_normal)) return false;
  }
  return true;
}

}  // namespace

// Why a local test decides convexity. The theorem of Hadamard, in van Heijenoort's form (1952): a
// closed, connected surface that is locally convex at every point (each point has a neighbourhood
// lying on the boundary of a convex set) is the boundary of a convex body; it holds for immersed
// surfaces too, so self-intersection needs no separate test. A triangle mesh is locally convex
// inside its faces; at an edge when the dihedral angle is convex (the far vertex of each adjacent
// face on the inner side of the other face's plane); at a vertex when, in addition, its star is the
// graph of a function over some plane, i.e. the ring of neighbours winds exactly once around an
// axis that every incident face sees from outside. The edge test alone is not enough: a star wrapped
// twice around its vertex has only convex edges. Each test is O(degree), O(faces) in all, where
// testing every vertex against every face plane was O(faces x vertices) (minutes at 1e5 faces).
//
// The tolerance (coplanar faces allowed) is applied per edge, as the old global test applied it per
// vertex and face plane: a dent shallower than 1e-9 of the mesh size reads as flat.
bool TriangleMesh::is_convex() const {
  if (!is_consistently_wound()) return false;
  const std::vector<int> twin = half_edge_twins();
  if (!is_one_shell(faces_.size(), twin)) return false;
  // A flat body (every vertex in the plane of the largest face) is not a convex body, as before.
  const double tol = 1e-9 * scale();
  if (is_flat(*this, tol)) return false;
  const double out = outward_orientation(*this);
  return edges_are_convex(*this, twin, out, tol) && vertices_are_convex(*this, twin, out);
}

// The ray's direction is skewed to no axis, so it passes through an edge or vertex of a modelled
// (axis-aligned, symmetric) body only by accident: there a crossing could count twice or not at
// all. Each triangle is the Moller-Trumbore test, counting hits at a positive distance.
bool TriangleMesh::encloses(const Vec3& p) const {
  const Vec3 dir = Vec3(0.5381, 0.6194, 0.5716).normalized();
  int crossings = 0;
  for (const Face& f : faces_) {
    const Vec3& a = vertices_[f[0]];
    const Vec3 e1 = vertices_[f[1]] - a, e2 = vertices_[f[2]] - a;
    const Vec3 q = dir.cross(e2);
    const double det = e1.dot(q);
    if (std::abs(det) < 1e-300) continue;
    const Vec3 s = p - a;
    const double u = s.dot(q) / det;
    if (u < 0 || u > 1) continue;
    const Vec3 r = s.cross(e1);
    const double v = dir.dot(r) / det;
    if (v < 0 || u + v > 1) continue;
    if (e2.dot(r) / det > 0) ++crossings;
  }
  return crossings % 2 == 1;
}

Eigen::AlignedBox3d TriangleMesh::bounds() const {
  Eigen::AlignedBox3d box;
  for (const Face& f : faces_) {
    for (int i : f) box.extend(vertices_[i]);
  }
  return box;
}

double TriangleMesh::scale() const {
  if (faces_.empty()) return 0.0;
  return bounds().diagonal().maxCoeff();
}

std::ostream& operator<<(std::ostream& os, const TriangleMesh& mesh) {
  return os << "TriangleMesh{" << mesh.vertices().size() << " vertices, " << mesh.faces().size() << " faces, "
            << mesh.edges().size() << " edges, closed=" << mesh.is_closed() << "}";
}

}  // namespace umbra
