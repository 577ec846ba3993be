// Scenario.run(): a whole run into the files `umbra run` writes, by the library's run_to_files,
// with the GIL released. Between batches the run takes the GIL back briefly to check for Ctrl-C
// (PyErr_CheckSignals) and to call the progress callable; either's exception cancels the run
// through RunRequest::cancel and is re-raised after it.
#include "arguments.hpp"
#include "bindings.hpp"
#include "convert.hpp"

#include "umbra/scenario/run.hpp"

#include <pybind11/stl.h>

#include <atomic>
#include <optional>
#include <string>

namespace py = pybind11;

namespace umbra::python {

namespace {

// Between two batches of a run: takes the GIL briefly, checks for Ctrl-C and calls the Python
// progress callable. An exception from either cancels the run and is re-raised after it.
class RunMonitor {
 public:
  explicit RunMonitor(py::object progress) : progress_(std::move(progress)) {}
  RunMonitor(const RunMonitor&) = delete;
  RunMonitor& operator=(const RunMonitor&) = delete;
  ~RunMonitor() {
    if (pending_) {
      py::gil_scoped_acquire gil;
      pending_.reset();
    }
  }

  const std::atomic<bool>* cancel() const { return &cancel_; }

  // Called on the thread that runs the steps, without the GIL.
  void between_batches(long long done, long long total) {
    py::gil_scoped_acquire gil;
    if (pending_) return;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!progress_.is_none()) progress_(total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0);
    } catch (py::error_already_set& e) {
      pending_.emplace(std::move(e));
      cancel_.store(true);
    }
  }

  // With the GIL held, after the run: raise what stopped it.
  void rethrow() {
    if (!pending_) return;
    py::error_already_set e = std::move(*pending_);
    pending_.reset();
    throw e;
  }

 private:
  py::object progress_;
  std::atomic<bool> cancel_{false};
  std::optional<py::error_already_set> pending_;
};

py::dict run_to_dir(const ScenarioCore& core, const std::string& out_dir, const std::optional<std::string>& method,
                    const std::optional<int>& threads, bool strings, py::object progress) {
  const char* fn = "run";
  check_threads(fn, threads);
  RunRequest request;
  request.method = method_argument(fn, method);
  request.out_dir = out_dir;
  request.fingerprint = run_fingerprint(core.s(), request.method.value_or(core.s().solver.method));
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
