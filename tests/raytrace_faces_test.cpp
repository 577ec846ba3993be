// Tests of EmbreeShadowSolver's receivers (SolveOptions::faces) against shadows worked out by hand.
//
// The body is the unit cube TriangleMesh::box({1, 1, 1}) about the origin (faces at +-0.5), each
// receiver is sampled at the centroids of n x n sub-triangles of each of its triangles, and a
// sampled lit area may differ from the exact one only by triangle_sample_area_bound() of the exact
// shadow boundary: every partly shaded case asserts that bound, summed over the receiver's
// triangles. A face nothing shades is lit over exactly its area, a face everything shades not at all.

#include "umbra/raytrace/embree_shadow_solver.hpp"

#include "umbra/model/error.hpp"
#include "umbra/model/srp.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "support/allocation_counter.hpp"
#include "support/scenes.hpp"

namespace umbra {
namespace {

using test::make_spacecraft;
using test::quad;
using test::sun_toward;

using Boundary = std::vector<std::array<Vec3, 2>>;

const SolveOptions kFaces{true, true};

TriangleMesh unit_cube() { return TriangleMesh::box(Vec3(1.0, 1.0, 1.0)); }

/// The plate above the cube: z = 1, 0 <= x <= 0.9, |y| <= 0.6, wound toward +z. Straight down the
/// normal it shades the top face's half x >= 0; with the Sun toward (0.2, 0, 1) a point (x, y, 1)
/// casts its shadow on z = 0.5 at x - 0.1, so the top face is shaded for x >= -0.1 (lit 0.4 m^2),
/// and the +x face's rays, which reach z = 1 at x = 0.5 + 0.2 (1 - z) in [0.6, 0.8], all meet it.
TriangleMesh plate() { return quad({0.0, -0.6, 1.0}, {0.9, -0.6, 1.0}, {0.9, 0.6, 1.0}, {0.0, 0.6, 1.0}); }

const Vec3 kObliqueSun = Vec3(0.2, 0.0, 1.0).normalized();

size_t receiver_index(const ShadowSolver& solver, const std::string& name) {
  const auto& receivers = solver.receivers();
  const auto it = std::find_if(receivers.begin(), receivers.end(), [&](const Receiver& r) { return r.name == name; });
  EXPECT_NE(it, receivers.end()) << name;
  return static_cast<size_t>(it - receivers.begin());
}

bool has_receiver(const ShadowSolver& solver, const std::string& name) {
  const auto& receivers = solver.receivers();
  return std::any_of(receivers.begin(), receivers.end(), [&](const Receiver& r) { return r.name == name; });
}

/// The receiver's triangles as the solver samples them (a panel side's from its scenario pose).
std::vector<Triangle3> geometry(const ShadowSolver& solver, size_t r) {
  Vec3 normal;
  std::vector<Triangle3> tris;
  receiver_geometry(solver.receivers()[r], solver.panels(), normal, tris);
  return tris;
}

/// The sampled lit area's error bound: triangle_sample_area_bound() over the receiver's triangles.
double area_bound(const ShadowSolver& solver, size_t r, const Boundary& boundary, double density) {
  double bound = 0.0;
  for (const Triangle3& tri : geometry(solver, r)) {
    const double area = 0.5 * (tri[1] - tri[0]).cross(tri[2] - tri[0]).norm();
    bound += triangle_sample_area_bound(tri, triangle_subdivisions(area, density), boundary);
  }
  return bound;
}

/// The lit centroid's error bound, given the area bound delta of the exact lit area A and centroid c.
///
/// Only the sub-triangles the exact boundary passes through can be wrong (their total area is at
/// most delta); every other one is wholly lit or wholly dark, and a wholly lit one contributes its
/// area at its centroid, exactly its share of the exact moment. So the sampled moment M_s and area
/// A_s satisfy |M_s - A_s c| <= delta R, R the largest distance from c to a point of those
/// sub-triangles: each lies within one sub-triangle edge h of the boundary, whose points are no
/// farther from c than its farthest endpoint. Then |M_s / A_s - c| <= delta R / (A - delta).
double centroid_bound(const ShadowSolver& solver, size_t r, const Boundary& boundary, double density, double exact_area,
                      const Vec3& exact_centroid) {
  const double delta = area_bound(solver, r, boundary, density);
  double h = 0.0;
  for (const Triangle3& tri : geometry(solver, r)) {
    const double area = 0.5 * (tri[1] - tri[0]).cross(tri[2] - tri[0]).norm();
    const double longest = std::max({(tri[1] - tri[0]).norm(), (tri[2] - tri[1]).norm(), (tri[0] - tri[2]).norm()});
    h = std::max(h, longest / triangle_subdivisions(area, density));
  }
  double reach = 0.0;
  for (const auto& segment : boundary) {
    for (const Vec3& end : segment) reach = std::max(reach, (end - exact_centroid).norm());
  }
  return delta * (reach + h) / (exact_area - delta);
}

void expect_fully_lit(const FaceIllumination& face) {
  EXPECT_EQ(face.lit_area_m2, face.area_m2) << face.name;
  EXPECT_EQ(face.lit_fraction, 1.0) << face.name;
}

void expect_dark(const ShadowSolver& solver, const Illumination& result, size_t r) {
  const FaceIllumination& face = result.faces[r];
  EXPECT_EQ(face.lit_area_m2, 0.0) << face.name;
  EXPECT_EQ(face.lit_fraction, 0.0) << face.name;
  const std::vector<Triangle3> tris = geometry(solver, r);
  EXPECT_EQ(face.lit_centroid_m, triangles_centroid(tris)) << face.name;
}

/// Every receiver bit for bit: lit area, fraction and centroid.
void expect_same_faces(const Illumination& a, const Illumination& b) {
  ASSERT_EQ(a.faces.size(), b.faces.size());
  for (size_t r = 0; r < a.faces.size(); ++r) {
    EXPECT_EQ(a.faces[r].lit_area_m2, b.faces[r].lit_area_m2) << a.faces[r].name;
    EXPECT_EQ(a.faces[r].lit_fraction, b.faces[r].lit_fraction) << a.faces[r].name;
    EXPECT_EQ(a.faces[r].lit_centroid_m, b.faces[r].lit_centroid_m) << a.faces[r].name;
  }
}

// ---------------------------------------------------------------------------------------------

TEST(RaytraceFaces, OptionsAreCheckedAndPrinted) {
  const Spacecraft craft = make_spacecraft({unit_cube()}, {});
  EXPECT_EQ(RaytraceOptions{}.face_samples_per_m2, 10000.0);
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    RaytraceOptions options;
    options.face_samples_per_m2 = bad;
    EXPECT_THROW(EmbreeShadowSolver(craft, options), InternalError) << bad;
  }
  std::ostringstream text;
  text << RaytraceOptions{};
  EXPECT_NE(text.str().find("face_samples_per_m2=10000"), std::string::npos) << text.str();
}

TEST(RaytraceFaces, CubeAloneIsLitExactlyOnTheFacesTowardTheSun) {
  // Traced (cull off) and culled (nothing can reach a convex part's own faces): the same answer.
  for (const bool cull : {false, true}) {
    RaytraceOptions options;
    options.cull = cull;
    EmbreeShadowSolver solver(make_spacecraft({unit_cube()}, {}), options);
    const Illumination result = solver.solve(sun_toward({0.3, -0.5, 0.8}), kFaces);
    ASSERT_EQ(result.faces.size(), 6u);
    for (size_t r = 0; r < result.faces.size(); ++r) {
      const FaceIllumination& face = result.faces[r];
      EXPECT_EQ(face.area_m2, 1.0) << face.name;
      if (face.name == "part0:+x" || face.name == "part0:-y" || face.name == "part0:+z") {
        expect_fully_lit(face);
        EXPECT_LT((face.lit_centroid_m - 0.5 * face.normal_body).norm(), 1e-12) << face.name;
      } else {
        expect_dark(solver, result, r);
      }
    }
    // 0.5 m^2 triangles: n = ceil(sqrt(5000)) = 71; culled, none.
    EXPECT_EQ(solver.last_face_ray_count(), cull ? 0 : 3 * 2 * 71 * 71) << "cull " << cull;
  }
}

TEST(RaytraceFaces, TheCullTracesOnlyReceiversAnOccluderCanReachAndChangesNoArea) {
  // The plate over the cube's top (x in [0, 0.9]): the Sun from -x lights the -x face, which the plate
  // cannot reach (it lies behind that face's plane): culled; the others are traced.
  const Spacecraft craft = make_spacecraft({unit_cube(), plate()}, {});
  const BodyFrameState sun = sun_toward({-0.3, 0.2, 1.0});
  RaytraceOptions all;
  all.cull = false;
  EmbreeShadowSolver traced(craft, all), culled(craft);
  const Illumination a = traced.solve(sun, kFaces), b = culled.solve(sun, kFaces);
  ASSERT_EQ(a.faces.size(), b.faces.size());
  for (size_t r = 0; r < a.faces.size(); ++r) {
    EXPECT_EQ(a.faces[r].lit_area_m2, b.faces[r].lit_area_m2) << a.faces[r].name;
    EXPECT_LT((a.faces[r].lit_centroid_m - b.faces[r].lit_centroid_m).norm(), 1e-12) << a.faces[r].name;
  }
  EXPECT_GT(culled.last_face_ray_count(), 0);
  EXPECT_LT(culled.last_face_ray_count(), traced.last_face_ray_count());
}

TEST(RaytraceFaces, SunAlongZLightsTheTopFaceOnly) {
  EmbreeShadowSolver solver(make_spacecraft({unit_cube()}, {}));
  const Illumination result = solver.solve(sun_toward(Vec3::UnitZ()), kFaces);
  const size_t top = receiver_index(solver, "part0:+z");
  EXPECT_EQ(result.faces[top].lit_area_m2, 1.0);
  EXPECT_LT((result.faces[top].lit_centroid_m - Vec3(0.0, 0.0, 0.5)).norm(), 1e-12);
  for (size_t r = 0; r < result.faces.size(); ++r) {
    if (r != top) expect_dark(solver, result, r);  // the sides have the Sun in their plane
  }
}

/// The top face's half in the plate's shadow, its centroid, and the sign of its SRP torque.
void expect_half_covered(const Vec3& sun, double edge_x) {
  Spacecraft craft = make_spacecraft({unit_cube(), plate()}, {});
  craft.parts[0].optical = OpticalProperties{0.2, 0.3};
  const double density = RaytraceOptions{}.face_samples_per_m2;
  EmbreeShadowSolver solver(craft);
  const Illumination result = solver.solve(sun_toward(sun), kFaces);
  const size_t top = receiver_index(solver, "part0:+z");
  const FaceIllumination& face = result.faces[top];

  // Lit: x in [-0.5, edge_x], the shadow's edge the segment x = edge_x across the face.
  const double exact_area = edge_x + 0.5;
  const Vec3 exact_centroid(0.5 * (edge_x - 0.5), 0.0, 0.5);
  const Boundary boundary = {{Vec3(edge_x, -0.5, 0.5), Vec3(edge_x, 0.5, 0.5)}};
  const double bound = area_bound(solver, top, boundary, density);
  EXPECT_LE(std::abs(face.lit_area_m2 - exact_area), bound) << face.lit_area_m2 << " bound " << bound;
  EXPECT_LT(bound, 0.02);  // the bounds themselves are tight enough to mean something
  const double c_bound = centroid_bound(solver, top, boundary, density, exact_area, exact_centroid);
  EXPECT_LE((face.lit_centroid_m - exact_centroid).norm(), c_bound)
      << face.lit_centroid_m.transpose() << " bound " << c_bound;
  EXPECT_LT(c_bound, 0.05);
  // The plate itself is in full sun.
  expect_fully_lit(result.faces[receiver_index(solver, "part1:+z")]);

  // The light pushes the lit half (x < 0) down: a torque about the cube's centre of negative y.
  SpacecraftSrp srp;
  spacecraft_srp(solver.receivers(), result, sun, 4.56e-6, Vec3::Zero(), srp);
  ASSERT_TRUE(srp.receivers[top].has_value());
  const SrpForce exact =
      flat_plate_srp(exact_area, Vec3::UnitZ(), sun, exact_centroid, *craft.parts[0].optical, 4.56e-6, Vec3::Zero());
  EXPECT_LT(exact.torque_Nm.y(), 0.0);
  EXPECT_LT(srp.receivers[top]->torque_Nm.y(), 0.0);
  // |T_s - T| <= |c_s - c| |F_s| + |c| |F_s - F|, with F proportional to the lit area.
  const double f_error = exact.force_N.norm() * bound / exact_area;
  const double t_bound = c_bound * srp.receivers[top]->force_N.norm() + exact_centroid.norm() * f_error;
  EXPECT_LE((srp.receivers[top]->torque_Nm - exact.torque_Nm).norm(), t_bound);
}

TEST(RaytraceFaces, PlateShadesHalfTheTopFaceStraightDown) { expect_half_covered(Vec3::UnitZ(), 0.0); }

TEST(RaytraceFaces, PlateShadesTheTopFaceObliquely) { expect_half_covered(kObliqueSun, -0.1); }

TEST(RaytraceFaces, FaceInTheShadowIsDarkAtItsCentroid) {
  EmbreeShadowSolver solver(make_spacecraft({unit_cube(), plate()}, {}));
  const Illumination result = solver.solve(sun_toward(kObliqueSun), kFaces);
  const size_t side = receiver_index(solver, "part0:+x");
  EXPECT_GT(std::cos(result.faces[side].incidence_rad), 0.0);  // the Sun is in front of it
  expect_dark(solver, result, side);
  EXPECT_EQ(result.faces[side].lit_centroid_m, Vec3(0.5, 0.0, 0.0));
}

TEST(RaytraceFaces, BackOfAnOpenSheetReceivesOnlyWhenTwoSided) {
  const TriangleMesh sheet = quad({-0.5, -0.5, 0.0}, {0.5, -0.5, 0.0}, {0.5, 0.5, 0.0}, {-0.5, 0.5, 0.0});
  {
    EmbreeShadowSolver solver(make_spacecraft({sheet}, {}));
    EXPECT_FALSE(has_receiver(solver, "part0:+z:back"));
    ASSERT_EQ(solver.receivers().size(), 1u);
    const Illumination below = solver.solve(sun_toward(-Vec3::UnitZ()), kFaces);
    expect_dark(solver, below, 0);
  }
  Spacecraft craft = make_spacecraft({sheet}, {});
  craft.parts[0].two_sided = true;
  EmbreeShadowSolver solver(craft);
  const size_t front = receiver_index(solver, "part0:+z");
  const size_t back = receiver_index(solver, "part0:+z:back");
  const Illumination below = solver.solve(sun_toward(Vec3(0.1, 0.2, -1.0)), kFaces);
  expect_fully_lit(below.faces[back]);
  EXPECT_EQ(below.faces[back].normal_body, -Vec3::UnitZ());
  EXPECT_LT(below.faces[back].lit_centroid_m.norm(), 1e-12);
  expect_dark(solver, below, front);
  const Illumination above = solver.solve(sun_toward(Vec3(0.1, 0.2, 1.0)), kFaces);
  expect_fully_lit(above.faces[front]);
  expect_dark(solver, above, back);
}

// The panel beside the cube: the plane x = 0 from (0, 0.55, -0.4), u = +y, v = +z, 2 m x 0.8 m,
// front normal +x. With the Sun toward (-1, -1, 0) / sqrt(2) a back point (0, y, z) sends its ray
// through the cube (x in [-0.5, 0], |z| < 0.5) for y <= 0.5 + 0.5 = 1: the back is lit for
// y in [1, 2.55], 1.24 m^2 at (0, 1.775, 0). With the Sun toward (1, 1, 0) / sqrt(2) the panel's
// front is in full sun and it shades the cube's +y face: a point (x, 0.5, z), x < 0, crosses
// x = 0 at y = 0.5 - x, on the panel for x <= -0.05 and |z| <= 0.4; lit 1 - 0.45 * 0.8 = 0.64 m^2.
Panel side_panel() {
  return Panel::from_corner("wing", Vec3(0.0, 0.55, -0.4), Vec3::UnitY(), Vec3::UnitZ(), 2.0, 0.8, 8, 4);
}

TEST(RaytraceFaces, PanelBackLitFromBehindAndShadedByTheBody) {
  const double density = RaytraceOptions{}.face_samples_per_m2;
  EmbreeShadowSolver solver(make_spacecraft({unit_cube()}, {side_panel()}));
  const Illumination result = solver.solve(sun_toward({-1.0, -1.0, 0.0}), kFaces);
  const size_t front = receiver_index(solver, "wing:front");
  const size_t back = receiver_index(solver, "wing:back");
  expect_dark(solver, result, front);
  EXPECT_EQ(result.panels[0].lit_area_m2, 0.0);  // its cells face away from the Sun
  const double exact_area = 1.55 * 0.8;
  const Vec3 exact_centroid(0.0, 1.775, 0.0);
  const Boundary boundary = {{Vec3(0.0, 1.0, -0.4), Vec3(0.0, 1.0, 0.4)}};
  const double bound = area_bound(solver, back, boundary, density);
  EXPECT_LE(std::abs(result.faces[back].lit_area_m2 - exact_area), bound)
      << result.faces[back].lit_area_m2 << " bound " << bound;
  const double c_bound = centroid_bound(solver, back, boundary, density, exact_area, exact_centroid);
  EXPECT_LE((result.faces[back].lit_centroid_m - exact_centroid).norm(), c_bound)
      << result.faces[back].lit_centroid_m.transpose() << " bound " << c_bound;
  // The body's faces toward the Sun: the panel is behind them.
  expect_fully_lit(result.faces[receiver_index(solver, "part0:-x")]);
  expect_fully_lit(result.faces[receiver_index(solver, "part0:-y")]);
}

TEST(RaytraceFaces, PanelFrontInSunShadesTheBody) {
  const double density = RaytraceOptions{}.face_samples_per_m2;
  EmbreeShadowSolver solver(make_spacecraft({unit_cube()}, {side_panel()}));
  const Illumination result = solver.solve(sun_toward({1.0, 1.0, 0.0}), kFaces);
  expect_fully_lit(result.faces[receiver_index(solver, "wing:front")]);  // not blocked by itself
  expect_dark(solver, result, receiver_index(solver, "wing:back"));
  EXPECT_EQ(result.panels[0].lit_fraction, 1.0);
  const size_t side = receiver_index(solver, "part0:+y");
  const double exact_area = 1.0 - 0.45 * 0.8;
  const Boundary boundary = {{Vec3(-0.05, 0.5, -0.4), Vec3(-0.05, 0.5, 0.4)},
                             {Vec3(-0.5, 0.5, -0.4), Vec3(-0.05, 0.5, -0.4)},
                             {Vec3(-0.5, 0.5, 0.4), Vec3(-0.05, 0.5, 0.4)}};
  const double bound = area_bound(solver, side, boundary, density);
  EXPECT_LE(std::abs(result.faces[side].lit_area_m2 - exact_area), bound)
      << result.faces[side].lit_area_m2 << " bound " << bound;
  // The lit part: the face (1 m^2 at x = 0) minus the shadow (0.36 m^2 at x = -0.275).
  const Vec3 exact_centroid((0.0 - 0.36 * -0.275) / exact_area, 0.5, 0.0);
  const double c_bound = centroid_bound(solver, side, boundary, density, exact_area, exact_centroid);
  EXPECT_LE((result.faces[side].lit_centroid_m - exact_centroid).norm(), c_bound)
      << result.faces[side].lit_centroid_m.transpose() << " bound " << c_bound;
  expect_fully_lit(result.faces[receiver_index(solver, "part0:+x")]);
}

TEST(RaytraceFaces, SteeredPanelIsSampledAtItsPose) {
  // Lifted 5 m, the panel is out of the cube's reach: its back is in full sun where it now is.
  EmbreeShadowSolver solver(make_spacecraft({unit_cube()}, {side_panel()}));
  BodyFrameState state = sun_toward({-1.0, -1.0, 0.0});
  state.panel_poses = {Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, 5.0))};
  const Illumination result = solver.solve(state, kFaces);
  const FaceIllumination& back = result.faces[receiver_index(solver, "wing:back")];
  expect_fully_lit(back);
  EXPECT_LT((back.lit_centroid_m - Vec3(0.0, 1.55, 5.0)).norm(), 1e-12);
  EXPECT_EQ(back.normal_body, -Vec3::UnitX());
}

TEST(RaytraceFaces, SameBitsForAnyThreadCountAndSingleRays) {
  const Spacecraft craft = make_spacecraft({unit_cube(), plate()}, {side_panel()});
  RaytraceOptions options;
  options.face_samples_per_m2 = 1e5;  // ~4e5 rays: many tasks
  const BodyFrameState state = sun_toward({0.3, 0.4, 1.0});
  Illumination one;
  Illumination four;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    EmbreeShadowSolver solver(craft, options);
    one = solver.solve(state, kFaces);
    EXPECT_GT(solver.last_face_ray_count(), 100000);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 4);
    EmbreeShadowSolver solver(craft, options);
    four = solver.solve(state, kFaces);
  }
  expect_same_faces(one, four);
  options.use_packets = false;
  EmbreeShadowSolver single(craft, options);
  expect_same_faces(one, single.solve(state, kFaces));
  // Something is shaded, so the comparison is not of trivial answers.
  const size_t top = receiver_index(single, "part0:+z");
  EXPECT_GT(one.faces[top].lit_fraction, 0.1);
  EXPECT_LT(one.faces[top].lit_fraction, 0.9);
}

TEST(RaytraceFaces, FacesOffLeavesFacesEmptyAndPanelsUnchanged) {
  EmbreeShadowSolver solver(make_spacecraft({unit_cube()}, {side_panel()}));
  const BodyFrameState state = sun_toward({-0.5, -1.0, 0.3});
  const Illumination with = solver.solve(state, kFaces);
  const Illumination without = solver.solve(state, SolveOptions{true, false});
  EXPECT_TRUE(without.faces.empty());
  EXPECT_EQ(solver.last_face_ray_count(), 0);
  EXPECT_FALSE(with.faces.empty());
  ASSERT_EQ(with.panels.size(), without.panels.size());
  for (size_t p = 0; p < with.panels.size(); ++p) {
    EXPECT_EQ(with.panels[p].shadow_area_m2, without.panels[p].shadow_area_m2);
    EXPECT_EQ(with.panels[p].lit_area_m2, without.panels[p].lit_area_m2);
    EXPECT_EQ(with.panels[p].cell_lit_fraction, without.panels[p].cell_lit_fraction);
  }
}

TEST(RaytraceFaces, StepsWithFacesDoNotAllocate) {
  EmbreeShadowSolver solver(make_spacecraft({unit_cube(), plate()}, {side_panel()}));
  BodyFrameState state = sun_toward({0.3, 0.4, 1.0});
  Illumination out;
  solver.solve(state, kFaces, out);  // warm-up sizes every buffer
  const long long before = test::allocation_count();
  for (int k = 0; k < 20; ++k) {
    state.sun_body = Vec3(0.3, 0.4 - 0.01 * k, 1.0).normalized();
    solver.solve(state, kFaces, out);
  }
  EXPECT_EQ(test::allocation_count() - before, 0);
}

}  // namespace
}  // namespace umbra
