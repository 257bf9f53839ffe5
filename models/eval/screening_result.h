// The results document of the screening evaluation (`screener-lab evaluate
// --protocol live|restricted|paper`; docs/formats.md, "Screening
// evaluation"): every policy on the same respondents, answer model and
// splits, with discrimination, calibration and early-stop outcomes after k
// questions. RunScreeningEvaluation (screening_eval.h) returns it; ToJson is
// its one writer (format "screener.screening-evaluation/1"; the same value
// always gives the same bytes).
//
// Thread-safety: plain values; the functions are pure.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "models/eval/evaluation_result.h"
#include "models/runtime/bundle_manifest.h"

namespace screener {

// One policy after k questions, over every split's test interviews.
struct ScreeningRow {
  std::string policy;  // dqn, greedy, ranked, random, corpus
  int k = 0;
  MeanSdStat auc, sensitivity, specificity, accuracy, brier;  // over splits
  std::vector<double> per_split_auc;
  double mean_questions = 0;  // questions really asked (restricted: may be < k)
  // Pooled over splits: Brier score, the Brier score of always answering
  // the training split's base rate, the skill 1 - brier / base, and the
  // expected calibration error (equal-width bins).
  double pooled_brier = 0, base_brier = 0, brier_skill = 0, ece = 0;
  // The share of interviews whose P(MCI) at the budget fell within the
  // outlook given after k questions (nominal 0.8; -1 when nothing was ahead
  // of k in any interview, e.g. k = T).
  double outlook_coverage = -1;
  std::size_t interviews = 0;
};

// a - b in AUC at k, per split.
struct PairedDifference {
  std::string a, b;
  int k = 0;
  MeanSdStat difference;
  int positive = 0, splits = 0;  // splits in which a - b > 0
};

struct ReliabilityBin {
  double lower = 0, upper = 0;      // P(MCI) range
  double mean_p = 0, mci_rate = 0;  // in the bin
  std::size_t count = 0;
};

struct Reliability {
  std::string policy;
  int k = 0;
  std::vector<ReliabilityBin> bins;
};

// The stop rule (fitted per split on the training side) applied to a
// policy's interviews run to the budget T.
struct StopOutcome {
  std::string policy;
  std::size_t sessions = 0, advised = 0;
  double advised_share = 0;          // advised to stop before T
  double advised_5_early_share = 0;  // advised to stop 5 or more questions before T
  double mean_questions = 0;         // with stops
  double questions_saved = 0;        // mean over all sessions
  double advised_accuracy_at_stop = 0, advised_accuracy_at_budget = 0;
  double accuracy_with_stops = 0, accuracy_at_budget = 0;  // all sessions
  double auc_with_stops = 0;
  // Ranked's pooled AUC after round(mean_questions) questions: the same
  // number of questions without stops, to read auc_with_stops against.
  double ranked_auc_at_mean_questions = 0;
};

// One split's stop rule and its training-side figures.
struct SplitStopRule {
  std::size_t split = 0;
  std::string policy;  // the rule this policy's interviews stopped by
  int min_answers = 0;
  double confidence = 1;
  int paths = 0, stopped = 0;
  double accuracy_at_stop = 0, accuracy_at_budget = 0, answers_saved = 0;
};

// How often each question was asked in turns 1-5 by one policy.
struct QuestionUse {
  std::string policy;
  std::vector<std::string> questions;  // catalogue ids, most asked first
  std::vector<int> counts;
};

// The generator's check of learned yield (filled by the tool, which alone
// may read the generator's weights): Spearman correlation between how often
// a policy asks each question in turns 1-5 and its diagnostic weight.
struct YieldCheck {
  std::string yield_profile;
  std::vector<std::pair<std::string, double>> spearman;  // policy, rho
};

// The policy served in one split, chosen on its training people
// (models/eval/policy_selection.h).
struct SplitSelection {
  std::size_t split = 0;
  PolicySelection selection;
};

struct ScreeningEvaluation {
  std::string versions_json = "{}";
  std::string protocol, respondent;  // e.g. "live", "generator (held-out + 300 fresh per split)"
  std::string corpus_sha256, catalogue_sha256, encoder_id;
  RecordedPipelineOptions options;
  std::size_t split_count = 0;
  double test_fraction = 0;
  std::uint64_t seed = 0;
  std::vector<int> ks;
  int budget = 0;  // T
  std::size_t participants = 0;
  long long mci = 0;
  std::size_t test_people_per_split = 0;  // mean
  std::vector<std::string> policies;
  std::vector<ScreeningRow> rows;
  std::vector<PairedDifference> paired;
  std::vector<Reliability> reliability;
  std::vector<StopOutcome> stops;
  std::vector<SplitStopRule> stop_rules;
  std::vector<SplitSelection> selections;  // when the served policy was selected
  std::vector<QuestionUse> question_use;
  YieldCheck yield;
  double seconds = 0;

  // The document, pretty-printed (2 spaces) with a final newline.
  std::string ToJson() const;
};

}  // namespace screener
