#include "umbra/model/error.hpp"
#include "umbra/model/mesh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>

#include "support/rng.hpp"

namespace umbra {
namespace {

TEST(TriangleMesh, BoxIsClosedConvexWithOutwardNormals) {
  const TriangleMesh box = TriangleMesh::box(Vec3(1, 2, 3), Vec3(5, 0, 0));
  EXPECT_EQ(box.faces().size(), 12u);
  EXPECT_EQ(box.edges().size(), 18u);  // 12 cube edges + 6 face diagonals
  EXPECT_TRUE(box.is_closed());
  EXPECT_TRUE(box.is_convex());
  double area = 0;
  for (size_t f = 0; f < box.faces().size(); ++f) {
    area += box.face_areas()[f];
    const Vec3 centroid =
        (box.vertices()[box.faces()[f][0]] + box.vertices()[box.faces()[f][1]] + box.vertices()[box.faces()[f][2]]) /
        3.0;
    EXPECT_GT(box.face_normals()[f].dot(centroid - Vec3(5, 0, 0)), 0) << "face " << f << " points inward";
  }
  EXPECT_NEAR(area, 2 * (1 * 2 + 2 * 3 + 1 * 3), 1e-12);
  EXPECT_TRUE(box.bounds().isApprox(Eigen::AlignedBox3d(Vec3(4.5, -1, -1.5), Vec3(5.5, 1, 1.5))));
}

TEST(TriangleMesh, RotatedBoxKeepsItsSize) {
  const Mat3 r = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const TriangleMesh box = TriangleMesh::box(Vec3(1, 2, 3), Vec3::Zero(), r);
  double area = 0;
  for (double a : box.face_areas()) area += a;
  EXPECT_NEAR(area, 22.0, 1e-12);
  EXPECT_TRUE(box.is_convex());
}

TEST(TriangleMesh, DropsZeroAreaFaces) {
  const std::vector<Vec3> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}};
  const TriangleMesh m = TriangleMesh::from_triangles(v, {{0, 1, 2}, {0, 1, 3}, {0, 0, 2}});
  EXPECT_EQ(m.faces().size(), 1u);
  EXPECT_EQ(m.dropped_faces(), 2);
  EXPECT_FALSE(m.is_closed());
}

TEST(TriangleMesh, WeldsRepeatedVerticesForAdjacency) {
  // Two triangles sharing an edge, stored as a soup with each vertex repeated (as in STL files).
  const std::vector<Vec3> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const TriangleMesh m = TriangleMesh::from_triangles(v, {{0, 1, 2}, {3, 4, 5}});
  EXPECT_EQ(m.edges().size(), 5u);
  int shared = 0;
  for (const MeshEdge& e : m.edges()) shared += e.face_count == 2;
  EXPECT_EQ(shared, 1);
}

TEST(TriangleMesh, NonConvexAndInconsistentWindingDetected) {
  TriangleMesh l = TriangleMesh::box(Vec3(2, 1, 1), Vec3(0, 0, 0));
  l.append(TriangleMesh::box(Vec3(1, 1, 1), Vec3(-0.5, 1, 0)));
  EXPECT_FALSE(l.is_convex());  // two boxes: closed, but not one convex body

  TriangleMesh box = TriangleMesh::box(Vec3(1, 1, 1));
  std::vector<TriangleMesh::Face> faces = box.faces();
  std::swap(faces[0][1], faces[0][2]);  // flip one triangle
  const TriangleMesh flipped = TriangleMesh::from_triangles(box.vertices(), faces);
  EXPECT_TRUE(flipped.is_closed());
  EXPECT_FALSE(flipped.is_convex());

  // Inward winding everywhere is still a convex body (orientation-independent).
  for (auto& f : faces) std::swap(f[1], f[2]);
  std::swap(faces[0][1], faces[0][2]);
  EXPECT_TRUE(TriangleMesh::from_triangles(box.vertices(), faces).is_convex());
}

// The O(faces x vertices) test that TriangleMesh::is_convex() used before it was made local: every
// vertex on the inner side of every face plane, all faces agreeing on the side. Kept as the reference.
bool brute_force_convex(const TriangleMesh& m) {
  if (!m.is_consistently_wound()) return false;
  const double tol = 1e-9 * m.scale();
  int side = 0;
  for (size_t f = 0; f < m.faces().size(); ++f) {
    const Vec3& p0 = m.vertices()[m.faces()[f][0]];
    double lo = 0, hi = 0;
    for (const Vec3& p : m.vertices()) {
      const double d = m.face_normals()[f].dot(p - p0);
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    const int face_side = hi <= tol ? -1 : (lo >= -tol ? 1 : 0);
    if (face_side == 0) return false;
    if (hi <= tol && lo >= -tol) continue;
    if (side == 0) side = face_side;
    if (face_side != side) return false;
  }
  return side != 0;
}

// Each edge of the mesh convex (the far vertex of each face behind the other face's plane): the
// naive local test that the non-convex cases below are built to pass.
bool edges_convex(const TriangleMesh& m) {
  const std::vector<int> twin = m.half_edge_twins();
  const auto& w = m.welded_index();
  auto pos = [&](int h) -> const Vec3& { return m.vertices()[w[m.faces()[h / 3][h % 3]]]; };
  const double tol = 1e-9 * m.scale();
  for (size_t h = 0; h < twin.size(); ++h) {
    if (twin[h] < 0) return false;
    const int t = twin[h];
    const Vec3& far = pos(3 * (t / 3) + (t % 3 + 2) % 3);
    if (m.face_normals()[h / 3].dot(far - pos(static_cast<int>(h))) > tol) return false;
  }
  return true;
}

TriangleMesh uv_sphere(double radius, int slices, int stacks) {
  return TriangleMesh::uv_ellipsoid(Vec3::Constant(radius), slices, stacks);
}

// Icosahedron subdivided `levels` times, vertices pushed onto the unit sphere: 20 * 4^levels faces.
TriangleMesh geodesic_sphere(int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (Vec3& p : v) p.normalize();
  std::vector<TriangleMesh::Face> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto [it, inserted] = mid.try_emplace(key, static_cast<int>(v.size()));
      if (inserted) v.push_back((v[a] + v[b]).normalized());
      return it->second;
    };
    std::vector<TriangleMesh::Face> next;
    for (const auto& tri : f) {
      const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
      next.push_back({tri[0], a, c});
      next.push_back({tri[1], b, a});
      next.push_back({tri[2], c, b});
      next.push_back({a, b, c});
    }
    f = std::move(next);
  }
  return TriangleMesh::from_triangles(std::move(v), f);
}

// Incremental convex hull of points in general position (random points on a sphere), outward
// winding; small inputs only (quadratic).
std::vector<TriangleMesh::Face> convex_hull_faces(const std::vector<Vec3>& p) {
  std::vector<TriangleMesh::Face> faces = {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {1, 3, 2}};
  const Vec3 inside = (p[0] + p[1] + p[2] + p[3]) / 4.0;
  auto normal = [&](const TriangleMesh::Face& f) { return Vec3((p[f[1]] - p[f[0]]).cross(p[f[2]] - p[f[0]])); };
  for (auto& f : faces) {
    if (normal(f).dot(p[f[0]] - inside) < 0) std::swap(f[1], f[2]);
  }
  for (int i = 4; i < static_cast<int>(p.size()); ++i) {
    std::vector<char> visible(faces.size());
    std::map<std::pair<int, int>, int> directed;  // edges of visible faces
    bool any = false;
    for (size_t k = 0; k < faces.size(); ++k) {
      visible[k] = normal(faces[k]).dot(p[i] - p[faces[k][0]]) > 0.0;
      any |= visible[k] != 0;
      if (visible[k]) {
        for (int e = 0; e < 3; ++e) directed[{faces[k][e], faces[k][(e + 1) % 3]}] = 1;
      }
    }
    if (!any) continue;
    std::vector<TriangleMesh::Face> kept;
    for (size_t k = 0; k < faces.size(); ++k) {
      if (!visible[k]) {
        kept.push_back(faces[k]);
        continue;
      }
      for (int e = 0; e < 3; ++e) {
        const int a = faces[k][e], b = faces[k][(e + 1) % 3];
        if (!directed.count({b, a})) kept.push_back({a, b, i});  // horizon edge
      }
    }
    faces = std::move(kept);
  }
  return faces;
}

TEST(TriangleMesh, ConvexityOfLargeSpheresIsDecidedQuickly) {
  // 99 538 triangles, the benchmarks' sphere100k: the old O(F x V) test needed ~5e9 plane tests
  // here, so the solver skipped it and sent the sphere down the polygon union.
  const TriangleMesh uv = uv_sphere(0.5, 317, 158);
  EXPECT_EQ(uv.faces().size(), 99538u);
  EXPECT_TRUE(uv.is_convex());
  const TriangleMesh geo = geodesic_sphere(5);  // 20 480 triangles
  EXPECT_TRUE(geo.is_convex());
  // The same far from the origin and inside out.
  std::vector<TriangleMesh::Face> inward = geo.faces();
  for (auto& f : inward) std::swap(f[1], f[2]);
  std::vector<Vec3> moved = geo.vertices();
  for (Vec3& p : moved) p = 1000.0 * p + Vec3(1e5, -2e5, 3e4);
  EXPECT_TRUE(TriangleMesh::from_triangles(moved, inward).is_convex());
  EXPECT_TRUE(uv_sphere(0.5, 8, 4).is_convex() && brute_force_convex(uv_sphere(0.5, 8, 4)));
}

TEST(TriangleMesh, NonConvexBodiesWithConvexEdgesAreRejected) {
  // Two disjoint boxes: closed, consistently wound, every edge convex, but two shells.
  TriangleMesh two = TriangleMesh::box(Vec3(1, 1, 1), Vec3(0, 0, 0));
  two.append(TriangleMesh::box(Vec3(1, 1, 1), Vec3(3, 0, 0)));
  EXPECT_TRUE(two.is_consistently_wound());
  EXPECT_TRUE(edges_convex(two));
  EXPECT_FALSE(two.is_convex());
  EXPECT_FALSE(brute_force_convex(two));

  // An octahedron wrapped twice about its axis: the equator has 8 vertices at 90-degree steps, each
  // lap at a slightly different radius so that nothing welds. Closed, one shell, all edges convex;
  // the star of each pole winds twice around it, which only the vertex test sees.
  std::vector<Vec3> v = {Vec3(0, 0, 1), Vec3(0, 0, -1)};
  for (int i = 0; i < 8; ++i) {
    const double phi = std::numbers::pi / 2 * i, r = i < 4 ? 1.0 : 1.001;
    v.emplace_back(r * std::cos(phi), r * std::sin(phi), 0.0);
  }
  std::vector<TriangleMesh::Face> f;
  for (int i = 0; i < 8; ++i) {
    f.push_back({0, 2 + i, 2 + (i + 1) % 8});
    f.push_back({1, 2 + (i + 1) % 8, 2 + i});
  }
  const TriangleMesh twice = TriangleMesh::from_triangles(v, f);
  EXPECT_TRUE(twice.is_consistently_wound());
  EXPECT_TRUE(edges_convex(twice));
  EXPECT_FALSE(twice.is_convex());
  EXPECT_FALSE(brute_force_convex(twice));
}

TEST(TriangleMesh, ReflexEdgesAreRejected) {
  // A cube with one top corner raised: the top diagonal becomes the only reflex edge.
  const TriangleMesh cube = TriangleMesh::box(Vec3(1, 1, 1));
  std::vector<Vec3> v = cube.vertices();
  v[5].z() += 0.2;
  const TriangleMesh dented = TriangleMesh::from_triangles(v, cube.faces());
  EXPECT_TRUE(dented.is_consistently_wound());
  EXPECT_FALSE(dented.is_convex());
  EXPECT_FALSE(brute_force_convex(dented));
  v[5].z() -= 0.4;  // lowered instead: the diagonal is a ridge, the body convex
  EXPECT_TRUE(TriangleMesh::from_triangles(v, cube.faces()).is_convex());

  // An L-shaped prism (the cap fanned from the reflex corner) and a torus.
  const std::vector<Vec2> l = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  std::vector<Vec3> lv;
  for (double z : {0.0, 1.0}) {
    for (const Vec2& p : l) lv.emplace_back(p.x(), p.y(), z);
  }
  std::vector<TriangleMesh::Face> lf;
  for (int i = 0; i < 6; ++i) {
    const int j = (i + 1) % 6;
    lf.push_back({i, j, 6 + j});
    lf.push_back({i, 6 + j, 6 + i});
  }
  for (int i : {4, 5, 0, 1}) {
    lf.push_back({3, (i + 1) % 6, i});          // bottom, seen from below
    lf.push_back({9, 6 + i, 6 + (i + 1) % 6});  // top
  }
  const TriangleMesh prism = TriangleMesh::from_triangles(lv, lf);
  EXPECT_TRUE(prism.is_consistently_wound());
  EXPECT_FALSE(prism.is_convex());
  EXPECT_FALSE(brute_force_convex(prism));

  std::vector<Vec3> tv;
  std::vector<TriangleMesh::Face> tf;
  const int nu = 24, nv = 12;
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const double a = 2 * std::numbers::pi * i / nu, b = 2 * std::numbers::pi * j / nv;
      tv.emplace_back((1 + 0.3 * std::cos(b)) * std::cos(a), (1 + 0.3 * std::cos(b)) * std::sin(a), 0.3 * std::sin(b));
      const int p = i * nv + j, q = ((i + 1) % nu) * nv + j, r = ((i + 1) % nu) * nv + (j + 1) % nv,
                s = i * nv + (j + 1) % nv;
      tf.push_back({p, q, r});
      tf.push_back({p, r, s});
    }
  }
  const TriangleMesh torus = TriangleMesh::from_triangles(tv, tf);
  EXPECT_TRUE(torus.is_consistently_wound());
  EXPECT_FALSE(torus.is_convex());
}

TEST(TriangleMesh, LocalConvexityAgreesWithTheBruteForceTest) {
  test::Rng rng(20261212);
  int convex = 0, dented = 0, cases = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 6 + trial % 40;
    std::vector<Vec3> p;
    for (int i = 0; i < n; ++i) p.push_back(rng.unit_vector());
    // An anisotropic scale and an offset: the hull stays convex, the tolerances see other scales.
    const Vec3 stretch = rng.uniform_vec3(0.5, 2.5);
    for (Vec3& q : p) q = q.cwiseProduct(stretch) + Vec3(10, -3, 7);
    const std::vector<TriangleMesh::Face> faces = convex_hull_faces(p);
    const TriangleMesh hull = TriangleMesh::from_triangles(p, faces);
    ASSERT_TRUE(hull.is_closed()) << "trial " << trial;
    EXPECT_TRUE(brute_force_convex(hull)) << "trial " << trial;
    EXPECT_EQ(hull.is_convex(), brute_force_convex(hull)) << "trial " << trial;
    convex += hull.is_convex();
    ++cases;
    // Move one vertex in or out along its radius: small moves often keep the body convex, larger
    // ones make reflex edges; the two tests must agree either way.
    for (double amount : {-0.3, -0.05, 0.02, 0.3}) {
      std::vector<Vec3> q = p;
      const int k = rng.integer(0, n - 1);
      q[k] = Vec3(10, -3, 7) + (q[k] - Vec3(10, -3, 7)) * (1.0 + amount);
      const TriangleMesh m = TriangleMesh::from_triangles(q, faces);
      if (m.dropped_faces() != 0) continue;
      const bool reference = brute_force_convex(m);
      EXPECT_EQ(m.is_convex(), reference) << "trial " << trial << " amount " << amount;
      dented += !reference;
      ++cases;
    }
  }
  EXPECT_EQ(convex, 300);
  EXPECT_GT(dented, 300);  // the family is not all convex
  EXPECT_GT(cases, 1400);
}

// The same faces with every triangle's winding reversed (the mesh's inside is unchanged).
TriangleMesh reversed(const TriangleMesh& m) {
  std::vector<TriangleMesh::Face> faces = m.faces();
  for (TriangleMesh::Face& f : faces) std::swap(f[1], f[2]);
  return TriangleMesh::from_triangles(m.vertices(), faces);
}

TEST(TriangleMesh, EnclosesExactlyThePointsInsideARotatedBox) {
  test::Rng rng(20260601);
  const Vec3 size(1.0, 2.0, 0.5), centre(3.0, -1.0, 2.0);
  const Mat3 r = rng.rotation();
  const TriangleMesh box = TriangleMesh::box(size, centre, r), inward = reversed(box);
  int inside = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    const Vec3 local = rng.uniform_vec3(-1.5, 1.5);  // in the box's frame, in half sizes
    // Points within 1e-9 of a face are on the surface, where either answer is right.
    if ((local.cwiseAbs() - Vec3::Ones()).cwiseAbs().minCoeff() < 1e-9) continue;
    const bool truth = (local.cwiseAbs().array() < 1.0).all();
    const Vec3 p = centre + r * local.cwiseProduct(0.5 * size);
    EXPECT_EQ(box.encloses(p), truth) << "trial " << trial;
    EXPECT_EQ(inward.encloses(p), truth) << "trial " << trial << " (inward winding)";
    inside += truth;
  }
  EXPECT_GT(inside, 1000);  // (2/3)^3 of the draws: both answers are exercised
  EXPECT_LT(inside, 2000);
}

TEST(TriangleMesh, EnclosesAShellButNotItsCavityOrTheGapBetweenParts) {
  // A 4 m box with a 2 m cavity (its inner wall a second closed surface), and a separate 1 m box
  // beside it: inside counts the crossings' parity, so the cavity is outside.
  TriangleMesh mesh = TriangleMesh::box(Vec3(4, 4, 4));
  mesh.append(reversed(TriangleMesh::box(Vec3(2, 2, 2))));
  mesh.append(TriangleMesh::box(Vec3(1, 1, 1), Vec3(5, 0, 0)));
  ASSERT_TRUE(mesh.is_closed());
  EXPECT_TRUE(mesh.encloses(Vec3(1.5, 0.1, -0.2)));   // in the wall
  EXPECT_FALSE(mesh.encloses(Vec3(0.1, 0.2, 0.3)));   // in the cavity
  EXPECT_FALSE(mesh.encloses(Vec3(3.0, 0.1, 0.2)));   // between the two parts
  EXPECT_TRUE(mesh.encloses(Vec3(5.1, -0.2, 0.3)));   // in the small box
  EXPECT_FALSE(mesh.encloses(Vec3(7.0, 0.0, 0.0)));   // beyond it
}

TEST(TriangleMesh, EnclosesTheInsideOfAnEllipsoid) {
  // The UV ellipsoid is inscribed: its vertices lie on the ellipsoid, and with 48 slices and 24
  // stacks its faces stay beyond cos(pi / 48) cos(pi / 48) > 0.99 of the way to it (the in-radius
  // of the scaled sphere), so a point at a scaled radius below 0.99 is inside, above 1 outside.
  const Vec3 radii(2.0, 1.0, 0.5), centre(-1.0, 4.0, 0.0);
  const TriangleMesh e = TriangleMesh::uv_ellipsoid(radii, 48, 24, centre);
  test::Rng rng(20260602);
  int inside = 0, outside = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Vec3 scaled = rng.uniform_vec3(-1.3, 1.3);
    const double radius = scaled.norm();
    if (radius >= 0.99 && radius <= 1.0) continue;
    const Vec3 p = centre + scaled.cwiseProduct(radii);
    EXPECT_EQ(e.encloses(p), radius < 0.99) << "trial " << trial << " at scaled radius " << radius;
    (radius < 0.99 ? inside : outside) += 1;
  }
  EXPECT_GT(inside, 500);
  EXPECT_GT(outside, 500);
}

}  // namespace
}  // namespace umbra
