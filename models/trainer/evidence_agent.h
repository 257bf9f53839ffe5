// Training the question agent on the serving-time state
// (models/agent/evidence_state.h; docs/method.md, "Agent"): a DQN whose
// state is built from the answers so far, trained against virtual
// participants of a population-level answer model, never against a model
// of one person.
//
// Virtual participants: each episode draws one of the bootstrap score
// models (answer_model_fit.h, BootstrapScoreModels), a class c with the
// training side's base rate, a person effect b ~ N(0, tau2); the answer to
// question q then has score s ~ N(mu[c][q] + b, var[q]) under that model.
// The agent's state and P(MCI) use the fitted answer model itself, as at
// serving time; drawing answers from bootstrap refits rather than from that
// model teaches the agent the questions whose yield survives resampling of
// the training people.
//
// An episode opens with the greeting and runs `budget` questions (goodbye is
// never asked: stopping is the stop rule's). The reward after each question
// is the log score of the calibrated prediction against the virtual
// participant's class, relative to the prior's: log P_k(c) - log P_0(c), so
// the return favours policies that are right early and stay right.
//
// Thread-safety: a pure function of its arguments.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "common/catalogue.h"
#include "common/status.h"
#include "models/agent/answer_model.h"
#include "models/agent/q_policy.h"
#include "models/trainer/dqn.h"

namespace screener {

struct EvidenceAgentOptions {
  DqnOptions dqn = Defaults();
  int episodes = 1000;
  // Greedy-policy episodes put in the replay buffer first, followed by
  // dqn.pretrain_updates updates on them (the method's pre-training on
  // corpus sequences, with the greedy policy as the demonstrator).
  int demonstrations = 200;
  int budget = 35;  // questions after the greeting

  static DqnOptions Defaults() {
    DqnOptions d;
    d.hidden = 128;
    d.gamma = 0.95;
    d.learning_rate = 5e-4;
    d.target_sync_episodes = 25;
    d.train_every = 4;
    d.reward_scale = 1.0;
    d.pretrain_updates = 1000;
    d.pretrain_sync_updates = 200;
    return d;
  }
};

// The options of a pipeline profile: "default" and "paper" are
// EvidenceAgentOptions{}; "quick" (tests) trains 200 episodes of a 32-unit
// network. kInvalidArgument otherwise.
Result<EvidenceAgentOptions> EvidenceAgentProfile(std::string_view name);

struct EvidenceAgentReport {
  int episodes = 0;
  std::uint64_t steps = 0, updates = 0;
  double seconds = 0.0;
  // Over the last (up to) 100 episodes: mean return, and the share whose
  // final prediction (P(MCI) >= 0.5) was the virtual participant's class.
  double final_mean_return = 0.0, final_accuracy = 0.0;
};

// Errors (kInvalidArgument): no respondent models, a respondent model or
// catalogue that disagrees with `model`, a greeting outside the catalogue,
// bad options; kInternal for a non-finite loss.
Result<QPolicy> TrainEvidenceAgent(const AnswerModel& model,
                                   const std::vector<AnswerModel::Parameters>& respondents,
                                   const QuestionCatalogue& catalogue, std::size_t greeting,
                                   double base_rate, const EvidenceAgentOptions& options,
                                   std::uint64_t seed, EvidenceAgentReport* report);

}  // namespace screener
