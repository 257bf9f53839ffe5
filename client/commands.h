// The `screener` commands that talk to a screening server: simulate,
// interview, sessions list/show/export. Each is a function of a ScreeningApi
// (HttpScreeningApi in production, a fake in tests), its options and its
// streams; the command line (cli.h) only parses flags and maps the returned
// Status to an exit code. Results go to `out` (text, or one JSON document
// with `json`); notes and progress go to `err`.
//
// Errors: those of ScreeningApi (api_client.h), plus kInvalidArgument for
// bad input that only shows at run time (an unknown participant, nothing to
// export) and kIOError when the export file cannot be written.
//
// Thread-safety: functions; one call per ScreeningApi at a time.
#pragma once

#include <csignal>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "client/api_client.h"
#include "common/corpus.h"
#include "common/status.h"

namespace screener::client {

// ---------------------------------------------------------------- simulate

struct SimulateOptions {
  std::vector<std::string> participants;  // bundle participant ids; ignored with `all`
  bool all = false;                       // every participant of the bundle (GET /v1/model)
  std::optional<int> max_turns;           // nullopt: the server's default (the bundle's T)
  bool json = false;
  bool quiet = false;  // no progress bar (it is drawn only on a terminal anyway)
};

// One simulated screening.
struct SimulationResult {
  std::string participant;
  std::optional<int> label;  // 1 MCI, 0 NL (the bundle's training label); nullopt: none
  std::string session_id;
  int turns = 0;    // answered API turns, the greeting included
  int answers = 0;  // answers the final prediction rests on
  std::optional<double> p_mci;
  std::string predicted;    // "MCI" | "NL" (P(MCI) >= 0.5)
  bool early_stop = false;  // the final prediction's stop advice
  // The answers of the first prediction that advised stopping (the bundle's
  // stop rule); nullopt: never advised.
  std::optional<int> stop_advised_at;
  std::string end_reason;  // "goodbye" | "budget"
};

struct SimulationSummary {
  int participants = 0;
  int labelled = 0;                // with a label and a prediction
  std::optional<double> accuracy;  // over labelled; nullopt when none
  std::optional<double> auc;       // P(MCI) vs label; nullopt unless both classes occur
  double mean_turns = 0;           // over all participants
};

// Accuracy and AUC (screener::RocAuc) over the results that have a label
// and a prediction; mean turns over all.
SimulationSummary SummariseSimulations(const std::vector<SimulationResult>& results);

// Runs one simulated session per participant through the server: POST
// /v1/sessions (mode simulated, simulator = the id, max_turns), then POST
// each pending turn without text (the server answers with the next
// question) until done, then POST end (reason "goodbye" or "budget"). A
// session that fails midway is ended with reason "client error" (best
// effort) and the error returned. Prints a table (with the final prediction's
// answers and the answer count at which stopping was first advised) and the
// summary, or with
// `json` {"bundle_id", "max_turns", "results": [...], "summary": {...}}.
// kInvalidArgument: neither participants nor `all`, or an id that is not a
// participant of the bundle.
Status RunSimulate(ScreeningApi& api, const SimulateOptions& options, std::ostream& out,
                   std::ostream& err);

// ---------------------------------------------------------------- interview

struct InterviewOptions {
  std::string participant_ref = "interview";  // pseudonymous reference stored with the session
  std::optional<int> max_turns;               // nullopt: the server's default
  bool json = false;    // conversation on `err`, the final result as JSON on `out`
  bool prompt = false;  // print "> " before reading (when stdin is a terminal)
  // Set (by a SIGINT handler) when the user presses Ctrl-C; null: never. Read
  // after every answer and every request: the session is then ended with
  // reason "interrupted" and RunInterview returns kCancelled.
  const volatile std::sig_atomic_t* interrupted = nullptr;
};

// A live screening at the terminal: creates a live session, shows each
// question, reads one answer line from `in` and posts it, shows the running
// prediction ("P(MCI) 0.412 -> NL from 3 answers (advice: continue)", tau, and
// a note once the server advises stopping). Empty (blank) lines
// are asked again, not sent; so are lines over 16 KiB or not UTF-8. Ends
// when the server says done (reason "goodbye" or "budget") or at the end of
// `in` (Ctrl-D; reason "eof") or on Ctrl-C (`interrupted`; reason
// "interrupted", kCancelled), always with POST end, so the session is closed
// cleanly. The interviewer may ask another question than the suggestion:
// "/find WORDS" lists catalogue questions, "/ask QUESTION_ID" asks one (sent
// with chosen_by "clinician"; one the server cannot ask now is reported and
// the suggestion asked again), "/skip" asks the policy's second candidate,
// "/suggested" goes back; a line starting "//" is an answer starting "/".
Status RunInterview(ScreeningApi& api, const InterviewOptions& options, std::istream& in,
                    std::ostream& out, std::ostream& err);

// ---------------------------------------------------------------- sessions

// Every session visible to the token (GET /v1/sessions, all pages): a table,
// or with `json` one SessionList body holding them all ({"sessions": [...],
// "next": null}, api::ToJson).
Status RunSessionsList(ScreeningApi& api, bool json, std::ostream& out);

// One session with its transcript and state; with `json` the SessionDetail
// body as the server writes it (api::ToJson, indented).
Status RunSessionsShow(ScreeningApi& api, const std::string& session_id, bool json,
                       std::ostream& out);

struct ExportOptions {
  std::vector<std::string> session_ids;  // ignored with `all`
  bool all = false;                      // every visible session
  std::string out_path;                  // the JSONL file to write (replaced atomically)
  bool json = false;
};

// The transcript of a live session as import-format lines (docs/formats.md):
// participant = participant_ref, conversation = session id; per API turn k,
// an interviewer line (turn 2k-1, the question's text, question_id set) and
// a participant line (turn 2k, response_text). Simulated sessions have no
// text: the result is empty for them (and for sessions without turns).
std::vector<TranscriptLine> SessionTranscriptLines(const api::SessionDetailBody& session);

// Writes the live sessions among the selected ones to options.out_path as
// JSONL that `screener-lab import` accepts; simulated sessions and sessions
// without turns are skipped with a note on `err`. kInvalidArgument when
// nothing is left to export (no file is written then).
Status RunSessionsExport(ScreeningApi& api, const ExportOptions& options, std::ostream& out,
                         std::ostream& err);

}  // namespace screener::client
