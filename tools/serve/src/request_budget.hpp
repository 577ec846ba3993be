#pragma once
// What one execution may take of this server, checked before it is solved: its memory (the
// solve's working memory and the answer it builds) against --max-request-mb, and a job's output
// against --max-job-output-gb and the disk's free space. The figures are the library's
// (estimate_execution, umbra/scenario/cost.hpp): the server has no estimate of its own, and the
// library's limits (cells, rays, steps) stay the library's to check.

#include "http_server.hpp"
#include "umbra/scenario/cost.hpp"

#include <cstdint>
#include <optional>
#include <string_view>

namespace umbra::serve {

struct RequestBudget {
  std::uint64_t max_request_bytes = 0;     ///< memory of one execution; 0: no limit
  std::uint64_t max_job_output_bytes = 0;  ///< what one job writes; 0: no limit
};

/// The memory an execution holds: the solve's working memory, and for an instant its answer
/// twice (built as a JSON document, then its text, before it is sent or written). A run writes
/// its rows as it goes.
std::uint64_t execution_memory_bytes(const WorkEstimate& w, bool instant);

/// Why an execution estimated at `w` may not run: 413 naming the figure and the option over
/// which it goes, 507 when a job's output exceeds `free_disk_bytes`; nullopt when it fits.
/// `what` names the process ("snapshot", "the run"); `instant`: snapshot, compare or render;
/// `job`: its output goes to the disk.
std::optional<Reply> refuse_over_budget(const WorkEstimate& w, std::string_view what, bool instant, bool job,
                                        const RequestBudget& budget, std::uintmax_t free_disk_bytes);

}  // namespace umbra::serve
