// A build without MPI: a world of one process, the run API itself.
#include "umbra/cluster/cluster.hpp"

namespace umbra::cluster {

World world() { return {}; }

RunResult run_to_files(const Scenario& scenario, const RunRequest& request) {
  return umbra::run_to_files(scenario, request);
}

}  // namespace umbra::cluster
