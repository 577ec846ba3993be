// SRP of one flat plate (model/srp.hpp) by hand: pure absorption, pure specular, pure diffuse and
// a mixture at a known incidence; torque about the centre of mass; the back side and the Earth's
// penumbra through spacecraft_srp.
#include "umbra/model/srp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

namespace umbra {
namespace {

constexpr double kP = 4.56e-6;  // Pa, about 1 au
const Vec3 kNormal = Vec3::UnitZ();
// The Sun 30 deg off the normal, in the x-z plane.
const Vec3 kSun(std::sin(std::numbers::pi / 6), 0.0, std::cos(std::numbers::pi / 6));

void expect_vec(const Vec3& got, const Vec3& want, double tol) {
  EXPECT_NEAR((got - want).norm(), 0.0, tol) << "got " << got.transpose() << " want " << want.transpose();
}

// What the solver gives spacecraft_srp of one receiver's face.
struct LitFace {
  Vec3 normal_body;
  double lit_area_m2;
  Vec3 lit_centroid_m;
};

// An illumination with these faces, one per receiver in order.
Illumination lit_faces(const std::vector<LitFace>& faces) {
  Illumination ill;
  for (const LitFace& f : faces) {
    FaceIllumination& out = ill.faces.emplace_back();
    out.normal_body = f.normal_body;
    out.lit_area_m2 = f.lit_area_m2;
    out.lit_centroid_m = f.lit_centroid_m;
  }
  return ill;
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
  Illumination ill = lit_faces(std::vector<LitFace>(3, {kNormal, 1.0, Vec3(1, 0, 0)}));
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

TEST(IncidentLight, IsTheFlatPlateForceForSunlight) {
  // A ray of power W = P c A cos arriving along -s is the flat plate's light, to rounding.
  const OpticalProperties optical{0.3, 0.2};
  const double cos = kNormal.dot(kSun);
  const SrpForce plate = flat_plate_srp(1.7, kNormal, kSun, Vec3::Zero(), optical, kP, Vec3::Zero());
  const Vec3 ray = incident_light_force(kP * kSpeedOfLight_m_s * 1.7 * cos, -kSun, kNormal, optical);
  expect_vec(ray, plate.force_N, 1e-15 * plate.force_N.norm());
  // From behind, or without power: nothing.
  EXPECT_EQ(incident_light_force(1.0, kSun, kNormal, optical).norm(), 0.0);
  EXPECT_EQ(incident_light_force(0.0, -kSun, kNormal, optical).norm(), 0.0);
}

TEST(LambertianEmission, RecoilsTwoThirdsOfItsMomentumAgainstTheNormal) {
  expect_vec(lambertian_emission_force(3.0, kNormal), -(2.0 / 3.0) * 3.0 / kSpeedOfLight_m_s * kNormal, 1e-24);
  EXPECT_EQ(lambertian_emission_force(0.0, kNormal).norm(), 0.0);
}

// A 2 m x 1 m black plate facing the Sun: its front receives P c A and absorbs all of it.
struct BlackPlate {
  std::vector<Receiver> receivers;
  Illumination ill;
  Vec3 n;
};

BlackPlate black_plate(std::optional<double> eps_front, std::optional<double> eps_back) {
  Spacecraft craft;
  craft.panels.push_back(Panel::from_corner("p", Vec3(0, 0, 0), Vec3::UnitX(), Vec3::UnitY(), 2.0, 1.0, 1, 1));
  craft.panels[0].optical = OpticalProperties{0.0, 0.0, eps_front};
  craft.panels[0].optical_back = OpticalProperties{0.0, 0.0, eps_back};
  BlackPlate b;
  b.receivers = make_receivers(craft);
  b.n = craft.panels[0].normal();
  // The back is dark: the Sun is in front.
  b.ill = lit_faces({{b.n, 2.0, Vec3(1.0, 0.5, 0.0)}, {-b.n, 0.0, Vec3(1.0, 0.5, 0.0)}});
  return b;
}

SpacecraftSrp with_instant_reemission(const BlackPlate& b, ThermalEmission& emission) {
  const double flux = kP * kSpeedOfLight_m_s;
  instant_reemission(b.receivers, b.ill, b.n, flux, nullptr, emission);
  SrpAdditions add;
  add.emission = &emission;
  SpacecraftSrp out;
  spacecraft_srp(b.receivers, b.ill, b.n, kP, Vec3(1.0, 0.5, 0.0), add, out);
  return out;
}

TEST(InstantReemission, FromTheFrontOnlyAddsTwoThirds) {
  // All of P c A is absorbed and re-emitted out of the front: F = -P A n - (2/3) P A n.
  const BlackPlate b = black_plate(0.8, 0.0);
  ThermalEmission emission;
  const SpacecraftSrp out = with_instant_reemission(b, emission);
  expect_vec(out.total.force_N, -kP * 2.0 * (1.0 + 2.0 / 3.0) * b.n, 1e-15 * kP);
  expect_vec(out.reemission.force_N, -kP * 2.0 * (2.0 / 3.0) * b.n, 1e-15 * kP);
  EXPECT_NEAR(emission.power_w[0], kP * kSpeedOfLight_m_s * 2.0, 1e-9);
  EXPECT_EQ(emission.power_w[1], 0.0);
  EXPECT_NEAR(out.energy.reemitted_w, out.energy.absorbed_w, 1e-12 * out.energy.absorbed_w);
  // Acting at the centre of mass, it adds no torque.
  EXPECT_LT(out.total.torque_Nm.norm(), 1e-20);
}

TEST(InstantReemission, FromBothSidesWithEqualEmissivitiesCancels) {
  for (const auto& [front, back] : {std::pair<std::optional<double>, std::optional<double>>{0.85, 0.85},
                                    {std::nullopt, std::nullopt}}) {
    const BlackPlate b = black_plate(front, back);
    ThermalEmission emission;
    const SpacecraftSrp out = with_instant_reemission(b, emission);
    expect_vec(out.total.force_N, -kP * 2.0 * b.n, 1e-15 * kP);
    expect_vec(out.reemission.force_N, Vec3::Zero(), 1e-15 * kP);
    EXPECT_NEAR(emission.power_w[0], emission.power_w[1], 1e-12);
  }
}

TEST(InstantReemission, SplitsByTheEmissivities) {
  // eps 0.6 front, 0.2 back: 3/4 out of the front, 1/4 out of the back, net 1/2 of 2/3 P A.
  const BlackPlate b = black_plate(0.6, 0.2);
  EXPECT_NEAR(emission_fraction(b.receivers, 0), 0.75, 1e-15);
  EXPECT_NEAR(emission_fraction(b.receivers, 1), 0.25, 1e-15);
  ThermalEmission emission;
  const SpacecraftSrp out = with_instant_reemission(b, emission);
  expect_vec(out.reemission.force_N, -kP * 2.0 * (2.0 / 3.0) * 0.5 * b.n, 1e-15 * kP);
  // A face of a closed part has no other side: all of it out of the front.
  std::vector<Receiver> closed(1);
  EXPECT_EQ(emission_fraction(closed, 0), 1.0);
}

TEST(SpacecraftSrp, WithoutAdditionsIsTheOneBounceSumToTheBit) {
  std::vector<Receiver> receivers(2);
  receivers[0].optical = OpticalProperties{0.2, 0.3};
  receivers[1].optical = OpticalProperties{0.6, 0.1};
  const Illumination ill =
      lit_faces({{kNormal, 0.7, Vec3(0.3, 0.1, 0.2)}, {Vec3(0.6, 0.0, 0.8), 1.3, Vec3(-0.2, 0.4, 0.0)}});
  SpacecraftSrp a, b;
  spacecraft_srp(receivers, ill, kSun, kP, Vec3(0.05, 0, 0), a);
  spacecraft_srp(receivers, ill, kSun, kP, Vec3(0.05, 0, 0), SrpAdditions{}, b);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(a.total.force_N[k], b.total.force_N[k]);
    EXPECT_EQ(a.total.torque_Nm[k], b.total.torque_Nm[k]);
  }
  // The energy: absorbed + escaped = incident.
  EXPECT_NEAR(a.energy.absorbed_w + a.energy.escaped_w, a.energy.incident_w, 1e-12 * a.energy.incident_w);
}

TEST(Reemission, NamesRoundTrip) {
  for (Reemission r : {Reemission::none, Reemission::instant}) EXPECT_EQ(parse_reemission(to_string(r)), r);
  EXPECT_FALSE(parse_reemission("delayed").has_value());
}

}  // namespace
}  // namespace umbra
