// Choosing the early-stop rule (models/agent/stop_rule.h) by outcomes on the
// training side: the answer model's held-out interview paths
// (AnswerModelFitReport::paths: training participants held out of a fold,
// their real answers in random order, the calibrated P(MCI) after each
// answer) are replayed under every candidate rule.
//
// A candidate (min_answers m, confidence c) stops a path at the first answer
// count n >= m with max(P, 1 - P) >= c, if that is at most budget answers.
// It passes when it stops at least `min_stopped` paths and the decision
// (P(MCI) >= 0.5) at the stop is right at least as often as the same paths'
// decision at the budget, minus `tolerance`. Of the passing candidates, the
// one saving the most answers wins (ties: the higher confidence, then the
// larger m); none passing gives a rule that never stops.
//
// Thread-safety: a pure function.
#pragma once

#include <vector>

#include "common/status.h"
#include "models/agent/stop_rule.h"
#include "models/trainer/answer_model_fit.h"

namespace screener {

struct StopRuleFitOptions {
  int budget = 36;  // answers a full session holds (the greeting plus T questions)
  std::vector<int> min_answers = {2, 3, 4, 6, 8};
  std::vector<double> confidences = {0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.88, 0.9, 0.92, 0.94, 0.96};
  int min_stopped = 20;
  double tolerance = 0.0;
};

struct StopRuleFit {
  StopRule rule;
  int paths = 0;                    // replayed
  int stopped = 0;                  // stopped by the chosen rule
  double accuracy_at_stop = 0.0;    // of the stopped paths, at the stop
  double accuracy_at_budget = 0.0;  // of the same paths, at the budget
  double answers_saved = 0.0;       // mean over all paths
};

// Errors (kInvalidArgument): budget < 1, empty candidate lists, a
// confidence outside (0.5, 1], no path.
Result<StopRuleFit> FitStopRule(const std::vector<HeldOutPath>& paths,
                                const StopRuleFitOptions& options);

}  // namespace screener
