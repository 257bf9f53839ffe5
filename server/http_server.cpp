#include "server/http_server.h"

#include <algorithm>
#include <atomic>
#include <boost/asio.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/version.hpp>
#include <chrono>
#include <optional>
#include <string_view>
#include <thread>
#include <vector>

#include "common/api/v1.h"
#include "common/mutex.h"

namespace screener::server {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
namespace ssl = net::ssl;
using tcp = net::ip::tcp;

// What an accepted connection may do, from the open connections at accept.
enum class Admit {
  kFull,       // under max_connections: any request, keep-alive
  kProbeOnly,  // in the probe reserve: one GET /healthz or /readyz, then closed
  kReject,     // over both: 503 and closed
};

// The reason phrases RFC 9110 renamed, where Beast still sends the old
// ones (so the status line and the problem title agree); nullptr: Beast's.
const char* Rfc9110Reason(int status) {
  switch (status) {
    case 413:
      return "Content Too Large";  // Beast: "Payload Too Large" (RFC 7231)
    case 422:
      return "Unprocessable Content";  // Beast: "Unprocessable Entity"
    default:
      return nullptr;
  }
}

// Whether a request is an operator's probe, which the reserve serves.
bool IsProbe(std::string_view method, std::string_view target) {
  const std::string_view path = target.substr(0, target.find('?'));
  return (method == "GET" || method == "HEAD") && (path == "/healthz" || path == "/readyz");
}

class ConnectionBase : public std::enable_shared_from_this<ConnectionBase> {
 public:
  virtual ~ConnectionBase() = default;
  virtual void CloseIfIdle() = 0;
};

}  // namespace

HttpResponse Problem(int status, const std::string& title, const std::string& detail,
                     const std::string& type) {
  HttpResponse r;
  r.status = status;
  r.content_type = "application/problem+json";
  r.body = api::ToJson(api::ProblemBody{type, title, status, detail});
  return r;
}

struct HttpServer::Impl {
  HttpServerOptions options;
  HttpHandler handler;
  TransportEvent on_transport;
  net::io_context ioc;
  std::optional<ssl::context> tls;
  tcp::acceptor acceptor{ioc};
  net::steady_timer drain_timer{ioc};
  std::chrono::steady_clock::time_point drain_deadline;
  std::atomic<int> connections{0};
  std::atomic<bool> stopping{false};
  Mutex mu;
  // Every connection made (expired ones pruned on accept), for the drain.
  std::vector<std::weak_ptr<ConnectionBase>> live GUARDED_BY(mu);
  std::uint16_t port = 0;

  void Transport(int status, const std::string& what) {
    if (on_transport) on_transport(status, what);
  }
  void Accept();
  void DrainTick();
};

namespace {

template <class Stream>
class Connection final : public ConnectionBase {
 public:
  template <class... Args>
  Connection(HttpServer::Impl* srv, Admit admit, Args&&... args)
      : srv_(srv), stream_(std::forward<Args>(args)...), admit_(admit) {
    ++srv_->connections;
  }
  ~Connection() override { --srv_->connections; }

  void Start() {
    if constexpr (std::is_same_v<Stream, beast::ssl_stream<beast::tcp_stream>>) {
      beast::get_lowest_layer(stream_).expires_after(Timeout());
      stream_.async_handshake(ssl::stream_base::server, [self = Self()](beast::error_code ec) {
        if (ec) return;  // a failed handshake just closes
        self->Begin();
      });
    } else {
      Begin();
    }
  }

  void CloseIfIdle() override {
    net::post(stream_.get_executor(), [self = Self()] {
      if (!self->busy_) beast::get_lowest_layer(self->stream_).cancel();
    });
  }

 private:
  std::shared_ptr<Connection> Self() {
    return std::static_pointer_cast<Connection>(shared_from_this());
  }
  std::chrono::milliseconds Timeout() const {
    return std::chrono::milliseconds(srv_->options.read_timeout_ms);
  }

  void Begin() {
    if (admit_ == Admit::kReject) return RefuseAtCap();
    Read();
  }

  // The peer's address, asked of the socket once per connection.
  const std::string& Remote() {
    if (!remote_) {
      beast::error_code ec;
      const auto ep = beast::get_lowest_layer(stream_).socket().remote_endpoint(ec);
      remote_ = ec ? std::string() : ep.address().to_string();
    }
    return *remote_;
  }

  void RefuseAtCap() {
    srv_->Transport(503, "connection cap reached");
    Send(Problem(503, "Service Unavailable", "too many open connections"), false);
  }

  void Read() {
    if (srv_->stopping) return Close();
    parser_.emplace();
    parser_->header_limit(static_cast<std::uint32_t>(srv_->options.header_limit));
    parser_->body_limit(srv_->options.body_limit);
    beast::get_lowest_layer(stream_).expires_after(Timeout());
    http::async_read(stream_, buffer_, *parser_,
                     [self = Self()](beast::error_code ec, std::size_t) { self->OnRead(ec); });
  }

  void OnRead(beast::error_code ec) {
    if (ec == http::error::end_of_stream || ec == net::error::operation_aborted ||
        ec == beast::error::timeout || ec == net::error::eof || ec == net::error::connection_reset)
      return Close();
    if (ec == http::error::body_limit) {
      srv_->Transport(413, "body limit");
      return Send(
          Problem(413, "Content Too Large",
                  "request body exceeds " + std::to_string(srv_->options.body_limit) + " bytes"),
          false);
    }
    if (ec == http::error::header_limit) {
      srv_->Transport(431, "header limit");
      return Send(Problem(431, "Request Header Fields Too Large",
                          "request headers exceed " + std::to_string(srv_->options.header_limit) +
                              " bytes"),
                  false);
    }
    if (ec) {
      if (ec.category() == http::make_error_code(http::error::bad_target).category() ||
          ec == http::error::partial_message) {
        srv_->Transport(400, ec.message());
        return Send(Problem(400, "Bad Request", "malformed HTTP request: " + ec.message()), false);
      }
      return Close();
    }
    busy_ = true;
    const auto& req = parser_->get();
    const auto method = req.method_string();
    const auto target = req.target();
    if (admit_ == Admit::kProbeOnly && !IsProbe(std::string_view(method.data(), method.size()),
                                                std::string_view(target.data(), target.size())))
      return RefuseAtCap();
    HttpRequest r;
    r.method = std::string(req.method_string());
    r.target = std::string(req.target());
    for (const auto& f : req) {
      std::string name(f.name_string());
      std::transform(name.begin(), name.end(), name.begin(),
                     [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      r.headers[name] = std::string(f.value());
    }
    r.body = req.body();
    r.remote = Remote();
    const bool keep = req.keep_alive() && admit_ == Admit::kFull;
    const bool head = req.method() == http::verb::head;
    // The answer comes back to this connection's strand (at once when the
    // handler answers on this thread).
    HttpReply reply = [self = Self(), keep, head](HttpResponse out) {
      net::dispatch(self->stream_.get_executor(), [self, out = std::move(out), keep, head] {
        self->Send(out, keep && !self->srv_->stopping, head);
      });
    };
    try {
      srv_->handler(std::move(r), reply);
    } catch (const std::exception& e) {
      reply(Problem(500, "Internal Server Error", "the request could not be handled"));
    }
  }

  // `head`: the answer to a HEAD request: the headers, Content-Length the
  // body's, and no body (RFC 9110, 9.3.2).
  void Send(const HttpResponse& out, bool keep, bool head = false) {
    busy_ = true;
    res_ = {};
    res_.version(11);
    res_.result(static_cast<http::status>(out.status));
    if (const char* phrase = Rfc9110Reason(out.status)) res_.reason(phrase);
    res_.set(http::field::server, "screener-server");
    res_.set(http::field::content_type, out.content_type);
    for (const auto& [k, v] : out.headers) res_.set(k, v);
    res_.keep_alive(keep);
    if (head) {
      res_.content_length(out.body.size());
    } else {
      res_.body() = out.body;
      res_.prepare_payload();
    }
    beast::get_lowest_layer(stream_).expires_after(Timeout());
    http::async_write(stream_, res_, [self = Self(), keep](beast::error_code ec, std::size_t) {
      self->busy_ = false;
      if (ec || !keep) return self->Close();
      self->Read();
    });
  }

  void Close() {
    beast::error_code ec;
    if constexpr (std::is_same_v<Stream, beast::ssl_stream<beast::tcp_stream>>) {
      beast::get_lowest_layer(stream_).expires_after(std::chrono::seconds(2));
      stream_.async_shutdown([self = Self()](beast::error_code) {
        beast::error_code ec2;
        beast::get_lowest_layer(self->stream_).socket().close(ec2);
      });
    } else {
      stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
      stream_.socket().close(ec);
    }
  }

  HttpServer::Impl* srv_;
  Stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  http::response<http::string_body> res_;
  Admit admit_ = Admit::kFull;
  bool busy_ = false;
  std::optional<std::string> remote_;  // see Remote()
};

}  // namespace

void HttpServer::Impl::Accept() {
  acceptor.async_accept(net::make_strand(ioc), [this](beast::error_code ec, tcp::socket socket) {
    if (ec) {
      if (!stopping && acceptor.is_open()) Accept();
      return;
    }
    if (stopping) return;
    const int open = connections.load();
    const Admit admit = open < options.max_connections                           ? Admit::kFull
                        : open < options.max_connections + options.probe_reserve ? Admit::kProbeOnly
                                                                                 : Admit::kReject;
    std::shared_ptr<ConnectionBase> c;
    if (tls) {
      auto conn = std::make_shared<Connection<beast::ssl_stream<beast::tcp_stream>>>(
          this, admit, std::move(socket), *tls);
      conn->Start();
      c = conn;
    } else {
      auto conn = std::make_shared<Connection<beast::tcp_stream>>(this, admit, std::move(socket));
      conn->Start();
      c = conn;
    }
    {
      MutexLock lock(&mu);
      live.erase(std::remove_if(live.begin(), live.end(), [](auto& w) { return w.expired(); }),
                 live.end());
      live.push_back(c);
    }
    Accept();
  });
}

void HttpServer::Impl::DrainTick() {
  if (connections.load() == 0 || std::chrono::steady_clock::now() >= drain_deadline) {
    ioc.stop();
    return;
  }
  {
    MutexLock lock(&mu);
    for (auto& w : live)
      if (auto c = w.lock()) c->CloseIfIdle();
  }
  drain_timer.expires_after(std::chrono::milliseconds(20));
  drain_timer.async_wait([this](beast::error_code) { DrainTick(); });
}

HttpServer::HttpServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
HttpServer::~HttpServer() = default;

Result<std::unique_ptr<HttpServer>> HttpServer::Create(const HttpServerOptions& options,
                                                       HttpHandler handler,
                                                       TransportEvent on_transport_error) {
  if (options.threads < 1) return Status::InvalidArgument("--threads must be >= 1");
  if (options.tls_cert.empty() != options.tls_key.empty())
    return Status::InvalidArgument("TLS needs both --tls-cert and --tls-key");
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->handler = std::move(handler);
  impl->on_transport = std::move(on_transport_error);
  beast::error_code ec;
  const auto address = net::ip::make_address(options.host, ec);
  if (ec)
    return Status::InvalidArgument("bad listen address '" + options.host + "': " + ec.message());
  if (!options.tls_cert.empty()) {
    try {
      impl->tls.emplace(ssl::context::tls_server);
      impl->tls->set_options(ssl::context::default_workarounds | ssl::context::no_sslv2 |
                             ssl::context::no_sslv3 | ssl::context::no_tlsv1 |
                             ssl::context::no_tlsv1_1);
      impl->tls->use_certificate_chain_file(options.tls_cert);
      impl->tls->use_private_key_file(options.tls_key, ssl::context::pem);
    } catch (const std::exception& e) {
      return Status::InvalidArgument("TLS certificate or key (" + options.tls_cert + ", " +
                                     options.tls_key + "): " + e.what());
    }
  }
  const tcp::endpoint endpoint(address, options.port);
  impl->acceptor.open(endpoint.protocol(), ec);
  if (!ec) impl->acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) impl->acceptor.bind(endpoint, ec);
  if (!ec) impl->acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec)
    return Status::Unavailable("cannot listen on " + options.host + ":" +
                               std::to_string(options.port) + ": " + ec.message());
  impl->port = impl->acceptor.local_endpoint().port();
  impl->Accept();
  return std::unique_ptr<HttpServer>(new HttpServer(std::move(impl)));
}

std::uint16_t HttpServer::port() const { return impl_->port; }
bool HttpServer::tls() const { return impl_->tls.has_value(); }
int HttpServer::connections() const { return impl_->connections.load(); }

void HttpServer::Run() {
  std::vector<std::thread> pool;
  for (int i = 1; i < impl_->options.threads; ++i) pool.emplace_back([this] { impl_->ioc.run(); });
  impl_->ioc.run();
  for (auto& t : pool) t.join();
}

void HttpServer::Shutdown() {
  net::post(impl_->ioc, [impl = impl_.get()] {
    if (impl->stopping.exchange(true)) return;
    beast::error_code ec;
    impl->acceptor.close(ec);
    impl->drain_deadline = std::chrono::steady_clock::now() +
                           std::chrono::milliseconds(impl->options.drain_timeout_ms);
    impl->DrainTick();
  });
}

}  // namespace screener::server
