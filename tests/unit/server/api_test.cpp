#include "server/api.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <nlohmann/json.hpp>

#include "models/runtime/screening.h"
#include "models/trainer/bundle_writer.h"
#include "tests/unit/server/faulty_store.h"
#include "tests/unit/tiny_bundle.h"

namespace screener::server {
namespace {

using json = nlohmann::json;
using ::testing::HasSubstr;

using ::screener::testing::FaultyStore;  // tests/unit/server/faulty_store.h

class ApiTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto cat = testing::ShippedCatalogue();
    ASSERT_TRUE(cat.ok());
    catalogue_ = new QuestionCatalogue(std::move(cat).value());
    dir_ = new testing::TempDir();
    auto corpus = testing::SmallCohort(*catalogue_, dir_->File("cohort"), 8, 0.5);
    ASSERT_TRUE(corpus.ok());
    for (int seed : {1, 2}) {
      const std::string out = dir_->File("bundle" + std::to_string(seed));
      ASSERT_TRUE(TrainBundle(*corpus, *catalogue_, "cohort", out,
                              testing::TinyBundleOptions(static_cast<std::uint64_t>(seed)))
                      .ok());
      auto b = LoadBundle(out, *catalogue_);
      ASSERT_TRUE(b.ok());
      (seed == 1 ? bundle_ : other_) = b->release();
    }
  }
  static void TearDownTestSuite() {
    delete bundle_;
    delete other_;
    delete catalogue_;
    delete dir_;
  }

  void SetUp() override {
    auto s = Store::Open(scratch_.File("db.sqlite"));
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    store_ = std::make_unique<FaultyStore>(std::move(s).value());
    token_ = *store_->CreateToken("clinician", "t");
  }

  std::unique_ptr<Api> MakeApi(const Bundle* b) {
    auto api = Api::Create(b, catalogue_, store_.get(), {});
    EXPECT_TRUE(api.ok()) << api.status().ToString();
    return std::move(api).value();
  }

  HttpResponse Call(Api& api, const std::string& method, const std::string& target,
                    const json& body = nullptr) {
    HttpRequest r;
    r.method = method;
    r.target = target;
    r.headers["authorization"] = "Bearer " + token_;
    if (!body.is_null()) {
      r.headers["content-type"] = "application/json";
      r.body = body.dump();
    }
    return api.Handle(r);
  }

  // A request with `body` sent as it is (bytes that are not JSON or UTF-8).
  HttpResponse CallRaw(Api& api, const std::string& method, const std::string& target,
                       const std::string& body, bool with_token = true,
                       RequestInfo* info = nullptr) {
    HttpRequest r;
    r.method = method;
    r.target = target;
    if (with_token) r.headers["authorization"] = "Bearer " + token_;
    r.headers["content-type"] = "application/json";
    r.body = body;
    return api.Handle(r, info);
  }

  static QuestionCatalogue* catalogue_;
  static Bundle *bundle_, *other_;
  static testing::TempDir* dir_;
  testing::TempDir scratch_;
  std::unique_ptr<FaultyStore> store_;
  std::string token_;
};
QuestionCatalogue* ApiTest::catalogue_ = nullptr;
Bundle* ApiTest::bundle_ = nullptr;
Bundle* ApiTest::other_ = nullptr;
testing::TempDir* ApiTest::dir_ = nullptr;

TEST_F(ApiTest, AFailedWriteIs503AndLeavesTheSessionAsItWas) {
  auto api = MakeApi(bundle_);
  HttpResponse c = Call(*api, "POST", "/v1/sessions", {{"participant_ref", "p"}});
  ASSERT_EQ(c.status, 201) << c.body;
  const json created = json::parse(c.body);
  const std::string id = created["session_id"];
  const json turn = {{"turn", 1},
                     {"question_id", created["next_question"]["question"]["id"]},
                     {"response_text", "fine thanks, a little tired"}};
  store_->fail_writes = true;
  HttpResponse r = Call(*api, "POST", "/v1/sessions/" + id + "/turns", turn);
  EXPECT_EQ(r.status, 503);
  EXPECT_EQ(r.content_type, "application/problem+json");
  EXPECT_THAT(r.body, HasSubstr("disk full"));
  EXPECT_EQ(Call(*api, "GET", "/readyz").status, 503);
  // Nothing moved: the same pending question, no answered turn.
  const json next = json::parse(Call(*api, "GET", "/v1/sessions/" + id + "/next-question").body);
  EXPECT_EQ(next["turn"], 1);
  EXPECT_EQ(json::parse(Call(*api, "GET", "/v1/sessions/" + id + "/prediction").body)["turns"], 0);
  // The cause goes away: the same request succeeds.
  store_->fail_writes = false;
  r = Call(*api, "POST", "/v1/sessions/" + id + "/turns", turn);
  EXPECT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(Call(*api, "GET", "/readyz").status, 200);
  EXPECT_EQ(store_->GetTurns(id)->size(), 1u);
}

TEST_F(ApiTest, PredictionCarriesItsAnswersAndTheStopRulesAdvice) {
  const StopRule saved = bundle_->stop_rule;
  auto api = MakeApi(bundle_);
  const json created =
      json::parse(Call(*api, "POST", "/v1/sessions", {{"participant_ref", "p"}}).body);
  const std::string id = created["session_id"];
  const std::string greeting = created["next_question"]["question"]["id"];
  // A rule that stops from the second answer at any confidence.
  bundle_->stop_rule = {2, std::nextafter(0.5, 1.0)};
  HttpResponse r = Call(*api, "POST", "/v1/sessions/" + id + "/turns",
                        {{"turn", 1}, {"question_id", greeting}, {"response_text", "fine"}});
  ASSERT_EQ(r.status, 200) << r.body;
  const json first = json::parse(r.body)["prediction"];
  EXPECT_EQ(first["turns"], 1);
  EXPECT_EQ(first["answers"], 1);
  EXPECT_EQ(first["early_stop"], false);  // one answer: below min_answers
  // P(MCI) is the answer model's on the stored (scaled) answer.
  const TurnRecord stored = store_->GetTurns(id)->front();
  const AnswerModel& m = *bundle_->answer_model;
  const std::size_t q = *catalogue_->IndexOf(greeting);
  const AnswerModel::Evidence e = m.Add({}, q, m.Score(q, stored.response_vector.data()));
  EXPECT_DOUBLE_EQ(first["p_mci"].get<double>(), m.ProbabilityMci(e));
  const json next = json::parse(r.body)["next_question"];
  ASSERT_FALSE(next["done"].get<bool>());
  r = Call(*api, "POST", "/v1/sessions/" + id + "/turns",
           {{"turn", 2}, {"question_id", next["question"]["id"]}, {"response_text", "gardening"}});
  ASSERT_EQ(r.status, 200) << r.body;
  const json second = json::parse(Call(*api, "GET", "/v1/sessions/" + id + "/prediction").body);
  EXPECT_EQ(second["answers"], 2);
  EXPECT_EQ(second["early_stop"], true);
  bundle_->stop_rule = {};  // never stops
  EXPECT_EQ(json::parse(Call(*api, "GET", "/v1/sessions/" + id + "/prediction").body)["early_stop"],
            false);
  bundle_->stop_rule = saved;
}

TEST_F(ApiTest, RestartResumesOpenSessionsWhereTheyWere) {
  std::string id;
  json before;
  {
    auto api = MakeApi(bundle_);
    const json created = json::parse(Call(*api, "POST", "/v1/sessions",
                                          {{"participant_ref", "p"},
                                           {"mode", "simulated"},
                                           {"simulator", bundle_->participants[1].id}})
                                         .body);
    id = created["session_id"];
    json next = created["next_question"];
    for (int t = 1; t <= 3 && !next["done"].get<bool>(); ++t) {
      HttpResponse r = Call(*api, "POST", "/v1/sessions/" + id + "/turns",
                            {{"turn", t}, {"question_id", next["question"]["id"]}});
      ASSERT_EQ(r.status, 200) << r.body;
      next = json::parse(r.body)["next_question"];
    }
    before = json::parse(Call(*api, "GET", "/v1/sessions/" + id).body);
  }
  auto api = MakeApi(bundle_);
  EXPECT_EQ(api->resumed_sessions(), 1);
  const json after = json::parse(Call(*api, "GET", "/v1/sessions/" + id).body);
  EXPECT_EQ(after["transcript"], before["transcript"]);
  EXPECT_EQ(after["next_question"], before["next_question"]);
  EXPECT_EQ(after["prediction"], before["prediction"]);
}

TEST_F(ApiTest, ASessionOfAnotherBundleIsKeptButRefusesNewTurns) {
  std::string id;
  {
    auto api = MakeApi(bundle_);
    const json created = json::parse(Call(*api, "POST", "/v1/sessions",
                                          {{"participant_ref", "p"},
                                           {"mode", "simulated"},
                                           {"simulator", bundle_->participants[0].id}})
                                         .body);
    id = created["session_id"];
    json next = created["next_question"];
    for (int t = 1; t <= 4 && !next["done"].get<bool>(); ++t) {
      HttpResponse r = Call(*api, "POST", "/v1/sessions/" + id + "/turns",
                            {{"turn", t}, {"question_id", next["question"]["id"]}});
      next = json::parse(r.body)["next_question"];
    }
  }
  // Whether the other bundle's agent would have asked the stored questions.
  ScreeningOptions so;
  so.simulator = other_->FindParticipant(bundle_->participants[0].id);
  so.max_turns = other_->environment.max_turns;
  auto replay = ScreeningSession::Start(*other_, *catalogue_, so);
  ASSERT_TRUE(replay.ok());
  bool replays = true;
  const auto stored = store_->GetTurns(id);
  ASSERT_TRUE(stored.ok());
  for (const TurnRecord& t : *stored)
    replays = replays && replay->Apply(*catalogue_->IndexOf(t.question_id), t.response_vector).ok();

  auto api = MakeApi(other_);
  HttpResponse show = Call(*api, "GET", "/v1/sessions/" + id);
  ASSERT_EQ(show.status, 200);
  const json j = json::parse(show.body);
  EXPECT_EQ(j.contains("stale"), !replays) << show.body;
  if (!replays) {
    EXPECT_THAT(j["stale"].get<std::string>(), HasSubstr("does not replay"));
    EXPECT_EQ(Call(*api, "GET", "/v1/sessions/" + id + "/next-question").status, 409);
    EXPECT_EQ(j["transcript"].size(), store_->GetTurns(id)->size());  // still readable
  } else {
    EXPECT_EQ(Call(*api, "GET", "/v1/sessions/" + id + "/next-question").status, 200);
  }
}

TEST_F(ApiTest, RoutesAreTemplatedForMetrics) {
  EXPECT_EQ(Api::RouteOf("POST", "/v1/sessions/abc/turns"), "POST /v1/sessions/{id}/turns");
  EXPECT_EQ(Api::RouteOf("GET", "/v1/sessions?limit=3"), "GET /v1/sessions");
  EXPECT_EQ(Api::RouteOf("GET", "/v1/sessions/abc"), "GET /v1/sessions/{id}");
  EXPECT_EQ(Api::RouteOf("GET", "/healthz"), "GET /healthz");
  EXPECT_EQ(Api::RouteOf("GET", "/secret/../x"), "other");
  auto api = MakeApi(bundle_);
  api->Observe("GET", "/healthz", 200, 0.002);
  api->Observe("BREW", "other", 405, 0.001);
  const std::string m = api->MetricsText();
  EXPECT_THAT(
      m,
      HasSubstr("screener_http_requests_total{method=\"GET\",route=\"/healthz\",code=\"200\"} 1"));
  // A method a client made up is counted as "other": the label set stays small.
  EXPECT_THAT(m, HasSubstr("{method=\"other\",route=\"other\",code=\"405\"} 1"));
  EXPECT_THAT(m, HasSubstr("le=\"0.0025\"} 1"));
  EXPECT_THAT(m, HasSubstr("screener_open_sessions 0"));
}

TEST_F(ApiTest, ProblemsAreRfc9457) {
  const HttpResponse p = Problem(409, "Conflict", "why");
  EXPECT_EQ(p.content_type, "application/problem+json");
  EXPECT_EQ(
      json::parse(p.body),
      json({{"type", "about:blank"}, {"title", "Conflict"}, {"status", 409}, {"detail", "why"}}));
}

TEST_F(ApiTest, EachConflictHasItsOwnProblemType) {
  const HttpResponse p =
      ProblemOf(Status::FailedPrecondition("why").WithReason(service::reason::kTurnOutOfOrder));
  EXPECT_EQ(p.status, 409);
  EXPECT_EQ(json::parse(p.body)["type"], "https://screener.invalid/problems/turn-out-of-order");
  EXPECT_EQ(json::parse(ProblemOf(Status::FailedPrecondition("x")).body)["type"], "about:blank");
  const HttpResponse u =
      ProblemOf(Status::Unauthenticated("no").WithReason(service::reason::kTokenInvalid));
  EXPECT_EQ(u.status, 401);
  ASSERT_EQ(u.headers.size(), 1u);
  EXPECT_EQ(u.headers[0].second, "Bearer error=\"invalid_token\"");
}

TEST_F(ApiTest, TheRouteTableGivesMethodNotAllowedWithAllow) {
  auto api = MakeApi(bundle_);
  const HttpResponse r = Call(*api, "DELETE", "/v1/sessions");
  EXPECT_EQ(r.status, 405);
  ASSERT_EQ(r.headers.size(), 1u);
  EXPECT_EQ(r.headers[0], std::make_pair(std::string("Allow"), std::string("GET, HEAD, POST")));
  EXPECT_EQ(Call(*api, "GET", "/v1/nowhere").status, 404);
  RequestInfo info;
  HttpRequest h;
  h.method = "GET";
  h.target = "/metrics";
  const HttpResponse m = api->Handle(h, &info);
  EXPECT_EQ(m.status, 200);
  EXPECT_EQ(m.content_type, "text/plain; version=0.0.4; charset=utf-8");
  EXPECT_THAT(m.body, HasSubstr("screener_open_sessions 0"));
  EXPECT_THAT(m.body, HasSubstr("method=\"DELETE\",route=\"/v1/sessions\",code=\"405\""));
  EXPECT_THAT(m.body, HasSubstr("screener_build_info{version=\""));
  EXPECT_THAT(m.body, HasSubstr("\nprocess_resident_memory_bytes "));
  EXPECT_THAT(m.body, HasSubstr("\nprocess_open_fds "));
  EXPECT_EQ(info.route, "GET /metrics");
}

// RFC 9110, 9.3.2: HEAD wherever GET is, with GET's status and headers (the
// transport leaves the body out).
TEST_F(ApiTest, HeadIsAnsweredWhereverGetIs) {
  auto api = MakeApi(bundle_);
  for (const std::string target : {"/healthz", "/readyz", "/v1/questions", "/v1/model"}) {
    const HttpResponse get = Call(*api, "GET", target);
    const HttpResponse head = Call(*api, "HEAD", target);
    EXPECT_EQ(head.status, 200) << target;
    EXPECT_EQ(head.content_type, get.content_type) << target;
    EXPECT_EQ(head.body.size(), get.body.size()) << target;
    EXPECT_EQ(head.headers, get.headers) << target;
  }
  EXPECT_EQ(Call(*api, "HEAD", "/v1/sessions/nope").status, 404);
  const HttpResponse post_only = Call(*api, "HEAD", "/v1/sessions/x/turns");
  EXPECT_EQ(post_only.status, 405);
  ASSERT_EQ(post_only.headers.size(), 1u);
  EXPECT_EQ(post_only.headers[0].second, "POST");
  EXPECT_EQ(Api::RouteOf("HEAD", "/healthz"), "HEAD /healthz");
}

TEST_F(ApiTest, AnotherContentTypeIs415) {
  auto api = MakeApi(bundle_);
  HttpRequest r;
  r.method = "POST";
  r.target = "/v1/sessions";
  r.headers["authorization"] = "Bearer " + token_;
  r.headers["content-type"] = "text/plain";
  r.body = R"({"participant_ref":"p"})";
  const HttpResponse p = api->Handle(r);
  EXPECT_EQ(p.status, 415);
  EXPECT_EQ(p.content_type, "application/problem+json");
  const json j = json::parse(p.body);
  EXPECT_EQ(j["title"], "Unsupported Media Type");
  EXPECT_EQ(j["type"], "https://screener.invalid/problems/unsupported-media-type");
  r.headers["content-type"] = "application/json; charset=utf-8";
  EXPECT_EQ(api->Handle(r).status, 201);
}

// Found by probing the running server (issue 14, section 0): each was a 500.
TEST_F(ApiTest, OutOfRangeNumbersAndInvalidUtf8Are400NotServerErrors) {
  auto api = MakeApi(bundle_);
  const json created =
      json::parse(Call(*api, "POST", "/v1/sessions", {{"participant_ref", "p"}}).body);
  const std::string id = created["session_id"];
  const std::string q = created["next_question"]["question"]["id"];
  const std::string turns = "/v1/sessions/" + id + "/turns";
  struct Case {
    std::string target, body, field;
  };
  const std::vector<Case> cases = {
      {"/v1/sessions", R"({"participant_ref":"x","max_turns":1e400})", "max_turns"},
      {"/v1/sessions", R"({"participant_ref":"x","max_turns":-1e400})", "max_turns"},
      {"/v1/sessions/" + id + "/end", R"({"reason":1e999})", "reason"},
      {turns, R"({"turn":1e400,"question_id":"q"})", "turn"},
      {turns, "{\"turn\":1,\"question_id\":\"" + q + "\",\"response_text\":\"abc\xff\"}", ""},
      {turns, "{\"turn\":1,\"question_id\":\"" + q + "\",\"response_text\":\"\xc0\xaf\"}", ""},
      {turns, "{\"turn\":1,\"question_id\":\"" + q + "\",\"response_text\":\"\xed\xa0\x80\"}", ""},
      {turns, "{\"turn\":1,\"question_id\":\"" + q + "\",\"response_text\":\"\xe2\x82\"}", ""},
      {turns,
       "{\"turn\":1,\"question_id\":\"a\xff"
       "b\"}",
       ""},
      {turns,
       "{\"turn\":1,\"qu\xff"
       "estion_id\":\"q\"}",
       ""},
      {"/v1/sessions", "{\"participant_ref\":\"\xff\"}", ""},
  };
  for (const Case& c : cases) {
    const HttpResponse r = CallRaw(*api, "POST", c.target, c.body);
    EXPECT_EQ(r.status, 400) << c.body << " -> " << r.body;
    ASSERT_NO_THROW(json::parse(r.body)) << r.body;
    const std::string detail = json::parse(r.body)["detail"];
    if (!c.field.empty()) {
      EXPECT_THAT(detail, HasSubstr("field '" + c.field + "'")) << c.body;
    }
    EXPECT_THAT(detail, ::testing::Not(HasSubstr("json.exception"))) << detail;
  }
  EXPECT_EQ(store_->GetTurns(id)->size(), 0u);
  // A Content-Type of bytes that are not UTF-8 is quoted, escaped.
  HttpRequest h;
  h.method = "POST";
  h.target = "/v1/sessions";
  h.headers["authorization"] = "Bearer " + token_;
  h.headers["content-type"] = "text/\xff";
  h.body = "{}";
  const HttpResponse ct = api->Handle(h);
  EXPECT_EQ(ct.status, 415);
  EXPECT_THAT(json::parse(ct.body)["detail"].get<std::string>(), HasSubstr("text/\\xff"));
}

TEST_F(ApiTest, DuplicateKeysAreRefusedNotLastWins) {
  auto api = MakeApi(bundle_);
  const json created =
      json::parse(Call(*api, "POST", "/v1/sessions", {{"participant_ref", "p"}}).body);
  const std::string id = created["session_id"];
  const std::string q = created["next_question"]["question"]["id"];
  const HttpResponse r =
      CallRaw(*api, "POST", "/v1/sessions/" + id + "/turns",
              R"({"turn":5,"turn":1,"question_id":")" + q + R"(","response_text":"fine"})");
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_THAT(r.body, HasSubstr("duplicate field 'turn'"));
  EXPECT_EQ(store_->GetTurns(id)->size(), 0u);
  EXPECT_EQ(
      CallRaw(*api, "POST", "/v1/sessions", R"({"participant_ref":"a","participant_ref":"b"})")
          .status,
      400);
}

TEST_F(ApiTest, MalformedJsonGetsAPlainMessageWithTheByteOffset) {
  auto api = MakeApi(bundle_);
  const HttpResponse r = CallRaw(*api, "POST", "/v1/sessions", "{not json");
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(json::parse(r.body)["detail"], "malformed JSON at byte 3");
}

TEST_F(ApiTest, TargetBytesThatAreNotUtf8AreNotFoundNotServerErrors) {
  auto api = MakeApi(bundle_);
  for (const std::string target : {"/\xff", "/healthz\xff", "/v1\xff"}) {
    const HttpResponse r = CallRaw(*api, "GET", target, "", /*with_token=*/false);
    EXPECT_TRUE(r.status == 404 || r.status == 401) << target << " -> " << r.status << r.body;
    EXPECT_NO_THROW(json::parse(r.body));
  }
  const HttpResponse r = CallRaw(*api, "GET",
                                 "/v1/sessions/a\xff"
                                 "b",
                                 "");
  EXPECT_EQ(r.status, 404) << r.body;
  EXPECT_THAT(json::parse(r.body)["detail"].get<std::string>(), HasSubstr("a\\xffb"));
  EXPECT_EQ(CallRaw(*api, "DELETE", "/healthz\xff", "", false).status, 404);
  EXPECT_EQ(CallRaw(*api, "GET\xff", "/healthz", "", false).status, 405);
}

TEST_F(ApiTest, TheLoggedSessionSegmentIsEscapedAndCapped) {
  auto api = MakeApi(bundle_);
  RequestInfo info;
  CallRaw(*api, "GET",
          "/v1/sessions/a\xff"
          "b\n\"c",
          "", true, &info);
  EXPECT_EQ(info.session_id, "a\\xffb\\x0a\\x22c");
  CallRaw(*api, "GET", "/v1/sessions/" + std::string(10000, 'z'), "", true, &info);
  EXPECT_EQ(info.session_id, std::string(64, 'z') + "...(10000 bytes)");
}

TEST_F(ApiTest, FailedAuthenticationsFromOneAddressGet429WithRetryAfter) {
  ApiOptions o;
  o.failed_auth_burst = 2;
  auto made = Api::Create(bundle_, catalogue_, store_.get(), o);
  ASSERT_TRUE(made.ok());
  Api& api = **made;
  HttpRequest r;
  r.method = "GET";
  r.target = "/v1/questions";
  r.remote = "192.0.2.7";
  r.headers["authorization"] = "Bearer scr_guess";
  EXPECT_EQ(api.Handle(r).status, 401);
  EXPECT_EQ(api.Handle(r).status, 401);
  HttpResponse refused = api.Handle(r);
  EXPECT_EQ(refused.status, 429);
  ASSERT_EQ(refused.headers.size(), 1u);
  EXPECT_EQ(refused.headers[0].first, "Retry-After");
  r.headers["authorization"] = "Bearer " + token_;  // even a valid token waits
  EXPECT_EQ(api.Handle(r).status, 429);
  r.remote = "192.0.2.8";
  EXPECT_EQ(api.Handle(r).status, 200);
}

TEST_F(ApiTest, ReadyzAfterAFailedTurnWriteIs503AndNamesNoFile) {
  auto api = MakeApi(bundle_);
  const json created =
      json::parse(Call(*api, "POST", "/v1/sessions", {{"participant_ref", "p"}}).body);
  const std::string id = created["session_id"];
  const json turn = {{"turn", 1},
                     {"question_id", created["next_question"]["question"]["id"]},
                     {"response_text", "fine"}};
  store_->fail_appends = true;  // as SQLITE_FULL on a turn while a one-row probe fits
  EXPECT_EQ(Call(*api, "POST", "/v1/sessions/" + id + "/turns", turn).status, 503);
  HttpRequest probe;
  probe.method = "GET";
  probe.target = "/readyz";
  const HttpResponse ready = api->Handle(probe);
  EXPECT_EQ(ready.status, 503);
  EXPECT_THAT(ready.body, ::testing::Not(HasSubstr("disk full")));
  store_->fail_appends = false;
  EXPECT_EQ(Call(*api, "POST", "/v1/sessions/" + id + "/turns", turn).status, 200);
  EXPECT_EQ(api->Handle(probe).status, 200);
  store_->fail_writes = true;
  const HttpResponse unwritable = api->Handle(probe);
  EXPECT_EQ(unwritable.status, 503);
  EXPECT_THAT(unwritable.body, ::testing::Not(HasSubstr("disk full")));
  store_->fail_writes = false;
}

}  // namespace
}  // namespace screener::server
