// libFuzzer target: the 2D clipping core on random polygons, against Clipper 6 as the oracle.
//
// Input bytes: [scale exponent] [window: 4 x int16] [points: 2 x int16 each, up to kMaxPoints].
// Coordinates are int16 / 1000 * 10^e with e in [-3, 3], so the fuzzer reaches 1 mm and 1 km
// shapes and, on the integer grid, duplicate points, collinear edges and shared vertices easily.
//
// Properties, for the convex hull H of the points and the window W:
//   intersect_convex_with_box(H, W) has area >= 0, <= area(H), <= area(W), and equals the area of
//   Clipper 6's answer (PolygonUnion of H in W) and of clip_polygon_to_box(H, W);
//   for the raw points as a ring P, when P is clearly simple (clearly_simple below):
//   |clip_polygon_to_box(P, W)| equals the Clipper union of it (PolygonUnion).
// Tolerance: 1e-9 L^2 for coordinates of size L. Rounding in the hull and the clippers is a few
// ulps of L^2 per vertex (1e-16 L^2 x 32 points), and Clipper's grid of 2^-41 of the window's size
// moves the union's area by at most (perimeter) x 2^-41 x L, both far below; 1e-9 leaves room.
//
// Boost.Geometry 1.74's intersection is no oracle: the fuzzer found it wrong three ways where
// Clipper, our clippers and Shapely (GEOS) agree: rescaling to its integer grid moves areas by
// ~1e-7 L^2 (tests/fuzz/corpus/clip/random), a hull of three nearly collinear points comes back
// as the whole window (regressions/clip/boost_degenerate_hull), and a hull with a vertex on the
// window's side comes back empty, 0 for 4.784 (regressions/clip/boost_empty_intersection); its
// is_valid also passed a ring that touches itself (regressions/clip/near_self_touching_ring), so
// Boost is not used at all.
#include "fuzz_entry_points.hpp"

#include "internal/clip.hpp"
#include "internal/polygon_union.hpp"
#include "umbra/projection/shadow_region.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace umbra::fuzz {

namespace {

constexpr size_t kMaxPoints = 32;
double clipper_area(const std::vector<Vec2>& ccw, const Box2& window) {
  PolygonUnion polygon_union;
  polygon_union.reset(window);
  polygon_union.add(ccw);
  ShadowRegion region;
  polygon_union.compute(region);
  return region.area_m2();
}

struct Reader {
  const uint8_t* data;
  size_t size;
  size_t pos = 0;
  bool has(size_t n) const { return pos + n <= size; }
  int16_t i16() {
    int16_t v = 0;
    std::memcpy(&v, data + pos, 2);
    pos += 2;
    return v;
  }
};

double cross2(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

double point_segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

double segment_distance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross2(a, b, c), d2 = cross2(a, b, d), d3 = cross2(c, d, a), d4 = cross2(c, d, b);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return 0.0;
  return std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d), point_segment_distance(c, a, b),
                   point_segment_distance(d, a, b)});
}

// Whether the ring is simple with room to spare: after dropping repeated consecutive points, no
// two edges that do not share a vertex come within `margin` of each other, and at each vertex
// neither edge's far end comes within `margin` of the other edge (no fold-back). Rings that touch
// themselves within rounding are left out of the simple-ring property: there the union's fill rule
// and Sutherland-Hodgman's signed area legitimately differ by the sliver. (Boost.Geometry's
// is_valid, used before, called tests/fuzz/regressions/clip/near_self_touching_ring valid; GEOS
// finds its self-intersection at (-1e-6, -1e-6).)
bool clearly_simple(const std::vector<Vec2>& raw, double margin) {
  std::vector<Vec2> r;
  for (const Vec2& p : raw) {
    if (r.empty() || p != r.back()) r.push_back(p);
  }
  while (r.size() > 1 && r.front() == r.back()) r.pop_back();
  const size_t n = r.size();
  if (n < 3) return false;
  for (size_t i = 0; i < n; ++i) {
    const Vec2 &a = r[i], &b = r[(i + 1) % n];
    for (size_t j = i + 1; j < n; ++j) {
      const Vec2 &c = r[j], &d = r[(j + 1) % n];
      if (j == i + 1) {  // edges a-b and b-d meet at b
        if (point_segment_distance(d, a, b) <= margin || point_segment_distance(a, b, d) <= margin) return false;
      } else if (i == 0 && j == n - 1) {  // edges c-a and a-b meet at a
        if (point_segment_distance(c, a, b) <= margin || point_segment_distance(b, c, a) <= margin) return false;
      } else if (segment_distance(a, b, c, d) <= margin) {
        return false;
      }
    }
  }
  return true;
}

[[noreturn]] void fail(const char* what, double got, double want, double tol) {
  std::ostringstream os;
  os.precision(17);
  os << "clip property broken: " << what << ": got " << got << ", want " << want << " (tolerance " << tol << ")";
  throw std::logic_error(os.str());
}

void expect_near(const char* what, double got, double want, double tol) {
  if (!std::isfinite(got) || !(std::fabs(got - want) <= tol)) fail(what, got, want, tol);
}

}  // namespace

void clip(const uint8_t* data, size_t size) {
  Reader in{data, size};
  if (!in.has(1 + 8)) return;
  const int exponent = static_cast<int>(data[0] % 7) - 3;
  in.pos = 1;
  const double unit = std::pow(10.0, exponent) / 1000.0;
  const double x0 = in.i16() * unit, x1 = in.i16() * unit, y0 = in.i16() * unit, y1 = in.i16() * unit;
  const Box2 window(Vec2(std::min(x0, x1), std::min(y0, y1)), Vec2(std::max(x0, x1), std::max(y0, y1)));
  if (!(window.volume() > 0)) return;
  std::vector<Vec2> points;
  while (in.has(4) && points.size() < kMaxPoints) {
    const double x = in.i16() * unit;
    const double y = in.i16() * unit;
    points.emplace_back(x, y);
  }
  if (points.size() < 3) return;
  const std::vector<Vec2> raw = points;

  const double L = 32768.0 * unit;
  const double tol = 1e-9 * L * L;

  std::vector<Vec2> hull, candidates, out, scratch, clipped;
  convex_hull(points, hull);
  if (hull.size() >= 3) {
    const double hull_area = ring_signed_area(hull);
    if (!(hull_area > 0)) fail("convex_hull is counter-clockwise", hull_area, 0, 0);
    intersect_convex_with_box(hull, window, candidates, out);
    const double a = out.size() >= 3 ? ring_signed_area(out) : 0.0;
    if (!(a >= -tol)) fail("intersect_convex_with_box area is not negative", a, 0, tol);
    if (!(a <= hull_area + tol)) fail("intersect_convex_with_box area <= polygon area", a, hull_area, tol);
    if (!(a <= window.volume() + tol)) fail("intersect_convex_with_box area <= window area", a, window.volume(), tol);
    const double want = clipper_area(hull, window);
    expect_near("intersect_convex_with_box vs Clipper", a, want, tol);
    clip_polygon_to_box(hull, window, clipped, scratch);
    const double sh = clipped.size() >= 3 ? ring_signed_area(clipped) : 0.0;
    expect_near("clip_polygon_to_box(hull) vs Clipper", sh, want, tol);
  }

  // The raw points as one ring, when clearly simple, through Sutherland-Hodgman and the Clipper
  // union.
  if (clearly_simple(raw, 1e-6 * L) && std::fabs(ring_signed_area(raw)) > tol) {
    std::vector<Vec2> ccw = raw;
    if (ring_signed_area(ccw) < 0) std::reverse(ccw.begin(), ccw.end());
    const double u = clipper_area(ccw, window);
    if (!(u >= -tol)) fail("PolygonUnion area is not negative", u, 0, tol);
    clip_polygon_to_box(raw, window, clipped, scratch);
    const double sh = clipped.size() >= 3 ? std::fabs(ring_signed_area(clipped)) : 0.0;
    expect_near("clip_polygon_to_box(simple polygon) vs Clipper", sh, u, tol);
  }
}

}  // namespace umbra::fuzz

UMBRA_FUZZ_TARGET(umbra::fuzz::clip);
