#pragma once
// What a long call (a run, the SRP table) does between its batches with the GIL released: takes
// the GIL back briefly to check for Ctrl-C and to call the Python progress callable; either's
// exception cancels the call through the library's cancel flag and is re-raised after it.

#include <pybind11/pybind11.h>

#include <atomic>
#include <optional>
#include <utility>

namespace umbra::python {

// Between two batches of a run: takes the GIL briefly, checks for Ctrl-C and calls the Python
// progress callable. An exception from either cancels the run and is re-raised after it.
class RunMonitor {
 public:
  explicit RunMonitor(pybind11::object progress) : progress_(std::move(progress)) {}
  RunMonitor(const RunMonitor&) = delete;
  RunMonitor& operator=(const RunMonitor&) = delete;
  ~RunMonitor() {
    if (pending_) {
      pybind11::gil_scoped_acquire gil;
      pending_.reset();
    }
  }

  const std::atomic<bool>* cancel() const { return &cancel_; }

  // Called on the thread that runs the steps, without the GIL.
  void between_batches(long long done, long long total) {
    pybind11::gil_scoped_acquire gil;
    if (pending_) return;
    try {
      if (PyErr_CheckSignals() != 0) throw pybind11::error_already_set();
      if (!progress_.is_none()) progress_(total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0);
    } catch (pybind11::error_already_set& e) {
      pending_.emplace(std::move(e));
      cancel_.store(true);
    }
  }

  // With the GIL held, after the run: raise what stopped it.
  void rethrow() {
    if (!pending_) return;
    pybind11::error_already_set e = std::move(*pending_);
    pending_.reset();
    throw e;
  }

 private:
  pybind11::object progress_;
  std::atomic<bool> cancel_{false};
  std::optional<pybind11::error_already_set> pending_;
};

}  // namespace umbra::python
