#include "client/replay.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "models/runtime/screening.h"
#include "models/trainer/bundle_writer.h"
#include "tests/unit/tiny_bundle.h"

namespace screener::client {
namespace {

// A tiny bundle, trained once, and a store with sessions recorded the way
// the server records them (ScreeningSession, then AppendTurn).
class ReplayTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto cat = screener::testing::ShippedCatalogue();
    ASSERT_TRUE(cat.ok());
    catalogue_ = new QuestionCatalogue(std::move(cat).value());
    dir_ = new screener::testing::TempDir();
    auto corpus = screener::testing::SmallCohort(*catalogue_, dir_->File("cohort"), 6, 0.5);
    ASSERT_TRUE(corpus.ok());
    ASSERT_TRUE(TrainBundle(*corpus, *catalogue_, "cohort", dir_->File("bundle"),
                            screener::testing::TinyBundleOptions())
                    .ok());
    auto b = LoadBundle(dir_->File("bundle"), *catalogue_);
    ASSERT_TRUE(b.ok()) << b.status().ToString();
    bundle_ = b->release();
  }
  static void TearDownTestSuite() {
    delete bundle_;
    delete catalogue_;
    delete dir_;
  }

  void SetUp() override {
    StoreOptions so;
    so.synchronous_full = false;
    auto s = Store::Open(db_dir_.File("screener.db"), so);
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    store_ = std::move(s).value();
    auto token = store_->CreateToken("clinician", "test");
    ASSERT_TRUE(token.ok());
    auto rec = store_->FindToken(*token);
    ASSERT_TRUE(rec.ok() && rec->has_value());
    token_id_ = (*rec)->id;
  }

  // Runs a session through the bundle and stores it as the server would.
  std::string Record(const std::string& id, bool simulated, int max_turns) {
    SessionRecord r;
    r.id = id;
    r.token_id = token_id_;
    r.participant_ref = "P-" + id;
    r.mode = simulated ? "simulated" : "live";
    r.simulator = simulated ? bundle_->participants[0].id : "";
    r.max_turns = max_turns;
    r.bundle_id = bundle_->bundle_id;
    EXPECT_TRUE(store_->CreateSession(r).ok());
    ScreeningOptions o;
    o.max_turns = max_turns;
    o.simulator = simulated ? 0 : -1;
    auto engine = ScreeningSession::Start(*bundle_, *catalogue_, o);
    EXPECT_TRUE(engine.ok());
    int turn = 1;
    while (!engine->done()) {
      const NextQuestion n = engine->Next();
      const std::string text = simulated ? "" : "I went to the garden with my daughter " + id;
      auto v = engine->ResponseVector(text);
      EXPECT_TRUE(v.ok());
      EXPECT_TRUE(engine->Apply(n.question, *v).ok());
      const ScreeningPrediction p = engine->prediction();
      TurnRecord t;
      t.session_id = id;
      t.turn = turn++;
      t.question_id = catalogue_->question(n.question).id;
      t.response_text = text;
      t.response_vector = *v;
      t.p_mci = p.p_mci;
      t.p_nl = p.p_nl;
      t.tau = p.tau;
      t.bundle_id = bundle_->bundle_id;
      turns_[id].push_back(t);
    }
    return id;
  }
  void Commit(const std::string& id) {
    for (const TurnRecord& t : turns_[id]) {
      auto o = store_->AppendTurn(t);
      ASSERT_TRUE(o.ok() && o->kind == AppendOutcome::kInserted) << o.status().ToString();
    }
  }

  static QuestionCatalogue* catalogue_;
  static Bundle* bundle_;
  static screener::testing::TempDir* dir_;
  screener::testing::TempDir db_dir_;
  std::unique_ptr<Store> store_;
  std::int64_t token_id_ = 0;
  std::map<std::string, std::vector<TurnRecord>> turns_;
};
QuestionCatalogue* ReplayTest::catalogue_ = nullptr;
Bundle* ReplayTest::bundle_ = nullptr;
screener::testing::TempDir* ReplayTest::dir_ = nullptr;

TEST_F(ReplayTest, TheSameBundleReplaysStoredSessionsIdentically) {
  Commit(Record("live1", false, 4));
  Commit(Record("sim1", true, 5));
  ASSERT_TRUE(store_->EndSession("live1", "eof", "{}", bundle_->bundle_id).ok());
  auto report = ReplayStore(*store_, *bundle_, *catalogue_, std::nullopt, {});
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  ASSERT_EQ(report->sessions.size(), 2u);
  EXPECT_EQ(report->identical, 2);
  EXPECT_EQ(report->differences, 0);
  EXPECT_EQ(report->sessions[0].end_reason, "eof");
  for (const auto& s : report->sessions) {
    EXPECT_TRUE(s.identical());
    EXPECT_EQ(s.replayed_turns, s.stored_turns);
    EXPECT_GE(s.stored_turns, 2);
    // The recomputed prediction rests on every replayed answer and carries
    // the stop rule's advice.
    ASSERT_TRUE(s.prediction.has_value());
    EXPECT_EQ(s.prediction->answers, s.replayed_turns);
    EXPECT_EQ(s.prediction->p_mci, turns_[s.session_id].back().p_mci);
    EXPECT_EQ(s.prediction->early_stop,
              bundle_->stop_rule.ShouldStop(s.prediction->p_mci, s.prediction->answers));
  }
  const auto j = nlohmann::json::parse(ReplayReportJson(*report));
  EXPECT_EQ(j["summary"]["differences"], 0);
  EXPECT_EQ(j["summary"]["identical"], 2);
  EXPECT_EQ(j["sessions"][0]["prediction"]["answers"], report->sessions[0].replayed_turns);
  const std::string text = ReplayReportText(*report);
  EXPECT_NE(text.find("identical"), std::string::npos);
  EXPECT_NE(text.find("recomputed: P(MCI) "), std::string::npos) << text;
  EXPECT_NE(text.find(" answers (advice: "), std::string::npos) << text;
}

TEST_F(ReplayTest, AChangedPredictionIsADifferenceAndReplayGoesOn) {
  Record("live2", false, 4);
  TurnRecord& t = turns_["live2"][0];
  t.p_mci = t.p_mci > 0.5 ? t.p_mci - 0.1 : t.p_mci + 0.1;
  t.p_nl = 1 - t.p_mci;
  t.tau += 1;
  Commit("live2");
  auto report = ReplayStore(*store_, *bundle_, *catalogue_, std::string("live2"), {});
  ASSERT_TRUE(report.ok());
  const ReplaySessionReport& s = report->sessions.at(0);
  ASSERT_EQ(s.differences.size(), 2u);
  EXPECT_EQ(s.differences[0].turn, 1);
  EXPECT_EQ(s.differences[0].what, "p_mci");
  EXPECT_EQ(s.differences[1].what, "tau");
  EXPECT_FALSE(s.diverged_at.has_value());
  EXPECT_EQ(s.replayed_turns, s.stored_turns);
}

TEST_F(ReplayTest, AnotherQuestionDivergesAndAChangedVectorIsReported) {
  Record("live3", false, 4);
  ASSERT_GE(turns_["live3"].size(), 2u);
  turns_["live3"][0].response_vector[0] += 0.5f;  // the bundle re-encodes the text: differs
  TurnRecord& t = turns_["live3"][1];
  t.question_id = t.question_id == "goodbye" ? "hobbies.any_hobbies" : "goodbye";
  Commit("live3");
  auto report = ReplayStore(*store_, *bundle_, *catalogue_, std::string("live3"), {});
  ASSERT_TRUE(report.ok());
  const ReplaySessionReport& s = report->sessions.at(0);
  ASSERT_GE(s.differences.size(), 2u);
  EXPECT_EQ(s.differences[0].what, "response_vector");
  EXPECT_EQ(s.differences[1].what, "question");
  EXPECT_EQ(s.differences[1].turn, 2);
  EXPECT_EQ(s.differences[1].stored, t.question_id);
  ASSERT_TRUE(s.diverged_at.has_value());
  EXPECT_EQ(*s.diverged_at, 2);
  EXPECT_EQ(s.replayed_turns, 1);
  EXPECT_EQ(report->diverged, 1);
  EXPECT_NE(ReplayReportText(*report).find("diverged at turn 2"), std::string::npos);
}

TEST_F(ReplayTest, SessionsTheBundleCannotStartAreNotReplayed) {
  SessionRecord r;
  r.id = "ghost";
  r.token_id = token_id_;
  r.participant_ref = "x";
  r.mode = "simulated";
  r.simulator = "nobody";
  r.max_turns = 3;
  r.bundle_id = "old";
  ASSERT_TRUE(store_->CreateSession(r).ok());
  auto report = ReplayStore(*store_, *bundle_, *catalogue_, std::nullopt, {});
  ASSERT_TRUE(report.ok());
  EXPECT_EQ(report->not_replayed, 1);
  EXPECT_NE(report->sessions[0].not_replayed.find("nobody"), std::string::npos);
  EXPECT_EQ(ReplayStore(*store_, *bundle_, *catalogue_, std::string("missing"), {}).status().code(),
            StatusCode::kNotFound);
}

}  // namespace
}  // namespace screener::client
