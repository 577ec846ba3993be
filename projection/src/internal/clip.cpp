#include "internal/clip.hpp"

#include <algorithm>
#include <cstring>
#include <utility>

namespace umbra {

namespace {

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

bool opposite_signs(double a, double b) { return (a < 0.0 && b > 0.0) || (a > 0.0 && b < 0.0); }

// One Sutherland-Hodgman pass: keeps the part of `in` with sign * (p[axis] - bound) >= 0.
void clip_against_side(const std::vector<Vec2>& in, int axis, double bound, double sign, std::vector<Vec2>& out) {
  out.clear();
  const size_t n = in.size();
  if (n == 0) return;
  const int other = 1 - axis;
  Vec2 prev = in[n - 1];
  double d_prev = sign * (prev[axis] - bound);
  for (size_t i = 0; i < n; ++i) {
    const Vec2& cur = in[i];
    const double d_cur = sign * (cur[axis] - bound);
    if ((d_prev >= 0.0) != (d_cur >= 0.0)) {
      // The crossing lies on the side itself: set that coordinate exactly so that neighbouring
      // pieces and the later passes see the same value.
      Vec2 x;
      x[axis] = bound;
      x[other] = prev[other] + (cur[other] - prev[other]) * (d_prev / (d_prev - d_cur));
      out.push_back(x);
    }
    if (d_cur >= 0.0) out.push_back(cur);
    prev = cur;
    d_prev = d_cur;
  }
}

}  // namespace

unsigned outcode(const Vec2& p, const Box2& window) {
  unsigned code = 0;
  if (p.y() > window.max().y()) code |= kOutAbove;
  if (p.y() < window.min().y()) code |= kOutBelow;
  if (p.x() > window.max().x()) code |= kOutRight;
  if (p.x() < window.min().x()) code |= kOutLeft;
  return code;
}

namespace {

// clip_segment_to_box() with the endpoints' outcodes given (a polygon's vertices each take theirs once).
bool clip_segment_to_box_coded(Vec2& a, Vec2& b, unsigned ca, unsigned cb, const Box2& window) {
  if ((ca | cb) == 0) return true;
  if ((ca & cb) != 0) return false;
  // The crossings are taken in Liang-Barsky's parametric form on the original line, each endpoint
  // computed once. Cohen-Sutherland's one-side-per-pass loop is not used for them: with rounding, an
  // endpoint near a window corner can bounce between the two sides of that corner pass after pass
  // and use up any pass limit before the other endpoint is clipped at all.
  const Vec2 a0 = a;
  const Vec2 d = b - a;
  const Vec2 lo = window.min();
  const Vec2 hi = window.max();
  // Side k: axis k / 2, the low side for even k. Inside iff p * t <= q.
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a0.x() - lo.x(), hi.x() - a0.x(), a0.y() - lo.y(), hi.y() - a0.y()};
  double t0 = 0.0, t1 = 1.0;
  int side0 = -1, side1 = -1;
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0.0) {
      if (q[k] < 0.0) return false;  // parallel to this side and beyond it
      continue;
    }
    const double r = q[k] / p[k];
    if (p[k] < 0.0) {  // entering across side k
      if (r > t1) return false;
      if (r > t0) t0 = r, side0 = k;
    } else {  // leaving across side k
      if (r < t0) return false;
      if (r < t1) t1 = r, side1 = k;
    }
  }
  // A crossing lies on its side: that coordinate is set exactly, the other one clamped into the
  // window against rounding, so pieces that meet on a side agree on it.
  auto on_side = [&](double t, int k) {
    Vec2 x = a0 + d * t;
    x[k / 2] = (k % 2 == 0) ? lo[k / 2] : hi[k / 2];
    return Vec2(x.cwiseMax(lo).cwiseMin(hi));
  };
  const Vec2 a_in = side0 >= 0 ? on_side(t0, side0) : a0;
  const Vec2 b_in = side1 >= 0 ? on_side(t1, side1) : b;
  a = a_in;
  b = b_in;
  return true;
}

}  // namespace

bool clip_segment_to_box(Vec2& a, Vec2& b, const Box2& window) {
  // The paper's Cohen-Sutherland outcodes decide the trivial cases (segments GH and CD of Fig. 4).
  return clip_segment_to_box_coded(a, b, outcode(a, window), outcode(b, window), window);
}

bool clip_segment_to_convex(Vec2& p, Vec2& q, std::span<const Vec2> convex) {
  const size_t n = convex.size();
  if (n < 3) return false;
  // The paper's line through P(m1, n1) and Q(m2, n2): a x + b y + c = 0 with a = n2 - n1,
  // b = m1 - m2, c = m2 n1 - m1 n2. Since c = -(a m1 + b n1), o_i = a (x_i - m1) + b (y_i - n1):
  // the same value without the cancellation of adding c to two large products.
  const double a = q.y() - p.y();
  const double b = p.x() - q.x();
  auto operator_o = [&](const Vec2& x) { return a * (x.x() - p.x()) + b * (x.y() - p.y()); };
  const Vec2 pq = q - p;
  const double pq2 = pq.squaredNorm();
  if (!(pq2 > 0.0)) {
    // A point: visible iff inside the polygon (all edge cross products of one sign or zero).
    bool has_pos = false, has_neg = false;
    for (size_t i = 0; i < n; ++i) {
      const double c = cross(convex[i], convex[(i + 1) % n], p);
      has_pos |= c > 0.0;
      has_neg |= c < 0.0;
    }
    return !(has_pos && has_neg);
  }

  Vec2 hits[2];
  int count = 0;
  double o_next = operator_o(convex[0]);
  for (size_t i = 0; i < n; ++i) {
    const double o_i = o_next;
    o_next = operator_o(convex[(i + 1) % n]);
    if (o_i == 0.0) {  // steps (1)-(2): a vertex on the line is an intersection point
      hits[count++] = convex[i];
      if (count == 2) break;
    }
    if (opposite_signs(o_i, o_next)) {  // step (3): the edge P_i P_i+1 crosses the line
      const Vec2& u = convex[i];
      const Vec2& w = convex[(i + 1) % n];
      hits[count++] = u + (w - u) * (o_i / (o_i - o_next));
      if (count == 2) break;
    }
  }
  if (count == 0) return false;
  if (count == 1) hits[1] = hits[0];

  // Parameters of the two points along p -> q; keep the part inside [0, 1] (the points on the
  // extension of PQ are not real intersections, Fig. 6).
  double t0 = (hits[0] - p).dot(pq) / pq2;
  double t1 = (hits[1] - p).dot(pq) / pq2;
  if (t0 > t1) {
    std::swap(t0, t1);
    std::swap(hits[0], hits[1]);
  }
  if (t1 < 0.0 || t0 > 1.0) return false;
  const Vec2 p_in = t0 > 0.0 ? hits[0] : p;  // endpoints inside the polygon stay bit-exact
  const Vec2 q_in = t1 < 1.0 ? hits[1] : q;
  p = p_in;
  q = q_in;
  return true;
}

void clip_polygon_to_box(std::span<const Vec2> polygon, const Box2& window, std::vector<Vec2>& out,
                         std::vector<Vec2>& scratch) {
  out.clear();
  if (polygon.size() < 3) return;
  unsigned all = ~0u;
  unsigned any = 0u;
  for (const Vec2& p : polygon) {
    const unsigned c = outcode(p, window);
    all &= c;
    any |= c;
  }
  if (all != 0) return;  // every vertex beyond one side: nothing inside
  out.assign(polygon.begin(), polygon.end());
  if (any == 0) return;  // every vertex inside: nothing to clip
  // Only the sides some vertex is beyond need a pass.
  if (any & kOutLeft) {
    clip_against_side(out, 0, window.min().x(), 1.0, scratch);
    std::swap(out, scratch);
  }
  if (any & kOutRight) {
    clip_against_side(out, 0, window.max().x(), -1.0, scratch);
    std::swap(out, scratch);
  }
  if (any & kOutBelow) {
    clip_against_side(out, 1, window.min().y(), 1.0, scratch);
    std::swap(out, scratch);
  }
  if (any & kOutAbove) {
    clip_against_side(out, 1, window.max().y(), -1.0, scratch);
    std::swap(out, scratch);
  }
  if (out.size() < 3) out.clear();
}

namespace {

struct LexLess {
  bool operator()(const Vec2& a, const Vec2& b) const { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); }
};
constexpr LexLess lex_less;

// Sorts `points` lexicographically in O(n) when, read as a closed polygon, they form two monotone
// chains between the lexicographic minimum and maximum, as a convex polygon does in either
// orientation: the projected silhouette loop of a convex body arrives that way, hundreds of points
// long on a fine mesh, and the sort was most of the convex step. Returns false (points untouched)
// otherwise. The result is the sorted order, so the hull built from it is the same.
bool sort_two_chains(std::span<Vec2> points, std::vector<Vec2>& scratch) {
  const size_t n = points.size();
  if (n < 3) return false;
  size_t lo = 0, hi = 0;
  for (size_t i = 1; i < n; ++i) {
    if (lex_less(points[i], points[lo])) lo = i;
    if (lex_less(points[hi], points[i])) hi = i;
  }
  // Cyclic steps without a division per point (n is not a constant).
  auto succ = [n](size_t i) { return i + 1 == n ? 0 : i + 1; };
  auto pred = [n](size_t i) { return i == 0 ? n - 1 : i - 1; };
  for (size_t i = lo; i != hi; i = succ(i)) {
    if (lex_less(points[succ(i)], points[i])) return false;
  }
  for (size_t i = hi; i != lo; i = succ(i)) {
    if (lex_less(points[i], points[succ(i)])) return false;
  }
  // Merge the rising chain lo -> hi with the falling chain read backwards, lo -> hi.
  scratch.resize(n);
  size_t out = 0;
  size_t a = lo;
  size_t b = pred(lo);
  const size_t a_end = succ(hi);  // the rising chain includes hi
  const size_t b_end = hi;        // the falling chain, backwards, stops before hi
  bool a_done = false, b_done = b == b_end;
  while (!a_done || !b_done) {
    if (!a_done && (b_done || !lex_less(points[b], points[a]))) {
      scratch[out++] = points[a];
      a = succ(a);
      a_done = a == a_end;
    } else {
      scratch[out++] = points[b];
      b = pred(b);
      b_done = b == b_end;
    }
  }
  std::copy(scratch.begin(), scratch.begin() + static_cast<ptrdiff_t>(out), points.begin());
  return true;
}

void sort_points(std::span<Vec2> points, std::vector<Vec2>& scratch) {
  if (!sort_two_chains(points, scratch)) std::sort(points.begin(), points.end(), lex_less);
}

// Andrew's monotone chain over lexicographically sorted points.
void hull_of_sorted(std::vector<Vec2>& points, std::vector<Vec2>& hull) {
  hull.clear();
  points.erase(std::unique(points.begin(), points.end()), points.end());
  const size_t n = points.size();
  if (n < 3) {
    hull.assign(points.begin(), points.end());
    return;
  }
  hull.resize(2 * n);
  size_t k = 0;
  // Lower chain left to right, then upper chain right to left; a point that does not make a
  // strict left turn is popped, which drops collinear points as well as reflex ones.
  for (size_t i = 0; i < n; ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  for (size_t i = n - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);  // the last point repeats the first
  // Three or more nearly collinear points can survive the turn tests by an ulp and leave a "hull"
  // of zero or even negative shoelace area (fuzz_clip: (-1e-5, -1e-5), (1e-5, 0), (3e-5, 1e-5)).
  // Such a hull is a segment: keep its two extreme points, so that a hull of 3+ vertices is always
  // strictly counter-clockwise, as clip_segment_to_convex() and the convex path assume.
  if (hull.size() >= 3 && !(ring_signed_area(hull) > 0.0)) {
    const Vec2 first = points.front();
    const Vec2 last = points.back();
    hull.assign({first, last});
  }
}

}  // namespace

void convex_hull(std::vector<Vec2>& points, std::vector<Vec2>& hull) {
  sort_points(points, hull);
  hull_of_sorted(points, hull);
}

void convex_hull_of_parts(std::vector<Vec2>& points, size_t split, std::vector<Vec2>& hull,
                          std::vector<Vec2>& scratch) {
  // scratch may be hull itself: it is used up before the hull is written.
  split = std::min(split, points.size());
  const std::span<Vec2> all(points);
  sort_points(all.first(split), scratch);
  sort_points(all.subspan(split), scratch);
  scratch.resize(points.size());
  std::merge(points.begin(), points.begin() + static_cast<ptrdiff_t>(split),
             points.begin() + static_cast<ptrdiff_t>(split), points.end(), scratch.begin(), lex_less);
  points.swap(scratch);
  hull_of_sorted(points, hull);
}

namespace {

bool same_bits(const Vec2& a, const Vec2& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 2) == 0; }

// Whether the window's side k (intersect_convex_with_box's corners k -> k + 1) lies on a line that
// misses the convex polygon, whose bounding box is [poly_lo, poly_hi], by the signs that
// clip_segment_to_convex() would compute: its o_i is a (x_i - p.x) + b (y_i - p.y) with a == 0 on a
// horizontal side and b == 0 on a vertical one, so o_i is the other product exactly, and rounding
// keeps a difference's sign and a product's order. When the product at the polygon's nearest extent is
// nonzero, every o_i is nonzero and of one sign: no crossing, clip_segment_to_convex() returns false.
bool side_line_misses(int k, const Vec2& p, const Vec2& q, const Vec2& poly_lo, const Vec2& poly_hi) {
  const int axis = k % 2 == 0 ? 1 : 0;  // sides 0 and 2 are horizontal (y fixed), 1 and 3 vertical
  const double coefficient = axis == 1 ? p.x() - q.x() : q.y() - p.y();
  const double at = p[axis];
  if (poly_lo[axis] > at) return coefficient * (poly_lo[axis] - at) != 0.0;
  if (poly_hi[axis] < at) return coefficient * (poly_hi[axis] - at) != 0.0;
  return false;
}

}  // namespace

void intersect_convex_with_box(std::span<const Vec2> convex, const Box2& window, std::vector<Vec2>& candidates,
                               std::vector<Vec2>& out) {
  candidates.clear();
  out.clear();
  const size_t n = convex.size();
  if (n < 3) return;
  // Steps 6.3 / 6.4, polygon side: visible parts of the polygon's edges. A vertex inside the window
  // ends one visible part and starts the next, unchanged (bit for bit) by both clips: it is kept
  // once, as the hull would keep it once.
  Vec2 poly_lo = convex[0];
  Vec2 poly_hi = convex[0];
  const unsigned first_code = outcode(convex[0], window);
  unsigned code_a = first_code;
  for (size_t i = 0; i < n; ++i) {
    Vec2 a = convex[i];
    Vec2 b = convex[i + 1 == n ? 0 : i + 1];
    const unsigned code_b = i + 1 == n ? first_code : outcode(b, window);
    poly_lo = poly_lo.cwiseMin(a);
    poly_hi = poly_hi.cwiseMax(a);
    const bool visible = clip_segment_to_box_coded(a, b, code_a, code_b, window);
    code_a = code_b;
    if (visible) {
      if (candidates.empty() || !same_bits(candidates.back(), a)) candidates.push_back(a);
      candidates.push_back(b);
    }
  }
  if (candidates.size() > 1 && same_bits(candidates.back(), candidates.front())) candidates.pop_back();
  const size_t polygon_side = candidates.size();
  // Steps 6.3 / 6.4, window side: visible parts of the window's edges inside the polygon; a side
  // whose line misses the polygon (side_line_misses) has none.
  const Vec2 lo = window.min();
  const Vec2 hi = window.max();
  const bool has_area = hi.x() > lo.x() && hi.y() > lo.y();
  const Vec2 corners[4] = {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};
  for (int k = 0; k < 4; ++k) {
    Vec2 p = corners[k];
    Vec2 q = corners[(k + 1) % 4];
    if (has_area && side_line_misses(k, p, q, poly_lo, poly_hi)) continue;
    if (clip_segment_to_convex(p, q, convex)) {
      candidates.push_back(p);
      candidates.push_back(q);
    }
  }
  // Step 6.5: order the vertices (the hull sorts them and drops duplicates found by both sides).
  // Each side's candidates run around the boundary of the intersection in order, so the hull
  // merges the two instead of sorting (out doubles as the scratch: it is written last).
  convex_hull_of_parts(candidates, polygon_side, out, out);
  if (out.size() < 3) out.clear();
}

double ring_signed_area(std::span<const Vec2> ring) {
  const size_t n = ring.size();
  if (n < 3) return 0.0;
  // Shoelace about the first vertex, as signed_area() (umbra/model/geometry.hpp): small products
  // for far-off rings.
  const Vec2& o = ring[0];
  double twice = 0.0;
  for (size_t i = 1; i + 1 < n; ++i) twice += cross(o, ring[i], ring[i + 1]);
  return 0.5 * twice;
}

}  // namespace umbra
