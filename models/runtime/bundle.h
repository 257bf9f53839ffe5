// The screening bundle: everything the server needs to screen, trained on
// every participant of a corpus by `screener-lab train`
// (models/trainer/bundle_writer.h; docs/formats.md, "Bundle";
// schema/bundle-manifest.schema.json). Loading is plain C++.
//
// A bundle directory holds manifest.json and:
//   encoder/            the encoder's own files (lexical: its category file)
//   scaler.bin          the response scaler (ResponseScaler)
//   scorer.bin          the MCI scorer (MciScorer) on participant means: the
//                       method's classifier (its training AUC is in the
//                       manifest; sessions use the answer model)
//   answer_model.bin    the partial-interview answer model (AnswerModel,
//                       format 2): the served, calibrated P(MCI)
//   qnet.bin            the Q-network (QPolicy) on the serving-time state
//   simulator.bin       the population simulator of simulated sessions
//                       (PopulationSimulator, format 4): per-class question
//                       means and one offset vector per participant
// The manifest lists every file with its SHA-256 and (format 2) holds the
// early-stop rule ("stop_rule"). LoadBundle checks the format version first
// (any other than kBundleFormatVersion is refused, naming both), then every
// file's presence and hash, the catalogue's hash, that the encoder rebuilt
// from encoder/ has the recorded id, that every component's dimensions agree
// (the answer model's with the scaler's and the catalogue's) and that the
// stop rule is in range; any mismatch is refused with a message that names
// the file and both values.
//
// Thread-safety: a loaded Bundle is immutable and safe to share.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/catalogue.h"
#include "common/corpus.h"
#include "common/status.h"
#include "models/agent/answer_model.h"
#include "models/agent/dialogue_env.h"
#include "models/agent/mci_scorer.h"
#include "models/agent/population_simulator.h"
#include "models/agent/q_policy.h"
#include "models/agent/question_policy.h"
#include "models/agent/stop_rule.h"
#include "models/runtime/bundle_manifest.h"
#include "models/text/encoder.h"
#include "models/text/encoder_factory.h"
#include "models/text/response_scaler.h"

namespace screener {

// 2: answer_model.bin and the manifest's stop_rule (format 1 had neither).
// 3: the manifest's policy (the served policy and how it was chosen); qnet.bin
//    on the serving-time state (models/agent/evidence_state.h).
// 4: simulator.bin (one population simulator, 280 bytes per participant for
//    the lexical encoder) instead of simulators/NNNN.bin (one network per
//    participant, 1.36 MB each).
inline constexpr int kBundleFormatVersion = 4;

struct BundleParticipant {
  std::string id;
  int label = 0;  // 1 = MCI, 0 = NL (the training label)
};

struct Bundle {
  std::string dir;
  // manifest.json as stored (GET /v1/model serves it verbatim).
  nlohmann::ordered_json manifest;
  // manifest.json read by BundleManifest::FromJson.
  BundleManifest parsed_manifest;
  std::string bundle_id;  // manifest "bundle_id" (SHA-256 over the file hashes)
  std::unique_ptr<Encoder> encoder;
  ResponseScaler scaler;
  MciScorer scorer;
  // The served P(MCI) after any number of answers; always set in a bundle
  // LoadBundle returned (optional only because AnswerModel has no empty state).
  std::optional<AnswerModel> answer_model;
  StopRule stop_rule;  // the manifest's stop_rule.rule
  // The served question policy (manifest policy.served: "dqn", "greedy" or
  // "ranked"; format 3). `policy` is the agent on the serving-time state
  // (models/agent/evidence_state.h, horizon agent_horizon), always loaded
  // so that a forced --policy dqn can be compared; `ranked` is the answer
  // model's order, computed at load.
  std::string served_policy;
  QPolicy policy;
  int agent_horizon = 0;
  std::optional<RankedPolicy> ranked;
  EnvironmentOptions environment;
  std::size_t greeting = 0;
  std::vector<BundleParticipant> participants;
  // Answers participant i's simulated sessions (participant index i).
  std::optional<PopulationSimulator> simulator;
  // Index into participants of `id`, or -1.
  int FindParticipant(const std::string& id) const;
};

// Loads and validates `dir` against `catalogue` (see above). Errors:
// kNotFound (a missing file), kCorruption (a hash or content mismatch),
// kFailedPrecondition (format version: "bundle format 1 in DIR/manifest.json;
// this build reads format 2: retrain it (scripts/serve does)"; catalogue or
// encoder mismatch, or an encoder kind `make_encoder` cannot build: the plain
// MakeEncoder builds every kind but torchscript, which needs
// models/text/any_encoder.h's MakeAnyEncoder).
Result<std::unique_ptr<Bundle>> LoadBundle(const std::string& dir,
                                           const QuestionCatalogue& catalogue,
                                           const EncoderMaker& make_encoder = MakeEncoder);

// The encoder spec of a bundle's encoder/ directory for `kind` (the files
// the writer stores there).
EncoderSpec EncoderSpecInBundle(const std::string& kind, const std::string& encoder_dir);

}  // namespace screener
