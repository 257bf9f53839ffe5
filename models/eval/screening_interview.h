// Private to the screening evaluation (screening_eval.cpp): one split's
// fitted models, one interview of one person by one policy, and what a split
// hands to the summary (screening_summary.h).
//
// Thread-safety: an InterviewContext belongs to one split's worker; the
// models and respondent are read-only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/catalogue.h"
#include "common/status.h"
#include "models/agent/answer_model.h"
#include "models/agent/evidence_state.h"
#include "models/agent/mci_scorer.h"
#include "models/agent/q_policy.h"
#include "models/agent/question_policy.h"
#include "models/eval/respondent.h"
#include "models/runtime/bundle_manifest.h"
#include "models/text/encoder.h"
#include "models/text/response_scaler.h"
#include "models/trainer/stop_rule_fit.h"

namespace screener {

// Fitted on one split's training people.
struct SplitModels {
  AnswerModel model;
  StopRuleFit stop;  // chosen on random orders of held-out answers: any policy's default
  std::optional<QPolicy> agent;  // dqn, on the serving-time state (evidence_state.h)
  double base_rate = 0;          // MCI share of the training people
  int horizon = 35;              // the agent's training budget (its state's scale)
  // The served policy chosen on this split's training people
  // (policy_selection.h); unset when the evaluation does not select.
  std::optional<PolicySelection> selection;
  // A policy's own rule, chosen on its held-out paths (policy_selection.h);
  // a policy without one stops by `stop`.
  std::map<std::string, StopRuleFit> policy_stops;
};

// One interview: after k = 0..budget questions (k = 0: the opening alone),
// P(MCI), the number of answers it rests on and its outlook (the 80% range
// AnswerModel::Outlook gives for the budget - k questions left, among those
// allowed and askable); an interview that runs out of askable questions
// keeps its last P(MCI), with nothing ahead.
struct Interview {
  std::vector<double> p_mci;
  std::vector<int> answers;
  std::vector<double> outlook_low, outlook_high;
  std::vector<std::size_t> questions;  // asked after the opening, in order
};

struct InterviewContext {
  const QuestionCatalogue* catalogue;
  const Encoder* encoder;
  const ResponseScaler* scaler;
  const Respondent* respondent;
  const SplitModels* models;
  std::size_t greeting;
  int budget;
  const std::vector<double>* oracle_weights = nullptr;  // policy "oracle"'s ranking
};

// Interviews person `i` with `policy` ("dqn", "corpus", or the name of
// `chooser`, which must be non-null for the others). Errors: a respondent's
// or encoder's failure, naming the person, question and turn.
Result<Interview> RunInterview(const InterviewContext& cx, const std::string& policy,
                               QuestionPolicy* chooser, std::size_t i);

// Every person of cx.respondent interviewed by `policy` ("dqn", "greedy",
// "ranked", "random" seeded with `seed`, "corpus", or "oracle"), in person
// order.
Result<std::vector<Interview>> RunPolicyInterviews(const InterviewContext& cx,
                                                   const std::string& policy, std::uint64_t seed);

// The rule `policy` stops by: its own, else the default; "served" stops by
// the selected policy's.
const StopRuleFit& StopRuleFor(const SplitModels& models, const std::string& policy);

// One split's interviews, per policy in test-person order.
struct SplitOutput {
  std::size_t split = 0;
  double base_rate = 0;
  std::map<std::string, StopRuleFit> rules;  // per policy run ("served" included)
  std::optional<PolicySelection> selection;
  std::vector<int> labels;
  std::map<std::string, std::vector<Interview>> interviews;
};

}  // namespace screener
