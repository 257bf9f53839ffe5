#include "models/text/fasttext_encoder.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "common/corpus.h"
#include "common/hash.h"
#include "tests/unit/test_paths.h"

namespace screener {
namespace {

using ::testing::HasSubstr;

// ~200 sentences on two topics (pets, cooking) from a fixed generator.
std::vector<std::string> TopicSentences() {
  const std::vector<std::vector<std::string>> topics = {
      {"dog", "puppy", "cat", "kitten", "leash", "bark", "fur", "vet", "pet", "collar"},
      {"soup", "bread", "oven", "bake", "recipe", "kitchen", "flour", "pan", "stew", "dough"}};
  const std::vector<std::string> glue = {"i", "my", "the", "and", "with", "we", "a", "so"};
  std::vector<std::string> out;
  std::uint64_t x = 12345;
  auto next = [&x](std::size_t n) {
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<std::size_t>((x >> 33) % n);
  };
  for (int i = 0; i < 200; ++i) {
    const auto& words = topics[i % 2];
    std::string s;
    for (int w = 0; w < 12; ++w) {
      if (!s.empty()) s += ' ';
      s += (w % 3 == 2) ? glue[next(glue.size())] : words[next(words.size())];
    }
    out.push_back(s);
  }
  return out;
}

// Small and fast: ctest runs every test in its own process, so the fixture
// model is trained once per test. Hierarchical softmax trains ~3x faster and
// loads without building negative sampling's 10M-entry table; the default
// loss is covered by SameSeedSameBytesOtherSeedOtherBytes.
FasttextTrainOptions TinyOptions() {
  FasttextTrainOptions o;
  o.dim = 16;
  o.epoch = 20;
  o.bucket = 20000;
  o.sampling_threshold = 1e-2;  // the corpus is tiny: keep most tokens
  o.loss = FasttextLoss::kHierarchicalSoftmax;
  o.seed = 7;
  return o;
}

double Cosine(const std::vector<float>& a, const std::vector<float>& b) {
  double dot = 0, na = 0, nb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    dot += a[i] * b[i];
    na += a[i] * a[i];
    nb += b[i] * b[i];
  }
  return dot / std::sqrt(na * nb);
}

class FasttextEncoderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    bin_ = dir_->File("models/tiny.bin");  // parent created by Train
    auto r = FasttextEncoder::Train(TopicSentences(), TinyOptions(), bin_);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    enc_ = std::move(r).value().release();
  }
  static void TearDownTestSuite() {
    delete enc_;
    delete dir_;
    enc_ = nullptr;
    dir_ = nullptr;
  }
  void SetUp() override { ASSERT_NE(enc_, nullptr); }

  static std::vector<float> Enc(const Encoder& e, std::string_view text) {
    std::vector<float> v(e.dim(), -7.0f);
    Status s = e.Encode(text, v.data());
    EXPECT_TRUE(s.ok()) << s.ToString();
    return v;
  }

  static testing::TempDir* dir_;
  static std::string bin_;
  static FasttextEncoder* enc_;
};

testing::TempDir* FasttextEncoderTest::dir_ = nullptr;
std::string FasttextEncoderTest::bin_;
FasttextEncoder* FasttextEncoderTest::enc_ = nullptr;

TEST_F(FasttextEncoderTest, TrainWritesBinAndIdIsItsHash) {
  EXPECT_EQ(enc_->dim(), 16u);
  auto bytes = ReadFile(bin_);
  ASSERT_TRUE(bytes.ok());
  EXPECT_EQ(enc_->bin_sha256(), Sha256Hex(*bytes));
  EXPECT_EQ(enc_->id(), "fasttext/v1/" + Sha256Hex(*bytes).substr(0, 12));
  EXPECT_GT(enc_->vocabulary_size(), 20u);
  EXPECT_EQ(enc_->dimension_names().front(), "ft:0");
  EXPECT_EQ(enc_->dimension_names().back(), "ft:15");
}

TEST_F(FasttextEncoderTest, VectorsAreFiniteAndNonZeroForWords) {
  for (const char* t :
       {"my dog", "The KITTEN, the vet!", "unseenword", "café naïve 日本語", "i i i i"}) {
    auto v = Enc(*enc_, t);
    double norm = 0;
    for (float x : v) {
      EXPECT_TRUE(std::isfinite(x)) << t;
      norm += x * x;
    }
    EXPECT_GT(norm, 0.0) << t;                    // OOV words get vectors from character n-grams
    EXPECT_LE(std::sqrt(norm), 1.0 + 1e-5) << t;  // mean of unit vectors
  }
}

TEST_F(FasttextEncoderTest, EmptyTextIsZeros) {
  // Goes through getSentenceVector, which yields zeros when there are no words.
  EXPECT_EQ(Enc(*enc_, ""), std::vector<float>(16, 0.0f));
  EXPECT_EQ(Enc(*enc_, "  ?! ... "), std::vector<float>(16, 0.0f));
}

TEST_F(FasttextEncoderTest, HugeResponseIsFinite) {
  std::string big;
  while (big.size() < std::size_t{100} * 1024) big += "the dog and the soup with flour, ";
  for (float x : Enc(*enc_, big)) EXPECT_TRUE(std::isfinite(x));
}

TEST_F(FasttextEncoderTest, InvalidUtf8IsInvalidArgument) {
  std::vector<float> v(enc_->dim());
  Status s = enc_->Encode("dog \xE2\x28\xA1", v.data());
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("invalid UTF-8"));
}

TEST_F(FasttextEncoderTest, SimilarSentencesAreCloserThanUnrelated) {
  const auto pets_a = Enc(*enc_, "my puppy has a leash and a collar");
  const auto pets_b = Enc(*enc_, "the kitten went to the vet with the dog");
  const auto food = Enc(*enc_, "we bake bread in the oven with flour");
  const auto food_b = Enc(*enc_, "the stew and soup in a pan");
  EXPECT_GT(Cosine(pets_a, pets_b), Cosine(pets_a, food));
  EXPECT_GT(Cosine(food, food_b), Cosine(food, pets_b));
}

TEST_F(FasttextEncoderTest, LoadOfSavedBinGivesIdenticalVectors) {
  auto loaded = FasttextEncoder::Load(bin_);
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  EXPECT_EQ((*loaded)->id(), enc_->id());
  EXPECT_EQ((*loaded)->dim(), enc_->dim());
  for (const char* t : {"my dog", "", "unseenword and soup", "naïve"})
    EXPECT_EQ(Enc(**loaded, t), Enc(*enc_, t)) << t;
}

TEST(FasttextEncoderTrain, SameSeedSameBytesOtherSeedOtherBytes) {
  // Default loss (negative sampling, which also draws negatives from the
  // generator); one epoch keeps it quick.
  testing::TempDir dir;
  FasttextTrainOptions o = TinyOptions();
  o.loss = FasttextTrainOptions{}.loss;
  o.epoch = 1;
  auto a = FasttextEncoder::Train(TopicSentences(), o, dir.File("a.bin"));
  auto b = FasttextEncoder::Train(TopicSentences(), o, dir.File("b.bin"));
  o.seed = 8;
  auto c = FasttextEncoder::Train(TopicSentences(), o, dir.File("c.bin"));
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_EQ((*a)->id(), (*b)->id());  // threads = 1: deterministic
  EXPECT_NE((*a)->id(), (*c)->id());
  std::vector<float> va((*a)->dim()), vb((*b)->dim());
  ASSERT_TRUE((*a)->Encode("my dog and the soup", va.data()).ok());
  ASSERT_TRUE((*b)->Encode("my dog and the soup", vb.data()).ok());
  EXPECT_EQ(va, vb);
}

TEST_F(FasttextEncoderTest, ConcurrentEncodeMatchesSerial) {
  const std::vector<std::string> texts = {"my dog", "the soup", "unseen words here", "bake"};
  std::vector<std::vector<float>> want;
  want.reserve(texts.size());
  for (const auto& t : texts) want.push_back(Enc(*enc_, t));
  std::vector<std::thread> threads;
  threads.reserve(4);
  std::vector<int> mismatches(4, 0);
  for (int k = 0; k < 4; ++k)
    threads.emplace_back([&, k] {
      for (int rep = 0; rep < 200; ++rep)
        for (std::size_t i = 0; i < texts.size(); ++i) {
          std::vector<float> v(enc_->dim());
          if (!enc_->Encode(texts[i], v.data()).ok() || v != want[i]) ++mismatches[k];
        }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(mismatches, std::vector<int>(4, 0));
}

// ---------------------------------------------------------------- bad files

Status LoadStatus(const std::string& path) {
  auto r = FasttextEncoder::Load(path);
  return r.ok() ? Status::Ok() : r.status();
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

TEST_F(FasttextEncoderTest, MissingFileIsNotFound) {
  Status s = LoadStatus(dir_->File("nope.bin"));
  EXPECT_EQ(s.code(), StatusCode::kNotFound);
  EXPECT_THAT(s.message(), HasSubstr("nope.bin"));
}

TEST_F(FasttextEncoderTest, GarbageFileIsInvalidArgument) {
  const std::string p = dir_->File("garbage.bin");
  WriteBytes(p, "this is not a fastText model at all, just text\n");
  Status s = LoadStatus(p);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("bad magic"));
  EXPECT_THAT(s.message(), HasSubstr("garbage.bin"));
  WriteBytes(p, "");
  EXPECT_EQ(LoadStatus(p).code(), StatusCode::kInvalidArgument);
}

TEST_F(FasttextEncoderTest, TruncatedFilesAreDetectedWithoutHanging) {
  auto bytes = ReadFile(bin_);
  ASSERT_TRUE(bytes.ok());
  const std::string p = dir_->File("truncated.bin");
  // Header, arguments, dictionary, input matrix, output matrix, last byte.
  for (std::size_t cut : {std::size_t{6}, std::size_t{30}, std::size_t{120}, std::size_t{400},
                          bytes->size() / 2, bytes->size() - 1}) {
    WriteBytes(p, bytes->substr(0, cut));
    Status s = LoadStatus(p);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << cut;
    EXPECT_THAT(s.message(), HasSubstr("truncated")) << cut << ": " << s.message();
  }
  WriteBytes(p, *bytes + "x");
  EXPECT_THAT(LoadStatus(p).message(), HasSubstr("unexpected bytes"));
}

TEST_F(FasttextEncoderTest, CorruptFieldsAreRejected) {
  auto bytes = ReadFile(bin_);
  ASSERT_TRUE(bytes.ok());
  const std::string p = dir_->File("corrupt.bin");
  auto patched = [&](std::size_t offset, std::int32_t value) {
    std::string b = *bytes;
    std::memcpy(b.data() + offset, &value, sizeof(value));
    WriteBytes(p, b);
    return LoadStatus(p);
  };
  // Offsets: magic 0, version 4, args from 8 (dim 8, loss 32, model 36, bucket 40).
  EXPECT_THAT(patched(4, 99).message(), HasSubstr("unsupported file-format version 99"));
  EXPECT_THAT(patched(36, 3).message(), HasSubstr("supervised"));
  EXPECT_THAT(patched(32, 9).message(), HasSubstr("unknown loss"));
  EXPECT_THAT(patched(8, 17).message(), HasSubstr("expected"));  // matrix shape vs dim
  EXPECT_THAT(patched(40, 0).message(), HasSubstr("bucket"));
  // A NaN in the last float of the input matrix, found from the end: the
  // file ends with qout (1 byte) and the output matrix (16 + nwords*dim*4).
  const std::size_t out_bytes = 16 + enc_->vocabulary_size() * 16 * 4;
  const std::size_t last_input_float = bytes->size() - out_bytes - 1 - 4;
  std::string b = *bytes;
  const float nan = std::nanf("");
  std::memcpy(b.data() + last_input_float, &nan, sizeof(nan));
  WriteBytes(p, b);
  EXPECT_THAT(LoadStatus(p).message(), HasSubstr("non-finite"));
  // Found by tests/fuzz/fasttext_bin_fuzzer.cpp: finite but huge weights
  // loaded, then encoded to a non-finite vector.
  const float huge = 1e30f;
  std::memcpy(b.data() + last_input_float, &huge, sizeof(huge));
  WriteBytes(p, b);
  EXPECT_THAT(LoadStatus(p).message(), HasSubstr("huge (> 1e6) weight"));
}

// Found by tests/fuzz/fasttext_bin_fuzzer.cpp: a dictionary whose counts are
// not sorted (most frequent first) made libfasttext's hierarchical-softmax
// tree loop until memory ran out; counts >= 1e15 break it too.
TEST_F(FasttextEncoderTest, UnsortedOrHugeDictionaryCountsAreRejected) {
  auto bytes = ReadFile(bin_);
  ASSERT_TRUE(bytes.ok());
  // Dictionary entries start after magic, version, args (56 bytes) and the
  // dictionary header (28 bytes): word '\0', int64 count, int8 type.
  const std::size_t entry0 = 8 + 56 + 28;
  const std::size_t count0 = bytes->find('\0', entry0) + 1;
  const std::size_t count1 = bytes->find('\0', count0 + 9) + 1;
  const std::string p = dir_->File("counts.bin");
  auto patched = [&](std::size_t offset, std::int64_t value) {
    std::string b = *bytes;
    std::memcpy(b.data() + offset, &value, sizeof(value));
    WriteBytes(p, b);
    return LoadStatus(p);
  };
  EXPECT_THAT(patched(count1, 999999999999999LL).message(), HasSubstr("not sorted by count"));
  EXPECT_THAT(patched(count0, 1000000000000000LL).message(), HasSubstr("count out of range"));
}

// ---------------------------------------------------------------- training input

TEST(FasttextEncoderTrain, RejectsBadOptionsAndTexts) {
  testing::TempDir dir;
  FasttextTrainOptions o = TinyOptions();
  o.dim = 0;
  auto r = FasttextEncoder::Train(TopicSentences(), o, dir.File("m.bin"));
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(r.status().message(), HasSubstr("dim"));

  r = FasttextEncoder::Train({"", "  ...  ", ""}, TinyOptions(), dir.File("m.bin"));
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(r.status().message(), HasSubstr("no words"));

  // Every word (and the end-of-line token) seen once, min_count 2: fastText
  // throws "Empty vocabulary", which comes back as a Status.
  r = FasttextEncoder::Train({"only once"}, TinyOptions(), dir.File("m.bin"));
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(r.status().message(), HasSubstr("Empty vocabulary"));

  r = FasttextEncoder::Train({"ok text", "bad \xC0\xAF"}, TinyOptions(), dir.File("m.bin"));
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(r.status().message(), HasSubstr("training text 1"));
  EXPECT_FALSE(std::filesystem::exists(dir.File("m.bin")));
}

TEST(FasttextEncoderTrain, ReportsProgressEndingAtOne) {
  testing::TempDir dir;
  FasttextTrainOptions o = TinyOptions();
  o.bucket = 2000;
  o.epoch = 5;
  std::vector<double> seen;
  o.progress = [&seen](double f) { seen.push_back(f); };
  auto r = FasttextEncoder::Train(TopicSentences(), o, dir.File("p.bin"));
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back(), 1.0);
  std::vector<float> v((*r)->dim());
  ASSERT_TRUE((*r)->Encode("my dog", v.data()).ok());
  EXPECT_NE(v, std::vector<float>(v.size(), 0.0f));
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i], seen[i - 1]);
}

TEST(FasttextEncoderNormalize, JoinsWordTokens) {
  EXPECT_EQ(FasttextEncoder::NormalizeText("Well, I-I don't KNOW."), "well i i don't know");
  EXPECT_EQ(FasttextEncoder::NormalizeText(" \n\t "), "");
}

}  // namespace
}  // namespace screener
