// Next-question compute of a screening session (issue 16's "next-question
// compute <= 30 us for the served policy, greedy included"): one turn's
// Preview (the answer model's score and the state update), Commit, and
// Next (the policy's choice among the allowed questions, masks included),
// on a loaded bundle with each policy forced, answers taken from the
// bundle's population simulator so that no text is encoded.
//
//   screening_bench [--benchmark_...]   bundle: $SCREENER_BENCH_BUNDLE, else
//                                       tests/fuzz/bundle (quick profile)
// scripts/bench runs it on data/bundle (the default profile's bundle).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

#include "common/catalogue.h"
#include "models/runtime/bundle.h"
#include "models/runtime/screening.h"

namespace screener {
namespace {

struct Loaded {
  QuestionCatalogue catalogue;
  std::unique_ptr<Bundle> bundle;
};

const Loaded& Fixture() {
  static const Loaded* loaded = [] {
    auto* l = new Loaded;
    auto cat = QuestionCatalogue::Load(DefaultCataloguePath());
    if (!cat.ok()) std::abort();
    l->catalogue = std::move(cat).value();
    const char* env = std::getenv("SCREENER_BENCH_BUNDLE");
    const std::string dir = env ? env : SCREENER_SOURCE_DIR "/tests/fuzz/bundle";
    auto b = LoadBundle(dir, l->catalogue);
    if (!b.ok()) {
      std::fprintf(stderr, "screening_bench: %s\n", b.status().ToString().c_str());
      std::abort();
    }
    l->bundle = std::move(b).value();
    return l;
  }();
  return *loaded;
}

// One whole session per iteration (its start not timed); items are turns.
void NextQuestionTurn(benchmark::State& state, const char* policy) {
  const Loaded& f = Fixture();
  Bundle& bundle = *f.bundle;
  bundle.served_policy = policy;
  ScreeningOptions so;
  so.max_turns = bundle.environment.max_turns;
  std::vector<float> answer(bundle.encoder->dim());
  std::int64_t turns = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto session = ScreeningSession::Start(bundle, f.catalogue, so);
    if (!session.ok()) std::abort();
    state.ResumeTiming();
    NextQuestion n = session->Next();
    while (!n.done) {
      bundle.simulator->Predict(static_cast<std::size_t>(turns % 7), n.question, answer.data());
      auto preview = session->Preview(n.question, answer);
      if (!preview.ok() || !session->Commit(std::move(preview).value()).ok()) std::abort();
      n = session->Next();
      ++turns;
    }
  }
  state.SetItemsProcessed(turns);  // items_per_second: turns per second
}
BENCHMARK_CAPTURE(NextQuestionTurn, dqn, "dqn")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(NextQuestionTurn, greedy, "greedy")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(NextQuestionTurn, ranked, "ranked")->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace screener

BENCHMARK_MAIN();
