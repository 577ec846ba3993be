#include "bench_scenes.hpp"

#include "umbra/model/error.hpp"

#include <cmath>
#include <numbers>

namespace umbra::bench {

namespace {

// EmbreeShadowSolver's constants, repeated here so that the baselines trace bit-identical rays
// (the benchmarks check that they find the same number of blocked rays as the solver).
constexpr double kOriginOffsetRel = 1e-5;
constexpr int kTileSide = 4;
constexpr int kPacketSize = 16;

Panel bench_panel(int cells) {
  return Panel::from_corner("wing", Vec3(0.0, 0.55, -0.5), Vec3::UnitY(), Vec3::UnitZ(), 2.0, 1.0, cells, cells);
}

/// Slices of a UV sphere with about `triangles` triangles: 2 s (s/2 - 1) = s^2 - 2 s.
int slices_for(int triangles) { return static_cast<int>(std::lround(1.0 + std::sqrt(1.0 + triangles))); }

}  // namespace

const std::vector<std::string>& body_names() {
  static const std::vector<std::string> names = {"box12", "sphere1k", "sphere10k", "sphere100k"};
  return names;
}

Spacecraft make_scene(const std::string& body, int cells) {
  Spacecraft craft;
  if (body == "box12") {
    craft.parts.push_back({"bus", TriangleMesh::box({1.0, 1.0, 1.5})});
  } else {
    int triangles = 0;
    if (body == "sphere1k") triangles = 1000;
    if (body == "sphere10k") triangles = 10000;
    if (body == "sphere100k") triangles = 100000;
    UMBRA_CHECK(triangles > 0);
    const int slices = slices_for(triangles);
    craft.parts.push_back({body, TriangleMesh::uv_ellipsoid(Vec3::Constant(0.5), slices, slices / 2)});
  }
  craft.panels.push_back(bench_panel(cells));
  return craft;
}

Vec3 bench_sun() { return Vec3(0.6, -0.7, 0.2).normalized(); }

RaySet make_rays(const Spacecraft& craft, const Vec3& sun) {
  const Eigen::AlignedBox3d box = craft.bounds();
  const Vec3 centre = box.center();
  const double offset = kOriginOffsetRel * box.diagonal().maxCoeff();
  const Panel& panel = craft.panels.at(0);

  RaySet rays;
  rays.cells_u = panel.cells_u;
  rays.cells_v = panel.cells_v;
  const int tiles_u = (panel.cells_u + kTileSide - 1) / kTileSide;
  const int tiles_v = (panel.cells_v + kTileSide - 1) / kTileSide;
  rays.tiles = static_cast<long long>(tiles_u) * tiles_v;
  const size_t lanes = static_cast<size_t>(rays.tiles) * kPacketSize;
  rays.org_x.resize(lanes);
  rays.org_y.resize(lanes);
  rays.org_z.resize(lanes);
  rays.valid.resize(lanes);
  const Vec3 unit_sun = sun.normalized();
  for (int d = 0; d < 3; ++d) rays.dir[d] = static_cast<float>(unit_sun[d]);

  // EmbreeShadowSolver's start_offset(): up the ray through the cell centre to the height `offset`.
  const Vec3 n = panel.normal();
  const Vec3 unit = sun.normalized();
  const double along = std::min(offset / n.dot(unit), box.diagonal().maxCoeff());
  const Vec3 origin_c = panel.origin_m - centre + (along * unit + std::max(0.0, offset - along * n.dot(unit)) * n);
  const Vec3 cell_u = panel.cell_length_m() * panel.u;
  const Vec3 cell_v = panel.cell_width_m() * panel.v;
  float lane_off[3][kPacketSize];
  for (int l = 0; l < kPacketSize; ++l) {
    const Vec3 o = (l % kTileSide) * cell_u + (l / kTileSide) * cell_v;
    for (int d = 0; d < 3; ++d) lane_off[d][l] = static_cast<float>(o[d]);
  }
  size_t out = 0;
  for (int tj = 0; tj < tiles_v; ++tj) {
    for (int ti = 0; ti < tiles_u; ++ti) {
      const int i0 = ti * kTileSide;
      const int j0 = tj * kTileSide;
      const Vec3 base = origin_c + (i0 + 0.5) * cell_u + (j0 + 0.5) * cell_v;
      const float b[3] = {static_cast<float>(base.x()), static_cast<float>(base.y()), static_cast<float>(base.z())};
      for (int l = 0; l < kPacketSize; ++l, ++out) {
        rays.org_x[out] = b[0] + lane_off[0][l];
        rays.org_y[out] = b[1] + lane_off[1][l];
        rays.org_z[out] = b[2] + lane_off[2][l];
        const bool inside = i0 + l % kTileSide < panel.cells_u && j0 + l / kTileSide < panel.cells_v;
        rays.valid[out] = inside ? -1 : 0;
      }
    }
  }

  auto add_triangles = [&](const std::vector<Vec3>& vertices, const std::vector<TriangleMesh::Face>& faces) {
    const auto first = static_cast<std::uint32_t>(rays.vertices.size() / 3);
    for (const Vec3& v : vertices) {
      for (int d = 0; d < 3; ++d) rays.vertices.push_back(static_cast<float>(v[d] - centre[d]));
    }
    for (const TriangleMesh::Face& f : faces) {
      for (int d = 0; d < 3; ++d) rays.faces.push_back(first + static_cast<std::uint32_t>(f[d]));
    }
  };
  for (const BodyPart& part : craft.parts) add_triangles(part.mesh.vertices(), part.mesh.faces());
  for (const Panel& p : craft.panels) {
    const std::array<Vec3, 4> c = p.corners();
    add_triangles({c[0], c[1], c[2], c[3]}, {{0, 1, 2}, {0, 2, 3}});
  }
  return rays;
}

}  // namespace umbra::bench
