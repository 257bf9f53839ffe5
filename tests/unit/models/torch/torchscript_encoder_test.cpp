#include "models/torch/torchscript_encoder.h"

#include <ATen/Parallel.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <torch/script.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "common/corpus.h"
#include "common/hash.h"
#include "common/torch_plugin.h"
#include "models/text/any_encoder.h"

namespace screener {
namespace {

using ::testing::HasSubstr;

// ids: [PAD]=0 [UNK]=1 [CLS]=2 [SEP]=3 un=4 ##aff=5 ##able=6 the=7 cat=8 sat=9 .=10
const char kVocab[] = "[PAD]\n[UNK]\n[CLS]\n[SEP]\nun\n##aff\n##able\nthe\ncat\nsat\n.\n";
constexpr std::int64_t kVocabSize = 11;
constexpr std::int64_t kDim = 3;

// Masked mean of embedding rows: out[b] = mean over {l : mask[b, l] = 1} of w[ids[b, l]].
const char kMeanPoolForward[] = R"(
def forward(self, input_ids, attention_mask):
    e = torch.embedding(self.w, input_ids)
    m = attention_mask.unsqueeze(-1).to(e.dtype)
    return (e * m).sum(1) / m.sum(1).clamp(min=1.0)
)";

// w[i][j] = 10 i + j, so the mean of rows {i} is 10 * mean(i) + j.
torch::Tensor KnownWeights(std::int64_t rows = kVocabSize) {
  torch::Tensor w = torch::empty({rows, kDim});
  for (std::int64_t i = 0; i < rows; ++i) {
    for (std::int64_t j = 0; j < kDim; ++j) w[i][j] = static_cast<float>(10 * i + j);
  }
  return w;
}

class TorchscriptEncoderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("screener_torchscript_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    vocab_ = Path("vocab.txt");
    std::ofstream(vocab_, std::ios::binary) << kVocab;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  // Saves a module with parameter `w` and the given forward (empty: none).
  std::string SaveModule(const std::string& name, const std::string& forward_source,
                         torch::Tensor w = KnownWeights()) {
    torch::jit::Module m("TestEncoder");
    m.register_parameter("w", w, /*is_buffer=*/false);
    if (!forward_source.empty()) m.define(forward_source);
    const std::string path = Path(name);
    m.save(path);
    return path;
  }

  std::unique_ptr<TorchscriptEncoder> LoadOk(const std::string& module,
                                             TorchscriptOptions options = {}) {
    auto r = TorchscriptEncoder::Load(module, vocab_, options);
    EXPECT_TRUE(r.ok()) << r.status().ToString();
    return r.ok() ? std::move(r).value() : nullptr;
  }

  Status LoadError(const std::string& module, TorchscriptOptions options = {}) {
    auto r = TorchscriptEncoder::Load(module, vocab_, options);
    EXPECT_FALSE(r.ok());
    return r.status();
  }

  std::vector<float> EncodeOne(const TorchscriptEncoder& e, std::string_view text) {
    std::vector<float> v(e.dim());
    Status s = e.Encode(text, v.data());
    EXPECT_TRUE(s.ok()) << s.ToString();
    return v;
  }

  // The encoder spec a program passes to MakeAnyEncoder for `module`.
  EncoderSpec SpecOf(const std::string& module) const {
    EncoderSpec spec;
    spec.kind = "torchscript";
    spec.torchscript_module = module;
    spec.torchscript_vocab = vocab_;
    return spec;
  }

  std::filesystem::path dir_;
  std::string vocab_;
};

TEST_F(TorchscriptEncoderTest, KnownInputsGiveHandComputedOutputs) {
  auto e = LoadOk(SaveModule("mean.pt", kMeanPoolForward));
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->dim(), 3u);
  // [CLS] un ##aff ##able [SEP] = ids 2 4 5 6 3, mean 4 -> 40 41 42.
  EXPECT_THAT(EncodeOne(*e, "Unaffable"), ::testing::ElementsAre(40.0f, 41.0f, 42.0f));
  // [CLS] the cat sat . [SEP] = 2 7 8 9 10 3, mean 6.5 -> 65 66 67.
  EXPECT_THAT(EncodeOne(*e, "The cat sat."), ::testing::ElementsAre(65.0f, 66.0f, 67.0f));
  // Unknown word: [CLS] [UNK] [SEP] = 2 1 3, mean 2 -> 20 21 22.
  EXPECT_THAT(EncodeOne(*e, "zebra"), ::testing::ElementsAre(20.0f, 21.0f, 22.0f));
}

TEST_F(TorchscriptEncoderTest, EmptyTextIsClsSepOutput) {
  auto e = LoadOk(SaveModule("mean.pt", kMeanPoolForward));
  ASSERT_NE(e, nullptr);
  // [CLS] [SEP] = 2 3, mean 2.5 -> 25 26 27.
  EXPECT_THAT(EncodeOne(*e, ""), ::testing::ElementsAre(25.0f, 26.0f, 27.0f));
  EXPECT_THAT(EncodeOne(*e, " \t\x01 "), ::testing::ElementsAre(25.0f, 26.0f, 27.0f));
}

TEST_F(TorchscriptEncoderTest, TruncatesToMaxLen) {
  TorchscriptOptions options;
  options.max_len = 4;
  auto e = LoadOk(SaveModule("mean.pt", kMeanPoolForward), options);
  ASSERT_NE(e, nullptr);
  // [CLS] un ##aff [SEP] = 2 4 5 3, mean 3.5 -> 35 36 37.
  EXPECT_THAT(EncodeOne(*e, "unaffable the cat"), ::testing::ElementsAre(35.0f, 36.0f, 37.0f));
}

TEST_F(TorchscriptEncoderTest, BatchEqualsOneByOne) {
  TorchscriptOptions options;
  options.batch_size = 2;  // several batches, the last one partial
  auto e = LoadOk(SaveModule("mean.pt", kMeanPoolForward), options);
  ASSERT_NE(e, nullptr);
  const std::vector<std::string_view> texts = {"the cat", "", "unaffable the cat sat.", "cat",
                                               "zebra sat"};
  std::vector<float> batch;
  ASSERT_TRUE(e->EncodeBatch(texts, &batch).ok());
  ASSERT_EQ(batch.size(), texts.size() * e->dim());
  for (std::size_t i = 0; i < texts.size(); ++i) {
    const std::vector<float> one = EncodeOne(*e, texts[i]);
    for (std::size_t j = 0; j < e->dim(); ++j) {
      EXPECT_FLOAT_EQ(batch[i * e->dim() + j], one[j]) << "text " << i << " dim " << j;
    }
  }
  std::vector<float> none;
  ASSERT_TRUE(e->EncodeBatch({}, &none).ok());
  EXPECT_TRUE(none.empty());
}

TEST_F(TorchscriptEncoderTest, PadToMaxLenGivesSameVectors) {
  TorchscriptOptions options;
  options.pad_to_max_len = true;
  options.max_len = 16;
  auto padded = LoadOk(SaveModule("mean.pt", kMeanPoolForward), options);
  ASSERT_NE(padded, nullptr);
  EXPECT_THAT(EncodeOne(*padded, "Unaffable"), ::testing::ElementsAre(40.0f, 41.0f, 42.0f));
}

TEST_F(TorchscriptEncoderTest, InvalidUtf8IsInvalidArgument) {
  auto e = LoadOk(SaveModule("mean.pt", kMeanPoolForward));
  ASSERT_NE(e, nullptr);
  std::vector<float> v(e->dim());
  EXPECT_EQ(e->Encode("ab\xFF", v.data()).code(), StatusCode::kInvalidArgument);
  std::vector<float> batch;
  Status s = e->EncodeBatch({"the", "ab\xFF"}, &batch);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("text 1"));
}

TEST_F(TorchscriptEncoderTest, IdNamesModuleVocabAndLength) {
  const std::string module = SaveModule("mean.pt", kMeanPoolForward);
  auto e = LoadOk(module);
  ASSERT_NE(e, nullptr);
  const std::string expected = "torchscript/v1/" + Sha256Hex(*ReadFile(module)).substr(0, 12) +
                               "/" + Sha256Hex(kVocab).substr(0, 12) + "/len=128";
  EXPECT_EQ(e->id(), expected);
  EXPECT_TRUE(
      std::regex_match(e->id(), std::regex("torchscript/v1/[0-9a-f]{12}/[0-9a-f]{12}/len=128")));
  // Same file: same id.
  EXPECT_EQ(LoadOk(module)->id(), e->id());
  // Different weights: different module hash.
  auto other = LoadOk(SaveModule("other.pt", kMeanPoolForward, KnownWeights() + 1));
  ASSERT_NE(other, nullptr);
  EXPECT_NE(other->id(), e->id());
  // ... and the same vocab hash and length.
  const std::size_t vocab_part = std::string("torchscript/v1/").size() + 12;
  EXPECT_EQ(other->id().substr(vocab_part), e->id().substr(vocab_part));
  // Different max_len or casing: different id.
  TorchscriptOptions options;
  options.max_len = 64;
  EXPECT_EQ(LoadOk(module, options)->id(), expected.substr(0, expected.size() - 3) + "64");
  options = {};
  options.do_lower_case = false;
  EXPECT_EQ(LoadOk(module, options)->id(), expected + "/cased");
}

TEST_F(TorchscriptEncoderTest, ConcurrentEncodeMatchesSequential) {
  for (const bool serialize : {true, false}) {
    TorchscriptOptions options;
    options.serialize_forward = serialize;
    auto e = LoadOk(SaveModule("mean.pt", kMeanPoolForward), options);
    ASSERT_NE(e, nullptr);
    const std::vector<float> expected = EncodeOne(*e, "the cat sat");
    std::vector<std::thread> threads;
    std::vector<int> mismatches(4, 0);
    for (int t = 0; t < 4; ++t) {
      threads.emplace_back([&, t] {
        std::vector<float> v(e->dim());
        for (int k = 0; k < 50; ++k) {
          if (!e->Encode("the cat sat", v.data()).ok() || v != expected) ++mismatches[t];
        }
      });
    }
    for (std::thread& th : threads) th.join();
    EXPECT_EQ(mismatches, std::vector<int>(4, 0)) << "serialize_forward " << serialize;
  }
}

TEST_F(TorchscriptEncoderTest, NumThreadsOptionSetsLibtorchThreads) {
  const int before = at::get_num_threads();
  TorchscriptOptions options;
  options.num_threads = 1;
  ASSERT_NE(LoadOk(SaveModule("mean.pt", kMeanPoolForward), options), nullptr);
  EXPECT_EQ(at::get_num_threads(), 1);
  at::set_num_threads(before);
}

// ---- Load errors -------------------------------------------------------------

TEST_F(TorchscriptEncoderTest, MissingModuleFileIsNotFound) {
  const std::string path = Path("absent.pt");
  Status s = LoadError(path);
  EXPECT_EQ(s.code(), StatusCode::kNotFound);
  EXPECT_THAT(s.message(), HasSubstr(path));
}

TEST_F(TorchscriptEncoderTest, MissingVocabFileIsNotFound) {
  const std::string vocab = Path("absent.txt");
  auto r = TorchscriptEncoder::Load(SaveModule("mean.pt", kMeanPoolForward), vocab, {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_THAT(r.status().message(), HasSubstr(vocab));
}

TEST_F(TorchscriptEncoderTest, BadVocabNamesVocabFile) {
  std::ofstream(vocab_, std::ios::binary) << "[PAD]\n[UNK]\n[CLS]\n";
  Status s = LoadError(SaveModule("mean.pt", kMeanPoolForward));
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr(vocab_ + ": missing required special token(s) [SEP]"));
}

TEST_F(TorchscriptEncoderTest, NotATorchscriptFile) {
  const std::string path = Path("garbage.pt");
  std::ofstream(path, std::ios::binary) << "this is not a zip archive";
  Status s = LoadError(path);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr(path + ": not a loadable TorchScript module"));
}

TEST_F(TorchscriptEncoderTest, ModuleWithoutForward) {
  const std::string path = SaveModule("noforward.pt", "");
  Status s = LoadError(path);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr(path + ": TorchScript module has no forward method"));
}

TEST_F(TorchscriptEncoderTest, ForwardWithWrongArity) {
  const std::string one = SaveModule("one.pt", R"(
def forward(self, input_ids):
    return torch.embedding(self.w, input_ids).mean(1)
)");
  Status s = LoadError(one);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr(one + ": forward takes 1 input(s)"));
  EXPECT_THAT(s.message(), HasSubstr("expected forward(self, input_ids: Tensor, attention_mask"));

  const std::string three = SaveModule("three.pt", R"(
def forward(self, input_ids, attention_mask, token_type_ids):
    return torch.embedding(self.w, input_ids).mean(1)
)");
  EXPECT_THAT(LoadError(three).message(), HasSubstr(three + ": forward takes 3 input(s)"));
}

TEST_F(TorchscriptEncoderTest, ExtraParametersWithDefaultsAreAccepted) {
  auto e = LoadOk(SaveModule("defaults.pt", R"(
def forward(self, input_ids, attention_mask, scale: float = 2.0):
    e = torch.embedding(self.w, input_ids)
    m = attention_mask.unsqueeze(-1).to(e.dtype)
    return scale * (e * m).sum(1) / m.sum(1)
)"));
  ASSERT_NE(e, nullptr);
  EXPECT_THAT(EncodeOne(*e, ""), ::testing::ElementsAre(50.0f, 52.0f, 54.0f));
}

TEST_F(TorchscriptEncoderTest, ForwardWithNonTensorParameter) {
  const std::string path = SaveModule("int.pt", R"(
def forward(self, input_ids, attention_mask: int):
    return torch.embedding(self.w, input_ids).mean(1)
)");
  EXPECT_THAT(LoadError(path).message(),
              HasSubstr(path + ": forward parameter 'attention_mask' has type int"));
}

TEST_F(TorchscriptEncoderTest, OutputOneDimensional) {
  const std::string path = SaveModule("flat.pt", R"(
def forward(self, input_ids, attention_mask):
    return torch.embedding(self.w, input_ids).sum(1).sum(1)
)");
  Status s = LoadError(path);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr(path + ": load probe (1 row"));
  EXPECT_THAT(
      s.message(),
      HasSubstr(
          "forward returned Float tensor of shape [1] for a batch of 1 x 2 ids; expected 2-D"));
}

TEST_F(TorchscriptEncoderTest, OutputWithWrongRowCount) {
  const std::string path = SaveModule("rows.pt", R"(
def forward(self, input_ids, attention_mask):
    return torch.zeros(3, 4)
)");
  Status s = LoadError(path);
  EXPECT_THAT(s.message(), HasSubstr(path + ": load probe (1 row"));
  EXPECT_THAT(s.message(), HasSubstr("shape [3, 4] for a batch of 1 x 2 ids; expected 1 rows"));
}

TEST_F(TorchscriptEncoderTest, ModuleIgnoringBatchFailsSecondProbe) {
  const std::string path = SaveModule("first.pt", R"(
def forward(self, input_ids, attention_mask):
    return self.w[0:1]
)");
  Status s = LoadError(path);
  EXPECT_THAT(s.message(), HasSubstr(path + ": load probe (2 row(s)"));
  EXPECT_THAT(s.message(), HasSubstr("shape [1, 3] for a batch of 2 x 128 ids; expected 2 rows"));
  EXPECT_THAT(s.message(), HasSubstr("needs batch_size 1"));
  // With batch_size 1 the probes have one row, so it loads.
  TorchscriptOptions options;
  options.batch_size = 1;
  EXPECT_NE(LoadOk(path, options), nullptr);
}

TEST_F(TorchscriptEncoderTest, NonFloatOutput) {
  const std::string path = SaveModule("long.pt", R"(
def forward(self, input_ids, attention_mask):
    return input_ids
)");
  Status s = LoadError(path);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr(path + ": load probe"));
  EXPECT_THAT(s.message(), HasSubstr("forward returned Long tensor"));
  EXPECT_THAT(s.message(), HasSubstr("expected a floating-point tensor"));
}

TEST_F(TorchscriptEncoderTest, DoubleOutputIsConverted) {
  auto e = LoadOk(SaveModule("double.pt", R"(
def forward(self, input_ids, attention_mask):
    return torch.embedding(self.w, input_ids).mean(1).double()
)"));
  ASSERT_NE(e, nullptr);
  EXPECT_THAT(EncodeOne(*e, ""), ::testing::ElementsAre(25.0f, 26.0f, 27.0f));
}

TEST_F(TorchscriptEncoderTest, NonFiniteOutput) {
  const std::string path = SaveModule("nan.pt", R"(
def forward(self, input_ids, attention_mask):
    return torch.full([input_ids.size(0), 4], float('nan'))
)");
  Status s = LoadError(path);
  EXPECT_THAT(s.message(), HasSubstr(path + ": load probe"));
  EXPECT_THAT(s.message(), HasSubstr("value [0, 0] is "));
  EXPECT_THAT(s.message(), HasSubstr("nan (expected finite values)"));
}

TEST_F(TorchscriptEncoderTest, TupleOutput) {
  const std::string path = SaveModule("tuple.pt", R"(
def forward(self, input_ids, attention_mask):
    e = torch.embedding(self.w, input_ids)
    return (e, e.mean(1))
)");
  Status s = LoadError(path);
  EXPECT_THAT(s.message(), HasSubstr(path + ": load probe"));
  EXPECT_THAT(s.message(), HasSubstr("forward returned Tuple"));
  EXPECT_THAT(s.message(), HasSubstr("wrapper whose forward returns only the pooled embedding"));
}

TEST_F(TorchscriptEncoderTest, ForwardThatThrows) {
  const std::string path = SaveModule("raise.pt", R"(
def forward(self, input_ids, attention_mask):
    assert input_ids.size(1) == 0, "boom from forward"
    return torch.embedding(self.w, input_ids).mean(1)
)");
  Status s = LoadError(path);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr(path + ": load probe (1 row"));
  EXPECT_THAT(s.message(), HasSubstr("forward failed"));
  EXPECT_THAT(s.message(), HasSubstr("boom from forward"));
}

TEST_F(TorchscriptEncoderTest, VocabLargerThanEmbeddingTable) {
  // 5 rows cover [CLS]=2 and [SEP]=3 but not the highest vocab id 10.
  const std::string path = SaveModule("small.pt", kMeanPoolForward, KnownWeights(5));
  Status s = LoadError(path);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(),
              HasSubstr(path + ": load probe (2 row(s), the last of max_len 128 ids, highest "
                               "vocab id 10)"));
  EXPECT_THAT(s.message(), HasSubstr("does the vocab belong to this model?"));
  EXPECT_THAT(s.message(), HasSubstr("forward failed"));
}

TEST_F(TorchscriptEncoderTest, MaxLenBeyondModelLimitFailsAtLoad) {
  const std::string path = SaveModule("short.pt", R"(
def forward(self, input_ids, attention_mask):
    assert input_ids.size(1) <= 64, "sequence longer than 64"
    return torch.embedding(self.w, input_ids).mean(1)
)");
  Status s = LoadError(path);
  EXPECT_THAT(s.message(), HasSubstr(path + ": load probe (2 row(s), the last of max_len 128"));
  EXPECT_THAT(s.message(), HasSubstr("sequence longer than 64"));
  EXPECT_THAT(s.message(), HasSubstr("is max_len within the model's limit?"));
  TorchscriptOptions options;
  options.batch_size = 1;
  s = LoadError(path, options);
  EXPECT_THAT(s.message(), HasSubstr(path + ": load probe (1 row(s), the last of max_len 128"));
  EXPECT_THAT(s.message(), ::testing::Not(HasSubstr("needs batch_size 1")));
  options.max_len = 64;
  EXPECT_NE(LoadOk(path, options), nullptr);
}

TEST_F(TorchscriptEncoderTest, RuntimeFailureIsInternal) {
  // Fails only on the id of "cat" (8), which the probes do not use.
  auto e = LoadOk(SaveModule("late.pt", R"(
def forward(self, input_ids, attention_mask):
    assert int((input_ids == 8).sum()) == 0, "no cats"
    return torch.embedding(self.w, input_ids).mean(1)
)"));
  ASSERT_NE(e, nullptr);
  std::vector<float> v(e->dim());
  EXPECT_TRUE(e->Encode("the dog sat", v.data()).ok());
  Status s = e->Encode("the cat sat", v.data());
  EXPECT_EQ(s.code(), StatusCode::kInternal);
  EXPECT_THAT(s.message(), HasSubstr("late.pt: forward failed on a batch of 1 x 5 ids"));
  EXPECT_THAT(s.message(), HasSubstr("no cats"));
  std::vector<float> batch;
  EXPECT_EQ(e->EncodeBatch({"the", "the cat"}, &batch).code(), StatusCode::kInternal);
}

TEST_F(TorchscriptEncoderTest, BadOptions) {
  const std::string module = SaveModule("mean.pt", kMeanPoolForward);
  TorchscriptOptions options;
  options.max_len = 1;
  EXPECT_THAT(LoadError(module, options).message(), HasSubstr("max_len must be at least 2"));
  options = {};
  options.batch_size = 0;
  EXPECT_THAT(LoadError(module, options).message(), HasSubstr("batch_size"));
  options = {};
  options.num_threads = -1;
  EXPECT_THAT(LoadError(module, options).message(), HasSubstr("num_threads"));
}

// The way programs reach the encoder: MakeAnyEncoder opens the libtorch
// plugin (built beside this test) and loads the module there; the vectors
// are those of the class loaded here directly.
TEST_F(TorchscriptEncoderTest, MakeAnyEncoderLoadsThroughThePlugin) {
  const std::string module = SaveModule("mean.pt", kMeanPoolForward);
  auto via_plugin = MakeAnyEncoder(SpecOf(module), {}, 1);
  ASSERT_TRUE(via_plugin.ok()) << via_plugin.status().ToString();
  EXPECT_TRUE(TorchPluginLoaded());
  auto direct = LoadOk(module);
  ASSERT_NE(direct, nullptr);
  EXPECT_EQ((*via_plugin)->id(), direct->id());
  std::vector<float> v((*via_plugin)->dim());
  ASSERT_TRUE((*via_plugin)->Encode("the cat sat.", v.data()).ok());
  EXPECT_EQ(v, EncodeOne(*direct, "the cat sat."));
}

TEST_F(TorchscriptEncoderTest, MakeAnyEncoderNamesAModuleThatIsNotTorchscript) {
  const std::string module = Path("not.pt");
  std::ofstream(module, std::ios::binary) << "not a module";
  auto r = MakeAnyEncoder(SpecOf(module), {}, 1);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(r.status().message(), HasSubstr(module));
}

}  // namespace
}  // namespace screener
