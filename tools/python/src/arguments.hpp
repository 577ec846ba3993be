#pragma once
// The checks every binding makes of its plain arguments (threads, method), and the thread limit
// of one call. A bad argument is an InputError naming the function and the argument, as the
// library names a file and a key path: umbra.InputError("snapshot()", "threads", ...).

#include "umbra/scenario/scenario.hpp"

#include <tbb/global_control.h>

#include <optional>
#include <string>

namespace umbra::python {

[[noreturn]] void argument_error(const std::string& function, const std::string& argument, const std::string& message);

/// tbb::global_control for the duration of one call; none for threads = None (all cores).
class ThreadLimit {
 public:
  explicit ThreadLimit(const std::optional<int>& threads) {
    if (threads) control_.emplace(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(*threads));
  }

 private:
  std::optional<tbb::global_control> control_;
};

/// threads: None or 1 ... 1024.
void check_threads(const std::string& function, const std::optional<int>& threads);

/// method: None (the scenario's) or the name of a solver.
std::optional<SolverMethod> method_argument(const std::string& function, const std::optional<std::string>& name);

}  // namespace umbra::python
