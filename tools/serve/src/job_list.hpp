#pragma once
// GET /jobs as the OGC 1.0 job-list class has it: the filters type, processID, status,
// datetime (an instant or an interval of creation times, ".." open), minDuration and maxDuration
// (seconds a job has run), limit (default 10, at most 1000) and this server's offset, which the
// `next` and `prev` links carry.

#include "job_store.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace umbra::serve {

struct JobQuery {
  static constexpr long long kDefaultLimit = 10;
  static constexpr long long kMaxLimit = 1000;
  long long limit = kDefaultLimit;
  long long offset = 0;
  std::vector<std::string> types, process_ids, statuses;
  bool datetime = false;
  std::optional<double> created_from, created_to;  ///< seconds since 1970, inclusive; none: open
  std::optional<double> min_duration, max_duration;

  /// The query string for these filters at `offset` ("?limit=10&status=running&offset=20").
  std::string query_string(long long at_offset) const;
};

/// Parses the target's query. Throws InputError (naming the parameter) for a malformed value;
/// unknown parameters are ignored; limit above the maximum is the maximum.
JobQuery parse_job_query(std::string_view target);

/// The jobs (`all` oldest first) that match, from `q.offset`, at most `q.limit`; `matched` gets how
/// many match in all. `now`: seconds since 1970, for the duration of jobs still running.
std::vector<JobStatus> select_jobs(const std::vector<JobStatus>& all, const JobQuery& q, double now, size_t& matched);

/// An RFC 3339 date-time ("2026-01-02T03:04:05.678Z", "...+01:00") as seconds since 1970.
std::optional<double> parse_rfc3339(std::string_view text);

}  // namespace umbra::serve
