// The screening bundle: everything the server needs to screen, trained on
// every participant of a corpus by `screener-lab train` (docs/formats.md,
// "Bundle"; schema/bundle-manifest.schema.json).
//
// A bundle directory holds manifest.json and:
//   encoder/            the encoder's own files (lexical: its category file)
//   scaler.bin          the response scaler (ResponseScaler)
//   scorer.bin          the MCI scorer (MciScorer)
//   qnet.bin            the Q-network (QPolicy)
//   simulators/NNNN.bin one user simulator per participant (UserSimulator)
// The manifest lists every file with its SHA-256. LoadBundle checks the
// format version, every file's presence and hash, the catalogue's hash, that
// the encoder rebuilt from encoder/ has the recorded id, and that every
// component's dimensions agree; any mismatch is refused with a message that
// names the file and both values.
//
// Thread-safety: a loaded Bundle is immutable and safe to share.
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "screener/common/catalogue.h"
#include "screener/common/corpus.h"
#include "screener/common/status.h"
#include "screener/models/agent_pipeline.h"
#include "screener/models/dqn.h"
#include "screener/models/encoder.h"
#include "screener/models/mci_scorer.h"
#include "screener/models/response_space.h"
#include "screener/models/user_simulator.h"

namespace screener {

inline constexpr int kBundleFormatVersion = 1;

struct BundleTrainOptions {
  AgentPipelineOptions pipeline;
  bool overwrite = false;  // replace an existing bundle directory
  std::function<void(const std::string&, int, int)> progress;
  std::function<void(const TrainProgress&)> agent_progress;
};

// Trains on every labelled participant of `corpus` and writes the bundle to
// `out_dir` (staged next to it and renamed into place only when complete; an
// existing directory is refused unless options.overwrite). `corpus_dir` is
// recorded in the manifest. Returns the manifest text.
Result<std::string> TrainBundle(const Corpus& corpus, const QuestionCatalogue& catalogue,
                                const std::string& corpus_dir, const std::string& out_dir,
                                const BundleTrainOptions& options);

struct BundleParticipant {
  std::string id;
  int label = 0;  // 1 = MCI, 0 = NL (the training label)
  UserSimulator simulator;
  std::vector<float> summary;  // the state's simulator summary
};

struct Bundle {
  std::string dir;
  nlohmann::ordered_json manifest;
  std::string bundle_id;  // manifest "bundle_id" (SHA-256 over the file hashes)
  std::unique_ptr<Encoder> encoder;
  ResponseScaler scaler;
  MciScorer scorer;
  QPolicy policy;
  EnvironmentOptions environment;
  std::size_t greeting = 0;
  std::vector<BundleParticipant> participants;
  // Index into participants of `id`, or -1.
  int FindParticipant(const std::string& id) const;
  // The participant summary live (real) sessions use: the mean of every
  // training participant's summary.
  std::vector<float> mean_summary;
};

// Loads and validates `dir` against `catalogue` (see above). Errors:
// kNotFound (a missing file), kCorruption (a hash or content mismatch),
// kFailedPrecondition (format version, catalogue or encoder mismatch).
Result<std::unique_ptr<Bundle>> LoadBundle(const std::string& dir,
                                           const QuestionCatalogue& catalogue);

}  // namespace screener
