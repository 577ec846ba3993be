#include "umbra/model/receiver.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace umbra {

namespace {

struct Group {
  Vec3 normal;
  std::vector<Triangle3> triangles;
  std::vector<int> faces;  // the triangles' indices in the part's mesh
  double area = 0.0;
};

Triangle3 reversed(const Triangle3& t) { return {t[0], t[2], t[1]}; }

}  // namespace

std::vector<Receiver> make_receivers(const Spacecraft& spacecraft, int max_groups_per_part,
                                     std::vector<std::string>* skipped) {
  std::vector<Receiver> all;
  static const char* axis_names[3][2] = {{"+x", "-x"}, {"+y", "-y"}, {"+z", "-z"}};
  for (size_t p = 0; p < spacecraft.parts.size(); ++p) {
    const BodyPart& part = spacecraft.parts[p];
    const TriangleMesh& mesh = part.mesh;
    std::vector<Group> groups;
    bool too_many = false;
    const auto& normals = mesh.face_normals();
    for (size_t f = 0; f < normals.size(); ++f) {
      auto it = std::find_if(groups.begin(), groups.end(),
                             [&](const Group& g) { return (g.normal - normals[f]).norm() < 1e-6; });
      if (it == groups.end()) {
        if (static_cast<int>(groups.size()) >= max_groups_per_part) {
          too_many = true;
          break;
        }
        groups.push_back(Group{normals[f], {}, {}, 0.0});
        it = groups.end() - 1;
      }
      const auto& face = mesh.faces()[f];
      it->triangles.push_back({mesh.vertices()[face[0]], mesh.vertices()[face[1]], mesh.vertices()[face[2]]});
      it->faces.push_back(static_cast<int>(f));
      it->area += mesh.face_areas()[f];
    }
    if (too_many) {
      if (skipped) skipped->push_back(part.label);
      continue;
    }
    int other = 0;
    for (Group& g : groups) {
      std::string suffix;
      for (int a = 0; a < 3; ++a) {
        if (std::fabs(std::fabs(g.normal[a]) - 1.0) < 1e-9) suffix = axis_names[a][g.normal[a] > 0 ? 0 : 1];
      }
      if (suffix.empty())
        suffix =
            std::string("n").append(std::to_string(other++));  // not "n" + string: GCC 12 -Wrestrict false positive
      Receiver r;
      r.name = part.label + ":" + suffix;
      r.kind = ReceiverKind::body_face;
      r.index = static_cast<int>(p);
      r.normal = g.normal;
      r.faces = std::move(g.faces);
      r.area_m2 = g.area;
      r.optical = part.optical;
      if (part.two_sided) {
        Receiver back = r;
        back.name += ":back";
        back.normal = -g.normal;
        back.triangles.reserve(g.triangles.size());
        for (const Triangle3& t : g.triangles) back.triangles.push_back(reversed(t));
        r.triangles = std::move(g.triangles);
        r.opposite = static_cast<int>(all.size()) + 1;
        back.opposite = static_cast<int>(all.size());
        all.push_back(std::move(r));
        all.push_back(std::move(back));
      } else {
        r.triangles = std::move(g.triangles);
        all.push_back(std::move(r));
      }
    }
  }
  for (size_t k = 0; k < spacecraft.panels.size(); ++k) {
    const Panel& panel = spacecraft.panels[k];
    for (int side = 0; side < 2; ++side) {
      Receiver r;
      r.name = panel.name + (side == 0 ? ":front" : ":back");
      r.kind = side == 0 ? ReceiverKind::panel_front : ReceiverKind::panel_back;
      r.index = static_cast<int>(k);
      r.normal = side == 0 ? panel.normal() : Vec3(-panel.normal());
      r.area_m2 = panel.area_m2();
      r.optical = side == 0 ? panel.optical : panel.optical_back;
      r.opposite = static_cast<int>(all.size()) + (side == 0 ? 1 : -1);
      all.push_back(std::move(r));
    }
  }
  return all;
}

void receiver_geometry(const Receiver& receiver, const std::vector<Panel>& posed_panels, Vec3& normal,
                       std::vector<Triangle3>& triangles) {
  triangles.clear();
  if (receiver.kind == ReceiverKind::body_face) {
    normal = receiver.normal;
    triangles.insert(triangles.end(), receiver.triangles.begin(), receiver.triangles.end());
    return;
  }
  const Panel& panel = posed_panels[static_cast<size_t>(receiver.index)];
  const std::array<Vec3, 4> c = panel.corners();  // counter-clockwise seen from the front
  if (receiver.kind == ReceiverKind::panel_front) {
    normal = panel.normal();
    triangles.push_back({c[0], c[1], c[2]});
    triangles.push_back({c[0], c[2], c[3]});
  } else {
    normal = -panel.normal();
    triangles.push_back({c[0], c[2], c[1]});
    triangles.push_back({c[0], c[3], c[2]});
  }
}

Vec3 triangles_centroid(std::span<const Triangle3> triangles) {
  Vec3 moment = Vec3::Zero();
  double area = 0.0;
  for (const Triangle3& t : triangles) {
    const double a = 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).norm();
    moment += a * (t[0] + t[1] + t[2]) / 3.0;
    area += a;
  }
  return area > 0.0 ? Vec3(moment / area) : Vec3::Zero();
}

int triangle_subdivisions(double area_m2, double samples_per_m2) {
  constexpr int kMaxSubdivisions = 4096;
  const double want = area_m2 * samples_per_m2;
  if (!(want > 1.0)) return 1;
  const double n = std::ceil(std::sqrt(want));
  return n >= kMaxSubdivisions ? kMaxSubdivisions : static_cast<int>(n);
}

void triangle_samples(const Triangle3& tri, int n, std::vector<Vec3>& out) {
  const Vec3 e1 = (tri[1] - tri[0]) / n;
  const Vec3 e2 = (tri[2] - tri[0]) / n;
  out.reserve(out.size() + static_cast<size_t>(n) * static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i + j < n; ++i) {
      out.push_back(tri[0] + (i + 1.0 / 3.0) * e1 + (j + 1.0 / 3.0) * e2);  // sub-triangle pointing like tri
      if (i + j + 2 <= n) out.push_back(tri[0] + (i + 2.0 / 3.0) * e1 + (j + 2.0 / 3.0) * e2);  // the inverted one
    }
  }
}

double triangle_sample_area_bound(const Triangle3& tri, int n, std::span<const std::array<Vec3, 2>> boundary) {
  const Vec3 ab = tri[1] - tri[0];
  const Vec3 ac = tri[2] - tri[0];
  const Vec3 cross = ab.cross(ac);
  const double twice_area = cross.norm();
  if (!(twice_area > 0.0) || boundary.empty()) return 0.0;
  const Vec3 normal = cross / twice_area;
  const Vec3 x = ab.normalized();
  const Vec3 y = normal.cross(x);
  const auto to2 = [&](const Vec3& p) { return Vec2((p - tri[0]).dot(x), (p - tri[0]).dot(y)); };
  const std::array<Vec2, 3> v = {Vec2(0.0, 0.0), to2(tri[1]), to2(tri[2])};  // counter-clockwise
  const double size = std::max({ab.norm(), ac.norm(), (tri[2] - tri[1]).norm()});
  const double plane_tol = 1e-6 * size;
  // Each side's inward unit normal and the spacing of its family of lines (height / n).
  std::array<Vec2, 3> inward;
  std::array<double, 3> spacing;
  for (int s = 0; s < 3; ++s) {
    const Vec2 d = v[(s + 1) % 3] - v[s];
    inward[s] = Vec2(-d.y(), d.x()).normalized();
    spacing[s] = twice_area / d.norm() / n;
  }
  double visited = 0.0;
  for (const auto& seg : boundary) {
    if (std::fabs((seg[0] - tri[0]).dot(normal)) > plane_tol || std::fabs((seg[1] - tri[0]).dot(normal)) > plane_tol)
      continue;  // another plane of the receiver
    // Cyrus-Beck: the part of the segment inside the triangle.
    const Vec2 p0 = to2(seg[0]);
    const Vec2 d = to2(seg[1]) - p0;
    double t0 = 0.0;
    double t1 = 1.0;
    for (int s = 0; s < 3 && t0 <= t1; ++s) {
      const double num = (p0 - v[s]).dot(inward[s]);  // >= 0 inside
      const double den = d.dot(inward[s]);
      if (den == 0.0) {
        if (num < 0.0) t1 = -1.0;
      } else if (den > 0.0) {
        t0 = std::max(t0, -num / den);
      } else {
        t1 = std::min(t1, -num / den);
      }
    }
    if (!(t0 <= t1)) continue;
    const Vec2 extent = d * (t1 - t0);
    double crossings = 0.0;
    for (int s = 0; s < 3; ++s) crossings += std::fabs(extent.dot(inward[s])) / spacing[s] + 1.0;
    visited += crossings + 1.0;
  }
  const double sub_area = 0.5 * twice_area / (static_cast<double>(n) * n);
  return std::min(0.5 * twice_area, visited * sub_area);
}

}  // namespace umbra
