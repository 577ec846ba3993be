// Numerical edge cases through BOTH solvers (issue 7, part 3): the Sun exactly along a face's plane
// and along the panel's plane, a silhouette edge collinear with a panel edge, coincident vertices,
// a body touching and cutting the panel, 1 mm and 1 km scales, 1 x 1 and 4096 x 4096 cell panels.
//
// For every case: no NaN or infinity in any output field or cell; every fraction in [0, 1]; the
// areas consistent (lit + shadow = panel area, both in [0, P_a]); the ray tracer within core's
// raster_lit_fraction_bound() of the exact projection; and, where the geometry gives it, the
// analytic value.
//
// The standard scene: a 2 m x 2 m panel in the plane z = 0, corner (-1, -1, 0), u = x, v = y (lit
// side +z), and an axis-aligned box above it; everything scales with `s` for the scale cases.
#include "umbra/model/error.hpp"
#include "umbra/model/illumination.hpp"
#include "umbra/scenario/scenario.hpp"
#include "umbra/projection/contour_projection_solver.hpp"
#include "umbra/raytrace/embree_shadow_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include <sys/resource.h>

#include "support/input_error.hpp"

namespace umbra {
namespace {

// Slack on the ray-vs-exact comparison on top of the raster bound: the projection's own rounding
// (1e-12 of the panel area, projection_test.cpp) and the summation of k^2 M N samples in double.
constexpr double kLitSlack = 1e-9;
// Analytic values are exact in the projection up to rounding of coordinates of size ~1 (scaled).
constexpr double kExactTol = 1e-9;

Panel floor_panel(double s = 1.0, int cells_u = 8, int cells_v = 8) {
  return Panel::from_corner("floor", Vec3(-s, -s, 0), Vec3::UnitX(), Vec3::UnitY(), 2 * s, 2 * s, cells_u, cells_v);
}

Spacecraft scene(const TriangleMesh& body, const Panel& panel) {
  Spacecraft sc;
  sc.parts.push_back(BodyPart{"body", body});
  sc.panels.push_back(panel);
  return sc;
}

std::string describe(const Illumination& r) {
  std::ostringstream os;
  for (const PanelIllumination& p : r.panels) os << p << "\n";
  return os.str();
}

/// Every field finite and within its range; cells in [0, 1] and as many as the grid has.
void expect_sane(const Illumination& r, const Spacecraft& sc, bool cells, const char* solver) {
  ASSERT_EQ(r.panels.size(), sc.panels.size()) << solver;
  EXPECT_TRUE(r.sun_body.allFinite()) << solver;
  EXPECT_TRUE(std::isfinite(r.sunlit_fraction)) << solver;
  for (size_t i = 0; i < r.panels.size(); ++i) {
    const PanelIllumination& p = r.panels[i];
    const double area = sc.panels[i].area_m2();
    SCOPED_TRACE(std::string(solver) + " panel " + p.name);
    for (double x : {p.area_m2, p.shadow_area_m2, p.lit_area_m2, p.lit_fraction, p.incidence_rad}) {
      EXPECT_TRUE(std::isfinite(x)) << p;
    }
    EXPECT_DOUBLE_EQ(p.area_m2, area);
    EXPECT_GE(p.lit_fraction, 0.0) << p;
    EXPECT_LE(p.lit_fraction, 1.0) << p;
    EXPECT_GE(p.shadow_area_m2, 0.0) << p;
    EXPECT_LE(p.shadow_area_m2, area) << p;
    EXPECT_GE(p.lit_area_m2, 0.0) << p;
    EXPECT_LE(p.lit_area_m2, area) << p;
    EXPECT_NEAR(p.lit_area_m2 + p.shadow_area_m2, area, 1e-12 * area) << p;
    EXPECT_GE(p.incidence_rad, 0.0) << p;
    EXPECT_LE(p.incidence_rad, std::numbers::pi) << p;
    if (!cells) continue;
    ASSERT_EQ(p.cell_lit_fraction.size(), static_cast<size_t>(sc.panels[i].cell_count())) << p;
    size_t bad = 0;
    for (double c : p.cell_lit_fraction) bad += !(std::isfinite(c) && c >= 0.0 && c <= 1.0);
    EXPECT_EQ(bad, 0u) << "cells that are NaN, infinite or outside [0, 1]";
  }
}

struct Both {
  Illumination ray;
  Illumination exact;
  std::vector<double> bound;  ///< per panel
};

/// Solves with both solvers, checks both for sanity and the ray tracer against the raster bound.
Both solve_both(const Spacecraft& sc, const Vec3& sun, int k = 1, bool cells = true) {
  BodyFrameState state;
  state.sun_body = sun.normalized();
  const SolveOptions options{cells};
  Both b;
  RaytraceOptions ro;
  ro.samples_per_cell = k;
  EmbreeShadowSolver ray(sc, ro);
  b.ray = ray.solve(state, options);
  ContourProjectionSolver projection(sc);
  b.exact = projection.solve(state, options);
  expect_sane(b.ray, sc, cells, "raytrace");
  expect_sane(b.exact, sc, cells, "projection");
  for (size_t p = 0; p < sc.panels.size(); ++p) {
    const double bound =
        raster_lit_fraction_bound(sc.panels[p], k, projection.last_shadow()[p].boundary_segments(sc.panels[p]));
    EXPECT_TRUE(std::isfinite(bound));
    EXPECT_GE(bound, 0.0);
    b.bound.push_back(bound);
    EXPECT_LE(std::abs(b.ray.panels[p].lit_fraction - b.exact.panels[p].lit_fraction), bound + kLitSlack)
        << "sun " << sun.transpose() << ", k " << k << "\nray:\n"
        << describe(b.ray) << "exact:\n"
        << describe(b.exact);
  }
  return b;
}

// ---------------------------------------------------------------------------------------------

TEST(EdgeCases, SunAlongTheSideFacesOfABox) {
  // Sun along +z: the box's four side faces contain the Sun direction (grazing, zero projected
  // area); its shadow is its 1 x 1 footprint, a quarter of the panel, on cell boundaries.
  const Spacecraft sc = scene(TriangleMesh::box(Vec3(1, 1, 1), Vec3(0, 0, 1)), floor_panel());
  const Both b = solve_both(sc, Vec3(0, 0, 1));
  EXPECT_NEAR(b.exact.panels[0].lit_fraction, 0.75, kExactTol);
  EXPECT_NEAR(b.ray.panels[0].lit_fraction, 0.75, kExactTol);
}

TEST(EdgeCases, SunAlongTwoFacePlanesObliquely) {
  // Sun (1, 0, 1)/sqrt 2 lies in the planes y = +-0.5 of the box's faces. Projected along it onto
  // z = 0, (x, y, z) -> (x - z, y): x in [-0.5 - 1.5, 0.5 - 0.5] = [-2, 0], y in [-0.5, 0.5],
  // clipped to the panel [-1, 1]^2: 1 m^2 of 4, lit 0.75.
  const Spacecraft sc = scene(TriangleMesh::box(Vec3(1, 1, 1), Vec3(0, 0, 1)), floor_panel());
  const Both b = solve_both(sc, Vec3(1, 0, 1), 2);
  EXPECT_NEAR(b.exact.panels[0].lit_fraction, 0.75, kExactTol);
}

TEST(EdgeCases, SunExactlyInThePanelPlaneIsDark) {
  const Spacecraft sc = scene(TriangleMesh::box(Vec3(1, 1, 1), Vec3(0, 0, 1)), floor_panel());
  for (const Vec3& sun : {Vec3(1, 0, 0), Vec3(0, -1, 0), Vec3(1, 1, 0), Vec3(0.3, -0.7, 0.0)}) {
    const Both b = solve_both(sc, sun);
    for (const Illumination* r : {&b.ray, &b.exact}) {
      EXPECT_EQ(r->panels[0].lit_fraction, 0.0) << sun.transpose();
      EXPECT_NEAR(r->panels[0].incidence_rad, std::numbers::pi / 2, 1e-12);
    }
  }
}

TEST(EdgeCases, SunAlmostInThePanelPlaneStaysFinite) {
  // Grazing by 1e-6 ... 1e-300 rad: projections along the Sun land up to 1e300 m away (or
  // overflow to infinity); nothing may turn into NaN on the way.
  const Spacecraft sc = scene(TriangleMesh::box(Vec3(1, 1, 1), Vec3(0, 0, 1)), floor_panel());
  for (double z : {1e-6, 1e-9, 1e-12, 1e-15, 1e-100, 1e-300, 4.9e-324}) {
    SCOPED_TRACE("sun z " + std::to_string(z));
    solve_both(sc, Vec3(1, 0, z));
    solve_both(sc, Vec3(-1, 0.5, z));
  }
}

TEST(EdgeCases, SilhouetteEdgeCollinearWithPanelEdges) {
  // The box x in [-1, 0], y in [-1, 1] over the panel: three of its silhouette edges lie exactly
  // on panel edges (x = -1, y = -1, y = 1) and the fourth on a cell boundary (x = 0). Lit 0.5.
  const Spacecraft sc = scene(TriangleMesh::box(Vec3(1, 2, 1), Vec3(-0.5, 0, 1)), floor_panel());
  const Both b = solve_both(sc, Vec3(0, 0, 1));
  EXPECT_NEAR(b.exact.panels[0].lit_fraction, 0.5, kExactTol);
  EXPECT_NEAR(b.ray.panels[0].lit_fraction, 0.5, kExactTol);
  // The exact boundary inside the panel is only the edge x = 0 (the others run along the border).
  EXPECT_LE(b.bound[0], (2.0 / 0.25 + 0 + 3) * (0.25 * 0.25) / 4.0 + 1e-12);
  // A box larger than the panel on every side except one edge flush with the panel's edge x = 1.
  const Spacecraft sc2 = scene(TriangleMesh::box(Vec3(3, 4, 1), Vec3(-0.5, 0, 1)), floor_panel());
  const Both b2 = solve_both(sc2, Vec3(0, 0, 1));
  EXPECT_NEAR(b2.exact.panels[0].lit_fraction, 0.0, kExactTol);
  EXPECT_EQ(b2.ray.panels[0].lit_fraction, 0.0);
}

TEST(EdgeCases, CoincidentVerticesAndDuplicateFaces) {
  // A unit square occluder at z = 1 made of two triangles whose shared corners are repeated
  // vertices (a triangle soup, as STL gives), plus the same triangles again (duplicate faces: edges
  // used four times), plus degenerate faces (a repeated index, three coincident points).
  const std::vector<Vec3> v = {{-0.5, -0.5, 1}, {0.5, -0.5, 1}, {0.5, 0.5, 1}, {-0.5, -0.5, 1},
                               {0.5, 0.5, 1},   {-0.5, 0.5, 1}, {0.5, 0.5, 1}, {0.5, 0.5, 1}};
  const std::vector<TriangleMesh::Face> f = {{0, 1, 2}, {3, 4, 5}, {0, 1, 2}, {5, 3, 4}, {0, 0, 1}, {2, 6, 7}};
  const TriangleMesh mesh = TriangleMesh::from_triangles(v, f);
  EXPECT_EQ(mesh.dropped_faces(), 2);
  const Spacecraft sc = scene(mesh, floor_panel());
  const Both b = solve_both(sc, Vec3(0, 0, 1));
  EXPECT_NEAR(b.exact.panels[0].lit_fraction, 0.75, kExactTol);
  EXPECT_NEAR(b.ray.panels[0].lit_fraction, 0.75, kExactTol);
  solve_both(sc, Vec3(0.3, -0.2, 1), 3);
}

TEST(EdgeCases, BodyTouchingThePanel) {
  // Resting on the panel (bottom face in z = 0) and cutting through it (z in [-0.5, 0.5]): the
  // footprint is shadow either way. Sun along +z: lit 0.75 exactly; oblique: within the bound.
  for (double zc : {0.5, 0.0}) {
    SCOPED_TRACE("box centre z " + std::to_string(zc));
    const Spacecraft sc = scene(TriangleMesh::box(Vec3(1, 1, 1), Vec3(0, 0, zc)), floor_panel());
    const Both b = solve_both(sc, Vec3(0, 0, 1));
    EXPECT_NEAR(b.exact.panels[0].lit_fraction, 0.75, kExactTol);
    for (const Vec3& sun : {Vec3(1, 0, 1), Vec3(0.2, 0.7, 0.3), Vec3(-1, -1, 0.01)}) solve_both(sc, sun, 2);
  }
  // A box touching the panel only along its edge x = 1 from outside, and one touching only a corner.
  solve_both(scene(TriangleMesh::box(Vec3(1, 1, 1), Vec3(1.5, 0, 0.5)), floor_panel()), Vec3(-0.5, 0.1, 1));
  solve_both(scene(TriangleMesh::box(Vec3(1, 1, 1), Vec3(1.5, 1.5, 0.5)), floor_panel()), Vec3(-0.5, -0.5, 1));
}

TEST(EdgeCases, MillimetreAndKilometreScales) {
  // The standard scene scaled by 1e-3 (a 1 mm box over a 2 mm panel) and 1e3 (a 1 km box over a
  // 2 km panel): the same fractions.
  for (double s : {1e-3, 1e3}) {
    SCOPED_TRACE("scale " + std::to_string(s));
    const Spacecraft sc = scene(TriangleMesh::box(Vec3(s, s, s), Vec3(0, 0, s)), floor_panel(s));
    const Both b = solve_both(sc, Vec3(0, 0, 1));
    EXPECT_NEAR(b.exact.panels[0].lit_fraction, 0.75, kExactTol);
    EXPECT_NEAR(b.ray.panels[0].lit_fraction, 0.75, kExactTol);
    const Both o = solve_both(sc, Vec3(1, 0, 1), 2);
    EXPECT_NEAR(o.exact.panels[0].lit_fraction, 0.75, kExactTol);
    solve_both(sc, Vec3(0.3, 0.4, 0.5), 3);
  }
  // A 1 mm body next to a 1 km panel, and a 1 km body over a 1 mm panel.
  solve_both(scene(TriangleMesh::box(Vec3(1e-3, 1e-3, 1e-3), Vec3(0, 0, 1)), floor_panel(1e3)), Vec3(0.1, 0, 1));
  const Both covered =
      solve_both(scene(TriangleMesh::box(Vec3(1e3, 1e3, 1e3), Vec3(0, 0, 600)), floor_panel(1e-3)), Vec3(0.1, 0, 1));
  EXPECT_EQ(covered.exact.panels[0].lit_fraction, 0.0);
  EXPECT_EQ(covered.ray.panels[0].lit_fraction, 0.0);
}

TEST(EdgeCases, OneCellPanel) {
  // One cell: the ray tracer's single sample at the centre decides 0 or 1; the bound covers it.
  const Spacecraft sc = scene(TriangleMesh::box(Vec3(1, 1, 1), Vec3(0.2, 0.3, 1)), floor_panel(1.0, 1, 1));
  for (const Vec3& sun : {Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0.3, -0.4, 1), Vec3(1, 1, 0.1)}) {
    for (int k : {1, 4}) {
      const Both b = solve_both(sc, sun, k);
      const double c = b.ray.panels[0].cell_lit_fraction[0];
      EXPECT_NEAR(c, b.ray.panels[0].lit_fraction, 1e-12);
      EXPECT_NEAR(b.exact.panels[0].cell_lit_fraction[0], b.exact.panels[0].lit_fraction, 1e-12);
    }
  }
}

TEST(EdgeCases, LargestPanel4096x4096Cells) {
  // The limit (Limits::kMaxCellsPerPanel): 16.8 M cells. Kept cheap: the projection's
  // totals only (no cells: its cost does not depend on M N), and one ray step at k = 1 with cells
  // (16.8 M rays; the culling skips the tiles outside the body's footprint).
  const int m = 4096;
  ASSERT_EQ(static_cast<long long>(m) * m, Limits::kMaxCellsPerPanel);
  const Spacecraft sc = scene(TriangleMesh::box(Vec3(1, 1, 1), Vec3(0, 0, 1)), floor_panel(1.0, m, m));
  BodyFrameState state;
  state.sun_body = Vec3(0.3, 0.2, 1).normalized();
  ContourProjectionSolver projection(sc);
  const Illumination exact = projection.solve(state, SolveOptions{false});
  expect_sane(exact, sc, false, "projection");
  // (x, y, z) -> (x - 0.3 z, y - 0.2 z): the unit footprint, shifted by (-0.3 z, -0.2 z) for z in
  // [0.5, 1.5], is a hexagon of area 1 + 0.3 + 0.2 = 1.5 m^2 (the box's shadow: footprint plus the
  // swept sides), all inside the panel: lit (4 - 1.5) / 4.
  EXPECT_NEAR(exact.panels[0].lit_fraction, 2.5 / 4.0, kExactTol);

  EmbreeShadowSolver ray(sc);
  const Illumination r = ray.solve(state, SolveOptions{true});
  expect_sane(r, sc, true, "raytrace");
  const double bound =
      raster_lit_fraction_bound(sc.panels[0], 1, projection.last_shadow()[0].boundary_segments(sc.panels[0]));
  EXPECT_LE(std::abs(r.panels[0].lit_fraction - exact.panels[0].lit_fraction), bound + kLitSlack);
  EXPECT_LT(bound, 1e-3);  // 6 boundary segments of ~1 m over 4096 cells per 2 m
}

// ---------------------------------------------------------------------------------------------
// Limits (part 4): refused with a key path before anything is allocated.

long peak_rss_kib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

std::string panel_json(const std::string& cells, const std::string& extra = "") {
  return R"({"sun": {"model": "fixed", "direction_body": [0, 0, 1]},
             "body": [{"type": "box", "size_m": [1, 1, 1]}],
             "panels": [{"name": "p", "origin_m": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0],
                         "length_m": 1, "width_m": 1, "cells": )" +
         cells + "}]" + extra + "}";
}

void expect_refused_unallocated(const std::string& json, const std::string& location, const std::string& words) {
  const long before = peak_rss_kib();
  EXPECT_TRUE(test::throws_input_error([&] { (void)parse_scenario(json, "limits.json", "."); },
                                       {.location = location, .words = {words}}))
      << json;
  // "Before allocation" is checked by memory, not by time (a loaded machine makes any refusal slow):
  // a 65536^2 grid of doubles would be 32 GiB; nothing near even 16 MiB may be touched.
  EXPECT_LT(peak_rss_kib() - before, 16 * 1024);
}

TEST(Limits, HugeGridsAreRefusedBeforeAllocation) {
  expect_refused_unallocated(panel_json("[65536, 65536]"), "panels[0].cells", "exceed the limit");
  expect_refused_unallocated(panel_json("[65537, 1]"), "panels[0].cells[0]", "at most 65536");
  expect_refused_unallocated(panel_json("[4096, 4097]"), "panels[0].cells", "exceed the limit");
  expect_refused_unallocated(panel_json("[4096, 4096]", R"(, "solver": {"samples_per_cell": 5})"),
                             "solver.samples_per_cell", "rays");
  expect_refused_unallocated(panel_json("[1, 1]", R"(, "duration_s": 1e12, "step_s": 1)"), "step_s", "steps");
  expect_refused_unallocated(panel_json("[1e300, 1]"), "panels[0].cells[0]", "positive integer");
}

TEST(Limits, TheLargestAllowedGridParsesWithoutAllocatingCells) {
  const long before = peak_rss_kib();
  const Scenario s = parse_scenario(panel_json("[4096, 4096]"), "limits.json", ".");
  EXPECT_EQ(s.spacecraft[0].spacecraft.panels[0].cell_count(), 4096 * 4096);
  EXPECT_LT(peak_rss_kib() - before, 16 * 1024);
}

}  // namespace
}  // namespace umbra
