#include "client/api_client.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/unit/client/scripted_server.h"

namespace screener::client {
namespace {

using testing::JsonResponse;
using testing::Reply;
using testing::Request;
using testing::ScriptedServer;

// The bodies' readers and writers are common/api's (tests/unit/common/api);
// here: that the client sends them and reads the answers through them.

TEST(ApiWireTest, IndentKeepsKeysOrderAndNumbers) {
  const std::string body = R"({"turns":3,"label":"MCI","p_mci":0.7123456789012345,"tau":2})";
  const std::string indented = IndentJson(body);
  EXPECT_NE(indented.find("\n  \"turns\": 3,\n  \"label\""), std::string::npos) << indented;
  EXPECT_EQ(nlohmann::ordered_json::parse(indented).dump(), body);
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

TEST(HttpScreeningApiTest, SendsTheRequestBodiesAndNamesTheRequestInAnswerErrors) {
  std::vector<std::string> bodies;
  ScriptedServer server([&](const Request& req, int) {
    bodies.push_back(req.body());
    if (req.target() == "/v1/sessions/s%2F1/end") return Reply{JsonResponse(200, R"({"turn":1})")};
    return Reply{JsonResponse(200, R"({"turn":2,"prediction":{"turns":1,"tau":0}})")};
  });
  auto api = Api(server.url());
  auto turn = api->PostTurn("s/1", {2, "q.a", ""});
  ASSERT_FALSE(turn.ok());
  EXPECT_EQ(turn.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(turn.status().message(),
            "unexpected answer from the server to POST /v1/sessions/s%2F1/turns: TurnResult field "
            "'next_question' must be an object");
  auto ended = api->EndSession("s/1", "budget");
  ASSERT_FALSE(ended.ok());
  EXPECT_NE(ended.status().message().find("SessionEnded field 'session_id'"), std::string::npos);
  EXPECT_EQ(bodies, (std::vector<std::string>{R"({"turn":2,"question_id":"q.a"})",
                                              R"({"reason":"budget"})"}));
}

}  // namespace
}  // namespace screener::client
