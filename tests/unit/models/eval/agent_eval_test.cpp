#include "models/eval/agent_eval.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>

#include "tests/unit/tiny_bundle.h"

namespace screener {
namespace {

using json = nlohmann::json;

class AgentEvalTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto cat = testing::ShippedCatalogue();
    ASSERT_TRUE(cat.ok());
    catalogue_ = new QuestionCatalogue(std::move(cat).value());
    dir_ = new testing::TempDir();
    auto corpus = testing::SmallCohort(*catalogue_, dir_->path(), 14, 0.4);
    ASSERT_TRUE(corpus.ok());
    corpus_ = new Corpus(std::move(corpus).value());
  }
  static void TearDownTestSuite() {
    delete corpus_;
    delete catalogue_;
    delete dir_;
  }
  static EvaluationOptions Options(int threads) {
    EvaluationOptions o;
    o.pipeline = *PipelineProfile("quick");
    o.pipeline.simulator.hidden = 16;
    o.pipeline.dqn.hidden = 16;
    o.pipeline.dqn.episodes_per_participant = 2;
    o.pipeline.threads = threads;
    o.splits.splits = 2;
    o.ks = {1, 3, 6};
    o.rl_budgets = {3};
    return o;
  }
  // The document without wall-clock fields.
  static json Stable(const std::string& text) {
    json d = json::parse(text);
    d.erase("seconds");
    for (auto& t : d["training"]) {
      t.erase("seconds");
      t.erase("steps_per_second");
    }
    return d;
  }
  static QuestionCatalogue* catalogue_;
  static Corpus* corpus_;
  static testing::TempDir* dir_;
};
QuestionCatalogue* AgentEvalTest::catalogue_ = nullptr;
Corpus* AgentEvalTest::corpus_ = nullptr;
testing::TempDir* AgentEvalTest::dir_ = nullptr;

TEST_F(AgentEvalTest, DocumentHasEveryRowOnEverySplit) {
  auto doc = RunEvaluation(*corpus_, *catalogue_, Options(2));
  ASSERT_TRUE(doc.ok()) << doc.status().ToString();
  const json d = json::parse(doc->ToJson());
  EXPECT_EQ(d["format"], "screener.evaluation/1");
  EXPECT_EQ(d["participants"], 14);
  std::set<std::pair<std::string, int>> rows;
  for (const auto& r : d["rows"]) {
    rows.insert({r["policy"].get<std::string>(), r["k"].get<int>()});
    EXPECT_EQ(r["per_split_auc"].size(), 2u);
    const double auc = r["auc"]["mean"];
    EXPECT_GE(auc, 0.0);
    EXPECT_LE(auc, 1.0);
  }
  EXPECT_TRUE(rows.count({"corpus_all", 0}));
  for (const char* p : {"corpus", "pi", "pi_real", "random", "ranked"})
    for (int k : {1, 3, 6}) EXPECT_TRUE(rows.count({p, k})) << p << "@" << k;
  EXPECT_TRUE(rows.count({"rl_T", 3}));
  EXPECT_TRUE(rows.count({"rl_T", 6}));  // the T = max agent is always trained
  EXPECT_EQ(d["rl_budgets"], json::array({3, 6}));
  // Simulator evaluation covers participants with more than one conversation.
  const auto& se = d["simulator_evaluation"];
  EXPECT_EQ(se["participants_evaluated"].get<int>() + se["skipped_single_conversation"].get<int>(),
            14);
  EXPECT_GT(se["mse"]["mean"].get<double>(), 0.0);
  EXPECT_GT(se["baseline_mse"]["mean"].get<double>(), 0.0);
  // Policy tables: every test episode of the T = 6 agent, both splits.
  EXPECT_EQ(d["policy"]["budget"], 6);
  EXPECT_GT(d["policy"]["episodes"].get<int>(), 0);
  EXPECT_LE(d["policy"]["mean_length"].get<double>(), 6.0);
  EXPECT_EQ(d["policy"]["windows"].size(), 4u);
  EXPECT_EQ(d["training"].size(), 4u);  // 2 splits x 2 budgets
}

TEST_F(AgentEvalTest, SameSeedSameNumbersWhateverTheThreadCount) {
  auto one = RunEvaluation(*corpus_, *catalogue_, Options(1));
  auto two = RunEvaluation(*corpus_, *catalogue_, Options(2));
  ASSERT_TRUE(one.ok() && two.ok());
  EXPECT_EQ(Stable(one->ToJson()), Stable(two->ToJson()));
}

TEST_F(AgentEvalTest, CorpusRowMatchesTheBaselinesClassifier) {
  // corpus_all uses the same splits, classifier and seeds as `baselines`, so
  // it must not depend on anything agent-related.
  EvaluationOptions a = Options(2), b = Options(2);
  b.pipeline.dqn.episodes_per_participant = 3;
  b.pipeline.simulator.hidden = 8;
  auto da = RunEvaluation(*corpus_, *catalogue_, a);
  auto db = RunEvaluation(*corpus_, *catalogue_, b);
  ASSERT_TRUE(da.ok() && db.ok());
  EXPECT_EQ(json::parse(da->ToJson())["rows"][0], json::parse(db->ToJson())["rows"][0]);
}

TEST_F(AgentEvalTest, RefusesEncodersThatFitAndNonLinearClassifiers) {
  EvaluationOptions o = Options(1);
  o.pipeline.encoder.kind = "counts";
  EXPECT_EQ(RunEvaluation(*corpus_, *catalogue_, o).status().code(), StatusCode::kInvalidArgument);
  o = Options(1);
  o.pipeline.classifier = "rf";
  EXPECT_EQ(RunEvaluation(*corpus_, *catalogue_, o).status().code(), StatusCode::kInvalidArgument);
  o = Options(1);
  o.pipeline.greeting_id = "no.such";
  EXPECT_EQ(RunEvaluation(*corpus_, *catalogue_, o).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace screener
