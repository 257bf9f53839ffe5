#include "models/trainer/bundle_writer.h"

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <system_error>

#include "common/hash.h"
#include "common/random.h"
#include "common/stats.h"
#include "models/learn/response_space.h"
#include "models/learn/versions.h"
#include "models/runtime/bundle.h"
#include "models/text/lexical_encoder.h"

namespace screener {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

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

Status WriteBytes(const fs::path& path, std::string_view bytes, json* files,
                  const std::string& name) {
  SCREENER_RETURN_IF_ERROR(WriteFileAtomically(path.string(), bytes));
  (*files)[name] = Sha256Hex(bytes);
  return Status::Ok();
}

json EnvironmentJson(const EnvironmentOptions& e) {
  return {{"max_turns", e.max_turns},           {"confidence_threshold", e.confidence_threshold},
          {"step_penalty", e.step_penalty},     {"tau_penalty", e.tau_penalty},
          {"correct_reward", e.correct_reward}, {"wrong_reward", e.wrong_reward},
          {"policy_mask", e.policy_mask},       {"no_repeat", e.no_repeat}};
}

}  // namespace

Result<std::string> TrainBundle(const Corpus& corpus_in, const QuestionCatalogue& catalogue,
                                const std::string& corpus_dir, const std::string& out_dir,
                                const BundleTrainOptions& options) {
  const AgentPipelineOptions& po = options.pipeline;
  auto progress = [&](const std::string& stage, int d, int t) {
    if (options.progress) options.progress(stage, d, t);
  };
  std::error_code ec;
  if (fs::exists(out_dir, ec) && !options.overwrite)
    return Status::AlreadyExists(out_dir + ": exists (use --force to replace it)");
  if (po.classifier != "lr_l1" && po.classifier != "svm_l1" && po.classifier != "svm_l2")
    return Status::InvalidArgument(
        "the bundle's classifier must be linear (lr_l1, svm_l1, svm_l2)");
  SCREENER_ASSIGN_OR_RETURN(auto enc_files, EncoderFiles(po.encoder));
  SCREENER_ASSIGN_OR_RETURN(std::size_t greeting, GreetingIndex(catalogue, po));
  SCREENER_ASSIGN_OR_RETURN(std::unique_ptr<Encoder> encoder, MakePipelineEncoder(po));
  SCREENER_ASSIGN_OR_RETURN(EncodedCorpus corpus,
                            EncodeCorpus(corpus_in, *encoder, [&](std::size_t d, std::size_t t) {
                              progress("encode", static_cast<int>(d), static_cast<int>(t));
                            }));
  SCREENER_ASSIGN_OR_RETURN(auto sims,
                            TrainSimulators(corpus, catalogue.size(), po, nullptr,
                                            [&](int d, int t) { progress("simulators", d, t); }));
  const std::size_t n = corpus.participants.size();
  std::vector<std::size_t> all(n);
  for (std::size_t i = 0; i < n; ++i) all[i] = i;
  SCREENER_ASSIGN_OR_RETURN(MciScorer scorer,
                            FitScorer(corpus, all, po.classifier, DeriveSeed(po.seed, 200)));
  SCREENER_ASSIGN_OR_RETURN(
      DialogueEnvironment env,
      DialogueEnvironment::Create(catalogue, scorer, corpus.dim,
                                  static_cast<std::size_t>(po.simulator.hidden), greeting,
                                  po.environment));
  std::vector<AgentParticipant> train;
  for (std::size_t p = 0; p < n; ++p) {
    AgentParticipant ap;
    ap.env.simulator = &*sims[p];
    ap.env.summary = SimulatorSummary(*sims[p], po, greeting);
    ap.env.label = corpus.participants[p].label;
    ap.corpus_questions = CorpusQuestionSequences(corpus.participants[p], catalogue);
    train.push_back(std::move(ap));
  }
  AgentTrainReport rep;
  SCREENER_ASSIGN_OR_RETURN(
      QPolicy policy,
      TrainAgent(&env, train, po.dqn, DeriveSeed(po.seed, 300), options.agent_progress, &rep));

  // Stage, then rename into place.
  const fs::path out(out_dir);
  const fs::path stage = out.parent_path() / (out.filename().string() + ".staging");
  fs::remove_all(stage, ec);
  fs::create_directories(stage / "encoder", ec);
  if (ec) return Status::IOError(stage.string() + ": " + ec.message());
  fs::create_directories(stage / "simulators", ec);
  json files = json::object();
  for (const auto& [src, name] : enc_files) {
    SCREENER_ASSIGN_OR_RETURN(std::string bytes, ReadFile(src));
    SCREENER_RETURN_IF_ERROR(
        WriteBytes(stage / "encoder" / name, bytes, &files, "encoder/" + name));
  }
  SCREENER_RETURN_IF_ERROR(
      WriteBytes(stage / "scaler.bin", corpus.scaler.Serialize(), &files, "scaler.bin"));
  SCREENER_RETURN_IF_ERROR(
      WriteBytes(stage / "scorer.bin", scorer.Serialize(), &files, "scorer.bin"));
  SCREENER_RETURN_IF_ERROR(WriteBytes(stage / "qnet.bin", policy.Serialize(), &files, "qnet.bin"));
  json participants = json::array();
  double sim_mse = 0;
  for (std::size_t p = 0; p < n; ++p) {
    char name[32];
    std::snprintf(name, sizeof name, "simulators/%04zu.bin", p);
    SCREENER_RETURN_IF_ERROR(WriteBytes(stage / name, sims[p]->Serialize(), &files, name));
    participants.push_back({{"id", corpus.participants[p].id},
                            {"label", corpus.participants[p].label ? "MCI" : "NL"},
                            {"file", name},
                            {"turns", sims[p]->report().turns}});
    sim_mse += sims[p]->report().train_mse / n;
  }
  // Training-data fit of the scorer (not a test figure; `evaluate` gives those).
  std::vector<double> p_train;
  for (std::size_t p = 0; p < n; ++p)
    p_train.push_back(scorer.ProbabilityMci(corpus.ParticipantMean(p).data()));
  std::string files_concat;
  for (const auto& [name, hash] : files.items())
    files_concat += name + ":" + hash.get<std::string>() + "\n";

  json m;
  m["format_version"] = kBundleFormatVersion;
  m["bundle_id"] = Sha256Hex(files_concat).substr(0, 16);
  m["created"] = UtcNow();
  m["seed"] = po.seed;
  m["corpus"] = {{"dir", corpus_dir},
                 {"transcripts_sha256", corpus_in.transcripts_sha256},
                 {"participants", n},
                 {"mci", std::count_if(corpus.participants.begin(), corpus.participants.end(),
                                       [](const auto& p) { return p.label == 1; })}};
  m["catalogue_sha256"] = catalogue.content_hash();
  m["encoder"] = {{"kind", po.encoder.kind}, {"id", corpus.encoder_id}, {"dim", corpus.dim}};
  m["classifier"] = scorer.kind();
  m["greeting"] = po.greeting_id;
  m["dimensions"] = {{"questions", catalogue.size()},
                     {"response", corpus.dim},
                     {"simulator_hidden", po.simulator.hidden},
                     {"state", env.state_dim()},
                     {"dqn_hidden", po.dqn.hidden}};
  m["environment"] = EnvironmentJson(po.environment);
  m["options"] = json::parse(PipelineOptionsJson(po));
  m["training"] = {{"simulator_train_mse_mean", sim_mse},
                   {"scorer_training_auc", RocAuc(p_train, corpus.Labels(all))},
                   {"agent_episodes", rep.episodes},
                   {"agent_steps", rep.steps},
                   {"agent_updates", rep.updates},
                   {"agent_seconds", rep.seconds},
                   {"agent_final_mean_return", rep.final_mean_return},
                   {"agent_final_accuracy", rep.final_accuracy},
                   {"pretrain_transitions", rep.pretrain_transitions}};
  m["versions"] = VersionsJson();
  m["participants"] = participants;
  m["files"] = files;
  const std::string manifest = m.dump(2) + "\n";
  SCREENER_RETURN_IF_ERROR(WriteFileAtomically((stage / "manifest.json").string(), manifest));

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
  return manifest;
}

}  // namespace screener
