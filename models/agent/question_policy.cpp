#include "models/agent/question_policy.h"

#include <algorithm>

namespace screener {
namespace {

// The best `top` of `all` by value (ties: the lower question first).
std::vector<PolicyCandidate> Best(std::vector<PolicyCandidate> all, std::size_t top) {
  std::stable_sort(all.begin(), all.end(), [](const PolicyCandidate& a, const PolicyCandidate& b) {
    return a.value > b.value;
  });
  if (all.size() > top) all.resize(top);
  return all;
}

}  // namespace

std::vector<PolicyCandidate> GreedyPolicy::Choose(const AnswerModel::Evidence& evidence,
                                                  const std::vector<unsigned char>& mask,
                                                  std::size_t top) {
  std::vector<std::size_t> allowed;
  for (std::size_t q = 0; q < mask.size() && q < model_->num_questions(); ++q)
    if (mask[q]) allowed.push_back(q);
  std::vector<double> information(allowed.size());
  model_->ExpectedInformation(evidence, allowed, information);
  std::vector<PolicyCandidate> all;
  all.reserve(allowed.size());
  for (std::size_t i = 0; i < allowed.size(); ++i) all.push_back({allowed[i], information[i]});
  return Best(std::move(all), top);
}

RankedPolicy RankedPolicy::FromModel(const AnswerModel& model) {
  std::vector<PolicyCandidate> all;
  for (std::size_t q = 0; q < model.num_questions(); ++q)
    all.push_back({q, model.ExpectedInformation({}, q)});
  return RankedPolicy(Best(std::move(all), model.num_questions()));
}

Result<RankedPolicy> RankedPolicy::FromOrder(std::vector<PolicyCandidate> order) {
  std::vector<std::size_t> seen;
  seen.reserve(order.size());
  for (const PolicyCandidate& c : order) seen.push_back(c.question);
  std::sort(seen.begin(), seen.end());
  if (std::adjacent_find(seen.begin(), seen.end()) != seen.end())
    return Status::InvalidArgument("ranked policy: a question appears twice in the order");
  return RankedPolicy(std::move(order));
}

std::vector<PolicyCandidate> RankedPolicy::Choose(const AnswerModel::Evidence&,
                                                  const std::vector<unsigned char>& mask,
                                                  std::size_t top) {
  std::vector<PolicyCandidate> out;
  for (const PolicyCandidate& c : order_) {
    if (out.size() >= top) break;
    if (c.question < mask.size() && mask[c.question]) out.push_back(c);
  }
  return out;
}

std::vector<PolicyCandidate> RandomPolicy::Choose(const AnswerModel::Evidence&,
                                                  const std::vector<unsigned char>& mask,
                                                  std::size_t top) {
  std::vector<PolicyCandidate> allowed;
  for (std::size_t q = 0; q < mask.size(); ++q)
    if (mask[q]) allowed.push_back({q, 0.0});
  // A seeded partial shuffle: the first `top` are a uniform random sample.
  for (std::size_t i = 0; i < allowed.size() && i < top; ++i) {
    const std::size_t j = i + static_cast<std::size_t>(rng_.Below(allowed.size() - i));
    std::swap(allowed[i], allowed[j]);
  }
  if (allowed.size() > top) allowed.resize(top);
  return allowed;
}

}  // namespace screener
