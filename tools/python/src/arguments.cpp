#include "arguments.hpp"

#include "umbra/model/error.hpp"

namespace umbra::python {

void argument_error(const std::string& function, const std::string& argument, const std::string& message) {
  throw InputError(function + "()", argument, message);
}

void check_threads(const std::string& function, const std::optional<int>& threads) {
  if (threads && (*threads < 1 || *threads > 1024)) {
    argument_error(function, "threads",
                   "must be an integer in 1 ... 1024 (or None: all cores), not " + std::to_string(*threads));
  }
}

std::optional<SolverMethod> method_argument(const std::string& function, const std::optional<std::string>& name) {
  if (!name) return std::nullopt;
  const auto m = parse_solver_method(*name);
  if (!m)
    argument_error(function, "method",
                   "must be \"" + kSolverMethodNames.joined("\" or \"") + "\" (or None: the scenario's), not \"" +
                       *name + "\"");
  return m;
}

}  // namespace umbra::python
