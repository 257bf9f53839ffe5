// A scripted HTTP/1.1 server on a loopback port for the client's tests: one
// thread, one connection at a time, each request answered by a handler.
#pragma once

#include <atomic>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <functional>
#include <optional>
#include <string>
#include <thread>
#include <utility>

namespace screener::client::testing {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;

using Request = http::request<http::string_body>;
using Response = http::response<http::string_body>;

// What the server does with a request.
struct Reply {
  std::optional<Response> response;  // nullopt: never answer (the client must time out)
  bool close_after = false;          // drop the connection after answering (no Connection: close)
};

inline Response JsonResponse(int status, std::string body) {
  Response r{static_cast<http::status>(status), 11};
  r.set(http::field::content_type, status >= 400 ? "application/problem+json" : "application/json");
  r.body() = std::move(body);
  r.keep_alive(true);
  r.prepare_payload();
  return r;
}

class ScriptedServer {
 public:
  // `handler` gets the request and its 0-based index over the server's life.
  explicit ScriptedServer(std::function<Reply(const Request&, int)> handler)
      : handler_(std::move(handler)),
        acceptor_(ioc_, net::ip::tcp::endpoint(net::ip::make_address("127.0.0.1"), 0)) {
    port_ = acceptor_.local_endpoint().port();
    thread_ = std::thread([this] { Run(); });
  }
  ~ScriptedServer() {
    stop_ = true;
    // Unblock accept() with a throw-away connection.
    beast::error_code ec;
    net::ip::tcp::socket poke(ioc_);
    poke.connect({net::ip::make_address("127.0.0.1"), port_}, ec);
    thread_.join();
  }
  ScriptedServer(const ScriptedServer&) = delete;
  ScriptedServer& operator=(const ScriptedServer&) = delete;

  std::uint16_t port() const { return port_; }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  int connections() const { return connections_; }
  int requests() const { return requests_; }

 private:
  void Run() {
    while (!stop_) {
      net::ip::tcp::socket socket(ioc_);
      beast::error_code ec;
      acceptor_.accept(socket, ec);
      if (ec || stop_) return;
      ++connections_;
      Serve(socket);
    }
  }
  void Serve(net::ip::tcp::socket& socket) {
    beast::flat_buffer buffer;
    for (;;) {
      Request req;
      beast::error_code ec;
      http::read(socket, buffer, req, ec);
      if (ec) return;
      Reply reply = handler_(req, requests_++);
      if (!reply.response) {
        // Never answer: wait for the client to give up and close.
        char byte;
        socket.read_some(net::buffer(&byte, 1), ec);
        return;
      }
      http::write(socket, *reply.response, ec);
      if (ec || reply.close_after || !reply.response->keep_alive()) return;
    }
  }

  std::function<Reply(const Request&, int)> handler_;
  net::io_context ioc_;
  net::ip::tcp::acceptor acceptor_;
  std::uint16_t port_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<int> connections_{0};
  std::atomic<int> requests_{0};
  std::thread thread_;
};

}  // namespace screener::client::testing
