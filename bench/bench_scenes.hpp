#pragma once
// The scenes every benchmark in this folder runs on, and the ray set they share, so that the raw
// Embree baselines, Umbra's solvers and the peers (CGAL, brute force) are timed on the same input.
//
// A scene is one 2 m x 1 m panel in the plane x = 0 (origin (0, 0.55, -0.5), u = +y, v = +z, lit
// normal +x: the default scenario's wing_py) beside one body at the origin, lit by the default
// scenario's oblique Sun (0.6, -0.7, 0.2), which puts the root of the wing in the body's shadow:
//   box12      the default bus, a 1 x 1 x 1.5 m box, 12 triangles (lit fraction 11/15);
//   sphereN    a UV sphere of radius 0.5 m with about N triangles (1k, 10k, 100k), closed and convex.

#include "umbra/model/illumination.hpp"
#include "umbra/model/spacecraft.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace umbra::bench {

/// The bodies of the triangle sweep, smallest first.
const std::vector<std::string>& body_names();

/// The realistic scenes: the wing hinged on the bus and tracking the Sun about its y axis, so that
/// its plane passes through the body, which is read from an OBJ file through the product's mesh
/// reader (bench_scenes.cpp):
///   cad_box12       the default bus;
///   cad_sphereN     a UV sphere of radius 0.5 m, N = 10k, 100k triangles;
///   cad_torusN      a torus (ring 0.45 m, tube 0.15 m), N = 10k, 100k triangles;
///   cad_dish25k     the bus plus an open 1 m paraboloid dish on its +x face, 25 000 triangles;
///   cad_soup200k    bus, tanks, dish and antenna boom, 200 000 triangles as an unwelded soup
///                   (every triangle its own three vertices, each copy jittered by 1e-7 m).
const std::vector<std::string>& tracking_body_names();

/// The spacecraft of a named body (see the file comment) with a cells x cells panel.
Spacecraft make_scene(const std::string& body, int cells);

/// Toward the Sun, body frame, unit: the default scenario's direction.
Vec3 bench_sun();

/// One orbit of a realistic scene's steps, as `umbra run` gives them: the Sun turned about the
/// body's y axis by 360 / steps degrees a step from bench_sun() (3.8 deg at the default 95 steps:
/// 60 s steps of a 95-minute orbit) and the wing turned with it about its hinge, so that it keeps
/// tracking and its plane keeps passing through the body. The solvers see a new Sun every step, so
/// what a step touches is not left in cache by the previous one.
std::vector<BodyFrameState> tracking_orbit(int steps = 95);

/// Every ray of a panel's step as plain floats, in the order and with the arithmetic of
/// EmbreeShadowSolver (k = 1): 4 x 4-cell tiles, tile-major, lane l of a tile at cell
/// (4 ti + l % 4, 4 tj + l / 4); lane 0's origin of each tile computed in double and rounded, the
/// other lanes at a float offset from it. Lanes past the panel's edge have valid = 0.
struct RaySet {
  int cells_u = 0;
  int cells_v = 0;
  long long tiles = 0;
  std::vector<float> org_x, org_y, org_z;  ///< 16 per tile
  std::vector<std::int32_t> valid;         ///< 16 per tile: -1 traced, 0 masked off
  float dir[3] = {0, 0, 0};
  /// The same scene's triangles, centred as the solver centres them (float, as Embree sees them).
  std::vector<float> vertices;       ///< x, y, z per vertex
  std::vector<std::uint32_t> faces;  ///< three indices per triangle
  long long ray_count() const { return static_cast<long long>(cells_u) * cells_v; }
};

/// The rays of panel 0 of `craft` toward `sun`, and the scene's centred triangles (body + panels).
RaySet make_rays(const Spacecraft& craft, const Vec3& sun);

/// Embree's answer (1 blocked, 0 lit) for the rays at the given lane indices, traced one by one in
/// a robust static scene: the reference the peers are checked against.
std::vector<std::uint8_t> embree_reference(const RaySet& rays, const std::vector<size_t>& lanes);

}  // namespace umbra::bench
