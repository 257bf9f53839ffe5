#include "models/agent/dialogue_env.h"

#include <algorithm>
#include <cmath>

namespace screener {

bool IsTopicalCategory(Category c) {
  switch (c) {
    case Category::kSocial:
    case Category::kActivityCheck:
    case Category::kTech:
    case Category::kPicture:
    case Category::kHobbies:
    case Category::kOccupation:
    case Category::kTravel:
    case Category::kEntertainment:
    case Category::kFamily:
      return true;
    default:
      return false;
  }
}

bool IsGatedCategory(Category c) {
  return c == Category::kConfirmation || c == Category::kClarification;
}

Result<DialogueEnvironment> DialogueEnvironment::Create(const QuestionCatalogue& catalogue,
                                                        const MciScorer& scorer, std::size_t dim,
                                                        std::size_t hidden, std::size_t greeting,
                                                        const EnvironmentOptions& options) {
  if (options.max_turns < 1)
    return Status::InvalidArgument("environment: max_turns must be >= 1, got " +
                                   std::to_string(options.max_turns));
  if (!(options.confidence_threshold >= 0.5 && options.confidence_threshold <= 1.0))
    return Status::InvalidArgument("environment: confidence_threshold must be in [0.5, 1]");
  for (double v :
       {options.step_penalty, options.tau_penalty, options.correct_reward, options.wrong_reward})
    if (!std::isfinite(v))
      return Status::InvalidArgument("environment: non-finite reward constant");
  if (scorer.dim() != dim)
    return Status::InvalidArgument("environment: scorer expects " + std::to_string(scorer.dim()) +
                                   " dimensions, responses have " + std::to_string(dim));
  if (greeting >= catalogue.size())
    return Status::InvalidArgument("environment: greeting index outside the catalogue");
  if (dim == 0 || hidden == 0)
    return Status::InvalidArgument("environment: dimensions must be > 0");
  DialogueEnvironment env;
  env.scorer_ = &scorer;
  env.options_ = options;
  env.dim_ = dim;
  env.hidden_ = hidden;
  env.greeting_ = greeting;
  env.goodbye_ = catalogue.goodbye_index();
  for (const Question& q : catalogue.questions()) env.category_.push_back(q.category);
  env.mask_.assign(env.category_.size(), 0);
  env.asked_flag_.assign(env.category_.size(), 0);
  env.state_.assign(env.state_dim(), 0.0f);
  return env;
}

const float* DialogueEnvironment::Draw(std::size_t q) {
  draw_.resize(dim_);
  if (!participant_->real_response || !participant_->real_response(q, draw_.data()))
    participant_->simulator->Predict(q, draw_.data());
  return draw_.data();
}

void DialogueEnvironment::Record(std::size_t q, const float* response) {
  last_.assign(response, response + dim_);
  ++responses_;
  for (std::size_t j = 0; j < dim_; ++j) {
    sum_[j] += last_[j];
    average_[j] = static_cast<float>(sum_[j] / static_cast<double>(responses_));
  }
  p_mci_ = scorer_->ProbabilityMci(average_.data());
  p_history_.push_back(p_mci_);
  asked_.push_back(q);
  asked_flag_[q] = 1;
  if (IsTopicalCategory(category_[q])) unlocked_ = true;
}

void DialogueEnvironment::Reset(const EnvParticipant* participant) {
  Begin(participant);
  Observe(greeting_, Draw(greeting_));
}

StepResult DialogueEnvironment::Step(std::size_t action) { return Observe(action, Draw(action)); }

void DialogueEnvironment::Begin(const EnvParticipant* participant) {
  participant_ = participant;
  sum_.assign(dim_, 0.0);
  average_.assign(dim_, 0.0f);
  std::fill(asked_flag_.begin(), asked_flag_.end(), 0);
  asked_.clear();
  p_history_.clear();
  responses_ = 0;
  unlocked_ = false;
  done_ = false;
  turn_ = 0;
  tau_ = 0;
}

StepResult DialogueEnvironment::Observe(std::size_t question, const float* response) {
  Record(question, response);
  if (responses_ == 1) {  // the opening turn: no reward, no tau
    RefreshState();
    RefreshMask();
    return {};
  }
  return Advance(question);
}

StepResult DialogueEnvironment::Advance(std::size_t action) {
  ++turn_;
  StepResult r;
  r.terminal = action == goodbye_ || turn_ >= options_.max_turns;
  if (std::max(p_mci_, 1.0 - p_mci_) >= options_.confidence_threshold) ++tau_;
  if (r.terminal) {
    r.correct = (p_mci_ >= 0.5 ? 1 : 0) == participant_->label;
    r.reward = r.correct ? options_.correct_reward : options_.wrong_reward;
    done_ = true;
  } else {
    r.reward = -(options_.step_penalty + options_.tau_penalty * tau_);
  }
  RefreshState();
  RefreshMask();
  return r;
}

void DialogueEnvironment::RefreshState() {
  float* s = state_.data();
  std::copy(last_.begin(), last_.end(), s);
  std::copy(average_.begin(), average_.end(), s + dim_);
  const std::vector<float>& summary = participant_->summary;
  for (std::size_t i = 0; i < hidden_; ++i)
    s[2 * dim_ + i] = i < summary.size() ? summary[i] : 0.0f;
  s[2 * dim_ + hidden_] = static_cast<float>(1.0 - p_mci_);
  s[2 * dim_ + hidden_ + 1] = static_cast<float>(p_mci_);
  s[2 * dim_ + hidden_ + 2] = static_cast<float>(tau_) / static_cast<float>(options_.max_turns);
}

void DialogueEnvironment::RefreshMask() {
  for (std::size_t a = 0; a < category_.size(); ++a) {
    bool allowed = true;
    if (options_.policy_mask && !unlocked_ && IsGatedCategory(category_[a])) allowed = false;
    if (options_.no_repeat && asked_flag_[a]) allowed = false;
    if (a == goodbye_) allowed = true;
    mask_[a] = allowed ? 1 : 0;
  }
}

std::vector<Category> DialogueEnvironment::MaskedCategories() const {
  if (!options_.policy_mask || unlocked_) return {};
  return {Category::kConfirmation, Category::kClarification};
}

}  // namespace screener
