#include "models/agent/policy_ranking.h"

#include <algorithm>

namespace screener {
namespace {

std::vector<PolicyCandidate> ByQValue(const EvidenceState& state,
                                      const std::vector<unsigned char>& mask, std::size_t top,
                                      const QPolicy& agent) {
  std::vector<float> q;
  const std::size_t first = agent.Greedy(state.Features().data(), mask.data(), &q);
  std::vector<std::size_t> rest;
  for (std::size_t a = 0; a < q.size(); ++a)
    if (mask[a] && a != first) rest.push_back(a);
  std::stable_sort(rest.begin(), rest.end(),
                   [&](std::size_t a, std::size_t b) { return q[a] > q[b]; });
  std::vector<PolicyCandidate> best;
  if (top == 0 || !mask[first]) return best;
  best.push_back({first, q[first]});
  for (std::size_t i = 0; i < rest.size() && best.size() < top; ++i)
    best.push_back({rest[i], q[rest[i]]});
  return best;
}

}  // namespace

std::vector<PolicyCandidate> BestAllowed(const EvidenceState& state,
                                         const std::vector<unsigned char>& mask, std::size_t top,
                                         const QPolicy* agent, QuestionPolicy* chooser) {
  if (agent != nullptr) return ByQValue(state, mask, top, *agent);
  return chooser->Choose(state.evidence(), mask, top);
}

std::vector<std::size_t> OutlookQuestions(const EvidenceState& state,
                                          const std::vector<unsigned char>& mask, int ahead,
                                          const QPolicy* agent, QuestionPolicy* chooser) {
  std::vector<std::size_t> questions;
  if (ahead <= 0) return questions;
  if (agent == nullptr && chooser == nullptr) {
    for (std::size_t q = 0; q < mask.size(); ++q)
      if (mask[q]) questions.push_back(q);
    return questions;
  }
  for (const PolicyCandidate& c :
       BestAllowed(state, mask, static_cast<std::size_t>(ahead), agent, chooser))
    questions.push_back(c.question);
  return questions;
}

}  // namespace screener
