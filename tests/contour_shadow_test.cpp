// ContourShadow, the general path of the contour projection: the loops of the contour edges and
// plane cuts, filled with the positive rule, against a brute-force union of every counted face cut
// at the panel's plane (seeded random open, non-convex, inconsistently wound and non-manifold
// meshes); the hierarchy's plane cut against a count over all faces; analytic shadows through the
// solver; triangle soups welded at load time.
#include "internal/contour_shadow.hpp"

#include "internal/polygon_union.hpp"
#include "umbra/projection/contour_projection_solver.hpp"
#include "umbra/scenario/mesh_import.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "support/rng.hpp"
#include "support/sanitizer.hpp"
#include "support/scenes.hpp"

namespace umbra {
namespace {

constexpr double kPanelArea = 4.0;
constexpr double kExact = 1e-9 * kPanelArea;  // the projection's exactness, as projection_test

using test::floor_panel;
using test::Rng;
using test::sun_toward;

double eps_for(const TriangleMesh& mesh) { return 1e-12 * std::max(mesh.scale(), 1.0); }

// The reference: every counted face, cut at h = eps by its own Sutherland-Hodgman, projected,
// turned counter-clockwise and unioned one by one.
double brute_force_area(const TriangleMesh& mesh, const PanelFrame& frame, const Vec3& sun, bool lit_only,
                        int outward = 1) {
  PolygonUnion all;
  all.reset(frame.window);
  std::vector<Vec2> poly;
  for (size_t f = 0; f < mesh.faces().size(); ++f) {
    const double c = mesh.face_normals()[f].dot(sun);
    if (std::abs(c) <= ContourShadow::kEdgeOnCos) continue;
    if (lit_only && outward * c <= 0.0) continue;
    poly.clear();
    for (int k = 0; k < 3; ++k) {
      const Vec3 a = frame.local(mesh.vertices()[mesh.faces()[f][k]]);
      const Vec3 b = frame.local(mesh.vertices()[mesh.faces()[f][(k + 1) % 3]]);
      const bool a_in = a.z() > frame.eps;
      const bool b_in = b.z() > frame.eps;
      if (a_in) poly.push_back(frame.project(a));
      if (a_in != b_in) {
        Vec3 x = a + (b - a) * ((a.z() - frame.eps) / (a.z() - b.z()));
        x.z() = frame.eps;
        poly.push_back(frame.project(x));
      }
    }
    if (poly.size() < 3) continue;
    if (ring_signed_area(poly) < 0.0) std::reverse(poly.begin(), poly.end());
    all.add(poly);
  }
  ShadowRegion region;
  all.compute(region);
  return region.area_m2();
}

double contour_area(ContourShadow& shadow, const PanelFrame& frame, const Vec3& sun) {
  shadow.classify(sun);
  ShadowRegion loops;
  EXPECT_TRUE(shadow.loops(frame, loops)) << "the arcs did not close";
  PolygonUnion u;
  u.reset(frame.window);
  for (int r = 0; r < loops.ring_count(); ++r) u.add(loops.ring(r));
  ShadowRegion region;
  u.compute(region);
  return region.area_m2();
}

// A random height field over [x0, x0 + 1.2] x [y0, y0 + 1.2]: open and non-convex, with heights on
// both sides of the floor's plane; `flip` reverses some faces (inconsistent winding).
TriangleMesh random_terrain(Rng& rng, bool flip) {
  const int n = rng.integer(2, 10);
  const double x0 = rng.uniform(0.0, 0.8);
  const double y0 = rng.uniform(0.0, 0.8);
  std::vector<Vec3> v;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      v.emplace_back(x0 + 1.2 * i / n + rng.uniform(-0.02, 0.02), y0 + 1.2 * j / n, rng.uniform(-0.4, 0.8));
    }
  }
  std::vector<TriangleMesh::Face> f;
  auto id = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      TriangleMesh::Face a{id(i, j), id(i + 1, j), id(i + 1, j + 1)};
      TriangleMesh::Face b{id(i, j), id(i + 1, j + 1), id(i, j + 1)};
      if (flip && rng.chance(0.3)) std::swap(a[1], a[2]);
      if (flip && rng.chance(0.3)) std::swap(b[1], b[2]);
      f.push_back(a);
      f.push_back(b);
    }
  }
  return TriangleMesh::from_triangles(std::move(v), f);
}

// A closed, outward-wound star-shaped blob (a UV sphere with random radii), centred near the floor's
// plane so that the plane cuts it: non-convex.
TriangleMesh random_blob(Rng& rng) {
  const int slices = rng.integer(5, 24);
  const int stacks = rng.integer(3, 12);
  TriangleMesh s = TriangleMesh::uv_ellipsoid(Vec3(0.5, 0.4, 0.45), slices, stacks, Vec3(1.0, 1.0, 0.0));
  std::vector<Vec3> v = s.vertices();
  const Vec3 c(1.0, 1.0, rng.uniform(-0.3, 0.3));
  for (Vec3& p : v) p = c + (p - Vec3(1.0, 1.0, 0.0)) * rng.uniform(0.6, 1.2);
  return TriangleMesh::from_triangles(std::move(v), s.faces());
}

Vec3 random_sun(Rng& rng) {
  return Vec3(rng.uniform(-0.8, 0.8), rng.uniform(-0.8, 0.8), rng.uniform(0.25, 1.0)).normalized();
}

TEST(ContourShadow, RandomOpenMeshesCutByThePlaneMatchTheBruteForceUnion) {
  for (uint64_t seed = 1; seed <= 60; ++seed) {
    Rng rng(seed);
    const TriangleMesh mesh = random_terrain(rng, seed % 2 == 0);
    const Vec3 sun = random_sun(rng);
    const PanelFrame frame(floor_panel(1, 1), sun, eps_for(mesh));
    ContourShadow shadow(mesh, ContourShadow::Counted::all);
    const double want = brute_force_area(mesh, frame, sun, false);
    EXPECT_NEAR(contour_area(shadow, frame, sun), want, kExact) << "seed " << seed;
    EXPECT_GT(want, 0.0) << "seed " << seed;
  }
}

TEST(ContourShadow, RandomClosedNonConvexMeshesCutByThePlaneMatchTheBruteForceUnion) {
  for (uint64_t seed = 1; seed <= 60; ++seed) {
    Rng rng(seed);
    const TriangleMesh mesh = random_blob(rng);
    ASSERT_TRUE(mesh.is_consistently_wound());
    const Vec3 sun = random_sun(rng);
    const PanelFrame frame(floor_panel(1, 1), sun, eps_for(mesh));
    // Lit faces only (closed and outward) and every face give the same shadow, as the reference does.
    const double want = brute_force_area(mesh, frame, sun, false);
    EXPECT_NEAR(brute_force_area(mesh, frame, sun, true), want, kExact) << "seed " << seed;
    ContourShadow lit(mesh, ContourShadow::Counted::lit_only, 1);
    ContourShadow all(mesh, ContourShadow::Counted::all);
    EXPECT_NEAR(contour_area(lit, frame, sun), want, kExact) << "seed " << seed;
    EXPECT_NEAR(contour_area(all, frame, sun), want, kExact) << "seed " << seed;
    // Inside-out storage with the outward sign -1 is the same body.
    std::vector<TriangleMesh::Face> reversed = mesh.faces();
    for (auto& t : reversed) std::swap(t[1], t[2]);
    const TriangleMesh inverted = TriangleMesh::from_triangles(mesh.vertices(), reversed);
    ContourShadow lit_inverted(inverted, ContourShadow::Counted::lit_only, -1);
    EXPECT_NEAR(contour_area(lit_inverted, frame, sun), want, kExact) << "seed " << seed;
  }
}

TEST(ContourShadow, NonManifoldFinsAndLooseTrianglesMatchTheBruteForceUnion) {
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    Rng rng(seed);
    // A terrain plus fins standing on some of its edges (three or more faces on one edge) and loose
    // triangles sharing nothing.
    TriangleMesh terrain = random_terrain(rng, true);
    std::vector<Vec3> v = terrain.vertices();
    std::vector<TriangleMesh::Face> f = terrain.faces();
    for (int k = 0; k < 6; ++k) {
      const auto& e = terrain.edges()[rng.integer(0, static_cast<int>(terrain.edges().size()) - 1)];
      v.push_back(0.5 * (v[e.v0] + v[e.v1]) + Vec3(rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), 0.5));
      f.push_back({e.v0, e.v1, static_cast<int>(v.size()) - 1});
    }
    for (int k = 0; k < 4; ++k) {
      const Vec3 c(rng.uniform(0.2, 1.8), rng.uniform(0.2, 1.8), rng.uniform(-0.2, 0.6));
      for (int i = 0; i < 3; ++i)
        v.push_back(c + Vec3(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)));
      const int b = static_cast<int>(v.size()) - 3;
      f.push_back({b, b + 1, b + 2});
    }
    const TriangleMesh mesh = TriangleMesh::from_triangles(std::move(v), f);
    const Vec3 sun = random_sun(rng);
    const PanelFrame frame(floor_panel(1, 1), sun, eps_for(mesh));
    ContourShadow shadow(mesh, ContourShadow::Counted::all);
    EXPECT_NEAR(contour_area(shadow, frame, sun), brute_force_area(mesh, frame, sun, false), kExact) << "seed " << seed;
  }
}

TEST(ContourShadow, ContourIsTheLitBackBoundaryAndTheHierarchyCutsExactlyTheStraddlingFaces) {
  // A 10k-triangle sphere cut through its centre by the floor's plane.
  const TriangleMesh mesh = TriangleMesh::uv_ellipsoid(Vec3::Constant(0.5), 100, 50, Vec3(1.0, 1.0, 0.0));
  const Vec3 sun = Vec3(0.3, 0.2, 1.0).normalized();
  const PanelFrame frame(floor_panel(1, 1), sun, eps_for(mesh));
  ContourShadow shadow(mesh, ContourShadow::Counted::lit_only, 1);
  shadow.classify(sun);
  size_t lit_back = 0;
  size_t straddling_lit = 0;
  for (const MeshEdge& e : mesh.edges()) {
    const double c0 = mesh.face_normals()[e.face0].dot(sun);
    const double c1 = mesh.face_normals()[e.face1].dot(sun);
    if ((c0 > ContourShadow::kEdgeOnCos) != (c1 > ContourShadow::kEdgeOnCos)) ++lit_back;
  }
  for (size_t f = 0; f < mesh.faces().size(); ++f) {
    if (!(mesh.face_normals()[f].dot(sun) > ContourShadow::kEdgeOnCos)) continue;
    int above = 0;
    for (int v : mesh.faces()[f]) above += frame.local(mesh.vertices()[v]).z() > frame.eps;
    if (above == 1 || above == 2) ++straddling_lit;
  }
  EXPECT_EQ(shadow.contour_half_edges(), lit_back);
  ShadowRegion loops;
  ASSERT_TRUE(shadow.loops(frame, loops));
  EXPECT_EQ(shadow.cut_faces(), straddling_lit);
  EXPECT_GT(straddling_lit, 0u);
  // The half sphere above the plane seen along the Sun: the half disk of radius 0.5 (its cut) on
  // one side, half the whole sphere's shadow (an ellipse of semi-axes 0.5 and 0.5 / cos(zenith)) on
  // the other, which the polygonal sphere approaches to 1e-3.
  const double analytic = 0.5 * std::numbers::pi * 0.25 * (1.0 + 1.0 / sun.z());
  EXPECT_NEAR(contour_area(shadow, frame, sun), analytic, 2e-3 * analytic);
  // A plane far below the body: nothing straddles, the hierarchy cuts no face.
  const Panel low = Panel::from_corner("low", Vec3(0, 0, -5), Vec3::UnitX(), Vec3::UnitY(), 2.0, 2.0, 1, 1);
  const PanelFrame far(low, sun, eps_for(mesh));
  loops.clear();
  ASSERT_TRUE(shadow.loops(far, loops));
  EXPECT_EQ(shadow.cut_faces(), 0u);
}

// The torus is the hierarchy's hard case: normals of every direction close together.
TriangleMesh torus(int nu, int nv) {
  std::vector<Vec3> v;
  std::vector<TriangleMesh::Face> f;
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const double a = 2 * std::numbers::pi * i / nu, b = 2 * std::numbers::pi * j / nv;
      v.emplace_back(1.0 + (0.45 + 0.15 * std::cos(b)) * std::cos(a), 1.0 + (0.45 + 0.15 * std::cos(b)) * std::sin(a),
                     0.15 * std::sin(b));
    }
  }
  auto id = [&](int i, int j) { return (j % nv) * nu + (i % nu); };
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      f.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      f.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return TriangleMesh::from_triangles(std::move(v), f);
}

std::vector<int> sorted(std::vector<int> c) {
  std::sort(c.begin(), c.end());
  return c;
}

// The classification's test meshes: closed blobs counted both ways, an inconsistently wound
// terrain, a fine ellipsoid and a torus (the hierarchy's hard cases: normals of every direction
// close together).
std::vector<std::pair<TriangleMesh, ContourShadow::Counted>> classification_meshes(Rng& rng) {
  std::vector<std::pair<TriangleMesh, ContourShadow::Counted>> meshes;
  meshes.emplace_back(random_blob(rng), ContourShadow::Counted::lit_only);
  meshes.emplace_back(random_blob(rng), ContourShadow::Counted::all);
  meshes.emplace_back(random_terrain(rng, true), ContourShadow::Counted::all);
  meshes.emplace_back(TriangleMesh::uv_ellipsoid(Vec3(0.5, 0.3, 0.4), rng.integer(20, 200), rng.integer(10, 100)),
                      ContourShadow::Counted::lit_only);
  meshes.emplace_back(torus(rng.integer(20, 150), rng.integer(10, 80)), ContourShadow::Counted::all);
  return meshes;
}

TEST(ContourShadow, TheNormalConeWalkFindsExactlyTheContourOfTheFaceByFacePass) {
  auto sorted_contour = [](ContourShadow& shadow, const Vec3& sun, bool every_face) {
    if (every_face) {
      shadow.classify_every_face(sun);
    } else {
      shadow.classify_from_scratch(sun);
    }
    return sorted(shadow.contour());
  };
  // A sanitizer build walks the first 8 seeds' meshes (tests/support/sanitizer.hpp).
  const int seeds = test::sanitized_count(40, 5);
  for (uint64_t seed = 1; seed <= static_cast<uint64_t>(seeds); ++seed) {
    Rng rng(seed);
    const std::vector<std::pair<TriangleMesh, ContourShadow::Counted>> meshes = classification_meshes(rng);
    for (const auto& [mesh, counted] : meshes) {
      ContourShadow shadow(mesh, counted, 1);
      for (int k = 0; k < 5; ++k) {
        Vec3 sun = random_sun(rng);
        if (k == 0) sun = Vec3::UnitZ();  // axis-aligned: many faces exactly edge-on
        const std::vector<int> flat = sorted_contour(shadow, sun, true);
        EXPECT_EQ(sorted_contour(shadow, sun, false), flat) << "seed " << seed << " sun " << sun.transpose();
        // The loops from either classification close.
        ShadowRegion loops;
        EXPECT_TRUE(shadow.loops(PanelFrame(floor_panel(1, 1), sun, eps_for(mesh)), loops));
      }
    }
  }
}

// A unit rotation of `sun` by `degrees` about a random axis across it.
Vec3 turned(Rng& rng, const Vec3& sun, double degrees) {
  const Vec3 axis = sun.cross(Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1))).normalized();
  return (Eigen::AngleAxisd(degrees * std::numbers::pi / 180.0, axis) * sun).normalized();
}

TEST(ContourShadow, TheIncrementalContourIsTheWalksOnEveryStepOfRandomSunPaths) {
  // Coherence checked, not assumed: along random Sun paths (steps of 0 to 12 degrees, some exactly
  // repeated, some axis-aligned with faces exactly edge-on), every step's contour is the set the
  // face-by-face pass finds, whether classify() updated the last one or, past 1 degree, started
  // from scratch; the loops of every step close.
  size_t incremental_steps = 0;
  size_t scratch_steps = 0;
  // A sanitizer build follows the first 6 seeds' paths (tests/support/sanitizer.hpp).
  const int seeds = test::sanitized_count(30, 5);
  for (uint64_t seed = 1; seed <= static_cast<uint64_t>(seeds); ++seed) {
    Rng rng(seed);
    const std::vector<std::pair<TriangleMesh, ContourShadow::Counted>> meshes = classification_meshes(rng);
    for (const auto& [mesh, counted] : meshes) {
      ContourShadow shadow(mesh, counted, 1);
      ContourShadow reference(mesh, counted, 1);
      Vec3 sun = random_sun(rng);
      for (int k = 0; k < 25; ++k) {
        const double r = rng.uniform(0.0, 1.0);
        if (k == 7) {
          sun = Vec3::UnitZ();  // many faces exactly edge-on
        } else if (r < 0.1) {
          // the same Sun again
        } else {
          sun = turned(rng, sun, r < 0.85 ? rng.uniform(0.0, 0.99) : rng.uniform(1.1, 12.0));
        }
        shadow.classify(sun);
        reference.classify_every_face(sun);
        ASSERT_EQ(sorted(shadow.contour()), sorted(reference.contour())) << "seed " << seed << " step " << k;
        (shadow.work().incremental ? incremental_steps : scratch_steps) += 1;
        ShadowRegion loops;
        EXPECT_TRUE(shadow.loops(PanelFrame(floor_panel(1, 1), sun, eps_for(mesh)), loops));
      }
    }
  }
  // Both paths ran, in proportion to the seeds followed.
  EXPECT_GT(incremental_steps, 1000u * static_cast<size_t>(seeds) / 30);
  EXPECT_GT(scratch_steps, 100u * static_cast<size_t>(seeds) / 30);
}

TEST(ContourShadow, CoherenceFallsBackToTheWalkWhenTheSunJumpsOrTooManyFacesChange) {
  // A flat 64 x 64 plate (8192 faces with normal +z): the Sun crossing its horizon by half a degree
  // turns every face over, more than the eighth of the faces the update may touch, so classify()
  // abandons it for the walk from scratch; the contour is still exact.
  const int n = 64;
  std::vector<Vec3> v;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) v.emplace_back(1.0 * i / n, 1.0 * j / n, 0.5);
  }
  std::vector<TriangleMesh::Face> f;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      f.push_back({a, a + 1, a + n + 2});
      f.push_back({a, a + n + 2, a + n + 1});
    }
  }
  const TriangleMesh plate = TriangleMesh::from_triangles(std::move(v), f);
  ContourShadow shadow(plate, ContourShadow::Counted::all, 1);
  ContourShadow reference(plate, ContourShadow::Counted::all, 1);
  auto elevation = [](double degrees) {
    const double a = degrees * std::numbers::pi / 180.0;
    return Vec3(std::cos(a), 0.0, std::sin(a));
  };
  shadow.classify(elevation(0.5));
  EXPECT_FALSE(shadow.work().incremental);  // the first step has nothing to update
  // Half a degree higher: no face turns over, the update touches none.
  shadow.classify(elevation(1.0));
  EXPECT_TRUE(shadow.work().incremental);
  EXPECT_EQ(shadow.work().changed_faces, 0u);
  reference.classify_every_face(elevation(1.0));
  EXPECT_EQ(sorted(shadow.contour()), sorted(reference.contour()));
  EXPECT_EQ(shadow.contour().size(), 4u * n);  // the plate's rim, every face counted
  // 0.3 degrees below the horizon: all 8192 faces turn over, past the update's budget.
  shadow.classify(elevation(0.2));
  shadow.classify(elevation(-0.3));
  EXPECT_FALSE(shadow.work().incremental);
  EXPECT_GT(shadow.work().abandoned_after, 8192u / 8);
  reference.classify_every_face(elevation(-0.3));
  EXPECT_EQ(sorted(shadow.contour()), sorted(reference.contour()));
  EXPECT_EQ(shadow.contour().size(), 4u * n);
  // A jump of more than a degree: from scratch as well, before any face is looked at.
  shadow.classify(elevation(-2.0));
  EXPECT_FALSE(shadow.work().incremental);
  EXPECT_EQ(shadow.work().abandoned_after, 0u);
  reference.classify_every_face(elevation(-2.0));
  EXPECT_EQ(sorted(shadow.contour()), sorted(reference.contour()));
}

TEST(ContourShadow, SolverGivesTheAnalyticShadowOfAnOpenPlateThroughThePlane) {
  // A 1 m x 1 m plate in the plane x = 1, y in [0.5, 1.5], z in [-0.5, 0.5], Sun along (-1, 0, 1):
  // the part above the floor (z in (0, 0.5]) projects to x in (1, 1.5], y in [0.5, 1.5]: 0.5 m^2.
  const TriangleMesh plate = test::quad(Vec3(1, 0.5, -0.5), Vec3(1, 1.5, -0.5), Vec3(1, 1.5, 0.5), Vec3(1, 0.5, 0.5));
  ContourProjectionSolver solver(test::make_spacecraft({plate}, {floor_panel(8, 8)}));
  ASSERT_EQ(solver.occluder_path(0), OccluderPath::face_union);
  const Illumination out = solver.solve(sun_toward(Vec3(-1, 0, 1)), SolveOptions{true});
  EXPECT_NEAR(out.panels[0].shadow_area_m2, 0.5, kExact);
  double covered = 0.0;
  for (double lit : out.panels[0].cell_lit_fraction) covered += (1.0 - lit) * kPanelArea / 64.0;
  EXPECT_NEAR(covered, 0.5, kExact);
}

TEST(ContourShadow, SolverOnRandomBodiesMatchesTheBruteForceUnionInTotalsAndCells) {
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    Rng rng(seed);
    const TriangleMesh blob = random_blob(rng);
    const TriangleMesh terrain = random_terrain(rng, true);
    const Vec3 sun = random_sun(rng);
    ContourProjectionSolver solver(test::make_spacecraft({blob, terrain}, {floor_panel(16, 16)}));
    const Illumination out = solver.solve(sun_toward(sun), SolveOptions{true});
    // The reference: both bodies' faces in one brute-force union.
    TriangleMesh both = blob;
    both.append(terrain);
    const double scale = std::max(both.bounds().extend(Vec3::Zero()).extend(Vec3(2, 2, 0)).diagonal().norm(), 1e-300);
    const PanelFrame frame(floor_panel(1, 1), sun.normalized(), 1e-12 * scale);
    const double want = brute_force_area(both, frame, sun.normalized(), false);
    EXPECT_NEAR(out.panels[0].shadow_area_m2, want, kExact) << "seed " << seed;
    double covered = 0.0;
    for (double lit : out.panels[0].cell_lit_fraction) covered += (1.0 - lit) * kPanelArea / 256.0;
    EXPECT_NEAR(covered, want, kExact) << "seed " << seed;
  }
}

// Bodies beside the window, as a wing hinged on the bus has them: the plane cuts them and most of
// their shadow falls beyond one side. Moved over the floor panel's edges in both directions.
TriangleMesh shifted(const TriangleMesh& mesh, const Vec3& by) {
  std::vector<Vec3> v = mesh.vertices();
  for (Vec3& p : v) p += by;
  return TriangleMesh::from_triangles(std::move(v), mesh.faces());
}

Vec3 beside_the_window(Rng& rng) {
  const double across = rng.uniform(-1.6, 1.6);
  const double along = rng.uniform(-0.5, 0.5);
  return rng.chance(0.5) ? Vec3(across, along, 0.0) : Vec3(along, across, 0.0);
}

// The whole contour (classify) and the one walked for this panel alone (classify_for) give the
// brute-force union inside the window, although both leave out of the loops what lies beyond its
// outer side and close them by chords there; the test counts that they do.
TEST(ContourShadow, BodiesBesideTheWindowGiveTheBruteForceUnionWithWhatLiesBeyondItLeftOut) {
  int pruned_walks = 0;
  int pruned_cuts = 0;
  int chorded = 0;
  int shadowed = 0;
  for (uint64_t seed = 1; seed <= 120; ++seed) {
    Rng rng(seed);
    const bool closed = seed % 3 != 0;
    const TriangleMesh mesh = shifted(closed ? random_blob(rng) : random_terrain(rng, seed % 2 == 0), beside_the_window(rng));
    const Vec3 sun = random_sun(rng);
    const PanelFrame frame(floor_panel(1, 1), sun, eps_for(mesh));
    const double want = brute_force_area(mesh, frame, sun, false);
    shadowed += want > 1e-3;
    for (bool for_this_panel : {false, true}) {
      ContourShadow shadow(mesh, closed ? ContourShadow::Counted::lit_only : ContourShadow::Counted::all);
      if (for_this_panel) {
        shadow.classify_for(sun, frame);
      } else {
        shadow.classify(sun);
      }
      ShadowRegion loops;
      ASSERT_TRUE(shadow.loops(frame, loops)) << "seed " << seed;
      const size_t outer = shadow.work().outer_nodes;
      const size_t chords = shadow.work().chords;
      PolygonUnion u;
      u.reset(frame.window);
      for (int r = 0; r < loops.ring_count(); ++r) u.add(loops.ring(r));
      ShadowRegion region;
      u.compute(region);
      EXPECT_NEAR(region.area_m2(), want, kExact) << "seed " << seed << (for_this_panel ? " classify_for" : " classify");
      if (for_this_panel) {
        pruned_walks += outer > 0 && shadow.work().cone_nodes > 0;
      } else {
        pruned_cuts += outer > 0;
      }
      chorded += chords > 0;
    }
  }
  // Not a vacuous pass: many bodies shade the window, and the walk, the cut and the chords all act.
  EXPECT_GT(shadowed, 40);
  EXPECT_GT(pruned_walks, 40);
  EXPECT_GT(pruned_cuts, 20);
  EXPECT_GT(chorded, 40);
}

// A sphere cut by the floor's plane beside the panel (x < 0), the Sun tilted by theta so that the
// shadow moves toward +x (the Sun toward -x):
// the shadow of its upper half reaches x = -0.55 + 0.5 / cos(theta), so the panel (x >= 0) only past
// 24.6 deg, while the sphere's box reaches it past 5.7 deg. Between the two the box hierarchy
// settles it without a contour; past, the shadow is the brute force's.
TEST(ContourShadow, TheBoxHierarchyRejectsASphereWhoseBoxReachesThePanelButNotItself) {
  const TriangleMesh sphere = shifted(TriangleMesh::uv_ellipsoid(Vec3(0.5, 0.5, 0.5), 96, 48, Vec3::Zero()),
                                      Vec3(-0.55, 1.0, 0.0));
  for (double theta_deg : {2.0, 8.0, 15.0, 27.0, 35.0, 50.0}) {
    const double t = theta_deg * std::numbers::pi / 180.0;
    const Vec3 sun(-std::sin(t), 0.0, std::cos(t));
    const PanelFrame frame(floor_panel(1, 1), sun, eps_for(sphere));
    ContourShadow shadow(sphere, ContourShadow::Counted::lit_only, 1);
    const bool reaches = shadow.may_reach(frame, 0.0);
    EXPECT_EQ(reaches, theta_deg > 24.0) << theta_deg << " deg";
    EXPECT_GT(shadow.work().reach_nodes, 0u);
    const double want = brute_force_area(sphere, frame, sun, true);
    if (!reaches) {
      EXPECT_EQ(want, 0.0) << theta_deg << " deg";
    } else {
      EXPECT_GT(want, 1e-3) << theta_deg << " deg";
      EXPECT_NEAR(contour_area(shadow, frame, sun), want, kExact) << theta_deg << " deg";
    }
  }
  // Through the solver: the same shadows, and none at all where the box hierarchy rejects.
  ContourProjectionSolver solver(test::make_spacecraft({sphere}, {floor_panel(8, 8)}));
  for (double theta_deg : {15.0, 35.0}) {
    const double t = theta_deg * std::numbers::pi / 180.0;
    const Vec3 sun(-std::sin(t), 0.0, std::cos(t));
    const PanelFrame frame(floor_panel(1, 1), sun, 1e-12 * std::max(sphere.scale(), 1.0));
    const Illumination out = solver.solve(sun_toward(sun), SolveOptions{true});
    EXPECT_NEAR(out.panels[0].shadow_area_m2, brute_force_area(sphere, frame, sun, true), kExact) << theta_deg;
  }
}

// Two panels on either side of a body the plane cuts: the first takes its own contour
// (classify_for), the second the whole one, every later step again; both match the brute force.
TEST(ContourShadow, TwoPanelsBesideOneBodyEachGetTheBruteForceShadow) {
  const Panel left = Panel::from_corner("left", Vec3(-2.6, 0.0, 0.0), Vec3::UnitX(), Vec3::UnitY(), 2.0, 2.0, 8, 8);
  const Panel right = floor_panel(8, 8);
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    Rng rng(seed);
    const TriangleMesh blob = shifted(random_blob(rng), Vec3(-1.3, rng.uniform(-0.5, 0.5), 0.0));
    ContourProjectionSolver solver(test::make_spacecraft({blob}, {left, right}));
    for (int step = 0; step < 4; ++step) {
      const Vec3 sun = random_sun(rng);
      const Illumination out = solver.solve(sun_toward(sun), SolveOptions{true});
      const double scale = std::max(blob.bounds().extend(Vec3(-2.6, 0, 0)).extend(Vec3(2, 2, 0)).diagonal().norm(), 1e-300);
      for (int p = 0; p < 2; ++p) {
        const PanelFrame frame(p == 0 ? left : right, sun, 1e-12 * scale);
        const double want = brute_force_area(blob, frame, sun, false);
        EXPECT_NEAR(out.panels[p].shadow_area_m2, want, kExact) << "seed " << seed << " step " << step << " panel " << p;
        double covered = 0.0;
        for (double lit : out.panels[p].cell_lit_fraction) covered += (1.0 - lit) * kPanelArea / 64.0;
        EXPECT_NEAR(covered, want, kExact) << "seed " << seed << " step " << step << " panel " << p;
      }
    }
  }
}

// An L-shaped prism (non-convex, closed) written as an OBJ triangle soup, every triangle with its
// own three vertices jittered by up to 1e-7 m, as CAD exporters leave them.
std::filesystem::path write_soup(const std::string& name, double jitter) {
  const std::vector<Vec3> outline = {{0.4, 0.4, 0}, {1.6, 0.4, 0}, {1.6, 0.9, 0},
                                     {0.9, 0.9, 0}, {0.9, 1.6, 0}, {0.4, 1.6, 0}};
  std::vector<Vec3> v;
  std::vector<TriangleMesh::Face> f;
  const double z0 = -0.3, z1 = 0.6;
  const int n = static_cast<int>(outline.size());
  for (int k = 0; k < n; ++k) {
    v.push_back(outline[k] + Vec3(0, 0, z0));
    v.push_back(outline[k] + Vec3(0, 0, z1));
  }
  for (int k = 0; k < n; ++k) {
    const int a = 2 * k, b = 2 * ((k + 1) % n);
    f.push_back({a, b, b + 1});
    f.push_back({a, b + 1, a + 1});
  }
  // Caps: the L as four triangles, bottom reversed.
  const std::vector<std::array<int, 3>> cap = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}};
  for (const auto& t : cap) {
    f.push_back({2 * t[0] + 1, 2 * t[1] + 1, 2 * t[2] + 1});
    f.push_back({2 * t[0], 2 * t[2], 2 * t[1]});
  }
  Rng rng(7);
  const auto path = std::filesystem::temp_directory_path() / (name + ".obj");
  std::ofstream out(path);
  out.precision(17);
  for (const auto& t : f) {
    for (int i : t) {
      const Vec3 p = v[i] + jitter * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      out << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
    }
  }
  for (size_t k = 0; k < f.size(); ++k) out << "f " << 3 * k + 1 << " " << 3 * k + 2 << " " << 3 * k + 3 << "\n";
  return path;
}

TEST(ContourShadow, TriangleSoupsAreWeldedAtLoadSoTheirEdgesAreShared) {
  const TriangleMesh exact = load_mesh(write_soup("umbra_contour_soup_exact", 0.0));
  const TriangleMesh jittered = load_mesh(write_soup("umbra_contour_soup_jittered", 1e-7));
  for (const TriangleMesh* m : {&exact, &jittered}) {
    EXPECT_TRUE(m->is_closed());
    EXPECT_TRUE(m->is_consistently_wound());
    EXPECT_FALSE(m->is_convex());
  }
  // 12 distinct corners, whatever the jitter.
  auto distinct = [](const TriangleMesh& m) {
    std::vector<int> w = m.welded_index();
    std::sort(w.begin(), w.end());
    return std::unique(w.begin(), w.end()) - w.begin();
  };
  EXPECT_EQ(distinct(exact), 12);
  EXPECT_EQ(distinct(jittered), 12);
  const Vec3 sun = Vec3(0.4, -0.3, 1.0);
  ContourProjectionSolver a(test::make_spacecraft({exact}, {floor_panel(4, 4)}));
  ContourProjectionSolver b(test::make_spacecraft({jittered}, {floor_panel(4, 4)}));
  EXPECT_EQ(b.occluder_path(0), OccluderPath::silhouette_union);
  const double area_a = a.solve(sun_toward(sun)).panels[0].shadow_area_m2;
  const double area_b = b.solve(sun_toward(sun)).panels[0].shadow_area_m2;
  const Vec3 unit = sun.normalized();
  const PanelFrame frame(floor_panel(1, 1), unit, 1e-12 * std::hypot(2.0, 2.0, 0.9));
  EXPECT_NEAR(area_a, brute_force_area(exact, frame, unit, false), kExact);
  EXPECT_GT(area_a, 0.95);  // the L's own area, swept
  // The jitter moves the corners by at most 1e-7 * sqrt(3) m, the shadow by less than its perimeter
  // times that over the Sun's cosine.
  EXPECT_NEAR(area_b, area_a, 1e-6 * kPanelArea);
}

}  // namespace
}  // namespace umbra
