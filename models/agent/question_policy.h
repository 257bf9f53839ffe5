// Question policies that need no per-person model: they choose the next
// question from the answers so far (the answer model's evidence) and the
// questions still allowed, so they run the same way in training-side
// selection, in evaluation and at the server (docs/method.md, "Policies").
//
//   random  a uniformly random allowed question (seeded);
//   ranked  the allowed question highest in a fixed order (the training
//           side's univariate yield: the answer model's expected information
//           before any answer);
//   greedy  the allowed question with the largest expected information given
//           the answers so far (active feature acquisition's standard
//           baseline).
//
// Thread-safety: policies are immutable; Choose() is const and safe to call
// concurrently, except RandomPolicy, whose generator is per instance.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "common/random.h"
#include "common/status.h"
#include "models/agent/answer_model.h"

namespace screener {

// A candidate question with the policy's value for it (expected information
// in nats for greedy and ranked, 0 for random).
struct PolicyCandidate {
  std::size_t question = 0;
  double value = 0.0;
};

class QuestionPolicy {
 public:
  virtual ~QuestionPolicy() = default;
  virtual std::string_view name() const = 0;
  // The allowed questions (mask[q] != 0), best first, at most `top` of them
  // (the first is the choice). Empty when no question is allowed.
  virtual std::vector<PolicyCandidate> Choose(const AnswerModel::Evidence& evidence,
                                              const std::vector<unsigned char>& mask,
                                              std::size_t top) = 0;
};

class GreedyPolicy : public QuestionPolicy {
 public:
  // `model` must outlive the policy.
  explicit GreedyPolicy(const AnswerModel* model) : model_(model) {}
  std::string_view name() const override { return "greedy"; }
  std::vector<PolicyCandidate> Choose(const AnswerModel::Evidence& evidence,
                                      const std::vector<unsigned char>& mask,
                                      std::size_t top) override;

 private:
  const AnswerModel* model_;
};

class RankedPolicy : public QuestionPolicy {
 public:
  // The order of `model`'s expected information before any answer.
  static RankedPolicy FromModel(const AnswerModel& model);
  // An explicit order (best first) with its values; kInvalidArgument when
  // the sizes differ or a question repeats.
  static Result<RankedPolicy> FromOrder(std::vector<PolicyCandidate> order);
  std::string_view name() const override { return "ranked"; }
  const std::vector<PolicyCandidate>& order() const { return order_; }
  std::vector<PolicyCandidate> Choose(const AnswerModel::Evidence& evidence,
                                      const std::vector<unsigned char>& mask,
                                      std::size_t top) override;

 private:
  explicit RankedPolicy(std::vector<PolicyCandidate> order) : order_(std::move(order)) {}
  std::vector<PolicyCandidate> order_;
};

class RandomPolicy : public QuestionPolicy {
 public:
  explicit RandomPolicy(std::uint64_t seed) : rng_(seed) {}
  std::string_view name() const override { return "random"; }
  std::vector<PolicyCandidate> Choose(const AnswerModel::Evidence& evidence,
                                      const std::vector<unsigned char>& mask,
                                      std::size_t top) override;

 private:
  Rng rng_;
};

}  // namespace screener
