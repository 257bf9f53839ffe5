#include "models/agent/evidence_state.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "models/agent/dialogue_env.h"

namespace screener {
Result<EvidenceState> EvidenceState::Create(const QuestionCatalogue& catalogue,
                                            const AnswerModel* model, int budget) {
  if (budget < 1) return Status::InvalidArgument("agent state: budget must be at least 1");
  if (model == nullptr || model->num_questions() != catalogue.size())
    return Status::InvalidArgument("agent state: the answer model's questions (" +
                                   std::to_string(model ? model->num_questions() : 0) +
                                   ") are not the catalogue's (" +
                                   std::to_string(catalogue.size()) + ")");
  EvidenceState s;
  s.model_ = model;
  for (std::size_t q = 0; q < catalogue.size(); ++q)
    s.category_.push_back(catalogue.question(q).category);
  s.goodbye_ = catalogue.goodbye_index();
  s.budget_ = budget;
  s.asked_.assign(catalogue.size(), 0);
  return s;
}

void EvidenceState::MarkAsked(std::size_t question) {
  asked_[question] = 1;
  if (IsTopicalCategory(category_[question])) unlocked_ = true;
}

void EvidenceState::Record(std::size_t question, double score) {
  MarkAsked(question);
  evidence_ = model_->Add(evidence_, question, score);
}

std::vector<unsigned char> EvidenceState::Mask() const {
  std::vector<unsigned char> mask(category_.size(), 0);
  for (std::size_t q = 0; q < mask.size(); ++q)
    mask[q] = !asked_[q] && q != goodbye_ && (unlocked_ || !IsGatedCategory(category_[q])) ? 1 : 0;
  return mask;
}

std::vector<Category> EvidenceState::MaskedCategories() const {
  if (unlocked_) return {};
  return {Category::kConfirmation, Category::kClarification};
}

std::vector<float> EvidenceState::Features() const {
  const std::size_t n = category_.size();
  std::vector<float> f(dim(), 0.0f);
  const double log_odds = std::clamp(model_->LogOdds(evidence_), -10.0, 10.0);
  f[0] = static_cast<float>(model_->ProbabilityMci(evidence_));
  f[1] = static_cast<float>(log_odds / 5.0);
  f[2] = static_cast<float>(evidence_.answers / (budget_ + 1.0));
  f[3] = static_cast<float>(1.0 / (1.0 + model_->parameters().person_var * evidence_.precision));
  std::vector<std::size_t> questions(n);
  std::iota(questions.begin(), questions.end(), std::size_t{0});
  std::vector<double> information(n);
  model_->ExpectedInformation(evidence_, questions, information);
  for (std::size_t q = 0; q < n; ++q) {
    f[kScalars + q] = asked_[q] ? 1.0f : 0.0f;
    f[kScalars + n + q] = static_cast<float>(10.0 * information[q]);
  }
  return f;
}

}  // namespace screener
