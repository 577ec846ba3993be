#include "commands.hpp"

#include <ostream>

namespace umbra::cli {

Scenario load(const std::string& file, std::ostream& err) {
  Scenario s = file.empty() ? default_scenario() : load_scenario(file);
  for (const std::string& w : s.warnings) err << "warning: " << s.source << ": " << w << "\n";
  return s;
}

SolverMethod method_for(const std::string& method, const Scenario& scenario) {
  return method.empty() ? scenario.solver.method : *parse_solver_method(method);
}

namespace {
// Set from a signal handler (lock-free atomic stores are async-signal-safe).
std::atomic<bool> g_cancel{false};
extern "C" void on_stop_signal(int) { g_cancel.store(true); }
}  // namespace

StopSignals::StopSignals() {
  g_cancel.store(false);
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &old_int_);
  sigaction(SIGTERM, &action, &old_term_);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

const std::atomic<bool>* stop_flag() { return &g_cancel; }

}  // namespace umbra::cli
