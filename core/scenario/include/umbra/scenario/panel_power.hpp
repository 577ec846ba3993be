#pragma once
// The electrical side of a solved step: each panel's irradiance and, for the panels with an
// electrical layout, its power. One home for the run (StepRunner) and the snapshot (solve_instant,
// InstantSolver), so that a snapshot at a step gives the run's numbers for it.
//
// A panel with a "thermal" key works at its plate's temperature. A run carries that temperature
// from step to step (carried_state.cpp). A snapshot is one instant with no history, so it takes
// the plate's equilibrium temperature under that instant's light: the temperature at which the
// plate radiates away what it absorbs less the electrical power its cells deliver at that
// temperature (solved by fixed-point iteration). That is where a plate held under this light
// settles within a few of its time constants (minutes for a thin panel). The initial_c of the
// thermal block is the state before a run's first step and says nothing about a later instant.

#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/simulation.hpp"

#include <memory>
#include <string_view>
#include <vector>

namespace umbra {

/// The Sun's irradiance on a panel's plane, with the Earth's eclipse and before the spacecraft's
/// own shadows: flux x max(0, cos incidence) x sunlit fraction [W/m^2] (timeseries.csv's
/// irradiance_w_m2).
double panel_irradiance_w_m2(const StepState& state, const PanelIllumination& panel);

/// The electrical models of one spacecraft's panels (the cell fit and the strings), built once;
/// read-only afterwards, so threads can share one. Panels with a "thermal" key get none here: their
/// model depends on the temperature (the run's carried state, or evaluate_instant_power).
class SpacecraftPower {
 public:
  SpacecraftPower() = default;  ///< no models: evaluate() leaves every panel without power
  explicit SpacecraftPower(const SpacecraftConfig& sc);

  /// Fills state.power and state.power_ideal, one entry per panel of `result`: a value for the
  /// panels with a model, none for the others. `per_string` adds each string's operating point.
  void evaluate(StepState& state, const Illumination& result, bool per_string) const;

 private:
  std::vector<std::unique_ptr<const PanelPowerModel>> models_;
};

/// How a snapshot's panel temperature was chosen (the output names it): see the header comment.
inline constexpr std::string_view kInstantTemperatureBasis = "equilibrium";

/// The power of one instant with no run before it (a snapshot): every panel with an electrical
/// layout into state.power / power_ideal, and each panel with a "thermal" key's equilibrium
/// temperature into state.temperature_c, at which its power is evaluated. `result` must be the
/// state's solve (with its panels' cells where a panel has a layout, for the exact mismatch).
void evaluate_instant_power(const SpacecraftConfig& sc, StepState& state, const Illumination& result);

}  // namespace umbra
