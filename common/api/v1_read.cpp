// Reading the v1 response bodies (common/api/v1.h, Parse*Body): the inverse
// of the ToJson writers in v1.cpp, with errors naming the object and field.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "common/api/v1.h"

namespace screener::api {
namespace {

using json = nlohmann::ordered_json;

// The fields of one JSON object, read with errors that name `object`.
// Absent and null are the same; `required` says whether that is an error.
class FieldReader {
 public:
  FieldReader(const json& j, std::string object) : j_(j), object_(std::move(object)) {}

  const std::string& object() const { return object_; }
  Status Check() const {
    if (j_.is_object()) return Status::Ok();
    return Status::InvalidArgument(object_ + " is not a JSON object");
  }
  // The field's value; null when absent or null.
  const json* Find(const char* key) const {
    auto it = j_.find(key);
    return it == j_.end() || it->is_null() ? nullptr : &*it;
  }
  Status Error(const char* key, const char* expected) const {
    return Status::InvalidArgument(object_ + " field '" + key + "' must be " + expected);
  }
  Status String(const char* key, bool required, std::string* out) const {
    const json* v = Find(key);
    if (v == nullptr) return required ? Error(key, "a string") : Status::Ok();
    if (!v->is_string()) return Error(key, "a string");
    *out = v->get<std::string>();
    return Status::Ok();
  }
  template <typename Int>
  Status Integer(const char* key, bool required, Int* out) const {
    const json* v = Find(key);
    if (v == nullptr) return required ? Error(key, "an integer") : Status::Ok();
    if (!v->is_number_integer()) return Error(key, "an integer");
    if constexpr (std::is_unsigned_v<Int>)
      if (!v->is_number_unsigned() && v->get<std::int64_t>() < 0)
        return Error(key, "a non-negative integer");
    *out = v->get<Int>();
    return Status::Ok();
  }
  template <typename Real>
  Status Number(const char* key, bool required, Real* out) const {
    const json* v = Find(key);
    if (v == nullptr) return required ? Error(key, "a number") : Status::Ok();
    if (!v->is_number()) return Error(key, "a number");
    *out = v->get<Real>();
    return Status::Ok();
  }
  Status Bool(const char* key, bool required, bool* out) const {
    const json* v = Find(key);
    if (v == nullptr) return required ? Error(key, "a boolean") : Status::Ok();
    if (!v->is_boolean()) return Error(key, "a boolean");
    *out = v->get<bool>();
    return Status::Ok();
  }
  // The field as an array (an empty one when optional and absent).
  Result<const json*> Array(const char* key, bool required) const {
    static const json kEmpty = json::array();
    const json* v = Find(key);
    if (v == nullptr) {
      if (required) return Error(key, "an array");
      return &kEmpty;
    }
    if (!v->is_array()) return Error(key, "an array");
    return v;
  }

 private:
  const json& j_;
  std::string object_;
};

Result<json> ParseText(std::string_view text, const char* object) {
  json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return Status::InvalidArgument(std::string(object) + " is not JSON");
  return j;
}

Result<QuestionBody> ReadQuestion(const json& j) {
  FieldReader r(j, "Question");
  SCREENER_RETURN_IF_ERROR(r.Check());
  QuestionBody q;
  SCREENER_RETURN_IF_ERROR(r.String("id", true, &q.id));
  SCREENER_RETURN_IF_ERROR(r.String("text", true, &q.text));
  SCREENER_RETURN_IF_ERROR(r.String("category", false, &q.category));
  return q;
}

Status ReadCandidates(const FieldReader& r, NextQuestionBody* n) {
  SCREENER_ASSIGN_OR_RETURN(const json* cands, r.Array("candidates", false));
  for (const json& c : *cands) {
    FieldReader cr(c, "candidate");
    SCREENER_RETURN_IF_ERROR(cr.Check());
    CandidateBody body;
    SCREENER_RETURN_IF_ERROR(cr.String("id", true, &body.id));
    SCREENER_RETURN_IF_ERROR(cr.Number("value", true, &body.value));
    n->candidates.push_back(std::move(body));
  }
  SCREENER_ASSIGN_OR_RETURN(const json* masked, r.Array("masked_categories", false));
  for (const json& m : *masked) {
    if (!m.is_string()) return r.Error("masked_categories", "an array of strings");
    n->masked_categories.push_back(m.get<std::string>());
  }
  return Status::Ok();
}

Result<NextQuestionBody> ReadNext(const json& j) {
  FieldReader r(j, "NextQuestion");
  SCREENER_RETURN_IF_ERROR(r.Check());
  NextQuestionBody n;
  SCREENER_RETURN_IF_ERROR(r.Bool("done", true, &n.done));
  if (n.done) return n;
  SCREENER_RETURN_IF_ERROR(r.Integer("turn", true, &n.turn));
  const json* q = r.Find("question");
  if (q == nullptr || !q->is_object()) return r.Error("question", "an object");
  SCREENER_ASSIGN_OR_RETURN(n.question, ReadQuestion(*q));
  SCREENER_RETURN_IF_ERROR(r.String("policy", false, &n.policy));
  SCREENER_RETURN_IF_ERROR(r.String("value_kind", false, &n.value_kind));
  SCREENER_RETURN_IF_ERROR(ReadCandidates(r, &n));
  return n;
}

Result<PredictionBody> ReadPrediction(const json& j) {
  FieldReader r(j, "Prediction");
  SCREENER_RETURN_IF_ERROR(r.Check());
  PredictionBody p;
  SCREENER_RETURN_IF_ERROR(r.Integer("turns", true, &p.turns));
  p.answers = p.turns;
  SCREENER_RETURN_IF_ERROR(r.Integer("answers", false, &p.answers));
  SCREENER_RETURN_IF_ERROR(r.String("label", false, &p.label));
  if (!p.label.empty()) {
    SCREENER_RETURN_IF_ERROR(r.Number("p_mci", true, &p.p_mci));
    SCREENER_RETURN_IF_ERROR(r.Number("p_nl", true, &p.p_nl));
    p.p_mci_low = p.p_mci_high = p.p_mci;
    SCREENER_RETURN_IF_ERROR(r.Number("p_mci_low", false, &p.p_mci_low));
    SCREENER_RETURN_IF_ERROR(r.Number("p_mci_high", false, &p.p_mci_high));
  }
  SCREENER_RETURN_IF_ERROR(r.Integer("outlook_answers", false, &p.outlook_answers));
  SCREENER_RETURN_IF_ERROR(r.Integer("tau", true, &p.tau));
  SCREENER_RETURN_IF_ERROR(r.Integer("confident_streak", false, &p.confident_streak));
  SCREENER_RETURN_IF_ERROR(r.Bool("early_stop", false, &p.early_stop));
  return p;
}

Result<SessionSummaryBody> ReadSummary(const json& j, const char* object) {
  FieldReader r(j, object);
  SCREENER_RETURN_IF_ERROR(r.Check());
  SessionSummaryBody s;
  SCREENER_RETURN_IF_ERROR(r.String("session_id", true, &s.session_id));
  SCREENER_RETURN_IF_ERROR(r.String("participant_ref", true, &s.participant_ref));
  SCREENER_RETURN_IF_ERROR(r.String("mode", true, &s.mode));
  SCREENER_RETURN_IF_ERROR(r.String("simulator", false, &s.simulator));
  SCREENER_RETURN_IF_ERROR(r.Integer("max_turns", true, &s.max_turns));
  SCREENER_RETURN_IF_ERROR(r.String("status", true, &s.status));
  SCREENER_RETURN_IF_ERROR(r.String("bundle_id", true, &s.bundle_id));
  SCREENER_RETURN_IF_ERROR(r.Integer("created_ms", true, &s.created_ms));
  SCREENER_RETURN_IF_ERROR(r.Integer("turns", false, &s.turns));
  return s;
}

// An object-valued field; `required` false: nullopt when absent or null.
template <typename Body>
Result<std::optional<Body>> ReadNested(const FieldReader& r, const char* key, bool required,
                                       Result<Body> (*read)(const json&)) {
  const json* v = r.Find(key);
  if (v == nullptr) {
    if (required) return r.Error(key, "an object");
    return std::optional<Body>();
  }
  SCREENER_ASSIGN_OR_RETURN(Body body, read(*v));
  return std::optional<Body>(std::move(body));
}

Result<TranscriptEntryBody> ReadTranscriptEntry(const json& j) {
  FieldReader r(j, "transcript entry");
  SCREENER_RETURN_IF_ERROR(r.Check());
  TranscriptEntryBody t;
  SCREENER_RETURN_IF_ERROR(r.Integer("turn", true, &t.turn));
  SCREENER_RETURN_IF_ERROR(r.String("question_id", true, &t.question_id));
  SCREENER_RETURN_IF_ERROR(r.String("question_text", false, &t.question_text));
  SCREENER_RETURN_IF_ERROR(r.String("response_text", false, &t.response_text));
  SCREENER_RETURN_IF_ERROR(r.Number("p_mci", true, &t.p_mci));
  SCREENER_RETURN_IF_ERROR(r.Integer("tau", false, &t.tau));
  SCREENER_RETURN_IF_ERROR(r.String("chosen_by", false, &t.chosen_by));
  return t;
}

Result<SessionListItemBody> ReadListItem(const json& j) {
  SCREENER_ASSIGN_OR_RETURN(SessionSummaryBody s, ReadSummary(j, "SessionList item"));
  return SessionListItemBody{s.session_id, s.participant_ref, s.mode,      s.status,
                             s.max_turns,  s.bundle_id,       s.created_ms};
}

Result<ModelParticipantBody> ReadModelParticipant(const json& j) {
  FieldReader r(j, "manifest participant");
  SCREENER_RETURN_IF_ERROR(r.Check());
  ModelParticipantBody p;
  SCREENER_RETURN_IF_ERROR(r.String("id", true, &p.id));
  SCREENER_RETURN_IF_ERROR(r.String("label", false, &p.label));
  return p;
}

// Every element of the array field `key`, read by `read`.
template <typename Body>
Status ReadEach(const FieldReader& r, const char* key, bool required,
                Result<Body> (*read)(const json&), std::vector<Body>* out) {
  SCREENER_ASSIGN_OR_RETURN(const json* items, r.Array(key, required));
  for (const json& item : *items) {
    SCREENER_ASSIGN_OR_RETURN(Body body, read(item));
    out->push_back(std::move(body));
  }
  return Status::Ok();
}

}  // namespace

Result<NextQuestionBody> ParseNextQuestionBody(std::string_view text) {
  SCREENER_ASSIGN_OR_RETURN(json j, ParseText(text, "NextQuestion"));
  return ReadNext(j);
}

Result<PredictionBody> ParsePredictionBody(std::string_view text) {
  SCREENER_ASSIGN_OR_RETURN(json j, ParseText(text, "Prediction"));
  return ReadPrediction(j);
}

Result<SessionCreatedBody> ParseSessionCreatedBody(std::string_view text) {
  SCREENER_ASSIGN_OR_RETURN(json j, ParseText(text, "SessionCreated"));
  SessionCreatedBody c;
  SCREENER_ASSIGN_OR_RETURN(c.summary, ReadSummary(j, "SessionCreated"));
  SCREENER_ASSIGN_OR_RETURN(
      auto next, ReadNested(FieldReader(j, "SessionCreated"), "next_question", true, &ReadNext));
  c.next_question = std::move(*next);
  return c;
}

Result<SessionDetailBody> ParseSessionDetailBody(std::string_view text) {
  SCREENER_ASSIGN_OR_RETURN(json j, ParseText(text, "SessionDetail"));
  SessionDetailBody d;
  SCREENER_ASSIGN_OR_RETURN(d.summary, ReadSummary(j, "SessionDetail"));
  const FieldReader r(j, "SessionDetail");
  SCREENER_RETURN_IF_ERROR(ReadEach(r, "transcript", true, &ReadTranscriptEntry, &d.transcript));
  SCREENER_ASSIGN_OR_RETURN(d.prediction, ReadNested(r, "prediction", false, &ReadPrediction));
  SCREENER_ASSIGN_OR_RETURN(d.next_question, ReadNested(r, "next_question", false, &ReadNext));
  SCREENER_RETURN_IF_ERROR(r.String("stale", false, &d.stale));
  return d;
}

Result<TurnResultBody> ParseTurnResultBody(std::string_view text) {
  SCREENER_ASSIGN_OR_RETURN(json j, ParseText(text, "TurnResult"));
  const FieldReader r(j, "TurnResult");
  SCREENER_RETURN_IF_ERROR(r.Check());
  TurnResultBody t;
  SCREENER_RETURN_IF_ERROR(r.Integer("turn", true, &t.turn));
  SCREENER_ASSIGN_OR_RETURN(auto prediction, ReadNested(r, "prediction", true, &ReadPrediction));
  SCREENER_ASSIGN_OR_RETURN(auto next, ReadNested(r, "next_question", true, &ReadNext));
  t.prediction = std::move(*prediction);
  t.next_question = std::move(*next);
  return t;
}

Result<SessionEndedBody> ParseSessionEndedBody(std::string_view text) {
  SCREENER_ASSIGN_OR_RETURN(json j, ParseText(text, "SessionEnded"));
  SessionEndedBody e;
  SCREENER_ASSIGN_OR_RETURN(e.summary, ReadSummary(j, "SessionEnded"));
  SCREENER_ASSIGN_OR_RETURN(e.prediction, ReadNested(FieldReader(j, "SessionEnded"), "prediction",
                                                     false, &ReadPrediction));
  return e;
}

Result<std::optional<PredictionBody>> ParseEpisodePrediction(std::string_view text) {
  SCREENER_ASSIGN_OR_RETURN(json j, ParseText(text, "Episode"));
  return ReadNested(FieldReader(j, "Episode"), "prediction", false, &ReadPrediction);
}

Result<SessionListBody> ParseSessionListBody(std::string_view text) {
  SCREENER_ASSIGN_OR_RETURN(json j, ParseText(text, "SessionList"));
  const FieldReader r(j, "SessionList");
  SCREENER_RETURN_IF_ERROR(r.Check());
  SessionListBody l;
  SCREENER_RETURN_IF_ERROR(ReadEach(r, "sessions", true, &ReadListItem, &l.sessions));
  SCREENER_RETURN_IF_ERROR(r.String("next", false, &l.next));
  return l;
}

Result<QuestionListBody> ParseQuestionListBody(std::string_view text) {
  SCREENER_ASSIGN_OR_RETURN(json j, ParseText(text, "QuestionList"));
  const FieldReader r(j, "QuestionList");
  SCREENER_RETURN_IF_ERROR(r.Check());
  QuestionListBody l;
  SCREENER_RETURN_IF_ERROR(ReadEach(r, "questions", true, &ReadQuestion, &l.questions));
  return l;
}

Result<ModelBody> ParseModelBody(std::string_view text) {
  SCREENER_ASSIGN_OR_RETURN(json j, ParseText(text, "the bundle manifest"));
  const FieldReader r(j, "manifest");
  if (!j.is_object()) return Status::InvalidArgument("the bundle manifest is not a JSON object");
  ModelBody m;
  SCREENER_RETURN_IF_ERROR(r.String("bundle_id", true, &m.bundle_id));
  SCREENER_RETURN_IF_ERROR(
      ReadEach(r, "participants", true, &ReadModelParticipant, &m.participants));
  return m;
}

}  // namespace screener::api
