// The supervised-baselines harness (the method's Table 1 protocol).
//
// For every split of StratifiedShuffleSplits (default 10 x 65/35 by
// participant), every encoder and every classifier: encoders that fit are
// fitted on the training participants' responses only; a participant is the
// mean of its response vectors over all its conversations (answered turns);
// features are standardised with training statistics; the classifier chooses
// its hyper-parameters by inner cross-validation on the training side; AUC,
// sensitivity, specificity and F1 (MCI positive) are measured on the test
// side. Results are reported per split and as mean and sd over splits.
//
// Thread-safety: RunBaselines is a pure function of its inputs; it runs
// splits on `threads` worker threads, each split seeded independently, so the
// numbers do not depend on the thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/catalogue.h"
#include "common/corpus.h"
#include "models/eval/baselines_result.h"
#include "models/learn/classifier.h"
#include "models/learn/splits.h"
#include "models/text/encoder_factory.h"

namespace screener {

// Participant-level data of a labelled corpus.
struct ParticipantTexts {
  std::vector<std::string> ids;
  std::vector<int> labels;                      // 1 = MCI, 0 = NL
  std::vector<std::vector<std::string>> texts;  // answered responses, all conversations
};

// Labelled participants with at least one answered turn, in corpus order.
// Errors: no labels in the corpus; an unlabelled participant is skipped and
// counted in *unlabelled when given.
Result<ParticipantTexts> CollectParticipantTexts(const Corpus& corpus, int* unlabelled = nullptr);

// Mean response vector of each participant (rows) from an encoder.
Result<Matrix> ParticipantMeans(const ParticipantTexts& data, const Encoder& encoder,
                                const std::vector<std::size_t>& participants);

struct BaselinesOptions {
  std::vector<EncoderSpec> encoders;  // default: counts, lexical, fasttext
  std::vector<std::string> classifiers = ClassifierNames();
  SplitOptions splits;
  int threads = 2;  // worker threads over splits
  // On-disk vector cache for encoders that do not fit (empty: none). Keyed by
  // encoder id, so a changed model never reuses stale vectors.
  std::string cache_dir;
  // Called after each finished (split, encoder) with (done, total).
  std::function<void(int, int)> progress;
  // Called while encoders that do not fit encode the corpus, with (texts
  // done, texts total), once per participant or cache chunk.
  std::function<void(std::size_t, std::size_t)> encode_progress;
};

// Runs the harness and returns the results document
// (schema/baselines.schema.json; write it with ToJson).
Result<BaselinesResult> RunBaselines(const Corpus& corpus, const QuestionCatalogue& catalogue,
                                     const BaselinesOptions& options);

}  // namespace screener
