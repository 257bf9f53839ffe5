// REST API v1 of screener-server (schema/openapi.yaml): routing, bearer-token
// auth with per-token isolation and rate limits, strict JSON validation,
// problem+json errors, the in-memory screening sessions (one ScreeningSession
// each, rebuilt from the store at start-up) and Prometheus metrics.
//
// Ordering of a turn: the request is validated, the response vector
// computed and scored, and the turn written to the store (durable) before the
// answer is acknowledged; when the write fails (503) the in-memory session is
// rebuilt from the stored turns, so it never runs ahead of the store and a
// retry can succeed.
//
// Thread-safety: Handle() is safe to call concurrently; requests on one
// session are serialised by that session's mutex.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "common/catalogue.h"
#include "common/status.h"
#include "models/runtime/bundle.h"
#include "server/http_server.h"
#include "server/store/store.h"

namespace screener::server {

struct ApiOptions {
  // Token bucket per token: `rate_burst` requests at once, refilled at
  // `rate_per_second`. Over it: 429 with Retry-After.
  double rate_per_second = 200.0;
  double rate_burst = 400.0;
  int early_stop_turns = 3;  // consecutive confident turns before early stop is advised
  int page_default = 20;
  int page_max = 100;
};

class Api {
 public:
  // Loads every open session of the store and replays its turns through the
  // bundle. Sessions whose stored turns do not replay (another bundle's
  // choices) are kept but refuse new turns with 409 and say why.
  static Result<std::unique_ptr<Api>> Create(const Bundle* bundle,
                                             const QuestionCatalogue* catalogue, Store* store,
                                             const ApiOptions& options);
  ~Api();

  HttpResponse Handle(const HttpRequest& request);
  // The route template of a target ("/v1/sessions/{id}/turns"), for logs and
  // metrics; "other" for unknown paths.
  static std::string RouteOf(const std::string& method, const std::string& target);
  // Counts a request in the metrics (the server's request wrapper calls it).
  void Observe(const std::string& route, int status, double seconds);
  std::string MetricsText() const;
  int resumed_sessions() const;
  int open_sessions() const;

 private:
  struct Impl;
  explicit Api(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace screener::server
