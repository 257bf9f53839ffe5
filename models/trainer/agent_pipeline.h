// The pieces of the method's pipeline that evaluation (`screener-lab
// evaluate`) and bundle training (`screener-lab train`) share: options and
// profiles, simulators for every participant, the MCI scorer on training
// participants' corpus vectors, and the environment participants the agent
// learns from (docs/method.md).
//
// Thread-safety: pure functions; TrainSimulators runs on its own threads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/catalogue.h"
#include "common/status.h"
#include "models/agent/dialogue_env.h"
#include "models/agent/mci_scorer.h"
#include "models/agent/user_simulator.h"
#include "models/learn/response_space.h"
#include "models/text/encoder_factory.h"
#include "models/trainer/dqn.h"
#include "models/trainer/user_simulator_trainer.h"

namespace screener {

// Which first-layer column of a simulator summarises its participant in the
// state: "greeting" (the column of the greeting question, which every
// participant answered, default) or "first" (column 0, the paper's literal
// w_i[:,1]; see docs/method.md).
enum class SummaryColumn { kGreeting, kFirst };

struct AgentPipelineOptions {
  std::string profile = "default";
  EncoderSpec encoder;  // kind "lexical" unless set; must not need fitting
  // A linear kind: "lr_l1" (default, docs/classifiers.md), "svm_l1", "svm_l2".
  std::string classifier = "lr_l1";
  std::string greeting_id = "greetings.how_are_you";
  SummaryColumn summary = SummaryColumn::kGreeting;
  UserSimulatorOptions simulator;
  EnvironmentOptions environment;
  DqnOptions dqn;
  std::uint64_t seed = 20190804;
  int threads = 2;  // worker threads (simulators, splits)
};

// "quick" (tests: small networks, few episodes; under a minute on the
// default cohort), "default" (the shipped configuration) or "paper" (the
// paper's sizes throughout). kInvalidArgument for another name.
Result<AgentPipelineOptions> PipelineProfile(std::string_view name);
// The options as a JSON object text (for result files and manifests).
std::string PipelineOptionsJson(const AgentPipelineOptions& options);

// Seed of participant `id`'s simulator (keyed by id, not position).
std::uint64_t SimulatorSeed(std::uint64_t seed, std::string_view participant_id);

// Trains one simulator per participant of `corpus` on the conversations
// `conversations(p)` returns (all of them when it is null; none when it
// returns an empty list). Participants with no answered turn there get no
// simulator (nullopt). `progress` gets (done, total).
Result<std::vector<std::optional<UserSimulator>>> TrainSimulators(
    const EncodedCorpus& corpus, std::size_t num_questions, const AgentPipelineOptions& options,
    const std::function<std::vector<std::size_t>(std::size_t)>& conversations,
    const std::function<void(int, int)>& progress);

// The state summary of a simulator (hidden() floats) per options.summary.
std::vector<float> SimulatorSummary(const UserSimulator& sim, const AgentPipelineOptions& options,
                                    std::size_t greeting);

// Standardizer + classifier on the corpus means of `train`, exported as a
// scorer. `seed` seeds the classifier's fit.
// The MCI scorer of a fitted linear classifier with its standardisation folded
// into the weights. Errors: a non-linear or unfitted classifier
// (kFailedPrecondition), widths that disagree (kInvalidArgument).
Result<MciScorer> MciScorerFromFitted(const Standardizer& standardizer,
                                      const Classifier& classifier);

Result<MciScorer> FitScorer(const EncodedCorpus& corpus, const std::vector<std::size_t>& train,
                            const std::string& kind, std::uint64_t seed);

// The participant's real question sequences, one per conversation, without
// a leading greetings-category turn (the environment asks the greeting).
std::vector<std::vector<std::size_t>> CorpusQuestionSequences(const EncodedParticipant& p,
                                                              const QuestionCatalogue& catalogue);

// Resolves the greeting id; kInvalidArgument when unknown.
Result<std::size_t> GreetingIndex(const QuestionCatalogue& catalogue,
                                  const AgentPipelineOptions& options);

// Encoder of the pipeline (refuses kinds that fit per split).
Result<std::unique_ptr<Encoder>> MakePipelineEncoder(const AgentPipelineOptions& options);

}  // namespace screener
