#include "umbra/flight/power.hpp"

#include "umbra/model/error.hpp"
#include "umbra/scenario/scenario.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "support/rng.hpp"

namespace umbra {
namespace {

constexpr double kG = 1367.0;  // the datasheet's AM0 reference irradiance [W/m^2]

// A panel whose grid cells have exactly the datasheet cell's area (30.18 cm^2), so the panel's
// fitted cell is the datasheet cell itself.
Panel datasheet_panel(int m, int n) {
  return Panel::from_corner("test", Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), 0.06 * m, 30.18e-4 / 0.06 * n, m, n);
}

PanelElectrical rows(const Panel& p, int per_string, int per_diode = 0) {
  PanelElectrical e;
  e.strings = make_strings("rows", per_string, p.cells_u, p.cells_v);
  e.cells_per_diode = per_diode;
  return e;
}

TEST(CellFit, ReproducesTheDatasheetPoints) {
  const CellDatasheet s = CellDatasheet::azur_3g30c_advanced();
  const SingleDiodeCell c = fit_single_diode(s);
  std::cout << c << "\n";
  const double iph = c.photocurrent(s.irradiance_w_m2);
  EXPECT_NEAR(c.current(0.0, iph), s.isc_a, 1e-9);
  EXPECT_NEAR(c.voltage(0.0, iph), s.voc_v, 1e-9);
  EXPECT_NEAR(c.current(s.vmp_v, iph), s.imp_a, 1e-9);
  const OperatingPoint mpp = cell_max_power(c, iph);
  EXPECT_NEAR(mpp.power_w, s.vmp_v * s.imp_a, 1e-9 * mpp.power_w) << mpp;
  EXPECT_NEAR(mpp.voltage_v, s.vmp_v, 1e-4) << mpp;
  // The fit is unique (a scan of dP/dV(Vmp) over a has one sign change): a = 62.7 mV, i.e. a
  // lumped ideality of 2.42 over the three junctions at kT/q = 25.95 mV, Rs = 0.119 Ohm
  // (3.6 Ohm cm^2), I0 = 1.04e-19 A. The lumped model does not split the junctions, so n is an
  // effective figure that reproduces the datasheet's fill factor 0.866, not a junction property.
  EXPECT_NEAR(c.a_v, 0.06271, 1e-4);
  EXPECT_NEAR(c.rs_ohm, 0.1186, 1e-3);
  EXPECT_GE(c.rs_ohm, 0.0);
}

TEST(CellFit, TemperatureGradientsMoveTheCurve) {
  // At 60 C the datasheet gradients give Voc = 2.700 - 6.2e-3 * 32 = 2.5016 V and
  // Isc = 0.5202 + 0.36e-3 * 32 = 0.53172 A; the fit reproduces both.
  const CellDatasheet hot = CellDatasheet::azur_3g30c_advanced().at_temperature(60.0);
  const SingleDiodeCell c = fit_single_diode(hot);
  const double iph = c.photocurrent(kG);
  EXPECT_NEAR(c.voltage(0.0, iph), 2.5016, 1e-9);
  EXPECT_NEAR(c.current(0.0, iph), 0.53172, 1e-9);
  EXPECT_LT(cell_max_power(c, iph).power_w, 2.411 * 0.5044);
}

TEST(CellFit, RejectsImpossibleFigures) {
  CellDatasheet s;
  s.vmp_v = 2.8;  // above Voc
  EXPECT_THROW(fit_single_diode(s), std::invalid_argument);
  s = CellDatasheet{};
  s.imp_a = 0.5201;
  s.vmp_v = 2.699;  // fill factor ~1: beyond any diode
  EXPECT_THROW(fit_single_diode(s), std::invalid_argument);
}

// The solver converges everywhere: random cells, currents far into reverse and forward bias.
TEST(SingleDiode, ConvergesOnARandomisedSweep) {
  test::Rng rng(20261212);
  const auto u = [&rng] { return rng.uniform(0.0, 1.0); };
  for (int trial = 0; trial < 20000; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial) + " (seed 20261212)");
    SingleDiodeCell c;
    c.a_v = 0.02 + 0.3 * u();
    c.i0_a = std::pow(10.0, -22 + 14 * u());
    c.rs_ohm = u() < 0.1 ? 0.0 : std::pow(10.0, -4 + 4 * u());
    c.rsh_ohm = std::pow(10.0, 1 + 6 * u());
    const double iph = u() < 0.1 ? 0.0 : 2.0 * u();
    const double i = (u() * 4 - 2) * (iph + 0.1);
    const double v = c.voltage(i, iph);
    ASSERT_TRUE(std::isfinite(v));
    // Residual of the implicit equation, relative to the currents involved.
    const double x = v + i * c.rs_ohm;
    const double residual = iph - c.i0_a * std::expm1(x / c.a_v) - x / c.rsh_ohm - i;
    const double scale = std::fabs(iph) + std::fabs(i) + c.i0_a * std::exp(x / c.a_v) + std::fabs(x) / c.rsh_ohm;
    ASSERT_LE(std::fabs(residual), 1e-12 * scale + 1e-300) << c << " i " << i << " v " << v;
    // And back: the current at that voltage.
    const double i_back = c.current(v, iph);
    ASSERT_NEAR(i_back, i, 1e-9 * (std::fabs(i) + iph + 1e-3)) << c << " v " << v;
  }
}

TEST(SingleDiode, MonotoneInIrradiance) {
  const SingleDiodeCell c = fit_single_diode(CellDatasheet{});
  for (double v : {-5.0, 0.0, 1.0, 2.4, 2.6, 2.8}) {
    double prev = -1e300;
    for (double g = 0; g <= 2000; g += 10) {
      const double i = c.current(v, c.photocurrent(g));
      EXPECT_GT(i, prev) << "v " << v << " g " << g;
      prev = i;
    }
  }
  double prev = -1;
  for (double g = 1; g <= 2000; g += 10) {
    const double p = cell_max_power(c, c.photocurrent(g)).power_w;
    EXPECT_GT(p, prev) << "g " << g;
    prev = p;
  }
}

TEST(Layout, OneLinersListTheCells) {
  // 4 x 2 panel: index j*4 + i.
  EXPECT_EQ(make_strings("rows", 4, 4, 2), (std::vector<std::vector<int>>{{0, 1, 2, 3}, {4, 5, 6, 7}}));
  EXPECT_EQ(make_strings("columns", 4, 4, 2), (std::vector<std::vector<int>>{{0, 4, 1, 5}, {2, 6, 3, 7}}));
  EXPECT_EQ(make_strings("serpentine", 8, 4, 2), (std::vector<std::vector<int>>{{0, 1, 2, 3, 7, 6, 5, 4}}));
  EXPECT_EQ(make_strings("blocks", 0, 4, 2, 2, 2), (std::vector<std::vector<int>>{{0, 1, 5, 4}, {2, 3, 7, 6}}));
  EXPECT_THROW(make_strings("rows", 3, 4, 2), std::invalid_argument);
  EXPECT_THROW(make_strings("blocks", 0, 4, 2, 3, 2), std::invalid_argument);
  EXPECT_THROW(make_strings("spiral", 4, 4, 2), std::invalid_argument);
}

// A fully lit panel: n_series x n_parallel times the single cell's maximum power.
TEST(PanelPower, FullyLitIsSeriesTimesParallelCellMpp) {
  const Panel panel = datasheet_panel(20, 4);
  for (int per_diode : {0, 1, 5}) {
    const PanelPowerModel model(rows(panel, 10, per_diode), panel);  // 8 strings of 10
    const OperatingPoint cell = cell_max_power(model.cell(), model.cell().photocurrent(kG));
    EXPECT_NEAR(cell.power_w, 2.411 * 0.5044, 1e-9);
    const PanelPower p = model.evaluate(std::vector<double>(80, 1.0), kG);
    EXPECT_NEAR(p.power_w, 80 * cell.power_w, 1e-7 * p.power_w) << p;
    EXPECT_NEAR(p.voltage_v, 10 * cell.voltage_v, 1e-3);
    EXPECT_EQ(p.distinct_strings, 1);
  }
}

TEST(PanelPower, EclipseGivesZero) {
  const Panel panel = datasheet_panel(20, 4);
  const PanelPowerModel model(rows(panel, 10, 1), panel);
  EXPECT_EQ(model.evaluate(std::vector<double>(80, 0.0), kG).power_w, 0.0);
  EXPECT_EQ(model.evaluate(std::vector<double>(80, 1.0), 0.0).power_w, 0.0);
  PanelIllumination dark;
  dark.lit_fraction = 0;
  EXPECT_EQ(model.evaluate(dark, kG).power_w, 0.0);
}

// A model refitted in place at a temperature is the model built at it: the same cell to the bit
// and the same power for a partly shaded panel (what the thermal panels' carried state relies on).
TEST(PanelPower, SetTemperatureEqualsBuildingAtIt) {
  const Panel panel = datasheet_panel(20, 4);
  PanelElectrical hot = rows(panel, 10, 1);
  hot.temperature_c = 71.5;
  const PanelPowerModel built(hot, panel);
  PanelPowerModel moved(rows(panel, 10, 1), panel);
  ASSERT_NE(moved.cell().a_v, built.cell().a_v);
  moved.set_temperature(71.5);
  EXPECT_EQ(moved.electrical().temperature_c, 71.5);
  EXPECT_EQ(moved.cell().iph_a, built.cell().iph_a);
  EXPECT_EQ(moved.cell().i0_a, built.cell().i0_a);
  EXPECT_EQ(moved.cell().a_v, built.cell().a_v);
  EXPECT_EQ(moved.cell().rs_ohm, built.cell().rs_ohm);
  EXPECT_EQ(moved.cell().rsh_ohm, built.cell().rsh_ohm);
  std::vector<double> f(80, 1.0);
  for (int c = 0; c < 20; c += 3) f[static_cast<size_t>(c)] = 0.25;
  EXPECT_EQ(moved.evaluate(f, kG).power_w, built.evaluate(f, kG).power_w);
}

// One string of 10 cells, cell 0 fully shaded, no bypass diode. The dark cell is its shunt
// resistance in series (its diode passes at most I0 in reverse), so the string delivers
// P(I) = I (9 V_cell(I) - Rsh I); V_cell stays within 0.3 % of Voc at these currents, so the
// maximum is at I = 9 Voc / (2 Rsh) = 12.2 mA (2.3 % of Isc) with P = (9 Voc)^2 / (4 Rsh)
// = (24.3 V)^2 / 4000 Ohm = 0.148 W, against 10 x 1.2161 = 12.16 W unshaded: 1.2 %.
TEST(PanelPower, OneShadedCellWithoutBypassDropsTheString) {
  const Panel panel = datasheet_panel(10, 1);
  const PanelPowerModel model(rows(panel, 10), panel);
  std::vector<double> f(10, 1.0);
  f[0] = 0.0;
  const PanelPower p = model.evaluate(f, kG);
  EXPECT_LT(p.current_a, 0.05 * 0.5202) << p;
  EXPECT_NEAR(p.current_a, 9 * 2.7 / 2000.0, 0.05 * 9 * 2.7 / 2000.0) << p;
  EXPECT_NEAR(p.power_w, 24.3 * 24.3 / 4000.0, 0.05 * 24.3 * 24.3 / 4000.0) << p;
}

// The same with a bypass diode across every cell (0.7 V): the dark cell's diode conducts and the
// string loses that cell plus the diode drop: P ~ Imp (9 Vmp - 0.7) = 0.5044 x 20.999 = 10.59 W
// (the optimum moves a little, so the true maximum is slightly above this figure).
TEST(PanelPower, BypassDiodeCostsOneCellAndTheDiodeDrop) {
  const Panel panel = datasheet_panel(10, 1);
  const PanelPowerModel model(rows(panel, 10, 1), panel);
  std::vector<double> f(10, 1.0);
  f[0] = 0.0;
  const PanelPower p = model.evaluate(f, kG);
  const double hand = 0.5044 * (9 * 2.411 - 0.7);
  EXPECT_GE(p.power_w, hand * (1 - 1e-9)) << p;
  EXPECT_LT(p.power_w, hand * 1.005) << p;
  EXPECT_NEAR(p.voltage_v, 9 * 2.411 - 0.7, 0.1) << p;
}

// Brute force: the exact P(V) of the panel at 4001 fixed bus voltages (a grid maximum, so at most
// the true one and within ~1e-6 of it: the peaks are smooth and the grid step is 1/4000 of Voc).
double brute_force_max(const PanelElectrical& e, const Panel& panel, const std::vector<double>& f, double v_max) {
  const PanelPowerModel model(e, panel);
  double best = 0;
  for (int k = 0; k <= 4000; ++k) best = std::max(best, model.evaluate_at(f, kG, v_max * k / 4000.0).power_w);
  return best;
}

// Four of ten cells at 60 % light, bypass diode per cell: two peaks, one near 6 Vmp - 4 x 0.7 V
// with the bypassed cells (6 x 1.216 - 2.8 x 0.504 ~ 5.9 W) and one with every cell at the shaded
// current (~ 10 x 0.6 x 1.216 ~ 7.2 W). The global search must find the higher one.
TEST(PanelPower, GlobalSearchFindsTheGlobalMaximumOfAMultiPeakCurve) {
  const Panel panel = datasheet_panel(10, 1);
  const PanelElectrical e = rows(panel, 10, 1);
  std::vector<double> f(10, 1.0);
  for (int k : {1, 4, 6, 8}) f[static_cast<size_t>(k)] = 0.6;
  const PanelPower p = PanelPowerModel(e, panel).evaluate(f, kG);
  const double brute = brute_force_max(e, panel, f, 27.5);
  EXPECT_GE(p.power_w, brute * (1 - 1e-9)) << p;
  EXPECT_LE(p.power_w, brute * (1 + 1e-5)) << p;
  EXPECT_GT(p.power_w, 6.5);
  EXPECT_GT(p.voltage_v, 20.0);  // the all-cells peak, not the bypassed one near 12 V
}

TEST(PanelPower, GlobalSearchMatchesBruteForceOnRandomShadows) {
  const Panel panel = datasheet_panel(12, 3);  // 3 strings of 12, bypass per 2 cells
  PanelElectrical e = rows(panel, 12, 2);
  test::Rng rng(7);
  const auto u = [&rng] { return rng.uniform(0.0, 1.0); };
  for (int trial = 0; trial < 4; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial) + " (seed 7)");
    e.blocking = trial % 2 == 1;
    std::vector<double> f(36);
    for (double& x : f) x = u() < 0.7 ? 1.0 : (u() < 0.5 ? 0.0 : u());
    const PanelPower p = PanelPowerModel(e, panel).evaluate(f, kG);
    const double brute = brute_force_max(e, panel, f, 12 * 2.75);
    EXPECT_GE(p.power_w, brute * (1 - 1e-9)) << p;
    EXPECT_LE(p.power_w, brute * (1 + 1e-5)) << p;
  }
}

TEST(PanelPower, FixedVoltageFollowsTheCellCurve) {
  const Panel panel = datasheet_panel(20, 4);
  PanelElectrical e = rows(panel, 10);
  e.mode = PanelElectrical::Mode::fixed_voltage;
  e.bus_voltage_v = 22.0;
  const PanelPowerModel model(e, panel);
  const PanelPower p = model.evaluate(std::vector<double>(80, 1.0), kG, 1.0, true);
  const double i_cell = model.cell().current(2.2, model.cell().photocurrent(kG));
  EXPECT_NEAR(p.power_w, 22.0 * 8 * i_cell, 1e-9 * p.power_w);
  ASSERT_EQ(p.strings.size(), 8u);
  EXPECT_NEAR(p.strings[3].current_a, i_cell, 1e-12);
}

TEST(PanelPower, PowerGrowsWithIrradianceUnderAFixedShadow) {
  const Panel panel = datasheet_panel(12, 3);
  const PanelPowerModel model(rows(panel, 12, 1), panel);
  std::vector<double> f(36, 1.0);
  for (int k = 0; k < 36; k += 5) f[static_cast<size_t>(k)] = 0.3;
  double prev = 0;
  for (double g = 50; g <= 2000; g += 50) {
    const double p = model.evaluate(f, g).power_w;
    EXPECT_GT(p, prev) << "g " << g;
    prev = p;
  }
}

TEST(PanelPower, MismatchExceedsTheLitAreaLoss) {
  // 10 % of the area shaded as one cell in every string: without bypass diodes the panel loses
  // nearly everything; with them it loses about one cell per string (+ diode drop).
  const Panel panel = datasheet_panel(10, 4);
  std::vector<double> f(40, 1.0);
  for (int j = 0; j < 4; ++j) f[static_cast<size_t>(j * 10)] = 0.0;
  const double full = PanelPowerModel(rows(panel, 10, 1), panel).evaluate(std::vector<double>(40, 1.0), kG).power_w;
  const double without = PanelPowerModel(rows(panel, 10), panel).evaluate(f, kG).power_w;
  const double with = PanelPowerModel(rows(panel, 10, 1), panel).evaluate(f, kG).power_w;
  EXPECT_LT(without, 0.02 * full);
  EXPECT_NEAR(with / full, (9 * 2.411 - 0.7) / (10 * 2.411), 0.005);
}

// A 200 x 100 panel in 1000 strings of 20 along rows with a bypass diode per cell, under a slanted
// shadow edge across a third of it (bench/power_bench.cpp times this step). Strings whose cells have
// the same lit fractions share one curve: with one cell per bypass group a string's groups are its
// cells, so the curves are the distinct sorted fraction lists. The distinct strings are solved in
// parallel, each into its own slot and summed in order, so one thread gives the same bits as several.
TEST(PanelPower, IdenticalStringsShareACurveOnAnyThreadCount) {
  const Panel panel = Panel::from_corner("", Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), 4.0, 2.0, 200, 100);
  const PanelElectrical e = rows(panel, 20, 1);
  const PanelPowerModel model(e, panel);
  std::vector<double> f(20000, 1.0);
  for (int j = 0; j < 100; ++j) {
    for (int i = 0; i < 200; ++i) {
      const double d = 40.0 + 0.5 * j + 0.37 * i - i * 1.3;  // shadow where d > 0
      f[static_cast<size_t>(j * 200 + i)] = d > 1 ? 0.0 : (d < 0 ? 1.0 : 1.0 - d);
    }
  }
  std::set<std::vector<double>> distinct;
  for (const std::vector<int>& string : e.strings) {
    std::vector<double> key;
    for (int c : string) key.push_back(f[static_cast<size_t>(c)]);
    std::sort(key.begin(), key.end());
    distinct.insert(key);
  }
  const PanelPower p = model.evaluate(f, 1361.0);
  EXPECT_EQ(p.distinct_strings, static_cast<int>(distinct.size())) << p;
  EXPECT_GT(p.distinct_strings, 8);  // enough to be solved in parallel
  EXPECT_GT(p.power_w, 0.0) << p;
  EXPECT_LT(p.power_w, model.evaluate(std::vector<double>(20000, 1.0), 1361.0).power_w) << p;
  PanelPower one;
  {
    tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
    one = model.evaluate(f, 1361.0);
  }
  EXPECT_EQ(one.power_w, p.power_w);
  EXPECT_EQ(one.voltage_v, p.voltage_v);
  EXPECT_EQ(one.current_a, p.current_a);
}

// ---- solar cells of their own (PanelElectrical::solar_cells_u/v, solar_cell_grid.hpp): the issue's
// 3U wing, seven datasheet cells (6 cm x 5.03 cm, 30.18 cm^2 each) in one string under a 70 x 10
// shadow grid, so each solar cell is 10 x 10 shadow cells.

Panel wing_3u(int m, int n) {
  return Panel::from_corner("wing", Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), 0.06 * 7, 30.18e-4 / 0.06, m, n);
}

PanelElectrical seven_cell_string(int per_diode = 0) {
  PanelElectrical e;
  e.solar_cells_u = 7;
  e.solar_cells_v = 1;
  e.strings = make_strings("rows", 7, 7, 1);
  e.cells_per_diode = per_diode;
  return e;
}

// Shadow-grid lit fractions (index j*M + i): 0 where dark(i, j), else 1.
template <class Dark>
std::vector<double> shadow_grid(int m, int n, const Dark& dark) {
  std::vector<double> f(static_cast<size_t>(m) * static_cast<size_t>(n));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < m; ++i) f[static_cast<size_t>(j * m + i)] = dark(i, j) ? 0.0 : 1.0;
  return f;
}

// The left half of every solar cell dark (shadow columns i mod 10 < 5): each solar cell gets half
// its photocurrent, so the string is seven identical cells at Iph / 2 in series and its maximum
// power point is the cell's at Iph / 2 seven times over: V = 7 Vmp, I = Imp. The shadow grid's
// own cells as solar cells would see dark cells in every row instead.
TEST(SolarCells, FinerShadowGridHalvesEachCellsPhotocurrent) {
  const Panel panel = wing_3u(70, 10);
  const PanelPowerModel model(seven_cell_string(), panel);
  EXPECT_EQ(model.cell_count(), 7);
  const std::vector<double> f = shadow_grid(70, 10, [](int i, int) { return i % 10 < 5; });
  std::vector<double> solar;
  model.solar_grid()->lit_fractions(f, solar);
  EXPECT_EQ(solar, std::vector<double>(7, 0.5));
  const OperatingPoint cell = cell_max_power(model.cell(), 0.5 * model.cell().photocurrent(kG));
  const PanelPower p = model.evaluate(f, kG, 1.0, true);
  EXPECT_NEAR(p.power_w, 7 * cell.power_w, 1e-7 * p.power_w) << p;
  EXPECT_NEAR(p.voltage_v, 7 * cell.voltage_v, 1e-3) << p;
  EXPECT_NEAR(p.current_a, cell.current_a, 1e-3 * cell.current_a) << p;
  ASSERT_EQ(p.strings.size(), 1u);
  EXPECT_EQ(p.strings[0].current_a, p.current_a);
  // Fully lit: the datasheet cell's maximum power, seven times.
  const PanelPower lit = model.evaluate(std::vector<double>(700, 1.0), kG);
  EXPECT_NEAR(lit.power_w, 7 * 2.411 * 0.5044, 1e-7 * lit.power_w) << lit;
}

// The left half of solar cell 3 dark, no bypass diode: the string current I runs through six
// cells at Iph and one at Iph / 2, so P(I) = I (6 V(I, Iph) + V(I, Iph / 2)) with the cell's own
// V(I) (past Iph / 2 the shaded cell is driven into reverse through its shunt). Its maximum, found
// here by scanning I on a 1e-5 Iph grid, is the string's; and it is the 7 x 1 grid's answer (each
// grid cell a solar cell) for the same lit fractions, to the bit.
TEST(SolarCells, OneHalfShadedCellUnderAFinerShadowGrid) {
  const Panel panel = wing_3u(70, 10);
  const PanelPowerModel model(seven_cell_string(), panel);
  const std::vector<double> f = shadow_grid(70, 10, [](int i, int) { return i >= 30 && i < 35; });
  const PanelPower p = model.evaluate(f, kG);
  const SingleDiodeCell& cell = model.cell();
  const double iph = cell.photocurrent(kG);
  double best_p = 0, best_i = 0;
  for (int k = 0; k <= 100000; ++k) {
    const double i = iph * k / 100000.0;
    const double pw = i * (6 * cell.voltage(i, iph) + cell.voltage(i, 0.5 * iph));
    if (pw > best_p) std::tie(best_p, best_i) = std::pair(pw, i);
  }
  EXPECT_GE(p.power_w, best_p * (1 - 1e-9)) << p;
  EXPECT_LE(p.power_w, best_p * (1 + 1e-6)) << p;
  EXPECT_NEAR(p.current_a, best_i, 1e-3 * best_i) << p;
  EXPECT_LT(p.current_a, 0.5 * iph) << p;  // the shaded cell limits the string

  const Panel coarse = wing_3u(7, 1);
  PanelElectrical one_per_cell = seven_cell_string();
  one_per_cell.solar_cells_u = one_per_cell.solar_cells_v = 0;
  const PanelPower same = PanelPowerModel(one_per_cell, coarse).evaluate({1, 1, 1, 0.5, 1, 1, 1}, kG);
  EXPECT_EQ(p.power_w, same.power_w);
  EXPECT_EQ(p.voltage_v, same.voltage_v);
  EXPECT_EQ(p.current_a, same.current_a);
}

// The overlap of [a0, a1] and [b0, b1] as a share of [b0, b1].
double share(double a0, double a1, double b0, double b1) {
  return std::max(0.0, std::min(a1, b1) - std::max(a0, b0)) / (b1 - b0);
}

// A shadow grid whose edges miss the solar cells' (10 shadow cells over 7 solar cells along u,
// 3 over 2 along v, and the transposed case, which reduces in the other order): each solar cell's
// lit fraction is the overlap-weighted mean of the shadow cells under it, e.g. solar cell 0 of
// the 10 x 1 case is 0.7 f0 + 0.3 f1; and the mean over the panel is kept.
TEST(SolarCells, MisalignedShadowGridWeighsEachOverlap) {
  test::Rng rng(11);
  const std::vector<std::array<int, 4>> cases = {{10, 1, 7, 1}, {10, 3, 7, 2}, {3, 10, 2, 7}, {70, 10, 7, 1}};
  for (const auto& [m, n, nu, nv] : cases) {
    SCOPED_TRACE(std::to_string(m) + " x " + std::to_string(n) + " over " + std::to_string(nu) + " x " +
                 std::to_string(nv) + " (seed 11)");
    std::vector<double> f(static_cast<size_t>(m * n));
    for (double& x : f) x = rng.uniform(0.0, 1.0);
    std::vector<double> solar;
    SolarCellGrid(m, n, nu, nv).lit_fractions(f, solar);
    ASSERT_EQ(solar.size(), static_cast<size_t>(nu * nv));
    double mean_solar = 0, mean_shadow = 0;
    for (int l = 0; l < nv; ++l) {
      for (int k = 0; k < nu; ++k) {
        double want = 0;
        for (int j = 0; j < n; ++j) {
          for (int i = 0; i < m; ++i) {
            want += share(double(i) / m, double(i + 1) / m, double(k) / nu, double(k + 1) / nu) *
                    share(double(j) / n, double(j + 1) / n, double(l) / nv, double(l + 1) / nv) *
                    f[static_cast<size_t>(j * m + i)];
          }
        }
        EXPECT_NEAR(solar[static_cast<size_t>(l * nu + k)], want, 1e-14) << "solar cell " << k << ", " << l;
        mean_solar += solar[static_cast<size_t>(l * nu + k)] / (nu * nv);
      }
    }
    for (double x : f) mean_shadow += x / (m * n);
    EXPECT_NEAR(mean_solar, mean_shadow, 1e-14);
    if (m == 10 && n == 1) {
      EXPECT_NEAR(solar[0], 0.7 * f[0] + 0.3 * f[1], 1e-15);
    }
  }
  // Out-of-range fractions are clamped before they are weighed; a fully lit cell is lit 1 exactly.
  std::vector<double> solar;
  SolarCellGrid(10, 1, 7, 1).lit_fractions({1.5, -0.5, 1, 1, 1, 1, 1, 1, 1, 1}, solar);
  EXPECT_EQ(solar[0], 0.7);
  EXPECT_EQ(solar[1], 0.4 * 0 + 0.6);  // shadow cells 1 (0.4 of it, clamped to 0) and 2
  EXPECT_EQ(solar[6], 1.0);
}

// The model takes the shadow grid's fractions and powers the solar cells with their weighted means:
// the 3U wing under a 10 x 1 shadow grid is the 7 x 1 grid's model at those means.
TEST(SolarCells, MisalignedShadowGridPowersTheSolarCells) {
  const Panel panel = wing_3u(10, 1);
  const std::vector<double> f = {1, 1, 0.2, 0.9, 1, 0, 1, 1, 0.5, 1};
  std::vector<double> solar(7);
  for (int k = 0; k < 7; ++k) {
    for (int i = 0; i < 10; ++i)
      solar[static_cast<size_t>(k)] += share(i / 10.0, (i + 1) / 10.0, k / 7.0, (k + 1) / 7.0) * f[i];
  }
  PanelElectrical one_per_cell = seven_cell_string(1);
  one_per_cell.solar_cells_u = one_per_cell.solar_cells_v = 0;
  const PanelPower want = PanelPowerModel(one_per_cell, wing_3u(7, 1)).evaluate(solar, kG);
  const PanelPower p = PanelPowerModel(seven_cell_string(1), panel).evaluate(f, kG);
  EXPECT_NEAR(p.power_w, want.power_w, 1e-12 * want.power_w) << p << " vs " << want;
  EXPECT_NEAR(p.voltage_v, want.voltage_v, 1e-9 * want.voltage_v) << p << " vs " << want;
}

// solar_cells equal to the shadow grid are the old model to the bit: the same cell area, and each
// solar cell takes its one shadow cell's fraction as it is.
TEST(SolarCells, EqualToTheShadowGridReproducesTheOldNumbers) {
  const Panel panel = datasheet_panel(12, 3);
  test::Rng rng(5);
  for (int trial = 0; trial < 4; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial) + " (seed 5)");
    PanelElectrical old = rows(panel, 12, 2);
    old.blocking = trial % 2 == 1;
    if (trial == 3) {
      old.mode = PanelElectrical::Mode::fixed_voltage;
      old.bus_voltage_v = 25.0;
    }
    PanelElectrical same = old;
    same.solar_cells_u = 12;
    same.solar_cells_v = 3;
    std::vector<double> f(36);
    for (double& x : f) x = rng.uniform(0.0, 1.0) < 0.6 ? 1.0 : rng.uniform(-0.1, 1.0);
    const PanelPowerModel a(old, panel), b(same, panel);
    EXPECT_EQ(a.cell().iph_a, b.cell().iph_a);
    const PanelPower pa = a.evaluate(f, kG, 1.0, true), pb = b.evaluate(f, kG, 1.0, true);
    EXPECT_EQ(pa.power_w, pb.power_w);
    EXPECT_EQ(pa.voltage_v, pb.voltage_v);
    EXPECT_EQ(pa.current_a, pb.current_a);
    EXPECT_EQ(pa.distinct_strings, pb.distinct_strings);
    ASSERT_EQ(pa.strings.size(), pb.strings.size());
    for (size_t s = 0; s < pa.strings.size(); ++s) EXPECT_EQ(pa.strings[s].current_a, pb.strings[s].current_a);
    EXPECT_EQ(a.evaluate({}, kG, 0.37).power_w, b.evaluate({}, kG, 0.37).power_w);  // the evenly lit panel
  }
}

TEST(SolarCells, RejectsGridsOutsideTheLimits) {
  EXPECT_THROW(SolarCellGrid(70, 10, 0, 1), std::invalid_argument);
  EXPECT_THROW(SolarCellGrid(70, 10, 7, -1), std::invalid_argument);
  EXPECT_THROW(SolarCellGrid(1, 1, 1 << 11, 1 << 10), std::invalid_argument);  // 2^21 > kMaxSolarCellsPerPanel
  EXPECT_NO_THROW(SolarCellGrid(1, 1, 1 << 10, 1 << 10));
  PanelElectrical e = seven_cell_string();
  e.solar_cells_v = 0;
  EXPECT_THROW(PanelPowerModel(e, wing_3u(70, 10)), std::invalid_argument);
  e = seven_cell_string();
  e.strings = {{0, 1, 2, 3, 4, 5, 6, 7}};  // cell 7 is a shadow cell, not one of the seven solar cells
  EXPECT_THROW(PanelPowerModel(e, wing_3u(70, 10)), std::invalid_argument);
}

// ---- the scenario's "electrical" key

std::string scenario_with(const std::string& electrical) {
  return R"({"name": "e", "sun": {"model": "fixed", "direction_body": [0, 0, 1]},
             "body": [{"type": "box", "size_m": [1, 1, 1], "center_m": [0, 0, -2]}],
             "panels": [{"name": "a", "origin_m": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0],
                         "length_m": 1.2, "width_m": 0.4, "cells": [12, 4])" +
         (electrical.empty() ? std::string() : ", \"electrical\": " + electrical) +
         R"(}, {"name": "b", "origin_m": [0, 2, 0], "u": [1, 0, 0], "v": [0, 1, 0],
                "length_m": 1, "width_m": 1, "cells": [2, 2]}]})";
}

std::string error_of(const std::string& electrical) {
  try {
    parse_scenario(scenario_with(electrical), "t.json", ".");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ElectricalKey, ParsesLayoutBypassAndMode) {
  const Scenario s = parse_scenario(
      scenario_with(R"({"strings": {"layout": "columns", "cells_per_string": 8}, "bypass": {"cells_per_diode": 2,
                        "v_forward": 0.6}, "blocking": {}, "mode": "fixed_voltage", "bus_voltage_v": 18,
                        "temperature_c": 60, "cell": {"shunt_ohm": 2000}})"),
      "t.json", ".");
  const SpacecraftConfig& sc = s.spacecraft[0];
  ASSERT_NE(sc.electrical_of(0), nullptr);
  EXPECT_EQ(sc.electrical_of(1), nullptr);  // panel b has no "electrical": no power for it
  const PanelElectrical& e = *sc.electrical_of(0);
  EXPECT_EQ(e.strings.size(), 6u);
  EXPECT_EQ(e.strings[0], (std::vector<int>{0, 12, 24, 36, 1, 13, 25, 37}));
  EXPECT_EQ(e.cells_per_diode, 2);
  EXPECT_DOUBLE_EQ(e.bypass_v_forward, 0.6);
  EXPECT_TRUE(e.blocking);
  EXPECT_EQ(e.mode, PanelElectrical::Mode::fixed_voltage);
  EXPECT_DOUBLE_EQ(e.bus_voltage_v, 18.0);
  EXPECT_DOUBLE_EQ(e.temperature_c, 60.0);
  EXPECT_DOUBLE_EQ(e.cell.shunt_ohm, 2000.0);
  EXPECT_EQ(parse_scenario(scenario_with(""), "t.json", ".").spacecraft[0].electrical_of(0), nullptr);
}

TEST(ElectricalKey, ErrorsNameTheKeyPath) {
  EXPECT_EQ(
      error_of(R"({"strings": {"layout": "rows", "cells_per_string": 5}})"),
      "t.json: panels[0].electrical.strings.cells_per_string: cells_per_string 5 must divide the panel's 48 cells");
  EXPECT_EQ(error_of(R"({"strings": {"layout": "rows", "cells_per_string": 4}, "bus_voltage_v": 28})"),
            "t.json: panels[0].electrical.bus_voltage_v: applies only with \"mode\": \"fixed_voltage\"");
  EXPECT_NE(error_of(R"({"strings": {"layout": "list", "cells": [[0, 1], [1, 2]]}})")
                .find("panels[0].electrical.strings.cells[1][0]: cell 1 is in more than one string"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"strings": {"layout": "rows", "cells_per_string": 4}, "cell": {"vmp_v": 3.0}})")
                .find("panels[0].electrical.cell: vmp_v must be less than voc_v"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"strings": {"layout": "rows", "cells_per_strin": 4}})").find("panels[0].electrical.strings"),
            std::string::npos);
}

// electrical.solar_cells: the strings count the solar cells (index l*Nu + k), not the 12 x 4 grid.
TEST(ElectricalKey, SolarCellsAreWhatTheStringsCount) {
  const Scenario s =
      parse_scenario(scenario_with(R"({"solar_cells": [6, 2], "strings": {"layout": "rows", "cells_per_string": 6},
                        "bypass": {"cells_per_diode": 12}})"),
                     "t.json", ".");
  const PanelElectrical& e = *s.spacecraft[0].electrical_of(0);
  EXPECT_EQ(e.solar_cells_u, 6);
  EXPECT_EQ(e.solar_cells_v, 2);
  EXPECT_EQ(e.strings, (std::vector<std::vector<int>>{{0, 1, 2, 3, 4, 5}, {6, 7, 8, 9, 10, 11}}));
  EXPECT_EQ(e.cells_per_diode, 12);
  const Scenario without =
      parse_scenario(scenario_with(R"({"strings": {"layout": "rows", "cells_per_string": 6}})"), "t.json", ".");
  const PanelElectrical& plain = *without.spacecraft[0].electrical_of(0);
  EXPECT_EQ(plain.solar_cells_u, 0);  // without the key: one solar cell per grid cell, as before
  EXPECT_EQ(plain.strings.size(), 8u);
}

// Bad solar_cells, and strings that do not tile the solar cells, name the key path (an InputError:
// the CLI's exit 2).
TEST(ElectricalKey, SolarCellErrorsNameTheKeyPath) {
  const std::string rows6 = R"("strings": {"layout": "rows", "cells_per_string": 6})";
  EXPECT_EQ(error_of(R"({"solar_cells": [6], )" + rows6 + "}"),
            "t.json: panels[0].electrical.solar_cells: must be [solar cells along u, solar cells along v], two "
            "positive integers");
  EXPECT_EQ(error_of(R"({"solar_cells": [0, 2], )" + rows6 + "}"),
            "t.json: panels[0].electrical.solar_cells[0]: must be a positive integer");
  EXPECT_EQ(error_of(R"({"solar_cells": [6, 2.5], )" + rows6 + "}"),
            "t.json: panels[0].electrical.solar_cells[1]: must be a positive integer");
  EXPECT_EQ(error_of(R"({"solar_cells": [6, 2000000], )" + rows6 + "}"),
            "t.json: panels[0].electrical.solar_cells[1]: must be at most 1048576");
  EXPECT_EQ(error_of(R"({"solar_cells": [2048, 1024], )" + rows6 + "}"),
            "t.json: panels[0].electrical.solar_cells: 2048 x 1024 solar cells exceed the limit of 1048576 per panel");
  EXPECT_EQ(error_of(R"({"solar_cells": [7, 1], )" + rows6 + "}"),
            "t.json: panels[0].electrical.strings.cells_per_string: cells_per_string 6 must divide the panel's 7 "
            "cells (solar_cells)");
  EXPECT_EQ(error_of(R"({"solar_cells": [7, 1], "strings": {"layout": "blocks", "block": [2, 1]}})"),
            "t.json: panels[0].electrical.strings.block: block 2 x 1 must divide the 7 x 1 cells (solar_cells)");
  EXPECT_EQ(error_of(R"({"solar_cells": [7, 1], "strings": {"layout": "list", "cells": [[0, 1, 7]]}})"),
            "t.json: panels[0].electrical.strings.cells[0][2]: cell index 7 is outside the panel's 7 cells "
            "(solar_cells, index l*Nu + k)");
  EXPECT_EQ(error_of(R"({"solar_cells": [7, 1], "strings": {"layout": "rows", "cells_per_string": 7},
                         "bypass": {"cells_per_diode": 8}})"),
            "t.json: panels[0].electrical.bypass.cells_per_diode: must be at most 7");
}

}  // namespace
}  // namespace umbra
