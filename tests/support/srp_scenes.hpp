#pragma once
// The SRP scenes and the instant SRP the SRP tests and bench/srp_bench.cpp share, so that "the
// optical default spacecraft" and "the SRP of the snapshot" are one definition.

#include "umbra/model/srp.hpp"
#include "umbra/scenario/run.hpp"
#include "umbra/scenario/spacecraft_srp.hpp"

namespace umbra::test {

/// The default small satellite (its Sun-tracking wings steer for every Sun direction, so every
/// direction is a new pose) with optical properties on every surface and an SRP block of
/// `bounces` bounces about the default centre of mass.
inline Scenario optical_default_scenario(int bounces) {
  Scenario s = default_scenario();
  Spacecraft& craft = s.spacecraft[0].spacecraft;
  for (BodyPart& part : craft.parts) part.optical = OpticalProperties{0.1, 0.25};
  for (Panel& p : craft.panels) {
    p.optical = OpticalProperties{0.05, 0.1};
    p.optical_back = OpticalProperties{0.1, 0.4};
  }
  SrpConfig srp;
  srp.bounces = bounces;
  craft.srp = srp;
  return s;
}

/// What `umbra snapshot --faces` computes at the scenario's start with `method`: solve_instant
/// and step_srp of the first spacecraft.
inline StepSrp snapshot_srp(const Scenario& s, SolverMethod method) {
  InstantRequest request;
  request.method = method;
  request.cells = false;
  request.faces = true;
  const Instant instant = solve_instant(s, request);
  return *step_srp(s, s.spacecraft[0], make_receivers(s.spacecraft[0].spacecraft), instant.state, instant.illumination);
}

}  // namespace umbra::test
