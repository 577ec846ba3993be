#pragma once
// The HTTP layer of the service (Boost.Beast, asynchronous): accepts connections, reads each
// request under a body limit, a header limit and a read timeout (a slow client is cut off),
// hands it to the Handler, and writes the Reply whenever the handler gives it (from any thread:
// solves run elsewhere and never block the I/O threads) under a write timeout. Keep-alive, HEAD
// (the GET's headers), files streamed from disk, Server-Sent Events. A request refused before its
// body was read (413, 431, 400) is answered, then the rest of the body is read and discarded for a
// bounded time ("lingering close"), so that a client still sending sees the answer and not a
// reset. Past --max-connections a connection gets a 503 and is closed; when the process is out of
// file descriptors the accept loop backs off instead of spinning. One log line per request.

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/http/message.hpp>
#include <boost/beast/http/string_body.hpp>

#include <chrono>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace umbra::serve {

using HttpRequest = boost::beast::http::request<boost::beast::http::string_body>;

struct Reply {
  unsigned status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
  std::filesystem::path file;  ///< non-empty: the body is this file, streamed
  /// Server-Sent Events instead of a body: called on an I/O thread about every 250 ms; appends the
  /// events to send to its argument and returns false when the stream is over.
  std::function<bool(std::string&)> events;
};

using Respond = std::function<void(Reply)>;
using Handler = std::function<void(HttpRequest&&, Respond)>;

struct HttpLimits {
  std::size_t max_body_bytes = 64u << 20;
  std::size_t max_header_bytes = 16u << 10;
  std::chrono::milliseconds read_timeout{30000};  ///< to read one request, or to wait for the next
  /// Without progress: a client that stops reading its answer is cut off after it.
  std::chrono::milliseconds write_timeout{30000};
  /// Open connections; one more is answered 503 and closed.
  int max_connections = 1024;
};

/// A JSON problem (RFC 7807) reply.
Reply problem_reply(unsigned status, const std::string& type, const std::string& title, const std::string& detail);

class HttpServer {
 public:
  /// Binds and listens (throws boost::system::system_error when the address is unusable).
  HttpServer(boost::asio::io_context& io, const boost::asio::ip::tcp::endpoint& endpoint, HttpLimits limits,
             Handler handler, std::ostream& log);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  boost::asio::ip::tcp::endpoint local_endpoint() const;
  void start();
  /// Stops accepting connections (open ones finish their request).
  void stop();

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace umbra::serve
