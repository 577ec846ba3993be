#pragma once
// The one place that knows every ShadowSolver implementation; callers pick one by SolverMethod.

#include "umbra/model/illumination.hpp"
#include "umbra/scenario/scenario.hpp"

#include <memory>

namespace umbra {

/// Builds the solver `method` for one spacecraft of the scenario (acceleration data built here,
/// once), with the scenario's solver settings (samples per cell, adaptive tracing, the solar disk).
std::unique_ptr<ShadowSolver> make_solver(SolverMethod method, const Scenario& scenario, const Spacecraft& spacecraft);

}  // namespace umbra
