// The screening server's REST API v1 (schema/openapi.yaml) as typed calls:
// the wire types of common/api/v1.h (the same structs, readers and writers
// as the server's edge), and ScreeningApi, the interface the `screener`
// commands use. HttpScreeningApi implements it over
// an HttpClient; tests substitute a fake.
//
// Errors of every ScreeningApi call:
//   kUnavailable   the server could not be reached (HttpClient);
//   kIOError       the connection failed, timed out, or the server answered 5xx;
//   the codes of ResponseStatus() for a 4xx answer (401/403: "the server
//                  refused the token"; 404 kNotFound; 409 kFailedPrecondition);
//   kInvalidArgument  the answer is 2xx but not the documented JSON (the
//                  message names the request, the object and the field:
//                  "unexpected answer from the server to GET /v1/model:
//                  manifest field 'participants' must be an array").
//
// Thread-safety: an HttpScreeningApi is not thread-safe (one connection).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "client/http_client.h"
#include "common/api/v1.h"
#include "common/status.h"

namespace screener::client {

// The bodies are the server's own wire types (common/api/v1.h): one
// definition of every body on both sides of the wire.

// A body's JSON text (ToJson) laid out with an indent of 2, as the client's
// --json outputs are: the same keys in the same order, the same numbers.
// `body` must be JSON (ToJson's output always is).
std::string IndentJson(const std::string& body);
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
  virtual Result<api::ModelBody> GetModel() = 0;
  // GET /v1/questions: the catalogue.
  virtual Result<api::QuestionListBody> GetQuestions() = 0;
  // POST /v1/sessions.
  virtual Result<api::SessionCreatedBody> CreateSession(
      const api::CreateSessionRequest& request) = 0;
  // GET /v1/sessions/{id}/next-question.
  virtual Result<api::NextQuestionBody> GetNextQuestion(const std::string& session_id) = 0;
  // POST /v1/sessions/{id}/turns; `turn.response_text` "" for simulated
  // sessions (then not sent).
  virtual Result<api::TurnResultBody> PostTurn(const std::string& session_id,
                                               const api::TurnRequest& turn) = 0;
  // POST /v1/sessions/{id}/end with {"reason": reason}.
  virtual Result<api::SessionEndedBody> EndSession(const std::string& session_id,
                                                   const std::string& reason) = 0;
  // GET /v1/sessions/{id}.
  virtual Result<api::SessionDetailBody> GetSession(const std::string& session_id) = 0;
  // GET /v1/sessions, following the `next` cursor to the last page: every
  // session visible to the token, oldest first.
  virtual Result<std::vector<api::SessionListItemBody>> ListSessions() = 0;

 protected:
  ScreeningApi() = default;
};

// ScreeningApi over HTTP(S). Owns `http`.
class HttpScreeningApi final : public ScreeningApi {
 public:
  explicit HttpScreeningApi(std::unique_ptr<HttpClient> http);
  Result<api::ModelBody> GetModel() override;
  Result<api::QuestionListBody> GetQuestions() override;
  Result<api::SessionCreatedBody> CreateSession(const api::CreateSessionRequest& request) override;
  Result<api::NextQuestionBody> GetNextQuestion(const std::string& session_id) override;
  Result<api::TurnResultBody> PostTurn(const std::string& session_id,
                                       const api::TurnRequest& turn) override;
  Result<api::SessionEndedBody> EndSession(const std::string& session_id,
                                           const std::string& reason) override;
  Result<api::SessionDetailBody> GetSession(const std::string& session_id) override;
  Result<std::vector<api::SessionListItemBody>> ListSessions() override;

  HttpClient& http() { return *http_; }

 private:
  // Sends the request; the body of a 2xx answer read by `parse` (its error
  // prefixed with the request), else ResponseStatus.
  template <typename Body>
  Result<Body> Call(const char* method, const std::string& target, const std::string& body,
                    Result<Body> (*parse)(std::string_view));
  std::unique_ptr<HttpClient> http_;
};

}  // namespace screener::client
