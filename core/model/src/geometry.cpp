#include "umbra/model/geometry.hpp"

#include <cmath>
#include <ostream>

namespace umbra {

double signed_area(const Polygon2& polygon) {
  const size_t n = polygon.size();
  if (n < 3) return 0.0;
  // Shoelace about the first vertex: subtracting it first keeps the products small, which matters
  // for panels far from the body-frame origin.
  const Vec2& o = polygon[0];
  double twice = 0.0;
  for (size_t i = 1; i + 1 < n; ++i) {
    const Vec2 a = polygon[i] - o;
    const Vec2 b = polygon[i + 1] - o;
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * twice;
}

double angle_between(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

std::ostream& operator<<(std::ostream& os, const Polygon2& polygon) {
  os << "Polygon2[";
  for (size_t i = 0; i < polygon.size(); ++i) {
    os << (i ? ", " : "") << "(" << polygon[i].x() << ", " << polygon[i].y() << ")";
  }
  return os << "]";
}

}  // namespace umbra
