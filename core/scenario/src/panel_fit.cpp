#include "internal/panel_fit.hpp"

#include "umbra/model/error.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace umbra::internal {

namespace {

double cross2(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Andrew's monotone chain; counter-clockwise, no repeated end point.
std::vector<Vec2> convex_hull(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(),
            [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<Vec2> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross2(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross2(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

}  // namespace

PanelFit fit_panel_rectangle(const TriangleMesh& mesh) {
  UMBRA_CHECK(!mesh.empty());
  // Only vertices that some face uses.
  std::vector<char> used(mesh.vertices().size(), 0);
  for (const auto& f : mesh.faces())
    for (int k : f) used[static_cast<size_t>(k)] = 1;
  std::vector<Vec3> pts;
  for (size_t i = 0; i < used.size(); ++i)
    if (used[i]) pts.push_back(mesh.vertices()[i]);
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : pts) c += p;
  c /= static_cast<double>(pts.size());
  Mat3 cov = Mat3::Zero();
  for (const Vec3& p : pts) cov += (p - c) * (p - c).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(cov);  // eigenvalues ascending
  Vec3 n = eig.eigenvectors().col(0).normalized();
  Vec3 e1 = eig.eigenvectors().col(2).normalized();

  PanelFit fit;
  Vec3 weighted = Vec3::Zero();
  double total_area = 0;
  for (size_t f = 0; f < mesh.faces().size(); ++f) {
    weighted += mesh.face_areas()[f] * mesh.face_normals()[f];
    total_area += mesh.face_areas()[f];
  }
  // The winding says which side is lit; when the normals cancel (a closed slab, a two-sided
  // quad) there is no answer in the data, so take the normal's largest component positive.
  if (std::fabs(weighted.dot(n)) > 1e-3 * total_area) {
    if (weighted.dot(n) < 0) n = -n;
  } else {
    fit.winding_decides = false;
    Eigen::Index i = 0;
    n.cwiseAbs().maxCoeff(&i);
    if (n[i] < 0) n = -n;
  }
  e1 = (e1 - n * n.dot(e1)).normalized();
  const Vec3 e2 = n.cross(e1);

  std::vector<Vec2> flat;
  flat.reserve(pts.size());
  for (const Vec3& p : pts) {
    flat.emplace_back((p - c).dot(e1), (p - c).dot(e2));
    fit.planarity_m = std::max(fit.planarity_m, std::fabs((p - c).dot(n)));
  }
  const std::vector<Vec2> hull = convex_hull(flat);
  // Minimum-area enclosing rectangle: try each hull edge direction.
  double best_area = 1e300;
  Vec2 best_dir(1, 0);
  for (size_t i = 0; i < hull.size(); ++i) {
    const Vec2 d = hull[(i + 1) % hull.size()] - hull[i];
    if (d.norm() == 0) continue;
    const Vec2 u = d.normalized(), w(-u.y(), u.x());
    double s0 = 1e300, s1 = -1e300, t0 = 1e300, t1 = -1e300;
    for (const Vec2& p : hull) {
      s0 = std::min(s0, p.dot(u)), s1 = std::max(s1, p.dot(u));
      t0 = std::min(t0, p.dot(w)), t1 = std::max(t1, p.dot(w));
    }
    const double area = (s1 - s0) * (t1 - t0);
    if (area < best_area) {
      best_area = area;
      best_dir = u;
    }
  }
  Vec2 du = best_dir, dv(-best_dir.y(), best_dir.x());
  const auto extent = [&](const Vec2& d, double& lo, double& hi) {
    lo = 1e300, hi = -1e300;
    for (const Vec2& p : flat) lo = std::min(lo, p.dot(d)), hi = std::max(hi, p.dot(d));
  };
  double s0, s1, t0, t1;
  extent(du, s0, s1);
  extent(dv, t0, t1);
  if (t1 - t0 > s1 - s0) {  // u along the longer side, keeping u x v = n
    const Vec2 old_u = du;
    du = dv;
    dv = -old_u;
    extent(du, s0, s1);
    extent(dv, t0, t1);
  }
  Panel& p = fit.panel;
  p.u = (du.x() * e1 + du.y() * e2).normalized();
  p.v = n.cross(p.u).normalized();
  p.origin_m = c + s0 * p.u + t0 * p.v;
  p.length_m = s1 - s0;
  p.width_m = t1 - t0;
  p.cells_u = p.cells_v = 1;

  double projected = 0;
  for (size_t f = 0; f < mesh.faces().size(); ++f)
    projected += mesh.face_areas()[f] * std::fabs(mesh.face_normals()[f].dot(n));
  const double rect = p.length_m * p.width_m;
  fit.fill_ratio = rect > 0 ? projected / rect : 0.0;
  const double diagonal = std::hypot(p.length_m, p.width_m);
  fit.planar = fit.planarity_m <= kPanelPlanarityTolerance * diagonal;
  fit.rectangular = std::fabs(fit.fill_ratio - 1.0) <= kPanelFillTolerance;
  return fit;
}

}  // namespace umbra::internal
