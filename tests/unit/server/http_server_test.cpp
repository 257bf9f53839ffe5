// The transport's asynchronous answers (server/http_server.h): a handler
// that answers later, from another thread, holds no pool thread meanwhile.
#include "server/http_server.h"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/time.h>

#include <boost/asio.hpp>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace screener::server {
namespace {

namespace net = boost::asio;
using tcp = net::ip::tcp;

// One GET on a new connection (Connection: close), with a 5 s receive
// timeout so that a test fails instead of hanging.
tcp::socket SendHttpGet(net::io_context& ioc, std::uint16_t port, const std::string& path) {
  tcp::socket s(ioc);
  s.connect({net::ip::make_address("127.0.0.1"), port});
  timeval five{5, 0};
  setsockopt(s.native_handle(), SOL_SOCKET, SO_RCVTIMEO, &five, sizeof five);
  const std::string request = "GET " + path + " HTTP/1.1\r\nHost: t\r\nConnection: close\r\n\r\n";
  net::write(s, net::buffer(request));
  return s;
}

// The whole answer, read until the server closes (or the timeout).
std::string ReadHttpAnswer(tcp::socket& s) {
  std::string out;
  boost::system::error_code ec;
  net::read(s, net::dynamic_buffer(out), ec);
  return out;
}

HttpResponse TextAnswer(const std::string& body) {
  HttpResponse r;
  r.content_type = "text/plain";
  r.body = body;
  return r;
}

TEST(HttpServerAsyncTest, AHandlerAnsweringLaterHoldsNoPoolThread) {
  std::mutex mu;
  std::condition_variable held_cv;
  std::vector<HttpReply> held;
  HttpServerOptions options;
  options.port = 0;
  options.threads = 1;  // one pool thread: a held one would stop everything
  auto server = HttpServer::Create(options, [&](const HttpRequest& request, HttpReply reply) {
    if (request.target != "/slow") return reply(TextAnswer("fast"));
    std::lock_guard<std::mutex> lock(mu);
    held.push_back(std::move(reply));  // answered later, as a turn after its commit
    held_cv.notify_all();
  });
  ASSERT_TRUE(server.ok()) << server.status().ToString();
  std::thread pool([&] { (*server)->Run(); });
  net::io_context ioc;
  tcp::socket slow = SendHttpGet(ioc, (*server)->port(), "/slow");
  {
    std::unique_lock<std::mutex> lock(mu);
    ASSERT_TRUE(held_cv.wait_for(lock, std::chrono::seconds(5), [&] { return !held.empty(); }));
  }
  tcp::socket fast = SendHttpGet(ioc, (*server)->port(), "/fast");
  const std::string fast_answer = ReadHttpAnswer(fast);
  EXPECT_NE(fast_answer.find("HTTP/1.1 200"), std::string::npos) << fast_answer;
  EXPECT_NE(fast_answer.find("fast"), std::string::npos) << fast_answer;
  // The held request is answered from another thread.
  std::thread([&] {
    held[0](TextAnswer("slow"));
    held.clear();  // a reply holds its connection until it is destroyed
  }).join();
  const std::string slow_answer = ReadHttpAnswer(slow);
  EXPECT_NE(slow_answer.find("HTTP/1.1 200"), std::string::npos) << slow_answer;
  EXPECT_NE(slow_answer.find("slow"), std::string::npos) << slow_answer;
  (*server)->Shutdown();
  pool.join();
}

}  // namespace
}  // namespace screener::server
