// Scenario.run(): a whole run into the files `umbra run` writes, by the library's run_to_files,
// with the GIL released. Between batches the run takes the GIL back briefly to check for Ctrl-C
// (PyErr_CheckSignals) and to call the progress callable; either's exception cancels the run
// through RunRequest::cancel and is re-raised after it.
#include "arguments.hpp"
#include "bindings.hpp"
#include "convert.hpp"
#include "monitor.hpp"

#include "umbra/scenario/run.hpp"

#include <pybind11/stl.h>

#include <optional>
#include <string>

namespace py = pybind11;

namespace umbra::python {

namespace {

py::dict run_to_dir(const ScenarioCore& core, const std::string& out_dir, const std::optional<std::string>& method,
                    const std::optional<int>& threads, bool strings, py::object progress) {
  const char* fn = "run";
  check_threads(fn, threads);
  RunRequest request;
  request.method = method_argument(fn, method);
  request.out_dir = out_dir;
  request.strings = strings;
  RunMonitor monitor(std::move(progress));
  request.cancel = monitor.cancel();
  request.progress = [&monitor](long long done, long long total) { monitor.between_batches(done, total); };
  RunResult result;
  std::shared_ptr<const Scenario> keep = core.scenario;
  {
    py::gil_scoped_release nogil;
    ThreadLimit limit(threads);
    result = run_to_files(*keep, request);
  }
  monitor.rethrow();
  return run_result_to_dict(core.s(), result);
}

}  // namespace

void bind_run(ScenarioClass& core) {
  core.def("run_to_dir", &run_to_dir, py::arg("out_dir"), py::arg("method"), py::arg("threads"), py::arg("strings"),
           py::arg("progress"));
}

}  // namespace umbra::python
