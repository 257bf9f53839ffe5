// screener sessions list | show | export.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <string>

#include "client/commands.h"
#include "client/prediction_text.h"
#include "common/utc_time.h"

namespace screener::client {
namespace {

using ordered_json = nlohmann::ordered_json;

// "2026-12-14 10:11:12Z" for a time in ms since the epoch (UTC).
std::string FormatTime(std::int64_t ms) { return FormatUtcMs(ms, ' '); }

// The sessions to export: all of the store's (--all), or the given IDs
// without repeats, in order.
Result<std::vector<std::string>> SessionsToExport(ScreeningApi& api, const ExportOptions& options) {
  std::vector<std::string> ids;
  if (options.all) {
    SCREENER_ASSIGN_OR_RETURN(std::vector<api::SessionListItemBody> sessions, api.ListSessions());
    for (const api::SessionListItemBody& s : sessions) ids.push_back(s.session_id);
  } else {
    std::set<std::string> seen;
    for (const std::string& id : options.session_ids)
      if (seen.insert(id).second) ids.push_back(id);
  }
  if (ids.empty()) return Status::InvalidArgument("no sessions to export (give IDs or --all)");
  return ids;
}

// Why session `d` has no transcript to export ("" when it has one).
std::string ExportSkipReason(const api::SessionDetailBody& d) {
  if (d.summary.mode != "live") return "simulated: no text";
  if (d.transcript.empty()) return "no turns";
  return "";
}

void PrintExported(const ExportOptions& options, int exported, long long lines,
                   const ordered_json& skipped, std::ostream& out) {
  if (options.json) {
    out << ordered_json{{"out", options.out_path},
                        {"sessions", exported},
                        {"lines", lines},
                        {"skipped", skipped}}
               .dump(2)
        << "\n";
  } else {
    out << "exported " << exported << " session" << (exported == 1 ? "" : "s") << " (" << lines
        << " lines) to " << options.out_path;
    if (!skipped.empty()) out << "; skipped " << skipped.size();
    out << "\n";
  }
}

}  // namespace

Status RunSessionsList(ScreeningApi& api, bool json, std::ostream& out) {
  SCREENER_ASSIGN_OR_RETURN(std::vector<api::SessionListItemBody> sessions, api.ListSessions());
  if (json) {
    // Every page in one: a SessionList body as the server writes its last page.
    out << IndentJson(api::ToJson(api::SessionListBody{sessions, ""})) << "\n";
    return Status::Ok();
  }
  char line[512];
  std::snprintf(line, sizeof line, "%-32s %-20s %-9s %-6s %9s %-20s %s\n", "session",
                "participant_ref", "mode", "status", "max_turns", "created (UTC)", "bundle");
  out << line;
  for (const api::SessionListItemBody& s : sessions) {
    std::snprintf(line, sizeof line, "%-32s %-20s %-9s %-6s %9d %-20s %s\n", s.session_id.c_str(),
                  s.participant_ref.c_str(), s.mode.c_str(), s.status.c_str(), s.max_turns,
                  FormatTime(s.created_ms).c_str(), ShortId(s.bundle_id).c_str());
    out << line;
  }
  out << sessions.size() << " session" << (sessions.size() == 1 ? "" : "s") << "\n";
  return Status::Ok();
}

Status RunSessionsShow(ScreeningApi& api, const std::string& session_id, bool json,
                       std::ostream& out) {
  SCREENER_ASSIGN_OR_RETURN(api::SessionDetailBody d, api.GetSession(session_id));
  if (json) {
    out << IndentJson(api::ToJson(d)) << "\n";
    return Status::Ok();
  }
  const api::SessionSummaryBody& s = d.summary;
  out << "session " << s.session_id << "\n";
  out << "  participant_ref " << s.participant_ref << ", " << s.mode;
  if (!s.simulator.empty()) out << " (simulator " << s.simulator << ")";
  out << ", " << s.status << ", max_turns " << s.max_turns << ", bundle " << ShortId(s.bundle_id)
      << ", created " << FormatTime(s.created_ms) << "\n";
  if (d.prediction)
    out << "  prediction: " << PredictionSummary(*d.prediction) << ", tau " << d.prediction->tau
        << "\n";
  if (!d.stale.empty()) out << "  stale: " << d.stale << "\n";
  for (const api::TranscriptEntryBody& t : d.transcript) {
    char p[64];
    std::snprintf(p, sizeof p, "P(MCI) %.3f from %d answer%s, tau %d", t.p_mci, t.turn,
                  t.turn == 1 ? "" : "s", t.tau);
    out << "  [" << t.turn << "] " << t.question_id << ": " << t.question_text << "\n";
    out << "      " << (t.response_text.empty() ? "(simulated answer)" : t.response_text) << "\n";
    out << "      " << p << "\n";
  }
  if (d.next_question && s.status == "open") {
    if (d.next_question->done) {
      out << "  next: done (end the session)\n";
    } else {
      out << "  next: [" << d.next_question->turn << "] " << d.next_question->question.id << ": "
          << d.next_question->question.text << "\n";
    }
  }
  return Status::Ok();
}

std::vector<TranscriptLine> SessionTranscriptLines(const api::SessionDetailBody& session) {
  std::vector<TranscriptLine> lines;
  if (session.summary.mode != "live") return lines;
  for (const api::TranscriptEntryBody& t : session.transcript) {
    TranscriptLine q;
    q.participant = session.summary.participant_ref;
    q.conversation = session.summary.session_id;
    q.turn = 2 * static_cast<std::int64_t>(t.turn) - 1;
    q.speaker = Speaker::kInterviewer;
    // The server sends the text asked (the catalogue's unless reworded); an
    // id it no longer knows has none, and the importer wants interviewer
    // words, so the id stands in.
    q.text = t.question_text.empty() ? t.question_id : t.question_text;
    q.question_id = t.question_id;
    q.chosen_by = t.chosen_by;
    lines.push_back(std::move(q));
    TranscriptLine a;
    a.participant = session.summary.participant_ref;
    a.conversation = session.summary.session_id;
    a.turn = 2 * static_cast<std::int64_t>(t.turn);
    a.speaker = Speaker::kParticipant;
    a.text = t.response_text;
    lines.push_back(std::move(a));
  }
  return lines;
}

Status RunSessionsExport(ScreeningApi& api, const ExportOptions& options, std::ostream& out,
                         std::ostream& err) {
  if (options.out_path.empty()) return Status::InvalidArgument("--out FILE is required");
  SCREENER_ASSIGN_OR_RETURN(const std::vector<std::string> ids, SessionsToExport(api, options));
  std::string text;
  int exported = 0;
  long long lines = 0;
  ordered_json skipped = ordered_json::array();
  for (const std::string& id : ids) {
    SCREENER_ASSIGN_OR_RETURN(api::SessionDetailBody d, api.GetSession(id));
    const std::string why = ExportSkipReason(d);
    if (!why.empty()) {
      err << "note: skipping session " << id << " (" << why << ")\n";
      skipped.push_back({{"session_id", id}, {"reason", why}});
      continue;
    }
    for (const TranscriptLine& l : SessionTranscriptLines(d)) {
      text += FormatTranscriptLine(l);
      text += '\n';
      ++lines;
    }
    ++exported;
  }
  if (exported == 0)
    return Status::InvalidArgument("nothing to export: none of the " + std::to_string(ids.size()) +
                                   " selected sessions is a live session with turns");
  SCREENER_RETURN_IF_ERROR(WriteFileAtomically(options.out_path, text));
  PrintExported(options, exported, lines, skipped, out);
  return Status::Ok();
}

}  // namespace screener::client
