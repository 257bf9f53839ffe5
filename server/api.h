// The HTTP edge of REST API v1 (schema/openapi.yaml): one route table that
// states each route once (method, path pattern, handler) and gives routing,
// 405s with Allow and the metrics labels; JSON <-> the wire structs of
// common/api/v1.h; one mapping of Status to problem+json; Prometheus metrics
// (GET /metrics). The screening itself (sessions, auth, rate limits, the
// turn protocol) is the ScreeningService's (server/service).
//
// Every /v1 path needs a bearer token, checked (with the rate limits: of
// failed authentications per remote address, then per token) before
// routing, so an unauthenticated caller learns nothing about the routes.
// Request bytes quoted in a problem detail are escaped (PrintableExcerpt).
// The page's files ("/", "/assets/{file}", server/web_root.h) need no
// token: the page signs in through the API.
//
// HEAD is answered wherever GET is (the same status and headers; the
// transport sends no body), and Allow lists it. A body with another
// Content-Type than application/json is a 415.
//
// Thread-safety: Handle() and Observe() are safe to call concurrently.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "common/catalogue.h"
#include "common/status.h"
#include "models/runtime/bundle.h"
#include "server/http_server.h"
#include "server/service/screening_service.h"
#include "server/store/store.h"
#include "server/web_root.h"

namespace screener::server {

using ApiOptions = service::ServiceOptions;

// What a request was, for the request log (filled by Api::Handle).
struct RequestInfo {
  std::string route;  // "POST /v1/sessions/{id}/turns" (method and pattern), or "other"
  // The {id} of the path, "" when none, as PrintableExcerpt (common/utf8.h)
  // writes it (non-printable bytes as \xHH) and cut at 64 bytes: it is
  // the client's bytes, and goes into the log line.
  std::string session_id;
};

// Prefix of the problem `type` URIs; the suffix is the Status reason()
// (e.g. ".../problems/turn-out-of-order"). Problems without a reason are
// "about:blank" (RFC 9457: the status code says it all).
inline constexpr char kProblemTypePrefix[] = "https://screener.invalid/problems/";

// The one mapping of an error Status to its problem+json response (status
// code, title, type, and WWW-Authenticate for 401s).
HttpResponse ProblemOf(const Status& status);

class Api {
 public:
  // Creates the screening service over the borrowed bundle, catalogue and
  // store, and serves the clinician's page from `web` at "/" and
  // "/assets/{file}" (nullptr: those answer 404); all borrowed, they must
  // outlive the Api. Errors: ScreeningService::Create's.
  static Result<std::unique_ptr<Api>> Create(const Bundle* bundle,
                                             const QuestionCatalogue* catalogue, Store* store,
                                             const ApiOptions& options,
                                             const WebRoot* web = nullptr);
  ~Api();

  // Answers one request (never throws: an unexpected exception is a 500),
  // counts it in the metrics, and describes it in `info` when non-null.
  HttpResponse Handle(const HttpRequest& request, RequestInfo* info = nullptr);
  // Handle without waiting for a commit: `done` gets the response and the
  // RequestInfo exactly once; before HandleAsync returns for every route but
  // the three that write (POST /v1/sessions, .../turns and .../end), whose
  // answer may come from the store's commit thread
  // (ScreeningService::PostTurnAsync), so `done` should be short. Handle()
  // is HandleAsync and a wait. Never throws.
  using HandleDone = std::function<void(HttpResponse, const RequestInfo&)>;
  void HandleAsync(const HttpRequest& request, HandleDone done);
  // The route of a request as RequestInfo::route names it.
  static std::string RouteOf(const std::string& method, const std::string& target);
  // Counts a request in the metrics under the labels method and route (a
  // pattern of the route table, "other", or "transport"). Handle does it for
  // its own; the transport's own answers are counted as method "", route
  // "transport".
  void Observe(const std::string& method, const std::string& route, int status, double seconds);
  std::string MetricsText() const;
  int resumed_sessions() const;
  int open_sessions() const;
  service::ScreeningService& service();

 private:
  struct Impl;
  explicit Api(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace screener::server
