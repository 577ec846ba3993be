// 2D clipping of the contour projection: the two line clippers the paper compares (Cohen-Sutherland,
// section VII), Sutherland-Hodgman, the hull, the paper's convex intersection (steps 6.3-6.5) and the
// polygon union. The clippers are checked against each other and against analytic cases; the convex
// intersection against Sutherland-Hodgman, which shares no code path with it.
#include "internal/clip.hpp"
#include "internal/polygon_union.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <numbers>

#include "support/rng.hpp"

namespace umbra {
namespace {

// Rounding in one clip: an intersection point carries a relative error of a few ulps of the
// coordinates involved; 1e-12 of the scene size is a thousand times that.
constexpr double kTol = 1e-12;

const Box2 kWindow(Vec2(0.0, 0.0), Vec2(2.0, 1.0));

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Winding number of a closed polygon around p (standard crossing count with signs).
int winding_number(std::span<const Vec2> poly, const Vec2& p) {
  int w = 0;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % poly.size()];
    const double side = cross2(b - a, p - a);
    if (a.y() <= p.y()) {
      if (b.y() > p.y() && side > 0) ++w;
    } else if (b.y() <= p.y() && side < 0) {
      --w;
    }
  }
  return w;
}

using test::Rng;

// min_count to max_count points, uniform in the box [lo, hi).
std::vector<Vec2> random_points(Rng& rng, int min_count, int max_count, const Vec2& lo, const Vec2& hi) {
  std::vector<Vec2> pts(static_cast<size_t>(rng.integer(min_count, max_count)));
  for (Vec2& p : pts) p = rng.uniform_vec2(lo, hi);
  return pts;
}

// The hull of 3 to 12 points within `spread` of the centre in x and y (fewer than 3 vertices if
// they happen to be collinear).
std::vector<Vec2> random_convex(Rng& rng, double spread, const Vec2& centre) {
  std::vector<Vec2> pts = random_points(rng, 3, 12, centre - Vec2::Constant(spread), centre + Vec2::Constant(spread));
  std::vector<Vec2> hull;
  convex_hull(pts, hull);
  return hull;
}

double sh_area(std::span<const Vec2> poly, const Box2& window) {
  std::vector<Vec2> out, scratch;
  clip_polygon_to_box(poly, window, out, scratch);
  return ring_signed_area(out);
}

double convex_area(std::span<const Vec2> poly, const Box2& window) {
  std::vector<Vec2> candidates, out;
  intersect_convex_with_box(poly, window, candidates, out);
  return ring_signed_area(out);
}

TEST(Outcode, MatchesThePapersNineRegions) {
  EXPECT_EQ(outcode({1.0, 0.5}, kWindow), 0u);
  EXPECT_EQ(outcode({0.0, 1.0}, kWindow), 0u);  // the boundary is inside
  EXPECT_EQ(outcode({1.0, 2.0}, kWindow), kOutAbove);
  EXPECT_EQ(outcode({1.0, -1.0}, kWindow), kOutBelow);
  EXPECT_EQ(outcode({3.0, 0.5}, kWindow), kOutRight);
  EXPECT_EQ(outcode({-1.0, 0.5}, kWindow), kOutLeft);
  EXPECT_EQ(outcode({-1.0, 2.0}, kWindow), kOutLeft | kOutAbove);
  EXPECT_EQ(outcode({3.0, -1.0}, kWindow), kOutRight | kOutBelow);
}

TEST(CohenSutherland, AcceptsAndRejectsTrivially) {
  Vec2 a(0.5, 0.5), b(1.5, 0.25);  // segment GH of Fig. 4: both inside
  EXPECT_TRUE(clip_segment_to_box(a, b, kWindow));
  EXPECT_EQ(a, Vec2(0.5, 0.5));
  EXPECT_EQ(b, Vec2(1.5, 0.25));
  Vec2 c(-1.0, -3.0), d(-0.5, 4.0);  // segment CD: both left of x_min
  EXPECT_FALSE(clip_segment_to_box(c, d, kWindow));
}

TEST(CohenSutherland, ClipsOneAndBothEnds) {
  Vec2 a(-1.0, 0.5), b(1.0, 0.5);  // AB -> IB
  ASSERT_TRUE(clip_segment_to_box(a, b, kWindow));
  EXPECT_EQ(a, Vec2(0.0, 0.5));
  EXPECT_EQ(b, Vec2(1.0, 0.5));
  // EF: needs several clips. Line y = x - 0.5 from (-1, -1.5) to (3, 2.5) enters at (0.5, 0) and
  // leaves at (1.5, 1).
  Vec2 e(-1.0, -1.5), f(3.0, 2.5);
  ASSERT_TRUE(clip_segment_to_box(e, f, kWindow));
  EXPECT_NEAR(e.x(), 0.5, kTol);
  EXPECT_EQ(e.y(), 0.0);
  EXPECT_NEAR(f.x(), 1.5, kTol);
  EXPECT_EQ(f.y(), 1.0);
}

TEST(CohenSutherland, RejectsSegmentPastACorner) {
  // Not trivially rejected (outcodes left and above share no bit) but the line y = x + 2 passes
  // the corner (0, 1) outside: at x = 0 it is at y = 2 > 1.
  Vec2 a(-1.0, 1.0), b(0.5, 2.5);
  EXPECT_FALSE(clip_segment_to_box(a, b, kWindow));
}

TEST(CohenSutherland, KeepsSegmentAlongASide) {
  Vec2 a(-1.0, 1.0), b(3.0, 1.0);
  ASSERT_TRUE(clip_segment_to_box(a, b, kWindow));
  EXPECT_EQ(a, Vec2(0.0, 1.0));
  EXPECT_EQ(b, Vec2(2.0, 1.0));
}

TEST(CohenSutherland, ClipsBothEndsWhenOneEndsNearACorner) {
  // Found by fuzz_clip (tests/fuzz/regressions/clip/corner_ping_pong): the diagonal y = x enters
  // the window through its corner (-0.048, -0.048) to rounding. The former pass-per-side loop let
  // that endpoint bounce between the left and bottom sides until the pass limit, and then clamped
  // the other, unclipped end (0, 0) to the corner (0, -0.001) instead of the crossing
  // (-0.001, -0.001): the convex intersection's area came out 0.001128 for 0.0011045.
  const Box2 window(Vec2(-0.048, -0.048), Vec2(0.0, -0.001));
  Vec2 a(-5.655, -5.655), b(0.0, 0.0);
  ASSERT_TRUE(clip_segment_to_box(a, b, window));
  EXPECT_NEAR(a.x(), -0.048, 1e-15);
  EXPECT_NEAR(a.y(), -0.048, 1e-15);
  EXPECT_NEAR(b.x(), -0.001, 1e-15);
  EXPECT_EQ(b.y(), -0.001);  // on the side it crosses, exactly
  for (const Vec2& p : {a, b}) EXPECT_EQ(outcode(p, window), 0u);
}

TEST(CohenSutherland, ClippedEndpointsStayInsideTheWindow) {
  // Random segments through a window, many near its corners: each visible part lies inside, and
  // its ends are on the original line to rounding.
  const Box2 window(Vec2(-0.048, -0.048), Vec2(0.0, -0.001));
  uint64_t s = 12345;
  auto uniform = [&s](double lo, double hi) {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * static_cast<double>(s >> 11) / 9007199254740992.0;
  };
  int visible = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec2 corner = (i % 2) ? window.min() : window.max();
    Vec2 a(uniform(-6, 6), uniform(-6, 6));
    const Vec2 b = corner + (corner - a) * uniform(0.0, 2.0) + Vec2(uniform(-1e-3, 1e-3), uniform(-1e-3, 1e-3));
    const Vec2 a0 = a, b0 = b;
    Vec2 b1 = b;
    if (!clip_segment_to_box(a, b1, window)) continue;
    ++visible;
    ASSERT_EQ(outcode(a, window), 0u) << i;
    ASSERT_EQ(outcode(b1, window), 0u) << i;
    const Vec2 d = (b0 - a0).normalized();
    for (const Vec2& p : {a, b1}) {
      ASSERT_LE(std::fabs(d.x() * (p.y() - a0.y()) - d.y() * (p.x() - a0.x())), 1e-14 * 12) << i;
    }
  }
  EXPECT_GT(visible, 1000);
}

TEST(ConvexHull, NearlyCollinearPointsGiveASegmentNotAZeroAreaTriangle) {
  // Found by fuzz_clip (tests/fuzz/regressions/clip/collinear_hull): collinear in exact
  // arithmetic, these survived the turn tests by an ulp as a 3-vertex hull of shoelace area 0.
  std::vector<Vec2> points = {{1e-5, 0.0}, {3e-5, 1e-5}, {-1e-5, -1e-5}};
  std::vector<Vec2> hull;
  convex_hull(points, hull);
  ASSERT_EQ(hull.size(), 2u);
  EXPECT_EQ(hull[0], Vec2(-1e-5, -1e-5));
  EXPECT_EQ(hull[1], Vec2(3e-5, 1e-5));
  // Any hull of three or more vertices is strictly counter-clockwise, here over random nearly
  // collinear triples at many scales.
  Rng rng(7);
  const auto grid = [&rng] { return rng.integer(-30000, 30000); };
  for (int i = 0; i < 20000; ++i) {
    const double unit = std::pow(10.0, i % 7 - 6);
    const double ax = grid() * unit;
    const double ay = grid() * unit;
    const double dx = grid() % 7 * unit;
    const double dy = grid() % 7 * unit;
    const Vec2 a(ax, ay), d(dx, dy);
    std::vector<Vec2> p = {a, a + d, a + 2.0 * d, a + 3.0 * d + Vec2(0, (i % 3 - 1) * unit * 1e-12)};
    convex_hull(p, hull);
    if (hull.size() >= 3) {
      ASSERT_GT(ring_signed_area(hull), 0.0) << i;
    }
  }
}

// A hexagon with exactly representable vertices, so that "on the line" tests are exact zeros.
const std::vector<Vec2> kHexagon = {{1, 0}, {0.5, 1}, {-0.5, 1}, {-1, 0}, {-0.5, -1}, {0.5, -1}};

TEST(SectionSevenClipper, ClipsALineCrossingTwoEdges) {
  Vec2 p(-2.0, 0.25), q(2.0, 0.25);
  ASSERT_TRUE(clip_segment_to_convex(p, q, kHexagon));
  // The hexagon's upper right edge, from (1, 0) to (1/2, 1), is x = 1 - y / 2.
  const double x = 1.0 - 0.25 / 2.0;
  EXPECT_NEAR(p.x(), -x, kTol);
  EXPECT_NEAR(q.x(), x, kTol);
  EXPECT_NEAR(p.y(), 0.25, kTol);
}

TEST(SectionSevenClipper, DropsIntersectionsOnTheExtension) {
  // The line meets the hexagon but the segment stops short of it (Fig. 6's extension points).
  Vec2 p(-3.0, 0.0), q(-1.5, 0.0);
  EXPECT_FALSE(clip_segment_to_convex(p, q, kHexagon));
}

TEST(SectionSevenClipper, KeepsEndpointsInsideBitExact) {
  Vec2 p(-0.1, 0.2), q(0.3, -0.4);
  ASSERT_TRUE(clip_segment_to_convex(p, q, kHexagon));
  EXPECT_EQ(p, Vec2(-0.1, 0.2));
  EXPECT_EQ(q, Vec2(0.3, -0.4));
}

TEST(SectionSevenClipper, HandlesVerticesOnTheLine) {
  // Through two opposite vertices: o_i = 0 at both, the early exit after two.
  Vec2 p(-2.0, 0.0), q(2.0, 0.0);
  ASSERT_TRUE(clip_segment_to_convex(p, q, kHexagon));
  EXPECT_EQ(p, Vec2(-1.0, 0.0));
  EXPECT_EQ(q, Vec2(1.0, 0.0));
  // Along an edge: both of its vertices are on the line.
  Vec2 a = kHexagon[0] + 2.0 * (kHexagon[0] - kHexagon[1]);
  Vec2 b = kHexagon[1] + 2.0 * (kHexagon[1] - kHexagon[0]);
  ASSERT_TRUE(clip_segment_to_convex(a, b, kHexagon));
  EXPECT_NEAR((a - kHexagon[0]).norm() + (b - kHexagon[1]).norm(), 0.0, kTol);
  // Touching a vertex only: a single point.
  Vec2 c(1.0, -1.0), d(1.0, 1.0);
  ASSERT_TRUE(clip_segment_to_convex(c, d, kHexagon));
  EXPECT_EQ(c, d);
  EXPECT_EQ(c, Vec2(1.0, 0.0));
}

TEST(SectionSevenClipper, AgreesWithCohenSutherlandOnRectangles) {
  // Two independent clippers on the same window: the rectangle as a convex polygon.
  const std::vector<Vec2> rect = {{0.0, 0.0}, {2.0, 0.0}, {2.0, 1.0}, {0.0, 1.0}};
  for (uint64_t seed = 0; seed < 20000; ++seed) {
    SCOPED_TRACE(seed);
    Rng rng(seed);
    const Vec2 a = rng.uniform_vec2(Vec2(-1.5, -2.5), Vec2(3.5, 2.5));
    const Vec2 b = rng.uniform_vec2(Vec2(-1.5, -2.5), Vec2(3.5, 2.5));
    Vec2 a1 = a, b1 = b, a2 = a, b2 = b;
    const bool cs = clip_segment_to_box(a1, b1, kWindow);
    const bool s7 = clip_segment_to_convex(a2, b2, rect);
    // Near-tangent segments may be accepted as a point by one and rejected by the other.
    if (cs != s7) {
      EXPECT_LT(cs ? (b1 - a1).norm() : (b2 - a2).norm(), 1e-9);
      continue;
    }
    if (!cs) continue;
    // Compare as unordered endpoint pairs along the segment's direction (both keep a before b).
    EXPECT_NEAR((a1 - a2).norm(), 0.0, 1e-12);
    EXPECT_NEAR((b1 - b2).norm(), 0.0, 1e-12);
    // The visible part is on the original segment and inside the window.
    EXPECT_NEAR(cross2(b - a, a1 - a), 0.0, 1e-12 * (b - a).norm() * 4);
    EXPECT_TRUE(kWindow.contains(a1) && kWindow.contains(b1));
  }
}

TEST(ConvexHull, IsStrictlyConvexAndHoldsEveryPoint) {
  for (uint64_t seed = 0; seed < 500; ++seed) {
    SCOPED_TRACE(seed);
    Rng rng(seed);
    std::vector<Vec2> pts = random_points(rng, 3, 42, Vec2(-1, -1), Vec2(1, 1));
    pts.push_back(pts[0]);  // a duplicate
    const std::vector<Vec2> original = pts;
    std::vector<Vec2> hull;
    convex_hull(pts, hull);
    ASSERT_GE(hull.size(), 3u);
    const size_t n = hull.size();
    for (size_t i = 0; i < n; ++i) {
      EXPECT_GT(cross2(hull[(i + 1) % n] - hull[i], hull[(i + 2) % n] - hull[(i + 1) % n]), 0.0);
    }
    for (const Vec2& p : original) {
      for (size_t i = 0; i < n; ++i) EXPECT_GE(cross2(hull[(i + 1) % n] - hull[i], p - hull[i]), -1e-15);
    }
  }
}

TEST(ConvexHull, OrderedInputAndMergedPartsGiveTheSameHull) {
  // The O(n) paths (a convex polygon in order, two such polygons merged) must give the hull the
  // general sort gives, bit for bit, and fall back on anything else.
  Rng rng(11);
  // n points on an ellipse about a random centre, starting at a random one of them.
  auto polygon = [&](int n, double r, bool clockwise) {
    const Vec2 c = rng.uniform_vec2(-1, 1);
    std::vector<Vec2> p;
    for (int k = 0; k < n; ++k) {
      const double a = 2 * std::numbers::pi * k / n + 0.3 * rng.uniform(-1, 1) / n;
      p.push_back(c + r * Vec2(std::cos(a), 0.6 * std::sin(a)));
    }
    if (clockwise) std::reverse(p.begin(), p.end());
    std::rotate(p.begin(), p.begin() + rng.integer(0, n - 1), p.end());
    return p;
  };
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 3 + trial % 50;
    std::vector<Vec2> a = polygon(n, 0.5 + std::abs(rng.uniform(-1, 1)), trial % 2 == 0);
    std::vector<Vec2> b = polygon(3 + trial % 7, 0.5, trial % 3 == 0);
    if (trial % 5 == 0) std::swap(a[0], a[n / 2]);  // not in order: the sort must take over
    // The reference hull is built from input already sorted the plain way.
    const auto lex = [](const Vec2& p, const Vec2& q) { return p.x() < q.x() || (p.x() == q.x() && p.y() < q.y()); };
    std::vector<Vec2> reference = a, hull_reference, hull, scratch;
    std::sort(reference.begin(), reference.end(), lex);
    convex_hull(reference, hull_reference);
    std::vector<Vec2> ordered = a;
    convex_hull(ordered, hull);
    EXPECT_EQ(hull, hull_reference) << "trial " << trial;
    std::vector<Vec2> both = a;
    both.insert(both.end(), b.begin(), b.end());
    std::vector<Vec2> joined = both;
    std::sort(joined.begin(), joined.end(), lex);
    convex_hull(joined, hull_reference);
    convex_hull_of_parts(both, a.size(), hull, scratch);
    EXPECT_EQ(hull, hull_reference) << "trial " << trial;
  }
}

TEST(ConvexHull, DropsCollinearPoints) {
  std::vector<Vec2> pts = {{0, 0}, {1, 0}, {2, 0}, {2, 1}, {1, 1}, {0, 1}, {1, 0.5}};
  std::vector<Vec2> hull;
  convex_hull(pts, hull);
  EXPECT_EQ(hull.size(), 4u);
  EXPECT_DOUBLE_EQ(ring_signed_area(hull), 2.0);
  std::vector<Vec2> line = {{0, 0}, {1, 1}, {2, 2}};
  convex_hull(line, hull);
  EXPECT_LT(hull.size(), 3u);
}

TEST(SutherlandHodgman, KeepsTheWindingNumberInsideTheWindow) {
  // Random star-shaped and self-intersecting polygons: at random points of the window the clipped
  // polygon winds exactly as the original does.
  for (uint64_t seed = 0; seed < 300; ++seed) {
    SCOPED_TRACE(seed);
    Rng rng(seed);
    const std::vector<Vec2> poly = random_points(rng, 3, 14, Vec2(-1, -2), Vec2(3, 2));
    std::vector<Vec2> out, scratch;
    clip_polygon_to_box(poly, kWindow, out, scratch);
    for (int k = 0; k < 200; ++k) {
      const Vec2 p = rng.uniform_vec2(kWindow.min(), kWindow.max());
      EXPECT_EQ(winding_number(out, p), winding_number(poly, p));
    }
  }
}

TEST(SutherlandHodgman, AnalyticAreas) {
  const std::vector<Vec2> half_out = {{1.5, -1.0}, {3.0, -1.0}, {3.0, 2.0}, {1.5, 2.0}};
  EXPECT_NEAR(sh_area(half_out, kWindow), 0.5, kTol);  // [1.5, 2] x [0, 1]
  const std::vector<Vec2> outside = {{3, 0}, {4, 0}, {4, 1}};
  EXPECT_EQ(sh_area(outside, kWindow), 0.0);
  const std::vector<Vec2> around = {{-5, -5}, {5, -5}, {5, 5}, {-5, 5}};
  EXPECT_NEAR(sh_area(around, kWindow), 2.0, kTol);
}

TEST(ConvexIntersection, MatchesSutherlandHodgmanOnRandomPolygons) {
  for (uint64_t seed = 0; seed < 20000; ++seed) {
    SCOPED_TRACE(seed);
    Rng rng(seed);
    // Every fourth polygon is huge, as a grazing Sun makes them.
    const double spread = seed % 4 == 0 ? 1e4 : 1.5;
    const Vec2 centre = rng.uniform_vec2(Vec2(-1, -2), Vec2(3, 2));
    const std::vector<Vec2> poly = random_convex(rng, spread, centre);
    if (poly.size() < 3) continue;
    const double expected = sh_area(poly, kWindow);
    EXPECT_NEAR(convex_area(poly, kWindow), expected, 1e-12 * std::max(1.0, spread));
  }
}

TEST(ConvexIntersection, HandlesTouchingAndCollinearCases) {
  // Expected areas are rectangle overlaps, by inspection.
  const std::vector<Vec2> shares_edge_inside = {{1, 0}, {3, 0}, {3, 1}, {1, 1}};  // collinear bottom/top edges
  EXPECT_NEAR(convex_area(shares_edge_inside, kWindow), 1.0, kTol);
  const std::vector<Vec2> touches_edge_outside = {{2, 0}, {3, 0}, {3, 1}, {2, 1}};
  EXPECT_NEAR(convex_area(touches_edge_outside, kWindow), 0.0, kTol);
  const std::vector<Vec2> touches_corner = {{2, 1}, {3, 1}, {3, 2}, {2, 2}};
  EXPECT_NEAR(convex_area(touches_corner, kWindow), 0.0, kTol);
  const std::vector<Vec2> same = {{0, 0}, {2, 0}, {2, 1}, {0, 1}};
  EXPECT_NEAR(convex_area(same, kWindow), 2.0, kTol);
  const std::vector<Vec2> contains = {{-1, -1}, {3, -1}, {3, 2}, {-1, 2}};
  EXPECT_NEAR(convex_area(contains, kWindow), 2.0, kTol);
  const std::vector<Vec2> inside = {{0.5, 0.25}, {1.5, 0.25}, {1.5, 0.75}, {0.5, 0.75}};
  EXPECT_NEAR(convex_area(inside, kWindow), 0.5, kTol);
  // A diamond with its vertices on the window's edge midpoints: half the window.
  const std::vector<Vec2> diamond = {{1, 0}, {2, 0.5}, {1, 1}, {0, 0.5}};
  EXPECT_NEAR(convex_area(diamond, kWindow), 1.0, kTol);
  // Shared vertex and a crossing: triangle (0,0), (4,0), (0,2) over the window; its hypotenuse
  // x + 2y = 4 passes (2, 1), the window corner, so the window is inside it entirely.
  const std::vector<Vec2> shared_vertex = {{0, 0}, {4, 0}, {0, 2}};
  EXPECT_NEAR(convex_area(shared_vertex, kWindow), 2.0, kTol);
}

TEST(PolygonUnion, UnitesOverlapsAndKeepsHoles) {
  PolygonUnion u;
  const Box2 window(Vec2(0, 0), Vec2(4, 4));
  u.reset(window);
  // A square frame [0.5, 3.5]^2 minus [1.5, 2.5]^2 made of four overlapping bars.
  const std::vector<std::vector<Vec2>> bars = {
      {{0.5, 0.5}, {3.5, 0.5}, {3.5, 1.5}, {0.5, 1.5}},
      {{0.5, 2.5}, {3.5, 2.5}, {3.5, 3.5}, {0.5, 3.5}},
      {{0.5, 0.5}, {1.5, 0.5}, {1.5, 3.5}, {0.5, 3.5}},
      {{2.5, 0.5}, {3.5, 0.5}, {3.5, 3.5}, {2.5, 3.5}},
  };
  for (const auto& b : bars) u.add(b);
  EXPECT_EQ(u.size(), 4);
  ShadowRegion region;
  u.compute(region);
  ASSERT_EQ(region.ring_count(), 2);
  EXPECT_NEAR(region.area_m2(), 9.0 - 1.0, 1e-11);
  int outer = 0, holes = 0;
  for (int k = 0; k < region.ring_count(); ++k) (ring_signed_area(region.ring(k)) > 0 ? outer : holes)++;
  EXPECT_EQ(outer, 1);
  EXPECT_EQ(holes, 1);
}

TEST(PolygonUnion, ClipsToTheWindowAndNeedsPositiveWinding) {
  PolygonUnion u;
  u.reset(kWindow);
  // Far-away vertices (grazing Sun): clipped before they reach the integer grid.
  u.add(std::vector<Vec2>{{-1e9, -1e9}, {1.0, -1e9}, {1.0, 1e9}, {-1e9, 1e9}});
  // A clockwise polygon alone winds -1: not part of the union.
  u.add(std::vector<Vec2>{{1.5, 0.0}, {1.5, 1.0}, {1.9, 1.0}, {1.9, 0.0}});
  ShadowRegion region;
  u.compute(region);
  // The far polygon clipped is [0, 1] x [0, 1]. Clipping a coordinate of 1e9 costs ~1e9 * 2^-52
  // of absolute rounding in the interpolated coordinates, then the grid adds 2^-41 * 2.
  EXPECT_NEAR(region.area_m2(), 1.0, 1e-6);
}

TEST(PolygonUnion, AreaIsExactToTheGrid) {
  // A square rotated by 30 deg, inside the window: area 0.25 exactly. The grid moves each vertex by
  // at most 2^-41 * 2 m, so the area by at most perimeter (2 m) * that = 2e-12.
  PolygonUnion u;
  u.reset(kWindow);
  std::vector<Vec2> sq;
  const double a = std::numbers::pi / 6;
  for (int k = 0; k < 4; ++k) {
    const double t = a + k * std::numbers::pi / 2;
    sq.emplace_back(1.0 + 0.5 * std::sqrt(0.5) * std::cos(t), 0.5 + 0.5 * std::sqrt(0.5) * std::sin(t));
  }
  u.add(sq);
  ShadowRegion region;
  u.compute(region);
  EXPECT_NEAR(region.area_m2(), 0.25, 2e-12);
}

}  // namespace
}  // namespace umbra
