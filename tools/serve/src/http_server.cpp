#include "http_server.hpp"

#include "text.hpp"

#include <boost/asio/bind_executor.hpp>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <ctime>
#include <ostream>

namespace umbra::serve {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;

Reply problem_reply(unsigned status, const std::string& type, const std::string& title, const std::string& detail) {
  Reply r;
  r.status = status;
  r.content_type = "application/problem+json";
  // The detail quotes the client's input, which may be anything: cut short, and any byte that is
  // not UTF-8 replaced, so that the problem itself can always be written.
  r.body = nlohmann::json{{"type", type}, {"title", title}, {"status", status}, {"detail", shorten(detail)}}
               .dump(2, ' ', false, nlohmann::json::error_handler_t::replace) +
           "\n";
  return r;
}

namespace {

// One line per request on the log: time, method, path, status, bytes, milliseconds.
class RequestLog {
 public:
  explicit RequestLog(std::ostream& out) : out_(out) {}
  void note(const std::string& text) {
    std::lock_guard lock(mutex_);
    out_ << "umbra serve: " << text << "\n" << std::flush;
  }
  void line(const std::string& method, const std::string& target, unsigned status, std::uint64_t bytes, double ms) {
    const std::time_t now = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&now, &tm);
    char text[96];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
    char tail[64];
    std::snprintf(tail, sizeof tail, " %u %llu %.1f ms\n", status, static_cast<unsigned long long>(bytes), ms);
    std::lock_guard lock(mutex_);
    out_ << text << " " << printable_utf8(method) << " " << printable_utf8(target) << tail << std::flush;
  }

 private:
  std::ostream& out_;
  std::mutex mutex_;
};

// After a request refused before its body was read: read and discard at most this much, for at
// most this long, before closing (a close with unread data sends a reset, which can destroy the
// answer in the client's buffers before it reads it).
constexpr std::size_t kLingerBytes = 64u << 20;
constexpr std::chrono::seconds kLingerTime{5};
// Connections answered 503 (over --max-connections) that may linger at once; beyond them a
// connection is closed at once.
constexpr int kMaxRefusing = 64;

struct Shared {
  HttpLimits limits;
  Handler handler;
  RequestLog log;
  std::atomic<int> open{0};      // sessions serving requests
  std::atomic<int> refusing{0};  // sessions answering 503
  Shared(HttpLimits l, Handler h, std::ostream& out) : limits(l), handler(std::move(h)), log(out) {}
};

class Session : public std::enable_shared_from_this<Session> {
 public:
  /// `refuse`: the connection is over --max-connections; it gets a 503 and is closed.
  Session(tcp::socket socket, std::shared_ptr<Shared> shared, bool refuse)
      : stream_(std::move(socket)), shared_(std::move(shared)), timer_(stream_.get_executor()), refuse_(refuse) {
    ++(refuse_ ? shared_->refusing : shared_->open);
  }
  ~Session() { --(refuse_ ? shared_->refusing : shared_->open); }
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  void start() {
    net::dispatch(stream_.get_executor(), [self = shared_from_this()] {
      if (!self->refuse_) return self->read();
      self->started_ = std::chrono::steady_clock::now();
      self->keep_alive_ = false;
      self->linger_ = true;
      Reply r = problem_reply(503, "/problems/busy", "Service Unavailable",
                              "the server has " + std::to_string(self->shared_->limits.max_connections) +
                                  " connections open (--max-connections); try again later");
      r.headers.emplace_back("Retry-After", "5");
      self->write(std::move(r));
    });
  }

 private:
  void read() {
    parser_.emplace();
    parser_->body_limit(shared_->limits.max_body_bytes);
    parser_->header_limit(static_cast<std::uint32_t>(shared_->limits.max_header_bytes));
    stream_.expires_after(shared_->limits.read_timeout);
    http::async_read(stream_, buffer_, *parser_, beast::bind_front_handler(&Session::on_read, shared_from_this()));
  }

  void on_read(beast::error_code ec, std::size_t) {
    started_ = std::chrono::steady_clock::now();
    if (ec == http::error::end_of_stream || ec == beast::error::timeout || ec == net::error::operation_aborted ||
        ec == net::error::connection_reset || ec == net::error::eof) {
      return close();
    }
    method_ = "-";
    target_ = "-";
    if (parser_->is_header_done()) {
      method_ = std::string(parser_->get().method_string());
      target_ = std::string(parser_->get().target());
      head_ = parser_->get().method() == http::verb::head;
    }
    if (ec) {
      // The rest of the request is unread: answer, then linger.
      keep_alive_ = false;
      linger_ = true;
      if (ec == http::error::body_limit) {
        return write(problem_reply(413, "/problems/payload-too-large", "Payload Too Large",
                                   "the request body exceeds the server's limit of " +
                                       std::to_string(shared_->limits.max_body_bytes >> 20) + " MiB (--max-body-mb)"));
      }
      if (ec == http::error::header_limit) {
        return write(problem_reply(431, "/problems/headers-too-large", "Request Header Fields Too Large",
                                   "the request's headers exceed " +
                                       std::to_string(shared_->limits.max_header_bytes >> 10) + " KiB"));
      }
      return write(problem_reply(400, "/problems/bad-request", "Bad Request", "malformed HTTP: " + ec.message()));
    }
    stream_.expires_never();
    HttpRequest request = parser_->release();
    keep_alive_ = request.keep_alive();
    auto self = shared_from_this();
    try {
      shared_->handler(std::move(request), [self](Reply reply) {
        net::post(self->stream_.get_executor(),
                  [self, reply = std::move(reply)]() mutable { self->write(std::move(reply)); });
      });
    } catch (const std::exception& e) {
      write(problem_reply(500, "/problems/internal", "Internal Server Error", e.what()));
    }
  }

  template <class Body>
  void prepare(http::response<Body>& res, const Reply& reply) {
    res.set(http::field::server, "umbra");
    if (!reply.content_type.empty()) res.set(http::field::content_type, reply.content_type);
    for (const auto& [name, value] : reply.headers) res.insert(name, value);
    res.keep_alive(keep_alive_);
  }

  void write(Reply reply) {
    status_ = reply.status;
    if (reply.events) return start_events(std::move(reply));
    // No body for HEAD (or for a status that has none), with the Content-Length the GET would have.
    const bool no_body = head_ || reply.status == 204 || reply.status == 304;
    if (!reply.file.empty()) {
      auto res = std::make_shared<http::response<http::file_body>>(static_cast<http::status>(reply.status), 11);
      beast::error_code ec;
      res->body().open(reply.file.c_str(), beast::file_mode::scan, ec);
      if (ec) return write(problem_reply(404, "/problems/no-such-file", "Not Found", "the file is gone"));
      prepare(*res, reply);
      res->prepare_payload();
      if (no_body) return send_headers_only(reply, res->body().size());
      return send(std::move(res));
    }
    if (no_body) return send_headers_only(reply, reply.status == 204 ? 0 : reply.body.size());
    auto res = std::make_shared<http::response<http::string_body>>(static_cast<http::status>(reply.status), 11);
    prepare(*res, reply);
    res->body() = std::move(reply.body);
    res->prepare_payload();
    send(std::move(res));
  }

  void send_headers_only(const Reply& reply, std::uint64_t length) {
    auto res = std::make_shared<http::response<http::empty_body>>(static_cast<http::status>(reply.status), 11);
    prepare(*res, reply);
    if (reply.status != 204 && reply.status != 304) res->content_length(length);
    send(std::move(res));
  }

  // The response in pieces, each under the write timeout: a timeout without progress, so that a
  // large file to a slow reader is not cut off while it still moves.
  template <class Body>
  void send(std::shared_ptr<http::response<Body>> res) {
    auto sr = std::make_shared<http::response_serializer<Body>>(*res);
    send_some(std::move(res), std::move(sr));
  }

  template <class Body>
  void send_some(std::shared_ptr<http::response<Body>> res, std::shared_ptr<http::response_serializer<Body>> sr) {
    stream_.expires_after(shared_->limits.write_timeout);
    auto& serializer = *sr;
    http::async_write_some(stream_, serializer,
                           [self = shared_from_this(), res = std::move(res), sr = std::move(sr)](
                               beast::error_code ec, std::size_t n) mutable {
                             self->bytes_ += n;
                             if (ec || sr->is_done()) return self->after_write(ec);
                             self->send_some(std::move(res), std::move(sr));
                           });
  }

  void after_write(beast::error_code ec) {
    shared_->log.line(method_, target_, status_, bytes_, elapsed_ms());
    bytes_ = 0;
    if (ec) return close();
    if (!keep_alive_) return linger_ ? linger() : close();
    head_ = false;
    read();
  }

  // Lingering close: no more to send; what the client still sends is read and dropped until it
  // closes, kLingerBytes have come or kLingerTime has passed.
  void linger() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    if (ec) return close();
    stream_.expires_after(kLingerTime);
    drain();
  }

  void drain() {
    stream_.async_read_some(net::buffer(scratch_), [self = shared_from_this()](beast::error_code ec, std::size_t n) {
      self->drained_ += n;
      if (ec || self->drained_ >= kLingerBytes) return self->close();
      self->drain();
    });
  }

  // Server-Sent Events: the header, then whatever `events` produces every 250 ms until it says
  // the stream is over; the connection closes after it.
  void start_events(Reply reply) {
    keep_alive_ = false;
    if (head_) return send_headers_only(reply, 0);
    events_ = std::move(reply.events);
    auto res = std::make_shared<http::response<http::empty_body>>(http::status::ok, 11);
    prepare(*res, reply);
    res->set(http::field::cache_control, "no-cache");
    res->keep_alive(false);
    auto sr = std::make_shared<http::response_serializer<http::empty_body>>(*res);
    stream_.expires_after(shared_->limits.write_timeout);
    http::async_write_header(stream_, *sr, [self = shared_from_this(), res, sr](beast::error_code ec, std::size_t) {
      if (ec) return self->close();
      self->next_events();
    });
  }

  void next_events() {
    auto text = std::make_shared<std::string>();
    const bool more = events_(*text);
    auto self = shared_from_this();
    auto after = [self, more, text](beast::error_code ec, std::size_t n) {
      self->bytes_ += n;
      if (ec || !more) {
        self->shared_->log.line(self->method_, self->target_, self->status_, self->bytes_, self->elapsed_ms());
        return self->close();
      }
      self->timer_.expires_after(std::chrono::milliseconds(250));
      self->timer_.async_wait([self](beast::error_code e) {
        if (e) return self->close();
        self->next_events();
      });
    };
    if (text->empty()) return after({}, 0);
    stream_.expires_after(shared_->limits.write_timeout);
    net::async_write(stream_, net::buffer(*text), after);
  }

  double elapsed_ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started_).count();
  }

  void close() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    stream_.socket().close(ec);
  }

  beast::tcp_stream stream_;
  std::shared_ptr<Shared> shared_;
  net::steady_timer timer_;
  bool refuse_ = false;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::function<bool(std::string&)> events_;
  bool keep_alive_ = true;
  bool head_ = false;    // the request is HEAD: headers only
  bool linger_ = false;  // the request was not read to its end
  std::array<char, 16384> scratch_{};
  std::size_t drained_ = 0;
  std::string method_, target_;
  unsigned status_ = 0;
  std::uint64_t bytes_ = 0;
  std::chrono::steady_clock::time_point started_;
};

}  // namespace

struct HttpServer::Impl : std::enable_shared_from_this<HttpServer::Impl> {
  net::io_context& io;
  tcp::acceptor acceptor;
  net::steady_timer backoff_timer;
  std::chrono::milliseconds backoff{0};
  std::shared_ptr<Shared> shared;

  Impl(net::io_context& context, const tcp::endpoint& endpoint, HttpLimits limits, Handler handler, std::ostream& log)
      : io(context), acceptor(net::make_strand(context)), backoff_timer(acceptor.get_executor()),
        shared(std::make_shared<Shared>(limits, std::move(handler), log)) {
    acceptor.open(endpoint.protocol());
    acceptor.set_option(net::socket_base::reuse_address(true));
    acceptor.bind(endpoint);
    acceptor.listen(net::socket_base::max_listen_connections);
  }

  void accept() {
    acceptor.async_accept(net::make_strand(io), [self = shared_from_this()](beast::error_code ec, tcp::socket socket) {
      if (ec == net::error::operation_aborted || !self->acceptor.is_open()) return;
      if (ec == net::error::no_descriptors || ec == net::error::no_buffer_space || ec == net::error::no_memory ||
          ec.value() == ENFILE) {
        return self->back_off(ec);
      }
      if (self->backoff.count() != 0) self->shared->log.note("accept: descriptors free again; accepting");
      self->backoff = std::chrono::milliseconds(0);
      if (!ec) self->start_session(std::move(socket));
      self->accept();
    });
  }

  // Out of descriptors: the connection waits in the backlog; accepting again at once would fail
  // again at once, so wait, 10 ms doubling up to 1 s, until a session has closed.
  void back_off(const beast::error_code& ec) {
    if (backoff.count() == 0) shared->log.note("accept: " + ec.message() + "; backing off");
    backoff = std::min(std::chrono::milliseconds(1000), std::max(std::chrono::milliseconds(10), backoff * 2));
    backoff_timer.expires_after(backoff);
    backoff_timer.async_wait([self = shared_from_this()](beast::error_code e) {
      if (e || !self->acceptor.is_open()) return;
      self->accept();
    });
  }

  void start_session(tcp::socket socket) {
    if (shared->open.load() < shared->limits.max_connections) {
      return std::make_shared<Session>(std::move(socket), shared, false)->start();
    }
    if (shared->refusing.load() < kMaxRefusing) {
      return std::make_shared<Session>(std::move(socket), shared, true)->start();
    }
    beast::error_code ignored;
    socket.close(ignored);
  }
};

HttpServer::HttpServer(net::io_context& io, const tcp::endpoint& endpoint, HttpLimits limits, Handler handler,
                       std::ostream& log)
    : impl_(std::make_shared<Impl>(io, endpoint, limits, std::move(handler), log)) {}

HttpServer::~HttpServer() = default;

tcp::endpoint HttpServer::local_endpoint() const { return impl_->acceptor.local_endpoint(); }

void HttpServer::start() { impl_->accept(); }

void HttpServer::stop() {
  net::post(impl_->acceptor.get_executor(), [impl = impl_] {
    beast::error_code ec;
    impl->acceptor.close(ec);
    impl->backoff_timer.cancel();
  });
}

}  // namespace umbra::serve
