#include "models/runtime/screening.h"

#include <gtest/gtest.h>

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
    ASSERT_LE(answered, 5);  // greeting + at most 4
  }
  EXPECT_TRUE(s->Next().done);
  EXPECT_EQ(s->Apply(bundle_->greeting, std::vector<float>(bundle_->encoder->dim())).code(),
            StatusCode::kFailedPrecondition);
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

TEST_F(ScreeningTest, SimulatedSessionMatchesTheGreedyEpisodeAndReplaysExactly) {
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
  // The same questions as the agent's greedy episode with this simulator.
  const BundleParticipant& bp = bundle_->participants[2];
  EnvironmentOptions eo = bundle_->environment;
  auto env = DialogueEnvironment::Create(*catalogue_, bundle_->scorer, bundle_->encoder->dim(),
                                         bp.summary.size(), bundle_->greeting, eo);
  ASSERT_TRUE(env.ok());
  EnvParticipant ep{&bp.simulator, bp.summary, bp.label, nullptr};
  const EpisodeTrace tr = RunGreedyEpisode(&*env, bundle_->policy, &ep);
  ASSERT_EQ(turns.size(), tr.questions.size() + 1);
  for (std::size_t i = 0; i < tr.questions.size(); ++i)
    EXPECT_EQ(turns[i + 1].first, tr.questions[i]);
  EXPECT_DOUBLE_EQ(s->prediction().p_mci, tr.p_mci.back());

  // Replaying the stored vectors into a fresh session reproduces it.
  auto r = ScreeningSession::Start(*bundle_, *catalogue_, o);
  ASSERT_TRUE(r.ok());
  for (const auto& [q, v] : turns) {
    ASSERT_EQ(r->Next().question, q);
    ASSERT_TRUE(r->Apply(q, v).ok());
  }
  EXPECT_DOUBLE_EQ(r->prediction().p_mci, s->prediction().p_mci);
}

}  // namespace
}  // namespace screener
