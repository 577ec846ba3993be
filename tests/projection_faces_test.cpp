// ContourProjectionSolver's face receivers (SolveOptions::faces): the lit area and lit centroid of
// every body face group and panel side, exact to 1e-9 on analytic scenes (a cube alone, a plate
// over it, a non-convex part shading itself, a sheet's back, a panel's back, a panel over a panel),
// against an independent Clipper reference on seeded random scenes (with the exact boundary bounding
// a stratified sample's error), and faces off leaving the panels' results bit for bit.
#include "umbra/projection/contour_projection_solver.hpp"

#include "umbra/model/receiver.hpp"

#include <gtest/gtest.h>
#include <polyclipping/clipper.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <string>

#include "support/rng.hpp"
#include "support/scenes.hpp"

namespace umbra {
namespace {

// Analytic scenes have unit-size faces; the arithmetic is a few dozen rounded operations (~1e-15)
// and, where a shadow falls, Clipper's grid of 2^-41 of the face (~1e-12).
constexpr double kExact = 1e-9;

using test::polycube;
using test::quad;
using test::Rng;
using test::sun_toward;

SolveOptions faces_on() {
  SolveOptions o;
  o.cells = false;
  o.faces = true;
  return o;
}

TriangleMesh box_between(const Vec3& lo, const Vec3& hi) { return TriangleMesh::box(hi - lo, 0.5 * (lo + hi)); }

Spacecraft scene(std::vector<TriangleMesh> meshes, std::vector<Panel> panels = {}) {
  return test::make_spacecraft(std::move(meshes), std::move(panels));
}

int receiver_index(const ShadowSolver& solver, const std::string& name) {
  const auto& rs = solver.receivers();
  for (size_t r = 0; r < rs.size(); ++r) {
    if (rs[r].name == name) return static_cast<int>(r);
  }
  ADD_FAILURE() << "no receiver " << name;
  return 0;
}

const FaceIllumination& face(const Illumination& result, const ShadowSolver& solver, const std::string& name) {
  return result.faces[receiver_index(solver, name)];
}

void expect_vec_near(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR(a.x(), b.x(), tol);
  EXPECT_NEAR(a.y(), b.y(), tol);
  EXPECT_NEAR(a.z(), b.z(), tol);
}

// ---- analytic scenes --------------------------------------------------------------------------

TEST(ProjectionFaces, CubeAloneFacesTowardTheSunFullyLitOthersDarkNoSelfShadow) {
  ContourProjectionSolver solver(scene({TriangleMesh::box(Vec3(1.0, 1.0, 1.0))}));
  for (const Vec3& sun : {Vec3(1.0, 2.0, 3.0), Vec3(-0.3, 0.1, -2.0), Vec3(0.0, 0.0, 1.0), Vec3(1e-3, -1.0, 1e-4)}) {
    SCOPED_TRACE(sun.transpose());
    const Illumination result = solver.solve(sun_toward(sun), faces_on());
    ASSERT_EQ(result.faces.size(), 6u);
    for (size_t r = 0; r < result.faces.size(); ++r) {
      const FaceIllumination& f = result.faces[r];
      SCOPED_TRACE(f.name);
      EXPECT_NEAR(f.area_m2, 1.0, kExact);
      const bool toward = f.normal_body.dot(sun) > 0.0;
      EXPECT_NEAR(f.lit_area_m2, toward ? 1.0 : 0.0, kExact);
      expect_vec_near(f.lit_centroid_m, 0.5 * f.normal_body, kExact);  // the face's centre either way
      EXPECT_TRUE(solver.last_face_boundary()[r].empty());
    }
  }
}

TEST(ProjectionFaces, RotatedCubeDoesNotShadeItself) {
  const Mat3 rot = Eigen::AngleAxisd(0.7, Vec3(1.0, 2.0, -0.5).normalized()).toRotationMatrix();
  ContourProjectionSolver solver(scene({TriangleMesh::box(Vec3(1.0, 0.5, 2.0), Vec3(3.0, -1.0, 2.0), rot)}));
  Rng rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 sun = rng.unit_vector();
    const Illumination result = solver.solve(sun_toward(sun), faces_on());
    for (const FaceIllumination& f : result.faces) {
      const bool toward = f.normal_body.dot(sun) > 0.0;
      EXPECT_NEAR(f.lit_area_m2, toward ? f.area_m2 : 0.0, kExact) << f.name;
    }
  }
}

// The unit cube [-0.5, 0.5]^3 with a plate (an open quad, a second part) h above its top face over
// x in [-0.8, 0], y in [-0.2, 0.3]. The Sun at angle theta from +z toward +x shifts the plate's
// shadow by -h tan(theta) in x.
struct PlateOverCube {
  double h = 0.3;
  ContourProjectionSolver solver{scene({TriangleMesh::box(Vec3(1.0, 1.0, 1.0)),
                                        quad(Vec3(-0.8, -0.2, 0.8), Vec3(0.0, -0.2, 0.8), Vec3(0.0, 0.3, 0.8),
                                             Vec3(-0.8, 0.3, 0.8))})};
};

TEST(ProjectionFaces, PlateOverCubeSunAlongTheNormalAndOblique) {
  PlateOverCube s;
  for (double theta_deg : {0.0, 20.0, 35.0, -25.0}) {
    SCOPED_TRACE(theta_deg);
    const double th = theta_deg * std::numbers::pi / 180.0;
    const Vec3 sun(std::sin(th), 0.0, std::cos(th));
    const Illumination result = s.solver.solve(sun_toward(sun), faces_on());
    // Shadow on the top face: x in [-0.8, 0] - h tan(theta), cut to [-0.5, 0.5]; y in [-0.2, 0.3].
    const double shift = -s.h * std::tan(th);
    const double x0 = std::max(-0.8 + shift, -0.5), x1 = std::min(0.0 + shift, 0.5);
    const double shadow = (x1 - x0) * 0.5;
    const Vec2 shadow_centre(0.5 * (x0 + x1), 0.05);
    const FaceIllumination& top = face(result, s.solver, "part0:+z");
    EXPECT_NEAR(top.lit_area_m2, 1.0 - shadow, kExact);
    const Vec2 lit_xy = (Vec2::Zero() * 1.0 - shadow * shadow_centre) / (1.0 - shadow);
    expect_vec_near(top.lit_centroid_m, Vec3(lit_xy.x(), lit_xy.y(), 0.5), kExact);
    // The boundary: the shadow rectangle's sides inside the face, all in the face's plane.
    const auto& boundary = s.solver.last_face_boundary()[receiver_index(s.solver, "part0:+z")];
    double length = 0.0;
    for (const auto& seg : boundary) {
      EXPECT_NEAR(seg[0].z(), 0.5, kExact);
      EXPECT_NEAR(seg[1].z(), 0.5, kExact);
      length += (seg[1] - seg[0]).norm();
    }
    const double expected_length = (x1 < 0.5 - 1e-12 ? 0.5 : 0.0) + 2.0 * (x1 - x0);  // the x = x1 side and y = -0.2, 0.3
    EXPECT_NEAR(length, expected_length, kExact);
    // The plate's lit side and the cube's side faces see nothing of each other.
    EXPECT_NEAR(face(result, s.solver, "part1:+z").lit_area_m2, 0.8 * 0.5, kExact);
    if (theta_deg > 0.0) {
      EXPECT_NEAR(face(result, s.solver, "part0:+x").lit_area_m2, 1.0, kExact);
    }
    if (theta_deg < 0.0) {
      // The plate's overhang (x in [-0.8, -0.5], up to 0.3 out) shades the -x face's top, down to
      // z = 0.8 - 0.3 / tan|theta|.
      const double z0 = std::max(0.8 - 0.3 / std::tan(-th), -0.5);
      EXPECT_NEAR(face(result, s.solver, "part0:-x").lit_area_m2, 1.0 - 0.5 * std::max(0.5 - z0, 0.0), kExact);
    }
  }
}

TEST(ProjectionFaces, FaceFullyShadedHasNoLightAndKeepsItsCentroid) {
  ContourProjectionSolver solver(scene({TriangleMesh::box(Vec3(1.0, 1.0, 1.0)),
                                        quad(Vec3(-1, -1, 1), Vec3(1, -1, 1), Vec3(1, 1, 1), Vec3(-1, 1, 1))}));
  const Illumination result = solver.solve(sun_toward(Vec3(0.2, -0.1, 1.0)), faces_on());
  const FaceIllumination& top = face(result, solver, "part0:+z");
  EXPECT_NEAR(top.lit_area_m2, 0.0, kExact);
  expect_vec_near(top.lit_centroid_m, Vec3(0.0, 0.0, 0.5), kExact);
  EXPECT_TRUE(solver.last_face_boundary()[receiver_index(solver, "part0:+z")].empty());
  EXPECT_TRUE(solver.last_face_lit_polygons()[receiver_index(solver, "part0:+z")].empty());
}

// An L-shaped prism: a lower block x in [0, 2], z in [0, 1] and an upper one x in [0, 1], z in [1, 2]
// (y in [0, 1]). Its +z group has two planes: the floor z = 1 (x in [1, 2]) and the top z = 2. With
// the Sun tilted toward -x the upper block's wall (x = 1, height 1) shades the floor over
// x in [1, 1 + tan(theta)].
TEST(ProjectionFaces, NonConvexPartShadesItsOwnFloor) {
  ContourProjectionSolver solver(scene({polycube({{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}, 1.0, Vec3::Zero())}));
  ASSERT_NE(solver.occluder_path(0), OccluderPath::convex);
  for (double theta_deg : {0.0, 15.0, 30.0, 40.0}) {
    SCOPED_TRACE(theta_deg);
    const double th = theta_deg * std::numbers::pi / 180.0;
    const double t = std::tan(th);
    const Illumination result = solver.solve(sun_toward(Vec3(-std::sin(th), 0.0, std::cos(th))), faces_on());
    const FaceIllumination& up = face(result, solver, "part0:+z");
    EXPECT_NEAR(up.area_m2, 2.0, kExact);
    const double floor_lit = 1.0 - t;
    EXPECT_NEAR(up.lit_area_m2, 1.0 + floor_lit, kExact);
    // Top (centre (0.5, 0.5, 2), area 1) and the floor's lit strip (x in [1 + t, 2] at z = 1).
    const Vec3 expected = (Vec3(0.5, 0.5, 2.0) + floor_lit * Vec3(0.5 * (1.0 + t + 2.0), 0.5, 1.0)) / (1.0 + floor_lit);
    expect_vec_near(up.lit_centroid_m, expected, kExact);
    const auto& boundary = solver.last_face_boundary()[receiver_index(solver, "part0:+z")];
    if (theta_deg == 0.0) {
      EXPECT_TRUE(boundary.empty());
    } else {
      ASSERT_EQ(boundary.size(), 1u);  // the wall's shadow edge across the floor
      for (const Vec3& p : boundary[0]) expect_vec_near(Vec3(p.x(), 0.0, p.z()), Vec3(1.0 + t, 0.0, 1.0), kExact);
      EXPECT_NEAR((boundary[0][1] - boundary[0][0]).norm(), 1.0, kExact);
    }
    // The -x side (x = 0, z in [0, 2]) faces the Sun and nothing rises in front of it.
    if (theta_deg > 0.0) {
      EXPECT_NEAR(face(result, solver, "part0:-x").lit_area_m2, 2.0, kExact);
    }
  }
  // The Sun from +x and below: the lower block's step shades the upper +x wall (x = 1, z in [1, 2])
  // over z in [1, 1 + tan(phi)] (the step is 1 deep); the lower +x face (x = 2) is fully lit.
  const double phi = 20.0 * std::numbers::pi / 180.0;
  const Illumination result = solver.solve(sun_toward(Vec3(std::cos(phi), 0.0, -std::sin(phi))), faces_on());
  EXPECT_NEAR(face(result, solver, "part0:+x").lit_area_m2, 1.0 + (1.0 - std::tan(phi)), kExact);
}

// A two-sided sheet (z = 0, x, y in [0, 1], wound toward +z) receives on both sides; a box under it
// shades its back when the Sun is below.
TEST(ProjectionFaces, TwoSidedSheetBackShadedFromBelow) {
  Spacecraft craft = scene({quad(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)),
                            box_between(Vec3(0.2, 0.2, -1.0), Vec3(0.6, 0.6, -0.5))});
  craft.parts[0].two_sided = true;
  ContourProjectionSolver solver(craft);
  const Illumination result = solver.solve(sun_toward(Vec3(0.0, 0.0, -1.0)), faces_on());
  const FaceIllumination& back = face(result, solver, "part0:+z:back");
  EXPECT_NEAR(back.lit_area_m2, 1.0 - 0.16, kExact);
  const double c = (0.5 - 0.16 * 0.4) / 0.84;
  expect_vec_near(back.lit_centroid_m, Vec3(c, c, 0.0), kExact);
  EXPECT_NEAR(face(result, solver, "part0:+z").lit_area_m2, 0.0, kExact);
  // The Sun above: the front is lit whole, the box under the sheet is behind it.
  const Illumination above = solver.solve(sun_toward(Vec3(0.1, 0.2, 1.0)), faces_on());
  EXPECT_NEAR(face(above, solver, "part0:+z").lit_area_m2, 1.0, kExact);
  EXPECT_NEAR(face(above, solver, "part0:+z:back").lit_area_m2, 0.0, kExact);
}

// The floor panel (z = 0, 2 x 2, front +z) over a box x in [0.5, 1.5], y in [0.5, 1], z in [-1, -0.5]:
// with the Sun below at theta from -z toward +x the box's shadow on the back spans
// x in [0.5 - tan(theta), 1.5 - 0.5 tan(theta)] (heights 1 and 0.5 below the panel).
TEST(ProjectionFaces, PanelBackShadedByTheBody) {
  ContourProjectionSolver solver(scene({box_between(Vec3(0.5, 0.5, -1.0), Vec3(1.5, 1.0, -0.5))},
                                       {test::floor_panel(4, 4)}));
  for (double theta_deg : {0.0, 25.0}) {
    const double th = theta_deg * std::numbers::pi / 180.0;
    const double t = std::tan(th);
    const Illumination result = solver.solve(sun_toward(Vec3(std::sin(th), 0.0, -std::cos(th))), faces_on());
    const double x0 = 0.5 - t, x1 = 1.5 - 0.5 * t;
    const double shadow = (x1 - x0) * 0.5;
    const FaceIllumination& back = face(result, solver, "floor:back");
    EXPECT_NEAR(back.lit_area_m2, 4.0 - shadow, kExact);
    const Vec2 c = (4.0 * Vec2(1.0, 1.0) - shadow * Vec2(0.5 * (x0 + x1), 0.75)) / (4.0 - shadow);
    expect_vec_near(back.lit_centroid_m, Vec3(c.x(), c.y(), 0.0), kExact);
    EXPECT_NEAR(face(result, solver, "floor:front").lit_area_m2, 0.0, kExact);
    EXPECT_NEAR(result.panels[0].lit_area_m2, 0.0, kExact);  // the Sun is behind the panel itself
  }
}

// The floor panel with a second panel `cover` 0.5 above it over x in [0.5, 1], y in [0.5, 1.5].
TEST(ProjectionFaces, PanelFrontUnderAnotherPanel) {
  const Panel cover = Panel::from_corner("cover", Vec3(0.5, 0.5, 0.5), Vec3::UnitX(), Vec3::UnitY(), 0.5, 1.0, 1, 1);
  ContourProjectionSolver solver(scene({}, {test::floor_panel(4, 4), cover}));
  for (double theta_deg : {0.0, 30.0}) {
    const double th = theta_deg * std::numbers::pi / 180.0;
    const double shift = -0.5 * std::tan(th);
    const Illumination result = solver.solve(sun_toward(Vec3(std::sin(th), 0.0, std::cos(th))), faces_on());
    const FaceIllumination& front = face(result, solver, "floor:front");
    EXPECT_NEAR(front.lit_area_m2, 3.5, kExact);
    const Vec2 c = (4.0 * Vec2(1.0, 1.0) - 0.5 * Vec2(0.75 + shift, 1.0)) / 3.5;
    expect_vec_near(front.lit_centroid_m, Vec3(c.x(), c.y(), 0.0), kExact);
    EXPECT_NEAR(front.lit_area_m2, result.panels[0].lit_area_m2, kExact);  // the panel and its front agree
    EXPECT_NEAR(face(result, solver, "cover:front").lit_area_m2, 0.5, kExact);
    EXPECT_NEAR(face(result, solver, "cover:back").lit_area_m2, 0.0, kExact);
    EXPECT_NEAR(face(result, solver, "floor:back").lit_area_m2, 0.0, kExact);
    EXPECT_EQ(solver.last_face_boundary()[receiver_index(solver, "floor:front")].size(), 4u);
  }
}

// ---- an independent reference on random scenes --------------------------------------------------

// Each receiver triangle minus the union of every occluder triangle's part above the triangle's
// plane, projected along the Sun onto it: the definition of the shadow, with none of the solver's
// paths (no silhouettes, no convexity, no contour loops, no shared planes). Clipper directly, on a
// grid of 2^-40 of a window 3 m wider than the triangle each way, so the reference's rounding is
// ~1e-11 m per edge: the comparisons below allow 1e-8 m^2.
constexpr double kReferenceTol = 1e-8;

struct TriangleFrame {
  Vec3 o, u, v, n;
  Vec2 lo, hi;  // the window
  Vec2 at(const Vec3& x) const { return {(x - o).dot(u), (x - o).dot(v)}; }
};

std::vector<Vec2> clip_half_plane(const std::vector<Vec2>& in, int axis, double bound, bool keep_below) {
  std::vector<Vec2> out;
  for (size_t i = 0; i < in.size(); ++i) {
    const Vec2& a = in[i];
    const Vec2& b = in[(i + 1) % in.size()];
    const double da = keep_below ? bound - a[axis] : a[axis] - bound;
    const double db = keep_below ? bound - b[axis] : b[axis] - bound;
    if (da >= 0.0) out.push_back(a);
    if ((da >= 0.0) != (db >= 0.0)) out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

struct Reference {
  double area = 0.0;
  Vec3 moment = Vec3::Zero();
  std::vector<std::vector<Vec2>> occluders;  // of the last triangle, in its frame
  TriangleFrame frame;
};

class ReferenceFaces {
 public:
  ReferenceFaces(const Spacecraft& craft, const Vec3& sun) : sun_(sun) {
    eps_ = 1e-12 * craft.bounds().diagonal().norm();  // the solver's documented sun-side margin
    for (const BodyPart& part : craft.parts) {
      for (const auto& f : part.mesh.faces()) {
        occluders_.push_back({part.mesh.vertices()[f[0]], part.mesh.vertices()[f[1]], part.mesh.vertices()[f[2]]});
        owner_.push_back(-1);
      }
    }
    for (size_t k = 0; k < craft.panels.size(); ++k) {
      const auto c = craft.panels[k].corners();
      occluders_.push_back({c[0], c[1], c[2]});
      occluders_.push_back({c[0], c[2], c[3]});
      owner_.push_back(static_cast<int>(k));
      owner_.push_back(static_cast<int>(k));
    }
  }

  /// Lit area and first moment of one receiver triangle (wound along n); `skip_panel` is not an occluder.
  void add_triangle(const Triangle3& tri, const Vec3& n, int skip_panel, Reference& out) const {
    TriangleFrame& fr = out.frame;
    fr.o = tri[0];
    fr.n = n;
    fr.u = (tri[1] - tri[0]).normalized();
    fr.v = n.cross(fr.u);
    fr.lo = fr.hi = fr.at(tri[0]);
    for (const Vec3& x : tri) {
      fr.lo = fr.lo.cwiseMin(fr.at(x));
      fr.hi = fr.hi.cwiseMax(fr.at(x));
    }
    fr.lo -= Vec2::Constant(3.0);  // wide enough to hold every receiver of the random scenes whole
    fr.hi += Vec2::Constant(3.0);
    const double scale = std::ldexp(1.0, 40) / (fr.hi - fr.lo).maxCoeff();
    auto grid = [&](const std::vector<Vec2>& poly) {
      ClipperLib::Path p;
      for (const Vec2& q : poly) {
        p.emplace_back(std::llround((q.x() - fr.lo.x()) * scale), std::llround((q.y() - fr.lo.y()) * scale));
      }
      return p;
    };
    ClipperLib::Clipper clipper;
    std::vector<Vec2> subject = {fr.at(tri[0]), fr.at(tri[1]), fr.at(tri[2])};
    clipper.AddPath(grid(subject), ClipperLib::ptSubject, true);
    out.occluders.clear();
    const double cos_n = sun_.dot(n);
    for (size_t i = 0; i < occluders_.size(); ++i) {
      if (owner_[i] >= 0 && owner_[i] == skip_panel) continue;
      // Cut at h > eps in 3D, then project each point along the Sun onto the plane.
      std::vector<Vec3> cut;
      const Triangle3& t = occluders_[i];
      for (int k = 0; k < 3; ++k) {
        const Vec3& a = t[k];
        const Vec3& b = t[(k + 1) % 3];
        const double ha = (a - fr.o).dot(n) - eps_, hb = (b - fr.o).dot(n) - eps_;
        if (ha > 0.0) cut.push_back(a);
        if ((ha > 0.0) != (hb > 0.0)) cut.push_back(a + (b - a) * (ha / (ha - hb)));
      }
      if (cut.size() < 3) continue;
      std::vector<Vec2> poly;
      for (const Vec3& x : cut) poly.push_back(fr.at(x - sun_ * ((x - fr.o).dot(n) / cos_n)));
      for (int axis = 0; axis < 2; ++axis) {
        poly = clip_half_plane(poly, axis, fr.lo[axis], false);
        poly = clip_half_plane(poly, axis, fr.hi[axis], true);
      }
      if (poly.size() < 3) continue;
      double a2 = 0.0;
      for (size_t k = 0; k < poly.size(); ++k) {
        const Vec2& p = poly[k];
        const Vec2& q = poly[(k + 1) % poly.size()];
        a2 += p.x() * q.y() - q.x() * p.y();
      }
      if (a2 == 0.0) continue;
      if (a2 < 0.0) std::reverse(poly.begin(), poly.end());  // a face blocks light from either side
      clipper.AddPath(grid(poly), ClipperLib::ptClip, true);
      out.occluders.push_back(std::move(poly));
    }
    ClipperLib::Paths lit;
    clipper.Execute(ClipperLib::ctDifference, lit, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    for (const ClipperLib::Path& path : lit) {
      for (size_t k = 0; k < path.size(); ++k) {
        const Vec2 p(path[k].X / scale + fr.lo.x(), path[k].Y / scale + fr.lo.y());
        const auto& nq = path[(k + 1) % path.size()];
        const Vec2 q(nq.X / scale + fr.lo.x(), nq.Y / scale + fr.lo.y());
        const double cross = p.x() * q.y() - q.x() * p.y();
        out.area += 0.5 * cross;
        const Vec2 m = (p + q) * (cross / 6.0);
        out.moment += 0.5 * cross * fr.o + m.x() * fr.u + m.y() * fr.v;
      }
    }
  }

  /// Whether body-frame point x (on the triangle of the last add_triangle) is lit.
  static bool lit_at(const Reference& ref, const Vec3& x) {
    const Vec2 p = ref.frame.at(x);
    for (const auto& poly : ref.occluders) {
      bool inside = false;  // crossing number: the polygons are simple projections of triangle parts
      for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
        if ((poly[i].y() > p.y()) != (poly[j].y() > p.y()) &&
            p.x() < poly[j].x() + (poly[i].x() - poly[j].x()) * (p.y() - poly[j].y()) / (poly[i].y() - poly[j].y())) {
          inside = !inside;
        }
      }
      if (inside) return false;
    }
    return true;
  }

 private:
  Vec3 sun_;
  double eps_ = 0.0;
  std::vector<Triangle3> occluders_;
  std::vector<int> owner_;  // the panel an occluder triangle belongs to, or -1 for a body part
};

// A unit cube at the origin, 2-4 random boxes (rotated, some crossing the cube) and 2-3 random
// plates (some two-sided) around it, and one panel.
Spacecraft random_scene(Rng& rng) {
  std::vector<TriangleMesh> meshes = {TriangleMesh::box(Vec3(1.0, 1.0, 1.0))};
  const int boxes = 2 + static_cast<int>(rng.uniform(0.0, 3.0));
  for (int b = 0; b < boxes; ++b) {
    const Vec3 size = rng.uniform_vec3(0.1, 0.8);
    const Vec3 centre = rng.uniform_vec3(-1.3, 1.3);
    const Mat3 rot = rng.rotation();
    meshes.push_back(TriangleMesh::box(size, centre, rot));
  }
  const int plates = 2 + static_cast<int>(rng.uniform(0.0, 2.0));
  for (int p = 0; p < plates; ++p) {
    const Vec3 c = rng.uniform_vec3(-1.2, 1.2);
    const Vec3 a = rng.unit_vector();
    const Vec3 b = a.cross(rng.unit_vector()).normalized();
    const double la = rng.uniform(0.2, 0.7);
    const double lb = rng.uniform(0.2, 0.7);
    meshes.push_back(quad(c - la * a - lb * b, c + la * a - lb * b, c + la * a + lb * b, c - la * a + lb * b));
  }
  Spacecraft craft = scene(std::move(meshes));
  for (size_t p = craft.parts.size() - plates; p < craft.parts.size(); ++p) craft.parts[p].two_sided = rng.chance(0.5);
  const Vec3 u = rng.unit_vector();
  const Vec3 v = u.cross(rng.unit_vector()).normalized();
  const Vec2 corner = rng.uniform_vec2(-1.5, 0.5);
  const double length = rng.uniform(0.5, 1.5);
  const double width = rng.uniform(0.3, 1.0);
  craft.panels.push_back(Panel::from_corner("wing", Vec3(corner.x(), corner.y(), 0.8), u, v, length, width, 2, 2));
  return craft;
}

double distance_to_planes(const Vec3& p, const std::vector<Triangle3>& tris, const Vec3& n) {
  double best = std::numeric_limits<double>::infinity();
  for (const Triangle3& t : tris) best = std::min(best, std::abs((p - t[0]).dot(n)));
  return best;
}

TEST(ProjectionFaces, RandomScenesAgreeWithTheReferenceAndTheBoundaryBoundsSampling) {
  Rng rng(2024);
  int partial = 0, checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Spacecraft craft = random_scene(rng);
    ContourProjectionSolver solver(craft);
    for (int s = 0; s < 3; ++s) {
      const Vec3 sun = rng.unit_vector();
      SCOPED_TRACE(::testing::Message() << "trial " << trial << " sun " << sun.transpose());
      const Illumination result = solver.solve(sun_toward(sun), faces_on());
      const ReferenceFaces reference(craft, sun);
      const auto& receivers = solver.receivers();
      ASSERT_EQ(result.faces.size(), receivers.size());
      for (size_t r = 0; r < receivers.size(); ++r) {
        const FaceIllumination& f = result.faces[r];
        SCOPED_TRACE(f.name);
        Vec3 n;
        std::vector<Triangle3> tris;
        receiver_geometry(receivers[r], solver.panels(), n, tris);
        const int skip = receivers[r].kind == ReceiverKind::body_face ? -1 : receivers[r].index;
        const auto& boundary = solver.last_face_boundary()[r];
        if (n.dot(sun) <= 0.0) {
          EXPECT_EQ(f.lit_area_m2, 0.0);
          EXPECT_TRUE(boundary.empty());
          continue;
        }
        ++checked;
        Reference ref;
        double bound = 0.0, sampled = 0.0;
        for (const Triangle3& t : tris) {
          const double before = ref.area;
          reference.add_triangle(t, n, skip, ref);
          // A stratified sample of the triangle against the reference's own point test: off the exact
          // area by no more than the bound the solver's boundary gives.
          const double tri_area = 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).norm();
          const int k = triangle_subdivisions(tri_area, 400.0);
          std::vector<Vec3> samples;
          triangle_samples(t, k, samples);
          int lit = 0;
          for (const Vec3& x : samples) lit += ReferenceFaces::lit_at(ref, x) ? 1 : 0;
          const double tri_sampled = tri_area * lit / static_cast<double>(samples.size());
          const double tri_bound = triangle_sample_area_bound(t, k, boundary);
          EXPECT_LE(std::abs(tri_sampled - (ref.area - before)), tri_bound + kReferenceTol);
          sampled += tri_sampled;
          bound += tri_bound;
        }
        EXPECT_NEAR(f.lit_area_m2, ref.area, kReferenceTol);
        if (ref.area > 1e-3) {
          expect_vec_near(f.lit_centroid_m, ref.moment / ref.area, kReferenceTol / ref.area * 10.0);
        }
        const bool is_partial = ref.area > 1e-6 && ref.area < f.area_m2 - 1e-6;
        partial += is_partial ? 1 : 0;
        if (is_partial) {
          EXPECT_FALSE(boundary.empty());
        }
        for (const auto& seg : boundary) {
          for (const Vec3& p : seg) EXPECT_LE(distance_to_planes(p, tris, n), 1e-9);
          // Light on one side of the segment, shadow on the other (the random faces are flat, so the
          // last triangle's occluders stand for the whole plane): no edge between lit pieces.
          const Vec3 along = seg[1] - seg[0];
          if (along.norm() < 1e-6) continue;
          const Vec3 mid = 0.5 * (seg[0] + seg[1]);
          const Vec3 across = 1e-7 * along.cross(n).normalized();
          EXPECT_NE(ReferenceFaces::lit_at(ref, mid + across), ReferenceFaces::lit_at(ref, mid - across))
              << "segment " << seg[0].transpose() << " -> " << seg[1].transpose();
        }
        (void)sampled;
        (void)bound;
      }
    }
  }
  // The scenes must exercise partial shadows, not only fully lit and fully dark faces.
  EXPECT_GT(partial, checked / 10);
  std::printf("random scenes: %d lit receivers checked, %d partly shaded\n", checked, partial);
}

// ---- faces off, and the cost -------------------------------------------------------------------

TEST(ProjectionFaces, FacesOffLeavesFacesEmptyAndPanelsBitForBit) {
  ContourProjectionSolver with(test::bus_and_wing(16));
  ContourProjectionSolver without(test::bus_and_wing(16));
  Rng rng(5);
  for (int trial = 0; trial < 30; ++trial) {
    const BodyFrameState state = sun_toward(trial == 0 ? test::default_sun() : rng.unit_vector());
    SolveOptions off;
    const Illumination a = without.solve(state, off);
    SolveOptions on;
    on.faces = true;
    const Illumination b = with.solve(state, on);
    EXPECT_TRUE(a.faces.empty());
    EXPECT_TRUE(without.last_face_boundary().empty());
    EXPECT_EQ(b.faces.size(), with.receivers().size());
    ASSERT_EQ(a.panels.size(), b.panels.size());
    for (size_t k = 0; k < a.panels.size(); ++k) {
      EXPECT_EQ(a.panels[k].shadow_area_m2, b.panels[k].shadow_area_m2);
      EXPECT_EQ(a.panels[k].lit_area_m2, b.panels[k].lit_area_m2);
      EXPECT_EQ(a.panels[k].cell_lit_fraction, b.panels[k].cell_lit_fraction);
    }
    // And the same solver switched back to faces off forgets its faces.
    with.solve(state, off);
    EXPECT_TRUE(with.last_face_boundary().empty());
  }
}

}  // namespace
}  // namespace umbra
