#include "umbra/projection/shadow_region.hpp"

#include "internal/clip.hpp"

#include <algorithm>
#include <cmath>
#include <ostream>

namespace umbra {

namespace {

// Ring vertices on the panel's border come from clipping and carry rounding of the window
// coordinates (exact for the convex path, one Clipper grid step of 2^-40 of the panel's size for the
// union path); 1e-9 of the panel's size is far above both and far below any real shadow feature.
constexpr double kBorderTolRel = 1e-9;

}  // namespace

void ShadowRegion::clear() {
  points.clear();
  ring_offsets.clear();
}

void ShadowRegion::add_ring(std::span<const Vec2> ring) {
  if (ring.size() < 3) return;
  if (ring_offsets.empty()) ring_offsets.push_back(0);
  points.insert(points.end(), ring.begin(), ring.end());
  ring_offsets.push_back(static_cast<int>(points.size()));
}

double ShadowRegion::area_m2() const {
  double area = 0.0;
  for (int k = 0; k < ring_count(); ++k) area += ring_signed_area(ring(k));
  return area;
}

std::vector<Polygon2> ShadowRegion::polygons() const {
  std::vector<Polygon2> out;
  for (int k = 0; k < ring_count(); ++k) {
    const auto r = ring(k);
    out.emplace_back(r.begin(), r.end());
  }
  return out;
}

std::vector<std::array<Vec2, 2>> ShadowRegion::boundary_segments(const Panel& panel) const {
  const double tol = kBorderTolRel * std::max(panel.length_m, panel.width_m);
  const double sides[2][2] = {{0.0, panel.length_m}, {0.0, panel.width_m}};
  auto on_border = [&](const Vec2& a, const Vec2& b) {
    for (int axis = 0; axis < 2; ++axis) {
      for (double side : sides[axis]) {
        if (std::abs(a[axis] - side) <= tol && std::abs(b[axis] - side) <= tol) return true;
      }
    }
    return false;
  };
  std::vector<std::array<Vec2, 2>> segments;
  for (int k = 0; k < ring_count(); ++k) {
    const auto r = ring(k);
    for (size_t i = 0; i < r.size(); ++i) {
      const Vec2& a = r[i];
      const Vec2& b = r[(i + 1) % r.size()];
      if (!on_border(a, b)) segments.push_back({a, b});
    }
  }
  return segments;
}

std::ostream& operator<<(std::ostream& os, const ShadowRegion& region) {
  os << "ShadowRegion{area=" << region.area_m2() << " m^2, " << region.ring_count() << " rings";
  for (int k = 0; k < region.ring_count(); ++k) {
    const auto r = region.ring(k);
    os << (k ? "; " : ": ") << "[";
    for (size_t i = 0; i < r.size(); ++i) os << (i ? ", " : "") << "(" << r[i].x() << ", " << r[i].y() << ")";
    os << "]";
  }
  return os << "}";
}

}  // namespace umbra
