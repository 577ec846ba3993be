// Receivers (model/receiver.hpp): the face groups of a box and of a two-sided plate, panel sides at
// a pose, the stratified triangle samples (count, equal areas, inside) and the bound on their error
// against a straight shadow edge whose exact answer is known.
#include "umbra/model/illumination.hpp"
#include "umbra/model/receiver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace umbra {
namespace {

Spacecraft box_and_panel() {
  Spacecraft sc;
  sc.parts.push_back(BodyPart{"bus", TriangleMesh::box(Vec3(1, 2, 3)), false, OpticalProperties{0.1, 0.2}});
  sc.panels.push_back(Panel::from_corner("wing", Vec3(0.5, 1, 0), Vec3::UnitX(), Vec3::UnitZ(), 2.0, 1.0, 4, 2));
  return sc;
}

TEST(Receivers, ABoxHasSixFacesThenEachPanelHasTwoSides) {
  const std::vector<Receiver> r = make_receivers(box_and_panel());
  ASSERT_EQ(r.size(), 8u);
  double total = 0;
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(r[k].kind, ReceiverKind::body_face);
    EXPECT_EQ(r[k].triangles.size(), 2u);
    ASSERT_TRUE(r[k].optical.has_value());
    EXPECT_EQ(r[k].optical->diffuse, 0.2);
    for (const Triangle3& t : r[k].triangles) EXPECT_GT((t[1] - t[0]).cross(t[2] - t[0]).dot(r[k].normal), 0.0);
    total += r[k].area_m2;
  }
  EXPECT_NEAR(total, 2 * (1 * 2 + 2 * 3 + 1 * 3), 1e-12);
  // Each group names its triangles' faces in the mesh: together every face once.
  const TriangleMesh mesh = box_and_panel().parts[0].mesh;
  std::vector<int> seen(mesh.faces().size(), 0);
  for (int k = 0; k < 6; ++k) {
    ASSERT_EQ(r[k].faces.size(), r[k].triangles.size());
    for (size_t i = 0; i < r[k].faces.size(); ++i) {
      const TriangleMesh::Face& f = mesh.faces()[static_cast<size_t>(r[k].faces[i])];
      for (int v = 0; v < 3; ++v) EXPECT_EQ(r[k].triangles[i][v], mesh.vertices()[f[v]]);
      ++seen[static_cast<size_t>(r[k].faces[i])];
    }
  }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), static_cast<long>(seen.size()));
  EXPECT_TRUE(r[6].faces.empty());
  EXPECT_EQ(r[6].name, "wing:front");
  EXPECT_EQ(r[7].name, "wing:back");
  EXPECT_FALSE(r[6].optical.has_value());
  Vec3 n;
  std::vector<Triangle3> tris;
  receiver_geometry(r[7], box_and_panel().panels, n, tris);
  EXPECT_NEAR((n - Vec3(0, 1, 0)).norm(), 0, 1e-15);  // the front is u x v = x x z = -y
  const Vec3 front = box_and_panel().panels[0].normal();
  EXPECT_NEAR((n + front).norm(), 0, 1e-15);
  for (const Triangle3& t : tris) EXPECT_GT((t[1] - t[0]).cross(t[2] - t[0]).dot(n), 0.0);
  EXPECT_NEAR((triangles_centroid(tris) - Vec3(1.5, 1, 0.5)).norm(), 0, 1e-15);
}

TEST(Receivers, ATwoSidedPlateReceivesOnBothSides) {
  Spacecraft sc;
  const TriangleMesh sheet = TriangleMesh::from_triangles({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 2, 3}});
  sc.parts.push_back(BodyPart{"sheet", sheet, true, std::nullopt});
  const std::vector<Receiver> r = make_receivers(sc);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].name, "sheet:+z");
  EXPECT_EQ(r[1].name, "sheet:+z:back");
  EXPECT_EQ(r[1].normal, Vec3(0, 0, -1));
  for (const Triangle3& t : r[1].triangles) EXPECT_LT((t[1] - t[0]).cross(t[2] - t[0]).z(), 0.0);
  EXPECT_EQ(r[1].faces, r[0].faces);  // the same triangles, seen from the other side
  sc.parts[0].two_sided = false;
  EXPECT_EQ(make_receivers(sc).size(), 1u);
}

TEST(Receivers, BoxGroupsAreNamedByAxisAndTooManyNormalsSkipThePart) {
  Spacecraft sc;
  sc.parts.push_back(BodyPart{"bus", TriangleMesh::box(Vec3(1, 2, 3))});
  const auto groups = make_receivers(sc, 64);
  ASSERT_EQ(groups.size(), 6u);
  EXPECT_TRUE(std::any_of(groups.begin(), groups.end(), [](const Receiver& g) { return g.name == "bus:-z"; }));
  std::vector<std::string> skipped;
  EXPECT_TRUE(make_receivers(sc, 3, &skipped).empty());
  EXPECT_EQ(skipped, std::vector<std::string>{"bus"});
}

TEST(Receivers, CurvedPartsAreNotSplitIntoFacets) {
  Spacecraft sc;
  sc.parts.push_back(BodyPart{"ball", TriangleMesh::uv_ellipsoid(Vec3(1, 1, 1), 32, 16), false, std::nullopt});
  std::vector<std::string> skipped;
  EXPECT_TRUE(make_receivers(sc, kMaxFaceGroupsPerPart, &skipped).empty());
  ASSERT_EQ(skipped.size(), 1u);
  EXPECT_EQ(skipped[0], "ball");
}

TEST(TriangleSamples, NSquaredEqualAreaSamplesInside) {
  const Triangle3 tri = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0.5, 1.5, 0)};
  for (int n : {1, 2, 5, 17}) {
    std::vector<Vec3> s;
    triangle_samples(tri, n, s);
    ASSERT_EQ(s.size(), static_cast<size_t>(n * n));
    Vec3 mean = Vec3::Zero();
    for (const Vec3& p : s) {
      mean += p / static_cast<double>(s.size());
      // Barycentric coordinates all positive.
      const Vec3 a = tri[0], b = tri[1], c = tri[2];
      const double area = (b - a).cross(c - a).z();
      EXPECT_GT((b - p).cross(c - p).z() / area, 0.0);
      EXPECT_GT((c - p).cross(a - p).z() / area, 0.0);
      EXPECT_GT((a - p).cross(b - p).z() / area, 0.0);
    }
    // Equal areas, one sample at each centroid: the samples' mean is the triangle's centroid.
    EXPECT_NEAR((mean - (tri[0] + tri[1] + tri[2]) / 3.0).norm(), 0.0, 1e-14);
  }
  EXPECT_EQ(triangle_subdivisions(2.0, 100.0), 15);  // 15^2 = 225 >= 200
  EXPECT_EQ(triangle_subdivisions(2.0, 0.0), 1);
}

TEST(TriangleSamples, TheBoundHoldsForRandomStraightShadowEdges) {
  // The shadow is the half-plane x < c through the triangle; exact lit area by clipping.
  const Triangle3 tri = {Vec3(0, 0, 0), Vec3(3, 0.2, 0), Vec3(1, 2, 0)};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(0, 2 * std::acos(-1.0)), offset(-0.5, 0.5);
  for (int trial = 0; trial < 200; ++trial) {
    const double th = angle(rng);
    const Vec2 m(std::cos(th), std::sin(th));
    const Vec2 c2 = Vec2(4.0 / 3, 2.2 / 3) + offset(rng) * m;
    const double d = m.dot(c2);  // shadow where m . p < d
    // Exact lit area: the triangle clipped to m . p >= d (Sutherland-Hodgman).
    std::vector<Vec2> poly = {Vec2(0, 0), Vec2(3, 0.2), Vec2(1, 2)}, out;
    for (size_t i = 0; i < poly.size(); ++i) {
      const Vec2 p = poly[i], q = poly[(i + 1) % poly.size()];
      const double dp = m.dot(p) - d, dq = m.dot(q) - d;
      if (dp >= 0) out.push_back(p);
      if ((dp >= 0) != (dq >= 0)) out.push_back(p + (q - p) * (dp / (dp - dq)));
    }
    double exact = 0;
    for (size_t i = 0; i < out.size(); ++i) {
      const Vec2 p = out[i], q = out[(i + 1) % out.size()];
      exact += 0.5 * (p.x() * q.y() - q.x() * p.y());
    }
    const Vec2 dir(-m.y(), m.x());
    const std::array<Vec3, 2> seg = {Vec3(c2.x() - 10 * dir.x(), c2.y() - 10 * dir.y(), 0),
                                     Vec3(c2.x() + 10 * dir.x(), c2.y() + 10 * dir.y(), 0)};
    for (int n : {3, 10, 40}) {
      std::vector<Vec3> s;
      triangle_samples(tri, n, s);
      int lit = 0;
      for (const Vec3& p : s) lit += m.dot(Vec2(p.x(), p.y())) >= d;
      const double area = 0.5 * (tri[1] - tri[0]).cross(tri[2] - tri[0]).norm();
      const double sampled = area * lit / (n * n);
      const double bound = triangle_sample_area_bound(tri, n, std::span<const std::array<Vec3, 2>>(&seg, 1));
      EXPECT_LE(std::fabs(sampled - exact), bound) << "trial " << trial << " n " << n;
      EXPECT_LE(bound, 12.0 * std::sqrt(2.0) * area / n);  // shrinks like 1/n
    }
  }
}

}  // namespace
}  // namespace umbra
