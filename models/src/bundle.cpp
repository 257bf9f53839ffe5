#include "screener/models/bundle.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <map>
#include <system_error>

#include "screener/common/hash.h"
#include "screener/common/random.h"
#include "screener/models/encoder_factory.h"
#include "screener/models/lexical_encoder.h"
#include "screener/models/metrics.h"
#include "screener/models/versions.h"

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

EncoderSpec SpecInBundle(const std::string& kind, const std::string& enc_dir) {
  EncoderSpec s;
  s.kind = kind;
  s.lexical_categories = enc_dir + "/lexical-categories.json";
  s.torchscript_module = enc_dir + "/module.pt";
  s.torchscript_vocab = enc_dir + "/vocab.txt";
  s.fasttext_bin = enc_dir + "/vectors.bin";
  if (kind != "lexical") s.lexical_categories.clear();
  if (kind != "torchscript") s.torchscript_module.clear(), s.torchscript_vocab.clear();
  if (kind != "fasttext") s.fasttext_bin.clear();
  return s;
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

int Bundle::FindParticipant(const std::string& id) const {
  for (std::size_t i = 0; i < participants.size(); ++i)
    if (participants[i].id == id) return static_cast<int>(i);
  return -1;
}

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

Result<std::unique_ptr<Bundle>> LoadBundle(const std::string& dir,
                                           const QuestionCatalogue& catalogue) {
  auto b = std::make_unique<Bundle>();
  b->dir = dir;
  const std::string mpath = dir + "/manifest.json";
  if (!fs::exists(mpath)) return Status::NotFound(mpath + ": no bundle manifest");
  SCREENER_ASSIGN_OR_RETURN(std::string mtext, ReadFile(mpath));
  try {
    b->manifest = json::parse(mtext);
  } catch (const std::exception& e) {
    return Status::Corruption(mpath + ": not JSON: " + e.what());
  }
  const json& m = b->manifest;
  try {
    if (m.at("format_version").get<int>() != kBundleFormatVersion)
      return Status::FailedPrecondition(
          mpath + ": bundle format " + std::to_string(m.at("format_version").get<int>()) +
          ", this build reads " + std::to_string(kBundleFormatVersion));
    const std::string cat_hash = m.at("catalogue_sha256").get<std::string>();
    if (cat_hash != catalogue.content_hash())
      return Status::FailedPrecondition(mpath + ": bundle was trained with catalogue " +
                                        cat_hash.substr(0, 12) + "…, the loaded catalogue is " +
                                        catalogue.content_hash().substr(0, 12) +
                                        "… (retrain the bundle or load its catalogue)");
    b->bundle_id = m.at("bundle_id").get<std::string>();
    // Every file present with its hash.
    std::map<std::string, std::string> bytes;
    for (const auto& [name, hash] : m.at("files").items()) {
      const std::string path = dir + "/" + name;
      if (name.find("..") != std::string::npos)
        return Status::Corruption(mpath + ": file name '" + name + "' leaves the bundle");
      if (!fs::exists(path)) return Status::NotFound(path + ": listed in the manifest but missing");
      SCREENER_ASSIGN_OR_RETURN(std::string data, ReadFile(path));
      if (Sha256Hex(data) != hash.get<std::string>())
        return Status::Corruption(path +
                                  ": SHA-256 differs from the manifest's (file changed or "
                                  "damaged)");
      bytes[name] = std::move(data);
    }
    auto need = [&](const std::string& name) -> Result<std::string*> {
      auto it = bytes.find(name);
      if (it == bytes.end()) return Status::Corruption(mpath + ": no '" + name + "' in files");
      return &it->second;
    };
    const json& enc = m.at("encoder");
    const std::string kind = enc.at("kind").get<std::string>();
    auto encoder = MakeEncoder(SpecInBundle(kind, dir + "/encoder"), {}, 0);
    if (!encoder.ok())
      return Status::FailedPrecondition(dir + "/encoder: cannot rebuild the '" + kind +
                                        "' encoder: " + encoder.status().message());
    b->encoder = std::move(encoder).value();
    if (b->encoder->id() != enc.at("id").get<std::string>())
      return Status::FailedPrecondition(dir + "/encoder: encoder id is " + b->encoder->id() +
                                        ", the manifest says " + enc.at("id").get<std::string>());
    const std::size_t c = b->encoder->dim();
    const json& dims = m.at("dimensions");
    auto check_dim = [&](const char* what, std::size_t got, std::size_t want) -> Status {
      if (got == want) return Status::Ok();
      return Status::Corruption(dir + ": " + what + " is " + std::to_string(got) +
                                ", the manifest says " + std::to_string(want));
    };
    SCREENER_RETURN_IF_ERROR(
        check_dim("encoder dimension", c, dims.at("response").get<std::size_t>()));
    SCREENER_RETURN_IF_ERROR(
        check_dim("catalogue size", catalogue.size(), dims.at("questions").get<std::size_t>()));
    SCREENER_ASSIGN_OR_RETURN(std::string * sc, need("scaler.bin"));
    SCREENER_ASSIGN_OR_RETURN(b->scaler, ResponseScaler::Deserialize(*sc));
    SCREENER_RETURN_IF_ERROR(check_dim("scaler.bin dimension", b->scaler.dim(), c));
    SCREENER_ASSIGN_OR_RETURN(std::string * so, need("scorer.bin"));
    SCREENER_ASSIGN_OR_RETURN(b->scorer, MciScorer::Deserialize(*so));
    SCREENER_RETURN_IF_ERROR(check_dim("scorer.bin dimension", b->scorer.dim(), c));
    SCREENER_ASSIGN_OR_RETURN(std::string * qn, need("qnet.bin"));
    SCREENER_ASSIGN_OR_RETURN(b->policy, QPolicy::Deserialize(*qn));
    const std::size_t h = dims.at("simulator_hidden").get<std::size_t>();
    SCREENER_RETURN_IF_ERROR(
        check_dim("qnet.bin state width", b->policy.state_dim(), 2 * c + h + 3));
    SCREENER_RETURN_IF_ERROR(
        check_dim("qnet.bin actions", b->policy.num_actions(), catalogue.size()));
    const json& e = m.at("environment");
    b->environment.max_turns = e.at("max_turns").get<int>();
    b->environment.confidence_threshold = e.at("confidence_threshold").get<double>();
    b->environment.step_penalty = e.at("step_penalty").get<double>();
    b->environment.tau_penalty = e.at("tau_penalty").get<double>();
    b->environment.correct_reward = e.at("correct_reward").get<double>();
    b->environment.wrong_reward = e.at("wrong_reward").get<double>();
    b->environment.policy_mask = e.at("policy_mask").get<bool>();
    b->environment.no_repeat = e.at("no_repeat").get<bool>();
    AgentPipelineOptions po;
    po.greeting_id = m.at("greeting").get<std::string>();
    po.summary = m.at("options").at("summary_column").get<std::string>() == "first"
                     ? SummaryColumn::kFirst
                     : SummaryColumn::kGreeting;
    SCREENER_ASSIGN_OR_RETURN(b->greeting, GreetingIndex(catalogue, po));
    b->mean_summary.assign(h, 0.0f);
    for (const json& p : m.at("participants")) {
      BundleParticipant bp;
      bp.id = p.at("id").get<std::string>();
      bp.label = p.at("label").get<std::string>() == "MCI" ? 1 : 0;
      const std::string file = p.at("file").get<std::string>();
      SCREENER_ASSIGN_OR_RETURN(std::string * sb, need(file));
      auto sim = UserSimulator::Deserialize(*sb);
      if (!sim.ok()) return Status::Corruption(dir + "/" + file + ": " + sim.status().message());
      bp.simulator = std::move(sim).value();
      SCREENER_RETURN_IF_ERROR(
          check_dim((file + " questions").c_str(), bp.simulator.num_questions(), catalogue.size()));
      SCREENER_RETURN_IF_ERROR(check_dim((file + " dimension").c_str(), bp.simulator.dim(), c));
      SCREENER_RETURN_IF_ERROR(check_dim((file + " hidden").c_str(), bp.simulator.hidden(), h));
      bp.summary = SimulatorSummary(bp.simulator, po, b->greeting);
      for (std::size_t i = 0; i < h; ++i) b->mean_summary[i] += bp.summary[i];
      b->participants.push_back(std::move(bp));
    }
    if (b->participants.empty()) return Status::Corruption(mpath + ": no participants");
    for (float& v : b->mean_summary) v /= static_cast<float>(b->participants.size());
  } catch (const nlohmann::json::exception& e) {
    return Status::Corruption(mpath + ": missing or mistyped field: " + e.what());
  }
  return b;
}

}  // namespace screener
