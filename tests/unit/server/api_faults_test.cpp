// Fault injection through the API (docs/reliability.md, "Fault injection"):
// the request handling of the server (route table, service, the store's
// commit thread) over a real SQLite file whose N-th write, sync or truncate
// fails (tests/unit/server/store/fault_vfs.h). A scripted workload (token,
// session create, turns, end; a second session left open) is run once to
// count its I/O points, then once per point with the fault starting there.
// After each failure: the answer is 503 problem+json and /readyz is 503; when
// the fault goes away the same request succeeds (201/200, or a replay of the
// write that was durable) and /readyz is 200 again. Then the server restarts
// on the file with no fault: PRAGMA integrity_check is ok, every acknowledged
// turn is there exactly once with its text, the ended session is ended, and
// the open one resumes with the next question it was asked before.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "models/runtime/screening.h"
#include "models/trainer/bundle_writer.h"
#include "server/api.h"
#include "server/store/store.h"
#include "tests/unit/server/store/fault_vfs.h"
#include "tests/unit/tiny_bundle.h"

namespace screener::server {
namespace {

using json = nlohmann::json;
using testing::fault_vfs::Fault;
using testing::fault_vfs::g_faults;

constexpr int kTurns = 4;      // turns of the session that is ended
constexpr int kOpenTurns = 2;  // turns of the session left open

// What the workload saw acknowledged, and what went wrong.
struct Outcome {
  std::string ended_id, open_id;
  std::vector<std::string> answers;  // acknowledged response texts, by session then turn
  std::string open_next;             // the open session's next question when it stopped
  int failures = 0;                  // requests answered 503 under the fault
  std::vector<std::string> errors;   // what broke the contract
};

std::string Answer(int turn) {
  return "answer to turn " + std::to_string(turn) + ", a little tired";
}

class ApiFaultTest : public ::testing::TestWithParam<Fault> {
 protected:
  static void SetUpTestSuite() {
    ASSERT_TRUE(testing::fault_vfs::InstallShim());
    auto cat = testing::ShippedCatalogue();
    ASSERT_TRUE(cat.ok());
    catalogue_ = new QuestionCatalogue(std::move(cat).value());
    dir_ = new testing::TempDir();
    auto corpus = testing::SmallCohort(*catalogue_, dir_->File("cohort"), 8, 0.5);
    ASSERT_TRUE(corpus.ok());
    const std::string out = dir_->File("bundle");
    ASSERT_TRUE(
        TrainBundle(*corpus, *catalogue_, "cohort", out, testing::TinyBundleOptions(3)).ok());
    auto b = LoadBundle(out, *catalogue_);
    ASSERT_TRUE(b.ok());
    bundle_ = b->release();
  }
  static void TearDownTestSuite() {
    delete bundle_;
    delete catalogue_;
    delete dir_;
  }
  void TearDown() override { g_faults.fail_from = 0; }

  // One request; a 503 is checked, the fault cleared and the request sent
  // again. The final response (`want` expected).
  HttpResponse Send(Api& api, Outcome* run, const std::string& method, const std::string& target,
                    const json& body, int want);
  // Creates a session and answers `turns` of its questions; the session's id
  // (empty on a broken contract) and its next question in `next`.
  std::string Screen(Api& api, Outcome* run, int turns, std::string* next);
  // The scripted workload; stops at the first broken contract.
  Outcome Workload(Store& store);
  // Restarts on `path` with no fault and checks what `run` acknowledged.
  void CheckAfterRestart(const std::string& path, const Outcome& run, const std::string& where);

  std::string token_;
  static QuestionCatalogue* catalogue_;
  static Bundle* bundle_;
  static testing::TempDir* dir_;
};
QuestionCatalogue* ApiFaultTest::catalogue_ = nullptr;
Bundle* ApiFaultTest::bundle_ = nullptr;
testing::TempDir* ApiFaultTest::dir_ = nullptr;

HttpRequest Request(const std::string& method, const std::string& target, const json& body,
                    const std::string& token) {
  HttpRequest r;
  r.method = method;
  r.target = target;
  r.headers["authorization"] = "Bearer " + token;
  if (!body.is_null()) {
    r.headers["content-type"] = "application/json";
    r.body = body.dump();
  }
  return r;
}

HttpResponse ApiFaultTest::Send(Api& api, Outcome* run, const std::string& method,
                                const std::string& target, const json& body, int want) {
  HttpResponse r = api.Handle(Request(method, target, body, token_));
  if (r.status == want) return r;
  const std::string what = method + " " + target;
  if (r.status != 503 || r.content_type != "application/problem+json") {
    run->errors.push_back(what + " under the fault: " + std::to_string(r.status) + " " + r.body);
    return r;
  }
  ++run->failures;
  if (api.Handle(Request("GET", "/readyz", nullptr, "")).status != 503)
    run->errors.push_back("/readyz was not 503 after " + what + " failed");
  g_faults.fail_from = 0;  // the fault goes away
  r = api.Handle(Request(method, target, body, token_));
  if (r.status != want)
    run->errors.push_back(what + " after the fault: " + std::to_string(r.status) + " " + r.body);
  if (api.Handle(Request("GET", "/readyz", nullptr, "")).status != 200)
    run->errors.push_back("/readyz was not 200 after " + what + " succeeded");
  return r;
}

std::string ApiFaultTest::Screen(Api& api, Outcome* run, int turns, std::string* next) {
  HttpResponse c = Send(api, run, "POST", "/v1/sessions", {{"participant_ref", "P-1"}}, 201);
  if (c.status != 201) return "";
  const json created = json::parse(c.body);
  std::string id = created["session_id"];
  *next = created["next_question"]["question"]["id"];
  for (int n = 1; n <= turns; ++n) {
    const json turn = {{"turn", n}, {"question_id", *next}, {"response_text", Answer(n)}};
    HttpResponse r = Send(api, run, "POST", "/v1/sessions/" + id + "/turns", turn, 200);
    if (r.status != 200) return "";
    run->answers.push_back(Answer(n));
    const json result = json::parse(r.body);
    if (result["next_question"]["done"].get<bool>()) break;
    *next = result["next_question"]["question"]["id"];
  }
  return id;
}

Outcome ApiFaultTest::Workload(Store& store) {
  Outcome run;
  auto token = store.CreateToken("clinician", "fault test");  // the admin CLI's write
  if (!token.ok()) {
    ++run.failures;
    g_faults.fail_from = 0;
    token = store.CreateToken("clinician", "fault test");
  }
  if (!token.ok()) {
    run.errors.push_back("token create after the fault: " + token.status().ToString());
    return run;
  }
  token_ = *token;
  auto api = Api::Create(bundle_, catalogue_, &store, {});
  if (!api.ok()) {
    run.errors.push_back("Api::Create: " + api.status().ToString());
    return run;
  }
  std::string next;
  run.ended_id = Screen(**api, &run, kTurns, &next);
  if (run.ended_id.empty()) return run;
  Send(**api, &run, "POST", "/v1/sessions/" + run.ended_id + "/end", {{"reason", "done"}}, 200);
  run.open_id = Screen(**api, &run, kOpenTurns, &run.open_next);
  return run;
}

void ApiFaultTest::CheckAfterRestart(const std::string& path, const Outcome& run,
                                     const std::string& where) {
  g_faults.fail_from = 0;
  auto store = Store::Open(path);
  ASSERT_TRUE(store.ok()) << where << store.status().ToString();
  EXPECT_TRUE((*store)->IntegrityCheck().ok()) << where;
  std::vector<std::string> stored;
  for (const std::string& id : {run.ended_id, run.open_id}) {
    auto turns = (*store)->GetTurns(id);
    ASSERT_TRUE(turns.ok()) << where;
    for (std::size_t i = 0; i < turns->size(); ++i) {
      EXPECT_EQ((*turns)[i].turn, static_cast<int>(i) + 1) << where << "a turn twice or missing";
      stored.push_back((*turns)[i].response_text);
    }
  }
  EXPECT_EQ(stored, run.answers) << where << "acknowledged turns lost, repeated or changed";
  auto api = Api::Create(bundle_, catalogue_, store->get(), {});
  ASSERT_TRUE(api.ok()) << where;
  const json ended = json::parse(
      (*api)->Handle(Request("GET", "/v1/sessions/" + run.ended_id, nullptr, token_)).body);
  EXPECT_EQ(ended["status"], "ended") << where << ended.dump();
  const json next =
      json::parse((*api)
                      ->Handle(Request("GET", "/v1/sessions/" + run.open_id + "/next-question",
                                       nullptr, token_))
                      .body);
  EXPECT_EQ(next["turn"], kOpenTurns + 1) << where << next.dump();
  EXPECT_EQ(next["question"]["id"], run.open_next) << where << "the open session resumed elsewhere";
}

TEST_P(ApiFaultTest, EveryIoPointIs503ThenRecoversWithNothingLost) {
  g_faults.fault = GetParam();
  long total = 0;
  {
    testing::TempDir dir;
    auto store = Store::Open(dir.File("db"));
    ASSERT_TRUE(store.ok());
    const long before = g_faults.points;
    const Outcome clean = Workload(**store);
    total = g_faults.points - before;
    ASSERT_TRUE(clean.errors.empty() && clean.failures == 0 && !clean.open_id.empty())
        << (clean.errors.empty() ? "" : clean.errors[0]);
  }
  ASSERT_GT(total, 10);
  int failed_points = 0;
  for (long k = 1; k <= total; ++k) {
    testing::TempDir dir;
    const std::string path = dir.File("db");
    const std::string where = "fault from I/O point " + std::to_string(k) + ": ";
    Outcome run;
    {
      auto store = Store::Open(path);
      ASSERT_TRUE(store.ok()) << where << store.status().ToString();
      g_faults.fail_from = g_faults.points + k;
      run = Workload(**store);
      g_faults.fail_from = 0;
    }  // the server stops: the store drains its commit thread and closes
    failed_points += run.failures > 0 ? 1 : 0;
    for (const std::string& e : run.errors) ADD_FAILURE() << where << e;
    if (!run.errors.empty() || run.open_id.empty()) continue;
    CheckAfterRestart(path, run, where);
  }
  // Most points make a request fail (a checkpoint's may fail silently and be
  // retried by SQLite later).
  EXPECT_GT(failed_points, total / 2) << failed_points << " of " << total;
  std::printf("API fault sweep: %ld I/O points, %d made a request fail\n", total, failed_points);
}

INSTANTIATE_TEST_SUITE_P(Faults, ApiFaultTest,
                         ::testing::Values(Fault::kIoError, Fault::kDiskFull, Fault::kShortWrite),
                         [](const auto& info) {
                           return testing::fault_vfs::FaultName(info.param);
                         });

}  // namespace
}  // namespace screener::server
