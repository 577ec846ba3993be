#include "bench_scenes.hpp"

#include "umbra/model/error.hpp"
#include "umbra/scenario/mesh_import.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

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

/// The default scenario's +y wing hinged on the bus's y axis and turned about it toward the Sun
/// (single-axis tracking), so that its plane passes through the body's centre: the case of every
/// spacecraft whose wing hinges on the bus, where the body straddles the panel's plane.
Panel tracking_panel(int cells) {
  const Vec3 sun = bench_sun();
  const Vec3 n = Vec3(sun.x(), 0.0, sun.z()).normalized();
  const Vec3 u = Vec3::UnitY();
  const Vec3 v = n.cross(u);
  const Vec3 hinge(0.0, 0.55, 0.0);
  return Panel::from_corner("wing", hinge - 0.5 * v, u, v, 2.0, 1.0, cells, cells);
}

// The CAD-like bodies, as the mesh files a user would give: written once as OBJ and read back
// through the product's mesh reader (load_mesh), so that the bench sees what `umbra run` sees.
struct MeshBuilder {
  std::vector<Vec3> vertices;
  std::vector<TriangleMesh::Face> faces;
  int add(const Vec3& p) {
    vertices.push_back(p);
    return static_cast<int>(vertices.size()) - 1;
  }
  // A grid surface: point(i, j) for i in [0, nu] (wrapping when wrap_u), j in [0, nv]; outward
  // winding when point's partial derivatives (d/du x d/dv) point out.
  template <class F>
  void grid(int nu, int nv, bool wrap_u, bool wrap_v, F point) {
    const int cu = wrap_u ? nu : nu + 1;
    const int cv = wrap_v ? nv : nv + 1;
    const int base = static_cast<int>(vertices.size());
    for (int j = 0; j < cv; ++j) {
      for (int i = 0; i < cu; ++i) add(point(i, j));
    }
    auto id = [&](int i, int j) { return base + (j % cv) * cu + (i % cu); };
    for (int j = 0; j < nv; ++j) {
      for (int i = 0; i < nu; ++i) {
        faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
  }
  void box(const Vec3& size, const Vec3& center) {
    const TriangleMesh b = TriangleMesh::box(size, center);
    const int base = static_cast<int>(vertices.size());
    for (const Vec3& p : b.vertices()) add(p);
    for (const auto& f : b.faces()) faces.push_back({base + f[0], base + f[1], base + f[2]});
  }
  // A closed cylinder along `axis` (unit x, y or z) with `segments` around and `rings` along.
  void cylinder(const Vec3& base_center, const Vec3& axis, double radius, double length, int segments, int rings) {
    const Vec3 e1 = axis.unitOrthogonal();
    const Vec3 e2 = axis.cross(e1);
    const double step = 2.0 * std::numbers::pi / segments;
    grid(segments, rings, true, false, [&](int i, int j) {
      return Vec3(base_center + axis * (length * j / rings) +
                  radius * (std::cos(i * step) * e1 + std::sin(i * step) * e2));
    });
    for (int end = 0; end < 2; ++end) {
      const Vec3 c = base_center + axis * (end * length);
      const int centre = add(c);
      const int first = static_cast<int>(vertices.size());
      for (int i = 0; i < segments; ++i) add(c + radius * (std::cos(i * step) * e1 + std::sin(i * step) * e2));
      for (int i = 0; i < segments; ++i) {
        const int a = first + i;
        const int b = first + (i + 1) % segments;
        faces.push_back(end == 0 ? TriangleMesh::Face{centre, b, a} : TriangleMesh::Face{centre, a, b});
      }
    }
  }
  // An open paraboloid dish, vertex at `apex`, opening along +x, rim radius `radius`, depth `depth`:
  // `rings` x `segments` quads (2 triangles each) plus the fan at the apex.
  void dish(const Vec3& apex, double radius, double depth, int rings, int segments) {
    const double step = 2.0 * std::numbers::pi / segments;
    const int centre = add(apex);
    const int base = static_cast<int>(vertices.size());
    grid(segments, rings - 1, true, false, [&](int i, int j) {
      const double r = radius * (j + 1) / rings;
      return Vec3(apex + Vec3(depth * (r / radius) * (r / radius), r * std::cos(i * step), r * std::sin(i * step)));
    });
    for (int i = 0; i < segments; ++i) faces.push_back({centre, base + (i + 1) % segments, base + i});
  }
};

// Writes `mesh` as OBJ, each triangle with its own three vertices when `soup` (a CAD export that
// does not share vertices), with a relative jitter of 1e-7 on each copy, as rounding in an
// exporter's per-face transform leaves them; reads it back through load_mesh.
TriangleMesh through_mesh_reader(const MeshBuilder& m, const std::string& name, bool soup) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "umbra_bench_meshes";
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / (name + ".obj");
  {
    std::ofstream out(file);
    out.precision(17);
    std::mt19937_64 rng(16);
    std::uniform_real_distribution<double> jitter(-1e-7, 1e-7);
    if (soup) {
      for (const auto& f : m.faces) {
        for (int v : f) {
          const Vec3& p = m.vertices[v];
          out << "v " << p.x() + jitter(rng) << " " << p.y() + jitter(rng) << " " << p.z() + jitter(rng) << "\n";
        }
      }
      for (size_t f = 0; f < m.faces.size(); ++f)
        out << "f " << 3 * f + 1 << " " << 3 * f + 2 << " " << 3 * f + 3 << "\n";
    } else {
      for (const Vec3& p : m.vertices) out << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
      for (const auto& f : m.faces) out << "f " << f[0] + 1 << " " << f[1] + 1 << " " << f[2] + 1 << "\n";
    }
  }
  return load_mesh(file);
}

// The CAD-like bodies of the tracking scenes (BENCHMARKS.md, "realistic scenes").
TriangleMesh cad_body(const std::string& body) {
  MeshBuilder m;
  const double tau = 2.0 * std::numbers::pi;
  auto torus = [&](int triangles) {
    // Ring of radius 0.45 m about z, tube 0.15 m: nu x nv quads.
    const int nv = static_cast<int>(std::lround(std::sqrt(triangles / 2.0 / 2.5)));
    const int nu = static_cast<int>(std::lround(triangles / 2.0 / nv));
    m.grid(nu, nv, true, true, [&](int i, int j) {
      const double a = tau * i / nu;
      const double b = tau * j / nv;
      const double r = 0.45 + 0.15 * std::cos(b);
      return Vec3(r * std::cos(a), r * std::sin(a), 0.15 * std::sin(b));
    });
  };
  if (body == "cad_torus10k") {
    torus(10000);
  } else if (body == "cad_torus100k") {
    torus(100000);
  } else if (body == "cad_dish25k") {
    // The bus and a 1 m open dish on its +x face, 0.2 m deep, 25 000 triangles.
    m.box({1.0, 1.0, 1.5}, Vec3::Zero());
    m.dish(Vec3(0.55, 0.0, 0.0), 0.5, 0.2, 50, 250);
  } else if (body == "cad_soup200k") {
    // CAD-like parts as one unwelded soup: bus, two tanks, a thruster ring, a dish and an antenna
    // boom, about 200 000 triangles.
    m.box({1.0, 1.0, 1.5}, Vec3::Zero());
    m.box({0.3, 0.3, 0.2}, Vec3(0.0, 0.0, 0.85));
    m.cylinder(Vec3(-0.2, -0.2, -1.1), Vec3::UnitZ(), 0.18, 0.35, 200, 60);
    m.cylinder(Vec3(0.2, 0.2, -1.1), Vec3::UnitZ(), 0.18, 0.35, 200, 60);
    m.dish(Vec3(0.55, 0.0, 0.0), 0.5, 0.2, 150, 400);
    m.cylinder(Vec3(0.0, -0.5, 0.5), -Vec3::UnitY(), 0.02, 1.5, 100, 150);
    m.box({0.2, 0.1, 0.3}, Vec3(0.0, -2.05, 0.5));
  } else {
    UMBRA_CHECK(false);
  }
  return through_mesh_reader(m, body, body == "cad_soup200k");
}

/// Slices of a UV sphere with about `triangles` triangles: 2 s (s/2 - 1) = s^2 - 2 s.
int slices_for(int triangles) { return static_cast<int>(std::lround(1.0 + std::sqrt(1.0 + triangles))); }

}  // namespace

const std::vector<std::string>& body_names() {
  static const std::vector<std::string> names = {"box12", "sphere1k", "sphere10k", "sphere100k"};
  return names;
}

const std::vector<std::string>& tracking_body_names() {
  static const std::vector<std::string> names = {"cad_box12",     "cad_sphere10k", "cad_sphere100k", "cad_torus10k",
                                                 "cad_torus100k", "cad_dish25k",   "cad_soup200k"};
  return names;
}

Spacecraft make_scene(const std::string& body, int cells) {
  Spacecraft craft;
  if (body.starts_with("cad_")) {
    if (body == "cad_box12") {
      craft.parts.push_back({"bus", TriangleMesh::box({1.0, 1.0, 1.5})});
    } else if (body.starts_with("cad_sphere")) {
      const int triangles = body == "cad_sphere10k" ? 10000 : 100000;
      const int slices = slices_for(triangles);
      MeshBuilder m;
      const TriangleMesh s = TriangleMesh::uv_ellipsoid(Vec3::Constant(0.5), slices, slices / 2);
      m.vertices = s.vertices();
      m.faces = s.faces();
      craft.parts.push_back({body, through_mesh_reader(m, body, false)});
    } else {
      craft.parts.push_back({body, cad_body(body)});
    }
    craft.panels.push_back(tracking_panel(cells));
    return craft;
  }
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

std::vector<BodyFrameState> tracking_orbit(int steps) {
  const Vec3 hinge(0.0, 0.55, 0.0);  // tracking_panel()'s
  std::vector<BodyFrameState> orbit(static_cast<size_t>(steps));
  for (int k = 0; k < steps; ++k) {
    const Eigen::AngleAxisd turn(2.0 * std::numbers::pi * k / steps, Vec3::UnitY());
    BodyFrameState& step = orbit[static_cast<size_t>(k)];
    step.sun_body = (turn * bench_sun()).normalized();
    step.panel_poses = {Eigen::Translation3d(hinge) * turn * Eigen::Translation3d(-hinge)};
  }
  return orbit;
}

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
