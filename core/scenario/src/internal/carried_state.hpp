#pragma once
// The state a run carries from step to step of one spacecraft (simulation.hpp, CarriedState):
// each thermal panel's temperature and the battery's state of charge. The solves run in parallel
// batches; this runs where the steps are handed to the sink, one at a time in step order, so the
// state after step k is built from the state after step k - 1 and step k's results alone.
//
// Order within a step: a thermal panel's electrical power is evaluated at its temperature at the
// start of the step (the carried value), then the plate's energy balance is integrated over the
// step with that power taken out (step_plate_temperature: exact for inputs held over the step),
// then the battery over the step with the array's power (step_power_budget). Using the start
// temperature keeps the step explicit; the thin plate's time constant (minutes) is what limits
// the error, not the integration, and a shorter step_s shrinks it.
//
// The cell's datasheet moves with temperature along its linear slopes (CellDatasheet::
// at_temperature), which hold over a finite range only: far from the reference temperature the
// figures admit no single-diode fit (for the default cell below about -70 C, where Imp nears Isc).
// The electrical model therefore takes the temperature clamped into the range where the fit exists
// (found once per panel, to 0.01 K); a panel in the dark produces nothing and is not fitted.

#include "umbra/scenario/simulation.hpp"

#include <memory>
#include <utility>
#include <vector>

namespace umbra::internal {

class StateCarrier {
 public:
  /// `power`: evaluate the thermal panels' electrical power (RunOptions::power).
  StateCarrier(const Scenario& scenario, const SpacecraftConfig& sc, bool power, CarriedState start);

  /// Step `state` (solved into `result`): fills its thermal panels' power and temperature and its
  /// power budget, and moves the carried state past it.
  void advance(StepState& state, const Illumination& result);
  const CarriedState& state() const { return carried_; }

 private:
  const Scenario* scenario_;
  const SpacecraftConfig* sc_;
  bool power_;
  CarriedState carried_;
  /// Per panel: the receiver indices of its front and back (make_receivers order), for the Sun on
  /// each side with the spacecraft's shadows; -1 when the run did not solve faces.
  std::vector<int> front_receiver_;
  std::vector<int> back_receiver_;
  /// Per thermal panel with cells: the range of cell temperatures [C] that admit a fit.
  std::vector<std::pair<double, double>> fit_range_c_;
  /// Per thermal panel with cells: its electrical model, refitted at each step's temperature
  /// (PanelPowerModel::set_temperature), the strings built once.
  std::vector<std::unique_ptr<PanelPowerModel>> models_;
};

/// The solar-band light on a panel's cells as PanelPowerModel takes it: the Sun's plane irradiance
/// `plane_w_m2` on each cell's lit fraction plus the Earth's albedo on the front (earth_front's
/// solar band: its mean over the front, the spacecraft's shadows included), spread evenly over the
/// cells, since the Earth's light varies slowly across a panel. The albedo drives the cells'
/// current like sunlight (its spectrum is close to the Sun's); the infrared generates nothing.
/// Without albedo `p` itself and `plane_w_m2`; with it, the cells' combined fractions of
/// plane + albedo, written into `scratch`.
struct CellLight {
  const PanelIllumination* result = nullptr;
  double irradiance_w_m2 = 0;
  bool dark() const { return !(irradiance_w_m2 > 0) || !(result->lit_fraction > 0); }
};
CellLight cell_light(const PanelIllumination& p, double plane_w_m2, PanelIllumination& scratch);

/// The temperatures [C] within `limit_c` of the datasheet's reference at which `cell` still admits
/// a single-diode fit (the reference temperature must), to `tolerance_c`.
std::pair<double, double> fit_temperature_range_c(const CellDatasheet& cell, double limit_c = 400.0,
                                                  double tolerance_c = 0.01);

/// Irradiance on each side of panel `panel` for its plate's energy balance [W/m^2 per band]: the
/// Sun (flux x cos(incidence) x lit fraction of the side, the shadows and the Earth's penumbra
/// included) plus the Earth's light (earth_front / earth_back). Without faces in `result` the back
/// side's Sun is taken unshadowed.
PlateHeatInput plate_heat_input(const StepState& state, const Illumination& result, size_t panel, int front_receiver,
                                int back_receiver);

}  // namespace umbra::internal
