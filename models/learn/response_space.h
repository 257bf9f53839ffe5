// The response space the agent works in: every answered turn of a labelled
// corpus encoded once, then scaled per dimension to zero mean and unit sd.
//
// The scaler is fitted on every answered turn of the corpus it is built from,
// without labels (docs/method.md, "Response scaling"): it only weights the
// simulators' MSE and the Q-network's inputs evenly across dimensions. The
// classifier standardises again with training participants' statistics, so
// its fit does not depend on the scaler at all.
//
// Thread-safety: plain values; const methods are safe to call concurrently.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "common/corpus.h"
#include "common/status.h"
#include "models/learn/classifier.h"
#include "models/text/encoder.h"
#include "models/text/response_scaler.h"

namespace screener {

// Per-dimension (x - mean) / sd; a constant dimension (sd 0) maps to 0.
struct EncodedTurn {
  std::size_t question = 0;  // catalogue index
  bool answered = false;
  std::size_t row = 0;  // row in EncodedCorpus::vectors when answered
};

struct EncodedConversation {
  std::string id;
  std::vector<EncodedTurn> turns;  // in corpus order; turns[0] usually the greeting
};

struct EncodedParticipant {
  std::string id;
  int label = 0;  // 1 = MCI, 0 = NL
  std::vector<EncodedConversation> conversations;
};

struct EncodedCorpus {
  std::string encoder_id;
  std::size_t dim = 0;
  std::vector<EncodedParticipant> participants;  // labelled, >= 1 answered turn
  std::vector<float> vectors;                    // scaled, rows x dim
  ResponseScaler scaler;
  int unlabelled_skipped = 0;

  const float* vector(std::size_t row) const { return vectors.data() + row * dim; }
  // Mean scaled vector of participant `p`'s answered turns in the given
  // conversations (all when `conversations` is empty): dim floats.
  std::vector<float> ParticipantMean(std::size_t p,
                                     const std::vector<std::size_t>& conversations = {}) const;
  // ParticipantMean of each participant in `participants` as Matrix rows.
  Matrix Means(const std::vector<std::size_t>& participants) const;
  std::vector<int> Labels(const std::vector<std::size_t>& participants) const;
  // Training examples for a user simulator: the answered turns of participant
  // `p` in `conversations` (all when empty).
  void SimulatorData(std::size_t p, const std::vector<std::size_t>& conversations,
                     std::vector<std::size_t>* questions, std::vector<float>* targets) const;
};

// Encodes every answered turn of the labelled participants with `encoder`
// and fits the scaler. Errors: no labelled participant; encoder failures name
// the participant and conversation. `progress` gets (texts done, total).
Result<EncodedCorpus> EncodeCorpus(
    const Corpus& corpus, const Encoder& encoder,
    const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace screener
