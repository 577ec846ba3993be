#pragma once
// One step's solar radiation pressure on a spacecraft with an `srp` block, from the solver's exact
// (projection) or sampled (rays) lit areas and centroids of every receiver (model/srp.hpp): in the
// body frame, in GCRF, and as an acceleration with a mass. Every front end reads it from here.

#include "umbra/model/srp.hpp"
#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/simulation.hpp"

#include <optional>
#include <vector>

namespace umbra {

struct StepSrp {
  SpacecraftSrp body;  ///< per receiver and total, body frame
  Vec3 force_gcrf_N = Vec3::Zero();
  Vec3 torque_gcrf_Nm = Vec3::Zero();
  std::optional<Vec3> acceleration_gcrf_m_s2;  ///< with srp.mass_kg
  double pressure_pa = 0;                      ///< flux / c at the spacecraft
  bool inertial = true;  ///< false for a fixed Sun (no inertial frame: the GCRF fields mean nothing)
};

/// The SRP of `config`'s spacecraft at `state`, or none when it has no `srp` block. `result` must be
/// solved with SolveOptions::faces against `receivers` (make_receivers of the same spacecraft).
std::optional<StepSrp> step_srp(const Scenario& scenario, const SpacecraftConfig& config,
                                const std::vector<Receiver>& receivers, const StepState& state,
                                const Illumination& result);

}  // namespace umbra
