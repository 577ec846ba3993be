#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/simulation.hpp"
#include "umbra/projection/contour_projection_solver.hpp"
#include "umbra/projection/shadow_region.hpp"
#include "umbra/raytrace/embree_shadow_solver.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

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

}  // namespace
}  // namespace umbra
