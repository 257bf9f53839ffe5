#include "models/text/wordpiece.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace screener {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

// ids:                          0        1        2        3        4
const std::vector<std::string> kVocab = {"[PAD]", "[UNK]", "[CLS]", "[SEP]", "[MASK]",
                                         // 5     6        7         8       9
                                         "un", "##aff", "##able", "want", "##want",
                                         // 10     11    12       13      14   15
                                         "##ed", "wa", "runn", "##ing", ",", "!",
                                         // 16    17   18    19      20    21
                                         "cafe", "'", "s", "il", "the", "hello"};

WordpieceTokenizer MakeTokenizer(bool lower_case = true, std::vector<std::string> extra = {}) {
  std::vector<std::string> tokens = kVocab;
  tokens.insert(tokens.end(), extra.begin(), extra.end());
  WordpieceOptions options;
  options.do_lower_case = lower_case;
  Result<WordpieceTokenizer> t = WordpieceTokenizer::FromTokens(tokens, options);
  EXPECT_TRUE(t.ok()) << t.status().ToString();
  return std::move(t).value();
}

std::vector<std::string> Words(const WordpieceTokenizer& t, std::string_view text) {
  std::vector<std::string> words;
  Status s = t.BasicTokenize(text, &words);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return words;
}

std::vector<std::string> Pieces(const WordpieceTokenizer& t, std::string_view text) {
  std::vector<std::string> pieces;
  Status s = t.Tokenize(text, &pieces);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return pieces;
}

// ---- WordPiece -------------------------------------------------------------

TEST(WordpieceTest, GreedyLongestMatchWithContinuationPrefix) {
  const WordpieceTokenizer t = MakeTokenizer();
  EXPECT_THAT(Pieces(t, "unaffable"), ElementsAre("un", "##aff", "##able"));
  std::vector<std::int64_t> ids;
  ASSERT_TRUE(t.TokenizeToIds("unaffable", &ids).ok());
  EXPECT_THAT(ids, ElementsAre(5, 6, 7));
}

// The example of google-research/bert tokenization_test.py.
TEST(WordpieceTest, BertReferenceExample) {
  const WordpieceTokenizer t = MakeTokenizer();
  EXPECT_THAT(Pieces(t, ""), IsEmpty());
  EXPECT_THAT(Pieces(t, "unwanted running"), ElementsAre("un", "##want", "##ed", "runn", "##ing"));
  // No full segmentation of "unwantedx" -> the whole word is [UNK].
  EXPECT_THAT(Pieces(t, "unwantedX running"), ElementsAre("[UNK]", "runn", "##ing"));
}

TEST(WordpieceTest, UnknownWordIsOneUnk) {
  const WordpieceTokenizer t = MakeTokenizer();
  EXPECT_THAT(Pieces(t, "the zebra!"), ElementsAre("the", "[UNK]", "!"));
}

TEST(WordpieceTest, WordLongerThanMaxInputCharsIsUnk) {
  const WordpieceTokenizer t = MakeTokenizer(true, {"a", "##a"});
  EXPECT_EQ(Pieces(t, std::string(100, 'a')).size(), 100u);
  EXPECT_THAT(Pieces(t, std::string(101, 'a')), ElementsAre("[UNK]"));
  // The limit counts code points, not bytes: 60 x "é" is 120 bytes (cased, so
  // the é are kept).
  std::string accented;
  for (int i = 0; i < 60; ++i) accented += "\xC3\xA9";
  EXPECT_EQ(Pieces(MakeTokenizer(false, {"\xC3\xA9", "##\xC3\xA9"}), accented).size(), 60u);
}

TEST(WordpieceTest, MaxInputCharsOption) {
  WordpieceOptions options;
  options.max_input_chars_per_word = 3;
  std::vector<std::string> tokens = kVocab;
  Result<WordpieceTokenizer> t = WordpieceTokenizer::FromTokens(tokens, options);
  ASSERT_TRUE(t.ok());
  EXPECT_THAT(Pieces(*t, "the unaffable"), ElementsAre("the", "[UNK]"));
}

// ---- BasicTokenizer --------------------------------------------------------

// google-research/bert tokenization_test.py, test_basic_tokenizer_lower/no_lower.
TEST(WordpieceBasicTest, LowerCaseAndPunctuation) {
  EXPECT_THAT(Words(MakeTokenizer(true), " \tHeLLo!how  \n Are yoU?  "),
              ElementsAre("hello", "!", "how", "are", "you", "?"));
  EXPECT_THAT(Words(MakeTokenizer(true), "H\xC3\xA9llo"), ElementsAre("hello"));
  EXPECT_THAT(Words(MakeTokenizer(false), " \tHeLLo!how  \n Are yoU?  "),
              ElementsAre("HeLLo", "!", "how", "Are", "yoU", "?"));
}

TEST(WordpieceBasicTest, AccentsAreStrippedWhenLowerCasing) {
  const WordpieceTokenizer lower = MakeTokenizer(true);
  EXPECT_THAT(Words(lower, "Caf\xC3\xA9"), ElementsAre("cafe"));   // precomposed é
  EXPECT_THAT(Words(lower, "Cafe\xCC\x81"), ElementsAre("cafe"));  // e + U+0301
  EXPECT_THAT(Words(lower, "\xC3\x89LAN"), ElementsAre("elan"));   // É
  EXPECT_THAT(Words(lower,
                    "\xC5\x81\xC3\xB3"
                    "d\xC5\xBA"),
              ElementsAre("\xC5\x82odz"));                                // Łódź
  EXPECT_THAT(Words(lower, "\xC4\xB0stanbul"), ElementsAre("istanbul"));  // İ
  EXPECT_THAT(Words(lower,
                    "Stra\xC3\x9F"
                    "e"),
              ElementsAre("stra\xC3\x9F"
                          "e"));                                       // ß kept
  EXPECT_THAT(Words(lower, "\xC3\x86on"), ElementsAre("\xC3\xA6on"));  // Æ -> æ
  EXPECT_THAT(Pieces(lower, "Caf\xC3\xA9!"), ElementsAre("cafe", "!"));
  // Outside the covered blocks: unchanged (documented limit). Greek Omega.
  EXPECT_THAT(Words(lower, "\xCE\xA9"), ElementsAre("\xCE\xA9"));
  // Cased: nothing is stripped.
  EXPECT_THAT(Words(MakeTokenizer(false), "Caf\xC3\xA9"), ElementsAre("Caf\xC3\xA9"));
}

TEST(WordpieceBasicTest, PunctuationSplitsAndIsItsOwnWord) {
  const WordpieceTokenizer t = MakeTokenizer();
  EXPECT_THAT(Words(t, "Caf\xC3\xA9, s'il!"), ElementsAre("cafe", ",", "s", "'", "il", "!"));
  EXPECT_THAT(Pieces(t, "Caf\xC3\xA9, s'il!"), ElementsAre("cafe", ",", "s", "'", "il", "!"));
  EXPECT_THAT(Words(t, "a+b=c$d^e`f~g"),
              ElementsAre("a", "+", "b", "=", "c", "$", "d", "^", "e", "`", "f", "~", "g"));
  // Unicode P*: ellipsis (Po), curly quotes (Pi/Pf), em dash (Pd), inverted !.
  EXPECT_THAT(Words(t, "well\xE2\x80\xA6I"), ElementsAre("well", "\xE2\x80\xA6", "i"));
  EXPECT_THAT(Words(t, "\xE2\x80\x9Cyes\xE2\x80\x9D"),
              ElementsAre("\xE2\x80\x9C", "yes", "\xE2\x80\x9D"));
  EXPECT_THAT(Words(t, "now\xE2\x80\x94then"), ElementsAre("now", "\xE2\x80\x94", "then"));
  EXPECT_THAT(Words(t,
                    "\xC2\xA1"
                    "hola"),
              ElementsAre("\xC2\xA1", "hola"));
  // Currency and math symbols (S*) are not punctuation outside ASCII.
  EXPECT_THAT(Words(t, "5\xE2\x82\xAC \xC3\x97"), ElementsAre("5\xE2\x82\xAC", "\xC3\x97"));
}

TEST(WordpieceBasicTest, CjkCharactersAreSeparateWords) {
  // google-research/bert tokenization_test.py, test_chinese.
  EXPECT_THAT(Words(MakeTokenizer(), "ah\xE5\x8D\x9A\xE6\x8E\xA8zz"),
              ElementsAre("ah", "\xE5\x8D\x9A", "\xE6\x8E\xA8", "zz"));
  // Hiragana is not in BERT's CJK ranges: stays one word.
  EXPECT_THAT(Words(MakeTokenizer(), "\xE3\x81\x82\xE3\x81\x84"),
              ElementsAre("\xE3\x81\x82\xE3\x81\x84"));
}

TEST(WordpieceBasicTest, CleansControlCharactersAndNormalisesWhitespace) {
  const WordpieceTokenizer t = MakeTokenizer();
  // U+0001, zero-width space (Cf), soft hyphen (Cf), U+FFFD, NUL: dropped
  // without splitting.
  EXPECT_THAT(Words(t, std::string("a\x01"
                                   "b\xE2\x80\x8B"
                                   "c\xC2\xAD"
                                   "d\xEF\xBF\xBD"
                                   "e") +
                           std::string(1, '\0') + "f"),
              ElementsAre("abcdef"));
  // NBSP, ideographic space, en quad, line separator, CR/LF/TAB split.
  EXPECT_THAT(Words(t,
                    "a\xC2\xA0"
                    "b\xE3\x80\x80"
                    "c\xE2\x80\x80"
                    "d\xE2\x80\xA8"
                    "e\r\nf\tg"),
              ElementsAre("a", "b", "c", "d", "e", "f", "g"));
  EXPECT_THAT(Words(t, " \t\r\n "), IsEmpty());
}

TEST(WordpieceBasicTest, SpecialTokenTextIsOrdinaryText) {
  EXPECT_THAT(Pieces(MakeTokenizer(), "[CLS]"), ElementsAre("[UNK]", "[UNK]", "[UNK]"));
  EXPECT_THAT(Words(MakeTokenizer(), "[CLS]"), ElementsAre("[", "cls", "]"));
}

TEST(WordpieceBasicTest, InvalidUtf8IsAnError) {
  const WordpieceTokenizer t = MakeTokenizer();
  std::vector<std::string> out;
  for (const std::string& bad : {std::string("ab\xC3"), std::string("ab\xC0\xAF"),
                                 std::string("ab\xED\xA0\x80"), std::string("ab\xFF")}) {
    Status s = t.BasicTokenize(bad, &out);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
    EXPECT_THAT(s.message(), HasSubstr("invalid UTF-8 at byte 2"));
  }
  WordpieceEncoding enc;
  EXPECT_EQ(t.Encode("\xFF", 8, &enc).code(), StatusCode::kInvalidArgument);
}

// ---- Encode / EncodeBatch --------------------------------------------------

TEST(WordpieceEncodeTest, AddsClsAndSep) {
  const WordpieceTokenizer t = MakeTokenizer();
  WordpieceEncoding e;
  ASSERT_TRUE(t.Encode("unaffable", 128, &e).ok());
  EXPECT_THAT(e.input_ids, ElementsAre(2, 5, 6, 7, 3));
  EXPECT_THAT(e.attention_mask, ElementsAre(1, 1, 1, 1, 1));
  EXPECT_EQ(e.num_pieces, 3u);
  EXPECT_FALSE(e.truncated);
}

TEST(WordpieceEncodeTest, EmptyTextIsClsSep) {
  WordpieceEncoding e;
  ASSERT_TRUE(MakeTokenizer().Encode("", 128, &e).ok());
  EXPECT_THAT(e.input_ids, ElementsAre(2, 3));
  ASSERT_TRUE(MakeTokenizer().Encode(" \x01 ", 128, &e).ok());
  EXPECT_THAT(e.input_ids, ElementsAre(2, 3));
}

TEST(WordpieceEncodeTest, TruncationKeepsSep) {
  const WordpieceTokenizer t = MakeTokenizer();
  WordpieceEncoding e;
  ASSERT_TRUE(t.Encode("unaffable the", 4, &e).ok());
  EXPECT_THAT(e.input_ids, ElementsAre(2, 5, 6, 3));
  EXPECT_EQ(e.attention_mask.size(), 4u);
  EXPECT_EQ(e.num_pieces, 4u);
  EXPECT_TRUE(e.truncated);
  ASSERT_TRUE(t.Encode("unaffable", 2, &e).ok());
  EXPECT_THAT(e.input_ids, ElementsAre(2, 3));
  // Exactly fits: not truncated.
  ASSERT_TRUE(t.Encode("unaffable", 5, &e).ok());
  EXPECT_FALSE(e.truncated);
  EXPECT_THAT(e.input_ids, ElementsAre(2, 5, 6, 7, 3));
}

TEST(WordpieceEncodeTest, MaxLenBelowTwoIsRejected) {
  WordpieceEncoding e;
  Status s = MakeTokenizer().Encode("the", 1, &e);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("max_len"));
}

TEST(WordpieceEncodeTest, BatchPadsToLongestRow) {
  const WordpieceTokenizer t = MakeTokenizer();
  WordpieceBatch b;
  ASSERT_TRUE(t.EncodeBatch({"unaffable", "", "the"}, 128, WordpiecePadding::kLongest, &b).ok());
  EXPECT_EQ(b.rows, 3u);
  EXPECT_EQ(b.cols, 5u);
  EXPECT_THAT(b.input_ids, ElementsAre(2, 5, 6, 7, 3,  //
                                       2, 3, 0, 0, 0,  //
                                       2, 20, 3, 0, 0));
  EXPECT_THAT(b.attention_mask, ElementsAre(1, 1, 1, 1, 1,  //
                                            1, 1, 0, 0, 0,  //
                                            1, 1, 1, 0, 0));
}

TEST(WordpieceEncodeTest, BatchPadsToMaxLength) {
  const WordpieceTokenizer t = MakeTokenizer();
  WordpieceBatch b;
  ASSERT_TRUE(t.EncodeBatch({"the", "unaffable the"}, 4, WordpiecePadding::kMaxLength, &b).ok());
  EXPECT_EQ(b.cols, 4u);
  EXPECT_THAT(b.input_ids, ElementsAre(2, 20, 3, 0, 2, 5, 6, 3));
  EXPECT_THAT(b.attention_mask, ElementsAre(1, 1, 1, 0, 1, 1, 1, 1));
  ASSERT_TRUE(t.EncodeBatch({}, 4, WordpiecePadding::kMaxLength, &b).ok());
  EXPECT_EQ(b.rows, 0u);
  EXPECT_EQ(b.cols, 0u);
  EXPECT_THAT(b.input_ids, IsEmpty());
}

TEST(WordpieceEncodeTest, BatchErrorNamesText) {
  WordpieceBatch b;
  Status s = MakeTokenizer().EncodeBatch({"the", "\xFF"}, 8, WordpiecePadding::kLongest, &b);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("text 1"));
}

// ---- Vocab loading ---------------------------------------------------------

class WordpieceVocabFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("screener_wordpiece_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string Write(const std::string& contents) {
    std::string path = (dir_ / "vocab.txt").string();
    std::ofstream(path, std::ios::binary) << contents;
    return path;
  }

  std::filesystem::path dir_;
};

TEST_F(WordpieceVocabFileTest, LoadsOneTokenPerLine) {
  const std::string path = Write("[PAD]\n[UNK]\n[CLS]\n[SEP]\nun\n##aff\n##able\n");
  Result<WordpieceTokenizer> t = WordpieceTokenizer::Load(path);
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  EXPECT_EQ(t->vocab_size(), 7u);
  EXPECT_EQ(t->pad_id(), 0);
  EXPECT_EQ(t->unk_id(), 1);
  EXPECT_EQ(t->cls_id(), 2);
  EXPECT_EQ(t->sep_id(), 3);
  EXPECT_EQ(t->TokenToId("##aff"), 5);
  EXPECT_EQ(t->TokenToId("nope"), std::nullopt);
  EXPECT_EQ(t->IdToToken(6), "##able");
  EXPECT_THAT(Pieces(*t, "UNAFFABLE"), ElementsAre("un", "##aff", "##able"));
}

TEST_F(WordpieceVocabFileTest, AcceptsCrlfBomAndNoFinalNewline) {
  Result<WordpieceTokenizer> t =
      WordpieceTokenizer::Load(Write("\xEF\xBB\xBF[CLS]\r\n[SEP]\r\n[UNK]\r\n[PAD]\r\nthe"));
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  EXPECT_EQ(t->vocab_size(), 5u);
  EXPECT_EQ(t->cls_id(), 0);
  EXPECT_EQ(t->TokenToId("the"), 4);
}

TEST_F(WordpieceVocabFileTest, EmptyLineNamesFileAndLine) {
  const std::string path = Write("[PAD]\n[UNK]\n\n[CLS]\n[SEP]\n");
  Result<WordpieceTokenizer> t = WordpieceTokenizer::Load(path);
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(t.status().message(), HasSubstr(path + ":3: empty token"));
}

TEST_F(WordpieceVocabFileTest, DuplicateNamesBothLines) {
  const std::string path = Write("[PAD]\n[UNK]\n[CLS]\n[SEP]\nthe\ncat\nthe\n");
  Result<WordpieceTokenizer> t = WordpieceTokenizer::Load(path);
  ASSERT_FALSE(t.ok());
  EXPECT_THAT(t.status().message(), HasSubstr(path + ":7: duplicate token \"the\""));
  EXPECT_THAT(t.status().message(), HasSubstr("first on line 5"));
}

TEST_F(WordpieceVocabFileTest, MissingSpecialTokensAreListed) {
  const std::string path = Write("[PAD]\n[CLS]\nthe\n");
  Result<WordpieceTokenizer> t = WordpieceTokenizer::Load(path);
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(t.status().message(), HasSubstr(path + ": missing required special token(s)"));
  EXPECT_THAT(t.status().message(), HasSubstr("[SEP] [UNK]"));
  EXPECT_FALSE(WordpieceTokenizer::Load(Write("")).ok());
}

TEST_F(WordpieceVocabFileTest, InvalidUtf8LineIsNamed) {
  const std::string path = Write("[PAD]\n[UNK]\n[CLS]\n[SEP]\nab\xFF\n");
  Result<WordpieceTokenizer> t = WordpieceTokenizer::Load(path);
  ASSERT_FALSE(t.ok());
  EXPECT_THAT(t.status().message(), HasSubstr(path + ":5: token is not valid UTF-8"));
}

TEST_F(WordpieceVocabFileTest, MissingFileIsNotFound) {
  const std::string path = (dir_ / "absent.txt").string();
  Result<WordpieceTokenizer> t = WordpieceTokenizer::Load(path);
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.status().code(), StatusCode::kNotFound);
  EXPECT_THAT(t.status().message(), HasSubstr(path));
}

TEST(WordpieceFromTokensTest, ErrorsNameTokenPosition) {
  Result<WordpieceTokenizer> t =
      WordpieceTokenizer::FromTokens({"[PAD]", "[UNK]", "[CLS]", "[SEP]", "[PAD]"});
  ASSERT_FALSE(t.ok());
  EXPECT_THAT(t.status().message(), HasSubstr("<tokens>:5: duplicate token \"[PAD]\""));
}

}  // namespace
}  // namespace screener
