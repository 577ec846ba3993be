#include "umbra/flight/earth_radiation.hpp"

#include "umbra/flight/earth_surface.hpp"
#include "umbra/flight/sun.hpp"
#include "umbra/model/constants.hpp"
#include "umbra/model/radiation_source.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <thread>
#include <vector>

#include "support/input_error.hpp"

// Geometry throughout: the spacecraft on +x at r = R + h, the Sun at 1 au (S = 1361 W/m^2 exactly,
// solar_flux_w_m2 of 1 au), R = 6378.137 km. The closed forms the quadrature is held to:
//  - IR on a nadir plate: the cap seen from r is a cone of half-angle rho, sin(rho) = R / r, of
//    uniform radiance L = OLR / pi (Lambertian), so E = L int cos(psi) dOmega = L pi sin^2(rho)
//    = OLR (R / r)^2.
//  - IR on a plate whose normal is horizontal (perpendicular to the radius): the view factor of a
//    sphere from a plate perpendicular to the sphere's radius, F = [atan(1 / sqrt(H^2 - 1))
//    - sqrt(H^2 - 1) / H^2] / pi with H = r / R (Howell, A Catalog of Radiation Heat Transfer Configuration
//    Factors, factor C-23; Incropera's spacecraft view factors), E = OLR F.
//  - Albedo on a nadir plate at the subsolar point: no closed form; the reference is the integral
//    over the Earth's surface of a S cos(theta_sun) cos(theta_e) cos(theta_p) / (pi d^2) dA, written
//    below as composite Gauss-Legendre in the surface's own coordinates (colatitude and azimuth
//    about the sub-spacecraft point), not through the code's directions. It reproduces the two IR
//    closed forms to 1e-9 (Reference.ReproducesClosedForms), which checks the integrator itself.

namespace umbra {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kR = kEarthRadiationRadius_m;
constexpr double kS = 1361.0;
constexpr double kOlr = 237.0;
const double kAltitudes_m[] = {400e3, 800e3, 2000e3, 35786e3};

// ---------------------------------------------------------------------------------------------
// The independent reference: an integral over the Earth's surface.

/// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n from the Chebyshev guess).
void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.assign(static_cast<size_t>(n), 0.0);
  w.assign(static_cast<size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (n + 0.5));
    double dp = 0;
    for (int iter = 0; iter < 100; ++iter) {
      double p0 = 1.0, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1.0);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    x[static_cast<size_t>(i)] = z;
    w[static_cast<size_t>(i)] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
}

/// Radiance of the Earth point q (unit vector from the centre) [W/m^2/sr].
using Radiance = std::function<double(const Vec3& q_unit)>;

/// int over the visible cap of L(q) cos(theta_e) max(0, cos(theta_p)) / d^2 dA: the irradiance on a
/// plate of unit normal n at p. Surface coordinates: colatitude g in [0, g0] about p's direction
/// (g0 = acos(R / r), the horizon), azimuth b in [0, 2 pi); dA = R^2 sin(g) dg db. Composite
/// Gauss-Legendre, `panels` x `panels` (x 2 in azimuth) of 8 nodes each.
double surface_integral(const Vec3& p, const Vec3& n, const Radiance& radiance, int panels) {
  std::vector<double> gx, gw;
  gauss_legendre(8, gx, gw);
  const double r = p.norm();
  const Vec3 z = p / r;
  const Vec3 x = (std::abs(z.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(z).normalized();
  const Vec3 y = z.cross(x);
  const double g0 = std::acos(kR / r);
  double sum = 0;
  const int panels_b = 2 * panels;
  for (int pg = 0; pg < panels; ++pg) {
    for (size_t ig = 0; ig < gx.size(); ++ig) {
      const double g = g0 * (pg + 0.5 + 0.5 * gx[ig]) / panels;
      const double wg = 0.5 * gw[ig] * g0 / panels;
      for (int pb = 0; pb < panels_b; ++pb) {
        for (size_t ib = 0; ib < gx.size(); ++ib) {
          const double b = 2.0 * kPi * (pb + 0.5 + 0.5 * gx[ib]) / panels_b;
          const double wb = 0.5 * gw[ib] * 2.0 * kPi / panels_b;
          const Vec3 m = std::cos(g) * z + std::sin(g) * (std::cos(b) * x + std::sin(b) * y);
          const Vec3 q = kR * m;
          const Vec3 to_sc = p - q;
          const double d = to_sc.norm();
          const double cos_e = m.dot(to_sc) / d;
          const double cos_p = -n.dot(to_sc) / d;
          if (cos_e <= 0.0 || cos_p <= 0.0) continue;
          sum += wg * wb * radiance(m) * cos_e * cos_p / (d * d) * kR * kR * std::sin(g);
        }
      }
    }
  }
  return sum;
}

double ir_nadir_closed_form(double r) { return kOlr * (kR / r) * (kR / r); }

double ir_horizontal_closed_form(double r) {
  const double h = r / kR;
  const double s = std::sqrt(h * h - 1.0);
  return kOlr * (std::atan(1.0 / s) - s / (h * h)) / kPi;
}

Radiance albedo_radiance(double a, const Vec3& sun_unit) {
  return [a, sun_unit](const Vec3& m) { return a * kS * std::max(0.0, m.dot(sun_unit)) / kPi; };
}

// ---------------------------------------------------------------------------------------------
// The code under test.

const Vec3 kSunAt1Au = kAstronomicalUnit_m * Vec3::UnitX();

EarthRadiationInput input(const Vec3& r_sc, const Vec3& r_sun) {
  return EarthRadiationInput::at(Epoch::from_utc(2026, 3, 20, 12, 0, 0.0), r_sc, r_sun);
}

EarthRadiation constant_earth(double albedo, double olr, int directions = kDefaultEarthDirections) {
  return EarthRadiation(std::make_shared<ConstantAlbedo>(albedo), std::make_shared<ConstantEmission>(olr), directions);
}

double rel_error(double got, double want) { return std::abs(got - want) / want; }

/// The relative errors of the three closed-form checks at radius r with D directions. The
/// horizontal plate's error is the worst over four azimuths of its normal (the quadrature's
/// azimuth origin is the Sun's side, so the plate's azimuth from it matters).
struct Errors {
  double ir_nadir, ir_horizontal, albedo_nadir;
};

double reference_albedo_nadir(double r) {
  return surface_integral(r * Vec3::UnitX(), -Vec3::UnitX(), albedo_radiance(0.3, Vec3::UnitX()), 24);
}

Errors errors_at(double r, int directions, double albedo_reference) {
  const EarthRadiation earth = constant_earth(0.3, kOlr, directions);
  const Vec3 p = r * Vec3::UnitX();
  Errors e{};
  // IR: a generic Sun, so that the azimuth origin is not along an axis of the plates.
  const Vec3 sun = kAstronomicalUnit_m * Vec3(0.6, 0.7, 0.38).normalized();
  const DirectionalSource ir = earth.source_gcrf(input(p, sun));
  e.ir_nadir = rel_error(ir.irradiance_on(-Vec3::UnitX()).infrared_w_m2, ir_nadir_closed_form(r));
  for (double az_deg : {0.0, 17.0, 45.0, 90.0}) {
    const double az = az_deg * kDegToRad;
    const Vec3 n(0.0, std::cos(az), std::sin(az));
    e.ir_horizontal =
        std::max(e.ir_horizontal, rel_error(ir.irradiance_on(n).infrared_w_m2, ir_horizontal_closed_form(r)));
  }
  const DirectionalSource alb = earth.source_gcrf(input(p, kSunAt1Au));
  e.albedo_nadir = rel_error(alb.irradiance_on(-Vec3::UnitX()).solar_w_m2, albedo_reference);
  return e;
}

// ---------------------------------------------------------------------------------------------

TEST(DirectionalSource, IrradianceIsTheWeightedClippedCosineSum) {
  DirectionalSource s;
  s.directions.push_back({Vec3::UnitZ(), {100.0, 10.0}});
  s.directions.push_back({Vec3(0.6, 0.0, 0.8), {50.0, 0.0}});
  s.directions.push_back({-Vec3::UnitZ(), {1000.0, 1000.0}});  // behind the +z plate
  const BandIrradiance e = s.irradiance_on(Vec3::UnitZ());
  EXPECT_DOUBLE_EQ(e.solar_w_m2, 100.0 + 0.8 * 50.0);
  EXPECT_DOUBLE_EQ(e.infrared_w_m2, 10.0);
  EXPECT_DOUBLE_EQ(s.total_weight().solar_w_m2, 1150.0);
  // Turning the source and the plate together changes nothing.
  const Mat3 rot = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const BandIrradiance turned = s.rotated(rot).irradiance_on(rot * Vec3::UnitZ());
  EXPECT_NEAR(turned.solar_w_m2, e.solar_w_m2, 1e-12);
  EXPECT_NEAR(turned.infrared_w_m2, e.infrared_w_m2, 1e-12);
  const DirectionalSource sun = DirectionalSource::parallel(Vec3::UnitX(), {kS, 0.0});
  EXPECT_DOUBLE_EQ(sun.irradiance_on(Vec3(0.5, std::sqrt(0.75), 0.0)).solar_w_m2, 0.5 * kS);
}

TEST(EarthCapQuadrature, HasExactlyTheAskedDirectionsAndTheConesSolidAngle) {
  for (int d : {1, 2, 3, 7, 8, 16, 64, 100, 255, 256, 257, 1000, 4096}) {
    const EarthCapQuadrature q(d);
    ASSERT_EQ(q.size(), d);
    double area = 0;
    for (const CapCell& c : q.cells()) {
      EXPECT_GT(c.area_fraction, 0.0);
      EXPECT_GT(c.u_fraction, 0.0);
      EXPECT_LT(c.u_fraction, 1.0);
      area += c.area_fraction;
    }
    EXPECT_NEAR(area, 1.0, 1e-13) << d;
    // Every direction meets the sphere at the point the sample names, inside the cone.
    const CapFrame f = q.frame((kR + 700e3) * Vec3(0.3, -0.4, 0.866).normalized(), kSunAt1Au);
    ASSERT_TRUE(f.visible);
    double omega = 0;
    for (int k = 0; k < q.size(); ++k) {
      const CapSample s = q.sample(f, k);
      omega += s.solid_angle_sr;
      EXPECT_NEAR(s.direction.norm(), 1.0, 1e-14);
      const Vec3 q_m = kR * s.point_unit;
      const Vec3 along = (q_m - f.position_m);
      EXPECT_NEAR(along.normalized().dot(s.direction), 1.0, 1e-12);
      EXPECT_LT(s.point_unit.dot(-f.nadir), 1.0 + 1e-15);
      EXPECT_GT(s.point_unit.dot(-f.nadir), kR / f.distance_m - 1e-12);  // on the visible cap
    }
    EXPECT_NEAR(omega, f.cone_solid_angle_sr, 1e-12 * f.cone_solid_angle_sr);
  }
  EXPECT_THROW(EarthCapQuadrature(0), std::invalid_argument);
  EXPECT_THROW(EarthCapQuadrature(4097), std::invalid_argument);
}

TEST(EarthCapQuadrature, CellsHaveAboutEqualSolidAngles) {
  // Every ring gets its share of D: a cell's solid angle is within one cell of a ring's rounding
  // of 1/D; and every direction count up to the limit gives every ring a cell.
  for (int d = 1; d <= 4096; ++d) {
    const EarthCapQuadrature q(d);
    ASSERT_EQ(q.size(), d);
    for (const CapCell& c : q.cells()) ASSERT_GT(c.area_fraction, 0.0) << d;
  }
  const EarthCapQuadrature q;
  EXPECT_EQ(q.size(), 256);
  EXPECT_EQ(q.rings(), 14);
  for (const CapCell& c : q.cells()) {
    EXPECT_GT(c.area_fraction * 256, 0.6);
    EXPECT_LT(c.area_fraction * 256, 1.6);
  }
}

TEST(Reference, ReproducesClosedForms) {
  // The test's own integrator against the two IR closed forms: it must be far more accurate than
  // the 0.5 % it judges the code by.
  const Radiance ir = [](const Vec3&) { return kOlr / kPi; };
  for (double h : kAltitudes_m) {
    const double r = kR + h;
    const Vec3 p = r * Vec3::UnitX();
    EXPECT_LT(rel_error(surface_integral(p, -Vec3::UnitX(), ir, 24), ir_nadir_closed_form(r)), 1e-9) << h;
    EXPECT_LT(rel_error(surface_integral(p, Vec3::UnitY(), ir, 24), ir_horizontal_closed_form(r)), 2e-6) << h;
  }
}

TEST(EarthRadiation, ClosedFormsWithinHalfAPercentAtTheDefaultAndConverging) {
  for (double h : kAltitudes_m) {
    const double r = kR + h;
    const double albedo_ref = reference_albedo_nadir(r);
    const Errors e = errors_at(r, kDefaultEarthDirections, albedo_ref);
    EXPECT_LT(e.ir_nadir, 1e-12) << h;  // exact: cos(psi) is linear in the quadrature's r^2
    EXPECT_LT(e.ir_horizontal, 0.005) << h;
    EXPECT_LT(e.albedo_nadir, 0.005) << h;
    // Converging: four times the directions, a smaller error.
    double last_h = 1.0, last_a = 1.0;
    for (int d : {64, 256, 1024, 4096}) {
      const Errors ed = errors_at(r, d, albedo_ref);
      EXPECT_LT(ed.ir_horizontal, last_h) << h << " m, " << d << " directions";
      EXPECT_LT(ed.albedo_nadir, last_a) << h << " m, " << d << " directions";
      last_h = ed.ir_horizontal;
      last_a = ed.albedo_nadir;
    }
  }
}

TEST(EarthRadiation, ErrorTable) {
  // The figures docs/models.md quotes (relative errors, D directions).
  std::printf("%-10s %6s %12s %12s %12s\n", "alt_km", "D", "ir_nadir", "ir_horiz", "albedo_nadir");
  for (double h : kAltitudes_m) {
    const double r = kR + h;
    const double albedo_ref = reference_albedo_nadir(r);
    for (int d : {16, 64, 128, 256, 512, 1024, 4096}) {
      const Errors e = errors_at(r, d, albedo_ref);
      std::printf("%-10.0f %6d %12.2e %12.2e %12.2e\n", h / 1e3, d, e.ir_nadir, e.ir_horizontal, e.albedo_nadir);
      if (d >= kDefaultEarthDirections) {
        EXPECT_LT(e.ir_horizontal, 0.005);
        EXPECT_LT(e.albedo_nadir, 0.005);
      }
    }
  }
}

TEST(EarthRadiation, IssueAnchorsAt500Km) {
  // Issue 27: at 500 km a nadir face gets about 349 W/m^2 of albedo (a = 0.3, Sun overhead,
  // S = 1361) and about 204 W/m^2 of IR (OLR 237: 237 (6378.137 / 6878.137)^2 = 203.80).
  const double r = kR + 500e3;
  const EarthRadiation earth = constant_earth(0.3, kOlr);
  const BandIrradiance e = earth.source_gcrf(input(r * Vec3::UnitX(), kSunAt1Au)).irradiance_on(-Vec3::UnitX());
  EXPECT_NEAR(e.infrared_w_m2, 203.80, 0.01);
  EXPECT_NEAR(e.solar_w_m2, 349.0, 1.0);
  EXPECT_NEAR(e.solar_w_m2, reference_albedo_nadir(r), 0.005 * reference_albedo_nadir(r));
}

TEST(EarthRadiation, TerminatorAcrossTheCapAgainstTheSurfaceIntegral) {
  // Off the subsolar point the terminator crosses the cap and the radiance has a kink there; plates
  // tilted both ways. The reference integral is made finer to resolve the kink.
  const double r = kR + 600e3;
  const Vec3 p = r * Vec3::UnitX();
  const EarthRadiation earth = constant_earth(0.3, kOlr);
  const double scale = 0.3 * kS * (kR / r) * (kR / r);
  double worst = 0;
  for (double sun_deg : {30.0, 60.0, 85.0, 100.0}) {
    const Vec3 sun_unit(std::cos(sun_deg * kDegToRad), std::sin(sun_deg * kDegToRad), 0.0);
    const DirectionalSource src = earth.source_gcrf(input(p, kAstronomicalUnit_m * sun_unit));
    for (const Vec3& n :
         {Vec3(-1, 0, 0), Vec3(-1, 1, 0).normalized(), Vec3(-1, -1, 0).normalized(), Vec3(-1, 0, 1).normalized()}) {
      const double want = surface_integral(p, n, albedo_radiance(0.3, sun_unit), 64);
      const double got = src.irradiance_on(n).solar_w_m2;
      // 1 % of the subsolar nadir value: the scale of the field, since near the terminator the
      // plate's own value goes to zero.
      EXPECT_NEAR(got, want, 0.01 * scale) << sun_deg << " deg, n = " << n.transpose();
      worst = std::max(worst, std::abs(got - want) / scale);
    }
  }
  std::printf("terminator across the cap, 600 km, D = 256: worst error %.2e of a S (R / r)^2\n", worst);
}

TEST(EarthRadiation, DarkCapGivesNoAlbedo) {
  // At the antisolar point at 400 km every visible point is at least 70 deg into the night.
  const double r = kR + 400e3;
  const EarthRadiation earth = constant_earth(0.3, kOlr);
  const DirectionalSource src = earth.source_gcrf(input(-r * Vec3::UnitX(), kSunAt1Au));
  EXPECT_EQ(src.total_weight().solar_w_m2, 0.0);
  EXPECT_NEAR(src.irradiance_on(Vec3::UnitX()).infrared_w_m2, ir_nadir_closed_form(r), 1e-9);
}

TEST(EarthRadiation, MissingModelsAndPositionsInsideTheEarth) {
  const Vec3 p = (kR + 500e3) * Vec3::UnitX();
  const EarthRadiation ir_only(nullptr, std::make_shared<ConstantEmission>(kOlr));
  const DirectionalSource a = ir_only.source_gcrf(input(p, kSunAt1Au));
  EXPECT_EQ(a.directions.size(), 256u);
  EXPECT_EQ(a.total_weight().solar_w_m2, 0.0);
  EXPECT_GT(a.total_weight().infrared_w_m2, 0.0);
  const EarthRadiation albedo_only(std::make_shared<ConstantAlbedo>(0.3), nullptr);
  EXPECT_EQ(albedo_only.source_gcrf(input(p, kSunAt1Au)).total_weight().infrared_w_m2, 0.0);
  const EarthRadiation earth = constant_earth(0.3, kOlr);
  EXPECT_TRUE(earth.source_gcrf(input(0.5 * kR * Vec3::UnitY(), kSunAt1Au)).empty());
  EXPECT_TRUE(earth.source_gcrf(input(Vec3(NAN, 0, 0), kSunAt1Au)).empty());
  // Sun along nadir exactly (the azimuth falls back to a fixed origin) and a zero Sun: finite.
  for (const Vec3& sun : {Vec3(kSunAt1Au), Vec3(-kSunAt1Au), Vec3(Vec3::Zero())}) {
    const DirectionalSource s = earth.source_gcrf(input(p, sun));
    ASSERT_EQ(s.directions.size(), 256u);
    for (const SourceDirection& d : s.directions) {
      ASSERT_TRUE(std::isfinite(d.weight.solar_w_m2) && std::isfinite(d.weight.infrared_w_m2));
      ASSERT_NEAR(d.direction.norm(), 1.0, 1e-14);
    }
  }
}

TEST(EarthRadiation, SameBitsInAnyThread) {
  const EarthRadiation earth(std::make_shared<KnockeAlbedo>(), std::make_shared<KnockeEmission>(), 300);
  const EarthRadiationInput in = input((kR + 550e3) * Vec3(0.2, 0.9, 0.4).normalized(), kSunAt1Au);
  const DirectionalSource here = earth.source_gcrf(in);
  std::vector<DirectionalSource> there(2);
  std::thread t0([&] { there[0] = earth.source_gcrf(in); });
  std::thread t1([&] { earth.source_gcrf(in, there[1]); });
  t0.join();
  t1.join();
  for (const DirectionalSource& s : there) {
    ASSERT_EQ(s.directions.size(), here.directions.size());
    for (size_t i = 0; i < s.directions.size(); ++i) {
      ASSERT_EQ(std::memcmp(&s.directions[i], &here.directions[i], sizeof(SourceDirection)), 0) << i;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Knocke.

/// Days from 1981-12-22T00:00 UTC to y-m-d 00:00 UTC, from the civil-to-Julian-day formula
/// (Fliegel & Van Flandern 1968), independent of the code's Epoch.
double days_since_knocke_t0(int y, int m, int d) {
  const auto jdn = [](int yy, int mm, int dd) {
    const int a = (14 - mm) / 12, y2 = yy + 4800 - a, m2 = mm + 12 * a - 3;
    return dd + (153 * m2 + 2) / 5 + 365 * y2 + y2 / 4 - y2 / 100 + y2 / 400 - 32045;
  };
  return static_cast<double>(jdn(y, m, d) - jdn(1981, 12, 22));
}

TEST(Knocke, AlbedoAndEmissivityAgainstTheFormula) {
  // a = 0.34 + 0.10 cos(w dt) sin(lat) + 0.29 P2(sin lat), e = 0.68 - 0.07 cos(w dt) sin(lat)
  // - 0.18 P2(sin lat), w = 2 pi / 365.25 d. The Epoch counts SI seconds, so the leap seconds since
  // 1981 (17 s) shift the phase by 3.4e-6 rad against this day count: < 1e-6 in a and e.
  const KnockeAlbedo albedo;
  const KnockeEmission emission;
  struct Date {
    int y, m, d;
  };
  for (const Date& date :
       {Date{1981, 12, 22}, Date{2000, 1, 1}, Date{2026, 3, 20}, Date{2026, 6, 21}, Date{2030, 9, 23}}) {
    const Epoch t = Epoch::from_utc(date.y, date.m, date.d, 0, 0, 0.0);
    const double c = std::cos(2.0 * kPi * days_since_knocke_t0(date.y, date.m, date.d) / 365.25);
    for (double lat_deg : {-90.0, -60.0, -23.4, 0.0, 10.0, 45.0, 75.0, 90.0}) {
      const double x = std::sin(lat_deg * kDegToRad);
      const double p2 = 0.5 * (3.0 * x * x - 1.0);
      const EarthPoint point = EarthPoint::from_lat_lon(lat_deg * kDegToRad, 1.234);
      EXPECT_NEAR(albedo.albedo_at(point, t), 0.34 + 0.10 * c * x + 0.29 * p2, 1e-6) << date.y << " " << lat_deg;
      // Exitance e S / 4 with S = 1361.
      EXPECT_NEAR(emission.exitance_at(point, t, kS), (0.68 - 0.07 * c * x - 0.18 * p2) * kS / 4.0, 1e-6 * kS)
          << date.y << " " << lat_deg;
    }
  }
  // Landmarks: at t0 the north pole reflects 0.73 and emits 0.43; the equator 0.195 and 0.77; half a
  // year on the north pole reflects 0.34 - 0.10 + 0.29 = 0.53.
  const KnockeCoefficients k;
  EXPECT_NEAR(knocke_albedo(k, 1.0, 0.0), 0.73, 1e-15);
  EXPECT_NEAR(knocke_emissivity(k, 1.0, 0.0), 0.43, 1e-15);
  EXPECT_NEAR(knocke_albedo(k, 0.0, 0.0), 0.195, 1e-15);
  EXPECT_NEAR(knocke_emissivity(k, 0.0, 0.0), 0.77, 1e-15);
  EXPECT_NEAR(knocke_albedo(k, 1.0, kPi), 0.53, 1e-15);
  EXPECT_NEAR(knocke_phase_rad(k, knocke_reference_epoch() + 365.25 * 86400.0), 2.0 * kPi, 1e-12);
}

TEST(Knocke, DrivesTheSourceWithTheEarthFixedLatitude) {
  // Over the north pole at 800 km with the Sun along +z (northern summer solstice geometry),
  // Knocke's albedo source against the surface integral of the same model.
  const Epoch t = Epoch::from_utc(2026, 6, 21, 0, 0, 0.0);
  const Mat3 itrf = earth_fixed_from_gcrf(t);
  const Vec3 pole_gcrf = itrf.transpose() * Vec3::UnitZ();
  const double r = kR + 800e3;
  const Vec3 p = r * pole_gcrf;
  const Vec3 sun_unit = pole_gcrf;
  EarthRadiationInput in = EarthRadiationInput::at(t, p, kAstronomicalUnit_m * sun_unit);
  const EarthRadiation earth(std::make_shared<KnockeAlbedo>(), std::make_shared<KnockeEmission>());
  const BandIrradiance got = earth.source_gcrf(in).irradiance_on(-pole_gcrf);
  const KnockeCoefficients k;
  const double phase = knocke_phase_rad(k, t);
  const double flux = in.solar_flux_w_m2;
  const Radiance alb = [&](const Vec3& m) {
    const double x = (itrf * m).z();
    return knocke_albedo(k, x, phase) * flux * std::max(0.0, m.dot(sun_unit)) / kPi;
  };
  const Radiance ir = [&](const Vec3& m) { return knocke_emissivity(k, (itrf * m).z(), phase) * flux / (4.0 * kPi); };
  EXPECT_NEAR(got.solar_w_m2, surface_integral(p, -pole_gcrf, alb, 24), 0.005 * got.solar_w_m2);
  EXPECT_NEAR(got.infrared_w_m2, surface_integral(p, -pole_gcrf, ir, 24), 0.005 * got.infrared_w_m2);
}

// ---------------------------------------------------------------------------------------------
// The grid.

constexpr const char* kGrid =
    "# a 3 x 4 test map\n"
    "latitude_deg,longitude_deg,albedo,emissivity\n"
    "-45,0,0.1,0.5\n-45,90,0.2,0.5\n-45,180,0.3,0.5\n-45,270,0.4,0.5\n"
    "0,0,0.5,0.6\n0,90,0.6,0.6\n0,-180,0.7,0.6\n0,-90,0.8,0.6\n"
    "\n"
    "45,0,0.9,0.7\r\n45,90,1.0,0.7\n45,180,0.0,0.7\n45,270,0.1,0.7\n";

TEST(EarthGrid, BilinearPeriodicInLongitudeAndHeldPoleward) {
  const EarthGrid g = EarthGrid::parse(kGrid, "map.csv");
  EXPECT_EQ(g.latitudes(), 3);
  EXPECT_EQ(g.longitudes(), 4);
  EXPECT_TRUE(g.has_emissivity());
  EXPECT_DOUBLE_EQ(g.albedo(0, 90), 0.6);
  EXPECT_DOUBLE_EQ(g.albedo(0, -90), 0.8);  // -90 is 270
  EXPECT_DOUBLE_EQ(g.albedo(0, 180), 0.7);  // given as -180
  EXPECT_NEAR(g.albedo(0, 45), 0.55, 1e-15);
  EXPECT_NEAR(g.albedo(22.5, 45), 0.25 * (0.5 + 0.6 + 0.9 + 1.0), 1e-15);
  EXPECT_NEAR(g.albedo(0, 315), 0.5 * (0.8 + 0.5), 1e-15);  // across the seam
  EXPECT_NEAR(g.albedo(0, -45), 0.5 * (0.8 + 0.5), 1e-15);  // the same place
  EXPECT_NEAR(g.albedo(0, 405), 0.55, 1e-15);               // beyond 360
  EXPECT_NEAR(g.albedo(80, 90), 1.0, 1e-15);                // poleward of 45: the 45 row
  EXPECT_NEAR(g.albedo(-90, 0), 0.1, 1e-15);
  EXPECT_NEAR(g.emissivity(-22.5, 10), 0.55, 1e-15);

  // Through the models: the grid's albedo and e S / 4.
  const auto grid = std::make_shared<const EarthGrid>(g);
  const EarthPoint pt = EarthPoint::from_lat_lon(22.5 * kDegToRad, 45 * kDegToRad);
  EXPECT_NEAR(GridAlbedo(grid).albedo_at(pt, Epoch()), 0.75, 1e-12);
  EXPECT_NEAR(GridEmission(grid).exitance_at(pt, Epoch(), kS), 0.65 * kS / 4.0, 1e-9);
}

TEST(EarthGrid, UnevenSpacingInterpolatesLikeTheEvenOne) {
  // Nodes at uneven latitudes and longitudes (the search path; the map above is even, the division
  // path) of a field linear in both: bilinear interpolation reproduces it inside every cell.
  const auto field = [](double lat, double lon) { return 0.002 * (lat + 90.0) + 0.001 * lon; };
  std::string text = "latitude_deg,longitude_deg,albedo\n";
  for (double lat : {-70.0, -20.0, 5.0, 60.0})
    for (double lon : {10.0, 40.0, 150.0, 300.0}) {
      text += std::to_string(lat) + "," + std::to_string(lon) + "," + std::to_string(field(lat, lon)) + "\n";
    }
  const EarthGrid g = EarthGrid::parse(text, "uneven.csv");
  for (double lat : {-70.0, -45.5, 0.0, 4.9, 33.0, 60.0})
    for (double lon : {10.0, 25.0, 149.0, 151.0, 299.9}) EXPECT_NEAR(g.albedo(lat, lon), field(lat, lon), 1e-6);
  // Across the seam, 70 deg from 300 to 10 + 360: a quarter of the way at 317.5, 65/70 at 5 (= 365).
  EXPECT_NEAR(g.albedo(5.0, 317.5), 0.75 * field(5.0, 300.0) + 0.25 * field(5.0, 10.0), 1e-6);
  EXPECT_NEAR(g.albedo(5.0, 5.0), (5.0 * field(5.0, 300.0) + 65.0 * field(5.0, 10.0)) / 70.0, 1e-6);
}

TEST(EarthGrid, UniformGridEqualsTheConstantModel) {
  std::string text = "latitude_deg,longitude_deg,albedo\n";
  for (int lat = -90; lat <= 90; lat += 30)
    for (int lon = 0; lon < 360; lon += 60) text += std::to_string(lat) + "," + std::to_string(lon) + ",0.3\n";
  const auto grid = std::make_shared<const EarthGrid>(EarthGrid::parse(text, "uniform.csv"));
  EXPECT_FALSE(grid->has_emissivity());
  EXPECT_THROW(GridEmission{grid}, std::invalid_argument);
  const Vec3 p = (kR + 700e3) * Vec3(0.3, 0.5, -0.4).normalized();
  const Vec3 sun = kAstronomicalUnit_m * Vec3(0.5, 0.6, -0.1).normalized();
  const EarthRadiation from_grid(std::make_shared<GridAlbedo>(grid), nullptr);
  const EarthRadiation constant(std::make_shared<ConstantAlbedo>(0.3), nullptr);
  const DirectionalSource a = from_grid.source_gcrf(input(p, sun));
  const DirectionalSource b = constant.source_gcrf(input(p, sun));
  ASSERT_EQ(a.directions.size(), b.directions.size());
  for (size_t i = 0; i < a.directions.size(); ++i) {
    EXPECT_NEAR(a.directions[i].weight.solar_w_m2, b.directions[i].weight.solar_w_m2, 1e-12);
  }
}

TEST(EarthGrid, RefusesBadFilesNamingTheLine) {
  const std::string header = "latitude_deg,longitude_deg,albedo\n";
  const test::BadText cases[] = {
      {"no header", "0,0,0.3\n", 1, "header"},
      {"misnamed column", "lat,lon,albedo\n0,0,0.3\n", 1, "header"},
      {"too few values", header + "0,0,0.3\n10,0\n", 3, "expected 3"},
      {"too many values", header + "0,0,0.3,0.5\n", 2, "expected 3"},
      {"not a number", header + "0,east,0.3\n", 2, "longitude_deg 'east'"},
      {"latitude range", header + "91,0,0.3\n", 2, "latitude_deg 91"},
      {"longitude range", header + "0,360,0.3\n", 2, "longitude_deg 360"},
      {"albedo range", header + "0,0,1.5\n", 2, "albedo 1.5"},
      {"emissivity range", "latitude_deg,longitude_deg,albedo,emissivity\n0,0,0.3,-0.1\n", 2, "emissivity -0.1"},
      {"repeated meridian", header + "0,-180,0.3\n0,0,0.3\n0,180,0.3\n", 4, "already given on line 2"},
  };
  for (const test::BadText& c : cases) {
    EXPECT_TRUE(test::throws_input_error(
        [&] { EarthGrid::parse(c.text, "map.csv"); },
        {.file = "map.csv", .location = "line " + std::to_string(c.line), .words = {c.message}}))
        << c.what;
  }
  EXPECT_TRUE(
      test::throws_input_error([&] { EarthGrid::parse(header + "0,0,0.3\n0,90,0.3\n10,0,0.3\n", "map.csv"); },
                               {.file = "map.csv", .location = "", .words = {"missing latitude 10", "longitude 90"}}));
  EXPECT_TRUE(test::throws_input_error([&] { EarthGrid::parse(header, "map.csv"); },
                                       {.file = "map.csv", .words = {"no nodes"}}));
  EXPECT_TRUE(test::throws_input_error([&] { EarthGrid::read("no/such/map.csv"); }, {.file = "no/such/map.csv"}));
}

// ---------------------------------------------------------------------------------------------
// The frame and the flux.

TEST(EarthFrame, SubsolarPointAtNoonUtcNearGreenwich) {
  // At 12:00 UTC the Sun is over the meridian where local mean noon is, 0 deg, give or take the
  // equation of time (at most 16.5 min: 4.1 deg); at the March equinox over the equator.
  const Epoch t = Epoch::from_utc(2026, 3, 20, 12, 0, 0.0);
  const Mat3 r = earth_fixed_from_gcrf(t);
  EXPECT_NEAR((r * r.transpose() - Mat3::Identity()).norm(), 0.0, 1e-14);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
  const EarthPoint sub{(r * PreciseSun().position_gcrf_m(t)).normalized()};
  EXPECT_NEAR(sub.longitude_rad() * kRadToDeg, 0.0, 4.2);
  EXPECT_NEAR(sub.latitude_rad() * kRadToDeg, 0.0, 0.5);
  // The pole moves by precession only, 0.13 deg in 26 years (20"/yr in declination).
  EXPECT_NEAR(std::acos((r.transpose() * Vec3::UnitZ()).z()) * kRadToDeg, 0.14, 0.03);
  // One sidereal day later the Earth has turned once: the same rotation within precession.
  const Mat3 r1 = earth_fixed_from_gcrf(t + 86164.0905);
  EXPECT_LT((r1 - r).norm(), 1e-5);
}

TEST(SolarFlux, InverseSquareOfTheDistanceInAu) {
  EXPECT_DOUBLE_EQ(solar_flux_w_m2(kAstronomicalUnit_m), 1361.0);
  EXPECT_DOUBLE_EQ(solar_flux_w_m2(2.0 * kAstronomicalUnit_m), 1361.0 / 4.0);
  EXPECT_EQ(solar_flux_w_m2(0.0), 0.0);
  EXPECT_EQ(solar_flux_w_m2(NAN), 0.0);
}

}  // namespace
}  // namespace umbra
