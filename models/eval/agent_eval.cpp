#include "models/eval/agent_eval.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <unordered_map>

#include "common/random.h"
#include "common/stats.h"
#include "models/eval/eval_common.h"
#include "models/eval/parallel_splits.h"
#include "models/learn/classifier.h"

namespace screener {
namespace {

// Mean real response of a participant to each question they answered.
using RealMeans = std::unordered_map<std::size_t, std::vector<float>>;

RealMeans ComputeRealMeans(const EncodedCorpus& corpus, std::size_t p) {
  RealMeans sums;
  std::unordered_map<std::size_t, int> counts;
  for (const auto& c : corpus.participants[p].conversations)
    for (const auto& t : c.turns) {
      if (!t.answered) continue;
      auto& v = sums[t.question];
      v.resize(corpus.dim, 0.0f);
      const float* x = corpus.vector(t.row);
      for (std::size_t j = 0; j < corpus.dim; ++j) v[j] += x[j];
      ++counts[t.question];
    }
  for (auto& [q, v] : sums)
    for (float& x : v) x /= static_cast<float>(counts[q]);
  return sums;
}

double TurnMse(const float* a, const float* b, std::size_t dim) {
  double s = 0;
  for (std::size_t j = 0; j < dim; ++j) s += (a[j] - b[j]) * double(a[j] - b[j]);
  return s / static_cast<double>(dim);
}

MeanSdStat Stat(const std::vector<double>& v) {
  const MeanSd m = Summarise(v);
  return {m.mean, m.sd};
}

struct RowKey {
  std::string policy;
  int k;
  bool operator<(const RowKey& o) const { return std::tie(policy, k) < std::tie(o.policy, o.k); }
};

struct AgentSplitOutput {
  std::map<RowKey, BinaryMetrics> metrics;
  std::vector<std::vector<std::size_t>> episodes;  // agent T=max, per test participant
  int goodbye_early = 0;
  std::size_t asked = 0, unseen = 0;
  std::vector<std::pair<std::size_t, double>> ranked;  // question, AUC
  std::vector<AgentTrainingRow> training;
};

struct Shared {
  const QuestionCatalogue* catalogue;
  const EncodedCorpus* corpus;
  const EvaluationOptions* options;
  std::size_t greeting;
  std::vector<EnvParticipant> env_participants;
  std::vector<RealMeans> real_means;
  std::vector<std::vector<std::vector<std::size_t>>> sequences;
  std::vector<int> budgets;
  int max_k;
};

// p at turn k of a p_mci history (index 0 = greeting); a shorter episode
// gives its last value.
double AtTurn(const std::vector<double>& history, int k) {
  return history[std::min<std::size_t>(static_cast<std::size_t>(k), history.size() - 1)];
}

// ------------------------------------------------------------ one split
// What every stage of one split reads, and the output it adds rows to.
struct SplitContext {
  const Shared* sh;
  const Split* split;
  std::size_t index;
  std::uint64_t seed;
  const MciScorer* scorer;
  std::vector<int> test_y;
  AgentSplitOutput* out;

  void Record(const std::string& policy, int k, const std::vector<double>& p) const {
    out->metrics[{policy, k}] = ComputeMetrics(p, test_y);
  }
  // One row per k from each test participant's p_mci history at turn k.
  void RecordAtEveryK(const std::string& policy,
                      const std::vector<std::vector<double>>& histories) const {
    for (int k : sh->options->ks) {
      std::vector<double> ps(histories.size());
      for (std::size_t i = 0; i < histories.size(); ++i) ps[i] = AtTurn(histories[i], k);
      Record(policy, k, ps);
    }
  }
  Result<DialogueEnvironment> MakeEnv(int budget) const {
    const AgentPipelineOptions& po = sh->options->pipeline;
    EnvironmentOptions eo = po.environment;
    eo.max_turns = budget;
    return DialogueEnvironment::Create(*sh->catalogue, *scorer, sh->corpus->dim,
                                       static_cast<std::size_t>(po.simulator.hidden), sh->greeting,
                                       eo);
  }
};

// Classifier seed as in the baselines harness (DeriveSeed(split, 200 + c)).
Result<MciScorer> FitSplitScorer(const Shared& sh, const Split& split, std::uint64_t split_seed) {
  const std::string& classifier = sh.options->pipeline.classifier;
  const auto& names = ClassifierNames();
  const std::size_t c =
      static_cast<std::size_t>(std::find(names.begin(), names.end(), classifier) - names.begin());
  return FitScorer(*sh.corpus, split.train, classifier, DeriveSeed(split_seed, 200 + c));
}

// The mean of the answered responses among the greeting and the first k real
// questions of a conversation.
std::vector<float> CorpusPrefixMean(const Shared& sh, const EncodedConversation& conv, int k) {
  const EncodedCorpus& corpus = *sh.corpus;
  std::vector<double> sum(corpus.dim, 0.0);
  int n = 0, asked = 0;
  for (std::size_t i = 0; i < conv.turns.size(); ++i) {
    const EncodedTurn& t = conv.turns[i];
    const bool greeting =
        i == 0 && sh.catalogue->question(t.question).category == Category::kGreetings;
    if (!greeting && asked++ >= k) break;
    if (!t.answered) continue;
    const float* v = corpus.vector(t.row);
    for (std::size_t j = 0; j < corpus.dim; ++j) sum[j] += v[j];
    ++n;
  }
  std::vector<float> avg(corpus.dim, 0.0f);
  for (std::size_t j = 0; j < corpus.dim && n; ++j) avg[j] = static_cast<float>(sum[j] / n);
  return avg;
}

// corpus_all and corpus@k.
void RunCorpusRows(const SplitContext& cx) {
  const EncodedCorpus& corpus = *cx.sh->corpus;
  std::vector<double> all;
  for (std::size_t p : cx.split->test)
    all.push_back(cx.scorer->ProbabilityMci(corpus.ParticipantMean(p).data()));
  cx.Record("corpus_all", 0, all);
  for (int k : cx.sh->options->ks) {
    std::vector<double> ps;
    for (std::size_t p : cx.split->test) {
      const std::vector<float> avg =
          CorpusPrefixMean(*cx.sh, corpus.participants[p].conversations.front(), k);
      ps.push_back(cx.scorer->ProbabilityMci(avg.data()));
    }
    cx.Record("corpus", k, ps);
  }
}

std::vector<AgentParticipant> TrainingParticipants(const Shared& sh, const Split& split) {
  std::vector<AgentParticipant> train;
  for (std::size_t p : split.train) {
    AgentParticipant ap;
    ap.env = sh.env_participants[p];
    ap.corpus_questions = sh.sequences[p];
    train.push_back(std::move(ap));
  }
  return train;
}

AgentTrainingRow TrainingRow(std::size_t split, int budget, const AgentTrainReport& rep) {
  AgentTrainingRow r;
  r.split = split;
  r.budget = budget;
  r.pretrain_transitions = rep.pretrain_transitions;
  r.episodes = rep.episodes;
  r.steps = rep.steps;
  r.updates = rep.updates;
  r.seconds = rep.seconds;
  r.steps_per_second = rep.steps / std::max(1e-9, rep.seconds);
  r.final_mean_return = rep.final_mean_return;
  r.final_accuracy = rep.final_accuracy;
  r.mean_loss_last = rep.mean_loss_last;
  return r;
}

// The T = max agent with real responses where the participant gave them.
void RunPiReal(const SplitContext& cx, DialogueEnvironment* env, const QPolicy& policy) {
  std::vector<std::vector<double>> real_hist;
  for (std::size_t p : cx.split->test) {
    EnvParticipant ep = cx.sh->env_participants[p];
    const RealMeans* rm = &cx.sh->real_means[p];
    const std::size_t dim = cx.sh->corpus->dim;
    ep.real_response = [rm, dim](std::size_t q, float* o) {
      auto it = rm->find(q);
      if (it == rm->end()) return false;
      std::copy(it->second.begin(), it->second.begin() + static_cast<std::ptrdiff_t>(dim), o);
      return true;
    };
    real_hist.push_back(RunGreedyEpisode(env, policy, &ep).p_mci);
  }
  cx.RecordAtEveryK("pi_real", real_hist);
}

// Keeps the T = max agent's test episodes for the policy summary.
void RecordMaxEpisode(const SplitContext& cx, std::size_t p, int budget, EpisodeTrace* tr) {
  AgentSplitOutput& out = *cx.out;
  if (tr->said_goodbye && static_cast<int>(tr->questions.size()) < budget) ++out.goodbye_early;
  for (std::size_t q : tr->questions) {
    ++out.asked;
    if (!cx.sh->real_means[p].count(q)) ++out.unseen;
  }
  out.episodes.push_back(std::move(tr->questions));
}

// rl_T for one budget; for T = max also pi@k and pi_real@k.
Status RunBudget(const SplitContext& cx, const std::vector<AgentParticipant>& train, int budget) {
  const Shared& sh = *cx.sh;
  SCREENER_ASSIGN_OR_RETURN(DialogueEnvironment env, cx.MakeEnv(budget));
  AgentTrainReport rep;
  SCREENER_ASSIGN_OR_RETURN(
      QPolicy policy,
      TrainAgent(&env, train, sh.options->pipeline.dqn,
                 DeriveSeed(cx.seed, 300 + static_cast<std::uint64_t>(budget)), nullptr, &rep));
  cx.out->training.push_back(TrainingRow(cx.index, budget, rep));
  const bool is_max = budget == sh.max_k;
  std::vector<double> finals;
  std::vector<std::vector<double>> histories;
  for (std::size_t p : cx.split->test) {
    EpisodeTrace tr = RunGreedyEpisode(&env, policy, &sh.env_participants[p]);
    finals.push_back(tr.p_mci.back());
    if (!is_max) continue;
    histories.push_back(tr.p_mci);
    RecordMaxEpisode(cx, p, budget, &tr);
  }
  const std::vector<int>& ks = sh.options->ks;
  if (std::find(ks.begin(), ks.end(), budget) != ks.end()) cx.Record("rl_T", budget, finals);
  if (!is_max) return Status::Ok();
  cx.RecordAtEveryK("pi", histories);
  RunPiReal(cx, &env, policy);
  return Status::Ok();
}

// random@k: uniformly random allowed questions (never goodbye).
void RunRandomOrder(const SplitContext& cx, DialogueEnvironment* env) {
  const std::size_t goodbye = cx.sh->catalogue->goodbye_index();
  Rng rng(DeriveSeed(cx.seed, 400));
  std::vector<std::vector<double>> hist;
  for (std::size_t p : cx.split->test) {
    env->Reset(&cx.sh->env_participants[p]);
    while (!env->done()) {
      std::vector<std::size_t> allowed;
      for (std::size_t a = 0; a < env->num_actions(); ++a)
        if (env->mask()[a] && a != goodbye) allowed.push_back(a);
      env->Step(allowed.empty() ? goodbye : allowed[rng.Below(allowed.size())]);
    }
    hist.push_back(env->p_history());
  }
  cx.RecordAtEveryK("random", hist);
}

// Questions by univariate AUC on the training split (the scorer on each
// training participant's mean real response to the question), best first.
std::vector<std::pair<std::size_t, double>> RankQuestions(const SplitContext& cx) {
  const Shared& sh = *cx.sh;
  const Split& split = *cx.split;
  const std::size_t goodbye = sh.catalogue->goodbye_index();
  const std::vector<int> train_y = sh.corpus->Labels(split.train);
  std::vector<std::pair<std::size_t, double>> ranked;
  for (std::size_t q = 0; q < sh.catalogue->size(); ++q) {
    if (q == goodbye) continue;
    std::vector<double> s;
    std::vector<int> y;
    for (std::size_t i = 0; i < split.train.size(); ++i) {
      auto it = sh.real_means[split.train[i]].find(q);
      if (it == sh.real_means[split.train[i]].end()) continue;
      s.push_back(cx.scorer->ProbabilityMci(it->second.data()));
      y.push_back(train_y[i]);
    }
    const bool both =
        std::count(y.begin(), y.end(), 1) > 0 && std::count(y.begin(), y.end(), 0) > 0;
    ranked.emplace_back(q, both ? RocAuc(s, y) : 0.5);
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  return ranked;
}

// ranked@k: the first allowed question of the ranked order, every turn.
void RunRankedOrder(const SplitContext& cx, DialogueEnvironment* env) {
  cx.out->ranked = RankQuestions(cx);
  const std::size_t goodbye = cx.sh->catalogue->goodbye_index();
  std::vector<std::vector<double>> hist;
  for (std::size_t p : cx.split->test) {
    env->Reset(&cx.sh->env_participants[p]);
    while (!env->done()) {
      std::size_t pick = goodbye;
      for (const auto& [q, auc] : cx.out->ranked)
        if (env->mask()[q]) {
          pick = q;
          break;
        }
      env->Step(pick);
    }
    hist.push_back(env->p_history());
  }
  cx.RecordAtEveryK("ranked", hist);
}

Result<AgentSplitOutput> RunSplit(const Shared& sh, const Split& split, std::size_t split_index) {
  AgentSplitOutput out;
  const std::uint64_t split_seed = DeriveSeed(sh.options->splits.seed, split_index);
  SCREENER_ASSIGN_OR_RETURN(MciScorer scorer, FitSplitScorer(sh, split, split_seed));
  const SplitContext cx{
      &sh, &split, split_index, split_seed, &scorer, sh.corpus->Labels(split.test), &out};
  RunCorpusRows(cx);
  const std::vector<AgentParticipant> train = TrainingParticipants(sh, split);
  for (int budget : sh.budgets) SCREENER_RETURN_IF_ERROR(RunBudget(cx, train, budget));
  // Random and ranked orders, run in an environment with budget max_k.
  SCREENER_ASSIGN_OR_RETURN(DialogueEnvironment env, cx.MakeEnv(sh.max_k));
  RunRandomOrder(cx, &env);
  RunRankedOrder(cx, &env);
  return out;
}

// ------------------------------------------------------------ the evaluation
Status ValidateEvaluationOptions(const EvaluationOptions& options) {
  const AgentPipelineOptions& po = options.pipeline;
  if (options.ks.empty()) return Status::InvalidArgument("evaluate: no k values");
  for (int k : options.ks)
    if (k < 1 || k > 1000)
      return Status::InvalidArgument("evaluate: k out of range: " + std::to_string(k));
  SCREENER_RETURN_IF_ERROR(ValidateDqnOptions(po.dqn));
  return RequireLinearClassifier(po.classifier);
}

using StageProgressFn = std::function<void(const std::string&, int, int)>;

std::vector<int> AllLabels(const EncodedCorpus& corpus) {
  std::vector<std::size_t> all(corpus.participants.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return corpus.Labels(all);
}

// Mean over dimensions of the per-dimension variance of every response vector.
double TargetVariance(const EncodedCorpus& corpus) {
  const std::size_t dim = corpus.dim;
  const std::size_t rows = corpus.vectors.size() / dim;
  double target_var = 0;
  for (std::size_t j = 0; j < dim; ++j) {
    double m = 0, v = 0;
    for (std::size_t i = 0; i < rows; ++i) m += corpus.vector(i)[j];
    m /= rows;
    for (std::size_t i = 0; i < rows; ++i) v += std::pow(corpus.vector(i)[j] - m, 2);
    target_var += v / rows;
  }
  return target_var / dim;
}

// Per-question mean responses of a participant's training conversations (all
// but the last), and the overall mean for questions never answered there.
struct TrainingMeans {
  std::unordered_map<std::size_t, std::pair<std::vector<double>, int>> by_question;
  std::vector<double> overall;
  int turns = 0;
};

TrainingMeans ComputeTrainingMeans(const EncodedCorpus& corpus, const EncodedParticipant& part) {
  const std::size_t dim = corpus.dim;
  TrainingMeans tm;
  tm.overall.assign(dim, 0.0);
  for (std::size_t c = 0; c + 1 < part.conversations.size(); ++c)
    for (const auto& t : part.conversations[c].turns) {
      if (!t.answered) continue;
      auto& [v, cnt] = tm.by_question[t.question];
      v.resize(dim, 0.0);
      for (std::size_t j = 0; j < dim; ++j) {
        v[j] += corpus.vector(t.row)[j];
        tm.overall[j] += corpus.vector(t.row)[j];
      }
      ++cnt;
      ++tm.turns;
    }
  return tm;
}

// The simulator (trained on all but the last conversation) against the
// per-question-mean baseline on the last conversation; nullopt when that has
// no answered turn.
std::optional<SimulatorEvalParticipant> EvaluateHeldOut(const EncodedCorpus& corpus,
                                                        const EncodedParticipant& part,
                                                        const UserSimulator& sim) {
  const std::size_t dim = corpus.dim;
  const TrainingMeans tm = ComputeTrainingMeans(corpus, part);
  SimulatorEvalParticipant row;
  row.participant = part.id;
  row.mci = part.label != 0;
  std::vector<float> pred(dim), base(dim);
  int unseen = 0;
  for (const auto& t : part.conversations.back().turns) {
    if (!t.answered) continue;
    sim.Predict(t.question, pred.data());
    auto it = tm.by_question.find(t.question);
    if (it == tm.by_question.end()) ++unseen;
    for (std::size_t j = 0; j < dim; ++j)
      base[j] = it != tm.by_question.end()
                    ? static_cast<float>(it->second.first[j] / it->second.second)
                    : static_cast<float>(tm.overall[j] / std::max(1, tm.turns));
    row.mse += TurnMse(pred.data(), corpus.vector(t.row), dim);
    row.baseline_mse += TurnMse(base.data(), corpus.vector(t.row), dim);
    ++row.heldout_turns;
  }
  if (row.heldout_turns == 0) return std::nullopt;
  row.mse /= row.heldout_turns;
  row.baseline_mse /= row.heldout_turns;
  row.unseen_share = static_cast<double>(unseen) / row.heldout_turns;
  return row;
}

SimulatorEvaluation SummariseSimulatorEvaluation(std::vector<SimulatorEvalParticipant> rows,
                                                 int single_conversation, double target_var) {
  SimulatorEvaluation se;
  std::vector<double> mses, bases, unseen;
  for (const auto& r : rows) {
    mses.push_back(r.mse);
    bases.push_back(r.baseline_mse);
    unseen.push_back(r.unseen_share);
  }
  const double mean_mse = Summarise(mses).mean, mean_base = Summarise(bases).mean;
  std::vector<double> sorted = mses;
  std::sort(sorted.begin(), sorted.end());
  se.participants_evaluated = rows.size();
  se.skipped_single_conversation = single_conversation;
  se.mse = Stat(mses);
  se.median_mse = sorted.empty() ? 0.0 : sorted[sorted.size() / 2];
  se.baseline_mse = Stat(bases);
  se.target_variance = target_var;
  se.relative_to_variance = target_var > 0 ? mean_mse / target_var : 0.0;
  se.relative_to_baseline = mean_base > 0 ? mean_mse / mean_base : 0.0;
  se.unseen_question_share = Stat(unseen);
  se.per_participant = std::move(rows);
  return se;
}

// Stage 1: simulators trained on all but the last conversation predict it.
Result<SimulatorEvaluation> EvaluateSimulators(const EncodedCorpus& corpus,
                                               const QuestionCatalogue& catalogue,
                                               const AgentPipelineOptions& po,
                                               const StageProgressFn& progress) {
  auto all_but_last = [&](std::size_t p) {
    std::vector<std::size_t> keep;
    for (std::size_t i = 0; i + 1 < corpus.participants[p].conversations.size(); ++i)
      keep.push_back(i);
    return keep;
  };
  SCREENER_ASSIGN_OR_RETURN(
      auto sims, TrainSimulators(corpus, catalogue.size(), po, all_but_last,
                                 [&](int d, int t) { progress("simulator-eval", d, t); }));
  std::vector<SimulatorEvalParticipant> rows;
  int single_conversation = 0;
  for (std::size_t p = 0; p < corpus.participants.size(); ++p) {
    if (!sims[p]) {
      ++single_conversation;
      continue;
    }
    auto row = EvaluateHeldOut(corpus, corpus.participants[p], *sims[p]);
    if (row) rows.push_back(std::move(*row));
  }
  return SummariseSimulatorEvaluation(std::move(rows), single_conversation, TargetVariance(corpus));
}

// The budgets agents are trained for: rl_budgets (default every k) and max k.
std::vector<int> Budgets(const EvaluationOptions& options, int max_k) {
  std::vector<int> budgets = options.rl_budgets.empty() ? options.ks : options.rl_budgets;
  if (std::find(budgets.begin(), budgets.end(), max_k) == budgets.end()) budgets.push_back(max_k);
  std::sort(budgets.begin(), budgets.end());
  budgets.erase(std::unique(budgets.begin(), budgets.end()), budgets.end());
  return budgets;
}

// Stage 2: what every split shares, from simulators on every conversation.
Shared MakeShared(const EncodedCorpus& corpus, const QuestionCatalogue& catalogue,
                  const EvaluationOptions& options, std::size_t greeting,
                  const std::vector<std::optional<UserSimulator>>& sims) {
  Shared sh;
  sh.catalogue = &catalogue;
  sh.corpus = &corpus;
  sh.options = &options;
  sh.greeting = greeting;
  sh.max_k = *std::max_element(options.ks.begin(), options.ks.end());
  sh.budgets = Budgets(options, sh.max_k);
  for (std::size_t p = 0; p < corpus.participants.size(); ++p) {
    EnvParticipant ep;
    ep.simulator = &*sims[p];
    ep.summary = SimulatorSummary(*sims[p], options.pipeline, greeting);
    ep.label = corpus.participants[p].label;
    sh.env_participants.push_back(std::move(ep));
    sh.real_means.push_back(ComputeRealMeans(corpus, p));
    sh.sequences.push_back(CorpusQuestionSequences(corpus.participants[p], catalogue));
  }
  return sh;
}

std::vector<SimulatorFit> SimulatorFits(const EncodedCorpus& corpus,
                                        const std::vector<std::optional<UserSimulator>>& sims) {
  std::vector<SimulatorFit> fits;
  for (std::size_t p = 0; p < corpus.participants.size(); ++p) {
    const UserSimulatorReport& r = sims[p]->report();
    fits.push_back({corpus.participants[p].id, r.turns, r.epochs, r.train_mse, r.holdout_mse});
  }
  return fits;
}

// Stage 3: every split on options.pipeline.threads workers.
Result<std::vector<AgentSplitOutput>> RunAllSplits(const Shared& sh,
                                                   const std::vector<Split>& splits,
                                                   const StageProgressFn& progress) {
  return RunSplitsInParallel<AgentSplitOutput>(
      splits.size(), sh.options->pipeline.threads,
      [&](std::size_t s) { return RunSplit(sh, splits[s], s); },
      [&](int done, int total) { progress("splits", done, total); });
}

// Stage 4a: the rows, mean and sd over splits, in policy order.
std::vector<EvaluationRow> AggregateRows(const std::vector<AgentSplitOutput>& outputs) {
  std::map<RowKey, std::vector<BinaryMetrics>> by_row;
  for (const auto& o : outputs)
    for (const auto& [key, m] : o.metrics) by_row[key].push_back(m);
  std::vector<EvaluationRow> rows;
  const std::vector<std::string> order = {"corpus_all", "corpus", "rl_T",  "pi",
                                          "pi_real",    "random", "ranked"};
  for (const std::string& policy : order)
    for (const auto& [key, ms] : by_row) {
      if (key.policy != policy) continue;
      std::vector<double> auc, sens, spec, f1;
      for (const auto& m : ms) {
        auc.push_back(m.auc);
        sens.push_back(m.sensitivity);
        spec.push_back(m.specificity);
        f1.push_back(m.f1);
      }
      rows.push_back({key.policy, key.k, Stat(auc), Stat(sens), Stat(spec), Stat(f1), auc});
    }
  return rows;
}

// The `limit` questions asked most often at turns from..to of the T = max
// agent's test episodes.
std::vector<QuestionCount> TopQuestions(const std::vector<AgentSplitOutput>& outputs,
                                        const QuestionCatalogue& catalogue, int from, int to,
                                        std::size_t limit) {
  std::map<std::size_t, int> counts;
  for (const auto& o : outputs)
    for (const auto& ep : o.episodes)
      for (int t = from; t <= to && t <= static_cast<int>(ep.size()); ++t)
        ++counts[ep[static_cast<std::size_t>(t - 1)]];
  std::vector<std::pair<std::size_t, int>> v(counts.begin(), counts.end());
  std::stable_sort(v.begin(), v.end(), [](auto& a, auto& b) { return a.second > b.second; });
  std::vector<QuestionCount> top;
  for (std::size_t i = 0; i < std::min(limit, v.size()); ++i) {
    const Question& q = catalogue.question(v[i].first);
    top.push_back({q.id, std::string(CategoryName(q.category)), q.text, v[i].second});
  }
  return top;
}

// Stage 4b: policy insight over every split's test episodes of the T = max agent.
PolicySummary SummarisePolicy(const std::vector<AgentSplitOutput>& outputs,
                              const QuestionCatalogue& catalogue, int max_k) {
  PolicySummary pol;
  const std::vector<std::pair<int, int>> windows = {{1, 5}, {6, 10}, {11, 15}, {16, 20}};
  for (auto [a, b] : windows)
    pol.windows.push_back(
        {std::to_string(a) + "-" + std::to_string(b), TopQuestions(outputs, catalogue, a, b, 5)});
  pol.last15_top10 = TopQuestions(outputs, catalogue, std::max(1, max_k - 14), max_k, 10);
  std::size_t total_len = 0, asked = 0, unseen = 0;
  for (const auto& o : outputs) {
    for (const auto& ep : o.episodes) {
      ++pol.episodes;
      total_len += ep.size();
    }
    pol.goodbye_early += o.goodbye_early;
    asked += o.asked;
    unseen += o.unseen;
  }
  const std::size_t episodes = pol.episodes;
  pol.budget = max_k;
  pol.goodbye_early_rate = episodes ? static_cast<double>(pol.goodbye_early) / episodes : 0.0;
  pol.mean_length = episodes ? static_cast<double>(total_len) / episodes : 0.0;
  pol.unseen_question_rate = asked ? static_cast<double>(unseen) / asked : 0.0;
  return pol;
}

// Stage 4c: split 0's ranked order (top 10) and every agent's training.
void AddRankingAndTraining(const std::vector<AgentSplitOutput>& outputs,
                           const QuestionCatalogue& catalogue, EvaluationResult* r) {
  const auto& r0 = outputs.front().ranked;
  for (std::size_t i = 0; i < std::min<std::size_t>(10, r0.size()); ++i)
    r->ranked_order_split0_top10.push_back({catalogue.question(r0[i].first).id, r0[i].second});
  for (const auto& o : outputs)
    r->training.insert(r->training.end(), o.training.begin(), o.training.end());
}

EvaluationResult Provenance(const Corpus& corpus_in, const QuestionCatalogue& catalogue,
                            const EncodedCorpus& corpus, const EvaluationOptions& options,
                            std::size_t split_count) {
  EvaluationResult r;
  FillProvenance(corpus_in, catalogue, corpus, options.pipeline, options.splits, split_count,
                 options.ks, &r);
  r.unlabelled_skipped = corpus.unlabelled_skipped;
  return r;
}

}  // namespace

Result<EvaluationResult> RunEvaluation(const Corpus& corpus_in, const QuestionCatalogue& catalogue,
                                       const EvaluationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const AgentPipelineOptions& po = options.pipeline;
  SCREENER_RETURN_IF_ERROR(ValidateEvaluationOptions(options));
  const StageProgressFn progress = [&](const std::string& stage, int d, int t) {
    if (options.progress) options.progress(stage, d, t);
  };
  SCREENER_ASSIGN_OR_RETURN(std::size_t greeting, GreetingIndex(catalogue, po));
  SCREENER_ASSIGN_OR_RETURN(std::unique_ptr<Encoder> encoder, MakePipelineEncoder(po));
  SCREENER_ASSIGN_OR_RETURN(EncodedCorpus corpus,
                            EncodeCorpus(corpus_in, *encoder, [&](std::size_t d, std::size_t t) {
                              progress("encode", static_cast<int>(d), static_cast<int>(t));
                            }));
  SCREENER_ASSIGN_OR_RETURN(std::vector<Split> splits,
                            StratifiedShuffleSplits(AllLabels(corpus), options.splits));
  SCREENER_ASSIGN_OR_RETURN(SimulatorEvaluation sim_eval,
                            EvaluateSimulators(corpus, catalogue, po, progress));
  SCREENER_ASSIGN_OR_RETURN(auto sims,
                            TrainSimulators(corpus, catalogue.size(), po, nullptr,
                                            [&](int d, int t) { progress("simulators", d, t); }));
  const Shared sh = MakeShared(corpus, catalogue, options, greeting, sims);
  SCREENER_ASSIGN_OR_RETURN(std::vector<AgentSplitOutput> outputs,
                            RunAllSplits(sh, splits, progress));

  EvaluationResult r = Provenance(corpus_in, catalogue, corpus, options, splits.size());
  r.rl_budgets = sh.budgets;
  r.simulator_evaluation = std::move(sim_eval);
  r.simulators = SimulatorFits(corpus, sims);
  r.rows = AggregateRows(outputs);
  r.policy = SummarisePolicy(outputs, catalogue, sh.max_k);
  AddRankingAndTraining(outputs, catalogue, &r);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace screener
