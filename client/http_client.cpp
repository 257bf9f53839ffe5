#include "client/http_client.h"

#include <algorithm>
#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>
#include <cctype>
#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>
#include <utility>

namespace screener::client {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
namespace ssl = net::ssl;
using tcp = net::ip::tcp;

// Largest answer body accepted (the bundle manifest is the largest, a few
// hundred KiB); a bigger one is a broken or hostile server.
constexpr std::uint64_t kMaxResponseBody = 32ull * 1024 * 1024;
// Wait before retrying a 429 that carries no usable Retry-After.
constexpr int kDefaultRetryWaitMs = 1000;

std::string ToLower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

Status BadUrl(std::string_view text) {
  return Status::InvalidArgument("expected http://HOST:PORT or https://HOST:PORT, got '" +
                                 std::string(text) + "'");
}

bool IsHostNameChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' || c == '_';
}

bool IsIpv6Char(char c) {
  return std::isxdigit(static_cast<unsigned char>(c)) || c == ':' || c == '.';
}

bool IsIpLiteral(const std::string& host) {
  beast::error_code ec;
  (void)net::ip::make_address(host, ec);
  return !ec;
}

// Runs one asynchronous operation to completion on `ioc` and returns its
// error: the synchronous facade over Beast's async operations, which (unlike
// the synchronous ones) honour tcp_stream's expiry and so give timeouts.
template <class Start>
beast::error_code RunOne(net::io_context& ioc, Start&& start) {
  beast::error_code result = net::error::would_block;
  start([&result](beast::error_code ec, auto&&...) { result = ec; });
  ioc.restart();
  ioc.run();
  return result;
}

// Errors of a reused connection that the server had already closed.
bool IsStaleConnection(const beast::error_code& ec) {
  return ec == http::error::end_of_stream || ec == net::error::eof ||
         ec == net::error::connection_reset || ec == net::error::broken_pipe ||
         ec == net::error::connection_aborted || ec == ssl::error::stream_truncated;
}

}  // namespace

// ---------------------------------------------------------------- ServerUrl

std::string ServerUrl::ToString() const {
  const bool v6 = host.find(':') != std::string::npos;
  return std::string(tls ? "https://" : "http://") + (v6 ? "[" + host + "]" : host) + ":" +
         std::to_string(port);
}

Result<ServerUrl> ParseServerUrl(std::string_view text) {
  ServerUrl url;
  const std::size_t sep = text.find("://");
  if (sep == std::string_view::npos) return BadUrl(text);
  const std::string scheme = ToLower(text.substr(0, sep));
  if (scheme == "http") {
    url.tls = false;
  } else if (scheme == "https") {
    url.tls = true;
  } else {
    return BadUrl(text);
  }
  std::string_view rest = text.substr(sep + 3);
  if (!rest.empty() && rest.back() == '/') rest.remove_suffix(1);
  if (rest.empty() || rest.find_first_of("/?#@ ") != std::string_view::npos) return BadUrl(text);
  std::string_view host, port;
  if (rest.front() == '[') {
    const std::size_t close = rest.find(']');
    if (close == std::string_view::npos) return BadUrl(text);
    host = rest.substr(1, close - 1);
    if (host.empty() || !std::all_of(host.begin(), host.end(), IsIpv6Char)) return BadUrl(text);
    std::string_view after = rest.substr(close + 1);
    if (!after.empty()) {
      if (after.front() != ':') return BadUrl(text);
      port = after.substr(1);
      if (port.empty()) return BadUrl(text);
    }
  } else {
    const std::size_t colon = rest.find(':');
    host = rest.substr(0, colon);
    if (colon != std::string_view::npos) {
      port = rest.substr(colon + 1);
      if (port.empty()) return BadUrl(text);
    }
    if (host.empty() || !std::all_of(host.begin(), host.end(), IsHostNameChar)) return BadUrl(text);
  }
  url.host = std::string(host);
  if (port.empty()) {
    url.port = url.tls ? 443 : 80;
  } else {
    if (port.size() > 5 || !std::all_of(port.begin(), port.end(), [](char c) {
          return std::isdigit(static_cast<unsigned char>(c));
        }))
      return BadUrl(text);
    const int p = std::stoi(std::string(port));
    if (p < 1 || p > 65535) return BadUrl(text);
    url.port = static_cast<std::uint16_t>(p);
  }
  return url;
}

// ---------------------------------------------------------------- problems

std::optional<HttpProblem> ParseProblem(std::string_view body) {
  const nlohmann::json j = nlohmann::json::parse(body, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return std::nullopt;
  const auto str = [&j](const char* key) {
    auto it = j.find(key);
    return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
  };
  HttpProblem p;
  p.type = str("type");
  p.title = str("title");
  p.detail = str("detail");
  if (p.title.empty() && p.detail.empty()) return std::nullopt;
  if (auto it = j.find("status"); it != j.end() && it->is_number_integer())
    p.status = it->get<int>();
  return p;
}

std::string HttpResponse::Header(const std::string& name) const {
  auto it = headers.find(name);
  return it == headers.end() ? std::string() : it->second;
}

Status ResponseStatus(const HttpResponse& response, std::string_view what) {
  const int s = response.status;
  if (s >= 200 && s < 300) return Status::Ok();
  const std::optional<HttpProblem> problem = ParseProblem(response.body);
  std::string reason(problem && !problem->title.empty()
                         ? problem->title
                         : std::string(http::obsolete_reason(static_cast<http::status>(s))));
  std::string summary = std::to_string(s) + " " + reason;
  if (problem && !problem->detail.empty()) summary += ": " + problem->detail;
  if (s == 401 || s == 403)
    return Status::FailedPrecondition("the server refused the token (" + summary + ")");
  const std::string message = std::string(what) + ": " + summary;
  // The problem type's last segment ("question-not-askable") as reason().
  const std::string type = problem ? problem->type : "";
  const std::string why =
      type.find('/') == std::string::npos ? "" : type.substr(type.rfind('/') + 1);
  if (s == 400 || s == 413 || s == 422) return Status::InvalidArgument(message).WithReason(why);
  if (s == 404) return Status::NotFound(message).WithReason(why);
  if (s >= 500) return Status::IOError(message).WithReason(why);
  return Status::FailedPrecondition(message).WithReason(why);
}

// ---------------------------------------------------------------- HttpClient

struct HttpClient::Impl {
  ServerUrl url;
  HttpClientOptions options;
  net::io_context ioc;
  std::unique_ptr<ssl::context> tls_context;  // https only
  // At most one of these is set while connected.
  std::unique_ptr<beast::tcp_stream> plain;
  std::unique_ptr<beast::ssl_stream<beast::tcp_stream>> secure;
  beast::flat_buffer buffer;
  int opened = 0;

  bool connected() const { return plain || secure; }
  std::chrono::milliseconds timeout() const {
    return std::chrono::milliseconds(options.timeout_ms);
  }
  std::string host_header() const {
    const std::string u = url.ToString();
    return u.substr(u.find("://") + 3);
  }

  void Close() {
    beast::error_code ec;
    if (secure) {
      beast::get_lowest_layer(*secure).socket().shutdown(tcp::socket::shutdown_both, ec);
      beast::get_lowest_layer(*secure).close();
    }
    if (plain) {
      plain->socket().shutdown(tcp::socket::shutdown_both, ec);
      plain->close();
    }
    secure.reset();
    plain.reset();
    buffer.clear();
  }

  Status Connect() {
    Close();
    const std::string where = "cannot connect to " + url.ToString() + ": ";
    tcp::resolver resolver(ioc);
    beast::error_code ec;
    // Resolution is synchronous: instant for IP literals; a name goes
    // through the system resolver, outside timeout_ms.
    const tcp::resolver::results_type endpoints =
        resolver.resolve(url.host, std::to_string(url.port), ec);
    if (ec) return Status::Unavailable(where + ec.message());
    beast::tcp_stream* tcp_layer = nullptr;
    if (url.tls) {
      secure = std::make_unique<beast::ssl_stream<beast::tcp_stream>>(ioc, *tls_context);
      tcp_layer = &beast::get_lowest_layer(*secure);
    } else {
      plain = std::make_unique<beast::tcp_stream>(ioc);
      tcp_layer = plain.get();
    }
    tcp_layer->expires_after(timeout());
    ec = RunOne(ioc, [&](auto handler) { tcp_layer->async_connect(endpoints, handler); });
    if (ec) {
      Close();
      if (ec == beast::error::timeout)
        return Status::Unavailable(where + "timed out after " + std::to_string(options.timeout_ms) +
                                   " ms");
      return Status::Unavailable(where + ec.message());
    }
    tcp_layer->socket().set_option(tcp::no_delay(true), ec);
    ++opened;
    if (!secure) return Status::Ok();
    if (!options.insecure) {
      secure->set_verify_mode(ssl::verify_peer);
      secure->set_verify_callback(ssl::host_name_verification(url.host));
    } else {
      secure->set_verify_mode(ssl::verify_none);
    }
    if (!IsIpLiteral(url.host))
      (void)SSL_set_tlsext_host_name(secure->native_handle(), url.host.c_str());
    tcp_layer->expires_after(timeout());
    ec = RunOne(ioc,
                [&](auto handler) { secure->async_handshake(ssl::stream_base::client, handler); });
    if (ec) {
      Close();
      std::string why = ec == beast::error::timeout
                            ? "timed out after " + std::to_string(options.timeout_ms) + " ms"
                            : ec.message();
      return Status::IOError("TLS handshake with " + url.ToString() + " failed: " + why +
                             (options.ca_file.empty() && !options.insecure
                                  ? " (a self-signed server needs --cacert FILE)"
                                  : ""));
    }
    return Status::Ok();
  }

  // One write and read on the open connection. *got_answer tells whether any
  // byte of an answer arrived (false: the server may not have seen it).
  template <class Stream>
  beast::error_code Exchange(Stream& stream, http::request<http::string_body>& req,
                             http::response_parser<http::string_body>& parser, bool* got_answer) {
    beast::tcp_stream& tcp_layer = beast::get_lowest_layer(stream);
    tcp_layer.expires_after(timeout());
    beast::error_code ec =
        RunOne(ioc, [&](auto handler) { http::async_write(stream, req, handler); });
    *got_answer = false;
    if (ec) return ec;
    ec = RunOne(ioc, [&](auto handler) { http::async_read(stream, buffer, parser, handler); });
    *got_answer = parser.got_some();
    return ec;
  }

  Result<HttpResponse> SendOnce(http::verb verb, const std::string& method,
                                const std::string& target, const std::string& body) {
    for (int attempt = 0;; ++attempt) {
      const bool reused = connected();
      if (!reused) SCREENER_RETURN_IF_ERROR(Connect());
      http::request<http::string_body> req{verb, target, 11};
      req.set(http::field::host, host_header());
      req.set(http::field::user_agent, options.user_agent);
      req.set(http::field::accept, "application/json, application/problem+json");
      if (!options.bearer_token.empty())
        req.set(http::field::authorization, "Bearer " + options.bearer_token);
      if (!body.empty()) {
        req.set(http::field::content_type, "application/json");
        req.body() = body;
      }
      req.keep_alive(true);
      req.prepare_payload();
      http::response_parser<http::string_body> parser;
      parser.body_limit(kMaxResponseBody);
      bool got_answer = false;
      const beast::error_code ec = secure ? Exchange(*secure, req, parser, &got_answer)
                                          : Exchange(*plain, req, parser, &got_answer);
      if (ec) {
        Close();
        if (reused && !got_answer && attempt == 0 && IsStaleConnection(ec)) continue;
        const std::string request = method + " " + target;
        if (ec == beast::error::timeout)
          return Status::IOError("no answer from " + url.ToString() + " to " + request +
                                 " within " + std::to_string(options.timeout_ms) + " ms");
        return Status::IOError(request + " to " + url.ToString() + " failed: " + ec.message());
      }
      http::response<http::string_body> res = parser.release();
      HttpResponse out;
      out.status = static_cast<int>(res.result_int());
      out.body = std::move(res.body());
      for (const auto& field : res)
        out.headers[ToLower(std::string_view(
            field.name_string().data(), field.name_string().size()))] = std::string(field.value());
      if (!res.keep_alive()) Close();
      return out;
    }
  }
};

HttpClient::HttpClient(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
HttpClient::~HttpClient() {
  if (impl_) impl_->Close();
}

Result<std::unique_ptr<HttpClient>> HttpClient::Create(const ServerUrl& url,
                                                       const HttpClientOptions& options) {
  if (options.timeout_ms < 1) return Status::InvalidArgument("timeout must be >= 1 ms");
  auto impl = std::make_unique<Impl>();
  impl->url = url;
  impl->options = options;
  if (url.tls) {
    impl->tls_context = std::make_unique<ssl::context>(ssl::context::tls_client);
    impl->tls_context->set_options(ssl::context::default_workarounds | ssl::context::no_sslv2 |
                                   ssl::context::no_sslv3 | ssl::context::no_tlsv1 |
                                   ssl::context::no_tlsv1_1);
    beast::error_code ec;
    if (!options.ca_file.empty()) {
      impl->tls_context->load_verify_file(options.ca_file, ec);
      if (ec)
        return Status::InvalidArgument("cannot load CA certificates from " + options.ca_file +
                                       ": " + ec.message());
    } else {
      impl->tls_context->set_default_verify_paths(ec);
      if (ec)
        return Status::InvalidArgument("cannot load the system's CA certificates: " + ec.message());
    }
  }
  return std::unique_ptr<HttpClient>(new HttpClient(std::move(impl)));
}

Result<HttpResponse> HttpClient::Send(std::string_view method, const std::string& target,
                                      const std::string& json_body) {
  const std::string m(method);
  const http::verb verb = http::string_to_verb(m);
  if (verb == http::verb::unknown) return Status::InvalidArgument("unknown HTTP method " + m);
  if (target.empty() || target.front() != '/')
    return Status::InvalidArgument("request target must start with '/': " + target);
  for (int retry = 0;; ++retry) {
    SCREENER_ASSIGN_OR_RETURN(HttpResponse r, impl_->SendOnce(verb, m, target, json_body));
    if (r.status != 429 || retry >= impl_->options.max_429_retries) return r;
    int wait_ms = kDefaultRetryWaitMs;
    const std::string after = r.Header("retry-after");
    if (!after.empty() &&
        std::all_of(after.begin(), after.end(),
                    [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }) &&
        after.size() < 6)
      wait_ms = std::stoi(after) * 1000;
    wait_ms = std::clamp(wait_ms, 1, std::max(1, impl_->options.max_retry_wait_ms));
    if (impl_->options.sleep_ms) {
      impl_->options.sleep_ms(wait_ms);
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(wait_ms));
    }
  }
}

const ServerUrl& HttpClient::url() const { return impl_->url; }
int HttpClient::connections_opened() const { return impl_->opened; }

}  // namespace screener::client
