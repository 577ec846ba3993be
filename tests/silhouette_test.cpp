// Paper step 3: silhouette loops. For convex bodies seen from many Sun directions the loops are one
// closed, simple polygon whose area seen from the Sun is the sum of the lit faces' projected areas;
// for any closed, consistently wound body the loops' signed areas add up to that same sum.
#include "internal/silhouette.hpp"

#include "internal/clip.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "support/rng.hpp"

namespace umbra {
namespace {

TriangleMesh tetrahedron() {
  std::vector<Vec3> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  return TriangleMesh::from_triangles(v, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}});
}

// A right prism over a regular n-gon of circumradius 1, axis z in [0, h]; caps fanned from their
// first vertex, outward winding.
TriangleMesh prism(int n, double h) {
  std::vector<Vec3> v;
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * std::numbers::pi * k / n;
    v.emplace_back(std::cos(a), std::sin(a), 0.0);
  }
  for (int k = 0; k < n; ++k) v.push_back(v[k] + Vec3(0, 0, h));
  std::vector<TriangleMesh::Face> f;
  for (int k = 1; k + 1 < n; ++k) {
    f.push_back({0, k + 1, k});          // bottom, seen from below counter-clockwise
    f.push_back({n, n + k, n + k + 1});  // top
  }
  for (int k = 0; k < n; ++k) {
    const int k1 = (k + 1) % n;
    f.push_back({k, k1, n + k1});
    f.push_back({k, n + k1, n + k});
  }
  return TriangleMesh::from_triangles(v, f);
}

// An L-shaped closed prism: the L = [0,2]x[0,1] u [0,1]x[1,2] extruded over z in [0, 1], with the
// L split into three unit squares so every cap vertex is shared (no T-junctions).
TriangleMesh l_prism() {
  const std::vector<Vec2> outline = {{0, 0}, {1, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}, {0, 1}};
  const int n = static_cast<int>(outline.size());
  std::vector<Vec3> v;
  for (const Vec2& p : outline) v.emplace_back(p.x(), p.y(), 0.0);
  for (const Vec2& p : outline) v.emplace_back(p.x(), p.y(), 1.0);
  // Cap quads (counter-clockwise from +z): (0,1,4,7), (1,2,3,4), (7,4,5,6).
  const int quads[3][4] = {{0, 1, 4, 7}, {1, 2, 3, 4}, {7, 4, 5, 6}};
  std::vector<TriangleMesh::Face> f;
  for (const auto& q : quads) {
    f.push_back({n + q[0], n + q[1], n + q[2]});
    f.push_back({n + q[0], n + q[2], n + q[3]});
    f.push_back({q[0], q[2], q[1]});
    f.push_back({q[0], q[3], q[2]});
  }
  for (int k = 0; k < n; ++k) {
    const int k1 = (k + 1) % n;
    f.push_back({k, k1, n + k1});
    f.push_back({k, n + k1, n + k});
  }
  return TriangleMesh::from_triangles(v, f);
}

// Orthonormal (e1, e2) with e1 x e2 = sun: coordinates seen from the Sun, counter-clockwise positive.
std::pair<Vec3, Vec3> view_basis(const Vec3& sun) {
  const Vec3 helper = std::abs(sun.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 e1 = helper.cross(sun).normalized();
  return {e1, sun.cross(e1)};
}

std::vector<Vec2> projected_loop(const TriangleMesh& mesh, std::span<const int> loop, const Vec3& sun) {
  const auto [e1, e2] = view_basis(sun);
  std::vector<Vec2> out;
  for (int v : loop) out.emplace_back(mesh.vertices()[v].dot(e1), mesh.vertices()[v].dot(e2));
  return out;
}

double lit_projected_area(const TriangleMesh& mesh, std::span<const FaceSide> sides, const Vec3& sun, int sign) {
  double a = 0.0;
  for (size_t f = 0; f < sides.size(); ++f) {
    if (sides[f] == FaceSide::lit) a += mesh.face_areas()[f] * sign * mesh.face_normals()[f].dot(sun);
  }
  return a;
}

bool segments_intersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  auto orient = [](const Vec2& p, const Vec2& q, const Vec2& r) {
    const double x = (q - p).x() * (r - p).y() - (q - p).y() * (r - p).x();
    return (x > 0) - (x < 0);
  };
  auto on = [](const Vec2& p, const Vec2& q, const Vec2& r) {  // r on segment pq, given collinear
    return std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) && std::min(p.y(), q.y()) <= r.y() &&
           r.y() <= std::max(p.y(), q.y());
  };
  const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && on(a, b, c)) || (o2 == 0 && on(a, b, d)) || (o3 == 0 && on(c, d, a)) || (o4 == 0 && on(c, d, b));
}

bool is_simple(const std::vector<Vec2>& poly) {
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // neighbours share a vertex
      if (segments_intersect(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n])) return false;
    }
  }
  return true;
}

std::set<std::pair<int, int>> edge_set(const TriangleMesh& mesh) {
  std::set<std::pair<int, int>> s;
  for (const MeshEdge& e : mesh.edges()) s.insert({e.v0, e.v1});
  return s;
}

std::vector<Vec3> sun_directions() {
  // Axis and face-plane directions make faces exactly edge-on; the rest are random.
  std::vector<Vec3> d = {Vec3::UnitX(),
                         -Vec3::UnitX(),
                         Vec3::UnitY(),
                         Vec3::UnitZ(),
                         -Vec3::UnitZ(),
                         Vec3(1, 1, 0).normalized(),
                         Vec3(1, 1, 1).normalized(),
                         Vec3(1, 0, -1).normalized()};
  test::Rng rng(42);
  for (int k = 0; k < 300; ++k) d.push_back(rng.unit_vector());
  return d;
}

void check_convex_silhouettes(const TriangleMesh& mesh, int sign) {
  ASSERT_TRUE(mesh.is_convex());
  const auto edges = edge_set(mesh);
  SilhouetteExtractor extractor(mesh, sign);
  ContourLoops loops;
  const std::vector<Vec3> suns = sun_directions();
  for (size_t s = 0; s < suns.size(); ++s) {
    SCOPED_TRACE(::testing::Message() << "sun " << s << " = " << suns[s].transpose());
    const Vec3& sun = suns[s];
    extractor.extract(sun, loops);
    ASSERT_TRUE(loops.closed) << loops;
    ASSERT_EQ(loops.loop_count(), 1) << loops;
    const auto loop = loops.loop(0);
    ASSERT_GE(loop.size(), 3u);
    // Closed along mesh edges, each vertex once.
    std::set<int> seen;
    for (size_t i = 0; i < loop.size(); ++i) {
      const int a = loop[i], b = loop[(i + 1) % loop.size()];
      EXPECT_TRUE(edges.count({std::min(a, b), std::max(a, b)})) << a << "-" << b;
      EXPECT_TRUE(seen.insert(a).second) << "vertex " << a << " twice";
    }
    const std::vector<Vec2> poly = projected_loop(mesh, loop, sun);
    EXPECT_TRUE(is_simple(poly)) << loops;
    // The loop bounds the lit faces: same projected area, counter-clockwise from the Sun. Each
    // term is a unit-size product with relative rounding ~1e-16, a few dozen of them.
    const double expected = lit_projected_area(mesh, extractor.face_sides(), sun, sign);
    EXPECT_NEAR(ring_signed_area(poly), expected, 1e-13);
    // And, the body being convex, that is half the total projected area of all faces.
    double total = 0.0;
    for (size_t f = 0; f < mesh.faces().size(); ++f)
      total += mesh.face_areas()[f] * std::abs(mesh.face_normals()[f].dot(sun));
    EXPECT_NEAR(expected, 0.5 * total, 1e-13);
  }
}

TEST(Silhouette, CubeLoopsAreClosedSimpleAndBoundTheLitFaces) {
  check_convex_silhouettes(TriangleMesh::box(Vec3(1, 1, 1)), 1);
}

TEST(Silhouette, TetrahedronLoopsAreClosedSimpleAndBoundTheLitFaces) { check_convex_silhouettes(tetrahedron(), 1); }

TEST(Silhouette, PrismLoopsAreClosedSimpleAndBoundTheLitFaces) {
  check_convex_silhouettes(prism(7, 1.5), 1);
  check_convex_silhouettes(prism(12, 0.25), 1);
}

TEST(Silhouette, InsideOutMeshGivesTheSameLoopsOrientedOutward) {
  // The same box with every face reversed: normals inward, outward_sign -1.
  const TriangleMesh box = TriangleMesh::box(Vec3(1, 2, 3));
  std::vector<TriangleMesh::Face> flipped;
  for (auto f : box.faces()) flipped.push_back({f[0], f[2], f[1]});
  check_convex_silhouettes(TriangleMesh::from_triangles(box.vertices(), flipped), -1);
}

TEST(Silhouette, EdgeOnFacesDoNotBreakTheLoop) {
  // Sun along +z: the four side faces (eight triangles) are exactly edge-on. The loop is the top
  // face's square: four vertices, area 1 x 1.
  const TriangleMesh cube = TriangleMesh::box(Vec3(1, 1, 1));
  SilhouetteExtractor extractor(cube);
  ContourLoops loops;
  extractor.extract(Vec3::UnitZ(), loops);
  ASSERT_EQ(loops.loop_count(), 1);
  EXPECT_EQ(loops.loop(0).size(), 4u);
  EXPECT_DOUBLE_EQ(ring_signed_area(projected_loop(cube, loops.loop(0), Vec3::UnitZ())), 1.0);
  int edge_on = 0;
  for (FaceSide s : extractor.face_sides()) edge_on += s == FaceSide::edge_on;
  EXPECT_EQ(edge_on, 8);
}

TEST(Silhouette, NonConvexLoopsAddUpToTheLitArea) {
  const TriangleMesh l = l_prism();
  ASSERT_TRUE(l.is_closed());
  ASSERT_FALSE(l.is_convex());
  SilhouetteExtractor extractor(l);
  ContourLoops loops;
  for (const Vec3& sun : sun_directions()) {
    SCOPED_TRACE(::testing::Message() << "sun = " << sun.transpose());
    extractor.extract(sun, loops);
    ASSERT_TRUE(loops.closed);
    double area = 0.0;
    for (int k = 0; k < loops.loop_count(); ++k) area += ring_signed_area(projected_loop(l, loops.loop(k), sun));
    EXPECT_NEAR(area, lit_projected_area(l, extractor.face_sides(), sun, 1), 1e-13);
  }
}

TEST(Silhouette, SteadyStateKeepsItsBuffers) {
  const TriangleMesh p = prism(16, 1.0);
  SilhouetteExtractor extractor(p);
  ContourLoops loops;
  extractor.extract(Vec3(1, 2, 3).normalized(), loops);
  const int* data = loops.vertices.data();
  const size_t capacity = loops.vertices.capacity();
  for (const Vec3& sun : sun_directions()) {
    extractor.extract(sun, loops);
    EXPECT_EQ(loops.vertices.data(), data);
    EXPECT_EQ(loops.vertices.capacity(), capacity);
  }
}

// A UV sphere stretched into an ellipsoid (an affine image of a convex polytope is convex), with
// the poles' fans of `slices` thin triangles that CAD tessellations have.
TriangleMesh ellipsoid(const Vec3& radii, int slices, int stacks) {
  return TriangleMesh::uv_ellipsoid(radii, slices, stacks);
}

// The same cyclic sequence of vertices, whatever vertex each starts at.
bool same_cycle(std::span<const int> a, std::span<const int> b) {
  if (a.size() != b.size() || a.empty()) return false;
  const auto start = std::find(b.begin(), b.end(), a[0]);
  if (start == b.end()) return false;
  const size_t offset = static_cast<size_t>(start - b.begin());
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i] != b[(i + offset) % b.size()]) return false;
  }
  return true;
}

// One Sun through both extractors of a convex body: `full` extracts its one loop into `b`; `ok`
// says whether `traced` traced it, and then its loop in `a` must be the extracted one.
void trace_and_extract(SilhouetteExtractor& traced, SilhouetteExtractor& full, const Vec3& sun, int step,
                       ContourLoops& a, ContourLoops& b, bool& ok) {
  full.extract(sun, b);
  ASSERT_EQ(b.loop_count(), 1) << "step " << step;
  ok = traced.trace_convex(sun, a);
  if (!ok) return;
  ASSERT_EQ(a.loop_count(), 1) << "step " << step;
  EXPECT_TRUE(same_cycle(a.loop(0), b.loop(0))) << "step " << step;
}

TEST(Silhouette, TracedConvexLoopIsTheExtractedLoop) {
  // A Sun moving in small steps (as between time steps) and jumping (no useful hint), on a
  // stretched UV sphere, its inside-out copy and a prism; the trace must give extract()'s loop
  // exactly whenever it reports success, and succeed on the smooth bodies.
  const TriangleMesh body = ellipsoid(Vec3(0.5, 0.8, 0.3), 64, 32);
  std::vector<TriangleMesh::Face> inward = body.faces();
  for (auto& f : inward) std::swap(f[1], f[2]);
  const TriangleMesh inverted = TriangleMesh::from_triangles(body.vertices(), inward);
  ASSERT_TRUE(body.is_convex());
  ASSERT_TRUE(inverted.is_convex());
  test::Rng rng(7);
  for (const auto& [mesh, sign] : {std::pair{&body, 1}, std::pair{&inverted, -1}}) {
    SilhouetteExtractor traced(*mesh, sign);
    SilhouetteExtractor full(*mesh, sign);
    ContourLoops a, b;
    int successes = 0;
    Vec3 sun(0.3, -0.4, 0.8);
    for (int step = 0; step < 400; ++step) {
      sun = step % 50 == 0 ? rng.normal_vec3() : Vec3(sun + 0.02 * rng.normal_vec3());
      sun.normalize();
      bool ok = false;
      ASSERT_NO_FATAL_FAILURE(trace_and_extract(traced, full, sun, step, a, b, ok));
      if (!ok) continue;
      ++successes;
    }
    EXPECT_EQ(successes, 400);
  }
  // A prism seen along its axis has edge-on sides next to the loop: the trace declines.
  const TriangleMesh p = prism(12, 1.0);
  SilhouetteExtractor e(p);
  ContourLoops loops;
  EXPECT_FALSE(e.trace_convex(Vec3::UnitZ(), loops));
  EXPECT_TRUE(e.trace_convex(Vec3(0.3, 0.2, 1.0).normalized(), loops));
  ContourLoops reference;
  e.extract(Vec3(0.3, 0.2, 1.0).normalized(), reference);
  EXPECT_TRUE(same_cycle(loops.loop(0), reference.loop(0)));
}

// A small mesh keeps its traced loops by lit set: a Sun with a lit set seen before gets the loop
// from the cache, which must be the loop of this Sun (the extracted one, and the half-edges on its
// edges), whichever Sun traced it first.
TEST(Silhouette, TracedLoopOfASeenLitSetIsThisSunsLoop) {
  const TriangleMesh box = TriangleMesh::box(Vec3(1, 2, 3));
  std::vector<TriangleMesh::Face> inward = box.faces();
  for (auto& f : inward) std::swap(f[1], f[2]);
  const TriangleMesh inverted = TriangleMesh::from_triangles(box.vertices(), inward);
  const TriangleMesh p = prism(12, 1.0);
  ASSERT_LE(p.faces().size(), SilhouetteExtractor::kLoopCacheFaces);
  test::Rng rng(11);
  for (const auto& [mesh, sign] : {std::pair{&box, 1}, std::pair{&inverted, -1}, std::pair{&p, 1}}) {
    SilhouetteExtractor traced(*mesh, sign);
    SilhouetteExtractor full(*mesh, sign);
    ContourLoops a, b;
    int successes = 0;
    for (int step = 0; step < 600; ++step) {
      const Vec3 sun = rng.normal_vec3().normalized();
      bool ok = false;
      ASSERT_NO_FATAL_FAILURE(trace_and_extract(traced, full, sun, step, a, b, ok));
      if (!ok) continue;
      ++successes;
      const std::span<const int> v = a.loop(0);
      const std::span<const int> half_edges = traced.loop_half_edges();
      ASSERT_EQ(half_edges.size(), v.size());
      const auto& faces = mesh->faces();
      const auto& welded = mesh->welded_index();
      for (size_t i = 0; i < v.size(); ++i) {
        const int h = half_edges[i];
        const int from = welded[faces[h / 3][h % 3]];
        const int to = welded[faces[h / 3][(h % 3 + 1) % 3]];
        const int v0 = v[i];
        const int v1 = v[(i + 1) % v.size()];
        EXPECT_TRUE((from == v0 && to == v1) || (from == v1 && to == v0)) << "step " << step << " edge " << i;
      }
    }
    EXPECT_GT(successes, 500);
  }
}

}  // namespace
}  // namespace umbra
