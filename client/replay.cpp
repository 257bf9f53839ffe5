#include "client/replay.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "client/prediction_text.h"
#include "models/runtime/screening.h"

namespace screener::client {
namespace {

std::string FormatNumber(double x) {
  std::ostringstream o;
  o.precision(9);
  o << x;
  return o.str();
}

void AddDifference(ReplaySessionReport* r, int turn, std::string what, std::string stored,
                   std::string recomputed) {
  r->differences.push_back({turn, std::move(what), std::move(stored), std::move(recomputed)});
}

// Compares a stored live response vector with its re-encoding; records a
// difference when they disagree.
void CompareVectors(const std::vector<float>& stored, const std::vector<float>& recomputed,
                    int turn, double tolerance, ReplaySessionReport* r) {
  if (stored.size() != recomputed.size()) {
    AddDifference(r, turn, "response_vector", std::to_string(stored.size()) + " values",
                  std::to_string(recomputed.size()) + " values");
    return;
  }
  double worst = 0;
  std::size_t at = 0;
  for (std::size_t i = 0; i < stored.size(); ++i) {
    const double d = std::fabs(static_cast<double>(stored[i]) - static_cast<double>(recomputed[i]));
    if (d > worst || std::isnan(d)) {
      worst = std::isnan(d) ? INFINITY : d;
      at = i;
    }
  }
  if (worst > tolerance)
    AddDifference(r, turn, "response_vector",
                  "value " + FormatNumber(stored[at]) + " at dimension " + std::to_string(at),
                  "value " + FormatNumber(recomputed[at]) + " (largest of the differences)");
}

// The report of `session` before any turn is replayed.
ReplaySessionReport SessionHeader(const SessionRecord& session,
                                  const std::vector<TurnRecord>& turns) {
  ReplaySessionReport r;
  r.session_id = session.id;
  r.mode = session.mode;
  r.status = session.status;
  r.end_reason = session.end_reason;
  r.bundle_id = session.bundle_id;
  r.stored_turns = static_cast<int>(turns.size());
  return r;
}

// Starts the bundle's screening with the session's settings; nullopt, with
// r->not_replayed saying why, when it cannot.
std::optional<ScreeningSession> StartReplay(const Bundle& bundle,
                                            const QuestionCatalogue& catalogue,
                                            const SessionRecord& session, ReplaySessionReport* r) {
  ScreeningOptions so;
  so.max_turns = session.max_turns;
  if (session.mode == "simulated") {
    so.simulator = bundle.FindParticipant(session.simulator);
    if (so.simulator < 0) {
      r->not_replayed = "simulator '" + session.simulator + "' is not a participant of bundle " +
                        bundle.bundle_id;
      return std::nullopt;
    }
  }
  auto engine = ScreeningSession::Start(bundle, catalogue, so);
  if (!engine.ok()) {
    r->not_replayed = engine.status().message();
    return std::nullopt;
  }
  return std::move(engine).value();
}

void Diverge(ReplaySessionReport* r, int turn, std::string reason) {
  r->diverged_at = turn;
  r->diverged_reason = std::move(reason);
}

// The response vector to apply for stored turn `t`: the stored one for a
// simulated session, else the answer re-encoded (compared with the stored
// one); nullopt when the answer cannot be encoded (the replay diverges).
std::optional<std::vector<float>> TurnVector(const ScreeningSession& engine, const TurnRecord& t,
                                             const ReplayOptions& options, ReplaySessionReport* r) {
  if (engine.simulated()) return t.response_vector;
  auto encoded = engine.ResponseVector(t.response_text);
  if (!encoded.ok()) {
    AddDifference(r, t.turn, "response_vector",
                  std::to_string(t.response_vector.size()) + " values",
                  "error: " + encoded.status().message());
    Diverge(r, t.turn, "the stored answer cannot be encoded: " + encoded.status().message());
    return std::nullopt;
  }
  CompareVectors(t.response_vector, *encoded, t.turn, options.vector_tolerance, r);
  return std::move(encoded).value();
}

// Compares the recomputed prediction after stored turn `t` with the stored one.
void ComparePrediction(const ScreeningPrediction& p, const TurnRecord& t,
                       const ReplayOptions& options, ReplaySessionReport* r) {
  if (!(std::fabs(p.p_mci - t.p_mci) <= options.p_tolerance))
    AddDifference(r, t.turn, "p_mci", FormatNumber(t.p_mci), FormatNumber(p.p_mci));
  if (p.tau != t.tau) AddDifference(r, t.turn, "tau", std::to_string(t.tau), std::to_string(p.tau));
  r->prediction = ReplayPrediction{p.p_mci, p.label, p.answers, p.early_stop};
}

// Replays stored turn `t` through `engine`; false when the replay diverges
// there (r says why) and stops.
bool ReplayTurn(const QuestionCatalogue& catalogue, const TurnRecord& t,
                const ReplayOptions& options, ScreeningSession* engine, ReplaySessionReport* r) {
  const NextQuestion next = engine->Next();
  if (next.done) {
    Diverge(r, t.turn,
            "the bundle's screening had finished before stored turn " + std::to_string(t.turn));
    return false;
  }
  const std::string& asked = catalogue.question(next.question).id;
  // A clinician's choice is not the bundle's to reproduce; its answer still replays.
  if (asked != t.question_id && t.chosen_by == "agent")
    AddDifference(r, t.turn, "question", t.question_id, asked);
  const std::optional<std::size_t> stored_question = catalogue.IndexOf(t.question_id);
  if (!stored_question) {
    Diverge(r, t.turn, "stored question " + t.question_id + " is not in the catalogue");
    return false;
  }
  const std::optional<std::vector<float>> vector = TurnVector(*engine, t, options, r);
  if (!vector) return false;
  const Status applied = engine->Apply(*stored_question, *vector);
  if (!applied.ok()) {
    Diverge(r, t.turn, applied.message());
    return false;
  }
  ++r->replayed_turns;
  ComparePrediction(engine->prediction(), t, options, r);
  return true;
}

}  // namespace

ReplaySessionReport ReplaySession(const Bundle& bundle, const QuestionCatalogue& catalogue,
                                  const SessionRecord& session,
                                  const std::vector<TurnRecord>& turns,
                                  const ReplayOptions& options) {
  ReplaySessionReport r = SessionHeader(session, turns);
  auto engine = StartReplay(bundle, catalogue, session, &r);
  if (!engine) return r;
  for (const TurnRecord& t : turns) {
    if (!ReplayTurn(catalogue, t, options, &*engine, &r)) break;
  }
  return r;
}

Result<ReplayReport> ReplayStore(Store& store, const Bundle& bundle,
                                 const QuestionCatalogue& catalogue,
                                 const std::optional<std::string>& session_id,
                                 const ReplayOptions& options) {
  std::vector<SessionRecord> records;
  if (session_id) {
    SCREENER_ASSIGN_OR_RETURN(std::optional<SessionRecord> record, store.GetSession(*session_id));
    if (!record) return Status::NotFound("no session " + *session_id + " in the store");
    records.push_back(std::move(*record));
  } else {
    std::string after;
    for (;;) {
      SCREENER_ASSIGN_OR_RETURN(SessionPage page,
                                store.ListSessions(std::nullopt, kStoreMaxPageSize, after));
      for (SessionRecord& s : page.items) records.push_back(std::move(s));
      if (page.next_cursor.empty()) break;
      after = page.next_cursor;
    }
  }
  ReplayReport report;
  report.bundle_id = bundle.bundle_id;
  report.p_tolerance = options.p_tolerance;
  const long long total = static_cast<long long>(records.size());
  for (const SessionRecord& s : records) {
    SCREENER_ASSIGN_OR_RETURN(std::vector<TurnRecord> turns, store.GetTurns(s.id));
    ReplaySessionReport r = ReplaySession(bundle, catalogue, s, turns, options);
    report.identical += r.identical() ? 1 : 0;
    report.diverged += r.diverged_at ? 1 : 0;
    report.not_replayed += r.not_replayed.empty() ? 0 : 1;
    report.differences += static_cast<long long>(r.differences.size());
    report.sessions.push_back(std::move(r));
    if (options.progress) options.progress(static_cast<long long>(report.sessions.size()), total);
  }
  return report;
}

std::string ReplayReportJson(const ReplayReport& report) {
  using json = nlohmann::ordered_json;
  json sessions = json::array();
  for (const ReplaySessionReport& s : report.sessions) {
    json diffs = json::array();
    for (const ReplayDifference& d : s.differences)
      diffs.push_back(
          {{"turn", d.turn}, {"what", d.what}, {"stored", d.stored}, {"recomputed", d.recomputed}});
    json j;
    j["session_id"] = s.session_id;
    j["mode"] = s.mode;
    j["status"] = s.status;
    j["end_reason"] = s.end_reason;
    j["bundle_id"] = s.bundle_id;
    j["stored_turns"] = s.stored_turns;
    j["replayed_turns"] = s.replayed_turns;
    j["prediction"] = s.prediction ? json{{"p_mci", s.prediction->p_mci},
                                          {"label", s.prediction->label},
                                          {"answers", s.prediction->answers},
                                          {"early_stop", s.prediction->early_stop}}
                                   : json(nullptr);
    j["differences"] = diffs;
    j["diverged_at"] = s.diverged_at ? json(*s.diverged_at) : json(nullptr);
    j["diverged_reason"] = s.diverged_reason;
    j["not_replayed"] = s.not_replayed;
    sessions.push_back(std::move(j));
  }
  const int n = static_cast<int>(report.sessions.size());
  json out;
  out["bundle_id"] = report.bundle_id;
  out["p_tolerance"] = report.p_tolerance;
  out["sessions"] = sessions;
  out["summary"] = {{"sessions", n},
                    {"identical", report.identical},
                    {"with_differences", n - report.identical},
                    {"diverged", report.diverged},
                    {"not_replayed", report.not_replayed},
                    {"differences", report.differences}};
  return out.dump(2) + "\n";
}

std::string ReplayReportText(const ReplayReport& report) {
  std::ostringstream o;
  const int n = static_cast<int>(report.sessions.size());
  o << "replayed " << n << " session" << (n == 1 ? "" : "s") << " through bundle "
    << ShortId(report.bundle_id) << " (P(MCI) tolerance " << report.p_tolerance << ")\n";
  for (const ReplaySessionReport& s : report.sessions) {
    o << "  " << s.session_id << " " << s.mode << " " << s.status;
    if (!s.end_reason.empty()) o << " (" << s.end_reason << ")";
    o << ", " << s.stored_turns << " turn" << (s.stored_turns == 1 ? "" : "s");
    if (s.bundle_id != report.bundle_id) o << ", served by " << ShortId(s.bundle_id);
    o << ": ";
    if (!s.not_replayed.empty()) {
      o << "not replayed: " << s.not_replayed << "\n";
      continue;
    }
    if (s.identical()) {
      o << "identical\n";
    } else {
      o << s.differences.size() << " difference" << (s.differences.size() == 1 ? "" : "s");
      if (s.diverged_at) o << ", diverged at turn " << *s.diverged_at;
      o << "\n";
    }
    if (s.prediction)
      o << "      recomputed: "
        << PredictionSummary(s.prediction->p_mci, s.prediction->label, s.prediction->answers,
                             s.prediction->early_stop)
        << "\n";
    if (s.identical()) continue;
    for (const ReplayDifference& d : s.differences)
      o << "      turn " << d.turn << " " << d.what << ": stored " << d.stored << ", recomputed "
        << d.recomputed << "\n";
    if (s.diverged_at)
      o << "      diverged at turn " << *s.diverged_at << ": " << s.diverged_reason << "\n";
  }
  o << "summary: " << n << " session" << (n == 1 ? "" : "s") << ", " << report.identical
    << " identical, " << (n - report.identical) << " with differences (" << report.diverged
    << " diverged, " << report.not_replayed << " not replayed), " << report.differences
    << " difference" << (report.differences == 1 ? "" : "s") << "\n";
  return o.str();
}

}  // namespace screener::client
