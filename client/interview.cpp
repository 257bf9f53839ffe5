// screener interview: a live screening at the terminal.
#include <cstdio>
#include <istream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "client/commands.h"
#include "client/prediction_text.h"

namespace screener::client {
namespace {

// The API's limit on response_text (schema/openapi.yaml, PostTurn).
constexpr std::size_t kMaxAnswerBytes = std::size_t{16} * 1024;
constexpr int kMaxTurnsGuard = 1000;

std::string Trim(const std::string& s) {
  const char* ws = " \t\r\n\f\v";
  const std::size_t b = s.find_first_not_of(ws);
  if (b == std::string::npos) return "";
  const std::size_t e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

std::string PredictionLine(const api::PredictionBody& p) {
  std::string line = "  " + PredictionSummary(p);
  if (!p.label.empty()) line += "   tau " + std::to_string(p.tau);
  if (p.early_stop)
    line +=
        "\n  early stop suggested by the bundle's stop rule: you may end the interview (Ctrl-D)";
  return line;
}

// Reads the next non-empty, sendable answer; nullopt at the end of input.
std::optional<std::string> ReadAnswer(std::istream& in, std::ostream& talk, bool prompt) {
  std::string line;
  for (;;) {
    if (prompt) talk << "> " << std::flush;
    if (!std::getline(in, line)) return std::nullopt;
    std::string answer = Trim(line);
    if (answer.empty()) {
      talk << "  (an empty answer is not sent: type the answer, or Ctrl-D to stop)\n";
      continue;
    }
    if (answer.size() > kMaxAnswerBytes) {
      talk << "  (the answer is over 16 KiB: type a shorter one)\n";
      continue;
    }
    if (!IsValidUtf8(answer)) {
      talk << "  (the answer is not valid UTF-8: type it again)\n";
      continue;
    }
    return answer;
  }
}

bool Interrupted(const InterviewOptions& options) {
  return options.interrupted != nullptr && *options.interrupted != 0;
}

// Creates the live session and tells the participant how to answer.
Result<api::SessionCreatedBody> CreateLiveSession(ScreeningApi& api,
                                                  const InterviewOptions& options,
                                                  std::ostream& talk) {
  api::CreateSessionRequest request;
  request.participant_ref = options.participant_ref;
  request.mode = "live";
  request.max_turns = options.max_turns;
  SCREENER_ASSIGN_OR_RETURN(api::SessionCreatedBody created, api.CreateSession(request));
  talk << "session " << created.summary.session_id << " (live, up to " << created.summary.max_turns
       << " questions after the greeting). Answer each question on one line; Ctrl-D or Ctrl-C ends "
          "it.\n";
  return created;
}

// Where an interview stands between questions.
struct InterviewProgress {
  api::NextQuestionBody next;  // the question to ask
  std::optional<api::PredictionBody> prediction;
  std::string last_question;  // id of the last question answered
  bool eof = false;           // the input ended
};

// Asks questions and posts the answers until the server is done, the input
// ends or the user interrupts. A failed post or a server that never finishes
// ends the session and returns the error.
Status AskQuestions(ScreeningApi& api, const InterviewOptions& options, const std::string& id,
                    std::istream& in, std::ostream& talk, InterviewProgress* progress) {
  api::NextQuestionBody& next = progress->next;
  for (int guard = 0; !next.done && !Interrupted(options); ++guard) {
    if (guard >= kMaxTurnsGuard) {
      (void)api.EndSession(id, "client error");
      return Status::Internal("the server never finished session " + id);
    }
    talk << "\n[" << next.turn << "] " << next.question.text << "\n";
    std::optional<std::string> answer = ReadAnswer(in, talk, options.prompt);
    if (Interrupted(options)) break;  // Ctrl-C while reading: the read failed with EINTR
    if (!answer) {
      progress->eof = true;
      break;
    }
    auto result = api.PostTurn(id, {next.turn, next.question.id, *answer});
    if (!result.ok()) {
      (void)api.EndSession(id, Interrupted(options) ? "interrupted" : "client error");
      if (Interrupted(options)) return Status::Cancelled("interrupted: session " + id + " ended");
      return result.status();
    }
    progress->last_question = next.question.id;
    progress->prediction = result->prediction;
    talk << PredictionLine(result->prediction) << "\n";
    next = result->next_question;
  }
  return Status::Ok();
}

void PrintEnd(const std::string& id, const std::string& reason,
              const std::optional<api::PredictionBody>& prediction, std::ostream& talk) {
  talk << "\nsession " << id << " ended (" << reason << ")";
  if (prediction && !prediction->label.empty()) {
    talk << ": " << PredictionSummary(*prediction);
  } else {
    talk << ": no answers, no prediction";
  }
  talk << "\n";
}

void WriteInterviewJson(const std::string& id, const InterviewOptions& options,
                        const std::string& reason, const api::SessionEndedBody& ended,
                        const std::optional<api::PredictionBody>& prediction, std::ostream& out) {
  nlohmann::ordered_json j;
  j["session_id"] = id;
  j["participant_ref"] = options.participant_ref;
  j["end_reason"] = reason;
  j["status"] = ended.summary.status;
  // The prediction exactly as the server writes it (api::ToJson).
  j["prediction"] = prediction ? nlohmann::ordered_json::parse(api::ToJson(*prediction))
                               : nlohmann::ordered_json(nullptr);
  out << j.dump(2) << "\n";
}

}  // namespace

Status RunInterview(ScreeningApi& api, const InterviewOptions& options, std::istream& in,
                    std::ostream& out, std::ostream& err) {
  std::ostream& talk = options.json ? err : out;
  SCREENER_ASSIGN_OR_RETURN(api::SessionCreatedBody created, CreateLiveSession(api, options, talk));
  const std::string id = created.summary.session_id;
  InterviewProgress progress;
  progress.next = created.next_question;
  SCREENER_RETURN_IF_ERROR(AskQuestions(api, options, id, in, talk, &progress));
  const bool stopped = Interrupted(options);
  const std::string reason = stopped        ? "interrupted"
                             : progress.eof ? "eof"
                                            : DoneReason(progress.last_question);
  SCREENER_ASSIGN_OR_RETURN(api::SessionEndedBody ended, api.EndSession(id, reason));
  if (ended.prediction) progress.prediction = ended.prediction;
  PrintEnd(id, reason, progress.prediction, talk);
  if (options.json) WriteInterviewJson(id, options, reason, ended, progress.prediction, out);
  if (stopped) return Status::Cancelled("interrupted: session " + id + " ended");
  return Status::Ok();
}

}  // namespace screener::client
