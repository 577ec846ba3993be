#pragma once
// The one place that knows every ShadowSolver implementation; callers pick one by method name.

#include "umbra/model/illumination.hpp"
#include "umbra/scenario/scenario.hpp"

#include <memory>
#include <string_view>

namespace umbra {

/// Method names accepted by make_solver(), in the order the CLI lists them.
inline constexpr std::string_view kSolverMethods[] = {"raytrace", "projection"};

/// Builds the solver `method` for one spacecraft of the scenario (acceleration data built here,
/// once), with the scenario's solver settings. Throws std::invalid_argument for an unknown method.
std::unique_ptr<ShadowSolver> make_solver(std::string_view method, const Scenario& scenario, const Spacecraft& spacecraft);

}  // namespace umbra
