// Choosing the served question policy on the training side only
// (docs/method.md, "Which policy is served"): `screener-lab train` runs it
// on the whole corpus and records the choice in the bundle's manifest;
// `screener-lab evaluate` runs it inside each split's training people, so
// the `served` row's test interviews are never chosen by looking at test
// people.
//
// The candidates (dqn, greedy, ranked by default) are scored on stratified
// folds of the given people under the restricted protocol: per fold, the
// answer model (and, for dqn, the agent) is fitted on the other folds, and
// every held-out person is interviewed with their real answers, asked only
// questions they really answered. The score is the AUC of P(MCI) after k
// questions pooled over the folds; the best wins, ties going to the simpler
// policy (ranked, then greedy, then dqn). Nothing here reads a generator.
//
// The same held-out interviews, run on to `path_budget` questions, are each
// candidate's held-out paths (P(MCI) after each answer, in the order the
// policy asked): the stop rule of the policy is chosen on them
// (stop_rule_fit.h), since a policy that asks its most telling questions
// first reaches a confidence sooner than random orders do, and its
// probabilities are not the ones random orders calibrate. `path_draws`
// interviews per held-out person: the first with their answers in
// interview order (the one scored), the others with each question's
// answers in a shuffled order (CorpusRespondent's answer_order_seed).
//
// Thread-safety: a pure function of its arguments.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "common/catalogue.h"
#include "common/corpus.h"
#include "common/status.h"
#include "models/runtime/bundle_manifest.h"
#include "models/text/encoder.h"
#include "models/trainer/answer_model_fit.h"
#include "models/trainer/evidence_agent.h"
#include "models/trainer/stop_rule_fit.h"

namespace screener {

struct PolicySelectionOptions {
  std::vector<std::string> candidates = {"dqn", "greedy", "ranked"};
  int folds = 3;
  int k = 5;  // questions after the greeting at which candidates are compared
  AnswerModelOptions answer_model;
  EvidenceAgentOptions agent;  // budget: the served agent's T
  int agent_respondents = 16;
  int path_budget = 0;  // questions per held-out path; 0 = k (no paths beyond the score)
  int path_draws = 4;   // interviews per held-out person when paths are wanted
};

// PolicyScore, PolicySelection and IsServablePolicy:
// models/runtime/bundle_manifest.h (the manifest records them).

// Errors (kInvalidArgument): an unknown or repeated candidate, no
// candidate, fewer than 2 folds, k < 1, fewer people of a label than folds;
// path_budget < 0 or path_draws < 1; whatever fitting or training reports.
// `paths`, when given, receives each candidate's held-out paths (empty
// when path_budget is 0).
Result<PolicySelection> SelectPolicy(const EncodedCorpus& corpus,
                                     const std::vector<std::size_t>& people,
                                     const QuestionCatalogue& catalogue, const Encoder& encoder,
                                     std::size_t greeting, const PolicySelectionOptions& options,
                                     std::uint64_t seed, PolicyPaths* paths = nullptr);

}  // namespace screener
