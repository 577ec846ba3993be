#pragma once
// The bindings of the module _umbra, one function per area, each in a file of its own; the
// module (module.cpp) calls them in this order. Each area adds its method to ScenarioCore after
// registering the classes it returns, so their signatures name the Python classes.

#include "scenario_core.hpp"

#include <pybind11/pybind11.h>

namespace umbra::python {

/// umbra.InputError / OutputError / InternalError and the translation of the library's errors.
void bind_errors(pybind11::module_& m);
/// ScenarioCore: construction (default, file, text, Python objects) and what a scenario says.
ScenarioClass bind_scenario(pybind11::module_& m);
/// Panel: one panel of a solved instant, its cells as a numpy view.
void bind_panel(pybind11::module_& m);
/// Snapshot and ScenarioCore.snapshot: one solved instant.
void bind_snapshot(pybind11::module_& m, ScenarioClass& core);
/// PanelComparison, Comparison and ScenarioCore.compare: both algorithms at one instant.
void bind_compare(pybind11::module_& m, ScenarioClass& core);
/// ScenarioCore.run_to_dir: a whole run into files, with progress and Ctrl-C (its result is a
/// dict, run_result_to_dict: no class of its own).
void bind_run(ScenarioClass& core);
/// StepIterator and ScenarioCore.steps: the steps of a run as a stream.
void bind_steps(pybind11::module_& m, ScenarioClass& core);
/// ScenarioCore.srp_table_csv: the SRP attitude table, as the text of srp_table.csv.
void bind_srp_table(ScenarioClass& core);

}  // namespace umbra::python
