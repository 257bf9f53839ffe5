#include "client/api_client.h"

#include <cctype>
#include <nlohmann/json.hpp>
#include <string_view>
#include <utility>

namespace screener::client {
namespace {

using json = nlohmann::ordered_json;

// Page size of GET /v1/sessions (the API's maximum).
constexpr int kListPageSize = 100;

}  // namespace

std::string IndentJson(const std::string& body) { return json::parse(body).dump(2); }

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

template <typename Body>
Result<Body> HttpScreeningApi::Call(const char* method, const std::string& target,
                                    const std::string& body,
                                    Result<Body> (*parse)(std::string_view)) {
  SCREENER_ASSIGN_OR_RETURN(HttpResponse r, http_->Send(method, target, body));
  const std::string what = std::string(method) + " " + target;
  SCREENER_RETURN_IF_ERROR(ResponseStatus(r, what));
  Result<Body> parsed = parse(r.body);
  if (!parsed.ok())
    return Status::InvalidArgument("unexpected answer from the server to " + what + ": " +
                                   std::string(parsed.status().message()));
  return parsed;
}

Result<api::ModelBody> HttpScreeningApi::GetModel() {
  return Call("GET", "/v1/model", "", &api::ParseModelBody);
}

Result<api::QuestionListBody> HttpScreeningApi::GetQuestions() {
  return Call("GET", "/v1/questions", "", &api::ParseQuestionListBody);
}

Result<api::SessionCreatedBody> HttpScreeningApi::CreateSession(
    const api::CreateSessionRequest& request) {
  return Call("POST", "/v1/sessions", api::ToJson(request), &api::ParseSessionCreatedBody);
}

Result<api::NextQuestionBody> HttpScreeningApi::GetNextQuestion(const std::string& session_id) {
  return Call("GET", "/v1/sessions/" + EncodePathSegment(session_id) + "/next-question", "",
              &api::ParseNextQuestionBody);
}

Result<api::TurnResultBody> HttpScreeningApi::PostTurn(const std::string& session_id,
                                                       const api::TurnRequest& turn) {
  return Call("POST", "/v1/sessions/" + EncodePathSegment(session_id) + "/turns", api::ToJson(turn),
              &api::ParseTurnResultBody);
}

Result<api::SessionEndedBody> HttpScreeningApi::EndSession(const std::string& session_id,
                                                           const std::string& reason) {
  return Call("POST", "/v1/sessions/" + EncodePathSegment(session_id) + "/end",
              api::ToJson(api::EndSessionRequest{reason}), &api::ParseSessionEndedBody);
}

Result<api::SessionDetailBody> HttpScreeningApi::GetSession(const std::string& session_id) {
  return Call("GET", "/v1/sessions/" + EncodePathSegment(session_id), "",
              &api::ParseSessionDetailBody);
}

Result<std::vector<api::SessionListItemBody>> HttpScreeningApi::ListSessions() {
  std::vector<api::SessionListItemBody> all;
  std::string after;
  // A cursor that repeats would loop forever; the server never sends one, but
  // the client must not hang on a broken server either.
  for (;;) {
    std::string target = "/v1/sessions?limit=" + std::to_string(kListPageSize);
    if (!after.empty()) target += "&after=" + EncodePathSegment(after);
    SCREENER_ASSIGN_OR_RETURN(api::SessionListBody page,
                              Call("GET", target, "", &api::ParseSessionListBody));
    const bool empty = page.sessions.empty();
    for (api::SessionListItemBody& item : page.sessions) all.push_back(std::move(item));
    if (page.next.empty()) return all;
    if (page.next == after || empty)
      return Status::InvalidArgument(
          "unexpected answer from the server: the `next` cursor of "
          "GET /v1/sessions does not advance");
    after = page.next;
  }
}

}  // namespace screener::client
