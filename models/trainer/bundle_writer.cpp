#include "models/trainer/bundle_writer.h"

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <optional>
#include <system_error>

#include "common/hash.h"
#include "common/random.h"
#include "common/stats.h"
#include "models/agent/evidence_state.h"
#include "models/learn/response_space.h"
#include "models/learn/versions.h"
#include "models/runtime/bundle.h"
#include "models/text/lexical_encoder.h"
#include "models/trainer/answer_model_fit.h"
#include "models/trainer/population_simulator_fit.h"
#include "models/trainer/stop_rule_fit.h"

namespace screener {
namespace fs = std::filesystem;

namespace {

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// The encoder's files, copied into encoder/ of the bundle: (source, name).
Result<std::vector<std::pair<std::string, std::string>>> EncoderFiles(const EncoderSpec& spec) {
  if (spec.kind == "lexical")
    return std::vector<std::pair<std::string, std::string>>{
        {spec.lexical_categories.empty() ? LexicalEncoder::DefaultCategoriesPath()
                                         : spec.lexical_categories,
         "lexical-categories.json"}};
  if (spec.kind == "torchscript")
    return std::vector<std::pair<std::string, std::string>>{{spec.torchscript_module, "module.pt"},
                                                            {spec.torchscript_vocab, "vocab.txt"}};
  if (spec.kind == "fasttext" && !spec.fasttext_bin.empty())
    return std::vector<std::pair<std::string, std::string>>{{spec.fasttext_bin, "vectors.bin"}};
  return Status::InvalidArgument("encoder '" + spec.kind + "' cannot be stored in a bundle");
}

// The bundle's files written into the staging directory, with their hashes
// in the order written.
struct StagedFiles {
  fs::path dir;
  std::vector<std::pair<std::string, std::string>> hashes;  // name, SHA-256

  Status Write(const std::string& name, std::string_view bytes) {
    SCREENER_RETURN_IF_ERROR(WriteFileAtomically((dir / name).string(), bytes));
    hashes.emplace_back(name, Sha256Hex(bytes));
    return Status::Ok();
  }
};

// Everything trained for a bundle.
struct TrainedModels {
  std::unique_ptr<Encoder> encoder;
  EncodedCorpus corpus;
  std::optional<PopulationSimulator> simulator;  // simulated sessions
  PopulationSimulatorFit simulator_fit;
  std::optional<MciScorer> scorer;
  std::optional<AnswerModel> answer_model;
  AnswerModelOptions answer_options;  // as fitted
  StopRuleFit stop_rule;
  std::string stop_rule_paths = "random";  // whose held-out paths chose it
  std::optional<QPolicy> policy;
  EvidenceAgentReport report;
  PolicySelection served;
};

using StageProgress = std::function<void(const std::string&, int, int)>;

Status CheckTrainOptions(const std::string& out_dir, const BundleTrainOptions& options) {
  std::error_code ec;
  if (fs::exists(out_dir, ec) && !options.overwrite)
    return Status::AlreadyExists(out_dir + ": exists (use --force to replace it)");
  const std::string& c = options.pipeline.classifier;
  if (c != "lr_l1" && c != "svm_l1" && c != "svm_l2")
    return Status::InvalidArgument(
        "the bundle's classifier must be linear (lr_l1, svm_l1, svm_l2)");
  return Status::Ok();
}

std::vector<std::size_t> AllParticipants(const EncodedCorpus& corpus) {
  std::vector<std::size_t> all(corpus.participants.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return all;
}

// Stage 1: encode, then the population simulator and the scorer on every
// participant.
Status TrainSimulatorAndScorer(const Corpus& corpus_in, const QuestionCatalogue& catalogue,
                               const AgentPipelineOptions& po, const StageProgress& progress,
                               TrainedModels* t) {
  SCREENER_ASSIGN_OR_RETURN(t->encoder, MakePipelineEncoder(po));
  SCREENER_ASSIGN_OR_RETURN(t->corpus,
                            EncodeCorpus(corpus_in, *t->encoder, [&](std::size_t d, std::size_t n) {
                              progress("encode", static_cast<int>(d), static_cast<int>(n));
                            }));
  SCREENER_ASSIGN_OR_RETURN(
      PopulationSimulator sim,
      FitPopulationSimulator(t->corpus, catalogue.size(), {}, &t->simulator_fit));
  t->simulator = std::move(sim);
  SCREENER_ASSIGN_OR_RETURN(MciScorer scorer, FitScorer(t->corpus, AllParticipants(t->corpus),
                                                        po.classifier, DeriveSeed(po.seed, 200)));
  t->scorer = std::move(scorer);
  return Status::Ok();
}

// Stage 2: the answer model on every participant (in the scaler's space) and
// the stop rule chosen on its held-out paths (random orders), for sessions of
// the bundle's budget: the greeting plus max_turns questions. Stage 3 replaces
// the rule with one chosen on the served policy's held-out interviews when the
// policy chooser gives them.
Status FitPredictionModels(const QuestionCatalogue& catalogue, const BundleTrainOptions& options,
                           TrainedModels* t) {
  const AgentPipelineOptions& po = options.pipeline;
  const int budget = po.environment.max_turns + 1;
  AnswerModelOptions ao = options.answer_model;
  ao.path_length = budget;
  t->answer_options = ao;
  AnswerModelFitReport report;
  SCREENER_ASSIGN_OR_RETURN(
      AnswerModel model, FitAnswerModel(t->corpus, AllParticipants(t->corpus), catalogue.size(), ao,
                                        DeriveSeed(po.seed, 400), &report));
  t->answer_model = std::move(model);
  StopRuleFitOptions so;
  so.budget = budget;
  SCREENER_ASSIGN_OR_RETURN(t->stop_rule, FitStopRule(report.paths, so));
  return Status::Ok();
}

// Stage 3: the agent on every participant, on the serving-time state, the
// served policy, and the stop rule on that policy's held-out interviews.
Status TrainBundleAgent(const QuestionCatalogue& catalogue, const BundleTrainOptions& options,
                        std::size_t greeting, TrainedModels* t) {
  const AgentPipelineOptions& po = options.pipeline;
  const std::vector<std::size_t> all = AllParticipants(t->corpus);
  SCREENER_ASSIGN_OR_RETURN(
      std::vector<AnswerModel::Parameters> respondents,
      BootstrapScoreModels(t->corpus, all, *t->answer_model, t->answer_options,
                           options.agent_respondents, DeriveSeed(po.seed, 600)));
  const std::vector<int> y = t->corpus.Labels(all);
  const double base_rate = static_cast<double>(std::count(y.begin(), y.end(), 1)) / y.size();
  EvidenceAgentOptions ao = options.agent;
  ao.budget = po.environment.max_turns;
  SCREENER_ASSIGN_OR_RETURN(
      QPolicy policy, TrainEvidenceAgent(*t->answer_model, respondents, catalogue, greeting,
                                         base_rate, ao, DeriveSeed(po.seed, 300), &t->report));
  t->policy = std::move(policy);
  if (options.select_policy) {
    PolicyPaths paths;
    SCREENER_ASSIGN_OR_RETURN(
        t->served, options.select_policy(t->corpus, catalogue, *t->encoder, greeting, &paths));
    const auto own = paths.find(t->served.policy);
    if (own != paths.end() && !own->second.empty()) {
      StopRuleFitOptions so;
      so.budget = po.environment.max_turns + 1;
      SCREENER_ASSIGN_OR_RETURN(t->stop_rule, FitStopRule(own->second, so));
      t->stop_rule_paths = t->served.policy;
    }
  } else {
    t->served.policy = "dqn";
    t->served.chosen_by = "forced";
  }
  return Status::Ok();
}

// Stage 4: every file into the staging directory; the manifest's participants.
Status StageFiles(const TrainedModels& t,
                  const std::vector<std::pair<std::string, std::string>>& enc_files,
                  StagedFiles* staged, BundleManifest* m) {
  std::error_code ec;
  fs::remove_all(staged->dir, ec);
  fs::create_directories(staged->dir / "encoder", ec);
  if (ec) return Status::IOError(staged->dir.string() + ": " + ec.message());
  for (const auto& [src, name] : enc_files) {
    SCREENER_ASSIGN_OR_RETURN(std::string bytes, ReadFile(src));
    SCREENER_RETURN_IF_ERROR(staged->Write("encoder/" + name, bytes));
  }
  SCREENER_RETURN_IF_ERROR(staged->Write("scaler.bin", t.corpus.scaler.Serialize()));
  SCREENER_RETURN_IF_ERROR(staged->Write("scorer.bin", t.scorer->Serialize()));
  SCREENER_RETURN_IF_ERROR(staged->Write("answer_model.bin", t.answer_model->Serialize()));
  SCREENER_RETURN_IF_ERROR(staged->Write("qnet.bin", t.policy->Serialize()));
  SCREENER_RETURN_IF_ERROR(staged->Write("simulator.bin", t.simulator->Serialize()));
  for (std::size_t p = 0; p < t.corpus.participants.size(); ++p)
    m->participants.push_back({t.corpus.participants[p].id, t.corpus.participants[p].label != 0,
                               t.simulator->answers(p)});
  return Status::Ok();
}

BundleTrainingSummary TrainingSummary(const TrainedModels& t) {
  const std::size_t n = t.corpus.participants.size();
  BundleTrainingSummary s;
  s.simulator_train_mse = t.simulator_fit.train_mse;
  s.simulator_baseline_mse = t.simulator_fit.baseline_mse;
  // Training-data fit of the scorer (not a test figure; `evaluate` gives those).
  std::vector<double> p_train;
  for (std::size_t p = 0; p < n; ++p)
    p_train.push_back(t.scorer->ProbabilityMci(t.corpus.ParticipantMean(p).data()));
  s.scorer_training_auc = RocAuc(p_train, t.corpus.Labels(AllParticipants(t.corpus)));
  const EvidenceAgentReport& rep = t.report;
  s.agent_episodes = rep.episodes;
  s.agent_steps = rep.steps;
  s.agent_updates = rep.updates;
  s.agent_seconds = rep.seconds;
  s.agent_final_mean_return = rep.final_mean_return;
  s.agent_final_accuracy = rep.final_accuracy;
  s.pretrain_transitions = 0;  // the agent has no corpus pre-training
  return s;
}

BundleStopRule StopRuleSummary(const StopRuleFit& f, const std::string& paths) {
  return {f.rule,          f.paths, f.stopped, f.accuracy_at_stop, f.accuracy_at_budget,
          f.answers_saved, paths};
}

// Stage 5: the manifest's remaining fields.
void DescribeBundle(const Corpus& corpus_in, const QuestionCatalogue& catalogue,
                    const std::string& corpus_dir, const AgentPipelineOptions& po,
                    const TrainedModels& t, const StagedFiles& staged, BundleManifest* m) {
  std::string files_concat;
  for (const auto& [name, hash] : staged.hashes) files_concat += name + ":" + hash + "\n";
  m->format_version = kBundleFormatVersion;
  m->bundle_id = Sha256Hex(files_concat).substr(0, 16);
  m->created = UtcNow();
  m->seed = po.seed;
  m->corpus_dir = corpus_dir;
  m->transcripts_sha256 = corpus_in.transcripts_sha256;
  m->corpus_source = corpus_in.source;
  m->participant_count = t.corpus.participants.size();
  m->mci = std::count_if(t.corpus.participants.begin(), t.corpus.participants.end(),
                         [](const auto& p) { return p.label == 1; });
  m->catalogue_sha256 = catalogue.content_hash();
  m->encoder_kind = po.encoder.kind;
  m->encoder_id = t.corpus.encoder_id;
  m->encoder_dim = t.corpus.dim;
  m->classifier = t.scorer->kind();
  m->greeting = po.greeting_id;
  m->questions = catalogue.size();
  m->response_dim = t.corpus.dim;
  m->state_dim = EvidenceState::Dim(catalogue.size());
  m->dqn_hidden = t.policy->hidden();
  m->environment = po.environment;
  m->options_json = PipelineOptionsJson(po);
  m->summary_column = po.summary == SummaryColumn::kFirst ? "first" : "greeting";
  m->training = TrainingSummary(t);
  m->answer_model_json = AnswerModelOptionsJson(t.answer_options);
  m->stop_rule = StopRuleSummary(t.stop_rule, t.stop_rule_paths);
  m->policy = t.served;
  m->agent_horizon = po.environment.max_turns;
  m->versions_json = VersionsJson().dump();
  m->files = staged.hashes;
}

// Stage 6: the staged directory renamed into place (an old bundle moved aside
// first and removed after).
Status MoveIntoPlace(const fs::path& stage, const std::string& out_dir) {
  std::error_code ec;
  const fs::path out(out_dir);
  const fs::path old = out.parent_path() / (out.filename().string() + ".old");
  fs::remove_all(old, ec);
  if (fs::exists(out)) {
    fs::rename(out, old, ec);
    if (ec) return Status::IOError(out_dir + ": cannot move the old bundle aside: " + ec.message());
  }
  fs::rename(stage, out, ec);
  if (ec)
    return Status::IOError(out_dir + ": cannot rename the new bundle into place: " + ec.message());
  fs::remove_all(old, ec);
  return Status::Ok();
}

}  // namespace

Result<BundleManifest> TrainBundle(const Corpus& corpus_in, const QuestionCatalogue& catalogue,
                                   const std::string& corpus_dir, const std::string& out_dir,
                                   const BundleTrainOptions& options) {
  const AgentPipelineOptions& po = options.pipeline;
  const StageProgress progress = [&](const std::string& stage, int d, int t) {
    if (options.progress) options.progress(stage, d, t);
  };
  SCREENER_RETURN_IF_ERROR(CheckTrainOptions(out_dir, options));
  SCREENER_ASSIGN_OR_RETURN(auto enc_files, EncoderFiles(po.encoder));
  SCREENER_ASSIGN_OR_RETURN(std::size_t greeting, GreetingIndex(catalogue, po));
  TrainedModels trained;
  SCREENER_RETURN_IF_ERROR(TrainSimulatorAndScorer(corpus_in, catalogue, po, progress, &trained));
  SCREENER_RETURN_IF_ERROR(FitPredictionModels(catalogue, options, &trained));
  SCREENER_RETURN_IF_ERROR(TrainBundleAgent(catalogue, options, greeting, &trained));

  const fs::path out(out_dir);
  StagedFiles staged{out.parent_path() / (out.filename().string() + ".staging"), {}};
  BundleManifest manifest;
  SCREENER_RETURN_IF_ERROR(StageFiles(trained, enc_files, &staged, &manifest));
  DescribeBundle(corpus_in, catalogue, corpus_dir, po, trained, staged, &manifest);
  SCREENER_RETURN_IF_ERROR(
      WriteFileAtomically((staged.dir / "manifest.json").string(), manifest.ToJson()));
  SCREENER_RETURN_IF_ERROR(MoveIntoPlace(staged.dir, out_dir));
  return manifest;
}

}  // namespace screener
