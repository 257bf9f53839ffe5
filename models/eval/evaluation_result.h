// The results document of the agent's evaluation (`screener-lab evaluate`;
// schema/evaluation.schema.json) as a typed value: RunEvaluation returns it,
// the CLI writes ToJson, and the report renderers read it (a file goes
// through FromJson first).
//
// ToJson is the one writer of the document and FromJson the one reader; the
// same value always gives the same bytes (field order fixed).
//
// Thread-safety: plain values; the functions are pure.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "common/status.h"

namespace screener {

struct MeanSdStat {
  double mean = 0, sd = 0;
};

// The pipeline options the run used. `json` is the whole object as the
// trainer records it (PipelineOptionsJson) and is written back as is; the
// named fields are read from it for display.
struct RecordedPipelineOptions {
  std::string json = "{}";
  std::string profile, classifier, masking;  // "profile", "classifier", "dqn.masking"
};

// Held-out conversation of one participant (simulator evaluation).
struct SimulatorEvalParticipant {
  std::string participant;
  bool mci = false;
  int heldout_turns = 0;
  double mse = 0, baseline_mse = 0, unseen_share = 0;
};

struct SimulatorEvaluation {
  std::size_t participants_evaluated = 0;
  int skipped_single_conversation = 0;
  MeanSdStat mse;
  double median_mse = 0;
  MeanSdStat baseline_mse;
  double target_variance = 0, relative_to_variance = 0, relative_to_baseline = 0;
  MeanSdStat unseen_question_share;
  std::vector<SimulatorEvalParticipant> per_participant;
};

// Training report of one participant's simulator (all conversations).
struct SimulatorFit {
  std::string participant;
  int turns = 0, epochs = 0;
  double train_mse = 0, holdout_mse = 0;
};

// One policy and k: metrics as mean and sd over splits.
struct EvaluationRow {
  std::string policy;  // corpus_all, corpus, rl_T, pi, pi_real, random, ranked
  int k = 0;           // 0 for corpus_all
  MeanSdStat auc, sensitivity, specificity, f1;
  std::vector<double> per_split_auc;
};

struct QuestionCount {
  std::string question, category, text;
  int count = 0;
};

struct TurnWindow {
  std::string turns;  // "1-5"
  std::vector<QuestionCount> top;
};

// The T = max agent's test episodes over all splits.
struct PolicySummary {
  std::vector<TurnWindow> windows;
  std::vector<QuestionCount> last15_top10;
  int budget = 0;
  std::size_t episodes = 0;
  int goodbye_early = 0;
  double goodbye_early_rate = 0, mean_length = 0, unseen_question_rate = 0;
};

struct RankedQuestion {
  std::string question;
  double auc = 0;
};

// One agent trained in one split with one budget.
struct AgentTrainingRow {
  std::size_t split = 0;
  int budget = 0;
  std::size_t pretrain_transitions = 0;
  int episodes = 0;
  std::uint64_t steps = 0, updates = 0;
  double seconds = 0, steps_per_second = 0, final_mean_return = 0, final_accuracy = 0;
  double mean_loss_last = 0;
};

struct EvaluationResult {
  // The build's versions (models/learn/versions.h): a JSON object, written as is.
  std::string versions_json = "{}";
  std::string corpus_sha256, catalogue_sha256, encoder_id;
  RecordedPipelineOptions options;
  std::size_t split_count = 0;
  double test_fraction = 0;
  std::uint64_t seed = 0;
  std::vector<int> ks, rl_budgets;
  std::size_t participants = 0;
  long long mci = 0;
  int unlabelled_skipped = 0;
  SimulatorEvaluation simulator_evaluation;
  std::vector<SimulatorFit> simulators;
  std::vector<EvaluationRow> rows;
  PolicySummary policy;
  std::vector<RankedQuestion> ranked_order_split0_top10;
  std::vector<AgentTrainingRow> training;
  double seconds = 0;  // wall time of the run

  // The document, pretty-printed (2 spaces) with a final newline.
  std::string ToJson() const;
  // Parses a document. Errors: kInvalidArgument for text that is not JSON, a
  // format other than "screener.evaluation/1", or a missing or mistyped field
  // (the message names it as a dotted path, e.g. "rows[2].auc").
  static Result<EvaluationResult> FromJson(const std::string& text);
};

}  // namespace screener
