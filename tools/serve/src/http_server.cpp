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

struct Shared {
  HttpLimits limits;
  Handler handler;
  RequestLog log;
  Shared(HttpLimits l, Handler h, std::ostream& out) : limits(l), handler(std::move(h)), log(out) {}
};

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, std::shared_ptr<Shared> shared)
      : stream_(std::move(socket)), shared_(std::move(shared)), timer_(stream_.get_executor()) {}

  void start() { net::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->read(); }); }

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
    }
    if (ec == http::error::body_limit) {
      keep_alive_ = false;
      return write(problem_reply(413, "/problems/payload-too-large", "Payload Too Large",
                                 "the request body exceeds the server's limit of " +
                                     std::to_string(shared_->limits.max_body_bytes >> 20) + " MiB (--max-body-mb)"));
    }
    if (ec == http::error::header_limit) {
      keep_alive_ = false;
      return write(problem_reply(431, "/problems/headers-too-large", "Request Header Fields Too Large",
                                 "the request's headers exceed " +
                                     std::to_string(shared_->limits.max_header_bytes >> 10) + " KiB"));
    }
    if (ec) {
      keep_alive_ = false;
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
    res.set(http::field::content_type, reply.content_type);
    for (const auto& [name, value] : reply.headers) res.set(name, value);
    res.keep_alive(keep_alive_);
  }

  void write(Reply reply) {
    status_ = reply.status;
    if (reply.events) return start_events(std::move(reply));
    if (!reply.file.empty()) {
      auto res = std::make_shared<http::response<http::file_body>>(static_cast<http::status>(reply.status), 11);
      beast::error_code ec;
      res->body().open(reply.file.c_str(), beast::file_mode::scan, ec);
      if (ec) return write(problem_reply(404, "/problems/no-such-file", "Not Found", "the file is gone"));
      prepare(*res, reply);
      res->prepare_payload();
      bytes_ = res->body().size();
      http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code e, std::size_t) {
        self->after_write(e);
      });
      return;
    }
    auto res = std::make_shared<http::response<http::string_body>>(static_cast<http::status>(reply.status), 11);
    prepare(*res, reply);
    res->body() = std::move(reply.body);
    res->prepare_payload();
    bytes_ = res->body().size();
    http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code e, std::size_t) {
      self->after_write(e);
    });
  }

  void after_write(beast::error_code ec) {
    shared_->log.line(method_, target_, status_, bytes_, elapsed_ms());
    if (ec || !keep_alive_) return close();
    read();
  }

  // Server-Sent Events: the header, then whatever `events` produces every 250 ms until it says
  // the stream is over; the connection closes after it.
  void start_events(Reply reply) {
    keep_alive_ = false;
    events_ = std::move(reply.events);
    auto res = std::make_shared<http::response<http::empty_body>>(http::status::ok, 11);
    prepare(*res, reply);
    res->set(http::field::cache_control, "no-cache");
    res->keep_alive(false);
    auto sr = std::make_shared<http::response_serializer<http::empty_body>>(*res);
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
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::function<bool(std::string&)> events_;
  bool keep_alive_ = true;
  std::string method_, target_;
  unsigned status_ = 0;
  std::uint64_t bytes_ = 0;
  std::chrono::steady_clock::time_point started_;
};

}  // namespace

struct HttpServer::Impl : std::enable_shared_from_this<HttpServer::Impl> {
  net::io_context& io;
  tcp::acceptor acceptor;
  std::shared_ptr<Shared> shared;

  Impl(net::io_context& context, const tcp::endpoint& endpoint, HttpLimits limits, Handler handler, std::ostream& log)
      : io(context), acceptor(net::make_strand(context)),
        shared(std::make_shared<Shared>(limits, std::move(handler), log)) {
    acceptor.open(endpoint.protocol());
    acceptor.set_option(net::socket_base::reuse_address(true));
    acceptor.bind(endpoint);
    acceptor.listen(net::socket_base::max_listen_connections);
  }

  void accept() {
    acceptor.async_accept(net::make_strand(io), [self = shared_from_this()](beast::error_code ec, tcp::socket socket) {
      if (ec == net::error::operation_aborted || !self->acceptor.is_open()) return;
      if (!ec) std::make_shared<Session>(std::move(socket), self->shared)->start();
      self->accept();
    });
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
  });
}

}  // namespace umbra::serve
