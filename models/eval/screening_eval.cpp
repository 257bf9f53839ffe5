#include "models/eval/screening_eval.h"

#include <algorithm>
#include <chrono>
#include <map>

#include "common/random.h"
#include "models/eval/eval_common.h"
#include "models/eval/parallel_splits.h"
#include "models/eval/screening_interview.h"
#include "models/eval/screening_summary.h"
#include "models/learn/classifier.h"

namespace screener {

std::string_view ProtocolName(EvalProtocol protocol) {
  switch (protocol) {
    case EvalProtocol::kLive:
      return "live";
    case EvalProtocol::kRestricted:
      return "restricted";
    case EvalProtocol::kPaper:
      return "paper";
  }
  return "?";
}

std::optional<EvalProtocol> ParseProtocol(std::string_view name) {
  for (EvalProtocol p : {EvalProtocol::kLive, EvalProtocol::kRestricted, EvalProtocol::kPaper})
    if (ProtocolName(p) == name) return p;
  return std::nullopt;
}

namespace {

using ProgressFn = std::function<void(const std::string&, int, int)>;

// What every split reads.
struct Shared {
  const QuestionCatalogue* catalogue = nullptr;
  const EncodedCorpus* corpus = nullptr;
  const Encoder* encoder = nullptr;
  const ScreeningEvalOptions* options = nullptr;
  std::size_t greeting = 0;
  int budget = 0;
  std::vector<std::optional<UserSimulator>> simulators;  // empty unless needed
  std::vector<std::vector<float>> summaries;             // per participant, with simulators
};

std::vector<std::string> Policies(const ScreeningEvalOptions& o, EvalProtocol protocol) {
  std::vector<std::string> p;
  if (o.dqn) p.push_back("dqn");
  p.insert(p.end(), {"greedy", "ranked", "random"});
  if (protocol == EvalProtocol::kRestricted) p.push_back("corpus");
  return p;
}

// Classifier seed as in the baselines harness (DeriveSeed(split, 200 + c)).
std::uint64_t ScorerSeed(const std::string& classifier, std::uint64_t split_seed) {
  const auto& names = ClassifierNames();
  const auto c =
      static_cast<std::uint64_t>(std::find(names.begin(), names.end(), classifier) - names.begin());
  return DeriveSeed(split_seed, 200 + c);
}

std::vector<float> MeanSummary(const Shared& sh, const std::vector<std::size_t>& train) {
  std::vector<float> mean(static_cast<std::size_t>(sh.options->pipeline.simulator.hidden), 0.0f);
  if (sh.summaries.empty()) return mean;
  for (std::size_t p : train)
    for (std::size_t j = 0; j < mean.size(); ++j) mean[j] += sh.summaries[p][j];
  for (float& v : mean) v /= static_cast<float>(train.size());
  return mean;
}

Result<DialogueEnvironment> MakeEnvironment(const Shared& sh, const MciScorer& scorer) {
  const AgentPipelineOptions& po = sh.options->pipeline;
  EnvironmentOptions eo = po.environment;
  eo.max_turns = sh.budget;
  return DialogueEnvironment::Create(*sh.catalogue, scorer, sh.corpus->dim,
                                     static_cast<std::size_t>(po.simulator.hidden), sh.greeting,
                                     eo);
}

// The agent with budget T, trained in the training people's simulators.
Result<QPolicy> TrainSplitAgent(const Shared& sh, const Split& split, DialogueEnvironment* env,
                                std::uint64_t split_seed) {
  std::vector<AgentParticipant> train;
  for (std::size_t p : split.train) {
    AgentParticipant ap;
    ap.env.simulator = &*sh.simulators[p];
    ap.env.summary = sh.summaries[p];
    ap.env.label = sh.corpus->participants[p].label;
    ap.corpus_questions = CorpusQuestionSequences(sh.corpus->participants[p], *sh.catalogue);
    train.push_back(std::move(ap));
  }
  return TrainAgent(env, train, sh.options->pipeline.dqn,
                    DeriveSeed(split_seed, 300 + static_cast<std::uint64_t>(sh.budget)), nullptr,
                    nullptr);
}

Result<SplitModels> FitSplitModels(const Shared& sh, const Split& split, std::uint64_t seed) {
  const ScreeningEvalOptions& o = *sh.options;
  AnswerModelFitReport report;
  SCREENER_ASSIGN_OR_RETURN(AnswerModel model,
                            FitAnswerModel(*sh.corpus, split.train, sh.catalogue->size(),
                                           o.answer_model, DeriveSeed(seed, 500), &report));
  StopRuleFitOptions so = o.stop_rule;
  so.budget = sh.budget + 1;
  SCREENER_ASSIGN_OR_RETURN(StopRuleFit stop, FitStopRule(report.paths, so));
  SCREENER_ASSIGN_OR_RETURN(MciScorer scorer,
                            FitScorer(*sh.corpus, split.train, o.pipeline.classifier,
                                      ScorerSeed(o.pipeline.classifier, seed)));
  SplitModels m{std::move(model), stop, std::move(scorer), std::nullopt, {}, 0.0};
  m.mean_summary = MeanSummary(sh, split.train);
  const std::vector<int> y = sh.corpus->Labels(split.train);
  m.base_rate = static_cast<double>(std::count(y.begin(), y.end(), 1)) / y.size();
  if (o.dqn) {
    SCREENER_ASSIGN_OR_RETURN(DialogueEnvironment env, MakeEnvironment(sh, m.scorer));
    SCREENER_ASSIGN_OR_RETURN(QPolicy agent, TrainSplitAgent(sh, split, &env, seed));
    m.agent = std::move(agent);
  }
  return m;
}

Result<std::unique_ptr<Respondent>> SplitRespondent(const Shared& sh, const Split& split,
                                                    std::size_t index, EvalProtocol protocol) {
  switch (protocol) {
    case EvalProtocol::kLive: {
      std::vector<std::string> ids;
      for (std::size_t p : split.test) ids.push_back(sh.corpus->participants[p].id);
      return sh.options->live_respondent(index, ids);
    }
    case EvalProtocol::kRestricted:
      return std::unique_ptr<Respondent>(
          std::make_unique<CorpusRespondent>(sh.corpus, split.test, sh.catalogue->size()));
    case EvalProtocol::kPaper:
      return std::unique_ptr<Respondent>(
          std::make_unique<SimulatorRespondent>(sh.corpus, &sh.simulators, split.test));
  }
  return Status::Internal("unknown protocol");
}

// Every policy's interviews of one protocol's respondent.
Result<SplitOutput> RunProtocol(const Shared& sh, const Split& split, std::size_t index,
                                const SplitModels& models, EvalProtocol protocol) {
  const std::uint64_t seed = DeriveSeed(sh.options->splits.seed, index);
  SCREENER_ASSIGN_OR_RETURN(std::unique_ptr<Respondent> respondent,
                            SplitRespondent(sh, split, index, protocol));
  SCREENER_ASSIGN_OR_RETURN(DialogueEnvironment env, MakeEnvironment(sh, models.scorer));
  const InterviewContext cx{sh.catalogue, sh.encoder, &sh.corpus->scaler, respondent.get(),
                            &models,      &env,       sh.greeting,        sh.budget};
  SplitOutput out;
  out.split = index;
  out.base_rate = models.base_rate;
  out.rule = models.stop;
  for (std::size_t i = 0; i < respondent->size(); ++i) out.labels.push_back(respondent->label(i));
  const std::vector<std::string> policies = Policies(*sh.options, protocol);
  for (std::size_t p = 0; p < policies.size(); ++p) {
    SCREENER_ASSIGN_OR_RETURN(out.interviews[policies[p]],
                              RunPolicyInterviews(cx, policies[p], DeriveSeed(seed, 400 + p)));
  }
  return out;
}

// One split: models fitted once, then every protocol (in options order).
Result<std::vector<SplitOutput>> RunSplit(const Shared& sh, const Split& split, std::size_t index) {
  const std::uint64_t seed = DeriveSeed(sh.options->splits.seed, index);
  SCREENER_ASSIGN_OR_RETURN(SplitModels models, FitSplitModels(sh, split, seed));
  std::vector<SplitOutput> out;
  for (EvalProtocol protocol : sh.options->protocols) {
    SCREENER_ASSIGN_OR_RETURN(SplitOutput o, RunProtocol(sh, split, index, models, protocol));
    out.push_back(std::move(o));
  }
  return out;
}

// Every split on options.pipeline.threads workers.
// Returns the outputs per protocol, each in split order.
Result<std::vector<std::vector<SplitOutput>>> RunAllSplits(const Shared& sh,
                                                           const std::vector<Split>& splits,
                                                           const ProgressFn& progress) {
  SCREENER_ASSIGN_OR_RETURN(auto per_split,
                            RunSplitsInParallel<std::vector<SplitOutput>>(
                                splits.size(), sh.options->pipeline.threads,
                                [&](std::size_t s) { return RunSplit(sh, splits[s], s); },
                                [&](int done, int total) { progress("splits", done, total); }));
  std::vector<std::vector<SplitOutput>> out(sh.options->protocols.size());
  for (auto& o : per_split)
    for (std::size_t p = 0; p < out.size(); ++p) out[p].push_back(std::move(o[p]));
  return out;
}

Status Validate(const ScreeningEvalOptions& o) {
  if (o.ks.empty()) return Status::InvalidArgument("evaluate: no k values");
  for (int k : o.ks)
    if (k < 1 || k > 1000)
      return Status::InvalidArgument("evaluate: k out of range: " + std::to_string(k));
  SCREENER_RETURN_IF_ERROR(RequireLinearClassifier(o.pipeline.classifier));
  if (o.protocols.empty()) return Status::InvalidArgument("evaluate: no protocol");
  for (std::size_t i = 0; i < o.protocols.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (o.protocols[i] == o.protocols[j])
        return Status::InvalidArgument("evaluate: protocol " +
                                       std::string(ProtocolName(o.protocols[i])) + " twice");
  const bool live =
      std::find(o.protocols.begin(), o.protocols.end(), EvalProtocol::kLive) != o.protocols.end();
  if (live && !o.live_respondent)
    return Status::InvalidArgument(
        "evaluate: the live protocol needs a generator (the corpus has no truth.json)");
  if (o.ece_bins < 1) return Status::InvalidArgument("evaluate: ece bins must be at least 1");
  return ValidateDqnOptions(o.pipeline.dqn);
}

// Simulators (and summaries) on every conversation, when dqn or paper needs them.
Status AddSimulators(const ProgressFn& progress, Shared* sh) {
  const ScreeningEvalOptions& o = *sh->options;
  const bool paper =
      std::find(o.protocols.begin(), o.protocols.end(), EvalProtocol::kPaper) != o.protocols.end();
  if (!o.dqn && !paper) return Status::Ok();
  SCREENER_ASSIGN_OR_RETURN(sh->simulators,
                            TrainSimulators(*sh->corpus, sh->catalogue->size(), o.pipeline, nullptr,
                                            [&](int d, int t) { progress("simulators", d, t); }));
  for (const auto& sim : sh->simulators) {
    if (!sim) return Status::FailedPrecondition("evaluate: a participant without a simulator");
    sh->summaries.push_back(SimulatorSummary(*sim, o.pipeline, sh->greeting));
  }
  return Status::Ok();
}

ScreeningEvaluation Provenance(const Corpus& corpus_in, const QuestionCatalogue& catalogue,
                               const EncodedCorpus& corpus, const ScreeningEvalOptions& o,
                               const Shared& sh, std::size_t split_count, EvalProtocol protocol) {
  ScreeningEvaluation r;
  FillProvenance(corpus_in, catalogue, corpus, o.pipeline, o.splits, split_count, o.ks, &r);
  r.protocol = std::string(ProtocolName(protocol));
  r.respondent = protocol == EvalProtocol::kLive    ? o.live_name
                 : protocol == EvalProtocol::kPaper ? "each participant's own simulator"
                                                    : "the participants' real answers (restricted)";
  r.budget = sh.budget;
  r.policies = Policies(o, protocol);
  return r;
}

}  // namespace

Result<std::vector<ScreeningEvaluation>> RunScreeningEvaluation(
    const Corpus& corpus_in, const QuestionCatalogue& catalogue,
    const ScreeningEvalOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  SCREENER_RETURN_IF_ERROR(Validate(options));
  const ProgressFn progress = [&](const std::string& stage, int d, int t) {
    if (options.progress) options.progress(stage, d, t);
  };
  Shared sh;
  sh.catalogue = &catalogue;
  sh.options = &options;
  sh.budget = *std::max_element(options.ks.begin(), options.ks.end());
  SCREENER_ASSIGN_OR_RETURN(sh.greeting, GreetingIndex(catalogue, options.pipeline));
  SCREENER_ASSIGN_OR_RETURN(std::unique_ptr<Encoder> encoder,
                            MakePipelineEncoder(options.pipeline));
  SCREENER_ASSIGN_OR_RETURN(EncodedCorpus corpus,
                            EncodeCorpus(corpus_in, *encoder, [&](std::size_t d, std::size_t t) {
                              progress("encode", static_cast<int>(d), static_cast<int>(t));
                            }));
  sh.corpus = &corpus;
  sh.encoder = encoder.get();
  std::vector<std::size_t> all(corpus.participants.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  SCREENER_ASSIGN_OR_RETURN(std::vector<Split> splits,
                            StratifiedShuffleSplits(corpus.Labels(all), options.splits));
  SCREENER_RETURN_IF_ERROR(AddSimulators(progress, &sh));
  SCREENER_ASSIGN_OR_RETURN(auto outputs, RunAllSplits(sh, splits, progress));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::vector<ScreeningEvaluation> docs;
  for (std::size_t p = 0; p < options.protocols.size(); ++p) {
    ScreeningEvaluation r =
        Provenance(corpus_in, catalogue, corpus, options, sh, splits.size(), options.protocols[p]);
    SummariseScreening(outputs[p], catalogue, options, &r);
    r.seconds = seconds;
    docs.push_back(std::move(r));
  }
  return docs;
}

}  // namespace screener
