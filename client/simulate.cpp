// screener simulate: simulated screenings through the server.
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "client/commands.h"
#include "common/progress.h"
#include "common/stats.h"

namespace screener::client {
namespace {

using ordered_json = nlohmann::ordered_json;

// A session that never says done would loop forever on a broken server; the
// API caps max_turns at 35, so 1 + 35 answered turns is the real maximum.
constexpr int kSimulateTurnsGuard = 1000;

Result<SimulationResult> SimulateOne(ScreeningApi& api,
                                     const api::ModelParticipantBody& participant,
                                     const std::optional<int>& max_turns) {
  api::CreateSessionRequest request;
  request.participant_ref = participant.id;
  request.mode = "simulated";
  request.simulator = participant.id;
  request.max_turns = max_turns;
  SCREENER_ASSIGN_OR_RETURN(api::SessionCreatedBody created, api.CreateSession(request));
  SimulationResult result;
  result.participant = participant.id;
  if (participant.label == "MCI") result.label = 1;
  if (participant.label == "NL") result.label = 0;
  result.session_id = created.summary.session_id;
  const std::string& id = result.session_id;
  auto abandon = [&api, &id](const Status& s) {
    (void)api.EndSession(id, "client error");
    return s;
  };
  api::NextQuestionBody next = created.next_question;
  std::string last_question;
  std::optional<api::PredictionBody> prediction;
  for (int guard = 0; !next.done; ++guard) {
    if (guard >= kSimulateTurnsGuard)
      return abandon(Status::Internal("the server never finished session " + id));
    api::TurnRequest request;
    request.turn = next.turn;
    request.question_id = next.question.id;
    auto turn = api.PostTurn(id, request);
    if (!turn.ok()) return abandon(turn.status());
    last_question = next.question.id;
    prediction = turn->prediction;
    if (prediction->early_stop && !result.stop_advised_at)
      result.stop_advised_at = prediction->answers;
    next = turn->next_question;
  }
  result.end_reason = DoneReason(last_question);
  SCREENER_ASSIGN_OR_RETURN(api::SessionEndedBody ended, api.EndSession(id, result.end_reason));
  if (ended.prediction) prediction = ended.prediction;
  if (prediction) {
    result.turns = prediction->turns;
    result.answers = prediction->answers;
    if (!prediction->label.empty()) result.p_mci = prediction->p_mci;
    result.predicted = prediction->label;
    result.early_stop = prediction->early_stop;
  }
  return result;
}

ordered_json OptionalNumber(const std::optional<double>& x) {
  return x ? ordered_json(*x) : ordered_json(nullptr);
}

std::string LabelName(const std::optional<int>& label) {
  if (!label) return "";
  return *label == 1 ? "MCI" : "NL";
}

// The --json document: {"bundle_id", "max_turns", "results", "summary"}.
ordered_json SimulationJson(const std::string& bundle_id, const std::optional<int>& max_turns,
                            const std::vector<SimulationResult>& results,
                            const SimulationSummary& summary) {
  ordered_json rows = ordered_json::array();
  for (const SimulationResult& r : results) {
    ordered_json j;
    j["participant"] = r.participant;
    j["label"] = r.label ? ordered_json(LabelName(r.label)) : ordered_json(nullptr);
    j["session_id"] = r.session_id;
    j["turns"] = r.turns;
    j["answers"] = r.answers;
    j["p_mci"] = OptionalNumber(r.p_mci);
    j["predicted"] = r.predicted.empty() ? ordered_json(nullptr) : ordered_json(r.predicted);
    j["correct"] = r.label && r.p_mci ? ordered_json((*r.p_mci >= 0.5) == (*r.label == 1))
                                      : ordered_json(nullptr);
    j["early_stop"] = r.early_stop;
    j["stop_advised_at"] =
        r.stop_advised_at ? ordered_json(*r.stop_advised_at) : ordered_json(nullptr);
    j["end_reason"] = r.end_reason;
    rows.push_back(std::move(j));
  }
  ordered_json doc;
  doc["bundle_id"] = bundle_id;
  doc["max_turns"] = max_turns ? ordered_json(*max_turns) : ordered_json(nullptr);
  doc["results"] = rows;
  doc["summary"] = {{"participants", summary.participants},
                    {"labelled", summary.labelled},
                    {"accuracy", OptionalNumber(summary.accuracy)},
                    {"auc", OptionalNumber(summary.auc)},
                    {"mean_turns", summary.mean_turns}};
  return doc;
}

// The table and the summary line.
std::string SimulationTable(const std::vector<SimulationResult>& results,
                            const SimulationSummary& summary) {
  std::string out;
  auto fmt = [](const std::optional<double>& x) {
    if (!x) return std::string("n/a");
    char b[32];
    std::snprintf(b, sizeof b, "%.3f", *x);
    return std::string(b);
  };
  char line[512];
  std::snprintf(line, sizeof line, "%-16s %-5s %-7s %-9s %7s %-8s %7s %s\n", "participant", "label",
                "P(MCI)", "predicted", "answers", "advice", "stop-at", "session");
  out += line;
  for (const SimulationResult& r : results) {
    const std::string p = r.p_mci ? fmt(r.p_mci) : "-";
    const std::string stop_at = r.stop_advised_at ? std::to_string(*r.stop_advised_at) : "-";
    std::snprintf(line, sizeof line, "%-16s %-5s %-7s %-9s %7d %-8s %7s %s\n",
                  r.participant.c_str(), r.label ? LabelName(r.label).c_str() : "-", p.c_str(),
                  r.predicted.empty() ? "-" : r.predicted.c_str(), r.answers,
                  r.early_stop ? "stop" : "continue", stop_at.c_str(), r.session_id.c_str());
    out += line;
  }
  std::snprintf(line, sizeof line,
                "summary: %d participants (%d labelled): accuracy %s, AUC %s, mean turns %.1f "
                "(greeting included)\n",
                summary.participants, summary.labelled, fmt(summary.accuracy).c_str(),
                fmt(summary.auc).c_str(), summary.mean_turns);
  out += line;
  return out;
}

}  // namespace

SimulationSummary SummariseSimulations(const std::vector<SimulationResult>& results) {
  SimulationSummary s;
  s.participants = static_cast<int>(results.size());
  std::vector<double> scores;
  std::vector<int> labels;
  int correct = 0, positives = 0;
  double turns = 0;
  for (const SimulationResult& r : results) {
    turns += r.turns;
    if (!r.label || !r.p_mci) continue;
    scores.push_back(*r.p_mci);
    labels.push_back(*r.label);
    positives += *r.label;
    correct += ((*r.p_mci >= 0.5) == (*r.label == 1)) ? 1 : 0;
  }
  s.labelled = static_cast<int>(labels.size());
  if (s.labelled > 0) s.accuracy = static_cast<double>(correct) / s.labelled;
  if (positives > 0 && positives < s.labelled) s.auc = RocAuc(scores, labels);
  s.mean_turns = results.empty() ? 0.0 : turns / static_cast<double>(results.size());
  return s;
}

Status RunSimulate(ScreeningApi& api, const SimulateOptions& options, std::ostream& out,
                   std::ostream& err) {
  if (!options.all && options.participants.empty())
    return Status::InvalidArgument("give --participant ID or --all");
  SCREENER_ASSIGN_OR_RETURN(api::ModelBody model, api.GetModel());
  std::vector<api::ModelParticipantBody> chosen;
  if (options.all) {
    chosen = model.participants;
  } else {
    std::map<std::string, const api::ModelParticipantBody*> by_id;
    for (const api::ModelParticipantBody& p : model.participants) by_id[p.id] = &p;
    for (const std::string& id : options.participants) {
      auto it = by_id.find(id);
      if (it == by_id.end())
        return Status::InvalidArgument("participant '" + id + "' is not in bundle " +
                                       model.bundle_id + " (GET /v1/model lists " +
                                       std::to_string(model.participants.size()) +
                                       " participants)");
      chosen.push_back(*it->second);
    }
  }
  if (chosen.empty()) return Status::InvalidArgument("the bundle has no participants");

  std::vector<SimulationResult> results;
  {
    ProgressBar bar("simulate", options.quiet || chosen.size() < 2);
    for (std::size_t i = 0; i < chosen.size(); ++i) {
      auto r = SimulateOne(api, chosen[i], options.max_turns);
      if (!r.ok()) return r.status().WithContext("participant " + chosen[i].id);
      results.push_back(std::move(r).value());
      bar.Update(static_cast<long long>(i) + 1, static_cast<long long>(chosen.size()));
    }
  }
  const SimulationSummary summary = SummariseSimulations(results);

  if (options.json) {
    out << SimulationJson(model.bundle_id, options.max_turns, results, summary).dump(2) << "\n";
    return Status::Ok();
  }
  out << SimulationTable(results, summary);
  if (!summary.auc && summary.labelled > 0) err << "note: AUC needs participants of both labels\n";
  return Status::Ok();
}

}  // namespace screener::client
