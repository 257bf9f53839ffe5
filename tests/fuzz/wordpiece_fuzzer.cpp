// Fuzzes the WordPiece tokenizer (models/text/wordpiece.h) on arbitrary
// bytes. The first byte picks the mode: a text tokenised with a fixed small
// vocab (max_len from the byte), or the rest as a vocab.txt followed by a
// fixed text. Properties: ids are in the vocab; an encoding has at most
// max_len ids, starts with [CLS] and ends with [SEP]; invalid UTF-8 is an
// error, never a crash.
#include "models/text/wordpiece.h"
#include "tests/fuzz/fuzz_check.h"

namespace {

using namespace screener;

const WordpieceTokenizer& FixedTokenizer() {
  static const WordpieceTokenizer t = *WordpieceTokenizer::FromTokens(
      {"[PAD]", "[UNK]",  "[CLS]", "[SEP]", "un", "##aff", "##able", "the",
       "boy",   "cookie", "##s",   ",",     ".",  "!",     "'",      "s",
       "il",    "cafe",   "é",     "ł",     "a",  "##a",   "中"});
  return t;
}

void CheckEncoding(const WordpieceTokenizer& t, std::string_view text, std::size_t max_len) {
  WordpieceEncoding e;
  if (!t.Encode(text, max_len, &e).ok()) return;
  SCREENER_FUZZ_CHECK(e.input_ids.size() >= 2 && e.input_ids.size() <= max_len);
  SCREENER_FUZZ_CHECK(e.input_ids.front() == t.cls_id() && e.input_ids.back() == t.sep_id());
  SCREENER_FUZZ_CHECK(e.attention_mask.size() == e.input_ids.size());
  for (std::int64_t id : e.input_ids) {
    SCREENER_FUZZ_CHECK(id >= 0 && static_cast<std::size_t>(id) < t.vocab_size());
  }
  std::vector<std::string> pieces;
  SCREENER_FUZZ_CHECK(t.Tokenize(text, &pieces).ok());
  SCREENER_FUZZ_CHECK(e.num_pieces == pieces.size());
  WordpieceBatch batch;
  SCREENER_FUZZ_CHECK(
      t.EncodeBatch({text, "the boy"}, max_len, WordpiecePadding::kLongest, &batch).ok());
  SCREENER_FUZZ_CHECK(batch.rows == 2 && batch.input_ids.size() == 2 * batch.cols);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view rest = fuzz::AsText(data + 1, size - 1);
  if (data[0] & 1) {
    CheckEncoding(FixedTokenizer(), rest, 2 + data[0] / 2);
    return 0;
  }
  WordpieceOptions options;
  options.do_lower_case = data[0] & 2;
  auto t = WordpieceTokenizer::FromVocabText(rest, "vocab.txt", options);
  if (t.ok()) CheckEncoding(*t, "Unaffable cookies, the boy's café!", 16);
  return 0;
}
