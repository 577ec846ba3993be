#include "umbra/model/spacecraft.hpp"

#include <ostream>

namespace umbra {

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
  return os << "Panel{" << p.name << ", origin=(" << p.origin_m.transpose() << "), u=(" << p.u.transpose()
            << "), v=(" << p.v.transpose() << "), " << p.length_m << " x " << p.width_m << " m, cells "
            << p.cells_u << " x " << p.cells_v << "}";
}

}  // namespace umbra
