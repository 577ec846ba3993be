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

namespace CLI {
class App;
}

namespace umbra::serve {

/// The server's policy: what it lets one client hold (connections, bodies, time) and what it
/// keeps on disk. The limits of the computation itself (cells, samples, steps) are the library's
/// (core/model/include/umbra/model/limits.hpp) and the same for every front end.
struct ServeOptions {
  std::string listen = "127.0.0.1:8080";  ///< HOST:PORT; port 0: any free port (the first stdout line says which)
  std::filesystem::path data_dir = "umbra-data";
  int workers = 0;                   ///< solver threads (a oneTBB arena); 0: all cores
  int max_queue = 64;                ///< jobs, sync requests and uploads waiting or running before 503
  double max_body_mb = 64;           ///< largest request body [MiB] before 413
  double request_timeout_s = 30;     ///< to read one request (a slow client is cut off)
  double write_timeout_s = 30;       ///< without progress writing an answer (a client that stops reading)
  int max_connections = 1024;        ///< open connections; one more gets 503
  double max_data_gb = 50;           ///< uploads and job files under DATA [GiB] before 507; 0: no limit
  double job_retention_h = 168;      ///< a finished job's files are deleted after this [h]; 0: kept
  /// One execution's estimated memory (its solve and, for an instant, its answer) before 413
  /// [MiB]; 0: no limit. The estimate is the library's (umbra/scenario/cost.hpp).
  double max_request_mb = 512;
  /// A job's estimated output before 413 [GiB] (and always: the disk's free space before 507); 0: no limit.
  double max_job_output_gb = 10;
  std::filesystem::path token_file;  ///< empty: no token (loopback only)

  // Set from `listen` by parse_listen.
  std::string host = "127.0.0.1";
  std::uint16_t port = 8080;
};

/// Parses "HOST:PORT" (IPv4 or a bracketed IPv6 address). Throws InputError naming `--listen`.
void parse_listen(const std::string& text, ServeOptions& options);

/// The options of `umbra serve` on its CLI11 subcommand, with their defaults and ranges, here
/// beside ServeOptions so that a new one is added in one place.
void add_serve_options(CLI::App& serve, ServeOptions& options);

/// Runs the server until SIGTERM or SIGINT. Prints `listening on http://HOST:PORT` as the first
/// line on `out`, then one log line per request on `err`. Returns the exit code (0 after a signal;
/// 2 for bad options, e.g. a non-loopback address without a token file). Throws InputError and
/// OutputError for bad options and an unusable data folder.
int serve(const ServeOptions& options, std::ostream& out, std::ostream& err);

}  // namespace umbra::serve
