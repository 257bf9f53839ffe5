// QPolicy: the Q-network's forward pass in Eigen, masking, serialization.
#include "models/agent/q_policy.h"

#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "common/binary_io.h"

namespace screener {
namespace {

using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Vec = Eigen::VectorXf;

constexpr std::string_view kPolicyMagic = "SCRQNET1";

}  // namespace

void MlpForward(const float* w1, const float* b1, const float* w2, const float* b2, const float* w3,
                const float* b3, std::size_t in, std::size_t h, std::size_t out, bool relu_out,
                const float* x, float* y) {
  const auto hi = static_cast<Eigen::Index>(h), ii = static_cast<Eigen::Index>(in),
             oi = static_cast<Eigen::Index>(out);
  Eigen::Map<const RowMajor> W1(w1, hi, ii), W2(w2, hi, hi), W3(w3, oi, hi);
  Eigen::Map<const Vec> B1(b1, hi), B2(b2, hi), B3(b3, oi), X(x, ii);
  Vec a1 = (W1 * X + B1).cwiseMax(0.0f);
  Vec a2 = (W2 * a1 + B2).cwiseMax(0.0f);
  Eigen::Map<Vec> Y(y, oi);
  Y = W3 * a2 + B3;
  if (relu_out) Y = Y.cwiseMax(0.0f);
}

std::string_view MaskingName(MaskingMode m) {
  return m == MaskingMode::kAdditive ? "additive" : "multiplicative";
}

Result<MaskingMode> ParseMasking(std::string_view name) {
  if (name == "additive") return MaskingMode::kAdditive;
  if (name == "multiplicative") return MaskingMode::kMultiplicative;
  return Status::InvalidArgument("unknown masking '" + std::string(name) +
                                 "' (known: additive, multiplicative)");
}

std::size_t MaskedArgmax(const float* q, const unsigned char* mask, std::size_t n,
                         MaskingMode mode) {
  std::size_t best = n;
  float best_v = -std::numeric_limits<float>::infinity();
  bool best_allowed = false;
  for (std::size_t a = 0; a < n; ++a) {
    const bool allowed = mask[a] != 0;
    float v;
    if (mode == MaskingMode::kAdditive) {
      if (!allowed) continue;
      v = q[a];
    } else {
      v = allowed ? q[a] : 0.0f;
    }
    if (best == n || v > best_v || (v == best_v && allowed && !best_allowed)) {
      best = a;
      best_v = v;
      best_allowed = allowed;
    }
  }
  return best == n ? 0 : best;
}

float MaskedMax(const float* q, const unsigned char* mask, std::size_t n, MaskingMode mode) {
  const std::size_t a = MaskedArgmax(q, mask, n, mode);
  return mode == MaskingMode::kAdditive || mask[a] ? q[a] : 0.0f;
}

void QPolicy::QValues(const float* state, float* q) const {
  MlpForward(w1_.data(), b1_.data(), w2_.data(), b2_.data(), w3_.data(), b3_.data(), state_dim_,
             hidden_, num_actions_, masking_ == MaskingMode::kMultiplicative, state, q);
  const auto inv = static_cast<float>(1.0 / reward_scale_);
  for (std::size_t a = 0; a < num_actions_; ++a) q[a] *= inv;
}

std::size_t QPolicy::Greedy(const float* state, const unsigned char* mask,
                            std::vector<float>* q) const {
  std::vector<float> local;
  std::vector<float>& values = q ? *q : local;
  values.resize(num_actions_);
  QValues(state, values.data());
  return MaskedArgmax(values.data(), mask, num_actions_, masking_);
}

std::string QPolicy::Serialize() const {
  binary_io::Writer w(kPolicyMagic);
  w.U64(state_dim_);
  w.U64(num_actions_);
  w.U64(hidden_);
  w.U64(masking_ == MaskingMode::kAdditive ? 0 : 1);
  w.F64(reward_scale_);
  for (const auto* v : {&w1_, &b1_, &w2_, &b2_, &w3_, &b3_}) w.Array(*v);
  return w.Take();
}

Result<QPolicy> QPolicy::Deserialize(std::string_view bytes) {
  binary_io::Reader r(bytes, kPolicyMagic);
  QPolicy p;
  std::uint64_t sd = 0, na = 0, h = 0, mode = 0;
  if (!r.ok() || !r.U64(&sd) || !r.U64(&na) || !r.U64(&h) || !r.U64(&mode) ||
      !r.F64(&p.reward_scale_))
    return Status::Corruption("Q-network: truncated or not a Q-network file");
  for (auto* v : {&p.w1_, &p.b1_, &p.w2_, &p.b2_, &p.w3_, &p.b3_})
    if (!r.Array(v)) return Status::Corruption("Q-network: truncated weights");
  if (!r.at_end()) return Status::Corruption("Q-network: trailing bytes");
  if (mode > 1) return Status::Corruption("Q-network: unknown masking mode");
  p.state_dim_ = sd;
  p.num_actions_ = na;
  p.hidden_ = h;
  p.masking_ = mode == 0 ? MaskingMode::kAdditive : MaskingMode::kMultiplicative;
  SCREENER_RETURN_IF_ERROR(p.Validate());
  return p;
}

Status QPolicy::Validate() const {
  const std::size_t sd = state_dim_, na = num_actions_, h = hidden_;
  if (!(reward_scale_ > 0) || w1_.size() != h * sd || b1_.size() != h || w2_.size() != h * h ||
      b2_.size() != h || w3_.size() != na * h || b3_.size() != na || sd == 0 || na == 0 || h == 0)
    return Status::Corruption("Q-network: inconsistent shapes");
  for (const auto* v : {&w1_, &b1_, &w2_, &b2_, &w3_, &b3_})
    for (float x : *v)
      if (!std::isfinite(x)) return Status::Corruption("Q-network: non-finite weight");
  return Status::Ok();
}

Result<QPolicy> QPolicy::FromWeights(Weights w) {
  QPolicy p;
  p.state_dim_ = w.state_dim;
  p.num_actions_ = w.num_actions;
  p.hidden_ = w.hidden;
  p.masking_ = w.masking;
  p.reward_scale_ = w.reward_scale;
  p.w1_ = std::move(w.w1);
  p.b1_ = std::move(w.b1);
  p.w2_ = std::move(w.w2);
  p.b2_ = std::move(w.b2);
  p.w3_ = std::move(w.w3);
  p.b3_ = std::move(w.b3);
  Status s = p.Validate();
  if (!s.ok()) return Status::InvalidArgument(s.message());
  return p;
}

EpisodeTrace RunGreedyEpisode(DialogueEnvironment* env, const QPolicy& policy,
                              const EnvParticipant* participant) {
  EpisodeTrace trace;
  env->Reset(participant);
  std::vector<float> q;
  while (!env->done()) {
    const std::size_t a = policy.Greedy(env->state().data(), env->mask().data(), &q);
    const StepResult r = env->Step(a);
    trace.questions.push_back(a);
    trace.final_return += r.reward;
    if (r.terminal) trace.said_goodbye = a == env->goodbye();
  }
  trace.p_mci = env->p_history();
  return trace;
}

}  // namespace screener
