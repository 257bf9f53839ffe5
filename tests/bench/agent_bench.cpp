// Agent benchmarks: one DQN minibatch update and one Q-network forward at the
// default sizes (state 655 = 2 x 70 + 512 + 3, hidden 512, 107 actions), and
// the training of one user simulator on a participant-sized set of turns.
// Run through scripts/bench (pinned to one core).
#include <benchmark/benchmark.h>

#include "common/random.h"
#include "models/agent/user_simulator.h"
#include "models/trainer/dqn.h"
#include "models/trainer/user_simulator_trainer.h"

namespace screener {
namespace {

constexpr std::size_t kState = 655, kActions = 107, kResponse = 70;

ReplayBuffer FilledBuffer(std::size_t n) {
  ReplayBuffer b(n);
  Rng rng(1);
  for (std::size_t i = 0; i < n; ++i) {
    Transition t;
    t.state.resize(kState);
    t.next_state.resize(kState);
    for (auto& v : t.state) v = static_cast<float>(rng.Normal());
    for (auto& v : t.next_state) v = static_cast<float>(rng.Normal());
    t.next_mask.assign(kActions, 1);
    t.action = rng.Below(kActions);
    t.reward = -10.0f;
    t.terminal = rng.Uniform() < 0.05;
    b.Add(std::move(t));
  }
  return b;
}

void BM_DqnUpdate(benchmark::State& state) {
  DqnOptions o;
  o.masking = state.range(0) ? MaskingMode::kMultiplicative : MaskingMode::kAdditive;
  auto trainer = DqnTrainer::Create(kState, kActions, o, 1);
  const ReplayBuffer buffer = FilledBuffer(2000);
  Rng rng(2);
  for (auto _ : state) benchmark::DoNotOptimize((*trainer)->Update(buffer, &rng));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DqnUpdate)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_QPolicyForward(benchmark::State& state) {
  auto trainer = DqnTrainer::Create(kState, kActions, DqnOptions{}, 1);
  const QPolicy policy = (*trainer)->Export();
  std::vector<float> s(kState, 0.1f), q(kActions);
  std::vector<unsigned char> mask(kActions, 1);
  for (auto _ : state) benchmark::DoNotOptimize(policy.Greedy(s.data(), mask.data(), &q));
}
BENCHMARK(BM_QPolicyForward)->Unit(benchmark::kMicrosecond);

void BM_SimulatorTrain(benchmark::State& state) {
  // A participant of the default cohort answers about 120 turns.
  Rng rng(3);
  std::vector<std::size_t> qs(120);
  std::vector<float> ys(120 * kResponse);
  for (auto& q : qs) q = rng.Below(kActions);
  for (auto& y : ys) y = static_cast<float>(rng.Normal());
  UserSimulatorOptions o;
  o.patience = 1000;  // run every epoch: a fixed amount of work
  o.max_epochs = static_cast<int>(state.range(0));
  for (auto _ : state)
    benchmark::DoNotOptimize(TrainUserSimulator(qs, ys, kActions, kResponse, o, 4));
}
BENCHMARK(BM_SimulatorTrain)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace screener

BENCHMARK_MAIN();
