// Choosing the early-stop rule (models/agent/stop_rule.h) by outcomes on the
// training side: the answer model's held-out interview paths
// (AnswerModelFitReport::paths: training participants held out of a fold,
// their real answers in random order, the calibrated P(MCI) after each
// answer) are replayed under every candidate rule.
//
// A candidate (min_answers m, confidence c) stops a path at the first answer
// count n >= m with max(P, 1 - P) >= c, if that is before the budget. Only
// confidences at least `prior_margin` above the prior's own confidence
// max(P0, 1 - P0) are candidates (P0: the paths' mean P(MCI) before any
// answer), so a stop always rests on evidence, never on the base rate alone.
// A candidate passes when it stops at least `min_stopped` paths, the
// decision (P(MCI) >= 0.5) at the stop is right at least as often as the
// same paths' decision at the budget, minus `tolerance`, and it agrees with
// the decision at the budget on at least `min_agreement` of them. Of the
// passing candidates, the one saving the most answers wins (ties: the higher
// confidence, then the larger m); none passing gives a rule that never stops.
//
// Thread-safety: a pure function.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "common/status.h"
#include "models/agent/stop_rule.h"
#include "models/trainer/answer_model_fit.h"

namespace screener {

// Per question policy, its held-out paths in the order the policy asked
// (models/eval/policy_selection.h); HeldOutPath::p_mci[n] is P(MCI) after n
// answers, the opening included, [0] the prior.
using PolicyPaths = std::map<std::string, std::vector<HeldOutPath>>;

struct StopRuleFitOptions {
  int budget = 36;  // answers a full session holds (the greeting plus T questions)
  std::vector<int> min_answers = {2, 3, 4, 6, 8};
  std::vector<double> confidences = {0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.88, 0.9, 0.92, 0.94, 0.96};
  int min_stopped = 20;
  double tolerance = 0.0;
  double min_agreement = 0.95;
  double prior_margin = 0.05;
};

struct StopRuleFit {
  StopRule rule;
  int paths = 0;                    // replayed
  int stopped = 0;                  // stopped by the chosen rule
  double accuracy_at_stop = 0.0;    // of the stopped paths, at the stop
  double accuracy_at_budget = 0.0;  // of the same paths, at the budget
  double agreement = 0.0;           // of the stopped paths: same decision as at the budget
  double answers_saved = 0.0;       // mean over all paths
};

// Errors (kInvalidArgument): budget < 1, empty candidate lists, a
// confidence outside (0.5, 1], no path.
Result<StopRuleFit> FitStopRule(const std::vector<HeldOutPath>& paths,
                                const StopRuleFitOptions& options);

}  // namespace screener
