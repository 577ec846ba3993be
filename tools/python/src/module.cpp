// _umbra: the compiled half of the Python module `umbra`. It wraps the run API of umbra::scenario
// (scenario.hpp, run.hpp, simulation.hpp) and re-implements none of it; the pure-Python package
// (tools/python/umbra/__init__.py) adds the argument conventions (datetimes, progress bars) and
// reads the run's files into pandas.
//
// Rules kept throughout (each binding file says how):
//   - the GIL is released around every parse, solve and run, so Python threads solve in parallel;
//   - a long run checks for Ctrl-C (PyErr_CheckSignals, with the GIL taken back briefly) after
//     every batch of steps and cancels the run through RunOptions::cancel (run.cpp);
//   - per-cell results are handed out as read-only numpy views on the solver's buffer, kept alive
//     by a capsule that owns a reference to the solved instant (panel.cpp);
//   - umbra::InputError becomes umbra.InputError (a ValueError) carrying the key path (errors.cpp);
//   - a library value crosses into Python by one conversion per type (convert.hpp).

#include "bindings.hpp"
#include "umbra/version.hpp"

#include <pybind11/pybind11.h>

PYBIND11_MODULE(_umbra, m) {
  using namespace umbra::python;

  m.doc() =
      "The compiled core of the umbra module; use `import umbra` (its classes and functions are documented there).";
  m.attr("__version__") = UMBRA_VERSION;  // umbra/version.hpp: project(umbra VERSION) in CMakeLists.txt
  bind_errors(m);
  ScenarioClass core = bind_scenario(m);
  bind_panel(m);
  bind_snapshot(m, core);
  bind_compare(m, core);
  bind_run(core);
  bind_steps(m, core);
  bind_srp_table(core);
}
