// The v1 wire types: every response body read back from its ToJson text
// writes the same text again, and every request body the client writes is
// read back by the server's parser as the same request.
#include "common/api/v1.h"

#include <gtest/gtest.h>

namespace screener::api {
namespace {

NextQuestionBody PendingNext() {
  NextQuestionBody n;
  n.turn = 2;
  n.question = {"hobbies.any", "Any hobbies?", "hobbies"};
  n.policy = "greedy";
  n.value_kind = "expected_information";
  n.candidates = {{"hobbies.any", 0.25}, {"family.kids", 0.125}};
  n.masked_categories = {"greetings"};
  return n;
}

PredictionBody Scored() {
  PredictionBody p;
  p.turns = 3;
  p.answers = 3;
  p.label = "MCI";
  p.p_mci = 0.7123456789012345;
  p.p_nl = 1 - p.p_mci;
  p.tau = 2;
  p.confident_streak = 2;
  p.early_stop = true;
  p.p_mci_low = 0.31;
  p.p_mci_high = 0.9375;
  p.outlook_answers = 4;
  return p;
}

SessionSummaryBody Summary(const std::string& simulator) {
  return {
      "abc",         "P-1", simulator.empty() ? "live" : "simulated", simulator, 7, "open", "b1",
      1700000000123, 2};
}

TEST(ApiV1ReadTest, NextQuestionRoundTrips) {
  const std::string pending = ToJson(PendingNext());
  auto n = ParseNextQuestionBody(pending);
  ASSERT_TRUE(n.ok()) << n.status().ToString();
  EXPECT_EQ(n->question.id, "hobbies.any");
  ASSERT_EQ(n->candidates.size(), 2u);
  EXPECT_EQ(n->candidates[1].value, 0.125);
  EXPECT_EQ(n->policy, "greedy");
  EXPECT_EQ(n->value_kind, "expected_information");
  EXPECT_EQ(ToJson(*n), pending);
  NextQuestionBody done;
  done.done = true;
  auto d = ParseNextQuestionBody(ToJson(done));
  ASSERT_TRUE(d.ok());
  EXPECT_TRUE(d->done);
  EXPECT_EQ(ToJson(*d), R"({"done":true})");
}

TEST(ApiV1ReadTest, PredictionRoundTripsWithAndWithoutScores) {
  const std::string scored = ToJson(Scored());
  auto p = ParsePredictionBody(scored);
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  EXPECT_DOUBLE_EQ(p->p_mci, Scored().p_mci);
  EXPECT_DOUBLE_EQ(p->p_mci_low, 0.31);
  EXPECT_DOUBLE_EQ(p->p_mci_high, 0.9375);
  EXPECT_EQ(p->outlook_answers, 4);
  EXPECT_EQ(ToJson(*p), scored);
  const std::string none = ToJson(PredictionBody{});
  auto n = ParsePredictionBody(none);
  ASSERT_TRUE(n.ok()) << n.status().ToString();
  EXPECT_EQ(n->label, "");
  EXPECT_EQ(ToJson(*n), none);
}

TEST(ApiV1ReadTest, PredictionCarriesAnswersAndTheStopAdvice) {
  const std::string scored = ToJson(Scored());
  EXPECT_NE(scored.find(R"("turns":3,"answers":3,"label":"MCI")"), std::string::npos) << scored;
  EXPECT_NE(scored.find(R"("early_stop":true)"), std::string::npos) << scored;
  // A body of a server before bundle format 2 has no answers: its prediction
  // rested on every turn.
  auto old = ParsePredictionBody(
      R"({"turns":4,"label":"NL","p_mci":0.2,"p_nl":0.8,"tau":1,"confident_streak":0,)"
      R"("early_stop":false})");
  ASSERT_TRUE(old.ok()) << old.status().ToString();
  EXPECT_EQ(old->answers, 4);
  auto bad = ParsePredictionBody(R"({"turns":4,"answers":"four","label":null,"tau":0})");
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("answers"), std::string::npos);
}

TEST(ApiV1ReadTest, SessionBodiesRoundTrip) {
  SessionCreatedBody created{Summary("P001"), PendingNext()};
  auto c = ParseSessionCreatedBody(ToJson(created));
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_EQ(c->summary.simulator, "P001");
  EXPECT_EQ(ToJson(*c), ToJson(created));

  SessionDetailBody detail;
  detail.summary = Summary("");
  detail.transcript = {{1, "greetings.how_are_you", "How are you?", "fine", 0.4, 0},
                       {2, "hobbies.any", "Any hobbies?", "walking", 0.55, 1}};
  detail.prediction = Scored();
  detail.next_question = PendingNext();
  auto d = ParseSessionDetailBody(ToJson(detail));
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  EXPECT_EQ(ToJson(*d), ToJson(detail));
  SessionDetailBody stale;
  stale.summary = Summary("");
  stale.stale = "the bundle changed";
  auto s = ParseSessionDetailBody(ToJson(stale));
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_FALSE(s->prediction.has_value());
  EXPECT_FALSE(s->next_question.has_value());
  EXPECT_EQ(ToJson(*s), ToJson(stale));
}

TEST(ApiV1ReadTest, TurnEndAndListBodiesRoundTrip) {
  TurnResultBody turn{4, Scored(), PendingNext()};
  auto t = ParseTurnResultBody(ToJson(turn));
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  EXPECT_EQ(ToJson(*t), ToJson(turn));

  for (const std::optional<PredictionBody>& p :
       {std::optional<PredictionBody>(Scored()), std::optional<PredictionBody>()}) {
    SessionEndedBody ended{Summary(""), p};
    auto e = ParseSessionEndedBody(ToJson(ended));
    ASSERT_TRUE(e.ok()) << e.status().ToString();
    EXPECT_EQ(e->prediction.has_value(), p.has_value());
    EXPECT_EQ(ToJson(*e), ToJson(ended));
  }

  SessionListBody list;
  list.sessions = {{"s1", "P-1", "live", "open", 7, "b1", 1},
                   {"s2", "P-2", "simulated", "ended", 3, "b1", 2}};
  for (const std::string& next : {std::string("s2"), std::string()}) {
    list.next = next;
    auto l = ParseSessionListBody(ToJson(list));
    ASSERT_TRUE(l.ok()) << l.status().ToString();
    EXPECT_EQ(l->next, next);
    EXPECT_EQ(ToJson(*l), ToJson(list));
  }
}

TEST(ApiV1ReadTest, ModelReadsTheManifestParts) {
  auto m = ParseModelBody(
      R"({"bundle_id":"b1","participants":[{"id":"P001","label":"MCI","file":"s/0.bin"},{"id":"P002"}]})");
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(m->bundle_id, "b1");
  ASSERT_EQ(m->participants.size(), 2u);
  EXPECT_EQ(m->participants[0].label, "MCI");
  EXPECT_EQ(m->participants[1].label, "");
}

// The message of a failed parse (empty when it did not fail).
template <typename T>
std::string ErrorOf(const Result<T>& r) {
  return r.ok() ? "" : std::string(r.status().message());
}

TEST(ApiV1ReadTest, ErrorsNameTheObjectAndTheField) {
  EXPECT_EQ(ErrorOf(ParseNextQuestionBody(R"({"done":false,"turn":"2"})")),
            "NextQuestion field 'turn' must be an integer");
  EXPECT_EQ(ErrorOf(ParseNextQuestionBody(R"({"done":false,"turn":2,"question":{"id":"q"}})")),
            "Question field 'text' must be a string");
  EXPECT_EQ(ErrorOf(ParsePredictionBody(R"({"turns":1,"label":"NL","p_mci":null,"tau":0})")),
            "Prediction field 'p_mci' must be a number");
  EXPECT_EQ(ErrorOf(ParsePredictionBody("[1]")), "Prediction is not a JSON object");
  EXPECT_EQ(ErrorOf(ParsePredictionBody("{")), "Prediction is not JSON");
  EXPECT_EQ(ErrorOf(ParseSessionDetailBody(
                R"({"session_id":"a","participant_ref":"p","mode":"live","max_turns":3,
                    "status":"open","bundle_id":"b","created_ms":1,"transcript":[{"turn":1}]})")),
            "transcript entry field 'question_id' must be a string");
  EXPECT_EQ(ErrorOf(ParseSessionEndedBody(R"({"session_id":"a"})")),
            "SessionEnded field 'participant_ref' must be a string");
  EXPECT_EQ(ErrorOf(ParseTurnResultBody(R"({"turn":2,"prediction":{"turns":1,"tau":0}})")),
            "TurnResult field 'next_question' must be an object");
  EXPECT_EQ(ErrorOf(ParseSessionListBody(R"({"sessions":{}})")),
            "SessionList field 'sessions' must be an array");
  EXPECT_EQ(ErrorOf(ParseModelBody(R"({"bundle_id":"b1"})")),
            "manifest field 'participants' must be an array");
  EXPECT_EQ(ErrorOf(ParseSessionDetailBody(
                R"({"session_id":"a","participant_ref":"p","mode":"live","max_turns":3,
                    "status":"open","bundle_id":"b","created_ms":1,"turns":-1,"transcript":[]})")),
            "SessionDetail field 'turns' must be a non-negative integer");
}

TEST(ApiV1WriteTest, RequestBodiesReadBackAsTheSameRequest) {
  CreateSessionRequest live{"P", std::string("live"), std::nullopt, std::nullopt};
  EXPECT_EQ(ToJson(live), R"({"participant_ref":"P","mode":"live"})");
  CreateSessionRequest sim{"P", std::string("simulated"), std::string("P001"), 5};
  EXPECT_EQ(ToJson(sim),
            R"({"participant_ref":"P","mode":"simulated","simulator":"P001","max_turns":5})");
  auto back = ParseCreateSessionRequest(ToJson(sim), "application/json");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->simulator, "P001");
  EXPECT_EQ(back->max_turns, 5);

  EXPECT_EQ(ToJson(TurnRequest{2, "q", ""}), R"({"turn":2,"question_id":"q"})");
  const TurnRequest live_turn{1, "q", "hi \"there\""};
  auto turn = ParseTurnRequest(ToJson(live_turn), "application/json");
  ASSERT_TRUE(turn.ok()) << turn.status().ToString();
  EXPECT_EQ(turn->turn, 1);
  EXPECT_EQ(turn->response_text, live_turn.response_text);

  EXPECT_EQ(ToJson(EndSessionRequest{std::string("budget")}), R"({"reason":"budget"})");
  EXPECT_EQ(ToJson(EndSessionRequest{}), "{}");
  auto end = ParseEndSessionRequest(ToJson(EndSessionRequest{std::string("eof")}), "");
  ASSERT_TRUE(end.ok());
  EXPECT_EQ(end->reason, "eof");
}

std::string RequestError(const Result<CreateSessionRequest>& r) {
  return r.ok() ? "ok" : r.status().message();
}

// Issue 14, section 0: what nlohmann's DOM parser lets through (duplicate
// keys, last wins), throws outside parse_error (a number out of range), or
// words with the input's bytes (invalid UTF-8).
TEST(ApiV1RequestTest, RefusesWhatTheJsonParserLetsThroughWithPlainMessages) {
  EXPECT_EQ(RequestError(ParseCreateSessionRequest(R"({"participant_ref":"x","max_turns":1e400})",
                                                   "application/json")),
            "field 'max_turns' is out of range at byte 40");
  EXPECT_EQ(
      RequestError(ParseCreateSessionRequest(R"({"participant_ref":"x","max_turns":-1e400})", "")),
      "field 'max_turns' is out of range at byte 41");
  auto end = ParseEndSessionRequest(R"({"reason":1e999})", "");
  ASSERT_FALSE(end.ok());
  EXPECT_EQ(end.status().message(), "field 'reason' is out of range at byte 15");
  EXPECT_EQ(RequestError(ParseCreateSessionRequest("1e400", "")),
            "a number is out of range at byte 5");
  auto dup = ParseTurnRequest(R"({"turn":5,"turn":1,"question_id":"q"})", "");
  ASSERT_FALSE(dup.ok());
  EXPECT_EQ(dup.status().message(), "duplicate field 'turn'");
  EXPECT_EQ(RequestError(ParseCreateSessionRequest(R"({"participant_ref":{"a":1,"a":2}})", "")),
            "duplicate field 'a'");
  for (const char* bad : {"\xff", "\xc0\xaf", "\xed\xa0\x80", "\xe2\x82"}) {
    const std::string value = std::string(R"({"participant_ref":"ab)") + bad + "\"}";
    EXPECT_EQ(RequestError(ParseCreateSessionRequest(value, ""))
                  .rfind("invalid UTF-8 in a string at byte ", 0),
              0u)
        << RequestError(ParseCreateSessionRequest(value, ""));
    const std::string key = std::string("{\"a") + bad + R"(":1})";
    EXPECT_EQ(RequestError(ParseCreateSessionRequest(key, "")).rfind("invalid UTF-8", 0), 0u);
  }
  EXPECT_EQ(RequestError(ParseCreateSessionRequest("{not json", "")), "malformed JSON at byte 3");
  EXPECT_EQ(RequestError(ParseCreateSessionRequest("{}", "text/\xff\n")),
            "Content-Type must be application/json, got 'text/\\xff\\x0a'");
  // A body without any of these parses.
  EXPECT_EQ(RequestError(ParseCreateSessionRequest(R"({"participant_ref":"p","max_turns":3})", "")),
            "ok");
}

TEST(ApiV1WriteTest, AProblemQuotingBytesThatAreNotUtf8StillWrites) {
  ProblemBody p;
  p.detail =
      "no session a\xff"
      "b";
  std::string text;
  ASSERT_NO_THROW(text = ToJson(p));
  EXPECT_NE(text.find("no session a\xef\xbf\xbd"
                      "b"),
            std::string::npos)
      << text;  // U+FFFD
}

}  // namespace
}  // namespace screener::api
