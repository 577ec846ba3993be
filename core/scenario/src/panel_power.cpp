#include "umbra/scenario/panel_power.hpp"

#include "internal/carried_state.hpp"
#include "umbra/model/receiver.hpp"

#include <algorithm>
#include <cmath>

namespace umbra {

double panel_irradiance_w_m2(const StepState& state, const PanelIllumination& panel) {
  const double cos_incidence = std::max(0.0, std::cos(panel.incidence_rad));
  return solar_flux_w_m2(state) * cos_incidence * state.body.sunlit_fraction;
}

namespace {

// The plane irradiance a panel's model takes: flux x cos(incidence), before any shadow (the cells'
// lit fractions already carry the Earth's sunlit fraction).
double plane_irradiance_w_m2(const StepState& state, const PanelIllumination& p) {
  return solar_flux_w_m2(state) * std::max(0.0, std::cos(p.incidence_rad));
}

// The receiver indices (make_receivers order) of each panel's front and back; -1 where none.
void panel_receivers(const Spacecraft& spacecraft, std::vector<int>& front, std::vector<int>& back) {
  const size_t n = spacecraft.panels.size();
  front.assign(n, -1);
  back.assign(n, -1);
  const std::vector<Receiver> receivers = make_receivers(spacecraft);
  for (size_t r = 0; r < receivers.size(); ++r) {
    const Receiver& rc = receivers[r];
    if (rc.index < 0 || static_cast<size_t>(rc.index) >= n) continue;
    if (rc.kind == ReceiverKind::panel_front) front[static_cast<size_t>(rc.index)] = static_cast<int>(r);
    if (rc.kind == ReceiverKind::panel_back) back[static_cast<size_t>(rc.index)] = static_cast<int>(r);
  }
}

// At most this many rounds of the equilibrium's fixed point, which stops once the temperature moves
// less than kEquilibriumTolerance_K: the cells take out a few tens of percent of the absorbed heat
// and their power moves by well under 1 %/K, so each round shrinks the change by a factor of ~100.
constexpr int kEquilibriumRounds = 50;
constexpr double kEquilibriumTolerance_K = 1e-6;

}  // namespace

SpacecraftPower::SpacecraftPower(const SpacecraftConfig& sc) {
  for (size_t i = 0; i < sc.spacecraft.panels.size(); ++i) {
    const PanelElectrical* e = sc.electrical_of(i);
    models_.push_back(e && !sc.thermal_of(i) ? std::make_unique<const PanelPowerModel>(*e, sc.spacecraft.panels[i])
                                             : nullptr);
  }
}

void SpacecraftPower::evaluate(StepState& state, const Illumination& result, bool per_string) const {
  state.power.assign(result.panels.size(), std::nullopt);
  state.power_ideal.assign(result.panels.size(), std::nullopt);
  for (size_t i = 0; i < result.panels.size() && i < models_.size(); ++i) {
    const PanelPowerModel* model = models_[i].get();
    if (!model) continue;
    const PanelIllumination& p = result.panels[i];
    PanelIllumination scratch;
    const internal::CellLight light = internal::cell_light(p, plane_irradiance_w_m2(state, p), scratch);
    state.power[i] = model->evaluate(*light.result, light.irradiance_w_m2, per_string);
    state.power_ideal[i] = model->evaluate_ideal(*light.result, light.irradiance_w_m2);
  }
}

void evaluate_instant_power(const SpacecraftConfig& sc, StepState& state, const Illumination& result) {
  SpacecraftPower(sc).evaluate(state, result, false);
  const auto& panels = sc.spacecraft.panels;
  state.temperature_c.assign(panels.size(), std::nullopt);
  std::vector<int> front, back;
  for (size_t i = 0; i < panels.size() && i < result.panels.size(); ++i) {
    const ThinPlateThermal* plate = sc.thermal_of(i);
    if (!plate) continue;
    if (front.empty()) panel_receivers(sc.spacecraft, front, back);
    PlateHeatInput in = internal::plate_heat_input(state, result, i, front[i], back[i]);
    const PanelElectrical* el = sc.electrical_of(i);
    const PanelIllumination& lit = result.panels[i];
    PanelIllumination scratch;
    const internal::CellLight light = internal::cell_light(lit, plane_irradiance_w_m2(state, lit), scratch);
    double t_k = equilibrium_temperature_k(*plate, in);
    if (el && light.dark()) {
      state.power[i] = PanelPower{};  // dark: no photocurrent, nothing delivered (as in a run)
      state.power_ideal[i] = PanelPower{};
    } else if (el) {
      // The cell fitted at the plate's temperature (clamped into the range where the fit exists, as
      // a run does), its power taken out of the plate's balance, until the temperature settles.
      const std::pair<double, double> range = internal::fit_temperature_range_c(el->cell);
      // One model, refitted in place each round (PanelPowerModel::set_temperature), as a run's
      // carried state does.
      PanelPowerModel model(*el, panels[i]);
      for (int round = 0; round < kEquilibriumRounds; ++round) {
        model.set_temperature(std::clamp(t_k - kZeroCelsius_K, range.first, range.second));
        state.power[i] = model.evaluate(*light.result, light.irradiance_w_m2, false);
        state.power_ideal[i] = model.evaluate_ideal(*light.result, light.irradiance_w_m2);
        in.electrical_w_m2 = state.power[i]->power_w / panels[i].area_m2();
        const double next_k = equilibrium_temperature_k(*plate, in);
        if (std::abs(next_k - t_k) < kEquilibriumTolerance_K || round + 1 == kEquilibriumRounds) break;
        t_k = next_k;  // the temperature reported is the one the power was evaluated at
      }
    }
    state.temperature_c[i] = t_k - kZeroCelsius_K;
  }
}

}  // namespace umbra
