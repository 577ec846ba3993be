#include "umbra/flight/attitude.hpp"

#include <gtest/gtest.h>

#include "support/rng.hpp"

namespace umbra {
namespace {

using test::Rng;

// A wing along +y whose lit face starts facing +x (u = +y, v = +z, n = u x v = +x), hinged on y.
Panel wing() { return Panel::from_corner("wing", Vec3(0, 0.5, -0.5), Vec3::UnitY(), Vec3::UnitZ(), 2, 1, 1, 1); }

Steering single_axis() {
  Steering s;
  s.type = Steering::Type::single_axis;
  s.axis_body = Vec3::UnitY();
  s.hinge_m = Vec3(0, 0.5, 0);
  return s;
}

TEST(Attitude, NadirIsLvlh) {
  const Vec3 r(7e6, 0, 0), v(0, 7.5e3, 0);
  AttitudeLaw law;
  law.type = AttitudeLaw::Type::nadir;
  const Eigen::Quaterniond q = law.q_body_gcrf_at(Epoch(), r, v, Vec3::UnitX());
  EXPECT_TRUE((q * Vec3(-1, 0, 0)).isApprox(Vec3::UnitZ(), 1e-12));  // nadir is +Z
  EXPECT_TRUE((q * Vec3(0, 1, 0)).isApprox(Vec3::UnitX(), 1e-12));   // velocity is +X
  EXPECT_TRUE((q * Vec3(0, 0, 1)).isApprox(-Vec3::UnitY(), 1e-12));  // orbit normal is -Y
}

TEST(Attitude, SunPointingPutsTheAxisOnTheSun) {
  Rng rng(7);
  for (int k = 0; k < 100; ++k) {
    AttitudeLaw law;
    law.type = AttitudeLaw::Type::sun;
    law.sun_axis_body = rng.unit_vector();
    law.secondary_axis_body = rng.unit_vector();
    const Vec3 sun = rng.unit_vector();
    const Vec3 r = 7e6 * rng.unit_vector();
    const Vec3 v = 7e3 * rng.unit_vector();
    const Eigen::Quaterniond q = law.q_body_gcrf_at(Epoch(), r, v, sun);
    EXPECT_LT((q * sun - law.sun_axis_body).norm(), 1e-12) << "seed step " << k;
  }
}

TEST(Attitude, AlignTwoAxesIsARotation) {
  const Mat3 r = align_two_axes(Vec3::UnitX(), Vec3(1, 1, 0), Vec3::UnitZ(), Vec3(0, 0, 1));
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  EXPECT_TRUE((r * Vec3::UnitX()).isApprox(Vec3(1, 1, 0).normalized(), 1e-12));
  EXPECT_TRUE((r * Vec3::UnitZ()).isApprox(Vec3::UnitZ(), 1e-12));
}

TEST(Steering, SingleAxisNeverWorseThanAnyFixedAngle) {
  Rng rng(11);
  const Panel p = wing();
  const Steering s = single_axis();
  for (int k = 0; k < 500; ++k) {
    const Vec3 sun = rng.unit_vector();
    const HingeAngles a = steer(p, s, sun, {});
    const double tracked = (steering_pose(s, a).linear() * p.normal()).dot(sun);
    for (int d = -180; d <= 180; d += 5) {
      const double fixed = (Eigen::AngleAxisd(d * kDegToRad, s.axis_body) * p.normal()).dot(sun);
      ASSERT_GE(tracked, fixed - 1e-12) << "sun " << sun.transpose() << " angle " << d;
    }
  }
}

TEST(Steering, SingleAxisRespectsLimitsAndRate) {
  const Panel p = wing();
  Steering s = single_axis();
  s.min_rad = -30 * kDegToRad;
  s.max_rad = 30 * kDegToRad;
  // The Sun at 90 deg about the hinge: the best reachable angle is the nearer limit.
  const Vec3 sun = Eigen::AngleAxisd(80 * kDegToRad, Vec3::UnitY()) * Vec3::UnitX();
  EXPECT_NEAR(steer(p, s, sun, {}).angle_rad, 30 * kDegToRad, 1e-12);
  s.min_rad = -std::numbers::pi;
  s.max_rad = std::numbers::pi;
  EXPECT_NEAR(steer(p, s, sun, {}, 5 * kDegToRad).angle_rad, 5 * kDegToRad, 1e-12);
  EXPECT_NEAR(steer(p, s, sun, {}).angle_rad, 80 * kDegToRad, 1e-12);
}

TEST(Steering, TwoAxisPointsTheNormalAtTheSun) {
  Rng rng(5);
  const Panel p = wing();
  Steering s = single_axis();
  s.type = Steering::Type::two_axis;
  s.axis2_panel = Vec3::UnitZ();  // _|_ the hinge (y) and _|_ n0 (x)
  for (int k = 0; k < 500; ++k) {
    const Vec3 sun = rng.unit_vector();
    const HingeAngles a = steer(p, s, sun, {});
    const Vec3 n = steering_pose(s, a).linear() * p.normal();
    EXPECT_LT(angle_between(n, sun), 1e-7) << "sun " << sun.transpose();
  }
}

TEST(Steering, PoseTurnsAboutTheHinge) {
  const Steering s = single_axis();
  const Eigen::Isometry3d pose = steering_pose(s, {0.7, 0});
  EXPECT_TRUE((pose * s.hinge_m).isApprox(s.hinge_m, 1e-15));
  EXPECT_TRUE((pose * Vec3(0, 3, 0)).isApprox(Vec3(0, 3, 0), 1e-15));  // a point on the axis stays
  const Panel moved = wing().transformed(pose);
  EXPECT_NEAR(moved.u.dot(moved.v), 0, 1e-15);
  EXPECT_NEAR(angle_between(moved.normal(), Vec3::UnitX()), 0.7, 1e-12);
}

}  // namespace
}  // namespace umbra
