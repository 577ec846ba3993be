// Scenario.steps(): the library's StepRunner as a Python iterator. Each next() solves a batch of
// steps when the queue is empty (GIL released), so memory holds one batch, whatever the run's
// length; each item is a Snapshot of one spacecraft at one step.
#include "arguments.hpp"
#include "bindings.hpp"
#include "convert.hpp"
#include "solved.hpp"

#include "umbra/scenario/run.hpp"

#include <pybind11/stl.h>

#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;

namespace umbra::python {

namespace {

class QueueSink final : public StepSink {
 public:
  QueueSink(const ScenarioCore& core, SolverMethod method, bool keep_cells) : keep_cells_(keep_cells) {
    for (size_t i = 0; i < core.s().spacecraft.size(); ++i) templates_.push_back(solved_from(core, i, method));
  }

  void write(size_t spacecraft_index, const StepState& state, const Illumination& result) override {
    auto s = std::make_shared<Solved>(*templates_[spacecraft_index]);
    s->state = state;
    s->illumination = keep_cells_ ? result : without_cells(result);
    queue.push_back(std::move(s));
  }

  std::deque<std::shared_ptr<Solved>> queue;

 private:
  bool keep_cells_;
  std::vector<std::shared_ptr<Solved>> templates_;
};

class StepIterator {
 public:
  StepIterator(std::shared_ptr<const ScenarioCore> core, const std::optional<std::string>& method, bool cells,
               const std::optional<int>& threads, int batch_steps)
      : core_(std::move(core)), threads_(threads) {
    const char* fn = "steps";
    check_threads(fn, threads);
    if (batch_steps < 1 || batch_steps > 1 << 20) argument_error(fn, "batch_steps", "must be in 1 ... 1048576");
    const Scenario& s = core_->s();
    method_ = method_argument(fn, method).value_or(s.solver.method);
    RunOptions options = run_options(s);  // as run_to_files: the power model's cells, the faces
    options.solve.cells = options.solve.cells || cells;
    options.batch_steps = batch_steps;
    options.method = method_;  // the limits are checked for the solver that runs, not the scenario's
    sink_ = std::make_unique<QueueSink>(*core_, method_, cells);
    py::gil_scoped_release nogil;
    runner_ = std::make_unique<StepRunner>(s, solver_factory(s, method_), options);
  }

  std::shared_ptr<Solved> next() {
    std::shared_ptr<Solved> out;
    {
      py::gil_scoped_release nogil;
      std::lock_guard<std::mutex> lock(mutex_);
      if (sink_->queue.empty() && !runner_->finished()) {
        ThreadLimit limit(threads_);
        runner_->next_batch(*sink_);
      }
      if (!sink_->queue.empty()) {
        out = std::move(sink_->queue.front());
        sink_->queue.pop_front();
      }
    }
    if (!out) throw py::stop_iteration();
    return out;
  }

  long long total() const { return runner_->total_steps(); }
  long long solved() const { return runner_->done(); }
  std::string method() const { return std::string(to_string(method_)); }

 private:
  std::shared_ptr<const ScenarioCore> core_;
  std::optional<int> threads_;
  SolverMethod method_ = SolverMethod::raytrace;
  std::unique_ptr<QueueSink> sink_;
  std::unique_ptr<StepRunner> runner_;
  std::mutex mutex_;
};

}  // namespace

void bind_steps(py::module_& m, ScenarioClass& core) {
  py::class_<StepIterator>(
      m, "StepIterator",
      "The steps of a run as a stream (Scenario.steps): each item is a Snapshot of one spacecraft at\n"
      "one step, in time order (spacecraft by spacecraft within a step). Steps are solved in parallel\n"
      "batches of `batch_steps`; memory holds one batch, whatever the run's length.")
      .def("__iter__", [](py::object self) { return self; })
      .def("__next__", &StepIterator::next)
      .def_property_readonly("total_steps", &StepIterator::total, "Steps in the run.")
      .def_property_readonly("solved_steps", &StepIterator::solved,
                             "Steps solved so far (a batch ahead of the items handed out).")
      .def_property_readonly("method", &StepIterator::method, "The shadow algorithm used.");

  core.def(
      "steps",
      [](std::shared_ptr<ScenarioCore> c, const std::optional<std::string>& method, bool cells,
         const std::optional<int>& threads,
         int batch_steps) { return std::make_unique<StepIterator>(std::move(c), method, cells, threads, batch_steps); },
      py::arg("method"), py::arg("cells"), py::arg("threads"), py::arg("batch_steps"));
}

}  // namespace umbra::python
