// The Earth's light in both solvers (BodyFrameState::earth): unshadowed plates against the
// source's own sum and the closed form, plates hidden whole or in half by another part, the rays
// against the projection within their sampling bound, and the rays' thread independence.
//
// Geometry: the spacecraft at r = R + 500 km on +x of GCRF, the body frame = GCRF, the Sun at 1 au
// on +x (the sub-spacecraft point is subsolar), a constant albedo 0.3 and OLR 237 W/m^2. Nadir is
// -x. The nadir plate is 0.2 x 0.2 m in the plane x = 0; the hiders lie in the plane x = -0.1 m.
#include "umbra/flight/earth_radiation.hpp"
#include "umbra/flight/earth_surface.hpp"
#include "umbra/model/constants.hpp"
#include "umbra/model/error.hpp"
#include "umbra/model/receiver.hpp"
#include "umbra/projection/contour_projection_solver.hpp"
#include "umbra/raytrace/embree_shadow_solver.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "support/scenes.hpp"

namespace umbra {
namespace {

constexpr double kR = kEarthRadiationRadius_m;
constexpr double kOlr = 237.0;
constexpr double kAltitude_m = 500e3;
constexpr double kGap_m = 0.1;  // plate to hider

DirectionalSource earth_source(int directions = kDefaultEarthDirections) {
  const EarthRadiation earth(std::make_shared<ConstantAlbedo>(0.3), std::make_shared<ConstantEmission>(kOlr),
                             directions);
  const Vec3 r_sc = (kR + kAltitude_m) * Vec3::UnitX();
  return earth.source_gcrf(
      EarthRadiationInput::at(Epoch::from_utc(2026, 3, 20, 12, 0, 0.0), r_sc, kAstronomicalUnit_m * Vec3::UnitX()));
}

BodyFrameState state_with(const DirectionalSource& earth) {
  BodyFrameState s;
  s.sun_body = Vec3::UnitX();  // the Sun behind the nadir plate: only the Earth lights it
  s.earth = earth;
  return s;
}

// Front toward nadir: u x v = z x y = -x.
Panel nadir_plate() {
  return Panel::from_corner("plate", Vec3(0.0, -0.1, -0.1), Vec3::UnitZ(), Vec3::UnitY(), 0.2, 0.2, 4, 4);
}

TriangleMesh hider_quad(double y_lo, double y_hi) {
  const double x = -kGap_m;
  return test::quad(Vec3(x, y_lo, -1.0), Vec3(x, y_hi, -1.0), Vec3(x, y_hi, 1.0), Vec3(x, y_lo, 1.0));
}

SolveOptions faces_on() {
  SolveOptions o;
  o.cells = false;
  o.faces = true;
  return o;
}

using SolverFactory = std::function<std::unique_ptr<ShadowSolver>(const Spacecraft&)>;

struct Named {
  std::string name;
  SolverFactory make;
};

std::vector<Named> solvers() {
  return {
      {"projection", [](const Spacecraft& c) { return std::make_unique<ContourProjectionSolver>(c); }},
      {"raytrace", [](const Spacecraft& c) { return std::make_unique<EmbreeShadowSolver>(c); }},
      {"raytrace_unculled",
       [](const Spacecraft& c) {
         RaytraceOptions o;
         o.cull = false;
         return std::make_unique<EmbreeShadowSolver>(c, o);
       }},
  };
}

int receiver_index(const ShadowSolver& solver, const std::string& name) {
  for (size_t r = 0; r < solver.receivers().size(); ++r) {
    if (solver.receivers()[r].name == name) return static_cast<int>(r);
  }
  ADD_FAILURE() << "no receiver " << name;
  return 0;
}

void expect_bands_near(const BandIrradiance& got, const BandIrradiance& want, double tol) {
  EXPECT_NEAR(got.solar_w_m2, want.solar_w_m2, tol);
  EXPECT_NEAR(got.infrared_w_m2, want.infrared_w_m2, tol);
}

TEST(EarthLight, UnshadowedNadirPlateGetsTheSourcesSumAndTheClosedForm) {
  const DirectionalSource source = earth_source();
  const Spacecraft craft = test::make_spacecraft({}, {nadir_plate()});
  const BandIrradiance want = source.irradiance_on(-Vec3::UnitX());
  // The nadir IR closed form, OLR (R / r)^2: the quadrature is exact for it (earth_radiation.hpp).
  const double r = kR + kAltitude_m;
  EXPECT_NEAR(want.infrared_w_m2, kOlr * (kR / r) * (kR / r), 1e-9 * kOlr);
  for (const Named& s : solvers()) {
    SCOPED_TRACE(s.name);
    auto solver = s.make(craft);
    const Illumination out = solver->solve(state_with(source), faces_on());
    // Every direction lights the whole plate: the same terms as the source's own sum.
    expect_bands_near(out.panels[0].earth_front, want, 1e-12 * want.total_w_m2());
    EXPECT_EQ(out.panels[0].earth_back, BandIrradiance{});  // the zenith side sees no Earth
    EXPECT_EQ(out.faces[receiver_index(*solver, "plate:front")].earth, out.panels[0].earth_front);
    EXPECT_EQ(out.faces[receiver_index(*solver, "plate:back")].earth, BandIrradiance{});
    // The Sun's part is untouched by the source, and a step without it has no Earth light.
    EXPECT_EQ(out.panels[0].lit_area_m2, 0.0);
    const Illumination dark = solver->solve(state_with({}), faces_on());
    EXPECT_EQ(dark.panels[0].earth_front, BandIrradiance{});
    // In the Earth's shadow the Sun's light is gone, the Earth's (whose weights hold the night
    // side's zero albedo) is not.
    BodyFrameState eclipsed = state_with(source);
    eclipsed.sunlit_fraction = 0.0;
    EXPECT_EQ(solver->solve(eclipsed, faces_on()).panels[0].earth_front, out.panels[0].earth_front);
  }
}

TEST(EarthLight, UnshadowedCubeFacesGetTheSourcesSumOnTheirNormals) {
  const DirectionalSource source = earth_source();
  const Spacecraft craft = test::make_spacecraft({TriangleMesh::box(Vec3(1.0, 1.0, 1.5))}, {});
  for (const Named& s : solvers()) {
    SCOPED_TRACE(s.name);
    auto solver = s.make(craft);
    const Illumination out = solver->solve(state_with(source), faces_on());
    ASSERT_EQ(out.faces.size(), 6u);
    for (const FaceIllumination& f : out.faces) {
      SCOPED_TRACE(f.name);
      const BandIrradiance want = source.irradiance_on(solver->receivers()[&f - out.faces.data()].normal);
      expect_bands_near(f.earth, want, 1e-12 * source.total_weight().total_w_m2());
    }
  }
}

TEST(EarthLight, APlateHidingTheWholeCapLeavesNone) {
  const DirectionalSource source = earth_source();
  // The cap's half-angle at 500 km is asin(R / r) = 68 deg: 0.1 m below the plate the cap's rays
  // spread 0.25 m beyond it, well inside a 2 m hider. A body box (convex path), an open quad
  // (face-union path) and a panel.
  const Panel hider_panel = Panel::from_corner("hider", Vec3(-kGap_m, -1.0, -1.0), Vec3::UnitY(), Vec3::UnitZ(),
                                               2.0, 2.0, 1, 1);
  const std::vector<Spacecraft> scenes = {
      test::make_spacecraft({TriangleMesh::box(Vec3(0.01, 2.0, 2.0), Vec3(-kGap_m - 0.005, 0.0, 0.0))},
                            {nadir_plate()}),
      test::make_spacecraft({hider_quad(-1.0, 1.0)}, {nadir_plate()}),
      test::make_spacecraft({}, {nadir_plate(), hider_panel}),
  };
  for (const Spacecraft& craft : scenes) {
    for (const Named& s : solvers()) {
      SCOPED_TRACE(s.name);
      auto solver = s.make(craft);
      const Illumination out = solver->solve(state_with(source), faces_on());
      EXPECT_EQ(out.panels[0].earth_front, BandIrradiance{});
      EXPECT_EQ(out.faces[receiver_index(*solver, "plate:front")].earth, BandIrradiance{});
    }
  }
}

// The plate's bound for the rays along one direction: the hider's edge (y = 0 in the hider's
// plane) reaches the plate plane along d as the line y = -gap d_y / |d_x|.
double plate_sample_bound(const ShadowSolver& solver, const Vec3& d) {
  Vec3 normal;
  std::vector<Triangle3> tris;
  receiver_geometry(solver.receivers()[static_cast<size_t>(receiver_index(solver, "plate:front"))], solver.panels(),
                    normal, tris);
  const double y = -kGap_m * d.y() / std::abs(d.x());
  const std::array<std::array<Vec3, 2>, 1> edge = {{{Vec3(0.0, y, -1.0), Vec3(0.0, y, 1.0)}}};
  double bound_m2 = 0.0;
  for (const Triangle3& t : tris) {
    const double area = 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).norm();
    bound_m2 += triangle_sample_area_bound(t, earth_subdivisions(area, RaytraceOptions{}.earth_samples_per_m2), edge);
  }
  return bound_m2 / nadir_plate().area_m2();
}

TEST(EarthLight, HalfHiddenGetsHalfAndTheTwoHalvesMakeTheWhole) {
  const DirectionalSource source = earth_source();
  const BandIrradiance whole = source.irradiance_on(-Vec3::UnitX());
  const Spacecraft lower = test::make_spacecraft({hider_quad(-1.0, 0.0)}, {nadir_plate()});
  const Spacecraft upper = test::make_spacecraft({hider_quad(0.0, 1.0)}, {nadir_plate()});
  ContourProjectionSolver exact_lower(lower);
  ContourProjectionSolver exact_upper(upper);
  const BandIrradiance a = exact_lower.solve(state_with(source), faces_on()).panels[0].earth_front;
  const BandIrradiance b = exact_upper.solve(state_with(source), faces_on()).panels[0].earth_front;
  // Along every direction the two hiders' shadows split the plate: exact, whatever the quadrature.
  expect_bands_near(a + b, whole, 1e-9 * whole.total_w_m2());
  // Half each by the mirror symmetry y -> -y of the plate and of the cap's radiance; the
  // quadrature's directions are not mirror-symmetric (golden-angle rings), which is its error.
  EXPECT_NEAR(a.infrared_w_m2 / whole.infrared_w_m2, 0.5, 5e-3);
  EXPECT_NEAR(a.solar_w_m2 / whole.solar_w_m2, 0.5, 5e-3);

  // The rays against the projection, within their sampling bound summed over the directions.
  for (const Spacecraft* craft : {&lower, &upper}) {
    ContourProjectionSolver exact(*craft);
    const BandIrradiance want = exact.solve(state_with(source), faces_on()).panels[0].earth_front;
    for (const Named& s : solvers()) {
      if (s.name == "projection") continue;
      SCOPED_TRACE(s.name);
      auto rays = s.make(*craft);
      const BandIrradiance got = rays->solve(state_with(source), faces_on()).panels[0].earth_front;
      BandIrradiance bound;
      for (const SourceDirection& d : source.directions) {
        const double c = -d.direction.x();
        if (c > 0.0) bound += (c * plate_sample_bound(*rays, d.direction)) * d.weight;
      }
      EXPECT_GT(bound.total_w_m2(), 0.0);
      EXPECT_LE(std::abs(got.solar_w_m2 - want.solar_w_m2), bound.solar_w_m2 + 1e-9);
      EXPECT_LE(std::abs(got.infrared_w_m2 - want.infrared_w_m2), bound.infrared_w_m2 + 1e-9);
    }
  }
}

TEST(EarthLight, RaysAreBitIdenticalForAnyThreadCount) {
  const DirectionalSource source = earth_source();
  const Spacecraft craft = test::make_spacecraft({hider_quad(-1.0, 0.0), TriangleMesh::box(Vec3(0.3, 0.3, 0.3), Vec3(0.3, 0.0, 0.0))},
                                                 {nadir_plate()});
  auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
    EmbreeShadowSolver solver(craft);
    Illumination out = solver.solve(state_with(source), faces_on());
    EXPECT_GT(solver.last_earth_ray_count(), 4096);  // enough to be traced in parallel
    return out;
  };
  const Illumination one = run(1);
  const Illumination two = run(2);
  ASSERT_EQ(one.faces.size(), two.faces.size());
  EXPECT_EQ(one.panels[0].earth_front, two.panels[0].earth_front);
  EXPECT_GT(one.panels[0].earth_front.infrared_w_m2, 0.0);
  for (size_t r = 0; r < one.faces.size(); ++r) EXPECT_EQ(one.faces[r].earth, two.faces[r].earth) << one.faces[r].name;
}

TEST(EarthLight, TheRaysCullChangesNoSample) {
  // Packets out of every occluder's reach are lit without Embree: the very result of tracing them.
  const DirectionalSource source = earth_source();
  const Spacecraft craft = test::make_spacecraft({hider_quad(-1.0, 0.0), TriangleMesh::box(Vec3(0.3, 0.3, 0.3), Vec3(0.3, 0.0, 0.0))},
                                                 {nadir_plate()});
  RaytraceOptions unculled;
  unculled.cull = false;
  EmbreeShadowSolver culled_solver(craft);
  EmbreeShadowSolver unculled_solver(craft, unculled);
  const Illumination a = culled_solver.solve(state_with(source), faces_on());
  const Illumination b = unculled_solver.solve(state_with(source), faces_on());
  EXPECT_LT(culled_solver.last_earth_ray_count(), unculled_solver.last_earth_ray_count());
  EXPECT_EQ(a.panels[0].earth_front, b.panels[0].earth_front);
  for (size_t r = 0; r < a.faces.size(); ++r) EXPECT_EQ(a.faces[r].earth, b.faces[r].earth) << a.faces[r].name;
}

TEST(EarthLight, RaytraceOptionsCheckTheEarthDensity) {
  const Spacecraft craft = test::make_spacecraft({}, {nadir_plate()});
  EXPECT_EQ(RaytraceOptions{}.earth_samples_per_m2, 100.0);
  RaytraceOptions bad;
  bad.earth_samples_per_m2 = 0.0;
  EXPECT_THROW(EmbreeShadowSolver(craft, bad), InternalError);
  EXPECT_EQ(earth_subdivisions(0.02, 100.0), kMinEarthSubdivisions);
  EXPECT_EQ(earth_subdivisions(1.0, 100.0), 10);
}

}  // namespace
}  // namespace umbra
