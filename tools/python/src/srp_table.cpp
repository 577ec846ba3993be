// Scenario.srp_table(): the library's SRP attitude table (srp_table.hpp) with the GIL released, as
// the text of srp_table.csv, which the package reads into a DataFrame (so its columns are the
// file's by construction); Ctrl-C and the progress callable between batches of directions.
#include "arguments.hpp"
#include "bindings.hpp"
#include "monitor.hpp"

#include "umbra/scenario/srp_table.hpp"

#include <pybind11/stl.h>

#include <optional>
#include <string>

namespace py = pybind11;

namespace umbra::python {

namespace {

std::string srp_table_csv_text(const ScenarioCore& core, double step_deg, const std::optional<std::string>& method,
                               long long spacecraft, const std::optional<int>& threads, py::object progress) {
  const char* fn = "srp_table";
  check_threads(fn, threads);
  SrpTableRequest request;
  request.spacecraft = core.spacecraft_argument(fn, spacecraft);
  request.step_deg = step_deg;
  request.method = method_argument(fn, method);
  RunMonitor monitor(std::move(progress));
  request.cancel = monitor.cancel();
  request.progress = [&monitor](long long done, long long total) { monitor.between_batches(done, total); };
  std::shared_ptr<const Scenario> keep = core.scenario;
  std::string text;
  {
    py::gil_scoped_release nogil;
    ThreadLimit limit(threads);
    const SrpTable table = srp_table(*keep, request);
    if (table.complete) text = srp_table_csv(table);
  }
  monitor.rethrow();
  return text;
}

}  // namespace

void bind_srp_table(ScenarioClass& core) {
  core.def("srp_table_csv", &srp_table_csv_text, py::arg("step_deg"), py::arg("method"), py::arg("spacecraft"),
           py::arg("threads"), py::arg("progress"));
}

}  // namespace umbra::python
