// The bundle's manifest.json (schema/bundle-manifest.schema.json) as a typed
// value: written by the bundle writer (models/trainer/bundle_writer.h) with
// ToJson and read by LoadBundle with FromJson. ToJson is the one writer and
// FromJson the one reader; the same value always gives the same bytes.
//
// Thread-safety: a plain value; the functions are pure.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "common/status.h"
#include "models/agent/dialogue_env.h"
#include "models/agent/stop_rule.h"

namespace screener {

struct BundleManifestParticipant {
  std::string id;
  bool mci = false;  // the training label
  int answers = 0;   // answered turns its simulator.bin offset rests on
};

// Training-data figures (not test figures; `evaluate` gives those).
struct BundleTrainingSummary {
  // simulator.bin on the answers it was fitted on (per dimension, scaled
  // space), and the same error of the population's mean answer.
  double simulator_train_mse = 0, simulator_baseline_mse = 0, scorer_training_auc = 0;
  int agent_episodes = 0;
  std::uint64_t agent_steps = 0, agent_updates = 0;
  double agent_seconds = 0, agent_final_mean_return = 0, agent_final_accuracy = 0;
  std::size_t pretrain_transitions = 0;
};

// The bundle's early-stop rule (models/agent/stop_rule.h) and the figures of
// its choice on the training side (models/trainer/stop_rule_fit.h: held-out
// training interviews, not test figures).
struct BundleStopRule {
  StopRule rule;
  int paths = 0;                    // held-out interview paths replayed
  int stopped = 0;                  // of them, stopped by the rule
  double accuracy_at_stop = 0.0;    // of the stopped paths, at the stop
  double accuracy_at_budget = 0.0;  // of the same paths, at the budget
  double answers_saved = 0.0;       // mean over all paths
  // Whose held-out paths: "random" (random orders of held-out answers) or
  // the served policy's name (its own held-out interviews; absent in
  // manifests written before: "random").
  std::string path_order = "random";
};

// One candidate policy's training-side figures (models/eval/policy_selection.h).
struct PolicyScore {
  std::string policy;
  double auc = 0.0;    // pooled over the folds, after k questions
  double brier = 0.0;  // pooled, after k questions
};

// Format 3: which question policy the bundle serves and why. `chosen_by` is
// "selection" (the best of `scores` on held-out folds of the training
// corpus under `protocol`) or "forced" (`--policy`; scores may still be
// there for reference).
struct PolicySelection {
  std::string policy;  // "dqn", "greedy" or "ranked"
  std::string chosen_by = "selection";
  std::string protocol = "restricted";
  int k = 0, folds = 0;
  std::size_t people = 0;
  std::vector<PolicyScore> scores;  // in candidate order
};

// "dqn", "greedy", "ranked": the policies a bundle can serve.
bool IsServablePolicy(const std::string& name);

struct BundleManifest {
  int format_version = 0;
  std::string bundle_id;  // SHA-256 (16 hex digits) over the file hashes
  std::string created;    // UTC, "2024-01-31T12:00:00Z"
  std::uint64_t seed = 0;
  // Corpus.
  std::string corpus_dir, transcripts_sha256;
  std::string corpus_source = "unrecorded";  // Corpus::source; absent in older manifests
  std::size_t participant_count = 0;
  long long mci = 0;
  std::string catalogue_sha256;
  // Encoder.
  std::string encoder_kind, encoder_id;
  std::size_t encoder_dim = 0;
  std::string classifier;
  std::string greeting;  // question id
  // Dimensions.
  std::size_t questions = 0, response_dim = 0;
  std::size_t state_dim = 0;
  int dqn_hidden = 0;
  EnvironmentOptions environment;
  // The training options as the trainer records them (PipelineOptionsJson): a
  // JSON object written as is; summary_column is read from it.
  std::string options_json = "{}";
  std::string summary_column = "greeting";  // "greeting" or "first"
  BundleTrainingSummary training;
  // Format 2: the answer model's fitting options as the trainer records them
  // (AnswerModelOptionsJson; the model itself is answer_model.bin), a JSON
  // object written as is, and the stop rule ("stop_rule").
  std::string answer_model_json = "{}";
  BundleStopRule stop_rule;
  // Format 3: the served policy ("policy") and the agent's horizon (its
  // state's scale, models/agent/evidence_state.h).
  PolicySelection policy;
  int agent_horizon = 0;
  // The build's versions (models/learn/versions.h): a JSON object, written as is.
  std::string versions_json = "{}";
  std::vector<BundleManifestParticipant> participants;
  // (file name inside the bundle, SHA-256 hex), in the order written.
  std::vector<std::pair<std::string, std::string>> files;

  // The manifest, pretty-printed (2 spaces) with a final newline.
  std::string ToJson() const;
  // Parses a manifest. Errors: kCorruption for text that is not JSON or a
  // missing or mistyped field (the message names it, e.g. "environment.max_turns").
  static Result<BundleManifest> FromJson(const std::string& text);
};

}  // namespace screener
