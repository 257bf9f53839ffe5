#include "models/trainer/agent_pipeline.h"

#include <atomic>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "common/hash.h"
#include "common/random.h"
#include "models/learn/torch_threads.h"
#include "models/text/any_encoder.h"
#include "models/trainer/user_simulator_trainer.h"

namespace screener {

Result<AgentPipelineOptions> PipelineProfile(std::string_view name) {
  AgentPipelineOptions o;
  o.encoder.kind = "lexical";
  o.profile = std::string(name);
  // One minibatch update per two environment steps and 500 pre-training
  // updates keep `evaluate` on the default cohort (100 agents: 10 splits x
  // 10 budgets) within 20 minutes on 2 cores (docs/benchmarks.md).
  o.dqn.train_every = 2;
  o.dqn.pretrain_updates = 500;
  if (name == "default") return o;
  if (name == "quick") {
    o.simulator.hidden = 64;
    o.simulator.max_epochs = 80;
    o.simulator.patience = 10;
    o.dqn.hidden = 64;
    o.dqn.train_every = 1;
    o.dqn.episodes_per_participant = 4;
    o.dqn.pretrain_updates = 100;
    o.dqn.replay_capacity = 5000;
    o.dqn.learning_rate = 1e-3;
    return o;
  }
  if (name == "paper") {
    o.dqn.train_every = 1;
    o.dqn.episodes_per_participant = 100;
    o.dqn.pretrain_updates = 5000;
    o.dqn.replay_capacity = 50000;
    return o;
  }
  return Status::InvalidArgument("unknown profile '" + std::string(name) +
                                 "' (known: quick, default, paper)");
}

std::string PipelineOptionsJson(const AgentPipelineOptions& o) {
  nlohmann::ordered_json j;
  j["profile"] = o.profile;
  j["encoder"] = o.encoder.kind;
  j["classifier"] = o.classifier;
  j["greeting"] = o.greeting_id;
  j["summary_column"] = o.summary == SummaryColumn::kGreeting ? "greeting" : "first";
  j["seed"] = o.seed;
  j["simulator"] = {{"hidden", o.simulator.hidden},
                    {"max_epochs", o.simulator.max_epochs},
                    {"learning_rate", o.simulator.learning_rate},
                    {"l2", o.simulator.l2},
                    {"holdout_fraction", o.simulator.holdout_fraction},
                    {"patience", o.simulator.patience},
                    {"batch_size", o.simulator.batch_size}};
  const EnvironmentOptions& e = o.environment;
  j["environment"] = {
      {"max_turns", e.max_turns},           {"confidence_threshold", e.confidence_threshold},
      {"step_penalty", e.step_penalty},     {"tau_penalty", e.tau_penalty},
      {"correct_reward", e.correct_reward}, {"wrong_reward", e.wrong_reward},
      {"policy_mask", e.policy_mask},       {"no_repeat", e.no_repeat}};
  const DqnOptions& d = o.dqn;
  j["dqn"] = {{"hidden", d.hidden},
              {"gamma", d.gamma},
              {"learning_rate", d.learning_rate},
              {"batch_size", d.batch_size},
              {"replay_capacity", d.replay_capacity},
              {"target_sync_episodes", d.target_sync_episodes},
              {"epsilon_start", d.epsilon_start},
              {"epsilon_end", d.epsilon_end},
              {"epsilon_decay_fraction", d.epsilon_decay_fraction},
              {"episodes_per_participant", d.episodes_per_participant},
              {"interleave", d.interleave},
              {"pretrain_updates", d.pretrain_updates},
              {"pretrain_sync_updates", d.pretrain_sync_updates},
              {"train_every", d.train_every},
              {"reward_scale", d.reward_scale},
              {"huber", d.huber},
              {"masking", std::string(MaskingName(d.masking))}};
  return j.dump();
}

std::uint64_t SimulatorSeed(std::uint64_t seed, std::string_view participant_id) {
  return DeriveSeed(DeriveSeed(seed, 0x5133), Fnv1a64(participant_id));
}

Result<std::vector<std::optional<UserSimulator>>> TrainSimulators(
    const EncodedCorpus& corpus, std::size_t num_questions, const AgentPipelineOptions& options,
    const std::function<std::vector<std::size_t>(std::size_t)>& conversations,
    const std::function<void(int, int)>& progress) {
  const std::size_t n = corpus.participants.size();
  std::vector<std::optional<UserSimulator>> out(n);
  std::vector<Status> errors(n);
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0};
  std::mutex progress_mu;
  auto worker = [&] {
    TorchThreadsScope threads(1);
    for (std::size_t p = next++; p < n; p = next++) {
      std::vector<std::size_t> qs;
      std::vector<float> ys;
      const std::vector<std::size_t> convs =
          conversations ? conversations(p) : std::vector<std::size_t>{};
      if (!conversations || !convs.empty()) corpus.SimulatorData(p, convs, &qs, &ys);
      if (!qs.empty()) {
        Result<UserSimulator> sim =
            TrainUserSimulator(qs, ys, num_questions, corpus.dim, options.simulator,
                               SimulatorSeed(options.seed, corpus.participants[p].id));
        if (sim.ok()) {
          out[p] = std::move(sim).value();
        } else {
          errors[p] =
              Status(sim.status().code(), "simulator of participant " + corpus.participants[p].id +
                                              ": " + sim.status().message());
        }
      }
      const int d = ++done;
      if (progress) {
        std::lock_guard<std::mutex> lock(progress_mu);
        progress(d, static_cast<int>(n));
      }
    }
  };
  const int threads = std::max(1, options.threads);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  for (const Status& s : errors) SCREENER_RETURN_IF_ERROR(s);
  return out;
}

std::vector<float> SimulatorSummary(const UserSimulator& sim, const AgentPipelineOptions& options,
                                    std::size_t greeting) {
  return sim.FirstLayerSummary(options.summary == SummaryColumn::kGreeting ? greeting : 0);
}

Result<MciScorer> MciScorerFromFitted(const Standardizer& standardizer,
                                      const Classifier& classifier) {
  SCREENER_ASSIGN_OR_RETURN(LinearExport lin, classifier.ExportLinear());
  const std::size_t n = lin.weights.size();
  if (standardizer.mean().size() != n || standardizer.sd().size() != n)
    return Status::InvalidArgument("MCI scorer: standardizer has " +
                                   std::to_string(standardizer.mean().size()) +
                                   " columns, classifier " + std::to_string(n));
  MciScorer::Parts s;
  s.kind = classifier.name();
  s.weights.assign(n, 0.0);
  s.bias = lin.bias;
  for (std::size_t j = 0; j < n; ++j) {
    const double sd = standardizer.sd()[j];
    if (sd > 0) {
      s.weights[j] = lin.weights[j] / sd;
      s.bias -= lin.weights[j] * standardizer.mean()[j] / sd;
    }
  }
  s.platt = lin.platt;
  s.platt_a = lin.platt_a;
  s.platt_b = lin.platt_b;
  return MciScorer::FromParts(std::move(s));
}

Result<MciScorer> FitScorer(const EncodedCorpus& corpus, const std::vector<std::size_t>& train,
                            const std::string& kind, std::uint64_t seed) {
  SCREENER_ASSIGN_OR_RETURN(std::unique_ptr<Classifier> clf, MakeClassifier(kind));
  const Matrix x = corpus.Means(train);
  Standardizer st;
  st.Fit(x);
  SCREENER_RETURN_IF_ERROR(clf->Fit(st.Transform(x), corpus.Labels(train), seed));
  return MciScorerFromFitted(st, *clf);
}

std::vector<std::vector<std::size_t>> CorpusQuestionSequences(const EncodedParticipant& p,
                                                              const QuestionCatalogue& catalogue) {
  std::vector<std::vector<std::size_t>> out;
  for (const EncodedConversation& c : p.conversations) {
    std::vector<std::size_t> seq;
    for (std::size_t i = 0; i < c.turns.size(); ++i) {
      if (i == 0 && catalogue.question(c.turns[i].question).category == Category::kGreetings)
        continue;
      seq.push_back(c.turns[i].question);
    }
    if (!seq.empty()) out.push_back(std::move(seq));
  }
  return out;
}

Result<std::size_t> GreetingIndex(const QuestionCatalogue& catalogue,
                                  const AgentPipelineOptions& options) {
  const std::optional<std::size_t> g = catalogue.IndexOf(options.greeting_id);
  if (!g)
    return Status::InvalidArgument("greeting question '" + options.greeting_id +
                                   "' is not in the catalogue");
  return *g;
}

Result<std::unique_ptr<Encoder>> MakePipelineEncoder(const AgentPipelineOptions& options) {
  if (EncoderNeedsFitting(options.encoder))
    return Status::InvalidArgument(
        "encoder '" + options.encoder.kind +
        "' is fitted per split; the agent pipeline needs an encoder that does not fit "
        "(lexical, torchscript, or fasttext with --fasttext-bin)");
  return MakeAnyEncoder(options.encoder, {}, options.seed);
}

}  // namespace screener
