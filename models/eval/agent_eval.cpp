#include "models/eval/agent_eval.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>
#include <unordered_map>

#include "common/random.h"
#include "common/stats.h"
#include "models/learn/classifier.h"
#include "models/learn/torch_threads.h"
#include "models/learn/versions.h"

namespace screener {
namespace {

using json = nlohmann::ordered_json;

struct SimEvalRow {
  std::string id;
  int label = 0;
  int turns = 0;
  double mse = 0, baseline_mse = 0, unseen = 0;
};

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

json MeanSdJson(const std::vector<double>& v) {
  const MeanSd m = Summarise(v);
  return {{"mean", m.mean}, {"sd", m.sd}};
}

struct RowKey {
  std::string policy;
  int k;
  bool operator<(const RowKey& o) const { return std::tie(policy, k) < std::tie(o.policy, o.k); }
};

struct SplitOutput {
  std::map<RowKey, BinaryMetrics> metrics;
  std::vector<std::vector<std::size_t>> episodes;  // agent T=max, per test participant
  int goodbye_early = 0;
  std::size_t asked = 0, unseen = 0;
  std::vector<std::pair<std::size_t, double>> ranked;  // question, AUC
  json training = json::array();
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

Result<SplitOutput> RunSplit(const Shared& sh, const Split& split, std::size_t split_index) {
  const EvaluationOptions& opt = *sh.options;
  const AgentPipelineOptions& po = opt.pipeline;
  const EncodedCorpus& corpus = *sh.corpus;
  const std::uint64_t split_seed = DeriveSeed(opt.splits.seed, split_index);
  SplitOutput out;
  const std::vector<int> test_y = corpus.Labels(split.test);

  // Classifier seed as in the baselines harness (DeriveSeed(split, 200 + c)).
  const auto& names = ClassifierNames();
  const std::size_t c = static_cast<std::size_t>(
      std::find(names.begin(), names.end(), po.classifier) - names.begin());
  SCREENER_ASSIGN_OR_RETURN(MciScorer scorer, FitScorer(corpus, split.train, po.classifier,
                                                        DeriveSeed(split_seed, 200 + c)));

  auto record = [&](const std::string& policy, int k, const std::vector<double>& p) {
    out.metrics[{policy, k}] = ComputeMetrics(p, test_y);
  };

  {  // corpus_all and corpus@k
    std::vector<double> all;
    for (std::size_t p : split.test)
      all.push_back(scorer.ProbabilityMci(corpus.ParticipantMean(p).data()));
    record("corpus_all", 0, all);
    for (int k : opt.ks) {
      std::vector<double> ps;
      for (std::size_t p : split.test) {
        const EncodedConversation& conv = corpus.participants[p].conversations.front();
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
        ps.push_back(scorer.ProbabilityMci(avg.data()));
      }
      record("corpus", k, ps);
    }
  }

  const std::size_t hidden = static_cast<std::size_t>(po.simulator.hidden);
  auto make_env = [&](int budget) {
    EnvironmentOptions eo = po.environment;
    eo.max_turns = budget;
    return DialogueEnvironment::Create(*sh.catalogue, scorer, corpus.dim, hidden, sh.greeting, eo);
  };
  std::vector<AgentParticipant> train;
  for (std::size_t p : split.train) {
    AgentParticipant ap;
    ap.env = sh.env_participants[p];
    ap.corpus_questions = sh.sequences[p];
    train.push_back(std::move(ap));
  }

  for (int budget : sh.budgets) {
    SCREENER_ASSIGN_OR_RETURN(DialogueEnvironment env, make_env(budget));
    AgentTrainReport rep;
    SCREENER_ASSIGN_OR_RETURN(
        QPolicy policy, TrainAgent(&env, train, po.dqn,
                                   DeriveSeed(split_seed, 300 + static_cast<std::uint64_t>(budget)),
                                   nullptr, &rep));
    out.training.push_back({{"split", split_index},
                            {"budget", budget},
                            {"pretrain_transitions", rep.pretrain_transitions},
                            {"episodes", rep.episodes},
                            {"steps", rep.steps},
                            {"updates", rep.updates},
                            {"seconds", rep.seconds},
                            {"steps_per_second", rep.steps / std::max(1e-9, rep.seconds)},
                            {"final_mean_return", rep.final_mean_return},
                            {"final_accuracy", rep.final_accuracy},
                            {"mean_loss_last", rep.mean_loss_last}});
    std::vector<double> finals;
    std::vector<std::vector<double>> histories;
    for (std::size_t p : split.test) {
      EpisodeTrace tr = RunGreedyEpisode(&env, policy, &sh.env_participants[p]);
      finals.push_back(tr.p_mci.back());
      if (budget == sh.max_k) {
        histories.push_back(tr.p_mci);
        if (tr.said_goodbye && static_cast<int>(tr.questions.size()) < budget) ++out.goodbye_early;
        for (std::size_t q : tr.questions) {
          ++out.asked;
          if (!sh.real_means[p].count(q)) ++out.unseen;
        }
        out.episodes.push_back(std::move(tr.questions));
      }
    }
    if (std::find(opt.ks.begin(), opt.ks.end(), budget) != opt.ks.end())
      record("rl_T", budget, finals);
    if (budget != sh.max_k) continue;
    for (int k : opt.ks) {
      std::vector<double> ps;
      for (const auto& h : histories) ps.push_back(AtTurn(h, k));
      record("pi", k, ps);
    }
    // The same agent with real responses where they exist.
    std::vector<std::vector<double>> real_hist;
    for (std::size_t p : split.test) {
      EnvParticipant ep = sh.env_participants[p];
      const RealMeans* rm = &sh.real_means[p];
      const std::size_t dim = corpus.dim;
      ep.real_response = [rm, dim](std::size_t q, float* o) {
        auto it = rm->find(q);
        if (it == rm->end()) return false;
        std::copy(it->second.begin(), it->second.begin() + static_cast<std::ptrdiff_t>(dim), o);
        return true;
      };
      real_hist.push_back(RunGreedyEpisode(&env, policy, &ep).p_mci);
    }
    for (int k : opt.ks) {
      std::vector<double> ps;
      for (const auto& h : real_hist) ps.push_back(AtTurn(h, k));
      record("pi_real", k, ps);
    }
  }

  // Random and ranked orders, run in an environment with budget max_k.
  SCREENER_ASSIGN_OR_RETURN(DialogueEnvironment env, make_env(sh.max_k));
  const std::size_t goodbye = sh.catalogue->goodbye_index();
  {
    Rng rng(DeriveSeed(split_seed, 400));
    std::vector<std::vector<double>> hist;
    for (std::size_t p : split.test) {
      env.Reset(&sh.env_participants[p]);
      while (!env.done()) {
        std::vector<std::size_t> allowed;
        for (std::size_t a = 0; a < env.num_actions(); ++a)
          if (env.mask()[a] && a != goodbye) allowed.push_back(a);
        env.Step(allowed.empty() ? goodbye : allowed[rng.Below(allowed.size())]);
      }
      hist.push_back(env.p_history());
    }
    for (int k : opt.ks) {
      std::vector<double> ps;
      for (const auto& h : hist) ps.push_back(AtTurn(h, k));
      record("random", k, ps);
    }
  }
  {
    const std::vector<int> train_y = corpus.Labels(split.train);
    for (std::size_t q = 0; q < sh.catalogue->size(); ++q) {
      if (q == goodbye) continue;
      std::vector<double> s;
      std::vector<int> y;
      for (std::size_t i = 0; i < split.train.size(); ++i) {
        auto it = sh.real_means[split.train[i]].find(q);
        if (it == sh.real_means[split.train[i]].end()) continue;
        s.push_back(scorer.ProbabilityMci(it->second.data()));
        y.push_back(train_y[i]);
      }
      const bool both =
          std::count(y.begin(), y.end(), 1) > 0 && std::count(y.begin(), y.end(), 0) > 0;
      out.ranked.emplace_back(q, both ? RocAuc(s, y) : 0.5);
    }
    std::stable_sort(out.ranked.begin(), out.ranked.end(),
                     [](const auto& a, const auto& b) { return a.second > b.second; });
    std::vector<std::vector<double>> hist;
    for (std::size_t p : split.test) {
      env.Reset(&sh.env_participants[p]);
      while (!env.done()) {
        std::size_t pick = goodbye;
        for (const auto& [q, auc] : out.ranked)
          if (env.mask()[q]) {
            pick = q;
            break;
          }
        env.Step(pick);
      }
      hist.push_back(env.p_history());
    }
    for (int k : opt.ks) {
      std::vector<double> ps;
      for (const auto& h : hist) ps.push_back(AtTurn(h, k));
      record("ranked", k, ps);
    }
  }
  return out;
}

}  // namespace

Result<std::string> RunEvaluation(const Corpus& corpus_in, const QuestionCatalogue& catalogue,
                                  const EvaluationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const AgentPipelineOptions& po = options.pipeline;
  if (options.ks.empty()) return Status::InvalidArgument("evaluate: no k values");
  for (int k : options.ks)
    if (k < 1 || k > 1000)
      return Status::InvalidArgument("evaluate: k out of range: " + std::to_string(k));
  SCREENER_RETURN_IF_ERROR(ValidateDqnOptions(po.dqn));
  if (po.classifier != "lr_l1" && po.classifier != "svm_l1" && po.classifier != "svm_l2")
    return Status::InvalidArgument(
        "evaluate: the agent's classifier must be linear (lr_l1, svm_l1, "
        "svm_l2), got '" +
        po.classifier + "'");
  auto progress = [&](const std::string& stage, int d, int t) {
    if (options.progress) options.progress(stage, d, t);
  };
  SCREENER_ASSIGN_OR_RETURN(std::size_t greeting, GreetingIndex(catalogue, po));
  SCREENER_ASSIGN_OR_RETURN(std::unique_ptr<Encoder> encoder, MakePipelineEncoder(po));
  SCREENER_ASSIGN_OR_RETURN(EncodedCorpus corpus,
                            EncodeCorpus(corpus_in, *encoder, [&](std::size_t d, std::size_t t) {
                              progress("encode", static_cast<int>(d), static_cast<int>(t));
                            }));
  const std::size_t n = corpus.participants.size();
  const std::size_t dim = corpus.dim;
  const std::vector<int> labels = corpus.Labels([&] {
    std::vector<std::size_t> all(n);
    for (std::size_t i = 0; i < n; ++i) all[i] = i;
    return all;
  }());
  SCREENER_ASSIGN_OR_RETURN(std::vector<Split> splits,
                            StratifiedShuffleSplits(labels, options.splits));

  // 1. Simulator evaluation: last conversation held out.
  SCREENER_ASSIGN_OR_RETURN(auto eval_sims,
                            TrainSimulators(
                                corpus, catalogue.size(), po,
                                [&](std::size_t p) {
                                  std::vector<std::size_t> keep;
                                  for (std::size_t i = 0;
                                       i + 1 < corpus.participants[p].conversations.size(); ++i)
                                    keep.push_back(i);
                                  return keep;
                                },
                                [&](int d, int t) { progress("simulator-eval", d, t); }));
  double target_var = 0;
  {
    const std::size_t rows = corpus.vectors.size() / dim;
    for (std::size_t j = 0; j < dim; ++j) {
      double m = 0, v = 0;
      for (std::size_t i = 0; i < rows; ++i) m += corpus.vector(i)[j];
      m /= rows;
      for (std::size_t i = 0; i < rows; ++i) v += std::pow(corpus.vector(i)[j] - m, 2);
      target_var += v / rows;
    }
    target_var /= dim;
  }
  std::vector<SimEvalRow> sim_rows;
  int single_conversation = 0;
  for (std::size_t p = 0; p < n; ++p) {
    const EncodedParticipant& part = corpus.participants[p];
    if (!eval_sims[p]) {
      ++single_conversation;
      continue;
    }
    // Per-question means of the training conversations.
    std::unordered_map<std::size_t, std::pair<std::vector<double>, int>> qmean;
    std::vector<double> overall(dim, 0.0);
    int n_train = 0;
    for (std::size_t c = 0; c + 1 < part.conversations.size(); ++c)
      for (const auto& t : part.conversations[c].turns) {
        if (!t.answered) continue;
        auto& [v, cnt] = qmean[t.question];
        v.resize(dim, 0.0);
        for (std::size_t j = 0; j < dim; ++j) {
          v[j] += corpus.vector(t.row)[j];
          overall[j] += corpus.vector(t.row)[j];
        }
        ++cnt;
        ++n_train;
      }
    SimEvalRow row;
    row.id = part.id;
    row.label = part.label;
    std::vector<float> pred(dim), base(dim);
    int unseen = 0;
    for (const auto& t : part.conversations.back().turns) {
      if (!t.answered) continue;
      eval_sims[p]->Predict(t.question, pred.data());
      auto it = qmean.find(t.question);
      if (it == qmean.end()) ++unseen;
      for (std::size_t j = 0; j < dim; ++j)
        base[j] = it != qmean.end() ? static_cast<float>(it->second.first[j] / it->second.second)
                                    : static_cast<float>(overall[j] / std::max(1, n_train));
      row.mse += TurnMse(pred.data(), corpus.vector(t.row), dim);
      row.baseline_mse += TurnMse(base.data(), corpus.vector(t.row), dim);
      ++row.turns;
    }
    if (row.turns == 0) continue;
    row.mse /= row.turns;
    row.baseline_mse /= row.turns;
    row.unseen = static_cast<double>(unseen) / row.turns;
    sim_rows.push_back(row);
  }
  eval_sims.clear();

  // 2. Simulators on every conversation, shared by all splits.
  SCREENER_ASSIGN_OR_RETURN(auto sims,
                            TrainSimulators(corpus, catalogue.size(), po, nullptr,
                                            [&](int d, int t) { progress("simulators", d, t); }));
  Shared sh;
  sh.catalogue = &catalogue;
  sh.corpus = &corpus;
  sh.options = &options;
  sh.greeting = greeting;
  sh.max_k = *std::max_element(options.ks.begin(), options.ks.end());
  sh.budgets = options.rl_budgets.empty() ? options.ks : options.rl_budgets;
  if (std::find(sh.budgets.begin(), sh.budgets.end(), sh.max_k) == sh.budgets.end())
    sh.budgets.push_back(sh.max_k);
  std::sort(sh.budgets.begin(), sh.budgets.end());
  sh.budgets.erase(std::unique(sh.budgets.begin(), sh.budgets.end()), sh.budgets.end());
  json sim_report = json::array();
  for (std::size_t p = 0; p < n; ++p) {
    EnvParticipant ep;
    ep.simulator = &*sims[p];
    ep.summary = SimulatorSummary(*sims[p], po, greeting);
    ep.label = corpus.participants[p].label;
    sh.env_participants.push_back(std::move(ep));
    sh.real_means.push_back(ComputeRealMeans(corpus, p));
    sh.sequences.push_back(CorpusQuestionSequences(corpus.participants[p], catalogue));
    const UserSimulatorReport& r = sims[p]->report();
    sim_report.push_back({{"participant", corpus.participants[p].id},
                          {"turns", r.turns},
                          {"epochs", r.epochs},
                          {"train_mse", r.train_mse},
                          {"holdout_mse", r.holdout_mse}});
  }

  // 3. Splits.
  std::vector<Result<SplitOutput>> outputs(splits.size(), Status::Internal("not run"));
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0};
  std::mutex mu;
  auto worker = [&] {
    TorchThreadsScope threads(1);
    for (std::size_t s = next++; s < splits.size(); s = next++) {
      outputs[s] = RunSplit(sh, splits[s], s);
      std::lock_guard<std::mutex> lock(mu);
      progress("splits", ++done, static_cast<int>(splits.size()));
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(1, po.threads); ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  for (auto& o : outputs) SCREENER_RETURN_IF_ERROR(o.status());

  // 4. The document.
  json doc;
  doc["format"] = "screener.evaluation/1";
  doc["versions"] = VersionsJson();
  doc["corpus_sha256"] = corpus_in.transcripts_sha256;
  doc["catalogue_sha256"] = catalogue.content_hash();
  doc["encoder_id"] = corpus.encoder_id;
  doc["options"] = json::parse(PipelineOptionsJson(po));
  doc["splits"] = {{"count", splits.size()},
                   {"test_fraction", options.splits.test_fraction},
                   {"seed", options.splits.seed}};
  doc["ks"] = options.ks;
  doc["rl_budgets"] = sh.budgets;
  doc["participants"] = n;
  doc["mci"] = std::count(labels.begin(), labels.end(), 1);
  doc["unlabelled_skipped"] = corpus.unlabelled_skipped;
  {
    json se;
    std::vector<double> mses, bases, unseen;
    json rows = json::array();
    for (const auto& r : sim_rows) {
      mses.push_back(r.mse);
      bases.push_back(r.baseline_mse);
      unseen.push_back(r.unseen);
      rows.push_back({{"participant", r.id},
                      {"label", r.label ? "MCI" : "NL"},
                      {"heldout_turns", r.turns},
                      {"mse", r.mse},
                      {"baseline_mse", r.baseline_mse},
                      {"unseen_share", r.unseen}});
    }
    const double mean_mse = Summarise(mses).mean, mean_base = Summarise(bases).mean;
    std::vector<double> sorted = mses;
    std::sort(sorted.begin(), sorted.end());
    se["participants_evaluated"] = sim_rows.size();
    se["skipped_single_conversation"] = single_conversation;
    se["mse"] = MeanSdJson(mses);
    se["median_mse"] = sorted.empty() ? 0.0 : sorted[sorted.size() / 2];
    se["baseline_mse"] = MeanSdJson(bases);
    se["target_variance"] = target_var;
    se["relative_to_variance"] = target_var > 0 ? mean_mse / target_var : 0.0;
    se["relative_to_baseline"] = mean_base > 0 ? mean_mse / mean_base : 0.0;
    se["unseen_question_share"] = MeanSdJson(unseen);
    se["per_participant"] = rows;
    doc["simulator_evaluation"] = se;
  }
  doc["simulators"] = sim_report;
  {
    std::map<RowKey, std::vector<BinaryMetrics>> by_row;
    for (auto& o : outputs)
      for (const auto& [key, m] : o.value().metrics) by_row[key].push_back(m);
    json rows = json::array();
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
        rows.push_back({{"policy", key.policy},
                        {"k", key.k},
                        {"auc", MeanSdJson(auc)},
                        {"sensitivity", MeanSdJson(sens)},
                        {"specificity", MeanSdJson(spec)},
                        {"f1", MeanSdJson(f1)},
                        {"per_split_auc", auc}});
      }
    doc["rows"] = rows;
  }
  {
    // Policy insight over every split's test episodes of the T = max agent.
    const std::vector<std::pair<int, int>> windows = {{1, 5}, {6, 10}, {11, 15}, {16, 20}};
    auto top = [&](int from, int to, std::size_t limit) {
      std::map<std::size_t, int> counts;
      for (auto& o : outputs)
        for (const auto& ep : o.value().episodes)
          for (int t = from; t <= to && t <= static_cast<int>(ep.size()); ++t)
            ++counts[ep[static_cast<std::size_t>(t - 1)]];
      std::vector<std::pair<std::size_t, int>> v(counts.begin(), counts.end());
      std::stable_sort(v.begin(), v.end(), [](auto& a, auto& b) { return a.second > b.second; });
      json arr = json::array();
      for (std::size_t i = 0; i < std::min(limit, v.size()); ++i) {
        const Question& q = catalogue.question(v[i].first);
        arr.push_back({{"question", q.id},
                       {"category", std::string(CategoryName(q.category))},
                       {"text", q.text},
                       {"count", v[i].second}});
      }
      return arr;
    };
    json pol;
    json win = json::array();
    for (auto [a, b] : windows)
      win.push_back(
          {{"turns", std::to_string(a) + "-" + std::to_string(b)}, {"top", top(a, b, 5)}});
    pol["windows"] = win;
    pol["last15_top10"] = top(std::max(1, sh.max_k - 14), sh.max_k, 10);
    std::size_t episodes = 0, total_len = 0, asked = 0, unseen = 0;
    int early = 0;
    for (auto& o : outputs) {
      for (const auto& ep : o.value().episodes) {
        ++episodes;
        total_len += ep.size();
      }
      early += o.value().goodbye_early;
      asked += o.value().asked;
      unseen += o.value().unseen;
    }
    pol["budget"] = sh.max_k;
    pol["episodes"] = episodes;
    pol["goodbye_early"] = early;
    pol["goodbye_early_rate"] = episodes ? static_cast<double>(early) / episodes : 0.0;
    pol["mean_length"] = episodes ? static_cast<double>(total_len) / episodes : 0.0;
    pol["unseen_question_rate"] = asked ? static_cast<double>(unseen) / asked : 0.0;
    doc["policy"] = pol;
    json ranked = json::array();
    const auto& r0 = outputs.front().value().ranked;
    for (std::size_t i = 0; i < std::min<std::size_t>(10, r0.size()); ++i)
      ranked.push_back({{"question", catalogue.question(r0[i].first).id}, {"auc", r0[i].second}});
    doc["ranked_order_split0_top10"] = ranked;
    json training = json::array();
    for (auto& o : outputs)
      for (const auto& t : o.value().training) training.push_back(t);
    doc["training"] = training;
  }
  doc["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return doc.dump(2) + "\n";
}

}  // namespace screener
