// Lexical encoder throughput on realistic interview answers (~25 words).
//
// Target (issue "lexical encoder"): >= 50,000 responses/s on one core.
// Run: env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE taskset -c 0
//        build/bin/lexical_encoder_bench
// items_per_second is responses per second.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "models/text/lexical_encoder.h"
#include "models/text/word_tokens.h"

namespace screener {
namespace {

const LexicalEncoder& Encoder() {
  static const std::unique_ptr<LexicalEncoder> enc = [] {
    auto r = LexicalEncoder::Load(LexicalEncoder::DefaultCategoriesPath());
    if (!r.ok()) std::abort();
    return std::move(r).value();
  }();
  return *enc;
}

// Participant answers of the kind the interviews produce: fillers, repeats,
// contractions, a few wildcard and -ed matches, ~25 tokens each.
const std::vector<std::string>& Answers() {
  // Each answer spans two literals.
  // NOLINTBEGIN(bugprone-suspicious-missing-comma)
  static const std::vector<std::string> answers = {
      "well i went to the, uh, the store with my daughter on tuesday and we got some things "
      "for the garden you know, nothing special",
      "oh yes i remember that, we used to go fishing up at the lake every summer when the kids "
      "were little, those were good times",
      "um i don't really know, i think i watched a little tv and then i took a nap in the "
      "afternoon, it was a quiet day really",
      "my husband passed away in 2015 so now i live by myself but my son comes over on sundays "
      "to help me with the yard",
      "i like to read mysteries and do crossword puzzles, i mean it keeps the brain working, "
      "that's what the doctor said, and i believe her",
      "we had a big family dinner for thanksgiving, there were maybe twenty people, my sister "
      "cooked the turkey and we all ate too much",
      "i worked as a nurse at the hospital for thirty years until i retired, i really loved "
      "that job and the people there",
      "uh let me think, the the picture shows a boy on a stool reaching for the cookie jar and "
      "his mother is washing dishes",
  };
  // NOLINTEND(bugprone-suspicious-missing-comma)
  return answers;
}

void BM_LexicalEncode(benchmark::State& state) {
  const auto& enc = Encoder();
  const auto& answers = Answers();
  std::vector<float> out(enc.dim());
  std::size_t i = 0;
  for (auto _ : state) {
    const std::string& a = answers[i++ % answers.size()];
    if (!enc.Encode(a, out.data()).ok()) {
      state.SkipWithError("encode failed");
      break;
    }
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  std::size_t tokens = 0;
  for (const auto& a : answers) tokens += TokenizeWords(a).size();
  state.counters["tokens_per_answer"] =
      static_cast<double>(tokens) / static_cast<double>(answers.size());
}
BENCHMARK(BM_LexicalEncode);

void BM_LexicalEncodeBatch(benchmark::State& state) {
  const auto& enc = Encoder();
  std::vector<std::string_view> texts;
  for (int rep = 0; rep < 128; ++rep)
    for (const auto& a : Answers()) texts.emplace_back(a);
  std::vector<float> out;
  for (auto _ : state) {
    if (!enc.EncodeBatch(texts, &out).ok()) {
      state.SkipWithError("encode failed");
      break;
    }
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * texts.size()));
}
BENCHMARK(BM_LexicalEncodeBatch);

// A 100 KB response: the long-input path (allocation of scratch, hashing).
void BM_LexicalEncodeLarge(benchmark::State& state) {
  const auto& enc = Encoder();
  std::string big;
  for (std::size_t i = 0; big.size() < std::size_t{100} * 1024; ++i)
    big += Answers()[i % Answers().size()] + " " + std::to_string(i) + ". ";
  std::vector<float> out(enc.dim());
  for (auto _ : state) {
    if (!enc.Encode(big, out.data()).ok()) {
      state.SkipWithError("encode failed");
      break;
    }
    benchmark::DoNotOptimize(out.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * big.size()));
}
BENCHMARK(BM_LexicalEncodeLarge)->Unit(benchmark::kMillisecond);

void BM_LexicalLoad(benchmark::State& state) {
  const std::string path = LexicalEncoder::DefaultCategoriesPath();
  for (auto _ : state) {
    auto r = LexicalEncoder::Load(path);
    if (!r.ok()) {
      state.SkipWithError(r.status().ToString().c_str());
      break;
    }
    benchmark::DoNotOptimize(r->get());
  }
}
BENCHMARK(BM_LexicalLoad)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace screener

BENCHMARK_MAIN();
