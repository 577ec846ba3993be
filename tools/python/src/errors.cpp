// The module's exception types and the translation of the library's errors into them:
// umbra::InputError becomes umbra.InputError (a ValueError) carrying the file and the key path.
#include "bindings.hpp"

#include "umbra/model/error.hpp"

namespace py = pybind11;

namespace umbra::python {

namespace {

// The Python exception types, created at import (module-lifetime statics, as pybind11 documents).
PyObject* g_input_error = nullptr;
PyObject* g_output_error = nullptr;
PyObject* g_internal_error = nullptr;

}  // namespace

void bind_errors(py::module_& m) {
  // InputError: bad input, with the file and the key path; a ValueError.
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<OutputError> output_error(m, "OutputError", PyExc_OSError);
  static py::exception<InternalError> internal_error(m, "InternalError", PyExc_RuntimeError);
  g_input_error = input_error.ptr();
  g_output_error = output_error.ptr();
  g_internal_error = internal_error.ptr();
  input_error.doc() =
      "Bad input: a scenario that does not parse or validate, a missing file, a bad argument.\n\n"
      "A subclass of ValueError. str(e) is the message the umbra CLI prints, \"file: key path: what is wrong\".\n"
      "Attributes: file (the scenario's source, or the function for a bad argument), key_path (e.g.\n"
      "'panels[0].cells[1]', or 'line 3, column 5' for JSON syntax; may be ''), message (what is wrong).";
  // Class-level defaults, so an InputError raised from Python code has the attributes too.
  input_error.attr("file") = "";
  input_error.attr("key_path") = "";
  input_error.attr("message") = "";
  output_error.doc() = "A result could not be written (unwritable folder, full disk). A subclass of OSError.";
  internal_error.doc() =
      "A broken internal invariant: a bug in Umbra, never the user's input. A subclass of RuntimeError.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::object exc = py::reinterpret_borrow<py::object>(g_input_error)(py::str(e.what()));
      exc.attr("file") = e.file();
      exc.attr("key_path") = e.location();
      exc.attr("message") = e.message();
      PyErr_SetObject(g_input_error, exc.ptr());
    } catch (const OutputError& e) {
      PyErr_SetString(g_output_error, e.what());
    } catch (const InternalError& e) {
      PyErr_SetString(g_internal_error, e.what());
    }
  });
  m.def(
      "_raise_input_error",
      [](const std::string& file, const std::string& key_path, const std::string& message) {
        throw InputError(file, key_path, message);
      },
      py::arg("file"), py::arg("key_path"), py::arg("message"), "Raises umbra.InputError(file, key_path, message).");
}

}  // namespace umbra::python
