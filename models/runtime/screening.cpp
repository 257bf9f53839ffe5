#include "models/runtime/screening.h"

#include <algorithm>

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
  ScreeningSession s;
  s.bundle_ = &bundle;
  s.catalogue_ = &catalogue;
  s.options_ = options;
  EnvironmentOptions eo = bundle.environment;
  eo.max_turns = options.max_turns;
  SCREENER_ASSIGN_OR_RETURN(
      DialogueEnvironment env,
      DialogueEnvironment::Create(catalogue, bundle.scorer, bundle.encoder->dim(),
                                  bundle.mean_summary.size(), bundle.greeting, eo));
  s.env_.emplace(std::move(env));
  s.participant_ = std::make_unique<EnvParticipant>();
  const BundleParticipant* bp =
      options.simulator >= 0 ? &bundle.participants[static_cast<std::size_t>(options.simulator)]
                             : nullptr;
  s.participant_->simulator = bp ? &bp->simulator : &bundle.participants.front().simulator;
  s.participant_->summary = bp ? bp->summary : bundle.mean_summary;
  s.participant_->label = bp ? bp->label : 0;  // unused: the server never scores the reward
  s.env_->Begin(s.participant_.get());
  return s;
}

bool ScreeningSession::done() const { return answered_ > 0 && env_->done(); }

NextQuestion ScreeningSession::Next() const {
  if (next_cache_) return *next_cache_;
  NextQuestion n;
  if (done()) {
    n.done = true;
    next_cache_ = n;
    return n;
  }
  n.turn = answered_ + 1;
  if (answered_ == 0) {
    n.question = bundle_->greeting;
    next_cache_ = n;
    return n;
  }
  std::vector<float> q;
  n.question = bundle_->policy.Greedy(env_->state().data(), env_->mask().data(), &q);
  std::vector<std::size_t> allowed;
  for (std::size_t a = 0; a < q.size(); ++a)
    if (env_->mask()[a]) allowed.push_back(a);
  std::stable_sort(allowed.begin(), allowed.end(),
                   [&](std::size_t a, std::size_t b) { return q[a] > q[b]; });
  // The chosen question first (the multiplicative rule can choose otherwise
  // than the plain order), then the next best.
  n.top.emplace_back(n.question, q[n.question]);
  for (std::size_t a : allowed) {
    if (n.top.size() >= 3) break;
    if (a != n.question) n.top.emplace_back(a, q[a]);
  }
  n.masked_categories = env_->MaskedCategories();
  next_cache_ = n;
  return n;
}

Result<std::vector<float>> ScreeningSession::ResponseVector(std::string_view text) const {
  const std::size_t dim = bundle_->encoder->dim();
  std::vector<float> v(dim);
  if (simulated()) {
    const NextQuestion n = Next();
    if (n.done) return Status::FailedPrecondition("the screening is finished");
    bundle_->participants[static_cast<std::size_t>(options_.simulator)].simulator.Predict(
        n.question, v.data());
    return v;
  }
  if (text.empty()) return Status::InvalidArgument("response_text is empty");
  SCREENER_RETURN_IF_ERROR(bundle_->encoder->Encode(text, v.data()));
  bundle_->scaler.Apply(v.data());
  return v;
}

Result<TurnPreview> ScreeningSession::Preview(std::size_t question,
                                              std::vector<float> vector) const {
  if (done()) return Status::FailedPrecondition("the screening is finished");
  const NextQuestion n = Next();
  if (question != n.question)
    return Status::InvalidArgument("question " + catalogue_->question(question).id +
                                   " is not the pending one (" +
                                   catalogue_->question(n.question).id + ")");
  if (vector.size() != bundle_->encoder->dim())
    return Status::InvalidArgument("response vector has " + std::to_string(vector.size()) +
                                   " values, the encoder " +
                                   std::to_string(bundle_->encoder->dim()));
  TurnPreview p;
  p.question_ = question;
  p.env_.emplace(*env_);
  p.env_->Observe(question, vector.data());
  const AnswerModel& model = *bundle_->answer_model;
  p.evidence_ = model.Add(evidence_, question, model.Score(question, vector.data()));
  const double pm = model.ProbabilityMci(p.evidence_);
  const bool confident = std::max(pm, 1.0 - pm) >= bundle_->stop_rule.confidence;
  p.streak_ = confident ? streak_ + 1 : 0;
  p.prediction_ = PredictionOf(*p.env_, p.evidence_, p.streak_);
  p.vector_ = std::move(vector);
  p.base_ = static_cast<std::uint64_t>(answered_);
  return p;
}

Status ScreeningSession::Commit(TurnPreview preview) {
  if (!preview.env_ || preview.base_ != static_cast<std::uint64_t>(answered_))
    return Status::FailedPrecondition("the session changed since this turn was previewed");
  env_ = std::move(preview.env_);
  evidence_ = preview.evidence_;
  streak_ = preview.streak_;
  asked_.push_back(preview.question_);
  ++answered_;
  next_cache_.reset();
  return Status::Ok();
}

Status ScreeningSession::Apply(std::size_t question, const std::vector<float>& vector) {
  SCREENER_ASSIGN_OR_RETURN(TurnPreview p, Preview(question, vector));
  return Commit(std::move(p));
}

ScreeningPrediction ScreeningSession::prediction() const {
  return PredictionOf(*env_, evidence_, streak_);
}

ScreeningPrediction ScreeningSession::PredictionOf(const DialogueEnvironment& env,
                                                   const AnswerModel::Evidence& evidence,
                                                   int streak) const {
  ScreeningPrediction p;
  p.turns = evidence.answers;  // every answered turn is one answer
  p.answers = evidence.answers;
  if (evidence.answers == 0) return p;
  p.p_mci = bundle_->answer_model->ProbabilityMci(evidence);
  p.p_nl = 1.0 - p.p_mci;
  p.label = p.p_mci >= 0.5 ? "MCI" : "NL";
  p.tau = env.tau();
  p.confident_streak = streak;
  p.early_stop = bundle_->stop_rule.ShouldStop(p.p_mci, p.answers);
  return p;
}

const std::vector<std::size_t>& ScreeningSession::asked() const { return asked_; }

}  // namespace screener
