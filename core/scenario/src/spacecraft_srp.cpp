#include "umbra/scenario/spacecraft_srp.hpp"

namespace umbra {

std::optional<StepSrp> step_srp(const Scenario& scenario, const SpacecraftConfig& config,
                                const std::vector<Receiver>& receivers, const StepState& state,
                                const Illumination& result) {
  const std::optional<SrpConfig>& srp = config.spacecraft.srp;
  if (!srp) return std::nullopt;
  StepSrp out;
  out.pressure_pa = solar_flux_w_m2(state) / kSpeedOfLight_m_s;
  spacecraft_srp(receivers, result, state.body.sun_body, out.pressure_pa, srp->center_of_mass_m, out.body);
  out.inertial = !scenario.sun.fixed();
  // body = q * gcrf, so gcrf = q^-1 * body.
  const Eigen::Quaterniond to_gcrf = state.q_body_gcrf.conjugate();
  out.force_gcrf_N = to_gcrf * out.body.total.force_N;
  out.torque_gcrf_Nm = to_gcrf * out.body.total.torque_Nm;
  if (srp->mass_kg) out.acceleration_gcrf_m_s2 = out.force_gcrf_N / *srp->mass_kg;
  return out;
}

}  // namespace umbra
