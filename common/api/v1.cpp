#include "common/api/v1.h"

#include <algorithm>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/api/json_writer.h"
#include "common/utf8.h"

namespace screener::api {
namespace {

using json = nlohmann::ordered_json;

// The bodies' parts, written into `w` (an object's members, or a value).
void WriteQuestion(JsonWriter& w, const QuestionBody& q) {
  w.BeginObject().Field("id", q.id).Field("text", q.text).Field("category", q.category);
  w.EndObject();
}

void WriteNext(JsonWriter& w, const NextQuestionBody& n) {
  w.BeginObject().Field("done", n.done);
  if (!n.done) {
    w.Field("turn", n.turn).Key("question");
    WriteQuestion(w, n.question);
    w.Field("policy", n.policy).Field("value_kind", n.value_kind).Key("candidates").BeginArray();
    for (const CandidateBody& c : n.candidates)
      w.BeginObject().Field("id", c.id).Field("value", c.value).EndObject();
    w.EndArray().Key("masked_categories").Strings(n.masked_categories);
  }
  w.EndObject();
}

void WritePrediction(JsonWriter& w, const PredictionBody& p) {
  w.BeginObject().Field("turns", p.turns).Field("answers", p.answers);
  if (p.label.empty()) {
    for (const char* k : {"label", "p_mci", "p_nl", "p_mci_low", "p_mci_high"}) w.Key(k).Null();
  } else {
    w.Field("label", p.label).Field("p_mci", p.p_mci).Field("p_nl", p.p_nl);
    w.Field("p_mci_low", p.p_mci_low).Field("p_mci_high", p.p_mci_high);
  }
  w.Field("outlook_answers", p.outlook_answers).Field("tau", p.tau);
  w.Field("confident_streak", p.confident_streak).Field("early_stop", p.early_stop);
  w.EndObject();
}

// The summary's members (the caller opens and closes the object).
void WriteSummaryFields(JsonWriter& w, const SessionSummaryBody& s) {
  w.Field("session_id", s.session_id).Field("participant_ref", s.participant_ref);
  w.Field("mode", s.mode);
  if (!s.simulator.empty()) w.Field("simulator", s.simulator);
  w.Field("max_turns", s.max_turns).Field("status", s.status).Field("bundle_id", s.bundle_id);
  w.Field("created_ms", s.created_ms).Field("turns", s.turns);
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

std::string ToJson(const NextQuestionBody& body) {
  JsonWriter w;
  WriteNext(w, body);
  return w.Take();
}

std::string ToJson(const PredictionBody& body) {
  JsonWriter w;
  WritePrediction(w, body);
  return w.Take();
}

std::string ToJson(const SessionCreatedBody& body) {
  JsonWriter w;
  w.BeginObject();
  WriteSummaryFields(w, body.summary);
  WriteNext(w.Key("next_question"), body.next_question);
  return w.EndObject().Take();
}

std::string ToJson(const SessionDetailBody& body) {
  JsonWriter w;
  w.BeginObject();
  WriteSummaryFields(w, body.summary);
  w.Key("transcript").BeginArray();
  for (const TranscriptEntryBody& t : body.transcript) {
    w.BeginObject().Field("turn", t.turn).Field("question_id", t.question_id);
    w.Field("question_text", t.question_text).Field("response_text", t.response_text);
    w.Field("p_mci", t.p_mci).Field("tau", t.tau).Field("chosen_by", t.chosen_by).EndObject();
  }
  w.EndArray();
  if (body.prediction) WritePrediction(w.Key("prediction"), *body.prediction);
  if (body.next_question) WriteNext(w.Key("next_question"), *body.next_question);
  if (!body.stale.empty()) w.Field("stale", body.stale);
  return w.EndObject().Take();
}

std::string ToJson(const TurnResultBody& body) {
  JsonWriter w;
  w.BeginObject().Field("turn", body.turn);
  WritePrediction(w.Key("prediction"), body.prediction);
  WriteNext(w.Key("next_question"), body.next_question);
  return w.EndObject().Take();
}

std::string ToJson(const SessionEndedBody& body) {
  JsonWriter w;
  w.BeginObject();
  WriteSummaryFields(w, body.summary);
  if (body.prediction) WritePrediction(w.Key("prediction"), *body.prediction);
  return w.EndObject().Take();
}

std::string ToJson(const SessionListBody& body) {
  JsonWriter w;
  w.BeginObject().Key("sessions").BeginArray();
  for (const SessionListItemBody& r : body.sessions) {
    w.BeginObject().Field("session_id", r.session_id).Field("participant_ref", r.participant_ref);
    w.Field("mode", r.mode).Field("status", r.status).Field("max_turns", r.max_turns);
    w.Field("bundle_id", r.bundle_id).Field("created_ms", r.created_ms).EndObject();
  }
  w.EndArray().Key("next");
  if (body.next.empty()) {
    w.Null();
  } else {
    w.String(body.next);
  }
  return w.EndObject().Take();
}

std::string ToJson(const QuestionListBody& body) {
  JsonWriter w;
  w.BeginObject().Key("questions").BeginArray();
  for (const QuestionBody& q : body.questions) WriteQuestion(w, q);
  return w.EndArray().EndObject().Take();
}

std::string ToJson(const HealthBody& body) {
  return JsonWriter().BeginObject().Field("status", body.status).EndObject().Take();
}

std::string ToJson(const ReadyBody& body) {
  JsonWriter w;
  w.BeginObject().Field("status", "ready").Field("bundle_id", body.bundle_id);
  return w.EndObject().Take();
}

std::string ToJson(const ParticipantDeletedBody& body) {
  JsonWriter w;
  w.BeginObject().Key("deleted").BeginObject().Field("sessions", body.sessions);
  w.Field("turns", body.turns).Field("episodes", body.episodes);
  return w.EndObject().EndObject().Take();
}

std::string ToJson(const EpisodeBody& body) {
  JsonWriter w;
  w.BeginObject().Field("session_id", body.session_id).Field("bundle_id", body.bundle_id);
  w.Field("mode", body.mode).Key("turns").BeginArray();
  for (const EpisodeTurnBody& t : body.turns) {
    w.BeginObject().Field("turn", t.turn).Field("question_id", t.question_id);
    w.Field("p_mci", t.p_mci).Field("tau", t.tau).Field("chosen_by", t.chosen_by).EndObject();
  }
  w.EndArray();
  if (body.prediction) WritePrediction(w.Key("prediction"), *body.prediction);
  return w.Field("reason", body.reason).EndObject().Take();
}

// A detail may quote request bytes; the writer replaces bytes that are not
// UTF-8, so they cannot turn an error into a 500.
std::string ToJson(const ProblemBody& body) {
  JsonWriter w;
  w.BeginObject().Field("type", body.type).Field("title", body.title);
  w.Field("status", body.status).Field("detail", body.detail);
  return w.EndObject().Take();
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
  JsonWriter w;
  w.BeginObject().Field("participant_ref", request.participant_ref);
  if (request.mode) w.Field("mode", *request.mode);
  if (request.simulator) w.Field("simulator", *request.simulator);
  if (request.max_turns) w.Field("max_turns", *request.max_turns);
  return w.EndObject().Take();
}

std::string ToJson(const TurnRequest& request) {
  JsonWriter w;
  w.BeginObject().Field("turn", request.turn).Field("question_id", request.question_id);
  if (!request.response_text.empty()) w.Field("response_text", request.response_text);
  if (!request.chosen_by.empty()) w.Field("chosen_by", request.chosen_by);
  if (!request.question_text.empty()) w.Field("question_text", request.question_text);
  return w.EndObject().Take();
}

std::string ToJson(const EndSessionRequest& request) {
  JsonWriter w;
  w.BeginObject();
  if (request.reason) w.Field("reason", *request.reason);
  return w.EndObject().Take();
}

}  // namespace screener::api
