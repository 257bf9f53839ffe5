#include "client/api_client.h"

#include <cctype>
#include <utility>

namespace screener::client {
namespace {

using json = nlohmann::json;

// Page size of GET /v1/sessions (the API's maximum).
constexpr int kListPageSize = 100;

Status FieldError(const char* object, const char* key, const char* expected) {
  return Status::InvalidArgument(std::string("unexpected answer from the server: ") + object +
                                 " field '" + key + "' must be " + expected);
}

Status GetString(const json& j, const char* object, const char* key, bool required,
                 std::string* out) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) {
    if (required) return FieldError(object, key, "a string");
    return Status::Ok();
  }
  if (!it->is_string()) return FieldError(object, key, "a string");
  *out = it->get<std::string>();
  return Status::Ok();
}

template <typename Int>
Status GetInt(const json& j, const char* object, const char* key, bool required, Int* out) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) {
    if (required) return FieldError(object, key, "an integer");
    return Status::Ok();
  }
  if (!it->is_number_integer()) return FieldError(object, key, "an integer");
  *out = it->get<Int>();
  return Status::Ok();
}

Status GetBool(const json& j, const char* object, const char* key, bool* out) {
  auto it = j.find(key);
  if (it == j.end() || !it->is_boolean()) return FieldError(object, key, "a boolean");
  *out = it->get<bool>();
  return Status::Ok();
}

Status ExpectObject(const json& j, const char* object) {
  if (!j.is_object())
    return Status::InvalidArgument(std::string("unexpected answer from the server: ") + object +
                                   " is not a JSON object");
  return Status::Ok();
}

}  // namespace

// ---------------------------------------------------------------- wire format

Result<ApiNextQuestion> ParseNextQuestion(const json& j) {
  SCREENER_RETURN_IF_ERROR(ExpectObject(j, "NextQuestion"));
  ApiNextQuestion n;
  SCREENER_RETURN_IF_ERROR(GetBool(j, "NextQuestion", "done", &n.done));
  if (n.done) return n;
  SCREENER_RETURN_IF_ERROR(GetInt(j, "NextQuestion", "turn", true, &n.turn));
  auto q = j.find("question");
  if (q == j.end() || !q->is_object()) return FieldError("NextQuestion", "question", "an object");
  SCREENER_RETURN_IF_ERROR(GetString(*q, "Question", "id", true, &n.question.id));
  SCREENER_RETURN_IF_ERROR(GetString(*q, "Question", "text", true, &n.question.text));
  SCREENER_RETURN_IF_ERROR(GetString(*q, "Question", "category", false, &n.question.category));
  return n;
}

Result<ApiPrediction> ParsePrediction(const json& j) {
  SCREENER_RETURN_IF_ERROR(ExpectObject(j, "Prediction"));
  ApiPrediction p;
  SCREENER_RETURN_IF_ERROR(GetInt(j, "Prediction", "turns", true, &p.turns));
  SCREENER_RETURN_IF_ERROR(GetString(j, "Prediction", "label", false, &p.label));
  for (auto [key, out] : {std::pair{"p_mci", &p.p_mci}, std::pair{"p_nl", &p.p_nl}}) {
    auto it = j.find(key);
    if (it == j.end() || it->is_null()) continue;
    if (!it->is_number()) return FieldError("Prediction", key, "a number or null");
    *out = it->get<double>();
  }
  SCREENER_RETURN_IF_ERROR(GetInt(j, "Prediction", "tau", true, &p.tau));
  SCREENER_RETURN_IF_ERROR(GetInt(j, "Prediction", "confident_streak", false, &p.confident_streak));
  if (j.contains("early_stop"))
    SCREENER_RETURN_IF_ERROR(GetBool(j, "Prediction", "early_stop", &p.early_stop));
  return p;
}

Result<ApiSessionSummary> ParseSessionSummary(const json& j) {
  SCREENER_RETURN_IF_ERROR(ExpectObject(j, "SessionSummary"));
  ApiSessionSummary s;
  constexpr const char* kObj = "SessionSummary";
  SCREENER_RETURN_IF_ERROR(GetString(j, kObj, "session_id", true, &s.session_id));
  SCREENER_RETURN_IF_ERROR(GetString(j, kObj, "participant_ref", true, &s.participant_ref));
  SCREENER_RETURN_IF_ERROR(GetString(j, kObj, "mode", true, &s.mode));
  SCREENER_RETURN_IF_ERROR(GetString(j, kObj, "simulator", false, &s.simulator));
  SCREENER_RETURN_IF_ERROR(GetInt(j, kObj, "max_turns", true, &s.max_turns));
  SCREENER_RETURN_IF_ERROR(GetString(j, kObj, "status", true, &s.status));
  SCREENER_RETURN_IF_ERROR(GetString(j, kObj, "bundle_id", true, &s.bundle_id));
  SCREENER_RETURN_IF_ERROR(GetInt(j, kObj, "created_ms", true, &s.created_ms));
  SCREENER_RETURN_IF_ERROR(GetInt(j, kObj, "turns", false, &s.turns));
  return s;
}

Result<ApiSessionDetail> ParseSessionDetail(const json& j) {
  ApiSessionDetail d;
  SCREENER_ASSIGN_OR_RETURN(d.summary, ParseSessionSummary(j));
  auto t = j.find("transcript");
  if (t == j.end() || !t->is_array()) return FieldError("SessionDetail", "transcript", "an array");
  for (const json& e : *t) {
    SCREENER_RETURN_IF_ERROR(ExpectObject(e, "transcript entry"));
    ApiTranscriptTurn turn;
    constexpr const char* kObj = "transcript entry";
    SCREENER_RETURN_IF_ERROR(GetInt(e, kObj, "turn", true, &turn.turn));
    SCREENER_RETURN_IF_ERROR(GetString(e, kObj, "question_id", true, &turn.question_id));
    SCREENER_RETURN_IF_ERROR(GetString(e, kObj, "question_text", false, &turn.question_text));
    SCREENER_RETURN_IF_ERROR(GetString(e, kObj, "response_text", false, &turn.response_text));
    auto p = e.find("p_mci");
    if (p == e.end() || !p->is_number()) return FieldError(kObj, "p_mci", "a number");
    turn.p_mci = p->get<double>();
    SCREENER_RETURN_IF_ERROR(GetInt(e, kObj, "tau", false, &turn.tau));
    d.transcript.push_back(std::move(turn));
  }
  if (auto p = j.find("prediction"); p != j.end() && !p->is_null()) {
    SCREENER_ASSIGN_OR_RETURN(ApiPrediction pred, ParsePrediction(*p));
    d.prediction = std::move(pred);
  }
  if (auto n = j.find("next_question"); n != j.end() && !n->is_null()) {
    SCREENER_ASSIGN_OR_RETURN(ApiNextQuestion next, ParseNextQuestion(*n));
    d.next_question = std::move(next);
  }
  SCREENER_RETURN_IF_ERROR(GetString(j, "SessionDetail", "stale", false, &d.stale));
  d.raw = j;
  return d;
}

Result<ApiModel> ParseModel(const json& j) {
  SCREENER_RETURN_IF_ERROR(ExpectObject(j, "the bundle manifest"));
  ApiModel m;
  SCREENER_RETURN_IF_ERROR(GetString(j, "manifest", "bundle_id", true, &m.bundle_id));
  auto ps = j.find("participants");
  if (ps == j.end() || !ps->is_array()) return FieldError("manifest", "participants", "an array");
  for (const json& e : *ps) {
    SCREENER_RETURN_IF_ERROR(ExpectObject(e, "manifest participant"));
    ApiModelParticipant p;
    SCREENER_RETURN_IF_ERROR(GetString(e, "manifest participant", "id", true, &p.id));
    SCREENER_RETURN_IF_ERROR(GetString(e, "manifest participant", "label", false, &p.label));
    m.participants.push_back(std::move(p));
  }
  return m;
}

json CreateSessionJson(const ApiCreateSession& r) {
  json j;
  j["participant_ref"] = r.participant_ref;
  j["mode"] = r.mode;
  if (!r.simulator.empty()) j["simulator"] = r.simulator;
  if (r.max_turns) j["max_turns"] = *r.max_turns;
  return j;
}

json PostTurnJson(int turn, const std::string& question_id,
                  const std::optional<std::string>& response_text) {
  json j;
  j["turn"] = turn;
  j["question_id"] = question_id;
  if (response_text) j["response_text"] = *response_text;
  return j;
}

nlohmann::ordered_json PredictionJson(const ApiPrediction& p) {
  nlohmann::ordered_json j;
  j["turns"] = p.turns;
  j["label"] = p.label.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(p.label);
  j["p_mci"] = p.p_mci ? nlohmann::ordered_json(*p.p_mci) : nlohmann::ordered_json(nullptr);
  j["p_nl"] = p.p_nl ? nlohmann::ordered_json(*p.p_nl) : nlohmann::ordered_json(nullptr);
  j["tau"] = p.tau;
  j["confident_streak"] = p.confident_streak;
  j["early_stop"] = p.early_stop;
  return j;
}

std::string EncodePathSegment(const std::string& s) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : s) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

std::string DoneReason(const std::string& last_question_id) {
  return last_question_id == "goodbye" ? "goodbye" : "budget";
}

// ---------------------------------------------------------------- over HTTP

HttpScreeningApi::HttpScreeningApi(std::unique_ptr<HttpClient> http) : http_(std::move(http)) {}

Result<json> HttpScreeningApi::Call(const char* method, const std::string& target,
                                    const std::string& body) {
  SCREENER_ASSIGN_OR_RETURN(HttpResponse r, http_->Send(method, target, body));
  const std::string what = std::string(method) + " " + target;
  SCREENER_RETURN_IF_ERROR(ResponseStatus(r, what));
  json j = json::parse(r.body, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded())
    return Status::InvalidArgument("unexpected answer from the server to " + what +
                                   ": the body is not JSON");
  return j;
}

Result<ApiModel> HttpScreeningApi::GetModel() {
  SCREENER_ASSIGN_OR_RETURN(json j, Call("GET", "/v1/model"));
  return ParseModel(j);
}

Result<ApiSessionCreated> HttpScreeningApi::CreateSession(const ApiCreateSession& request) {
  SCREENER_ASSIGN_OR_RETURN(json j,
                            Call("POST", "/v1/sessions", CreateSessionJson(request).dump()));
  ApiSessionCreated c;
  SCREENER_ASSIGN_OR_RETURN(c.summary, ParseSessionSummary(j));
  if (!j.contains("next_question"))
    return FieldError("SessionCreated", "next_question", "an object");
  SCREENER_ASSIGN_OR_RETURN(c.next_question, ParseNextQuestion(j["next_question"]));
  return c;
}

Result<ApiNextQuestion> HttpScreeningApi::GetNextQuestion(const std::string& session_id) {
  SCREENER_ASSIGN_OR_RETURN(
      json j, Call("GET", "/v1/sessions/" + EncodePathSegment(session_id) + "/next-question"));
  return ParseNextQuestion(j);
}

Result<ApiTurnResult> HttpScreeningApi::PostTurn(const std::string& session_id, int turn,
                                                 const std::string& question_id,
                                                 const std::optional<std::string>& response_text) {
  SCREENER_ASSIGN_OR_RETURN(json j,
                            Call("POST", "/v1/sessions/" + EncodePathSegment(session_id) + "/turns",
                                 PostTurnJson(turn, question_id, response_text).dump()));
  SCREENER_RETURN_IF_ERROR(ExpectObject(j, "TurnResult"));
  ApiTurnResult r;
  SCREENER_RETURN_IF_ERROR(GetInt(j, "TurnResult", "turn", true, &r.turn));
  if (!j.contains("prediction")) return FieldError("TurnResult", "prediction", "an object");
  if (!j.contains("next_question")) return FieldError("TurnResult", "next_question", "an object");
  SCREENER_ASSIGN_OR_RETURN(r.prediction, ParsePrediction(j["prediction"]));
  SCREENER_ASSIGN_OR_RETURN(r.next_question, ParseNextQuestion(j["next_question"]));
  return r;
}

Result<ApiSessionEnded> HttpScreeningApi::EndSession(const std::string& session_id,
                                                     const std::string& reason) {
  SCREENER_ASSIGN_OR_RETURN(json j,
                            Call("POST", "/v1/sessions/" + EncodePathSegment(session_id) + "/end",
                                 json{{"reason", reason}}.dump()));
  ApiSessionEnded e;
  SCREENER_ASSIGN_OR_RETURN(e.summary, ParseSessionSummary(j));
  if (auto p = j.find("prediction"); p != j.end() && !p->is_null()) {
    SCREENER_ASSIGN_OR_RETURN(ApiPrediction pred, ParsePrediction(*p));
    e.prediction = std::move(pred);
  }
  return e;
}

Result<ApiSessionDetail> HttpScreeningApi::GetSession(const std::string& session_id) {
  SCREENER_ASSIGN_OR_RETURN(json j, Call("GET", "/v1/sessions/" + EncodePathSegment(session_id)));
  return ParseSessionDetail(j);
}

Result<std::vector<ApiSessionSummary>> HttpScreeningApi::ListSessions() {
  std::vector<ApiSessionSummary> all;
  std::string after;
  // A cursor that repeats would loop forever; the server never sends one, but
  // the client must not hang on a broken server either.
  for (;;) {
    std::string target = "/v1/sessions?limit=" + std::to_string(kListPageSize);
    if (!after.empty()) target += "&after=" + EncodePathSegment(after);
    SCREENER_ASSIGN_OR_RETURN(json j, Call("GET", target));
    SCREENER_RETURN_IF_ERROR(ExpectObject(j, "SessionList"));
    auto items = j.find("sessions");
    if (items == j.end() || !items->is_array())
      return FieldError("SessionList", "sessions", "an array");
    for (const json& item : *items) {
      SCREENER_ASSIGN_OR_RETURN(ApiSessionSummary s, ParseSessionSummary(item));
      all.push_back(std::move(s));
    }
    auto next = j.find("next");
    if (next == j.end() || next->is_null()) return all;
    if (!next->is_string()) return FieldError("SessionList", "next", "a string or null");
    const std::string cursor = next->get<std::string>();
    if (cursor.empty() || cursor == after || items->empty())
      return Status::InvalidArgument(
          "unexpected answer from the server: the `next` cursor of "
          "GET /v1/sessions does not advance");
    after = cursor;
  }
}

}  // namespace screener::client
