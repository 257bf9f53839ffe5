// Builds an encoder by name for the harness and the CLI.
//
// Some kinds are fitted on training texts (counts: its vocabulary; fasttext
// without a user model: its word vectors), so the factory takes the training
// texts of the split being evaluated and never sees test texts.
//
// Thread-safety: pure functions.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "models/text/encoder.h"

namespace screener {

struct EncoderSpec {
  // "counts", "lexical", "fasttext" or "torchscript".
  std::string kind;
  // fasttext: a user-supplied .bin (empty: train on the training texts).
  std::string fasttext_bin;
  // torchscript: the module (.pt) and its WordPiece vocab.txt (both required).
  std::string torchscript_module;
  std::string torchscript_vocab;
  // lexical: the word-category file (empty: schema/lexical-categories.json).
  std::string lexical_categories;
  // Directory for files the factory writes (trained fastText models).
  std::string work_dir;
};

// True when the kind learns from training texts (so it is refitted per split).
bool EncoderNeedsFitting(const EncoderSpec& spec);

// Creates the encoder; `training_texts` are used only by kinds that fit.
// Errors name the missing file or the unknown kind. The torchscript kind is
// refused with kFailedPrecondition: it needs libtorch, and the programs that may
// run it (through the libtorch plugin) use MakeAnyEncoder
// (models/text/any_encoder.h) instead.
Result<std::unique_ptr<Encoder>> MakeEncoder(const EncoderSpec& spec,
                                             const std::vector<std::string>& training_texts,
                                             std::uint64_t seed);

// MakeEncoder's signature, for callers that take the factory as a parameter.
using EncoderMaker = std::function<Result<std::unique_ptr<Encoder>>(
    const EncoderSpec&, const std::vector<std::string>&, std::uint64_t)>;

// The encoder kinds the product knows, in the method's Table 1 order.
const std::vector<std::string>& EncoderKinds();

}  // namespace screener
