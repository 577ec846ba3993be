// The srp-table process: the library's SRP table into a job's folder, as `umbra srp-table` writes it.
#include "umbra/scenario/srp_table.hpp"
#include "umbra/serve/execution.hpp"

namespace umbra::serve {

bool execute_srp_table(const Execution& e, const std::filesystem::path& out_dir, const std::atomic<bool>* cancel,
                       const std::function<void(long long, long long)>& progress) {
  SrpTableRequest request;
  request.spacecraft = e.instant.spacecraft;
  request.step_deg = e.step_deg;
  request.method = e.instant.method;
  request.cancel = cancel;
  request.progress = progress;
  const SrpTable table = srp_table(e.scenario(), request);
  if (!table.complete) return false;
  write_srp_table(table, out_dir, e.spad);
  return true;
}

}  // namespace umbra::serve
