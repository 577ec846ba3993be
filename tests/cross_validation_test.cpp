// Cross-validation of the two shadow algorithms (issue 3): EmbreeShadowSolver (Algorithm 1, one ray
// at the centre of each of k x k sub-cells per cell) against ContourProjectionSolver (Algorithm 2,
// exact areas), on
//   1. a generated family of seeded cases (convex and non-convex bodies, open triangle soups, two
//      parts, a second panel as occluder; Sun near the normal, oblique, grazing and behind; random
//      panel sizes, poses and grids),
//   2. grid refinement (M = N = 16, 64, 256),
//   3. per cell against a 64 x 64-sample ray trace of each cell,
//   4. the analytic cases of the foundation issue, exact in closed form,
//   5. every receiver (body faces, panel sides) and the SRP on them, through compare_solvers(),
//   6. the Earth's albedo and infrared (BodyFrameState::earth) on every panel side, through
//      compare_solvers(): the rays on their Earth grid against the exact projection per direction.
//
// The contract. A ray-traced sample at the centre of a sub-cell differs from the exact shadow only
// if the exact boundary passes through that sub-cell (otherwise the sub-cell is wholly lit or wholly
// dark and its centre with it), so |lit(raster) - lit(exact)| is at most the number of sub-cells
// the boundary visits over their total; core's raster_lit_fraction_bound() counts them from the
// projection's boundary segments. Float rounding in Embree moves a sample's verdict only within the
// float reach of the boundary (kFloatReachUlps below: ~1e-6 of the spacecraft's size over the
// cosine of the incidence). Where that is below half a sub-cell pitch, which holds here for all but
// the most grazing Suns on the finest sub-grids (and there the reach is a pessimistic worst case),
// such samples lie in sub-cells the boundary visits, which the bound already counts; so no
// allowance for float error is added to the totals. The bound does assume that each ray runs along
// the line through its sample point: see the grazing test at the end.
//
// Replay: every assertion message starts with the case's seed; UMBRA_XVAL_SEED=<seed> restricts the
// family to that one case (e.g. `UMBRA_XVAL_SEED=17 cross_validation_test`).

#include "internal/clip.hpp"
#include "umbra/flight/earth_radiation.hpp"
#include "umbra/flight/earth_surface.hpp"
#include "umbra/model/constants.hpp"
#include "umbra/projection/contour_projection_solver.hpp"
#include "umbra/raytrace/embree_shadow_solver.hpp"
#include "umbra/scenario/compare.hpp"
#include "umbra/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "support/rng.hpp"
#include "support/scenes.hpp"

namespace umbra {
namespace {

using Segments = std::vector<std::array<Vec2, 2>>;
using Face = TriangleMesh::Face;

// ---------------------------------------------------------------------------------------------
// Tolerances, each tied to the arithmetic it absorbs.

// Slack on |lit(ray) - lit(projection)| <= bound. The ray tracer's lit fraction is a ratio of exact
// integer counts (one rounding, 1e-16). The projection's is exact up to rounding: a few dozen
// operations on panel-size numbers on the convex path (~1e-15), and on the union path Clipper's grid
// of 2^-40 of the panel's size, which moves each boundary vertex by <= 2^-41 P and the area by
// <= perimeter * 2^-41 P, below 1e-11 of the panel area for any shadow here. The bound is a sum of
// at most ~10^4 positive terms (relative rounding 1e-12). 1e-9 covers all three with a wide margin
// and is still 1e-4 of the smallest non-zero bound, 3 / (200 * 200 * 3^2) = 8e-6.
constexpr double kLitSlack = 1e-9;

// Cells taken as uniform (fully lit or dark): CellCoverage sums per row at most ~4M trapezoid and
// full-width terms of size <= 1 with a prefix sum (M <= 256), so a cell's fraction carries
// <= ~1e3 * 2^-53 = 1e-13 of rounding: exact 0 and 1 come out within 1e-12.
constexpr double kUniformCellTol = 1e-12;

// Per-cell sums vs total shadow area, as a fraction of the panel area: the same rounding, summed
// over <= 256^2 cells (<= 1e-8 worst case if every cell were off by 1e-13 in the same direction,
// ~1e-13 in practice), against the exactness of 1e-9 of the panel area. The sum must hold
// to the exactness, so that is the tolerance.
constexpr double kAreaExactRel = 1e-9;

// How close (in metres, in the panel's plane) the exact boundary may pass to a sample before the
// ray tracer's float arithmetic can change that sample's verdict. Embree works in float relative to
// the spacecraft's bounding-box centre, coordinates of size <= L (the box's largest extent), with
// unit roundoff u = 2^-24. Mapped into the panel's plane along the Sun (a displacement e of a ray
// or an occluder point becomes <= |e| / cos(incidence) there), the errors are: the ray origin
// rounded (sqrt(3) u L) and offset per lane in float (sqrt(3) u L); the direction rounded per
// component (angle <= sqrt(3) u) over a path of <= sqrt(3) L to the occluder (3 u L); the vertices
// rounded (sqrt(3) u L); Embree's watertight edge tests, a few ulps (~4 u L). That is ~15 u L /
// cos(incidence); kFloatReachUlps = 64 gives a 4x margin.
constexpr double kFloatReachUlps = 64.0;
constexpr double kFloatUnitRoundoff = 0x1p-24;

// Seeded randomness that is the same on every platform (tests/support/rng.hpp); a seed still names
// the case it always has (as this file built them with GCC).
using test::Rng;

// ---------------------------------------------------------------------------------------------
// Shapes, built around the origin in a local frame, then placed. Convex ones are wound outward by
// their centroid (strictly inside a convex polytope, so behind every face plane).

struct Shape {
  std::vector<Vec3> vertices;
  std::vector<Face> faces;

  void append(const Shape& other) {
    const int base = static_cast<int>(vertices.size());
    vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
    for (Face f : other.faces) faces.push_back({f[0] + base, f[1] + base, f[2] + base});
  }
};

Shape box_shape(const Vec3& size, const Vec3& centre = Vec3::Zero()) {
  const TriangleMesh box = TriangleMesh::box(size, centre);
  return {box.vertices(), box.faces()};
}

Shape wound_outward(Shape s) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : s.vertices) c += p;
  c /= static_cast<double>(s.vertices.size());
  for (Face& f : s.faces) {
    const Vec3& a = s.vertices[f[0]];
    if ((s.vertices[f[1]] - a).cross(s.vertices[f[2]] - a).dot(a - c) < 0.0) std::swap(f[1], f[2]);
  }
  return s;
}

// A well-shaped random tetrahedron in a ball of radius r: its volume is at least 1/20 of the
// regular tetrahedron's on its longest edge (resampled otherwise), so no face is a sliver.
Shape tetrahedron(Rng& rng, double r) {
  for (;;) {
    Shape s;
    for (int k = 0; k < 4; ++k) s.vertices.push_back(rng.uniform_vec3(-r, r));
    double longest = 0.0;
    for (int a = 0; a < 4; ++a) {
      for (int b = a + 1; b < 4; ++b) longest = std::max(longest, (s.vertices[a] - s.vertices[b]).norm());
    }
    const double volume =
        std::abs(
            (s.vertices[1] - s.vertices[0]).dot((s.vertices[2] - s.vertices[0]).cross(s.vertices[3] - s.vertices[0]))) /
        6.0;
    if (volume < 0.05 * std::pow(longest, 3) / (6.0 * std::sqrt(2.0))) continue;
    s.faces = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
    return wound_outward(s);
  }
}

// n points on an ellipse at sorted random angles, each gap at least a third of the even one: a
// strictly convex n-gon in the plane z = 0.
std::vector<Vec3> convex_polygon(Rng& rng, int n, double a, double b) {
  std::vector<double> angle(n);
  const double even = 2.0 * std::numbers::pi / n;
  for (int k = 0; k < n; ++k) angle[k] = k * even + rng.uniform(0.0, even * 2.0 / 3.0);
  std::vector<Vec3> p;
  for (double t : angle) p.emplace_back(a * std::cos(t), b * std::sin(t), 0.0);
  return p;
}

Shape prism(Rng& rng, double r, int* n_out) {
  const int n = rng.integer(3, 12);
  *n_out = n;
  const double height = rng.uniform(0.3, 1.5) * r;
  const std::vector<Vec3> ring = convex_polygon(rng, n, r, rng.uniform(0.4, 1.0) * r);
  Shape s;
  for (const Vec3& p : ring) s.vertices.push_back(p - Vec3(0, 0, height / 2));
  for (const Vec3& p : ring) s.vertices.push_back(p + Vec3(0, 0, height / 2));
  for (int k = 1; k + 1 < n; ++k) {
    s.faces.push_back({0, k, k + 1});
    s.faces.push_back({n, n + k, n + k + 1});
  }
  for (int k = 0; k < n; ++k) {
    const int k1 = (k + 1) % n;
    s.faces.push_back({k, k1, n + k1});
    s.faces.push_back({k, n + k1, n + k});
  }
  return wound_outward(s);
}

// Convex n-gon with one apex above and one below an interior point: convex, 2n triangles.
Shape bipyramid(Rng& rng, double r, int* n_out) {
  const int n = rng.integer(3, 10);
  *n_out = n;
  Shape s;
  s.vertices = convex_polygon(rng, n, r, rng.uniform(0.4, 1.0) * r);
  s.vertices.emplace_back(0.1 * r, -0.1 * r, rng.uniform(0.3, 1.0) * r);
  s.vertices.emplace_back(-0.1 * r, 0.05 * r, -rng.uniform(0.3, 1.0) * r);
  for (int k = 0; k < n; ++k) {
    s.faces.push_back({k, (k + 1) % n, n});
    s.faces.push_back({k, (k + 1) % n, n + 1});
  }
  return wound_outward(s);
}

// L from two boxes, U from three, overlapping where they join (each box closed: the mesh is closed
// and consistently wound but not convex). Arm width w, length 3w, depth d, centred.
Shape l_or_u(Rng& rng, double r, bool u) {
  const double w = rng.uniform(0.2, 0.35) * r;
  const double len = rng.uniform(2.2, 3.0) * w;
  const double d = rng.uniform(0.3, 1.0) * w;
  Shape s = box_shape({len, w, d}, {len / 2, w / 2, 0});
  s.append(box_shape({w, len, d}, {w / 2, len / 2, 0}));
  if (u) s.append(box_shape({w, len, d}, {len - w / 2, len / 2, 0}));
  for (Vec3& p : s.vertices) p -= Vec3(len / 2, len / 2, 0);
  return s;
}

// An open triangle soup: 4 to 24 triangles, each its own three vertices, winding as it falls.
Shape soup(Rng& rng, double r, int* n_out) {
  const int n = rng.integer(4, 24);
  *n_out = n;
  Shape s;
  for (int k = 0; k < n; ++k) {
    const Vec3 c = rng.uniform_vec3(Vec3(-r, -r, -0.5 * r), Vec3(r, r, 0.5 * r));
    const double size = rng.uniform(0.15, 0.6) * r;
    const int base = static_cast<int>(s.vertices.size());
    for (int v = 0; v < 3; ++v) {
      s.vertices.push_back(c + size * rng.uniform_vec3(-1, 1));
    }
    s.faces.push_back({base, base + 1, base + 2});
  }
  return s;
}

// The same closed box with every other triangle reversed: inconsistent winding, same solid.
Shape scrambled(Shape s) {
  for (size_t k = 0; k < s.faces.size(); k += 2) std::swap(s.faces[k][1], s.faces[k][2]);
  return s;
}

// ---------------------------------------------------------------------------------------------
// Cases.

/// The receiving panel's frame: body = origin + R * (s, t, h), R's columns u, v, n.
struct Frame {
  Vec3 origin = Vec3::Zero();
  Mat3 r = Mat3::Identity();
  Vec3 to_body(const Vec3& local) const { return origin + r * local; }
};

struct Case {
  uint64_t seed = 0;
  int kind_index = 0;     ///< seed % kKindCount: which generator built it
  std::string base_kind;  ///< its name, e.g. `prism`
  std::string kind;       ///< what it built, e.g. `prism(7)`, `second panel + box`
  std::string sun_class;  ///< normal, oblique, grazing, behind
  double incidence_deg = 0;
  bool straddles = false;  ///< some occluder crosses panel 0's plane
  int extra_k = 1;         ///< samples_per_cell traced besides k = 1 (1: none)
  Spacecraft craft;
  Vec3 sun = Vec3::UnitZ();  ///< unit, body frame
};

std::ostream& operator<<(std::ostream& os, const Case& c) {
  const Panel& p = c.craft.panels[0];
  os << "seed " << c.seed << " [" << c.kind << ", sun " << c.sun_class << " at " << c.incidence_deg
     << " deg to panel 0's normal" << (c.straddles ? ", straddling the plane" : "") << ", panel 0 " << p.length_m
     << " x " << p.width_m << " m in " << p.cells_u << " x " << p.cells_v << " cells, k 1"
     << (c.extra_k > 1 ? " and " + std::to_string(c.extra_k) : std::string()) << ", " << c.craft.panels.size()
     << " panel(s), " << c.craft.parts.size() << " part(s)]";
  return os;
}

constexpr int kKindCount = 12;

/// Builds the case of a seed. Panel 0 is random in size, pose and grid; the Sun is drawn relative
/// to its normal; the occluders are placed in its frame so that their shadow's centre falls near
/// (often on, sometimes beside) the panel.
Case make_case(uint64_t seed) {
  Rng rng(seed * 0x9E3779B97F4A7C15ULL + 1);
  Case c;
  c.seed = seed;

  Frame frame;
  frame.r = rng.rotation();
  frame.origin = rng.uniform_vec3(-2, 2);
  Panel panel;
  panel.name = "panel0";
  panel.origin_m = frame.origin;
  panel.u = frame.r.col(0);
  panel.v = frame.r.col(1);
  panel.length_m = rng.uniform(0.5, 3.0);
  panel.width_m = rng.uniform(0.5, 3.0);
  panel.cells_u = rng.log_integer(8, 200);
  panel.cells_v = rng.log_integer(8, 200);
  const double size = std::max(panel.length_m, panel.width_m);

  // Sun relative to the panel: near the normal, oblique, grazing (80 to 89.9 deg), behind.
  const double pick = rng.uniform(0, 1);
  double theta_deg;
  if (pick < 0.2) {
    c.sun_class = "normal";
    theta_deg = rng.uniform(0.0, 30.0);
  } else if (pick < 0.65) {
    c.sun_class = "oblique";
    theta_deg = rng.uniform(30.0, 80.0);
  } else if (pick < 0.87) {
    // 0.1 to 10 deg above the plane, log-uniform: as many cases within 0.1-0.3 deg as within 3-10.
    c.sun_class = "grazing";
    theta_deg = 90.0 - std::pow(10.0, rng.uniform(-1.0, 1.0));
  } else {
    c.sun_class = "behind";
    theta_deg = rng.uniform(90.5, 180.0);
  }
  const double theta = theta_deg * kDegToRad;
  const double phi = rng.uniform(0, 2 * std::numbers::pi);
  c.incidence_deg = theta_deg;
  c.sun = frame.r * Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
  const bool grazing = c.sun_class == "grazing";
  // Placement: a point at height h falls h tan(theta) downsun of its foot, so an occluder meant to
  // shadow (s0, t0) is put that far upsun. Behind-the-panel Suns cast nothing; use 60 deg there.
  const double tan_place = std::tan(std::min(theta, 60.0 * kDegToRad));
  const Vec3 upsun(std::cos(phi), std::sin(phi), 0.0);
  // Grazing: flat occluders low over the panel, at most 2 panel sizes upsun, so the spacecraft (and
  // with it Embree's float scale) stays a few panel sizes across.
  const double flatten = grazing ? 0.03 : 1.0;
  auto height = [&]() {
    if (grazing) return rng.uniform(0.002, 0.03) * size;
    if (rng.chance(0.15)) return rng.uniform(-0.15, 0.15) * size;  // straddling the plane
    return rng.uniform(0.15, 1.0) * size;
  };
  auto target = [&]() {
    const Vec2 st = rng.uniform_vec2(-0.2, 1.2);
    return Vec3(st.x() * panel.length_m, st.y() * panel.width_m, 0.0);
  };
  auto place_at = [&](double h) {
    // Half of the grazing occluders rest on the panel (at most 0.01 panel sizes up, some crossing
    // its plane): their shadow starts at their foot, so its upsun end, a boundary across the Sun's
    // azimuth, lies on the panel. The others hover upsun and cast streaks along the azimuth.
    if (grazing && rng.chance(0.5)) {
      const double lift = rng.uniform(0.0, 0.01) * size;
      return Vec3(target() + Vec3(0, 0, lift));
    }
    const double reach = grazing ? std::min(h * tan_place, 2.0 * size) : h * tan_place;
    const double h_used = grazing ? reach / tan_place : h;
    return Vec3(target() + reach * upsun + Vec3(0, 0, h_used));
  };
  auto place = [&](const Shape& s, const Mat3* orientation = nullptr) {
    const Mat3 orient = orientation != nullptr ? *orientation : rng.rotation();
    const Vec3 centre = place_at(height());
    std::vector<Vec3> v;
    for (const Vec3& p : s.vertices) {
      Vec3 local = orient * p;
      local.z() *= flatten;  // affine, positive determinant: keeps convexity and winding
      v.push_back(frame.to_body(centre + local));
    }
    return TriangleMesh::from_triangles(v, s.faces);
  };
  auto add_part = [&](const std::string& label, const Shape& s) { c.craft.parts.push_back({label, place(s)}); };
  auto random_box = [&]() { return box_shape(rng.uniform_vec3(0.1, 0.6) * size); };
  const double r = rng.uniform(0.15, 0.4) * size;

  // A generator that also says how many sides or triangles it made (into n): kind `prism(7)`. The
  // shape is built, and n set, before the body runs: arguments are evaluated before the call.
  int n = 0;
  auto add_counted = [&](const std::string& label, const Shape& s) {
    c.kind = label + "(" + std::to_string(n) + ")";
    add_part(label, s);
  };
  switch (seed % kKindCount) {
    case 0:
      c.kind = "box";
      add_part("box", random_box());
      break;
    case 1:
      c.kind = "tetrahedron";
      add_part("tetrahedron", tetrahedron(rng, r));
      break;
    case 2: add_counted("prism", prism(rng, r, &n)); break;
    case 3: add_counted("bipyramid", bipyramid(rng, r, &n)); break;
    case 4:
      c.kind = "L of two boxes";
      add_part("L", l_or_u(rng, 2 * r, false));
      break;
    case 5:
      c.kind = "U of three boxes";
      add_part("U", l_or_u(rng, 2 * r, true));
      break;
    case 6: add_counted("soup", soup(rng, r, &n)); break;
    case 7:
      c.kind = "two parts";
      add_part("box", random_box());
      add_part("tetrahedron", tetrahedron(rng, r));
      break;
    case 8: {
      c.kind = "second panel";
      Panel other;
      other.name = "panel1";
      const Mat3 tilt = grazing ? rng.small_rotation(0.01) : rng.rotation();
      other.u = frame.r * tilt.col(0);
      other.v = frame.r * tilt.col(1);
      other.length_m = rng.uniform(0.2, 0.6) * size;
      other.width_m = rng.uniform(0.2, 0.6) * size;
      other.cells_u = rng.log_integer(8, 40);
      other.cells_v = rng.log_integer(8, 40);
      const Vec3 centre = frame.to_body(place_at(height()));
      other.origin_m = centre - 0.5 * other.length_m * other.u - 0.5 * other.width_m * other.v;
      c.craft.panels.push_back(other);
      if (rng.chance(0.5)) {
        c.kind += " + box";
        add_part("box", random_box());
      }
      break;
    }
    case 9:
      c.kind = "box, inconsistent winding";
      add_part("box", scrambled(random_box()));
      break;
    case 10: {
      // A wide, thin slab square to the Sun's azimuth (tilted by up to 5 deg), wider than the panel:
      // its shadow's boundary on the panel is mostly the edge across the azimuth, the one that a
      // lateral shift of the samples along the azimuth moves (see the grazing test below).
      c.kind = "slab across the azimuth";
      const Mat3 orient = Eigen::AngleAxisd(phi, Vec3::UnitZ()).toRotationMatrix() * rng.small_rotation(5 * kDegToRad);
      const Shape slab = box_shape(rng.uniform_vec3(Vec3(0.1, 1.5, 0.02), Vec3(0.5, 3.0, 0.2)) * size);
      c.craft.parts.push_back({"slab", place(slab, &orient)});
      break;
    }
    default: {
      c.kind = "two boxes in one mesh";
      Shape s = box_shape(rng.uniform_vec3(0.1, 0.4) * size, Vec3(-0.3 * size, 0, 0));
      s.append(box_shape(rng.uniform_vec3(0.1, 0.4) * size, Vec3(0.3 * size, 0.1 * size, 0.05 * size)));
      add_part("boxes", s);
      break;
    }
  }
  c.craft.panels.insert(c.craft.panels.begin(), panel);
  c.kind_index = static_cast<int>(seed % kKindCount);
  // Straddling: some occluder has points on both sides of panel 0's plane.
  double h_lo = 0.0, h_hi = 0.0;
  auto height_of = [&](const Vec3& x) {
    const double h = (x - panel.origin_m).dot(panel.normal());
    h_lo = std::min(h_lo, h);
    h_hi = std::max(h_hi, h);
  };
  for (const BodyPart& part : c.craft.parts) {
    for (const Vec3& x : part.mesh.vertices()) height_of(x);
  }
  for (size_t k = 1; k < c.craft.panels.size(); ++k) {
    for (const Vec3& x : c.craft.panels[k].corners()) height_of(x);
  }
  c.straddles = h_lo < 0.0 && h_hi > 0.0;
  c.base_kind = c.kind.substr(0, std::min(c.kind.find('('), c.kind.find(" +")));
  const double k_pick = rng.uniform(0, 1);
  c.extra_k = k_pick < 1.0 / 3 ? 2 : (k_pick < 2.0 / 3 ? 3 : 1);
  return c;
}

constexpr uint64_t kFamilySize = 600;  // 50 cases of each of the 12 kinds

bool replaying() { return std::getenv("UMBRA_XVAL_SEED") != nullptr; }

std::vector<uint64_t> family_seeds() {
  std::vector<uint64_t> seeds;
  if (const char* only = std::getenv("UMBRA_XVAL_SEED")) {
    seeds.push_back(std::strtoull(only, nullptr, 10));
    return seeds;
  }
  for (uint64_t s = 0; s < kFamilySize; ++s) seeds.push_back(s);
  return seeds;
}

using test::sun_toward;

/// Both solvers on one case: the exact result and shadow, the ray trace at k = 1 and at extra_k.
struct Solved {
  Case c;
  Illumination exact;
  std::vector<ShadowRegion> shadow;
  std::vector<Segments> boundary;  ///< per panel
  std::vector<OccluderPath> paths;
  Illumination ray1;
  Illumination rayk;  ///< empty panels when extra_k == 1
};

Solved solve_case(Case c) {
  Solved s;
  ContourProjectionSolver projection(c.craft);
  s.exact = projection.solve(sun_toward(c.sun));
  s.shadow = projection.last_shadow();
  for (size_t p = 0; p < c.craft.panels.size(); ++p)
    s.boundary.push_back(s.shadow[p].boundary_segments(c.craft.panels[p]));
  for (size_t k = 0; k < c.craft.parts.size(); ++k) s.paths.push_back(projection.occluder_path(static_cast<int>(k)));
  s.ray1 = EmbreeShadowSolver(c.craft, {1, true}).solve(sun_toward(c.sun));
  if (c.extra_k > 1) s.rayk = EmbreeShadowSolver(c.craft, {c.extra_k, true}).solve(sun_toward(c.sun));
  s.c = std::move(c);
  return s;
}

/// The family, solved once per test program (four tests read it).
const std::vector<Solved>& family() {
  static const std::vector<Solved> solved = [] {
    std::vector<Solved> out;
    for (uint64_t seed : family_seeds()) out.push_back(solve_case(make_case(seed)));
    return out;
  }();
  return solved;
}

// ---------------------------------------------------------------------------------------------
// Helpers on panels and boundaries.

/// Marks the cells whose closed rectangle comes within `delta` [m] of some segment. Each segment is
/// visited at points at most `step` apart (step <= half the smaller cell pitch), so every point of
/// it is within step / 2 of a visited point; marking every cell that meets the square of half-side
/// step / 2 + delta around each visited point therefore marks every cell within delta (and a few
/// more, which only makes the exact-agreement check skip them).
std::vector<char> cells_near(const Panel& panel, const Segments& segments, double delta) {
  const int m = panel.cells_u, n = panel.cells_v;
  const double pu = panel.cell_length_m(), pv = panel.cell_width_m();
  std::vector<char> near(static_cast<size_t>(m) * n, 0);
  const double max_step = 0.5 * std::min(pu, pv);
  for (const auto& seg : segments) {
    const Vec2 d = seg[1] - seg[0];
    const int steps = std::max(1, static_cast<int>(std::ceil(d.norm() / max_step)));
    const double reach = 0.5 * d.norm() / steps + delta;
    for (int k = 0; k <= steps; ++k) {
      const Vec2 p = seg[0] + d * (static_cast<double>(k) / steps);
      const int i0 = std::clamp(static_cast<int>(std::floor((p.x() - reach) / pu)), 0, m - 1);
      const int i1 = std::clamp(static_cast<int>(std::floor((p.x() + reach) / pu)), 0, m - 1);
      const int j0 = std::clamp(static_cast<int>(std::floor((p.y() - reach) / pv)), 0, n - 1);
      const int j1 = std::clamp(static_cast<int>(std::floor((p.y() + reach) / pv)), 0, n - 1);
      for (int j = j0; j <= j1; ++j) {
        for (int i = i0; i <= i1; ++i) near[static_cast<size_t>(j) * m + i] = 1;
      }
    }
  }
  return near;
}

/// The float reach of the ray tracer in panel p's plane (see kFloatReachUlps).
double float_reach_m(const Spacecraft& craft, const Panel& panel, const Vec3& sun) {
  const double extent = craft.bounds().diagonal().maxCoeff();
  const double cos_incidence = std::max(panel.normal().dot(sun.normalized()), 1e-300);
  return kFloatReachUlps * kFloatUnitRoundoff * extent / cos_incidence;
}

/// The bound on cell (i, j)'s lit fraction with k x k samples: the same count as
/// raster_lit_fraction_bound(), restricted to the cell. Inside the cell the samples sit at the
/// centres of a k x k sub-grid of pitch (hu, hv) = (cell length / k, cell width / k); a sub-cell
/// that the boundary does not enter is uniform and its sample agrees with it, so only sub-cells the
/// boundary enters can be wrong, each by at most 1 / k^2 of the cell. The boundary inside the cell
/// is the segments clipped to the cell's rectangle (Cohen-Sutherland, clip.hpp); a clipped piece of
/// extent (du, dv) meets at most du/hu + 1 vertical and dv/hv + 1 horizontal sub-grid lines, so it
/// enters at most du/hu + dv/hv + 3 sub-cells. Summed over the pieces, over k^2, capped at 1.
double cell_bound(const Panel& panel, int i, int j, int k, const Segments& segments) {
  const double pu = panel.cell_length_m(), pv = panel.cell_width_m();
  const Box2 cell(Vec2(i * pu, j * pv), Vec2((i + 1) * pu, (j + 1) * pv));
  const double hu = pu / k, hv = pv / k;
  double subcells = 0.0;
  for (const auto& seg : segments) {
    Vec2 a = seg[0], b = seg[1];
    if (!clip_segment_to_box(a, b, cell)) continue;
    subcells += std::abs(b.x() - a.x()) / hu + std::abs(b.y() - a.y()) / hv + 3.0;
  }
  return std::min(1.0, subcells / (static_cast<double>(k) * k));
}

double cell_shadow_area(const PanelIllumination& r) {
  double s = 0.0;
  for (double lit : r.cell_lit_fraction) s += 1.0 - lit;
  return s * r.area_m2 / static_cast<double>(r.cell_lit_fraction.size());
}

// ---------------------------------------------------------------------------------------------
// 1. The generated family.

TEST(CrossValidation, FamilyCoversEveryKindPathAndSunClass) {
  // Not a check of the solvers but of the family: it must exercise what the issue lists, and most
  // cases must cast a partial shadow (a family of all-lit panels would prove nothing).
  if (replaying()) GTEST_SKIP() << "replaying one seed";
  std::map<std::string, int> sun_classes;
  std::map<int, int> kinds;
  std::map<OccluderPath, int> paths;
  int partial = 0, straddling = 0, extra_k = 0, grazing_partial = 0;
  for (const Solved& s : family()) {
    ++sun_classes[s.c.sun_class];
    ++kinds[s.c.kind_index];
    for (OccluderPath p : s.paths) ++paths[p];
    const double lit = s.exact.panels[0].lit_fraction;
    if (lit > 0.0 && lit < 1.0) {
      ++partial;
      if (s.c.sun_class == "grazing") ++grazing_partial;
    }
    straddling += s.c.straddles ? 1 : 0;
    extra_k += s.c.extra_k > 1 ? 1 : 0;
  }
  std::ostringstream summary;
  summary << family().size() << " cases, " << partial << " with a partial shadow on panel 0 (" << grazing_partial
          << " at grazing Sun), " << straddling << " straddling, " << extra_k << " also with k = 2 or 3;";
  for (const auto& [name, count] : sun_classes) summary << " " << name << " " << count << ";";
  for (const auto& [path, count] : paths) summary << " " << path << " " << count << ";";
  std::cout << summary.str() << "\n";
  EXPECT_GE(family().size(), 200u);
  EXPECT_GE(partial, static_cast<int>(family().size()) / 2) << summary.str();
  EXPECT_GE(grazing_partial, 10) << summary.str();
  EXPECT_GE(straddling, 20) << summary.str();
  EXPECT_GE(extra_k, 60) << summary.str();
  for (const char* name : {"normal", "oblique", "grazing", "behind"}) EXPECT_GE(sun_classes[name], 20) << name;
  for (OccluderPath p : {OccluderPath::convex, OccluderPath::silhouette_union, OccluderPath::face_union}) {
    EXPECT_GE(paths[p], 20) << p;
  }
  EXPECT_EQ(static_cast<int>(kinds.size()), kKindCount);
}

TEST(CrossValidation, FamilyLitFractionsAgreeWithinTheRasterBound) {
  double worst_ratio = 0.0;  // largest |ray - exact| / bound seen, for the log
  uint64_t worst_seed = 0;
  int compared = 0;
  auto note = [&](double diff, double bound, uint64_t seed) {
    ++compared;
    if (bound > 0.0 && diff / bound > worst_ratio) {
      worst_ratio = diff / bound;
      worst_seed = seed;
    }
  };
  for (const Solved& s : family()) {
    if (replaying()) {
      std::cout << s.c << "\n";
      for (size_t p = 0; p < s.c.craft.panels.size(); ++p) {
        std::cout << "  " << s.c.craft.panels[p] << "\n  exact " << s.exact.panels[p] << "\n  ray   "
                  << s.ray1.panels[p] << "\n  " << s.shadow[p] << "\n";
      }
      for (const BodyPart& part : s.c.craft.parts) std::cout << "  " << part.label << ": " << part.mesh << "\n";
    }
    for (size_t p = 0; p < s.c.craft.panels.size(); ++p) {
      const Panel& panel = s.c.craft.panels[p];
      const double exact = s.exact.panels[p].lit_fraction;
      const double b1 = raster_lit_fraction_bound(panel, 1, s.boundary[p]);
      EXPECT_LE(std::abs(s.ray1.panels[p].lit_fraction - exact), b1 + kLitSlack)
          << s.c << " panel " << p << ", k 1: ray " << s.ray1.panels[p].lit_fraction << " exact " << exact << " bound "
          << b1 << " (" << s.boundary[p].size() << " boundary segments)";
      note(std::abs(s.ray1.panels[p].lit_fraction - exact), b1, s.c.seed);
      if (s.c.extra_k > 1) {
        const double bk = raster_lit_fraction_bound(panel, s.c.extra_k, s.boundary[p]);
        EXPECT_LE(std::abs(s.rayk.panels[p].lit_fraction - exact), bk + kLitSlack)
            << s.c << " panel " << p << ", k " << s.c.extra_k << ": ray " << s.rayk.panels[p].lit_fraction << " exact "
            << exact << " bound " << bk;
        note(std::abs(s.rayk.panels[p].lit_fraction - exact), bk, s.c.seed);
      }
      // Both solvers decide the dark cases (Sun behind, in the plane) by the same rule.
      if (!(panel.normal().dot(s.c.sun) > 0.0)) {
        EXPECT_EQ(s.ray1.panels[p].lit_fraction, 0.0) << s.c << " panel " << p;
        EXPECT_EQ(exact, 0.0) << s.c << " panel " << p;
      }
    }
  }
  std::cout << compared << " panel comparisons; largest |ray - exact| / bound " << worst_ratio << " (seed "
            << worst_seed << ")\n";
}

TEST(CrossValidation, FamilyCellsAwayFromTheBoundaryAgreeExactly) {
  // A cell whose exact fraction is 0 or 1 and whose rectangle stays farther than the float reach
  // (kFloatReachUlps) from every boundary segment is uniform with margin: every one of its samples
  // must give the exact answer, so the ray tracer's cell equals it bit for bit.
  long long checked = 0, skipped_near = 0;
  for (const Solved& s : family()) {
    for (size_t p = 0; p < s.c.craft.panels.size(); ++p) {
      const Panel& panel = s.c.craft.panels[p];
      const double delta = float_reach_m(s.c.craft, panel, s.c.sun);
      const std::vector<char> near = cells_near(panel, s.boundary[p], delta);
      const std::vector<double>& exact = s.exact.panels[p].cell_lit_fraction;
      int failures = 0;
      for (const Illumination* ray : {&s.ray1, &s.rayk}) {
        if (ray->panels.empty()) continue;
        const std::vector<double>& traced = ray->panels[p].cell_lit_fraction;
        ASSERT_EQ(traced.size(), exact.size()) << s.c;
        for (size_t cell = 0; cell < exact.size(); ++cell) {
          const double e = exact[cell];
          const bool uniform = e <= kUniformCellTol || e >= 1.0 - kUniformCellTol;
          if (!uniform) continue;
          if (near[cell]) {
            ++skipped_near;
            continue;
          }
          ++checked;
          if (traced[cell] != std::round(e) && ++failures <= 3) {
            ADD_FAILURE() << s.c << " panel " << p << " cell (" << cell % panel.cells_u << ", " << cell / panel.cells_u
                          << "): ray " << traced[cell] << " exact " << e << ", float reach " << delta
                          << " m, cell pitch " << panel.cell_length_m() << " x " << panel.cell_width_m() << " m";
          }
        }
      }
      EXPECT_EQ(failures, 0) << s.c << " panel " << p << ": uniform cells away from the boundary that disagree";
    }
  }
  std::cout << checked << " uniform cells compared exactly, " << skipped_near
            << " uniform cells skipped within the float reach of the boundary\n";
  if (!replaying()) {
    EXPECT_GT(checked, 1000000);
  }
}

TEST(CrossValidation, FamilyCellFractionsSumToTheShadowArea) {
  for (const Solved& s : family()) {
    for (size_t p = 0; p < s.c.craft.panels.size(); ++p) {
      const PanelIllumination& r = s.exact.panels[p];
      const double tol = kAreaExactRel * r.area_m2;
      EXPECT_NEAR(cell_shadow_area(r), r.shadow_area_m2, tol) << s.c << " panel " << p;
      EXPECT_NEAR(s.shadow[p].area_m2(), r.shadow_area_m2, tol) << s.c << " panel " << p;
      EXPECT_NEAR(r.shadow_area_m2 + r.lit_area_m2, r.area_m2, tol) << s.c << " panel " << p;
      for (double f : r.cell_lit_fraction) {
        ASSERT_TRUE(f >= 0.0 && f <= 1.0) << s.c << " panel " << p << ": cell fraction " << f;
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// 2. Refinement: the difference stays within the bound, and the bound falls like 1/M.

TEST(CrossValidation, RefinedGridsStayWithinABoundThatFallsLikeOneOverM) {
  // The first family cases of the convex and non-convex kinds that cast a partial shadow on panel 0
  // with the Sun at most 70 deg from its normal, re-gridded at M = N = 16, 64, 256. Their boundary
  // has total extents (Du, Dv) and S segments, so the bound is (Du M / L + Dv N / W + 3 S) / (M N):
  // each 4x refinement divides it by 16 (c M + 3S) / (4 c M + 3S), between 4 and 16 whatever the
  // shape, unless the bound is capped at 1 (which the coarse grid must avoid: asserted).
  std::map<std::string, int> wanted = {
      {"box", 1}, {"prism", 1}, {"L of two boxes", 1}, {"soup", 1}, {"second panel", 1}};
  int tested = 0;
  for (uint64_t seed = 0; seed < kFamilySize && !wanted.empty(); ++seed) {
    Case c = make_case(seed);
    const auto it = wanted.find(c.base_kind);
    if (it == wanted.end() || c.incidence_deg > 70.0) continue;
    double previous_bound = -1.0;
    bool partial = true;
    for (int m : {16, 64, 256}) {
      c.craft.panels[0].cells_u = m;
      c.craft.panels[0].cells_v = m;
      const Solved s = solve_case(c);
      const double exact = s.exact.panels[0].lit_fraction;
      if (m == 16 && !(exact > 0.02 && exact < 0.98)) {
        partial = false;
        break;
      }
      const double bound = raster_lit_fraction_bound(s.c.craft.panels[0], 1, s.boundary[0]);
      const double diff = std::abs(s.ray1.panels[0].lit_fraction - exact);
      EXPECT_LE(diff, bound + kLitSlack) << s.c << ": M = N = " << m;
      EXPECT_LT(bound, 1.0) << s.c << ": M = N = " << m << " (capped bound)";
      if (previous_bound > 0.0) {
        EXPECT_GT(previous_bound / bound, 3.0) << s.c << ": M = N = " << m;
      }
      std::cout << "seed " << seed << " (" << c.kind << ") M = N = " << m << ": |diff| " << diff << ", bound " << bound
                << "\n";
      previous_bound = bound;
    }
    if (!partial) continue;
    wanted.erase(it);
    ++tested;
  }
  EXPECT_EQ(tested, 5);
}

// ---------------------------------------------------------------------------------------------
// 3. Per cell against a 64 x 64-sample ray trace.

TEST(CrossValidation, ExactCellsAgreeWithA64By64SampleTraceWithinEachCellsBound) {
  // Family cases of six kinds with a partial shadow and the Sun within 70 deg of the normal, panel 0
  // re-gridded to 12 x 8 cells (other panels to 2 x 2, they are traced too), k = 64: 393216 rays on
  // panel 0. Each cell: |ray - exact| <= cell_bound(.., k = 64, ..) + kLitSlack. Cells the boundary
  // misses have bound 0 and must agree exactly.
  constexpr int kSamples = 64;
  std::map<std::string, int> wanted = {{"box", 1},  {"tetrahedron", 1}, {"U of three boxes", 1},
                                       {"soup", 1}, {"two parts", 1},   {"second panel", 1}};
  int tested = 0;
  for (uint64_t seed = 0; seed < kFamilySize && !wanted.empty(); ++seed) {
    Case c = make_case(seed);
    const auto it = wanted.find(c.base_kind);
    if (it == wanted.end() || c.incidence_deg > 70.0) continue;
    c.craft.panels[0].cells_u = 12;
    c.craft.panels[0].cells_v = 8;
    for (size_t p = 1; p < c.craft.panels.size(); ++p) c.craft.panels[p].cells_u = c.craft.panels[p].cells_v = 2;
    ContourProjectionSolver projection(c.craft);
    const PanelIllumination exact = projection.solve(sun_toward(c.sun)).panels[0];
    if (!(exact.lit_fraction > 0.05 && exact.lit_fraction < 0.95)) continue;
    const Segments boundary = projection.last_shadow()[0].boundary_segments(c.craft.panels[0]);
    const PanelIllumination ray = EmbreeShadowSolver(c.craft, {kSamples, true}).solve(sun_toward(c.sun)).panels[0];
    int crossed = 0;
    double worst = 0.0, worst_bound = 0.0;
    for (int j = 0; j < 8; ++j) {
      for (int i = 0; i < 12; ++i) {
        const double bound = cell_bound(c.craft.panels[0], i, j, kSamples, boundary);
        const double e = exact.cell_lit_fraction[j * 12 + i];
        const double r = ray.cell_lit_fraction[j * 12 + i];
        EXPECT_LE(std::abs(r - e), bound + kLitSlack)
            << c << " cell (" << i << ", " << j << "): ray " << r << " exact " << e << " bound " << bound;
        crossed += bound > 0.0 ? 1 : 0;
        worst = std::max(worst, std::abs(r - e));
        worst_bound = std::max(worst_bound, bound);
      }
    }
    EXPECT_GT(crossed, 0) << c;
    std::cout << c.seed << " (" << c.kind << "): " << crossed
              << " of 96 cells crossed by the boundary, largest |ray - exact| " << worst
              << " (largest bound on a crossed cell " << worst_bound << ")\n";
    wanted.erase(it);
    ++tested;
  }
  EXPECT_EQ(tested, 6);
}

// ---------------------------------------------------------------------------------------------
// 4. The foundation issue's analytic cases: a 2 m x 2 m panel in z = 0 (u = x, v = y, lit side +z),
// so panel coordinates are (x, y) and a point p falls along the Sun d at p - (p_z / d_z) d.

constexpr double kFloorArea = 4.0;

using test::floor_panel;

Segments loop_segments(const Polygon2& polygon) {
  Segments s;
  for (size_t i = 0; i < polygon.size(); ++i) s.push_back({polygon[i], polygon[(i + 1) % polygon.size()]});
  return s;
}

// Shadowed fraction of each cell for a shadow polygon known in closed form, by Sutherland-Hodgman
// against each cell: independent of the solver's accumulation along the boundary.
std::vector<double> polygon_cells(const Polygon2& shadow, const Panel& panel) {
  std::vector<double> f;
  std::vector<Vec2> out, scratch;
  const double pu = panel.cell_length_m(), pv = panel.cell_width_m();
  for (int j = 0; j < panel.cells_v; ++j) {
    for (int i = 0; i < panel.cells_u; ++i) {
      clip_polygon_to_box(shadow, Box2(Vec2(i * pu, j * pv), Vec2((i + 1) * pu, (j + 1) * pv)), out, scratch);
      f.push_back(std::abs(ring_signed_area(out)) / (pu * pv));
    }
  }
  return f;
}

struct Analytic {
  std::string name;
  std::vector<TriangleMesh> parts;
  std::vector<Panel> extra_panels;
  Vec3 sun;
  Polygon2 shadow;  ///< the exact shadow on the floor, clipped to it (empty: none; the floor: all)
};

// (1) Unit cube centred at (1.6, 0.9, 2), Sun along the normal: its face [1.1, 2.1] x [0.4, 1.4],
//     clipped to the panel, [1.1, 2] x [0.4, 1.4], 0.9 m^2.
// (2) Sun behind the panel (and one in its plane): all dark, whatever the body does.
// (3) Body out of the way: beside the panel's Sun-ward prism and behind the panel: all lit.
// (4) A 3 x 3 x 0.5 slab centred over the panel at z = 2: covers it, all dark with the Sun in front.
// (5) Oblique Sun d = (0.5, 1, 1) / 1.5 through a vertical plate y = 1.5, 0.5 <= x <= 1.3,
//     0.25 <= z <= 0.75: (x, 1.5, z) falls at (x - 0.5 z, 1.5 - z), a parallelogram with corners
//     (0.125, 0.75), (0.925, 0.75), (1.175, 1.25), (0.375, 1.25): sides of 0.8 m, 0.5 m apart, 0.4 m^2.
// (6) The same parallelogram cast by a second panel in the plate's place (panel-on-panel).
// (7) An oblique box: 0.4 x 0.3 x 0.2 at (1, 1, 1), Sun (0.3, 0.2, 1): the hull of the projected
//     corners, a hexagon of area 0.12 + 0.06 * 0.3 + 0.08 * 0.2 = 0.154 m^2 (each lit face of area
//     A and normal f projects with area A f.d / n.d).
constexpr const char* kInPlane = "sun in the panel's plane";

std::vector<Analytic> analytic_cases() {
  std::vector<Analytic> cases;
  const Polygon2 whole = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  cases.push_back({"cube along the normal",
                   {TriangleMesh::box({1, 1, 1}, {1.6, 0.9, 2.0})},
                   {},
                   Vec3::UnitZ(),
                   {{1.1, 0.4}, {2.0, 0.4}, {2.0, 1.4}, {1.1, 1.4}}});
  cases.push_back({"sun straight behind", {TriangleMesh::box({1, 1, 1}, {1, 1, 2})}, {}, Vec3(0, 0, -1), whole});
  cases.push_back({"sun obliquely behind", {TriangleMesh::box({1, 1, 1}, {1, 1, 2})}, {}, Vec3(0.3, -0.2, -1), whole});
  cases.push_back({kInPlane, {TriangleMesh::box({1, 1, 1}, {1, 1, 2})}, {}, Vec3(1, 0, 0), whole});
  cases.push_back({"body out of the way",
                   {TriangleMesh::box({1, 1, 1}, {5, 5, 2}), TriangleMesh::box({1, 1, 1}, {1, 1, -2})},
                   {},
                   Vec3(0.1, 0.2, 1),
                   {}});
  cases.push_back(
      {"body covering the panel", {TriangleMesh::box({3, 3, 0.5}, {1, 1, 2})}, {}, Vec3(0.1, -0.1, 1), whole});
  const Polygon2 parallelogram = {{0.125, 0.75}, {0.925, 0.75}, {1.175, 1.25}, {0.375, 1.25}};
  const Vec3 oblique = Vec3(0.5, 1.0, 1.0) / 1.5;
  cases.push_back(
      {"oblique parallelogram (plate)",
       {TriangleMesh::from_triangles({{0.5, 1.5, 0.25}, {1.3, 1.5, 0.25}, {1.3, 1.5, 0.75}, {0.5, 1.5, 0.75}},
                                     {{0, 1, 2}, {0, 2, 3}})},
       {},
       oblique,
       parallelogram});
  // n = x cross z = -y: the plate faces away from the Sun, still blocks it.
  const Panel plate = Panel::from_corner("plate", Vec3(0.5, 1.5, 0.25), Vec3::UnitX(), Vec3::UnitZ(), 0.8, 0.5, 4, 4);
  cases.push_back({"oblique parallelogram (panel)", {}, {plate}, oblique, parallelogram});
  {
    const TriangleMesh box = TriangleMesh::box(Vec3(0.4, 0.3, 0.2), Vec3(1, 1, 1));
    std::vector<Vec2> pts, hexagon;
    for (const Vec3& p : box.vertices()) pts.emplace_back(p.x() - 0.3 * p.z(), p.y() - 0.2 * p.z());
    convex_hull(pts, hexagon);
    cases.push_back({"oblique box hexagon", {box}, {}, Vec3(0.3, 0.2, 1), hexagon});
  }
  return cases;
}

TEST(CrossValidation, AnalyticCasesAreExactAndTheRayTracerIsWithinItsBound) {
  const std::vector<Analytic> cases = analytic_cases();
  // Each worked shadow's area, from its own closed form, against the polygon it is written as.
  EXPECT_NEAR(std::abs(signed_area(cases[0].shadow)), 0.9, 1e-15);
  EXPECT_NEAR(std::abs(signed_area(cases[6].shadow)), 0.4, 1e-15);
  EXPECT_NEAR(std::abs(signed_area(cases[8].shadow)), 0.154, 1e-15);
  struct Grid {
    int m, n, k;
  };
  for (const Analytic& a : cases) {
    for (const Grid& g : {Grid{16, 16, 1}, Grid{50, 30, 1}, Grid{7, 9, 3}, Grid{128, 128, 2}}) {
      std::vector<Panel> panels = {floor_panel(g.m, g.n)};
      panels.insert(panels.end(), a.extra_panels.begin(), a.extra_panels.end());
      const Spacecraft craft = test::make_spacecraft(a.parts, panels);
      const Panel& floor = craft.panels[0];
      std::ostringstream label;
      label << a.name << ", " << g.m << " x " << g.n << " cells, k " << g.k;
      const bool dark = !(floor.normal().dot(a.sun) > 0.0);
      const double shadow_area = a.shadow.empty() ? 0.0 : std::abs(signed_area(a.shadow));

      ContourProjectionSolver projection(craft);
      const PanelIllumination exact = projection.solve(sun_toward(a.sun)).panels[0];
      // Projection: totals and every cell exact to 1e-9 of the panel area.
      const double tol = kAreaExactRel * kFloorArea;
      EXPECT_NEAR(exact.shadow_area_m2, shadow_area, tol) << label.str();
      EXPECT_NEAR(exact.lit_fraction, 1.0 - shadow_area / kFloorArea, tol / kFloorArea) << label.str();
      EXPECT_NEAR(cell_shadow_area(exact), shadow_area, tol) << label.str();
      const std::vector<double> cells =
          a.shadow.empty() ? std::vector<double>(floor.cell_count(), 0.0) : polygon_cells(a.shadow, floor);
      const double cell_area = kFloorArea / floor.cell_count();
      for (int c = 0; c < floor.cell_count(); ++c) {
        EXPECT_NEAR(exact.cell_lit_fraction[c], 1.0 - cells[c], tol / cell_area) << label.str() << " cell " << c;
      }
      // Ray tracer: within the bound of the analytic boundary (the panel's own border, where light
      // and shadow do not meet, left out as boundary_segments() does; none when all dark).
      Segments boundary;
      for (const auto& seg : loop_segments(a.shadow)) {
        const bool on_border = (seg[0].x() == seg[1].x() && (seg[0].x() == 0.0 || seg[0].x() == 2.0)) ||
                               (seg[0].y() == seg[1].y() && (seg[0].y() == 0.0 || seg[0].y() == 2.0));
        if (!on_border) boundary.push_back(seg);
      }
      const PanelIllumination ray = EmbreeShadowSolver(craft, {g.k, true}).solve(sun_toward(a.sun)).panels[0];
      const double bound = raster_lit_fraction_bound(floor, g.k, boundary);
      EXPECT_LE(std::abs(ray.lit_fraction - (1.0 - shadow_area / kFloorArea)), bound + kLitSlack)
          << label.str() << ": ray " << ray.lit_fraction << " bound " << bound;
      // The projection's boundary gives the same bound, up to its rounding.
      EXPECT_NEAR(raster_lit_fraction_bound(floor, g.k, projection.last_shadow()[0].boundary_segments(floor)), bound,
                  1e-9)
          << label.str();
      if (dark) {
        EXPECT_EQ(ray.lit_fraction, 0.0) << label.str();
      }
      if (boundary.empty()) {
        EXPECT_EQ(ray.lit_fraction, exact.lit_fraction) << label.str();
      }
    }
  }
}

TEST(CrossValidation, AnalyticCasesAreUnchangedByARigidMotionOfTheWholeScene) {
  // The same cases with body, panels and Sun moved together by a random rotation and a translation
  // of a few metres: the exact answer must not change (to 1e-9 of the panel area), and the ray tracer
  // stays within the bound of the projection's boundary.
  for (uint64_t seed = 0; seed < 4; ++seed) {
    Rng rng(1000 + seed);
    const Mat3 r = rng.rotation();
    const Vec3 t = rng.uniform_vec3(-5, 5);
    for (const Analytic& a : analytic_cases()) {
      // The Sun exactly in the plane is a set of measure zero: rounding in the rotation puts it on
      // either side, so that case does not survive a motion.
      if (a.name == kInPlane) continue;
      Spacecraft craft;
      for (size_t k = 0; k < a.parts.size(); ++k) {
        std::vector<Vec3> v = a.parts[k].vertices();
        for (Vec3& p : v) p = r * p + t;
        craft.parts.push_back({"part" + std::to_string(k), TriangleMesh::from_triangles(v, a.parts[k].faces())});
      }
      craft.panels.push_back(floor_panel(40, 24));
      for (const Panel& p : a.extra_panels) craft.panels.push_back(p);
      for (Panel& p : craft.panels) {
        p.origin_m = r * p.origin_m + t;
        p.u = r * p.u;
        p.v = r * p.v;
      }
      const Vec3 sun = r * a.sun.normalized();
      std::ostringstream label;
      label << "motion seed " << seed << ", " << a.name;
      const double shadow_area = a.shadow.empty() ? 0.0 : std::abs(signed_area(a.shadow));
      ContourProjectionSolver projection(craft);
      const PanelIllumination exact = projection.solve(sun_toward(sun)).panels[0];
      EXPECT_NEAR(exact.shadow_area_m2, shadow_area, kAreaExactRel * kFloorArea) << label.str();
      const PanelIllumination ray = EmbreeShadowSolver(craft).solve(sun_toward(sun)).panels[0];
      const double bound =
          raster_lit_fraction_bound(craft.panels[0], 1, projection.last_shadow()[0].boundary_segments(craft.panels[0]));
      EXPECT_LE(std::abs(ray.lit_fraction - exact.lit_fraction), bound + kLitSlack) << label.str();
    }
  }
}

// ---------------------------------------------------------------------------------------------
// 5. Grazing Sun with a shadow edge across the Sun's azimuth, refined.

TEST(CrossValidation, GrazingSunEdgeAcrossTheAzimuthStaysWithinTheBoundAtEveryGrid) {
  // The projection tests' slab x in [2.5, 3], y in [-1, 3], z in [0.001, 0.002] beside the floor,
  // Sun in the xz-plane at 89.9 deg from the normal (tan = 572.96): a point falls at x - z tan, so
  // the shadow is [x0, 2] x [0, 2] with x0 = 2.5 - 0.002 tan = 1.35409, lit 1 - (2 - x0) / 2 =
  // 0.677043. Its boundary inside the panel is the one segment x = x0, 0 <= y <= 2, which meets at
  // most M + 3 of the M^2 cells: |ray - exact| <= (M + 3) / M^2, 0.0164 at M = 64 down to 0.0040 at
  // M = 256. Cells farther than the float reach (here 64 u L / cos(89.9 deg) = 8.8e-3 m, L = 4 m)
  // from x = x0 are uniform and must agree exactly.
  //
  // This is where a sample that does not lie on the ray through its cell centre shows: a ray
  // started at the centre lifted by h along the panel's normal meets a plane at height z where the
  // ray from the centre itself would meet it at height z + h, i.e. h tan(incidence) = 573 h farther
  // upsun. The error that causes in the lit fraction does not shrink with the grid.
  const double theta = 89.9 * kDegToRad;
  const Vec3 sun(std::sin(theta), 0.0, std::cos(theta));
  const double x0 = 2.5 - 0.002 * std::tan(theta);
  const double exact_lit = 1.0 - (2.0 - x0) / 2.0;
  for (int m : {64, 128, 256}) {
    Spacecraft craft;
    craft.parts.push_back({"slab", TriangleMesh::box(Vec3(0.5, 4.0, 0.001), Vec3(2.75, 1.0, 0.0015))});
    craft.panels.push_back(floor_panel(m, m));
    ContourProjectionSolver projection(craft);
    const PanelIllumination exact = projection.solve(sun_toward(sun)).panels[0];
    ASSERT_NEAR(exact.lit_fraction, exact_lit, kAreaExactRel);
    const Segments boundary = projection.last_shadow()[0].boundary_segments(craft.panels[0]);
    ASSERT_EQ(boundary.size(), 1u);
    const double bound = raster_lit_fraction_bound(craft.panels[0], 1, boundary);
    EXPECT_NEAR(bound, (m + 3.0) / (static_cast<double>(m) * m), 1e-12);
    const PanelIllumination ray = EmbreeShadowSolver(craft).solve(sun_toward(sun)).panels[0];
    EXPECT_LE(std::abs(ray.lit_fraction - exact_lit), bound + kLitSlack)
        << "M = N = " << m << ": ray " << ray.lit_fraction << " exact " << exact_lit << " (ray - exact "
        << ray.lit_fraction - exact_lit << ") bound " << bound;
    const double reach = float_reach_m(craft, craft.panels[0], sun);
    const double pitch = 2.0 / m;
    int wrong = 0, first_wrong = -1;
    for (int i = 0; i < m; ++i) {
      const bool dark = i * pitch > x0 + reach;
      const bool lit = (i + 1) * pitch < x0 - reach;
      if (!dark && !lit) continue;
      for (int j = 0; j < m; ++j) {
        if (ray.cell_lit_fraction[j * m + i] != (lit ? 1.0 : 0.0)) {
          ++wrong;
          if (first_wrong < 0) first_wrong = i;
        }
      }
    }
    EXPECT_EQ(wrong, 0) << "M = N = " << m << ": uniform cells the ray tracer gets wrong, first in column "
                        << first_wrong << " (s from " << first_wrong * pitch << " m; shadow edge at " << x0 << " m)";
  }
}

// ---------------------------------------------------------------------------------------------
// 5. Receivers (issue 18): every body face group and panel side, and the SRP built on them, through
// compare_solvers(). The ray tracer samples each triangle of a receiver at the centres of n x n
// sub-triangles; a sample is wrong only where the exact boundary (the projection's
// last_face_boundary) crosses its sub-triangle, which triangle_sample_area_bound() counts. The
// same float caveat as for the panels holds (see the top of this file): the bound assumes each
// ray's verdict is the one of the line through its sample point, and the random scenes keep every
// part apart (gaps of 5 cm and more, far above the float reach) so no sample sits on a contact.

OpticalProperties random_optics(Rng& rng) {
  OpticalProperties o;
  o.specular = rng.uniform(0.0, 0.6);
  o.diffuse = rng.uniform(0.0, 1.0 - o.specular);
  return o;
}

struct FaceScene {
  Spacecraft craft;
  BodyFrameState state;
  double density = 400.0;
};

// A box bus with plates (two-sided), boxes and panels around it at random poses, none touching
// another (bounding spheres apart by >= 5 cm), optics on everything, a random centre of mass near
// the bus centre and a random Sun.
FaceScene random_face_scene(uint64_t seed) {
  Rng rng(seed * 0xD1B54A32D192ED03ULL + 7);
  FaceScene scene;
  Spacecraft& craft = scene.craft;
  const Vec3 bus = rng.uniform_vec3(0.6, 1.6);
  craft.parts.push_back({"bus", TriangleMesh::box(bus), false, random_optics(rng)});
  struct Sphere {
    Vec3 centre;
    double radius;
  };
  std::vector<Sphere> taken = {{Vec3::Zero(), 0.5 * bus.norm()}};
  // A centre for an object of bounding radius r: a random direction, out to beyond the bus, and
  // clear of everything placed so far.
  const auto place = [&](double r, Vec3& centre) {
    for (int attempt = 0; attempt < 50; ++attempt) {
      const Vec3 dir = rng.unit_vector();
      const double distance = 0.5 * bus.norm() + r + rng.uniform(0.05, 0.8);
      const Vec3 c = dir * distance;
      bool clear = true;
      for (const Sphere& s : taken) clear = clear && (c - s.centre).norm() > s.radius + r + 0.05;
      if (!clear) continue;
      taken.push_back({c, r});
      centre = c;
      return true;
    }
    return false;
  };
  // A rectangle of random sides a x b in [a_lo, a_hi] x [b_lo, b_hi] and random axes (its plane
  // spanned by r's first two columns), centred at c; none when no place was found.
  struct Rectangle {
    double a;
    double b;
    Mat3 r;
    Vec3 c;
  };
  const auto placed_rectangle = [&](double a_lo, double a_hi, double b_lo, double b_hi) -> std::optional<Rectangle> {
    Rectangle rect;
    rect.a = rng.uniform(a_lo, a_hi);
    rect.b = rng.uniform(b_lo, b_hi);
    rect.r = rng.rotation();
    if (!place(0.5 * std::hypot(rect.a, rect.b), rect.c)) return std::nullopt;
    return rect;
  };
  const int plates = rng.integer(0, 3);
  for (int k = 0; k < plates; ++k) {
    const std::optional<Rectangle> rect = placed_rectangle(0.2, 1.2, 0.2, 1.2);
    if (!rect) continue;
    const Vec3& c = rect->c;
    const Vec3 u = rect->r.col(0) * (0.5 * rect->a);
    const Vec3 v = rect->r.col(1) * (0.5 * rect->b);
    BodyPart part{"plate" + std::to_string(k), test::quad(c - u - v, c + u - v, c + u + v, c - u + v), true,
                  random_optics(rng)};
    craft.parts.push_back(std::move(part));
  }
  const int boxes = rng.integer(0, 3);
  for (int k = 0; k < boxes; ++k) {
    const Vec3 size = rng.uniform_vec3(0.1, 0.8);
    const Mat3 r = rng.rotation();
    Vec3 c;
    if (!place(0.5 * size.norm(), c)) continue;
    craft.parts.push_back({"box" + std::to_string(k), TriangleMesh::box(size, c, r), false, random_optics(rng)});
  }
  const int panels = rng.integer(1, 3);
  for (int k = 0; k < panels; ++k) {
    const std::optional<Rectangle> rect = placed_rectangle(0.5, 2.5, 0.3, 1.2);
    if (!rect) continue;
    const double length = rect->a, width = rect->b;
    const Mat3& r = rect->r;
    const Vec3& c = rect->c;
    Panel panel = Panel::from_corner("wing" + std::to_string(k), c - 0.5 * length * r.col(0) - 0.5 * width * r.col(1),
                                     r.col(0), r.col(1), length, width, 8, 8);
    panel.optical = random_optics(rng);
    panel.optical_back = random_optics(rng);
    craft.panels.push_back(std::move(panel));
  }
  craft.srp = SrpConfig{rng.uniform_vec3(-0.2, 0.2), std::nullopt};
  scene.state.sun_body = rng.unit_vector();
  // Mostly the scenario's default density, sometimes a finer one: the bound must hold at any n.
  scene.density = rng.chance(0.7) ? 400.0 : 2500.0;
  return scene;
}

constexpr int kFaceSceneCount = 200;

TEST(CrossValidation, RandomBodiesEveryFaceAndTheSrpWithinTheirBounds) {
  int partly_shaded = 0;
  int faces = 0;
  double worst_area = 0.0;  // largest |difference| / bound over the faces with a boundary
  double worst_force = 0.0;
  double worst_torque = 0.0;
  for (uint64_t seed = 1; seed <= kFaceSceneCount; ++seed) {
    const FaceScene scene = random_face_scene(seed);
    CompareOptions options;
    options.face_samples_per_m2 = scene.density;
    const Comparison c = compare_solvers(scene.craft, scene.state, options);
    ASSERT_EQ(c.faces.size(), make_receivers(scene.craft).size()) << "seed " << seed;
    for (const FaceComparison& f : c.faces) {
      ++faces;
      if (f.bound_m2 > 0.0) {
        ++partly_shaded;
        worst_area = std::max(worst_area, std::abs(f.difference_m2) / f.bound_m2);
      }
      EXPECT_LE(std::abs(f.difference_m2), f.bound_m2 + f.tolerance_m2)
          << "seed " << seed << " face " << f.name << ": ray " << f.raytrace_lit_m2 << " exact " << f.projection_lit_m2
          << " of " << f.area_m2 << " m^2, bound " << f.bound_m2 << " at " << scene.density << " per m^2";
      EXPECT_LE(f.centroid_distance_m, f.centroid_bound_m + f.tolerance_m)
          << "seed " << seed << " face " << f.name << ": centroid bound " << f.centroid_bound_m;
      // The bound can never say more than "anything": it is capped at the triangles' area.
      EXPECT_LE(f.bound_m2, f.area_m2 * (1.0 + 1e-12)) << "seed " << seed << " face " << f.name;
    }
    ASSERT_TRUE(c.srp) << "seed " << seed << ": every receiver has optics and the craft an srp block";
    EXPECT_LE(c.srp->force_difference_N, c.srp->force_bound_N + c.srp->force_tolerance_N)
        << "seed " << seed << ": force bound " << c.srp->force_bound_N;
    EXPECT_LE(c.srp->torque_difference_Nm, c.srp->torque_bound_Nm + c.srp->torque_tolerance_Nm)
        << "seed " << seed << ": torque bound " << c.srp->torque_bound_Nm;
    for (const PanelComparison& p : c.panels)
      EXPECT_TRUE(p.within()) << "seed " << seed << " panel " << p.name << ": ray " << p.lit_raytrace << " exact "
                              << p.lit_projection << " bound " << p.bound << ", " << p.interior_mismatches
                              << " interior cells differ";
    EXPECT_TRUE(c.within()) << "seed " << seed;
    if (c.srp->force_bound_N > 0.0) {
      worst_force = std::max(worst_force, c.srp->force_difference_N / c.srp->force_bound_N);
      worst_torque = std::max(worst_torque, c.srp->torque_difference_Nm / c.srp->torque_bound_Nm);
    }
  }
  // The family must exercise the bound, not only faces nothing shades.
  EXPECT_GE(partly_shaded, kFaceSceneCount / 2) << "of " << faces << " faces";
  std::cout << partly_shaded << " of " << faces << " faces partly shaded; largest share of its bound: area "
            << worst_area << ", SRP force " << worst_force << ", torque " << worst_torque << "\n";
}

TEST(CrossValidation, ACubeLitAlongAnAxisFeelsNoTorqueAboutItsCentre) {
  Spacecraft craft;
  OpticalProperties optics;
  optics.specular = 0.3;
  optics.diffuse = 0.4;
  craft.parts.push_back({"cube", TriangleMesh::box(Vec3(1.0, 1.0, 1.0)), false, optics});
  craft.srp = SrpConfig{Vec3::Zero(), std::nullopt};
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sign : {1.0, -1.0}) {
      BodyFrameState state;
      state.sun_body = sign * Vec3::Unit(axis);
      const Comparison c = compare_solvers(craft, state, CompareOptions{});
      ASSERT_TRUE(c.srp);
      const double scale = 0.5 * c.srp->projection_force_N.norm();  // |lever| |F| of the lit face
      ASSERT_GT(scale, 0.0);
      EXPECT_LE(c.srp->projection_torque_Nm.norm(), 1e-15 * scale) << "axis " << axis << " sign " << sign;
      EXPECT_LE(c.srp->raytrace_torque_Nm.norm(), 1e-15 * scale) << "axis " << axis << " sign " << sign;
      // Along the Sun only: the lit face's normal is the Sun's, so the force is -P A (1 + rs + 2 rd / 3) s.
      const double expected = c.srp->pressure_pa * (1.0 + optics.specular + 2.0 * optics.diffuse / 3.0);
      EXPECT_NEAR(c.srp->projection_force_N.dot(-state.sun_body), expected, 1e-12 * expected);
      EXPECT_TRUE(c.within());
    }
  }
}

TEST(CrossValidation, TheFaceBoundIsFarBelowTheFaceAreaOnAPartlyShadedFace) {
  // A 1.5 m x 1.5 m deck (the bus's +z face) with a 1 m square plate 0.3 m above it, the Sun 20 deg
  // off the deck's normal: the plate's shadow covers part of the deck, its edge crossing it.
  Spacecraft craft;
  craft.parts.push_back({"bus", TriangleMesh::box(Vec3(1.5, 1.5, 1.0))});
  craft.parts.push_back(
      {"plate", test::quad(Vec3(-0.2, -0.2, 0.8), Vec3(0.8, -0.2, 0.8), Vec3(0.8, 0.8, 0.8), Vec3(-0.2, 0.8, 0.8)), true});
  BodyFrameState state;
  const double tilt = 20.0 * kDegToRad;
  state.sun_body = Vec3(std::sin(tilt), 0.3 * std::sin(tilt), std::cos(tilt)).normalized();
  const std::vector<Receiver> receivers = make_receivers(craft);
  const auto deck = static_cast<size_t>(
      std::find_if(receivers.begin(), receivers.end(), [](const Receiver& r) { return r.name == "bus:+z"; }) -
      receivers.begin());
  ASSERT_LT(deck, receivers.size());
  const auto deck_at = [&](double density) {
    CompareOptions options;
    options.face_samples_per_m2 = density;
    const FaceComparison f = compare_solvers(craft, state, options).faces[deck];
    EXPECT_GT(f.projection_lit_m2, 0.2 * f.area_m2) << density;
    EXPECT_LT(f.projection_lit_m2, 0.8 * f.area_m2) << density;
    EXPECT_GT(f.bound_m2, 0.0) << density;
    EXPECT_LE(std::abs(f.difference_m2), f.bound_m2 + f.tolerance_m2) << density;
    return f;
  };
  // The ray tracer's own default, a 1 cm pitch: the bound is a few per cent of the deck.
  const FaceComparison fine = deck_at(RaytraceOptions{}.face_samples_per_m2);
  EXPECT_LT(fine.bound_m2, 0.1 * fine.area_m2);
  EXPECT_LT(fine.centroid_bound_m, 0.05);
  // The scenario's default, a 5 cm pitch, is ~5 times coarser (n = 22 against 107 here) and its
  // bound wider by about that (the per-segment terms that do not shrink with the pitch add a
  // little more): on this deck just over 10 %. A run's faces trade accuracy for rays, and compare
  // says by how much.
  const FaceComparison coarse = deck_at(SolverConfig{}.face_samples_per_m2);
  EXPECT_LT(coarse.bound_m2, 0.15 * coarse.area_m2);
  EXPECT_GT(coarse.bound_m2 / fine.bound_m2, 4.0);
  EXPECT_LT(coarse.bound_m2 / fine.bound_m2, 7.0);
  std::cout << "deck of " << fine.area_m2 << " m^2, exact lit " << fine.projection_lit_m2 << " m^2: bound "
            << fine.bound_m2 << " m^2 (ray error " << fine.difference_m2 << ") at " << RaytraceOptions{}.face_samples_per_m2
            << " per m^2, " << coarse.bound_m2 << " m^2 (ray error " << coarse.difference_m2 << ") at "
            << SolverConfig{}.face_samples_per_m2 << " per m^2\n";
}

TEST(CrossValidation, EarthLightOnEveryPanelSideIsWithinTheRaysBound) {
  // The default bus and wing, the Earth at 500 km (albedo 0.3 at a generic Sun, OLR 237 W/m^2),
  // nadir turned to four body directions: toward the wing's front past the bus, its back, along
  // the wing's plane (both sides see half the cap) and straight at the front. Where the bus hides
  // part of the cap from part of the wing, the rays' Earth grid (10 cm, >= 4 x 4 per triangle)
  // must stay within the bound compare_solvers() derives from the projection's exact boundary
  // along each direction, and that bound must be a small part of the side's irradiance.
  Spacecraft craft = test::bus_and_wing(8);
  craft.panels.push_back(Panel::from_corner("wing_my", Vec3(0.0, -2.55, -0.5), Vec3::UnitY(), Vec3::UnitZ(), 2.0, 1.0,
                                            8, 8));
  const EarthRadiation earth(std::make_shared<ConstantAlbedo>(0.3), std::make_shared<ConstantEmission>(237.0));
  const Vec3 r_sc = (kEarthRadiationRadius_m + 500e3) * Vec3::UnitX();
  const Vec3 r_sun = kAstronomicalUnit_m * Vec3(0.8, 0.5, 0.33).normalized();
  const DirectionalSource gcrf =
      earth.source_gcrf(EarthRadiationInput::at(Epoch::from_utc(2026, 6, 1, 0, 0, 0.0), r_sc, r_sun));
  int shaded_sides = 0;
  double worst_share = 0.0;  // largest |difference| / bound
  for (const Vec3& nadir : {Vec3(1.0, -1.0, 0.0), Vec3(-1.0, -1.0, 0.3), Vec3(0.0, 0.2, -1.0), Vec3(1.0, 0.0, 0.0)}) {
    SCOPED_TRACE(nadir.transpose());
    BodyFrameState state = sun_toward(test::default_sun());
    const Mat3 body_from_gcrf = Eigen::Quaterniond::FromTwoVectors(-Vec3::UnitX(), nadir.normalized()).toRotationMatrix();
    state.earth = gcrf.rotated(body_from_gcrf);
    const Comparison c = compare_solvers(craft, state, CompareOptions{});
    ASSERT_EQ(c.earth.size(), 2 * craft.panels.size());
    for (const EarthComparison& e : c.earth) {
      SCOPED_TRACE(e.name);
      EXPECT_TRUE(e.within()) << "difference " << e.difference << " bound " << e.bound;
      EXPECT_GE(e.projection.total_w_m2(), 0.0);
      if (e.bound.total_w_m2() > 0.0) {
        ++shaded_sides;
        // The bound is a worst case (every sub-triangle the boundary crosses counted wrong); at the
        // 10 cm grid it is up to ~15 % of the side's unshadowed light where the bus shades a wing,
        // while the rays' error stays below 5 % of the bound (printed below).
        EXPECT_LT(e.bound.total_w_m2(), 0.2 * e.unshadowed.total_w_m2());
        EXPECT_LE(e.projection.total_w_m2(), e.unshadowed.total_w_m2() * (1.0 + 1e-12));
        worst_share = std::max(worst_share, std::abs(e.difference.total_w_m2()) / e.bound.total_w_m2());
        std::cout << e.name << " at nadir " << nadir.transpose() << ": exact " << e.projection << ", rays "
                  << e.raytrace << ", bound " << e.bound << "\n";
      }
    }
    EXPECT_TRUE(c.within());
  }
  EXPECT_GE(shaded_sides, 3);  // the bus does shade the wings' Earth light in several attitudes
  std::cout << "largest share of its bound: " << worst_share << "\n";
  // Without an Earth source the comparison has no Earth rows.
  EXPECT_TRUE(compare_solvers(craft, sun_toward(test::default_sun()), CompareOptions{}).earth.empty());
}

}  // namespace
}  // namespace umbra
