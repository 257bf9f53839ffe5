// Throughput of the torchscript encoder on 25-word interview-style responses.
//
//   BM_WordpieceEncode      tokenizer alone ([CLS] ... [SEP] ids)
//   BM_TinyEncode           Encode() per text, test-style module (V x 3 masked mean)
//   BM_TinyEncodeBatch/B    EncodeBatch of 256 texts, batch_size B
//   BM_MlpEncode            Encode() per text, mid-size module:
//                           embedding 30000 x 256 + masked mean + 2 linear (256 -> 256,
//                           tanh, 256 -> 256)
//   BM_MlpEncodeBatch/B     EncodeBatch of 256 texts, batch_size B
//
// items_per_second = texts per second. Modules and vocab are generated at
// start-up into a temporary directory (nothing is downloaded).
#include <benchmark/benchmark.h>
#include <torch/script.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <system_error>
#include <vector>

#include "models/text/wordpiece.h"
#include "models/torch/torchscript_encoder.h"

namespace screener {
namespace {

constexpr int kVocabSize = 30000;
constexpr int kWordsPerResponse = 25;
constexpr int kNumResponses = 256;
constexpr int kTinyDim = 3;
constexpr int kMlpDim = 256;
constexpr unsigned kSeed = 42;

const char* const kWords[] = {
    "i",      "remember",  "we",        "went",
    "to",     "the",       "lake",      "every",
    "summer", "with",      "my",        "father",
    "and",    "mother",    "it",        "was",
    "a",      "long",      "drive",     "but",
    "worth",  "trip",      "sometimes", "forget",
    "names",  "of",        "people",    "lately",
    "doctor", "said",      "not",       "worry",
    "garden", "morning",   "walk",      "dog",
    "church", "sunday",    "friends",   "cards",
    "read",   "newspaper", "news",      "grandchildren",
    "visit",  "weekend",   "cook",      "dinner",
    "oh",     "well",      "you",       "know",
    "think",  "so",        "yes",       "no",
    "that",   "is",        "in",        "on",
    "at",     "when",      "they",      "were",
};
// Not in the vocab as whole words: split into pieces, some into [UNK].
const char* const kRareWords[] = {"remembering", "walked", "Gardening", "café", "zyxq"};

// Generated files live here; removed when the program exits.
struct TempDirectory {
  std::filesystem::path path = std::filesystem::temp_directory_path() /
                               ("screener_torchscript_bench_" + std::to_string(::getpid()));
  TempDirectory() { std::filesystem::create_directories(path); }
  ~TempDirectory() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

std::string TempDir() {
  static const TempDirectory dir;
  return dir.path.string();
}

std::string VocabPath() {
  static const std::string path = [] {
    const std::string p = TempDir() + "/vocab.txt";
    std::ofstream out(p, std::ios::binary);
    std::vector<std::string> tokens = {"[PAD]", "[UNK]", "[CLS]", "[SEP]", "[MASK]", ".",
                                       ",",     "?",     "'",     "##ing", "##ed",   "##s",
                                       "gard",  "##en",  "caf",   "##e"};
    tokens.insert(tokens.end(), std::begin(kWords), std::end(kWords));
    for (int n = static_cast<int>(tokens.size()); n < kVocabSize; ++n) {
      tokens.push_back("tok" + std::to_string(n));
    }
    for (const std::string& t : tokens) out << t << "\n";
    return p;
  }();
  return path;
}

std::vector<std::string> Responses() {
  std::mt19937 rng(kSeed);
  std::uniform_int_distribution<std::size_t> word(0, std::size(kWords) - 1);
  std::uniform_int_distribution<std::size_t> rare(0, std::size(kRareWords) - 1);
  std::uniform_int_distribution<int> percent(0, 99);
  std::vector<std::string> out;
  for (int r = 0; r < kNumResponses; ++r) {
    std::string text;
    for (int w = 0; w < kWordsPerResponse; ++w) {
      if (w > 0) text += percent(rng) < 10 ? ", " : " ";
      text += percent(rng) < 8 ? kRareWords[rare(rng)] : kWords[word(rng)];
    }
    out.push_back(text + ".");
  }
  return out;
}

const std::vector<std::string>& Texts() {
  static const std::vector<std::string> texts = Responses();
  return texts;
}

std::vector<std::string_view> TextViews() {
  return std::vector<std::string_view>(Texts().begin(), Texts().end());
}

std::string SaveModule(const std::string& name) {
  torch::manual_seed(kSeed);
  torch::jit::Module m(name);
  if (name == "tiny") {
    m.register_parameter("w", torch::randn({kVocabSize, kTinyDim}), false);
    m.define(R"(
def forward(self, input_ids, attention_mask):
    e = torch.embedding(self.w, input_ids)
    m = attention_mask.unsqueeze(-1).to(e.dtype)
    return (e * m).sum(1) / m.sum(1).clamp(min=1.0)
)");
  } else {
    m.register_parameter("emb", torch::randn({kVocabSize, kMlpDim}) * 0.1, false);
    m.register_parameter("w1", torch::randn({kMlpDim, kMlpDim}) * 0.06, false);
    m.register_parameter("b1", torch::zeros({kMlpDim}), false);
    m.register_parameter("w2", torch::randn({kMlpDim, kMlpDim}) * 0.06, false);
    m.register_parameter("b2", torch::zeros({kMlpDim}), false);
    m.define(R"(
def forward(self, input_ids, attention_mask):
    e = torch.embedding(self.emb, input_ids)
    m = attention_mask.unsqueeze(-1).to(e.dtype)
    pooled = (e * m).sum(1) / m.sum(1).clamp(min=1.0)
    h = torch.tanh(torch.matmul(pooled, self.w1) + self.b1)
    return torch.matmul(h, self.w2) + self.b2
)");
  }
  const std::string path = TempDir() + "/" + name + ".pt";
  m.save(path);
  return path;
}

std::unique_ptr<TorchscriptEncoder> LoadEncoder(const std::string& name, std::size_t batch_size) {
  TorchscriptOptions options;
  options.batch_size = batch_size;
  static const std::string tiny = SaveModule("tiny");
  static const std::string mlp = SaveModule("mlp");
  auto r = TorchscriptEncoder::Load(name == "tiny" ? tiny : mlp, VocabPath(), options);
  if (!r.ok()) {
    std::fprintf(stderr, "load failed: %s\n", r.status().ToString().c_str());
    std::abort();
  }
  return std::move(r).value();
}

void BM_WordpieceEncode(benchmark::State& state) {
  auto tokenizer = WordpieceTokenizer::Load(VocabPath());
  if (!tokenizer.ok()) {
    state.SkipWithError(tokenizer.status().ToString().c_str());
    return;
  }
  WordpieceEncoding encoding;
  std::size_t pieces = 0;
  for (auto _ : state) {
    for (const std::string& text : Texts()) {
      if (!tokenizer->Encode(text, 128, &encoding).ok()) state.SkipWithError("encode failed");
      pieces += encoding.input_ids.size();
    }
  }
  state.SetItemsProcessed(state.iterations() * kNumResponses);
  state.counters["ids_per_text"] =
      static_cast<double>(pieces) / static_cast<double>(state.iterations() * kNumResponses);
}
BENCHMARK(BM_WordpieceEncode);

void EncodeEach(benchmark::State& state, const std::string& name) {
  const auto encoder = LoadEncoder(name, 1);
  std::vector<float> v(encoder->dim());
  for (auto _ : state) {
    for (const std::string& text : Texts()) {
      if (!encoder->Encode(text, v.data()).ok()) state.SkipWithError("encode failed");
    }
    benchmark::DoNotOptimize(v.data());
  }
  state.SetItemsProcessed(state.iterations() * kNumResponses);
}

void EncodeBatches(benchmark::State& state, const std::string& name) {
  const auto encoder = LoadEncoder(name, static_cast<std::size_t>(state.range(0)));
  const std::vector<std::string_view> texts = TextViews();
  std::vector<float> out;
  for (auto _ : state) {
    if (!encoder->EncodeBatch(texts, &out).ok()) state.SkipWithError("encode failed");
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * kNumResponses);
}

void BM_TinyEncode(benchmark::State& state) { EncodeEach(state, "tiny"); }
void BM_TinyEncodeBatch(benchmark::State& state) { EncodeBatches(state, "tiny"); }
void BM_MlpEncode(benchmark::State& state) { EncodeEach(state, "mlp"); }
void BM_MlpEncodeBatch(benchmark::State& state) { EncodeBatches(state, "mlp"); }
BENCHMARK(BM_TinyEncode)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TinyEncodeBatch)->Arg(8)->Arg(32)->Arg(128)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MlpEncode)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MlpEncodeBatch)->Arg(8)->Arg(32)->Arg(128)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace screener

BENCHMARK_MAIN();
