#pragma once
// From lit cells to watts: a single-diode model of one solar cell fitted to datasheet figures, the
// panel's electrical layout (series strings of cells, strings in parallel, bypass and blocking
// diodes) and the panel's operating point (maximum power or a fixed bus voltage) for one step's
// per-cell lit fractions.
//
// Each cell of the panel's M x N shadow grid is one solar cell electrically, unless the layout
// gives the real solar cells a grid of their own (PanelElectrical::solar_cells_u/v): then each
// solar cell's lit fraction is the area-weighted mean of the shadow cells under it
// (solar_cell_grid.hpp). A partly shaded cell is treated as receiving lit_fraction of the light
// spread evenly over it (its photocurrent scales with its lit fraction); the cell's own internal
// current crowding is not modelled.

#include "umbra/flight/solar_cell_grid.hpp"
#include "umbra/model/enum_names.hpp"
#include "umbra/model/illumination.hpp"
#include "umbra/model/spacecraft.hpp"

#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace umbra {

/// Datasheet figures of one solar cell at a reference irradiance and temperature, the input of
/// the single-diode fit. Currents are for a cell of `area_m2`; the panel's cells get currents
/// scaled by their own area. The defaults are the AZUR SPACE 3G30C-Advanced triple-junction
/// (InGaP/InGaAs/Ge) cell, beginning of life, AM0 1367 W/m^2, 28 C: see azur_3g30c_advanced().
struct CellDatasheet {
  double isc_a = 0.5202;            ///< short-circuit current [A]
  double voc_v = 2.700;             ///< open-circuit voltage [V]
  double imp_a = 0.5044;            ///< current at maximum power [A]
  double vmp_v = 2.411;             ///< voltage at maximum power [V]
  double area_m2 = 30.18e-4;        ///< cell area the currents refer to [m^2]
  double irradiance_w_m2 = 1367.0;  ///< reference irradiance (AM0) [W/m^2]
  double temperature_c = 28.0;      ///< reference temperature [C]
  double disc_dt_a_k = 0.36e-3;     ///< dIsc/dT [A/K]
  double dvoc_dt_v_k = -6.2e-3;     ///< dVoc/dT [V/K]
  double dimp_dt_a_k = 0.24e-3;     ///< dImp/dT [A/K]
  double dvmp_dt_v_k = -6.7e-3;     ///< dVmp/dT [V/K]
  /// Shunt resistance of the datasheet cell [Ohm]. Datasheets do not give it; 1 kOhm for 30 cm^2
  /// (3e4 Ohm cm^2) is typical of III-V space cells and barely changes the fitted curve.
  double shunt_ohm = 1000.0;

  /// The AZUR SPACE 3G30C-Advanced figures (the defaults above).
  static CellDatasheet azur_3g30c_advanced() { return {}; }
  /// The datasheet figures moved to temperature `t_c` with the four temperature gradients.
  CellDatasheet at_temperature(double t_c) const;
};

/// Single-diode equivalent circuit of one cell:
///   I = Iph - I0 (exp((V + I Rs) / a) - 1) - (V + I Rs) / Rsh,   Iph proportional to irradiance,
/// where a = n k T / q is the modified ideality (n sums the three junctions' ideality factors).
struct SingleDiodeCell {
  double iph_a = 0;      ///< photocurrent at the reference irradiance [A]
  double i0_a = 0;       ///< dark saturation current [A]
  double a_v = 0;        ///< modified ideality n k T / q [V]
  double rs_ohm = 0;     ///< series resistance [Ohm]
  double rsh_ohm = 1e3;  ///< shunt resistance [Ohm]
  double reference_irradiance_w_m2 = 1367.0;

  /// Photocurrent at irradiance g [A].
  double photocurrent(double irradiance_w_m2) const { return iph_a * irradiance_w_m2 / reference_irradiance_w_m2; }
  /// Junction voltage x = V + I Rs at which the diode and shunt carry net current d = Iph - I [V]:
  /// the root of I0 (exp(x / a) - 1) + x / Rsh = d, strictly increasing in d. Newton from above
  /// on a convex function, kept inside a bracket; converges for every finite d.
  double junction_voltage(double net_current_a) const;
  /// Terminal voltage at current i under photocurrent iph [V] (strictly decreasing in i).
  double voltage(double i_a, double photocurrent_a) const {
    return junction_voltage(photocurrent_a - i_a) - i_a * rs_ohm;
  }
  /// Terminal current at voltage v under photocurrent iph [A] (strictly decreasing in v).
  double current(double v, double photocurrent_a) const;
  /// The same cell with area scaled by s (currents times s, resistances over s).
  SingleDiodeCell scaled(double s) const;
};

/// Fits Iph, I0, a and Rs (Rsh given) so the model passes through (0, Isc), (Voc, 0) and
/// (Vmp, Imp) with dP/dV = 0 there. Throws std::invalid_argument when the figures admit no fit
/// with Rs >= 0 (e.g. Vmp >= Voc or a fill factor above the diode limit).
SingleDiodeCell fit_single_diode(const CellDatasheet& sheet);

struct OperatingPoint {
  double voltage_v = 0;
  double current_a = 0;
  double power_w = 0;
};

/// The cell's maximum power point under photocurrent iph.
OperatingPoint cell_max_power(const SingleDiodeCell& cell, double photocurrent_a);

/// How the panel's cells are wired.
struct PanelElectrical {
  /// How the strings were laid out (for messages): rows, columns, serpentine, blocks or list.
  std::string layout = "rows";
  /// Each string's cells in series order, as solar cell indices j*M + i (l*Nu + k with
  /// solar_cells_u/v). Strings are in parallel.
  std::vector<std::vector<int>> strings;
  /// The panel's real solar cells as an Nu x Nv grid over it, independent of its M x N shadow
  /// grid (a scenario's electrical.solar_cells); both 0: one solar cell per shadow-grid cell.
  int solar_cells_u = 0;
  int solar_cells_v = 0;
  int cells_per_diode = 0;          ///< bypass diode across every run of this many cells; 0: none
  double bypass_v_forward = 0.7;    ///< bypass diode forward drop [V]
  bool blocking = false;            ///< blocking diode in series with every string
  double blocking_v_forward = 0.7;  ///< blocking diode forward drop [V]
  enum class Mode { mpp, fixed_voltage };
  Mode mode = Mode::mpp;         ///< maximum power point tracking, or a fixed bus voltage
  double bus_voltage_v = 28.0;   ///< fixed_voltage only [V]
  CellDatasheet cell;            ///< datasheet of one cell (currents scaled to the panel's cells)
  double temperature_c = 28.0;   ///< cell temperature [C]
  double active_fraction = 1.0;  ///< share of a solar cell's area that is active cell
};

/// Strings for the one-line layouts. `rows`: cells in row order (i fastest), `columns`: column
/// order (j fastest), `serpentine`: rows with every other row reversed; each order is cut into
/// consecutive strings of n cells (n must divide M*N). `blocks`: block_u x block_v rectangles
/// (dividing M and N), each one string, walked serpentine inside. Throws std::invalid_argument.
std::vector<std::vector<int>> make_strings(const std::string& layout, int cells_per_string, int cells_u, int cells_v,
                                           int block_u = 0, int block_v = 0);

/// Solar flux at 1 au [W/m^2] (total solar irradiance, Kopp & Lean 2011: 1360.8 +- 0.5).
inline constexpr double kSolarFluxAt1Au_W_m2 = 1361.0;

/// One step's electrical result for a panel.
struct PanelPower {
  double power_w = 0;                   ///< delivered at the operating point [W]
  double voltage_v = 0;                 ///< panel (bus side) voltage [V]
  double current_a = 0;                 ///< panel current [A]
  int distinct_strings = 0;             ///< string curves actually computed (identical strings share one)
  std::vector<OperatingPoint> strings;  ///< per string, in PanelElectrical::strings order (if asked)
};

/// The electrical model of one panel, built once (the cell fit, the string grouping) and then
/// evaluated once per step. evaluate() is const and thread-safe.
///
/// Per step: each cell's photocurrent is Iph(irradiance * cell_lit_fraction). Strings whose cells
/// all have the same lit fraction (the bulk: fully lit, fully dark or evenly dimmed in the Earth's
/// penumbra) share one curve per distinct fraction; other strings are reduced to their distinct
/// (bypass group, photocurrent) multiset and identical ones share a curve. Each distinct string's
/// V(I) is sampled exactly on a current grid clustered at its photocurrent knees, the panel's
/// I(V) = sum of string currents is formed on a 512-point voltage grid, the best grid point is the
/// global search (it sees every local maximum that bypass diodes create), and the exact curves
/// refine it within +-8 grid steps to 1e-6 of the voltage range: regula falsi on dP/dV where the
/// window holds one peak, golden section otherwise. Cost (bench/power_bench.cpp: power.lit,
/// power.shaded): ~0.1 ms for a fully lit 200 x 100 panel, ~11 ms with a slanted shadow edge across
/// 100 of its 1000 strings (one loaded core).
class PanelPowerModel {
 public:
  /// Fits the cell at the layout's temperature and scales it to the area of the panel's solar
  /// cells (its grid cells, or its solar_cells_u x solar_cells_v cells). Throws
  /// std::invalid_argument for a cell index outside the solar cells, a solar grid outside
  /// Limits::kMaxSolarCellsPerPanel or a failed fit.
  PanelPowerModel(const PanelElectrical& electrical, const Panel& panel);

  /// Power for per-cell lit fractions of the shadow grid (index j*M + i; they already include the
  /// Earth's sunlit fraction, as run_simulation delivers them; with a solar grid of its own each
  /// solar cell takes the area-weighted mean of those under it) under `irradiance_w_m2`: the irradiance on the
  /// panel's plane before any shadow, i.e. flux(sun distance) * cos(incidence). An empty
  /// `cell_lit_fraction` means every cell at `uniform_lit_fraction`.
  PanelPower evaluate(const std::vector<double>& cell_lit_fraction, double irradiance_w_m2,
                      double uniform_lit_fraction = 1.0, bool per_string = false) const;
  /// The same at a given bus voltage, whatever the layout's mode.
  PanelPower evaluate_at(const std::vector<double>& cell_lit_fraction, double irradiance_w_m2, double bus_voltage_v,
                         double uniform_lit_fraction = 1.0) const;
  /// evaluate() on a solver result: its cell fractions, or its lit fraction if it has none.
  PanelPower evaluate(const PanelIllumination& result, double irradiance_w_m2, bool per_string = false) const;
  /// The power if the panel's lit area were spread evenly over all cells (no mismatch).
  PanelPower evaluate_ideal(const PanelIllumination& result, double irradiance_w_m2) const;

  /// Refits the cell at temperature `t_c` (PanelElectrical::temperature_c), the layout kept: what a
  /// panel whose temperature moves from step to step needs, without copying its strings.
  void set_temperature(double t_c);

  const SingleDiodeCell& cell() const { return cell_; }
  const PanelElectrical& electrical() const { return electrical_; }
  /// The solar cells the strings count (the shadow grid's cells without a solar grid of its own).
  int cell_count() const { return cells_; }
  /// The solar grid under the shadow grid, if the layout has one.
  const std::optional<SolarCellGrid>& solar_grid() const { return solar_grid_; }

 private:
  PanelPower solve(const std::vector<double>& fractions, double irradiance_w_m2, double uniform, bool per_string,
                   std::optional<double> fixed_voltage) const;
  PanelElectrical electrical_;
  double cell_area_m2_ = 0;  // active area of one solar cell
  SingleDiodeCell cell_;
  int cells_ = 0;         // solar cells
  int shadow_cells_ = 0;  // the shadow grid's cells, the lit fractions evaluate() takes
  std::optional<SolarCellGrid> solar_grid_;
};

/// Convenience: builds the model and evaluates it once.
PanelPower panel_power(const PanelElectrical& electrical, const Panel& panel, const PanelIllumination& result,
                       double irradiance_w_m2);

/// The names of scenario files' `electrical.mode`.
inline constexpr auto kElectricalModeNames = enum_names<PanelElectrical::Mode>(
    {{PanelElectrical::Mode::mpp, "mpp"}, {PanelElectrical::Mode::fixed_voltage, "fixed_voltage"}});
std::string_view to_string(PanelElectrical::Mode mode);
std::ostream& operator<<(std::ostream& os, PanelElectrical::Mode mode);

std::ostream& operator<<(std::ostream& os, const SingleDiodeCell& cell);
std::ostream& operator<<(std::ostream& os, const OperatingPoint& op);
std::ostream& operator<<(std::ostream& os, const PanelPower& power);

}  // namespace umbra
