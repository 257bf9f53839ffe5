// Encoding throughput (responses/s) of the counts and fasttext encoders on
// 25-word responses, and of EncodingCache hits. Run through scripts/bench (one
// core). The fastText model is trained at start-up on a generated corpus
// with the default options (dim 100, 100,000 buckets) except 3 epochs, so
// encoding cost matches a real model of that size.
#include <benchmark/benchmark.h>
#include <stdlib.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "models/text/counts_encoder.h"
#include "models/text/encoding_cache.h"
#include "models/text/fasttext_encoder.h"

namespace screener {
namespace {

constexpr int kWordsPerResponse = 25;
constexpr int kResponses = 4096;

const std::string& WorkDir() {
  static const std::string dir = [] {
    std::string tmpl =
        (std::filesystem::temp_directory_path() / "screener-enc-bench-XXXXXX").string();
    return std::string(mkdtemp(tmpl.data()));
  }();
  return dir;
}

// Responses of kWordsPerResponse words from a 3,000-word Zipf-like lexicon of
// made-up words, with punctuation, from a fixed generator.
const std::vector<std::string>& Responses() {
  static const std::vector<std::string> texts = [] {
    std::vector<std::string> lexicon;
    const char* syll[] = {"ka", "lo", "mi", "ter", "san", "dor", "vel", "pi", "ru", "ne"};
    for (int i = 0; lexicon.size() < 3000; ++i) {
      std::string w;
      for (int k = i; k > 0 || w.empty(); k /= 10) w += syll[k % 10];
      lexicon.push_back(w);
    }
    std::uint64_t x = 42;
    auto next = [&x] {
      x ^= x << 13;
      x ^= x >> 7;
      x ^= x << 17;
      return x;
    };
    std::vector<std::string> out;
    for (int r = 0; r < kResponses; ++r) {
      std::string s;
      for (int w = 0; w < kWordsPerResponse; ++w) {
        // Zipf-ish: square of a uniform picks frequent words more often.
        const double u = static_cast<double>(next() % 1000000) / 1e6;
        if (w) s += (w % 9 == 0) ? ", " : " ";
        s += lexicon[static_cast<std::size_t>(u * u * lexicon.size())];
      }
      out.push_back(s + ".");
    }
    return out;
  }();
  return texts;
}

const CountsEncoder& Counts() {
  static const auto enc = [] {
    auto r = CountsEncoder::Fit(Responses());
    if (!r.ok()) std::abort();
    return std::move(r).value();
  }();
  return *enc;
}

const FasttextEncoder& Fasttext() {
  static const auto enc = [] {
    FasttextTrainOptions o;
    o.epoch = 3;
    auto r = FasttextEncoder::Train(Responses(), o, WorkDir() + "/bench.bin");
    if (!r.ok()) std::abort();
    return std::move(r).value();
  }();
  return *enc;
}

void RunEncode(benchmark::State& state, const Encoder& enc) {
  const auto& texts = Responses();
  std::vector<float> v(enc.dim());
  std::size_t i = 0;
  for (auto _ : state) {
    if (!enc.Encode(texts[i++ % texts.size()], v.data()).ok()) state.SkipWithError("encode");
    benchmark::DoNotOptimize(v.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["dim"] = static_cast<double>(enc.dim());
}

void BM_CountsEncode(benchmark::State& state) { RunEncode(state, Counts()); }
BENCHMARK(BM_CountsEncode);

void BM_FasttextEncode(benchmark::State& state) { RunEncode(state, Fasttext()); }
BENCHMARK(BM_FasttextEncode);

// EncodeAll over kResponses texts that are all cached (hashing + copy).
void RunCacheHits(benchmark::State& state, const Encoder& enc, const char* sub) {
  auto cache = EncodingCache::Open(WorkDir() + "/" + sub, enc);
  if (!cache.ok()) {
    state.SkipWithError(cache.status().ToString().c_str());
    return;
  }
  std::vector<float> out;
  if (!cache->EncodeAll(Responses(), &out).ok()) std::abort();  // warm
  for (auto _ : state) {
    if (!cache->EncodeAll(Responses(), &out).ok()) state.SkipWithError("encode");
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * kResponses);
}

void BM_CacheHitsCounts(benchmark::State& state) { RunCacheHits(state, Counts(), "counts"); }
BENCHMARK(BM_CacheHitsCounts)->Unit(benchmark::kMillisecond);

void BM_CacheHitsFasttext(benchmark::State& state) { RunCacheHits(state, Fasttext(), "fasttext"); }
BENCHMARK(BM_CacheHitsFasttext)->Unit(benchmark::kMillisecond);

// Open() of a cache holding kResponses fastText vectors (read + verify).
void BM_CacheOpenFasttext(benchmark::State& state) {
  const std::string dir = WorkDir() + "/fasttext";
  {
    auto c = EncodingCache::Open(dir, Fasttext());
    std::vector<float> out;
    if (!c.ok() || !c->EncodeAll(Responses(), &out).ok() || !c->Flush().ok()) std::abort();
  }
  for (auto _ : state) {
    auto c = EncodingCache::Open(dir, Fasttext());
    if (!c.ok()) state.SkipWithError("open");
    benchmark::DoNotOptimize(c->size());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * kResponses);
}
BENCHMARK(BM_CacheOpenFasttext)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace screener

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::error_code ec;
  std::filesystem::remove_all(screener::WorkDir(), ec);
  return 0;
}
