#pragma once
// The panels and scenes the solver tests share, so that "the floor panel" or "the bus and its
// wing" is one definition and a test's geometry can be read off its name.

#include "umbra/model/illumination.hpp"
#include "umbra/model/spacecraft.hpp"

#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace umbra::test {

/// The floor: 2 m x 2 m in the plane z = 0 from the origin, u = +x, v = +y, lit normal +z, so a
/// point's panel coordinates (s, t) are its body (x, y). A point p casts its shadow along the Sun
/// direction d onto it at p - (p_z / d_z) d.
inline Panel floor_panel(int cells_u, int cells_v) {
  return Panel::from_corner("floor", Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), 2.0, 2.0, cells_u, cells_v);
}

/// The default scenario's +y wing: 2 m x 1 m in the plane x = 0 from (0, 0.55, -0.5), u = +y,
/// v = +z, lit normal +x (bench/bench_scenes.cpp times the same panel).
inline Panel wing_py(int cells_u, int cells_v) {
  return Panel::from_corner("wing_py", Vec3(0.0, 0.55, -0.5), Vec3::UnitY(), Vec3::UnitZ(), 2.0, 1.0, cells_u, cells_v);
}

/// The toward-the-Sun direction of the default scenario, unit: oblique to wing_py, it puts the
/// root of the wing in the bus's shadow.
inline Vec3 default_sun() { return Vec3(0.6, -0.7, 0.2).normalized(); }

/// Body parts labelled part0, part1, ... (as the scenario labels unnamed ones) and the panels.
inline Spacecraft make_spacecraft(std::vector<TriangleMesh> parts, std::vector<Panel> panels) {
  Spacecraft craft;
  for (size_t k = 0; k < parts.size(); ++k) craft.parts.push_back({"part" + std::to_string(k), std::move(parts[k])});
  craft.panels = std::move(panels);
  return craft;
}

/// The default scenario's bus (a 1 x 1 x 1.5 m box at the origin, 12 triangles) with wing_py
/// beside it in cells x cells.
inline Spacecraft bus_and_wing(int cells) {
  return make_spacecraft({TriangleMesh::box(Vec3(1.0, 1.0, 1.5))}, {wing_py(cells, cells)});
}

/// A step with only the Sun set: toward `sun` (normalised here), full disk, point Sun, panels in
/// their scenario pose.
inline BodyFrameState sun_toward(const Vec3& sun) {
  BodyFrameState state;
  state.sun_body = sun.normalized();
  return state;
}

/// A flat quad with corners a, b, c, d in order, as two triangles: an open mesh.
inline TriangleMesh quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return TriangleMesh::from_triangles({a, b, c, d}, {{0, 1, 2}, {0, 2, 3}});
}

// Closed, consistently wound mesh of a set of cubes of edge h (a polycube), outward winding: a face
// of a cube is emitted when the neighbouring cube is absent. Grid vertices are exact, so faces of
// neighbouring cubes share vertices bit for bit and weld.
inline TriangleMesh polycube(const std::vector<std::array<int, 3>>& cells, double h, const Vec3& origin) {
  std::map<std::array<int, 3>, bool> filled;
  for (const auto& c : cells) filled[c] = true;
  std::vector<Vec3> v;
  std::vector<TriangleMesh::Face> f;
  for (const auto& c : cells) {
    for (int axis = 0; axis < 3; ++axis) {
      for (int side : {0, 1}) {
        std::array<int, 3> nb = c;
        nb[axis] += side ? 1 : -1;
        if (filled.count(nb)) continue;
        const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
        std::array<Vec3, 4> q;
        for (int k = 0; k < 4; ++k) {
          std::array<int, 3> g = c;
          g[axis] += side;
          g[a1] += (k == 1 || k == 2);
          g[a2] += (k >= 2);
          q[k] = origin + h * Vec3(g[0], g[1], g[2]);
        }
        // (a1, a2) order is right-handed about +axis; reverse for the -axis side.
        const int base = static_cast<int>(v.size());
        for (const Vec3& p : q) v.push_back(p);
        if (side) {
          f.push_back({base, base + 1, base + 2});
          f.push_back({base, base + 2, base + 3});
        } else {
          f.push_back({base, base + 2, base + 1});
          f.push_back({base, base + 3, base + 2});
        }
      }
    }
  }
  return TriangleMesh::from_triangles(v, f);
}

}  // namespace umbra::test
