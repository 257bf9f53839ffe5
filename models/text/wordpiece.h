// WordPiece tokenisation for BERT-family sentence encoders (torchscript kind).
//
// A C++ re-implementation of BERT's BasicTokenizer + WordpieceTokenizer
// (google-research/bert tokenization.py; Hugging Face BertTokenizer with
// default options), so that ids fed to an exported model match the ids its
// Python tokenizer would produce:
//
//   1. Clean: drop U+0000, U+FFFD and control/format/private-use characters
//      (Unicode 14 categories Cc, Cf, Co, except TAB/LF/CR); every whitespace
//      character (TAB, LF, CR, category Zs, U+2028, U+2029) separates words.
//   2. CJK ideographs (the eight BERT ranges, e.g. U+4E00-U+9FFF) become
//      one-character words.
//   3. do_lower_case: lower-case and strip accents (see "Coverage" below).
//   4. Punctuation splits words and is a one-character word itself: ASCII
//      !"#$%&'()*+,-./:;<=>?@[\]^_`{|}~ and every Unicode 14 P* character
//      (general punctuation, CJK punctuation, ...).
//   5. WordPiece: greedy longest-match-first over the vocab; pieces after the
//      first carry the "##" prefix; a word with no full segmentation, or
//      longer than max_input_chars_per_word code points, becomes [UNK].
//
// "unaffable" with vocab {un, ##aff, ##able} -> [un, ##aff, ##able];
// "Café, s'il!" -> [cafe, ",", s, "'", il, "!"] (lower-cased).
//
// Coverage of lower-casing and accent stripping (do_lower_case = true):
//   * ASCII A-Z, and every letter in U+00C0-U+017F (Latin-1 Supplement
//     letters, Latin Extended-A) is mapped exactly as Python's
//     NFD(lower(c)) minus combining marks: "É" -> "e", "Ł" -> "ł" (no
//     decomposition), "İ" -> "i", "ß" stays "ß", "Æ" -> "æ".
//   * Combining diacritical marks U+0300-U+036F are dropped, so text that is
//     already decomposed ("e" + U+0301) strips too.
//   * Other scripts (Greek, Cyrillic, Latin Extended-B and Additional, ...)
//     pass through unchanged: neither lower-cased nor stripped, and Hangul
//     syllables are not decomposed into jamo. BERT would change them; for such
//     text the ids can differ from the Python tokenizer's.
// Other known differences from Python: unassigned code points (category Cn)
// are kept, not dropped; special-token strings inside the text ("[CLS]") are
// tokenised as ordinary text ("[", "cls", "]"), never as special tokens.
//
// Thread-safety: immutable after construction; all methods are const and safe
// to call concurrently.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "common/status.h"

namespace screener {

struct WordpieceOptions {
  // Lower-case and strip accents before WordPiece (default true). Must match
  // the model: true for "uncased" vocabularies, false for "cased" ones.
  bool do_lower_case = true;
  // Words longer than this many code points become [UNK] (BERT: 100).
  std::size_t max_input_chars_per_word = 100;
};

// One text as model input: [CLS] pieces... [SEP], at most max_len ids.
struct WordpieceEncoding {
  std::vector<std::int64_t> input_ids;
  // 1 for every id (no padding in a single encoding).
  std::vector<std::int64_t> attention_mask;
  // Number of word pieces before truncation (excluding [CLS]/[SEP]).
  std::size_t num_pieces = 0;
  // True when pieces were dropped to fit max_len.
  bool truncated = false;
};

// How EncodeBatch pads rows.
enum class WordpiecePadding {
  kLongest,    // to the longest row of the batch (fewest ids to run)
  kMaxLength,  // every row to max_len (for models traced at a fixed length)
};

// A padded batch, row-major rows x cols. Padding positions hold the [PAD] id
// and attention_mask 0.
struct WordpieceBatch {
  std::size_t rows = 0;
  std::size_t cols = 0;
  std::vector<std::int64_t> input_ids;
  std::vector<std::int64_t> attention_mask;
};

class WordpieceTokenizer {
 public:
  // Reads a BERT vocab.txt: UTF-8, one token per line, id = 0-based line
  // index; LF or CRLF line ends; a leading UTF-8 BOM is ignored; a final line
  // end is optional. Errors: kNotFound / kIOError for the file;
  // kInvalidArgument "path:line: ..." for an empty line, a duplicate token
  // (naming the line of the first occurrence), invalid UTF-8, or a missing
  // required special token ([CLS], [SEP], [UNK], [PAD]).
  static Result<WordpieceTokenizer> Load(const std::string& vocab_path,
                                         const WordpieceOptions& options = {});

  // As Load, from the file's bytes; `source_name` names it in errors.
  static Result<WordpieceTokenizer> FromVocabText(std::string_view vocab_text,
                                                  const std::string& source_name,
                                                  const WordpieceOptions& options = {});

  // Tokens in id order (tests, programs that build a vocab). Same checks.
  static Result<WordpieceTokenizer> FromTokens(const std::vector<std::string>& tokens,
                                               const WordpieceOptions& options = {});

  // Steps 1-4 above: the words WordPiece will see. Errors: kInvalidArgument
  // for invalid UTF-8 (naming the byte offset).
  Status BasicTokenize(std::string_view text, std::vector<std::string>* words) const;

  // All steps: vocab token strings ("un", "##aff", "[UNK]"), no [CLS]/[SEP].
  Status Tokenize(std::string_view text, std::vector<std::string>* pieces) const;

  // As Tokenize, as ids.
  Status TokenizeToIds(std::string_view text, std::vector<std::int64_t>* ids) const;

  // [CLS] + the first max_len - 2 pieces + [SEP] (truncation keeps [SEP]);
  // empty text -> [CLS] [SEP]. Errors: kInvalidArgument for max_len < 2 or
  // invalid UTF-8.
  Status Encode(std::string_view text, std::size_t max_len, WordpieceEncoding* out) const;

  // Encodes each text as Encode does and pads them into one batch. An empty
  // `texts` gives rows = 0, cols = 0.
  Status EncodeBatch(const std::vector<std::string_view>& texts, std::size_t max_len,
                     WordpiecePadding padding, WordpieceBatch* out) const;

  // Pads encodings (each at most max_len ids) into *out; the padding step of
  // EncodeBatch, for callers that reorder encodings before batching.
  void PackBatch(const std::vector<const WordpieceEncoding*>& rows, std::size_t max_len,
                 WordpiecePadding padding, WordpieceBatch* out) const;

  std::size_t vocab_size() const { return id_to_token_.size(); }
  std::int64_t cls_id() const { return cls_id_; }
  std::int64_t sep_id() const { return sep_id_; }
  std::int64_t unk_id() const { return unk_id_; }
  std::int64_t pad_id() const { return pad_id_; }
  const WordpieceOptions& options() const { return options_; }

  // The id of `token`, or nullopt when it is not in the vocab.
  std::optional<std::int64_t> TokenToId(std::string_view token) const;
  // Precondition: 0 <= id < vocab_size().
  const std::string& IdToToken(std::int64_t id) const {
    return id_to_token_[static_cast<std::size_t>(id)];
  }

 private:
  struct StringHash {
    using is_transparent = void;
    std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
  };

  WordpieceTokenizer() = default;
  static Result<WordpieceTokenizer> Build(std::vector<std::string> tokens,
                                          std::vector<std::size_t> lines,
                                          const std::string& source_name,
                                          const WordpieceOptions& options);
  // Appends the WordPiece ids of one basic-tokenised word.
  void AppendWordIds(std::string_view word, std::vector<std::int64_t>* ids,
                     std::string* scratch) const;

  WordpieceOptions options_;
  std::vector<std::string> id_to_token_;
  std::unordered_map<std::string, std::int64_t, StringHash, std::equal_to<>> token_to_id_;
  std::size_t max_token_bytes_ = 0;
  std::int64_t cls_id_ = -1;
  std::int64_t sep_id_ = -1;
  std::int64_t unk_id_ = -1;
  std::int64_t pad_id_ = -1;
};

}  // namespace screener
