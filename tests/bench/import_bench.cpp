// Import and synth throughput on a 10,000-participant synthetic cohort.
// Run through scripts/bench (one core, figures in docs/benchmarks.md).
//
// Targets (issue "Foundation"): import >= 200,000 turns/s on one core;
// synth of 10,000 participants < 30 s.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "common/catalogue.h"
#include "common/corpus.h"
#include "common/importer.h"
#include "models/cohort/synthetic_cohort.h"

namespace screener {
namespace {

int Participants() {
  const char* env = std::getenv("SCREENER_BENCH_PARTICIPANTS");
  return env ? std::atoi(env) : 10000;
}

const QuestionCatalogue& Catalogue() {
  static const QuestionCatalogue cat = [] {
    auto c = QuestionCatalogue::Load(DefaultCataloguePath());
    if (!c.ok()) std::abort();
    return std::move(c).value();
  }();
  return cat;
}

const std::string& WorkDir() {
  static const std::string dir = [] {
    std::string tmpl = (std::filesystem::temp_directory_path() / "screener-bench-XXXXXX").string();
    return std::string(mkdtemp(tmpl.data()));
  }();
  return dir;
}

void BM_Synth(benchmark::State& state) {
  SynthOptions o;
  o.participants = Participants();
  std::int64_t turns = 0;
  for (auto _ : state) {
    auto s = WriteSyntheticCohort(Catalogue(), o, WorkDir() + "/raw");
    if (!s.ok())
      state.SkipWithError(s.status().ToString().c_str());
    else
      turns = s->question_turns;
  }
  state.counters["participants"] = o.participants;
  state.counters["turns"] = static_cast<double>(turns);
}
BENCHMARK(BM_Synth)->Iterations(1)->Unit(benchmark::kSecond);

void RunImport(benchmark::State& state, std::size_t cache_capacity) {
  if (!std::filesystem::exists(WorkDir() + "/raw/transcripts.jsonl")) {
    SynthOptions o;
    o.participants = Participants();
    if (!WriteSyntheticCohort(Catalogue(), o, WorkDir() + "/raw").ok()) std::abort();
  }
  ImportOptions io;
  io.inputs = {WorkDir() + "/raw/transcripts.jsonl"};
  io.labels_path = WorkDir() + "/raw/labels.csv";
  io.mapper.cache_capacity = cache_capacity;
  std::int64_t turns = 0, lines = 0;
  for (auto _ : state) {
    auto r = ImportCorpus(Catalogue(), io, WorkDir() + "/corpus");
    if (!r.ok()) {
      state.SkipWithError(r.status().ToString().c_str());
      break;
    }
    turns = r->turns;
    lines = r->lines_read;
  }
  // Per-import counts; the rates divide by the CPU time of one import.
  state.counters["turns_per_s"] =
      benchmark::Counter(static_cast<double>(turns), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["lines_per_s"] =
      benchmark::Counter(static_cast<double>(lines), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["turns"] = static_cast<double>(turns);
}

void BM_ImportCached(benchmark::State& state) {
  RunImport(state, QuestionMapperOptions{}.cache_capacity);
}
void BM_ImportUncached(benchmark::State& state) { RunImport(state, 0); }
BENCHMARK(BM_ImportCached)->Iterations(3)->Unit(benchmark::kSecond);
BENCHMARK(BM_ImportUncached)->Iterations(1)->Unit(benchmark::kSecond);

void BM_MapUtterance(benchmark::State& state) {
  QuestionMapperOptions o;
  o.cache_capacity = 0;
  QuestionMapper m(Catalogue(), o);
  std::vector<std::string> texts;
  for (const auto& q : Catalogue().questions())
    for (const auto& p : q.paraphrases) texts.push_back("so, um, " + p);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(m.Map(texts[i++ % texts.size()]));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_MapUtterance);

void BM_ParseTranscriptLine(benchmark::State& state) {
  const std::string line =
      R"({"participant":"S0001","conversation":"S0001-C1","turn":12,"speaker":"participant","text":"well i went to the, uh, the store with my daughter on tuesday and we got some things"})";
  for (auto _ : state) benchmark::DoNotOptimize(ParseTranscriptLine(line));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_ParseTranscriptLine);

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
