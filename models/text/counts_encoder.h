// The `counts` encoder: the method's raw word-count distribution ("RD" in
// Table 1).
//
// A vocabulary is fitted on TRAINING texts only (Fit); a response is encoded
// as the counts of the vocabulary words in it divided by the number of tokens
// in the response, out-of-vocabulary tokens included. The vector is therefore
// the response's relative word-frequency distribution restricted to the
// vocabulary: entries are in [0, 1] and sum to the share of in-vocabulary
// tokens (1 only when every token is in the vocabulary). Empty text, or text
// with no tokens (only punctuation), encodes to all zeros.
//
// Tokens come from TokenizeWords() (screener/models/word_tokens.h): ASCII
// lower-cased, split on non-letters, UTF-8 words kept whole.
//
// Vocabulary: every word whose document frequency (number of training texts
// containing it) is >= min_df; when more than max_vocab qualify, the
// max_vocab with the highest document frequency are kept, ties broken by the
// word's bytes in ascending order. Dimensions are then ordered by the word's
// bytes (ascending), so the same training texts always give the same
// vocabulary, dimension order and id.
//
// id() = "counts/v1/" + the first 12 hex digits of SHA-256 of the canonical
// vocabulary text: "min_df=<n>;max_vocab=<n>\n" followed by every vocabulary
// word in dimension order, each followed by '\n'.
//
// Thread-safety: immutable after construction; Encode() is safe to call
// concurrently.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "common/status.h"
#include "models/text/encoder.h"

namespace screener {

struct CountsOptions {
  // Minimum number of training texts a word must occur in (default 2: a word
  // seen in one response only says nothing about a class). Must be >= 1.
  int min_df = 2;
  // Maximum vocabulary size (default 2000); the most frequent words by
  // document frequency are kept. Must be >= 1.
  int max_vocab = 2000;
};

class CountsEncoder final : public Encoder {
 public:
  // Fits the vocabulary on `training_texts` (never pass test texts).
  // Errors: kInvalidArgument when options are out of range, a text is not
  // valid UTF-8 (message names its index and byte offset), or no word reaches
  // min_df (an empty vocabulary would give 0-dimensional vectors).
  static Result<std::unique_ptr<CountsEncoder>> Fit(const std::vector<std::string>& training_texts,
                                                    CountsOptions options = {});

  // The vocabulary as a JSON document (for bundles):
  //   {"format":"screener-counts-vocabulary","version":1,"min_df":2,
  //    "max_vocab":2000,"id":"counts/v1/...","words":["a","about",...]}
  // `words` are in dimension order. "id" is informational; Load recomputes it.
  std::string SaveToString() const;
  // Writes SaveToString() to `path` atomically. Errors: kIOError.
  Status Save(const std::string& path) const;

  // Rebuilds an encoder from SaveToString() output. Errors: kInvalidArgument
  // for malformed JSON, another format or version, options out of range, or
  // words that are empty, invalid UTF-8, not a single token of
  // TokenizeWords(), duplicated, out of order, or more than max_vocab.
  static Result<std::unique_ptr<CountsEncoder>> LoadFromString(std::string_view json);
  // Reads `path` and calls LoadFromString (errors are prefixed with `path`).
  // Errors: kNotFound / kIOError for the file, else as LoadFromString.
  static Result<std::unique_ptr<CountsEncoder>> Load(const std::string& path);

  const std::string& id() const override { return id_; }
  std::size_t dim() const override { return words_.size(); }
  // "w:" + word, in dimension order.
  std::vector<std::string> dimension_names() const override;
  // Writes dim() relative frequencies to `out`. Errors: kInvalidArgument for
  // text that is not valid UTF-8.
  Status Encode(std::string_view text, float* out) const override;

  // The vocabulary in dimension order.
  const std::vector<std::string>& words() const { return words_; }
  const CountsOptions& options() const { return options_; }

 private:
  CountsEncoder(std::vector<std::string> words, CountsOptions options);

  std::vector<std::string> words_;
  std::unordered_map<std::string, std::size_t> index_;
  CountsOptions options_;
  std::string id_;
};

}  // namespace screener
