// The screening evaluation (`screener-lab evaluate`; docs/method.md,
// "Evaluation protocols"): how well each question policy predicts MCI after
// k questions for people it has never seen, every policy on the same
// respondents, answer model, stop rule and splits.
//
// Per stratified shuffle split (models/learn/splits.h), on training people
// only: the partial-interview answer model and its stop rule
// (models/trainer/answer_model_fit.h, stop_rule_fit.h), and, for dqn, an
// agent with budget T = max k on the serving-time state, trained against
// virtual participants of bootstrap refits of that answer model
// (models/trainer/evidence_agent.h). Then every test person
// of the split's respondent (respondent.h) is interviewed by every policy
// up to T questions after the opening (the greeting):
//   dqn     the agent (goodbye masked: stopping is the stop rule's job);
//   greedy  the largest expected information given the answers so far;
//   ranked  the training side's order of expected information before any answer;
//   random  uniformly random allowed questions (seeded per split);
//   corpus  the interviewer's real order (restricted protocol only);
//   oracle  the caller's reference ranking (live only, options.oracle_weights);
//   served  the policy chosen on the split's training people by
//           policy_selection.h (restricted protocol, held-out folds).
// Every policy asks only allowed questions: the method's policy mask, no
// repeats, nothing the respondent cannot answer. P(MCI) after k questions
// is the answer model's for every policy, so rows differ only by the
// questions asked. The stop rule is applied afterwards to each interview.
//
// Nothing here reads a synthetic generator or its truth: a live respondent
// is handed in by the caller.
//
// Thread-safety: a pure function; splits run on options.pipeline.threads
// workers with per-split seeds (results do not depend on the thread count).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/catalogue.h"
#include "common/corpus.h"
#include "common/status.h"
#include "models/eval/respondent.h"
#include "models/eval/screening_result.h"
#include "models/learn/splits.h"
#include "models/trainer/agent_pipeline.h"
#include "models/trainer/answer_model_fit.h"
#include "models/trainer/evidence_agent.h"
#include "models/trainer/stop_rule_fit.h"

namespace screener {

enum class EvalProtocol { kLive, kRestricted, kPaper };
std::string_view ProtocolName(EvalProtocol protocol);  // "live", "restricted", "paper"
std::optional<EvalProtocol> ParseProtocol(std::string_view name);

struct ScreeningEvalOptions {
  AgentPipelineOptions pipeline;
  SplitOptions splits;
  // The protocols to run, each on the same fitted models (one results
  // document per protocol, in this order).
  std::vector<EvalProtocol> protocols = {EvalProtocol::kRestricted};
  // The live protocol's respondent (required for kLive; restricted and
  // paper build their own from the corpus). `live_name` describes it.
  RespondentFactory live_respondent;
  std::string live_name;
  // A reference ranking for the live protocol only, reported as policy
  // `oracle` (catalogue order, larger first: the generator's own diagnostic
  // weights, handed in by screener-lab). A ceiling to read the other rows
  // against, never a candidate: nothing is fitted or chosen from it. Empty:
  // no oracle row.
  std::vector<double> oracle_weights;
  std::vector<int> ks = {1, 3, 5, 7, 10, 15, 20, 25, 30, 35};
  bool dqn = true;             // train and run the agent
  EvidenceAgentOptions agent;  // its training (budget is set to T)
  int agent_respondents = 16;  // bootstrap score models it is trained against
  // Choose the served policy inside each split's training people as
  // `screener-lab train` does (policy_selection.h) and report it as policy
  // `served` (its interviews are the chosen policy's). Candidates: dqn (when
  // `dqn`), greedy, ranked.
  bool select = true;
  int select_folds = 3;
  int select_k = 5;
  AnswerModelOptions answer_model;
  StopRuleFitOptions stop_rule;     // budget is set to T + 1 answers
  std::vector<int> reliability_ks;  // default {1, 5, T}
  int ece_bins = 10;
  // Called as (stage, done, total) for "encode", "simulators", "splits".
  std::function<void(const std::string&, int, int)> progress;
};

// One document per options.protocols entry. Errors: kInvalidArgument for
// bad options (no k, k out of 1..1000, a non-linear classifier, no or a
// repeated protocol, kLive without a respondent); whatever encoding,
// fitting, training or a respondent reports.
Result<std::vector<ScreeningEvaluation>> RunScreeningEvaluation(
    const Corpus& corpus, const QuestionCatalogue& catalogue, const ScreeningEvalOptions& options);

}  // namespace screener
