// A load client for screener-server (docs/benchmarks.md; run by
// scripts/bench-server). Blocking keep-alive HTTP/1.1 clients on threads.
//
//   server_load healthz HOST PORT CONNECTIONS SECONDS
//     GET /healthz as fast as possible on CONNECTIONS connections.
//   server_load turns HOST PORT TOKEN SESSIONS SECONDS [RATE]
//     SESSIONS concurrent live screenings: each client creates a session,
//     answers every question with a sentence (POST /v1/sessions/{id}/turns,
//     durable), ends the session when done and starts another. Reports
//     turns/s and the latency of the POST turns requests (p50, p99, max).
//     RATE (turns/s over all sessions; default 0 = as fast as possible)
//     paces each client to RATE / SESSIONS turns/s, as answers arriving from
//     people would; without it, 64 clients that never pause measure queueing
//     (latency = 64 / throughput) rather than service time.
// Output: one JSON object on stdout.

// clang-format off
#include <utility>  // before Boost.Asio: its awaitable.hpp uses std::exchange
// clang-format on
#include <algorithm>
#include <atomic>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using Clock = std::chrono::steady_clock;

struct Client {
  net::io_context ioc;
  beast::tcp_stream stream{ioc};
  beast::flat_buffer buffer;
  std::string host, port, token;
  bool open_ = false;
  void Connect() {
    tcp::resolver r(ioc);
    stream.connect(r.resolve(host, port));
    stream.socket().set_option(tcp::no_delay(true));
    open_ = true;
  }
  http::response<http::string_body> Do(http::verb verb, const std::string& target,
                                       const std::string& body = "") {
    http::request<http::string_body> req{verb, target, 11};
    req.set(http::field::host, host);
    if (!token.empty()) req.set(http::field::authorization, "Bearer " + token);
    if (!body.empty()) {
      req.set(http::field::content_type, "application/json");
      req.body() = body;
    }
    req.prepare_payload();
    req.keep_alive(true);
    if (!open_) Connect();
    http::write(stream, req);
    http::response<http::string_body> res;
    http::read(stream, buffer, res);
    if (!res.keep_alive()) {  // the server closes after each response: reconnect next time
      beast::error_code ec;
      stream.socket().close(ec);
      open_ = false;
    }
    return res;
  }
};

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * v.size()))];
}

int main(int argc, char** argv) {
  if (argc < 6) {
    std::fprintf(stderr,
                 "usage: server_load healthz HOST PORT CONNECTIONS SECONDS\n"
                 "       server_load turns HOST PORT TOKEN SESSIONS SECONDS\n");
    return 2;
  }
  const std::string mode = argv[1], host = argv[2], port = argv[3];
  std::atomic<bool> stop{false};
  std::atomic<long> done{0}, errors{0};
  std::mutex mu;
  std::vector<double> latencies;
  std::vector<std::thread> threads;
  nlohmann::json out;
  if (mode == "healthz") {
    const int conns = std::stoi(argv[4]);
    const double secs = std::stod(argv[5]);
    for (int i = 0; i < conns; ++i)
      threads.emplace_back([&] {
        Client c;
        c.host = host;
        c.port = port;
        c.Connect();
        while (!stop) {
          auto res = c.Do(http::verb::get, "/healthz");
          if (res.result_int() == 200)
            ++done;
          else
            ++errors;
        }
      });
    const auto t0 = Clock::now();
    std::this_thread::sleep_for(std::chrono::duration<double>(secs));
    stop = true;
    for (auto& t : threads) t.join();
    const double el = std::chrono::duration<double>(Clock::now() - t0).count();
    out = {{"mode", "healthz"},       {"connections", conns}, {"requests", done.load()},
           {"errors", errors.load()}, {"seconds", el},        {"requests_per_second", done / el}};
  } else if (mode == "turns") {
    const std::string token = argv[4];
    const int sessions = std::stoi(argv[5]);
    const double secs = argc > 6 ? std::stod(argv[6]) : 10.0;
    const double rate = argc > 7 ? std::stod(argv[7]) : 0.0;
    const auto interval = rate > 0 ? std::chrono::duration<double>(sessions / rate)
                                   : std::chrono::duration<double>(0);
    std::atomic<long> screenings{0};
    for (int i = 0; i < sessions; ++i)
      threads.emplace_back([&, i] {
        Client c;
        c.host = host;
        c.port = port;
        c.token = token;
        c.Connect();
        std::vector<double> mine;
        // Staggered start, then one turn per interval.
        auto due =
            Clock::now() + std::chrono::duration_cast<Clock::duration>(interval * i / sessions);
        while (!stop) {
          auto created =
              c.Do(http::verb::post, "/v1/sessions",
                   "{\"participant_ref\":\"load-" + std::to_string(i) + "\",\"mode\":\"live\"}");
          if (created.result_int() != 201) {
            ++errors;
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
            continue;
          }
          auto j = nlohmann::json::parse(created.body());
          const std::string id = j["session_id"];
          nlohmann::json next = j["next_question"];
          while (!stop && !next["done"].get<bool>()) {
            nlohmann::json body = {{"turn", next["turn"]},
                                   {"question_id", next["question"]["id"]},
                                   {"response_text",
                                    "well um I went to the garden yesterday with my daughter and "
                                    "we planted some tomatoes, it was lovely"}};
            if (rate > 0) {
              std::this_thread::sleep_until(due);
              due += std::chrono::duration_cast<Clock::duration>(interval);
            }
            const auto t0 = Clock::now();
            auto res = c.Do(http::verb::post, "/v1/sessions/" + id + "/turns", body.dump());
            const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
            if (res.result_int() != 200) {
              ++errors;
              break;
            }
            mine.push_back(ms);
            ++done;
            next = nlohmann::json::parse(res.body())["next_question"];
          }
          c.Do(http::verb::post, "/v1/sessions/" + id + "/end", "{\"reason\":\"load\"}");
          ++screenings;
        }
        std::lock_guard<std::mutex> lock(mu);
        latencies.insert(latencies.end(), mine.begin(), mine.end());
      });
    const auto t0 = Clock::now();
    std::this_thread::sleep_for(std::chrono::duration<double>(secs));
    stop = true;
    const double el = std::chrono::duration<double>(Clock::now() - t0).count();
    for (auto& t : threads) t.join();
    out = {{"mode", "turns"},
           {"sessions", sessions},
           {"offered_rate", rate},
           {"turns", done.load()},
           {"screenings", screenings.load()},
           {"errors", errors.load()},
           {"seconds", el},
           {"turns_per_second", done / el},
           {"p50_ms", Percentile(latencies, 0.50)},
           {"p99_ms", Percentile(latencies, 0.99)},
           {"max_ms", Percentile(latencies, 1.0)}};
  } else {
    std::fprintf(stderr, "unknown mode %s\n", mode.c_str());
    return 2;
  }
  std::printf("%s\n", out.dump().c_str());
  return 0;
}
