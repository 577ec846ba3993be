#pragma once
// One step's solar radiation pressure on a spacecraft with an `srp` block, from the solver's exact
// (projection) or sampled (rays) lit areas and centroids of every receiver (model/srp.hpp): in the
// body frame, in GCRF, and as an acceleration with a mass. Every front end reads it from here.
// With srp.bounces > 1 the light reflected between surfaces is traced after the solve (SrpTracer,
// on the thread that solved, into StepState::reflections); with srp.reemission the absorbed power's
// thermal recoil is added.

#include "umbra/model/earth_radiation_pressure.hpp"
#include "umbra/model/srp.hpp"
#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/simulation.hpp"

#include <memory>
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
  /// Earth radiation pressure (model/earth_radiation_pressure.hpp) when the step has an Earth
  /// source (BodyFrameState::earth), else zero: a part of its own, not in `body`'s total nor in
  /// force_gcrf_N, so that the Sun's SRP reads as before; a caller wanting the whole adds the two.
  EarthRadiationPressure erp;
  Vec3 erp_force_gcrf_N = Vec3::Zero();
  Vec3 erp_torque_gcrf_Nm = Vec3::Zero();
};

/// Whether the spacecraft's SRP follows reflected light (an `srp` block with bounces > 1).
bool traces_reflections(const SpacecraftConfig& config);

/// The reflection tracer of one spacecraft that traces_reflections(): an Embree scene of it (built
/// once, here) through which bounces 2..N are followed (umbra::raytrace's ReflectionTracer, with
/// srp.bounces and the receivers sampled at solver.face_samples_per_m2). Not thread-safe: one per
/// thread, like a solver.
class SrpTracer {
 public:
  SrpTracer(const Scenario& scenario, const SpacecraftConfig& config);
  ~SrpTracer();
  SrpTracer(const SrpTracer&) = delete;
  SrpTracer& operator=(const SrpTracer&) = delete;
  /// The step's reflections into state.reflections, from `result` (solved with faces) at the
  /// step's flux, torques about srp.center_of_mass_m.
  void trace(StepState& state, const Illumination& result);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// What every caller that solves a step itself and wants its SRP does after the solve: traces the
/// reflections when the spacecraft traces_reflections() (a tracer made for this one step), else
/// nothing. solve_instant and InstantSolver call it; StepRunner keeps a tracer per thread instead.
void trace_step_reflections(const Scenario& scenario, const SpacecraftConfig& config, StepState& state,
                            const Illumination& result);

/// The SRP of `config`'s spacecraft at `state`, or none when it has no `srp` block. `result` must be
/// solved with SolveOptions::faces against `receivers` (make_receivers of the same spacecraft), and
/// with srp.bounces > 1 `state` must carry the step's reflections (InternalError otherwise).
std::optional<StepSrp> step_srp(const Scenario& scenario, const SpacecraftConfig& config,
                                const std::vector<Receiver>& receivers, const StepState& state,
                                const Illumination& result);

}  // namespace umbra
