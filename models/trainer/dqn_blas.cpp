// The DQN learner in plain C++ on OpenBLAS (models/learn/blas_mlp.h): per
// update, the target network's forward on the next states, the TD targets
// with masking, the online forward, the loss and its gradient in one pass,
// the backward pass and one Adam pass; no allocation after construction.
#include <algorithm>
#include <cmath>

#include "models/learn/blas_mlp.h"
#include "models/trainer/dqn_learner.h"

namespace screener {
namespace {

std::vector<std::size_t> Sizes(std::size_t state_dim, std::size_t num_actions,
                               const DqnOptions& options) {
  const auto h = static_cast<std::size_t>(options.hidden);
  return {state_dim, h, h, num_actions};
}

// The loss of one TD error d: Huber (smooth L1, beta 1) or squared; and its
// derivative.
std::pair<double, float> Loss(float d, bool huber) {
  if (!huber) return {static_cast<double>(d) * d, 2.0f * d};
  const float a = std::fabs(d);
  if (a < 1.0f) return {0.5 * d * d, d};
  return {a - 0.5, d > 0 ? 1.0f : -1.0f};
}

class BlasDqnLearner : public DqnLearner {
 public:
  BlasDqnLearner(std::size_t state_dim, std::size_t num_actions, const DqnOptions& options)
      : options_(options),
        online_(Sizes(state_dim, num_actions, options),
                options.masking == MaskingMode::kMultiplicative,
                static_cast<std::size_t>(options.batch_size)),
        target_(Sizes(state_dim, num_actions, options),
                options.masking == MaskingMode::kMultiplicative,
                static_cast<std::size_t>(options.batch_size)),
        adam_(online_.params().size(), options.learning_rate),
        targets_(static_cast<std::size_t>(options.batch_size)),
        dq_(static_cast<std::size_t>(options.batch_size)) {}

  void Load(const QPolicy::Weights& w) override {
    float* p = online_.params().data();
    for (const std::vector<float>* a : {&w.w1, &w.b1, &w.w2, &w.b2, &w.w3, &w.b3})
      p = std::copy(a->begin(), a->end(), p);
    SyncTarget();
  }
  void Save(QPolicy::Weights* w) const override {
    std::vector<float>* weights[] = {&w->w1, &w->w2, &w->w3};
    std::vector<float>* biases[] = {&w->b1, &w->b2, &w->b3};
    for (std::size_t l = 0; l < 3; ++l) {
      weights[l]->assign(online_.weight(l).begin(), online_.weight(l).end());
      biases[l]->assign(online_.bias(l).begin(), online_.bias(l).end());
    }
  }
  void OnlineQ(const float* state, float* q) override { online_.Predict(state, q); }
  void TargetQ(const float* state, float* q) override { target_.Predict(state, q); }
  void SyncTarget() override {
    std::copy(online_.params().begin(), online_.params().end(), target_.params().begin());
  }
  double Update(const DqnBatch& b) override;

 private:
  void ComputeTargets(const DqnBatch& b);
  double LossAndGradient(const DqnBatch& b, const float* q);

  DqnOptions options_;
  BlasMlp online_, target_;
  BlasAdam adam_;
  std::vector<float> targets_;  // batch_size
  std::vector<float> dq_;       // batch_size: dL/dQ at each row's action
};

// targets_[k] = r + gamma * masked max of the target network on s' (r alone
// when terminal), in float as the libtorch learner computes it.
void BlasDqnLearner::ComputeTargets(const DqnBatch& b) {
  const float* q2 = target_.Forward(b.next_state.data(), b.rows);
  const std::size_t na = b.num_actions;
  const auto gamma = static_cast<float>(options_.gamma);
  for (std::size_t k = 0; k < b.rows; ++k) {
    const float best =
        b.terminal[k] ? 0.0f : MaskedMax(q2 + k * na, &b.next_mask[k * na], na, options_.masking);
    targets_[k] = b.reward[k] + gamma * best;
  }
}

// The mean loss over the batch; dq_[k] receives its derivative with respect
// to the online network's output at row k's action (the others' are zero).
double BlasDqnLearner::LossAndGradient(const DqnBatch& b, const float* q) {
  const std::size_t na = b.num_actions;
  const float inv_rows = 1.0f / static_cast<float>(b.rows);
  double sum = 0.0;
  for (std::size_t k = 0; k < b.rows; ++k) {
    const std::size_t at = k * na + static_cast<std::size_t>(b.action[k]);
    const auto [loss, grad] = Loss(q[at] - targets_[k], options_.huber);
    sum += loss;
    dq_[k] = grad * inv_rows;
  }
  return sum / static_cast<double>(b.rows);
}

double BlasDqnLearner::Update(const DqnBatch& b) {
  ComputeTargets(b);
  const float* q = online_.Forward(b.state.data(), b.rows);
  const double loss = LossAndGradient(b, q);
  if (!std::isfinite(loss)) return loss;
  online_.BackwardSelected(b.action.data(), dq_.data());
  adam_.Step(&online_);
  return loss;
}

}  // namespace

std::unique_ptr<DqnLearner> MakeBlasDqnLearner(std::size_t state_dim, std::size_t num_actions,
                                               const DqnOptions& options) {
  return std::make_unique<BlasDqnLearner>(state_dim, num_actions, options);
}

}  // namespace screener
