#include "umbra/serve/serve.hpp"

#include <CLI/CLI.hpp>

namespace umbra::serve {

namespace {

// An option with a range that --help shows with its default.
template <class T, class Bound>
void add_bounded(CLI::App& app, const std::string& name, T& value, const std::string& help, Bound lo, Bound hi) {
  app.add_option(name, value, help)->check(CLI::Range(lo, hi))->capture_default_str();
}

}  // namespace

void add_serve_options(CLI::App& serve, ServeOptions& o) {
  serve.add_option("--listen", o.listen, "HOST:PORT to listen on (port 0: any free one)")->capture_default_str();
  serve.add_option("--data", o.data_dir, "Folder for jobs and uploads (kept across restarts)")->capture_default_str();
  serve.add_option("--workers", o.workers, "Solver threads (default: all cores)")->check(CLI::Range(1, 1024));
  add_bounded(serve, "--max-queue", o.max_queue, "Requests, jobs and uploads waiting or running before 503", 1, 100000);
  add_bounded(serve, "--max-body-mb", o.max_body_mb, "Largest request body before 413 [MiB]", 0.001, 4096.0);
  add_bounded(serve, "--request-timeout-s", o.request_timeout_s, "Time to read one request [s]", 0.1, 3600.0);
  add_bounded(serve, "--write-timeout-s", o.write_timeout_s,
              "Time without progress writing an answer before the client is cut off [s]", 0.1, 3600.0);
  add_bounded(serve, "--max-connections", o.max_connections, "Open connections; one more is answered 503", 1, 1000000);
  add_bounded(serve, "--max-data-gb", o.max_data_gb,
              "Uploads and job files under --data before new ones get 507 [GiB] (0: no limit)", 0.0, 1e6);
  add_bounded(serve, "--job-retention-h", o.job_retention_h,
              "A finished job's files are deleted this long after it ended; its status stays, "
              "dismissed [h] (0: kept)",
              0.0, 1e6);
  add_bounded(serve, "--max-request-mb", o.max_request_mb,
              "One execution's estimated memory, its solve and its answer, before 413 [MiB] (0: no limit)", 0.0, 1e9);
  add_bounded(serve, "--max-job-output-gb", o.max_job_output_gb,
              "A job's estimated output before 413 [GiB]; past the disk's free space it is 507 (0: no limit)", 0.0,
              1e6);
  serve.add_option("--token-file", o.token_file,
                   "File holding a bearer token every request must carry (required off loopback)");
}

}  // namespace umbra::serve
