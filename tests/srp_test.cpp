// SRP of one flat plate (model/srp.hpp) by hand: pure absorption, pure specular, pure diffuse and
// a mixture at a known incidence; torque about the centre of mass; the back side and the Earth's
// penumbra through spacecraft_srp.
#include "umbra/model/srp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace umbra {
namespace {

constexpr double kP = 4.56e-6;  // Pa, about 1 au
const Vec3 kNormal = Vec3::UnitZ();
// The Sun 30 deg off the normal, in the x-z plane.
const Vec3 kSun(std::sin(std::numbers::pi / 6), 0.0, std::cos(std::numbers::pi / 6));

void expect_vec(const Vec3& got, const Vec3& want, double tol) {
  EXPECT_NEAR((got - want).norm(), 0.0, tol) << "got " << got.transpose() << " want " << want.transpose();
}

TEST(FlatPlateSrp, PureAbsorptionPushesAlongTheLight) {
  const double cos = std::cos(std::numbers::pi / 6);
  const SrpForce f = flat_plate_srp(2.0, kNormal, kSun, Vec3::Zero(), {0.0, 0.0}, kP, Vec3::Zero());
  expect_vec(f.force_N, -kP * 2.0 * cos * kSun, 1e-20);
}

TEST(FlatPlateSrp, PureSpecularPushesAlongTheNormalOnly) {
  const double cos = std::cos(std::numbers::pi / 6);
  const SrpForce f = flat_plate_srp(2.0, kNormal, kSun, Vec3::Zero(), {1.0, 0.0}, kP, Vec3::Zero());
  expect_vec(f.force_N, Vec3(0, 0, -2.0 * kP * 2.0 * cos * cos), 1e-20);
  EXPECT_EQ(f.force_N.x(), 0.0);
}

TEST(FlatPlateSrp, PureDiffuseAddsTwoThirdsAlongTheNormal) {
  const double cos = std::cos(std::numbers::pi / 6);
  const SrpForce f = flat_plate_srp(1.0, kNormal, kSun, Vec3::Zero(), {0.0, 1.0}, kP, Vec3::Zero());
  expect_vec(f.force_N, -kP * cos * (kSun + (2.0 / 3.0) * kNormal), 1e-20);
}

TEST(FlatPlateSrp, MixtureAndTorqueAboutTheCentreOfMass) {
  const double cos = std::cos(std::numbers::pi / 6);
  const double rs = 0.3, rd = 0.2;
  const Vec3 centroid(1.0, 2.0, 0.5);
  const Vec3 com(0.0, 0.5, 0.0);
  const SrpForce f = flat_plate_srp(1.5, kNormal, kSun, centroid, {rs, rd}, kP, com);
  const Vec3 want = -kP * 1.5 * cos * ((1 - rs) * kSun + (2 * rs * cos + 2 * rd / 3) * kNormal);
  expect_vec(f.force_N, want, 1e-20);
  expect_vec(f.torque_Nm, (centroid - com).cross(want), 1e-20);
  // Applied at the centre of mass: no torque.
  EXPECT_EQ(flat_plate_srp(1.5, kNormal, kSun, com, {rs, rd}, kP, com).torque_Nm.norm(), 0.0);
}

TEST(FlatPlateSrp, NothingFromBehindOrWithoutArea) {
  EXPECT_EQ(flat_plate_srp(1.0, -kNormal, kSun, Vec3::Zero(), {0.2, 0.2}, kP, Vec3::Zero()).force_N.norm(), 0.0);
  EXPECT_EQ(flat_plate_srp(0.0, kNormal, kSun, Vec3::Zero(), {0.2, 0.2}, kP, Vec3::Zero()).force_N.norm(), 0.0);
}

TEST(SpacecraftSrp, SumsTheReceiversWithOpticsAndScalesWithTheirLitArea) {
  std::vector<Receiver> receivers(3);
  receivers[0].optical = OpticalProperties{0.0, 0.0};
  receivers[1].optical = OpticalProperties{0.5, 0.1};
  // receivers[2] has no optics: no force of its own, none in the total.
  Illumination ill;
  ill.faces.resize(3);
  for (auto& f : ill.faces) {
    f.normal_body = kNormal;
    f.lit_area_m2 = 1.0;
    f.lit_centroid_m = Vec3(1, 0, 0);
  }
  SpacecraftSrp full;
  spacecraft_srp(receivers, ill, kSun * 3.0, kP, Vec3::Zero(), full);
  EXPECT_FALSE(full.receivers[2].has_value());
  expect_vec(full.total.force_N, full.receivers[0]->force_N + full.receivers[1]->force_N, 1e-22);
  // Half the lit area (the Earth's penumbra as ShadowSolver::solve applies it): half the force.
  for (auto& f : ill.faces) f.lit_area_m2 = 0.5;
  SpacecraftSrp half;
  spacecraft_srp(receivers, ill, kSun, kP, Vec3::Zero(), half);
  expect_vec(half.total.force_N, 0.5 * full.total.force_N, 1e-22);
  expect_vec(half.total.torque_Nm, 0.5 * full.total.torque_Nm, 1e-22);
}

TEST(AbsorbedFlux, IsTheAbsorbedShareOfTheLitIrradiance) {
  FaceIllumination f;
  f.incidence_rad = std::numbers::pi / 3;
  f.lit_fraction = 0.5;
  EXPECT_NEAR(absorbed_flux_w_m2(f, {0.1, 0.3}, 1361.0), 0.6 * 1361.0 * 0.5 * 0.5, 1e-10);
  f.incidence_rad = 2.0;  // behind
  EXPECT_EQ(absorbed_flux_w_m2(f, {0.1, 0.3}, 1361.0), 0.0);
}

}  // namespace
}  // namespace umbra
