// A small synchronous HTTP/1.1 client for the screening server (Boost.Beast
// over Asio; plain TCP, or TLS through OpenSSL).
//
// One HttpClient talks to one server over at most one connection, which it
// keeps open between requests (keep-alive) and reopens when the server closed
// it. Every step (connect, TLS handshake, writing a request and reading its
// answer) is bounded by HttpClientOptions::timeout_ms. The bearer token, when
// set, goes with every request. Answers 429 Too Many Requests are retried
// after the server's Retry-After.
//
// Errors are values: Send() returns the server's answer whatever its status
// (2xx or not) and a non-OK Status only when no answer was obtained:
//   kUnavailable  the server could not be reached: the name did not resolve,
//                 or the TCP connection was refused or timed out. The message
//                 is "cannot connect to http://HOST:PORT: <reason>". Nothing
//                 else produces kUnavailable, so callers may map it to "server
//                 unreachable" (the `screener` command's exit code 3).
//   kIOError      connected, but no usable answer: the TLS handshake or the
//                 certificate check failed, the connection broke, the answer
//                 did not come within timeout_ms, or it was not valid HTTP.
// ResponseStatus() turns a non-2xx answer into a Status (see there).
//
// Thread-safety: an HttpClient is not thread-safe; use one per thread.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "common/status.h"

namespace screener::client {

// Where the server is: "http://HOST:PORT" or "https://HOST:PORT".
struct ServerUrl {
  bool tls = false;
  std::string host;  // a name or an IP literal (IPv6 without the brackets)
  std::uint16_t port = 0;
  // "http://HOST:PORT" (IPv6 literals in brackets), as given to ParseServerUrl.
  std::string ToString() const;
};

// Parses a server URL: scheme http or https (lower or upper case), a host
// (name, IPv4, or bracketed IPv6), an optional ":PORT" (1..65535; default 80
// for http, 443 for https) and an optional trailing "/". Anything else (a
// path, a query, user info, another scheme) is kInvalidArgument with the
// message "expected http://HOST:PORT or https://HOST:PORT, got '<text>'".
Result<ServerUrl> ParseServerUrl(std::string_view text);

// An RFC 9457 problem document (application/problem+json), as the server
// sends with every error.
struct HttpProblem {
  std::string type;
  std::string title;
  int status = 0;  // 0 when the document has none
  std::string detail;
};

// The problem in an error answer's body, or nullopt when the body is not a
// JSON object with a string "title" or "detail" (whatever the content type,
// so a proxy's JSON error still reads well; a non-JSON body is nullopt).
std::optional<HttpProblem> ParseProblem(std::string_view body);

struct HttpResponse {
  int status = 0;
  std::string body;
  std::map<std::string, std::string> headers;  // names lower-cased
  // The header `name` (lower-case), or "" when absent.
  std::string Header(const std::string& name) const;
};

// A non-OK Status for an answer that is not 2xx (OK for 2xx), so commands
// can stop on it. `what` names the request in the message (e.g.
// "POST /v1/sessions"). The message carries the problem's detail when the
// body has one. Codes:
//   401, 403          kFailedPrecondition, "the server refused the token (...)"
//   400, 413, 422     kInvalidArgument
//   404               kNotFound
//   409, 429, other 4xx  kFailedPrecondition
//   5xx               kIOError (the server failed)
// Never kUnavailable (reserved for "unreachable", see above). reason(): the
// last path segment of the problem's type ("question-not-askable"), "" for
// about:blank or no problem body.
Status ResponseStatus(const HttpResponse& response, std::string_view what);

struct HttpClientOptions {
  // Sent as "Authorization: Bearer <token>" on every request; empty: no header.
  std::string bearer_token;
  // Bound on each of: connecting, the TLS handshake, and one request (write
  // and read of the answer). Default 10 s: far above the server's latency on
  // a LAN, short enough that a stuck server is reported. Must be >= 1.
  int timeout_ms = 10000;
  // TLS only: accept any certificate and host name. For tests and
  // self-signed development servers; never for real data.
  bool insecure = false;
  // TLS only: PEM file of CA certificates to verify the server against;
  // empty (default): the system's trust store. The host name (or IP address)
  // is checked against the certificate either way unless `insecure`.
  std::string ca_file;
  // How often a 429 answer is retried (after Retry-After seconds, at most
  // max_retry_wait_ms each) before it is returned. Default 5.
  int max_429_retries = 5;
  int max_retry_wait_ms = 5000;
  // Sleeps for the given milliseconds (429 waits). Empty (default): the
  // thread sleeps. Tests inject a fake.
  std::function<void(int)> sleep_ms;
  std::string user_agent = "screener-client/1";
};

class HttpClient {
 public:
  // Prepares a client for `url` (does not connect yet). kInvalidArgument:
  // options.timeout_ms < 1, or the CA file cannot be loaded (the message
  // names it).
  static Result<std::unique_ptr<HttpClient>> Create(const ServerUrl& url,
                                                    const HttpClientOptions& options);
  ~HttpClient();
  HttpClient(const HttpClient&) = delete;
  HttpClient& operator=(const HttpClient&) = delete;

  // Sends `method` `target` (a path with an optional query, e.g.
  // "/v1/sessions?limit=5"); a non-empty `json_body` goes as
  // application/json. Returns the answer whatever its status (see the file
  // comment for the errors). When a reused keep-alive connection turns out
  // to have been closed by the server before any answer byte arrived, the
  // request is sent once more on a new connection (the server closes idle
  // connections; it has not seen the request then).
  Result<HttpResponse> Send(std::string_view method, const std::string& target,
                            const std::string& json_body = "");

  const ServerUrl& url() const;
  // Connections opened so far (1 for any number of requests while the
  // server keeps the connection alive).
  int connections_opened() const;

 private:
  struct Impl;
  explicit HttpClient(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace screener::client
