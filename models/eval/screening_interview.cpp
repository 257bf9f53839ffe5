#include "models/eval/screening_interview.h"

#include <algorithm>
#include <utility>

#include "models/agent/policy_ranking.h"

namespace screener {
namespace {

// The state of one interview in progress.
class InterviewRun {
 public:
  // The outlook looks ahead over the best questions of `agent` or
  // `ranker` (null both: any allowed question; policy_ranking.h).
  InterviewRun(const InterviewContext& cx, std::size_t person, EvidenceState state,
               const QPolicy* agent, QuestionPolicy* ranker)
      : cx_(cx),
        person_(person),
        occurrences_(cx.catalogue->size(), 0),
        state_(std::move(state)),
        agent_(agent),
        ranker_(ranker) {}

  bool Askable(std::size_t q) const { return cx_.respondent->Askable(person_, q, occurrences_[q]); }
  // The greeting, else the person's real opening, else (nothing answerable)
  // an empty opening the environment needs but the evidence does not count.
  Status Open();
  // Asks `q`; records P(MCI) after it.
  Status Ask(std::size_t q);
  // Questions allowed now: the agent state's mask (policy mask, no
  // repeats, no goodbye), askable.
  std::vector<unsigned char> Allowed() const;
  Interview Finish();

  const AnswerModel::Evidence& evidence() const { return state_.evidence(); }
  const EvidenceState& state() const { return state_; }
  std::size_t person() const { return person_; }
  int asked() const { return static_cast<int>(trace_.questions.size()); }

 private:
  Result<std::vector<float>> AnswerVector(std::size_t q, int turn);
  void Record(std::size_t q, const std::vector<float>& v);
  // Appends the prediction after asked() questions and its outlook.
  void Note();

  const InterviewContext& cx_;
  std::size_t person_;
  std::vector<int> occurrences_;
  EvidenceState state_;
  const QPolicy* agent_;
  QuestionPolicy* ranker_;
  Interview trace_;
};

Result<std::vector<float>> InterviewRun::AnswerVector(std::size_t q, int turn) {
  const Respondent& r = *cx_.respondent;
  auto answer = r.Answer(person_, q, turn, occurrences_[q]);
  if (!answer.ok())
    return answer.status().WithContext("person " + r.id(person_) + ", question " +
                                       cx_.catalogue->question(q).id + ", turn " +
                                       std::to_string(turn));
  if (answer->text.empty() && !answer->vector.empty()) return std::move(answer->vector);
  std::vector<float> v(cx_.encoder->dim());
  Status st = cx_.encoder->Encode(answer->text, v.data());
  if (!st.ok())
    return st.WithContext("encoding the answer of " + r.id(person_) + " to " +
                          cx_.catalogue->question(q).id);
  cx_.scaler->Apply(v.data());
  return v;
}

void InterviewRun::Record(std::size_t q, const std::vector<float>& v) {
  state_.Record(q, cx_.models->model.Score(q, v.data()));
  ++occurrences_[q];
}

void InterviewRun::Note() {
  trace_.p_mci.push_back(state_.p_mci());
  trace_.answers.push_back(state_.evidence().answers);
  const std::vector<unsigned char> allowed = Allowed();
  const int ahead = std::min(cx_.budget - asked(),
                             static_cast<int>(std::count(allowed.begin(), allowed.end(), 1)));
  const std::vector<std::size_t> questions =
      OutlookQuestions(state_, allowed, ahead, agent_, ranker_);
  const AnswerModel::Range r =
      cx_.models->model.Outlook(state_.evidence(), questions, ahead, AnswerModel::kOutlookCoverage);
  trace_.outlook_low.push_back(r.low);
  trace_.outlook_high.push_back(r.high);
}

Status InterviewRun::Open() {
  std::size_t q = cx_.greeting;
  if (!Askable(q)) {
    const std::vector<std::size_t> order = cx_.respondent->CorpusOrder(person_);
    if (order.empty() || !Askable(order.front())) {
      state_.MarkAsked(cx_.greeting);
      Note();
      return Status::Ok();
    }
    q = order.front();
  }
  SCREENER_ASSIGN_OR_RETURN(std::vector<float> v, AnswerVector(q, 0));
  Record(q, v);
  Note();
  return Status::Ok();
}

Status InterviewRun::Ask(std::size_t q) {
  SCREENER_ASSIGN_OR_RETURN(std::vector<float> v, AnswerVector(q, asked() + 1));
  Record(q, v);
  trace_.questions.push_back(q);
  Note();
  return Status::Ok();
}

std::vector<unsigned char> InterviewRun::Allowed() const {
  std::vector<unsigned char> mask = state_.Mask();
  for (std::size_t q = 0; q < mask.size(); ++q)
    if (mask[q] && !Askable(q)) mask[q] = 0;
  return mask;
}

Interview InterviewRun::Finish() {
  const auto n = static_cast<std::size_t>(cx_.budget) + 1;
  trace_.p_mci.resize(n, trace_.p_mci.back());
  trace_.answers.resize(n, trace_.answers.back());
  trace_.outlook_low.resize(n, trace_.p_mci.back());
  trace_.outlook_high.resize(n, trace_.p_mci.back());
  return std::move(trace_);
}

// The next question of `policy`, or nullopt when nothing is allowed.
std::optional<std::size_t> Choose(const InterviewRun& run, const std::string& policy,
                                  QuestionPolicy* chooser, const InterviewContext& cx,
                                  std::size_t* corpus_pos) {
  if (policy == "corpus") {
    const std::vector<std::size_t> order = cx.respondent->CorpusOrder(run.person());
    while (++*corpus_pos < order.size()) {
      const std::size_t q = order[*corpus_pos];
      if (q != cx.catalogue->goodbye_index() && run.Askable(q)) return q;
    }
    return std::nullopt;
  }
  const std::vector<unsigned char> mask = run.Allowed();
  if (std::find(mask.begin(), mask.end(), 1) == mask.end()) return std::nullopt;
  if (policy == "dqn") return cx.models->agent->Greedy(run.state().Features().data(), mask.data());
  const std::vector<PolicyCandidate> c = chooser->Choose(run.evidence(), mask, 1);
  if (c.empty()) return std::nullopt;
  return c.front().question;
}

}  // namespace

Result<Interview> RunInterview(const InterviewContext& cx, const std::string& policy,
                               QuestionPolicy* chooser, std::size_t i) {
  SCREENER_ASSIGN_OR_RETURN(
      EvidenceState state,
      EvidenceState::Create(*cx.catalogue, &cx.models->model, cx.models->horizon));
  const bool ranks = policy == "greedy" || policy == "ranked" || policy == "oracle";
  InterviewRun run(cx, i, std::move(state), policy == "dqn" ? &*cx.models->agent : nullptr,
                   ranks ? chooser : nullptr);
  SCREENER_RETURN_IF_ERROR(run.Open());
  std::size_t corpus_pos = 0;
  while (run.asked() < cx.budget) {
    const std::optional<std::size_t> q = Choose(run, policy, chooser, cx, &corpus_pos);
    if (!q) break;
    SCREENER_RETURN_IF_ERROR(run.Ask(*q));
  }
  return run.Finish();
}

namespace {

// The reference ranking (larger weight first) as a fixed order.
Result<RankedPolicy> OraclePolicy(const std::vector<double>& weights) {
  std::vector<PolicyCandidate> order;
  for (std::size_t q = 0; q < weights.size(); ++q) order.push_back({q, weights[q]});
  std::stable_sort(
      order.begin(), order.end(),
      [](const PolicyCandidate& a, const PolicyCandidate& b) { return a.value > b.value; });
  return RankedPolicy::FromOrder(std::move(order));
}

}  // namespace

const StopRuleFit& StopRuleFor(const SplitModels& models, const std::string& policy) {
  const std::string& own =
      policy == "served" && models.selection ? models.selection->policy : policy;
  const auto it = models.policy_stops.find(own);
  return it == models.policy_stops.end() ? models.stop : it->second;
}

Result<std::vector<Interview>> RunPolicyInterviews(const InterviewContext& cx,
                                                   const std::string& policy, std::uint64_t seed) {
  GreedyPolicy greedy(&cx.models->model);
  RankedPolicy ranked = RankedPolicy::FromModel(cx.models->model);
  RandomPolicy random(seed);
  if (policy == "oracle") {
    if (cx.oracle_weights == nullptr)
      return Status::InvalidArgument("oracle: no reference weights");
    SCREENER_ASSIGN_OR_RETURN(ranked, OraclePolicy(*cx.oracle_weights));
  }
  QuestionPolicy* chooser = policy == "greedy" ? static_cast<QuestionPolicy*>(&greedy)
                            : policy == "ranked" || policy == "oracle"
                                ? static_cast<QuestionPolicy*>(&ranked)
                            : policy == "random" ? static_cast<QuestionPolicy*>(&random)
                                                 : nullptr;
  std::vector<Interview> out;
  for (std::size_t i = 0; i < cx.respondent->size(); ++i) {
    SCREENER_ASSIGN_OR_RETURN(Interview iv, RunInterview(cx, policy, chooser, i));
    out.push_back(std::move(iv));
  }
  return out;
}

}  // namespace screener
