#include "internal/receiver_plane.hpp"

#include "internal/clip.hpp"
#include "internal/polygon_union.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace umbra {

namespace {

// As ShadowRegion::boundary_segments: ring vertices on the outline carry Clipper's grid rounding
// (2^-41 of the rectangle's size); 1e-9 of it is far above that and far below any real shadow.
constexpr double kOutlineTolRel = 1e-9;

struct HeightRange {
  double lo = 0.0;
  double hi = 0.0;
  int triangle = 0;
};

// Unit u in the plane along the first triangle's shortest edge: a rectangle split into two right
// triangles (a box face) then gets its own sides as axes, not its diagonal, and its bounding
// rectangle is the face itself.
Vec3 in_plane_axis(const Vec3& n, const Triangle3& t) {
  Vec3 best = Vec3::Zero();
  for (int i = 0; i < 3; ++i) {
    Vec3 e = t[(i + 1) % 3] - t[i];
    e -= e.dot(n) * n;
    if (e.squaredNorm() > 0.0 && (best.squaredNorm() == 0.0 || e.squaredNorm() < best.squaredNorm())) best = e;
  }
  if (best.squaredNorm() > 0.0) return best.normalized();
  int axis = 0;  // unreachable for a triangle with area; any axis across n will do
  n.cwiseAbs().minCoeff(&axis);
  return n.cross(Vec3::Unit(axis)).normalized();
}

double triangle_area(const Triangle3& t) { return 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).norm(); }

// The plane of triangles `members` at height `offset` along n, framed and with its outline.
bool make_plane(const Vec3& n, std::span<const Triangle3> triangles, std::span<const int> members, double offset,
                ReceiverPlane& plane) {
  const Vec3 u = in_plane_axis(n, triangles[members.front()]);
  const Vec3 v = n.cross(u);
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity());
  Vec2 hi = -lo;
  for (int i : members) {
    for (const Vec3& x : triangles[i]) {
      const Vec2 p(x.dot(u), x.dot(v));
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const Vec2 size = hi - lo;
  if (!(size.x() > 0.0 && size.y() > 0.0)) return false;
  plane.rect.origin_m = offset * n + lo.x() * u + lo.y() * v;
  plane.rect.u = u;
  plane.rect.v = v;
  plane.rect.length_m = size.x();
  plane.rect.width_m = size.y();
  plane.area.clear();
  for (int i : members) {
    std::array<Vec2, 3> ring;
    for (int c = 0; c < 3; ++c) ring[c] = plane.rect.coordinates(triangles[i][c]);
    const double a = ring_signed_area(ring);
    if (a == 0.0) continue;
    if (a < 0.0) std::swap(ring[1], ring[2]);  // wound against the normal: the surface all the same
    plane.area.add_ring(ring);
  }
  if (plane.area.empty()) return false;
  // The outline once, from the union of the triangles: interior edges (a box face's diagonal) vanish.
  PolygonUnion outline_union;
  outline_union.reset(Box2(Vec2::Zero(), size));
  for (int r = 0; r < plane.area.ring_count(); ++r) outline_union.add(plane.area.ring(r));
  outline_union.compute(plane.surface);
  plane.outline.clear();
  for (int r = 0; r < plane.surface.ring_count(); ++r) {
    const auto ring = plane.surface.ring(r);
    for (size_t i = 0; i < ring.size(); ++i) plane.outline.push_back({ring[i], ring[(i + 1) % ring.size()]});
  }
  return true;
}

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

bool along_outline(const Vec2& a, const Vec2& b, const ReceiverPlane& plane, double tol) {
  for (const auto& e : plane.outline) {
    if (distance_to_segment(a, e[0], e[1]) <= tol && distance_to_segment(b, e[0], e[1]) <= tol) return true;
  }
  return false;
}

}  // namespace

std::vector<ReceiverPlane> receiver_planes(const Vec3& normal, std::span<const Triangle3> triangles, double tol) {
  std::vector<HeightRange> ranges;
  for (size_t i = 0; i < triangles.size(); ++i) {
    if (!(triangle_area(triangles[i]) > 0.0)) continue;
    HeightRange r{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                  static_cast<int>(i)};
    for (const Vec3& x : triangles[i]) {
      r.lo = std::min(r.lo, x.dot(normal));
      r.hi = std::max(r.hi, x.dot(normal));
    }
    ranges.push_back(r);
  }
  std::sort(ranges.begin(), ranges.end(), [](const HeightRange& a, const HeightRange& b) { return a.lo < b.lo; });
  std::vector<ReceiverPlane> planes;
  std::vector<int> members;
  for (size_t i = 0; i < ranges.size();) {
    // A run of overlapping height ranges is one plane (faces of a group agree in normal to 1e-6 only,
    // so "coplanar" is a band, not an equality).
    double top = ranges[i].hi;
    members.clear();
    size_t j = i;
    for (; j < ranges.size() && ranges[j].lo <= top + tol; ++j) {
      members.push_back(ranges[j].triangle);
      top = std::max(top, ranges[j].hi);
    }
    ReceiverPlane plane;
    if (make_plane(normal, triangles, members, top, plane)) planes.push_back(std::move(plane));
    i = j;
  }
  return planes;
}

void panel_side_plane(const Panel& panel, bool back, ReceiverPlane& out) {
  out.rect.origin_m = panel.origin_m;
  out.rect.u = back ? panel.v : panel.u;
  out.rect.v = back ? panel.u : panel.v;
  out.rect.length_m = back ? panel.width_m : panel.length_m;
  out.rect.width_m = back ? panel.length_m : panel.width_m;
  const double l = out.rect.length_m;
  const double w = out.rect.width_m;
  const std::array<Vec2, 4> ring = {Vec2(0.0, 0.0), Vec2(l, 0.0), Vec2(l, w), Vec2(0.0, w)};
  out.area.clear();
  out.area.add_ring(ring);
  out.surface.clear();
  out.surface.add_ring(ring);
  out.outline.resize(4);
  for (size_t i = 0; i < 4; ++i) out.outline[i] = {ring[i], ring[(i + 1) % 4]};
}

RingMoments ring_moments(const ShadowRegion& rings) {
  RingMoments m;
  for (int r = 0; r < rings.ring_count(); ++r) {
    const auto ring = rings.ring(r);
    for (size_t i = 0; i < ring.size(); ++i) {
      const Vec2& a = ring[i];
      const Vec2& b = ring[(i + 1) % ring.size()];
      const double cross = a.x() * b.y() - b.x() * a.y();
      m.area += 0.5 * cross;
      m.first += (a + b) * (cross / 6.0);
    }
  }
  return m;
}

void append_shadow_boundary(const ShadowRegion& lit, const ReceiverPlane& plane,
                            std::vector<std::array<Vec3, 2>>& out) {
  const double tol = kOutlineTolRel * std::max(plane.rect.length_m, plane.rect.width_m);
  for (int r = 0; r < lit.ring_count(); ++r) {
    const auto ring = lit.ring(r);
    for (size_t i = 0; i < ring.size(); ++i) {
      const Vec2& a = ring[i];
      const Vec2& b = ring[(i + 1) % ring.size()];
      if (!along_outline(a, b, plane, tol)) out.push_back({plane.rect.point(a.x(), a.y()), plane.rect.point(b.x(), b.y())});
    }
  }
}

}  // namespace umbra
