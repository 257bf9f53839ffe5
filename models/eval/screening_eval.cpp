#include "models/eval/screening_eval.h"

#include <algorithm>
#include <chrono>
#include <map>

#include "common/random.h"
#include "models/eval/eval_common.h"
#include "models/eval/parallel_splits.h"
#include "models/eval/policy_selection.h"
#include "models/eval/screening_interview.h"
#include "models/eval/screening_summary.h"
#include "models/learn/classifier.h"
#include "models/trainer/evidence_agent.h"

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

using StageProgressFn = std::function<void(const std::string&, int, int)>;

// What every split reads.
struct Shared {
  const QuestionCatalogue* catalogue = nullptr;
  const EncodedCorpus* corpus = nullptr;
  const Encoder* encoder = nullptr;
  const ScreeningEvalOptions* options = nullptr;
  std::size_t greeting = 0;
  int budget = 0;
  std::vector<std::optional<UserSimulator>> simulators;  // the paper protocol's, else empty
};

std::vector<std::string> Policies(const ScreeningEvalOptions& o, EvalProtocol protocol) {
  std::vector<std::string> p;
  if (o.dqn) p.push_back("dqn");
  p.insert(p.end(), {"greedy", "ranked", "random"});
  if (protocol == EvalProtocol::kRestricted) p.push_back("corpus");
  if (protocol == EvalProtocol::kLive && !o.oracle_weights.empty()) p.push_back("oracle");
  if (o.select) p.push_back("served");
  return p;
}

// The agent on the serving-time state, trained against virtual participants
// of bootstrap refits of the split's answer model (evidence_agent.h).
Result<QPolicy> TrainSplitAgent(const Shared& sh, const Split& split, const SplitModels& m,
                                std::uint64_t split_seed) {
  const ScreeningEvalOptions& o = *sh.options;
  SCREENER_ASSIGN_OR_RETURN(std::vector<AnswerModel::Parameters> respondents,
                            BootstrapScoreModels(*sh.corpus, split.train, m.model, o.answer_model,
                                                 o.agent_respondents, DeriveSeed(split_seed, 600)));
  EvidenceAgentOptions ao = o.agent;
  ao.budget = sh.budget;
  return TrainEvidenceAgent(m.model, respondents, *sh.catalogue, sh.greeting, m.base_rate, ao,
                            DeriveSeed(split_seed, 300 + static_cast<std::uint64_t>(sh.budget)),
                            nullptr);
}

PolicySelectionOptions SelectionOptions(const Shared& sh) {
  const ScreeningEvalOptions& o = *sh.options;
  PolicySelectionOptions so;
  so.candidates = o.dqn ? std::vector<std::string>{"dqn", "greedy", "ranked"}
                        : std::vector<std::string>{"greedy", "ranked"};
  so.folds = o.select_folds;
  so.k = o.select_k;
  so.answer_model = o.answer_model;
  so.agent = o.agent;
  so.agent.budget = sh.budget;
  so.agent_respondents = o.agent_respondents;
  so.path_budget = sh.budget;
  return so;
}

// Each selected candidate's stop rule, chosen on its held-out paths.
Result<std::map<std::string, StopRuleFit>> PolicyStopRules(const PolicyPaths& paths,
                                                           const StopRuleFitOptions& options) {
  std::map<std::string, StopRuleFit> out;
  for (const auto& [policy, policy_paths] : paths) {
    SCREENER_ASSIGN_OR_RETURN(out[policy], FitStopRule(policy_paths, options));
  }
  return out;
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
  SplitModels m{std::move(model), stop, std::nullopt, 0.0, sh.budget, std::nullopt, {}};
  const std::vector<int> y = sh.corpus->Labels(split.train);
  m.base_rate = static_cast<double>(std::count(y.begin(), y.end(), 1)) / y.size();
  if (o.dqn) {
    SCREENER_ASSIGN_OR_RETURN(QPolicy agent, TrainSplitAgent(sh, split, m, seed));
    m.agent = std::move(agent);
  }
  if (o.select) {
    PolicyPaths paths;
    SCREENER_ASSIGN_OR_RETURN(
        m.selection, SelectPolicy(*sh.corpus, split.train, *sh.catalogue, *sh.encoder, sh.greeting,
                                  SelectionOptions(sh), DeriveSeed(seed, 700), &paths));
    SCREENER_ASSIGN_OR_RETURN(m.policy_stops, PolicyStopRules(paths, so));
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
  const InterviewContext cx{
      sh.catalogue, sh.encoder,  &sh.corpus->scaler, respondent.get(),
      &models,      sh.greeting, sh.budget,          &sh.options->oracle_weights};
  SplitOutput out;
  out.split = index;
  out.base_rate = models.base_rate;
  out.selection = models.selection;
  for (std::size_t i = 0; i < respondent->size(); ++i) out.labels.push_back(respondent->label(i));
  const std::vector<std::string> policies = Policies(*sh.options, protocol);
  for (std::size_t p = 0; p < policies.size(); ++p) {
    if (policies[p] == "served") continue;  // a copy of the chosen policy's, below
    SCREENER_ASSIGN_OR_RETURN(out.interviews[policies[p]],
                              RunPolicyInterviews(cx, policies[p], DeriveSeed(seed, 400 + p)));
  }
  if (models.selection) out.interviews["served"] = out.interviews.at(models.selection->policy);
  for (const auto& run : out.interviews) out.rules[run.first] = StopRuleFor(models, run.first);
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
                                                           const StageProgressFn& progress) {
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
  if (o.select && (o.select_folds < 2 || o.select_k < 1))
    return Status::InvalidArgument("evaluate: selection needs at least 2 folds and k >= 1");
  if (o.ece_bins < 1) return Status::InvalidArgument("evaluate: ece bins must be at least 1");
  return ValidateDqnOptions(o.pipeline.dqn);
}

// Simulators on every conversation, when the paper protocol needs them.
Status AddSimulators(const StageProgressFn& progress, Shared* sh) {
  const ScreeningEvalOptions& o = *sh->options;
  const bool paper =
      std::find(o.protocols.begin(), o.protocols.end(), EvalProtocol::kPaper) != o.protocols.end();
  if (!paper) return Status::Ok();
  SCREENER_ASSIGN_OR_RETURN(sh->simulators,
                            TrainSimulators(*sh->corpus, sh->catalogue->size(), o.pipeline, nullptr,
                                            [&](int d, int t) { progress("simulators", d, t); }));
  for (const auto& sim : sh->simulators)
    if (!sim) return Status::FailedPrecondition("evaluate: a participant without a simulator");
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
  if (!options.oracle_weights.empty() && options.oracle_weights.size() != catalogue.size())
    return Status::InvalidArgument("evaluate: oracle weights for " +
                                   std::to_string(options.oracle_weights.size()) +
                                   " questions, catalogue has " + std::to_string(catalogue.size()));
  const StageProgressFn progress = [&](const std::string& stage, int d, int t) {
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
