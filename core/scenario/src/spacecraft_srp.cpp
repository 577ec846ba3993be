#include "umbra/scenario/spacecraft_srp.hpp"

#include "umbra/model/error.hpp"
#include "umbra/raytrace/reflection_tracer.hpp"

namespace umbra {

bool traces_reflections(const SpacecraftConfig& config) {
  return config.spacecraft.srp && config.spacecraft.srp->bounces > 1;
}

struct SrpTracer::Impl {
  Vec3 center_of_mass = Vec3::Zero();
  ReflectionTracer tracer;
  Impl(const Scenario& scenario, const SpacecraftConfig& config)
      : center_of_mass(config.spacecraft.srp->center_of_mass_m), tracer(config.spacecraft, options(scenario, config)) {}
  static ReflectionOptions options(const Scenario& scenario, const SpacecraftConfig& config) {
    ReflectionOptions o;
    o.bounces = config.spacecraft.srp->bounces;
    o.samples_per_m2 = scenario.solver.face_samples_per_m2;
    return o;
  }
};

SrpTracer::SrpTracer(const Scenario& scenario, const SpacecraftConfig& config) {
  UMBRA_CHECK(traces_reflections(config));
  impl_ = std::make_unique<Impl>(scenario, config);
}

SrpTracer::~SrpTracer() = default;

void SrpTracer::trace(StepState& state, const Illumination& result) {
  impl_->tracer.trace(state.body, result, solar_flux_w_m2(state), impl_->center_of_mass, state.reflections.emplace());
}

void trace_step_reflections(const Scenario& scenario, const SpacecraftConfig& config, StepState& state,
                            const Illumination& result) {
  if (!traces_reflections(config) || result.faces.empty()) return;
  SrpTracer(scenario, config).trace(state, result);
}

std::optional<StepSrp> step_srp(const Scenario& scenario, const SpacecraftConfig& config,
                                const std::vector<Receiver>& receivers, const StepState& state,
                                const Illumination& result) {
  const std::optional<SrpConfig>& srp = config.spacecraft.srp;
  if (!srp) return std::nullopt;
  StepSrp out;
  out.pressure_pa = solar_flux_w_m2(state) / kSpeedOfLight_m_s;
  SrpAdditions additions;
  if (srp->bounces > 1) {
    if (!state.reflections) {
      throw InternalError("step_srp: srp.bounces > 1 needs the step's reflections (SrpTracer::trace after the solve)");
    }
    additions.reflections = &*state.reflections;
  }
  ThermalEmission emission;
  if (srp->reemission == Reemission::instant) {
    instant_reemission(receivers, result, state.body.sun_body, solar_flux_w_m2(state), additions.reflections,
                       emission);
    additions.emission = &emission;
  }
  spacecraft_srp(receivers, result, state.body.sun_body, out.pressure_pa, srp->center_of_mass_m, additions, out.body);
  out.inertial = !scenario.sun.fixed();
  // body = q * gcrf, so gcrf = q^-1 * body.
  const Eigen::Quaterniond to_gcrf = state.q_body_gcrf.conjugate();
  out.force_gcrf_N = to_gcrf * out.body.total.force_N;
  out.torque_gcrf_Nm = to_gcrf * out.body.total.torque_Nm;
  if (srp->mass_kg) out.acceleration_gcrf_m_s2 = out.force_gcrf_N / *srp->mass_kg;
  if (!state.body.earth.empty()) {
    std::vector<Panel> posed = config.spacecraft.panels;
    if (!state.body.panel_poses.empty()) {
      for (size_t k = 0; k < posed.size(); ++k) posed[k] = posed[k].transformed(state.body.panel_poses[k]);
    }
    earth_radiation_pressure(receivers, posed, result, state.body.earth, srp->center_of_mass_m, out.erp);
    out.erp_force_gcrf_N = to_gcrf * out.erp.total.force_N;
    out.erp_torque_gcrf_Nm = to_gcrf * out.erp.total.torque_Nm;
  }
  return out;
}

}  // namespace umbra
