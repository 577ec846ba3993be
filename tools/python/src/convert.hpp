#pragma once
// Python values -> JSON for scenarios built in Python: a dict (as json.load would return it) whose
// leaves may also be numpy arrays and scalars, read straight from their buffers. No Python-level
// round trip (no .tolist(), no json.dumps); the library's parser takes text, so the document is
// serialised once here and parsed by parse_scenario like any scenario file.

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

#include <string>

namespace umbra::python {

/// `value` as JSON: dict (str keys) -> object; list / tuple -> array; str, int, float, bool, None;
/// os.PathLike -> its path string; numpy arrays (bool, integer or floating dtype, any shape) ->
/// nested arrays; numpy scalars -> numbers. Throws InputError(source, key path, ...) for anything
/// else, for non-finite floats and for integers beyond 64 bits.
nlohmann::json to_json(pybind11::handle value, const std::string& source);

}  // namespace umbra::python
