#include "common/api/v1.h"

#include <algorithm>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/utf8.h"

namespace screener::api {
namespace {

using json = nlohmann::ordered_json;

json Question(const QuestionBody& q) {
  return {{"id", q.id}, {"text", q.text}, {"category", q.category}};
}

json Next(const NextQuestionBody& n) {
  json j;
  j["done"] = n.done;
  if (n.done) return j;
  j["turn"] = n.turn;
  j["question"] = Question(n.question);
  j["policy"] = n.policy;
  j["value_kind"] = n.value_kind;
  json cands = json::array();
  for (const CandidateBody& c : n.candidates) cands.push_back({{"id", c.id}, {"value", c.value}});
  j["candidates"] = cands;
  j["masked_categories"] = n.masked_categories;
  return j;
}

json Prediction(const PredictionBody& p) {
  json j;
  j["turns"] = p.turns;
  j["answers"] = p.answers;
  if (p.label.empty()) {
    j["label"] = nullptr;
    j["p_mci"] = nullptr;
    j["p_nl"] = nullptr;
    j["p_mci_low"] = nullptr;
    j["p_mci_high"] = nullptr;
  } else {
    j["label"] = p.label;
    j["p_mci"] = p.p_mci;
    j["p_nl"] = p.p_nl;
    j["p_mci_low"] = p.p_mci_low;
    j["p_mci_high"] = p.p_mci_high;
  }
  j["outlook_answers"] = p.outlook_answers;
  j["tau"] = p.tau;
  j["confident_streak"] = p.confident_streak;
  j["early_stop"] = p.early_stop;
  return j;
}

json Summary(const SessionSummaryBody& s) {
  json j;
  j["session_id"] = s.session_id;
  j["participant_ref"] = s.participant_ref;
  j["mode"] = s.mode;
  if (!s.simulator.empty()) j["simulator"] = s.simulator;
  j["max_turns"] = s.max_turns;
  j["status"] = s.status;
  j["bundle_id"] = s.bundle_id;
  j["created_ms"] = s.created_ms;
  j["turns"] = s.turns;
  return j;
}

// Reads a request body as nlohmann's parser does, for what its DOM parser
// lets through or reports in its own words (with the input's bytes, which
// need not be UTF-8): a duplicate key is refused; a number out of double's
// range, invalid UTF-8 and a syntax error get a plain message with the byte
// offset (and the field, for a number).
class RequestChecker final : public nlohmann::json_sax<json> {
 public:
  const Status& status() const { return status_; }

  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_array(std::size_t) override { return true; }
  bool end_array() override { return true; }
  bool start_object(std::size_t) override {
    keys_.emplace_back();
    return true;
  }
  bool end_object() override {
    keys_.pop_back();
    return true;
  }
  bool key(string_t& k) override {
    field_ = k;
    if (std::find(keys_.back().begin(), keys_.back().end(), k) == keys_.back().end()) {
      keys_.back().push_back(k);
      return true;
    }
    status_ = Status::InvalidArgument("duplicate field '" + k + "'");
    return false;
  }
  bool parse_error(std::size_t position, const std::string&,
                   const nlohmann::json::exception& e) override {
    const std::string at = " at byte " + std::to_string(position);
    if (e.id == kNumberOverflow) {
      status_ = Status::InvalidArgument(
          (field_.empty() ? std::string("a number") : "field '" + field_ + "'") +
          " is out of range" + at);
    } else if (std::string_view(e.what()).find("UTF-8") != std::string_view::npos) {
      status_ = Status::InvalidArgument("invalid UTF-8 in a string" + at);
    } else {
      status_ = Status::InvalidArgument("malformed JSON" + at);
    }
    return false;
  }

 private:
  static constexpr int kNumberOverflow = 406;  // nlohmann's out_of_range.406
  // The keys seen in each open object, outermost first (request objects are
  // small, so a linear search is fine).
  std::vector<std::vector<std::string>> keys_;
  std::string field_;  // the latest key
  Status status_;
};

// A JSON object body with only `allowed` keys (see the header's errors).
Result<json> ParseObject(std::string_view body, std::string_view content_type,
                         std::initializer_list<std::string_view> allowed, bool allow_empty) {
  if (body.empty()) {
    if (allow_empty) return json::object();
    return Status::InvalidArgument("request body is empty; expected a JSON object");
  }
  if (!content_type.empty() && content_type.find("application/json") == std::string_view::npos)
    return Status::InvalidArgument("Content-Type must be application/json, got '" +
                                   PrintableExcerpt(content_type, 100) + "'")
        .WithReason(kReasonUnsupportedMediaType);
  RequestChecker checker;
  json::sax_parse(body, &checker);
  SCREENER_RETURN_IF_ERROR(checker.status());
  json j = json::parse(body, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return Status::InvalidArgument("malformed JSON");
  if (!j.is_object()) return Status::InvalidArgument("the body must be a JSON object");
  for (const auto& [k, v] : j.items())
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
      return Status::InvalidArgument("unknown field '" + k + "'");
  return j;
}

// OK when `key` is absent or holds a string / an integer.
Status ExpectString(const json& j, const char* key) {
  if (!j.contains(key) || j.at(key).is_string()) return Status::Ok();
  return Status::InvalidArgument("field '" + std::string(key) + "' must be a string");
}
Status ExpectInteger(const json& j, const char* key) {
  if (!j.contains(key) || j.at(key).is_number_integer()) return Status::Ok();
  return Status::InvalidArgument("field '" + std::string(key) + "' must be an integer");
}

std::optional<std::string> OptionalString(const json& j, const char* key) {
  if (!j.contains(key)) return std::nullopt;
  return j.at(key).get<std::string>();
}

}  // namespace

std::string ToJson(const NextQuestionBody& body) { return Next(body).dump(); }
std::string ToJson(const PredictionBody& body) { return Prediction(body).dump(); }

std::string ToJson(const SessionCreatedBody& body) {
  json j = Summary(body.summary);
  j["next_question"] = Next(body.next_question);
  return j.dump();
}

std::string ToJson(const SessionDetailBody& body) {
  json j = Summary(body.summary);
  json transcript = json::array();
  for (const TranscriptEntryBody& t : body.transcript)
    transcript.push_back({{"turn", t.turn},
                          {"question_id", t.question_id},
                          {"question_text", t.question_text},
                          {"response_text", t.response_text},
                          {"p_mci", t.p_mci},
                          {"tau", t.tau},
                          {"chosen_by", t.chosen_by}});
  j["transcript"] = transcript;
  if (body.prediction) j["prediction"] = Prediction(*body.prediction);
  if (body.next_question) j["next_question"] = Next(*body.next_question);
  if (!body.stale.empty()) j["stale"] = body.stale;
  return j.dump();
}

std::string ToJson(const TurnResultBody& body) {
  json j;
  j["turn"] = body.turn;
  j["prediction"] = Prediction(body.prediction);
  j["next_question"] = Next(body.next_question);
  return j.dump();
}

std::string ToJson(const SessionEndedBody& body) {
  json j = Summary(body.summary);
  if (body.prediction) j["prediction"] = Prediction(*body.prediction);
  return j.dump();
}

std::string ToJson(const SessionListBody& body) {
  json items = json::array();
  for (const SessionListItemBody& r : body.sessions)
    items.push_back({{"session_id", r.session_id},
                     {"participant_ref", r.participant_ref},
                     {"mode", r.mode},
                     {"status", r.status},
                     {"max_turns", r.max_turns},
                     {"bundle_id", r.bundle_id},
                     {"created_ms", r.created_ms}});
  json j{{"sessions", items}};
  j["next"] = body.next.empty() ? json(nullptr) : json(body.next);
  return j.dump();
}

std::string ToJson(const QuestionListBody& body) {
  json arr = json::array();
  for (const QuestionBody& q : body.questions) arr.push_back(Question(q));
  return json{{"questions", arr}}.dump();
}

std::string ToJson(const HealthBody& body) { return json{{"status", body.status}}.dump(); }

std::string ToJson(const ReadyBody& body) {
  return json{{"status", "ready"}, {"bundle_id", body.bundle_id}}.dump();
}

std::string ToJson(const ParticipantDeletedBody& body) {
  return json{{"deleted",
               {{"sessions", body.sessions}, {"turns", body.turns}, {"episodes", body.episodes}}}}
      .dump();
}

std::string ToJson(const EpisodeBody& body) {
  json j;
  j["session_id"] = body.session_id;
  j["bundle_id"] = body.bundle_id;
  j["mode"] = body.mode;
  json turns = json::array();
  for (const EpisodeTurnBody& t : body.turns)
    turns.push_back({{"turn", t.turn},
                     {"question_id", t.question_id},
                     {"p_mci", t.p_mci},
                     {"tau", t.tau},
                     {"chosen_by", t.chosen_by}});
  j["turns"] = turns;
  if (body.prediction) j["prediction"] = Prediction(*body.prediction);
  j["reason"] = body.reason;
  return j.dump();
}

std::string ToJson(const ProblemBody& body) {
  json j;
  j["type"] = body.type;
  j["title"] = body.title;
  j["status"] = body.status;
  j["detail"] = body.detail;
  // A detail may quote request bytes; they must not turn an error into a 500.
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

Result<CreateSessionRequest> ParseCreateSessionRequest(std::string_view body,
                                                       std::string_view content_type) {
  SCREENER_ASSIGN_OR_RETURN(
      json j, ParseObject(body, content_type, {"participant_ref", "mode", "simulator", "max_turns"},
                          false));
  for (const Status& st : {ExpectString(j, "participant_ref"), ExpectString(j, "mode"),
                           ExpectString(j, "simulator"), ExpectInteger(j, "max_turns")})
    SCREENER_RETURN_IF_ERROR(st);
  if (!j.contains("participant_ref"))
    return Status::InvalidArgument("field 'participant_ref' is required");
  CreateSessionRequest r;
  r.participant_ref = j["participant_ref"].get<std::string>();
  r.mode = OptionalString(j, "mode");
  r.simulator = OptionalString(j, "simulator");
  if (j.contains("max_turns")) r.max_turns = j["max_turns"].get<std::int64_t>();
  return r;
}

Result<TurnRequest> ParseTurnRequest(std::string_view body, std::string_view content_type) {
  SCREENER_ASSIGN_OR_RETURN(
      json j,
      ParseObject(body, content_type,
                  {"turn", "question_id", "response_text", "chosen_by", "question_text"}, false));
  for (const Status& st :
       {ExpectInteger(j, "turn"), ExpectString(j, "question_id"), ExpectString(j, "response_text"),
        ExpectString(j, "chosen_by"), ExpectString(j, "question_text")})
    SCREENER_RETURN_IF_ERROR(st);
  if (!j.contains("turn") || !j.contains("question_id"))
    return Status::InvalidArgument("fields 'turn' and 'question_id' are required");
  TurnRequest r;
  r.turn = j["turn"].get<std::int64_t>();
  r.question_id = j["question_id"].get<std::string>();
  r.response_text = j.value("response_text", std::string());
  r.chosen_by = j.value("chosen_by", std::string());
  r.question_text = j.value("question_text", std::string());
  return r;
}

Result<EndSessionRequest> ParseEndSessionRequest(std::string_view body,
                                                 std::string_view content_type) {
  SCREENER_ASSIGN_OR_RETURN(json j, ParseObject(body, content_type, {"reason"}, true));
  SCREENER_RETURN_IF_ERROR(ExpectString(j, "reason"));
  EndSessionRequest r;
  r.reason = OptionalString(j, "reason");
  return r;
}

Result<ParticipantDeletionRequest> ParseParticipantDeletionRequest(std::string_view body,
                                                                   std::string_view content_type) {
  SCREENER_ASSIGN_OR_RETURN(json j, ParseObject(body, content_type, {"participant_ref"}, false));
  SCREENER_RETURN_IF_ERROR(ExpectString(j, "participant_ref"));
  if (!j.contains("participant_ref"))
    return Status::InvalidArgument("field 'participant_ref' is required");
  return ParticipantDeletionRequest{j["participant_ref"].get<std::string>()};
}

std::string ToJson(const CreateSessionRequest& request) {
  json j;
  j["participant_ref"] = request.participant_ref;
  if (request.mode) j["mode"] = *request.mode;
  if (request.simulator) j["simulator"] = *request.simulator;
  if (request.max_turns) j["max_turns"] = *request.max_turns;
  return j.dump();
}

std::string ToJson(const TurnRequest& request) {
  json j;
  j["turn"] = request.turn;
  j["question_id"] = request.question_id;
  if (!request.response_text.empty()) j["response_text"] = request.response_text;
  if (!request.chosen_by.empty()) j["chosen_by"] = request.chosen_by;
  if (!request.question_text.empty()) j["question_text"] = request.question_text;
  return j.dump();
}

std::string ToJson(const EndSessionRequest& request) {
  json j = json::object();
  if (request.reason) j["reason"] = *request.reason;
  return j.dump();
}

}  // namespace screener::api
