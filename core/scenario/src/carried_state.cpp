#include "internal/carried_state.hpp"

#include "umbra/model/receiver.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace umbra {

CarriedState initial_carried_state(const SpacecraftConfig& sc) {
  CarriedState c;
  c.temperature_c.resize(sc.spacecraft.panels.size());
  for (size_t i = 0; i < sc.spacecraft.panels.size(); ++i) {
    if (const ThinPlateThermal* t = sc.thermal_of(i)) c.temperature_c[i] = t->initial_temperature_k - kZeroCelsius_K;
  }
  if (sc.power_system) c.soc = sc.power_system->battery.initial_soc;
  return c;
}

namespace internal {

namespace {

double sun_on_side(double flux, double incidence_rad, double lit_fraction) {
  const double c = std::cos(incidence_rad);
  return c > 0 && std::isfinite(lit_fraction) ? flux * c * lit_fraction : 0.0;
}

bool fits_at(const CellDatasheet& cell, double t_c) {
  try {
    (void)fit_single_diode(cell.at_temperature(t_c));
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

}  // namespace

CellLight cell_light(const PanelIllumination& p, double plane_w_m2, PanelIllumination& scratch) {
  const double albedo = p.earth_front.solar_w_m2;
  if (!(albedo > 0)) return {&p, plane_w_m2};
  const double plane = plane_w_m2 > 0 ? plane_w_m2 : 0.0;
  const double total = plane + albedo;
  scratch = p;
  for (double& f : scratch.cell_lit_fraction) f = (plane * f + albedo) / total;
  scratch.lit_fraction = (plane * p.lit_fraction + albedo) / total;
  return {&scratch, total};
}

std::pair<double, double> fit_temperature_range_c(const CellDatasheet& cell, double limit_c, double tolerance_c) {
  const double ref = cell.temperature_c;
  // Bisection on each side: the fit exists at the reference, and along the linear slopes it
  // is lost once (the fill factor rises past the diode's limit going cold, Vmp reaches 0 going hot).
  const auto edge = [&](double far) {
    if (fits_at(cell, far)) return far;
    double in = ref, out = far;
    while (std::abs(out - in) > tolerance_c) {
      const double mid = 0.5 * (in + out);
      (fits_at(cell, mid) ? in : out) = mid;
    }
    return in;
  };
  return {edge(std::max(ref - limit_c, -kZeroCelsius_K)), edge(ref + limit_c)};
}

PlateHeatInput plate_heat_input(const StepState& state, const Illumination& result, size_t panel, int front_receiver,
                                int back_receiver) {
  const PanelIllumination& p = result.panels[panel];
  const double flux = solar_flux_w_m2(state);
  PlateHeatInput in;
  const auto face = [&](int r) -> const FaceIllumination* {
    return r >= 0 && static_cast<size_t>(r) < result.faces.size() ? &result.faces[static_cast<size_t>(r)] : nullptr;
  };
  if (const FaceIllumination* f = face(front_receiver)) {
    in.front.solar_w_m2 = sun_on_side(flux, f->incidence_rad, f->lit_fraction);
  } else {
    in.front.solar_w_m2 = sun_on_side(flux, p.incidence_rad, p.lit_fraction);
  }
  if (const FaceIllumination* b = face(back_receiver)) {
    in.back.solar_w_m2 = sun_on_side(flux, b->incidence_rad, b->lit_fraction);
  } else {
    in.back.solar_w_m2 = sun_on_side(flux, std::acos(-1.0) - p.incidence_rad, result.sunlit_fraction);
  }
  in.front += p.earth_front;
  in.back += p.earth_back;
  return in;
}

StateCarrier::StateCarrier(const Scenario& scenario, const SpacecraftConfig& sc, bool power, CarriedState start)
    : scenario_(&scenario), sc_(&sc), power_(power), carried_(std::move(start)) {
  const size_t n = sc.spacecraft.panels.size();
  carried_.temperature_c.resize(n);
  front_receiver_.assign(n, -1);
  back_receiver_.assign(n, -1);
  fit_range_c_.assign(n, {0.0, 0.0});
  models_.resize(n);
  bool thermal = false;
  for (size_t i = 0; i < n; ++i) {
    if (!sc.thermal_of(i)) continue;
    thermal = true;
    if (const PanelElectrical* el = sc.electrical_of(i); el && power_) {
      fit_range_c_[i] = fit_temperature_range_c(el->cell);
      models_[i] = std::make_unique<PanelPowerModel>(*el, sc.spacecraft.panels[i]);
    }
  }
  if (!thermal) return;
  const std::vector<Receiver> receivers = make_receivers(sc.spacecraft);
  for (size_t r = 0; r < receivers.size(); ++r) {
    const Receiver& rc = receivers[r];
    if (rc.index < 0 || static_cast<size_t>(rc.index) >= n) continue;
    if (rc.kind == ReceiverKind::panel_front) front_receiver_[static_cast<size_t>(rc.index)] = static_cast<int>(r);
    if (rc.kind == ReceiverKind::panel_back) back_receiver_[static_cast<size_t>(rc.index)] = static_cast<int>(r);
  }
}

void StateCarrier::advance(StepState& state, const Illumination& result) {
  const double dt = scenario_->step_s;
  const auto& panels = sc_->spacecraft.panels;
  state.temperature_c.assign(panels.size(), std::nullopt);
  state.power.resize(panels.size());
  state.power_ideal.resize(panels.size());
  const double flux = solar_flux_w_m2(state);
  for (size_t i = 0; i < panels.size() && i < result.panels.size(); ++i) {
    const ThinPlateThermal* plate = sc_->thermal_of(i);
    if (!plate) continue;
    const double t_start = carried_.temperature_c[i] ? *carried_.temperature_c[i] + kZeroCelsius_K
                                                     : plate->initial_temperature_k;
    const PanelElectrical* el = sc_->electrical_of(i);
    double electrical_w = 0;
    if (el && power_) {
      const PanelIllumination& lit = result.panels[i];
      PanelIllumination scratch;
      const CellLight light = cell_light(lit, flux * std::max(0.0, std::cos(lit.incidence_rad)), scratch);
      if (!light.dark()) {
        // The cell fitted at the plate's temperature: the datasheet's temperature slopes move it.
        PanelPowerModel& model = *models_[i];
        const double t_c = std::clamp(t_start - kZeroCelsius_K, fit_range_c_[i].first, fit_range_c_[i].second);
        if (t_c != model.electrical().temperature_c) model.set_temperature(t_c);
        state.power[i] = model.evaluate(*light.result, light.irradiance_w_m2, false);
        state.power_ideal[i] = model.evaluate_ideal(*light.result, light.irradiance_w_m2);
      } else {
        state.power[i] = PanelPower{};  // dark: no photocurrent, nothing delivered
        state.power_ideal[i] = PanelPower{};
      }
      electrical_w = state.power[i]->power_w;
    }
    PlateHeatInput in = plate_heat_input(state, result, i, front_receiver_[i], back_receiver_[i]);
    in.electrical_w_m2 = electrical_w / panels[i].area_m2();
    const double t_end_c = step_plate_temperature(*plate, t_start, in, dt) - kZeroCelsius_K;
    state.temperature_c[i] = t_end_c;
    carried_.temperature_c[i] = t_end_c;
  }
  if (sc_->power_system) {
    double array_w = 0;
    for (const auto& p : state.power) array_w += p ? p->power_w : 0.0;
    const double soc = carried_.soc.value_or(sc_->power_system->battery.initial_soc);
    state.power_budget = step_power_budget(*sc_->power_system, soc, array_w, state.t_s, dt);
    carried_.soc = state.power_budget->soc_end;
  }
}

}  // namespace internal

}  // namespace umbra
