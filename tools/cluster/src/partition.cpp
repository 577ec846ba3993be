#include "umbra/cluster/cluster.hpp"

#include "umbra/model/receiver.hpp"
#include "umbra/scenario/cost.hpp"
#include "umbra/scenario/simulation.hpp"

#include <algorithm>
#include <numeric>

namespace umbra::cluster {

namespace {

// Bytes of rows one spacecraft writes per step: timeseries lines of ~300 bytes per panel and
// faces lines of ~100 bytes per face group (a box has 6).
double row_bytes_per_step(const SpacecraftConfig& sc) {
  return 300.0 * static_cast<double>(sc.spacecraft.panels.size()) +
         100.0 * 6.0 * static_cast<double>(sc.spacecraft.parts.size());
}

// Relative cost of one step of one spacecraft: the ray tracer's work grows with rays (cells x k^2,
// and the receivers' samples), the projection solver's with the occluders' triangles per panel and
// per receiver (a receiver's shadow costs about half a panel's: bench faces.proj against
// panels.proj). A constant keeps the geometry and the row printing of tiny panels from counting as
// free.
double step_cost(const SpacecraftConfig& sc, SolverMethod method, const SolverConfig& solver) {
  double triangles = 0;
  for (const BodyPart& part : sc.spacecraft.parts) triangles += static_cast<double>(part.mesh.faces().size());
  double cost = 1000.0;
  if (method == SolverMethod::raytrace) {
    const double k = solver.samples_per_cell;
    for (const Panel& p : sc.spacecraft.panels) cost += static_cast<double>(p.cell_count()) * k * k;
    // The receivers' samples (every body face group and both sides of every panel, which every run
    // solves) at the scenario's face density.
    cost += static_cast<double>(receiver_samples(sc.spacecraft, solver.face_samples_per_m2));
  } else {
    const double receivers = static_cast<double>(make_receivers(sc.spacecraft).size());
    cost += (static_cast<double>(sc.spacecraft.panels.size()) + 0.5 * receivers) * 100.0 * (1.0 + triangles);
  }
  return cost;
}

// The share of a block's steps in sunlight, from a few sampled steps (the geometry is cheap, the
// solve is not): a step in the Earth's umbra is nearly free, as the solvers skip it.
// At most 8 samples per unit and about 200k in all (a second or two of geometry on every rank, for
// thousands of spacecraft over a year).
constexpr long long kEclipseSamples = 8;
constexpr long long kEclipseSamplesInAll = 200'000;
constexpr double kEclipsedStepCost = 0.05;

double lit_share(const SpacecraftTimeline& timeline, long long begin, long long end, long long samples) {
  const long long n = std::min(samples, end - begin);
  int lit = 0;
  for (long long i = 0; i < n; ++i) {
    const long long k = begin + (2 * i + 1) * (end - begin) / (2 * n);  // mid-points of n equal parts
    lit += timeline.state(k, {}).body.sunlit_fraction > 0.0 ? 1 : 0;
  }
  return n > 0 ? static_cast<double>(lit) / static_cast<double>(n) : 1.0;
}

}  // namespace

Partition partition_run(const Scenario& scenario, SolverMethod method, long long first_step, int ranks,
                        long long block_steps) {
  Partition out;
  ranks = std::max(1, ranks);
  const long long total = scenario.step_count();
  if (block_steps <= 0) {
    constexpr double kWindowBytes = 32.0 * (1 << 20);
    double bytes_per_step = 0;
    for (const SpacecraftConfig& sc : scenario.spacecraft) bytes_per_step += row_bytes_per_step(sc);
    const long long window = static_cast<long long>(kWindowBytes / std::max(1.0, bytes_per_step));
    // Enough blocks that every rank gets about four units even when the spacecraft are few.
    const long long n_sc = std::max<long long>(1, static_cast<long long>(scenario.spacecraft.size()));
    const long long blocks = std::max(1LL, (4LL * ranks + n_sc - 1) / n_sc);
    const long long even = (total - std::clamp(first_step, 0LL, total) + blocks - 1) / blocks;
    block_steps = std::clamp(std::min(window, even), 16LL, 2048LL);
  }
  out.block_steps = block_steps;
  out.rank_cost.assign(static_cast<size_t>(ranks), 0.0);
  std::vector<double> per_step;
  for (const SpacecraftConfig& sc : scenario.spacecraft)
    per_step.push_back(step_cost(sc, method, scenario.solver));

  std::vector<SpacecraftTimeline> timelines;
  if (!scenario.sun.fixed()) {
    for (size_t sc = 0; sc < scenario.spacecraft.size(); ++sc) timelines.emplace_back(scenario, sc);
  }
  const long long n_units = static_cast<long long>(scenario.spacecraft.size()) *
                            ((total - std::clamp(first_step, 0LL, total) + block_steps - 1) / block_steps);
  const long long samples = std::clamp(kEclipseSamplesInAll / std::max(1LL, n_units), 1LL, kEclipseSamples);
  const size_t n_sc = scenario.spacecraft.size();
  for (long long begin = std::clamp(first_step, 0LL, total); begin < total; begin += block_steps) {
    const long long end = std::min(total, begin + block_steps);
    for (size_t sc = 0; sc < n_sc; ++sc) {
      const double lit = timelines.empty() ? 1.0 : lit_share(timelines[sc], begin, end, samples);
      const double share = lit + (1.0 - lit) * kEclipsedStepCost;
      out.units.push_back({sc, begin, end, 0, per_step[sc] * static_cast<double>(end - begin) * share});
    }
  }

  // A spacecraft that carries state from step to step (a thermal panel's temperature, a battery's
  // charge: simulation.hpp, CarriedState) is solved in step order: its block k + 1 starts from the
  // state its block k ends with. All its blocks go to one rank, which hands that state on from one
  // of its units to the next (mpi_run.cpp, UnitSolver); spread over ranks, its blocks would wait
  // for each other one at a time and the state would have to cross between ranks. Within its units
  // oneTBB still uses all of that rank's cores. These spacecraft are pinned first, by the cost of
  // their whole run, largest first onto the rank with the least pinned cost (ties: the lower rank).
  std::vector<int> pinned(n_sc, -1);
  {
    std::vector<double> whole(n_sc, 0.0);
    for (const WorkUnit& u : out.units) whole[u.spacecraft] += u.cost;
    std::vector<size_t> carrying;
    for (size_t sc = 0; sc < n_sc; ++sc) {
      if (scenario.spacecraft[sc].carries_state()) carrying.push_back(sc);
    }
    std::stable_sort(carrying.begin(), carrying.end(), [&](size_t a, size_t b) { return whole[a] > whole[b]; });
    std::vector<double> load(static_cast<size_t>(ranks), 0.0);
    for (size_t sc : carrying) {
      const auto least = std::min_element(load.begin(), load.end());
      pinned[sc] = static_cast<int>(least - load.begin());
      *least += whole[sc];
    }
  }

  // Block by block: the pinned units add to their rank's load, then the others go largest first
  // onto the least loaded rank (ties: the lower index), carrying the loads from block to block, so
  // the stateless spacecraft fill in around the pinned ones and the assignment is the same on
  // every rank.
  std::vector<size_t> order;
  for (size_t base = 0; base < out.units.size(); base += n_sc) {
    order.clear();
    for (size_t i = 0; i < n_sc; ++i) {
      WorkUnit& u = out.units[base + i];
      if (pinned[u.spacecraft] < 0) {
        order.push_back(i);
        continue;
      }
      u.rank = pinned[u.spacecraft];
      out.rank_cost[static_cast<size_t>(u.rank)] += u.cost;
    }
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return out.units[base + a].cost > out.units[base + b].cost; });
    for (size_t i : order) {
      WorkUnit& u = out.units[base + i];
      const auto least = std::min_element(out.rank_cost.begin(), out.rank_cost.end());
      u.rank = static_cast<int>(least - out.rank_cost.begin());
      *least += u.cost;
    }
  }
  return out;
}

}  // namespace umbra::cluster
