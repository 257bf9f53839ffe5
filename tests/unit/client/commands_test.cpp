#include "client/commands.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/unit/test_paths.h"

namespace screener::client {
namespace {

using json = nlohmann::json;

// An in-memory server: every session asks greeting, q.a, q.b, goodbye (or
// stops at max_turns questions after the greeting); P(MCI) is 0.9 for
// simulators whose id starts with "M", else 0.2.
class FakeApi : public ScreeningApi {
 public:
  struct Session {
    api::SessionSummaryBody summary;
    std::vector<api::TranscriptEntryBody> turns;
    std::string end_reason;
    double p = 0.5;
  };
  std::vector<api::ModelParticipantBody> participants;
  std::map<std::string, Session> sessions;
  std::vector<std::string> order;
  std::vector<std::string> posted_texts;
  Status fail_posts = Status::Ok();

  static inline const std::vector<std::string> kScript = {"greetings.how_are_you", "q.a", "q.b",
                                                          "goodbye"};

  api::NextQuestionBody Next(const Session& s) const {
    api::NextQuestionBody n;
    const int answered = static_cast<int>(s.turns.size());
    const bool said_goodbye = answered > 0 && s.turns.back().question_id == "goodbye";
    if (s.summary.status != "open" || said_goodbye || answered >= 1 + s.summary.max_turns ||
        answered >= static_cast<int>(kScript.size())) {
      n.done = true;
      return n;
    }
    n.turn = answered + 1;
    n.question = {kScript[answered], "text of " + kScript[answered], "x"};
    return n;
  }
  api::PredictionBody Prediction(const Session& s) const {
    api::PredictionBody p;
    p.turns = static_cast<int>(s.turns.size());
    p.answers = p.turns;
    if (p.turns > 0) {
      p.p_mci = s.p;
      p.p_nl = 1 - s.p;
      p.label = s.p >= 0.5 ? "MCI" : "NL";
      p.tau = p.turns;
      p.confident_streak = p.turns;
      p.early_stop = p.turns >= 3;
      p.outlook_answers = s.summary.max_turns + 1 - p.turns;
      p.p_mci_low = s.p / 2;
      p.p_mci_high = (1 + s.p) / 2;
    }
    return p;
  }

  Result<api::ModelBody> GetModel() override { return api::ModelBody{"bundle-1", participants}; }
  Result<api::SessionCreatedBody> CreateSession(const api::CreateSessionRequest& r) override {
    Session s;
    s.summary.session_id = "s" + std::to_string(sessions.size() + 1);
    s.summary.participant_ref = r.participant_ref;
    s.summary.mode = r.mode.value_or("live");
    s.summary.simulator = r.simulator.value_or("");
    s.summary.max_turns = static_cast<int>(r.max_turns.value_or(35));
    s.summary.status = "open";
    s.summary.bundle_id = "bundle-1";
    s.p = s.summary.simulator.starts_with("M") ? 0.9 : 0.2;
    order.push_back(s.summary.session_id);
    auto& stored = sessions[s.summary.session_id] = s;
    return api::SessionCreatedBody{stored.summary, Next(stored)};
  }
  Result<api::NextQuestionBody> GetNextQuestion(const std::string& id) override {
    return Next(sessions.at(id));
  }
  Result<api::TurnResultBody> PostTurn(const std::string& id,
                                       const api::TurnRequest& turn) override {
    if (!fail_posts.ok()) return fail_posts;
    Session& s = sessions.at(id);
    const api::NextQuestionBody n = Next(s);
    const bool picked = turn.chosen_by == "clinician";
    if (n.done || n.turn != turn.turn || (!picked && n.question.id != turn.question_id))
      return Status::FailedPrecondition("409 Conflict");
    if (picked && (turn.question_id != "q.pick" || n.turn == 1))
      return Status::FailedPrecondition("409 Conflict: cannot ask " + turn.question_id)
          .WithReason("question-not-askable");
    posted_texts.push_back(turn.response_text);
    s.turns.push_back({n.turn, turn.question_id, n.question.text, turn.response_text, s.p, n.turn,
                       picked ? "clinician" : "agent"});
    s.summary.turns = s.turns.size();
    return api::TurnResultBody{turn.turn, Prediction(s), Next(s)};
  }
  // The catalogue: the script, a question a clinician may pick, and one the
  // fake refuses (never askable).
  Result<api::QuestionListBody> GetQuestions() override {
    api::QuestionListBody l;
    for (const std::string& id : kScript) l.questions.push_back({id, "text of " + id, "x"});
    l.questions.push_back({"q.pick", "do you have any pets?", "pets"});
    l.questions.push_back({"q.never", "a question never askable", "x"});
    return l;
  }
  Result<api::SessionEndedBody> EndSession(const std::string& id,
                                           const std::string& reason) override {
    Session& s = sessions.at(id);
    if (s.summary.status != "open") return Status::FailedPrecondition("already ended");
    s.summary.status = "ended";
    s.end_reason = reason;
    return api::SessionEndedBody{s.summary, Prediction(s)};
  }
  Result<api::SessionDetailBody> GetSession(const std::string& id) override {
    auto it = sessions.find(id);
    if (it == sessions.end()) return Status::NotFound("no session " + id);
    api::SessionDetailBody d;
    d.summary = it->second.summary;
    d.transcript = it->second.turns;
    d.prediction = Prediction(it->second);
    d.next_question = Next(it->second);
    return d;
  }
  Result<std::vector<api::SessionListItemBody>> ListSessions() override {
    std::vector<api::SessionListItemBody> out;
    for (const auto& id : order) {
      const api::SessionSummaryBody& s = sessions.at(id).summary;
      out.push_back({s.session_id, s.participant_ref, s.mode, s.status, s.max_turns, s.bundle_id,
                     s.created_ms});
    }
    return out;
  }
};

// ---------------------------------------------------------------- interview

TEST(InterviewTest, AsksAgainOnEmptyLinesAndEndsWithEofAtTheEndOfInput) {
  FakeApi api;
  std::istringstream in("I am well thank you\n\n   \nI like gardening\n");
  std::ostringstream out, err;
  InterviewOptions o;
  o.participant_ref = "P-9";
  ASSERT_TRUE(RunInterview(api, o, in, out, err).ok());
  const FakeApi::Session& s = api.sessions.at("s1");
  EXPECT_EQ(s.summary.mode, "live");
  EXPECT_EQ(s.summary.participant_ref, "P-9");
  ASSERT_EQ(s.turns.size(), 2u);  // blank lines were not sent
  EXPECT_EQ(s.turns[0].response_text, "I am well thank you");
  EXPECT_EQ(s.turns[1].response_text, "I like gardening");
  EXPECT_EQ(s.end_reason, "eof");
  EXPECT_EQ(s.summary.status, "ended");
  EXPECT_NE(out.str().find("text of q.a"), std::string::npos);
  EXPECT_NE(out.str().find("an empty answer is not sent"), std::string::npos);
  EXPECT_NE(out.str().find("P(MCI) 0.200 -> NL from 1 answer (advice: continue)"),
            std::string::npos)
      << out.str();
  EXPECT_NE(out.str().find("ended (eof): P(MCI) 0.200 -> NL from 2 answers (advice: continue)"),
            std::string::npos)
      << out.str();
  // The outlook: the range P(MCI) is likely to end in, if the rest is asked.
  EXPECT_NE(out.str().find("questions left: likely (80%) 0.10-0.60"), std::string::npos)
      << out.str();
}

TEST(InterviewTest, EndsWithGoodbyeOrBudgetWhenTheServerIsDone) {
  {
    FakeApi api;
    std::istringstream in("a\nb\nc\nd\ne\nf\n");
    std::ostringstream out, err;
    ASSERT_TRUE(RunInterview(api, {}, in, out, err).ok());
    EXPECT_EQ(api.sessions.at("s1").turns.size(), 4u);
    EXPECT_EQ(api.sessions.at("s1").end_reason, "goodbye");
    EXPECT_NE(out.str().find("early stop suggested"), std::string::npos);
    // The fake advises stopping from the third answer.
    EXPECT_NE(out.str().find("from 2 answers (advice: continue)"), std::string::npos);
    EXPECT_NE(out.str().find("from 3 answers (advice: stop)"), std::string::npos);
  }
  {
    FakeApi api;
    std::istringstream in("a\nb\nc\n");
    std::ostringstream out, err;
    InterviewOptions o;
    o.max_turns = 1;
    o.json = true;
    ASSERT_TRUE(RunInterview(api, o, in, out, err).ok());
    EXPECT_EQ(api.sessions.at("s1").turns.size(), 2u);
    EXPECT_EQ(api.sessions.at("s1").end_reason, "budget");
    const json j = json::parse(out.str());  // only the result on stdout with --json
    EXPECT_EQ(j["end_reason"], "budget");
    EXPECT_EQ(j["prediction"]["turns"], 2);
    EXPECT_NE(err.str().find("text of q.a"), std::string::npos);
  }
}

TEST(InterviewTest, TheInterviewerMayFindAndAskAnotherQuestion) {
  FakeApi api;
  std::istringstream in(
      "fine\n/find pets\n/ask q.nosuch\n/ask q.never\nno pets\n/ask q.pick\n"
      "a dog called rex\n/hello\n//slash answer\n");
  std::ostringstream out, err;
  ASSERT_TRUE(RunInterview(api, {}, in, out, err).ok());
  const FakeApi::Session& s = api.sessions.at("s1");
  ASSERT_EQ(s.turns.size(), 3u) << out.str();
  EXPECT_EQ(s.turns[0].chosen_by, "agent");
  EXPECT_NE(out.str().find("q.pick  do you have any pets?"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("no question 'q.nosuch' in the catalogue"), std::string::npos);
  // The refused question is reported, its answer not recorded, the session
  // goes on.
  EXPECT_NE(out.str().find("the server refused that question"), std::string::npos);
  EXPECT_EQ(std::count(api.posted_texts.begin(), api.posted_texts.end(), "no pets"), 0);
  EXPECT_EQ(s.turns[1].question_id, "q.pick");
  EXPECT_EQ(s.turns[1].chosen_by, "clinician");
  EXPECT_EQ(s.turns[1].response_text, "a dog called rex");
  EXPECT_EQ(s.turns[2].question_id, "q.b");  // the agent goes on after the pick
  EXPECT_EQ(s.turns[2].chosen_by, "agent");
  EXPECT_NE(out.str().find("(your choice)"), std::string::npos);
  EXPECT_NE(out.str().find("commands: /ask QUESTION_ID"), std::string::npos);
  EXPECT_EQ(api.posted_texts.back(), "/slash answer");
}

TEST(InterviewTest, EmptyInputStillClosesTheSession) {
  FakeApi api;
  std::istringstream in("");
  std::ostringstream out, err;
  ASSERT_TRUE(RunInterview(api, {}, in, out, err).ok());
  EXPECT_EQ(api.sessions.at("s1").end_reason, "eof");
  EXPECT_TRUE(api.sessions.at("s1").turns.empty());
}

TEST(InterviewTest, AFailedPostEndsTheSessionAndReturnsTheError) {
  FakeApi api;
  api.fail_posts = Status::FailedPrecondition("the server refused the token (401)");
  std::istringstream in("hello\n");
  std::ostringstream out, err;
  Status s = RunInterview(api, {}, in, out, err);
  EXPECT_EQ(s.code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(api.sessions.at("s1").end_reason, "client error");
}

// ---------------------------------------------------------------- simulate

TEST(SimulateTest, SummaryCountsAccuracyAucAndTurns) {
  std::vector<SimulationResult> r(4);
  r[0].label = 1, r[0].p_mci = 0.9, r[0].turns = 4;
  r[1].label = 1, r[1].p_mci = 0.4, r[1].turns = 6;
  r[2].label = 0, r[2].p_mci = 0.3, r[2].turns = 2;
  r[3].p_mci = 0.8, r[3].turns = 4;  // no label: not in accuracy or AUC
  const SimulationSummary s = SummariseSimulations(r);
  EXPECT_EQ(s.participants, 4);
  EXPECT_EQ(s.labelled, 3);
  EXPECT_NEAR(*s.accuracy, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(*s.auc, 1.0, 1e-12);  // both MCI above the NL
  EXPECT_DOUBLE_EQ(s.mean_turns, 4.0);
  r.resize(1);
  EXPECT_FALSE(SummariseSimulations(r).auc.has_value());  // one class
  EXPECT_FALSE(SummariseSimulations({}).accuracy.has_value());
}

TEST(SimulateTest, AllRunsEveryParticipantWithoutTextAndReportsJson) {
  FakeApi api;
  api.participants = {{"M1", "MCI"}, {"N1", "NL"}, {"N2", "NL"}};
  SimulateOptions o;
  o.all = true;
  o.json = true;
  o.max_turns = 2;
  std::ostringstream out, err;
  ASSERT_TRUE(RunSimulate(api, o, out, err).ok());
  for (const auto& t : api.posted_texts) EXPECT_EQ(t, "");  // simulated: no text
  ASSERT_EQ(api.sessions.size(), 3u);
  for (const auto& [id, s] : api.sessions) {
    EXPECT_EQ(s.summary.mode, "simulated");
    EXPECT_EQ(s.summary.max_turns, 2);
    EXPECT_EQ(s.end_reason, "budget");
  }
  const json j = json::parse(out.str());
  EXPECT_EQ(j["results"].size(), 3u);
  EXPECT_EQ(j["results"][0]["participant"], "M1");
  EXPECT_EQ(j["results"][0]["predicted"], "MCI");
  EXPECT_EQ(j["summary"]["participants"], 3);
  EXPECT_DOUBLE_EQ(j["summary"]["accuracy"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["summary"]["auc"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["summary"]["mean_turns"].get<double>(), 3.0);
  // Greeting + 2 questions; the fake advises stopping from the third answer.
  EXPECT_EQ(j["results"][0]["answers"], 3);
  EXPECT_EQ(j["results"][0]["stop_advised_at"], 3);
}

TEST(SimulateTest, TheTableShowsAnswersAndTheStopAdvice) {
  FakeApi api;
  api.participants = {{"M1", "MCI"}, {"N1", "NL"}};
  SimulateOptions o;
  o.all = true;
  std::ostringstream out, err;
  o.max_turns = 1;  // two answers: never advised to stop
  ASSERT_TRUE(RunSimulate(api, o, out, err).ok());
  EXPECT_NE(out.str().find("answers advice   stop-at"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("      2 continue       -"), std::string::npos) << out.str();
  out.str("");
  o.max_turns = 3;  // greeting + 3 questions (goodbye is the fake's fourth)
  ASSERT_TRUE(RunSimulate(api, o, out, err).ok());
  EXPECT_NE(out.str().find("      4 stop           3"), std::string::npos) << out.str();
}

TEST(SimulateTest, AnUnknownParticipantIsRefusedBeforeAnySession) {
  FakeApi api;
  api.participants = {{"M1", "MCI"}};
  SimulateOptions o;
  o.participants = {"M1", "ghost"};
  std::ostringstream out, err;
  Status s = RunSimulate(api, o, out, err);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("ghost"), std::string::npos);
  EXPECT_TRUE(api.sessions.empty());
}

// ---------------------------------------------------------------- sessions

TEST(SessionsTest, TranscriptLinesAlternateAndParseBack) {
  api::SessionDetailBody d;
  d.summary.session_id = "s1";
  d.summary.participant_ref = "P-7";
  d.summary.mode = "live";
  d.transcript = {{1, "greetings.how_are_you", "How are you?", "fine", 0.4, 0},
                  {2, "hobbies.any", "", "I knit", 0.5, 1}};
  const auto lines = SessionTranscriptLines(d);
  ASSERT_EQ(lines.size(), 4u);
  std::int64_t last_turn = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    auto parsed = ParseTranscriptLine(FormatTranscriptLine(lines[i]));
    ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
    EXPECT_EQ(parsed->participant, "P-7");
    EXPECT_EQ(parsed->conversation, "s1");
    EXPECT_GT(parsed->turn, last_turn);
    last_turn = parsed->turn;
    EXPECT_EQ(parsed->speaker, i % 2 == 0 ? Speaker::kInterviewer : Speaker::kParticipant);
  }
  EXPECT_EQ(lines[0].question_id, "greetings.how_are_you");
  EXPECT_EQ(lines[1].text, "fine");
  EXPECT_EQ(lines[2].text, "hobbies.any");  // no text from the server: the id stands in
  d.summary.mode = "simulated";
  EXPECT_TRUE(SessionTranscriptLines(d).empty());
}

TEST(SessionsTest, ExportWritesLiveSessionsAndSkipsSimulatedOnes) {
  FakeApi api;
  api.participants = {{"M1", "MCI"}};
  std::istringstream in("hello there\nI garden\n");
  std::ostringstream sink;
  ASSERT_TRUE(RunInterview(api, {}, in, sink, sink).ok());
  SimulateOptions so;
  so.participants = {"M1"};
  ASSERT_TRUE(RunSimulate(api, so, sink, sink).ok());
  screener::testing::TempDir dir;
  ExportOptions o;
  o.all = true;
  o.out_path = dir.File("export.jsonl");
  std::ostringstream out, err;
  ASSERT_TRUE(RunSessionsExport(api, o, out, err).ok());
  EXPECT_NE(err.str().find("skipping session s2 (simulated: no text)"), std::string::npos);
  auto text = ReadFile(o.out_path);
  ASSERT_TRUE(text.ok());
  EXPECT_EQ(std::count(text->begin(), text->end(), '\n'), 4);
  EXPECT_NE(text->find("\"I garden\""), std::string::npos);

  o.all = false;
  o.session_ids = {"s2"};
  o.out_path = dir.File("none.jsonl");
  Status s = RunSessionsExport(api, o, out, err);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_FALSE(ReadFile(o.out_path).ok());  // nothing written
}

TEST(SessionsTest, ListAndShowAsJson) {
  FakeApi api;
  std::istringstream in("hi\n");
  std::ostringstream sink;
  ASSERT_TRUE(RunInterview(api, {}, in, sink, sink).ok());
  std::ostringstream out;
  ASSERT_TRUE(RunSessionsList(api, true, out).ok());
  const json j = json::parse(out.str());
  ASSERT_EQ(j["sessions"].size(), 1u);
  EXPECT_EQ(j["sessions"][0]["session_id"], "s1");
  std::ostringstream shown;
  ASSERT_TRUE(RunSessionsShow(api, "s1", false, shown).ok());
  EXPECT_NE(shown.str().find("[1] greetings.how_are_you"), std::string::npos);
  EXPECT_EQ(RunSessionsShow(api, "nope", true, shown).code(), StatusCode::kNotFound);
}

// The --json outputs hold the bodies exactly as the server writes them
// (api::ToJson), only indented: compacted again they are the same bytes.
TEST(SessionsTest, JsonOutputsAreTheServersBodies) {
  using ordered = nlohmann::ordered_json;
  FakeApi api;
  std::istringstream in("hi\nI walk my dog\n");
  std::ostringstream talk, result;
  InterviewOptions io;
  io.json = true;
  ASSERT_TRUE(RunInterview(api, io, in, result, talk).ok());
  api::PredictionBody last = api.Prediction(api.sessions.at("s1"));
  EXPECT_EQ(ordered::parse(result.str())["prediction"].dump(), api::ToJson(last));

  std::ostringstream shown;
  ASSERT_TRUE(RunSessionsShow(api, "s1", true, shown).ok());
  auto detail = api.GetSession("s1");
  ASSERT_TRUE(detail.ok());
  EXPECT_EQ(shown.str(), IndentJson(api::ToJson(*detail)) + "\n");
  EXPECT_EQ(ordered::parse(shown.str()).dump(), api::ToJson(*detail));

  std::ostringstream listed;
  ASSERT_TRUE(RunSessionsList(api, true, listed).ok());
  auto items = api.ListSessions();
  ASSERT_TRUE(items.ok());
  EXPECT_EQ(ordered::parse(listed.str()).dump(), api::ToJson(api::SessionListBody{*items, ""}));
}

}  // namespace
}  // namespace screener::client
