#include "client/cli.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "client/api_client.h"
#include "client/commands.h"
#include "client/http_client.h"
#include "client/replay.h"
#include "common/build_info.h"
#include "common/catalogue.h"
#include "common/cli_conventions.h"
#include "common/progress.h"
#include "models/runtime/bundle.h"
#include "server/store/store.h"

#ifndef SCREENER_VERSION
#define SCREENER_VERSION "dev"
#endif

namespace screener::client {
namespace {

int Fail(const Status& s) {
  // Ctrl-C is the user's choice, not an error: the message says what was done.
  std::cerr << (s.code() == StatusCode::kCancelled ? "screener: " : "screener: error: ")
            << s.message() << "\n";
  return ExitCodeFor(s);
}

int Usage(const std::string& message) {
  std::cerr << "screener: error: " << message << "\nRun with --help for more information.\n";
  return kExitUsage;
}

// The flags of every command that talks to the server.
struct ConnectionFlags {
  std::string server;
  std::string token;
  std::string cacert;
  bool insecure = false;
  int timeout_ms = HttpClientOptions{}.timeout_ms;

  void Add(CLI::App* cmd) {
    cmd->add_option("--server", server,
                    "the screening server: http://HOST:PORT or https://HOST:PORT")
        ->required();
    cmd->add_option("--token", token, "bearer token (screener-server token create)")
        ->envname("SCREENER_TOKEN")
        ->required();
    auto* ca = cmd->add_option("--cacert", cacert, "https: PEM CA file to verify the server with")
                   ->check(CLI::ExistingFile);
    auto* insecure_flag =
        cmd->add_flag("--insecure", insecure, "https: do not verify the certificate (tests only)");
    ca->excludes(insecure_flag);
    cmd->add_option("--timeout-ms", timeout_ms, "bound on connecting and on each request")
        ->check(CLI::Range(1, 3600 * 1000));
  }
};

// The API client for the flags, or the exit code of the failure (2 for a
// bad --server, 1 otherwise).
std::variant<std::unique_ptr<HttpScreeningApi>, int> Connect(const ConnectionFlags& f) {
  auto url = ParseServerUrl(f.server);
  if (!url.ok()) return Usage("--server: " + url.status().message());
  HttpClientOptions o;
  o.bearer_token = f.token;
  o.timeout_ms = f.timeout_ms;
  o.insecure = f.insecure;
  o.ca_file = f.cacert;
  o.user_agent = std::string("screener/") + SCREENER_VERSION;
  auto http = HttpClient::Create(*url, o);
  if (!http.ok()) return Fail(http.status());
  return std::make_unique<HttpScreeningApi>(std::move(http).value());
}

struct ReplayArgs {
  std::string db, bundle, catalogue, session;
  bool all = false, json = false, quiet = false;
};

int RunReplay(const ReplayArgs& a) {
  auto catalogue =
      QuestionCatalogue::Load(a.catalogue.empty() ? DefaultCataloguePath() : a.catalogue);
  if (!catalogue.ok()) return Fail(catalogue.status());
  auto bundle = LoadBundle(a.bundle, *catalogue);
  if (!bundle.ok()) return Fail(bundle.status());
  // Store::Open creates a missing file; replay must never write, so a
  // missing database is an error here.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(a.db, ec))
    return Fail(Status::NotFound(a.db + ": no such database file"));
  auto store = Store::Open(a.db);
  if (!store.ok()) return Fail(store.status().WithContext(a.db));
  ReplayOptions o;
  std::unique_ptr<ProgressBar> bar;
  if (a.all) {
    bar = std::make_unique<ProgressBar>("replay", a.quiet);
    o.progress = [&bar](long long done, long long total) { bar->Update(done, total); };
  }
  auto report = ReplayStore(**store, **bundle, *catalogue,
                            a.all ? std::nullopt : std::optional<std::string>(a.session), o);
  bar.reset();
  if (!report.ok()) return Fail(report.status());
  std::cout << (a.json ? ReplayReportJson(*report) : ReplayReportText(*report));
  return kExitOk;
}

}  // namespace

namespace {
volatile std::sig_atomic_t g_interrupted = 0;  // set by the interview's SIGINT handler

// Every command's options, and the subcommands to tell which one was chosen.
struct ClientArgs {
  ConnectionFlags conn;
  bool json = false, quiet = false;
  SimulateOptions so;
  std::optional<int> sim_turns, iv_turns;
  InterviewOptions io;
  std::string show_id;
  ExportOptions eo;
  ReplayArgs ra;
  CLI::App *sim = nullptr, *iv = nullptr, *list = nullptr, *show = nullptr, *exp = nullptr,
           *rep = nullptr;
};

void AddSimulate(CLI::App* app, ClientArgs* a) {
  a->sim = app->add_subcommand("simulate", "simulated screenings of bundle participants");
  a->conn.Add(a->sim);
  auto* part = a->sim->add_option("--participant", a->so.participants,
                                  "a participant id of the bundle (repeatable)");
  auto* all =
      a->sim->add_flag("--all", a->so.all, "every participant of the bundle (GET /v1/model)");
  all->excludes(part);
  a->sim
      ->add_option("--turns", a->sim_turns,
                   "questions after the greeting (default: the bundle's T)")
      ->check(CLI::Range(1, 35));
  a->sim->add_flag("--json", a->json, "print JSON");
  a->sim->add_flag("--quiet", a->quiet, "no progress bar");
}

void AddInterview(CLI::App* app, ClientArgs* a) {
  a->iv = app->add_subcommand("interview", "a live screening at the terminal");
  a->conn.Add(a->iv);
  a->iv->add_option("--participant-ref", a->io.participant_ref,
                    "pseudonymous reference stored with the session (default 'interview')");
  a->iv
      ->add_option("--turns", a->iv_turns, "questions after the greeting (default: the bundle's T)")
      ->check(CLI::Range(1, 35));
  a->iv->add_flag("--json", a->json, "conversation on stderr, the result as JSON on stdout");
}

void AddSessions(CLI::App* app, ClientArgs* a) {
  auto* ses = app->add_subcommand("sessions", "sessions stored on the server");
  ses->require_subcommand(1);
  a->list = ses->add_subcommand("list", "every session visible to the token");
  a->conn.Add(a->list);
  a->list->add_flag("--json", a->json, "print JSON");
  a->show = ses->add_subcommand("show", "one session: transcript and state");
  a->conn.Add(a->show);
  a->show->add_option("id", a->show_id, "session id")->required();
  a->show->add_flag("--json", a->json, "print the server's JSON");
  a->exp = ses->add_subcommand("export", "live sessions as JSONL for screener-lab import");
  a->conn.Add(a->exp);
  auto* ids = a->exp->add_option("ids", a->eo.session_ids, "session ids");
  auto* all = a->exp->add_flag("--all", a->eo.all, "every session visible to the token");
  all->excludes(ids);
  a->exp->add_option("--out", a->eo.out_path, "JSONL file to write")->required();
  a->exp->add_flag("--json", a->json, "print the export summary as JSON");
}

void AddReplay(CLI::App* app, ClientArgs* a) {
  ReplayArgs& ra = a->ra;
  a->rep = app->add_subcommand("replay", "re-run stored sessions offline through a bundle");
  a->rep->add_option("--db", ra.db, "the server's SQLite session store (only read)")->required();
  a->rep->add_option("--bundle", ra.bundle, "bundle directory (screener-lab train)")->required();
  a->rep->add_option("--catalogue", ra.catalogue,
                     "question catalogue (default schema/questions.json)");
  auto* session = a->rep->add_option("--session", ra.session, "one session id");
  auto* all = a->rep->add_flag("--all", ra.all, "every session of the store");
  all->excludes(session);
  a->rep->add_flag("--json", ra.json, "print JSON");
  a->rep->add_flag("--quiet", ra.quiet, "no progress bar");
}

// The interview at the terminal. Ctrl-C ends the session cleanly instead of
// killing the client: the handler only sets a flag, and without SA_RESTART a
// blocked read of the next answer returns (EINTR), so RunInterview sees the
// flag at once.
Status Interview(HttpScreeningApi& api, ClientArgs* a) {
  a->io.max_turns = a->iv_turns;
  a->io.json = a->json;
  a->io.prompt = isatty(STDIN_FILENO) == 1;
  struct sigaction sa {};
  sa.sa_handler = [](int) { g_interrupted = 1; };
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  a->io.interrupted = &g_interrupted;
  return RunInterview(api, a->io, std::cin, std::cout, std::cerr);
}

// The chosen command that talks to the server.
Status RunServerCommand(HttpScreeningApi& api, ClientArgs* a) {
  if (*a->sim) {
    a->so.max_turns = a->sim_turns;
    a->so.json = a->json;
    a->so.quiet = a->quiet;
    return RunSimulate(api, a->so, std::cout, std::cerr);
  }
  if (*a->iv) return Interview(api, a);
  if (*a->list) return RunSessionsList(api, a->json, std::cout);
  if (*a->show) return RunSessionsShow(api, a->show_id, a->json, std::cout);
  a->eo.json = a->json;
  return RunSessionsExport(api, a->eo, std::cout, std::cerr);
}

}  // namespace

int ExitCodeFor(const Status& status) {
  if (status.ok()) return kExitOk;
  if (status.code() == StatusCode::kUnavailable) return kExitUnreachable;
  if (status.code() == StatusCode::kCancelled) return kExitInterrupted;
  return kExitFailure;
}

int RunClient(int argc, char** argv) {
  CLI::App app{"screener: command-line client of the Screener MCI screening service"};
  app.require_subcommand(1);
  AddCliConventions(&app, VersionLine("screener"));
  ClientArgs a;
  AddSimulate(&app, &a);
  AddInterview(&app, &a);
  AddSessions(&app, &a);
  AddReplay(&app, &a);
  if (std::optional<int> rc = ParseCommandLine(&app, "screener", argc, argv)) return *rc;
  if (*a.rep) {
    if (!a.ra.all && a.ra.session.empty()) return Usage("replay: give --session ID or --all");
    return RunReplay(a.ra);
  }
  if (*a.sim && !a.so.all && a.so.participants.empty())
    return Usage("simulate: give --participant ID or --all");
  if (*a.exp && !a.eo.all && a.eo.session_ids.empty())
    return Usage("sessions export: give session IDs or --all");
  if (!*a.sim && !*a.iv && !*a.list && !*a.show && !*a.exp) return kExitUsage;
  auto connected = Connect(a.conn);
  if (std::holds_alternative<int>(connected)) return std::get<int>(connected);
  const Status s = RunServerCommand(*std::get<0>(connected), &a);
  std::cout.flush();
  if (!s.ok()) return Fail(s);
  return kExitOk;
}

}  // namespace screener::client
