#include "server/server_cli.h"

#include <poll.h>
#include <signal.h>
#include <spdlog/async.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "common/build_info.h"
#include "common/catalogue.h"
#include "common/cli_conventions.h"
#include "common/torch_plugin.h"
#include "models/runtime/bundle.h"
#include "models/text/any_encoder.h"
#include "server/admin_cli.h"
#include "server/api.h"
#include "server/http_server.h"
#include "server/log_sink.h"
#include "server/store/backup.h"
#include "server/store/store.h"

namespace screener::server {
namespace {

int g_signal_pipe[2] = {-1, -1};

void OnSignal(int sig) {
  const unsigned char c = static_cast<unsigned char>(sig);
  [[maybe_unused]] const ssize_t n = write(g_signal_pipe[1], &c, 1);
}

struct ServeArgs {
  std::string bundle, db, listen = "127.0.0.1:8080", catalogue, tls_cert, tls_key;
  // The clinician's page: "" = the build's (build/web) when it is there;
  // "none" = no page.
  std::string web_root;
  // Writes no longer hold a thread while they wait on the disk (the store's
  // commit thread answers them), but reads still wait for the store's
  // connection while a commit holds it: 4 threads on 2 cores
  // (docs/benchmarks.md: 2 and 4 within the run-to-run spread).
  int threads = 4;
  std::size_t body_limit = std::size_t{64} * 1024;
  int max_connections = 512, read_timeout_ms = 10000;
  double rate = 200, burst = 400;
  std::string sync = "full";
};

// The request log and the start-up/shutdown log.
struct ServerLogs {
  std::shared_ptr<spdlog::logger> log;
  std::shared_ptr<spdlog::logger> boot;
};

ServerLogs MakeServerLogs() {
  // Asynchronous: request threads only queue their log line; one thread
  // gathers them (BatchedFdSink) and writes them to stderr in batches: once
  // a second, at once for a warning or an error, and at shutdown.
  spdlog::init_thread_pool(8192, 1);
  auto log = spdlog::create_async<BatchedFdSink>("screener-server", STDERR_FILENO);
  log->flush_on(spdlog::level::warn);
  spdlog::flush_every(std::chrono::seconds(1));
  // Start-up and shutdown lines are written synchronously (a supervisor or a
  // test reading the log right after start sees them).
  auto boot = spdlog::stderr_logger_mt("screener-server-boot");
  boot->set_pattern("%Y-%m-%dT%H:%M:%S.%e %l %v");
  log->set_pattern("%Y-%m-%dT%H:%M:%S.%e %l %v");
  return {log, boot};
}

// The transport options of `a`, with --listen split into host and port.
Status MakeHttpOptions(const ServeArgs& a, HttpServerOptions* ho) {
  const std::size_t colon = a.listen.rfind(':');
  if (colon == std::string::npos)
    return Status::InvalidArgument("--listen must be HOST:PORT, got '" + a.listen + "'");
  ho->host = a.listen.substr(0, colon);
  try {
    const int port = std::stoi(a.listen.substr(colon + 1));
    if (port < 0 || port > 65535) throw std::out_of_range("port");
    ho->port = static_cast<std::uint16_t>(port);
  } catch (const std::exception&) {
    return Status::InvalidArgument("--listen: bad port in '" + a.listen + "'");
  }
  ho->threads = a.threads;
  ho->body_limit = a.body_limit;
  ho->max_connections = a.max_connections;
  ho->read_timeout_ms = a.read_timeout_ms;
  ho->tls_cert = a.tls_cert;
  ho->tls_key = a.tls_key;
  return Status::Ok();
}

// What the service runs on; `api` points into the other three, which must
// outlive it.
struct Service {
  std::unique_ptr<ServeLock> lock;  // held while serving (see server_cli.h)
  std::unique_ptr<WebRoot> web;     // nullptr: no page
  std::unique_ptr<QuestionCatalogue> catalogue;
  std::unique_ptr<Bundle> bundle;
  std::unique_ptr<Store> store;
  std::unique_ptr<Api> api;
};

// The page of --web-root: an error when the named directory does not load;
// the build's page when it is there and none was named; none for "none".
Status OpenWebRoot(const ServeArgs& a, Service* svc, spdlog::logger& boot) {
  if (a.web_root == "none") return Status::Ok();
  const std::string dir =
      a.web_root.empty() ? ShippedDir("web", SCREENER_WEB_DIR_DEFAULT) : a.web_root;
  auto web = WebRoot::Load(dir);
  if (!web.ok()) {
    if (!a.web_root.empty())
      return Status(web.status().code(), "--web-root " + web.status().message());
    boot.warn("no web page served: {}", web.status().message());
    return Status::Ok();
  }
  svc->web = std::make_unique<WebRoot>(std::move(web).value());
  boot.info("web page: {} files, {} bytes from {}", svc->web->files(), svc->web->bytes(), dir);
  return Status::Ok();
}

Status OpenService(const ServeArgs& a, Service* svc) {
  auto cat = QuestionCatalogue::Load(a.catalogue.empty() ? DefaultCataloguePath() : a.catalogue);
  if (!cat.ok()) return cat.status();
  svc->catalogue = std::make_unique<QuestionCatalogue>(std::move(cat).value());
  auto bundle = LoadBundle(a.bundle, *svc->catalogue, MakeAnyEncoder);
  if (!bundle.ok()) return bundle.status();
  svc->bundle = std::move(bundle).value();
  StoreOptions so;
  so.synchronous_full = a.sync == "full";
  auto lock = ServeLock::Acquire(a.db);
  if (!lock.ok()) return lock.status();
  svc->lock = std::move(lock).value();
  auto store = Store::Open(a.db, so);
  if (!store.ok()) return store.status();
  svc->store = std::move(store).value();
  ApiOptions ao;
  ao.rate_per_second = a.rate;
  ao.rate_burst = a.burst;
  auto api =
      Api::Create(svc->bundle.get(), svc->catalogue.get(), svc->store.get(), ao, svc->web.get());
  if (!api.ok()) return api.status();
  svc->api = std::move(api).value();
  return Status::Ok();
}

// SIGTERM/SIGINT: the handler (on whichever thread the kernel picks; some
// library threads exist before main) only writes the signal number to a
// pipe; a watcher thread reads it and starts the graceful shutdown.
Status InstallSignalHandlers() {
  if (pipe(g_signal_pipe) != 0) return Status::Internal("cannot create the signal pipe");
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  return Status::Ok();
}

// The HTTP server over `api`, logging one line per request and per
// transport event.
Result<std::unique_ptr<HttpServer>> CreateHttpServer(const HttpServerOptions& ho, Api* api_ptr,
                                                     const std::shared_ptr<spdlog::logger>& log) {
  auto handler = [api_ptr, log](const HttpRequest& req, HttpReply reply) {
    const auto t0 = std::chrono::steady_clock::now();
    api_ptr->HandleAsync(
        req, [t0, log, reply = std::move(reply)](HttpResponse r, const RequestInfo& info) {
          const double secs =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          // One line per request; never the response text or participant reference.
          log->info("request route=\"{}\" status={} latency_ms={:.3f} session={}", info.route,
                    r.status, secs * 1000, info.session_id);
          reply(std::move(r));
        });
  };
  auto transport = [api_ptr, log](int status, const std::string& why) {
    api_ptr->Observe("", "transport", status, 0.0);
    log->warn("transport status={} reason=\"{}\"", status, why);
  };
  return HttpServer::Create(ho, handler, transport);
}

// Watches the signal pipe until `done`; on a signal, shuts `srv` down.
std::thread StartSignalWatcher(const std::atomic<bool>& done, HttpServer* srv,
                               const std::shared_ptr<spdlog::logger>& log) {
  return std::thread([&done, srv, log] {
    while (!done) {
      pollfd pfd{g_signal_pipe[0], POLLIN, 0};
      if (poll(&pfd, 1, 200) <= 0) continue;
      unsigned char sig = 0;
      if (read(g_signal_pipe[0], &sig, 1) != 1) continue;
      log->info("signal {}: draining and shutting down", sig == SIGTERM ? "SIGTERM" : "SIGINT");
      srv->Shutdown();
      return;
    }
  });
}

void AnnounceListening(const ServeArgs& a, const HttpServerOptions& ho, const HttpServer& srv,
                       const Service& svc, spdlog::logger& boot) {
  boot.info(
      "listening on {}://{}:{} bundle={} participants={} resumed_sessions={} threads={} sync={}",
      srv.tls() ? "https" : "http", ho.host, srv.port(), svc.bundle->bundle_id,
      svc.bundle->participants.size(), svc.api->resumed_sessions(), ho.threads, a.sync);
  if (a.sync != "full") {
    boot.warn(
        "--sync {}: acknowledged turns survive a crash of this process but not a power "
        "cut or an operating-system crash; not for clinical use",
        a.sync);
  }
  std::printf("listening on %s:%u\n", ho.host.c_str(), srv.port());
  std::fflush(stdout);
}

int Serve(const ServeArgs& a) {
  const ServerLogs logs = MakeServerLogs();
  HttpServerOptions ho;
  if (Status s = MakeHttpOptions(a, &ho); !s.ok()) return FailWithError(s.message());
  Service svc;
  if (Status s = OpenWebRoot(a, &svc, *logs.boot); !s.ok()) return FailWithError(s.message());
  if (Status s = OpenService(a, &svc); !s.ok()) return FailWithError(s.message());
  if (Status s = InstallSignalHandlers(); !s.ok()) return FailWithError(s.message());
  auto server = CreateHttpServer(ho, svc.api.get(), logs.log);
  if (!server.ok()) return FailWithError(server.status().message());
  HttpServer* srv = server->get();
  std::atomic<bool> done{false};
  std::thread signals = StartSignalWatcher(done, srv, logs.log);
  AnnounceListening(a, ho, *srv, svc, *logs.boot);
  srv->Run();
  done = true;
  signals.join();
  server->reset();
  svc.api.reset();
  svc.store.reset();   // closes the database (WAL checkpoint)
  logs.log->flush();   // queued behind the last request lines
  spdlog::shutdown();  // drains the request-log queue first
  logs.boot->info("stopped cleanly");
  return 0;
}

void AddServeOptions(CLI::App& app, ServeArgs* a) {
  app.add_option("--bundle", a->bundle, "trained bundle directory (screener-lab train)");
  app.add_option("--db", a->db, "SQLite session store (created if missing)");
  app.add_option("--listen", a->listen, "HOST:PORT (default 127.0.0.1:8080; port 0 = any free)");
  app.add_option("--threads", a->threads, "worker threads")->check(CLI::Range(1, 256));
  app.add_option("--catalogue", a->catalogue, "question catalogue (default schema/questions.json)");
  app.add_option("--web-root", a->web_root,
                 "the clinician's page (default: the build's, build/web; none: no page)");
  app.add_option("--tls-cert", a->tls_cert, "PEM certificate chain: serve HTTPS");
  app.add_option("--tls-key", a->tls_key, "PEM private key for --tls-cert");
  app.add_option("--body-limit", a->body_limit, "largest request body in bytes (413 above)")
      ->check(CLI::Range(1024, 64 * 1024 * 1024));
  app.add_option("--max-connections", a->max_connections, "open connections cap (503 above)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--read-timeout-ms", a->read_timeout_ms, "per-request read timeout")
      ->check(CLI::Range(10, 600000));
  app.add_option("--rate", a->rate, "requests per second per token (sustained)")
      ->check(CLI::Range(0.01, 1e9));
  app.add_option("--burst", a->burst, "requests per token at once")->check(CLI::Range(1.0, 1e9));
  app.add_option("--sync", a->sync,
                 "full (default): every acknowledged write is fsync'ed; normal: survives a "
                 "process crash only (throw-away simulations, benchmarks)")
      ->check(CLI::IsMember({"full", "normal"}));
}

}  // namespace

int RunServerCli(int argc, char** argv) {
  ExpectTorchPluginBuild(BuildId());
  CLI::App app{"screener-server: the MCI screening service (HTTP/JSON)"};
  AddCliConventions(&app, VersionLine("screener-server"));
  ServeArgs a;
  AddServeOptions(app, &a);
  AdminCommands admin(app);
  if (std::optional<int> rc = ParseCommandLine(&app, "screener-server", argc, argv)) return *rc;
  if (std::optional<int> rc = admin.Run()) return *rc;
  if (a.bundle.empty() || a.db.empty()) {
    std::cerr << "screener-server: error: --bundle and --db are required to serve\n"
              << "Run 'screener-server --help' for more information.\n";
    return kCliExitUsage;
  }
  return Serve(a);
}

}  // namespace screener::server
