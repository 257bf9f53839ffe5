#include "models/runtime/bundle.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>
#include <system_error>

#include "common/hash.h"
#include "models/agent/evidence_state.h"

namespace screener {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

EncoderSpec EncoderSpecInBundle(const std::string& kind, const std::string& enc_dir) {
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

int Bundle::FindParticipant(const std::string& id) const {
  for (std::size_t i = 0; i < participants.size(); ++i)
    if (participants[i].id == id) return static_cast<int>(i);
  return -1;
}

namespace {

// The format version first, so that a bundle of another format is refused as
// such rather than for the fields its format lacks.
Status CheckFormatVersion(const json& manifest, const std::string& mpath) {
  const auto it = manifest.find("format_version");
  if (!manifest.is_object() || it == manifest.end() || !it->is_number_integer())
    return Status::Corruption(mpath + ": no integer 'format_version'");
  const long long version = it->get<long long>();
  if (version == kBundleFormatVersion) return Status::Ok();
  return Status::FailedPrecondition(
      "bundle format " + std::to_string(version) + " in " + mpath + "; this build reads format " +
      std::to_string(kBundleFormatVersion) + ": retrain it (scripts/serve does)");
}

// manifest.json of `dir`, as stored and typed.
Status ReadManifest(const std::string& mpath, Bundle* b) {
  if (!fs::exists(mpath)) return Status::NotFound(mpath + ": no bundle manifest");
  SCREENER_ASSIGN_OR_RETURN(std::string mtext, ReadFile(mpath));
  b->manifest = json::parse(mtext, nullptr, /*allow_exceptions=*/false);
  if (b->manifest.is_discarded()) return Status::Corruption(mpath + ": not JSON");
  SCREENER_RETURN_IF_ERROR(CheckFormatVersion(b->manifest, mpath));
  auto parsed = BundleManifest::FromJson(mtext);
  if (!parsed.ok()) return Status::Corruption(mpath + ": " + parsed.status().message());
  b->parsed_manifest = std::move(parsed).value();
  b->bundle_id = b->parsed_manifest.bundle_id;
  return Status::Ok();
}

Status CheckCompatible(const BundleManifest& m, const QuestionCatalogue& catalogue,
                       const std::string& mpath) {
  if (m.catalogue_sha256 != catalogue.content_hash())
    return Status::FailedPrecondition(
        mpath + ": bundle was trained with catalogue " + m.catalogue_sha256.substr(0, 12) +
        "…, the loaded catalogue is " + catalogue.content_hash().substr(0, 12) +
        "… (retrain the bundle or load its catalogue)");
  return Status::Ok();
}

// Every listed file, present and with its hash.
using FileBytes = std::map<std::string, std::string>;
Result<FileBytes> ReadListedFiles(const std::string& dir, const BundleManifest& m,
                                  const std::string& mpath) {
  FileBytes bytes;
  for (const auto& [name, hash] : m.files) {
    const std::string path = dir + "/" + name;
    if (name.find("..") != std::string::npos)
      return Status::Corruption(mpath + ": file name '" + name + "' leaves the bundle");
    if (!fs::exists(path)) return Status::NotFound(path + ": listed in the manifest but missing");
    SCREENER_ASSIGN_OR_RETURN(std::string data, ReadFile(path));
    if (Sha256Hex(data) != hash)
      return Status::Corruption(path +
                                ": SHA-256 differs from the manifest's (file changed or "
                                "damaged)");
    bytes[name] = std::move(data);
  }
  return bytes;
}

// Reads the listed files and checks the components' dimensions against the
// manifest's and each other's.
class ComponentLoader {
 public:
  ComponentLoader(const std::string& dir, const FileBytes* bytes)
      : dir_(dir), mpath_(dir + "/manifest.json"), bytes_(bytes) {}

  Result<const std::string*> Need(const std::string& name) const {
    auto it = bytes_->find(name);
    if (it == bytes_->end()) return Status::Corruption(mpath_ + ": no '" + name + "' in files");
    return &it->second;
  }
  Status CheckDim(const std::string& what, std::size_t got, std::size_t want) const {
    if (got == want) return Status::Ok();
    return Status::Corruption(dir_ + ": " + what + " is " + std::to_string(got) +
                              ", the manifest says " + std::to_string(want));
  }
  const std::string& dir() const { return dir_; }
  const std::string& mpath() const { return mpath_; }

 private:
  std::string dir_, mpath_;
  const FileBytes* bytes_;
};

Status RebuildEncoder(const ComponentLoader& l, const BundleManifest& m,
                      const EncoderMaker& make_encoder, Bundle* b) {
  auto encoder = make_encoder(EncoderSpecInBundle(m.encoder_kind, l.dir() + "/encoder"), {}, 0);
  if (!encoder.ok())
    return Status::FailedPrecondition(l.dir() + "/encoder: cannot rebuild the '" + m.encoder_kind +
                                      "' encoder: " + encoder.status().message());
  b->encoder = std::move(encoder).value();
  if (b->encoder->id() != m.encoder_id)
    return Status::FailedPrecondition(l.dir() + "/encoder: encoder id is " + b->encoder->id() +
                                      ", the manifest says " + m.encoder_id);
  return Status::Ok();
}

// scaler.bin, scorer.bin and qnet.bin.
Status LoadModels(const ComponentLoader& l, const BundleManifest& m,
                  const QuestionCatalogue& catalogue, Bundle* b) {
  const std::size_t c = b->encoder->dim();
  SCREENER_RETURN_IF_ERROR(l.CheckDim("encoder dimension", c, m.response_dim));
  SCREENER_RETURN_IF_ERROR(l.CheckDim("catalogue size", catalogue.size(), m.questions));
  SCREENER_ASSIGN_OR_RETURN(const std::string* sc, l.Need("scaler.bin"));
  SCREENER_ASSIGN_OR_RETURN(b->scaler, ResponseScaler::Deserialize(*sc));
  SCREENER_RETURN_IF_ERROR(l.CheckDim("scaler.bin dimension", b->scaler.dim(), c));
  SCREENER_ASSIGN_OR_RETURN(const std::string* so, l.Need("scorer.bin"));
  SCREENER_ASSIGN_OR_RETURN(b->scorer, MciScorer::Deserialize(*so));
  SCREENER_RETURN_IF_ERROR(l.CheckDim("scorer.bin dimension", b->scorer.dim(), c));
  SCREENER_ASSIGN_OR_RETURN(const std::string* qn, l.Need("qnet.bin"));
  SCREENER_ASSIGN_OR_RETURN(b->policy, QPolicy::Deserialize(*qn));
  SCREENER_RETURN_IF_ERROR(l.CheckDim("qnet.bin state width", b->policy.state_dim(),
                                      EvidenceState::Dim(catalogue.size())));
  SCREENER_RETURN_IF_ERROR(
      l.CheckDim("qnet.bin actions", b->policy.num_actions(), catalogue.size()));
  b->environment = m.environment;
  const std::optional<std::size_t> greeting = catalogue.IndexOf(m.greeting);
  if (!greeting)
    return Status::FailedPrecondition(l.mpath() + ": greeting question '" + m.greeting +
                                      "' is not in the catalogue");
  b->greeting = *greeting;
  return Status::Ok();
}

// answer_model.bin (its width and questions against the scaler's and the
// catalogue's) and the manifest's stop rule.
Status LoadPredictionModels(const ComponentLoader& l, const BundleManifest& m,
                            const QuestionCatalogue& catalogue, Bundle* b) {
  SCREENER_ASSIGN_OR_RETURN(const std::string* am, l.Need("answer_model.bin"));
  auto model = AnswerModel::Deserialize(*am);
  if (!model.ok())
    return Status::Corruption(l.dir() + "/answer_model.bin: " + model.status().message());
  const auto mismatch = [&](const char* what, std::size_t got, const std::string& other,
                            std::size_t want) {
    return Status::Corruption(l.dir() + "/answer_model.bin: " + what + " is " +
                              std::to_string(got) + ", " + other + " is " + std::to_string(want));
  };
  if (model->dim() != b->scaler.dim())
    return mismatch("dimension", model->dim(), "scaler.bin's", b->scaler.dim());
  if (model->num_questions() != catalogue.size())
    return mismatch("question count", model->num_questions(), "the catalogue's", catalogue.size());
  b->answer_model.emplace(std::move(model).value());
  const StopRule& r = m.stop_rule.rule;
  if (r.min_answers < 0 || !(r.confidence > 0.5 && r.confidence <= 1.0))
    return Status::Corruption(l.mpath() + ": stop_rule needs min_answers >= 0 and confidence in " +
                              "(0.5, 1], got " + std::to_string(r.min_answers) + " and " +
                              std::to_string(r.confidence));
  b->stop_rule = r;
  if (!IsServablePolicy(m.policy.policy))
    return Status::Corruption(l.mpath() + ": policy.served must be dqn, greedy or ranked, got '" +
                              m.policy.policy + "'");
  if (m.agent_horizon < 1)
    return Status::Corruption(l.mpath() + ": policy.agent_horizon must be at least 1");
  b->served_policy = m.policy.policy;
  b->agent_horizon = m.agent_horizon;
  b->ranked.emplace(RankedPolicy::FromModel(*b->answer_model));
  return Status::Ok();
}

// The participants and their population simulator (simulated sessions).
Status LoadParticipants(const ComponentLoader& l, const BundleManifest& m,
                        const QuestionCatalogue& catalogue, Bundle* b) {
  const std::string file = "simulator.bin";
  SCREENER_ASSIGN_OR_RETURN(const std::string* sb, l.Need(file));
  auto sim = PopulationSimulator::Deserialize(*sb);
  if (!sim.ok()) return Status::Corruption(l.dir() + "/" + file + ": " + sim.status().message());
  SCREENER_RETURN_IF_ERROR(l.CheckDim(file + " questions", sim->num_questions(), catalogue.size()));
  SCREENER_RETURN_IF_ERROR(l.CheckDim(file + " dimension", sim->dim(), b->encoder->dim()));
  SCREENER_RETURN_IF_ERROR(
      l.CheckDim(file + " participants", sim->participants(), m.participants.size()));
  for (std::size_t i = 0; i < m.participants.size(); ++i) {
    const BundleManifestParticipant& p = m.participants[i];
    if (sim->label(i) != (p.mci ? 1 : 0))
      return Status::Corruption(l.mpath() + ": participant " + p.id + " is " +
                                (p.mci ? "MCI" : "NL") + " but " + file + " has label " +
                                std::to_string(sim->label(i)));
    b->participants.push_back({p.id, p.mci ? 1 : 0});
  }
  if (b->participants.empty()) return Status::Corruption(l.mpath() + ": no participants");
  b->simulator.emplace(std::move(sim).value());
  return Status::Ok();
}

}  // namespace

Result<std::unique_ptr<Bundle>> LoadBundle(const std::string& dir,
                                           const QuestionCatalogue& catalogue,
                                           const EncoderMaker& make_encoder) {
  auto b = std::make_unique<Bundle>();
  b->dir = dir;
  const std::string mpath = dir + "/manifest.json";
  SCREENER_RETURN_IF_ERROR(ReadManifest(mpath, b.get()));
  const BundleManifest& m = b->parsed_manifest;
  SCREENER_RETURN_IF_ERROR(CheckCompatible(m, catalogue, mpath));
  SCREENER_ASSIGN_OR_RETURN(FileBytes bytes, ReadListedFiles(dir, m, mpath));
  const ComponentLoader loader(dir, &bytes);
  SCREENER_RETURN_IF_ERROR(RebuildEncoder(loader, m, make_encoder, b.get()));
  SCREENER_RETURN_IF_ERROR(LoadModels(loader, m, catalogue, b.get()));
  SCREENER_RETURN_IF_ERROR(LoadPredictionModels(loader, m, catalogue, b.get()));
  SCREENER_RETURN_IF_ERROR(LoadParticipants(loader, m, catalogue, b.get()));
  return b;
}

}  // namespace screener
