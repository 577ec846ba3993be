// The static partition of a distributed run (tools/cluster): every (spacecraft, step) in exactly
// one unit, units in the writer's order, and the estimated cost spread evenly over the ranks.
#include "umbra/cluster/cluster.hpp"
#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <set>

namespace umbra {
namespace {

Scenario walker(long long duration_s) {
  const std::string text = R"({"name": "w", "epoch": "2026-03-20T00:00:00Z", "duration_s": )" +
                           std::to_string(duration_s) +
                           R"(, "step_s": 60, "sun": {"model": "precise"}, "eclipse": {"model": "conical"},
    "constellation": {"walker": {"total": 6, "planes": 2, "phasing": 1, "a_m": 7000000, "e": 0, "i_deg": 53},
      "template": {"body": [{"type": "box", "size_m": [1, 1, 1]}],
        "panels": [{"name": "p", "origin_m": [0, 0.6, -0.5], "u": [0, 1, 0], "v": [0, 0, 1],
                    "length_m": 2, "width_m": 1, "cells": [10, 5]}]}}})";
  return parse_scenario(text, "w.json", ".");
}

TEST(ClusterPartition, EveryStepOfEverySpacecraftOnceInWriterOrder) {
  const Scenario s = walker(86400);
  for (int ranks : {1, 2, 3, 7}) {
    for (long long first : {0LL, 500LL}) {
      const cluster::Partition p = cluster::partition_run(s, SolverMethod::raytrace, first, ranks, 100);
      std::map<size_t, long long> next;  // per spacecraft: the next step it must cover
      for (size_t sc = 0; sc < s.spacecraft.size(); ++sc) next[sc] = first;
      long long block_start = -1;
      for (const cluster::WorkUnit& u : p.units) {
        ASSERT_GE(u.rank, 0);
        ASSERT_LT(u.rank, ranks);
        EXPECT_EQ(u.first_step, next[u.spacecraft]) << "spacecraft " << u.spacecraft;
        EXPECT_GT(u.end_step, u.first_step);
        EXPECT_LE(u.end_step - u.first_step, 100);
        EXPECT_GE(u.first_step, block_start);  // blocks in time order
        block_start = u.first_step;
        next[u.spacecraft] = u.end_step;
      }
      for (const auto& [sc, step] : next) EXPECT_EQ(step, s.step_count()) << "spacecraft " << sc;
    }
  }
}

TEST(ClusterPartition, EqualUnitsSpreadEvenlyOverTheRanks) {
  const Scenario s = walker(86400);
  for (int ranks : {2, 3, 4}) {
    const cluster::Partition p = cluster::partition_run(s, SolverMethod::raytrace, 0, ranks, 60);
    const double total = std::accumulate(p.rank_cost.begin(), p.rank_cost.end(), 0.0);
    const double largest_unit =
        std::max_element(p.units.begin(), p.units.end(), [](auto& a, auto& b) { return a.cost < b.cost; })->cost;
    for (double c : p.rank_cost) EXPECT_LE(std::abs(c - total / ranks), largest_unit) << ranks << " ranks";
  }
}

TEST(ClusterPartition, AutomaticBlocksKeepTheWritersWindowBounded) {
  const Scenario s = walker(86400 * 30);
  const cluster::Partition p = cluster::partition_run(s, SolverMethod::raytrace, 0, 2);
  EXPECT_GE(p.block_steps, 16);
  EXPECT_LE(p.block_steps, 2048);
  EXPECT_LT(p.block_steps, s.step_count());  // a month is not one block
}

TEST(ClusterPartition, FewSpacecraftStillGiveEveryRankWork) {
  Scenario s = walker(86400);
  s.spacecraft.resize(1);
  for (int ranks : {2, 3, 8}) {
    const cluster::Partition p = cluster::partition_run(s, SolverMethod::raytrace, 0, ranks);
    std::vector<int> units(static_cast<size_t>(ranks), 0);
    for (const cluster::WorkUnit& u : p.units) ++units[static_cast<size_t>(u.rank)];
    for (int r = 0; r < ranks; ++r) EXPECT_GE(units[static_cast<size_t>(r)], 3) << "rank " << r << " of " << ranks;
  }
}

TEST(ClusterPartition, BlocksInTheEarthsShadowCostLittle) {
  Scenario s = walker(86400);
  const cluster::Partition p = cluster::partition_run(s, SolverMethod::raytrace, 0, 2, 16);
  const SpacecraftTimeline timeline(s, 0);
  const double full =
      std::max_element(p.units.begin(), p.units.end(), [](auto& a, auto& b) { return a.cost < b.cost; })->cost;
  int dark = 0;
  for (const cluster::WorkUnit& u : p.units) {
    if (u.spacecraft != 0 || u.end_step - u.first_step != 16) continue;
    bool all_dark = true;
    for (long long k = u.first_step; k < u.end_step; ++k)
      all_dark = all_dark && timeline.state(k, {}).body.sunlit_fraction == 0.0;
    if (!all_dark) continue;
    ++dark;
    EXPECT_LT(u.cost, 0.1 * full) << "steps " << u.first_step << "..";
  }
  EXPECT_GT(dark, 0);  // a 7000 km orbit spends about 35 min of each 97 in the umbra
}

TEST(ClusterPartition, TheRayTracersCostCountsTheReceiversSamples) {
  // Two spacecraft on one orbit with the same 10 x 5-cell wing, one on a 1 m bus, one on a 10 m
  // bus: every run solves the body faces and panel sides too, so the ray tracer's step casts, at the
  // default 400 samples per m^2, 12 x 15^2 samples on the small bus's triangles (0.5 m^2 each:
  // n = ceil(sqrt(200))), 12 x 142^2 on the big one's (50 m^2), and 4 x 20^2 on the wing's two
  // sides; with the per-step constant of 1000 the steps cost 5350 and 244618.
  auto craft = [](const std::string& name, double size) {
    const std::string s = std::to_string(size);
    return R"({"name": ")" + name +
           R"(", "orbit": {"type": "keplerian", "a_m": 7000000, "e": 0, "i_deg": 53, "raan_deg": 0, "argp_deg": 0, "ta_deg": 0},
      "body": [{"type": "box", "size_m": [)" + s + "," + s + "," + s + R"(]}],
      "panels": [{"name": "p", "origin_m": [0, 6, -0.5], "u": [0, 1, 0], "v": [0, 0, 1],
                  "length_m": 2, "width_m": 1, "cells": [10, 5]}]})";
  };
  const std::string text = R"({"name": "r", "epoch": "2026-03-20T00:00:00Z", "duration_s": 6000, "step_s": 60,
    "sun": {"model": "precise"}, "eclipse": {"model": "conical"}, "spacecraft": [)" +
                           craft("small", 1.0) + "," + craft("big", 10.0) + "]}";
  const Scenario s = parse_scenario(text, "r.json", ".");
  const cluster::Partition rays = cluster::partition_run(s, SolverMethod::raytrace, 0, 1, 100);
  const cluster::Partition projection = cluster::partition_run(s, SolverMethod::projection, 0, 1, 100);
  ASSERT_EQ(rays.units.size() % 2, 0u);
  for (size_t i = 0; i < rays.units.size(); i += 2) {
    ASSERT_EQ(rays.units[i].spacecraft, 0u);
    ASSERT_EQ(rays.units[i + 1].spacecraft, 1u);
    // Same orbit, same steps: the same share in sunlight, so the units' costs are the steps'.
    EXPECT_NEAR(rays.units[i + 1].cost / rays.units[i].cost, 244618.0 / 5350.0, 1e-9);
    // The projection's cost follows triangles and receivers, which the two buses have alike.
    EXPECT_NEAR(projection.units[i + 1].cost / projection.units[i].cost, 1.0, 1e-12);
  }
}

// A spacecraft that carries state (a thermal panel, a power_system) is solved block after block
// on one rank, which hands the state on; the stateless ones are still spread, and the loads still
// balance when the pinned spacecraft leave room.
TEST(ClusterPartition, EveryBlockOfASpacecraftThatCarriesStateIsOnOneRank) {
  Scenario s = walker(86400);
  s.spacecraft[1].thermal.assign(s.spacecraft[1].spacecraft.panels.size(), ThinPlateThermal{});
  s.spacecraft[4].power_system = PowerSystem{};
  s.spacecraft[5].power_system = PowerSystem{};
  const std::vector<size_t> carrying = {1, 4, 5};
  for (size_t sc : carrying) ASSERT_TRUE(s.spacecraft[sc].carries_state());
  for (int ranks : {1, 2, 3, 4, 7}) {
    for (long long first : {0LL, 500LL}) {
      const cluster::Partition p = cluster::partition_run(s, SolverMethod::raytrace, first, ranks, 60);
      std::map<size_t, std::set<int>> ranks_of;
      std::map<size_t, long long> next;
      for (size_t sc = 0; sc < s.spacecraft.size(); ++sc) next[sc] = first;
      for (const cluster::WorkUnit& u : p.units) {
        EXPECT_EQ(u.first_step, next[u.spacecraft]);
        next[u.spacecraft] = u.end_step;
        ranks_of[u.spacecraft].insert(u.rank);
      }
      for (const auto& [sc, step] : next) EXPECT_EQ(step, s.step_count()) << "spacecraft " << sc;
      std::set<int> pinned;
      for (size_t sc : carrying) {
        ASSERT_EQ(ranks_of[sc].size(), 1u) << "spacecraft " << sc << " on " << ranks << " ranks";
        pinned.insert(*ranks_of[sc].begin());
      }
      // Equal spacecraft: the pinned ones on as many ranks as there are (up to three).
      EXPECT_EQ(pinned.size(), std::min<size_t>(carrying.size(), static_cast<size_t>(ranks))) << ranks << " ranks";
      // The stateless ones are split over the ranks as before: on every rank left with room.
      std::set<int> stateless;
      for (size_t sc : {0, 2, 3}) stateless.insert(ranks_of[sc].begin(), ranks_of[sc].end());
      EXPECT_EQ(stateless.size(), static_cast<size_t>(ranks > 4 ? ranks - 3 : ranks)) << ranks << " ranks";
      // Three pinned sixths leave room to balance on 2 to 4 ranks (each pinned sixth is at most a
      // quarter of the run), the units' costs counted into rank_cost either way.
      const double total = std::accumulate(p.rank_cost.begin(), p.rank_cost.end(), 0.0);
      double units = 0;
      for (const cluster::WorkUnit& u : p.units) units += u.cost;
      EXPECT_NEAR(total, units, 1e-9 * units);
      if (ranks > 4) continue;
      const double largest_unit =
          std::max_element(p.units.begin(), p.units.end(), [](auto& a, auto& b) { return a.cost < b.cost; })->cost;
      for (double c : p.rank_cost) EXPECT_LE(std::abs(c - total / ranks), largest_unit) << ranks << " ranks";
    }
  }
}

TEST(ClusterPartition, OutsideAnMpiJobTheWorldIsOneProcess) {
  const cluster::World w = cluster::world();
  EXPECT_EQ(w.size, 1);
  EXPECT_EQ(w.rank, 0);
}

}  // namespace
}  // namespace umbra
