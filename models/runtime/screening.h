// One screening conversation driven by a loaded bundle: the state machine the
// server runs per session and `screener replay` re-runs offline.
//
// Turn numbering (the API's): turn 1 is the greeting (the environment's turn
// 0, which does not count towards the budget); turns 2, 3, ... are the
// agent's questions, at most max_turns of them. The session is done after
// the answer to goodbye or to the max_turns-th agent question.
//
// Live sessions encode each typed answer with the bundle's encoder and
// scaler. Simulated sessions answer with a bundle participant's simulator.
//
// The next question is the bundle's served policy's (manifest "policy":
// dqn, greedy or ranked) on the serving-time state (models/agent/
// evidence_state.h): the answers so far, the questions that gave them and
// the answer model, exactly as the evaluation computes it. Goodbye is never
// suggested: when to stop is the stop rule's advice, and the session ends at
// max_turns questions or when no question is left.
//
// The prediction: P(MCI) is the bundle's answer model's calibrated
// ProbabilityMci over every answered turn, greeting included (the live
// answer's scaled vector, or the simulator's output); `answers` is how many
// answers it rests on; `early_stop` is the bundle's stop rule,
// stop_rule.ShouldStop(p_mci, answers).
//
// Next() is const and has no observable side effects: asking twice gives the
// same question (the answer is computed once per state and cached).
//
// A turn is one decision: Preview() validates the answer and computes the
// state after it without changing the session; Commit() makes that state the
// session's. The server previews, writes the turn to the store, and commits
// only once the write is durable, so memory never runs ahead of the store.
//
// Thread-safety: one session per caller at a time (the server serialises
// requests per session); the bundle is shared read-only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/catalogue.h"
#include "common/status.h"
#include "models/agent/evidence_state.h"
#include "models/agent/question_policy.h"
#include "models/runtime/bundle.h"

namespace screener {

struct ScreeningOptions {
  int max_turns = 35;  // agent questions after the greeting (1..bundle T)
  // Index into bundle.participants for a simulated session; -1 for live.
  int simulator = -1;
  // (Format 1's early_stop_turns, a streak of confident turns, is gone: the
  // early-stop advice is the bundle's stop rule.)
};

struct NextQuestion {
  bool done = false;
  int turn = 0;              // the API turn this question is (when !done)
  std::size_t question = 0;  // catalogue index (when !done)
  // The served policy's three best allowed questions with its values for
  // them (the first is `question`); empty for the greeting, which is always
  // asked first. value_kind: "q_value" (dqn) or "expected_information"
  // (greedy, ranked: nats).
  std::string policy, value_kind;
  std::vector<std::pair<std::size_t, double>> top;
  std::vector<Category> masked_categories;
};

struct ScreeningPrediction {
  // The answer model's calibrated P(MCI) over every answered turn; 0.5 each
  // before any answer.
  double p_mci = 0.5, p_nl = 0.5;
  std::string label;  // "MCI" or "NL" (P(MCI) >= 0.5), "" before any answer
  int turns = 0;      // answered API turns
  int answers = 0;    // answers the prediction rests on (greeting included)
  // Answered turns after the greeting whose P(MCI) was at least the stop
  // rule's confidence away from undecided (the method's tau).
  int tau = 0;
  // Consecutive answered turns, up to the last, whose P(MCI) is at least the
  // stop rule's confidence away from undecided (max(P(MCI), P(NL)) >=
  // stop_rule.confidence). Informational: the advice is `early_stop`.
  int confident_streak = 0;
  // The bundle's stop rule: stop_rule.ShouldStop(p_mci, answers).
  bool early_stop = false;
  // The outlook (AnswerModel::Outlook): the central
  // AnswerModel::kOutlookCoverage range of P(MCI) after the
  // `outlook_answers` questions left in the budget (capped at the questions
  // still askable), looking ahead over the served policy's best questions
  // now (models/agent/policy_ranking.h). Both equal p_mci when none is
  // left; 0.5 before any answer.
  double p_mci_low = 0.5, p_mci_high = 0.5;
  int outlook_answers = 0;
};

// The session's state after one more answer (ScreeningSession::Preview).
class TurnPreview {
 public:
  std::size_t question() const { return question_; }
  const std::vector<float>& vector() const { return vector_; }
  // The prediction after this answer.
  const ScreeningPrediction& prediction() const { return prediction_; }

 private:
  friend class ScreeningSession;
  std::size_t question_ = 0;
  std::vector<float> vector_;
  ScreeningPrediction prediction_;
  std::optional<EvidenceState> state_;
  int streak_ = 0, tau_ = 0;
  std::uint64_t base_ = 0;  // the session's turn count it was made from
  // The served policy's ranking of the new state that the outlook used (its
  // first prediction_.outlook_answers allowed questions): the next
  // question's choice reuses it.
  std::vector<PolicyCandidate> ranked_;
};

class ScreeningSession {
 public:
  // Errors: kInvalidArgument: max_turns outside 1..bundle T, a simulator
  // index outside the bundle; kFailedPrecondition: a bundle without an
  // answer model (LoadBundle always sets one) or with an unknown policy.
  static Result<ScreeningSession> Start(const Bundle& bundle, const QuestionCatalogue& catalogue,
                                        const ScreeningOptions& options);
  ScreeningSession(ScreeningSession&&) noexcept;
  ScreeningSession& operator=(ScreeningSession&&) noexcept;
  ~ScreeningSession();

  NextQuestion Next() const;
  bool done() const;
  bool simulated() const { return options_.simulator >= 0; }
  int answered() const { return answered_; }

  // Whether `question` may be asked now: the pending one always; another
  // (a clinician's choice) when the serving-time mask allows it: not asked
  // yet, its category not masked, not goodbye (ending is the caller's), and
  // only after the greeting, which is always the first turn.
  // kFailedPrecondition when done; kInvalidArgument naming the reason.
  Status CheckAskable(std::size_t question) const;
  // The response vector for an answer to `question`: live: the encoded,
  // scaled text (kInvalidArgument for text that is not UTF-8 or empty);
  // simulated: the simulator's output for that question (text ignored).
  // The one-argument form answers the pending question.
  Result<std::vector<float>> ResponseVector(std::size_t question, std::string_view text) const;
  Result<std::vector<float>> ResponseVector(std::string_view text) const;
  // The state after `vector` answers `question`; the session is unchanged.
  // kFailedPrecondition when done; kInvalidArgument when CheckAskable
  // refuses `question` or the vector has the wrong width. The next question
  // is chosen from the new state, whoever chose this one.
  Result<TurnPreview> Preview(std::size_t question, std::vector<float> vector) const;
  // Makes a preview of the current state the session's state.
  // kFailedPrecondition when the session has changed since the preview.
  Status Commit(TurnPreview preview);
  // Preview() then Commit() (replaying stored turns).
  Status Apply(std::size_t question, const std::vector<float>& vector);

  ScreeningPrediction prediction() const;
  // Questions asked so far (answered), greeting first.
  const std::vector<std::size_t>& asked() const;

 private:
  ScreeningSession() = default;
  const Bundle* bundle_ = nullptr;
  const QuestionCatalogue* catalogue_ = nullptr;
  ScreeningOptions options_;
  // `ranked`, when given, receives the served policy's ranking the outlook
  // used (empty when there is no answer yet).
  ScreeningPrediction PredictionOf(const EvidenceState& state, int streak, int tau,
                                   std::vector<PolicyCandidate>* ranked = nullptr) const;
  void SetOutlook(const EvidenceState& state, ScreeningPrediction* prediction,
                  std::vector<PolicyCandidate>* ranked) const;
  // The served policy's `top` best allowed questions in `state`.
  std::vector<PolicyCandidate> Ranked(const EvidenceState& state,
                                      const std::vector<unsigned char>& mask,
                                      std::size_t top) const;
  NextQuestion Choose() const;
  Status CheckIndex(std::size_t question) const;  // kInvalidArgument outside the catalogue
  std::optional<EvidenceState> state_;            // the answers so far (always set after Start)
  std::vector<std::size_t> asked_;
  int answered_ = 0;
  int streak_ = 0, tau_ = 0;
  // Next() of the current state (the Q-network forward runs once per turn).
  mutable std::optional<NextQuestion> next_cache_;
  // The committed preview's ranking of the current state (TurnPreview::ranked_):
  // the policy's stable-sorted order, so its first three are Choose()'s.
  std::vector<PolicyCandidate> ranked_cache_;
};

}  // namespace screener
