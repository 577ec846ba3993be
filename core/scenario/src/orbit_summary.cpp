#include "umbra/scenario/orbit_summary.hpp"

#include "umbra/flight/orbit.hpp"
#include "umbra/flight/sun.hpp"
#include "umbra/scenario/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace umbra {

std::optional<OrbitSummary> orbit_summary(const Scenario& scenario, size_t index) {
  if (scenario.sun.fixed() || !scenario.epoch) return std::nullopt;
  const SpacecraftConfig& config = scenario.spacecraft.at(index);
  OrbitSummary out;
  const Epoch epoch = *scenario.epoch;
  try {
    const KeplerianElements el = state_to_elements(config.propagator->state_gcrf(epoch));
    out.period_s = 2.0 * std::numbers::pi * std::sqrt(el.a_m * el.a_m * el.a_m / kEarthMu_m3s2);
    out.perigee_altitude_m = el.a_m * (1.0 - el.e) - kEarthEquatorialRadius_m;
    out.apogee_altitude_m = el.a_m * (1.0 + el.e) - kEarthEquatorialRadius_m;
    out.inclination_rad = el.i_rad;
    out.ltan_h = local_time_of_node(el.raan_rad, epoch);
  } catch (const std::invalid_argument&) {
    out.elliptic = false;
  }

  const SpacecraftTimeline timeline(scenario, index);
  const long long steps = timeline.step_count();
  const long long stride = (steps + kMaxSummarySamples - 1) / kMaxSummarySamples;
  long long shadowed = 0, dark = 0;
  out.min_beta_rad = std::numbers::pi;
  out.max_beta_rad = -std::numbers::pi;
  for (long long k = 0; k < steps; k += stride) {
    const StepState st = timeline.state(k, {});
    shadowed += st.body.sunlit_fraction < 1.0 ? 1 : 0;
    dark += st.body.sunlit_fraction <= 0.0 ? 1 : 0;
    const double beta = beta_angle(st.sc_gcrf.r_m, st.sc_gcrf.v_mps, st.sun_gcrf);
    out.min_beta_rad = std::min(out.min_beta_rad, beta);
    out.max_beta_rad = std::max(out.max_beta_rad, beta);
    ++out.steps_sampled;
  }
  out.eclipse_fraction = static_cast<double>(shadowed) / static_cast<double>(out.steps_sampled);
  out.umbra_fraction = static_cast<double>(dark) / static_cast<double>(out.steps_sampled);
  return out;
}

}  // namespace umbra
