#pragma once
// Conversions between Python values and the library's, one per type, used by every binding that
// hands one over, so a value crosses the boundary one way only.
//
// Python -> library: a scenario built in Python, a dict (as json.load would return it) whose
// leaves may also be numpy arrays and scalars, read straight from their buffers. No Python-level
// round trip (no .tolist(), no json.dumps); the library's parser takes text, so the document is
// serialised once here and parsed by parse_scenario like any scenario file.
//
// Library -> Python: vectors, instants and the library's result structs that have no class of
// their own in the module (those that have one, Snapshot, Panel, Comparison, are bound onto the
// library's struct itself, with no copy).

#include "umbra/flight/time.hpp"
#include "umbra/model/geometry.hpp"
#include "umbra/model/illumination.hpp"
#include "umbra/model/spacecraft.hpp"
#include "umbra/scenario/run.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

#include <string>

namespace umbra::python {

/// `value` as JSON: dict (str keys) -> object; list / tuple -> array; str, int, float, bool, None;
/// os.PathLike -> its path string; numpy arrays (bool, integer or floating dtype, any shape) ->
/// nested arrays; numpy scalars -> numbers. Throws InputError(source, key path, ...) for anything
/// else, for non-finite floats and for integers beyond 64 bits.
nlohmann::json to_json(pybind11::handle value, const std::string& source);

/// A step's result without its per-cell lit fractions: what Scenario.steps(cells=False) keeps of
/// the cells the run solved for the power model (a batch of 1000 x 1000 panels would hold 8 MB
/// per panel and step, and copying them only to drop them costs 30 % of the CPU time of a run of
/// 500 x 500 cells by projection).
Illumination without_cells(const Illumination& result);

/// A numpy float64 array of 3.
pybind11::array_t<double> to_numpy(const Vec3& v);

/// An aware datetime.datetime in UTC, to the microsecond. Python has no leap second: 23:59:60.x
/// is given as 23:59:59.999999.
pybind11::object to_datetime(const Epoch& t);

/// A panel's geometry (Scenario.panels()): {name, area_m2, length_m, width_m, cells_u, cells_v}.
pybind11::dict panel_to_dict(const Panel& panel);

/// The worst-shadowed step of a run (Run.worst): {step, spacecraft, spacecraft_index, panel,
/// panel_index, shadow_fraction}, names from `scenario`; None when no step was sunlit.
pybind11::object worst_step_to_python(const Scenario& scenario, const WorstStep& worst);

/// What Scenario.run() reads of a finished run: {method, first_step, steps_done, steps_total,
/// solve_seconds, complete, worst} (worst: worst_step_to_python, None unless complete).
pybind11::dict run_result_to_dict(const Scenario& scenario, const RunResult& result);

}  // namespace umbra::python
