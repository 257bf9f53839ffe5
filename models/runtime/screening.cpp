#include "models/runtime/screening.h"

#include <algorithm>

#include "models/agent/policy_ranking.h"

namespace screener {

ScreeningSession::ScreeningSession(ScreeningSession&&) noexcept = default;
ScreeningSession& ScreeningSession::operator=(ScreeningSession&&) noexcept = default;
ScreeningSession::~ScreeningSession() = default;

Result<ScreeningSession> ScreeningSession::Start(const Bundle& bundle,
                                                 const QuestionCatalogue& catalogue,
                                                 const ScreeningOptions& options) {
  if (options.max_turns < 1 || options.max_turns > bundle.environment.max_turns)
    return Status::InvalidArgument("max_turns must be in 1.." +
                                   std::to_string(bundle.environment.max_turns) + ", got " +
                                   std::to_string(options.max_turns));
  if (options.simulator >= static_cast<int>(bundle.participants.size()) || options.simulator < -1)
    return Status::InvalidArgument("no simulator " + std::to_string(options.simulator) +
                                   " in the bundle");
  if (!bundle.answer_model)
    return Status::FailedPrecondition("bundle " + bundle.bundle_id + " has no answer model");
  if (!IsServablePolicy(bundle.served_policy))
    return Status::FailedPrecondition("bundle " + bundle.bundle_id + " serves an unknown policy '" +
                                      bundle.served_policy + "'");
  ScreeningSession s;
  s.bundle_ = &bundle;
  s.catalogue_ = &catalogue;
  s.options_ = options;
  SCREENER_ASSIGN_OR_RETURN(
      EvidenceState state,
      EvidenceState::Create(catalogue, &*bundle.answer_model, bundle.agent_horizon));
  s.state_.emplace(std::move(state));
  return s;
}

bool ScreeningSession::done() const {
  if (answered_ == 0) return false;
  if (answered_ > options_.max_turns) return true;
  const std::vector<unsigned char> mask = state_->Mask();
  return std::find(mask.begin(), mask.end(), 1) == mask.end();
}

// The served policy's best three allowed questions.
NextQuestion ScreeningSession::Choose() const {
  NextQuestion n;
  n.turn = answered_ + 1;
  n.policy = bundle_->served_policy;
  n.value_kind = n.policy == "dqn" ? "q_value" : "expected_information";
  const std::vector<unsigned char> mask = state_->Mask();
  const auto allowed = static_cast<std::size_t>(std::count(mask.begin(), mask.end(), 1));
  // The outlook's ranking of this state is the policy's order truncated, so
  // its first three are the top three whenever it holds three or all.
  const bool cached = ranked_cache_.size() >= std::min<std::size_t>(3, allowed);
  const std::vector<PolicyCandidate> top =
      cached ? std::vector<PolicyCandidate>(
                   ranked_cache_.begin(),
                   ranked_cache_.begin() +
                       static_cast<std::ptrdiff_t>(std::min<std::size_t>(3, ranked_cache_.size())))
             : Ranked(*state_, mask, 3);
  for (const PolicyCandidate& c : top) n.top.emplace_back(c.question, c.value);
  n.question = n.top.front().first;
  n.masked_categories = state_->MaskedCategories();
  return n;
}

std::vector<PolicyCandidate> ScreeningSession::Ranked(const EvidenceState& state,
                                                      const std::vector<unsigned char>& mask,
                                                      std::size_t top) const {
  if (bundle_->served_policy == "dqn")
    return BestAllowed(state, mask, top, &bundle_->policy, nullptr);
  GreedyPolicy greedy(&*bundle_->answer_model);
  RankedPolicy ranked = *bundle_->ranked;
  QuestionPolicy& chooser = bundle_->served_policy == "greedy"
                                ? static_cast<QuestionPolicy&>(greedy)
                                : static_cast<QuestionPolicy&>(ranked);
  return BestAllowed(state, mask, top, nullptr, &chooser);
}

NextQuestion ScreeningSession::Next() const {
  if (next_cache_) return *next_cache_;
  NextQuestion n;
  if (done()) {
    n.done = true;
  } else if (answered_ == 0) {
    n.turn = 1;
    n.question = bundle_->greeting;
    n.policy = bundle_->served_policy;
    n.value_kind = n.policy == "dqn" ? "q_value" : "expected_information";
  } else {
    n = Choose();
  }
  next_cache_ = n;
  return n;
}

Status ScreeningSession::CheckIndex(std::size_t question) const {
  if (question < catalogue_->size()) return Status::Ok();
  return Status::InvalidArgument("question index " + std::to_string(question) +
                                 " is outside the catalogue");
}

Status ScreeningSession::CheckAskable(std::size_t question) const {
  if (done()) return Status::FailedPrecondition("the screening is finished");
  SCREENER_RETURN_IF_ERROR(CheckIndex(question));
  const NextQuestion n = Next();
  if (question == n.question) return Status::Ok();
  const std::string id = catalogue_->question(question).id;
  if (answered_ == 0)
    return Status::InvalidArgument("question " + id + " cannot be asked before the greeting (" +
                                   catalogue_->question(n.question).id + ")");
  if (std::find(asked_.begin(), asked_.end(), question) != asked_.end())
    return Status::InvalidArgument("question " + id + " was already asked in this session");
  if (question == catalogue_->goodbye_index())
    return Status::InvalidArgument("goodbye is not asked as a question: end the session instead");
  if (!state_->Mask()[question])
    return Status::InvalidArgument(
        "question " + id + " cannot be asked now: its category (" +
        std::string(CategoryName(catalogue_->question(question).category)) + ") is masked");
  return Status::Ok();
}

Result<std::vector<float>> ScreeningSession::ResponseVector(std::string_view text) const {
  if (done()) return Status::FailedPrecondition("the screening is finished");
  return ResponseVector(Next().question, text);
}

Result<std::vector<float>> ScreeningSession::ResponseVector(std::size_t question,
                                                            std::string_view text) const {
  const std::size_t dim = bundle_->encoder->dim();
  std::vector<float> v(dim);
  if (simulated()) {
    if (done()) return Status::FailedPrecondition("the screening is finished");
    SCREENER_RETURN_IF_ERROR(CheckIndex(question));
    bundle_->simulator->Predict(static_cast<std::size_t>(options_.simulator), question, v.data());
    return v;
  }
  if (text.empty()) return Status::InvalidArgument("response_text is empty");
  SCREENER_RETURN_IF_ERROR(bundle_->encoder->Encode(text, v.data()));
  bundle_->scaler.Apply(v.data());
  return v;
}

Result<TurnPreview> ScreeningSession::Preview(std::size_t question,
                                              std::vector<float> vector) const {
  SCREENER_RETURN_IF_ERROR(CheckAskable(question));
  if (vector.size() != bundle_->encoder->dim())
    return Status::InvalidArgument("response vector has " + std::to_string(vector.size()) +
                                   " values, the encoder " +
                                   std::to_string(bundle_->encoder->dim()));
  TurnPreview p;
  p.question_ = question;
  p.state_.emplace(*state_);
  p.state_->Record(question, bundle_->answer_model->Score(question, vector.data()));
  const double pm = p.state_->p_mci();
  const bool confident = std::max(pm, 1.0 - pm) >= bundle_->stop_rule.confidence;
  p.streak_ = confident ? streak_ + 1 : 0;
  p.tau_ = tau_ + (confident && answered_ > 0 ? 1 : 0);
  p.prediction_ = PredictionOf(*p.state_, p.streak_, p.tau_, &p.ranked_);
  p.vector_ = std::move(vector);
  p.base_ = static_cast<std::uint64_t>(answered_);
  return p;
}

Status ScreeningSession::Commit(TurnPreview preview) {
  if (!preview.state_ || preview.base_ != static_cast<std::uint64_t>(answered_))
    return Status::FailedPrecondition("the session changed since this turn was previewed");
  state_ = std::move(preview.state_);
  streak_ = preview.streak_;
  tau_ = preview.tau_;
  asked_.push_back(preview.question_);
  ++answered_;
  next_cache_.reset();
  ranked_cache_ = std::move(preview.ranked_);
  return Status::Ok();
}

Status ScreeningSession::Apply(std::size_t question, const std::vector<float>& vector) {
  SCREENER_ASSIGN_OR_RETURN(TurnPreview p, Preview(question, vector));
  return Commit(std::move(p));
}

ScreeningPrediction ScreeningSession::prediction() const {
  return PredictionOf(*state_, streak_, tau_);
}

ScreeningPrediction ScreeningSession::PredictionOf(const EvidenceState& state, int streak, int tau,
                                                   std::vector<PolicyCandidate>* ranked) const {
  const AnswerModel::Evidence& evidence = state.evidence();
  ScreeningPrediction p;
  p.turns = evidence.answers;  // every answered turn is one answer
  p.answers = evidence.answers;
  if (evidence.answers == 0) return p;
  p.p_mci = state.p_mci();
  p.p_nl = 1.0 - p.p_mci;
  p.label = p.p_mci >= 0.5 ? "MCI" : "NL";
  p.tau = tau;
  p.confident_streak = streak;
  p.early_stop = bundle_->stop_rule.ShouldStop(p.p_mci, p.answers);
  SetOutlook(state, &p, ranked);
  return p;
}

void ScreeningSession::SetOutlook(const EvidenceState& state, ScreeningPrediction* p,
                                  std::vector<PolicyCandidate>* ranked) const {
  const std::vector<unsigned char> mask = state.Mask();
  const int allowed = static_cast<int>(std::count(mask.begin(), mask.end(), 1));
  p->outlook_answers = std::min(std::max(0, options_.max_turns + 1 - p->answers), allowed);
  std::vector<PolicyCandidate> order =
      Ranked(state, mask, static_cast<std::size_t>(p->outlook_answers));
  std::vector<std::size_t> questions;
  questions.reserve(order.size());
  for (const PolicyCandidate& c : order) questions.push_back(c.question);
  if (ranked != nullptr) *ranked = std::move(order);
  const AnswerModel::Range r = bundle_->answer_model->Outlook(
      state.evidence(), questions, p->outlook_answers, AnswerModel::kOutlookCoverage);
  p->p_mci_low = r.low;
  p->p_mci_high = r.high;
}

const std::vector<std::size_t>& ScreeningSession::asked() const { return asked_; }

}  // namespace screener
