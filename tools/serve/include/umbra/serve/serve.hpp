#pragma once
// `umbra serve`: the illumination service. An HTTP/JSON API in the shape of OGC API - Processes -
// Part 1: Core (OGC 18-062r2) over the run API of umbra::scenario: the processes snapshot,
// compare, render (synchronous or as jobs) and run (a job), jobs persisted under DATA/jobs so
// that a killed server resumes them, uploads under DATA/files. Safe by default: loopback only
// unless a bearer token is configured, limits on bodies, headers, time and the job queue, and no
// request reads or writes outside DATA.

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>

namespace umbra::serve {

struct ServeOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 8080;  ///< 0: any free port (the first stdout line says which)
  std::filesystem::path data_dir = "umbra-data";
  int workers = 0;  ///< solver threads (a oneTBB arena); 0: all cores
  int max_queue = 64;               ///< jobs and sync requests waiting or running before 503
  std::size_t max_body_bytes = 64u << 20;
  double request_timeout_s = 30;    ///< to read one request (a slow client is cut off)
  std::filesystem::path token_file;  ///< empty: no token (loopback only)
};

/// Parses "HOST:PORT" (IPv4 or a bracketed IPv6 address). Throws InputError naming `--listen`.
void parse_listen(const std::string& text, ServeOptions& options);

/// Runs the server until SIGTERM or SIGINT. Prints `listening on http://HOST:PORT` as the first
/// line on `out`, then one log line per request on `err`. Returns the exit code (0 after a signal;
/// 2 for bad options, e.g. a non-loopback address without a token file). Throws InputError and
/// OutputError for bad options and an unusable data folder.
int serve(const ServeOptions& options, std::ostream& out, std::ostream& err);

}  // namespace umbra::serve
