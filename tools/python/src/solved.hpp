#pragma once
// One solved instant of one spacecraft, as Python holds it: a Snapshot (Scenario.snapshot) or one
// item of Scenario.steps(). The library's own result (StepState, Illumination) is kept whole;
// the Panel objects are views into it that keep it alive.

#include "scenario_core.hpp"

#include "umbra/model/illumination.hpp"
#include "umbra/scenario/simulation.hpp"

#include <memory>
#include <string>

namespace umbra::python {

struct Solved {
  std::shared_ptr<const Scenario> scenario;  ///< what solved it (the faces' receivers and SRP model)
  StepState state;
  Illumination illumination;
  SolverMethod method = SolverMethod::raytrace;
  size_t spacecraft = 0;
  std::string spacecraft_name;
  std::string scenario_name;
  bool fixed_sun = false;
};

/// Panel `index` of a solved instant (umbra.Panel).
struct PanelView {
  std::shared_ptr<const Solved> owner;
  size_t index = 0;
  const PanelIllumination& p() const { return owner->illumination.panels[index]; }
};

/// An unsolved instant of spacecraft `spacecraft` of the scenario, named, to be solved by `method`.
std::shared_ptr<Solved> solved_from(const ScenarioCore& core, size_t spacecraft, SolverMethod method);

}  // namespace umbra::python
