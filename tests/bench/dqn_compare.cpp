// The DQN training step of the agent, with each DqnTrainer backend, against
// the same step in PyTorch (tests/bench/dqn_pytorch.py, run by scripts/bench
// on the same file in the same run).
//
//   dqn_compare FILE [STEPS] [BACKEND] [WARMUP]
// writes FILE with seeded transitions of the default shape (state 655 =
// 2 x 70 + 512 + 3, 107 actions), then runs WARMUP untimed (default 50) and
// STEPS timed training steps (default 2000) with BACKEND (blas, torch, or
// both, the default, one after the other) and prints steps/s for each.
// Instructions per step: two callgrind runs that differ only in STEPS
// (scripts/bench-dqn --instructions). A step is what TrainAgent does per
// environment step: a greedy masked action for one state, then one
// minibatch update (batch 32, Huber loss, additive masking, gamma 0.99, Adam
// 1e-4) against the target network, synchronised every 500 steps.
//
// File layout (little-endian): int32 count, state_dim, actions; then per
// transition: float32 state[state_dim], float32 next_state[state_dim],
// uint8 next_mask[actions], int32 action, float32 reward, uint8 terminal.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "common/random.h"
#include "models/trainer/dqn.h"

namespace screener {
namespace {

constexpr int kCount = 5000, kState = 655, kActions = 107;
constexpr std::streamsize kStateBytes = std::streamsize{kState} * 4;

Transition RandomTransition(Rng* rng) {
  Transition t;
  t.state.resize(kState);
  t.next_state.resize(kState);
  for (auto& v : t.state) v = static_cast<float>(rng->Normal());
  for (auto& v : t.next_state) v = static_cast<float>(rng->Normal());
  t.next_mask.resize(kActions);
  for (auto& m : t.next_mask) m = rng->Uniform() < 0.9 ? 1 : 0;
  t.next_mask[92] = 1;  // goodbye is never masked
  t.action = rng->Below(kActions);
  t.terminal = rng->Uniform() < 0.06;
  t.reward = t.terminal ? (rng->Uniform() < 0.7 ? 1000.0f : -500.0f) : -10.0f;
  return t;
}

void WriteTransition(const Transition& t, std::ofstream* out) {
  out->write(reinterpret_cast<const char*>(t.state.data()), kStateBytes);
  out->write(reinterpret_cast<const char*>(t.next_state.data()), kStateBytes);
  out->write(reinterpret_cast<const char*>(t.next_mask.data()), kActions);
  const std::int32_t a = static_cast<std::int32_t>(t.action);
  out->write(reinterpret_cast<const char*>(&a), 4);
  out->write(reinterpret_cast<const char*>(&t.reward), 4);
  const unsigned char term = t.terminal ? 1 : 0;
  out->write(reinterpret_cast<const char*>(&term), 1);
}

// The transitions, also written to `path` for the PyTorch side.
ReplayBuffer MakeTransitions(const char* path, Rng* rng) {
  ReplayBuffer buffer(kCount);
  std::ofstream out(path, std::ios::binary);
  const std::int32_t header[3] = {kCount, kState, kActions};
  out.write(reinterpret_cast<const char*>(header), sizeof header);
  for (int i = 0; i < kCount; ++i) {
    Transition t = RandomTransition(rng);
    WriteTransition(t, &out);
    buffer.Add(std::move(t));
  }
  return buffer;
}

// Steps/s of `steps` training steps (after `warmup` not timed) with `backend`.
int TimeSteps(const ReplayBuffer& buffer, DqnBackend backend, int steps, int warmup) {
  DqnOptions o;
  o.backend = backend;
  auto trainer = DqnTrainer::Create(kState, kActions, o, 1);
  if (!trainer.ok()) {
    std::fprintf(stderr, "%s\n", trainer.status().ToString().c_str());
    return 1;
  }
  Rng rng(2);
  auto step = [&](int i) {
    const Transition& t = buffer.at(static_cast<std::size_t>(i % kCount));
    (*trainer)->Act(t.state.data(), t.next_mask.data(), 0.0, &rng);
    auto loss = (*trainer)->Update(buffer, &rng);
    if (!loss.ok()) std::abort();
    if ((i + 1) % 500 == 0) (*trainer)->SyncTarget();
  };
  for (int i = 0; i < warmup; ++i) step(i);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) step(i);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const char* what = backend == DqnBackend::kBlas ? "C++ blas (OpenBLAS sgemm, fused passes)"
                                                  : "C++ torch (libtorch autograd, fused Adam)";
  std::printf("%s: %d steps in %.2f s = %.1f steps/s\n", what, steps, secs, steps / secs);
  return 0;
}

}  // namespace
}  // namespace screener

int main(int argc, char** argv) {
  using namespace screener;
  if (argc < 2) {
    std::fprintf(stderr, "usage: dqn_compare FILE [STEPS] [blas|torch|both] [WARMUP]\n");
    return 2;
  }
  const int steps = argc > 2 ? std::atoi(argv[2]) : 2000;
  const std::string which = argc > 3 ? argv[3] : "both";
  const int warmup = argc > 4 ? std::atoi(argv[4]) : 50;
  if (which != "blas" && which != "torch" && which != "both") {
    std::fprintf(stderr, "dqn_compare: backend must be blas, torch or both\n");
    return 2;
  }
  Rng rng(20190804);
  const ReplayBuffer buffer = MakeTransitions(argv[1], &rng);
  int rc = 0;
  if (which != "torch") rc |= TimeSteps(buffer, DqnBackend::kBlas, steps, warmup);
  if (which != "blas") rc |= TimeSteps(buffer, DqnBackend::kTorch, steps, warmup);
  return rc;
}
