// The agent's evaluation (`screener-lab evaluate`; the method's Tables 1, 4
// and 5; docs/method.md, "Evaluation").
//
// Simulator evaluation: for every participant with at least two
// conversations, a simulator trained on all but the last conversation
// predicts the last one; per-turn MSE (mean over dimensions) averaged over
// that conversation, against a per-question-mean baseline (the participant's
// mean response to that question in the training conversations, or their
// overall mean when they never answered it), and the share of held-out turns
// whose question the participant never answered in training ("unseen").
//
// Agent evaluation, on the baselines' stratified shuffle splits: simulators
// are trained once per participant on all of their conversations (a
// simulator uses only its own participant's responses, so it does not depend
// on the split); per split the scorer is fitted on training participants'
// corpus vectors and the agent is trained on training participants; test
// participants are screened through their simulators. Rows (AUC,
// sensitivity, specificity, F1; mean and sd over splits):
//   corpus_all    every answered turn of every conversation (the baseline row)
//   corpus@k      the first k real questions of the first conversation with
//                 their real responses
//   rl_T@k        an agent trained and run with budget T = k
//   pi@k          the T = max agent's episode truncated after k questions
//   pi_real@k     that agent, where the participant really answered the asked
//                 question fed their real (mean) response instead
//   random@k      uniformly random allowed questions (never goodbye)
//   ranked@k      a fixed order of questions ranked by univariate AUC on the
//                 training split (the scorer on each training participant's
//                 mean real response to that question)
// All episodes start with the greeting response in the average.
//
// Thread-safety: pure function; runs splits on options.pipeline.threads
// threads with per-split seeds (results do not depend on the thread count).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "common/catalogue.h"
#include "common/corpus.h"
#include "models/eval/evaluation_result.h"
#include "models/learn/splits.h"
#include "models/trainer/agent_pipeline.h"

namespace screener {

struct EvaluationOptions {
  AgentPipelineOptions pipeline;
  SplitOptions splits;
  std::vector<int> ks = {1, 3, 5, 7, 10, 15, 20, 25, 30, 35};
  // Budgets T for which an agent is trained (rl_T rows); empty: every k.
  std::vector<int> rl_budgets;
  // Called as (stage, done, total) for "encode", "simulators",
  // "simulator-eval", "splits".
  std::function<void(const std::string&, int, int)> progress;
};

// Runs the evaluation; returns the results document
// (schema/evaluation.schema.json; write it with ToJson).
Result<EvaluationResult> RunEvaluation(const Corpus& corpus, const QuestionCatalogue& catalogue,
                                       const EvaluationOptions& options);

}  // namespace screener
