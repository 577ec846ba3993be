#include "request_budget.hpp"

#include "replies.hpp"

#include <cstdio>
#include <string>

namespace umbra::serve {

namespace {

// 1.5 KiB, 12.3 MiB, 9.10 GiB: the unit that keeps a small figure from printing as 0.0.
std::string bytes_text(std::uint64_t bytes) {
  const double b = static_cast<double>(bytes);
  char text[48];
  if (b < 1024.0 * 1024.0) {
    std::snprintf(text, sizeof text, "%.1f KiB", b / 1024.0);
  } else if (b < 1024.0 * 1024.0 * 1024.0) {
    std::snprintf(text, sizeof text, "%.1f MiB", b / (1024.0 * 1024.0));
  } else {
    std::snprintf(text, sizeof text, "%.2f GiB", b / (1024.0 * 1024.0 * 1024.0));
  }
  return text;
}

// What the figures come from, so that a client sees what to ask for less of.
std::string work_of(const WorkEstimate& w) {
  std::string text = std::to_string(w.cells) + " cells over " + std::to_string(w.panels) + " panel" +
                     (w.panels == 1 ? "" : "s");
  if (w.cells_asked) text += ", per-cell results";
  if (w.steps > 1) text += ", " + std::to_string(w.steps) + " steps";
  return text;
}

Reply too_large(const std::string& detail) {
  return problem_reply(413, "/problems/request-too-large", "Payload Too Large", detail);
}

}  // namespace

std::uint64_t execution_memory_bytes(const WorkEstimate& w, bool instant) {
  // An instant's answer is held twice at its peak: as the JSON document and as its text.
  const std::uint64_t answer = instant ? w.output_bytes : 0;
  if (answer > (UINT64_MAX - w.memory_bytes) / 2) return UINT64_MAX;
  return w.memory_bytes + 2 * answer;
}

std::optional<Reply> refuse_over_budget(const WorkEstimate& w, std::string_view what, bool instant, bool job,
                                        const RequestBudget& budget, std::uintmax_t free_disk_bytes) {
  const std::uint64_t memory = execution_memory_bytes(w, instant);
  if (budget.max_request_bytes > 0 && memory > budget.max_request_bytes) {
    std::string detail = std::string(what) + " needs an estimated " + bytes_text(memory) + " of memory (" + work_of(w) + ": " +
                         bytes_text(w.memory_bytes) + " to solve";
    if (instant) detail += ", 2 x " + bytes_text(w.output_bytes) + " of answer";
    detail += "); the limit is " + bytes_text(budget.max_request_bytes) + " (--max-request-mb)";
    return too_large(detail);
  }
  if (!job) return std::nullopt;
  if (budget.max_job_output_bytes > 0 && w.output_bytes > budget.max_job_output_bytes) {
    return too_large(std::string(what) + " writes an estimated " + bytes_text(w.output_bytes) + " (" + work_of(w) +
                     "); the limit is " + bytes_text(budget.max_job_output_bytes) + " (--max-job-output-gb)");
  }
  if (w.output_bytes > free_disk_bytes) {
    return insufficient_storage(std::string(what) + " writes an estimated " + bytes_text(w.output_bytes) + " (" + work_of(w) +
                                "); the data folder's disk has " + bytes_text(free_disk_bytes) + " free");
  }
  return std::nullopt;
}

}  // namespace umbra::serve
