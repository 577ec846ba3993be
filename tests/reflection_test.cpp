// The reflection tracer (raytrace/reflection_tracer.hpp) against answers worked out by hand: the
// dihedral retro-reflector, whose light is reflected exactly twice and leaves toward the Sun;
// convex bodies, from which no reflected ray can reach another surface; energy conserved to
// rounding in a concave scene; the same bits for any thread count; and the Lambertian sampler's
// expected value (from inside the module's wall, as embree_handles_test does).

#include "umbra/raytrace/embree_shadow_solver.hpp"
#include "umbra/raytrace/reflection_tracer.hpp"

#include "internal/lambertian.hpp"
#include "umbra/model/constants.hpp"
#include "umbra/model/error.hpp"
#include "umbra/model/srp.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <numbers>

#include "support/scenes.hpp"

namespace umbra {
namespace {

using test::make_spacecraft;
using test::sun_toward;

const SolveOptions kFaces{false, true};
constexpr double kFlux = 1361.0;
constexpr double kP = kFlux / kSpeedOfLight_m_s;

// Two perpendicular L x L plates, fully specular on their fronts, meeting along the z axis: A in
// the plane x = 0 (normal +x, y and z in [0, L]), B in y = 0 (normal +y, x and z in [0, L]).
Spacecraft dihedral(double side, double specular = 1.0) {
  Panel a = Panel::from_corner("a", Vec3::Zero(), Vec3::UnitY(), Vec3::UnitZ(), side, side, 1, 1);
  Panel b = Panel::from_corner("b", Vec3::Zero(), Vec3::UnitZ(), Vec3::UnitX(), side, side, 1, 1);
  for (Panel* p : {&a, &b}) {
    p->optical = OpticalProperties{specular, 0.0};
    p->optical_back = OpticalProperties{0.0, 0.0};
  }
  return make_spacecraft({}, {a, b});
}

Vec3 retro_sun() { return Vec3(1.0, 1.0, 0.0).normalized(); }

struct Traced {
  Illumination illumination;
  ReflectedSrp reflected;
  SpacecraftSrp one_bounce;
  SpacecraftSrp all;
};

Traced trace(const Spacecraft& craft, const BodyFrameState& state, const ReflectionOptions& options,
             const Vec3& com = Vec3::Zero()) {
  Traced t;
  EmbreeShadowSolver solver(craft, RaytraceOptions{});
  solver.solve(state, kFaces, t.illumination);
  ReflectionTracer tracer(craft, options);
  tracer.trace(state, t.illumination, kFlux, com, t.reflected);
  spacecraft_srp(solver.receivers(), t.illumination, state.sun_body, kP, com, t.one_bounce);
  SrpAdditions additions;
  additions.reflections = &t.reflected;
  spacecraft_srp(solver.receivers(), t.illumination, state.sun_body, kP, com, additions, t.all);
  return t;
}

void expect_near_vec(const Vec3& got, const Vec3& want, double tol) {
  EXPECT_LE((got - want).norm(), tol) << "got " << got.transpose() << " want " << want.transpose();
}

TEST(Reflections, DihedralRetroReflectorDoublesTheForce) {
  // Every ray from A leaves along the mirror (1, -1, 0)/sqrt(2) and lands on B (a point (0, y, z)
  // of A reaches B at x = y), B's mirror sends it back toward the Sun, and B's own light does the
  // same through A. Each plate receives P L^2 cos = P L^2 / sqrt(2) directly and pushes back
  // 2 P L^2 cos^2 along its normal; the light it receives from the other plate pushes the same
  // again: F = -2 P L^2 (x + y) = -2 sqrt(2) P L^2 s, twice the one-bounce -sqrt(2) P L^2 s. The
  // lit areas are exact here (nothing shades either plate) and every ray's path is, so the force
  // is exact to rounding.
  const double side = 1.5;
  const Spacecraft craft = dihedral(side);
  const Vec3 s = retro_sun();
  for (int bounces : {2, 3, 5}) {
    ReflectionOptions options;
    options.bounces = bounces;
    const Traced t = trace(craft, sun_toward(s), options);
    const Vec3 one = -std::sqrt(2.0) * kP * side * side * s;
    expect_near_vec(t.one_bounce.total.force_N, one, 1e-9 * one.norm());
    expect_near_vec(t.all.total.force_N, 2.0 * one, 1e-9 * one.norm());
    // The light each plate receives from the other pushes it along its own normal.
    const Vec3 received_a = t.reflected.receivers[0].force.force_N;
    const Vec3 received_b = t.reflected.receivers[2].force.force_N;
    expect_near_vec(received_a, -kP * side * side * Vec3::UnitX(), 1e-9 * kP * side * side);
    expect_near_vec(received_b, -kP * side * side * Vec3::UnitY(), 1e-9 * kP * side * side);
    // Nothing is absorbed; all of it leaves.
    EXPECT_EQ(t.reflected.absorbed_w, 0.0);
    EXPECT_NEAR(t.reflected.escaped_w, t.reflected.reflected_w, 1e-12 * t.reflected.reflected_w);
    EXPECT_NEAR(t.reflected.reflected_w, 2.0 * kFlux * side * side / std::sqrt(2.0), 1e-9 * kFlux);
  }
}

TEST(Reflections, OneBounceAloneIsTheFlatPlateSum) {
  // No tracer: the reflected light leaves; the energy that leaves is all that is reflected.
  const Traced t = trace(dihedral(1.0, 0.7), sun_toward(retro_sun()), ReflectionOptions{});
  EXPECT_NEAR(t.one_bounce.energy.escaped_w, 0.7 * t.one_bounce.energy.incident_w, 1e-12 * kFlux);
  EXPECT_NEAR(t.one_bounce.energy.absorbed_w, 0.3 * t.one_bounce.energy.incident_w, 1e-12 * kFlux);
}

TEST(Reflections, ConvexBodiesReflectNothingOntoThemselves) {
  // A convex body lies behind the plane of each of its faces, and reflected light leaves above
  // it: no ray can land anywhere, so any number of bounces gives the one-bounce force.
  OpticalProperties optical{0.3, 0.4};
  for (const TriangleMesh& mesh : {TriangleMesh::box(Vec3(1.0, 2.0, 1.5)),
                                   TriangleMesh::uv_ellipsoid(Vec3(0.6, 0.5, 0.4), 6, 4)}) {
    Spacecraft craft = make_spacecraft({mesh}, {});
    craft.parts[0].optical = optical;
    for (const Vec3& sun : {Vec3(0.3, -0.5, 0.8), Vec3(-1.0, 0.2, 0.1), Vec3(0.0, 0.0, -1.0)}) {
      ReflectionOptions options;
      options.bounces = 4;
      const Traced t = trace(craft, sun_toward(sun), options, Vec3(0.1, 0.0, -0.2));
      EXPECT_GT(t.reflected.rays, 100);
      EXPECT_EQ(t.reflected.absorbed_w, 0.0);
      EXPECT_EQ(t.reflected.escaped_w, t.reflected.reflected_w);
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(t.all.total.force_N[k], t.one_bounce.total.force_N[k]);
        EXPECT_EQ(t.all.total.torque_Nm[k], t.one_bounce.total.torque_Nm[k]);
      }
    }
  }
}

// An open box (five faces of a cube, two-sided, diffuse and specular) with a wing over its opening:
// light goes round inside many times.
Spacecraft open_box_and_wing() {
  const double h = 0.5;
  const std::vector<Vec3> v = {{-h, -h, -h}, {h, -h, -h}, {h, h, -h}, {-h, h, -h},
                               {-h, -h, h},  {h, -h, h},  {h, h, h},  {-h, h, h}};
  // Floor and four walls; no lid (z = +h).
  const std::vector<TriangleMesh::Face> faces = {{0, 2, 1}, {0, 3, 2}, {0, 1, 5}, {0, 5, 4}, {1, 2, 6}, {1, 6, 5},
                                                 {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  Spacecraft craft = make_spacecraft({TriangleMesh::from_triangles(v, faces)},
                                     {Panel::from_corner("lid", Vec3(-0.2, -0.6, 0.9), Vec3::UnitX(), Vec3::UnitY(),
                                                         0.8, 1.2, 1, 1)});
  craft.parts[0].two_sided = true;
  craft.parts[0].optical = OpticalProperties{0.3, 0.5};
  craft.panels[0].optical = OpticalProperties{0.2, 0.1};
  craft.panels[0].optical_back = OpticalProperties{0.4, 0.4};
  return craft;
}

TEST(Reflections, EnergyIsConservedToRounding) {
  const Spacecraft craft = open_box_and_wing();
  for (const Vec3& sun : {Vec3(0.2, 0.1, 1.0), Vec3(-0.5, 0.4, 0.6), Vec3(0.7, -0.2, 0.3)}) {
    ReflectionOptions options;
    options.bounces = 6;
    const Traced t = trace(craft, sun_toward(sun), options);
    const ReflectedSrp& r = t.reflected;
    EXPECT_GT(r.absorbed_w, 0.0);
    EXPECT_NEAR(r.absorbed_w + r.escaped_w, r.reflected_w, 1e-12 * r.reflected_w);
    // What the tracer starts from is the first reflection of the solver's lit areas.
    EXPECT_NEAR(r.reflected_w, t.one_bounce.energy.escaped_w, 1e-12 * r.reflected_w);
    // Per step: absorbed + escaped = incident.
    const SrpEnergy& e = t.all.energy;
    EXPECT_NEAR(e.absorbed_w + e.escaped_w, e.incident_w, 1e-12 * e.incident_w);
    EXPECT_GT(t.all.energy.absorbed_w, t.one_bounce.energy.absorbed_w);
    // Light the box's inside sends back up leaves it or is caught by the lid's back.
    EXPECT_GT((t.all.total.force_N - t.one_bounce.total.force_N).norm(), 0.0);
  }
}

TEST(Reflections, BitIdenticalForAnyThreadCount) {
  const Spacecraft craft = open_box_and_wing();
  ReflectionOptions options;
  options.bounces = 4;
  options.samples_per_m2 = 10000.0;  // enough rays to go parallel
  const BodyFrameState state = sun_toward(Vec3(0.2, 0.1, 1.0));
  const Traced many = trace(craft, state, options);
  ASSERT_GT(many.reflected.rays, 20000);
  Traced one;
  {
    tbb::global_control only(tbb::global_control::max_allowed_parallelism, 1);
    one = trace(craft, state, options);
  }
  EXPECT_EQ(one.reflected.rays, many.reflected.rays);
  EXPECT_EQ(one.reflected.escaped_w, many.reflected.escaped_w);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(one.all.total.force_N[k], many.all.total.force_N[k]);
    EXPECT_EQ(one.all.total.torque_Nm[k], many.all.total.torque_Nm[k]);
  }
}

TEST(Reflections, ATracerUsedAgainEqualsANewOne) {
  // A tracer keeps its scenes and scratch from step to step; each step must be as from a new one.
  const Spacecraft craft = open_box_and_wing();
  ReflectionOptions options;
  options.bounces = 3;
  EmbreeShadowSolver solver(craft, RaytraceOptions{});
  ReflectionTracer reused(craft, options);
  for (const Vec3& sun : {Vec3(0.2, 0.1, 1.0), Vec3(-0.5, 0.4, 0.6), Vec3(0.7, -0.2, 0.3)}) {
    const BodyFrameState state = sun_toward(sun);
    Illumination ill;
    solver.solve(state, kFaces, ill);
    ReflectedSrp again, fresh;
    reused.trace(state, ill, kFlux, Vec3::Zero(), again);
    ReflectionTracer(craft, options).trace(state, ill, kFlux, Vec3::Zero(), fresh);
    EXPECT_EQ(again.rays, fresh.rays);
    EXPECT_EQ(again.reflected_w, fresh.reflected_w);
    EXPECT_EQ(again.escaped_w, fresh.escaped_w);
    for (size_t r = 0; r < fresh.receivers.size(); ++r) {
      for (int k = 0; k < 3; ++k) EXPECT_EQ(again.receivers[r].force.force_N[k], fresh.receivers[r].force.force_N[k]);
    }
  }
}

TEST(Reflections, RefusesOptionsOutOfRange) {
  const Spacecraft craft = dihedral(1.0);
  for (int bounces : {1, 9}) {
    ReflectionOptions options;
    options.bounces = bounces;
    EXPECT_THROW(ReflectionTracer(craft, options), InternalError) << bounces;
  }
  ReflectionOptions strata;
  strata.diffuse_strata = 0;
  EXPECT_THROW(ReflectionTracer(craft, strata), InternalError);
}

TEST(LambertianSampler, MeanCosineIsTwoThirdsAndDirectionsAreUnit) {
  // E[cos] over the cosine-weighted hemisphere is 2/3; stratified m x m, the error of the mean
  // falls like m^-3/2 (jittered strata), far below 1e-3 at m = 64.
  const Vec3 n = Vec3(0.3, -0.4, 0.866).normalized();
  Vec3 t1, t2;
  raytrace_internal::tangent_basis(n, t1, t2);
  EXPECT_NEAR(t1.dot(n), 0.0, 1e-15);
  EXPECT_NEAR(t2.dot(n), 0.0, 1e-15);
  EXPECT_NEAR(t1.dot(t2), 0.0, 1e-15);
  EXPECT_NEAR(t1.cross(t2).dot(n), 1.0, 1e-15);
  const int m = 64;
  double sum_cos = 0.0;
  Vec3 sum = Vec3::Zero();
  for (int a = 0; a < m; ++a) {
    for (int b = 0; b < m; ++b) {
      const std::uint64_t path = static_cast<std::uint64_t>(a * m + b);
      const double u1 = (a + raytrace_internal::uniform01(path, 1, 1)) / m;
      const double u2 = (b + raytrace_internal::uniform01(path, 1, 2)) / m;
      const Vec3 d = raytrace_internal::lambertian_direction(n, t1, t2, u1, u2);
      ASSERT_NEAR(d.norm(), 1.0, 1e-12);
      ASSERT_GE(d.dot(n), 0.0);
      sum_cos += d.dot(n);
      sum += d;
    }
  }
  EXPECT_NEAR(sum_cos / (m * m), 2.0 / 3.0, 1e-4);
  // The mean direction is along the normal: no sideways recoil.
  expect_near_vec(sum / (m * m), (2.0 / 3.0) * n, 1e-3);
}

TEST(LambertianSampler, HashIsPortableAndSpreadsOverTheUnitInterval) {
  // SplitMix64 of 0 (its published first output for seed 0 is mix64(0)).
  EXPECT_EQ(raytrace_internal::mix64(0), 0xE220A8397B1DCDAFULL);
  double lo = 1.0, hi = 0.0, sum = 0.0;
  for (std::uint64_t k = 0; k < 10000; ++k) {
    const double u = raytrace_internal::uniform01(k, 2, 0);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
  }
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  EXPECT_NEAR(sum / 10000, 0.5, 0.01);
}

}  // namespace
}  // namespace umbra
