#include "models/eval/evaluation_result.h"

#include "models/runtime/json_fields.h"

namespace screener {
namespace {

using json_fields::FieldError;
using json_fields::Json;
using json_fields::JsonNode;

constexpr const char* kEvaluationFormat = "screener.evaluation/1";

// ------------------------------------------------------------ writing
Json StatJson(const MeanSdStat& s) { return {{"mean", s.mean}, {"sd", s.sd}}; }

Json SimulatorEvaluationJson(const SimulatorEvaluation& s) {
  Json rows = Json::array();
  for (const SimulatorEvalParticipant& r : s.per_participant)
    rows.push_back({{"participant", r.participant},
                    {"label", r.mci ? "MCI" : "NL"},
                    {"heldout_turns", r.heldout_turns},
                    {"mse", r.mse},
                    {"baseline_mse", r.baseline_mse},
                    {"unseen_share", r.unseen_share}});
  Json se;
  se["participants_evaluated"] = s.participants_evaluated;
  se["skipped_single_conversation"] = s.skipped_single_conversation;
  se["mse"] = StatJson(s.mse);
  se["median_mse"] = s.median_mse;
  se["baseline_mse"] = StatJson(s.baseline_mse);
  se["target_variance"] = s.target_variance;
  se["relative_to_variance"] = s.relative_to_variance;
  se["relative_to_baseline"] = s.relative_to_baseline;
  se["unseen_question_share"] = StatJson(s.unseen_question_share);
  se["per_participant"] = rows;
  return se;
}

Json SimulatorsJson(const std::vector<SimulatorFit>& fits) {
  Json out = Json::array();
  for (const SimulatorFit& f : fits)
    out.push_back({{"participant", f.participant},
                   {"turns", f.turns},
                   {"epochs", f.epochs},
                   {"train_mse", f.train_mse},
                   {"holdout_mse", f.holdout_mse}});
  return out;
}

Json RowsJson(const std::vector<EvaluationRow>& rows) {
  Json out = Json::array();
  for (const EvaluationRow& r : rows)
    out.push_back({{"policy", r.policy},
                   {"k", r.k},
                   {"auc", StatJson(r.auc)},
                   {"sensitivity", StatJson(r.sensitivity)},
                   {"specificity", StatJson(r.specificity)},
                   {"f1", StatJson(r.f1)},
                   {"per_split_auc", r.per_split_auc}});
  return out;
}

Json QuestionCountsJson(const std::vector<QuestionCount>& counts) {
  Json arr = Json::array();
  for (const QuestionCount& q : counts)
    arr.push_back(
        {{"question", q.question}, {"category", q.category}, {"text", q.text}, {"count", q.count}});
  return arr;
}

Json PolicyJson(const PolicySummary& p) {
  Json win = Json::array();
  for (const TurnWindow& w : p.windows)
    win.push_back({{"turns", w.turns}, {"top", QuestionCountsJson(w.top)}});
  Json pol;
  pol["windows"] = win;
  pol["last15_top10"] = QuestionCountsJson(p.last15_top10);
  pol["budget"] = p.budget;
  pol["episodes"] = p.episodes;
  pol["goodbye_early"] = p.goodbye_early;
  pol["goodbye_early_rate"] = p.goodbye_early_rate;
  pol["mean_length"] = p.mean_length;
  pol["unseen_question_rate"] = p.unseen_question_rate;
  return pol;
}

Json TrainingJson(const std::vector<AgentTrainingRow>& rows) {
  Json out = Json::array();
  for (const AgentTrainingRow& t : rows)
    out.push_back({{"split", t.split},
                   {"budget", t.budget},
                   {"pretrain_transitions", t.pretrain_transitions},
                   {"episodes", t.episodes},
                   {"steps", t.steps},
                   {"updates", t.updates},
                   {"seconds", t.seconds},
                   {"steps_per_second", t.steps_per_second},
                   {"final_mean_return", t.final_mean_return},
                   {"final_accuracy", t.final_accuracy},
                   {"mean_loss_last", t.mean_loss_last}});
  return out;
}

// ------------------------------------------------------------ reading
MeanSdStat ReadStat(const JsonNode& n) { return {n.At("mean").Number(), n.At("sd").Number()}; }

int ReadInt(const JsonNode& n) { return static_cast<int>(n.Integer()); }

std::vector<int> ReadInts(const JsonNode& n) {
  std::vector<int> out;
  for (std::size_t i = 0; i < n.Size(); ++i) out.push_back(ReadInt(n.Index(i)));
  return out;
}

RecordedPipelineOptions ReadOptions(const JsonNode& n) {
  RecordedPipelineOptions o;
  o.json = n.ObjectText();
  o.profile = n.At("profile").String();
  o.classifier = n.At("classifier").String();
  o.masking = n.At("dqn").At("masking").String();
  return o;
}

SimulatorEvaluation ReadSimulatorEvaluation(const JsonNode& n) {
  SimulatorEvaluation s;
  s.participants_evaluated = n.At("participants_evaluated").Unsigned();
  s.skipped_single_conversation = ReadInt(n.At("skipped_single_conversation"));
  s.mse = ReadStat(n.At("mse"));
  s.median_mse = n.At("median_mse").Number();
  s.baseline_mse = ReadStat(n.At("baseline_mse"));
  s.target_variance = n.At("target_variance").Number();
  s.relative_to_variance = n.At("relative_to_variance").Number();
  s.relative_to_baseline = n.At("relative_to_baseline").Number();
  s.unseen_question_share = ReadStat(n.At("unseen_question_share"));
  const JsonNode pp = n.At("per_participant");
  for (std::size_t i = 0; i < pp.Size(); ++i) {
    const JsonNode r = pp.Index(i);
    s.per_participant.push_back({r.At("participant").String(), r.At("label").String() == "MCI",
                                 ReadInt(r.At("heldout_turns")), r.At("mse").Number(),
                                 r.At("baseline_mse").Number(), r.At("unseen_share").Number()});
  }
  return s;
}

std::vector<SimulatorFit> ReadSimulators(const JsonNode& n) {
  std::vector<SimulatorFit> out;
  for (std::size_t i = 0; i < n.Size(); ++i) {
    const JsonNode f = n.Index(i);
    out.push_back({f.At("participant").String(), ReadInt(f.At("turns")), ReadInt(f.At("epochs")),
                   f.At("train_mse").Number(), f.At("holdout_mse").Number()});
  }
  return out;
}

std::vector<EvaluationRow> ReadRows(const JsonNode& n) {
  std::vector<EvaluationRow> out;
  for (std::size_t i = 0; i < n.Size(); ++i) {
    const JsonNode r = n.Index(i);
    EvaluationRow row;
    row.policy = r.At("policy").String();
    row.k = ReadInt(r.At("k"));
    row.auc = ReadStat(r.At("auc"));
    row.sensitivity = ReadStat(r.At("sensitivity"));
    row.specificity = ReadStat(r.At("specificity"));
    row.f1 = ReadStat(r.At("f1"));
    const JsonNode per = r.At("per_split_auc");
    for (std::size_t s = 0; s < per.Size(); ++s) row.per_split_auc.push_back(per.Index(s).Number());
    out.push_back(std::move(row));
  }
  return out;
}

std::vector<QuestionCount> ReadQuestionCounts(const JsonNode& n) {
  std::vector<QuestionCount> out;
  for (std::size_t i = 0; i < n.Size(); ++i) {
    const JsonNode q = n.Index(i);
    out.push_back({q.At("question").String(), q.At("category").String(), q.At("text").String(),
                   ReadInt(q.At("count"))});
  }
  return out;
}

PolicySummary ReadPolicy(const JsonNode& n) {
  PolicySummary p;
  const JsonNode windows = n.At("windows");
  for (std::size_t i = 0; i < windows.Size(); ++i)
    p.windows.push_back(
        {windows.Index(i).At("turns").String(), ReadQuestionCounts(windows.Index(i).At("top"))});
  p.last15_top10 = ReadQuestionCounts(n.At("last15_top10"));
  p.budget = ReadInt(n.At("budget"));
  p.episodes = n.At("episodes").Unsigned();
  p.goodbye_early = ReadInt(n.At("goodbye_early"));
  p.goodbye_early_rate = n.At("goodbye_early_rate").Number();
  p.mean_length = n.At("mean_length").Number();
  p.unseen_question_rate = n.At("unseen_question_rate").Number();
  return p;
}

std::vector<AgentTrainingRow> ReadTraining(const JsonNode& n) {
  std::vector<AgentTrainingRow> out;
  for (std::size_t i = 0; i < n.Size(); ++i) {
    const JsonNode t = n.Index(i);
    AgentTrainingRow r;
    r.split = t.At("split").Unsigned();
    r.budget = ReadInt(t.At("budget"));
    r.pretrain_transitions = t.At("pretrain_transitions").Unsigned();
    r.episodes = ReadInt(t.At("episodes"));
    r.steps = t.At("steps").Unsigned();
    r.updates = t.At("updates").Unsigned();
    r.seconds = t.At("seconds").Number();
    r.steps_per_second = t.At("steps_per_second").Number();
    r.final_mean_return = t.At("final_mean_return").Number();
    r.final_accuracy = t.At("final_accuracy").Number();
    r.mean_loss_last = t.At("mean_loss_last").Number();
    out.push_back(r);
  }
  return out;
}

void ReadProvenance(const JsonNode& d, EvaluationResult* e) {
  e->versions_json = d.At("versions").ObjectText();
  e->corpus_sha256 = d.At("corpus_sha256").String();
  e->catalogue_sha256 = d.At("catalogue_sha256").String();
  e->encoder_id = d.At("encoder_id").String();
  e->options = ReadOptions(d.At("options"));
  const JsonNode splits = d.At("splits");
  e->split_count = splits.At("count").Unsigned();
  e->test_fraction = splits.At("test_fraction").Number();
  e->seed = splits.At("seed").Unsigned();
  e->ks = ReadInts(d.At("ks"));
  e->rl_budgets = ReadInts(d.At("rl_budgets"));
  e->participants = d.At("participants").Unsigned();
  e->mci = d.At("mci").Integer();
  e->unlabelled_skipped = ReadInt(d.At("unlabelled_skipped"));
}

EvaluationResult ReadEvaluation(const JsonNode& d) {
  const std::string format = d.At("format").String();
  if (format != kEvaluationFormat)
    throw FieldError{"not an evaluation document (format \"" + format + "\")"};
  EvaluationResult e;
  ReadProvenance(d, &e);
  e.simulator_evaluation = ReadSimulatorEvaluation(d.At("simulator_evaluation"));
  e.simulators = ReadSimulators(d.At("simulators"));
  e.rows = ReadRows(d.At("rows"));
  e.policy = ReadPolicy(d.At("policy"));
  const JsonNode ranked = d.At("ranked_order_split0_top10");
  for (std::size_t i = 0; i < ranked.Size(); ++i)
    e.ranked_order_split0_top10.push_back(
        {ranked.Index(i).At("question").String(), ranked.Index(i).At("auc").Number()});
  e.training = ReadTraining(d.At("training"));
  e.seconds = d.At("seconds").Number();
  return e;
}

}  // namespace

std::string EvaluationResult::ToJson() const {
  Json doc;
  doc["format"] = kEvaluationFormat;
  doc["versions"] = Json::parse(versions_json);
  doc["corpus_sha256"] = corpus_sha256;
  doc["catalogue_sha256"] = catalogue_sha256;
  doc["encoder_id"] = encoder_id;
  doc["options"] = Json::parse(options.json);
  doc["splits"] = {{"count", split_count}, {"test_fraction", test_fraction}, {"seed", seed}};
  doc["ks"] = ks;
  doc["rl_budgets"] = rl_budgets;
  doc["participants"] = participants;
  doc["mci"] = mci;
  doc["unlabelled_skipped"] = unlabelled_skipped;
  doc["simulator_evaluation"] = SimulatorEvaluationJson(simulator_evaluation);
  doc["simulators"] = SimulatorsJson(simulators);
  doc["rows"] = RowsJson(rows);
  doc["policy"] = PolicyJson(policy);
  Json ranked = Json::array();
  for (const RankedQuestion& r : ranked_order_split0_top10)
    ranked.push_back({{"question", r.question}, {"auc", r.auc}});
  doc["ranked_order_split0_top10"] = ranked;
  doc["training"] = TrainingJson(training);
  doc["seconds"] = seconds;
  return doc.dump(2) + "\n";
}

Result<EvaluationResult> EvaluationResult::FromJson(const std::string& text) {
  return json_fields::ReadDocument<EvaluationResult>(text, "evaluation results", ReadEvaluation);
}

}  // namespace screener
