// Per-cell coverage (paper sections VI-VII): exact cell fractions by boundary accumulation, checked
// against analytic rectangle overlaps and against the paper's brute force, Sutherland-Hodgman
// clipping of the shadow against every cell.
#include "internal/cell_coverage.hpp"

#include "internal/clip.hpp"
#include "internal/polygon_union.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "support/rng.hpp"

namespace umbra {
namespace {

// Each piece adds a rounded unit-size term to a cell and a row sum carries at most M of them:
// ~1e-16 * (pieces + M). 1e-12 leaves a wide margin for the grids used here.
constexpr double kTol = 1e-12;

double overlap(double a0, double a1, double b0, double b1) {
  return std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
}

struct Grid {
  int m, n;
  double length, width;
  double hu() const { return length / m; }
  double hv() const { return width / n; }
};

// Fraction of cell (i, j) covered by the axis-aligned rectangle [x0, x1] x [y0, y1].
double rect_fraction(const Grid& g, int i, int j, double x0, double x1, double y0, double y1) {
  return overlap(i * g.hu(), (i + 1) * g.hu(), x0, x1) * overlap(j * g.hv(), (j + 1) * g.hv(), y0, y1) /
         (g.hu() * g.hv());
}

std::vector<Vec2> rect(double x0, double x1, double y0, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

std::vector<double> coverage_of(const Grid& g, const std::vector<std::vector<Vec2>>& rings,
                                long long* pieces = nullptr) {
  CellCoverage c;
  c.reset(g.m, g.n, g.length, g.width);
  for (const auto& r : rings) c.add_ring(r);
  if (pieces) *pieces = c.boundary_pieces();
  std::vector<double> f(static_cast<size_t>(g.m) * g.n, -1.0);  // every cell must be written
  c.write_covered(f);
  return f;
}

// The paper's method, brute force: clip every ring against every cell and add the signed areas.
std::vector<double> brute_force(const Grid& g, const ShadowRegion& region) {
  std::vector<double> f(static_cast<size_t>(g.m) * g.n, 0.0);
  std::vector<Vec2> out, scratch;
  for (int j = 0; j < g.n; ++j) {
    for (int i = 0; i < g.m; ++i) {
      const Box2 cell(Vec2(i * g.hu(), j * g.hv()), Vec2((i + 1) * g.hu(), (j + 1) * g.hv()));
      for (int r = 0; r < region.ring_count(); ++r) {
        clip_polygon_to_box(region.ring(r), cell, out, scratch);
        f[j * g.m + i] += ring_signed_area(out) / (g.hu() * g.hv());
      }
    }
  }
  return f;
}

TEST(CellCoverage, RectangleGivesExactOverlaps) {
  const Grid g{4, 3, 2.0, 1.5};
  const auto f = coverage_of(g, {rect(0.3, 1.7, 0.2, 1.1)});
  for (int j = 0; j < g.n; ++j) {
    for (int i = 0; i < g.m; ++i)
      EXPECT_NEAR(f[j * g.m + i], rect_fraction(g, i, j, 0.3, 1.7, 0.2, 1.1), kTol) << i << "," << j;
  }
}

TEST(CellCoverage, HoleCellsAreLit) {
  // A frame: outer [0.1, 2.9]^2 counter-clockwise, hole [0.9, 2.1]^2 clockwise, on a 3 x 3 grid of
  // unit cells; the centre cell is mostly in the hole.
  const Grid g{3, 3, 3.0, 3.0};
  std::vector<Vec2> hole = rect(0.9, 2.1, 0.9, 2.1);
  std::reverse(hole.begin(), hole.end());
  const auto f = coverage_of(g, {rect(0.1, 2.9, 0.1, 2.9), hole});
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) {
      const double expected = rect_fraction(g, i, j, 0.1, 2.9, 0.1, 2.9) - rect_fraction(g, i, j, 0.9, 2.1, 0.9, 2.1);
      EXPECT_NEAR(f[j * 3 + i], expected, kTol) << i << "," << j;
    }
  }
  EXPECT_NEAR(f[4], 0.0, kTol);
}

TEST(CellCoverage, EdgesThroughGridCornersAndAlongGridLines) {
  // Triangle (0,0), (2,0), (2,2) on 2 x 2 unit cells: its hypotenuse runs through the corners.
  const Grid g{2, 2, 2.0, 2.0};
  const auto f = coverage_of(g, {{{0, 0}, {2, 0}, {2, 2}}});
  EXPECT_NEAR(f[0], 0.5, kTol);
  EXPECT_NEAR(f[1], 1.0, kTol);
  EXPECT_NEAR(f[2], 0.0, kTol);
  EXPECT_NEAR(f[3], 0.5, kTol);
  // A rectangle whose sides are grid lines: cells exactly 0 or 1.
  const auto r = coverage_of(g, {rect(1, 2, 0, 2)});
  EXPECT_EQ(r[0], 0.0);
  EXPECT_EQ(r[1], 1.0);
  EXPECT_EQ(r[2], 0.0);
  EXPECT_EQ(r[3], 1.0);
}

TEST(CellCoverage, MatchesPerCellClippingOnRandomRegionsWithHoles) {
  const Grid g{13, 7, 2.0, 1.0};
  const Box2 panel(Vec2(0, 0), Vec2(g.length, g.width));
  for (uint64_t seed = 0; seed < 200; ++seed) {
    SCOPED_TRACE(seed);
    test::Rng rng(seed);
    // Union of random triangles: non-convex, several components, holes.
    PolygonUnion u;
    u.reset(panel);
    for (int k = 0; k < 8; ++k) {
      std::vector<Vec2> tri(3);
      for (Vec2& p : tri) p = rng.uniform_vec2(Vec2(-0.5, -0.5), Vec2(2.5, 1.5));
      if (ring_signed_area(tri) < 0) std::reverse(tri.begin(), tri.end());
      u.add(tri);
    }
    ShadowRegion region;
    u.compute(region);
    CellCoverage c;
    c.reset(g.m, g.n, g.length, g.width);
    for (int r = 0; r < region.ring_count(); ++r) c.add_ring(region.ring(r));
    std::vector<double> covered(static_cast<size_t>(g.m) * g.n, -1.0), lit(covered.size(), -1.0);
    c.write_covered(covered);
    c.write_lit(lit);
    const auto expected = brute_force(g, region);
    double sum = 0.0;
    for (size_t k = 0; k < expected.size(); ++k) {
      EXPECT_NEAR(covered[k], expected[k], kTol) << "cell " << k;
      EXPECT_GE(lit[k], 0.0);
      EXPECT_LE(lit[k], 1.0);
      EXPECT_NEAR(lit[k], 1.0 - expected[k], kTol) << "cell " << k;
      sum += covered[k];
    }
    // The fractions add up to the region's area over the cell area.
    EXPECT_NEAR(sum * g.hu() * g.hv(), region.area_m2(), kTol);
  }
}

TEST(CellCoverage, RowsWithLongBoundaryRunsAndMixedOrder) {
  // Nearly horizontal edges running both ways across a wide grid put hundreds of pieces in one row,
  // from edges walked in opposite directions: the per-row ordering must sort them all.
  const Grid g{300, 4, 3.0, 1.0};
  const std::vector<Vec2> sliver = {{0.05, 0.30}, {2.95, 0.45}, {2.90, 0.70}, {0.10, 0.55}};
  const std::vector<Vec2> wedge = {{0.2, 0.9}, {2.8, 0.8}, {0.3, 0.95}};
  ShadowRegion region;
  region.add_ring(sliver);
  region.add_ring(wedge);
  const auto f = coverage_of(g, {sliver, wedge});
  const auto expected = brute_force(g, region);
  for (size_t k = 0; k < expected.size(); ++k) EXPECT_NEAR(f[k], expected[k], kTol) << "cell " << k;
}

TEST(CellCoverage, ReuseGivesTheSameAnswerAsAFreshGrid) {
  // reset() forgets the previous region's pieces; nothing of it may leak into the next one, also
  // when the output array still holds the previous answer.
  const Grid g{9, 11, 2.0, 1.0};
  CellCoverage reused;
  std::vector<double> out(static_cast<size_t>(g.m) * g.n, 0.5);
  const std::vector<std::vector<Vec2>> regions = {
      {{0.1, 0.05}, {1.9, 0.1}, {1.0, 0.95}}, rect(0.5, 0.7, 0.4, 0.45), {{0.2, 0.6}, {1.5, 0.62}, {0.9, 0.9}}};
  for (const auto& ring : regions) {
    reused.reset(g.m, g.n, g.length, g.width);
    reused.add_ring(ring);
    reused.write_covered(out);
    const auto fresh = coverage_of(g, {ring});
    for (size_t k = 0; k < fresh.size(); ++k) EXPECT_EQ(out[k], fresh[k]) << "cell " << k;
  }
}

TEST(CellCoverage, CostGrowsWithTheBoundaryNotTheGrid) {
  // A 64-gon of radius 0.3 on a 1 m panel with 1000 x 1000 cells. An edge of extent (dx, dy) in
  // cell units passes through at most |dx| + |dy| + 1 cells; summed over a circle of radius r that
  // is 8 r (the mean of |cos| + |sin| is 4/pi) times 1000 plus the 64 edges: 2400 + 64 < 3000,
  // against 10^6 cells.
  const Grid g{1000, 1000, 1.0, 1.0};
  std::vector<Vec2> circle;
  for (int k = 0; k < 64; ++k) {
    const double a = 2 * std::numbers::pi * k / 64;
    circle.emplace_back(0.5 + 0.3 * std::cos(a), 0.5 + 0.3 * std::sin(a));
  }
  long long pieces = 0;
  const auto f = coverage_of(g, {circle}, &pieces);
  double bound = 0.0;
  for (size_t k = 0; k < circle.size(); ++k) {
    const Vec2 d = (circle[(k + 1) % circle.size()] - circle[k]) * 1000.0;
    bound += std::abs(d.x()) + std::abs(d.y()) + 1.0;
  }
  EXPECT_LE(pieces, static_cast<long long>(bound));
  EXPECT_LT(pieces, 3000);
  double sum = 0.0;
  for (double v : f) sum += v;
  EXPECT_NEAR(sum * 1e-6, ring_signed_area(circle), 1e-10);
  EXPECT_NEAR(f[500 * 1000 + 500], 1.0, kTol);  // the centre: inside test, no boundary near
  EXPECT_NEAR(f[0], 0.0, kTol);
}

}  // namespace
}  // namespace umbra
