#include "models/runtime/bundle.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>
#include <system_error>

#include "common/hash.h"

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

Result<std::unique_ptr<Bundle>> LoadBundle(const std::string& dir,
                                           const QuestionCatalogue& catalogue,
                                           const EncoderMaker& make_encoder) {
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
    auto encoder = make_encoder(EncoderSpecInBundle(kind, dir + "/encoder"), {}, 0);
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
    const std::string greeting_id = m.at("greeting").get<std::string>();
    const std::optional<std::size_t> greeting = catalogue.IndexOf(greeting_id);
    if (!greeting)
      return Status::FailedPrecondition(mpath + ": greeting question '" + greeting_id +
                                        "' is not in the catalogue");
    b->greeting = *greeting;
    // The state's summary column: the greeting's (default) or column 0.
    const bool first_column = m.at("options").at("summary_column").get<std::string>() == "first";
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
      bp.summary = bp.simulator.FirstLayerSummary(first_column ? 0 : b->greeting);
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
