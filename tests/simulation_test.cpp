#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/simulation.hpp"
#include "umbra/scenario/orbit_summary.hpp"
#include "umbra/flight/sun.hpp"
#include "umbra/projection/contour_projection_solver.hpp"
#include "umbra/projection/shadow_region.hpp"
#include "umbra/raytrace/embree_shadow_solver.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "support/compare.hpp"

namespace umbra {
namespace {

// Collects what a run hands its sink, as text rows (bit-exact comparison) and as values.
class RecordingSink final : public StepSink {
 public:
  void write(size_t sc, const StepState& st, const Illumination& r) override {
    for (const PanelIllumination& p : r.panels) {
      std::ostringstream row;
      row.precision(17);
      row << st.index << ',' << sc << ',' << p.name << ',' << st.body.sunlit_fraction << ',' << p.lit_fraction << ','
          << p.incidence_rad << ',' << st.hinges[&p - r.panels.data()].angle_rad;
      rows.push_back(row.str());
    }
    steps.push_back(st);
    results.push_back(r);
  }
  std::vector<std::string> rows;
  std::vector<StepState> steps;
  std::vector<Illumination> results;
};

SolverFactory projection() {
  return [](const Spacecraft& sc) { return std::make_unique<ContourProjectionSolver>(sc); };
}
SolverFactory raytrace() {
  return [](const Spacecraft& sc) { return std::make_unique<EmbreeShadowSolver>(sc); };
}

TEST(Simulation, RowsComeInTimeOrderAndCoverTheSpan) {
  const Scenario s = default_scenario();
  RecordingSink sink;
  RunOptions options;
  options.batch_steps = 7;  // several batches, the last one short
  run_simulation(s, projection(), sink, options);
  ASSERT_EQ(static_cast<long long>(sink.steps.size()), s.step_count());
  for (size_t k = 0; k < sink.steps.size(); ++k) {
    EXPECT_EQ(sink.steps[k].index, static_cast<long long>(k));
    EXPECT_DOUBLE_EQ(sink.steps[k].t_s, 60.0 * static_cast<double>(k));
  }
}

TEST(Simulation, OneAndTwoThreadsGiveIdenticalRows) {
  const Scenario s = default_scenario();
  for (const SolverFactory& factory : {projection(), raytrace()}) {
    RecordingSink one, two;
    {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
      run_simulation(s, factory, one);
    }
    {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
      run_simulation(s, factory, two);
    }
    EXPECT_TRUE(test::same_values(one.rows, two.rows));
  }
}

TEST(Simulation, EclipseIsFullShadowAndPenumbraScalesTheLitArea) {
  const Scenario s = default_scenario();
  RecordingSink sink;
  run_simulation(s, projection(), sink);
  int dark = 0;
  for (size_t k = 0; k < sink.steps.size(); ++k) {
    const double f = sink.steps[k].body.sunlit_fraction;
    for (const PanelIllumination& p : sink.results[k].panels) {
      if (f == 0.0) {
        EXPECT_EQ(p.lit_area_m2, 0.0);
        EXPECT_EQ(p.shadow_area_m2, p.area_m2);
      }
      EXPECT_LE(p.lit_fraction, f + 1e-15) << "step " << k;
    }
    dark += f == 0.0;
  }
  EXPECT_GT(dark, 20);  // a 500 km orbit at beta 35 deg spends ~1/3 of its period in shadow
}

TEST(Simulation, ApplySunlitFractionScalesTotalsAndCells) {
  Illumination r;
  PanelIllumination p;
  p.area_m2 = 2;
  p.cell_lit_fraction = {1.0, 0.5};
  finish_panel_result(0.5, p);  // 1.5 m^2 lit
  r.panels.push_back(p);
  apply_sunlit_fraction(0.4, r);
  EXPECT_NEAR(r.panels[0].lit_area_m2, 0.6, 1e-15);
  EXPECT_NEAR(r.panels[0].shadow_area_m2, 1.4, 1e-15);
  EXPECT_NEAR(r.panels[0].cell_lit_fraction[1], 0.2, 1e-15);
}

TEST(Simulation, SingleAxisWingsTrackTheSun) {
  // Single-axis tracking about the wing's hinge (body y) leaves only the out-of-plane angle:
  // incidence = |asin(sun_body . y)| whenever the Sun is up.
  const Scenario s = default_scenario();
  const SpacecraftTimeline timeline(s, 0);
  for (long long k = 0; k < s.step_count(); k += 5) {
    const StepState st = timeline.state(k, {});
    Panel moved = s.spacecraft[0].spacecraft.panels[0].transformed(st.body.panel_poses.at(0));
    const double incidence = angle_between(moved.normal(), st.body.sun_body);
    EXPECT_NEAR(incidence, std::abs(std::asin(st.body.sun_body.y())), 1e-9) << "step " << k;
  }
}

TEST(Simulation, BothSolversAgreeWithinTheRayGridBound) {
  const Scenario s = default_scenario();
  const SpacecraftTimeline timeline(s, 0);
  const Spacecraft& sc = s.spacecraft[0].spacecraft;
  ContourProjectionSolver exact(sc);
  EmbreeShadowSolver ray(sc);
  for (long long k = 0; k < s.step_count(); ++k) {
    const StepState st = timeline.state(k, {});
    const Illumination a = exact.solve(st.body, SolveOptions{false});
    const Illumination b = ray.solve(st.body, SolveOptions{false});
    for (size_t p = 0; p < sc.panels.size(); ++p) {
      const Panel panel = sc.panels[p].transformed(st.body.panel_poses[p]);
      const double bound = raster_lit_fraction_bound(panel, 1, exact.last_shadow()[p].boundary_segments(panel));
      EXPECT_LE(std::abs(a.panels[p].lit_fraction - b.panels[p].lit_fraction), bound + 1e-12) << "step " << k;
    }
  }
}

TEST(Simulation, RateLimitedSteeringIsSequentialAndBounded) {
  Scenario s = default_scenario();
  Steering& st = s.spacecraft[0].steering[0];
  st.max_rate_rad_s = 0.05 * kDegToRad;  // 3 deg per 60 s step
  RecordingSink sink;
  run_simulation(s, projection(), sink);
  for (size_t k = 1; k < sink.steps.size(); ++k) {
    const double step =
        std::remainder(sink.steps[k].hinges[0].angle_rad - sink.steps[k - 1].hinges[0].angle_rad, 2 * std::numbers::pi);
    EXPECT_LE(std::abs(step), 3 * kDegToRad + 1e-12) << "step " << k;
  }
}

// The attitude laws of the tests below, and a scenario flying a profile of them.
AttitudeLaw nadir_law() {
  AttitudeLaw law;
  law.type = AttitudeLaw::Type::nadir;
  return law;
}
AttitudeLaw sun_law() {
  AttitudeLaw law;
  law.type = AttitudeLaw::Type::sun;
  law.sun_axis_body = Vec3::UnitZ();
  law.secondary_axis_body = Vec3::UnitY();
  return law;
}
AttitudeLaw inertial_law(const Eigen::Quaterniond& q) {
  AttitudeLaw law;
  law.type = AttitudeLaw::Type::inertial;
  law.q_body_gcrf = q;
  return law;
}
Scenario flying(const AttitudeProfile& profile) {
  Scenario s = default_scenario();
  s.spacecraft[0].attitude = profile;
  return s;
}

TEST(AttitudeModes, EachModeFliesItsLawOnEitherSideOfItsStart) {
  // nadir from the epoch, an inertial attitude from 1830 s (between steps 30 and 31), Sun-pointing
  // from 3600 s (on step 60): every step has bit for bit the attitude of a run flying its law alone.
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  AttitudeProfile profile;
  profile.modes = {{0.0, nadir_law(), std::nullopt, 0.5},
                   {1830.0, inertial_law(q), std::nullopt, 0.5},
                   {3600.0, sun_law(), std::nullopt, 0.5}};
  const Scenario s = flying(profile);
  const SpacecraftTimeline timeline(s, 0);
  EXPECT_FALSE(timeline.sequential_steering());  // instantaneous switches keep steps independent
  const Scenario nadir = flying(AttitudeProfile::single(nadir_law()));
  const Scenario inertial = flying(AttitudeProfile::single(inertial_law(q)));
  const Scenario sun = flying(AttitudeProfile::single(sun_law()));
  for (long long k = 0; k < s.step_count(); ++k) {
    const double t = 60.0 * static_cast<double>(k);
    const Scenario& alone = t < 1830.0 ? nadir : t < 3600.0 ? inertial : sun;
    const StepState st = timeline.state(k, {});
    EXPECT_TRUE(st.q_body_gcrf.coeffs() == SpacecraftTimeline(alone, 0).state(k, {}).q_body_gcrf.coeffs()) << k;
  }
  EXPECT_TRUE(timeline.state(30, {}).q_body_gcrf.isApprox(SpacecraftTimeline(nadir, 0).state(30, {}).q_body_gcrf));
  EXPECT_TRUE(timeline.state(31, {}).q_body_gcrf.coeffs() == q.coeffs());
}

TEST(AttitudeModes, EclipseSwitchFollowsTheEclipseFunction) {
  // Sun-pointing while the sunlit fraction is at least 0.5, nadir below: the default orbit crosses
  // the Earth's shadow, so both laws fly.
  AttitudeProfile profile;
  profile.modes = {{0.0, sun_law(), nadir_law(), 0.5}};
  const Scenario s = flying(profile);
  // A timeline keeps a pointer to its scenario: each scenario outlives its timeline.
  const Scenario nadir_alone = flying(AttitudeProfile::single(nadir_law()));
  const Scenario sun_alone = flying(AttitudeProfile::single(sun_law()));
  const SpacecraftTimeline timeline(s, 0), nadir(nadir_alone, 0), sun(sun_alone, 0);
  int dark = 0, lit = 0;
  for (long long k = 0; k < s.step_count(); ++k) {
    const StepState st = timeline.state(k, {});
    const bool eclipse = st.body.sunlit_fraction < 0.5;
    (eclipse ? dark : lit) += 1;
    EXPECT_TRUE(st.q_body_gcrf.coeffs() == (eclipse ? nadir : sun).state(k, {}).q_body_gcrf.coeffs()) << k;
  }
  EXPECT_GT(dark, 10);
  EXPECT_GT(lit, 10);
}

TEST(AttitudeModes, RateLimitedSlewTakesAngleOverRateAndNeverTurnsFaster) {
  // An inertial attitude q1, then from 600 s q2, 100 deg away, at 0.5 deg/s: the slew begins at
  // 600 s, turns 0.5 deg/s about the one axis and reaches q2 200 s later (the step at 840 s, the
  // first at or after 800 s), and no step turns more than 0.5 deg/s x 60 s.
  const Eigen::Quaterniond q1 = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond q2(Eigen::AngleAxisd(100.0 * kDegToRad, Vec3(1, 1, 0).normalized()));
  const double rate = 0.5 * kDegToRad;
  AttitudeProfile profile;
  profile.modes = {{0.0, inertial_law(q1), std::nullopt, 0.5}, {600.0, inertial_law(q2), std::nullopt, 0.5}};
  profile.max_rate_rad_s = rate;
  const Scenario s = flying(profile);
  const SpacecraftTimeline timeline(s, 0);
  EXPECT_TRUE(timeline.sequential_steering());
  RecordingSink sink;
  run_simulation(s, projection(), sink);
  const std::vector<StepState>& st = sink.steps;
  for (size_t k = 0; k < st.size(); ++k) {
    const double t = st[k].t_s;
    if (t <= 600.0) {
      EXPECT_TRUE(st[k].q_body_gcrf.coeffs() == q1.coeffs()) << t;
    } else if (t < 800.0) {
      EXPECT_NEAR(attitude_angle(q1, st[k].q_body_gcrf), rate * (t - 600.0), 1e-9) << t;
      EXPECT_NEAR(attitude_angle(st[k].q_body_gcrf, q2), 100.0 * kDegToRad - rate * (t - 600.0), 1e-9) << t;
    } else {
      EXPECT_TRUE(st[k].q_body_gcrf.coeffs() == q2.coeffs()) << t;
    }
    if (k > 0) {
      EXPECT_LE(attitude_angle(st[k - 1].q_body_gcrf, st[k].q_body_gcrf), rate * 60.0 + 1e-12) << t;
    }
  }
  // Every instant of the run as a snapshot, or a run resumed at step 12, has the run's attitude
  // bit for bit (the slew is replayed); between steps the turn is rate x the time since the step.
  for (size_t k = 0; k < st.size(); k += 3) {
    const StepState snap = timeline.replayed_state_at(timeline.start() + st[k].t_s);
    EXPECT_TRUE(snap.q_body_gcrf.coeffs() == st[k].q_body_gcrf.coeffs()) << k;
  }
  EXPECT_NEAR(attitude_angle(q1, timeline.replayed_state_at(timeline.start() + 630.0).q_body_gcrf), rate * 30.0, 1e-9);
  RecordingSink resumed;
  RunOptions options;
  options.first_step = 12;
  run_simulation(s, projection(), resumed, options);
  ASSERT_EQ(resumed.steps.size(), st.size() - 12);
  for (size_t k = 0; k < resumed.steps.size(); ++k)
    EXPECT_TRUE(resumed.steps[k].q_body_gcrf.coeffs() == st[k + 12].q_body_gcrf.coeffs()) << k;
}

TEST(OrbitSummary, EclipseFractionAndBetaOfACircularOrbit) {
  // A cylindrical shadow on a circular orbit: the spacecraft is in it while the angle phi from the
  // anti-Sun direction (in the orbit plane) has |cos phi| > sqrt(1 - (R/a)^2) / cos beta, a fraction
  // acos(sqrt(1 - (R/a)^2) / cos beta) / pi of the orbit. Over one orbit beta moves by < 0.1 deg,
  // and the steps (10 s of a 5739 s orbit) resolve the fraction to 2 steps.
  Scenario s = default_scenario();
  const double a = kEarthEquatorialRadius_m + 550e3;
  const Epoch epoch = *s.epoch;
  s.spacecraft[0].orbit = KeplerianElements{a, 0.0, sun_synchronous_inclination(a), raan_for_local_time(10.5, epoch),
                                            0.0, 0.0};
  s.spacecraft[0].propagator = std::make_shared<KeplerianPropagator>(*s.spacecraft[0].orbit, epoch, true);
  s.eclipse.model = EclipseModel::cylindrical;
  s.duration_s = 5739.0;
  s.step_s = 10.0;
  const std::optional<OrbitSummary> o = orbit_summary(s, 0);
  ASSERT_TRUE(o.has_value());
  EXPECT_NEAR(o->period_s, 2 * std::numbers::pi * std::sqrt(a * a * a / kEarthMu_m3s2), 1e-6);
  EXPECT_NEAR(o->perigee_altitude_m, 550e3, 1e-3);
  EXPECT_NEAR(o->inclination_rad, sun_synchronous_inclination(a), 1e-9);
  EXPECT_NEAR(o->ltan_h, 10.5, 1e-6);
  EXPECT_LT(o->max_beta_rad - o->min_beta_rad, 0.1 * kDegToRad);
  const double beta = 0.5 * (o->min_beta_rad + o->max_beta_rad);
  const double r_over_a = kEarthEquatorialRadius_m / a;
  const double expected = std::acos(std::sqrt(1 - r_over_a * r_over_a) / std::cos(beta)) / std::numbers::pi;
  EXPECT_NEAR(o->eclipse_fraction, expected, 2.0 / static_cast<double>(o->steps_sampled));
  EXPECT_EQ(o->umbra_fraction, o->eclipse_fraction);  // a cylinder has no penumbra
  EXPECT_EQ(o->steps_sampled, s.step_count());
  // The beta angle is the library's of each step's geometry.
  const StepState st = SpacecraftTimeline(s, 0).state(0, {});
  EXPECT_GE(beta_angle(st.sc_gcrf.r_m, st.sc_gcrf.v_mps, st.sun_gcrf), o->min_beta_rad);
  // A fixed Sun has no orbit.
  Scenario fixed = s;
  fixed.sun.model = SunModelKind::fixed;
  EXPECT_FALSE(orbit_summary(fixed, 0).has_value());
}

TEST(Simulation, ASnapshotOnAStepOfARateLimitedRunIsThatStep) {
  // Rate-limited steering: an instant on step k is step k as the run has it (it once took one
  // more step of turning from step k's own hinges).
  Scenario s = default_scenario();
  s.spacecraft[0].steering[0].max_rate_rad_s = 0.05 * kDegToRad;
  RecordingSink sink;
  run_simulation(s, projection(), sink);
  const SpacecraftTimeline timeline(s, 0);
  for (size_t k = 0; k < sink.steps.size(); k += 7) {
    const StepState snap = timeline.replayed_state_at(timeline.start() + sink.steps[k].t_s);
    EXPECT_EQ(snap.hinges[0].angle_rad, sink.steps[k].hinges[0].angle_rad) << k;
  }
}

}  // namespace
}  // namespace umbra
