// The DQN question-selection agent (the method's RL-agent and Algorithm 1;
// docs/method.md, "Agent").
//
// A Q-network (state -> one value per catalogue question; two hidden ReLU
// layers) is trained on minibatches from an experience-replay buffer against
// a fixed target network that is synchronised every
// `target_sync_episodes` episodes. Actions are chosen epsilon-greedily among
// the actions the environment's mask allows. Masking is applied to the
// Q-values before the argmax, either additively (masked values -> -inf, the
// default) or multiplicatively as in the paper (a ReLU output layer and
// Q' = mask * Q). Before exploration the buffer is filled with corpus
// episodes (each training participant's real question sequences replayed
// through their simulator) and Q is pre-trained on them.
//
// Two implementations learn (DqnOptions::backend): plain C++ on OpenBLAS
// (sgemm with kernels chosen for the processor at run time; the default) and
// libtorch autograd, the reference that tests hold the first to (gradients,
// one Adam step, a short training run). Both start from the same weights
// for a seed (torch.nn.Linear's default initialisation drawn from Rng), so
// they differ only by floating-point rounding.
//
// Rewards are multiplied by `reward_scale` for learning (Q-values are then in
// those units). The trained network is exported as a QPolicy
// (models/agent/q_policy.h), which is what bundles store.
//
// Thread-safety: a trainer and an environment per thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "common/random.h"
#include "common/status.h"
#include "models/agent/dialogue_env.h"
#include "models/agent/q_policy.h"

namespace screener {

// Which implementation trains the Q-network (models/trainer/dqn_learner.h).
enum class DqnBackend {
  kBlas,   // plain C++ on OpenBLAS: about 1.6x kTorch's steps/s on the default network
  kTorch,  // libtorch autograd and FusedAdam: the reference implementation
};
std::string_view DqnBackendName(DqnBackend b);  // "blas" | "torch"
Result<DqnBackend> ParseDqnBackend(std::string_view name);

struct DqnOptions {
  int hidden = 512;             // units in each of the two hidden layers
  double gamma = 0.99;          // discount
  double learning_rate = 1e-4;  // Adam
  int batch_size = 32;
  int replay_capacity = 20000;  // transitions; the oldest are overwritten
  int target_sync_episodes = 50;
  // Linear decay from epsilon_start to epsilon_end over the first
  // epsilon_decay_fraction of the exploration episodes, then constant.
  double epsilon_start = 1.0;
  double epsilon_end = 0.05;
  double epsilon_decay_fraction = 0.5;
  int episodes_per_participant = 20;  // M
  // true: M rounds, each one episode per training participant in a fresh
  // shuffled order; false: the paper's Algorithm 1 order (participant by
  // participant, M episodes each).
  bool interleave = true;
  int pretrain_updates = 1000;      // minibatch updates on corpus episodes
  int pretrain_sync_updates = 200;  // target sync period during pre-training
  int train_every = 1;              // environment steps per minibatch update
  double reward_scale = 0.01;
  bool huber = true;  // Huber (smooth L1) loss; false: squared error
  MaskingMode masking = MaskingMode::kAdditive;
  // libtorch intra-op threads while training; 1 also asks OpenBLAS for one
  // thread (process-wide; TorchThreadsScope). 0: leave both alone.
  int num_threads = 1;
  DqnBackend backend = DqnBackend::kBlas;
};

// Validates ranges; kInvalidArgument names the first bad option.
Status ValidateDqnOptions(const DqnOptions& options);

struct Transition {
  std::vector<float> state;
  std::size_t action = 0;
  float reward = 0.0f;  // unscaled
  std::vector<float> next_state;
  std::vector<unsigned char> next_mask;
  bool terminal = false;
};

// Fixed-capacity ring buffer of transitions.
class ReplayBuffer {
 public:
  explicit ReplayBuffer(std::size_t capacity) : capacity_(capacity) {}
  void Add(Transition t);
  std::size_t size() const { return items_.size(); }
  std::size_t capacity() const { return capacity_; }
  std::uint64_t added() const { return added_; }
  const Transition& at(std::size_t i) const { return items_[i]; }
  // `n` indices drawn uniformly with replacement. Precondition: size() > 0.
  std::vector<std::size_t> Sample(std::size_t n, Rng* rng) const;

 private:
  std::size_t capacity_;
  std::vector<Transition> items_;
  std::size_t next_ = 0;
  std::uint64_t added_ = 0;
};

// One learner: online and target networks and their optimiser.
class DqnTrainer {
 public:
  // Both networks start from torch.nn.Linear's default initialisation drawn
  // with Rng(seed) (layer by layer, weight then bias), whichever the backend.
  // Errors: kInvalidArgument (options, zero sizes), kInternal (libtorch).
  static Result<std::unique_ptr<DqnTrainer>> Create(std::size_t state_dim, std::size_t num_actions,
                                                    const DqnOptions& options, std::uint64_t seed);
  ~DqnTrainer();
  DqnTrainer(const DqnTrainer&) = delete;
  DqnTrainer& operator=(const DqnTrainer&) = delete;

  // Q-values of the online network (scaled units) for one state.
  void OnlineQ(const float* state, float* q) const;
  // Q-values of the target network (scaled units).
  void TargetQ(const float* state, float* q) const;
  // Epsilon-greedy among allowed actions.
  std::size_t Act(const float* state, const unsigned char* mask, double epsilon, Rng* rng);
  // One gradient step on a minibatch from `buffer`; returns the loss.
  // kInternal when the loss is not finite. Precondition: buffer.size() > 0.
  Result<double> Update(const ReplayBuffer& buffer, Rng* rng);
  void SyncTarget();
  // Sets both networks to `weights` (the optimiser's state is kept).
  // kInvalidArgument when a shape differs from this trainer's.
  Status Load(const QPolicy::Weights& weights);
  std::uint64_t updates() const;
  // The online network's weights (scaled units; masking and reward_scale
  // from the options), and the same as a policy.
  QPolicy::Weights Weights() const;
  QPolicy Export() const;

 private:
  struct Impl;
  explicit DqnTrainer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// A training participant: how the environment sees them, and their real
// question sequences (one per conversation, after the greeting) for the
// corpus pre-training.
struct AgentParticipant {
  EnvParticipant env;
  std::vector<std::vector<std::size_t>> corpus_questions;
};

struct TrainProgress {
  int episodes_done = 0, episodes_total = 0;
  double episodes_per_second = 0.0;
  double mean_return = 0.0;  // over the last (up to) 100 episodes
  double accuracy = 0.0;     // share of those ending with a correct prediction
  double epsilon = 0.0;
};

struct AgentTrainReport {
  std::size_t pretrain_transitions = 0;
  int pretrain_updates = 0;
  int episodes = 0;
  std::uint64_t steps = 0, updates = 0, target_syncs = 0;
  double seconds = 0.0;
  double final_mean_return = 0.0, final_accuracy = 0.0;  // last 100 episodes
  double mean_loss_last = 0.0;                           // mean loss over the last 1000 updates
};

// Algorithm 1: pre-training on corpus episodes, then M episodes per training
// participant. `env` is the environment (its options give T). Errors: no
// participants, bad options, a non-finite loss.
Result<QPolicy> TrainAgent(DialogueEnvironment* env, const std::vector<AgentParticipant>& train,
                           const DqnOptions& options, std::uint64_t seed,
                           const std::function<void(const TrainProgress&)>& progress,
                           AgentTrainReport* report);

}  // namespace screener
