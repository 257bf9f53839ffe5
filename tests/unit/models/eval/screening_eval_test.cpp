#include "models/eval/screening_eval.h"

#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <utility>

#include "models/eval/policy_selection.h"
#include "models/eval/screening_summary.h"
#include "models/trainer/agent_pipeline.h"
#include "tests/unit/tiny_bundle.h"

namespace screener {
namespace {

using json = nlohmann::json;

// Two people: p0 answered question 3 twice and question 5 once; p1 answered
// question 4 once (2-dimensional vectors numbered by row).
EncodedCorpus HandMadeCorpus() {
  EncodedCorpus c;
  c.dim = 2;
  auto turn = [](std::size_t q, bool answered, std::size_t row) {
    return EncodedTurn{q, answered, row};
  };
  c.participants.push_back({"p0",
                            1,
                            {{"c0", {turn(0, true, 0), turn(3, true, 1), turn(5, true, 2)}},
                             {"c1", {turn(3, true, 3), turn(6, false, 0)}}}});
  c.participants.push_back({"p1", 0, {{"c2", {turn(4, true, 4)}}}});
  for (int r = 0; r < 5; ++r) c.vectors.insert(c.vectors.end(), {float(r), float(10 * r)});
  return c;
}

TEST(CorpusRespondentTest, OnlyRealAnswersAreAskableAndRepeatsTakeTheNextOne) {
  const EncodedCorpus c = HandMadeCorpus();
  const CorpusRespondent r(&c, {0, 1}, 8);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r.id(0), "p0");
  EXPECT_EQ(r.label(0), 1);
  EXPECT_EQ(r.label(1), 0);
  EXPECT_TRUE(r.Askable(0, 3, 0));
  EXPECT_TRUE(r.Askable(0, 3, 1));
  EXPECT_FALSE(r.Askable(0, 3, 2));
  EXPECT_FALSE(r.Askable(0, 6, 0));  // asked but not answered
  EXPECT_FALSE(r.Askable(0, 4, 0));  // p1's question
  EXPECT_TRUE(r.Askable(1, 4, 0));
  auto first = r.Answer(0, 3, 1, 0), second = r.Answer(0, 3, 7, 1);
  ASSERT_TRUE(first.ok() && second.ok());
  EXPECT_TRUE(first->text.empty());
  EXPECT_EQ(first->vector, (std::vector<float>{1, 10}));
  EXPECT_EQ(second->vector, (std::vector<float>{3, 30}));
  EXPECT_EQ(r.Answer(0, 6, 1, 0).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(r.CorpusOrder(0), (std::vector<std::size_t>{0, 3, 5}));
}

// Another draw of a person's answers: each question's answers in a seeded
// order, the same answers and the same askable questions.
TEST(CorpusRespondentTest, AnAnswerOrderSeedShufflesEachQuestionsAnswersOnly) {
  const EncodedCorpus c = HandMadeCorpus();
  const CorpusRespondent real(&c, {0, 1}, 8);
  std::set<std::vector<float>> firsts;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    const CorpusRespondent r(&c, {0, 1}, 8, seed);
    for (std::size_t q = 0; q < 8; ++q)
      for (int n = 0; n < 3; ++n) EXPECT_EQ(r.Askable(0, q, n), real.Askable(0, q, n));
    auto a = r.Answer(0, 3, 1, 0), b = r.Answer(0, 3, 2, 1), only = r.Answer(0, 5, 3, 0);
    ASSERT_TRUE(a.ok() && b.ok() && only.ok());
    EXPECT_EQ(std::set<std::vector<float>>({a->vector, b->vector}),
              std::set<std::vector<float>>({{1, 10}, {3, 30}}));
    EXPECT_EQ(only->vector, (std::vector<float>{2, 20}));
    EXPECT_EQ(CorpusRespondent(&c, {0, 1}, 8, seed).Answer(0, 3, 1, 0)->vector, a->vector);
    firsts.insert(a->vector);
  }
  EXPECT_EQ(firsts.size(), 2u);  // both orders occur over 16 seeds
}

TEST(CalibrationTest, ExpectedCalibrationErrorWeighsBinsByCount) {
  // Bin [0.2, 0.3): 4 predictions of 0.25, one MCI (rate 0.25): error 0.
  // Bin [0.8, 0.9): 2 predictions of 0.8, no MCI: error 0.8.
  const std::vector<double> p = {0.25, 0.25, 0.25, 0.25, 0.8, 0.8};
  const std::vector<int> y = {1, 0, 0, 0, 0, 0};
  EXPECT_NEAR(ExpectedCalibrationError(p, y, 10), 0.8 * 2 / 6, 1e-12);
  const auto bins = ReliabilityBins(p, y, 10);
  ASSERT_EQ(bins.size(), 10u);
  EXPECT_EQ(bins[2].count, 4u);
  EXPECT_DOUBLE_EQ(bins[2].mci_rate, 0.25);
  EXPECT_EQ(bins[8].count, 2u);
  EXPECT_DOUBLE_EQ(ExpectedCalibrationError({0.0, 1.0}, {0, 1}, 10), 0.0);
}

class ScreeningEvalTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto cat = testing::ShippedCatalogue();
    ASSERT_TRUE(cat.ok());
    catalogue_ = new QuestionCatalogue(std::move(cat).value());
    dir_ = new testing::TempDir();
    auto corpus = testing::SmallCohort(*catalogue_, dir_->path(), 16, 0.5);
    ASSERT_TRUE(corpus.ok());
    corpus_ = new Corpus(std::move(corpus).value());
  }
  static void TearDownTestSuite() {
    delete corpus_;
    delete catalogue_;
    delete dir_;
  }
  static ScreeningEvalOptions Options(EvalProtocol protocol, int threads) {
    ScreeningEvalOptions o;
    o.pipeline = *PipelineProfile("quick");
    o.pipeline.simulator.hidden = 16;
    o.pipeline.dqn.hidden = 16;
    o.pipeline.dqn.episodes_per_participant = 2;
    o.pipeline.threads = threads;
    o.splits.splits = 2;
    o.protocols = {protocol};
    o.ks = {1, 3, 6};
    o.answer_model.calibration_folds = 3;
    o.agent = *EvidenceAgentProfile("quick");
    o.agent.dqn.hidden = 16;
    o.agent.episodes = 40;
    o.agent_respondents = 4;
    o.select_folds = 2;
    o.select_k = 3;
    return o;
  }
  static json Stable(const ScreeningEvaluation& e) {
    json d = json::parse(e.ToJson());
    d.erase("seconds");
    return d;
  }
  static QuestionCatalogue* catalogue_;
  static Corpus* corpus_;
  static testing::TempDir* dir_;
};
QuestionCatalogue* ScreeningEvalTest::catalogue_ = nullptr;
Corpus* ScreeningEvalTest::corpus_ = nullptr;
testing::TempDir* ScreeningEvalTest::dir_ = nullptr;

TEST_F(ScreeningEvalTest, RestrictedRunsEveryPolicyIncludingTheCorpusOrder) {
  auto docs = RunScreeningEvaluation(*corpus_, *catalogue_, Options(EvalProtocol::kRestricted, 2));
  ASSERT_TRUE(docs.ok()) << docs.status().ToString();
  ASSERT_EQ(docs->size(), 1u);
  const ScreeningEvaluation* e = &docs->front();
  EXPECT_EQ(e->protocol, "restricted");
  std::set<std::string> policies;
  for (const ScreeningRow& r : e->rows) {
    policies.insert(r.policy);
    EXPECT_LE(r.mean_questions, r.k);
    EXPECT_GE(r.ece, 0.0);
    EXPECT_EQ(r.per_split_auc.size(), 2u);
  }
  EXPECT_EQ(policies,
            (std::set<std::string>{"dqn", "greedy", "ranked", "random", "corpus", "served"}));
  EXPECT_EQ(e->stops.size(), 6u);
  // A rule per split and policy: the candidates' chosen on their own
  // held-out paths, served's its policy's, random's and corpus's the default
  // (random orders).
  ASSERT_EQ(e->stop_rules.size(), 12u);
  std::map<std::pair<std::size_t, std::string>, const SplitStopRule*> rule;
  for (const SplitStopRule& r : e->stop_rules) rule[{r.split, r.policy}] = &r;
  for (const SplitSelection& s : e->selections) {
    const SplitStopRule* served = rule.at({s.split, "served"});
    const SplitStopRule* own = rule.at({s.split, s.selection.policy});
    EXPECT_EQ(served->min_answers, own->min_answers);
    EXPECT_EQ(served->confidence, own->confidence);
    EXPECT_EQ(served->answers_saved, own->answers_saved);
    const SplitStopRule* random = rule.at({s.split, "random"});
    const SplitStopRule* corpus = rule.at({s.split, "corpus"});
    EXPECT_EQ(random->answers_saved, corpus->answers_saved);
    EXPECT_EQ(random->paths, corpus->paths);
  }
  // The served policy of each split was chosen on its training side, and its
  // rows are that policy's interviews.
  ASSERT_EQ(e->selections.size(), 2u);
  for (const SplitSelection& s : e->selections) {
    EXPECT_EQ(s.selection.protocol, "restricted");
    EXPECT_EQ(s.selection.k, 3);
    ASSERT_EQ(s.selection.scores.size(), 3u);
    const ScreeningRow* served = nullptr;
    const ScreeningRow* chosen = nullptr;
    for (const ScreeningRow& r : e->rows) {
      if (r.k != 6) continue;
      if (r.policy == "served") served = &r;
      if (r.policy == s.selection.policy) chosen = &r;
    }
    ASSERT_TRUE(served && chosen);
    EXPECT_EQ(served->per_split_auc[s.split], chosen->per_split_auc[s.split]);
  }
  EXPECT_FALSE(e->paired.empty());
  EXPECT_EQ(e->budget, 6);
}

// Policy selection's held-out paths: per candidate, path_draws paths per
// person, each the prior then P(MCI) after every answer; the first draw's
// P after k are the scored ones, and asking for paths does not change the
// choice.
TEST_F(ScreeningEvalTest, SelectionKeepsEachCandidatesHeldOutPaths) {
  auto cat_encoder = MakePipelineEncoder(*PipelineProfile("quick"));
  ASSERT_TRUE(cat_encoder.ok());
  auto encoded = EncodeCorpus(*corpus_, **cat_encoder);
  ASSERT_TRUE(encoded.ok());
  std::vector<std::size_t> people(encoded->participants.size());
  for (std::size_t i = 0; i < people.size(); ++i) people[i] = i;
  const std::size_t greeting = *catalogue_->IndexOf("greetings.how_are_you");
  PolicySelectionOptions o;
  o.candidates = {"greedy", "ranked"};
  o.folds = 2;
  o.k = 3;
  o.answer_model.calibration_folds = 3;
  auto plain = SelectPolicy(*encoded, people, *catalogue_, **cat_encoder, greeting, o, 5);
  o.path_budget = 8;
  o.path_draws = 3;
  PolicyPaths paths;
  auto with = SelectPolicy(*encoded, people, *catalogue_, **cat_encoder, greeting, o, 5, &paths);
  ASSERT_TRUE(plain.ok() && with.ok()) << with.status().ToString();
  EXPECT_EQ(plain->policy, with->policy);
  for (std::size_t c = 0; c < 2; ++c) EXPECT_EQ(plain->scores[c].auc, with->scores[c].auc);
  ASSERT_EQ(paths.size(), 2u);
  for (const auto& [policy, ps] : paths) {
    ASSERT_EQ(ps.size(), 3 * people.size()) << policy;
    bool differ = false;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      EXPECT_GE(ps[i].p_mci.size(), 2u);
      EXPECT_LE(ps[i].p_mci.size(), 10u);  // the prior, the opening, 8 questions
      EXPECT_EQ(ps[i].label, encoded->participants[ps[i].participant].label);
      for (double p : ps[i].p_mci) EXPECT_TRUE(p > 0 && p < 1);
      if (i >= people.size()) differ |= ps[i].p_mci != ps[i - people.size()].p_mci;
    }
    EXPECT_TRUE(differ) << policy << ": the shuffled draws repeat the first";
  }
  o.path_budget = -1;
  EXPECT_EQ(
      SelectPolicy(*encoded, people, *catalogue_, **cat_encoder, greeting, o, 5).status().code(),
      StatusCode::kInvalidArgument);
}

TEST_F(ScreeningEvalTest, SameSeedSameDocumentAcrossThreadCounts) {
  ScreeningEvalOptions one = Options(EvalProtocol::kPaper, 1);
  one.protocols = {EvalProtocol::kPaper, EvalProtocol::kRestricted};
  ScreeningEvalOptions two = one;
  two.pipeline.threads = 2;
  auto a = RunScreeningEvaluation(*corpus_, *catalogue_, one);
  auto b = RunScreeningEvaluation(*corpus_, *catalogue_, two);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->size(), 2u);
  EXPECT_EQ(Stable((*a)[0]).dump(), Stable((*b)[0]).dump());
  EXPECT_EQ(Stable((*a)[1]).dump(), Stable((*b)[1]).dump());
  EXPECT_EQ((*a)[0].protocol, "paper");
  EXPECT_EQ((*a)[1].protocol, "restricted");
  // The same models serve both protocols: the same stop rules (restricted
  // also runs the corpus order, which paper cannot).
  const json restricted = Stable((*a)[1]);
  json restricted_rules = json::array();
  for (const json& r : restricted["stop_rules"])
    if (r["policy"] != "corpus") restricted_rules.push_back(r);
  EXPECT_EQ(Stable((*a)[0])["stop_rules"], restricted_rules);
  one.protocols = {EvalProtocol::kPaper, EvalProtocol::kPaper};
  EXPECT_EQ(RunScreeningEvaluation(*corpus_, *catalogue_, one).status().code(),
            StatusCode::kInvalidArgument);
}

TEST_F(ScreeningEvalTest, SimulatorRespondentAnswersWithThePersonsOwnSimulator) {
  const ScreeningEvalOptions o = Options(EvalProtocol::kPaper, 1);
  auto encoder = MakePipelineEncoder(o.pipeline);
  ASSERT_TRUE(encoder.ok());
  auto corpus = EncodeCorpus(*corpus_, **encoder);
  ASSERT_TRUE(corpus.ok());
  auto sims = TrainSimulators(*corpus, catalogue_->size(), o.pipeline, nullptr, nullptr);
  ASSERT_TRUE(sims.ok());
  const SimulatorRespondent r(&*corpus, &*sims, {3, 1});
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r.id(0), corpus->participants[3].id);
  EXPECT_EQ(r.label(1), corpus->participants[1].label);
  EXPECT_TRUE(r.Askable(0, 7, 0));
  std::vector<float> expected(corpus->dim);
  (*sims)[3]->Predict(7, expected.data());
  auto a = r.Answer(0, 7, 4, 0);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->vector, expected);
  EXPECT_TRUE(a->text.empty());
}

// A respondent that answers every question with the same words: no policy
// can learn anything from it, and the factory sees the split's test ids.
class ConstantRespondent : public Respondent {
 public:
  explicit ConstantRespondent(std::vector<std::string> ids) : ids_(std::move(ids)) {}
  std::size_t size() const override { return ids_.size(); }
  const std::string& id(std::size_t i) const override { return ids_[i]; }
  int label(std::size_t i) const override { return static_cast<int>(i % 2); }
  bool Askable(std::size_t, std::size_t, int) const override { return true; }
  Result<RespondentAnswer> Answer(std::size_t, std::size_t, int, int) const override {
    return RespondentAnswer{"well i went to the shop and bought some bread", {}};
  }

 private:
  std::vector<std::string> ids_;
};

TEST_F(ScreeningEvalTest, LiveUsesTheGivenRespondentAndRefusesToRunWithoutOne) {
  ScreeningEvalOptions o = Options(EvalProtocol::kLive, 2);
  o.dqn = false;
  EXPECT_EQ(RunScreeningEvaluation(*corpus_, *catalogue_, o).status().code(),
            StatusCode::kInvalidArgument);
  std::vector<std::size_t> sizes;
  o.live_respondent =
      [](std::size_t, const std::vector<std::string>& ids) -> Result<std::unique_ptr<Respondent>> {
    std::vector<std::string> people = ids;
    people.insert(people.end(), {"x1", "x2"});
    return std::unique_ptr<Respondent>(std::make_unique<ConstantRespondent>(people));
  };
  auto docs = RunScreeningEvaluation(*corpus_, *catalogue_, o);
  ASSERT_TRUE(docs.ok()) << docs.status().ToString();
  const ScreeningEvaluation* e = &docs->front();
  for (const ScreeningRow& r : e->rows) {
    // Greedy and ranked ask everyone the same questions, who all answer
    // alike: nobody can be told apart.
    if (r.policy != "random") {
      EXPECT_DOUBLE_EQ(r.auc.mean, 0.5) << r.policy << "@" << r.k;
    }
    EXPECT_DOUBLE_EQ(r.mean_questions, r.k);  // every question askable
  }
  EXPECT_EQ(e->test_people_per_split, e->rows.front().interviews / 2);
}

}  // namespace
}  // namespace screener
