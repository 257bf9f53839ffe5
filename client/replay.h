// Offline replay of stored screening sessions through a bundle (`screener
// replay`): would this (possibly newer) bundle have asked the same questions
// and given the same predictions as the bundle that served the sessions?
//
// For every stored turn the session is re-run in a fresh ScreeningSession
// (models/include/screener/models/screening.h):
//   - the question the bundle's agent asks at that turn is compared with the
//     stored question_id;
//   - the answer's vector: live sessions re-encode the stored response_text
//     with the bundle's encoder and scaler (ScreeningSession::ResponseVector)
//     and compare it with the stored vector; simulated sessions use the
//     stored vector (the simulator's answer when the session ran);
//   - after applying that vector to the stored question, the recomputed
//     P(MCI) and tau are compared with the stored ones.
// Every difference is reported. Once the agent asks another question than
// the stored one, the stored question is applied only if the engine accepts
// it; ScreeningSession::Apply refuses a question that is not the pending
// one, so in practice the session stops there and is reported as "diverged
// at turn N" (nothing after it can be compared).
//
// The store is only read (GetSession, ListSessions, GetTurns).
//
// Thread-safety: functions of their arguments; the bundle is read-only.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/catalogue.h"
#include "common/status.h"
#include "models/runtime/bundle.h"
#include "server/store/store.h"

namespace screener::client {

struct ReplayOptions {
  // Largest |stored - recomputed| P(MCI) taken as equal. Default 1e-6: far
  // above float rounding in the scorer, far below any meaningful change.
  double p_tolerance = 1e-6;
  // Largest |stored - recomputed| element of a live response vector taken as
  // equal. Default 1e-6 (the vectors are stored bit-exact as float32).
  double vector_tolerance = 1e-6;
  // Called after each session with (done, total); empty: none.
  std::function<void(long long, long long)> progress;
};

// One difference between a stored turn and its replay.
struct ReplayDifference {
  int turn = 0;      // API turn (1 is the greeting); 0: the session as a whole
  std::string what;  // "question" | "p_mci" | "tau" | "response_vector" | "session"
  std::string stored;
  std::string recomputed;
};

// The replayed session's prediction after its last replayed turn.
struct ReplayPrediction {
  double p_mci = 0.5;
  std::string label;        // "MCI" | "NL"
  int answers = 0;          // answers it rests on
  bool early_stop = false;  // the bundle's stop rule advises stopping
};

struct ReplaySessionReport {
  std::string session_id;
  std::string mode;    // "live" | "simulated"
  std::string status;  // "open" | "ended"
  std::string end_reason;
  std::string bundle_id;  // the bundle that served the session
  int stored_turns = 0;
  int replayed_turns = 0;                      // turns re-run and compared
  std::optional<ReplayPrediction> prediction;  // nullopt: no turn replayed
  std::vector<ReplayDifference> differences;
  // The turn at which the replay stopped because the engine refused the
  // stored question (or had already finished); nullopt: replayed to the end.
  std::optional<int> diverged_at;
  std::string diverged_reason;
  // Non-empty when the session could not be started in this bundle at all
  // (e.g. its simulator is not a participant of the bundle, or its max_turns
  // exceeds the bundle's T); then nothing was compared.
  std::string not_replayed;

  bool identical() const { return differences.empty() && !diverged_at && not_replayed.empty(); }
};

struct ReplayReport {
  std::string bundle_id;  // the bundle replayed through
  double p_tolerance = 0;
  std::vector<ReplaySessionReport> sessions;
  int identical = 0;          // sessions with no difference
  int diverged = 0;           // sessions stopped by a refused question
  int not_replayed = 0;       // sessions that could not be started
  long long differences = 0;  // all differences of all sessions
};

// Replays one stored session (its record and turns, in turn order) through
// `bundle`. Never fails: what cannot be replayed is in the report.
ReplaySessionReport ReplaySession(const Bundle& bundle, const QuestionCatalogue& catalogue,
                                  const SessionRecord& session,
                                  const std::vector<TurnRecord>& turns,
                                  const ReplayOptions& options);

// Replays session `session_id`, or every session of the store (oldest
// first) when it is nullopt. Errors: the store's (read) errors; kNotFound
// when `session_id` is not in the store.
Result<ReplayReport> ReplayStore(Store& store, const Bundle& bundle,
                                 const QuestionCatalogue& catalogue,
                                 const std::optional<std::string>& session_id,
                                 const ReplayOptions& options);

// The report as a JSON document (pretty-printed, with a trailing newline):
// {"bundle_id", "p_tolerance", "sessions": [{"session_id", "mode", "status",
//  "end_reason", "bundle_id", "stored_turns", "replayed_turns", "prediction"
//  ({"p_mci", "label", "answers", "early_stop"} or null), "differences":
//  [{"turn", "what", "stored", "recomputed"}], "diverged_at" (int or null),
//  "diverged_reason", "not_replayed"}], "summary": {"sessions", "identical",
//  "with_differences", "diverged", "not_replayed", "differences"}}.
std::string ReplayReportJson(const ReplayReport& report);
// The report as text for a terminal: one line per session, its recomputed
// prediction ("P(MCI) 0.412 -> NL from 3 answers (advice: continue)") and
// differences indented below, then a summary line.
std::string ReplayReportText(const ReplayReport& report);

}  // namespace screener::client
