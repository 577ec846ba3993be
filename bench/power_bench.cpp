// The power model's step (PanelPowerModel::evaluate, what a run adds per panel with an "electrical"
// layout) on a 200 x 100-cell panel wired in 1000 strings of 20 cells along rows with a bypass diode
// per cell: fully lit (every string alike: one curve) and with a slanted shadow edge across a third
// of it (every shaded string different: a curve each), at 1 and 2 threads (distinct strings are
// solved in parallel above 8 of them).
#include "bench_registry.hpp"

#include "umbra/flight/power.hpp"

#include <tbb/global_control.h>

#include <vector>

namespace umbra::bench {
namespace {

constexpr int kCellsU = 200;
constexpr int kCellsV = 100;
constexpr double kIrradiance = 1361.0;  // [W/m^2], the panel facing the Sun at 1 au

// The lit fractions of a shadow edge along a slanted line, partly covering the cells it crosses.
std::vector<double> slanted_shadow() {
  std::vector<double> f(static_cast<size_t>(kCellsU) * kCellsV, 1.0);
  for (int j = 0; j < kCellsV; ++j) {
    for (int i = 0; i < kCellsU; ++i) {
      const double d = 40.0 + 0.5 * j + 0.37 * i - i * 1.3;  // shadow where d > 0
      f[static_cast<size_t>(j * kCellsU + i)] = d > 1 ? 0.0 : (d < 0 ? 1.0 : 1.0 - d);
    }
  }
  return f;
}

void bm_power(benchmark::State& state, bool shaded, int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
  const Panel panel = Panel::from_corner("", Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), 4.0, 2.0, kCellsU, kCellsV);
  PanelElectrical electrical;
  electrical.strings = make_strings("rows", 20, kCellsU, kCellsV);
  electrical.cells_per_diode = 1;
  const PanelPowerModel model(electrical, panel);
  const std::vector<double> fractions =
      shaded ? slanted_shadow() : std::vector<double>(static_cast<size_t>(kCellsU) * kCellsV, 1.0);
  PanelPower p;
  for (auto _ : state) {
    p = model.evaluate(fractions, kIrradiance);
    benchmark::DoNotOptimize(p.power_w);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());  // steps
  state.counters["distinct_strings"] = p.distinct_strings;
  state.counters["power_w"] = p.power_w;
}

}  // namespace

void register_power() {
  const SceneConfig panel{"panel200x100", 0};
  timed(benchmark::RegisterBenchmark(bench_name("power.lit", panel, 1).c_str(), bm_power, false, 1));
  for (int threads : {1, 2}) {
    timed(benchmark::RegisterBenchmark(bench_name("power.shaded", panel, threads).c_str(), bm_power, true, threads));
  }
}

}  // namespace umbra::bench
