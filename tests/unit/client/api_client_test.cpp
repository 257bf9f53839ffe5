#include "client/api_client.h"

#include <gtest/gtest.h>

#include "tests/unit/client/scripted_server.h"

namespace screener::client {
namespace {

using json = nlohmann::json;
using testing::JsonResponse;
using testing::Reply;
using testing::Request;
using testing::ScriptedServer;

TEST(ApiWireTest, ParsesNextQuestionDoneAndPending) {
  auto done = ParseNextQuestion(json::parse(R"({"done":true})"));
  ASSERT_TRUE(done.ok());
  EXPECT_TRUE(done->done);
  auto n = ParseNextQuestion(json::parse(
      R"({"done":false,"turn":2,"question":{"id":"hobbies.any","text":"Any hobbies?","category":"hobbies"},
          "candidates":[{"id":"hobbies.any","q_value":-3.5}],"masked_categories":[]})"));
  ASSERT_TRUE(n.ok()) << n.status().ToString();
  EXPECT_EQ(n->turn, 2);
  EXPECT_EQ(n->question.id, "hobbies.any");
  EXPECT_EQ(n->question.text, "Any hobbies?");
  auto bad = ParseNextQuestion(json::parse(R"({"done":false,"turn":"2"})"));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("'turn'"), std::string::npos);
}

TEST(ApiWireTest, ParsesPredictionsWithAndWithoutScores) {
  auto none = ParsePrediction(json::parse(
      R"({"turns":0,"label":null,"p_mci":null,"p_nl":null,"tau":0,"confident_streak":0,"early_stop":false})"));
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->p_mci.has_value());
  EXPECT_EQ(none->label, "");
  auto p = ParsePrediction(json::parse(
      R"({"turns":3,"label":"MCI","p_mci":0.7,"p_nl":0.3,"tau":2,"confident_streak":2,"early_stop":true})"));
  ASSERT_TRUE(p.ok());
  EXPECT_DOUBLE_EQ(*p->p_mci, 0.7);
  EXPECT_TRUE(p->early_stop);
  const auto back = PredictionJson(*p);
  EXPECT_EQ(back["label"], "MCI");
  EXPECT_EQ(back["tau"], 2);
  EXPECT_TRUE(PredictionJson(*none)["p_mci"].is_null());
}

TEST(ApiWireTest, ParsesSessionDetailAndModel) {
  const json detail = json::parse(R"({
    "session_id":"abc","participant_ref":"P-1","mode":"live","max_turns":3,"status":"ended",
    "bundle_id":"b1","created_ms":1000,"turns":1,
    "transcript":[{"turn":1,"question_id":"greetings.how_are_you","question_text":"How are you?",
                   "response_text":"fine","p_mci":0.4,"tau":0}]})");
  auto d = ParseSessionDetail(detail);
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  EXPECT_EQ(d->summary.session_id, "abc");
  EXPECT_EQ(d->summary.turns, 1);
  ASSERT_EQ(d->transcript.size(), 1u);
  EXPECT_EQ(d->transcript[0].response_text, "fine");
  EXPECT_FALSE(d->prediction.has_value());
  EXPECT_EQ(d->raw, detail);

  auto m = ParseModel(json::parse(
      R"({"bundle_id":"b1","participants":[{"id":"P001","label":"MCI","file":"simulators/0000.bin","turns":9}]})"));
  ASSERT_TRUE(m.ok());
  ASSERT_EQ(m->participants.size(), 1u);
  EXPECT_EQ(m->participants[0].label, "MCI");
  EXPECT_FALSE(ParseModel(json::parse(R"({"bundle_id":"b1"})")).ok());
}

TEST(ApiWireTest, RequestBodiesFollowTheSchemas) {
  ApiCreateSession live;
  live.participant_ref = "P";
  EXPECT_EQ(CreateSessionJson(live), json::parse(R"({"participant_ref":"P","mode":"live"})"));
  ApiCreateSession sim;
  sim.participant_ref = "P";
  sim.mode = "simulated";
  sim.simulator = "P001";
  sim.max_turns = 5;
  EXPECT_EQ(CreateSessionJson(sim),
            json::parse(
                R"({"participant_ref":"P","mode":"simulated","simulator":"P001","max_turns":5})"));
  EXPECT_EQ(PostTurnJson(2, "q", std::nullopt), json::parse(R"({"turn":2,"question_id":"q"})"));
  EXPECT_EQ(PostTurnJson(1, "q", std::string("hi")),
            json::parse(R"({"turn":1,"question_id":"q","response_text":"hi"})"));
}

TEST(ApiWireTest, PathSegmentsAndEndReasons) {
  EXPECT_EQ(EncodePathSegment("0123abcdef"), "0123abcdef");
  EXPECT_EQ(EncodePathSegment("../x y"), "..%2Fx%20y");
  EXPECT_EQ(DoneReason("goodbye"), "goodbye");
  EXPECT_EQ(DoneReason("hobbies.any"), "budget");
}

std::unique_ptr<HttpScreeningApi> Api(const std::string& url) {
  auto u = ParseServerUrl(url);
  HttpClientOptions o;
  o.bearer_token = "scr_x";
  auto c = HttpClient::Create(*u, o);
  return std::make_unique<HttpScreeningApi>(std::move(c).value());
}

std::string Item(const std::string& id) {
  return R"({"session_id":")" + id +
         R"(","participant_ref":"P","mode":"live","status":"open","max_turns":3,"bundle_id":"b","created_ms":1})";
}

TEST(HttpScreeningApiTest, ListSessionsFollowsTheCursor) {
  std::vector<std::string> targets;
  ScriptedServer server([&](const Request& req, int) {
    const std::string t(req.target());
    targets.push_back(t);
    if (t.find("after=") == std::string::npos)
      return Reply{JsonResponse(
          200, "{\"sessions\":[" + Item("s1") + "," + Item("s2") + "],\"next\":\"s2\"}")};
    return Reply{JsonResponse(200, "{\"sessions\":[" + Item("s3") + "],\"next\":null}")};
  });
  auto api = Api(server.url());
  auto all = api->ListSessions();
  ASSERT_TRUE(all.ok()) << all.status().ToString();
  ASSERT_EQ(all->size(), 3u);
  EXPECT_EQ((*all)[2].session_id, "s3");
  EXPECT_EQ(targets, (std::vector<std::string>{"/v1/sessions?limit=100",
                                               "/v1/sessions?limit=100&after=s2"}));
  EXPECT_EQ(api->http().connections_opened(), 1);
}

TEST(HttpScreeningApiTest, AStuckCursorIsAnErrorNotALoop) {
  ScriptedServer server([&](const Request&, int) {
    return Reply{JsonResponse(200, "{\"sessions\":[" + Item("s1") + "],\"next\":\"s1\"}")};
  });
  auto api = Api(server.url());
  // First page: cursor s1; second page: the same cursor again.
  auto all = api->ListSessions();
  ASSERT_FALSE(all.ok());
  EXPECT_NE(all.status().message().find("does not advance"), std::string::npos);
}

TEST(HttpScreeningApiTest, ErrorsCarryTheProblemDetail) {
  ScriptedServer server([&](const Request& req, int) {
    if (req.target() == "/v1/model")
      return Reply{JsonResponse(
          401,
          R"({"type":"about:blank","title":"Unauthorized","status":401,"detail":"unknown or revoked token"})")};
    if (req.target() == "/v1/sessions/nope")
      return Reply{JsonResponse(
          404,
          R"({"type":"about:blank","title":"Not Found","status":404,"detail":"no session nope"})")};
    return Reply{JsonResponse(200, "not json")};
  });
  auto api = Api(server.url());
  auto m = api->GetModel();
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("the server refused the token"), std::string::npos);
  auto s = api->GetSession("nope");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kNotFound);
  EXPECT_NE(s.status().message().find("no session nope"), std::string::npos);
  auto n = api->GetNextQuestion("x");
  ASSERT_FALSE(n.ok());
  EXPECT_NE(n.status().message().find("not JSON"), std::string::npos);
}

}  // namespace
}  // namespace screener::client
