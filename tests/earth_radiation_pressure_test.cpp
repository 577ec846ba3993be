// Earth radiation pressure (model/earth_radiation_pressure.hpp) on a nadir plate at 500 km under
// the Earth's infrared, from the projection's per-receiver Earth irradiance: a black plate against
// the closed form, a mirror against the black plate, a hidden plate, and the torque's lever.
//
// Closed form. The cap seen from r is a cone of half-angle rho, sin(rho) = R / r, of uniform
// radiance L = OLR / pi. A black plate of area A facing nadir absorbs every direction's momentum:
// the lateral parts cancel by symmetry and the part along the zenith is
//   F = (A / c) int L cos^2(psi) dOmega = (A / c) 2 pi L (1 - cos^3 rho) / 3
//     = (A / c) (2 OLR / 3) (1 - cos^3 rho),
// pushing the plate away from the Earth. A mirror (rs = 1) sends every direction back along its
// mirror image: 2 cos(psi) along the normal per unit of power, twice the black plate's normal part.
#include "umbra/model/earth_radiation_pressure.hpp"

#include "umbra/flight/earth_radiation.hpp"
#include "umbra/flight/earth_surface.hpp"
#include "umbra/model/constants.hpp"
#include "umbra/projection/contour_projection_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "support/scenes.hpp"

namespace umbra {
namespace {

constexpr double kR = kEarthRadiationRadius_m;
constexpr double kOlr = 237.0;
constexpr double kRadius_m = kR + 500e3;

DirectionalSource infrared_source() {
  const EarthRadiation earth(nullptr, std::make_shared<ConstantEmission>(kOlr));
  return earth.source_gcrf(EarthRadiationInput::at(Epoch::from_utc(2026, 3, 20, 12, 0, 0.0),
                                                   kRadius_m * Vec3::UnitX(), kAstronomicalUnit_m * Vec3::UnitX()));
}

// 0.2 x 0.2 m in the plane x = 0, centred on the origin, front toward nadir (-x).
Panel nadir_plate(const OpticalProperties& optics) {
  Panel p = Panel::from_corner("plate", Vec3(0.0, -0.1, -0.1), Vec3::UnitZ(), Vec3::UnitY(), 0.2, 0.2, 1, 1);
  p.optical = optics;
  p.optical_back = optics;
  return p;
}

EarthRadiationPressure erp_of(const Spacecraft& craft, const DirectionalSource& source, const Vec3& com) {
  ContourProjectionSolver solver(craft);
  BodyFrameState state;
  state.sun_body = Vec3::UnitX();
  state.earth = source;
  SolveOptions options;
  options.cells = false;
  options.faces = true;
  const Illumination out = solver.solve(state, options);
  EarthRadiationPressure erp;
  earth_radiation_pressure(solver.receivers(), solver.panels(), out, source, com, erp);
  return erp;
}

TEST(EarthRadiationPressure, BlackNadirPlateUnderInfraredMatchesTheClosedForm) {
  const DirectionalSource source = infrared_source();
  const Panel plate = nadir_plate(OpticalProperties{0.0, 0.0});
  const EarthRadiationPressure erp = erp_of(test::make_spacecraft({}, {plate}), source, Vec3::Zero());
  const double a = plate.area_m2();
  // The same terms summed here: every direction in front of the plate, none shadowed.
  Vec3 sum = Vec3::Zero();
  for (const SourceDirection& d : source.directions) {
    const double cos = -d.direction.x();
    if (cos > 0.0) sum += (a / kSpeedOfLight_m_s) * d.weight.infrared_w_m2 * cos * (-d.direction);
  }
  const Vec3 f = erp.total.force_N;
  EXPECT_NEAR((f - sum).norm(), 0.0, 1e-12 * sum.norm());
  const double cos_rho = std::sqrt(1.0 - (kR / kRadius_m) * (kR / kRadius_m));
  const double closed = a / kSpeedOfLight_m_s * (2.0 * kOlr / 3.0) * (1.0 - cos_rho * cos_rho * cos_rho);
  EXPECT_NEAR(f.x(), closed, 5e-3 * closed);  // the quadrature's error (earth_radiation.hpp)
  EXPECT_LT(std::hypot(f.y(), f.z()), 1e-3 * closed);
  EXPECT_EQ(erp.total.torque_Nm, Vec3::Zero());  // the plate's centroid is the centre of mass
}

TEST(EarthRadiationPressure, AMirrorFeelsTwiceTheBlackPlatesNormalPushAndALeverTurnsIt) {
  const DirectionalSource source = infrared_source();
  const Vec3 com(0.0, 1.0, 0.0);
  const EarthRadiationPressure black =
      erp_of(test::make_spacecraft({}, {nadir_plate(OpticalProperties{0.0, 0.0})}), source, com);
  const EarthRadiationPressure mirror =
      erp_of(test::make_spacecraft({}, {nadir_plate(OpticalProperties{1.0, 0.0})}), source, com);
  ASSERT_GT(black.total.force_N.x(), 0.0);
  EXPECT_NEAR(mirror.total.force_N.x(), 2.0 * black.total.force_N.x(), 1e-12 * black.total.force_N.x());
  EXPECT_NEAR(mirror.total.force_N.y(), 0.0, 1e-15);
  EXPECT_NEAR(mirror.total.force_N.z(), 0.0, 1e-15);
  // Applied at the plate's centroid, the origin, 1 m from the centre of mass along -y.
  const Vec3 torque = Vec3(0.0, -1.0, 0.0).cross(mirror.total.force_N);
  EXPECT_NEAR((mirror.total.torque_Nm - torque).norm(), 0.0, 1e-12 * torque.norm());
}

TEST(EarthRadiationPressure, APlateHiddenFromTheWholeCapFeelsNothing) {
  const DirectionalSource source = infrared_source();
  const Spacecraft craft = test::make_spacecraft({TriangleMesh::box(Vec3(0.01, 2.0, 2.0), Vec3(-0.105, 0.0, 0.0))},
                                                 {nadir_plate(OpticalProperties{0.2, 0.3})});
  const EarthRadiationPressure erp = erp_of(craft, source, Vec3::Zero());
  // The body has no optical properties: only the plate's two sides count, and neither sees the Earth.
  EXPECT_EQ(erp.total.force_N, Vec3::Zero());
  EXPECT_FALSE(erp.receivers.front().has_value());  // a body face without optics
}

TEST(EarthRadiationPressure, NoSourceNoForce) {
  const EarthRadiationPressure erp =
      erp_of(test::make_spacecraft({}, {nadir_plate(OpticalProperties{0.0, 0.0})}), DirectionalSource{}, Vec3::Zero());
  EXPECT_EQ(erp.total.force_N, Vec3::Zero());
}

}  // namespace
}  // namespace umbra
