// ContourProjectionSolver (Algorithm 2): analytic shadows on a 2 m x 2 m panel in the plane z = 0
// (u = x, v = y, lit side +z), exact to 1e-9 of the panel area in totals and per cell; the three
// occluder paths (convex, silhouette union, face union) cross-checked on the same bodies; the
// steady state allocation-free; a step's cost.
#include "umbra/projection/contour_projection_solver.hpp"

#include "internal/clip.hpp"
#include "umbra/model/error.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <map>
#include <new>
#include <numbers>
#include <tuple>

#include "support/allocation_counter.hpp"
#include "support/rng.hpp"
#include "support/scenes.hpp"

namespace umbra {
namespace {

constexpr double kPanelArea = 4.0;
// The exactness: totals and per-cell values to 1e-9 of the panel area. The arithmetic is a
// few dozen rounded operations on unit-size numbers (~1e-15) on the convex path and a 2^-41 grid on
// the union path (~1e-11 here), so 1e-9 has margin and still catches any real geometric error.
constexpr double kExact = 1e-9 * kPanelArea;

using test::floor_panel;
using test::polycube;
using test::Rng;
using test::sun_toward;

// The floor in cells x cells (tests/support/scenes.hpp).
Panel test_panel(int cells = 4) { return floor_panel(cells, cells); }

Spacecraft scene(std::vector<TriangleMesh> meshes, std::vector<Panel> panels = {test_panel()}) {
  return test::make_spacecraft(std::move(meshes), std::move(panels));
}

TriangleMesh box_between(const Vec3& lo, const Vec3& hi) { return TriangleMesh::box(hi - lo, 0.5 * (lo + hi)); }

// The same triangles with every other face reversed: inconsistent winding, same geometry.
TriangleMesh scrambled(const TriangleMesh& m) {
  std::vector<TriangleMesh::Face> f = m.faces();
  for (size_t k = 0; k < f.size(); k += 2) std::swap(f[k][1], f[k][2]);
  return TriangleMesh::from_triangles(m.vertices(), f);
}

TriangleMesh inside_out(const TriangleMesh& m) {
  std::vector<TriangleMesh::Face> f = m.faces();
  for (auto& t : f) std::swap(t[1], t[2]);
  return TriangleMesh::from_triangles(m.vertices(), f);
}

double overlap(double a0, double a1, double b0, double b1) {
  return std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
}

struct Rect {
  double x0, x1, y0, y1;
};

// Shadowed fraction of each cell of the test panel for a shadow made of disjoint rectangles.
std::vector<double> rect_cells(const std::vector<Rect>& rects, int cells = 4) {
  const double h = 2.0 / cells;
  std::vector<double> f(cells * cells, 0.0);
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells; ++i) {
      for (const Rect& r : rects) {
        f[j * cells + i] += overlap(i * h, (i + 1) * h, r.x0, r.x1) * overlap(j * h, (j + 1) * h, r.y0, r.y1) / (h * h);
      }
    }
  }
  return f;
}

// Shadowed fraction of each cell for a shadow polygon known in closed form (Sutherland-Hodgman
// against each cell: the paper's per-cell clipping, independent of the solver's accumulation).
std::vector<double> polygon_cells(const std::vector<Vec2>& poly, int cells = 4) {
  const double h = 2.0 / cells;
  std::vector<double> f(cells * cells, 0.0);
  std::vector<Vec2> out, scratch;
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells; ++i) {
      clip_polygon_to_box(poly, Box2(Vec2(i * h, j * h), Vec2((i + 1) * h, (j + 1) * h)), out, scratch);
      f[j * cells + i] = std::abs(ring_signed_area(out)) / (h * h);
    }
  }
  return f;
}

double cell_sum_shadow(const PanelIllumination& r) {
  double s = 0.0;
  for (double lit : r.cell_lit_fraction) s += 1.0 - lit;
  return s * r.area_m2 / static_cast<double>(r.cell_lit_fraction.size());
}

// Checks a panel's totals and cells against the expected shadow area and per-cell shadowed fractions.
void expect_shadow(const PanelIllumination& r, double shadow_area, const std::vector<double>& shadowed_cells) {
  EXPECT_NEAR(r.shadow_area_m2, shadow_area, kExact);
  EXPECT_NEAR(r.lit_area_m2, kPanelArea - shadow_area, kExact);
  EXPECT_NEAR(r.lit_fraction, 1.0 - shadow_area / kPanelArea, kExact / kPanelArea);
  ASSERT_EQ(r.cell_lit_fraction.size(), shadowed_cells.size());
  // The cells add up to the total (per-cell accumulation against the total's shoelace).
  EXPECT_NEAR(cell_sum_shadow(r), r.shadow_area_m2, kExact);
  const double cell_area = kPanelArea / static_cast<double>(shadowed_cells.size());
  for (size_t c = 0; c < shadowed_cells.size(); ++c) {
    // Per cell, to 1e-9 of the panel area, i.e. kExact / cell_area as a fraction of the cell.
    EXPECT_NEAR(r.cell_lit_fraction[c], 1.0 - shadowed_cells[c], kExact / cell_area) << "cell " << c;
  }
}

TEST(ContourProjectionSolver, IsTheProjectionMethod) {
  ContourProjectionSolver solver(scene({TriangleMesh::box(Vec3(1, 1, 1), Vec3(1, 1, 2))}));
  EXPECT_EQ(solver.method(), "projection");
  const Illumination out = solver.solve(sun_toward(Vec3::UnitZ()));  // the two-argument overload
  ASSERT_EQ(out.panels.size(), 1u);
  EXPECT_EQ(out.panels[0].name, "floor");
  EXPECT_EQ(solver.occluder_path(0), OccluderPath::convex);
}

TEST(ContourProjectionSolver, CubeFaceClippedByThePanelWithSunAlongTheNormal) {
  // Unit cube centred at (1.7, 0.4, 2), Sun along +z: the shadow is the cube's bottom face
  // [1.2, 2.2] x [-0.1, 0.9] clipped by the panel [0, 2]^2, i.e. [1.2, 2] x [0, 0.9]: 0.72 m^2.
  ContourProjectionSolver solver(scene({TriangleMesh::box(Vec3(1, 1, 1), Vec3(1.7, 0.4, 2))}));
  const Illumination out = solver.solve(sun_toward(Vec3::UnitZ()));
  expect_shadow(out.panels[0], 0.72, rect_cells({{1.2, 2.0, 0.0, 0.9}}));
  EXPECT_NEAR(out.panels[0].incidence_rad, 0.0, 1e-15);
  EXPECT_NEAR(solver.last_shadow()[0].area_m2(), 0.72, kExact);
  // Its boundary inside the panel: the two sides x = 1.2 and y = 0.9, not the panel's own border.
  const auto segments = solver.last_shadow()[0].boundary_segments(test_panel());
  EXPECT_EQ(segments.size(), 2u);
  // raster_lit_fraction_bound of core reads them: two segments of 0.9 and 0.8 m on 0.5 m cells
  // (k = 1) cross at most 0.9/0.5 + 3 + 0.8/0.5 + 3 = 9.4 of 16 cells.
  EXPECT_NEAR(raster_lit_fraction_bound(test_panel(), 1, segments), 9.4 / 16.0, 1e-12);
}

TEST(ContourProjectionSolver, SunBehindThePanelIsDark) {
  ContourProjectionSolver solver(scene({TriangleMesh::box(Vec3(1, 1, 1), Vec3(1, 1, 2))}));
  for (const Vec3& sun : {Vec3(0, 0, -1), Vec3(1, 0.2, -0.3), Vec3(1, 0, 0)}) {  // behind; behind; in plane
    SCOPED_TRACE(::testing::Message() << sun.transpose());
    const Illumination out = solver.solve(sun_toward(sun));
    expect_shadow(out.panels[0], kPanelArea, std::vector<double>(16, 1.0));
    EXPECT_EQ(out.panels[0].lit_fraction, 0.0);
    EXPECT_NEAR(solver.last_shadow()[0].area_m2(), kPanelArea, 1e-15);
  }
}

TEST(ContourProjectionSolver, BodyOutOfTheWayLeavesThePanelLit) {
  // Beside the panel's shadow volume, and behind the panel.
  ContourProjectionSolver solver(
      scene({TriangleMesh::box(Vec3(1, 1, 1), Vec3(5, 5, 2)), TriangleMesh::box(Vec3(1, 1, 1), Vec3(1, 1, -2))}));
  const Illumination out = solver.solve(sun_toward(Vec3(0.1, 0.2, 1)));
  expect_shadow(out.panels[0], 0.0, std::vector<double>(16, 0.0));
  EXPECT_EQ(out.panels[0].lit_fraction, 1.0);
  EXPECT_TRUE(solver.last_shadow()[0].empty());
}

TEST(ContourProjectionSolver, BodyCoveringThePanelDarkensIt) {
  ContourProjectionSolver solver(scene({TriangleMesh::box(Vec3(4, 4, 1), Vec3(1, 1, 2))}));
  const Illumination out = solver.solve(sun_toward(Vec3(0.1, -0.1, 1)));
  expect_shadow(out.panels[0], kPanelArea, std::vector<double>(16, 1.0));
}

TEST(ContourProjectionSolver, ObliqueSunThroughATiltedPlateCastsAParallelogram) {
  // A 1 m x sqrt(1.25) m plate with corners A(0.5,0.5,1), B(1.5,0.5,1), C(1.5,1.5,1.5), D(0.5,1.5,1.5)
  // and the Sun along (0.3, 0.2, 1): a point (x, y, z) falls on z = 0 at (x - 0.3 z, y - 0.2 z), so
  // A' = (0.2, 0.3), B' = (1.2, 0.3), C' = (1.05, 1.2), D' = (0.05, 1.2): a parallelogram with sides
  // (1, 0) and (-0.15, 0.9), area 0.9. As another panel (panel-on-panel) and as a two-triangle body
  // (an open mesh: face union), with 8 x 8 cells.
  const Vec3 a(0.5, 0.5, 1), b(1.5, 0.5, 1), c(1.5, 1.5, 1.5), d(0.5, 1.5, 1.5);
  const std::vector<Vec2> parallelogram = {{0.2, 0.3}, {1.2, 0.3}, {1.05, 1.2}, {0.05, 1.2}};
  const std::vector<double> cells = polygon_cells(parallelogram, 8);
  const BodyFrameState sun = sun_toward(Vec3(0.3, 0.2, 1));

  const Panel plate = Panel::from_corner("plate", a, Vec3::UnitX(), (d - a).normalized(), 1.0, (d - a).norm(), 1, 1);
  ContourProjectionSolver by_panel(scene({}, {test_panel(8), plate}));
  const Illumination out = by_panel.solve(sun);
  expect_shadow(out.panels[0], 0.9, cells);

  ContourProjectionSolver by_body(scene({test::quad(a, b, c, d)}, {test_panel(8)}));
  EXPECT_EQ(by_body.occluder_path(0), OccluderPath::face_union);
  expect_shadow(by_body.solve(sun).panels[0], 0.9, cells);
}

TEST(ContourProjectionSolver, ObliqueSunBoxShadowIsTheSumOfItsLitFaces) {
  // Box 0.4 x 0.3 x 0.2 at (1, 1, 1), Sun along (0.3, 0.2, 1). A lit face of area A and normal f
  // projects along d onto z = 0 with area A (f.d) / (n.d): top 0.12 * 1, +x face 0.06 * 0.3, +y face
  // 0.08 * 0.2, total 0.154 m^2, all inside the panel. The hexagon's vertices are the projected box
  // corners, whose hull is the shadow.
  const TriangleMesh box = TriangleMesh::box(Vec3(0.4, 0.3, 0.2), Vec3(1, 1, 1));
  std::vector<Vec2> pts;
  for (const Vec3& p : box.vertices()) pts.emplace_back(p.x() - 0.3 * p.z(), p.y() - 0.2 * p.z());
  std::vector<Vec2> hexagon;
  convex_hull(pts, hexagon);
  const std::vector<double> cells = polygon_cells(hexagon, 16);
  const BodyFrameState sun = sun_toward(Vec3(0.3, 0.2, 1));
  for (const TriangleMesh& mesh : {box, inside_out(box), scrambled(box)}) {
    ContourProjectionSolver solver(scene({mesh}, {test_panel(16)}));
    SCOPED_TRACE(::testing::Message() << solver.occluder_path(0));
    expect_shadow(solver.solve(sun).panels[0], 0.154, cells);
  }
}

TEST(ContourProjectionSolver, GrazingSunAt89point9Degrees) {
  // A slab x in [2.5, 3], y in [-1, 3], z in [0.001, 0.002] beside the panel; Sun in the xz-plane at
  // 89.9 deg from the normal. A point falls at x - z tan(89.9 deg) (tan = 572.96), so the slab's
  // shadow spans x in [2.5 - 0.002 tan, 3 - 0.001 tan] = [1.354, 2.427] over all y: on the panel
  // [2.5 - 0.002 tan, 2] x [0, 2].
  const double theta = 89.9 * kDegToRad;
  const double x0 = 2.5 - 0.002 * std::tan(theta);
  ContourProjectionSolver solver(scene({box_between({2.5, -1, 0.001}, {3, 3, 0.002})}));
  const Illumination out = solver.solve(sun_toward(Vec3(std::sin(theta), 0, std::cos(theta))));
  expect_shadow(out.panels[0], 2.0 * (2.0 - x0), rect_cells({{x0, 2.0, 0.0, 2.0}}));
  EXPECT_NEAR(out.panels[0].incidence_rad, theta, 1e-12);
}

TEST(ContourProjectionSolver, BodyStraddlingThePanelPlaneCastsOnlyItsSunSidePart) {
  // Box [0.5, 1.5]^2 x [-1, 1] through the panel, Sun at 20 deg in the xz-plane. Only z in (0, 1]
  // counts: x - z tan(20 deg) spans [0.5 - tan, 1.5], giving [0.5 - tan, 1.5] x [0.5, 1.5], area
  // 1 + tan(20 deg). (The whole box would reach x = 1.5 + tan.) Every path must agree.
  const double t = std::tan(20 * kDegToRad);
  const Rect expected{0.5 - t, 1.5, 0.5, 1.5};
  const TriangleMesh box = box_between({0.5, 0.5, -1}, {1.5, 1.5, 1});
  // The same box made of 0.5 m cubes with one cube missing below the plane: non-convex, but its
  // Sun-side part is the same, so the shadow is too.
  std::vector<std::array<int, 3>> cubes;
  for (int k = 0; k < 4; ++k) {
    for (int j = 0; j < 2; ++j) {
      for (int i = 0; i < 2; ++i) {
        if (i + j + k > 0) cubes.push_back({i, j, k});
      }
    }
  }
  const TriangleMesh notched = polycube(cubes, 0.5, Vec3(0.5, 0.5, -1));
  const BodyFrameState sun = sun_toward(Vec3(std::sin(20 * kDegToRad), 0, std::cos(20 * kDegToRad)));
  const std::vector<std::pair<TriangleMesh, OccluderPath>> cases = {
      {box, OccluderPath::convex},
      {inside_out(box), OccluderPath::convex},
      {scrambled(box), OccluderPath::face_union},
      {notched, OccluderPath::silhouette_union},
      {inside_out(notched), OccluderPath::silhouette_union},
      {scrambled(notched), OccluderPath::face_union},
  };
  for (const auto& [mesh, path] : cases) {
    ContourProjectionSolver solver(scene({mesh}));
    SCOPED_TRACE(::testing::Message() << path);
    ASSERT_EQ(solver.occluder_path(0), path);
    expect_shadow(solver.solve(sun).panels[0], 1.0 + t, rect_cells({expected}));
  }
}

// Voxel shapes of 0.5 m cubes at offset (0.25, 0.25), one layer: z in [z0, z0 + 0.5].
const std::vector<std::array<int, 3>> kL = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
const std::vector<std::array<int, 3>> kU = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0},
                                            {2, 1, 0}, {0, 2, 0}, {2, 2, 0}};
const std::vector<std::array<int, 3>> kFrame = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0},
                                                {2, 1, 0}, {0, 2, 0}, {1, 2, 0}, {2, 2, 0}};

TEST(ContourProjectionSolver, LShapedBodyCastsItsSweptOutline) {
  // L = [0.25, 1.25] x [0.25, 0.75] u [0.25, 0.75] x [0.75, 1.25] at z in [1, 1.5]. With the Sun
  // along (t, 0, 1) a point falls at x - z t: the bar sweeps to [0.25 - 1.5t, 1.25 - t] and the
  // upright to [0.25 - 1.5t, 0.75 - t]; area 0.75 + 0.5 t (t = 0: the L itself).
  const TriangleMesh l = polycube(kL, 0.5, Vec3(0.25, 0.25, 1));
  ASSERT_TRUE(l.is_closed());
  for (const double t : {0.0, std::tan(8 * kDegToRad)}) {
    SCOPED_TRACE(t);
    const std::vector<Rect> shadow = {{0.25 - 1.5 * t, 1.25 - t, 0.25, 0.75}, {0.25 - 1.5 * t, 0.75 - t, 0.75, 1.25}};
    for (const TriangleMesh& mesh : {l, scrambled(l)}) {
      ContourProjectionSolver solver(scene({mesh}));
      SCOPED_TRACE(::testing::Message() << solver.occluder_path(0));
      expect_shadow(solver.solve(sun_toward(Vec3(t, 0, 1))).panels[0], 0.75 + 0.5 * t, rect_cells(shadow));
    }
  }
  ContourProjectionSolver solver(scene({l}));
  EXPECT_EQ(solver.occluder_path(0), OccluderPath::silhouette_union);
}

TEST(ContourProjectionSolver, UShapedBodyNotchOpensAndCloses) {
  // U of 0.5 m cubes: bar [0.25, 1.75] x [0.25, 0.75], arms [0.25, 0.75] and [1.25, 1.75] over
  // y in [0.75, 1.75], z in [0.2, 0.7]. Sun along (t, 0, 1): x -> x - z t, so each x-interval [a, b]
  // becomes [a - 0.7 t, b - 0.2 t]. The notch between the arms, [0.75 - 0.2 t, 1.25 - 0.7 t], closes
  // once 0.5 t >= 0.5, i.e. t >= 1: t = 0.3 keeps it open, the lower Sun t = 1.2 closes it (and the
  // shadow, shifted left, is clipped at x = 0).
  const TriangleMesh u = polycube(kU, 0.5, Vec3(0.25, 0.25, 0.2));
  for (const double t : {0.3, 1.2}) {
    SCOPED_TRACE(t);
    auto sweep = [&](double a, double b) { return std::pair(std::max(0.0, a - 0.7 * t), b - 0.2 * t); };
    const auto [bar0, bar1] = sweep(0.25, 1.75);
    const auto [l0, l1] = sweep(0.25, 0.75);
    const auto [r0, r1] = sweep(1.25, 1.75);
    std::vector<Rect> shadow = {{bar0, bar1, 0.25, 0.75}};
    if (l1 >= r0) {
      shadow.push_back({l0, r1, 0.75, 1.75});
    } else {
      shadow.push_back({l0, l1, 0.75, 1.75});
      shadow.push_back({r0, r1, 0.75, 1.75});
    }
    double area = 0.0;
    for (const Rect& r : shadow) area += (r.x1 - r.x0) * (r.y1 - r.y0);
    for (const TriangleMesh& mesh : {u, scrambled(u)}) {
      ContourProjectionSolver solver(scene({mesh}));
      SCOPED_TRACE(::testing::Message() << solver.occluder_path(0));
      expect_shadow(solver.solve(sun_toward(Vec3(t, 0, 1))).panels[0], area, rect_cells(shadow));
      EXPECT_EQ(solver.last_shadow()[0].ring_count(), 1);
    }
  }
}

TEST(ContourProjectionSolver, FrameShapedBodyCastsAShadowWithAHole) {
  // A square frame [0.25, 1.75]^2 minus [0.75, 1.25]^2, Sun along +z: area 2.25 - 0.25 = 2, one outer
  // ring and one hole; the four cells around the centre are three quarters dark.
  const TriangleMesh frame = polycube(kFrame, 0.5, Vec3(0.25, 0.25, 1));
  ContourProjectionSolver solver(scene({frame}));
  const Illumination out = solver.solve(sun_toward(Vec3::UnitZ()));
  std::vector<double> cells = rect_cells({{0.25, 1.75, 0.25, 1.75}});
  const std::vector<double> hole = rect_cells({{0.75, 1.25, 0.75, 1.25}});
  for (size_t c = 0; c < cells.size(); ++c) cells[c] -= hole[c];
  expect_shadow(out.panels[0], 2.0, cells);
  ASSERT_EQ(solver.last_shadow()[0].ring_count(), 2);
  EXPECT_NEAR(cells[1 * 4 + 1], 0.75, 1e-15);
}

TEST(ContourProjectionSolver, OverlappingBodiesAreUnited) {
  // Sun along +z. [0.2, 1.2]^2 and [0.8, 1.8] x [0.6, 1.0] overlap in [0.8, 1.2] x [0.6, 1.0]:
  // 1 + 0.4 - 0.16 = 1.24 m^2. Disjoint pieces for the cells: A, and B minus the overlap.
  ContourProjectionSolver solver(
      scene({box_between({0.2, 0.2, 1}, {1.2, 1.2, 2}), box_between({0.8, 0.6, 0.5}, {1.8, 1.0, 0.7})}));
  const Illumination out = solver.solve(sun_toward(Vec3::UnitZ()));
  expect_shadow(out.panels[0], 1.24, rect_cells({{0.2, 1.2, 0.2, 1.2}, {1.2, 1.8, 0.6, 1.0}}));
}

TEST(ContourProjectionSolver, DegenerateFacesAndRepeatedVerticesChangeNothing) {
  // The box of the oblique test as a triangle soup (three fresh vertices per face, welded back by the
  // mesh) plus two zero-area faces, which TriangleMesh drops.
  const TriangleMesh box = TriangleMesh::box(Vec3(0.4, 0.3, 0.2), Vec3(1, 1, 1));
  std::vector<Vec3> v;
  std::vector<TriangleMesh::Face> f;
  for (const auto& t : box.faces()) {
    const int base = static_cast<int>(v.size());
    for (int i : t) v.push_back(box.vertices()[i]);
    f.push_back({base, base + 1, base + 2});
  }
  f.push_back({0, 0, 1});  // repeated index
  v.push_back(v[0]);
  v.push_back(0.5 * (v[0] + v[1]));
  f.push_back({0, 1, static_cast<int>(v.size()) - 1});  // collinear: zero area
  const TriangleMesh soup = TriangleMesh::from_triangles(v, f);
  EXPECT_EQ(soup.dropped_faces(), 2);
  ContourProjectionSolver solver(scene({soup}));
  EXPECT_EQ(solver.occluder_path(0), OccluderPath::convex);
  const Illumination out = solver.solve(sun_toward(Vec3(0.3, 0.2, 1)));
  EXPECT_NEAR(out.panels[0].shadow_area_m2, 0.154, kExact);
  EXPECT_NEAR(cell_sum_shadow(out.panels[0]), 0.154, kExact);
}

TEST(ContourProjectionSolver, LargeConvexMeshTakesTheConvexPathExactly) {
  // A 4000-gon prism (15996 faces x 8000 vertices: 1.3e8 face-vertex pairs, which the old
  // O(F x V) convexity test was too slow for, and whose caps are fans of 3998 needle triangles
  // around one vertex) of circumradius 0.8 at (1, 1), Sun along +z: the shadow is the 4000-gon,
  // area (n / 2) r^2 sin(2 pi / n).
  const int n = 4000;
  const double r = 0.8;
  std::vector<Vec3> v;
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * std::numbers::pi * k / n;
    v.emplace_back(1.0 + r * std::cos(a), 1.0 + r * std::sin(a), 1.0);
  }
  for (int k = 0; k < n; ++k) v.push_back(v[k] + Vec3(0, 0, 0.5));
  std::vector<TriangleMesh::Face> f;
  for (int k = 1; k + 1 < n; ++k) {
    f.push_back({0, k + 1, k});
    f.push_back({n, n + k, n + k + 1});
  }
  for (int k = 0; k < n; ++k) {
    const int k1 = (k + 1) % n;
    f.push_back({k, k1, n + k1});
    f.push_back({k, n + k1, n + k});
  }
  ContourProjectionSolver solver(scene({TriangleMesh::from_triangles(v, f)}));
  EXPECT_EQ(solver.occluder_path(0), OccluderPath::convex);
  const Illumination out = solver.solve(sun_toward(Vec3::UnitZ()));
  EXPECT_NEAR(out.panels[0].shadow_area_m2, 0.5 * n * r * r * std::sin(2.0 * std::numbers::pi / n), kExact);
  EXPECT_NEAR(cell_sum_shadow(out.panels[0]), out.panels[0].shadow_area_m2, kExact);
}

TEST(ContourProjectionSolver, PanelPosesMoveTheReceiverAndTheOccluders) {
  // Two panels; the poses rotate the first about the x-axis through its origin by 15 deg and lift
  // the second. The result must equal that of a spacecraft with the panels already transformed.
  Panel wing = test_panel(8);
  Panel other = test_panel(4);
  other.name = "other";
  other.origin_m = Vec3(0.5, 0.5, 1.0);
  other.length_m = 0.5;
  other.width_m = 0.7;
  const Eigen::Isometry3d p0(Eigen::AngleAxisd(15 * kDegToRad, Vec3::UnitX()));
  Eigen::Isometry3d p1 = Eigen::Isometry3d::Identity();
  p1.translate(Vec3(0.2, 0.1, 0.5));
  const TriangleMesh body = TriangleMesh::box(Vec3(0.3, 0.3, 0.3), Vec3(1.5, 1.2, 1.5));
  BodyFrameState state = sun_toward(Vec3(0.2, -0.3, 1));
  state.panel_poses = {p0, p1};
  ContourProjectionSolver posed(scene({body}, {wing, other}));
  const Illumination a = posed.solve(state);
  ContourProjectionSolver moved(scene({body}, {wing.transformed(p0), other.transformed(p1)}));
  const Illumination b = moved.solve(sun_toward(Vec3(0.2, -0.3, 1)));
  ASSERT_GT(a.panels[0].shadow_area_m2, 0.1);  // both occluders reach the wing
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(a.panels[k].shadow_area_m2, b.panels[k].shadow_area_m2, 1e-12);
    EXPECT_NEAR(a.panels[k].incidence_rad, b.panels[k].incidence_rad, 1e-15);
    for (size_t c = 0; c < a.panels[k].cell_lit_fraction.size(); ++c) {
      EXPECT_NEAR(a.panels[k].cell_lit_fraction[c], b.panels[k].cell_lit_fraction[c], 1e-12);
    }
  }
  // Back to identity poses: the solver returns to the unposed result.
  ContourProjectionSolver plain(scene({body}, {wing, other}));
  const Illumination c = plain.solve(sun_toward(Vec3(0.2, -0.3, 1)));
  const Illumination d = posed.solve(sun_toward(Vec3(0.2, -0.3, 1)));
  EXPECT_EQ(c.panels[0].shadow_area_m2, d.panels[0].shadow_area_m2);
}

// Two solutions of one floor panel that must agree to the exactness: the shadow area to
// kExact, and each cell to kExact of the panel area (kExact / cell area as a fraction of the cell).
void expect_same_shadow(const PanelIllumination& a, const PanelIllumination& b) {
  EXPECT_NEAR(a.shadow_area_m2, b.shadow_area_m2, kExact);
  ASSERT_EQ(a.cell_lit_fraction.size(), b.cell_lit_fraction.size());
  const double cell_area = kPanelArea / static_cast<double>(a.cell_lit_fraction.size());
  for (size_t c = 0; c < a.cell_lit_fraction.size(); ++c) {
    EXPECT_NEAR(a.cell_lit_fraction[c], b.cell_lit_fraction[c], kExact / cell_area) << "cell " << c;
  }
}

// A rigid motion for a random scene: any orientation, equally likely, then a translation uniform in
// the box [lo, hi).
Eigen::Isometry3d random_pose(Rng& rng, const Vec3& lo, const Vec3& hi) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rng.rotation();
  pose.translation() = rng.uniform_vec3(lo, hi);
  return pose;
}

TEST(ContourProjectionSolver, ConvexAndUnionPathsAgreeOnRandomScenes) {
  // The same rotated box through the paper's convex intersection and through the Clipper union of
  // its (scrambled) faces; Sun directions and positions random, bodies often crossing the plane.
  for (uint64_t seed = 0; seed < 300; ++seed) {
    SCOPED_TRACE(seed);
    Rng rng(seed);
    const Eigen::Isometry3d pose = random_pose(rng, Vec3(0.0, 0.0, -0.3), Vec3(2.0, 2.0, 0.9));
    const Vec3 size = rng.uniform_vec3(0.2, 1.2);
    const TriangleMesh box = TriangleMesh::box(size, pose.translation(), pose.linear());
    const Vec3 sun = rng.uniform_vec3(Vec3(-1, -1, 0.05), Vec3(1, 1, 1.05));
    ContourProjectionSolver convex(scene({box}, {test_panel(7)}));
    ContourProjectionSolver faces(scene({scrambled(box)}, {test_panel(7)}));
    ASSERT_EQ(convex.occluder_path(0), OccluderPath::convex);
    ASSERT_EQ(faces.occluder_path(0), OccluderPath::face_union);
    const Illumination a = convex.solve(sun_toward(sun));
    const Illumination b = faces.solve(sun_toward(sun));
    expect_same_shadow(a.panels[0], b.panels[0]);
    EXPECT_NEAR(cell_sum_shadow(a.panels[0]), a.panels[0].shadow_area_m2, kExact);
  }
}

TEST(ContourProjectionSolver, TracedConvexPathAgreesWithTheFaceUnion) {
  // A geodesic-like convex body (a stretched UV sphere with 1 900 faces) through the traced convex
  // path (silhouette followed from the last step's start, the plane's cross-section walked as a
  // ring) and through the union of its scrambled faces. One solver per body across a moving Sun,
  // so the walks start from stale hints; positions put the body in front of the panel or through
  // its plane.
  const TriangleMesh unit = TriangleMesh::uv_ellipsoid(Vec3::Ones(), 32, 31);
  const std::vector<Vec3>& v = unit.vertices();
  const std::vector<TriangleMesh::Face>& f = unit.faces();
  // The panel's plane z = 0 through a sphere under a nearly overhead Sun: the silhouette (near the
  // equator) wholly below the plane with a lit cap above it, and wholly above with a backlit cap
  // below: the cut ring is then met by no loop edge.
  for (const double z : {-0.4, -0.2, 0.2, 0.4}) {
    SCOPED_TRACE(z);
    std::vector<Vec3> w = v;
    for (Vec3& p : w) p = Vec3(1.0, 0.5, z) + 0.5 * p;
    const TriangleMesh body = TriangleMesh::from_triangles(w, f);
    ContourProjectionSolver convex(scene({body}, {test_panel(9)}));
    ContourProjectionSolver faces(scene({scrambled(body)}, {test_panel(9)}));
    const Illumination a = convex.solve(sun_toward(Vec3(0.1, 0.05, 1.0)));
    const Illumination b = faces.solve(sun_toward(Vec3(0.1, 0.05, 1.0)));
    EXPECT_GT(b.panels[0].shadow_area_m2, 0.1);
    EXPECT_NEAR(a.panels[0].shadow_area_m2, b.panels[0].shadow_area_m2, kExact);
  }
  for (uint64_t seed = 0; seed < 40; ++seed) {
    SCOPED_TRACE(seed);
    Rng rng(seed);
    const Eigen::Isometry3d pose = random_pose(rng, Vec3(0.2, 0.1, -0.2), Vec3(1.8, 0.9, 0.6));
    const Vec3 radii = rng.uniform_vec3(0.2, 0.6);
    std::vector<Vec3> w = v;
    for (Vec3& p : w) p = pose * p.cwiseProduct(radii);
    const TriangleMesh body = TriangleMesh::from_triangles(w, f);
    ContourProjectionSolver convex(scene({body}, {test_panel(9)}));
    ContourProjectionSolver inverted(scene({inside_out(body)}, {test_panel(9)}));
    ContourProjectionSolver faces(scene({scrambled(body)}, {test_panel(9)}));
    ASSERT_EQ(convex.occluder_path(0), OccluderPath::convex);
    ASSERT_EQ(inverted.occluder_path(0), OccluderPath::convex);
    ASSERT_EQ(faces.occluder_path(0), OccluderPath::face_union);
    Vec3 sun = rng.uniform_vec3(Vec3(-1, -1, 0.2), Vec3(1, 1, 1.2));
    for (int step = 0; step < 6; ++step) {
      sun = (sun + 0.05 * rng.uniform_vec3(-1, 1)).normalized();
      if (sun.z() < 0.05) sun.z() = 0.05;
      const Illumination a = convex.solve(sun_toward(sun));
      const Illumination b = faces.solve(sun_toward(sun));
      const Illumination c = inverted.solve(sun_toward(sun));
      SCOPED_TRACE("step " + std::to_string(step));
      expect_same_shadow(a.panels[0], b.panels[0]);
      EXPECT_NEAR(c.panels[0].shadow_area_m2, b.panels[0].shadow_area_m2, kExact);
    }
  }
}

TEST(ContourProjectionSolver, SilhouetteAndFaceUnionsAgreeOnRandomScenes) {
  // The U-shaped body rotated at random: silhouette loops (closed, consistent) against all faces
  // (scrambled winding), body fully in front or crossing the panel's plane.
  const TriangleMesh u = polycube(kU, 0.4, Vec3(-0.6, -0.6, -0.2));
  for (uint64_t seed = 0; seed < 200; ++seed) {
    SCOPED_TRACE(seed);
    Rng rng(seed);
    const Eigen::Isometry3d pose = random_pose(rng, Vec3(0.5, 0.5, 0.0), Vec3(1.5, 1.5, 1.0));
    std::vector<Vec3> v = u.vertices();
    for (Vec3& p : v) p = pose * p;
    const TriangleMesh body = TriangleMesh::from_triangles(v, u.faces());
    const Vec2 tilt = rng.uniform_vec2(-0.7, 0.7);
    const Vec3 sun(tilt.x(), tilt.y(), 1.0);
    ContourProjectionSolver loops(scene({body}, {test_panel(5)}));
    ContourProjectionSolver faces(scene({scrambled(body)}, {test_panel(5)}));
    ASSERT_EQ(loops.occluder_path(0), OccluderPath::silhouette_union);
    const Illumination a = loops.solve(sun_toward(sun));
    const Illumination b = faces.solve(sun_toward(sun));
    expect_same_shadow(a.panels[0], b.panels[0]);
  }
}

TEST(ContourProjectionSolver, ConvexStepsDoNotAllocate) {
  ContourProjectionSolver solver(test::bus_and_wing(50));
  Illumination out;
  BodyFrameState state = sun_toward(test::default_sun());
  solver.solve(state, SolveOptions{true}, out);  // warm-up sizes every buffer
  ASSERT_GT(out.panels[0].shadow_area_m2, 0.0);
  ASSERT_LT(out.panels[0].shadow_area_m2, 2.0);
  const long long before = test::allocation_count();
  for (int k = 0; k < 200; ++k) {
    state.sun_body = Vec3(0.6, -0.7 + 0.001 * k, 0.2).normalized();
    solver.solve(state, SolveOptions{true}, out);
  }
  EXPECT_EQ(test::allocation_count() - before, 0);
}

TEST(ContourProjectionSolver, AreaOnlyStepsOfA12TriangleBoxAndOnePanelRepeat) {
  // Area only (no cells), the step the issue wants in microseconds. How long it takes is not
  // asserted here: a unit test on a shared machine cannot tell a slow step from a busy one. The
  // benchmarks time it (bench/projection_bench.cpp, `proj.area` on box12; BENCHMARKS.md);
  // this checks that the repeated step, the loop they time, keeps giving the same answer.
  ContourProjectionSolver solver(test::bus_and_wing(1));
  Illumination out;
  const BodyFrameState state = sun_toward(test::default_sun());
  solver.solve(state, SolveOptions{false}, out);
  const double first = out.panels[0].shadow_area_m2;
  EXPECT_GT(first, 0.0);
  EXPECT_LT(first, 2.0);
  for (int k = 0; k < 2000; ++k) solver.solve(state, SolveOptions{false}, out);
  EXPECT_EQ(out.panels[0].shadow_area_m2, first);
  EXPECT_TRUE(out.panels[0].cell_lit_fraction.empty());
}

}  // namespace
}  // namespace umbra
