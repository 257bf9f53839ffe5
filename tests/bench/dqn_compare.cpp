// The DQN training step of the agent, with each DqnTrainer backend, against
// the same step in PyTorch (tests/bench/dqn_pytorch.py, run by scripts/bench
// on the same file in the same run).
//
//   dqn_compare FILE [STEPS] [BACKEND] [WARMUP] [SHAPE]
// writes FILE with seeded transitions of SHAPE, then runs WARMUP untimed
// (default 50) and STEPS timed training steps (default 2000) with BACKEND
// (blas, torch, or both, the default, one after the other) and prints
// steps/s for each. SHAPE is the network and its options:
//   served (the default): the agent bundles serve (models/trainer/
//     evidence_agent.h): state 218 = 2 x 107 + 4, 128-128 hidden, 107
//     actions, gamma 0.95, Adam 5e-4, rewards unscaled;
//   paper: the method's agent (evaluate --tables): state 655 = 2 x 70 + 512
//     + 3, 512-512 hidden, gamma 0.99, Adam 1e-4, rewards x 0.01.
// Instructions per step: two callgrind runs that differ only in STEPS
// (scripts/bench-dqn --instructions). A step is what TrainAgent does per
// environment step: a greedy masked action for one state, then one
// minibatch update (batch 32, Huber loss, additive masking, gamma 0.99, Adam
// of SHAPE) against the target network, synchronised every 500 steps.
//
// File layout (little-endian): int32 count, state_dim, actions, hidden;
// float32 gamma, learning rate, reward scale; then per transition: float32 state[state_dim],
// float32 next_state[state_dim], uint8 next_mask[actions], int32 action, float32 reward, uint8
// terminal.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "common/random.h"
#include "models/trainer/dqn.h"

namespace screener {
namespace {

constexpr int kCount = 5000, kActions = 107;

struct Shape {
  int state = 218, hidden = 128;
  float gamma = 0.95f, learning_rate = 5e-4f, reward_scale = 1.0f;
};

bool ShapeNamed(const std::string& name, Shape* s) {
  if (name == "served") return true;
  if (name != "paper") return false;
  *s = {655, 512, 0.99f, 1e-4f, 0.01f};
  return true;
}

Transition RandomTransition(const Shape& shape, Rng* rng) {
  Transition t;
  t.state.resize(static_cast<std::size_t>(shape.state));
  t.next_state.resize(static_cast<std::size_t>(shape.state));
  for (auto& v : t.state) v = static_cast<float>(rng->Normal());
  for (auto& v : t.next_state) v = static_cast<float>(rng->Normal());
  t.next_mask.resize(kActions);
  for (auto& m : t.next_mask) m = rng->Uniform() < 0.9 ? 1 : 0;
  t.next_mask[92] = 1;  // goodbye is never masked
  t.action = rng->Below(kActions);
  t.terminal = rng->Uniform() < 0.06;
  if (shape.hidden == 512)  // the method's +1000 / -500 / -10
    t.reward = t.terminal ? (rng->Uniform() < 0.7 ? 1000.0f : -500.0f) : -10.0f;
  else  // the served agent's log-score rewards are of order 1
    t.reward = static_cast<float>(0.5 * rng->Normal());
  return t;
}

void WriteTransition(const Transition& t, std::ofstream* out) {
  const auto bytes = static_cast<std::streamsize>(t.state.size() * 4);
  out->write(reinterpret_cast<const char*>(t.state.data()), bytes);
  out->write(reinterpret_cast<const char*>(t.next_state.data()), bytes);
  out->write(reinterpret_cast<const char*>(t.next_mask.data()), kActions);
  const std::int32_t a = static_cast<std::int32_t>(t.action);
  out->write(reinterpret_cast<const char*>(&a), 4);
  out->write(reinterpret_cast<const char*>(&t.reward), 4);
  const unsigned char term = t.terminal ? 1 : 0;
  out->write(reinterpret_cast<const char*>(&term), 1);
}

// The transitions, also written to `path` for the PyTorch side.
ReplayBuffer MakeTransitions(const char* path, const Shape& shape, Rng* rng) {
  ReplayBuffer buffer(kCount);
  std::ofstream out(path, std::ios::binary);
  const std::int32_t header[4] = {kCount, shape.state, kActions, shape.hidden};
  out.write(reinterpret_cast<const char*>(header), sizeof header);
  const float options[3] = {shape.gamma, shape.learning_rate, shape.reward_scale};
  out.write(reinterpret_cast<const char*>(options), sizeof options);
  for (int i = 0; i < kCount; ++i) {
    Transition t = RandomTransition(shape, rng);
    WriteTransition(t, &out);
    buffer.Add(std::move(t));
  }
  return buffer;
}

// Steps/s of `steps` training steps (after `warmup` not timed) with `backend`.
int TimeSteps(const ReplayBuffer& buffer, const Shape& shape, DqnBackend backend, int steps,
              int warmup) {
  DqnOptions o;
  o.backend = backend;
  o.hidden = shape.hidden;
  o.gamma = shape.gamma;
  o.learning_rate = shape.learning_rate;
  o.reward_scale = shape.reward_scale;
  auto trainer = DqnTrainer::Create(static_cast<std::size_t>(shape.state), kActions, o, 1);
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
    std::fprintf(stderr,
                 "usage: dqn_compare FILE [STEPS] [blas|torch|both] [WARMUP] [served|paper]\n");
    return 2;
  }
  const int steps = argc > 2 ? std::atoi(argv[2]) : 2000;
  const std::string which = argc > 3 ? argv[3] : "both";
  const int warmup = argc > 4 ? std::atoi(argv[4]) : 50;
  Shape shape;
  if (which != "blas" && which != "torch" && which != "both") {
    std::fprintf(stderr, "dqn_compare: backend must be blas, torch or both\n");
    return 2;
  }
  if (!ShapeNamed(argc > 5 ? argv[5] : "served", &shape)) {
    std::fprintf(stderr, "dqn_compare: shape must be served or paper\n");
    return 2;
  }
  Rng rng(20190804);
  const ReplayBuffer buffer = MakeTransitions(argv[1], shape, &rng);
  int rc = 0;
  if (which != "torch") rc |= TimeSteps(buffer, shape, DqnBackend::kBlas, steps, warmup);
  if (which != "blas") rc |= TimeSteps(buffer, shape, DqnBackend::kTorch, steps, warmup);
  return rc;
}
