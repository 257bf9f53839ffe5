// The v1 wire types of screener-server's REST API (schema/openapi.yaml):
// one definition of every request and response body, with its JSON form.
// The server's edge turns requests into these and these into responses; the
// screening service speaks them as plain structs (no JSON in this header, so
// the service depends on no JSON library); the client can read the same.
//
// ToJson(x): the body text, keys in the documented order, numbers as the
// server has always written them. Parse*Request(body): a request body, with
// the errors the API answers 400 with (kInvalidArgument naming the field: not
// a JSON object, unknown field, duplicate field, wrong type, missing required
// field, a number out of range; or with the byte offset: malformed JSON,
// invalid UTF-8 in a string). Messages never quote the JSON library's text
// nor bytes that are not printable. Range and content checks (lengths,
// modes, turn numbers) are the service's.
// Parse*Body(json): a response body as the client reads it, the inverse of
// ToJson (ToJson(Parse*Body(ToJson(x))) == ToJson(x)); see "Reading the
// bodies the server writes" below for its errors.
//
// Thread-safety: plain values and pure functions.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"

namespace screener::api {

// --- Bodies the server writes -----------------------------------------------

struct QuestionBody {
  std::string id, text, category;
};

// A candidate next question with the served policy's value for it (what
// the value is: NextQuestionBody::value_kind).
struct CandidateBody {
  std::string id;
  double value = 0;
};

// GET /v1/sessions/{id}/next-question. When `done`, only {"done": true}.
struct NextQuestionBody {
  bool done = false;
  int turn = 0;
  QuestionBody question;
  // The bundle's served policy ("dqn", "greedy", "ranked") and what its
  // candidates' values are: "q_value" (dqn: expected return, log-score
  // units) or "expected_information" (greedy, ranked: nats).
  std::string policy, value_kind;
  std::vector<CandidateBody> candidates;
  std::vector<std::string> masked_categories;
};

// GET /v1/sessions/{id}/prediction. p_mci/p_nl are null before any answer
// (when `label` is empty). P(MCI) is the bundle's calibrated answer model
// over every answer so far; `early_stop` is the bundle's stop rule
// (docs/server.md, "Predictions").
struct PredictionBody {
  int turns = 0;
  int answers = 0;    // answers the prediction rests on (greeting included)
  std::string label;  // "MCI" | "NL" | "" (no answer yet: written as null)
  double p_mci = 0.5, p_nl = 0.5;
  int tau = 0;  // the agent environment's confident-turn count (its state)
  // Consecutive latest turns with max(P(MCI), P(NL)) >= the stop rule's
  // confidence; informational (the advice is early_stop).
  int confident_streak = 0;
  bool early_stop = false;  // the stop rule advises stopping now
  // The outlook: the central 80% range of P(MCI) after the outlook_answers
  // questions left in the budget (null with p_mci; both p_mci when none is
  // left). docs/server.md, "Predictions".
  double p_mci_low = 0.5, p_mci_high = 0.5;
  int outlook_answers = 0;
};

// The fields every session body starts with.
struct SessionSummaryBody {
  std::string session_id, participant_ref, mode;
  std::string simulator;  // written only when non-empty
  int max_turns = 0;
  std::string status;  // "open" | "ended"
  std::string bundle_id;
  std::int64_t created_ms = 0;
  std::size_t turns = 0;  // answered turns
};

// question_text: the text actually asked (the catalogue's text unless the
// clinician reworded it). chosen_by: "agent" (the served policy's suggestion)
// or "clinician" (another catalogue question, picked by the clinician).
struct TranscriptEntryBody {
  int turn = 0;
  std::string question_id, question_text, response_text;
  double p_mci = 0;
  int tau = 0;
  std::string chosen_by = "agent";
};

// POST /v1/sessions (201).
struct SessionCreatedBody {
  SessionSummaryBody summary;
  NextQuestionBody next_question;
};

// GET /v1/sessions/{id}. prediction and next_question are absent for a stale
// session (one whose stored turns no longer replay); `stale` says why.
struct SessionDetailBody {
  SessionSummaryBody summary;
  std::vector<TranscriptEntryBody> transcript;
  std::optional<PredictionBody> prediction;
  std::optional<NextQuestionBody> next_question;
  std::string stale;  // written only when non-empty
};

// POST /v1/sessions/{id}/turns (200).
struct TurnResultBody {
  std::int64_t turn = 0;
  PredictionBody prediction;
  NextQuestionBody next_question;
};

// POST /v1/sessions/{id}/end (200).
struct SessionEndedBody {
  SessionSummaryBody summary;
  std::optional<PredictionBody> prediction;
};

struct SessionListItemBody {
  std::string session_id, participant_ref, mode, status;
  int max_turns = 0;
  std::string bundle_id;
  std::int64_t created_ms = 0;
};

// GET /v1/sessions. `next`: the cursor of the next page, "" (null) at the end.
struct SessionListBody {
  std::vector<SessionListItemBody> sessions;
  std::string next;
};

// GET /v1/questions.
struct QuestionListBody {
  std::vector<QuestionBody> questions;
};

// GET /healthz: {"status": "ok"}; GET /readyz: {"status": "ready", "bundle_id"}.
struct HealthBody {
  std::string status = "ok";
};
struct ReadyBody {
  std::string bundle_id;
};

// POST /v1/participant-deletions (admins only): what was deleted.
struct ParticipantDeletedBody {
  std::int64_t sessions = 0, turns = 0, episodes = 0;
};

// The episode stored when a session ends (not an API body, but the same
// kind of record: the store keeps its JSON text).
struct EpisodeTurnBody {
  int turn = 0;
  std::string question_id;
  double p_mci = 0;
  int tau = 0;
  std::string chosen_by = "agent";  // as in TranscriptEntryBody
};
struct EpisodeBody {
  std::string session_id, bundle_id, mode;
  std::vector<EpisodeTurnBody> turns;
  std::optional<PredictionBody> prediction;
  std::string reason;
};

// RFC 9457 problem details (application/problem+json).
struct ProblemBody {
  std::string type = "about:blank";
  std::string title;
  int status = 500;
  std::string detail;
};

std::string ToJson(const NextQuestionBody& body);
std::string ToJson(const PredictionBody& body);
std::string ToJson(const SessionCreatedBody& body);
std::string ToJson(const SessionDetailBody& body);
std::string ToJson(const TurnResultBody& body);
std::string ToJson(const SessionEndedBody& body);
std::string ToJson(const SessionListBody& body);
std::string ToJson(const QuestionListBody& body);
std::string ToJson(const HealthBody& body);
std::string ToJson(const ReadyBody& body);
std::string ToJson(const ParticipantDeletedBody& body);
std::string ToJson(const EpisodeBody& body);
std::string ToJson(const ProblemBody& body);

// The parts of the bundle manifest (GET /v1/model) the client reads. The
// server sends the manifest file as it is, so there is no ToJson.
struct ModelParticipantBody {
  std::string id;
  std::string label;  // "MCI" | "NL" (the training label); "" when absent
};
struct ModelBody {
  std::string bundle_id;
  std::vector<ModelParticipantBody> participants;
};

// --- Reading the bodies the server writes (the client's side) ---------------
// Unknown fields are ignored (a newer server may add some); a null optional
// field counts as absent. Errors, all kInvalidArgument with a message naming
// the object and the field, e.g. "Prediction field 'tau' must be an integer":
// the text is not JSON, the body (or a nested object) is not a JSON object,
// a required field is missing, a field has the wrong type. Optional, with
// their defaults when absent: Question.category, the candidates and
// masked_categories of NextQuestion, SessionSummary.simulator and .turns,
// transcript question_text/response_text/tau/chosen_by ("agent"), Prediction.answers (default:
// its turns, which is what a server before bundle format 2 based it on),
// .confident_streak and .early_stop, a SessionDetail's
// prediction/next_question/stale, a SessionEnded's prediction, a manifest
// participant's label. Prediction's
// p_mci and p_nl are required numbers when its label is not null.
Result<NextQuestionBody> ParseNextQuestionBody(std::string_view json);
Result<PredictionBody> ParsePredictionBody(std::string_view json);
Result<SessionCreatedBody> ParseSessionCreatedBody(std::string_view json);
Result<SessionDetailBody> ParseSessionDetailBody(std::string_view json);
Result<TurnResultBody> ParseTurnResultBody(std::string_view json);
Result<SessionEndedBody> ParseSessionEndedBody(std::string_view json);
Result<SessionListBody> ParseSessionListBody(std::string_view json);
Result<ModelBody> ParseModelBody(std::string_view json);
Result<QuestionListBody> ParseQuestionListBody(std::string_view json);
// The prediction of a stored episode (EpisodeBody's JSON); nullopt when it
// has none (a stale session's).
Result<std::optional<PredictionBody>> ParseEpisodePrediction(std::string_view json);

// --- Bodies the server reads ------------------------------------------------

// POST /v1/sessions. participant_ref is required; the rest default in the
// service (mode "live", max_turns the bundle's).
struct CreateSessionRequest {
  std::string participant_ref;
  std::optional<std::string> mode, simulator;
  std::optional<std::int64_t> max_turns;
};

// POST /v1/sessions/{id}/turns. turn and question_id are required.
// chosen_by: "agent" (default: question_id must be the pending question) or
// "clinician" (any catalogue question the session may ask now). The service
// checks the values; the parser only the types.
struct TurnRequest {
  std::int64_t turn = 0;
  std::string question_id;
  std::string response_text;  // "" when absent
  std::string chosen_by;      // "" when absent (= "agent")
  std::string question_text;  // the text asked when reworded; "" = the catalogue's
};

// POST /v1/sessions/{id}/end; the body may be empty.
struct EndSessionRequest {
  std::optional<std::string> reason;
};

// POST /v1/participant-deletions: every session, turn and episode of this
// participant_ref (required) is deleted.
struct ParticipantDeletionRequest {
  std::string participant_ref;
};

// The Status reason of a body sent with another Content-Type than
// application/json (the server answers 415 Unsupported Media Type).
inline constexpr char kReasonUnsupportedMediaType[] = "unsupported-media-type";

// `content_type`: the request's Content-Type ("" when absent; anything but
// application/json is refused: kInvalidArgument with the reason
// kReasonUnsupportedMediaType).
Result<CreateSessionRequest> ParseCreateSessionRequest(std::string_view body,
                                                       std::string_view content_type);
Result<TurnRequest> ParseTurnRequest(std::string_view body, std::string_view content_type);
Result<EndSessionRequest> ParseEndSessionRequest(std::string_view body,
                                                 std::string_view content_type);
Result<ParticipantDeletionRequest> ParseParticipantDeletionRequest(std::string_view body,
                                                                   std::string_view content_type);

// The request bodies as the client sends them: absent optionals are omitted,
// and so is an empty TurnRequest.response_text (a simulated turn has none),
// and so are an empty chosen_by and question_text, so
// Parse*Request(ToJson(r), "application/json") gives r back.
std::string ToJson(const CreateSessionRequest& request);
std::string ToJson(const TurnRequest& request);
std::string ToJson(const EndSessionRequest& request);

}  // namespace screener::api
