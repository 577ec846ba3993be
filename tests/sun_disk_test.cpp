// The finite solar disk (issue 9, item 2): the quadrature's directions, the decorator's forwarding
// of a point Sun, the penumbra behind a straight edge through both solvers against the analytic
// profile of a uniform disk cut by a straight line, the scenario keys.
#include "umbra/model/error.hpp"
#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/simulation.hpp"
#include "umbra/flight/sun.hpp"
#include "umbra/model/sun_disk.hpp"
#include "umbra/projection/contour_projection_solver.hpp"
#include "umbra/raytrace/embree_shadow_solver.hpp"
#include "umbra/scenario/solver_factory.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <new>
#include <numbers>

#include "support/allocation_counter.hpp"
#include "support/compare.hpp"
#include "support/input_error.hpp"

namespace umbra {
namespace {

constexpr double kPi = std::numbers::pi;

// The stated half-plane discrepancy of the quadrature (sun_disk.hpp): the largest difference,
// over edge orientations and offsets, between the share of directions on one side of a line and
// the share of the disk's area. Measured by MeasuredHalfPlaneDiscrepancy below over 720
// orientations (sup over the offsets exactly) and seeds 0..9, then rounded up; between two sampled
// orientations (0.5 deg apart) every point's projection moves by at most 0.25 deg * pi / 180 of
// the radius, and the disk's share moves by at most 2/pi per unit offset, which the bound adds.
double stated_discrepancy(int samples) {
  const double between_orientations = (2.0 / kPi) * (0.25 * kPi / 180.0);
  switch (samples) {
    case 16: return 0.16 + between_orientations;
    case 64: return 0.065 + between_orientations;
    case 256: return 0.025 + between_orientations;
    case 1024: return 0.01 + between_orientations;
    default: ADD_FAILURE() << "no stated discrepancy for D = " << samples; return 0.0;
  }
}

// Share of the unit disk on the side x < rho of a vertical line: the circular segment.
double disk_share_below(double rho) {
  if (rho <= -1.0) return 0.0;
  if (rho >= 1.0) return 1.0;
  return 1.0 - (std::acos(rho) - rho * std::sqrt(1.0 - rho * rho)) / kPi;
}

// Its antiderivative, zero at rho = -1 (d/drho gives disk_share_below), for cell averages.
double disk_share_integral(double rho) {
  const double c = std::clamp(rho, -1.0, 1.0);
  const double s = std::sqrt(1.0 - c * c);
  return c - (c * std::acos(c) - s + s * s * s / 3.0) / kPi + std::max(0.0, rho - 1.0);
}

// Exact sup over t of |share of points with x.n < t - share of the disk with x.n < t|: the
// empirical distribution only jumps at the points, so the sup is at one side of a jump.
double half_plane_discrepancy(std::vector<double> projections) {
  std::sort(projections.begin(), projections.end());
  const double d = static_cast<double>(projections.size());
  double worst = 0.0;
  for (size_t k = 0; k < projections.size(); ++k) {
    const double a = disk_share_below(projections[k]);
    worst = std::max({worst, std::fabs(k / d - a), std::fabs((k + 1) / d - a)});
  }
  return worst;
}

// The quadrature's points, as placed on the sky and seen from the panel, are the pattern moved
// radially: a pattern point at radius r lands at gnomonic radius rho(r) = tan(theta) / tan(alpha)
// (in units of the disk's radius), with sin(theta / 2) = r sin(alpha / 2). radial_shift is the
// largest |rho(r) - r|, eps. Moving every point by at most eps changes the share of points below a
// line at t only to a share below t - eps or t + eps, and the disk's share has slope at most 2/pi,
// so the discrepancy against the flat disk grows by at most (2/pi) eps.
double radial_shift(double alpha) {
  double eps = 0.0;
  for (int k = 0; k <= 1000; ++k) {
    const double r = k / 1000.0;
    const double theta = 2.0 * std::asin(r * std::sin(0.5 * alpha));
    eps = std::max(eps, std::fabs(std::tan(theta) / std::tan(alpha) - r));
  }
  return eps;
}

double flattening_shift(double alpha) { return (2.0 / kPi) * radial_shift(alpha); }

// ---------------------------------------------------------------------------------------------
// The direction set.

TEST(SunDisk, AngularRadiusAtOneAu) {
  // asin(695 700 km / 1 au) = 0.266 deg; the issue's figure.
  EXPECT_NEAR(sun_angular_radius(kAstronomicalUnit_m) * kRadToDeg, 0.2665, 1e-4);
  EXPECT_NEAR(std::sin(sun_angular_radius(2.0 * kAstronomicalUnit_m)),
              0.5 * std::sin(sun_angular_radius(kAstronomicalUnit_m)), 1e-16);
}

TEST(SunDisk, DirectionsAreUnitAndInsideTheDisk) {
  const Vec3 centre = Vec3(0.3, -0.5, 0.8).normalized();
  for (double alpha : {sun_angular_radius(kAstronomicalUnit_m), 2.0 * kDegToRad, 30.0 * kDegToRad}) {
    for (int samples : {1, 16, 50, 64, 1024}) {
      std::vector<Vec3> dirs;
      sun_disk_directions(sun_disk_pattern({samples, 7}), centre, alpha, dirs);
      ASSERT_EQ(dirs.size(), static_cast<size_t>(samples));
      double farthest = 0.0;
      for (const Vec3& d : dirs) {
        EXPECT_NEAR(d.norm(), 1.0, 1e-15);
        farthest = std::max(farthest, angle_between(d, centre));
      }
      // angle_between is accurate to ~1e-8 rad near 0 (acos of a dot), hence the slack.
      EXPECT_LE(farthest, alpha + 1e-8) << "alpha " << alpha << " D " << samples;
      // The outermost stratum lies beyond sqrt(1 - 1/D) of the radius; theta = 2 asin(r sin(alpha / 2))
      // is below r alpha by < 1 % up to alpha = 30 deg.
      EXPECT_GE(farthest, std::sqrt(1.0 - 1.0 / samples) * alpha * 0.99);
    }
  }
}

TEST(SunDisk, StrataHaveEqualAreas) {
  // Stratum k is the annulus between radii sqrt(k / D) and sqrt((k + 1) / D), 1/D of the disk's
  // area, with one point in it: so exactly k points lie within radius sqrt(k / D), whatever the
  // jitter, for every k.
  for (int samples : {16, 50, 64}) {
    for (std::uint64_t seed : {0ULL, 1ULL, 12345ULL}) {
      const std::vector<Vec2> pts = sun_disk_pattern({samples, seed});
      for (int k = 0; k <= samples; ++k) {
        const double r2 = static_cast<double>(k) / samples;
        const long inside = std::count_if(pts.begin(), pts.end(), [&](const Vec2& p) { return p.squaredNorm() < r2; });
        EXPECT_EQ(inside, k) << "D " << samples << " seed " << seed;
      }
    }
  }
}

TEST(SunDisk, DeterministicPerSeed) {
  const Vec3 centre = Vec3::UnitZ();
  std::vector<Vec3> a, b, c;
  sun_disk_directions(sun_disk_pattern({64, 3}), centre, 0.01, a);
  sun_disk_directions(sun_disk_pattern({64, 3}), centre, 0.01, b);
  sun_disk_directions(sun_disk_pattern({64, 4}), centre, 0.01, c);
  int differ = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k], b[k]);  // bit for bit
    differ += a[k] != c[k];
  }
  EXPECT_EQ(differ, 64) << "another seed jitters every stratum differently";
}

TEST(SunDisk, MeanDirectionIsTheCentre) {
  // The golden-angle turns spread the points of every radius evenly round the disk, so their mean
  // is near the centre; a loose bound, 0.1 of the radius, is what a quadrature with a visibly
  // off-centre disk would break (the measured figure is printed).
  const double alpha = 0.01;
  const Vec3 centre = Vec3(1, 2, 3).normalized();
  double worst = 0.0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    std::vector<Vec3> dirs;
    sun_disk_directions(sun_disk_pattern({64, seed}), centre, alpha, dirs);
    Vec3 mean = Vec3::Zero();
    for (const Vec3& d : dirs) mean += d;
    mean /= static_cast<double>(dirs.size());
    worst = std::max(worst, angle_between(mean.normalized(), centre) / alpha);
  }
  std::printf("largest offset of the mean direction, 20 seeds, D = 64: %.4f alpha\n", worst);
  EXPECT_LT(worst, 0.1);
}

TEST(SunDisk, RejectsSampleCountsOutOfRange) {
  EXPECT_THROW(sun_disk_pattern({0, 0}), std::invalid_argument);
  EXPECT_THROW(sun_disk_pattern({2048, 0}), std::invalid_argument);
  EXPECT_NO_THROW(sun_disk_pattern({1, 0}));
  EXPECT_NO_THROW(sun_disk_pattern({1024, 0}));
}

TEST(SunDisk, MeasuredHalfPlaneDiscrepancy) {
  for (int samples : {16, 64, 256, 1024}) {
    double worst = 0.0, sum = 0.0;
    int count = 0;
    for (std::uint64_t seed = 0; seed < 10; ++seed) {
      const std::vector<Vec2> pts = sun_disk_pattern({samples, seed});
      std::vector<double> proj(pts.size());
      for (int o = 0; o < 720; ++o) {
        const double phi = o * kPi / 360.0;
        const Vec2 n(std::cos(phi), std::sin(phi));
        for (size_t k = 0; k < pts.size(); ++k) proj[k] = pts[k].dot(n);
        const double e = half_plane_discrepancy(proj);
        worst = std::max(worst, e);
        sum += e;
        ++count;
      }
    }
    std::printf("D = %4d: half-plane discrepancy max %.4f, mean over orientations %.4f (seeds 0..9)\n", samples, worst,
                sum / count);
    EXPECT_LE(worst, stated_discrepancy(samples) - (2.0 / kPi) * (0.25 * kPi / 180.0));
  }
}

// ---------------------------------------------------------------------------------------------
// Penumbra behind a straight edge: a flat plate over x < 0.5 at height h above a panel in the
// plane z = 0 (u = x, v = y), the Sun along +z, the panel's cells in a row across the edge.

struct EdgeScene {
  double height_m;
  double x0, length;  // the panel spans [x0, x0 + length] along x
  int cells;
  Spacecraft spacecraft() const {
    Spacecraft sc;
    const double h = height_m;
    // Two triangles, open: both solvers take a flat plate (the projection solver on its face-union path).
    sc.parts.push_back(
        {"plate", TriangleMesh::from_triangles({Vec3(-1, -1, h), Vec3(0.5, -1, h), Vec3(0.5, 1, h), Vec3(-1, 1, h)},
                                               {{0, 1, 2}, {0, 2, 3}})});
    sc.panels.push_back(
        Panel::from_corner("panel", Vec3(x0, 0, 0), Vec3::UnitX(), Vec3::UnitY(), length, 0.001, cells, 1));
    return sc;
  }
  double pitch() const { return length / cells; }
};

enum class Method { raytrace, projection };

std::unique_ptr<ShadowSolver> point_solver(Method m, const Spacecraft& sc) {
  if (m == Method::raytrace) return std::make_unique<EmbreeShadowSolver>(sc);
  return std::make_unique<ContourProjectionSolver>(sc);
}

const char* name_of(Method m) { return m == Method::raytrace ? "raytrace" : "projection"; }

struct Penumbra {
  std::vector<double> cells;
  std::vector<double> offsets;  // h * g_d: where each direction puts the edge's shadow, from x = 0.5
};

Penumbra solve_edge(Method m, const EdgeScene& scene, double alpha, int samples, std::uint64_t seed = 0) {
  const Spacecraft sc = scene.spacecraft();
  SunDiskSolver solver(point_solver(m, sc), sc, {samples, seed});
  BodyFrameState state;
  state.sun_body = Vec3::UnitZ();
  state.sun_angular_radius_rad = alpha;
  const Illumination r = solver.solve(state);
  Penumbra out;
  out.cells = r.panels.at(0).cell_lit_fraction;
  // A ray from (x, 0) along d meets z = h at x + h d_x / d_z: lit when that is beyond 0.5.
  for (const Vec3& d : solver.last_directions()) out.offsets.push_back(-scene.height_m * d.x() / d.z());
  return out;
}

// The share of directions that light the point x: those whose edge shadow lies below x.
double quadrature_lit(const Penumbra& p, double x) {
  const double n =
      static_cast<double>(std::count_if(p.offsets.begin(), p.offsets.end(), [&](double o) { return 0.5 + o < x; }));
  return n / static_cast<double>(p.offsets.size());
}

class EdgePenumbra : public ::testing::TestWithParam<Method> {};

// The profile across the penumbra against the uniform disk's circular segment. With T = tan(alpha)
// and s = x - 0.5, the lit share of the disk is disk_share_below(s / (h T)); the projection
// solver gives its average over each cell, the ray tracer its value at each cell's centre. The
// solver integrates every direction exactly (projection: to 1e-9; ray tracing: a direction whose
// edge shadow falls within Embree's float error, 1e-5 m here, of a cell's centre may flip, 1/D
// each), so the only other error is the quadrature's: its half-plane discrepancy (stated above)
// plus the flattening of the disk onto the panel (flattening_shift). The bound is their sum.
void check_profile(Method m, const EdgeScene& scene, double alpha, int samples) {
  const Penumbra p = solve_edge(m, scene, alpha, samples);
  const double h_t = scene.height_m * std::tan(alpha);
  const double quadrature = stated_discrepancy(samples) + flattening_shift(alpha);
  double worst = 0.0, worst_exact = 0.0;
  for (int i = 0; i < scene.cells; ++i) {
    const double lo = scene.x0 + i * scene.pitch(), hi = lo + scene.pitch();
    double analytic, exact;
    if (m == Method::projection) {
      analytic = (disk_share_integral((hi - 0.5) / h_t) - disk_share_integral((lo - 0.5) / h_t)) / ((hi - lo) / h_t);
      exact = 0.0;  // the quadrature's own cell average: each direction's covered share of the cell
      for (double o : p.offsets) exact += std::clamp((hi - (0.5 + o)) / scene.pitch(), 0.0, 1.0);
      exact /= static_cast<double>(p.offsets.size());
    } else {
      const double c = 0.5 * (lo + hi);
      analytic = disk_share_below((c - 0.5) / h_t);
      exact = quadrature_lit(p, c);
    }
    double flips = 0.0;
    if (m == Method::raytrace) {
      const double c = 0.5 * (lo + hi);
      flips = static_cast<double>(
          std::count_if(p.offsets.begin(), p.offsets.end(), [&](double o) { return std::fabs(0.5 + o - c) < 1e-5; }));
    }
    const double slack = m == Method::projection ? 1e-9 : flips / samples + 1e-12;
    EXPECT_NEAR(p.cells[i], exact, slack) << name_of(m) << " cell " << i;
    EXPECT_NEAR(p.cells[i], analytic, quadrature + slack) << name_of(m) << " cell " << i;
    worst = std::max(worst, std::fabs(p.cells[i] - analytic));
    worst_exact = std::max(worst_exact, std::fabs(p.cells[i] - exact));
  }
  std::printf(
      "%s, alpha %.4f deg, D = %d: profile vs the uniform disk max %.4f (bound %.4f); vs its own quadrature %.2e\n",
      name_of(m), alpha * kRadToDeg, samples, worst, quadrature, worst_exact);
}

TEST_P(EdgePenumbra, ProfileIsTheUniformDisksSegment) {
  // alpha 2 deg, h 0.2 m: a 14 mm penumbra over 140 cells of 0.1 mm.
  check_profile(GetParam(), {0.2, 0.48, 0.04, 400}, 2.0 * kDegToRad, 64);
  check_profile(GetParam(), {0.2, 0.48, 0.04, 400}, 2.0 * kDegToRad, 256);
  // The real Sun at 1 au, h 1 m: a 9.3 mm penumbra over 186 cells of 0.05 mm.
  check_profile(GetParam(), {1.0, 0.49, 0.02, 400}, sun_angular_radius(kAstronomicalUnit_m), 64);
}

// The issue's test: the penumbra behind a straight edge at height d is 2 d tan(alpha) wide. The
// width is measured as (cells strictly between dark and lit) x pitch. Those are the cells that
// meet the quadrature's support [min, max] of the edge shadows (projection: every cell the
// support touches, so up to 2 cells more than the support; ray tracing: cells whose centre is in
// it, so within one cell, and a float flip at either end adds one more): measured within
// [support - 2 pitch, support + 2 pitch]. The support itself lies within 2 d tan(alpha), and
// reaches at least kappa of it: the outermost q points lie beyond radius sqrt(1 - q / D), at the
// angles turn + k g (golden angle g, k = D - q .. D - 1), whose largest gap G_q round the circle
// does not depend on the seed; so on each side of the edge some direction lies within G_q / 2 of
// its normal, at least sqrt(1 - q / D) cos(G_q / 2) - eps of the radius out (eps: radial_shift).
// kappa is the best of these over q.
double support_share(int samples, double alpha) {
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  double best = 0.0;
  for (int q = 1; q <= samples; ++q) {
    std::vector<double> angles;
    for (int k = samples - q; k < samples; ++k) angles.push_back(std::fmod(golden * k, 2.0 * kPi));
    std::sort(angles.begin(), angles.end());
    double gap = angles.front() + 2.0 * kPi - angles.back();
    for (size_t i = 1; i < angles.size(); ++i) gap = std::max(gap, angles[i] - angles[i - 1]);
    if (gap < kPi) best = std::max(best, std::sqrt(1.0 - static_cast<double>(q) / samples) * std::cos(0.5 * gap));
  }
  return best - radial_shift(alpha);
}

void check_width(Method m, const EdgeScene& scene, double alpha, int samples) {
  const Penumbra p = solve_edge(m, scene, alpha, samples);
  int partial = 0;
  // 1e-9: the projection solver's exactness on the face-union path a flat plate takes.
  for (double c : p.cells) partial += c > 1e-9 && c < 1.0 - 1e-9;
  const double measured = partial * scene.pitch();
  const auto [lo, hi] = std::minmax_element(p.offsets.begin(), p.offsets.end());
  const double support = *hi - *lo;
  const double width = 2.0 * scene.height_m * std::tan(alpha);
  const double kappa = support_share(samples, alpha);
  EXPECT_NEAR(measured, support, 2.0 * scene.pitch()) << name_of(m);
  EXPECT_LE(support, width * (1.0 + 1e-9));
  EXPECT_GE(support, kappa * width);
  EXPECT_LE(measured, width + 2.0 * scene.pitch()) << name_of(m);
  EXPECT_GE(measured, kappa * width - 2.0 * scene.pitch()) << name_of(m);
  std::printf(
      "%s, alpha %.4f deg, D = %d, h %.2f m: penumbra %.3f mm measured, 2 h tan(alpha) = %.3f mm (%.3f), bound [%.3f, "
      "%.3f]\n",
      name_of(m), alpha * kRadToDeg, samples, scene.height_m, measured * 1e3, width * 1e3, measured / width,
      (kappa * width - 2.0 * scene.pitch()) * 1e3, (width + 2.0 * scene.pitch()) * 1e3);
}

TEST_P(EdgePenumbra, WidthIsTwoDTanAlpha) {
  for (int samples : {64, 256}) {
    check_width(GetParam(), {0.2, 0.48, 0.04, 400}, 2.0 * kDegToRad, samples);
    check_width(GetParam(), {0.1, 0.49, 0.02, 400}, 2.0 * kDegToRad, samples);  // half the height, half the width
    check_width(GetParam(), {1.0, 0.49, 0.02, 400}, sun_angular_radius(kAstronomicalUnit_m), samples);
  }
}

TEST_P(EdgePenumbra, DiskOffForwardsBitIdentically) {
  const Spacecraft sc = EdgeScene{0.2, 0.48, 0.04, 400}.spacecraft();
  auto plain = point_solver(GetParam(), sc);
  SunDiskSolver wrapped(point_solver(GetParam(), sc), sc, {64, 0});
  EXPECT_EQ(wrapped.method(), plain->method());
  BodyFrameState state;
  state.sun_body = Vec3(0.1, 0.05, 1).normalized();
  const Illumination a = plain->solve(state), b = wrapped.solve(state);
  ASSERT_EQ(a.panels.size(), b.panels.size());
  for (size_t k = 0; k < a.panels.size(); ++k) {
    EXPECT_EQ(a.panels[k].shadow_area_m2, b.panels[k].shadow_area_m2);
    EXPECT_EQ(a.panels[k].lit_area_m2, b.panels[k].lit_area_m2);
    EXPECT_EQ(a.panels[k].lit_fraction, b.panels[k].lit_fraction);
    EXPECT_EQ(a.panels[k].incidence_rad, b.panels[k].incidence_rad);
    EXPECT_TRUE(test::same_values(a.panels[k].cell_lit_fraction, b.panels[k].cell_lit_fraction));
  }
  EXPECT_TRUE(wrapped.last_directions().empty());
}

INSTANTIATE_TEST_SUITE_P(BothSolvers, EdgePenumbra, ::testing::Values(Method::raytrace, Method::projection),
                         [](const ::testing::TestParamInfo<Method>& param_info) {
                           return std::string(name_of(param_info.param));
                         });

TEST(SunDiskSolver, AveragesTotalsAndKeepsTheCentresIncidence) {
  const Spacecraft sc = EdgeScene{0.2, 0.48, 0.04, 400}.spacecraft();
  SunDiskSolver solver(std::make_unique<ContourProjectionSolver>(sc), sc, {16, 0});
  BodyFrameState state;
  state.sun_body = Vec3(0.2, 0.1, 1).normalized();
  state.sun_angular_radius_rad = 0.05;
  const Illumination r = solver.solve(state);
  ContourProjectionSolver point(sc);
  double shadow = 0.0;
  BodyFrameState one = state;
  one.sun_angular_radius_rad = 0.0;
  for (const Vec3& d : solver.last_directions()) {
    one.sun_body = d;
    shadow += point.solve(one).panels[0].shadow_area_m2;
  }
  const PanelIllumination& p = r.panels[0];
  EXPECT_NEAR(p.shadow_area_m2, shadow / 16.0, 1e-15);
  EXPECT_NEAR(p.lit_area_m2 + p.shadow_area_m2, p.area_m2, 1e-15);
  EXPECT_NEAR(p.lit_fraction, p.lit_area_m2 / p.area_m2, 1e-15);
  double cells = 0.0;
  for (double c : p.cell_lit_fraction) cells += c;
  EXPECT_NEAR(cells / p.cell_lit_fraction.size(), p.lit_fraction, 1e-12);
  EXPECT_DOUBLE_EQ(p.incidence_rad, angle_between(Vec3::UnitZ(), state.sun_body));
  EXPECT_EQ(r.sun_body, state.sun_body);
}

TEST(SunDiskSolver, SteadyStateAllocatesNothing) {
  // A box (the projection solver's convex path, itself allocation-free from the second step).
  Spacecraft sc = EdgeScene{0.2, 0.48, 0.04, 400}.spacecraft();
  sc.parts[0] = {"plate", TriangleMesh::box(Vec3(1.5, 2, 0.01), Vec3(-0.25, 0, 0.205))};
  SunDiskSolver solver(std::make_unique<ContourProjectionSolver>(sc), sc, {64, 0});
  BodyFrameState state;
  state.sun_angular_radius_rad = 2.0 * kDegToRad;
  Illumination out;
  for (int k = 0; k < 2; ++k) solver.solve(state, {}, out);
  state.sun_body = Vec3(0.05, 0, 1).normalized();
  const long long before = test::allocation_count();
  solver.solve(state, {}, out);
  EXPECT_EQ(test::allocation_count() - before, 0);
}

// ---------------------------------------------------------------------------------------------
// The scenario keys, the factory and the timeline.

using nlohmann::json;

json fixed_sun_scenario() {
  return json::parse(R"({
    "name": "disk",
    "sun": {"model": "fixed", "direction_body": [0, 0, 1]},
    "body": [ {"type": "box", "size_m": [1, 1, 0.01], "center_m": [0, 0, 0.5]} ],
    "panels": [ {"name": "p", "origin_m": [-1, -1, 0], "u": [1,0,0], "v": [0,1,0],
                 "length_m": 2.0, "width_m": 2.0, "cells": [40, 40]} ],
    "solver": {"method": "projection"} })");
}

Scenario parse(const json& j) { return parse_scenario(j.dump(), "disk.json", "."); }

TEST(SunDiskScenario, KeysAndDefaults) {
  const Scenario plain = parse(fixed_sun_scenario());
  EXPECT_FALSE(plain.solver.sun_disk);
  EXPECT_EQ(plain.solver.sun_disk_samples, 64);
  EXPECT_EQ(plain.solver.sun_disk_seed, 0u);
  json j = fixed_sun_scenario();
  j["solver"]["sun_disk"] = true;
  j["solver"]["sun_disk_samples"] = 144;
  j["solver"]["sun_disk_seed"] = 9007199254740993ULL;  // above 2^53: kept exactly
  const Scenario s = parse(j);
  EXPECT_TRUE(s.solver.sun_disk);
  EXPECT_EQ(s.solver.sun_disk_samples, 144);
  EXPECT_EQ(s.solver.sun_disk_seed, 9007199254740993ULL);
}

TEST(SunDiskScenario, BadValuesNameTheKey) {
  struct Case {
    const char* key;
    json value;
    const char* message;
  };
  const Case cases[] = {
      {"sun_disk", 1, "must be true or false"},       {"sun_disk_samples", 2048, "at most 1024"},
      {"sun_disk_samples", 0, "positive integer"},    {"sun_disk_samples", 6.5, "positive integer"},
      {"sun_disk_seed", -1, "non-negative integer"},  {"sun_disk_seed", 1.5, "non-negative integer"},
      {"sun_disk_seed", "7", "non-negative integer"}, {"sun_disc", true, "did you mean 'sun_disk'"},
  };
  for (const Case& c : cases) {
    json j = fixed_sun_scenario();
    j["solver"][c.key] = c.value;
    EXPECT_TRUE(test::throws_input_error(
        [&] { parse(j); }, {.file = "disk.json", .location = std::string("solver.") + c.key, .words = {c.message}}))
        << "solver." << c.key << " = " << c.value;
  }
}

TEST(SunDiskScenario, TimelineAndFactory) {
  json j = fixed_sun_scenario();
  const Scenario off = parse(j);
  EXPECT_EQ(SpacecraftTimeline(off, 0).state(0, {}).body.sun_angular_radius_rad, 0.0);
  EXPECT_EQ(
      dynamic_cast<SunDiskSolver*>(make_solver(SolverMethod::projection, off, off.spacecraft[0].spacecraft).get()),
      nullptr);

  j["solver"]["sun_disk"] = true;
  j["solver"]["sun_disk_samples"] = 16;
  const Scenario on = parse(j);
  // A fixed Sun is at 1 au.
  EXPECT_EQ(SpacecraftTimeline(on, 0).state(0, {}).body.sun_angular_radius_rad,
            sun_angular_radius(kAstronomicalUnit_m));
  for (const SolverMethod method : kSolverMethodNames.values()) {
    auto solver = make_solver(method, on, on.spacecraft[0].spacecraft);
    const auto* disk = dynamic_cast<SunDiskSolver*>(solver.get());
    ASSERT_NE(disk, nullptr) << to_string(method);
    EXPECT_EQ(disk->options().samples, 16);
    EXPECT_EQ(solver->method(), to_string(method));
  }

  // An orbiting spacecraft: the radius follows the distance to the Sun (0.2666 deg +- 1.7 %).
  j["sun"] = {{"model", "precise"}};
  j["epoch"] = "2026-01-03T00:00:00Z";  // near perihelion: 0.9833 au
  j["orbit"] = {{"type", "keplerian"}, {"a_m", 7000e3}, {"e", 0.0},   {"i_deg", 98},
                {"raan_deg", 0},       {"argp_deg", 0}, {"ta_deg", 0}};
  const Scenario orbiting = parse(j);
  const StepState st = SpacecraftTimeline(orbiting, 0).state(0, {});
  EXPECT_EQ(st.body.sun_angular_radius_rad, sun_angular_radius(st.sun_distance_m));
  EXPECT_NEAR(st.body.sun_angular_radius_rad / sun_angular_radius(kAstronomicalUnit_m), 1.0 / 0.9833, 1e-3);
}

}  // namespace
}  // namespace umbra
