#include "models/eval/policy_selection.h"

#include <algorithm>
#include <optional>

#include "common/random.h"
#include "common/stats.h"
#include "models/eval/respondent.h"
#include "models/eval/screening_interview.h"

namespace screener {
namespace {

// Simplest first: the tie-break order.
const std::vector<std::string>& Servable() {
  static const std::vector<std::string> names = {"ranked", "greedy", "dqn"};
  return names;
}

// Stratified folds of `people`: each class shuffled and dealt round-robin.
std::vector<std::vector<std::size_t>> Folds(const EncodedCorpus& corpus,
                                            const std::vector<std::size_t>& people, int folds,
                                            std::uint64_t seed) {
  Rng rng(seed);
  std::vector<std::vector<std::size_t>> out(static_cast<std::size_t>(folds));
  std::size_t next = 0;
  for (int c = 0; c < 2; ++c) {
    std::vector<std::size_t> group;
    for (std::size_t p : people)
      if (corpus.participants[p].label == c) group.push_back(p);
    rng.Shuffle(&group);
    for (std::size_t p : group) out[next++ % out.size()].push_back(p);
  }
  return out;
}

Status Validate(const EncodedCorpus& corpus, const std::vector<std::size_t>& people,
                const PolicySelectionOptions& o) {
  if (o.candidates.empty()) return Status::InvalidArgument("policy selection: no candidate");
  for (std::size_t i = 0; i < o.candidates.size(); ++i) {
    if (!IsServablePolicy(o.candidates[i]))
      return Status::InvalidArgument("policy selection: unknown policy '" + o.candidates[i] +
                                     "' (servable: dqn, greedy, ranked)");
    for (std::size_t j = 0; j < i; ++j)
      if (o.candidates[i] == o.candidates[j])
        return Status::InvalidArgument("policy selection: '" + o.candidates[i] + "' twice");
  }
  if (o.folds < 2 || o.k < 1)
    return Status::InvalidArgument("policy selection: needs at least 2 folds and k >= 1");
  if (o.path_budget < 0 || o.path_draws < 1)
    return Status::InvalidArgument("policy selection: path_budget must be >= 0, path_draws >= 1");
  int per_label[2] = {0, 0};
  for (std::size_t p : people) ++per_label[corpus.participants[p].label];
  if (std::min(per_label[0], per_label[1]) < o.folds)
    return Status::InvalidArgument("policy selection: fewer people of a label than folds (" +
                                   std::to_string(std::min(per_label[0], per_label[1])) + " < " +
                                   std::to_string(o.folds) + ")");
  return Status::Ok();
}

bool Wants(const PolicySelectionOptions& o, const std::string& policy) {
  return std::find(o.candidates.begin(), o.candidates.end(), policy) != o.candidates.end();
}

struct Pooled {
  std::vector<double> p;
  std::vector<int> y;
};

// Interview `iv` as a held-out path: P(MCI) after 0 (the prior), 1 (the
// opening), ... answers, up to its last question asked.
HeldOutPath PathOf(const Interview& iv, const AnswerModel& model, std::size_t person, int label) {
  HeldOutPath path{person, label, {model.ProbabilityMci(AnswerModel::Evidence{})}};
  const std::size_t n = std::min(iv.p_mci.size(), iv.questions.size() + 1);
  path.p_mci.insert(path.p_mci.end(), iv.p_mci.begin(),
                    iv.p_mci.begin() + static_cast<std::ptrdiff_t>(n));
  return path;
}

// The fold's models: the answer model (and, for dqn, the agent) on `train`.
Result<SplitModels> FitFoldModels(const EncodedCorpus& corpus,
                                  const std::vector<std::size_t>& train,
                                  const QuestionCatalogue& catalogue, std::size_t greeting,
                                  const PolicySelectionOptions& o, std::uint64_t seed) {
  const std::vector<int> y = corpus.Labels(train);
  // The fold's answer model calibrates on at most as many folds as the
  // fold's smaller class has people (small corpora).
  AnswerModelOptions ao = o.answer_model;
  const int mci = static_cast<int>(std::count(y.begin(), y.end(), 1));
  ao.calibration_folds =
      std::max(2, std::min({ao.calibration_folds, mci, static_cast<int>(y.size()) - mci}));
  SCREENER_ASSIGN_OR_RETURN(AnswerModel model, FitAnswerModel(corpus, train, catalogue.size(), ao,
                                                              DeriveSeed(seed, 1), nullptr));
  SplitModels m{std::move(model),
                StopRuleFit{},
                std::nullopt,
                static_cast<double>(mci) / static_cast<double>(y.size()),
                o.agent.budget,
                std::nullopt,
                {}};
  if (Wants(o, "dqn")) {
    SCREENER_ASSIGN_OR_RETURN(
        auto respondents,
        BootstrapScoreModels(corpus, train, m.model, ao, o.agent_respondents, DeriveSeed(seed, 2)));
    SCREENER_ASSIGN_OR_RETURN(
        m.agent, TrainEvidenceAgent(m.model, respondents, catalogue, greeting, m.base_rate, o.agent,
                                    DeriveSeed(seed, 3), nullptr));
  }
  return m;
}

// One fold: models fitted on the other folds, every candidate's
// interviews of the held-out people; P(MCI) after k of the first draw
// pooled per candidate, every draw's path kept when paths are wanted.
Status RunFold(const EncodedCorpus& corpus, const std::vector<std::size_t>& train,
               const std::vector<std::size_t>& test, const QuestionCatalogue& catalogue,
               const Encoder& encoder, std::size_t greeting, const PolicySelectionOptions& o,
               std::uint64_t seed, std::vector<Pooled>* pooled, PolicyPaths* paths) {
  SCREENER_ASSIGN_OR_RETURN(const SplitModels m,
                            FitFoldModels(corpus, train, catalogue, greeting, o, seed));
  const int draws = o.path_budget > 0 ? o.path_draws : 1;
  for (int d = 0; d < draws; ++d) {
    const CorpusRespondent respondent(
        &corpus, test, catalogue.size(),
        d == 0 ? std::nullopt : std::optional<std::uint64_t>(DeriveSeed(seed, 20 + d)));
    const InterviewContext cx{&catalogue,
                              &encoder,
                              &corpus.scaler,
                              &respondent,
                              &m,
                              greeting,
                              std::max(o.k, o.path_budget)};
    for (std::size_t c = 0; c < o.candidates.size(); ++c) {
      SCREENER_ASSIGN_OR_RETURN(std::vector<Interview> ivs,
                                RunPolicyInterviews(cx, o.candidates[c], DeriveSeed(seed, 10 + c)));
      for (std::size_t i = 0; i < ivs.size(); ++i) {
        if (d == 0) {
          (*pooled)[c].p.push_back(ivs[i].p_mci[static_cast<std::size_t>(o.k)]);
          (*pooled)[c].y.push_back(respondent.label(i));
        }
        if (o.path_budget > 0)
          (*paths)[o.candidates[c]].push_back(
              PathOf(ivs[i], m.model, test[i], respondent.label(i)));
      }
    }
  }
  return Status::Ok();
}

double Brier(const Pooled& pooled) {
  double sum = 0;
  for (std::size_t i = 0; i < pooled.p.size(); ++i)
    sum += (pooled.p[i] - pooled.y[i]) * (pooled.p[i] - pooled.y[i]);
  return pooled.p.empty() ? 0.0 : sum / static_cast<double>(pooled.p.size());
}

// The best AUC; ties to the simpler policy.
std::string Best(const std::vector<PolicyScore>& scores) {
  const PolicyScore* best = nullptr;
  for (const std::string& name : Servable())
    for (const PolicyScore& s : scores)
      if (s.policy == name && (best == nullptr || s.auc > best->auc)) best = &s;
  return best->policy;
}

}  // namespace

Result<PolicySelection> SelectPolicy(const EncodedCorpus& corpus,
                                     const std::vector<std::size_t>& people,
                                     const QuestionCatalogue& catalogue, const Encoder& encoder,
                                     std::size_t greeting, const PolicySelectionOptions& options,
                                     std::uint64_t seed, PolicyPaths* paths) {
  SCREENER_RETURN_IF_ERROR(Validate(corpus, people, options));
  PolicyPaths kept;
  const auto folds = Folds(corpus, people, options.folds, DeriveSeed(seed, 0));
  std::vector<Pooled> pooled(options.candidates.size());
  for (std::size_t f = 0; f < folds.size(); ++f) {
    std::vector<std::size_t> train;
    for (std::size_t g = 0; g < folds.size(); ++g)
      if (g != f) train.insert(train.end(), folds[g].begin(), folds[g].end());
    SCREENER_RETURN_IF_ERROR(RunFold(corpus, train, folds[f], catalogue, encoder, greeting, options,
                                     DeriveSeed(seed, 100 + f), &pooled, &kept));
  }
  if (paths != nullptr) *paths = std::move(kept);
  PolicySelection out;
  out.k = options.k;
  out.folds = options.folds;
  out.people = people.size();
  for (std::size_t c = 0; c < options.candidates.size(); ++c)
    out.scores.push_back(
        {options.candidates[c], RocAuc(pooled[c].p, pooled[c].y), Brier(pooled[c])});
  out.policy = Best(out.scores);
  return out;
}

}  // namespace screener
