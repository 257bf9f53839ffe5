// Writes a screening bundle (models/runtime/bundle.h): fits the population
// simulator (simulated sessions), the MCI scorer, the answer model with its
// stop rule and the agent on the serving-time state on every labelled
// participant of a corpus, records the served policy, then stages the files
// and renames them into place.
//
// Seeds: everything derives from options.pipeline.seed (DeriveSeed streams:
// 200 the scorer, 300 the agent, 400 the answer model and its held-out paths,
// which also choose the stop rule, 600 the agent's bootstrap respondents);
// the same seed gives the same files.
//
// Thread-safety: TrainBundle may run concurrently for different out_dirs.
#pragma once

#include <functional>
#include <string>

#include "common/catalogue.h"
#include "common/corpus.h"
#include "common/status.h"
#include "models/runtime/bundle_manifest.h"
#include "models/text/encoder.h"
#include "models/trainer/agent_pipeline.h"
#include "models/trainer/answer_model_fit.h"
#include "models/trainer/dqn.h"
#include "models/trainer/evidence_agent.h"
#include "models/trainer/stop_rule_fit.h"

namespace screener {

struct BundleTrainOptions {
  AgentPipelineOptions pipeline;
  // The answer model's fit (screener-lab train: AnswerModelProfile of the
  // pipeline's profile). Its path_length is set to the bundle's budget, the
  // greeting plus pipeline.environment.max_turns; the options used are
  // recorded in the manifest's "answer_model".
  AnswerModelOptions answer_model;
  // The agent on the serving-time state (evidence_agent.h; budget: the
  // pipeline's max_turns), trained against `agent_respondents` bootstrap
  // refits of the answer model.
  EvidenceAgentOptions agent;
  int agent_respondents = 16;
  // Chooses the served policy once the corpus is encoded (screener-lab
  // train passes models/eval's SelectPolicy; the writer cannot depend on
  // evaluation code). Unset: the agent is served, recorded as "forced".
  // It may fill the PolicyPaths with the candidates' held-out paths; the
  // bundle's stop rule is then chosen on the served policy's (else on
  // random orders of held-out answers).
  using PolicyChooser =
      std::function<Result<PolicySelection>(const EncodedCorpus&, const QuestionCatalogue&,
                                            const Encoder&, std::size_t greeting, PolicyPaths*)>;
  PolicyChooser select_policy;
  bool overwrite = false;  // replace an existing bundle directory
  std::function<void(const std::string&, int, int)> progress;
  std::function<void(const TrainProgress&)> agent_progress;
};

// Trains on every labelled participant of `corpus` and writes the bundle to
// `out_dir` (staged next to it and renamed into place only when complete; an
// existing directory is refused unless options.overwrite). `corpus_dir` is
// recorded in the manifest. Returns the manifest written (its ToJson is
// manifest.json's text).
Result<BundleManifest> TrainBundle(const Corpus& corpus, const QuestionCatalogue& catalogue,
                                   const std::string& corpus_dir, const std::string& out_dir,
                                   const BundleTrainOptions& options);

}  // namespace screener
