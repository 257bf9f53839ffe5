// The screening server's REST API v1 (schema/openapi.yaml) as typed calls:
// plain request/answer structs, the JSON wire format, and ScreeningApi, the
// interface the `screener` commands use. HttpScreeningApi implements it over
// an HttpClient; tests substitute a fake.
//
// Errors of every ScreeningApi call:
//   kUnavailable   the server could not be reached (HttpClient);
//   kIOError       the connection failed, timed out, or the server answered 5xx;
//   the codes of ResponseStatus() for a 4xx answer (401/403: "the server
//                  refused the token"; 404 kNotFound; 409 kFailedPrecondition);
//   kInvalidArgument  the answer is 2xx but not the documented JSON (the
//                  message says which field).
//
// Thread-safety: an HttpScreeningApi is not thread-safe (one connection).
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "client/http_client.h"
#include "common/status.h"

namespace screener::client {

struct ApiQuestion {
  std::string id;
  std::string text;
  std::string category;
};

// NextQuestion: the pending question, or done.
struct ApiNextQuestion {
  bool done = false;
  int turn = 0;          // API turn of the question (when !done); 1 is the greeting
  ApiQuestion question;  // when !done
};

// Prediction: after `turns` answered turns (p_mci/label absent before any).
struct ApiPrediction {
  int turns = 0;
  std::string label;  // "MCI" | "NL" | "" (none yet)
  std::optional<double> p_mci;
  std::optional<double> p_nl;
  int tau = 0;
  int confident_streak = 0;
  bool early_stop = false;
};

// SessionSummary (and the items of SessionList, which lack turns/simulator).
struct ApiSessionSummary {
  std::string session_id;
  std::string participant_ref;
  std::string mode;       // "live" | "simulated"
  std::string simulator;  // simulated sessions' bundle participant; "" otherwise or unknown
  int max_turns = 0;
  std::string status;  // "open" | "ended"
  std::string bundle_id;
  std::int64_t created_ms = 0;
  int turns = -1;  // -1 when the answer does not say (list items)
};

struct ApiTranscriptTurn {
  int turn = 0;
  std::string question_id;
  std::string question_text;
  std::string response_text;  // "" for simulated turns
  double p_mci = 0;
  int tau = 0;
};

// SessionDetail.
struct ApiSessionDetail {
  ApiSessionSummary summary;
  std::vector<ApiTranscriptTurn> transcript;
  std::optional<ApiPrediction> prediction;
  std::optional<ApiNextQuestion> next_question;
  std::string stale;   // why the session refuses new turns; "" when fine
  nlohmann::json raw;  // the answer as sent (for --json output)
};

// CreateSession.
struct ApiCreateSession {
  std::string participant_ref;   // 1..200 bytes
  std::string mode = "live";     // "live" | "simulated"
  std::string simulator;         // simulated only: a participant id of the bundle
  std::optional<int> max_turns;  // nullopt: the server's default (the bundle's T)
};

struct ApiSessionCreated {
  ApiSessionSummary summary;
  ApiNextQuestion next_question;
};

struct ApiTurnResult {
  int turn = 0;
  ApiPrediction prediction;
  ApiNextQuestion next_question;
};

struct ApiSessionEnded {
  ApiSessionSummary summary;
  std::optional<ApiPrediction> prediction;
};

// The parts of the bundle manifest (GET /v1/model) the client uses.
struct ApiModelParticipant {
  std::string id;
  std::string label;  // "MCI" | "NL" (the training label)
};
struct ApiModel {
  std::string bundle_id;
  std::vector<ApiModelParticipant> participants;
};

// --- Wire format (exposed for tests) -----------------------------------------
// Each parser checks the fields it reads: kInvalidArgument naming the field
// when one is missing or of the wrong type. Unknown fields are ignored.
Result<ApiNextQuestion> ParseNextQuestion(const nlohmann::json& j);
Result<ApiPrediction> ParsePrediction(const nlohmann::json& j);
Result<ApiSessionSummary> ParseSessionSummary(const nlohmann::json& j);
Result<ApiSessionDetail> ParseSessionDetail(const nlohmann::json& j);
Result<ApiModel> ParseModel(const nlohmann::json& j);
// The request bodies, exactly as the OpenAPI schemas (absent optionals omitted).
nlohmann::json CreateSessionJson(const ApiCreateSession& request);
nlohmann::json PostTurnJson(int turn, const std::string& question_id,
                            const std::optional<std::string>& response_text);
// A Prediction back as its API JSON (for the client's --json output).
nlohmann::ordered_json PredictionJson(const ApiPrediction& p);
// A path segment with everything but unreserved characters percent-encoded,
// so an id typed by a user cannot change the route.
std::string EncodePathSegment(const std::string& s);
// The reason the client gives POST /end when the screening is done (the
// server's next question is done): "goodbye" when the last answered question
// was goodbye, else "budget" (max_turns reached).
std::string DoneReason(const std::string& last_question_id);

// --- The API ----------------------------------------------------------------------

class ScreeningApi {
 public:
  virtual ~ScreeningApi() = default;
  // GET /v1/model.
  virtual Result<ApiModel> GetModel() = 0;
  // POST /v1/sessions.
  virtual Result<ApiSessionCreated> CreateSession(const ApiCreateSession& request) = 0;
  // GET /v1/sessions/{id}/next-question.
  virtual Result<ApiNextQuestion> GetNextQuestion(const std::string& session_id) = 0;
  // POST /v1/sessions/{id}/turns; `response_text` nullopt for simulated sessions.
  virtual Result<ApiTurnResult> PostTurn(const std::string& session_id, int turn,
                                         const std::string& question_id,
                                         const std::optional<std::string>& response_text) = 0;
  // POST /v1/sessions/{id}/end with {"reason": reason}.
  virtual Result<ApiSessionEnded> EndSession(const std::string& session_id,
                                             const std::string& reason) = 0;
  // GET /v1/sessions/{id}.
  virtual Result<ApiSessionDetail> GetSession(const std::string& session_id) = 0;
  // GET /v1/sessions, following the `next` cursor to the last page: every
  // session visible to the token, oldest first.
  virtual Result<std::vector<ApiSessionSummary>> ListSessions() = 0;

 protected:
  ScreeningApi() = default;
};

// ScreeningApi over HTTP(S). Owns `http`.
class HttpScreeningApi final : public ScreeningApi {
 public:
  explicit HttpScreeningApi(std::unique_ptr<HttpClient> http);
  Result<ApiModel> GetModel() override;
  Result<ApiSessionCreated> CreateSession(const ApiCreateSession& request) override;
  Result<ApiNextQuestion> GetNextQuestion(const std::string& session_id) override;
  Result<ApiTurnResult> PostTurn(const std::string& session_id, int turn,
                                 const std::string& question_id,
                                 const std::optional<std::string>& response_text) override;
  Result<ApiSessionEnded> EndSession(const std::string& session_id,
                                     const std::string& reason) override;
  Result<ApiSessionDetail> GetSession(const std::string& session_id) override;
  Result<std::vector<ApiSessionSummary>> ListSessions() override;

  HttpClient& http() { return *http_; }

 private:
  // Sends the request; the parsed JSON of a 2xx answer, else ResponseStatus.
  Result<nlohmann::json> Call(const char* method, const std::string& target,
                              const std::string& body = "");
  std::unique_ptr<HttpClient> http_;
};

}  // namespace screener::client
