#include "umbra/model/spacecraft.hpp"

#include <cmath>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace umbra {

Panel Panel::from_corner(std::string name, const Vec3& corner, const Vec3& u, const Vec3& v, double length_m,
                         double width_m, int cells_u, int cells_v) {
  constexpr double kTol = 1e-9;
  const auto fail = [&](const char* what) {
    std::ostringstream os;
    os << "Panel::from_corner(" << name << "): " << what;
    throw std::invalid_argument(os.str());
  };
  if (!corner.allFinite()) fail("the corner must be finite");
  if (!(std::abs(u.norm() - 1.0) <= kTol)) fail("u must be a unit vector");
  if (!(std::abs(v.norm() - 1.0) <= kTol)) fail("v must be a unit vector");
  if (!(std::abs(u.dot(v)) <= kTol)) fail("u and v must be orthogonal");
  if (!(length_m > 0 && std::isfinite(length_m)) || !(width_m > 0 && std::isfinite(width_m))) {
    fail("length and width must be positive and finite");
  }
  if (cells_u < 1 || cells_v < 1) fail("there must be at least one cell along u and along v");
  Panel p;
  p.name = std::move(name);
  p.origin_m = corner;
  p.u = u;
  p.v = v;
  p.length_m = length_m;
  p.width_m = width_m;
  p.cells_u = cells_u;
  p.cells_v = cells_v;
  return p;
}

std::array<Vec3, 4> Panel::corners() const {
  return {point(0, 0), point(length_m, 0), point(length_m, width_m), point(0, width_m)};
}

Panel Panel::transformed(const Eigen::Isometry3d& pose) const {
  Panel p = *this;
  p.origin_m = pose * origin_m;
  p.u = pose.linear() * u;
  p.v = pose.linear() * v;
  return p;
}

TriangleMesh Spacecraft::merged_body() const {
  // Gathered first and built once: append() per part would rebuild the adjacency every time.
  std::vector<Vec3> vertices;
  std::vector<TriangleMesh::Face> faces;
  for (const BodyPart& part : parts) {
    const int offset = static_cast<int>(vertices.size());
    vertices.insert(vertices.end(), part.mesh.vertices().begin(), part.mesh.vertices().end());
    for (TriangleMesh::Face f : part.mesh.faces()) {
      for (int& i : f) i += offset;
      faces.push_back(f);
    }
  }
  return TriangleMesh::from_triangles(std::move(vertices), faces);
}

Eigen::AlignedBox3d Spacecraft::bounds() const {
  Eigen::AlignedBox3d box;
  for (const BodyPart& part : parts) box.extend(part.mesh.bounds());
  for (const Panel& panel : panels) {
    for (const Vec3& c : panel.corners()) box.extend(c);
  }
  return box;
}

std::ostream& operator<<(std::ostream& os, const Panel& p) {
  return os << "Panel{" << p.name << ", origin=(" << p.origin_m.transpose() << "), u=(" << p.u.transpose() << "), v=("
            << p.v.transpose() << "), " << p.length_m << " x " << p.width_m << " m, cells " << p.cells_u << " x "
            << p.cells_v << "}";
}

}  // namespace umbra
