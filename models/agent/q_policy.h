// The question policy as plain weights: the Q-network that bundles store and
// the server runs (no libtorch), its masking rules, and a greedy episode
// through the dialogue environment. Training is models/trainer/dqn.h.
//
// Rewards are multiplied by the trainer's `reward_scale` for learning;
// QPolicy reports Q-values in reward units.
//
// Thread-safety: QPolicy is immutable and safe to share; MlpForward and the
// masking functions are pure.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "models/agent/dialogue_env.h"

namespace screener {

enum class MaskingMode { kAdditive, kMultiplicative };
std::string_view MaskingName(MaskingMode m);  // "additive" | "multiplicative"
Result<MaskingMode> ParseMasking(std::string_view name);

// Index of the largest masked Q-value. Additive: the largest q[a] with
// mask[a]; multiplicative: argmax of mask[a] * q[a], ties (e.g. every allowed
// value 0) broken towards allowed actions, then the lowest index.
// Precondition: at least one action is allowed.
std::size_t MaskedArgmax(const float* q, const unsigned char* mask, std::size_t n,
                         MaskingMode mode);
// The value at MaskedArgmax under the same rule (multiplicative: max(mask * q)).
float MaskedMax(const float* q, const unsigned char* mask, std::size_t n, MaskingMode mode);

// y = W3 relu(W2 relu(W1 x + b1) + b2) + b3 (ReLU on y when relu_out): the
// two-hidden-layer network of the Q-policy, on row-major weights (w1 h x in,
// w2 h x h, w3 out x h). `x` has `in` floats, `y` receives `out`.
void MlpForward(const float* w1, const float* b1, const float* w2, const float* b2, const float* w3,
                const float* b3, std::size_t in, std::size_t h, std::size_t out, bool relu_out,
                const float* x, float* y);

// The trained Q-network as plain weights: what bundles store and the server
// runs (no libtorch needed).
class QPolicy {
 public:
  std::size_t state_dim() const { return state_dim_; }
  std::size_t num_actions() const { return num_actions_; }
  std::size_t hidden() const { return hidden_; }
  MaskingMode masking() const { return masking_; }
  double reward_scale() const { return reward_scale_; }
  // Network output for `state` (num_actions() values, in reward units).
  void QValues(const float* state, float* q) const;
  // The greedy allowed action; `q` (optional) receives the Q-values.
  std::size_t Greedy(const float* state, const unsigned char* mask,
                     std::vector<float>* q = nullptr) const;

  std::string Serialize() const;
  static Result<QPolicy> Deserialize(std::string_view bytes);  // kCorruption

  // A policy from trained weights (row-major: w1 hidden x state_dim, w2
  // hidden x hidden, w3 actions x hidden). kInvalidArgument when the shapes
  // disagree or a value is not finite.
  struct Weights {
    std::size_t state_dim = 0, num_actions = 0, hidden = 0;
    MaskingMode masking = MaskingMode::kAdditive;
    double reward_scale = 1.0;
    std::vector<float> w1, b1, w2, b2, w3, b3;
  };
  static Result<QPolicy> FromWeights(Weights weights);

 private:
  Status Validate() const;
  std::size_t state_dim_ = 0, num_actions_ = 0, hidden_ = 0;
  MaskingMode masking_ = MaskingMode::kAdditive;
  double reward_scale_ = 1.0;
  // Row-major: w1 hidden x state_dim, w2 hidden x hidden, w3 actions x hidden.
  std::vector<float> w1_, b1_, w2_, b2_, w3_, b3_;
};

// A greedy episode of `policy` with `participant` (Reset included).
struct EpisodeTrace {
  std::vector<std::size_t> questions;  // after the greeting, in order
  std::vector<double> p_mci;           // after turn 0 (greeting), 1, 2, ...
  bool said_goodbye = false;
  double final_return = 0.0;
};
EpisodeTrace RunGreedyEpisode(DialogueEnvironment* env, const QPolicy& policy,
                              const EnvParticipant* participant);

}  // namespace screener
