#include "server/api.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <shared_mutex>
#include <sstream>
#include <unordered_map>

#include "common/corpus.h"
#include "common/hash.h"
#include "models/runtime/screening.h"

namespace screener::server {
namespace {

using json = nlohmann::ordered_json;

std::int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

HttpResponse Json(int status, const json& body) {
  HttpResponse r;
  r.status = status;
  r.body = body.dump();
  return r;
}

HttpResponse FromStatus(const Status& s) {
  switch (s.code()) {
    case StatusCode::kInvalidArgument:
      return Problem(400, "Bad Request", s.message());
    case StatusCode::kNotFound:
      return Problem(404, "Not Found", s.message());
    case StatusCode::kAlreadyExists:
    case StatusCode::kFailedPrecondition:
      return Problem(409, "Conflict", s.message());
    case StatusCode::kUnavailable:
    case StatusCode::kIOError:
      return Problem(503, "Service Unavailable", s.message());
    default:
      return Problem(500, "Internal Server Error", s.message());
  }
}

// Splits "/a/b?x=1" into path segments and query parameters.
struct Target {
  std::vector<std::string> segments;
  std::map<std::string, std::string> query;
};
Target ParseTarget(const std::string& target) {
  Target t;
  const std::size_t q = target.find('?');
  const std::string path = target.substr(0, q);
  std::size_t pos = 0;
  while (pos < path.size()) {
    std::size_t next = path.find('/', pos);
    if (next == std::string::npos) next = path.size();
    if (next > pos) t.segments.push_back(path.substr(pos, next - pos));
    pos = next + 1;
  }
  if (q != std::string::npos) {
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
  }
  return t;
}

// A JSON object body with only `allowed` keys. Errors name the problem.
Result<json> ParseBody(const HttpRequest& req, const std::vector<std::string>& allowed,
                       bool allow_empty) {
  if (req.body.empty()) {
    if (allow_empty) return json::object();
    return Status::InvalidArgument("request body is empty; expected a JSON object");
  }
  const std::string ct = req.Header("content-type");
  if (!ct.empty() && ct.find("application/json") == std::string::npos)
    return Status::InvalidArgument("Content-Type must be application/json, got '" + ct + "'");
  json j;
  try {
    j = json::parse(req.body);
  } catch (const json::parse_error& e) {
    return Status::InvalidArgument(std::string("malformed JSON at byte ") + std::to_string(e.byte) +
                                   ": " + e.what());
  }
  if (!j.is_object()) return Status::InvalidArgument("the body must be a JSON object");
  for (const auto& [k, v] : j.items())
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
      return Status::InvalidArgument("unknown field '" + k + "'");
  return j;
}

Status ExpectType(const json& j, const char* key, json::value_t type, const char* type_name) {
  if (!j.contains(key)) return Status::Ok();
  const json& v = j.at(key);
  const bool ok =
      type == json::value_t::number_integer ? (v.is_number_integer()) : v.type() == type;
  if (!ok) return Status::InvalidArgument("field '" + std::string(key) + "' must be " + type_name);
  return Status::Ok();
}

std::string NewSessionId() {
  static thread_local std::mt19937_64 gen(std::random_device{}());
  char buf[33];
  std::snprintf(buf, sizeof buf, "%016llx%016llx", static_cast<unsigned long long>(gen()),
                static_cast<unsigned long long>(gen()));
  return buf;
}

struct LiveSession {
  std::mutex mu;
  SessionRecord record;
  std::optional<ScreeningSession> engine;
  std::vector<TurnRecord> turns;
  std::string stale;  // why new turns are refused (resume failed), "" when fine
};

struct Bucket {
  double tokens = 0;
  std::chrono::steady_clock::time_point last;
};

constexpr double kLatencyBuckets[] = {0.0005, 0.001, 0.0025, 0.005, 0.01,
                                      0.025,  0.05,  0.1,    0.25,  1.0};

}  // namespace

struct Api::Impl {
  const Bundle* bundle = nullptr;
  const QuestionCatalogue* catalogue = nullptr;
  Store* store = nullptr;
  ApiOptions options;
  mutable std::shared_mutex sessions_mu;
  std::unordered_map<std::string, std::shared_ptr<LiveSession>> sessions;
  std::mutex rate_mu;
  std::unordered_map<std::int64_t, Bucket> buckets;
  mutable std::mutex metrics_mu;
  std::map<std::pair<std::string, int>, std::uint64_t> requests;
  std::map<std::string, std::vector<std::uint64_t>> latency;  // per route: buckets + inf
  std::map<std::string, double> latency_sum;
  std::map<std::string, std::uint64_t> latency_count;
  int resumed = 0;
  // Valid tokens seen in the last kTokenCacheMs, by the SHA-256 of their
  // value (a revocation takes effect within that time).
  std::mutex token_mu;
  std::unordered_map<std::string, std::pair<TokenRecord, std::chrono::steady_clock::time_point>>
      token_cache;
  static constexpr int kTokenCacheMs = 5000;

  Result<std::optional<TokenRecord>> Authenticate(const std::string& plaintext) {
    const std::string key = Sha256Hex(plaintext);
    const auto now = std::chrono::steady_clock::now();
    {
      std::lock_guard<std::mutex> lock(token_mu);
      auto it = token_cache.find(key);
      if (it != token_cache.end() && now < it->second.second)
        return std::optional<TokenRecord>(it->second.first);
    }
    SCREENER_ASSIGN_OR_RETURN(std::optional<TokenRecord> rec, store->FindToken(plaintext));
    if (rec) {
      std::lock_guard<std::mutex> lock(token_mu);
      if (token_cache.size() > 10000) token_cache.clear();
      token_cache[key] = {*rec, now + std::chrono::milliseconds(kTokenCacheMs)};
    }
    return rec;
  }

  json QuestionJson(std::size_t q) const {
    const Question& qq = catalogue->question(q);
    return {{"id", qq.id}, {"text", qq.text}, {"category", std::string(CategoryName(qq.category))}};
  }

  json NextJson(const ScreeningSession& s) const {
    const NextQuestion n = s.Next();
    json j;
    j["done"] = n.done;
    if (n.done) return j;
    j["turn"] = n.turn;
    j["question"] = QuestionJson(n.question);
    json cands = json::array();
    for (const auto& [q, v] : n.top)
      cands.push_back({{"id", catalogue->question(q).id}, {"q_value", v}});
    j["candidates"] = cands;
    json masked = json::array();
    for (Category c : n.masked_categories) masked.push_back(std::string(CategoryName(c)));
    j["masked_categories"] = masked;
    return j;
  }

  static json PredictionJson(const ScreeningPrediction& p) {
    json j;
    j["turns"] = p.turns;
    if (p.label.empty()) {
      j["label"] = nullptr;
      j["p_mci"] = nullptr;
      j["p_nl"] = nullptr;
    } else {
      j["label"] = p.label;
      j["p_mci"] = p.p_mci;
      j["p_nl"] = p.p_nl;
    }
    j["tau"] = p.tau;
    j["confident_streak"] = p.confident_streak;
    j["early_stop"] = p.early_stop;
    return j;
  }

  json SessionSummary(const LiveSession& s) const {
    const SessionRecord& r = s.record;
    json j;
    j["session_id"] = r.id;
    j["participant_ref"] = r.participant_ref;
    j["mode"] = r.mode;
    if (!r.simulator.empty()) j["simulator"] = r.simulator;
    j["max_turns"] = r.max_turns;
    j["status"] = r.status;
    j["bundle_id"] = r.bundle_id;
    j["created_ms"] = r.created_ms;
    j["turns"] = s.turns.size();
    return j;
  }

  Result<ScreeningSession> StartEngine(const SessionRecord& r) const {
    ScreeningOptions o;
    o.max_turns = r.max_turns;
    o.early_stop_turns = options.early_stop_turns;
    if (r.mode == "simulated") {
      o.simulator = bundle->FindParticipant(r.simulator);
      if (o.simulator < 0)
        return Status::InvalidArgument("simulator '" + r.simulator +
                                       "' is not a participant of bundle " + bundle->bundle_id);
    }
    return ScreeningSession::Start(*bundle, *catalogue, o);
  }

  // nullptr when absent or not visible to `token` (admins see all).
  std::shared_ptr<LiveSession> Find(const std::string& id, const TokenRecord& token) {
    std::shared_lock<std::shared_mutex> lock(sessions_mu);
    auto it = sessions.find(id);
    if (it == sessions.end()) return nullptr;
    if (token.role != "admin" && it->second->record.token_id != token.id) return nullptr;
    return it->second;
  }

  bool RateLimited(std::int64_t token, double* retry_after) {
    std::lock_guard<std::mutex> lock(rate_mu);
    auto now = std::chrono::steady_clock::now();
    auto [it, fresh] = buckets.try_emplace(token);
    Bucket& b = it->second;
    if (fresh) {
      b.tokens = options.rate_burst;
      b.last = now;
    }
    const double dt = std::chrono::duration<double>(now - b.last).count();
    b.tokens = std::min(options.rate_burst, b.tokens + dt * options.rate_per_second);
    b.last = now;
    if (b.tokens >= 1.0) {
      b.tokens -= 1.0;
      return false;
    }
    *retry_after = (1.0 - b.tokens) / options.rate_per_second;
    return true;
  }

  HttpResponse Route(const HttpRequest& req);
  HttpResponse CreateSession(const HttpRequest& req, const TokenRecord& token);
  HttpResponse PostTurn(const HttpRequest& req, const TokenRecord& token, const std::string& id);
  HttpResponse EndSession(const HttpRequest& req, const TokenRecord& token, const std::string& id);
  HttpResponse ListSessions(const Target& t, const TokenRecord& token);
};

Api::Api(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Api::~Api() = default;

Result<std::unique_ptr<Api>> Api::Create(const Bundle* bundle, const QuestionCatalogue* catalogue,
                                         Store* store, const ApiOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->bundle = bundle;
  impl->catalogue = catalogue;
  impl->store = store;
  impl->options = options;
  SCREENER_ASSIGN_OR_RETURN(std::vector<SessionRecord> open, store->OpenSessions());
  for (SessionRecord& r : open) {
    auto s = std::make_shared<LiveSession>();
    s->record = r;
    SCREENER_ASSIGN_OR_RETURN(s->turns, store->GetTurns(r.id));
    auto engine = impl->StartEngine(r);
    if (!engine.ok()) {
      s->stale = engine.status().message();
    } else {
      s->engine.emplace(std::move(engine).value());
      for (const TurnRecord& t : s->turns) {
        const auto q = catalogue->IndexOf(t.question_id);
        Status st = q ? s->engine->Apply(*q, t.response_vector)
                      : Status::InvalidArgument("unknown question " + t.question_id);
        if (!st.ok()) {
          s->stale = "stored turn " + std::to_string(t.turn) + " does not replay through bundle " +
                     bundle->bundle_id + " (created with " + r.bundle_id + "): " + st.message();
          break;
        }
      }
    }
    ++impl->resumed;
    impl->sessions[r.id] = std::move(s);
  }
  return std::unique_ptr<Api>(new Api(std::move(impl)));
}

int Api::resumed_sessions() const { return impl_->resumed; }

int Api::open_sessions() const {
  std::shared_lock<std::shared_mutex> lock(impl_->sessions_mu);
  int n = 0;
  for (const auto& [id, s] : impl_->sessions) n += s->record.status == "open" ? 1 : 0;
  return n;
}

std::string Api::RouteOf(const std::string& method, const std::string& target) {
  const Target t = ParseTarget(target);
  const auto& s = t.segments;
  std::string path;
  if (s.size() == 1 && (s[0] == "healthz" || s[0] == "readyz" || s[0] == "metrics")) {
    path = "/" + s[0];
  } else if (s.size() >= 2 && s[0] == "v1") {
    if (s.size() == 2 && (s[1] == "sessions" || s[1] == "questions" || s[1] == "model")) {
      path = "/v1/" + s[1];
    } else if (s[1] == "sessions" && s.size() == 3) {
      path = "/v1/sessions/{id}";
    } else if (s[1] == "sessions" && s.size() == 4 &&
               (s[3] == "next-question" || s[3] == "turns" || s[3] == "prediction" ||
                s[3] == "end")) {
      path = "/v1/sessions/{id}/" + s[3];
    }
  }
  if (path.empty()) return "other";
  return method + " " + path;
}

void Api::Observe(const std::string& route, int status, double seconds) {
  std::lock_guard<std::mutex> lock(impl_->metrics_mu);
  ++impl_->requests[{route, status}];
  auto& b = impl_->latency[route];
  b.resize(std::size(kLatencyBuckets) + 1, 0);
  std::size_t i = 0;
  while (i < std::size(kLatencyBuckets) && seconds > kLatencyBuckets[i]) ++i;
  ++b[i];
  impl_->latency_sum[route] += seconds;
  ++impl_->latency_count[route];
}

std::string Api::MetricsText() const {
  std::ostringstream o;
  std::lock_guard<std::mutex> lock(impl_->metrics_mu);
  o << "# HELP screener_http_requests_total Requests by route and status code.\n"
       "# TYPE screener_http_requests_total counter\n";
  for (const auto& [k, n] : impl_->requests)
    o << "screener_http_requests_total{route=\"" << k.first << "\",code=\"" << k.second << "\"} "
      << n << "\n";
  o << "# HELP screener_http_request_duration_seconds Request latency by route.\n"
       "# TYPE screener_http_request_duration_seconds histogram\n";
  for (const auto& [route, b] : impl_->latency) {
    std::uint64_t cum = 0;
    for (std::size_t i = 0; i < std::size(kLatencyBuckets); ++i) {
      cum += b[i];
      o << "screener_http_request_duration_seconds_bucket{route=\"" << route << "\",le=\""
        << kLatencyBuckets[i] << "\"} " << cum << "\n";
    }
    cum += b.back();
    o << "screener_http_request_duration_seconds_bucket{route=\"" << route << "\",le=\"+Inf\"} "
      << cum << "\n";
    o << "screener_http_request_duration_seconds_sum{route=\"" << route << "\"} "
      << impl_->latency_sum.at(route) << "\n";
    o << "screener_http_request_duration_seconds_count{route=\"" << route << "\"} "
      << impl_->latency_count.at(route) << "\n";
  }
  o << "# HELP screener_open_sessions Sessions not yet ended.\n"
       "# TYPE screener_open_sessions gauge\n"
    << "screener_open_sessions " << open_sessions() << "\n";
  return o.str();
}

HttpResponse Api::Handle(const HttpRequest& req) {
  try {
    return impl_->Route(req);
  } catch (const std::exception& e) {
    return Problem(500, "Internal Server Error", "the request could not be handled");
  }
}

HttpResponse Api::Impl::Route(const HttpRequest& req) {
  const Target t = ParseTarget(req.target);
  const auto& s = t.segments;
  const std::string& m = req.method;
  auto method_not_allowed = [&](const char* allow) {
    HttpResponse r = Problem(405, "Method Not Allowed", m + " is not allowed on " + req.target);
    r.headers.emplace_back("Allow", allow);
    return r;
  };
  // Unauthenticated operational endpoints.
  if (s.size() == 1 && s[0] == "healthz") {
    if (m != "GET") return method_not_allowed("GET");
    return Json(200, {{"status", "ok"}});
  }
  if (s.size() == 1 && s[0] == "readyz") {
    if (m != "GET") return method_not_allowed("GET");
    Status w = store->ProbeWritable();
    if (!w.ok())
      return Problem(503, "Service Unavailable",
                     "the session store is not writable: " + w.message());
    return Json(200, {{"status", "ready"}, {"bundle_id", bundle->bundle_id}});
  }
  if (s.size() == 1 && s[0] == "metrics") {
    if (m != "GET") return method_not_allowed("GET");
    HttpResponse r;
    r.content_type = "text/plain; version=0.0.4";
    return r;  // body filled by the caller (needs the Api object)
  }
  if (s.empty() || s[0] != "v1") return Problem(404, "Not Found", "no route for " + req.target);

  // Bearer auth.
  const std::string auth = req.Header("authorization");
  if (auth.rfind("Bearer ", 0) != 0 || auth.size() <= 7) {
    HttpResponse r =
        Problem(401, "Unauthorized", "missing bearer token (Authorization: Bearer ...)");
    r.headers.emplace_back("WWW-Authenticate", "Bearer");
    return r;
  }
  auto token = Authenticate(auth.substr(7));
  if (!token.ok()) return FromStatus(token.status());
  if (!token->has_value()) {
    HttpResponse r = Problem(401, "Unauthorized", "unknown or revoked token");
    r.headers.emplace_back("WWW-Authenticate", "Bearer error=\"invalid_token\"");
    return r;
  }
  const TokenRecord& tok = **token;
  double retry = 0;
  if (RateLimited(tok.id, &retry)) {
    HttpResponse r = Problem(429, "Too Many Requests", "rate limit of this token exceeded");
    r.headers.emplace_back("Retry-After", std::to_string(static_cast<int>(std::ceil(retry))));
    return r;
  }

  if (s.size() == 2 && s[1] == "questions") {
    if (m != "GET") return method_not_allowed("GET");
    json arr = json::array();
    for (std::size_t q = 0; q < catalogue->size(); ++q) arr.push_back(QuestionJson(q));
    return Json(200, {{"questions", arr}});
  }
  if (s.size() == 2 && s[1] == "model") {
    if (m != "GET") return method_not_allowed("GET");
    return Json(200, bundle->manifest);
  }
  if (s.size() == 2 && s[1] == "sessions") {
    if (m == "POST") return CreateSession(req, tok);
    if (m == "GET") return ListSessions(t, tok);
    return method_not_allowed("GET, POST");
  }
  if (s.size() >= 3 && s[1] == "sessions") {
    const std::string& id = s[2];
    if (s.size() == 4 && s[3] == "turns") {
      if (m != "POST") return method_not_allowed("POST");
      return PostTurn(req, tok, id);
    }
    if (s.size() == 4 && s[3] == "end") {
      if (m != "POST") return method_not_allowed("POST");
      return EndSession(req, tok, id);
    }
    auto ls = Find(id, tok);
    if (!ls) return Problem(404, "Not Found", "no session " + id);
    std::lock_guard<std::mutex> lock(ls->mu);
    if (s.size() == 3) {
      if (m != "GET") return method_not_allowed("GET");
      json j = SessionSummary(*ls);
      json transcript = json::array();
      for (const TurnRecord& tr : ls->turns) {
        const auto q = catalogue->IndexOf(tr.question_id);
        transcript.push_back({{"turn", tr.turn},
                              {"question_id", tr.question_id},
                              {"question_text", q ? catalogue->question(*q).text : ""},
                              {"response_text", tr.response_text},
                              {"p_mci", tr.p_mci},
                              {"tau", tr.tau}});
      }
      j["transcript"] = transcript;
      if (ls->engine) {
        j["prediction"] = PredictionJson(ls->engine->prediction());
        j["next_question"] = NextJson(*ls->engine);
      }
      if (!ls->stale.empty()) j["stale"] = ls->stale;
      return Json(200, j);
    }
    if (s.size() == 4 && s[3] == "next-question") {
      if (m != "GET") return method_not_allowed("GET");
      if (!ls->engine) return Problem(409, "Conflict", ls->stale);
      if (ls->record.status != "open") return Json(200, {{"done", true}});
      return Json(200, NextJson(*ls->engine));
    }
    if (s.size() == 4 && s[3] == "prediction") {
      if (m != "GET") return method_not_allowed("GET");
      if (!ls->engine) return Problem(409, "Conflict", ls->stale);
      return Json(200, PredictionJson(ls->engine->prediction()));
    }
  }
  return Problem(404, "Not Found", "no route for " + req.target);
}

HttpResponse Api::Impl::CreateSession(const HttpRequest& req, const TokenRecord& tok) {
  auto body = ParseBody(req, {"participant_ref", "mode", "simulator", "max_turns"}, false);
  if (!body.ok()) return FromStatus(body.status());
  const json& j = *body;
  for (Status st : {ExpectType(j, "participant_ref", json::value_t::string, "a string"),
                    ExpectType(j, "mode", json::value_t::string, "a string"),
                    ExpectType(j, "simulator", json::value_t::string, "a string"),
                    ExpectType(j, "max_turns", json::value_t::number_integer, "an integer")})
    if (!st.ok()) return FromStatus(st);
  if (!j.contains("participant_ref"))
    return Problem(400, "Bad Request", "field 'participant_ref' is required");
  SessionRecord r;
  r.participant_ref = j["participant_ref"].get<std::string>();
  if (r.participant_ref.empty() || r.participant_ref.size() > 200 ||
      !IsValidUtf8(r.participant_ref))
    return Problem(400, "Bad Request", "field 'participant_ref' must be 1-200 bytes of UTF-8");
  r.mode = j.value("mode", std::string("live"));
  if (r.mode != "live" && r.mode != "simulated")
    return Problem(400, "Bad Request", "field 'mode' must be \"live\" or \"simulated\"");
  if (r.mode == "simulated") {
    if (!j.contains("simulator"))
      return Problem(400, "Bad Request", "a simulated session needs field 'simulator'");
    r.simulator = j["simulator"].get<std::string>();
  } else if (j.contains("simulator")) {
    return Problem(400, "Bad Request", "field 'simulator' is only for simulated sessions");
  }
  const std::int64_t max_turns =
      j.value("max_turns", static_cast<std::int64_t>(bundle->environment.max_turns));
  if (max_turns < 1 || max_turns > bundle->environment.max_turns)
    return Problem(
        400, "Bad Request",
        "field 'max_turns' must be in 1.." + std::to_string(bundle->environment.max_turns));
  r.max_turns = static_cast<int>(max_turns);
  r.id = NewSessionId();
  r.token_id = tok.id;
  r.bundle_id = bundle->bundle_id;
  r.status = "open";
  r.created_ms = r.updated_ms = NowMs();
  auto engine = StartEngine(r);
  if (!engine.ok()) return FromStatus(engine.status());
  Status st = store->CreateSession(r, SessionAudit{tok.id, "session.create", r.mode});
  if (!st.ok()) return FromStatus(st);
  auto ls = std::make_shared<LiveSession>();
  ls->record = r;
  ls->engine.emplace(std::move(engine).value());
  json out = SessionSummary(*ls);
  out["next_question"] = NextJson(*ls->engine);
  {
    std::unique_lock<std::shared_mutex> lock(sessions_mu);
    sessions[r.id] = ls;
  }
  HttpResponse resp = Json(201, out);
  resp.headers.emplace_back("Location", "/v1/sessions/" + r.id);
  return resp;
}

HttpResponse Api::Impl::PostTurn(const HttpRequest& req, const TokenRecord& tok,
                                 const std::string& id) {
  auto ls = Find(id, tok);
  if (!ls) return Problem(404, "Not Found", "no session " + id);
  auto body = ParseBody(req, {"turn", "question_id", "response_text"}, false);
  if (!body.ok()) return FromStatus(body.status());
  const json& j = *body;
  for (Status st : {ExpectType(j, "turn", json::value_t::number_integer, "an integer"),
                    ExpectType(j, "question_id", json::value_t::string, "a string"),
                    ExpectType(j, "response_text", json::value_t::string, "a string")})
    if (!st.ok()) return FromStatus(st);
  if (!j.contains("turn") || !j.contains("question_id"))
    return Problem(400, "Bad Request", "fields 'turn' and 'question_id' are required");
  const std::int64_t turn = j["turn"].get<std::int64_t>();
  const std::string qid = j["question_id"].get<std::string>();
  const std::string text = j.value("response_text", std::string());
  if (text.size() > 16 * 1024) return Problem(400, "Bad Request", "response_text is over 16 KiB");
  if (!IsValidUtf8(text)) return Problem(400, "Bad Request", "response_text is not valid UTF-8");

  std::lock_guard<std::mutex> lock(ls->mu);
  auto current = [&] {
    json out;
    out["turn"] = turn;
    out["prediction"] = PredictionJson(ls->engine->prediction());
    out["next_question"] = NextJson(*ls->engine);
    return out;
  };
  if (turn < 1) return Problem(400, "Bad Request", "field 'turn' must be >= 1");
  if (turn <= static_cast<std::int64_t>(ls->turns.size())) {
    const TurnRecord& stored = ls->turns[static_cast<std::size_t>(turn - 1)];
    if (stored.question_id == qid && stored.response_text == text && ls->engine) {
      HttpResponse r = Json(200, current());
      r.headers.emplace_back("Idempotent-Replay", "true");
      return r;
    }
    return Problem(409, "Conflict",
                   "turn " + std::to_string(turn) + " was already recorded with other content");
  }
  if (!ls->engine) return Problem(409, "Conflict", ls->stale);
  if (ls->record.status != "open") return Problem(409, "Conflict", "session " + id + " has ended");
  if (ls->engine->done())
    return Problem(409, "Conflict", "the screening is finished; end the session");
  const std::int64_t expected = static_cast<std::int64_t>(ls->turns.size()) + 1;
  if (turn != expected)
    return Problem(409, "Conflict",
                   "turn " + std::to_string(turn) + " is out of order; the next is " +
                       std::to_string(expected));
  const NextQuestion pending = ls->engine->Next();
  if (catalogue->question(pending.question).id != qid)
    return Problem(409, "Conflict",
                   "question_id '" + qid + "' is not the pending question '" +
                       catalogue->question(pending.question).id + "'");
  if (!ls->engine->simulated() && text.empty())
    return Problem(400, "Bad Request", "a live turn needs a non-empty 'response_text'");
  auto vec = ls->engine->ResponseVector(text);
  if (!vec.ok()) return FromStatus(vec.status());
  // Apply to the engine to score the answer, then write the turn; if the
  // write fails the engine is rebuilt from the stored turns, so memory never
  // runs ahead of the store.
  TurnRecord tr;
  tr.session_id = id;
  tr.turn = static_cast<int>(turn);
  tr.question_id = qid;
  tr.response_text = text;
  tr.response_vector = *vec;
  tr.bundle_id = bundle->bundle_id;
  tr.created_ms = NowMs();
  Status applied = ls->engine->Apply(pending.question, *vec);
  if (!applied.ok()) return FromStatus(applied);
  const ScreeningPrediction p = ls->engine->prediction();
  tr.p_mci = p.p_mci;
  tr.p_nl = p.p_nl;
  tr.tau = p.tau;
  auto outcome = store->AppendTurn(tr);
  if (!outcome.ok() || outcome->kind != AppendOutcome::kInserted) {
    // Roll the engine back: rebuild it from the stored turns.
    auto engine = StartEngine(ls->record);
    if (engine.ok()) {
      ls->engine.emplace(std::move(engine).value());
      for (const TurnRecord& t : ls->turns)
        (void)ls->engine->Apply(*catalogue->IndexOf(t.question_id), t.response_vector);
    }
    if (!outcome.ok()) return FromStatus(outcome.status());
    return Problem(409, "Conflict", "turn " + std::to_string(turn) + " conflicts with the store");
  }
  ls->turns.push_back(std::move(tr));
  return Json(200, current());
}

HttpResponse Api::Impl::EndSession(const HttpRequest& req, const TokenRecord& tok,
                                   const std::string& id) {
  auto ls = Find(id, tok);
  if (!ls) return Problem(404, "Not Found", "no session " + id);
  auto body = ParseBody(req, {"reason"}, true);
  if (!body.ok()) return FromStatus(body.status());
  if (Status st = ExpectType(*body, "reason", json::value_t::string, "a string"); !st.ok())
    return FromStatus(st);
  const std::string reason = body->value("reason", std::string("ended"));
  if (reason.size() > 200 || !IsValidUtf8(reason))
    return Problem(400, "Bad Request", "field 'reason' must be at most 200 bytes of UTF-8");
  std::lock_guard<std::mutex> lock(ls->mu);
  if (ls->record.status != "open")
    return Problem(409, "Conflict", "session " + id + " has already ended");
  json episode;
  episode["session_id"] = id;
  episode["bundle_id"] = ls->record.bundle_id;
  episode["mode"] = ls->record.mode;
  json qs = json::array();
  for (const TurnRecord& t : ls->turns)
    qs.push_back(
        {{"turn", t.turn}, {"question_id", t.question_id}, {"p_mci", t.p_mci}, {"tau", t.tau}});
  episode["turns"] = qs;
  if (ls->engine) episode["prediction"] = PredictionJson(ls->engine->prediction());
  episode["reason"] = reason;
  Status st = store->EndSession(id, reason, episode.dump(), bundle->bundle_id,
                                SessionAudit{tok.id, "session.end", reason});
  if (!st.ok()) return FromStatus(st);
  ls->record.status = "ended";
  ls->record.end_reason = reason;
  json out = SessionSummary(*ls);
  if (ls->engine) out["prediction"] = PredictionJson(ls->engine->prediction());
  return Json(200, out);
}

HttpResponse Api::Impl::ListSessions(const Target& t, const TokenRecord& tok) {
  int limit = options.page_default;
  if (auto it = t.query.find("limit"); it != t.query.end()) {
    try {
      std::size_t used = 0;
      limit = std::stoi(it->second, &used);
      if (used != it->second.size()) throw std::invalid_argument("x");
    } catch (const std::exception&) {
      return Problem(400, "Bad Request", "query 'limit' must be an integer");
    }
    if (limit < 1 || limit > options.page_max)
      return Problem(400, "Bad Request",
                     "query 'limit' must be in 1.." + std::to_string(options.page_max));
  }
  const std::string after = t.query.count("after") ? t.query.at("after") : "";
  auto page = store->ListSessions(
      tok.role == "admin" ? std::nullopt : std::optional<std::int64_t>(tok.id), limit, after);
  if (!page.ok()) return FromStatus(page.status());
  json items = json::array();
  for (const SessionRecord& r : page->items) {
    json j{{"session_id", r.id},
           {"participant_ref", r.participant_ref},
           {"mode", r.mode},
           {"status", r.status},
           {"max_turns", r.max_turns},
           {"bundle_id", r.bundle_id},
           {"created_ms", r.created_ms}};
    items.push_back(j);
  }
  json out{{"sessions", items}};
  out["next"] = page->next_cursor.empty() ? json(nullptr) : json(page->next_cursor);
  return Json(200, out);
}

}  // namespace screener::server
