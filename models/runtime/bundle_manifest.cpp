#include "models/runtime/bundle_manifest.h"

#include "models/runtime/json_fields.h"

namespace screener {
namespace {

using json_fields::Json;
using json_fields::JsonNode;

Json EnvironmentJson(const EnvironmentOptions& e) {
  return {{"max_turns", e.max_turns},           {"confidence_threshold", e.confidence_threshold},
          {"step_penalty", e.step_penalty},     {"tau_penalty", e.tau_penalty},
          {"correct_reward", e.correct_reward}, {"wrong_reward", e.wrong_reward},
          {"policy_mask", e.policy_mask},       {"no_repeat", e.no_repeat}};
}

Json TrainingJson(const BundleTrainingSummary& t) {
  return {{"simulator_train_mse", t.simulator_train_mse},
          {"simulator_baseline_mse", t.simulator_baseline_mse},
          {"scorer_training_auc", t.scorer_training_auc},
          {"agent_episodes", t.agent_episodes},
          {"agent_steps", t.agent_steps},
          {"agent_updates", t.agent_updates},
          {"agent_seconds", t.agent_seconds},
          {"agent_final_mean_return", t.agent_final_mean_return},
          {"agent_final_accuracy", t.agent_final_accuracy},
          {"pretrain_transitions", t.pretrain_transitions}};
}

Json StopRuleJson(const BundleStopRule& s) {
  return {{"min_answers", s.rule.min_answers},
          {"confidence", s.rule.confidence},
          {"paths", s.paths},
          {"stopped", s.stopped},
          {"accuracy_at_stop", s.accuracy_at_stop},
          {"accuracy_at_budget", s.accuracy_at_budget},
          {"answers_saved", s.answers_saved},
          {"path_order", s.path_order}};
}

Json PolicyJson(const PolicySelection& p, int horizon) {
  Json scores = Json::array();
  for (const PolicyScore& s : p.scores)
    scores.push_back({{"policy", s.policy}, {"auc", s.auc}, {"brier", s.brier}});
  return {{"served", p.policy}, {"chosen_by", p.chosen_by}, {"protocol", p.protocol},
          {"k", p.k},           {"folds", p.folds},         {"people", p.people},
          {"scores", scores},   {"agent_horizon", horizon}};
}

PolicySelection ReadPolicy(const JsonNode& n, int* horizon) {
  PolicySelection p;
  p.policy = n.At("served").String();
  p.chosen_by = n.At("chosen_by").String();
  p.protocol = n.At("protocol").String();
  p.k = static_cast<int>(n.At("k").Integer());
  p.folds = static_cast<int>(n.At("folds").Integer());
  p.people = n.At("people").Unsigned();
  const JsonNode scores = n.At("scores");
  for (std::size_t i = 0; i < scores.Size(); ++i) {
    const JsonNode s = scores.Index(i);
    p.scores.push_back({s.At("policy").String(), s.At("auc").Number(), s.At("brier").Number()});
  }
  *horizon = static_cast<int>(n.At("agent_horizon").Integer());
  return p;
}

EnvironmentOptions ReadEnvironment(const JsonNode& e) {
  EnvironmentOptions o;
  o.max_turns = static_cast<int>(e.At("max_turns").Integer());
  o.confidence_threshold = e.At("confidence_threshold").Number();
  o.step_penalty = e.At("step_penalty").Number();
  o.tau_penalty = e.At("tau_penalty").Number();
  o.correct_reward = e.At("correct_reward").Number();
  o.wrong_reward = e.At("wrong_reward").Number();
  o.policy_mask = e.At("policy_mask").Bool();
  o.no_repeat = e.At("no_repeat").Bool();
  return o;
}

BundleTrainingSummary ReadTraining(const JsonNode& t) {
  BundleTrainingSummary s;
  s.simulator_train_mse = t.At("simulator_train_mse").Number();
  s.simulator_baseline_mse = t.At("simulator_baseline_mse").Number();
  s.scorer_training_auc = t.At("scorer_training_auc").Number();
  s.agent_episodes = static_cast<int>(t.At("agent_episodes").Integer());
  s.agent_steps = t.At("agent_steps").Unsigned();
  s.agent_updates = t.At("agent_updates").Unsigned();
  s.agent_seconds = t.At("agent_seconds").Number();
  s.agent_final_mean_return = t.At("agent_final_mean_return").Number();
  s.agent_final_accuracy = t.At("agent_final_accuracy").Number();
  s.pretrain_transitions = t.At("pretrain_transitions").Unsigned();
  return s;
}

BundleStopRule ReadStopRule(const JsonNode& r) {
  BundleStopRule s;
  s.rule.min_answers = static_cast<int>(r.At("min_answers").Integer());
  s.rule.confidence = r.At("confidence").Number();
  s.paths = static_cast<int>(r.At("paths").Integer());
  s.stopped = static_cast<int>(r.At("stopped").Integer());
  s.accuracy_at_stop = r.At("accuracy_at_stop").Number();
  s.accuracy_at_budget = r.At("accuracy_at_budget").Number();
  s.answers_saved = r.At("answers_saved").Number();
  if (r.Has("path_order")) s.path_order = r.At("path_order").String();
  return s;
}

void ReadCorpusAndEncoder(const JsonNode& d, BundleManifest* m) {
  const JsonNode corpus = d.At("corpus");
  m->corpus_dir = corpus.At("dir").String();
  m->transcripts_sha256 = corpus.At("transcripts_sha256").String();
  if (corpus.Has("source")) m->corpus_source = corpus.At("source").String();
  m->participant_count = corpus.At("participants").Unsigned();
  m->mci = corpus.At("mci").Integer();
  m->catalogue_sha256 = d.At("catalogue_sha256").String();
  const JsonNode enc = d.At("encoder");
  m->encoder_kind = enc.At("kind").String();
  m->encoder_id = enc.At("id").String();
  m->encoder_dim = enc.At("dim").Unsigned();
  m->classifier = d.At("classifier").String();
  m->greeting = d.At("greeting").String();
  const JsonNode dims = d.At("dimensions");
  m->questions = dims.At("questions").Unsigned();
  m->response_dim = dims.At("response").Unsigned();
  m->state_dim = dims.At("state").Unsigned();
  m->dqn_hidden = static_cast<int>(dims.At("dqn_hidden").Integer());
}

void ReadParticipantsAndFiles(const JsonNode& d, BundleManifest* m) {
  const JsonNode ps = d.At("participants");
  for (std::size_t i = 0; i < ps.Size(); ++i) {
    const JsonNode p = ps.Index(i);
    m->participants.push_back({p.At("id").String(), p.At("label").String() == "MCI",
                               static_cast<int>(p.At("answers").Integer())});
  }
  const JsonNode files = d.At("files");
  files.ObjectText();  // must be an object
  for (const auto& [name, hash] : files.value().items())
    m->files.emplace_back(name, JsonNode(hash, "files." + name).String());
}

BundleManifest Read(const JsonNode& d) {
  BundleManifest m;
  m.format_version = static_cast<int>(d.At("format_version").Integer());
  m.bundle_id = d.At("bundle_id").String();
  m.created = d.At("created").String();
  m.seed = d.At("seed").Unsigned();
  ReadCorpusAndEncoder(d, &m);
  m.environment = ReadEnvironment(d.At("environment"));
  m.options_json = d.At("options").ObjectText();
  m.summary_column = d.At("options").At("summary_column").String();
  m.training = ReadTraining(d.At("training"));
  m.answer_model_json = d.At("answer_model").ObjectText();
  m.stop_rule = ReadStopRule(d.At("stop_rule"));
  m.policy = ReadPolicy(d.At("policy"), &m.agent_horizon);
  m.versions_json = d.At("versions").ObjectText();
  ReadParticipantsAndFiles(d, &m);
  return m;
}

}  // namespace

bool IsServablePolicy(const std::string& name) {
  return name == "dqn" || name == "greedy" || name == "ranked";
}

std::string BundleManifest::ToJson() const {
  Json m;
  m["format_version"] = format_version;
  m["bundle_id"] = bundle_id;
  m["created"] = created;
  m["seed"] = seed;
  m["corpus"] = {{"dir", corpus_dir},
                 {"transcripts_sha256", transcripts_sha256},
                 {"participants", participant_count},
                 {"mci", mci},
                 {"source", corpus_source}};
  m["catalogue_sha256"] = catalogue_sha256;
  m["encoder"] = {{"kind", encoder_kind}, {"id", encoder_id}, {"dim", encoder_dim}};
  m["classifier"] = classifier;
  m["greeting"] = greeting;
  m["dimensions"] = {{"questions", questions},
                     {"response", response_dim},
                     {"state", state_dim},
                     {"dqn_hidden", dqn_hidden}};
  m["environment"] = EnvironmentJson(environment);
  m["options"] = Json::parse(options_json);
  m["training"] = TrainingJson(training);
  m["answer_model"] = Json::parse(answer_model_json);
  m["stop_rule"] = StopRuleJson(stop_rule);
  m["policy"] = PolicyJson(policy, agent_horizon);
  m["versions"] = Json::parse(versions_json);
  Json ps = Json::array();
  for (const BundleManifestParticipant& p : participants)
    ps.push_back({{"id", p.id}, {"label", p.mci ? "MCI" : "NL"}, {"answers", p.answers}});
  m["participants"] = ps;
  Json fs = Json::object();
  for (const auto& [name, hash] : files) fs[name] = hash;
  m["files"] = fs;
  return m.dump(2) + "\n";
}

Result<BundleManifest> BundleManifest::FromJson(const std::string& text) {
  Result<BundleManifest> r = json_fields::ReadDocument<BundleManifest>(text, "manifest", Read);
  if (!r.ok()) return Status::Corruption(r.status().message());
  return r;
}

}  // namespace screener
