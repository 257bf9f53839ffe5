// The HTTP/1.1 transport of screener-server (Boost.Beast over Asio): an
// acceptor and one connection object per client, each on its own strand,
// driven by a thread pool over one io_context. Requests are handed to a
// Handler as plain values; the handler runs on a pool thread and answers
// through its reply at once or later, from any thread (a turn answers from
// the store's commit thread once its write is durable), so no pool thread
// waits on the disk. The reply is carried back to the connection's strand.
//
// Limits: request headers (header_limit, 431 when exceeded), body
// (body_limit, 413), a read timeout per request (the connection is closed
// when a client is too slow), a cap on open connections (over it a new
// connection gets 503 and is closed), with a small reserve over the cap for
// operators' probes: a connection in the reserve is served one GET /healthz
// or /readyz and closed (any other request on it gets 503), so probes
// still answer when clients hold every connection. Keep-alive is honoured
// (not on a reserve connection).
//
// Shutdown() (safe from any thread and from a signal handler's posted
// callback) stops accepting, lets requests in flight finish and be answered
// (with Connection: close), closes idle connections, and makes Run() return
// when every connection is gone or after drain_timeout_ms.
//
// Optional TLS: tls_cert and tls_key (PEM files) switch every connection to
// HTTPS (OpenSSL through Beast's ssl_stream).
//
// Thread-safety: Create/Run/Shutdown as documented; the handler must be
// thread-safe (different connections call it concurrently).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/status.h"

namespace screener::server {

struct HttpRequest {
  std::string method;                          // "GET", "POST", ...
  std::string target;                          // path and query, e.g. "/v1/sessions?limit=5"
  std::map<std::string, std::string> headers;  // names lower-cased
  std::string body;
  std::string remote;  // peer address
  // The header value, or "" when absent (`name` lower-case).
  std::string Header(const std::string& name) const {
    auto it = headers.find(name);
    return it == headers.end() ? std::string() : it->second;
  }
};

struct HttpResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;  // extra headers
};

// Sends the answer to one request: call it exactly once, from any thread.
using HttpReply = std::function<void(HttpResponse)>;
// Answers a request through `reply`, before returning or later. It runs on a
// pool thread and should not block there for long.
using HttpHandler = std::function<void(HttpRequest, HttpReply)>;
// Called for requests the transport answers itself (413, 431, 400, 503),
// for logs and metrics: (status, reason).
using TransportEvent = std::function<void(int, const std::string&)>;

struct HttpServerOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 8080;  // 0: an ephemeral port (see HttpServer::port())
  int threads = 2;
  std::size_t body_limit = std::size_t{64} * 1024;
  std::size_t header_limit = std::size_t{16} * 1024;
  int read_timeout_ms = 10000;
  int max_connections = 512;
  // Connections over max_connections kept for GET /healthz and /readyz
  // (see the header comment); 0: none.
  int probe_reserve = 8;
  int drain_timeout_ms = 10000;
  std::string tls_cert, tls_key;  // both or neither
};

class HttpServer {
 public:
  // Binds and listens. Errors: kInvalidArgument (bad address, one TLS file
  // without the other, unreadable certificate or key), kUnavailable (the port
  // cannot be bound).
  static Result<std::unique_ptr<HttpServer>> Create(const HttpServerOptions& options,
                                                    HttpHandler handler,
                                                    TransportEvent on_transport_error = {});
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  std::uint16_t port() const;
  bool tls() const;
  // Runs the pool (options.threads threads, the caller's included) until
  // Shutdown() has drained the connections.
  void Run();
  void Shutdown();
  // Open connections now.
  int connections() const;

  struct Impl;  // opaque (the transport's internals)

 private:
  explicit HttpServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The RFC 9457 problem+json response: {"type","title","status","detail"}.
HttpResponse Problem(int status, const std::string& title, const std::string& detail,
                     const std::string& type = "about:blank");

}  // namespace screener::server
