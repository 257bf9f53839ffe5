// The questions a policy ranks best now, best first: what the server
// suggests (the top three) and what an outlook looks ahead over (the top
// `ahead`; AnswerModel::Outlook). One function, so that the server and the
// evaluation rank the same way.
//
// Thread-safety: as the policy's: QPolicy is safe to share; a
// QuestionPolicy's Choose() is not always (RandomPolicy), see
// question_policy.h.
#pragma once

#include <cstddef>
#include <vector>

#include "models/agent/evidence_state.h"
#include "models/agent/q_policy.h"
#include "models/agent/question_policy.h"

namespace screener {

// The allowed questions (mask[q] != 0), best first, at most `top`: by the
// agent's Q-values on the state's features when `agent` is set (its value is
// the Q-value; the first is QPolicy::Greedy's choice), else by `chooser`.
// Precondition: exactly one of agent and chooser is non-null.
std::vector<PolicyCandidate> BestAllowed(const EvidenceState& state,
                                         const std::vector<unsigned char>& mask, std::size_t top,
                                         const QPolicy* agent, QuestionPolicy* chooser);

// The questions an outlook looks ahead over for `ahead` more answers: the
// policy's `ahead` best allowed questions when it ranks them (agent or
// chooser set), else (a policy that may ask any, e.g. random) every allowed
// question.
std::vector<std::size_t> OutlookQuestions(const EvidenceState& state,
                                          const std::vector<unsigned char>& mask, int ahead,
                                          const QPolicy* agent, QuestionPolicy* chooser);

}  // namespace screener
