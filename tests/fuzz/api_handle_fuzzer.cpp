// Fuzzes the REST API's request handling: a request (method, target,
// headers, body) through server/api.h Api::Handle (route table, JSON, the
// screening service) over a temp-file SQLite store (under /dev/shm when
// present) and a tiny bundle ($SCREENER_FUZZ_BUNDLE, default
// tests/fuzz/bundle, written by `scripts/fuzz --bundle`).
//
// Input: "METHOD TARGET\n", then "name: value\n" header lines up to an empty
// line, then the body. In header values "$TOKEN" is a clinician's token and
// "$ADMIN" an admin's; in the target "$SESSION" is a session created at
// start-up. Properties: never a 500 (Handle's "unexpected exception"), a
// status in 200..599, and a JSON response that parses.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "server/api.h"
#include "tests/fuzz/fuzz_check.h"

namespace {

using namespace screener;
using server::Api;
using server::HttpRequest;
using server::HttpResponse;

struct World {
  std::string dir;
  QuestionCatalogue catalogue;
  std::unique_ptr<Bundle> bundle;
  std::unique_ptr<Store> store;
  std::unique_ptr<Api> api;
  std::string token, admin, session;
};
World* g_world = nullptr;

template <typename T>
T OrDie(Result<T> r, const char* what) {
  if (!r.ok()) {
    std::cerr << "api_handle_fuzzer: " << what << ": " << r.status().ToString() << "\n";
    std::exit(1);
  }
  return std::move(r).value();
}

void Replace(std::string* s, std::string_view from, const std::string& to) {
  for (std::size_t at = s->find(from); at != std::string::npos; at = s->find(from, at + to.size()))
    s->replace(at, from.size(), to);
}

std::string CreateSession(Api& api, const std::string& token) {
  HttpRequest r;
  r.method = "POST";
  r.target = "/v1/sessions";
  r.headers = {{"authorization", "Bearer " + token}, {"content-type", "application/json"}};
  r.body = R"({"participant_ref":"fuzz"})";
  const HttpResponse created = api.Handle(r);
  SCREENER_FUZZ_CHECK(created.status == 201);
  return nlohmann::json::parse(created.body).at("session_id").get<std::string>();
}

// Splits the input into a request (see the file comment).
HttpRequest ParseInput(std::string_view in) {
  HttpRequest r;
  r.remote = "127.0.0.1";
  auto line = [&in] {
    const std::size_t end = std::min(in.find('\n'), in.size());
    std::string_view l = in.substr(0, end);
    in.remove_prefix(std::min(end + 1, in.size()));
    return l;
  };
  const std::string_view first = line();
  const std::size_t space = std::min(first.find(' '), first.size());
  r.method = first.substr(0, space);
  r.target = first.substr(std::min(space + 1, first.size()));
  Replace(&r.target, "$SESSION", g_world->session);
  for (std::string_view h = line(); !h.empty(); h = line()) {
    const std::size_t colon = std::min(h.find(':'), h.size());
    std::string name(h.substr(0, colon)), value(h.substr(std::min(colon + 1, h.size())));
    for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (!value.empty() && value.front() == ' ') value.erase(0, 1);
    Replace(&value, "$TOKEN", g_world->token);
    Replace(&value, "$ADMIN", g_world->admin);
    r.headers[name] = value;
  }
  r.body = in;
  return r;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  auto* w = new World{};
  const char* base = std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : "/tmp";
  w->dir = std::string(base) + "/screener-fuzz-api-" + std::to_string(::getpid());
  std::filesystem::create_directories(w->dir);
  std::atexit([] { std::filesystem::remove_all(g_world->dir); });
  const char* bundle_dir = std::getenv("SCREENER_FUZZ_BUNDLE");
  w->catalogue =
      OrDie(QuestionCatalogue::Load(SCREENER_SOURCE_DIR "/schema/questions.json"), "catalogue");
  w->bundle = OrDie(
      LoadBundle(bundle_dir ? bundle_dir : SCREENER_SOURCE_DIR "/tests/fuzz/bundle", w->catalogue),
      "bundle (scripts/fuzz --bundle rewrites it)");
  StoreOptions so;
  so.synchronous_full = false;
  w->store = OrDie(Store::Open(w->dir + "/db.sqlite", so), "store");
  w->token = OrDie(w->store->CreateToken("clinician", "fuzz"), "token");
  w->admin = OrDie(w->store->CreateToken("admin", "fuzz-admin"), "admin token");
  server::ApiOptions options;
  options.rate_per_second = options.rate_burst = 1e9;
  options.failed_auth_burst = options.failed_auth_per_second = 1e9;
  w->api = OrDie(Api::Create(w->bundle.get(), &w->catalogue, w->store.get(), options), "api");
  g_world = w;
  w->session = CreateSession(*w->api, w->token);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const HttpRequest request = ParseInput(fuzz::AsText(data, size));
  const HttpResponse response = g_world->api->Handle(request);
  if (response.status == 500) std::cerr << "500: " << response.body << "\n";
  SCREENER_FUZZ_CHECK(response.status >= 200 && response.status < 600 && response.status != 500);
  if (response.content_type.find("json") != std::string::npos) {
    SCREENER_FUZZ_CHECK(nlohmann::json::accept(response.body));
  }
  return 0;
}
