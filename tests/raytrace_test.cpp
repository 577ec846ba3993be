// Tests of Algorithm 1, EmbreeShadowSolver, against shadows worked out by hand.
//
// Unless a test says otherwise the panel under test is the 2 m x 2 m square z = 0, 0 <= x, y <= 2,
// with u = +x and v = +y, so its lit normal is +z and panel coordinates (s, t) are body (x, y). A
// point p casts its shadow along the sun direction d onto z = 0 at p - (p_z / d_z) d. The ray-traced
// lit fraction samples cell centres, so it may differ from the exact one by at most
// raster_lit_fraction_bound() of the exact shadow boundary: every test asserts that.

#include "umbra/raytrace/embree_shadow_solver.hpp"

#include "umbra/model/error.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <type_traits>

#include "support/compare.hpp"
#include "support/scenes.hpp"

namespace umbra {
namespace {

using Segments = std::vector<std::array<Vec2, 2>>;

// The standard panel under test (the floor), the spacecraft and the Sun: tests/support/scenes.hpp.
using test::floor_panel;
using test::make_spacecraft;
using test::quad;
using test::sun_toward;

/// The closed boundary of a polygon, as segments.
Segments loop(const Polygon2& polygon) {
  Segments segments;
  for (size_t i = 0; i < polygon.size(); ++i) segments.push_back({polygon[i], polygon[(i + 1) % polygon.size()]});
  return segments;
}

/// Solves one panel and checks the lit fraction against the exact one within the raster bound.
PanelIllumination expect_within_bound(const Spacecraft& craft, const BodyFrameState& state, double exact_lit,
                                      const Segments& boundary, int samples_per_cell = 1, size_t panel = 0) {
  EmbreeShadowSolver solver(craft, {samples_per_cell, true});
  const Illumination result = solver.solve(state);
  const PanelIllumination& r = result.panels.at(panel);
  const double bound = raster_lit_fraction_bound(craft.panels[panel], samples_per_cell, boundary);
  EXPECT_LE(std::abs(r.lit_fraction - exact_lit), bound)
      << r << " exact " << exact_lit << " bound " << bound << " k " << samples_per_cell;
  return r;
}

// ---------------------------------------------------------------------------------------------
// The parallelogram of test (5), used by several tests.
//
// A vertical plate in the plane y = 1.5, 0.5 <= x <= 1.3, 0.25 <= z <= 0.75, and the Sun toward
// d = (0.5, 1, 1) / 1.5. A plate point (x, 1.5, z) casts its shadow at (x - 0.5 z, 1.5 - z):
//   bottom edge z = 0.25 -> t = 1.25, s in [0.375, 1.175]
//   top edge    z = 0.75 -> t = 0.75, s in [0.125, 0.925]
// a parallelogram with horizontal sides of 0.8 m, 0.5 m apart: area 0.4 m^2, inside the panel, so
// the exact lit fraction is 1 - 0.4 / 4 = 0.9. Incidence: cos = d.n = 1 / 1.5 = 2/3.
const Vec3 kObliqueSun = Vec3(0.5, 1.0, 1.0) / 1.5;
constexpr double kParallelogramLit = 0.9;

TriangleMesh parallelogram_plate() {
  return quad({0.5, 1.5, 0.25}, {1.3, 1.5, 0.25}, {1.3, 1.5, 0.75}, {0.5, 1.5, 0.75});
}

const Polygon2& parallelogram_shadow() {
  static const Polygon2 shadow = {{0.125, 0.75}, {0.925, 0.75}, {1.175, 1.25}, {0.375, 1.25}};
  return shadow;
}

// ---------------------------------------------------------------------------------------------
// The U-shaped body of test (6), used by several tests.
//
// Three boxes merged into one non-convex mesh, all 0.5 <= z <= 1.0:
//   left bar   0.5 <= x <= 0.8, 0.3 <= y <= 1.7
//   right bar  1.4 <= x <= 1.7, 0.3 <= y <= 1.7
//   bottom bar 0.8 <= x <= 1.4, 0.3 <= y <= 0.6
// and the Sun toward d = (0.4, 0, 1) / |.|. A point (x, y, z) casts its shadow at (x - 0.4 z, y), so
// a box x0..x1 casts the rectangle s in [x0 - 0.4 * 1.0, x1 - 0.4 * 0.5] = [x0 - 0.4, x1 - 0.2]:
//   left   [0.1, 0.6] x [0.3, 1.7]
//   right  [1.0, 1.5] x [0.3, 1.7]
//   bottom [0.4, 1.2] x [0.3, 0.6]
// Their union is a U: the square [0.1, 1.5] x [0.3, 1.7] (1.96 m^2) minus the notch
// [0.6, 1.0] x [0.6, 1.7] (0.44 m^2) = 1.52 m^2, so the exact lit fraction is 1 - 1.52 / 4 = 0.62.
// The notch in the shadow (0.4 m wide) is narrower than the body's notch (0.6 m): the right bar's
// inner wall shades part of it, which no convex hull would get right.
const Vec3 kUSun = Vec3(0.4, 0.0, 1.0).normalized();
constexpr double kULit = 0.62;

TriangleMesh u_body() {
  TriangleMesh mesh = TriangleMesh::box({0.3, 1.4, 0.5}, {0.65, 1.0, 0.75});
  mesh.append(TriangleMesh::box({0.3, 1.4, 0.5}, {1.55, 1.0, 0.75}));
  mesh.append(TriangleMesh::box({0.6, 0.3, 0.5}, {1.1, 0.45, 0.75}));
  return mesh;
}

const Polygon2& u_shadow() {
  static const Polygon2 shadow = {{0.1, 0.3}, {1.5, 0.3}, {1.5, 1.7}, {1.0, 1.7},
                                  {1.0, 0.6}, {0.6, 0.6}, {0.6, 1.7}, {0.1, 1.7}};
  return shadow;
}

// ---------------------------------------------------------------------------------------------

TEST(EmbreeShadowSolver, InterfaceShape) {
  static_assert(!std::is_copy_constructible_v<EmbreeShadowSolver>);
  static_assert(std::is_nothrow_move_constructible_v<EmbreeShadowSolver>);
  static_assert(std::is_base_of_v<ShadowSolver, EmbreeShadowSolver>);
  const Spacecraft craft = make_spacecraft({}, {floor_panel(4, 4)});
  EmbreeShadowSolver solver(craft);
  EXPECT_EQ(solver.method(), "raytrace");
  EXPECT_EQ(solver.options().samples_per_cell, 1);
  EXPECT_TRUE(solver.options().use_packets);
  EXPECT_TRUE(solver.options().cull);
  EXPECT_FALSE(solver.options().adaptive);
  EXPECT_EQ(solver.options().adaptive_spacing, 8);
  EXPECT_EQ(solver.last_ray_count(), 0);
  // The two-argument convenience overload is visible through the derived class.
  const Illumination out = solver.solve(sun_toward(Vec3::UnitZ()));
  EXPECT_EQ(solver.last_ray_count(), 16);  // one ray per cell, culled or not
  ASSERT_EQ(out.panels.size(), 1u);
  EXPECT_EQ(out.panels[0].name, "floor");
  EXPECT_DOUBLE_EQ(out.panels[0].area_m2, 4.0);
  EXPECT_EQ(out.panels[0].cells_u, 4);
  EXPECT_EQ(out.panels[0].cells_v, 4);
  EXPECT_EQ(out.panels[0].lit_fraction, 1.0);

  EmbreeShadowSolver moved(std::move(solver));
  EXPECT_EQ(moved.solve(sun_toward(Vec3::UnitZ())).panels[0].lit_fraction, 1.0);
}

TEST(EmbreeShadowSolver, RejectsBadOptions) {
  const Spacecraft craft = make_spacecraft({}, {floor_panel(4, 4)});
  EXPECT_THROW(EmbreeShadowSolver(craft, {0, true}), InternalError);
  EXPECT_THROW(EmbreeShadowSolver(craft, {-2, true}), InternalError);
  EXPECT_THROW(EmbreeShadowSolver(craft, {100000, true}), InternalError);
}

TEST(EmbreeShadowSolver, NoPanelsNoWork) {
  EmbreeShadowSolver solver(make_spacecraft({TriangleMesh::box({1, 1, 1})}, {}));
  EXPECT_TRUE(solver.solve(sun_toward(Vec3::UnitZ())).panels.empty());
}

// (1) A unit cube centred at (1.6, 0.9, 2.0), the Sun along the panel normal (+z). The shadow is
// the cube's face [1.1, 2.1] x [0.4, 1.4] clipped by the panel to [1.1, 2.0] x [0.4, 1.4]:
// 0.9 m^2, exact lit fraction 1 - 0.9 / 4 = 0.775. Its boundary inside the panel is the three edges
// s = 1.1, t = 0.4 and t = 1.4 (the fourth lies on the panel edge s = 2, where no error arises).
// With 16 x 16 cells (pitch 0.125 m, centres at 0.0625 + 0.125 i) the dark cells are exactly those
// whose centre lies inside: s in {1.1875, ..., 1.9375} (7 columns) times t in {0.4375, ..., 1.3125}
// (8 rows) = 56 cells, so the raster lit fraction is exactly 200 / 256.
TEST(EmbreeShadowSolver, CubeAlongNormalIsItsClippedFace) {
  const Spacecraft craft = make_spacecraft({TriangleMesh::box({1, 1, 1}, {1.6, 0.9, 2.0})}, {floor_panel(16, 16)});
  const Segments boundary = {
      {Vec2(1.1, 0.4), Vec2(1.1, 1.4)}, {Vec2(1.1, 0.4), Vec2(2.0, 0.4)}, {Vec2(1.1, 1.4), Vec2(2.0, 1.4)}};
  const PanelIllumination r = expect_within_bound(craft, sun_toward(Vec3::UnitZ()), 0.775, boundary);
  EXPECT_EQ(r.lit_fraction, 200.0 / 256.0);
  EXPECT_NEAR(r.shadow_area_m2, 4.0 * 56.0 / 256.0, 1e-12);
  EXPECT_NEAR(r.shadow_area_m2 + r.lit_area_m2, r.area_m2, 1e-12);
  EXPECT_NEAR(r.incidence_rad, 0.0, 1e-12);
  int dark = 0;
  for (int j = 0; j < 16; ++j) {
    for (int i = 0; i < 16; ++i) {
      const bool inside = i >= 9 && j >= 3 && j <= 10;
      EXPECT_EQ(r.cell_lit_fraction[j * 16 + i], inside ? 0.0 : 1.0) << "cell " << i << ", " << j;
      dark += inside ? 1 : 0;
    }
  }
  EXPECT_EQ(dark, 56);
}

// (2) The Sun behind the panel, or exactly in its plane: no light reaches the lit face, so the
// whole panel is shadow (S_a = P_a) whatever the body does, and every cell is dark.
TEST(EmbreeShadowSolver, SunBehindOrInPlaneIsDark) {
  const Spacecraft craft = make_spacecraft({TriangleMesh::box({1, 1, 1}, {5, 5, 2})}, {floor_panel(8, 8)});
  EmbreeShadowSolver solver(craft);
  for (const Vec3& sun : {Vec3(0, 0, -1), Vec3(0.3, -0.2, -1), Vec3(1, 0, 0), Vec3(0, 1, 0)}) {
    const PanelIllumination r = solver.solve(sun_toward(sun)).panels[0];
    EXPECT_EQ(r.lit_fraction, 0.0) << sun.transpose();
    EXPECT_EQ(r.shadow_area_m2, 4.0);
    EXPECT_EQ(r.lit_area_m2, 0.0);
    for (double f : r.cell_lit_fraction) EXPECT_EQ(f, 0.0);
  }
  // Incidence: pi straight behind, pi/2 in the plane.
  EXPECT_NEAR(solver.solve(sun_toward({0, 0, -1})).panels[0].incidence_rad, std::numbers::pi, 1e-12);
  EXPECT_NEAR(solver.solve(sun_toward({1, 0, 0})).panels[0].incidence_rad, std::numbers::pi / 2, 1e-12);
}

// Earth eclipse (sunlit_fraction 0) darkens every panel even with nothing in the way.
TEST(EmbreeShadowSolver, FullEclipseIsDark) {
  EmbreeShadowSolver solver(make_spacecraft({}, {floor_panel(8, 8)}));
  BodyFrameState state = sun_toward(Vec3::UnitZ());
  state.sunlit_fraction = 0.0;
  const Illumination out = solver.solve(state);
  EXPECT_EQ(out.sunlit_fraction, 0.0);
  EXPECT_EQ(out.panels[0].lit_fraction, 0.0);
}

// (3) A body entirely out of the way: beside the panel's sun-ward prism, or behind the panel (a
// triangle blocks only rays that reach it, and the rays leave the panel toward the Sun). Lit 1.
TEST(EmbreeShadowSolver, BodyOutOfTheWayIsLit) {
  const Spacecraft craft = make_spacecraft(
      {TriangleMesh::box({1, 1, 1}, {5, 5, 2}), TriangleMesh::box({1, 1, 1}, {1, 1, -2})}, {floor_panel(16, 16)});
  EmbreeShadowSolver solver(craft);
  const PanelIllumination r = solver.solve(sun_toward(Vec3::UnitZ())).panels[0];
  EXPECT_EQ(r.lit_fraction, 1.0);
  EXPECT_EQ(r.shadow_area_m2, 0.0);
  for (double f : r.cell_lit_fraction) EXPECT_EQ(f, 1.0);
}

// (4) A slab 3 m x 3 m centred over the panel ([-0.5, 2.5]^2 at z = 1.75..2.25), Sun along the
// normal: it covers the whole panel, lit 0 (and, unlike the Sun-behind case, the incidence is 0).
TEST(EmbreeShadowSolver, BodyCoveringThePanelIsDark) {
  const Spacecraft craft = make_spacecraft({TriangleMesh::box({3, 3, 0.5}, {1, 1, 2})}, {floor_panel(16, 16)});
  EmbreeShadowSolver solver(craft);
  const PanelIllumination r = solver.solve(sun_toward(Vec3::UnitZ())).panels[0];
  EXPECT_EQ(r.lit_fraction, 0.0);
  EXPECT_EQ(r.shadow_area_m2, 4.0);
  EXPECT_NEAR(r.incidence_rad, 0.0, 1e-12);
  for (double f : r.cell_lit_fraction) EXPECT_EQ(f, 0.0);
}

// (5) Oblique Sun: the parallelogram derived above.
TEST(EmbreeShadowSolver, ObliqueSunCastsParallelogram) {
  const Spacecraft craft = make_spacecraft({parallelogram_plate()}, {floor_panel(32, 32)});
  EXPECT_NEAR(std::abs(signed_area(parallelogram_shadow())), 0.4, 1e-12);
  const PanelIllumination r =
      expect_within_bound(craft, sun_toward(kObliqueSun), kParallelogramLit, loop(parallelogram_shadow()));
  EXPECT_NEAR(r.incidence_rad, std::acos(2.0 / 3.0), 1e-12);
  EXPECT_LT(r.lit_fraction, 1.0);
  // Spot checks in panel coordinates: the parallelogram's centre (0.65, 1.0) is dark, a point just
  // right of its slanted right side at mid-height, (1.15, 1.0), is lit. Cell pitch 1/16 m.
  auto cell_at = [&](double s, double t) {
    return r.cell_lit_fraction[static_cast<int>(t * 16) * 32 + static_cast<int>(s * 16)];
  };
  EXPECT_EQ(cell_at(0.65, 1.0), 0.0);
  EXPECT_EQ(cell_at(1.15, 1.0), 1.0);
}

// (6) The non-convex U body derived above.
TEST(EmbreeShadowSolver, NonConvexBodyKeepsItsNotch) {
  const Spacecraft craft = make_spacecraft({u_body()}, {floor_panel(16, 16)});
  EXPECT_NEAR(std::abs(signed_area(u_shadow())), 1.52, 1e-12);
  const PanelIllumination r = expect_within_bound(craft, sun_toward(kUSun), kULit, loop(u_shadow()));
  // Cell centres: (i + 0.5) / 8. Cell (6, 8) = (0.8125, 1.0625) lies in the shadow's notch: lit.
  // Cell (8, 8) = (1.0625, 1.0625) lies over the body's notch (x in [0.8, 1.4]) but in the right
  // bar's shadow: dark. Cell (2, 8) = (0.3125, 1.0625) is under the left bar's shadow: dark.
  EXPECT_EQ(r.cell_lit_fraction[8 * 16 + 6], 1.0);
  EXPECT_EQ(r.cell_lit_fraction[8 * 16 + 8], 0.0);
  EXPECT_EQ(r.cell_lit_fraction[8 * 16 + 2], 0.0);
}

// (7) Panel-on-panel. A 1 m x 1 m panel at z = 1 over [0.5, 1.5]^2 shades the floor panel with the
// Sun along +z: shadow [0.5, 1.5]^2 = 1 m^2, floor lit 1 - 1/4 = 0.75, with the four edges of that
// square as boundary. Facing up the small panel is fully lit; facing down (u, v swapped, n = -z) it
// is dark itself but still casts the same shadow: a panel blocks light from either side.
TEST(EmbreeShadowSolver, PanelShadesPanel) {
  const Segments square = loop({{0.5, 0.5}, {1.5, 0.5}, {1.5, 1.5}, {0.5, 1.5}});
  for (bool facing_up : {true, false}) {
    const Panel top = facing_up ? Panel::from_corner("top", {0.5, 0.5, 1}, Vec3::UnitX(), Vec3::UnitY(), 1, 1, 4, 4)
                                : Panel::from_corner("top", {0.5, 0.5, 1}, Vec3::UnitY(), Vec3::UnitX(), 1, 1, 4, 4);
    const Spacecraft craft = make_spacecraft({}, {floor_panel(24, 24), top});
    EmbreeShadowSolver solver(craft);
    const Illumination out = solver.solve(sun_toward(Vec3::UnitZ()));
    const double bound = raster_lit_fraction_bound(craft.panels[0], 1, square);
    EXPECT_LE(std::abs(out.panels[0].lit_fraction - 0.75), bound) << out.panels[0];
    EXPECT_LT(out.panels[0].lit_fraction, 1.0);
    EXPECT_EQ(out.panels[1].lit_fraction, facing_up ? 1.0 : 0.0) << out.panels[1];
  }
}

// (8) An open mesh: one triangle at z = 1 with corners (0.45, 0.45), (1.45, 0.45), (0.45, 1.45),
// Sun along +z. Its shadow is the same right triangle, area 0.5 m^2, lit 1 - 0.5/4 = 0.875, whether
// its winding makes its normal point at the panel or away: both give the very same cells.
TEST(EmbreeShadowSolver, SingleTriangleBlocksWithEitherWinding) {
  const std::vector<Vec3> corners = {{0.45, 0.45, 1}, {1.45, 0.45, 1}, {0.45, 1.45, 1}};
  const TriangleMesh up = TriangleMesh::from_triangles(corners, {{0, 1, 2}});
  const TriangleMesh down = TriangleMesh::from_triangles(corners, {{0, 2, 1}});
  ASSERT_GT(up.face_normals()[0].z(), 0.0);
  ASSERT_LT(down.face_normals()[0].z(), 0.0);
  const Segments triangle = loop({{0.45, 0.45}, {1.45, 0.45}, {0.45, 1.45}});
  const PanelIllumination a =
      expect_within_bound(make_spacecraft({up}, {floor_panel(16, 16)}), sun_toward(Vec3::UnitZ()), 0.875, triangle);
  const PanelIllumination b =
      expect_within_bound(make_spacecraft({down}, {floor_panel(16, 16)}), sun_toward(Vec3::UnitZ()), 0.875, triangle);
  EXPECT_TRUE(test::same_values(a.cell_lit_fraction, b.cell_lit_fraction));
  EXPECT_LT(a.lit_fraction, 1.0);
}

// The discretisation error shrinks like 1/M. For the parallelogram the boundary sub-cell count
// grows like M while the cell count grows like M^2, so the bound falls by 16 (cM + 12)/(4cM + 12),
// between 4 and 16 and tending to 4 as M grows; the actual error stays within it at every M.
TEST(EmbreeShadowSolver, ErrorShrinksLikeOneOverM) {
  double previous_bound = 0;
  double first_error = -1;
  double error = 0;
  for (int m : {16, 64, 256}) {
    const Spacecraft craft = make_spacecraft({parallelogram_plate()}, {floor_panel(m, m)});
    EmbreeShadowSolver solver(craft);
    const double lit = solver.solve(sun_toward(kObliqueSun), SolveOptions{false}).panels[0].lit_fraction;
    const double bound = raster_lit_fraction_bound(craft.panels[0], 1, loop(parallelogram_shadow()));
    error = std::abs(lit - kParallelogramLit);
    EXPECT_LE(error, bound) << "M = " << m;
    if (first_error < 0) first_error = error;
    if (previous_bound > 0) {
      EXPECT_GE(previous_bound / bound, 4.0) << "M = " << m;
      EXPECT_LE(previous_bound / bound, 5.5) << "M = " << m;
    }
    previous_bound = bound;
  }
  // And the actual error did shrink (here 1.6e-3 at M = 16, 9.8e-5 at M = 256).
  EXPECT_LT(error, first_error);
}

// k x k stratified samples per cell: each k stays within its (k-times tighter) bound, and on the
// U body, whose straight edges line up with the sub-grid differently at each k, the error falls.
TEST(EmbreeShadowSolver, SubSamplesTightenTheResult) {
  const Spacecraft craft = make_spacecraft({parallelogram_plate()}, {floor_panel(16, 16)});
  double previous_bound = 2.0;
  for (int k : {1, 2, 4}) {
    const PanelIllumination r =
        expect_within_bound(craft, sun_toward(kObliqueSun), kParallelogramLit, loop(parallelogram_shadow()), k);
    const double bound = raster_lit_fraction_bound(craft.panels[0], k, loop(parallelogram_shadow()));
    EXPECT_LT(bound, previous_bound);
    previous_bound = bound;
    // Cell fractions are multiples of 1/k^2 in [0, 1], and cells cut by the boundary are partial.
    bool any_partial = false;
    for (double f : r.cell_lit_fraction) {
      EXPECT_GE(f, 0.0);
      EXPECT_LE(f, 1.0);
      EXPECT_NEAR(f * k * k, std::round(f * k * k), 1e-12);
      any_partial = any_partial || (f > 0.0 && f < 1.0);
    }
    EXPECT_EQ(any_partial, k > 1);
  }
  const Spacecraft u_craft = make_spacecraft({u_body()}, {floor_panel(8, 8)});
  const double error_1 =
      std::abs(expect_within_bound(u_craft, sun_toward(kUSun), kULit, loop(u_shadow()), 1).lit_fraction - kULit);
  const double error_4 =
      std::abs(expect_within_bound(u_craft, sun_toward(kUSun), kULit, loop(u_shadow()), 4).lit_fraction - kULit);
  EXPECT_LT(error_4, error_1);
}

// Packets (rtcOccluded16) and single rays (rtcOccluded1) trace the same rays, so they agree cell for
// cell; a 30 x 18 grid leaves partly filled tiles on two edges, so masked lanes are exercised too.
TEST(EmbreeShadowSolver, PacketsMatchSingleRays) {
  for (int k : {1, 3}) {
    const Spacecraft craft = make_spacecraft({u_body(), parallelogram_plate()}, {floor_panel(30, 18)});
    EmbreeShadowSolver packets(craft, {k, true});
    EmbreeShadowSolver singles(craft, {k, false});
    for (const Vec3& sun : {kUSun, kObliqueSun}) {
      const PanelIllumination a = packets.solve(sun_toward(sun)).panels[0];
      const PanelIllumination b = singles.solve(sun_toward(sun)).panels[0];
      EXPECT_TRUE(test::same_values(a.cell_lit_fraction, b.cell_lit_fraction)) << "k = " << k;
      EXPECT_EQ(a.lit_fraction, b.lit_fraction);
      EXPECT_GT(a.lit_fraction, 0.0);
      EXPECT_LT(a.lit_fraction, 1.0);
    }
  }
}

// The per-tile kernel depends on nothing but its tile, so 1 and 2 threads give identical masks.
// 64 x 64 cells with 2 x 2 samples is 16384 rays, above the sequential threshold.
TEST(EmbreeShadowSolver, ThreadCountDoesNotChangeTheResult) {
  const Spacecraft craft =
      make_spacecraft({u_body(), parallelogram_plate()}, {floor_panel(64, 64), floor_panel(33, 7)});
  EmbreeShadowSolver solver(craft, {2, true});
  auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
    return solver.solve(sun_toward(kUSun));
  };
  const Illumination one = run(1);
  const Illumination two = run(2);
  for (size_t p = 0; p < 2; ++p) {
    EXPECT_TRUE(test::same_values(one.panels[p].cell_lit_fraction, two.panels[p].cell_lit_fraction)) << "panel " << p;
    EXPECT_EQ(one.panels[p].lit_fraction, two.panels[p].lit_fraction);
  }
}

// Without per-cell detail the totals are the same and no cell buffer is filled.
TEST(EmbreeShadowSolver, TotalsWithoutCells) {
  EmbreeShadowSolver solver(make_spacecraft({u_body()}, {floor_panel(16, 16)}));
  const Illumination with = solver.solve(sun_toward(kUSun), SolveOptions{true});
  Illumination without = with;  // a reused output whose old cells must be dropped
  solver.solve(sun_toward(kUSun), SolveOptions{false}, without);
  EXPECT_TRUE(without.panels[0].cell_lit_fraction.empty());
  EXPECT_EQ(without.panels[0].lit_fraction, with.panels[0].lit_fraction);
  EXPECT_EQ(without.panels[0].shadow_area_m2, with.panels[0].shadow_area_m2);
}

// Incidence is the angle between the Sun and the lit normal, for lit and shaded panels alike.
TEST(EmbreeShadowSolver, IncidenceAngle) {
  EmbreeShadowSolver solver(make_spacecraft({TriangleMesh::box({3, 3, 0.5}, {1, 1, 2})}, {floor_panel(4, 4)}));
  for (double deg : {0.0, 10.0, 45.0, 60.0, 89.0, 120.0, 180.0}) {
    const double a = deg * kDegToRad;
    const PanelIllumination r = solver.solve(sun_toward({std::sin(a), 0, std::cos(a)})).panels[0];
    EXPECT_NEAR(r.incidence_rad, a, 1e-12) << deg << " deg";
  }
}

// A panel never shadows itself, even with the Sun grazing it (0.1 deg above its plane), and two
// coplanar neighbours do not shadow each other: rays start off the plane and only climb from it.
TEST(EmbreeShadowSolver, NoSelfShadowAtGrazingSun) {
  const Panel left = Panel::from_corner("left", {0, 0, 0}, Vec3::UnitX(), Vec3::UnitY(), 2, 2, 16, 16);
  const Panel right = Panel::from_corner("right", {2, 0, 0}, Vec3::UnitX(), Vec3::UnitY(), 2, 2, 16, 16);
  EmbreeShadowSolver solver(make_spacecraft({}, {left, right}));
  const double a = 89.9 * kDegToRad;
  for (const Vec3& sun :
       {Vec3(std::sin(a), 0, std::cos(a)), Vec3(-std::sin(a), 0, std::cos(a)), Vec3(0, std::sin(a), std::cos(a))}) {
    const Illumination out = solver.solve(sun_toward(sun));
    EXPECT_EQ(out.panels[0].lit_fraction, 1.0) << sun.transpose();
    EXPECT_EQ(out.panels[1].lit_fraction, 1.0) << sun.transpose();
  }
}

// Embree works in float, but relative to the spacecraft's bounding-box centre: moving the whole
// spacecraft a thousand kilometres from the body-frame origin changes nothing. (Uncentred, a float
// at 2e6 m has a 0.25 m ulp and the U's shadow would be unrecognisable.)
TEST(EmbreeShadowSolver, PrecisionDoesNotDependOnTheOrigin) {
  const Vec3 far(1.0e6, -2.0e6, 3.0e5);
  const Spacecraft here = make_spacecraft({u_body()}, {floor_panel(32, 32)});
  Spacecraft there = here;
  std::vector<Vec3> moved = u_body().vertices();
  for (Vec3& p : moved) p += far;
  there.parts[0].mesh = TriangleMesh::from_triangles(moved, u_body().faces());
  there.panels[0].origin_m += far;
  EmbreeShadowSolver a(here);
  EmbreeShadowSolver b(there);
  const PanelIllumination ra = a.solve(sun_toward(kUSun)).panels[0];
  const PanelIllumination rb = b.solve(sun_toward(kUSun)).panels[0];
  EXPECT_TRUE(test::same_values(ra.cell_lit_fraction, rb.cell_lit_fraction));
  EXPECT_LE(std::abs(rb.lit_fraction - kULit), raster_lit_fraction_bound(there.panels[0], 1, loop(u_shadow())));
}

// Steering: a panel moved by a pose gives the same result as the same panel built at the moved
// place. Two tiny marker cubes at (+-4, +-4, +-4), far from every shadow, fix the bounding box (and
// so the float centring) for both spacecraft, which makes the comparison bit-exact.
TEST(EmbreeShadowSolver, PanelPoseMatchesPanelBuiltThere) {
  const Panel wing = Panel::from_corner("wing", {1, -0.5, 0}, Vec3::UnitX(), Vec3::UnitY(), 2, 1, 32, 16);
  const Panel fixed = Panel::from_corner("fixed", {-3, -0.5, 0}, Vec3::UnitX(), Vec3::UnitY(), 1, 1, 8, 8);
  const std::vector<TriangleMesh> body = {TriangleMesh::box({0.6, 0.6, 0.6}, {2.0, 0.0, 1.5}),
                                          TriangleMesh::box({0.1, 0.1, 0.1}, {-4, -4, -4}),
                                          TriangleMesh::box({0.1, 0.1, 0.1}, {4, 4, 4})};
  // Hinge: rotate the wing by -25 deg about the y axis through its corner (1, -0.5, 0).
  const Vec3 hinge(1, -0.5, 0);
  const Eigen::Isometry3d pose =
      Eigen::Translation3d(hinge) * Eigen::AngleAxisd(-25.0 * kDegToRad, Vec3::UnitY()) * Eigen::Translation3d(-hinge);
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  const BodyFrameState base = sun_toward({0.3, 0.2, 1.0});

  EmbreeShadowSolver steered(make_spacecraft(body, {wing, fixed}));
  EmbreeShadowSolver built(make_spacecraft(body, {wing.transformed(pose), fixed}));
  const Illumination at_rest = steered.solve(base);

  BodyFrameState moved = base;
  moved.panel_poses = {pose, identity};
  const Illumination a = steered.solve(moved);
  const Illumination b = built.solve(base);
  for (size_t p = 0; p < 2; ++p) {
    EXPECT_TRUE(test::same_values(a.panels[p].cell_lit_fraction, b.panels[p].cell_lit_fraction)) << "panel " << p;
    EXPECT_EQ(a.panels[p].lit_fraction, b.panels[p].lit_fraction);
    EXPECT_EQ(a.panels[p].incidence_rad, b.panels[p].incidence_rad);
  }
  // The pose took effect: the wing's shadow and incidence changed; it is partly shaded both times.
  EXPECT_NE(a.panels[0].lit_fraction, at_rest.panels[0].lit_fraction);
  EXPECT_NE(a.panels[0].incidence_rad, at_rest.panels[0].incidence_rad);
  for (const Illumination* r : {&a, &at_rest}) {
    EXPECT_GT(r->panels[0].lit_fraction, 0.0);
    EXPECT_LT(r->panels[0].lit_fraction, 1.0);
  }
  // The same poses again (nothing to update), then back to rest (empty = identity).
  EXPECT_TRUE(test::same_values(steered.solve(moved).panels[0].cell_lit_fraction, a.panels[0].cell_lit_fraction));
  EXPECT_TRUE(test::same_values(steered.solve(base).panels[0].cell_lit_fraction, at_rest.panels[0].cell_lit_fraction));

  BodyFrameState wrong = base;
  wrong.panel_poses = {pose};  // one pose for two panels
  EXPECT_THROW(steered.solve(wrong), InternalError);
}

// A moved panel also moves its shadow on the others: swing the small top panel of test (7) out of
// the way (translate it by +3 m in x) and the floor becomes fully lit.
TEST(EmbreeShadowSolver, MovedPanelMovesItsShadow) {
  const Panel top = Panel::from_corner("top", {0.5, 0.5, 1}, Vec3::UnitX(), Vec3::UnitY(), 1, 1, 4, 4);
  EmbreeShadowSolver solver(make_spacecraft({}, {floor_panel(16, 16), top}));
  BodyFrameState state = sun_toward(Vec3::UnitZ());
  EXPECT_EQ(solver.solve(state).panels[0].lit_fraction, 0.75);  // pitch 1/8: the square's edges fall between centres
  state.panel_poses = {Eigen::Isometry3d::Identity(), Eigen::Isometry3d(Eigen::Translation3d(3, 0, 0))};
  EXPECT_EQ(solver.solve(state).panels[0].lit_fraction, 1.0);
}

}  // namespace
}  // namespace umbra
