// The agent's state as it exists at serving time (docs/method.md, "Agent
// state"): built only from the answers so far, the questions that gave them
// and the answer model, so that training, evaluation and the server compute
// the same floats for the same answers. No per-person model enters.
//
// Features (Dim(n) = 2n + 4 floats for a catalogue of n questions):
//   0          calibrated P(MCI) of the answers so far
//   1          the model's log-odds, clipped to [-10, 10], / 5
//   2          answers so far / (budget + 1)
//   3          the person effect's posterior shrink, 1 / (1 + tau2 W)
//   [4, 4+n)   1 where the question has been asked
//   [4+n, 4+2n) each question's expected information now (nats x 10)
//
// The mask: every question not yet asked (no repeats), except that
// confirmation and clarification stay masked until a question of a topical
// category has been asked (the method's policy mask), and goodbye is never
// allowed (stopping is the stop rule's job, models/agent/stop_rule.h).
//
// Thread-safety: a value owned by one session; the model it points at is
// shared read-only and must outlive it.
#pragma once

#include <cstddef>
#include <vector>

#include "common/catalogue.h"
#include "common/status.h"
#include "models/agent/answer_model.h"

namespace screener {

class EvidenceState {
 public:
  static constexpr std::size_t kScalars = 4;
  static std::size_t Dim(std::size_t num_questions) { return 2 * num_questions + kScalars; }

  // Errors (kInvalidArgument): a budget below 1, a model whose question
  // count is not the catalogue's.
  static Result<EvidenceState> Create(const QuestionCatalogue& catalogue, const AnswerModel* model,
                                      int budget);

  // One answer of projected score `score` (AnswerModel::Score) to `question`.
  // Precondition: question < catalogue size.
  void Record(std::size_t question, double score);
  // `question` counts as asked although its answer is not evidence (an
  // opening the respondent could not answer).
  void MarkAsked(std::size_t question);

  const AnswerModel::Evidence& evidence() const { return evidence_; }
  double p_mci() const { return model_->ProbabilityMci(evidence_); }
  std::size_t dim() const { return Dim(category_.size()); }
  // Allowed questions now (1 = allowed), as described above.
  std::vector<unsigned char> Mask() const;
  // The policy mask's categories masked now.
  std::vector<Category> MaskedCategories() const;
  // The dim() features above.
  std::vector<float> Features() const;

 private:
  EvidenceState() = default;
  const AnswerModel* model_ = nullptr;
  std::vector<Category> category_;
  std::size_t goodbye_ = 0;
  int budget_ = 0;
  std::vector<unsigned char> asked_;
  bool unlocked_ = false;
  AnswerModel::Evidence evidence_;
};

}  // namespace screener
