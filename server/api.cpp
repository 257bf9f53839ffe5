#include "server/api.h"

#include <atomic>
#include <chrono>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string_view>
#include <vector>

#include "common/api/v1.h"
#include "common/utf8.h"
#include "server/metrics.h"

namespace screener::server {
namespace {

using service::Caller;

HttpResponse JsonResponse(int status, std::string body) {
  HttpResponse r;
  r.status = status;
  r.body = std::move(body);
  return r;
}

// Splits "/a/b?x=1" into path segments and query parameters.
struct Target {
  std::vector<std::string> segments;
  std::map<std::string, std::string> query;
};

std::vector<std::string> SplitPath(std::string_view path) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos < path.size()) {
    std::size_t next = path.find('/', pos);
    if (next == std::string_view::npos) next = path.size();
    if (next > pos) out.emplace_back(path.substr(pos, next - pos));
    pos = next + 1;
  }
  return out;
}

Target ParseTarget(const std::string& target) {
  Target t;
  const std::size_t q = target.find('?');
  t.segments = SplitPath(std::string_view(target).substr(0, q));
  if (q == std::string::npos) return t;
  std::stringstream ss(target.substr(q + 1));
  std::string kv;
  while (std::getline(ss, kv, '&')) {
    const std::size_t eq = kv.find('=');
    if (eq == std::string::npos) {
      t.query[kv] = "";
    } else {
      t.query[kv.substr(0, eq)] = kv.substr(eq + 1);
    }
  }
  return t;
}

// What a handler gets: the request, its parsed target, the {id} of the
// pattern ("" when none) and the authenticated caller (/v1 routes only).
struct RouteRequest {
  const HttpRequest& http;
  const Target& target;
  std::string id;
  Caller caller;
};

// "{id}" (a session) or "{file}" (a page asset) in a pattern matches any
// one segment.
bool Matches(std::string_view pattern, const std::vector<std::string>& segments, std::string* id) {
  const std::vector<std::string> parts = SplitPath(pattern);
  if (parts.size() != segments.size()) return false;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (parts[i] == "{id}" || parts[i] == "{file}") {
      *id = segments[i];
    } else if (parts[i] != segments[i]) {
      return false;
    }
  }
  return true;
}

bool IsV1(const Target& t) { return !t.segments.empty() && t.segments[0] == "v1"; }

// Request bytes quoted in a problem detail or a log line are escaped
// (PrintableExcerpt) and cut at this many bytes.
constexpr std::size_t kMaxQuotedBytes = 128;
// Session ids are 32 hex digits; a logged {id} is cut at this many bytes.
constexpr std::size_t kMaxLoggedIdBytes = 64;

HttpResponse TooManyRequests(const std::string& detail, const service::Admission& a) {
  HttpResponse r = Problem(429, "Too Many Requests", detail);
  r.headers.emplace_back("Retry-After", std::to_string(a.retry_after_s));
  return r;
}

// Renders a Result's value with `to_json`, or its error as a problem.
template <typename T>
HttpResponse Reply(const Result<T>& r, int status = 200) {
  if (!r.ok()) return ProblemOf(r.status());
  return JsonResponse(status, api::ToJson(*r));
}

}  // namespace

HttpResponse ProblemOf(const Status& s) {
  struct Mapping {
    int status;
    const char* title;
  };
  Mapping m{500, "Internal Server Error"};
  switch (s.code()) {
    case StatusCode::kInvalidArgument:
      m = s.reason() == api::kReasonUnsupportedMediaType ? Mapping{415, "Unsupported Media Type"}
                                                         : Mapping{400, "Bad Request"};
      break;
    case StatusCode::kUnauthenticated:
      m = {401, "Unauthorized"};
      break;
    case StatusCode::kPermissionDenied:
      m = {403, "Forbidden"};
      break;
    case StatusCode::kNotFound:
      m = {404, "Not Found"};
      break;
    case StatusCode::kAlreadyExists:
    case StatusCode::kFailedPrecondition:
      m = {409, "Conflict"};
      break;
    case StatusCode::kUnavailable:
    case StatusCode::kIOError:
      m = {503, "Service Unavailable"};
      break;
    default:
      break;
  }
  HttpResponse r = Problem(m.status, m.title, s.message(),
                           s.reason().empty() ? "about:blank" : kProblemTypePrefix + s.reason());
  if (m.status == 401)
    r.headers.emplace_back("WWW-Authenticate", s.reason() == service::reason::kTokenInvalid
                                                   ? "Bearer error=\"invalid_token\""
                                                   : "Bearer");
  return r;
}

struct Api::Impl {
  std::unique_ptr<service::ScreeningService> service;
  const WebRoot* web = nullptr;  // the clinician's page; nullptr: not served
  RequestMetrics metrics;

  using Respond = std::function<void(HttpResponse)>;
  using Handler = HttpResponse (Impl::*)(const RouteRequest&);
  // A route that may answer later, from another thread (see HandleAsync).
  using AsyncHandler = void (Impl::*)(const RouteRequest&, Respond);
  struct Route {
    std::string_view method;
    std::string_view pattern;  // also the metrics label, after the method
    Handler handler;           // null when `async` answers
    AsyncHandler async = nullptr;
  };
  static const Route kRoutes[];  // defined below the handlers
  // The route of `method` on `t`'s path (nullptr when none), the pattern the
  // path matches ("" when none), the {id}, and the methods it allows.
  struct Match {
    const Route* route = nullptr;
    std::string_view pattern;
    std::string id;
    std::string allow;
  };
  static Match Find(const std::string& method, const Target& t);

  void Dispatch(const HttpRequest& req, const Target& t, const Match& m, const Respond& reply);
  std::optional<HttpResponse> Gate(const HttpRequest& req, const Target& t, const Match& m,
                                   RouteRequest* rr);

  HttpResponse Health(const RouteRequest&) {
    return JsonResponse(200, api::ToJson(api::HealthBody{}));
  }
  HttpResponse Ready(const RouteRequest&) {
    if (Status w = service->Ready(); !w.ok()) return ProblemOf(w);
    return JsonResponse(200, api::ToJson(api::ReadyBody{service->bundle().bundle_id}));
  }
  HttpResponse Metrics(const RouteRequest& req) {
    const MetricsFormat format = NegotiateMetricsFormat(req.http.Header("accept"));
    HttpResponse r = JsonResponse(200, metrics.Text(service->open_sessions(), format));
    r.content_type = std::string(MetricsContentType(format));
    r.headers.emplace_back("Vary", "Accept");
    return r;
  }
  HttpResponse Questions(const RouteRequest&) {
    return JsonResponse(200, api::ToJson(service->Questions()));
  }
  HttpResponse Model(const RouteRequest&) {
    return JsonResponse(200, service->bundle().manifest.dump());
  }
  HttpResponse Page(const RouteRequest& r);
  HttpResponse ListSessions(const RouteRequest& r);
  void CreateSession(const RouteRequest& r, Respond reply);
  HttpResponse GetSession(const RouteRequest& r) {
    return Reply(service->GetSession(r.caller, r.id));
  }
  HttpResponse NextQuestion(const RouteRequest& r) {
    return Reply(service->NextQuestion(r.caller, r.id));
  }
  void PostTurn(const RouteRequest& r, Respond reply);
  HttpResponse Prediction(const RouteRequest& r) {
    return Reply(service->Prediction(r.caller, r.id));
  }
  void EndSession(const RouteRequest& r, Respond reply) {
    auto body = api::ParseEndSessionRequest(r.http.body, r.http.Header("content-type"));
    if (!body.ok()) return reply(ProblemOf(body.status()));
    service->EndSessionAsync(
        r.caller, r.id, *body,
        [reply = std::move(reply)](const Result<api::SessionEndedBody>& ended) {
          reply(Reply(ended));
        });
  }
  HttpResponse DeleteParticipant(const RouteRequest& r) {
    auto body = api::ParseParticipantDeletionRequest(r.http.body, r.http.Header("content-type"));
    if (!body.ok()) return ProblemOf(body.status());
    return Reply(service->DeleteParticipant(r.caller, *body));
  }
};

// Every route, once. Methods of one pattern are listed in Allow's order;
// every GET route answers HEAD too (RFC 9110, 9.3.2: the same status and
// headers; the transport leaves the body out).
const Api::Impl::Route Api::Impl::kRoutes[] = {
    {"GET", "/", &Api::Impl::Page},
    {"GET", "/assets/{file}", &Api::Impl::Page},
    {"GET", "/healthz", &Api::Impl::Health},
    {"GET", "/readyz", &Api::Impl::Ready},
    {"GET", "/metrics", &Api::Impl::Metrics},
    {"GET", "/v1/questions", &Api::Impl::Questions},
    {"GET", "/v1/model", &Api::Impl::Model},
    {"GET", "/v1/sessions", &Api::Impl::ListSessions},
    {"POST", "/v1/sessions", nullptr, &Api::Impl::CreateSession},
    {"GET", "/v1/sessions/{id}", &Api::Impl::GetSession},
    {"GET", "/v1/sessions/{id}/next-question", &Api::Impl::NextQuestion},
    {"POST", "/v1/sessions/{id}/turns", nullptr, &Api::Impl::PostTurn},
    {"GET", "/v1/sessions/{id}/prediction", &Api::Impl::Prediction},
    {"POST", "/v1/sessions/{id}/end", nullptr, &Api::Impl::EndSession},
    {"POST", "/v1/participant-deletions", &Api::Impl::DeleteParticipant},
};

Api::Impl::Match Api::Impl::Find(const std::string& method, const Target& t) {
  Match m;
  for (const Route& r : kRoutes) {
    std::string id;
    if (!Matches(r.pattern, t.segments, &id)) continue;
    m.pattern = r.pattern;
    m.id = id;
    m.allow += (m.allow.empty() ? "" : ", ") + std::string(r.method);
    if (r.method == "GET") m.allow += ", HEAD";
    if (r.method == method || (method == "HEAD" && r.method == "GET")) m.route = &r;
  }
  return m;
}

// Authentication and the rate limit (for /v1 paths, before routing), then
// 404 / 405 from the table: the response when the request goes no further,
// else nullopt with `rr` holding the caller.
std::optional<HttpResponse> Api::Impl::Gate(const HttpRequest& req, const Target& t, const Match& m,
                                            RouteRequest* rr) {
  if (IsV1(t)) {
    if (const service::Admission a = service->AdmitAuthentication(req.remote); !a.admitted)
      return TooManyRequests("too many failed authentications from this address", a);
    auto caller = service->Authenticate(req.Header("authorization"), req.remote);
    if (!caller.ok()) return ProblemOf(caller.status());
    rr->caller = *caller;
    const service::Admission a = service->Admit(rr->caller);
    if (!a.admitted) return TooManyRequests("rate limit of this token exceeded", a);
  }
  if (m.route != nullptr) return std::nullopt;
  const std::string target = PrintableExcerpt(req.target, kMaxQuotedBytes);
  if (m.pattern.empty()) return Problem(404, "Not Found", "no route for " + target);
  HttpResponse r =
      Problem(405, "Method Not Allowed",
              PrintableExcerpt(req.method, kMaxQuotedBytes) + " is not allowed on " + target);
  r.headers.emplace_back("Allow", m.allow);
  return r;
}

// The gate, then the route's handler.
void Api::Impl::Dispatch(const HttpRequest& req, const Target& t, const Match& m,
                         const Respond& reply) {
  RouteRequest rr{req, t, m.id, {}};
  if (std::optional<HttpResponse> refused = Gate(req, t, m, &rr)) return reply(std::move(*refused));
  if (m.route->async != nullptr) return (this->*(m.route->async))(rr, reply);
  reply((this->*(m.route->handler))(rr));
}

// The page's files, with their caching and security headers.
HttpResponse Api::Impl::Page(const RouteRequest& r) {
  const std::string_view path = std::string_view(r.http.target).substr(0, r.http.target.find('?'));
  const WebFile* f = web == nullptr ? nullptr : web->Find(path);
  if (f == nullptr)
    return Problem(404, "Not Found",
                   web == nullptr ? "the web page is not installed on this server (--web-root)"
                                  : "no file " + std::string(path));
  HttpResponse resp;
  resp.content_type = f->content_type;
  resp.body = f->body;
  resp.headers = SecurityHeaders();
  resp.headers.emplace_back("Cache-Control", f->cache_control);
  return resp;
}

HttpResponse Api::Impl::ListSessions(const RouteRequest& r) {
  std::optional<int> limit;
  if (auto it = r.target.query.find("limit"); it != r.target.query.end()) {
    try {
      std::size_t used = 0;
      limit = std::stoi(it->second, &used);
      if (used != it->second.size()) throw std::invalid_argument("trailing characters");
    } catch (const std::exception&) {
      return ProblemOf(Status::InvalidArgument("query 'limit' must be an integer"));
    }
  }
  auto after = r.target.query.find("after");
  return Reply(
      service->ListSessions(r.caller, limit, after == r.target.query.end() ? "" : after->second));
}

void Api::Impl::CreateSession(const RouteRequest& r, Respond reply) {
  auto body = api::ParseCreateSessionRequest(r.http.body, r.http.Header("content-type"));
  if (!body.ok()) return reply(ProblemOf(body.status()));
  service->CreateSessionAsync(
      r.caller, *body, [reply = std::move(reply)](const Result<api::SessionCreatedBody>& created) {
        HttpResponse resp = Reply(created, 201);
        if (created.ok())
          resp.headers.emplace_back("Location", "/v1/sessions/" + created->summary.session_id);
        reply(std::move(resp));
      });
}

void Api::Impl::PostTurn(const RouteRequest& r, Respond reply) {
  auto body = api::ParseTurnRequest(r.http.body, r.http.Header("content-type"));
  if (!body.ok()) return reply(ProblemOf(body.status()));
  service->PostTurnAsync(r.caller, r.id, *body,
                         [reply = std::move(reply)](const Result<service::TurnResult>& result) {
                           if (!result.ok()) return reply(ProblemOf(result.status()));
                           HttpResponse resp = JsonResponse(200, api::ToJson(result->body));
                           if (result->replay)
                             resp.headers.emplace_back("Idempotent-Replay", "true");
                           reply(std::move(resp));
                         });
}

Api::Api(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Api::~Api() = default;

Result<std::unique_ptr<Api>> Api::Create(const Bundle* bundle, const QuestionCatalogue* catalogue,
                                         Store* store, const ApiOptions& options,
                                         const WebRoot* web) {
  auto impl = std::make_unique<Impl>();
  impl->web = web;
  SCREENER_ASSIGN_OR_RETURN(impl->service,
                            service::ScreeningService::Create(bundle, catalogue, store, options));
  return std::unique_ptr<Api>(new Api(std::move(impl)));
}

HttpResponse Api::Handle(const HttpRequest& req, RequestInfo* info) {
  std::promise<HttpResponse> answered;
  HandleAsync(req, [&answered, info](HttpResponse r, const RequestInfo& what) {
    if (info != nullptr) *info = what;
    answered.set_value(std::move(r));
  });
  return answered.get_future().get();
}

void Api::HandleAsync(const HttpRequest& req, HandleDone done) {
  const auto t0 = std::chrono::steady_clock::now();
  const Target t = ParseTarget(req.target);
  const Impl::Match m = Impl::Find(req.method, t);
  const std::string pattern = m.pattern.empty() ? "other" : std::string(m.pattern);
  const bool session_route = m.pattern.find("{id}") != std::string_view::npos;
  RequestInfo info{m.pattern.empty() ? "other" : req.method + " " + pattern,
                   session_route ? PrintableExcerpt(m.id, kMaxLoggedIdBytes) : ""};
  // Answered once: an exception after the handler replied is not answered again.
  auto replied = std::make_shared<std::atomic<bool>>(false);
  auto finish = [this, t0, replied, method = req.method, pattern, info = std::move(info),
                 done = std::move(done)](HttpResponse r) {
    if (replied->exchange(true)) return;
    Observe(method, pattern, r.status,
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    done(std::move(r), info);
  };
  try {
    impl_->Dispatch(req, t, m, finish);
  } catch (const std::exception&) {
    finish(Problem(500, "Internal Server Error", "the request could not be handled"));
  }
}

std::string Api::RouteOf(const std::string& method, const std::string& target) {
  const Impl::Match m = Impl::Find(method, ParseTarget(target));
  return m.pattern.empty() ? "other" : method + " " + std::string(m.pattern);
}

void Api::Observe(const std::string& method, const std::string& route, int status, double seconds) {
  impl_->metrics.Observe(method, route, status, seconds);
}

std::string Api::MetricsText() const { return impl_->metrics.Text(open_sessions()); }
int Api::resumed_sessions() const { return impl_->service->resumed_sessions(); }
int Api::open_sessions() const { return impl_->service->open_sessions(); }
service::ScreeningService& Api::service() { return *impl_->service; }

}  // namespace screener::server
