#include "internal/polygon_union.hpp"

#include "umbra/model/error.hpp"

#include <polyclipping/clipper.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace umbra {

struct PolygonUnion::Impl {
  Box2 window;
  double units_per_m = 1.0;  // integer grid steps per metre
  ClipperLib::cInt max_unit = 0;
  ClipperLib::Clipper clipper;
  ClipperLib::Path path;
  ClipperLib::Paths solution;
  std::vector<Vec2> clipped, scratch, ring;
  int count = 0;
  int subtracted = 0;

  /// Clips `polygon` to the window and puts it on the grid in `path`; false when nothing is left.
  bool to_path(std::span<const Vec2> polygon) {
    clip_polygon_to_box(polygon, window, clipped, scratch);
    if (clipped.size() < 3) return false;
    path.clear();
    for (const Vec2& p : clipped) path.emplace_back(to_grid(p.x(), window.min().x()), to_grid(p.y(), window.min().y()));
    return true;
  }

  ClipperLib::cInt to_grid(double x, double lo) const {
    // Clipping leaves coordinates inside the window up to an ulp; the clamp keeps them on the grid.
    const auto q = static_cast<ClipperLib::cInt>(std::llround((x - lo) * units_per_m));
    return std::clamp<ClipperLib::cInt>(q, 0, max_unit);
  }
};

PolygonUnion::PolygonUnion() : impl_(std::make_unique<Impl>()) {}
PolygonUnion::~PolygonUnion() = default;
PolygonUnion::PolygonUnion(PolygonUnion&&) noexcept = default;
PolygonUnion& PolygonUnion::operator=(PolygonUnion&&) noexcept = default;

void PolygonUnion::reset(const Box2& window) {
  Impl& m = *impl_;
  const double extent = window.sizes().maxCoeff();
  UMBRA_CHECK(extent > 0.0 && window.sizes().minCoeff() >= 0.0);
  m.window = window;
  m.units_per_m = std::ldexp(1.0, kResolutionBits) / extent;
  m.max_unit = ClipperLib::cInt{1} << kResolutionBits;
  m.clipper.Clear();
  m.count = 0;
  m.subtracted = 0;
}

void PolygonUnion::add(std::span<const Vec2> polygon) {
  Impl& m = *impl_;
  if (!m.to_path(polygon)) return;
  // AddPath refuses paths that are degenerate on the grid (fewer than three distinct, non-collinear
  // points): they carry no area.
  if (m.clipper.AddPath(m.path, ClipperLib::ptSubject, true)) ++m.count;
}

void PolygonUnion::subtract(std::span<const Vec2> polygon) {
  Impl& m = *impl_;
  if (!m.to_path(polygon)) return;
  if (m.clipper.AddPath(m.path, ClipperLib::ptClip, true)) ++m.subtracted;
}

int PolygonUnion::size() const { return impl_->count; }

void PolygonUnion::compute(ShadowRegion& out) {
  Impl& m = *impl_;
  out.clear();
  if (m.count == 0) {
    if (m.subtracted > 0) m.clipper.Clear();  // nothing to take from
    m.subtracted = 0;
    return;
  }
  m.solution.clear();
  // A plain union stays a union (not a difference with nothing), so shadows without subtract() are
  // computed exactly as before it existed.
  const ClipperLib::ClipType op = m.subtracted > 0 ? ClipperLib::ctDifference : ClipperLib::ctUnion;
  const bool ok = m.clipper.Execute(op, m.solution, ClipperLib::pftPositive, ClipperLib::pftPositive);
  UMBRA_CHECK(ok);  // Clipper fails only on coordinates out of range, which the grid mapping rules out
  const double m_per_unit = 1.0 / m.units_per_m;
  for (const ClipperLib::Path& p : m.solution) {
    m.ring.clear();
    for (const ClipperLib::IntPoint& q : p) {
      m.ring.emplace_back(m.window.min().x() + static_cast<double>(q.X) * m_per_unit,
                          m.window.min().y() + static_cast<double>(q.Y) * m_per_unit);
    }
    out.add_ring(m.ring);
  }
  m.clipper.Clear();
  m.count = 0;
  m.subtracted = 0;
}

}  // namespace umbra
