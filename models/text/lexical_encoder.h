// The `lexical` encoder: an open psycholinguistic profile of one response, in
// the spirit of LIWC 2015 (which is proprietary; Table 1 of Tang et al. uses
// it). The word lists are the product's own, in schema/lexical-categories.json
// (format: schema/lexical-categories.schema.json); docs/lexical-encoder.md
// documents every dimension, its formula and its source.
//
// Vector layout: first the kLexicalMeasureCount fixed measures in
// LexicalEncoder::MeasureNames() order (indices stable whatever the data file
// says), then one rate per category of the data file, in file order:
//   log_tokens        log(1 + N), N = tokens (TokenizeWords)
//   mean_word_length  mean Unicode code points per token
//   long_word_rate    share of tokens longer than kLexicalLongWordLength code points
//   dict_coverage     share of tokens matched by at least one category
//   ttr               V / N (V = distinct tokens)
//   mattr             mean TTR over sliding windows of kLexicalMattrWindow tokens
//                     (TTR when N <= window)
//   brunet_w          N ^ (V ^ -0.165)
//   honore_r          100 ln N / (1 - V1 / V), V1 = tokens seen once; when
//                     V1 == V, V1 - 1 is used (so R stays finite)
//   repeat_immediate  share of tokens equal to the token before ("the the")
//   repeat_bigram     share of the N - 1 bigrams that repeat an earlier bigram
//   um_share          um / (um + uh) from the filler_um and filler_uh
//                     categories (required in the file); 0 when neither occurs
//   <category>        matches / N
//
// Matching: a token belongs to a category when it is one of the category's
// words, or starts with one of its prefixes ("remember*"), or ends with one of
// its suffixes leaving a stem of at least min_stem bytes, or (with "digits")
// starts with an ASCII digit -- and is not on the category's "except" list. A
// category that "includes" others also contains all their members. Multi-word
// entries ("you know") are matched longest first; a matched phrase counts once
// for every category listing it, and its tokens count for no single-word
// category.
//
// Empty text, or text without tokens, encodes to all zeros. Every value is
// finite for any valid UTF-8 input.
//
// Thread-safety: immutable after Load(); Encode() is const and safe to call
// concurrently (scratch buffers are thread_local).
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "models/text/encoder.h"

namespace screener {

// Window of the moving-average type-token ratio. Covington & McFall use 50+
// for long texts; interview answers are ~25 tokens, so 10 keeps several
// windows per answer.
inline constexpr std::size_t kLexicalMattrWindow = 10;
// Tokens longer than this many code points count as long words (LIWC's Sixltr).
inline constexpr std::size_t kLexicalLongWordLength = 6;
// Number of fixed measure dimensions before the category rates.
inline constexpr std::size_t kLexicalMeasureCount = 11;
// The categories-file "version" this build reads.
inline constexpr int kLexicalCategoriesVersion = 1;

class LexicalEncoder : public Encoder {
 public:
  // Reads and compiles a categories file. Errors: kNotFound / kIOError when
  // the file cannot be read; kInvalidArgument naming the file and, for entry
  // problems, the category (bad JSON, wrong format or version, unknown field,
  // duplicate or reserved category name, empty word list, bad wildcard, entry
  // the tokenizer would never produce, unknown or later "includes", a word
  // both listed and excepted, missing filler_um / filler_uh).
  static Result<std::unique_ptr<LexicalEncoder>> Load(const std::string& categories_path);
  // As Load() on file contents; `source` names them in error messages. The id
  // hashes `json_text`, so FromJson(bytes of F) and Load(F) agree.
  static Result<std::unique_ptr<LexicalEncoder>> FromJson(std::string_view json_text,
                                                          std::string_view source);

  // <schema dir>/lexical-categories.json, where the schema dir is
  // $SCREENER_SCHEMA_DIR when set and non-empty, else the source tree's
  // schema/ directory.
  static std::string DefaultCategoriesPath();

  // The kLexicalMeasureCount fixed dimension names, in vector order.
  static const std::vector<std::string>& MeasureNames();

  ~LexicalEncoder() override;
  LexicalEncoder(const LexicalEncoder&) = delete;
  LexicalEncoder& operator=(const LexicalEncoder&) = delete;

  // "lexical/v1/" + first 12 hex digits of the SHA-256 of the categories file.
  const std::string& id() const override;
  // kLexicalMeasureCount + category_count().
  std::size_t dim() const override;
  // Measure names, then category names.
  std::vector<std::string> dimension_names() const override;
  // Writes dim() finite floats. kInvalidArgument (with the byte offset) when
  // `text` is not valid UTF-8; `out` is then all zeros.
  Status Encode(std::string_view text, float* out) const override;

  std::size_t category_count() const;
  // Index of the dimension called `name`, or nullopt.
  std::optional<std::size_t> DimensionIndex(std::string_view name) const;

 private:
  struct Tables;
  explicit LexicalEncoder(std::unique_ptr<const Tables> tables);

  std::unique_ptr<const Tables> t_;
};

}  // namespace screener
