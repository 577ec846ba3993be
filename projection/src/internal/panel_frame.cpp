#include "internal/panel_frame.hpp"

#include <array>

namespace umbra {
namespace {

constexpr unsigned kOutAll = kOutAbove | kOutBelow | kOutRight | kOutLeft;

// A box in the panel's local frame: its corners and which lie above the plane (bit c: corner c).
struct LocalBox {
  std::array<Vec3, 8> corner;
  unsigned above = 0;

  LocalBox(const PanelFrame& frame, const Vec3& lo, const Vec3& hi) {
    for (unsigned c = 0; c < 8; ++c) {
      const Vec3 p((c & 1u) ? hi.x() : lo.x(), (c & 2u) ? hi.y() : lo.y(), (c & 4u) ? hi.z() : lo.z());
      corner[c] = frame.local(p);
      if (corner[c].z() > frame.eps) above |= 1u << c;
    }
  }

  // Calls f(projected point) for each point where the plane crosses one of the box's 12 edges
  // (corners c and c | bit, one coordinate apart), until f returns false.
  template <class F>
  void for_each_crossing(const PanelFrame& frame, F&& f) const {
    for (unsigned c = 0; c < 8; ++c) {
      for (unsigned bit = 1; bit < 8; bit <<= 1) {
        if ((c & bit) != 0) continue;
        const unsigned d = c | bit;
        if (((above >> c) & 1u) == ((above >> d) & 1u)) continue;
        const Vec3& a = corner[c];
        const Vec3& b = corner[d];
        Vec3 x = a + (b - a) * ((a.z() - frame.eps) / (a.z() - b.z()));
        x.z() = frame.eps;
        if (!f(frame.project(x))) return;
      }
    }
  }
};

Box2 grown(const Box2& window, double margin) {
  return {window.min() - Vec2::Constant(margin), window.max() + Vec2::Constant(margin)};
}

}  // namespace

unsigned box_shadow_outcode(const PanelFrame& frame, const Vec3& lo, const Vec3& hi, double margin) {
  const Box2 window = grown(frame.window, margin);
  const LocalBox box(frame, lo, hi);
  if (box.above == 0) return kOutAll;
  unsigned code = kOutAll;
  for (unsigned c = 0; c < 8 && code != 0; ++c) {
    if ((box.above >> c) & 1u) code &= outcode(frame.project(box.corner[c]), window);
  }
  if (code == 0 || box.above == 0xffu) return code;
  box.for_each_crossing(frame, [&](const Vec2& p) { return (code &= outcode(p, window)) != 0; });
  return code;
}

Box2 box_shadow_bounds(const PanelFrame& frame, const Vec3& lo, const Vec3& hi) {
  const LocalBox box(frame, lo, hi);
  Box2 bounds;  // empty
  for (unsigned c = 0; c < 8; ++c) {
    if ((box.above >> c) & 1u) bounds.extend(frame.project(box.corner[c]));
  }
  if (box.above != 0 && box.above != 0xffu) {
    box.for_each_crossing(frame, [&](const Vec2& p) {
      bounds.extend(p);
      return true;
    });
  }
  return bounds;
}

unsigned outer_side(const PanelFrame& frame, const Box2& shadow) {
  if (shadow.isEmpty()) return 0;
  const Box2& w = frame.window;
  const double height = shadow.sizes().y();
  const double width = shadow.sizes().x();
  const std::array<std::pair<unsigned, double>, 4> beyond = {{
      {kOutLeft, (w.min().x() - shadow.min().x()) * height},
      {kOutRight, (shadow.max().x() - w.max().x()) * height},
      {kOutBelow, (w.min().y() - shadow.min().y()) * width},
      {kOutAbove, (shadow.max().y() - w.max().y()) * width},
  }};
  unsigned side = 0;
  double most = 0.0;
  for (const auto& [bit, area] : beyond) {
    if (area > most) {
      most = area;
      side = bit;
    }
  }
  return side;
}

}  // namespace umbra
