#include "models/runtime/screening.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "models/trainer/bundle_writer.h"
#include "tests/unit/tiny_bundle.h"

namespace screener {
namespace {

class ScreeningTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto cat = testing::ShippedCatalogue();
    ASSERT_TRUE(cat.ok());
    catalogue_ = new QuestionCatalogue(std::move(cat).value());
    dir_ = new testing::TempDir();
    auto corpus = testing::SmallCohort(*catalogue_, dir_->File("cohort"), 8, 0.5);
    ASSERT_TRUE(corpus.ok());
    ASSERT_TRUE(TrainBundle(*corpus, *catalogue_, "cohort", dir_->File("bundle"),
                            testing::TinyBundleOptions())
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
  // The bundle's answer model's calibrated P(MCI) over `turns` (question,
  // scaled vector), computed apart from the session.
  static double AnswerModelP(const std::vector<std::pair<std::size_t, std::vector<float>>>& turns) {
    const AnswerModel& m = *bundle_->answer_model;
    AnswerModel::Evidence e;
    for (const auto& [q, v] : turns) e = m.Add(e, q, m.Score(q, v.data()));
    return m.ProbabilityMci(e);
  }
  // A session (live with `simulator` -1: the same few answers in turn) played
  // to its end; its (question, vector) turns and the prediction after each.
  struct Run {
    std::vector<std::pair<std::size_t, std::vector<float>>> turns;
    std::vector<ScreeningPrediction> predictions;
  };
  static Run PlayRun(int simulator) {
    ScreeningOptions o;
    o.simulator = simulator;
    auto s = ScreeningSession::Start(*bundle_, *catalogue_, o);
    EXPECT_TRUE(s.ok());
    Run run;
    const char* answers[] = {"i am fine thank you", "um I forget the the name of it",
                             "we went to the lake with the grandchildren on sunday"};
    for (std::size_t i = 0; s.ok() && !s->done(); ++i) {
      const std::size_t q = s->Next().question;
      auto v = s->ResponseVector(answers[i % 3]);
      EXPECT_TRUE(v.ok());
      run.turns.emplace_back(q, *v);
      EXPECT_TRUE(s->Apply(q, *v).ok());
      run.predictions.push_back(s->prediction());
    }
    return run;
  }
  // The live run and one simulated run per participant.
  static std::vector<Run> AllRuns() {
    std::vector<Run> runs = {PlayRun(-1)};
    for (std::size_t p = 0; p < bundle_->participants.size(); ++p)
      runs.push_back(PlayRun(static_cast<int>(p)));
    return runs;
  }
  static QuestionCatalogue* catalogue_;
  static Bundle* bundle_;
  static testing::TempDir* dir_;
};
QuestionCatalogue* ScreeningTest::catalogue_ = nullptr;
Bundle* ScreeningTest::bundle_ = nullptr;
testing::TempDir* ScreeningTest::dir_ = nullptr;

TEST_F(ScreeningTest, LiveSessionStartsWithTheGreetingAndEndsWithinTheBudget) {
  ScreeningOptions o;
  o.max_turns = 4;
  auto s = ScreeningSession::Start(*bundle_, *catalogue_, o);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  NextQuestion n = s->Next();
  EXPECT_FALSE(n.done);
  EXPECT_EQ(n.turn, 1);
  EXPECT_EQ(n.question, bundle_->greeting);
  EXPECT_EQ(s->prediction().label, "");
  int answered = 0;
  while (!s->done()) {
    n = s->Next();
    const NextQuestion again = s->Next();  // side-effect free
    EXPECT_EQ(again.question, n.question);
    if (answered > 0) {
      ASSERT_FALSE(n.top.empty());
      EXPECT_EQ(n.top[0].first, n.question);
      EXPECT_LE(n.top.size(), 3u);
    }
    auto v = s->ResponseVector("well I went to the garden yesterday and um I saw my daughter");
    ASSERT_TRUE(v.ok()) << v.status().ToString();
    ASSERT_TRUE(s->Apply(n.question, *v).ok());
    ++answered;
    const ScreeningPrediction p = s->prediction();
    EXPECT_EQ(p.turns, answered);
    EXPECT_NEAR(p.p_mci + p.p_nl, 1.0, 1e-12);
    EXPECT_TRUE(p.label == "MCI" || p.label == "NL");
    // The outlook looks ahead over the questions left in the budget and
    // holds the current P(MCI) once none is left.
    EXPECT_EQ(p.outlook_answers, 5 - answered);
    EXPECT_LE(p.p_mci_low, p.p_mci_high);
    if (p.outlook_answers == 0) {
      EXPECT_EQ(p.p_mci_low, p.p_mci);
      EXPECT_EQ(p.p_mci_high, p.p_mci);
    } else {
      EXPECT_LT(p.p_mci_low, p.p_mci_high);
    }
    ASSERT_LE(answered, 5);  // greeting + at most 4
  }
  EXPECT_TRUE(s->Next().done);
  EXPECT_EQ(s->Apply(bundle_->greeting, std::vector<float>(bundle_->encoder->dim())).code(),
            StatusCode::kFailedPrecondition);
}

TEST_F(ScreeningTest, AnotherAskableQuestionIsAnsweredAndTheNextChosenFromThere) {
  ScreeningOptions o;
  o.simulator = 0;
  auto s = ScreeningSession::Start(*bundle_, *catalogue_, o);
  ASSERT_TRUE(s.ok());
  const std::size_t dim = bundle_->encoder->dim();
  ASSERT_TRUE(s->Apply(s->Next().question, *s->ResponseVector("")).ok());
  const std::size_t suggested = s->Next().question;
  const std::vector<unsigned char> allowed = [&] {
    std::vector<unsigned char> m(catalogue_->size(), 0);
    for (std::size_t q = 0; q < m.size(); ++q) m[q] = s->CheckAskable(q).ok() ? 1 : 0;
    return m;
  }();
  std::size_t other = catalogue_->size();
  for (std::size_t q = 0; q < allowed.size() && other == catalogue_->size(); ++q)
    if (allowed[q] && q != suggested) other = q;
  ASSERT_LT(other, catalogue_->size());
  // The simulator answers the question asked, not the suggestion.
  std::vector<float> expected(dim);
  bundle_->simulator->Predict(0, other, expected.data());
  auto v = s->ResponseVector(other, "");
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(*v, expected);
  ASSERT_TRUE(s->Apply(other, *v).ok());
  EXPECT_EQ(s->asked().back(), other);
  EXPECT_NE(s->Next().question, other);  // never asked twice
  EXPECT_EQ(s->CheckAskable(other).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(s->CheckAskable(catalogue_->goodbye_index()).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(s->CheckAskable(catalogue_->size()).code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(s->CheckAskable(s->Next().question).ok());
}

TEST_F(ScreeningTest, RejectsAnAnswerToAnotherQuestionAndBadInput) {
  auto s = ScreeningSession::Start(*bundle_, *catalogue_, {});
  ASSERT_TRUE(s.ok());
  const std::size_t wrong = catalogue_->goodbye_index();
  EXPECT_EQ(s->Apply(wrong, std::vector<float>(bundle_->encoder->dim())).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(s->Apply(bundle_->greeting, std::vector<float>(3)).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(s->ResponseVector("").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(s->ResponseVector("\xff\xfe").status().code(), StatusCode::kInvalidArgument);
  ScreeningOptions o;
  o.max_turns = 99;
  EXPECT_EQ(ScreeningSession::Start(*bundle_, *catalogue_, o).status().code(),
            StatusCode::kInvalidArgument);
  o = {};
  o.simulator = 8;
  EXPECT_EQ(ScreeningSession::Start(*bundle_, *catalogue_, o).status().code(),
            StatusCode::kInvalidArgument);
}

TEST_F(ScreeningTest, PreviewLeavesTheSessionUnchangedUntilCommitted) {
  auto s = ScreeningSession::Start(*bundle_, *catalogue_, {});
  ASSERT_TRUE(s.ok());
  auto answer = [&](const char* text) {
    auto v = s->ResponseVector(text);
    EXPECT_TRUE(v.ok());
    return *v;
  };
  ASSERT_TRUE(s->Apply(s->Next().question, answer("i am fine thank you")).ok());
  const NextQuestion before = s->Next();
  const ScreeningPrediction p0 = s->prediction();
  auto preview = s->Preview(before.question, answer("we went to the lake with the grandchildren"));
  ASSERT_TRUE(preview.ok()) << preview.status().ToString();
  // Nothing changed yet: the same pending question, prediction and turn count.
  EXPECT_EQ(s->Next().question, before.question);
  EXPECT_EQ(s->prediction().p_mci, p0.p_mci);
  EXPECT_EQ(s->answered(), 1);
  EXPECT_EQ(preview->prediction().turns, 2);
  // A discarded preview leaves no trace; a committed one is the new state,
  // equal to applying the same answer directly.
  auto direct = ScreeningSession::Start(*bundle_, *catalogue_, {});
  ASSERT_TRUE(direct.ok());
  ASSERT_TRUE(direct->Apply(direct->Next().question, answer("i am fine thank you")).ok());
  ASSERT_TRUE(
      direct->Apply(before.question, answer("we went to the lake with the grandchildren")).ok());
  const double previewed = preview->prediction().p_mci;
  ASSERT_TRUE(s->Commit(std::move(preview).value()).ok());
  EXPECT_EQ(s->answered(), 2);
  EXPECT_EQ(s->prediction().p_mci, previewed);
  EXPECT_EQ(s->prediction().p_mci, direct->prediction().p_mci);
  EXPECT_EQ(s->Next().question, direct->Next().question);
}

TEST_F(ScreeningTest, AStalePreviewIsRefused) {
  auto s = ScreeningSession::Start(*bundle_, *catalogue_, {});
  ASSERT_TRUE(s.ok());
  auto v = s->ResponseVector("hello there");
  ASSERT_TRUE(v.ok());
  auto first = s->Preview(s->Next().question, *v);
  auto second = s->Preview(s->Next().question, *v);
  ASSERT_TRUE(first.ok() && second.ok());
  ASSERT_TRUE(s->Commit(std::move(first).value()).ok());
  EXPECT_EQ(s->Commit(std::move(second).value()).code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(s->answered(), 1);
}

TEST_F(ScreeningTest, SimulatedSessionFollowsTheServedPolicyAndReplaysExactly) {
  ScreeningOptions o;
  o.simulator = 2;
  auto s = ScreeningSession::Start(*bundle_, *catalogue_, o);
  ASSERT_TRUE(s.ok());
  std::vector<std::pair<std::size_t, std::vector<float>>> turns;
  while (!s->done()) {
    const NextQuestion n = s->Next();
    auto v = s->ResponseVector("");
    ASSERT_TRUE(v.ok());
    turns.emplace_back(n.question, *v);
    ASSERT_TRUE(s->Apply(n.question, *v).ok());
  }
  // The same questions as the served policy on the serving-time state
  // rebuilt apart from the session from the same answers.
  auto state = EvidenceState::Create(*catalogue_, &*bundle_->answer_model, bundle_->agent_horizon);
  ASSERT_TRUE(state.ok());
  ASSERT_EQ(turns.front().first, bundle_->greeting);
  for (std::size_t i = 0; i < turns.size(); ++i) {
    if (i > 0) {
      const std::vector<unsigned char> mask = state->Mask();
      std::size_t want = 0;
      if (bundle_->served_policy == "dqn") {
        want = bundle_->policy.Greedy(state->Features().data(), mask.data());
      } else if (bundle_->served_policy == "greedy") {
        GreedyPolicy g(&*bundle_->answer_model);
        want = g.Choose(state->evidence(), mask, 1).front().question;
      } else {
        RankedPolicy r = *bundle_->ranked;
        want = r.Choose(state->evidence(), mask, 1).front().question;
      }
      EXPECT_EQ(turns[i].first, want) << "turn " << i + 1;
    }
    const auto& [q, v] = turns[i];
    state->Record(q, bundle_->answer_model->Score(q, v.data()));
  }
  EXPECT_EQ(turns.size(), static_cast<std::size_t>(bundle_->environment.max_turns) + 1);
  // The prediction is the answer model's on the simulator's answers.
  EXPECT_DOUBLE_EQ(s->prediction().p_mci, AnswerModelP(turns));
  EXPECT_EQ(s->prediction().answers, static_cast<int>(turns.size()));

  // Replaying the stored vectors into a fresh session reproduces it.
  auto r = ScreeningSession::Start(*bundle_, *catalogue_, o);
  ASSERT_TRUE(r.ok());
  for (const auto& [q, v] : turns) {
    ASSERT_EQ(r->Next().question, q);
    ASSERT_TRUE(r->Apply(q, v).ok());
  }
  EXPECT_DOUBLE_EQ(r->prediction().p_mci, s->prediction().p_mci);
}

TEST_F(ScreeningTest, PredictionIsTheAnswerModelsOverEveryAnsweredTurn) {
  std::set<double> seen;
  for (const Run& run : AllRuns()) {
    ASSERT_FALSE(run.predictions.empty());
    for (std::size_t i = 0; i < run.predictions.size(); ++i) {
      const ScreeningPrediction& p = run.predictions[i];
      EXPECT_EQ(p.answers, static_cast<int>(i + 1));
      EXPECT_EQ(p.turns, p.answers);
      const std::vector<std::pair<std::size_t, std::vector<float>>> so_far(
          run.turns.begin(), run.turns.begin() + static_cast<std::ptrdiff_t>(i + 1));
      EXPECT_DOUBLE_EQ(p.p_mci, AnswerModelP(so_far)) << "after " << i + 1 << " answers";
      EXPECT_EQ(p.label, p.p_mci >= 0.5 ? "MCI" : "NL");
      seen.insert(p.p_mci);
    }
  }
  // Different answers move it: the prediction is not a constant.
  EXPECT_GT(seen.size(), 2u);
}

TEST_F(ScreeningTest, EarlyStopFollowsTheBundlesStopRule) {
  const StopRule saved = bundle_->stop_rule;
  bundle_->stop_rule = {};
  double least = 1.0, most = 0.5;
  for (const Run& run : AllRuns())
    for (const ScreeningPrediction& p : run.predictions) {
      EXPECT_FALSE(p.early_stop);  // a rule that never stops
      least = std::min(least, std::max(p.p_mci, p.p_nl));
      most = std::max(most, std::max(p.p_mci, p.p_nl));
    }
  ASSERT_LT(least, most);
  // Confidence between the least and most confident predictions: the rule
  // says stop at some answers and continue at others.
  const StopRule rules[] = {{1, (least + most) / 2}, {2, std::nextafter(0.5, 1.0)}};
  int stopped = 0, continued = 0;
  for (const StopRule& rule : rules) {
    bundle_->stop_rule = rule;
    for (const Run& run : AllRuns())
      for (const ScreeningPrediction& p : run.predictions) {
        EXPECT_EQ(p.early_stop, rule.ShouldStop(p.p_mci, p.answers))
            << "rule {" << rule.min_answers << ", " << rule.confidence << "} at " << p.answers;
        ++(p.early_stop ? stopped : continued);
      }
  }
  bundle_->stop_rule = saved;
  EXPECT_GT(stopped, 0);
  EXPECT_GT(continued, 0);
}

TEST_F(ScreeningTest, ABundleWithoutAnAnswerModelIsRefused) {
  Bundle empty;
  empty.environment = bundle_->environment;
  empty.participants.resize(1);
  EXPECT_EQ(ScreeningSession::Start(empty, *catalogue_, {}).status().code(),
            StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace screener
