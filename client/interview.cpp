// screener interview: a live screening at the terminal.
#include <algorithm>
#include <cstdio>
#include <istream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "client/commands.h"
#include "client/prediction_text.h"

namespace screener::client {
namespace {

// The API's limit on response_text (schema/openapi.yaml, PostTurn).
constexpr std::size_t kMaxAnswerBytes = std::size_t{16} * 1024;
constexpr int kInterviewTurnsGuard = 1000;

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
  if (!p.label.empty() && p.outlook_answers > 0) {
    char range[96];
    std::snprintf(range, sizeof range, "\n  after the %d question%s left: likely (80%%) %.2f-%.2f",
                  p.outlook_answers, p.outlook_answers == 1 ? "" : "s", p.p_mci_low, p.p_mci_high);
    line += range;
  }
  if (p.early_stop)
    line +=
        "\n  early stop suggested by the bundle's stop rule: you may end the interview (Ctrl-D)";
  return line;
}

// Why a typed line is not sent as it is; "" when it is sendable.
std::string Unsendable(const std::string& answer) {
  if (answer.empty()) return "an empty answer is not sent: type the answer, or Ctrl-D to stop";
  if (answer.size() > kMaxAnswerBytes) return "the answer is over 16 KiB: type a shorter one";
  if (!IsValidUtf8(answer)) return "the answer is not valid UTF-8: type it again";
  return "";
}

// One line typed at the prompt: an answer, or a command ("/ask ID",
// "/find WORDS", "/skip", "/suggested"); "//..." is an answer starting "/".
struct TypedLine {
  std::string command;  // "" for an answer
  std::string text;     // the answer, or the command's argument
};

// Reads the next answer or command; nullopt at the end of input.
std::optional<TypedLine> ReadTyped(std::istream& in, std::ostream& talk, bool prompt) {
  std::string line;
  for (;;) {
    if (prompt) talk << "> " << std::flush;
    if (!std::getline(in, line)) return std::nullopt;
    std::string typed = Trim(line);
    if (typed.size() > 1 && typed[0] == '/' && typed[1] != '/') {
      const std::size_t space = typed.find(' ');
      return TypedLine{typed.substr(1, space == std::string::npos ? space : space - 1),
                       space == std::string::npos ? "" : Trim(typed.substr(space))};
    }
    if (typed.rfind("//", 0) == 0) typed.erase(0, 1);
    const std::string why = Unsendable(typed);
    if (why.empty()) return TypedLine{"", typed};
    talk << "  (" << why << ")\n";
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
  api::NextQuestionBody next;                // the served policy's suggestion
  std::optional<api::QuestionBody> chosen;   // the clinician's question instead, if any
  std::vector<api::QuestionBody> catalogue;  // fetched on the first /ask or /find
  std::optional<api::PredictionBody> prediction;
  std::string last_question;  // id of the last question answered
  bool eof = false;           // the input ended
};

const api::QuestionBody& Asking(const InterviewProgress& p) {
  return p.chosen ? *p.chosen : p.next.question;
}

void ShowQuestion(const InterviewProgress& p, std::ostream& talk) {
  talk << "\n[" << p.next.turn << "] " << Asking(p).text << (p.chosen ? "   (your choice)" : "")
       << "\n";
}

Status LoadCatalogue(ScreeningApi& api, InterviewProgress* p) {
  if (!p->catalogue.empty()) return Status::Ok();
  SCREENER_ASSIGN_OR_RETURN(api::QuestionListBody list, api.GetQuestions());
  p->catalogue = std::move(list.questions);
  return Status::Ok();
}

// "/find WORDS": the catalogue questions whose id or text holds every word.
void FindQuestions(const InterviewProgress& p, const std::string& words, std::ostream& talk) {
  std::istringstream ws(words);
  const std::vector<std::string> want{std::istream_iterator<std::string>(ws), {}};
  int shown = 0;
  for (const api::QuestionBody& q : p.catalogue) {
    const std::string hay = q.id + " " + q.text;
    if (!std::all_of(want.begin(), want.end(),
                     [&](const std::string& w) { return hay.find(w) != std::string::npos; }))
      continue;
    if (++shown <= 15) talk << "  " << q.id << "  " << q.text << "\n";
  }
  if (shown > 15) talk << "  ... and " << (shown - 15) << " more: add a word\n";
  if (shown == 0) talk << "  (no question matches '" << words << "')\n";
}

// Runs an interviewer command; the question to ask may change.
Status RunCommand(ScreeningApi& api, const TypedLine& line, InterviewProgress* p,
                  std::ostream& talk) {
  if (line.command == "suggested") {
    p->chosen.reset();
  } else if (line.command == "skip") {
    if (p->next.candidates.size() < 2) {
      talk << "  (no other candidate to skip to; /find and /ask pick any question)\n";
      return Status::Ok();
    }
    SCREENER_RETURN_IF_ERROR(LoadCatalogue(api, p));
    for (const api::QuestionBody& q : p->catalogue)
      if (q.id == p->next.candidates[1].id) p->chosen = q;
  } else if (line.command == "find" || line.command == "ask") {
    SCREENER_RETURN_IF_ERROR(LoadCatalogue(api, p));
    if (line.command == "find") {
      FindQuestions(*p, line.text, talk);
      return Status::Ok();
    }
    const auto q = std::find_if(p->catalogue.begin(), p->catalogue.end(),
                                [&](const api::QuestionBody& x) { return x.id == line.text; });
    if (q == p->catalogue.end()) {
      talk << "  (no question '" << line.text << "' in the catalogue: /find WORDS lists ids)\n";
      return Status::Ok();
    }
    p->chosen = *q;
  } else {
    talk << "  (commands: /ask QUESTION_ID, /find WORDS, /skip, /suggested; start an answer "
            "with // to send a leading /)\n";
    return Status::Ok();
  }
  ShowQuestion(*p, talk);
  return Status::Ok();
}

// Posts one answer to the question being asked. A clinician's question the
// server cannot ask now (409 question-not-askable) is reported and the
// suggestion asked again; `*refused` says so.
Result<api::TurnResultBody> PostAnswer(ScreeningApi& api, const std::string& id,
                                       const std::string& answer, InterviewProgress* p,
                                       std::ostream& talk, bool* refused) {
  api::TurnRequest turn{p->next.turn, Asking(*p).id, answer, p->chosen ? "clinician" : "", ""};
  auto result = api.PostTurn(id, turn);
  *refused = !result.ok() && p->chosen && result.status().reason() == "question-not-askable";
  if (*refused) {
    talk << "  (the server refused that question: " << result.status().message()
         << "; asking the suggestion: type the answer to it)\n";
    p->chosen.reset();
    ShowQuestion(*p, talk);
  }
  return result;
}

// Posts the answer and shows the new prediction and the next question; a
// failed post ends the session.
Status PostAndShow(ScreeningApi& api, const std::string& id, const std::string& answer,
                   const InterviewOptions& options, InterviewProgress* p, std::ostream& talk) {
  bool refused = false;
  auto result = PostAnswer(api, id, answer, p, talk, &refused);
  if (refused) return Status::Ok();
  if (!result.ok()) {
    (void)api.EndSession(id, Interrupted(options) ? "interrupted" : "client error");
    if (Interrupted(options)) return Status::Cancelled("interrupted: session " + id + " ended");
    return result.status();
  }
  p->last_question = Asking(*p).id;
  p->prediction = result->prediction;
  p->chosen.reset();
  p->next = result->next_question;
  talk << PredictionLine(result->prediction) << "\n";
  if (!p->next.done) ShowQuestion(*p, talk);
  return Status::Ok();
}

// Asks questions and posts the answers until the server is done, the input
// ends or the user interrupts. A failed post or a server that never finishes
// ends the session and returns the error.
Status AskQuestions(ScreeningApi& api, const InterviewOptions& options, const std::string& id,
                    std::istream& in, std::ostream& talk, InterviewProgress* progress) {
  if (!progress->next.done) ShowQuestion(*progress, talk);
  for (int guard = 0; !progress->next.done && !Interrupted(options); ++guard) {
    if (guard >= kInterviewTurnsGuard) {
      (void)api.EndSession(id, "client error");
      return Status::Internal("the server never finished session " + id);
    }
    std::optional<TypedLine> line = ReadTyped(in, talk, options.prompt);
    if (Interrupted(options)) break;  // Ctrl-C while reading: the read failed with EINTR
    if (!line) {
      progress->eof = true;
      break;
    }
    Status step = line->command.empty() ? PostAndShow(api, id, line->text, options, progress, talk)
                                        : RunCommand(api, *line, progress, talk);
    if (!step.ok()) return step;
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
