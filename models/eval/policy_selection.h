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

namespace screener {

struct PolicySelectionOptions {
  std::vector<std::string> candidates = {"dqn", "greedy", "ranked"};
  int folds = 3;
  int k = 5;  // questions after the greeting at which candidates are compared
  AnswerModelOptions answer_model;
  EvidenceAgentOptions agent;  // budget: the served agent's T
  int agent_respondents = 16;
};

// PolicyScore, PolicySelection and IsServablePolicy:
// models/runtime/bundle_manifest.h (the manifest records them).

// Errors (kInvalidArgument): an unknown or repeated candidate, no
// candidate, fewer than 2 folds, k < 1, fewer people of a label than folds;
// whatever fitting or training reports.
Result<PolicySelection> SelectPolicy(const EncodedCorpus& corpus,
                                     const std::vector<std::size_t>& people,
                                     const QuestionCatalogue& catalogue, const Encoder& encoder,
                                     std::size_t greeting, const PolicySelectionOptions& options,
                                     std::uint64_t seed);

}  // namespace screener
