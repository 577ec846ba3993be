#include "umbra/serve/serve.hpp"

#include "atomic_file.hpp"
#include "http_server.hpp"
#include "service.hpp"
#include "umbra/model/error.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/address.hpp>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/asio/post.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <atomic>
#include <functional>
#include <ostream>
#include <thread>

namespace umbra::serve {

namespace net = boost::asio;

void parse_listen(const std::string& text, ServeOptions& options) {
  const auto bad = [&](const std::string& why) { throw InputError("--listen", "", "'" + text + "': " + why); };
  std::string host;
  std::string port;
  if (!text.empty() && text.front() == '[') {
    const size_t close = text.find(']');
    if (close == std::string::npos || close + 1 >= text.size() || text[close + 1] != ':') bad("expected [IPv6]:PORT");
    host = text.substr(1, close - 1);
    port = text.substr(close + 2);
  } else {
    const size_t colon = text.rfind(':');
    if (colon == std::string::npos) bad("expected HOST:PORT, e.g. 127.0.0.1:8080");
    host = text.substr(0, colon);
    port = text.substr(colon + 1);
  }
  if (host == "localhost") host = "127.0.0.1";
  boost::system::error_code ec;
  net::ip::make_address(host, ec);
  if (ec) bad("'" + host + "' is not an IP address (give a numeric address such as 127.0.0.1)");
  if (port.empty() || port.size() > 5 || !std::all_of(port.begin(), port.end(), ::isdigit) || std::stoi(port) > 65535) {
    bad("the port must be a number in 0 ... 65535 (0: any free port)");
  }
  options.host = host;
  options.port = static_cast<std::uint16_t>(std::stoi(port));
}

int serve(const ServeOptions& given, std::ostream& out, std::ostream& err) {
  ServeOptions options = given;
  parse_listen(options.listen, options);
  const net::ip::address address = net::ip::make_address(options.host);
  std::string token;
  if (!options.token_file.empty()) {
    const auto text = read_whole_file(options.token_file);
    if (!text) throw InputError(options.token_file.string(), "", "cannot read the token file");
    token = *text;
    while (!token.empty() && std::isspace(static_cast<unsigned char>(token.back()))) token.pop_back();
    while (!token.empty() && std::isspace(static_cast<unsigned char>(token.front()))) token.erase(0, 1);
    if (token.size() < 16) {
      throw InputError(options.token_file.string(), "", "the token must be at least 16 characters (it has " +
                                                            std::to_string(token.size()) + ")");
    }
  }
  if (!address.is_loopback() && token.empty()) {
    throw InputError("--listen", "",
                     options.host + " is not a loopback address: a server reachable from other machines needs "
                     "--token-file (every request then carries Authorization: Bearer <token>)");
  }
  const int workers = options.workers > 0 ? options.workers : static_cast<int>(std::thread::hardware_concurrency());

  // The arena's threads are all workers (no caller joins it): let the pool have that many.
  tbb::global_control pool(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(std::max(1, workers)) + 1);
  ServiceConfig config;
  config.data_dir = options.data_dir;
  config.workers = std::max(1, workers);
  config.max_queue = options.max_queue;
  config.token = token;
  config.max_data_bytes = static_cast<std::uintmax_t>(options.max_data_gb * 1024 * 1024 * 1024);
  config.job_retention_s = options.job_retention_h * 3600;
  config.budget.max_request_bytes = static_cast<std::uint64_t>(options.max_request_mb * 1024 * 1024);
  config.budget.max_job_output_bytes = static_cast<std::uint64_t>(options.max_job_output_gb * 1024 * 1024 * 1024);
  Service service(config, err);

  net::io_context io;
  HttpLimits limits;
  limits.max_body_bytes = static_cast<std::size_t>(options.max_body_mb * 1024 * 1024);
  limits.read_timeout = std::chrono::milliseconds(static_cast<long long>(options.request_timeout_s * 1000));
  limits.write_timeout = std::chrono::milliseconds(static_cast<long long>(options.write_timeout_s * 1000));
  limits.max_connections = options.max_connections;
  HttpServer server(io, {address, options.port}, limits,
                    [&service](HttpRequest&& request, Respond respond) {
                      service.handle(std::move(request), std::move(respond));
                    },
                    err);
  // io.run returns only once the service has stopped: the shutdown below lets jobs checkpoint
  // while connections are still served.
  auto work = net::make_work_guard(io);
  std::thread stopper;
  net::steady_timer sweep_timer(net::make_strand(io));
  std::atomic<bool> stopped{false};
  net::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code& ec, int sig) {
    if (ec) return;
    err << "umbra serve: " << (sig == SIGTERM ? "SIGTERM" : "SIGINT")
        << ": no new requests; running jobs checkpoint and resume on the next start\n";
    server.stop();
    stopped = true;
    net::post(sweep_timer.get_executor(), [&] { sweep_timer.cancel(); });
    stopper = std::thread([&] {
      service.shutdown();
      work.reset();
      io.stop();
    });
  });

  // The first line only once SIGTERM is handled: a client that reads it may stop us at once.
  const auto endpoint = server.local_endpoint();
  const std::string host = address.is_v6() ? "[" + address.to_string() + "]" : address.to_string();
  service.set_base_url("http://" + host + ":" + std::to_string(endpoint.port()));
  out << "listening on http://" << host << ":" << endpoint.port() << std::endl;
  server.start();
  service.recover_jobs();
  // Retention: the timer only starts the sweep, which runs on the workers.
  std::function<void()> schedule_sweep = [&] {
    sweep_timer.expires_after(service.retention_sweep_interval());
    sweep_timer.async_wait([&](const boost::system::error_code& ec) {
      if (ec || stopped) return;
      service.sweep_retention();
      schedule_sweep();
    });
  };
  if (options.job_retention_h > 0) net::post(sweep_timer.get_executor(), schedule_sweep);

  // Two I/O threads: the solves run on the service's arena, so I/O needs little.
  std::thread second([&] { io.run(); });
  io.run();
  second.join();
  if (stopper.joinable()) stopper.join();
  service.shutdown();
  err << "umbra serve: stopped\n";
  return 0;
}

}  // namespace umbra::serve
