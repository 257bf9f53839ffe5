// A load client for screener-server (docs/benchmarks.md; run by
// scripts/bench). Keep-alive HTTP/1.1 clients.
//
//   server_load healthz HOST PORT CONNECTIONS SECONDS
//     GET /healthz as fast as possible on CONNECTIONS connections (blocking
//     clients, a thread each; scripts/bench uses wrk for this).
//   server_load turns HOST PORT TOKEN SESSIONS SECONDS [RATE]
//     SESSIONS concurrent live screenings: each client creates a session,
//     answers every question with a sentence (POST /v1/sessions/{id}/turns,
//     durable), ends the session when done and starts another. Reports
//     turns/s and the latency of the POST turns requests (p50, p99, max).
//     RATE (turns/s over all sessions; default 0 = as fast as possible)
//     paces each client to RATE / SESSIONS turns/s, as answers arriving from
//     people would; without it, 64 clients that never pause measure queueing
//     (latency = 64 / throughput) rather than service time.
//   server_load fsync FILE SECONDS [RATE]
//     The disk alone: 16 KiB writes + fdatasync at RATE/s (default 800).
// Output: one JSON object on stdout.

// clang-format off
#include <utility>  // before Boost.Asio: its awaitable.hpp uses std::exchange
// clang-format on
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <boost/asio.hpp>
#include <boost/asio/co_spawn.hpp>
#include <boost/asio/use_awaitable.hpp>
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

// --- turns: every session is a coroutine on one thread ------------------------
//
// One thread and one io_context drive all sessions, so the client's own
// scheduling (64 threads waking on 2 shared cores) does not show up as server
// latency. A turn's latency runs from the start of writing its request to the
// end of reading its response.

struct TurnsRun {
  std::string host, port, token;
  int sessions = 0;
  std::chrono::duration<double> interval{0};  // per session; 0 = closed loop
  Clock::time_point start, stop_at;
  long turns = 0, screenings = 0, errors = 0;
  std::vector<double> latencies;
};

// One keep-alive connection; reconnects when the server closed the last one
// (Werkzeug, the Flask comparison's server, closes after every response).
struct AsyncConnection {
  explicit AsyncConnection(net::any_io_executor ex) : stream(ex), resolver(ex) {}
  beast::tcp_stream stream;
  tcp::resolver resolver;
  beast::flat_buffer buffer;
  bool open = false;
};

net::awaitable<http::response<http::string_body>> AsyncDo(TurnsRun& run, AsyncConnection& c,
                                                          http::verb verb,
                                                          const std::string& target,
                                                          const std::string& body) {
  if (!c.open) {
    co_await c.stream.async_connect(
        co_await c.resolver.async_resolve(run.host, run.port, net::use_awaitable),
        net::use_awaitable);
    c.stream.socket().set_option(tcp::no_delay(true));
    c.buffer.clear();
    c.open = true;
  }
  http::request<http::string_body> req{verb, target, 11};
  req.set(http::field::host, run.host);
  req.set(http::field::authorization, "Bearer " + run.token);
  req.set(http::field::content_type, "application/json");
  req.body() = body;
  req.prepare_payload();
  req.keep_alive(true);
  co_await http::async_write(c.stream, req, net::use_awaitable);
  http::response<http::string_body> res;
  co_await http::async_read(c.stream, c.buffer, res, net::use_awaitable);
  if (!res.keep_alive()) {
    beast::error_code ec;
    c.stream.socket().close(ec);
    c.open = false;
  }
  co_return res;
}

net::awaitable<void> Screenings(TurnsRun& run, int i) {
  auto ex = co_await net::this_coro::executor;
  AsyncConnection conn(ex);
  net::steady_timer timer(ex);
  // Staggered start, then one turn per interval.
  auto due =
      run.start + std::chrono::duration_cast<Clock::duration>(run.interval * i / run.sessions);
  const std::string answer =
      "well um I went to the garden yesterday with my daughter and we planted some tomatoes, it "
      "was lovely";
  while (Clock::now() < run.stop_at) {
    auto created = co_await AsyncDo(
        run, conn, http::verb::post, "/v1/sessions",
        "{\"participant_ref\":\"load-" + std::to_string(i) + "\",\"mode\":\"live\"}");
    if (created.result_int() != 201) {
      ++run.errors;
      timer.expires_after(std::chrono::milliseconds(50));
      co_await timer.async_wait(net::use_awaitable);
      continue;
    }
    auto j = nlohmann::json::parse(created.body());
    const std::string id = j["session_id"];
    nlohmann::json next = j["next_question"];
    while (!next["done"].get<bool>()) {
      if (run.interval.count() > 0) {
        timer.expires_at(due);
        co_await timer.async_wait(net::use_awaitable);
        due += std::chrono::duration_cast<Clock::duration>(run.interval);
      }
      if (Clock::now() >= run.stop_at) break;
      nlohmann::json body = {{"turn", next["turn"]},
                             {"question_id", next["question"]["id"]},
                             {"response_text", answer}};
      const auto t0 = Clock::now();
      auto res = co_await AsyncDo(run, conn, http::verb::post, "/v1/sessions/" + id + "/turns",
                                  body.dump());
      const auto t1 = Clock::now();
      if (res.result_int() != 200) {
        ++run.errors;
        break;
      }
      if (t1 <= run.stop_at) {
        run.latencies.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        ++run.turns;
      }
      next = nlohmann::json::parse(res.body())["next_question"];
    }
    co_await AsyncDo(run, conn, http::verb::post, "/v1/sessions/" + id + "/end",
                     "{\"reason\":\"load\"}");
    ++run.screenings;
  }
}

nlohmann::json RunTurns(const std::string& host, const std::string& port, const std::string& token,
                        int sessions, double secs, double rate) {
  TurnsRun run;
  run.host = host;
  run.port = port;
  run.token = token;
  run.sessions = sessions;
  if (rate > 0) run.interval = std::chrono::duration<double>(sessions / rate);
  run.start = Clock::now();
  run.stop_at =
      run.start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(secs));
  net::io_context ioc(1);
  for (int i = 0; i < sessions; ++i) {
    net::co_spawn(ioc, Screenings(run, i), [&run](std::exception_ptr e) {
      if (e) ++run.errors;
    });
  }
  ioc.run();
  const double el = std::chrono::duration<double>(run.stop_at - run.start).count();
  return {{"mode", "turns"},
          {"client", "one thread, one coroutine per session"},
          {"sessions", sessions},
          {"offered_rate", rate},
          {"turns", run.turns},
          {"screenings", run.screenings},
          {"errors", run.errors},
          {"seconds", el},
          {"turns_per_second", run.turns / el},
          {"p50_ms", Percentile(run.latencies, 0.50)},
          {"p99_ms", Percentile(run.latencies, 0.99)},
          {"max_ms", Percentile(run.latencies, 1.0)}};
}

// --- fsync: the disk's own latency, for reading the durable turns' tail ----
//
// Writes 16 KiB (about one group commit's WAL frames) at RATE per second into
// FILE, each followed by fdatasync, as SQLite's WAL commit under
// synchronous=FULL does. No durable server can acknowledge faster than this.

nlohmann::json RunFsync(const std::string& path, double secs, double rate) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return {{"mode", "fsync"}, {"error", "cannot open " + path}};
  std::vector<char> block(16384, 'x');
  std::vector<double> lat;
  const auto start = Clock::now();
  const auto stop_at =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(secs));
  const auto interval =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate));
  auto due = start;
  long errors = 0;
  for (off_t off = 0; Clock::now() < stop_at; off = (off + 16384) % (off_t{4} << 20)) {
    std::this_thread::sleep_until(due);
    due += interval;
    const auto t0 = Clock::now();
    if (::pwrite(fd, block.data(), block.size(), off) != static_cast<ssize_t>(block.size()) ||
        ::fdatasync(fd) != 0)
      ++errors;
    lat.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  ::close(fd);
  ::unlink(path.c_str());
  long over20 = 0, over50 = 0;
  for (double l : lat) {
    over20 += l > 20;
    over50 += l > 50;
  }
  return {{"mode", "fsync"},
          {"rate", rate},
          {"writes", lat.size()},
          {"errors", errors},
          {"p50_ms", Percentile(lat, 0.5)},
          {"p99_ms", Percentile(lat, 0.99)},
          {"p999_ms", Percentile(lat, 0.999)},
          {"max_ms", Percentile(lat, 1.0)},
          {"over_20ms", over20},
          {"over_50ms", over50}};
}

int main(int argc, char** argv) {
  if (argc < 4 || (std::string(argv[1]) != "fsync" && argc < 6)) {
    std::fprintf(stderr,
                 "usage: server_load healthz HOST PORT CONNECTIONS SECONDS\n"
                 "       server_load turns HOST PORT TOKEN SESSIONS SECONDS [RATE]\n"
                 "       server_load fsync FILE SECONDS [RATE]\n");
    return 2;
  }
  if (std::string(argv[1]) == "fsync") {
    std::printf("%s\n", RunFsync(argv[2], std::stod(argv[3]), argc > 4 ? std::stod(argv[4]) : 800.0)
                            .dump()
                            .c_str());
    return 0;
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
    out = RunTurns(host, port, argv[4], std::stoi(argv[5]), argc > 6 ? std::stod(argv[6]) : 10.0,
                   argc > 7 ? std::stod(argv[7]) : 0.0);
  } else {
    std::fprintf(stderr, "unknown mode %s\n", mode.c_str());
    return 2;
  }
  std::printf("%s\n", out.dump().c_str());
  return 0;
}
